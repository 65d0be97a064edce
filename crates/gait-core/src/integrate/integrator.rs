//! The stepping interface shared by [`Euler`](super::Euler), [`Rk4`](super::Rk4) and
//! [`Dopri5`](super::Dopri5).
//!
//! An integrator owns the current state `(t, y)` and the data of its last accepted step.
//! The caller drives it one step at a time, which is what a hybrid simulator needs:
//!
//! ```text
//! init(t0, y0) ─► step(t_max) ─► Accepted { t_old, t_new } ─► locate events on [t_old, t_new]
//!      ▲                                                          │ terminal event at t_e
//!      └────────────── init(t_e, reset(y_e)) ◄────────────────────┘
//! ```
//!
//! Integration runs forward in time only (`t_max > t`).

use serde::{Deserialize, Serialize};

use super::OdeSystem;
use crate::math::Vector;
use crate::Result;

/// What one call to [`Integrator::step`] did.
///
/// Numerical give-ups are outcomes, not errors and not panics: the state stays at the last
/// accepted point `(t, y)`, so the caller can report it or restart with other options.
/// Errors from [`OdeSystem::rhs`] are returned as `Err` instead.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum StepOutcome {
    /// The step `[t_old, t_new]` was accepted; the state is now at `t_new` and the dense
    /// output covers the step.
    Accepted {
        /// Start of the step (s).
        t_old: f64,
        /// End of the step (s); equals `t_max` exactly when the step was shortened to reach it.
        t_new: f64,
    },
    /// The step size the error control asks for fell below the minimum
    /// (`max(h_min, 10 ε |t|)`, Hairer's `dopri5.f` test). Typical of a blow-up or a
    /// discontinuity that no event handles.
    StepSizeTooSmall {
        /// Time of the last accepted point (s).
        t: f64,
        /// The rejected step size (s).
        h: f64,
    },
    /// The trial step produced a NaN or infinite state or derivative (fixed-step methods), or
    /// the step size shrank below the minimum while trial steps kept producing them
    /// ([`Dopri5`](super::Dopri5)).
    NonFinite {
        /// Time of the last accepted point (s).
        t: f64,
        /// The failing step size (s).
        h: f64,
    },
    /// The step count since the last `init` reached the integrator's `max_steps`.
    MaxStepsReached {
        /// Time of the last accepted point (s).
        t: f64,
    },
}

/// Work counters, accumulated over every `init` of the integrator.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Stats {
    /// Calls of [`OdeSystem::rhs`].
    pub n_rhs: u64,
    /// Accepted steps.
    pub n_accepted: u64,
    /// Rejected trial steps (error too large or non-finite).
    pub n_rejected: u64,
}

/// Continuous output on the last accepted step.
pub trait DenseOutput<const N: usize> {
    /// The last accepted step `(t_old, t_new)`, or `None` before the first step after `init`.
    fn last_step(&self) -> Option<(f64, f64)>;

    /// The interpolant at `t ∈ [t_old, t_new]` of the last accepted step. It returns the stored
    /// end values exactly at `t_old` and `t_new`.
    ///
    /// # Errors
    /// [`GaitError::InvalidArgument`](crate::GaitError::InvalidArgument) when there is no step
    /// yet or `t` lies outside the step.
    fn interpolate(&self, t: f64) -> Result<Vector<N>>;
}

/// A one-step integrator for y' = f(t, y) with state size `N`. No step allocates.
pub trait Integrator<const N: usize>: DenseOutput<N> {
    /// Sets the state to `(t0, y0)` and evaluates f(t0, y0). Call it again to restart after a
    /// discontinuity (a phase change or an impact); it forgets the last step.
    ///
    /// # Errors
    /// `InvalidArgument` if `t0`, `y0` or f(t0, y0) is not finite; any error of `sys`.
    fn init<S: OdeSystem<N> + ?Sized>(
        &mut self,
        sys: &mut S,
        t0: f64,
        y0: &Vector<N>,
    ) -> Result<()>;

    /// Takes one accepted step (retrying rejected trials internally) toward `t_max`, never
    /// past it. The step ends exactly at `t_max` when `t_max` is within reach.
    ///
    /// # Errors
    /// `InvalidArgument` before `init` or if `t_max` is not after [`t`](Integrator::t); any
    /// error of `sys` (the state then stays at the last accepted point).
    fn step<S: OdeSystem<N> + ?Sized>(&mut self, sys: &mut S, t_max: f64) -> Result<StepOutcome>;

    /// Current time (s).
    fn t(&self) -> f64;

    /// Current state (size `N`).
    fn y(&self) -> &Vector<N>;

    /// f at the current point, `f(t(), y())`, which every method here keeps as the first
    /// stage of its next step.
    fn derivative(&self) -> &Vector<N>;

    /// Work counters.
    fn stats(&self) -> Stats;

    /// Whether [`integrate_to`](super::integrate_to) should end steps at the system's
    /// breakpoints ([`OdeSystem::breakpoint_after`]). `false` (the default) for the
    /// fixed-step methods, whose grid is the method; adaptive methods say `true`.
    fn stops_at_breakpoints(&self) -> bool {
        false
    }
}

/// `true` if every component is finite.
#[inline]
pub(crate) fn all_finite<const N: usize>(v: &Vector<N>) -> bool {
    // Without early exit: vector compares instead of a branch per component.
    v.iter().fold(true, |finite, x| finite & x.is_finite())
}

/// Checks that `t` lies in `[t0, t1]`, allowing a few ulps.
pub(crate) fn check_in_step(t: f64, t0: f64, t1: f64) -> Result<()> {
    let slack = 8.0 * f64::EPSILON * t0.abs().max(t1.abs());
    if t >= t0 - slack && t <= t1 + slack {
        Ok(())
    } else {
        Err(crate::GaitError::invalid_argument(
            "t",
            format!("{t} is outside the last step [{t0}, {t1}]"),
        ))
    }
}

/// The error for using an integrator before `init` or before its first step.
pub(crate) fn not_ready(what: &str) -> crate::GaitError {
    crate::GaitError::invalid_argument("integrator", format!("{what}: call `init` first"))
}

/// Validates `t_max` against the current time.
#[inline]
pub(crate) fn check_t_max(t: f64, t_max: f64) -> Result<()> {
    #[cold]
    fn not_after(t: f64, t_max: f64) -> crate::GaitError {
        crate::GaitError::invalid_argument(
            "t_max",
            format!("must be after the current time {t} (integration runs forward), got {t_max}"),
        )
    }
    if t_max > t {
        Ok(())
    } else {
        Err(not_after(t, t_max))
    }
}

/// Validates an initial point.
pub(crate) fn check_initial<const N: usize>(t0: f64, y0: &Vector<N>) -> Result<()> {
    if !t0.is_finite() {
        return Err(crate::GaitError::invalid_argument("t0", "must be finite"));
    }
    if !all_finite(y0) {
        return Err(crate::GaitError::invalid_argument(
            "y0",
            format!("must be finite, got {:?}", y0.as_slice()),
        ));
    }
    Ok(())
}

/// Validates an initial point and evaluates f(t0, y0), counting the evaluation: the shared
/// start of every integrator's `init`.
pub(crate) fn initial_derivative<S: super::OdeSystem<N> + ?Sized, const N: usize>(
    sys: &mut S,
    t0: f64,
    y0: &Vector<N>,
    stats: &mut Stats,
) -> Result<Vector<N>> {
    check_initial(t0, y0)?;
    let mut f0 = Vector::zeros();
    sys.rhs(t0, y0, &mut f0)?;
    stats.n_rhs += 1;
    if !all_finite(&f0) {
        return Err(crate::GaitError::invalid_argument(
            "y0",
            format!("f(t0, y0) is not finite at t0 = {t0}"),
        ));
    }
    Ok(f0)
}
