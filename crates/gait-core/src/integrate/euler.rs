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
use super::{DenseOutput, Integrator, OdeSystem, Stats, StepOutcome};
use crate::math::Vector;
use crate::Result;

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

impl<const N: usize> Euler<N> {
    /// Forward Euler with step `h` (s).
    ///
    /// # Errors
    /// `InvalidArgument` unless `h` is positive and finite.
    pub fn new(h: f64) -> Result<Self> {
        Ok(Self {
            core: FixedStep::new(h)?,
        })
    }

    /// The step size (s).
    #[must_use]
    pub fn h(&self) -> f64 {
        self.core.h()
    }
}

impl<const N: usize> DenseOutput<N> for Euler<N> {
    fn last_step(&self) -> Option<(f64, f64)> {
        self.core.last_step()
    }

    fn interpolate(&self, t: f64) -> Result<Vector<N>> {
        self.core.interpolate(t)
    }
}

impl<const N: usize> Integrator<N> for Euler<N> {
    fn init<S: OdeSystem<N> + ?Sized>(
        &mut self,
        sys: &mut S,
        t0: f64,
        y0: &Vector<N>,
    ) -> Result<()> {
        self.core.init(sys, t0, y0)
    }

    fn step<S: OdeSystem<N> + ?Sized>(&mut self, sys: &mut S, t_max: f64) -> Result<StepOutcome> {
        self.core.step(&EULER_TABLEAU, sys, t_max)
    }

    fn t(&self) -> f64 {
        self.core.t()
    }

    fn y(&self) -> &Vector<N> {
        self.core.y()
    }

    fn stats(&self) -> Stats {
        self.core.stats()
    }
}
