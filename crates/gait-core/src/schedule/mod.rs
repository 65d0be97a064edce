//! Joint-moment inputs for the hybrid simulator: the six moments
//! `M_ra, M_rk, M_rh, M_lh, M_lk, M_la` (N·m, [`Moments`](crate::onyshko_winter::Moments)
//! order) as a function of time (s) and walking phase.
//!
//! | type | what it holds |
//! |---|---|
//! | [`MomentSchedule`] | the schedule tree: constant, Fourier series, table, per phase, perturbed |
//! | [`FourierJoint`] | one joint's Fourier coefficients `a0, a_k, b_k` (N·m) |
//! | [`MomentTable`] | a tabulated history (s or % of a step), linear or natural cubic spline |
//! | [`Perturbation`], [`Window`] | "left ankle moment +20 % in Phase 1" and the like |
//!
//! Evaluation, [`MomentSchedule::at`], is the simulator's hot path: it neither allocates nor
//! panics. Everything that could make it fail is checked when a schedule is built
//! ([`MomentSchedule::validate`], the constructors, and deserialization, which validates).
//!
//! ```
//! use gait_core::onyshko_winter::Phase;
//! use gait_core::schedule::{MomentSchedule, Perturbation};
//!
//! let base = MomentSchedule::Constant { moments: [-10.0, 5.0, -2.0, 2.0, -5.0, -50.0] };
//! let s = base.perturbed(vec!["left_ankle:phase1:+20%".parse::<Perturbation>()?])?;
//! assert_eq!(s.at(0.05, Phase::DoubleSupport, 0.0)[5], -60.0); // M_la × 1.2
//! assert_eq!(s.at(0.30, Phase::HeelPivot, 0.2)[5], -50.0); // outside Phase 1
//! # Ok::<(), gait_core::GaitError>(())
//! ```
//!
//! # CSV format
//!
//! ```text
//! t_s,M_ra_Nm,M_rk_Nm,M_rh_Nm,M_lh_Nm,M_lk_Nm,M_la_Nm
//! 0.00,-5.1,12.0,-30.2,10.0,-3.0,-80.5
//! 0.01,-6.0,11.5,-29.0,9.8,-3.1,-78.0
//! ```
//!
//! * One time column: `t` (seconds) **or** `percent` (percent of a nominal step of
//!   `step_time` s, which the caller supplies), plus the six moment columns `M_ra, M_rk, M_rh,
//!   M_lh, M_lk, M_la` (N·m). Column order is free; names are matched case-insensitively.
//! * A header may carry a unit as a suffix `_unit`, in parentheses `(unit)` or in brackets
//!   `[unit]`: `M_ra_Nm`, `M_ra (N·m)`, `M_ra [N m]`, `t_s`, `t (s)`, `percent_%`,
//!   `percent (%)`. Accepted units: `N·m`, `Nm`, `N m`, `N*m` (also `N.m`, `N⋅m`) for moments,
//!   `s` for `t`, `%` for `percent`. Any other unit (`kN·m`, `ms`, …) is an error.
//! * Other columns are **ignored**, unless their name is a known column name followed by
//!   `_`, `(` or `[` (then the rest is read as a unit and must be valid). A known column
//!   given twice (`M_ra` and `M_ra_Nm`) is an error.
//! * Cells are trimmed; every cell of the known columns must be a finite number; times must
//!   strictly increase; at least 2 rows (linear) or 4 (cubic spline).
//!
//! Every error is a [`GaitError::Parse`](crate::GaitError::Parse) that names the file, the 1-based line (header =
//! line 1) and the column, e.g. `walk.csv:5:M_lk: not a number: "abc"`.

mod csv_io;
mod fourier;
mod moment_schedule;
mod perturbation;
mod table;

#[cfg(test)]
mod tests;

pub use fourier::FourierJoint;
pub use moment_schedule::MomentSchedule;
pub use perturbation::{joint_index, Perturbation, Window};
pub use table::{Interpolation, MomentTable, TablePiece, TimeBase};
