//! The step loop: integrate a phase to its first terminal event, apply the reset map, go on.

use serde::{Deserialize, Serialize};

use super::events::{watched, EventKind};
use super::options::{IntegratorChoice, Recording, SimOptions};
use super::system::{join, split, MomentFeedback, PhaseSystem, State, NY};
use super::trajectory::{EventRecord, Sample, SimResult, Status, Summary, Trajectory};
use super::transitions;
use crate::error::{GaitError, Result};
use crate::integrate::{
    integrate_to, Dopri5, Euler, EventFunction, Integrator, Progress, Rk4, RootOptions,
    StepOutcome, Stop,
};
use crate::onyshko_winter::{OnyshkoWinter, Phase, Point, Q};
use crate::schedule::MomentSchedule;

/// The state a step starts from.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct InitialState {
    /// Starting phase (normally 1, at right heel strike).
    pub phase: Phase,
    /// θ (rad), as in model-notes §1.
    pub theta: [f64; 7],
    /// θ̇ (rad/s).
    pub omega: [f64; 7],
    /// Phase 1 left-toe → right-heel distance S (m).
    #[serde(rename = "S")]
    pub s: f64,
    /// Start time (s).
    #[serde(default)]
    pub t0: f64,
}

impl InitialState {
    /// Check finiteness; the error names the field.
    pub fn validate(&self) -> Result<()> {
        for (name, values) in [("theta", &self.theta), ("omega", &self.omega)] {
            if let Some(i) = values.iter().position(|v| !v.is_finite()) {
                return Err(GaitError::invalid_argument(
                    format!("{name}[{i}]"),
                    format!("must be finite, got {}", values[i]),
                ));
            }
        }
        if !self.s.is_finite() {
            return Err(GaitError::invalid_argument("S", "must be finite"));
        }
        if !self.t0.is_finite() {
            return Err(GaitError::invalid_argument("t0", "must be finite"));
        }
        Ok(())
    }

    fn state(&self) -> State {
        join(&Q::from(self.theta), &Q::from(self.omega))
    }
}

/// Simulate one step from `initial` under `schedule`.
///
/// Bad options or inputs are an `Err` naming the field; everything that happens to the
/// simulated body (a fall, divergence, a singular matrix) is a [`Status`] in the result.
/// Never panics.
///
/// ```
/// # use gait_core::onyshko_winter::{OnyshkoWinter, fixtures::double_support_s};
/// # use gait_core::schedule::MomentSchedule;
/// # use gait_core::simulate::{simulate, InitialState, SimOptions};
/// let model = OnyshkoWinter::table_a1();
/// let (q, s) = double_support_s(&model);
/// let start = InitialState { phase: gait_core::onyshko_winter::Phase::DoubleSupport,
///     theta: q.into(), omega: [0.0; 7], s, t0: 0.0 };
/// let result = simulate(&model, &MomentSchedule::Constant { moments: [0.0; 6] }, &start, &SimOptions::default()).unwrap();
/// // With no joint moments the body collapses.
/// assert_ne!(result.summary.status.name(), "completed");
/// ```
pub fn simulate(
    model: &OnyshkoWinter,
    schedule: &MomentSchedule,
    initial: &InitialState,
    options: &SimOptions,
) -> Result<SimResult> {
    simulate_with_feedback(model, schedule, None, initial, options)
}

/// [`simulate`] with state feedback added to the schedule's moments (closed loop). The
/// trajectory's derived moments ([`crate::simulate::Trajectory`]) are the schedule's only;
/// evaluate `feedback` at the samples for the applied ones.
pub fn simulate_with_feedback(
    model: &OnyshkoWinter,
    schedule: &MomentSchedule,
    feedback: Option<&dyn MomentFeedback>,
    initial: &InitialState,
    options: &SimOptions,
) -> Result<SimResult> {
    options.validate()?;
    initial.validate()?;
    match options.integrator {
        IntegratorChoice::Euler { h } => {
            let mut integ = Euler::<NY>::new(h)?;
            Ok(run(&mut integ, model, schedule, feedback, initial, options))
        }
        IntegratorChoice::Rk4 { h } => {
            let mut integ = Rk4::<NY>::new(h)?;
            Ok(run(&mut integ, model, schedule, feedback, initial, options))
        }
        IntegratorChoice::Dopri5 { .. } | IntegratorChoice::Dopri5Fixed { .. } => {
            let mut integ = Dopri5::<NY>::new(
                options
                    .integrator
                    .dopri5_options(options.max_steps, options.stop_at_breakpoints),
            )?;
            Ok(run(&mut integ, model, schedule, feedback, initial, options))
        }
    }
}

fn run<I: Integrator<NY>>(
    integ: &mut I,
    model: &OnyshkoWinter,
    schedule: &MomentSchedule,
    feedback: Option<&dyn MomentFeedback>,
    initial: &InitialState,
    options: &SimOptions,
) -> SimResult {
    let root = RootOptions::default().t_tol(options.event_tol);
    let s = initial.s;
    let mut phase = initial.phase;
    let mut t = initial.t0;
    let mut y = initial.state();
    let mut phase_start = t;
    let mut events: Vec<EventRecord> = Vec::new();
    let mut trajectory = Trajectory::default();
    let mut peak_grf = f64::NEG_INFINITY;
    let mut rff_pending = false;
    let t_end = initial.t0 + options.t_max;
    let deadline = options.wall_clock_budget.map(|budget| {
        (
            std::time::Instant::now() + std::time::Duration::from_secs_f64(budget),
            budget,
        )
    });
    let mut chattering = false;

    let status = 'outer: loop {
        let mut watch = watched(phase, options.fall, options.strict_contacts);
        let kinds: Vec<EventKind> = watch.iter().map(|e| e.g.kind).collect();
        let mut sys =
            PhaseSystem::new(model, schedule, phase, phase_start, s).with_feedback(feedback);
        if let Some((deadline, budget)) = deadline {
            sys.set_deadline(deadline, budget);
        }
        if phase == Phase::FootFlat {
            y[7] = 0.0;
        }
        let observer_sys = sys.clone();
        if options.recording != Recording::None {
            trajectory.samples.push(Sample {
                t,
                phase,
                phase_start,
                y,
            });
        }
        let mut next_grid = match options.recording {
            Recording::Interval { dt } => ((t - initial.t0) / dt).floor() as i64 + 1,
            _ => 0,
        };
        let mut diagnostics: Vec<(EventKind, f64)> = Vec::new();
        // A right-foot pin already pulling when the phase starts has no crossing to locate:
        // report it at once. (Not the swing-toe diagnostic: at LTO the re-rooted left chain
        // moves the toe by the ≈ mm spring deflection, which is not a scuff.)
        for w in watch
            .iter_mut()
            .filter(|w| w.g.kind == EventKind::RightReactionNegative)
        {
            if w.g.value(t, &y, &mut sys).is_ok_and(|g| g < -1e-6) {
                if w.terminal {
                    events.push(record(w.g.kind, t, phase, phase));
                    break 'outer Status::Fell {
                        reason: format!("{} at t = {t:.6} s", w.g.kind.name()),
                    };
                }
                diagnostics.push((w.g.kind, t));
            }
        }
        let events_so_far = events.len();
        let finish = integrate_to(
            integ,
            &mut sys,
            t,
            &y,
            t_end,
            &mut watch,
            &root,
            |progress: Progress<'_, I, NY>| match progress {
                Progress::Event(hit) => {
                    if !hit.terminal {
                        if events_so_far + diagnostics.len() < options.max_events {
                            diagnostics.push((kinds[hit.index], hit.t));
                        } else {
                            // Event chattering: stop at the next evaluation.
                            chattering = true;
                            observer_sys.request_stop();
                        }
                    }
                }
                Progress::Step {
                    solver,
                    t_old: _,
                    t_new,
                } => {
                    // The step's end is the solver's state (no interpolation); a step cut
                    // short by a terminal event ends inside it.
                    let y_new = if t_new == solver.t() {
                        Ok(*solver.y())
                    } else {
                        solver.interpolate(t_new)
                    };
                    if let Ok(y_new) = y_new {
                        if options.track_peak_grf {
                            if let Ok((right, left)) =
                                observer_sys.vertical_reactions(t_new, &y_new)
                            {
                                peak_grf = peak_grf.max(right + left.unwrap_or(0.0));
                            }
                        }
                        match options.recording {
                            Recording::None => {}
                            Recording::Steps => trajectory.samples.push(Sample {
                                t: t_new,
                                phase,
                                phase_start,
                                y: y_new,
                            }),
                            Recording::Interval { dt } => loop {
                                let tg = initial.t0 + next_grid as f64 * dt;
                                if tg > t_new {
                                    break;
                                }
                                if let Ok(yg) = solver.interpolate(tg) {
                                    trajectory.samples.push(Sample {
                                        t: tg,
                                        phase,
                                        phase_start,
                                        y: yg,
                                    });
                                }
                                next_grid += 1;
                            },
                        }
                    }
                }
            },
        );
        for (kind, te) in diagnostics {
            if kind == EventKind::RightFootFlat {
                rff_pending = true;
            }
            events.push(record(kind, te, phase, phase));
        }
        let finish = match finish {
            Ok(f) => f,
            Err(e) => {
                // End where the integrator stopped (its last accepted step), not at the
                // phase's start: the summary and the last sample describe that state.
                t = integ.t();
                y = *integ.y();
                break 'outer match e {
                    _ if chattering => Status::Aborted {
                        reason: format!(
                            "event chattering: more than {} events by t = {t:.6} s",
                            options.max_events
                        ),
                    },
                    GaitError::Aborted { reason } => Status::Aborted { reason },
                    e => Status::Diverged {
                        reason: e.to_string(),
                    },
                };
            }
        };
        t = finish.t;
        y = finish.y;
        if !y.iter().all(|v| v.is_finite()) {
            break Status::Diverged {
                reason: format!("non-finite state at t = {t} s"),
            };
        }
        match finish.stop {
            Stop::EndTime => break Status::TimeLimit,
            Stop::GaveUp(outcome) => {
                break Status::Diverged {
                    reason: match outcome {
                        StepOutcome::StepSizeTooSmall { t, h } => {
                            format!("step size {h:e} s too small at t = {t} s")
                        }
                        StepOutcome::NonFinite { t, .. } => {
                            format!("non-finite state or derivative at t = {t} s")
                        }
                        StepOutcome::MaxStepsReached { t } => format!(
                            "step limit ({}) reached at t = {t} s in phase {}",
                            options.max_steps,
                            phase.number()
                        ),
                        StepOutcome::Accepted { .. } => "unexpected".into(),
                    },
                }
            }
            Stop::Event(hit) => {
                let kind = kinds[hit.index];
                if kind.is_fall() || kind.is_diagnostic() {
                    events.push(record(kind, t, phase, phase));
                    break Status::Fell {
                        reason: format!("{} at t = {t:.6} s", kind.name()),
                    };
                }
                let next = match kind {
                    EventKind::LeftToeOff => Phase::HeelPivot,
                    EventKind::RightFootFlat => Phase::FootFlat,
                    EventKind::RightHeelOff => Phase::ToePivot,
                    EventKind::LeftHeelStrike => {
                        events.push(record(kind, t, phase, phase));
                        break Status::Completed;
                    }
                    _ => unreachable_kind(),
                };
                events.push(record(kind, t, phase, next));
                y = match kind {
                    EventKind::LeftToeOff => transitions::left_toe_off(&y),
                    EventKind::RightFootFlat => {
                        match transitions::right_foot_flat(model, &y, options.impact) {
                            Ok(v) => v,
                            Err(e) => {
                                break Status::Diverged {
                                    reason: e.to_string(),
                                }
                            }
                        }
                    }
                    _ => transitions::right_heel_off(model, &y),
                };
                if options.recording != Recording::None {
                    // Pre-reset state at the event time (the post-reset one opens the next phase).
                    trajectory.samples.push(Sample {
                        t,
                        phase,
                        phase_start,
                        y: finish.y,
                    });
                }
                phase = next;
                phase_start = t;
                // A right foot already flat at LTO goes straight to Phase 3 (RFF was
                // reported when it happened, in Phase 1).
                if phase == Phase::HeelPivot && (rff_pending || y[0] <= model.params().beta) {
                    match transitions::right_foot_flat(model, &y, options.impact) {
                        Ok(v) => y = v,
                        Err(e) => {
                            break Status::Diverged {
                                reason: e.to_string(),
                            }
                        }
                    }
                    events.push(record(EventKind::RightFootFlat, t, phase, Phase::FootFlat));
                    phase = Phase::FootFlat;
                }
                // A heel-off moment already negative at RFF: heel off at once.
                if phase == Phase::FootFlat {
                    let sys = PhaseSystem::new(model, schedule, phase, phase_start, s)
                        .with_feedback(feedback);
                    if let Ok((q, qd, qdd)) = sys.kinematics(t, &y) {
                        let m_toe =
                            model.right_foot_moment_about_toe(&q, &qd, &qdd, &sys.moments(t, &y));
                        if m_toe < 0.0 {
                            y = transitions::right_heel_off(model, &y);
                            events.push(record(EventKind::RightHeelOff, t, phase, Phase::ToePivot));
                            phase = Phase::ToePivot;
                        }
                    }
                }
            }
        }
    };

    if options.recording != Recording::None
        && trajectory.samples.last().is_none_or(|last| last.t != t)
    {
        trajectory.samples.push(Sample {
            t,
            phase,
            phase_start,
            y,
        });
    }
    let (q, qd) = split(&y);
    let completed = status == Status::Completed;
    let step_time = t - initial.t0;
    if completed && step_time > 0.0 {
        for e in &mut events {
            e.percent = Some(100.0 * (e.t - initial.t0) / step_time);
        }
    }
    let left_heel = model.point(phase, Point::LeftHeel, &q, s);
    let right_heel = model.point(phase, Point::RightHeel, &q, s);
    SimResult {
        summary: Summary {
            status,
            step_time,
            step_length: left_heel.x - right_heel.x,
            events,
            final_phase: phase,
            final_theta: q.into(),
            final_omega: qd.into(),
            peak_vertical_grf: if peak_grf.is_finite() {
                peak_grf
            } else {
                f64::NAN
            },
            n_rhs: integ.stats().n_rhs,
        },
        trajectory,
    }
}

fn unreachable_kind() -> Phase {
    // Only LTO, RFF, RHO and LHS are terminal transition events; FALL and diagnostics are
    // handled before. Kept total instead of panicking.
    Phase::ToePivot
}

fn record(kind: EventKind, t: f64, before: Phase, after: Phase) -> EventRecord {
    EventRecord {
        kind,
        name: kind.name().to_string(),
        t,
        percent: None,
        phase_before: before,
        phase_after: after,
    }
}
