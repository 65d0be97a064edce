//! Several steps in a row: at each LHS the left heel strikes ([`transitions::left_heel_strike`]),
//! left and right swap ([`transitions::next_step`]) and the next step starts in Phase 1 under
//! the same schedule, its time continuing from the previous step's end (a phase-relative
//! [`MomentSchedule::PerPhase`], as the shipped default is, restarts its histories each step;
//! an absolute-time schedule goes on in time). Each step has its own world frame, origin at
//! its right heel.

use super::simulator::{simulate, InitialState};
use super::system::join;
use super::trajectory::{SimResult, Status};
use super::{transitions, SimOptions};
use crate::error::Result;
use crate::onyshko_winter::{OnyshkoWinter, Phase, Q};
use crate::schedule::MomentSchedule;

/// The outcome of [`walk`].
#[derive(Clone, Debug)]
pub struct Walk {
    /// Each step's initial state and result, in order; all but the last completed.
    pub steps: Vec<(InitialState, SimResult)>,
    /// The state the next step would start from, if the last step completed.
    pub next: Option<InitialState>,
}

impl Walk {
    /// Steps that completed.
    pub fn completed(&self) -> usize {
        self.steps
            .iter()
            .filter(|(_, r)| r.summary.status == Status::Completed)
            .count()
    }

    /// Distance walked over the completed steps (m): the sum of their step lengths.
    pub fn distance(&self) -> f64 {
        self.steps
            .iter()
            .filter(|(_, r)| r.summary.status == Status::Completed)
            .map(|(_, r)| r.summary.step_length)
            .sum()
    }

    /// How far each step's start is from the previous one's: `(max |Δθ| rad, max |Δθ̇| rad/s)`
    /// per consecutive pair of starts (the last `next` included). A periodic gait gives zeros.
    pub fn start_changes(&self) -> Vec<(f64, f64)> {
        let mut starts: Vec<&InitialState> = self.steps.iter().map(|(s, _)| s).collect();
        if let Some(n) = &self.next {
            starts.push(n);
        }
        starts
            .windows(2)
            .map(|w| {
                let d = |a: &[f64; 7], b: &[f64; 7]| {
                    a.iter()
                        .zip(b)
                        .map(|(x, y)| (x - y).abs())
                        .fold(0.0, f64::max)
                };
                (d(&w[1].theta, &w[0].theta), d(&w[1].omega, &w[0].omega))
            })
            .collect()
    }
}

/// Simulate up to `steps` steps from `initial` (Phase 1) under `schedule`, stopping at the
/// first step that does not complete, or that completes with LHS outside Phase 4 (the heel
/// strike map is written in Phase 4's coordinates; a heel striking while the right foot is
/// still flat or on its heel ends the walk there). Bad options or inputs are an `Err`; what
/// happens to the body is each step's status.
pub fn walk(
    model: &OnyshkoWinter,
    schedule: &MomentSchedule,
    initial: &InitialState,
    options: &SimOptions,
    steps: usize,
) -> Result<Walk> {
    let mut out = Walk {
        steps: Vec::with_capacity(steps),
        next: None,
    };
    let mut start = *initial;
    for k in 0..steps {
        let result = simulate(model, schedule, &start, options)?;
        let completed = result.summary.status == Status::Completed;
        let end = start.t0 + result.summary.step_time;
        let y = join(
            &Q::from(result.summary.final_theta),
            &Q::from(result.summary.final_omega),
        );
        out.steps.push((start, result));
        if !completed || result_phase(&out) != Phase::ToePivot {
            break;
        }
        let after = transitions::left_heel_strike(model, &y)?;
        let (theta, omega, s) = transitions::next_step(model, &after);
        let next = InitialState {
            phase: Phase::DoubleSupport,
            theta: theta.into(),
            omega: omega.into(),
            s,
            t0: end,
        };
        if k + 1 == steps {
            out.next = Some(next);
        }
        start = next;
    }
    Ok(out)
}

fn result_phase(w: &Walk) -> Phase {
    w.steps
        .last()
        .map_or(Phase::DoubleSupport, |(_, r)| r.summary.final_phase)
}
