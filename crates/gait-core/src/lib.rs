//! # gait-core
//!
//! Planar (sagittal) human-gait dynamics.
//!
//! * [`onyshko_winter`]: the 7-segment Lagrangian model of Onyshko & Winter (1980),
//!   four walking phases driven by joint moments.
//! * [`hu`]: the 9-segment Newton model of Hu, Lin, Abel & Allaire with its holonomic
//!   contact constraints eliminated for five contact cases (fixed and sliding feet).
//! * [`integrate`]: fixed-size, allocation-free ODE integrators with event location.
//! * [`schedule`]: joint-moment inputs (tables, Fourier series, per-phase histories,
//!   perturbations).
//! * [`simulate`]: the hybrid step simulation (phases, events, transitions, trajectories).
//!
//! Units are SI throughout (m, kg, s, N, N·m) and angles are radians.

pub mod error;
pub mod filter;
pub mod hu;
pub mod integrate;
pub mod math;
pub mod onyshko_winter;
pub mod scenario;
pub mod schedule;
pub mod simulate;

pub use error::{GaitError, Result};
