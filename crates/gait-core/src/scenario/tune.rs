//! Automatic tuning of the feed-forward moment histories (and optionally a few initial
//! velocities) so that the model walks one step — the automated version of the paper's
//! "the joint moments were adjusted, as required, to attain a desirable gait … manually".
//!
//! # Corrections
//! Per joint, a piecewise-linear offset δM_j(p) over the step, given at `knots` equally spaced
//! knots p_k = 100 k/(K − 1) % of the nominal step time (held after 100 %), added to the raw
//! table: `M_j(p) = M_j,raw(p) + δM_j(p)`. The optimiser's variables are the knot offsets in
//! units of `moment_unit` N·m, so smoothness (piecewise linear over ≥ 1/(K−1) of the step) and
//! boundedness (|δM| ≤ `max_offset`, enforced by clamping, plus a quadratic penalty) are by
//! construction. Optionally (`omega_components`) offsets of some initial angular velocities
//! (units of `omega_unit` rad/s), after which the state is made consistent again
//! ([`make_consistent`]).
//!
//! # Residual
//! Simulate with DOPRI5 (default rtol 1e-6), no recording, then
//! * **timing**: for each of LTO, RFF, RHO, LHS that happened, `((t − t*)/(σ_t T))²` with the
//!   paper's targets t* = 8, 13, 57, 100 % of T = 0.55 s and σ_t = 2 %;
//! * **order**: `w_order` for each event out of the order LTO → RFF → RHO → LHS;
//! * **missing events / falls**: `w_missing` for each of the four events that did not
//!   happen, plus `w_missing · (1 − t_end/T)` when the step ended before T (so that "falls
//!   later" is better than "falls earlier": a landscape Nelder–Mead can walk);
//! * **final state** (completed steps only): `Σ (Δθ_i/σ_θ)² + Σ (Δθ̇_i/σ_ω,i)²` against the
//!   mirrored initial state ([`super::mirrored_target`]; σ_θ = 0.05 rad, σ_ω = 0.5 rad/s, feet
//!   1.5 rad/s since Winter's foot velocities at contact are large and noisy);
//! * **contacts**: `w_contact` per diagnostic event (negative right vertical reaction, left toe
//!   below the floor);
//! * **size**: `w_size · Σ x²` (x in units).
//!
//! The timing and final-state sums r enter log-compressed, `L ln(1 + r/L)` (L = 50), so that a
//! completed step with the wrong timing always beats a step that misses an event.
//!
//! # Search
//! Nelder–Mead from zero offsets, restarted `restarts` times from the best point with a
//! shrinking initial simplex. Deterministic (no randomness, sequential).

use serde::Serialize;

use super::nelder_mead::{minimize, NelderMeadOptions};
use crate::error::Result;
use crate::onyshko_winter::{OnyshkoWinter, Q};
use crate::schedule::{Interpolation, MomentSchedule, MomentTable, TimeBase};
use crate::simulate::{
    make_consistent, simulate, EventKind, InitialState, IntegratorChoice, Recording, SimOptions,
    Status, Summary,
};

/// The four step events in their expected order.
pub const STEP_EVENTS: [EventKind; 4] = [
    EventKind::LeftToeOff,
    EventKind::RightFootFlat,
    EventKind::RightHeelOff,
    EventKind::LeftHeelStrike,
];

/// Settings of the tuning.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TuneConfig {
    /// Nominal step duration T (s).
    pub step_time: f64,
    /// Target times of LTO, RFF, RHO, LHS (% of T).
    pub targets_percent: [f64; 4],
    /// σ of the timing terms (% of T).
    pub sigma_percent: f64,
    /// Knots per joint (≥ 2).
    pub knots: usize,
    /// N·m per optimiser unit.
    pub moment_unit: f64,
    /// Largest |offset| (N·m).
    pub max_offset: f64,
    /// Initial-velocity components tuned (0-based θ̇ indices).
    pub omega_components: Vec<usize>,
    /// rad/s per optimiser unit.
    pub omega_unit: f64,
    /// Largest |velocity offset| (rad/s).
    pub max_omega_offset: f64,
    /// σ of the final-angle terms (rad).
    pub sigma_theta: f64,
    /// σ of the final-velocity terms (rad/s), per segment.
    pub sigma_omega: [f64; 7],
    /// Weight of the final-state terms.
    pub w_state: f64,
    /// Penalty per missing event.
    pub w_missing: f64,
    /// Penalty per event out of order.
    pub w_order: f64,
    /// Penalty per contact diagnostic.
    pub w_contact: f64,
    /// Weight of Σ x².
    pub w_size: f64,
    /// Continuation: horizons (s) of the tracking-only stages run before the full cost (each
    /// stage: `restarts` Nelder–Mead runs on the tracking term up to the horizon).
    pub horizons: Vec<f64>,
    /// Tracking grid step (s).
    pub track_dt: f64,
    /// σ of the tracking errors (rad).
    pub track_sigma: f64,
    /// Cap of one segment's squared normalised tracking error (also charged per segment for
    /// grid times after the simulation stopped).
    pub track_cap: f64,
    /// Weight of the tracking term (mean over the grid of the summed squared errors).
    pub w_track: f64,
    /// Factor on the tracking term in the final (full-cost) stage, where the events and
    /// the final state matter most.
    pub final_track_factor: f64,
    /// Scale L of the log compression `L ln(1 + r/L)` of the timing and state sums.
    pub compress: f64,
    /// Nelder–Mead runs (first from zero, then restarts from the best).
    pub restarts: usize,
    /// Evaluations per run.
    pub evals_per_run: usize,
    /// Initial simplex step of the first run (units); halved at each restart.
    pub step: f64,
    /// Simulation options used while tuning.
    #[serde(skip)]
    pub options: SimOptions,
}

impl Default for TuneConfig {
    fn default() -> Self {
        Self {
            step_time: 0.55,
            targets_percent: [8.0, 13.0, 57.0, 100.0],
            sigma_percent: 2.0,
            knots: 7,
            moment_unit: 10.0,
            max_offset: 60.0,
            omega_components: vec![0, 1, 2, 3, 4, 5, 6],
            omega_unit: 0.2,
            max_omega_offset: 1.0,
            sigma_theta: 0.05,
            sigma_omega: [1.5, 0.5, 0.5, 0.5, 0.5, 0.5, 1.5],
            w_state: 1.0,
            w_missing: 100.0,
            w_order: 50.0,
            w_contact: 20.0,
            w_size: 0.05,
            compress: 50.0,
            horizons: vec![0.15, 0.3, 0.45, 0.55],
            track_dt: 0.005,
            track_sigma: 0.1,
            track_cap: 36.0,
            w_track: 1.0,
            final_track_factor: 0.1,
            restarts: 3,
            evals_per_run: 5000,
            step: 1.0,
            options: SimOptions {
                integrator: IntegratorChoice::Dopri5 {
                    rtol: 1e-6,
                    atol: 1e-8,
                    h_max: 5e-3,
                },
                recording: Recording::None,
                t_max: 1.2,
                ..SimOptions::default()
            },
        }
    }
}

/// The tuning problem: raw moments and initial state, and the settings.
#[derive(Clone, Debug)]
pub struct Problem {
    /// The model.
    pub model: OnyshkoWinter,
    /// Raw moment rows `(percent of T, moments)`.
    pub raw: Vec<(f64, [f64; 6])>,
    /// Raw (consistent) initial state.
    pub initial: InitialState,
    /// Settings.
    pub config: TuneConfig,
    /// Optional reference kinematics `[φ_R, θ2…θ6, φ_L]` every `config.track_dt` s from 0
    /// (see [`super::winter::reference_trajectory`]); adds the tracking term.
    pub reference: Option<Vec<[f64; 7]>>,
}

/// One evaluation, broken down.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Evaluation {
    /// Total cost.
    pub cost: f64,
    /// Timing part.
    pub timing: f64,
    /// Missing events, order and early-end part.
    pub structure: f64,
    /// Final-state part.
    pub state: f64,
    /// Contact diagnostics part.
    pub contact: f64,
    /// Size part.
    pub size: f64,
    /// Tracking part.
    pub track: f64,
    /// Simulation summary.
    pub summary: Summary,
}

impl Problem {
    /// Number of optimiser variables.
    pub fn dim(&self) -> usize {
        6 * self.config.knots + self.config.omega_components.len()
    }

    /// The offset of joint `j` (N·m) at percent `p` for variables `x`.
    pub fn offset(&self, x: &[f64], j: usize, p: f64) -> f64 {
        let k = self.config.knots;
        let c = &self.config;
        let val = |i: usize| (x[j * k + i] * c.moment_unit).clamp(-c.max_offset, c.max_offset);
        let u = (p / 100.0 * (k - 1) as f64).clamp(0.0, (k - 1) as f64);
        let i = (u.floor() as usize).min(k - 2);
        let w = u - i as f64;
        val(i) * (1.0 - w) + val(i + 1) * w
    }

    /// The corrected moment rows.
    pub fn rows(&self, x: &[f64]) -> Vec<(f64, [f64; 6])> {
        self.raw
            .iter()
            .map(|(p, m)| (*p, std::array::from_fn(|j| m[j] + self.offset(x, j, *p))))
            .collect()
    }

    /// The corrected schedule (linear table, percent of T).
    pub fn schedule(&self, x: &[f64]) -> Result<MomentSchedule> {
        let rows = self.rows(x);
        Ok(MomentSchedule::Table(MomentTable::new(
            TimeBase::Percent {
                step_time: self.config.step_time,
            },
            Interpolation::Linear,
            rows.iter().map(|r| r.0).collect(),
            rows.iter().map(|r| r.1).collect(),
        )?))
    }

    /// The corrected, consistent initial state.
    pub fn initial_state(&self, x: &[f64]) -> Result<InitialState> {
        let c = &self.config;
        if c.omega_components.is_empty() {
            return Ok(self.initial);
        }
        let mut omega = self.initial.omega;
        for (n, &i) in c.omega_components.iter().enumerate() {
            omega[i] +=
                (x[6 * c.knots + n] * c.omega_unit).clamp(-c.max_omega_offset, c.max_omega_offset);
        }
        let (q, qd, s, _) =
            make_consistent(&self.model, &Q::from(self.initial.theta), &Q::from(omega))?;
        Ok(InitialState {
            theta: q.into(),
            omega: qd.into(),
            s,
            ..self.initial
        })
    }

    /// Simulate and score variables `x`.
    pub fn evaluate(&self, x: &[f64]) -> Result<Evaluation> {
        self.evaluate_to(x, None)
    }

    /// As [`Problem::evaluate`]; with a `horizon` (s) the simulation stops there and the cost
    /// is the tracking term up to it (plus contacts and size) only.
    pub fn evaluate_to(&self, x: &[f64], horizon: Option<f64>) -> Result<Evaluation> {
        let schedule = self.schedule(x)?;
        let initial = self.initial_state(x)?;
        let mut options = self.config.options;
        if self.reference.is_some() {
            options.recording = Recording::Interval {
                dt: self.config.track_dt,
            };
        }
        if let Some(h) = horizon {
            options.t_max = h;
        }
        let r = simulate(&self.model, &schedule, &initial, &options)?;
        let track = self.tracking(&r.trajectory, horizon.unwrap_or(self.config.step_time))
            * if horizon.is_none() {
                self.config.final_track_factor
            } else {
                1.0
            };
        let mut e = self.score(x, &initial, r.summary);
        if horizon.is_some() {
            e.timing = 0.0;
            e.structure = 0.0;
            e.state = 0.0;
            e.cost = e.contact + e.size;
        }
        e.track = track;
        e.cost += track;
        Ok(e)
    }

    /// The tracking term of a trajectory (0 without a reference): the mean over the grid
    /// `0, dt, …` up to max(T, end) of `Σ_i min(((q_i − ref_i)/σ)², cap)`, grid times after
    /// the end charged `7 cap` (times after the end of the reference use its last row).
    pub fn tracking(&self, traj: &crate::simulate::Trajectory, until: f64) -> f64 {
        let Some(reference) = &self.reference else {
            return 0.0;
        };
        let c = &self.config;
        let p = self.model.params();
        let n_nominal = (until / c.track_dt).round() as usize + 1;
        let mut sum = 0.0;
        let mut count = 0usize;
        let mut last_k = None;
        for smp in &traj.samples {
            let k = ((smp.t - self.initial.t0) / c.track_dt).round();
            if (smp.t - self.initial.t0 - k * c.track_dt).abs() > 1e-9 || Some(k as usize) == last_k
            {
                continue; // event samples off the grid, duplicates at transitions
            }
            let k = k as usize;
            if k >= n_nominal && until < c.step_time {
                break;
            }
            last_k = Some(k);
            let q = &smp.y;
            let phi_r = if smp.phase == crate::onyshko_winter::Phase::ToePivot {
                q[0] - p.alpha
            } else {
                q[0] - p.beta
            };
            let sim = [phi_r, q[1], q[2], q[3], q[4], q[5], q[6] - p.alpha];
            let r = &reference[k.min(reference.len() - 1)];
            sum += (0..7)
                .map(|i| (((sim[i] - r[i]) / c.track_sigma).powi(2)).min(c.track_cap))
                .sum::<f64>();
            count += 1;
        }
        let total = count.max(n_nominal);
        sum += (total - count) as f64 * 7.0 * c.track_cap;
        c.w_track * sum / total as f64
    }

    /// Cost of variables `x` (∞ on an error).
    pub fn cost(&self, x: &[f64]) -> f64 {
        self.evaluate(x).map_or(f64::INFINITY, |e| e.cost)
    }

    /// Cost up to a horizon (see [`Problem::evaluate_to`]).
    pub fn cost_to(&self, x: &[f64], horizon: Option<f64>) -> f64 {
        self.evaluate_to(x, horizon)
            .map_or(f64::INFINITY, |e| e.cost)
    }

    fn score(&self, x: &[f64], initial: &InitialState, summary: Summary) -> Evaluation {
        let c = &self.config;
        let t0 = initial.t0;
        let mut timing = 0.0;
        let mut structure = 0.0;
        let mut last_index: Option<usize> = None;
        let mut missing = 0;
        for (k, kind) in STEP_EVENTS.iter().enumerate() {
            match summary.event_time(*kind) {
                Some(t) => {
                    let pct = 100.0 * (t - t0) / c.step_time;
                    timing += ((pct - c.targets_percent[k]) / c.sigma_percent).powi(2);
                    let _ = last_index;
                    last_index = Some(k);
                }
                None => missing += 1,
            }
        }
        // Order: consecutive events found in the wrong time order.
        let times: Vec<f64> = STEP_EVENTS
            .iter()
            .filter_map(|k| summary.event_time(*k))
            .collect();
        let out_of_order = times.windows(2).filter(|w| w[1] < w[0]).count();
        structure += c.w_order * out_of_order as f64 + c.w_missing * missing as f64;
        let completed = summary.status == Status::Completed;
        if !completed {
            let frac = ((summary.step_time) / c.step_time).clamp(0.0, 1.0);
            structure += c.w_missing * (1.0 - frac);
            if matches!(summary.status, Status::Diverged { .. }) {
                structure += c.w_missing;
            }
        }
        let state = if completed {
            let m = super::Mismatch::of(
                self.model.params(),
                initial,
                &summary.final_theta,
                &summary.final_omega,
            );
            c.w_state
                * (m.dtheta
                    .iter()
                    .map(|d| (d / c.sigma_theta).powi(2))
                    .sum::<f64>()
                    + m.domega
                        .iter()
                        .zip(&c.sigma_omega)
                        .map(|(d, s)| (d / s).powi(2))
                        .sum::<f64>())
        } else {
            0.0
        };
        let contact = c.w_contact
            * summary
                .events
                .iter()
                .filter(|e| e.kind.is_diagnostic())
                .count() as f64;
        let size = c.w_size * x.iter().map(|v| v * v).sum::<f64>();
        // Log-compressed so that any completed step beats any incomplete one by a margin.
        let squash = |v: f64| c.compress * (1.0 + v / c.compress).ln();
        let (timing, state) = (squash(timing), squash(state));
        let cost = timing + structure + state + contact + size;
        Evaluation {
            cost: if cost.is_finite() {
                cost
            } else {
                f64::INFINITY
            },
            timing,
            structure,
            state,
            contact,
            size,
            track: 0.0,
            summary,
        }
    }
}

/// The outcome of [`tune`].
#[derive(Clone, Debug)]
pub struct TuneResult {
    /// Best variables.
    pub x: Vec<f64>,
    /// Its evaluation.
    pub best: Evaluation,
    /// Cost after each run.
    pub history: Vec<f64>,
    /// Total simulations.
    pub evals: usize,
}

/// Minimise [`Problem::cost`] by Nelder–Mead with restarts (see the module docs).
/// `progress` is called after each run with (run, cost).
pub fn tune(
    problem: &Problem,
    x0: Option<&[f64]>,
    mut progress: impl FnMut(usize, Option<f64>, f64),
) -> Result<TuneResult> {
    let c = &problem.config;
    let n = problem.dim();
    let mut x = x0.map_or_else(|| vec![0.0; n], <[f64]>::to_vec);
    x.resize(n, 0.0);
    let mut history = Vec::new();
    let mut evals = 0;
    let mut stages: Vec<Option<f64>> = c.horizons.iter().map(|h| Some(*h)).collect();
    if problem.reference.is_none() {
        stages.clear();
    }
    stages.push(None);
    let mut run_no = 0;
    for horizon in stages {
        let mut f = problem.cost_to(&x, horizon);
        evals += 1;
        let mut step = c.step;
        for _ in 0..c.restarts {
            let r = minimize(
                |v| problem.cost_to(v, horizon),
                &x,
                &NelderMeadOptions {
                    step,
                    max_evals: c.evals_per_run,
                    f_tol: 1e-9,
                    x_tol: 1e-6,
                },
            );
            evals += r.evals;
            if r.f <= f {
                x = r.x;
                f = r.f;
            }
            history.push(f);
            progress(run_no, horizon, f);
            run_no += 1;
            step *= 0.5;
        }
    }
    let best = problem.evaluate(&x)?;
    Ok(TuneResult {
        x,
        best,
        history,
        evals,
    })
}
