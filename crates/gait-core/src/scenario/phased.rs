//! Phase-indexed moment histories and their tuning by CMA-ES (the shipped default).
//!
//! # Schedule
//! The moments are a [`MomentSchedule::PerPhase`] with `relative_time = true`: phase k's
//! table is indexed by the time since phase k began, so when an event comes earlier or later
//! than planned, the next phase still starts at the beginning of its own history (a single
//! time-indexed table would apply moments meant for one phase in another).
//!
//! The base tables come from Winter's moments (`moments_raw.csv`, percent of the nominal step
//! T): phase k's table starts at the nominal start p_k of the phase (0, 8, 13, 57 % of T, the
//! paper's event times) and runs on through the rest of the raw history, so a phase that lasts
//! longer than planned continues with the moments that follow in Winter's data (after 100 %
//! the last row is held).
//!
//! # Variables (42 with the default config)
//! * per phase k and joint j, `knots[k]` offset values δM_kj (units of `moment_unit` N·m,
//!   clamped to ±`max_offset`): a constant for `knots[k] = 1`, else piecewise linear over the
//!   phase's nominal duration (held after); default `[1, 1, 1, 3]` (36 values: Phase 4, the
//!   long single support on the right toe, needs a ramp);
//! * 4 time scales: phase k's table is played `exp(scale_unit · x)` times slower (clamped to
//!   ±`max_log_scale` in the exponent);
//! * offsets of some initial angular velocities (`omega_components`, default θ̇1 and θ̇4;
//!   units of `omega_unit` rad/s), after which the state is made consistent again.
//!
//! # Cost
//! Simulated with DOPRI5 at rtol 1e-6, no recording, the hip-low fall limit raised by
//! `hip_margin` (default 0.3 m: 0.7 m instead of 0.4 m) and the HAT tilt limit lowered to
//! `max_hat_tilt` (0.6 rad), so the tuning prefers upright steps:
//! * `w_missing` per step event missing from the ordered prefix LTO → RFF → RHO → LHS, plus
//!   `w_missing (1 − t_end/(1.5 T))` when the step ended early (falling later is better), plus
//!   `0.2 w_missing · min(h/0.1 m, 2)` with h the left heel's height when the step fell in
//!   Phase 4 (closer to heel strike is better);
//! * timing `Σ ((t − t*)/(σ_t T))²`, σ_t = 2 %, targets 8, 13, 57, 100 % of 0.55 s;
//! * final mirrored-state mismatch (completed steps; see [`super::Mismatch`]);
//! * `w_contact` per contact diagnostic; `w_size Σ x²`;
//! * robustness: a completed candidate is simulated again at each of `robust_rtols` (1e-8,
//!   1e-10; ordinary fall limits) and pays `w_missing` for each run that does not complete;
//! * optional (`w_track > 0`, off by default): tracking of Winter's kinematics and a soft
//!   posture term (hip height, HAT tilt, knee range) on a 5 ms grid. Tried: it did not find a
//!   completing step within the same budget.
//!
//! **Used twice for the shipped default** ([`super::pipeline`]): in closed loop (Winter's
//! moments plus PD tracking, [`PhasedProblem::feedback`]) and to polish the open-loop
//! playback of the moments that step applied. Tuned open loop from Winter's moments alone
//! (the first version of the default, 43 203 simulations) the best step found completed
//! only formally, in a collapsed posture with the left leg through a full turn.
//!
//! Timing and state sums enter as `L ln(1 + r/L)` (L = `compress`).

use serde::Serialize;

use super::cma::{minimize, CmaOptions};
use super::tracking::WinterTracking;
use super::STEP_EVENTS;
use crate::error::{GaitError, Result};
use crate::onyshko_winter::{OnyshkoWinter, Phase, Point, Q};
use crate::schedule::{Interpolation, MomentSchedule, MomentTable, TimeBase};
use crate::simulate::{
    make_consistent, simulate_with_feedback, InitialState, IntegratorChoice, MomentFeedback,
    Recording, SimOptions, Status, Summary,
};

/// One phase's history: `(seconds since the phase began, moments)`.
pub type PhaseRows = Vec<(f64, [f64; 6])>;

/// Settings of the phase-indexed tuning.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PhasedConfig {
    /// Nominal step duration T (s).
    pub step_time: f64,
    /// Target times of LTO, RFF, RHO, LHS (% of T); also the nominal phase boundaries.
    pub targets_percent: [f64; 4],
    /// σ of the timing terms (% of T).
    pub sigma_percent: f64,
    /// Offset knots per joint in each phase (0: no offset; 1: a constant; n ≥ 2: piecewise
    /// linear over the phase's nominal duration, n equally spaced knots, held after).
    pub knots: [usize; 4],
    /// N·m per optimiser unit.
    pub moment_unit: f64,
    /// Largest |offset| (N·m).
    pub max_offset: f64,
    /// Log time scale per optimiser unit.
    pub scale_unit: f64,
    /// Largest |log time scale|.
    pub max_log_scale: f64,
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
    /// Penalty per contact diagnostic.
    pub w_contact: f64,
    /// Weight of Σ x².
    pub w_size: f64,
    /// Scale L of the log compression.
    pub compress: f64,
    /// Extra hip height (m) above the ordinary fall limit while tuning.
    pub hip_margin: f64,
    /// Tracking grid step (s).
    pub track_dt: f64,
    /// σ of the tracking errors (rad).
    pub track_sigma: f64,
    /// Cap of one segment's squared normalised tracking error (also charged per segment for
    /// grid times up to T after the simulation stopped).
    pub track_cap: f64,
    /// Weight of the tracking term (mean over the grid of the summed squared errors); 0
    /// (the default, which the shipped tuning uses) switches tracking and posture off.
    pub w_track: f64,
    /// Weight of the posture term (tracked samples): `((h* − hip)/5 cm)²` below the hip
    /// height h* = `posture_hip`, `((|θ4 − π/2| − 0.3)/0.1)²` beyond 0.3 rad of HAT tilt,
    /// `(excess/0.1)²` of knee flexion θ_thigh − θ_shank outside [−0.15, 1.3] rad.
    pub w_posture: f64,
    /// Hip height below which the posture term charges (m).
    pub posture_hip: f64,
    /// HAT tilt limit (rad) while tuning (the ordinary limit is 1 rad).
    pub max_hat_tilt: f64,
    /// rtols a completed candidate must also complete at.
    pub robust_rtols: Vec<f64>,
    /// CMA-ES settings, one entry per run (each run starts from the previous best).
    pub runs: Vec<CmaOptions>,
    /// Interpolation of the phase histories (linear for Winter's 16 ms frames; a cubic
    /// spline for densely sampled histories such as [`super::tracking`]'s).
    pub interpolation: Interpolation,
    /// Simulation options used while tuning.
    #[serde(skip)]
    pub options: SimOptions,
}

impl Default for PhasedConfig {
    fn default() -> Self {
        let options = SimOptions {
            integrator: IntegratorChoice::Dopri5 {
                rtol: 1e-6,
                atol: 1e-8,
                h_max: 5e-3,
            },
            recording: Recording::None,
            t_max: 1.2,
            track_peak_grf: false,
            ..SimOptions::default()
        };
        Self {
            step_time: 0.55,
            targets_percent: [8.0, 13.0, 57.0, 100.0],
            sigma_percent: 2.0,
            knots: [1, 1, 1, 3],
            moment_unit: 10.0,
            max_offset: 80.0,
            scale_unit: 0.2,
            max_log_scale: 0.8,
            omega_components: vec![0, 3],
            omega_unit: 0.2,
            max_omega_offset: 1.0,
            sigma_theta: 0.05,
            sigma_omega: [1.5, 0.5, 0.5, 0.5, 0.5, 0.5, 1.5],
            w_state: 1.0,
            w_missing: 100.0,
            w_contact: 20.0,
            w_size: 0.05,
            compress: 50.0,
            hip_margin: 0.3,
            w_posture: 1.0,
            posture_hip: 0.75,
            track_dt: 0.005,
            track_sigma: 0.15,
            track_cap: 16.0,
            w_track: 0.0,
            max_hat_tilt: 0.6,
            robust_rtols: vec![1e-8, 1e-10],
            runs: vec![
                CmaOptions {
                    sigma0: 1.0,
                    lambda: 48,
                    max_generations: 600,
                    x_tol: 1e-4,
                    seed: 1,
                },
                CmaOptions {
                    sigma0: 0.3,
                    lambda: 24,
                    max_generations: 600,
                    x_tol: 1e-4,
                    seed: 2,
                },
            ],
            interpolation: Interpolation::Linear,
            options,
        }
    }
}

/// Split a percent-of-step history into the four phase histories (see the module docs).
pub fn base_tables(
    raw: &[(f64, [f64; 6])],
    starts_percent: [f64; 4],
    step_time: f64,
) -> [PhaseRows; 4] {
    let at = |p: f64| -> [f64; 6] {
        let i = raw.partition_point(|r| r.0 <= p);
        if i == 0 {
            return raw[0].1;
        }
        if i >= raw.len() {
            return raw[raw.len() - 1].1;
        }
        let (p0, m0) = raw[i - 1];
        let (p1, m1) = raw[i];
        let w = (p - p0) / (p1 - p0);
        std::array::from_fn(|j| m0[j] * (1.0 - w) + m1[j] * w)
    };
    std::array::from_fn(|k| {
        let ps = starts_percent[k];
        let mut rows = vec![(0.0, at(ps))];
        for &(p, m) in raw {
            if p > ps + 1e-9 {
                rows.push(((p - ps) * step_time / 100.0, m));
            }
        }
        if rows.len() < 2 {
            rows.push((1.0, rows[0].1));
        }
        rows
    })
}

/// A phase-relative [`MomentSchedule::PerPhase`] of four `(s since phase start, moments)`
/// histories (linear interpolation, end values held).
pub fn schedule_of(tables: &[PhaseRows; 4]) -> Result<MomentSchedule> {
    schedule_with(tables, Interpolation::Linear)
}

/// [`schedule_of`] with another interpolation (a [`Interpolation::CubicSpline`] needs ≥ 4 rows
/// per phase).
pub fn schedule_with(
    tables: &[PhaseRows; 4],
    interpolation: Interpolation,
) -> Result<MomentSchedule> {
    let mut phases = Vec::with_capacity(4);
    for rows in tables {
        phases.push(MomentSchedule::Table(MomentTable::new(
            TimeBase::Seconds,
            interpolation,
            rows.iter().map(|r| r.0).collect(),
            rows.iter().map(|r| r.1).collect(),
        )?));
    }
    let phases: [MomentSchedule; 4] = phases
        .try_into()
        .map_err(|_| GaitError::invalid_argument("phases", "need 4"))?;
    MomentSchedule::per_phase(phases, true)
}

/// CSV of four phase histories: `phase,t_s,M_ra_Nm,…,M_la_Nm`, phase 1…4, `t_s` the time since
/// the phase began. Numbers are written in full (shortest round-trip form): the open-loop
/// step amplifies differences of 1e-6 in its inputs to milliseconds at LHS.
pub fn phased_csv(tables: &[PhaseRows; 4]) -> String {
    let mut out = String::from("phase,t_s,M_ra_Nm,M_rk_Nm,M_rh_Nm,M_lh_Nm,M_lk_Nm,M_la_Nm\n");
    for (k, rows) in tables.iter().enumerate() {
        for (t, m) in rows {
            out.push_str(&format!("{},{t}", k + 1));
            for v in m {
                out.push_str(&format!(",{v}"));
            }
            out.push('\n');
        }
    }
    out
}

/// Parse [`phased_csv`] text; `file` names the source in errors.
pub fn parse_phased_csv(text: &str, file: &str) -> Result<[PhaseRows; 4]> {
    let mut tables: [PhaseRows; 4] = Default::default();
    for (n, line) in text.lines().enumerate().skip(1) {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let bad = |reason: String| GaitError::Parse {
            file: file.to_string(),
            line: n + 1,
            column: String::new(),
            reason,
        };
        let v: Vec<f64> = line
            .split(',')
            .map(|s| s.trim().parse::<f64>())
            .collect::<std::result::Result<_, _>>()
            .map_err(|e| bad(e.to_string()))?;
        if v.len() != 8 {
            return Err(bad(format!("{} columns, expected 8", v.len())));
        }
        let k = v[0] as usize;
        if !(1..=4).contains(&k) || v[0] != k as f64 {
            return Err(bad(format!("phase {} not in 1…4", v[0])));
        }
        tables[k - 1].push((v[1], std::array::from_fn(|j| v[2 + j])));
    }
    Ok(tables)
}

/// One evaluation, broken down.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PhasedEvaluation {
    /// Total cost.
    pub cost: f64,
    /// Timing part.
    pub timing: f64,
    /// Missing events and early end.
    pub structure: f64,
    /// Final-state part.
    pub state: f64,
    /// Contact diagnostics part.
    pub contact: f64,
    /// Size part.
    pub size: f64,
    /// Robustness part.
    pub robust: f64,
    /// Tracking part.
    pub track: f64,
    /// Simulation summary (tuning options).
    pub summary: Summary,
}

/// The phase-indexed tuning problem.
#[derive(Clone, Debug)]
pub struct PhasedProblem {
    /// The model.
    pub model: OnyshkoWinter,
    /// Base phase histories.
    pub base: [PhaseRows; 4],
    /// Consistent initial state.
    pub initial: InitialState,
    /// Settings.
    pub config: PhasedConfig,
    /// Optional reference kinematics `[φ_R, θ2…θ6, φ_L]` every `config.track_dt` s from 0
    /// (see [`super::winter::reference_trajectory`]); adds the tracking term.
    pub reference: Option<Vec<[f64; 7]>>,
    /// Optional closed loop: PD tracking of Winter's walk added to the tuned moments
    /// ([`super::tracking`]); `None` (open loop) for the shipped histories.
    pub feedback: Option<WinterTracking>,
}

impl PhasedProblem {
    /// Number of offset variables.
    fn n_offsets(&self) -> usize {
        6 * self.config.knots.iter().sum::<usize>()
    }

    /// Number of variables.
    pub fn dim(&self) -> usize {
        self.n_offsets() + 4 + self.config.omega_components.len()
    }

    /// Nominal duration of phase k (s).
    fn nominal_duration(&self, k: usize) -> f64 {
        let c = &self.config;
        let p = [
            0.0,
            c.targets_percent[0],
            c.targets_percent[1],
            c.targets_percent[2],
            100.0,
        ];
        let end = if k == 3 {
            c.targets_percent[3]
        } else {
            p[k + 1]
        };
        ((end - p[k]) * c.step_time / 100.0).max(1e-3)
    }

    /// The corrected phase histories for variables `x`.
    pub fn tables(&self, x: &[f64]) -> [PhaseRows; 4] {
        let c = &self.config;
        let no = self.n_offsets();
        let mut first = [0usize; 4];
        for k in 1..4 {
            first[k] = first[k - 1] + 6 * c.knots[k - 1];
        }
        std::array::from_fn(|k| {
            let scale = (c.scale_unit * x[no + k])
                .clamp(-c.max_log_scale, c.max_log_scale)
                .exp();
            let nk = c.knots[k];
            let dur = self.nominal_duration(k);
            let val = |j: usize, i: usize| {
                (x[first[k] + j * nk + i] * c.moment_unit).clamp(-c.max_offset, c.max_offset)
            };
            let off = |j: usize, t: f64| -> f64 {
                match nk {
                    0 => return 0.0,
                    1 => return val(j, 0),
                    _ => {}
                }
                let u = (t / dur * (nk - 1) as f64).clamp(0.0, (nk - 1) as f64);
                let i = (u.floor() as usize).min(nk - 2);
                let w = u - i as f64;
                val(j, i) * (1.0 - w) + val(j, i + 1) * w
            };
            let mut rows: PhaseRows = Vec::new();
            let mut push = |t: f64, m: [f64; 6]| {
                rows.push((t * scale, std::array::from_fn(|j| m[j] + off(j, t))));
            };
            let base = &self.base[k];
            for (n, (t, m)) in base.iter().enumerate() {
                push(*t, *m);
                // Knot times of the offset inside this interval, so the offset stays exact.
                if let Some((t1, m1)) = base.get(n + 1) {
                    for i in 1..nk.saturating_sub(1).max(1) + usize::from(nk > 1) {
                        let tk = dur * i as f64 / (nk - 1).max(1) as f64;
                        if nk > 1 && tk > *t + 1e-9 && tk < *t1 - 1e-9 {
                            let w = (tk - t) / (t1 - t);
                            push(tk, std::array::from_fn(|j| m[j] * (1.0 - w) + m1[j] * w));
                        }
                    }
                }
            }
            rows
        })
    }

    /// The corrected histories for variables `x` as a schedule.
    pub fn schedule(&self, x: &[f64]) -> Result<MomentSchedule> {
        schedule_with(&self.tables(x), self.config.interpolation)
    }

    /// The corrected, consistent initial state.
    pub fn initial_state(&self, x: &[f64]) -> Result<InitialState> {
        let c = &self.config;
        if c.omega_components.is_empty() {
            return Ok(self.initial);
        }
        let mut omega = self.initial.omega;
        for (n, &i) in c.omega_components.iter().enumerate() {
            omega[i] += (x[self.n_offsets() + 4 + n] * c.omega_unit)
                .clamp(-c.max_omega_offset, c.max_omega_offset);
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

    /// The feedback as the simulator takes it.
    fn feedback_dyn(&self) -> Option<&dyn MomentFeedback> {
        self.feedback.as_ref().map(|f| f as &dyn MomentFeedback)
    }

    /// Simulate and score `x`.
    pub fn evaluate(&self, x: &[f64]) -> Result<PhasedEvaluation> {
        let schedule = self.schedule(x)?;
        let initial = self.initial_state(x)?;
        let mut o = self.config.options;
        o.fall.min_hip_height += self.config.hip_margin;
        o.fall.max_hat_tilt = o.fall.max_hat_tilt.min(self.config.max_hat_tilt);
        if self.reference.is_some() {
            o.recording = Recording::Interval {
                dt: self.config.track_dt,
            };
        }
        let r = simulate_with_feedback(&self.model, &schedule, self.feedback_dyn(), &initial, &o)?;
        let track = self.tracking(&r.trajectory);
        let mut e = self.score(x, &initial, r.summary);
        e.track = track;
        e.cost += track;
        if e.summary.status == Status::Completed {
            for &rtol in &self.config.robust_rtols {
                let mut o = self.config.options;
                o.integrator = IntegratorChoice::Dopri5 {
                    rtol,
                    atol: rtol * 1e-2,
                    h_max: 5e-3,
                };
                o.fall = self.config.options.fall;
                o.recording = Recording::None;
                let ok = simulate_with_feedback(
                    &self.model,
                    &schedule,
                    self.feedback_dyn(),
                    &initial,
                    &o,
                )
                .is_ok_and(|r| r.summary.status == Status::Completed);
                if !ok {
                    e.robust += self.config.w_missing;
                }
            }
            e.cost += e.robust;
        }
        Ok(e)
    }

    /// The tracking term of a trajectory (0 without a reference): the mean over the grid
    /// `0, dt, …` up to max(T, end) of `Σ_i min(((q_i − ref_i)/σ)², cap)`, grid times up to T
    /// after the end charged `7 cap`.
    pub fn tracking(&self, traj: &crate::simulate::Trajectory) -> f64 {
        let Some(reference) = &self.reference else {
            return 0.0;
        };
        let c = &self.config;
        let p = self.model.params();
        let n_nominal = (c.step_time / c.track_dt).round() as usize + 1;
        let mut sum = 0.0;
        let mut posture = 0.0;
        let mut count = 0usize;
        let mut last_k = None;
        for smp in &traj.samples {
            let kf = ((smp.t - self.initial.t0) / c.track_dt).round();
            if (smp.t - self.initial.t0 - kf * c.track_dt).abs() > 1e-9
                || Some(kf as usize) == last_k
            {
                continue;
            }
            let k = kf as usize;
            last_k = Some(k);
            let q = &smp.y;
            let phi_r = if smp.phase == Phase::ToePivot {
                q[0] - p.alpha
            } else {
                q[0] - p.beta
            };
            let sim = [phi_r, q[1], q[2], q[3], q[4], q[5], q[6] - p.alpha];
            let qq = Q::from_fn(|i, _| q[i]);
            let hip = self
                .model
                .point(smp.phase, Point::RightHip, &qq, self.initial.s)
                .y;
            let sq = |v: f64| v.max(0.0).powi(2);
            let knee = |th: f64, sh: f64| sq(th - sh - 1.3) + sq(-0.15 - (th - sh));
            posture += sq((c.posture_hip - hip) / 0.05)
                + sq(((q[3] - std::f64::consts::FRAC_PI_2).abs() - 0.3) / 0.1)
                + (knee(q[2], q[1]) + knee(q[4], q[5])) / 0.01;
            let r = &reference[k.min(reference.len() - 1)];
            sum += (0..7)
                .map(|i| (((sim[i] - r[i]) / c.track_sigma).powi(2)).min(c.track_cap))
                .sum::<f64>();
            count += 1;
        }
        let total = count.max(n_nominal);
        sum += (total - count) as f64 * 7.0 * c.track_cap;
        (c.w_track * sum + c.w_posture * posture) / total as f64
    }

    /// Cost of `x` (∞ on an error).
    pub fn cost(&self, x: &[f64]) -> f64 {
        self.evaluate(x).map_or(f64::INFINITY, |e| e.cost)
    }

    fn score(&self, x: &[f64], initial: &InitialState, summary: Summary) -> PhasedEvaluation {
        let c = &self.config;
        let mut timing = 0.0;
        let mut found = 0;
        let mut last = f64::NEG_INFINITY;
        for (k, kind) in STEP_EVENTS.iter().enumerate() {
            match summary.event_time(*kind) {
                Some(t) if t >= last => {
                    let pct = 100.0 * (t - initial.t0) / c.step_time;
                    timing += ((pct - c.targets_percent[k]) / c.sigma_percent).powi(2);
                    found += 1;
                    last = t;
                }
                _ => break,
            }
        }
        let mut structure = c.w_missing * (4 - found) as f64;
        let completed = summary.status == Status::Completed && found == 4;
        if !completed {
            let frac = (summary.step_time / (1.5 * c.step_time)).clamp(0.0, 1.0);
            structure += c.w_missing * (1.0 - frac);
            if found == 3 && summary.final_phase == Phase::ToePivot {
                // How far the left heel still is from the floor (m), in units of 10 cm.
                let q = Q::from(summary.final_theta);
                let h = self
                    .model
                    .point(Phase::ToePivot, Point::LeftHeel, &q, initial.s)
                    .y;
                structure += 0.2 * c.w_missing * (h / 0.1).clamp(0.0, 2.0);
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
        let squash = |v: f64| c.compress * (1.0 + v / c.compress).ln();
        let (timing, state) = (squash(timing), squash(state));
        let cost = timing + structure + state + contact + size;
        PhasedEvaluation {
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
            robust: 0.0,
            track: 0.0,
            summary,
        }
    }
}

/// The outcome of [`tune_phased`].
#[derive(Clone, Debug)]
pub struct PhasedResult {
    /// Best variables.
    pub x: Vec<f64>,
    /// Its evaluation.
    pub best: PhasedEvaluation,
    /// Best cost after each run.
    pub history: Vec<f64>,
    /// Total simulations (of the main cost; robustness runs not counted).
    pub evals: usize,
}

/// Minimise [`PhasedProblem::cost`] by the CMA-ES runs of the config, each from the best
/// point so far (the first from `x0` or zero). `progress(run, generation, best)`.
pub fn tune_phased(
    problem: &PhasedProblem,
    x0: Option<&[f64]>,
    mut progress: impl FnMut(usize, usize, f64),
) -> Result<PhasedResult> {
    let n = problem.dim();
    let mut x = x0.map_or_else(|| vec![0.0; n], <[f64]>::to_vec);
    x.resize(n, 0.0);
    let mut f = problem.cost(&x);
    let mut history = Vec::new();
    let mut evals = 1;
    for (run, o) in problem.config.runs.iter().enumerate() {
        let r = minimize(|v| problem.cost(v), &x, o, |g, fb| progress(run, g, fb));
        evals += r.evals;
        if r.f <= f {
            x = r.x;
            f = r.f;
        }
        history.push(f);
    }
    let best = problem.evaluate(&x)?;
    Ok(PhasedResult {
        x,
        best,
        history,
        evals,
    })
}
