//! Closed-loop tracking of Winter's walk: the seed of the shipped open-loop moments.
//!
//! Open-loop moment histories of an unstable 7-segment chain are hard to tune from scratch
//! (the paper's authors did it by hand; a CMA-ES search from Winter's moments found only a
//! collapsed step). This module finds a walking step in closed loop first:
//!
//! `M_j(t) = M_j^W(t) + K_p,j (φ_j^ref − φ_j) + K_d,j (φ̇_j^ref − φ̇_j)`
//!
//! with `M^W` the feed-forward (in [`super::pipeline`] Winter's moments as phase-relative
//! histories, corrected by CMA-ES), `φ_j = θ_distal − θ_proximal`
//! joint j's relative angle in the sign of the paper's moment terms (+M on the distal
//! segment, −M on the proximal one, so the PD term does positive work toward the reference),
//! and the reference `θ^ref(t)` Winter's kinematics ([`super::driven::Reference`], a Fourier
//! fit of Table A.3; model time t ↔ right frame 28 + 34.5 t / T, left = right half a stride
//! later) blended from the actual initial state: `θ^ref = W(t) + (e + ė t) σ(t/τ)`,
//! `σ(u) = 1 − 3u² + 2u³` on [0, 1] (0 after), `e = θ(0) − W(0)`, `ė = θ̇(0) − Ẇ(0)`.
//! In Phase 4 the right foot's coordinate is measured from the toe (θ1 = φ + α instead of
//! φ + β); in Phase 3 the foot is fixed and the ankle term uses the actual θ1.
//!
//! The rotation of the whole body about its pivot (heel, toe) is not actuated: it follows
//! from the dynamics, as in the open-loop model.
//!
//! The moments applied along the closed-loop step, tabulated per phase against the time
//! since the phase began ([`applied_phase_tables`]), are exactly consistent with the
//! simulator's dynamics; played back open loop they reproduce the step up to the growth of
//! interpolation error, and [`super::phased`] polishes them into the shipped default.

use serde::Serialize;

use super::driven::Reference;
use super::phased::PhaseRows;
use super::winter::{WinterData, HALF_STRIDE_FRAMES, HCR};
use crate::error::Result;
use crate::onyshko_winter::{Moments, OnyshkoWinter, Params, Phase, JOINTS, N_MOMENTS, Q};
use crate::schedule::MomentSchedule;
#[cfg(doc)]
use crate::simulate::Recording;
use crate::simulate::{
    simulate_with_feedback, InitialState, MomentFeedback, SimOptions, SimResult,
};

/// Gains and timing of the tracking controller.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TrackingConfig {
    /// Model time of Winter's half stride (s).
    pub step_time: f64,
    /// Proportional gains per joint, [`Moments`] order (N·m/rad).
    pub kp: [f64; N_MOMENTS],
    /// Derivative gains per joint (N·m·s/rad).
    pub kd: [f64; N_MOMENTS],
    /// Blend time τ from the initial state onto Winter's reference (s).
    pub blend: f64,
    /// Factor on the right leg's gains (ankle, knee, hip) in Phase 1. Both feet are pinned
    /// and the hips joined by the stiff spring, so six stiff PD loops over-constrain the
    /// closed chain: fighting the closure stretches the spring and pulls the right heel off
    /// the floor. A compliant right leg lets the spring carry the load transfer.
    pub double_support_right_gain: f64,
}

impl Default for TrackingConfig {
    /// Stiff enough to hold the stance leg and HAT (≈ 300 N·m/rad), softer on the swing leg
    /// and on the right leg in double support;
    /// lightly damped: with 20 N·m·s/rad the light feet get modes of a few ms that a history
    /// sampled every 0.5–1 ms does not carry into the open-loop playback.
    fn default() -> Self {
        Self {
            step_time: 0.55,
            kp: [300.0, 300.0, 300.0, 300.0, 100.0, 100.0],
            kd: [6.0, 6.0, 6.0, 6.0, 2.0, 2.0],
            blend: 0.1,
            // 1 pulls the right heel off the floor (−480 N) through Phase 1; 0.3 and 0.2
            // tune worse (RHO at 78 %, a pulling floor after LTO); 0.05 worse timing.
            double_support_right_gain: 0.1,
        }
    }
}

/// PD tracking of Winter's kinematics (see the module docs).
#[derive(Clone, Debug)]
pub struct WinterTracking {
    reference: Reference,
    alpha: f64,
    beta: f64,
    config: TrackingConfig,
    /// Initial offset e = θ(0) − W(0) and its rate ė (Phase 1 coordinates).
    offset: (Q, Q),
    t0: f64,
}

impl WinterTracking {
    /// The controller for a step starting at `initial` (Phase 1).
    pub fn new(
        data: &WinterData,
        params: &Params,
        initial: &InitialState,
        config: TrackingConfig,
    ) -> Self {
        let mut tracking = Self {
            reference: Reference::fit(data),
            alpha: params.alpha,
            beta: params.beta,
            config,
            offset: (Q::zeros(), Q::zeros()),
            t0: initial.t0,
        };
        let (w, wd) = tracking.winter(initial.t0, Phase::DoubleSupport);
        tracking.offset = (Q::from(initial.theta) - w, Q::from(initial.omega) - wd);
        tracking
    }

    /// The gains and timing.
    pub fn config(&self) -> &TrackingConfig {
        &self.config
    }

    /// Winter's kinematics in the model's coordinates of `phase` at time `t`: (θ, θ̇).
    pub fn winter(&self, t: f64, phase: Phase) -> (Q, Q) {
        let rate = HALF_STRIDE_FRAMES / self.config.step_time;
        let f = HCR[0] + rate * (t - self.t0);
        let fl = f + HALF_STRIDE_FRAMES;
        // (Winter segment: 0 foot, 1 leg, 2 thigh, 3 ½HAT; frame) per model segment.
        let src = [(0, f), (1, f), (2, f), (3, f), (2, fl), (1, fl), (0, fl)];
        let mut q = Q::zeros();
        let mut qd = Q::zeros();
        for (i, &(seg, frame)) in src.iter().enumerate() {
            let (y, dy, _) = self.reference.eval(seg, frame);
            q[i] = y;
            qd[i] = dy * rate;
        }
        let flat = self.reference.flat();
        q[0] += if phase == Phase::ToePivot {
            self.alpha
        } else {
            self.beta
        } - flat;
        q[6] += self.alpha - flat;
        (q, qd)
    }

    /// The blended reference (θ^ref, θ̇^ref) at `t` in `phase`'s coordinates.
    pub fn reference(&self, t: f64, phase: Phase) -> (Q, Q) {
        let (mut q, mut qd) = self.winter(t, phase);
        let x = t - self.t0;
        let tau = self.config.blend;
        if tau > 0.0 && x < tau {
            let u = (x / tau).max(0.0);
            let sigma = 1.0 - 3.0 * u * u + 2.0 * u * u * u;
            let sigma_rate = (-6.0 * u + 6.0 * u * u) / tau;
            let (e, ed) = &self.offset;
            q += (e + ed * x) * sigma;
            qd += ed * sigma + (e + ed * x) * sigma_rate;
        }
        (q, qd)
    }
}

impl MomentFeedback for WinterTracking {
    fn moments(&self, t: f64, phase: Phase, q: &Q, qd: &Q) -> Moments {
        let (mut r, mut rd) = self.reference(t, phase);
        if phase == Phase::FootFlat {
            r[0] = q[0];
            rd[0] = 0.0;
        }
        let c = &self.config;
        Moments::from_fn(|j, _| {
            let (distal, proximal) = JOINTS[j];
            let error = (r[distal] - r[proximal]) - (q[distal] - q[proximal]);
            let rate_error = (rd[distal] - rd[proximal]) - (qd[distal] - qd[proximal]);
            let gain = if phase == Phase::DoubleSupport && j < 3 {
                c.double_support_right_gain
            } else {
                1.0
            };
            gain * (c.kp[j] * error + c.kd[j] * rate_error)
        })
    }
}

/// One closed-loop step's applied moments at each recorded sample:
/// `(t, phase, phase start, M)`.
pub type AppliedMoments = Vec<(f64, Phase, f64, [f64; N_MOMENTS])>;

/// Simulate one step under `feedforward` plus `tracking` and evaluate the moments applied at
/// every recorded sample (`options.recording`: [`Recording::Interval`] gives the dense
/// output's states on a grid, so the moments there are exact, not interpolated).
pub fn closed_loop_step(
    model: &OnyshkoWinter,
    feedforward: &MomentSchedule,
    tracking: &WinterTracking,
    initial: &InitialState,
    options: &SimOptions,
) -> Result<(SimResult, AppliedMoments)> {
    let result = simulate_with_feedback(model, feedforward, Some(tracking), initial, options)?;
    let applied = result
        .trajectory
        .samples
        .iter()
        .map(|smp| {
            let q: Q = smp.y.fixed_rows::<7>(0).into_owned();
            let mut qd: Q = smp.y.fixed_rows::<7>(7).into_owned();
            if smp.phase == Phase::FootFlat {
                qd[0] = 0.0;
            }
            let m = feedforward.at(smp.t, smp.phase, smp.phase_start)
                + tracking.moments(smp.t, smp.phase, &q, &qd);
            (smp.t, smp.phase, smp.phase_start, m.into())
        })
        .collect();
    Ok((result, applied))
}

/// How long past its end a phase history is continued (s): see [`applied_phase_tables`].
pub const EXTRAPOLATE: f64 = 0.02;

/// The applied moments as four phase-relative histories (time since the phase began, one row
/// per sample, repeated times dropped); a phase the step never reached holds the last
/// moments met.
///
/// Each history is continued linearly for [`EXTRAPOLATE`] past its last sample (slope over
/// the last ≥ 1 ms), then held: played back open loop, a phase that ends a little later than
/// in closed loop (an event function such as RHO's crossing zero slowly) keeps the trend of
/// its moments instead of freezing them just before the crossing.
pub fn applied_phase_tables(applied: &AppliedMoments) -> [PhaseRows; 4] {
    let mut tables: [PhaseRows; 4] = Default::default();
    for &(t, phase, start, m) in applied {
        let rows = &mut tables[phase.index()];
        let tau = t - start;
        if rows.last().is_none_or(|r| tau > r.0 + 1e-12) {
            rows.push((tau, m));
        }
    }
    let mut last = [0.0; N_MOMENTS];
    for rows in &mut tables {
        let Some(&(tau_end, m_end)) = rows.last() else {
            *rows = vec![(0.0, last), (1.0, last)];
            continue;
        };
        last = m_end;
        let before = rows
            .iter()
            .rev()
            .find(|r| r.0 <= tau_end - 1e-3)
            .copied()
            .unwrap_or(rows[0]);
        let span = tau_end - before.0;
        let slope: [f64; N_MOMENTS] = std::array::from_fn(|j| {
            if span > 0.0 {
                (m_end[j] - before.1[j]) / span
            } else {
                0.0
            }
        });
        for k in 1..=4 {
            let dt = EXTRAPOLATE * k as f64 / 4.0;
            rows.push((
                tau_end + dt,
                std::array::from_fn(|j| m_end[j] + slope[j] * dt),
            ));
        }
    }
    tables
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::onyshko_winter::fixtures::SplitMix;
    use crate::scenario::pipeline::{shipped_schedule, NormalWalkingBuild, TABLE_DT};
    use crate::scenario::STEP_EVENTS;
    use crate::simulate::{simulate, Recording, Status};

    /// Winter's tables as copied into the repository (the Hu fixtures).
    pub(crate) fn winter() -> WinterData {
        WinterData::from_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/src/hu/testdata"))
            .expect("Winter fixtures")
    }

    /// On the reference the PD moments vanish; off it they do negative work on the
    /// displacement (δθ · B M < 0, B the paper's +distal/−proximal map), in every phase.
    #[test]
    fn pd_moments_vanish_on_the_reference_and_restore_off_it() {
        let build = NormalWalkingBuild::new(winter()).unwrap();
        let tracking = &build.tracking;
        let model = &build.model;
        let mut rng = SplitMix(5);
        for phase in [
            Phase::DoubleSupport,
            Phase::HeelPivot,
            Phase::FootFlat,
            Phase::ToePivot,
        ] {
            for k in 0..20 {
                let t = 0.3 * k as f64 / 20.0;
                let (r, mut rd) = tracking.reference(t, phase);
                if phase == Phase::FootFlat {
                    rd[0] = 0.0; // the fixed foot (the simulator holds θ̇1 = 0)
                }
                let on = tracking.moments(t, phase, &r, &rd);
                assert!(on.amax() < 1e-12, "{phase:?} t {t}: {on}");
                let mut dq = Q::from_fn(|_, _| rng.uniform(-0.05, 0.05));
                if phase == Phase::FootFlat {
                    dq[0] = 0.0;
                }
                let m = tracking.moments(t, phase, &(r + dq), &rd);
                let work = dq.dot(&model.moment_forces(phase, &m));
                assert!(work < 0.0, "{phase:?} t {t}: δθ·BM = {work}");
            }
        }
    }

    /// The moments the shipped closed-loop step applied, sampled on the dense output every
    /// [`TABLE_DT`] (2 ms) and played back open loop (cubic splines), give the same step
    /// through RHO: LTO and RFF within 0.1 ms, RHO within 2 ms, angles within 5e-3 rad.
    ///
    /// Why those bounds: the spline's error grows as TABLE_DT⁴ (≈ 1e-6 N·m at 0.5 ms, so
    /// ≈ 3e-4 N·m at 2 ms), and the open-loop chain amplifies it ≈ 1e2 over Phases 1–3. RHO
    /// is a slow crossing of the heel-off criterion, so its time moves most. Measured when
    /// the sampling went from 0.5 to 2 ms: LTO 7e-8 s, RFF 1.4e-5 s, RHO 6.8e-4 s, angles
    /// 2.9e-3 rad (0.5 ms gave ≤ 1e-4 s and ≤ 1e-3 rad, at 4× the knots and ≈ 13 % more
    /// DOPRI5 evaluations in every later simulation of the default).
    #[test]
    fn applied_moments_replay_the_closed_loop_step_open_loop() {
        let build = NormalWalkingBuild::new(winter()).unwrap();
        let shipped = crate::scenario::pipeline::ShippedTuning::embedded().unwrap();
        let closed = build.closed_loop_problem(shipped.closed_generations);
        let x = shipped.x_closed;
        let feedforward = closed.schedule(&x).unwrap();
        let mut o = crate::scenario::default_options();
        o.recording = Recording::Interval { dt: TABLE_DT };
        let (closed_run, applied) = closed_loop_step(
            &build.model,
            &feedforward,
            &build.tracking,
            &build.initial,
            &o,
        )
        .unwrap();
        let playback = shipped_schedule(&applied_phase_tables(&applied)).unwrap();
        let open_run = simulate(&build.model, &playback, &build.initial, &o).unwrap();
        assert_eq!(closed_run.summary.status, Status::Completed);
        let rho = closed_run.summary.event_time(STEP_EVENTS[2]).unwrap();
        for kind in &STEP_EVENTS[..3] {
            let (a, b) = (
                closed_run.summary.event_time(*kind).unwrap(),
                open_run.summary.event_time(*kind).unwrap(),
            );
            let bound = if *kind == STEP_EVENTS[2] { 2e-3 } else { 1e-4 };
            assert!((a - b).abs() < bound, "{kind:?}: {a} vs {b}");
        }
        let mut worst: f64 = 0.0;
        let mut compared = 0;
        for c in closed_run
            .trajectory
            .samples
            .iter()
            .filter(|c| c.t < rho - 1e-3)
        {
            let i = open_run
                .trajectory
                .samples
                .partition_point(|p| p.t < c.t - 1e-12);
            let Some(p) = open_run.trajectory.samples.get(i) else {
                continue;
            };
            if (p.t - c.t).abs() < 1e-12 && p.phase == c.phase {
                worst = worst.max((0..7).map(|i| (c.y[i] - p.y[i]).abs()).fold(0.0, f64::max));
                compared += 1;
            }
        }
        assert!(compared > 100, "{compared} samples compared");
        assert!(
            worst < 5e-3,
            "largest angle difference before RHO {worst} rad"
        );
        assert!(worst > 0.0, "open and closed loop took identical paths");
    }
}
