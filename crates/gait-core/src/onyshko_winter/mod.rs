//! The 7-segment Lagrangian gait model of S. Onyshko and D. A. Winter, "A mathematical model
//! for the dynamics of human locomotion", J. Biomechanics 13 (1980) 361–368.
//!
//! Conventions (`docs/model-notes.md` §1): x forward, y up, floor y = 0, origin at the right
//! heel's contact point; every θ_i absolute, counter-clockwise from the forward horizontal, of
//! a vector along the segment pointing up the body.

pub mod chain;
pub mod double_support;
pub mod exact_double_support;
pub mod fast;
#[doc(hidden)]
pub mod fixtures;
pub mod foot;
pub mod foot_flat;
pub mod heel_pivot;
pub mod model;
pub mod params;
pub mod phase;
pub mod toe_pivot;

#[cfg(test)]
mod paper_tables;
#[cfg(test)]
mod tests;

pub use foot::FootGeometry;
pub use model::{
    cross, Energy, FloorReactions, Matrix7, Moments, OnyshkoWinter, Points, JOINTS, MOMENT_NAMES,
    N_MOMENTS, Q,
};
pub use params::Params;
pub use phase::{seg, Phase, Point, N_POINTS};
