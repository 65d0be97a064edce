//! A driver that integrates one smooth piece of a hybrid trajectory: from `(t0, y0)` to
//! `t_end` or to the first terminal event, whichever comes first.
//!
//! ```text
//! init(t0, y0) → loop { step(t_end) → Accepted? → all g at t_new → locate crossings … → observe } → Finish
//! ```
//!
//! A hybrid simulation calls it once per phase: apply the reset map (impact, new contact set)
//! to `Finish::y` at `Finish::t`, pick the next phase's events, and call it again. It follows
//! the loop of diffsol's `examples/bouncing-ball`.

use super::events::{locate_in_step, values_at, Event, EventFunction, EventHit};
#[cfg(doc)]
use super::locate_event;
use super::root::RootOptions;
use super::{Integrator, OdeSystem, StepOutcome};
use crate::math::Vector;
use crate::{GaitError, Result};

/// Events whose values [`integrate_to`] keeps on the stack; it allocates one buffer per call
/// for more.
const INLINE_EVENTS: usize = 16;

/// Why [`integrate_to`] returned.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stop<const N: usize> {
    /// `t_end` was reached.
    EndTime,
    /// A terminal event; the integrator's own state is past it, so restart at the event.
    Event(EventHit<N>),
    /// The integrator gave up (step size underflow, non-finite state, step cap); the
    /// [`Finish`] state is its last accepted point.
    GaveUp(StepOutcome),
}

/// Where [`integrate_to`] stopped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Finish<const N: usize> {
    /// Final time (s).
    pub t: f64,
    /// Final state (size `N`).
    pub y: Vector<N>,
    /// Why it stopped.
    pub stop: Stop<N>,
}

/// What [`integrate_to`] shows its observer, in time order.
#[derive(Debug)]
pub enum Progress<'a, I, const N: usize> {
    /// An event, terminal or not.
    Event(&'a EventHit<N>),
    /// An accepted step, sent after its events. The dense output of `solver` is valid on
    /// `[t_old, t_new]`; `t_new` is the terminal event's time when one cut the step.
    Step {
        /// The integrator, for [`DenseOutput::interpolate`](super::DenseOutput::interpolate).
        solver: &'a I,
        /// Start of the step (s).
        t_old: f64,
        /// End of the valid part of the step (s).
        t_new: f64,
    },
}

/// Integrates from `(t0, y0)` until `t_end` or the first terminal event, reporting every step
/// and event to `observe`. It calls `integ.init` and resets the events' remembered values,
/// so it is safe to call again right after a reset map, even at the same time.
///
/// At every step's end it asks for all the event values at once
/// ([`EventFunction::values`]), compares their signs with those at the step's start (the
/// previous step's end) and locates only the events that cross, as [`locate_event`] does.
/// Nothing is allocated for up to 16 events.
///
/// ```
/// use gait_core::integrate::{integrate_to, Direction, Dopri5, Dopri5Options, Event, OdeSystem,
///     Progress, RootOptions, Stop};
/// use gait_core::math::Vector;
///
/// struct Ball;
/// impl OdeSystem<2> for Ball {
///     fn rhs(&mut self, _t: f64, y: &Vector<2>, dydt: &mut Vector<2>) -> gait_core::Result<()> {
///         *dydt = Vector::<2>::new(y[1], -9.81);
///         Ok(())
///     }
/// }
/// let height = |_t: f64, y: &Vector<2>, _: &mut Ball| Ok(y[0]);
/// let mut events = [Event::terminal(height, Direction::Falling)];
/// let mut solver = Dopri5::new(Dopri5Options::default())?;
/// let (mut t, mut y, mut bounces) = (0.0, Vector::<2>::new(1.0, 0.0), 0);
/// while t < 2.0 {
///     let end = integrate_to(&mut solver, &mut Ball, t, &y, 2.0, &mut events,
///                            &RootOptions::default(), |_p: Progress<'_, _, 2>| {})?;
///     (t, y) = (end.t, end.y);
///     match end.stop {
///         Stop::Event(_) => { y[1] = -0.8 * y[1]; bounces += 1; } // impact reset
///         Stop::EndTime => {}
///         Stop::GaveUp(outcome) => panic!("{outcome:?}"),
///     }
/// }
/// // Impacts at 0.4515 s = sqrt(2/9.81), then after flights of 2·0.8ᵏ·0.4515 s: 1.174, 1.752, 2.214 s.
/// assert_eq!(bounces, 3);
/// # Ok::<(), gait_core::GaitError>(())
/// ```
///
/// # Errors
/// `InvalidArgument` for `t_end ≤ t0`, bad options or initial values; any error of the
/// system, the event functions or the root finder.
#[allow(clippy::too_many_arguments)]
pub fn integrate_to<I, S, G, C, const N: usize>(
    integ: &mut I,
    sys: &mut S,
    t0: f64,
    y0: &Vector<N>,
    t_end: f64,
    events: &mut [Event<G, N>],
    opts: &RootOptions,
    mut observe: C,
) -> Result<Finish<N>>
where
    I: Integrator<N>,
    S: OdeSystem<N> + ?Sized,
    G: EventFunction<S, N>,
    C: FnMut(Progress<'_, I, N>),
{
    opts.validate()?;
    if t_end <= t0 || t_end.is_nan() {
        return Err(GaitError::invalid_argument(
            "t_end",
            format!("must be after t0 = {t0}, got {t_end}"),
        ));
    }
    integ.init(sys, t0, y0)?;
    sys.accepted(t0, integ.y(), integ.derivative());
    for event in events.iter_mut() {
        event.reset();
    }
    // g of every event at the start of the current step, at its end, and at a non-terminal
    // hit inside it, each from one `EventFunction::values` call; the end values become the
    // next step's start values. On the stack for up to `INLINE_EVENTS` events.
    let n = events.len();
    let mut inline = [0.0; 3 * INLINE_EVENTS];
    let mut heap = Vec::new();
    let buffer: &mut [f64] = if n <= INLINE_EVENTS {
        &mut inline[..3 * n]
    } else {
        heap.resize(3 * n, 0.0);
        &mut heap
    };
    let (mut g_old, rest) = buffer.split_at_mut(n);
    let (mut g_new, g_hit) = rest.split_at_mut(n);
    if !events.is_empty() {
        values_at(events, t0, y0, sys, g_old)?;
    }
    loop {
        let t_stop = if integ.stops_at_breakpoints() {
            t_end.min(sys.breakpoint_after(integ.t()))
        } else {
            t_end
        };
        let outcome = integ.step(sys, t_stop)?;
        let StepOutcome::Accepted { t_old, t_new } = outcome else {
            return Ok(Finish {
                t: integ.t(),
                y: *integ.y(),
                stop: Stop::GaveUp(outcome),
            });
        };
        sys.accepted(integ.t(), integ.y(), integ.derivative());
        if !events.is_empty() {
            // The step's end is the integrator's state (`t_new == integ.t()`).
            values_at(events, t_new, integ.y(), sys, g_new)?;
            // Every hit is strictly after `t_from` (the root finder stays inside the
            // bracket), so this loop ends.
            let mut t_from = t_old;
            let mut from_hit = false;
            loop {
                let g_from = if from_hit { &*g_hit } else { &*g_old };
                let Some(hit) =
                    locate_in_step(events, sys, &*integ, (t_from, g_from), (t_new, g_new), opts)?
                else {
                    break;
                };
                observe(Progress::Event(&hit));
                if hit.terminal {
                    observe(Progress::Step {
                        solver: &*integ,
                        t_old,
                        t_new: hit.t,
                    });
                    return Ok(Finish {
                        t: hit.t,
                        y: hit.y,
                        stop: Stop::Event(hit),
                    });
                }
                // Look on from the non-terminal event, with g there.
                values_at(events, hit.t, &hit.y, sys, g_hit)?;
                (t_from, from_hit) = (hit.t, true);
            }
            std::mem::swap(&mut g_old, &mut g_new);
        }
        observe(Progress::Step {
            solver: &*integ,
            t_old,
            t_new,
        });
        if t_new >= t_end {
            return Ok(Finish {
                t: t_new,
                y: *integ.y(),
                stop: Stop::EndTime,
            });
        }
    }
}
