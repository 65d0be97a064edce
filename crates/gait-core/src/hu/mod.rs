//! The nine-segment planar walker of Hu, Lin, Abel & Allaire, "Human gait modeling: dealing
//! with holonomic constraints".
//!
//! * [`body`]: segment parameters from height and mass (Winter's tables) or given directly.
//! * [`raw`]: the raw Newton–Euler model, eqs. (3)–(13).
//! * [`friction`]: sliding-friction laws k(ẋ), eqs. (1)–(2).
//! * [`cases`]: the five contact cases as control-system models, eqs. (22)–(36).
//! * [`inverse`]: inverse dynamics (moments and forces from measured kinematics), and
//!   [`kinematics_csv`]: the same from a CSV of sampled angles, smoothed and differentiated.
//! * [`impact`]: the heel-strike impact map (impulsive raw model, eliminated the same way).
//! * [`simulate`]: forward simulation with contact-case switching (events, impact, friction).
//! * [`torque_table`]: τ(t) from samples, cubic Hermite.
//! * [`validation`]: the paper's inverse → forward check (divergence vs gravity).
//! * [`seven_segment`]: the nine-segment model with the seven-segment (Onyshko–Winter)
//!   geometry, toe joint locked: cross-check (a).
//! * [`leg_inverse`]: Winter's bottom-up inverse dynamics of one measured leg (foot, shank,
//!   thigh from the ground reaction), and [`winter_trial`]: Winter's Appendix A data for it.
//! * [`winter_stride`]: whole-body inverse dynamics and ground reactions over Winter's stride.

pub mod body;
pub mod cases;
pub(crate) mod csv_cells;
#[doc(hidden)]
pub mod fixtures;
pub mod friction;
pub mod impact;
pub mod inverse;
pub mod kinematics_csv;
pub mod leg_inverse;
pub mod raw;
pub mod seven_segment;
pub mod simulate;
#[cfg(test)]
mod test_support;
pub mod torque_table;
pub mod validation;
pub mod winter_stride;
pub mod winter_trial;

pub use body::{Anthropometry, BodyParams, FootSplit, LocalPoint, SegmentParams};
pub use cases::{ContactCase, ContactFriction, ForwardSolution, HeelContact, HuState, ToeContact};
pub use friction::{ConstantFriction, FrictionLaw, TableFriction, TanhFriction};
pub use inverse::InverseSolution;
pub use leg_inverse::{LegFrame, LegJointLoads, LegParams, LegSegment, SegmentMotion};
pub use raw::{Angles, Forces, Landmark, Positions, RawModel, Torques};
