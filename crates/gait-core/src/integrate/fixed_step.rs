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

/// One point of the solution: the time, the state and f there.
#[derive(Debug, Clone, Copy)]
struct Node<const N: usize> {
    t: f64,
    y: Vector<N>,
    f: Vector<N>,
}

impl<const N: usize> Node<N> {
    fn zeros() -> Self {
        Self {
            t: 0.0,
            y: Vector::zeros(),
            f: Vector::zeros(),
        }
    }
}

/// The cubic Hermite interpolant of the step from `a` to `b` at `t` (module docs).
fn hermite<const N: usize>(a: &Node<N>, b: &Node<N>, t: f64) -> Vector<N> {
    let h = b.t - a.t;
    let th = (t - a.t) / h;
    let dy = b.y - a.y;
    // (1−2θ)(y1 − y0) + (θ−1) h f0 + θ h f1
    let mut bracket = dy * (1.0 - 2.0 * th);
    bracket.axpy((th - 1.0) * h, &a.f, 1.0);
    bracket.axpy(th * h, &b.f, 1.0);
    let mut u = a.y + dy * th;
    u.axpy(th * (th - 1.0), &bracket, 1.0);
    u
}

/// State of a fixed-step integrator. Times are `t_grid0 + n h`, not sums of `h`, so the grid
/// does not drift.
///
/// Three nodes take turns: the current point, the start of the last accepted step (for the
/// dense output) and the one the next step is written into. A step is accepted by turning
/// the indices, so no state is copied (moving the 14-state's y and f between fields cost
/// ≈ 150 instructions per step).
#[derive(Debug, Clone)]
pub(crate) struct FixedStep<const N: usize> {
    h: f64,
    t_grid0: f64,
    n: u64,
    nodes: [Node<N>; 3],
    /// `nodes[current]`: the current point.
    current: usize,
    /// `nodes[previous]`: the start of the last accepted step, if `has_last`.
    previous: usize,
    ready: bool,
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
            nodes: [Node::zeros(); 3],
            current: 0,
            previous: 1,
            ready: false,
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
        self.nodes[self.current] = Node {
            t: t0,
            y: *y0,
            f: f0,
        };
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
        let here = &self.nodes[self.current];
        let t_old = here.t;
        check_t_max(t_old, t_max)?;
        // Land on t_max exactly when it is within a step (plus rounding); otherwise on the grid.
        let t_grid = self.t_grid0 + (self.n + 1) as f64 * self.h;
        let (t_new, on_grid) = if t_grid >= t_max - 1e-9 * self.h {
            (t_max, false)
        } else {
            (t_grid, true)
        };
        let h = t_new - t_old;
        if h <= 0.0 {
            return Err(GaitError::invalid_argument(
                "h",
                format!("step {} is below the resolution of t = {t_old}", self.h),
            ));
        }

        let mut k = [Vector::<N>::zeros(); S];
        k[0] = here.f;
        for i in 1..S {
            tab.eval_stage(i, sys, t_old, &here.y, h, &mut k)?;
        }
        self.stats.n_rhs += (S - 1) as u64;
        let y_new = weighted_sum(&here.y, h, &tab.b, &k);
        let next = 3 - self.current - self.previous;
        let new = &mut self.nodes[next];
        (new.t, new.y) = (t_new, y_new);
        if !all_finite(&new.y) {
            self.stats.n_rejected += 1;
            return Ok(StepOutcome::NonFinite { t: t_old, h });
        }
        sys.rhs(t_new, &new.y, &mut new.f)?;
        self.stats.n_rhs += 1;
        if !all_finite(&new.f) {
            self.stats.n_rejected += 1;
            return Ok(StepOutcome::NonFinite { t: t_old, h });
        }

        (self.previous, self.current) = (self.current, next);
        self.has_last = true;
        if on_grid {
            self.n += 1;
        } else {
            // Stopped at t_max off the grid: the grid restarts there.
            self.t_grid0 = t_new;
            self.n = 0;
        }
        self.stats.n_accepted += 1;
        Ok(StepOutcome::Accepted { t_old, t_new })
    }

    pub(crate) fn t(&self) -> f64 {
        self.nodes[self.current].t
    }

    pub(crate) fn y(&self) -> &Vector<N> {
        &self.nodes[self.current].y
    }

    pub(crate) fn derivative(&self) -> &Vector<N> {
        &self.nodes[self.current].f
    }

    pub(crate) fn stats(&self) -> Stats {
        self.stats
    }

    pub(crate) fn last_step(&self) -> Option<(f64, f64)> {
        self.has_last
            .then(|| (self.nodes[self.previous].t, self.nodes[self.current].t))
    }

    pub(crate) fn interpolate(&self, t: f64) -> Result<Vector<N>> {
        if !self.has_last {
            return Err(not_ready("interpolate"));
        }
        let (a, b) = (&self.nodes[self.previous], &self.nodes[self.current]);
        // The ends first: the event checks ask for them at every step.
        if t == b.t {
            return Ok(b.y);
        }
        if t == a.t {
            return Ok(a.y);
        }
        check_in_step(t, a.t, b.t)?;
        Ok(hermite(a, b, t))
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

            fn derivative(&self) -> &$crate::math::Vector<N> {
                self.core.derivative()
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
        let node = |t: f64| Node {
            t,
            y: y(t),
            f: f(t),
        };
        let (a, b) = (node(0.3), node(0.8));
        for i in 0..=10 {
            let t = 0.3 + 0.05 * f64::from(i);
            assert!((hermite(&a, &b, t)[0] - y(t)[0]).abs() < 1e-15, "t = {t}");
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
