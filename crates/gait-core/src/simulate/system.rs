//! One phase of the 7-segment model as a first-order ODE for the integrators.

use std::cell::{Cell, RefCell};
use std::rc::Rc;

use crate::integrate::OdeSystem;
use crate::math::Vector;
use crate::onyshko_winter::chain::Trig;
use crate::onyshko_winter::{Moments, OnyshkoWinter, Phase, Point, Q};
use crate::schedule::{MomentSchedule, TablePiece};
use crate::{GaitError, Result};

/// State size: `y = [θ1…θ7, θ̇1…θ̇7]`.
pub const NY: usize = 14;
/// The state vector.
pub type State = Vector<NY>;

/// Split a state into (θ, θ̇).
#[inline]
pub fn split(y: &State) -> (Q, Q) {
    (
        y.fixed_rows::<7>(0).into_owned(),
        y.fixed_rows::<7>(7).into_owned(),
    )
}

/// Join (θ, θ̇) into a state.
#[inline]
pub fn join(q: &Q, qd: &Q) -> State {
    let mut y = State::zeros();
    y.fixed_rows_mut::<7>(0).copy_from(q);
    y.fixed_rows_mut::<7>(7).copy_from(qd);
    y
}

/// One phase: `y' = [θ̇, θ̈(θ, θ̇, M(t))]`; in Phase 3 θ̇1 is held at zero.
///
/// It keeps θ̈ at each step's end, handed over by the driver ([`OdeSystem::accepted`], the
/// integrator's last stage there), so that the event functions and the observer evaluated
/// at that point do not solve the same system again; an event function asking elsewhere
/// (while a crossing is located) solves and is remembered the same way.
#[derive(Clone)]
pub struct PhaseSystem<'a> {
    /// The model.
    pub model: &'a OnyshkoWinter,
    /// The joint moments.
    pub schedule: &'a MomentSchedule,
    /// The phase.
    pub phase: Phase,
    /// When the phase began (s).
    pub phase_start: f64,
    /// Phase 1 left-toe offset S (m).
    pub s: f64,
    /// State feedback added to the schedule's moments (none for the paper's open-loop step).
    pub feedback: Option<&'a dyn MomentFeedback>,
    cache: Rc<Cache>,
}

/// Joint moments that depend on the state, added to a [`MomentSchedule`]'s: a controller
/// (e.g. PD tracking of a reference walk, [`crate::scenario::tracking`]) in closed loop.
pub trait MomentFeedback {
    /// Moments (N·m, [`Moments`] order) at time `t` in `phase` for the state (θ, θ̇).
    fn moments(&self, t: f64, phase: Phase, q: &Q, qd: &Q) -> Moments;
}

/// The last evaluations, shared by the clones of one phase system (the integrator's and the
/// observer's), so that an event function or the observer at a step's end reuses what the
/// integrator just computed there.
///
/// Looked up by comparing in place (`RefCell`, not `Cell`, which would copy the whole entry
/// out at every look-up, 100–200 bytes each, several times per step). No borrow is held
/// across a call that could take the same cell again.
///
/// The entries are plain structs with a validity flag, updated field by field in place:
/// replacing an `Option` of the whole entry moves it through the stack (a `memcpy` call of
/// 100–250 bytes per evaluation).
#[derive(Default)]
struct Cache {
    accelerations: RefCell<AccelerationsEntry>,
    trig: RefCell<TrigEntry>,
    /// `t → ` the schedule's moments: RK4's two middle stages share a time, and the
    /// schedule does not depend on the state.
    scheduled: RefCell<Option<(f64, Moments)>>,
    /// The schedule's table piece at the last look-up, if it has one
    /// ([`MomentSchedule::local_piece`]): the next times inside it skip the look-up.
    piece: RefCell<Option<TablePiece>>,
    /// Wall-clock deadline and the budget it came from (s).
    deadline: Cell<Option<(std::time::Instant, f64)>>,
    /// Right-hand-side evaluations, for checking the deadline every 64th.
    evaluations: Cell<u64>,
    /// Set by the observer (event chattering): the next evaluation stops the integration.
    stop: Cell<bool>,
}

/// Vertical floor reactions (N): right, and left in Phase 1.
pub type VerticalReactions = (f64, Option<f64>);

/// `(t, y) → (θ̈, joint moments)`, and the vertical floor reactions there once asked for
/// (an event function and the peak-GRF observer ask at every step's end).
#[derive(Default)]
struct AccelerationsEntry {
    valid: bool,
    t: f64,
    y: State,
    qdd: Q,
    moments: Moments,
    reactions: Option<VerticalReactions>,
}

impl AccelerationsEntry {
    #[inline]
    fn is_at(&self, t: f64, y: &State) -> bool {
        self.valid && self.t == t && crate::math::same_values(&self.y, y)
    }
}

/// `θ → (cos θ, sin θ)`, and the anchor the evaluations carry their trigonometry from
/// ([`OnyshkoWinter::accelerations_and_trig`]): the last full computation, moved whenever
/// an angle has gone more than 1/64 rad from it.
struct TrigEntry {
    valid: bool,
    q: Q,
    trig: Trig,
    anchor: crate::onyshko_winter::chain::TrigAnchor,
}

impl Default for TrigEntry {
    fn default() -> Self {
        Self {
            valid: false,
            q: Q::zeros(),
            trig: Trig::PADDING,
            anchor: Default::default(),
        }
    }
}

impl TrigEntry {
    #[inline]
    fn is_at(&self, y: &State) -> bool {
        self.valid && crate::math::same_values(&self.q, y)
    }
}

impl<'a> PhaseSystem<'a> {
    /// A phase system.
    pub fn new(
        model: &'a OnyshkoWinter,
        schedule: &'a MomentSchedule,
        phase: Phase,
        phase_start: f64,
        s: f64,
    ) -> Self {
        Self {
            model,
            schedule,
            phase,
            phase_start,
            s,
            feedback: None,
            cache: Rc::default(),
        }
    }

    /// The same system with `feedback` added to the schedule's moments.
    pub fn with_feedback(mut self, feedback: Option<&'a dyn MomentFeedback>) -> Self {
        self.feedback = feedback;
        self
    }

    /// Stop at the wall-clock `deadline` (checked every 64 evaluations); `budget` (s) is
    /// for the message.
    pub fn set_deadline(&self, deadline: std::time::Instant, budget: f64) {
        self.cache.deadline.set(Some((deadline, budget)));
    }

    /// Make the next right-hand-side evaluation fail with [`GaitError::Aborted`]
    /// (`reason` is reported by the simulator).
    pub fn request_stop(&self) {
        self.cache.stop.set(true);
    }

    #[inline]
    fn check_limits(&self, t: f64) -> Result<()> {
        let n = self.cache.evaluations.get().wrapping_add(1);
        self.cache.evaluations.set(n);
        if self.cache.stop.get() || n.is_multiple_of(64) {
            return self.check_limits_now(t);
        }
        Ok(())
    }

    /// The stop request and, every 64th evaluation, the wall-clock deadline.
    #[cold]
    fn check_limits_now(&self, t: f64) -> Result<()> {
        if self.cache.stop.get() {
            return Err(GaitError::Aborted {
                reason: format!("stop requested at t = {t} s"),
            });
        }
        if let Some((deadline, budget)) = self.cache.deadline.get() {
            if std::time::Instant::now() > deadline {
                return Err(GaitError::Aborted {
                    reason: format!("wall-clock budget of {budget} s exceeded at t = {t} s"),
                });
            }
        }
        Ok(())
    }

    /// `f` of the cosines and sines of θ at `y`, borrowed from the cache (no copy).
    ///
    /// `f` runs while the cache is borrowed, so it must not call back into this system
    /// (that would panic on the borrow): get θ̈, moments or reactions first, then pass
    /// them in, as the event functions do.
    #[inline]
    pub fn with_trig<R>(&self, y: &State, f: impl FnOnce(&Trig) -> R) -> R {
        {
            let cache = self.cache.trig.borrow();
            if cache.is_at(y) {
                return f(&cache.trig);
            }
        }
        let mut cache = self.cache.trig.borrow_mut();
        cache.q = y.fixed_rows::<7>(0).into_owned();
        cache.trig = Trig::new(&cache.q);
        cache.valid = true;
        f(&cache.trig)
    }

    /// The vertical floor reactions at `(t, y)` (N): `(right, left)`, the left one in
    /// Phase 1 only ([`OnyshkoWinter::vertical_floor_reactions_trig`]). Cached with θ̈
    /// there: an event function and the peak-GRF observer ask at the same step end.
    #[inline]
    pub fn vertical_reactions(&self, t: f64, y: &State) -> Result<VerticalReactions> {
        let mut qdd = Q::zeros();
        let cached = {
            let cache = self.cache.accelerations.borrow();
            let at = cache.is_at(t, y);
            if at {
                if let Some(r) = cache.reactions {
                    return Ok(r);
                }
                qdd = cache.qdd;
            }
            at
        };
        if !cached {
            self.solve_into(t, y, &mut qdd)?;
        }
        let qd = self.velocities(y);
        let r = self.with_trig(y, |trig| {
            self.model
                .vertical_floor_reactions_trig(self.phase, trig, &qd, &qdd, self.s)
        });
        // The entry is at (t, y) now.
        self.cache.accelerations.borrow_mut().reactions = Some(r);
        Ok(r)
    }

    /// Height of a named point at `y` (m): the y of its position, to rounding.
    #[inline]
    pub fn height(&self, point: Point, y: &State) -> f64 {
        let map = self.model.layout(self.phase).height(point);
        self.with_trig(y, |trig| map.height(trig, self.s))
    }

    /// The joint moments at `(t, y)`: the schedule's, plus the feedback's if there is one.
    /// From the cache when θ̈ was just computed there (the RHO criterion needs both).
    #[inline]
    pub fn moments(&self, t: f64, y: &State) -> Moments {
        {
            let cache = self.cache.accelerations.borrow();
            if cache.is_at(t, y) {
                return cache.moments;
            }
        }
        self.moments_uncached(t, y)
    }

    #[inline(always)]
    fn moments_uncached(&self, t: f64, y: &State) -> Moments {
        let scheduled = {
            let mut cache = self.cache.scheduled.borrow_mut();
            match &*cache {
                Some((t_last, moments)) if *t_last == t => *moments,
                _ => {
                    let moments = self.scheduled_at(t);
                    *cache = Some((t, moments));
                    moments
                }
            }
        };
        match self.feedback {
            None => scheduled,
            Some(feedback) => {
                let (q, mut qd) = split(y);
                if self.phase == Phase::FootFlat {
                    qd[0] = 0.0;
                }
                scheduled + feedback.moments(t, self.phase, &q, &qd)
            }
        }
    }

    /// The schedule's moments at `t`, bitwise [`MomentSchedule::at`]: from the cached table
    /// piece while `t` stays in it (then the perturbations, in order, as `at` applies
    /// them), else by the full look-up, which also caches the piece there.
    #[inline(always)]
    fn scheduled_at(&self, t: f64) -> Moments {
        let from_piece = self.cache.piece.borrow().as_ref().and_then(|p| p.at(t));
        match from_piece {
            Some(mut moments) => {
                for p in self.schedule.perturbations() {
                    p.apply(&mut moments, t, self.phase);
                }
                moments
            }
            None => self.scheduled_at_new_piece(t),
        }
    }

    /// [`Self::scheduled_at`] outside the cached piece: once per table interval.
    #[inline(never)]
    fn scheduled_at_new_piece(&self, t: f64) -> Moments {
        *self.cache.piece.borrow_mut() = self.schedule.local_piece(t, self.phase, self.phase_start);
        self.schedule.at(t, self.phase, self.phase_start)
    }

    /// θ, θ̇ (θ̇1 = 0 in Phase 3) and θ̈ at `(t, y)`.
    #[inline]
    pub fn kinematics(&self, t: f64, y: &State) -> Result<(Q, Q, Q)> {
        let mut qdd = Q::zeros();
        self.accelerations_into(t, y, &mut qdd)?;
        Ok((y.fixed_rows::<7>(0).into_owned(), self.velocities(y), qdd))
    }

    /// θ̇ of `y`, with θ̇1 = 0 in Phase 3.
    #[inline]
    pub fn velocities(&self, y: &State) -> Q {
        velocities_in(self.phase, y)
    }

    /// θ̈ at `(t, y)` (rad/s²), cached as [`Self::kinematics`] caches it.
    #[inline]
    pub fn accelerations(&self, t: f64, y: &State) -> Result<Q> {
        let mut qdd = Q::zeros();
        self.accelerations_into(t, y, &mut qdd)?;
        Ok(qdd)
    }

    /// θ̈ at `(t, y)` into `qdd`: from the cache if it was computed there; otherwise solved
    /// (with the cached trigonometry if an event function just did it here, else both in
    /// one call) and cached. An out-parameter because a `Result<Q>` is ≈ 90 bytes (the
    /// error's size) moved at every call: the step-end paths through
    /// [`Self::accelerations`] measured 1.3 M instructions more per simulated RK4 step.
    #[inline]
    fn accelerations_into(&self, t: f64, y: &State, qdd: &mut Q) -> Result<()> {
        {
            let cache = self.cache.accelerations.borrow();
            if cache.is_at(t, y) {
                *qdd = cache.qdd;
                return Ok(());
            }
        }
        self.solve_into(t, y, qdd)
    }

    /// θ̈ at `(t, y)` into `qdd`, solved and cached (an event function asked where the
    /// integrator did not: inside a step, while a crossing is located).
    fn solve_into(&self, t: f64, y: &State, qdd: &mut Q) -> Result<()> {
        let mut moments = Moments::zeros();
        self.solve(t, y, qdd, &mut moments)?;
        self.remember(t, y, qdd, &moments);
        Ok(())
    }

    /// θ̈ at `(t, y)` into `qdd` and the joint moments used into `moments`, by
    /// [`Self::derivative`] (with the cached trigonometry if an event function just did it
    /// here; otherwise it leaves the trigonometry of `y` in the cache). Not cached.
    #[inline]
    fn solve(&self, t: f64, y: &State, qdd: &mut Q, moments: &mut Moments) -> Result<()> {
        *moments = self.moments_uncached(t, y);
        let mut dydt = State::zeros();
        if !self.derivative(y, moments, &mut dydt) {
            return Err(self.singular(t));
        }
        *qdd = dydt.fixed_rows::<7>(7).into_owned();
        Ok(())
    }

    /// `y' = [θ̇, θ̈]` into `dydt` with the joint moments `moments` (θ̇1 = 0 in Phase 3);
    /// `false` if `[a_ij]` is not positive definite. On an x86-64 CPU with AVX2 and FMA the
    /// whole of it (the trigonometry cache, the trigonometry, the solve and the writes into
    /// `dydt`) is one function compiled for them, so that nothing crosses a call but the
    /// pointers: −1.6 M instructions per simulated RK4 step against calling the model's
    /// AVX2 entry point from here (its arguments and its `Option<Q>` went through the
    /// stack, and the portable fallback inlined here made a 2 kB frame).
    #[inline]
    fn derivative(&self, y: &State, moments: &Moments, dydt: &mut State) -> bool {
        #[cfg(target_arch = "x86_64")]
        if crate::math::has_avx2_fma() {
            // SAFETY: the CPU supports AVX2 and FMA (run-time check above).
            return unsafe { self.derivative_avx2(y, moments, dydt) };
        }
        self.derivative_portable(y, moments, dydt)
    }

    /// [`Self::derivative`] compiled for AVX2 and FMA, its multiply-adds fused.
    ///
    /// # Safety
    /// The CPU must support AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn derivative_avx2(&self, y: &State, moments: &Moments, dydt: &mut State) -> bool {
        match self.phase {
            Phase::DoubleSupport => self.derivative_in_avx2::<0>(y, moments, dydt),
            Phase::HeelPivot => self.derivative_in_avx2::<1>(y, moments, dydt),
            Phase::FootFlat => self.derivative_in_avx2::<2>(y, moments, dydt),
            Phase::ToePivot => self.derivative_in_avx2::<3>(y, moments, dydt),
        }
    }

    /// [`Self::derivative_avx2`] for the phase `Phase::ALL[P]`, known when compiled: the
    /// model's matches on the phase fold away (−0.4 M instructions per RK4 step).
    ///
    /// # Safety
    /// The CPU must support AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    unsafe fn derivative_in_avx2<const P: usize>(
        &self,
        y: &State,
        moments: &Moments,
        dydt: &mut State,
    ) -> bool {
        self.derivative_body::<true, P>(y, moments, dydt)
    }

    /// [`Self::derivative`] without AVX2 (kept out of line, so that it does not weigh on
    /// the caller's frame).
    #[inline(never)]
    fn derivative_portable(&self, y: &State, moments: &Moments, dydt: &mut State) -> bool {
        match self.phase {
            Phase::DoubleSupport => self.derivative_body::<false, 0>(y, moments, dydt),
            Phase::HeelPivot => self.derivative_body::<false, 1>(y, moments, dydt),
            Phase::FootFlat => self.derivative_body::<false, 2>(y, moments, dydt),
            Phase::ToePivot => self.derivative_body::<false, 3>(y, moments, dydt),
        }
    }

    /// The body of both variants: the same arithmetic as
    /// [`OnyshkoWinter::accelerations_and_trig`] (or `accelerations_trig` when an event
    /// function has just done the trigonometry of `y`), bitwise.
    #[inline(always)]
    fn derivative_body<const FUSED: bool, const P: usize>(
        &self,
        y: &State,
        moments: &Moments,
        dydt: &mut State,
    ) -> bool {
        let phase = Phase::ALL[P];
        let qd = velocities_in(phase, y);
        let solved = {
            // The borrow ends with this block; the model does not look at the cache.
            let mut cache = self.cache.trig.borrow_mut();
            let cache = &mut *cache;
            if !cache.is_at(y) {
                cache.q = y.fixed_rows::<7>(0).into_owned();
                cache.valid = true;
                cache.trig = cache.anchor.trig_of::<FUSED>(&cache.q);
            }
            self.model
                .accelerations_with::<FUSED>(phase, &cache.trig, &qd, moments, self.s)
        };
        let Some(qdd) = solved else {
            return false;
        };
        dydt.fixed_rows_mut::<7>(0).copy_from(&qd);
        dydt.fixed_rows_mut::<7>(7).copy_from(&qdd);
        true
    }

    /// The error of a mass matrix that is not positive definite at `t`.
    #[cold]
    #[inline(never)]
    fn singular(&self, t: f64) -> GaitError {
        GaitError::SingularMassMatrix {
            t,
            phase: self.phase.to_string(),
        }
    }

    /// Keep `(t, y) → (θ̈, moments)` for the event functions and the observer.
    #[inline]
    fn remember(&self, t: f64, y: &State, qdd: &Q, moments: &Moments) {
        let mut cache = self.cache.accelerations.borrow_mut();
        cache.valid = true;
        cache.t = t;
        cache.y = *y;
        cache.qdd = *qdd;
        cache.moments = *moments;
        cache.reactions = None;
    }
}

/// θ̇ of `y` in `phase`, with θ̇1 = 0 in Phase 3 (the right foot is held flat).
#[inline(always)]
fn velocities_in(phase: Phase, y: &State) -> Q {
    let mut qd: Q = y.fixed_rows::<7>(7).into_owned();
    if phase == Phase::FootFlat {
        qd[0] = 0.0;
    }
    qd
}

impl OdeSystem<NY> for PhaseSystem<'_> {
    /// The schedule's next knot or window edge ([`MomentSchedule::next_breakpoint`]).
    fn breakpoint_after(&self, t: f64) -> f64 {
        self.schedule
            .next_breakpoint(t, self.phase, self.phase_start)
    }

    #[inline]
    fn rhs(&mut self, t: f64, y: &State, dydt: &mut State) -> Result<()> {
        self.check_limits(t)?;
        // The integrators ask at new points only: no look-up, and nothing cached (the step's
        // end comes through `accepted`).
        let moments = self.moments_uncached(t, y);
        if self.derivative(y, &moments, dydt) {
            Ok(())
        } else {
            Err(self.singular(t))
        }
    }

    /// Keeps θ̈ at the step's end (the lower half of `dydt`) with the moments there, for the
    /// event functions and the observer. The moments are the schedule's at `t`, which the
    /// integrator's last stage (at the step's end) has just looked up.
    fn accepted(&mut self, t: f64, y: &State, dydt: &State) {
        let qdd: Q = dydt.fixed_rows::<7>(7).into_owned();
        let moments = self.moments_uncached(t, y);
        self.remember(t, y, &qdd, &moments);
    }
}
