//! Shared machinery of the fixed-step methods ([`Euler`](super::Euler), [`Rk4`](super::Rk4)):
//! the time grid, the step itself and cubic Hermite dense output.
//!
//! Dense output on `[t0, t1]`, `h = t1 − t0`, `θ = (t − t0)/h`: the cubic Hermite interpolant
//! of `y0, y1, f0, f1` (Hairer–Nørsett–Wanner §II.6):
//!
//! ```text
//! u(θ) = (1−θ) y0 + θ y1 + θ(θ−1) [ (1−2θ)(y1 − y0) + (θ−1) h f0 + θ h f1 ]
//! ```
//!
//! Its interpolation error is O(h⁴), so it is consistent with RK4 (global error O(h⁴)) and
//! more than enough for Euler. `f1 = f(t1, y1)` is also the first stage of the next step, so
//! the interpolant costs no extra evaluation.

use super::integrator::{all_finite, check_in_step, check_t_max, initial_derivative, not_ready};
use super::tableau::{weighted_sum, ExplicitTableau};
use super::{OdeSystem, Stats, StepOutcome};
use crate::math::Vector;
use crate::{GaitError, Result};

/// End values of the last accepted step.
#[derive(Debug, Clone, Copy)]
struct HermiteStep<const N: usize> {
    t0: f64,
    t1: f64,
    y0: Vector<N>,
    y1: Vector<N>,
    f0: Vector<N>,
    f1: Vector<N>,
}

impl<const N: usize> HermiteStep<N> {
    fn eval(&self, t: f64) -> Vector<N> {
        if t == self.t0 {
            return self.y0;
        }
        if t == self.t1 {
            return self.y1;
        }
        let h = self.t1 - self.t0;
        let th = (t - self.t0) / h;
        let dy = self.y1 - self.y0;
        // (1−2θ)(y1 − y0) + (θ−1) h f0 + θ h f1
        let mut bracket = dy * (1.0 - 2.0 * th);
        bracket.axpy((th - 1.0) * h, &self.f0, 1.0);
        bracket.axpy(th * h, &self.f1, 1.0);
        let mut u = self.y0 + dy * th;
        u.axpy(th * (th - 1.0), &bracket, 1.0);
        u
    }
}

/// State of a fixed-step integrator. Times are `t_grid0 + n h`, not sums of `h`, so the grid
/// does not drift.
#[derive(Debug, Clone)]
pub(crate) struct FixedStep<const N: usize> {
    h: f64,
    t_grid0: f64,
    n: u64,
    t: f64,
    y: Vector<N>,
    /// f(t, y), the first stage of the next step.
    f: Vector<N>,
    ready: bool,
    /// The last accepted step, if `has_last` (a plain field written in place: an
    /// `Option` of the whole step would be rebuilt and copied, ≈ 460 bytes, every step).
    last: HermiteStep<N>,
    has_last: bool,
    stats: Stats,
}

impl<const N: usize> FixedStep<N> {
    /// `h` must be positive and finite.
    pub(crate) fn new(h: f64) -> Result<Self> {
        if !(h.is_finite() && h > 0.0) {
            return Err(GaitError::invalid_argument(
                "h",
                format!("step size must be positive and finite, got {h}"),
            ));
        }
        Ok(Self {
            h,
            t_grid0: 0.0,
            n: 0,
            t: 0.0,
            y: Vector::zeros(),
            f: Vector::zeros(),
            ready: false,
            last: HermiteStep {
                t0: 0.0,
                t1: 0.0,
                y0: Vector::zeros(),
                y1: Vector::zeros(),
                f0: Vector::zeros(),
                f1: Vector::zeros(),
            },
            has_last: false,
            stats: Stats::default(),
        })
    }

    pub(crate) fn h(&self) -> f64 {
        self.h
    }

    pub(crate) fn init<S: OdeSystem<N> + ?Sized>(
        &mut self,
        sys: &mut S,
        t0: f64,
        y0: &Vector<N>,
    ) -> Result<()> {
        self.ready = false;
        self.has_last = false;
        let f0 = initial_derivative(sys, t0, y0, &mut self.stats)?;
        self.t_grid0 = t0;
        self.n = 0;
        self.t = t0;
        self.y = *y0;
        self.f = f0;
        self.ready = true;
        Ok(())
    }

    /// One step of the explicit method `tab`; `k[0] = f(t, y)` is reused from the last step.
    pub(crate) fn step<Sys: OdeSystem<N> + ?Sized, const S: usize>(
        &mut self,
        tab: &ExplicitTableau<S>,
        sys: &mut Sys,
        t_max: f64,
    ) -> Result<StepOutcome> {
        if !self.ready {
            return Err(not_ready("step"));
        }
        check_t_max(self.t, t_max)?;
        // Land on t_max exactly when it is within a step (plus rounding); otherwise on the grid.
        let t_grid = self.t_grid0 + (self.n + 1) as f64 * self.h;
        let (t_new, on_grid) = if t_grid >= t_max - 1e-9 * self.h {
            (t_max, false)
        } else {
            (t_grid, true)
        };
        let h = t_new - self.t;
        if h <= 0.0 {
            return Err(GaitError::invalid_argument(
                "h",
                format!("step {} is below the resolution of t = {}", self.h, self.t),
            ));
        }

        let mut k = [Vector::<N>::zeros(); S];
        k[0] = self.f;
        for i in 1..S {
            tab.eval_stage(i, sys, self.t, &self.y, h, &mut k)?;
        }
        self.stats.n_rhs += (S - 1) as u64;
        let y_new = weighted_sum(&self.y, h, &tab.b, &k);
        if !all_finite(&y_new) {
            self.stats.n_rejected += 1;
            return Ok(StepOutcome::NonFinite { t: self.t, h });
        }
        let mut f_new = Vector::zeros();
        sys.rhs(t_new, &y_new, &mut f_new)?;
        self.stats.n_rhs += 1;
        if !all_finite(&f_new) {
            self.stats.n_rejected += 1;
            return Ok(StepOutcome::NonFinite { t: self.t, h });
        }

        let t_old = self.t;
        let last = &mut self.last;
        (last.t0, last.t1) = (t_old, t_new);
        last.y0 = self.y;
        last.y1 = y_new;
        last.f0 = self.f;
        last.f1 = f_new;
        self.has_last = true;
        if on_grid {
            self.n += 1;
        } else {
            // Stopped at t_max off the grid: the grid restarts there.
            self.t_grid0 = t_new;
            self.n = 0;
        }
        self.t = t_new;
        self.y = y_new;
        self.f = f_new;
        self.stats.n_accepted += 1;
        Ok(StepOutcome::Accepted { t_old, t_new })
    }

    pub(crate) fn t(&self) -> f64 {
        self.t
    }

    pub(crate) fn y(&self) -> &Vector<N> {
        &self.y
    }

    pub(crate) fn stats(&self) -> Stats {
        self.stats
    }

    pub(crate) fn last_step(&self) -> Option<(f64, f64)> {
        self.has_last.then_some((self.last.t0, self.last.t1))
    }

    pub(crate) fn interpolate(&self, t: f64) -> Result<Vector<N>> {
        if !self.has_last {
            return Err(not_ready("interpolate"));
        }
        let s = &self.last;
        // The ends first: the event checks ask for them at every step.
        if t == s.t1 {
            return Ok(s.y1);
        }
        if t == s.t0 {
            return Ok(s.y0);
        }
        check_in_step(t, s.t0, s.t1)?;
        Ok(s.eval(t))
    }
}

/// The constructor, [`DenseOutput`](super::DenseOutput) and [`Integrator`](super::Integrator)
/// of a fixed-step method `$name` (a struct with one field `core: FixedStep<N>`) stepping with
/// `$tableau`: everything delegates to [`FixedStep`], so Euler and RK4 differ only in their
/// tableau.
macro_rules! fixed_step_method {
    ($name:ident, $tableau:expr, $what:literal) => {
        impl<const N: usize> $name<N> {
            #[doc = concat!($what, " with step `h` (s).")]
            ///
            /// # Errors
            /// `InvalidArgument` unless `h` is positive and finite.
            pub fn new(h: f64) -> $crate::Result<Self> {
                Ok(Self {
                    core: $crate::integrate::fixed_step::FixedStep::new(h)?,
                })
            }

            /// The step size (s).
            #[must_use]
            pub fn h(&self) -> f64 {
                self.core.h()
            }
        }

        impl<const N: usize> $crate::integrate::DenseOutput<N> for $name<N> {
            fn last_step(&self) -> Option<(f64, f64)> {
                self.core.last_step()
            }

            fn interpolate(&self, t: f64) -> $crate::Result<$crate::math::Vector<N>> {
                self.core.interpolate(t)
            }
        }

        impl<const N: usize> $crate::integrate::Integrator<N> for $name<N> {
            fn init<S: $crate::integrate::OdeSystem<N> + ?Sized>(
                &mut self,
                sys: &mut S,
                t0: f64,
                y0: &$crate::math::Vector<N>,
            ) -> $crate::Result<()> {
                self.core.init(sys, t0, y0)
            }

            fn step<S: $crate::integrate::OdeSystem<N> + ?Sized>(
                &mut self,
                sys: &mut S,
                t_max: f64,
            ) -> $crate::Result<$crate::integrate::StepOutcome> {
                self.core.step(&$tableau, sys, t_max)
            }

            fn t(&self) -> f64 {
                self.core.t()
            }

            fn y(&self) -> &$crate::math::Vector<N> {
                self.core.y()
            }

            fn stats(&self) -> $crate::integrate::Stats {
                self.core.stats()
            }
        }
    };
}
pub(crate) use fixed_step_method;

#[cfg(test)]
mod tests {
    use super::*;

    /// The Hermite cubic reproduces cubics exactly: y = t³ − 2t, f = 3t² − 2 on [0.3, 0.8].
    /// Tolerance 1e-15: a few roundings of O(1) numbers.
    #[test]
    fn hermite_is_exact_on_cubics() {
        let y = |t: f64| Vector::<1>::new(t * t * t - 2.0 * t);
        let f = |t: f64| Vector::<1>::new(3.0 * t * t - 2.0);
        let s = HermiteStep {
            t0: 0.3,
            t1: 0.8,
            y0: y(0.3),
            y1: y(0.8),
            f0: f(0.3),
            f1: f(0.8),
        };
        for i in 0..=10 {
            let t = 0.3 + 0.05 * f64::from(i);
            assert!((s.eval(t)[0] - y(t)[0]).abs() < 1e-15, "t = {t}");
        }
    }

    #[test]
    fn rejects_bad_step_size() {
        for h in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                FixedStep::<1>::new(h),
                Err(GaitError::InvalidArgument { .. })
            ));
        }
    }
}
