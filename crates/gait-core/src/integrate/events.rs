//! Event location: zero crossings of event functions g(t, y) found on the dense output of the
//! last accepted step.
//!
//! After each accepted step `[t_a, t_b]` the signs of g at the two ends are compared (Hairer,
//! Nørsett & Wanner, *Solving ODEs I*, §II.6, "event location"; Shampine & Thompson 2000).
//! A sign change in the wanted [`Direction`] is then located with [`find_root`] on
//! `g(t, u(t))`, where `u` is the integrator's interpolant, and the earliest crossing over all
//! event functions is returned.
//!
//! ```text
//!   g   +  ●─────╮                 sign(g(t_a)) ≠ sign(g(t_b))  ⇒  a crossing in (t_a, t_b]
//!       0 ───────┼──────           located to |Δt| ≤ t_tol; reported at the bracket's far end
//!       −        ╰─────● t_b       so that g(t_e) is already past the crossing
//! ```
//!
//! Restarts: an event whose g is exactly zero at the start of a step (typically right after
//! the restart at that very event) is not armed for that step; its reference sign becomes the
//! first non-zero value that follows. Because event times are reported on the far side of the
//! crossing, restarting at `(t_e, y_e)` does not trigger the same event again.
//!
//! Limits: two crossings of one g within a single step cancel and are not seen; bound the step
//! (`Dopri5Options::h_max`) below the shortest time between crossings. When several events
//! cross within `t_tol` of one another only the earliest (lowest index on ties) is returned.

use super::root::{find_root, RootOptions};
use super::DenseOutput;
use crate::math::Vector;
use crate::{GaitError, Result};
use serde::{Deserialize, Serialize};

/// Which zero crossings of g count as the event.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Direction {
    /// g goes from negative to zero or positive.
    Rising,
    /// g goes from positive to zero or negative.
    Falling,
    /// Either way.
    Either,
}

impl Direction {
    /// `true` if a crossing in direction `crossing` (`Rising` or `Falling`) is wanted.
    #[must_use]
    pub fn accepts(self, crossing: Direction) -> bool {
        self == Direction::Either || self == crossing
    }
}

/// An event function g(t, y) of a system `S` with state size `N`.
///
/// It gets `&mut S` so that it can ask the model for anything it needs at `(t, y)`, such as
/// the accelerations or a ground reaction (Onyshko & Winter 1980 end phase 1 when the vertical
/// reaction at the toe changes sign). Closures `FnMut(f64, &Vector<N>, &mut S) -> Result<f64>`
/// implement it; so does an enum of the events of a phase, for a slice of mixed events.
pub trait EventFunction<S: ?Sized, const N: usize> {
    /// g(t, y); the event is a zero crossing.
    ///
    /// # Errors
    /// Whatever the model reports.
    fn value(&mut self, t: f64, y: &Vector<N>, sys: &mut S) -> Result<f64>;

    /// g of every event of `events` at one `(t, y)`, into `g` (one value per event, same
    /// order). [`integrate_to`](super::integrate_to) calls it once per step end, and
    /// [`value`](Self::value) only inside a step that has a crossing.
    ///
    /// The default asks each event in turn. Override it when the events share work at a
    /// point (one trigonometry look-up for several heights, say): the step-end check is then
    /// one call rather than one per event.
    ///
    /// # Errors
    /// Whatever the model reports.
    fn values(
        events: &mut [Event<Self, N>],
        t: f64,
        y: &Vector<N>,
        sys: &mut S,
        g: &mut [f64],
    ) -> Result<()>
    where
        Self: Sized,
    {
        for (event, g) in events.iter_mut().zip(g) {
            *g = event.g.value(t, y, sys)?;
        }
        Ok(())
    }
}

impl<S: ?Sized, F, const N: usize> EventFunction<S, N> for F
where
    F: FnMut(f64, &Vector<N>, &mut S) -> Result<f64>,
{
    #[inline]
    fn value(&mut self, t: f64, y: &Vector<N>, sys: &mut S) -> Result<f64> {
        self(t, y, sys)
    }
}

/// An event function that never fires (g ≡ 1), to name the type of an empty event list:
/// `&mut [] as &mut [Event<NoEvent, N>]`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct NoEvent;

impl<S: ?Sized, const N: usize> EventFunction<S, N> for NoEvent {
    fn value(&mut self, _t: f64, _y: &Vector<N>, _sys: &mut S) -> Result<f64> {
        Ok(1.0)
    }
}

/// g at one point, remembered so that the step end is not evaluated twice.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Sample<const N: usize> {
    t: f64,
    y: Vector<N>,
    g: f64,
}

/// An event function with its direction and terminal flag.
///
/// For [`locate_event`] it remembers g at the end of the last step it saw, keyed by `(t, y)`;
/// after anything else g depends on changes (say a phase flag inside the system), call
/// [`reset`](Event::reset). [`integrate_to`](super::integrate_to) keeps the values of all
/// its events itself, from one [`EventFunction::values`] call per step.
#[derive(Debug, Clone)]
pub struct Event<G, const N: usize> {
    /// The event function.
    pub g: G,
    /// The crossings that count.
    pub direction: Direction,
    /// Whether the event ends the integration ([`integrate_to`](super::integrate_to) stops).
    pub terminal: bool,
    last: Option<Sample<N>>,
}

impl<G, const N: usize> Event<G, N> {
    /// A non-terminal event: reported, and integration goes on.
    #[must_use]
    pub fn new(g: G, direction: Direction) -> Self {
        Self {
            g,
            direction,
            terminal: false,
            last: None,
        }
    }

    /// A terminal event: integration stops there.
    #[must_use]
    pub fn terminal(g: G, direction: Direction) -> Self {
        Self {
            terminal: true,
            ..Self::new(g, direction)
        }
    }

    /// Forgets the remembered value of g.
    pub fn reset(&mut self) {
        self.last = None;
    }

    /// g(t, y), from the remembered value when `(t, y)` is the same point.
    fn value_at<S: ?Sized>(&mut self, t: f64, y: &Vector<N>, sys: &mut S) -> Result<f64>
    where
        G: EventFunction<S, N>,
    {
        if let Some(s) = &self.last {
            if s.t == t && crate::math::same_values(&s.y, y) {
                return Ok(s.g);
            }
        }
        let g = self.g.value(t, y, sys)?;
        check_finite(g, t)?;
        // In place: rebuilding the `Option` would copy the sample through the stack.
        match &mut self.last {
            Some(s) => (s.t, s.y, s.g) = (t, *y, g),
            None => self.last = Some(Sample { t, y: *y, g }),
        }
        Ok(g)
    }
}

#[inline]
fn check_finite(g: f64, t: f64) -> Result<()> {
    if g.is_finite() {
        Ok(())
    } else {
        Err(not_finite(g, t))
    }
}

/// The error of an event function that returned a non-finite `g` at `t`.
#[cold]
#[inline(never)]
fn not_finite(g: f64, t: f64) -> GaitError {
    GaitError::invalid_argument("event function", format!("returned {g} at t = {t}"))
}

/// [`EventFunction::values`] at `(t, y)`, each value checked to be finite.
pub(crate) fn values_at<S, G, const N: usize>(
    events: &mut [Event<G, N>],
    t: f64,
    y: &Vector<N>,
    sys: &mut S,
    g: &mut [f64],
) -> Result<()>
where
    S: ?Sized,
    G: EventFunction<S, N>,
{
    G::values(events, t, y, sys, g)?;
    // Every step end: one branch-free pass, the error (the first non-finite value) apart.
    if g.iter().fold(true, |finite, v| finite & v.is_finite()) {
        return Ok(());
    }
    g.iter().try_for_each(|&v| check_finite(v, t))
}

/// An event located in a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EventHit<const N: usize> {
    /// Index of the event in the slice passed to [`locate_event`].
    pub index: usize,
    /// Event time (s): the end of the final root bracket past the crossing, within
    /// `RootOptions::t_tol` of the root of g on the interpolant.
    pub t: f64,
    /// The state at `t` from the dense output (size `N`).
    pub y: Vector<N>,
    /// The actual crossing: `Rising` or `Falling`.
    pub crossing: Direction,
    /// The event's terminal flag.
    pub terminal: bool,
}

/// Finds the earliest wanted zero crossing among `events` in `(t_from, t_new]`, where
/// `[t_old, t_new]` is the last accepted step of `dense` and `t_from ∈ [t_old, t_new]`
/// (normally `t_old`; pass the previous hit's `t` to look for further events in the same
/// step after a non-terminal one).
///
/// g is evaluated at `t_new` for every event (and at `t_from` unless it is remembered from
/// the previous step), and about ten more times for each event that crosses.
///
/// ```
/// use gait_core::integrate::{locate_event, Direction, Dopri5, Dopri5Options, Event, Integrator,
///     OdeSystem, RootOptions, StepOutcome};
/// use gait_core::math::Vector;
///
/// // Projectile height y' = v, v' = −g from y = 0 up at 3 m/s: back at y = 0 at t = 2 v / g.
/// struct Projectile;
/// impl OdeSystem<2> for Projectile {
///     fn rhs(&mut self, _t: f64, y: &Vector<2>, dydt: &mut Vector<2>) -> gait_core::Result<()> {
///         *dydt = Vector::<2>::new(y[1], -9.81);
///         Ok(())
///     }
/// }
/// let height = |_t: f64, y: &Vector<2>, _sys: &mut Projectile| Ok(y[0]);
/// let mut events = [Event::terminal(height, Direction::Falling)];
/// let (mut sys, mut solver) = (Projectile, Dopri5::new(Dopri5Options::default())?);
/// solver.init(&mut sys, 0.0, &Vector::<2>::new(0.0, 3.0))?;
/// let hit = loop {
///     let StepOutcome::Accepted { t_old, .. } = solver.step(&mut sys, 10.0)? else { panic!() };
///     if let Some(hit) = locate_event(&mut events, &mut sys, &solver, t_old, &RootOptions::default())? {
///         break hit;
///     }
/// };
/// assert!((hit.t - 2.0 * 3.0 / 9.81).abs() < 1e-12);
/// # Ok::<(), gait_core::GaitError>(())
/// ```
///
/// # Errors
/// `InvalidArgument` if `dense` has no step, `t_from` is outside it, an event value is not
/// finite or the root finder fails; any error of the event functions.
pub fn locate_event<S, G, D, const N: usize>(
    events: &mut [Event<G, N>],
    sys: &mut S,
    dense: &D,
    t_from: f64,
    opts: &RootOptions,
) -> Result<Option<EventHit<N>>>
where
    S: ?Sized,
    G: EventFunction<S, N>,
    D: DenseOutput<N> + ?Sized,
{
    let (t_old, t_new) = dense.last_step().ok_or_else(|| {
        GaitError::invalid_argument("dense", "no accepted step to search for events")
    })?;
    if !(t_from >= t_old && t_from <= t_new) {
        return Err(GaitError::invalid_argument(
            "t_from",
            format!("{t_from} is outside the last step [{t_old}, {t_new}]"),
        ));
    }
    if events.is_empty() || t_from == t_new {
        return Ok(None);
    }
    let y_from = dense.interpolate(t_from)?;
    let y_new = dense.interpolate(t_new)?;

    let mut best: Option<EventHit<N>> = None;
    for (index, event) in events.iter_mut().enumerate() {
        let g_from = event.value_at(t_from, &y_from, sys)?;
        let g_new = event.value_at(t_new, &y_new, sys)?;
        consider_crossing(
            &mut best,
            index,
            event,
            sys,
            dense,
            (t_from, g_from),
            (t_new, g_new),
            opts,
        )?;
    }
    Ok(best)
}

/// True if g goes from positive to zero or below, or from negative to zero or above. Zero at
/// the start is not a crossing: the event is not armed in that step (no re-trigger after a
/// restart at it).
#[inline]
fn changes_sign(g_from: f64, g_new: f64) -> bool {
    (g_from > 0.0 && g_new <= 0.0) || (g_from < 0.0 && g_new >= 0.0)
}

/// The wanted crossing of `event` between `(t_from, g_from)` and `(t_new, g_new)`, if any,
/// located on `dense` and kept in `best` when it is the earliest so far (an earlier index
/// wins a tie). Shared by [`locate_event`] and [`locate_in_step`].
#[allow(clippy::too_many_arguments)]
#[inline]
fn consider_crossing<S, G, D, const N: usize>(
    best: &mut Option<EventHit<N>>,
    index: usize,
    event: &mut Event<G, N>,
    sys: &mut S,
    dense: &D,
    (t_from, g_from): (f64, f64),
    (t_new, g_new): (f64, f64),
    opts: &RootOptions,
) -> Result<()>
where
    S: ?Sized,
    G: EventFunction<S, N>,
    D: DenseOutput<N> + ?Sized,
{
    if !changes_sign(g_from, g_new) {
        return Ok(());
    }
    let crossing = if g_from > 0.0 {
        Direction::Falling
    } else {
        Direction::Rising
    };
    if !event.direction.accepts(crossing) {
        return Ok(());
    }
    let g = &mut event.g;
    let bracket = find_root(
        |t| {
            let y = dense.interpolate(t)?;
            let v = g.value(t, &y, sys)?;
            check_finite(v, t)?;
            Ok(v)
        },
        (t_from, g_from),
        (t_new, g_new),
        opts,
    )?;
    if best.is_none_or(|b| bracket.hi < b.t) {
        *best = Some(EventHit {
            index,
            t: bracket.hi,
            y: dense.interpolate(bracket.hi)?,
            crossing,
            terminal: event.terminal,
        });
    }
    Ok(())
}

/// [`locate_event`] for a driver that already has g at both ends: `g_from[i]`, `g_new[i]`
/// are event `i`'s values at `t_from` and at the step's end `t_new`
/// ([`EventFunction::values`]). g is evaluated only to locate a crossing.
pub(crate) fn locate_in_step<S, G, D, const N: usize>(
    events: &mut [Event<G, N>],
    sys: &mut S,
    dense: &D,
    (t_from, g_from): (f64, &[f64]),
    (t_new, g_new): (f64, &[f64]),
    opts: &RootOptions,
) -> Result<Option<EventHit<N>>>
where
    S: ?Sized,
    G: EventFunction<S, N>,
    D: DenseOutput<N> + ?Sized,
{
    let mut best: Option<EventHit<N>> = None;
    if t_from == t_new {
        return Ok(best);
    }
    // Most steps cross nothing: the sign test alone first, over the values.
    for (index, (&g_from, &g_new)) in g_from.iter().zip(g_new).enumerate() {
        if changes_sign(g_from, g_new) {
            consider_crossing(
                &mut best,
                index,
                &mut events[index],
                sys,
                dense,
                (t_from, g_from),
                (t_new, g_new),
                opts,
            )?;
        }
    }
    Ok(best)
}
