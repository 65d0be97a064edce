//! Explicit (forward) Euler with a fixed step.
//!
//! Onyshko & Winter (1980), eq. (6), integrate the equations of motion this way:
//!
//! ```text
//! y_{n+1} = y_n + h f(t_n, y_n)          global error O(h)
//! ```
//!
//! Kept to reproduce the paper; prefer [`Rk4`](super::Rk4) or [`Dopri5`](super::Dopri5)
//! otherwise.

use super::fixed_step::FixedStep;
use super::tableau::ExplicitTableau;

/// The one-stage tableau of forward Euler: `c = [0]`, `b = [1]`.
pub const EULER_TABLEAU: ExplicitTableau<1> = ExplicitTableau {
    a: [[0.0]],
    b: [1.0],
    c: [0.0],
};

/// Forward Euler, `y ← y + h f(t, y)` (Onyshko & Winter 1980, eq. (6)), with a fixed step `h`
/// and cubic Hermite dense output on the last step.
///
/// Each step costs one evaluation of f: f at the new point serves both the interpolant and
/// the next step.
///
/// ```
/// use gait_core::integrate::{Euler, Integrator, StepOutcome};
/// use gait_core::math::Vector;
///
/// // y' = −y, y(0) = 1.
/// let mut sys = |_t: f64, y: &Vector<1>, dydt: &mut Vector<1>| {
///     *dydt = -*y;
///     Ok(())
/// };
/// let mut euler = Euler::new(0.1)?;
/// euler.init(&mut sys, 0.0, &Vector::<1>::new(1.0))?;
/// let outcome = euler.step(&mut sys, 1.0)?;
/// assert_eq!(outcome, StepOutcome::Accepted { t_old: 0.0, t_new: 0.1 });
/// assert!((euler.y()[0] - 0.9).abs() < 1e-15);
/// # Ok::<(), gait_core::GaitError>(())
/// ```
#[derive(Debug, Clone)]
pub struct Euler<const N: usize> {
    core: FixedStep<N>,
}

super::fixed_step::fixed_step_method!(Euler, EULER_TABLEAU, "Forward Euler");
