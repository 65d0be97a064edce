//! # gait-core
//!
//! Planar (sagittal) human-gait dynamics.
//!
//! * [`onyshko_winter`]: the 7-segment Lagrangian model of Onyshko & Winter (1980),
//!   four walking phases driven by joint moments.
//! * [`integrate`]: fixed-size, allocation-free ODE integrators with event location.
//!
//! Units are SI throughout (m, kg, s, N, N·m) and angles are radians.

pub mod error;
pub mod hu;
pub mod integrate;
pub mod math;
pub mod onyshko_winter;
pub mod schedule;
pub mod simulate;

pub use error::{GaitError, Result};
