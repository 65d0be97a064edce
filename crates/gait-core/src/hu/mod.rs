//! The nine-segment planar walker of Hu, Lin, Abel & Allaire, "Human gait modeling: dealing
//! with holonomic constraints".
//!
//! * [`body`]: segment parameters from height and mass (Winter's tables) or given directly.
//! * [`raw`]: the raw Newton–Euler model, eqs. (3)–(13).
//! * [`friction`]: sliding-friction laws k(ẋ), eqs. (1)–(2).
//! * [`cases`]: the five contact cases as control-system models, eqs. (22)–(36).
//! * [`inverse`]: inverse dynamics (moments and forces from measured kinematics).

pub mod body;
pub mod cases;
pub mod friction;
pub mod inverse;
pub mod raw;
#[cfg(test)]
mod test_support;

pub use body::{Anthropometry, BodyParams, FootSplit, LocalPoint, SegmentParams};
pub use cases::{ContactCase, ContactFriction, ForwardSolution, HeelContact, HuState, ToeContact};
pub use friction::{ConstantFriction, FrictionLaw, TableFriction, TanhFriction};
pub use inverse::InverseSolution;
pub use raw::{Angles, Forces, Landmark, Positions, RawModel, Torques};
