//! The simulation entry point on bounded random inputs decoded from the bytes (a stream of
//! 16-bit fractions u ∈ [0, 1] and flag bytes, zeros once the input is exhausted).
//!
//! Bounds of every decoded input:
//!
//! * **Parameters**: each Table A1 value except `C`, `γ` × 0.5·4^u ∈ [0.5, 2]. The foot
//!   triangle is then closed: unless flag bits 0 and 7 are both set,
//!   `α = π − asin(B sin β / 2A)` (the toe back on the floor; when that has no solution `α`
//!   keeps its drawn value), and `C`, `γ` always come from `FootGeometry`. Whatever
//!   `OnyshkoWinter::new` rejects (β ≥ α, a toe off the floor, …) is an `Err`, which is the
//!   point, and ends the input.
//! * **Start**: unless flag bit 1 is set, a sample of the reference step
//!   (`fixtures::synthetic_step()` simulated once with Table A1, LTO → RFF = RHO → LHS in
//!   ≈ 0.28 s, recorded every 1 ms), with its phase and its time as `t0`: picked uniformly
//!   in time, or (flag bit 3) up to `t_max` before one of the reference's phase changes, so
//!   that even a short run crosses a phase boundary; with bit 1 set, the start of the
//!   reference step at `t0 = 0` in any of the four phases (the only way to start in
//!   Phase 3, which the reference passes through in no time). Then θ ± 0.3·a rad,
//!   θ̇ ± 3·a rad/s and S ± 0.1·a m, with the amplitude a ∈ [0, 1] drawn once.
//! * **Moments**: the reference constant moments ± 200·a N·m each (the same a).
//! * **Integrator** (one of four): DOPRI5 with rtol ∈ [1e-9, 1e-3], atol ∈ [1e-12, 1e-6],
//!   h_max ∈ [1e-4, 1e-2] s (log-uniform); RK4 and fixed-step DOPRI5 with h ∈ [1e-4, 3.2e-3]
//!   s; Euler with h ∈ [1e-4, 1e-3] s.
//! * **Options**: `t_max` ∈ [1, 30] ms of simulated time (log-uniform; a whole step is
//!   ≈ 280 ms; the old `t_max = 0.2` cost ≈ 3 ms per input under ASan, see README.md for
//!   the figures now); `max_steps` 20 000 per phase, or (flag bit 4) ∈ [1, 20 000]
//!   log-uniform, so that the step cap is hit too; `max_events` 1000, or 1–8 with flag bit 2
//!   (event chattering); `event_tol` ∈ [1e-14, 1e-6] s; recording none / steps / every
//!   dt ∈ [1e-4, 1e-2] s; either impact model; strict contacts, peak-GRF tracking,
//!   `leg_inverted` and `knee_below_floor` on or off; fall limits `max_hat_tilt`
//!   ∈ [0.05, 1.5] rad and `min_hip_height` ∈ [0, 0.9] m. No wall-clock budget (it would
//!   make the result depend on the machine).
//!
//! Checked: `accelerations` in all four phases and `simulate` never panic (bad inputs are an
//! `Err`, everything the body does is a `Status`); event and sample times are in order and
//! inside `[t0, t0 + t_max]` (but see [`TOLERATE_STALE_FINAL_SAMPLE`]); the summary, event
//! table, JSON and the derived quantities of the recorded samples evaluate; and a second
//! identical `simulate` call gives a bitwise identical result (reproducible).
#![no_main]

use std::sync::OnceLock;

use gait_core::onyshko_winter::{FootGeometry, Moments, OnyshkoWinter, Phase, Q};
use gait_core::schedule::MomentSchedule;
use gait_core::simulate::fixtures::synthetic_step;
use gait_core::simulate::system::split;
use gait_core::simulate::{
    simulate, EventKind, FallCriteria, ImpactModel, InitialState, IntegratorChoice, Recording,
    Sample, SimOptions, SimResult, Status,
};
use libfuzzer_sys::fuzz_target;

/// Reads the bytes as a stream of fractions in [0, 1] (zeros once exhausted).
struct Bytes<'a>(&'a [u8]);

impl Bytes<'_> {
    fn byte(&mut self) -> u8 {
        match self.0.split_first() {
            Some((&b, rest)) => {
                self.0 = rest;
                b
            }
            None => 0,
        }
    }
    fn unit(&mut self) -> f64 {
        f64::from(u16::from_le_bytes([self.byte(), self.byte()])) / f64::from(u16::MAX)
    }
    /// Uniform in [-1, 1].
    fn sym(&mut self) -> f64 {
        2.0 * self.unit() - 1.0
    }
    /// Log-uniform in [lo, hi].
    fn log(&mut self, lo: f64, hi: f64) -> f64 {
        lo * (hi / lo).powf(self.unit())
    }
}

/// The reference step: its model, moments and recorded samples (computed once per process).
struct Reference {
    model: OnyshkoWinter,
    moments: [f64; 6],
    start: InitialState,
    samples: Vec<Sample>,
    /// `(index of the last sample before, time)` of each phase change (LTO, RFF, RHO, LHS).
    changes: Vec<(usize, f64)>,
}

fn reference() -> &'static Reference {
    static REFERENCE: OnceLock<Reference> = OnceLock::new();
    REFERENCE.get_or_init(|| {
        let (model, schedule, start) = synthetic_step();
        let MomentSchedule::Constant { moments } = schedule else {
            unreachable!("the synthetic step has constant moments")
        };
        let options = SimOptions {
            t_max: 0.4,
            recording: Recording::Interval { dt: 1e-3 },
            ..SimOptions::default()
        };
        let result = simulate(&model, &schedule, &start, &options)
            .unwrap_or_else(|e| panic!("the reference step must simulate: {e}"));
        assert_eq!(result.summary.status, Status::Completed, "reference step");
        let samples = result.trajectory.samples;
        let changes: Vec<(usize, f64)> = result
            .summary
            .events
            .iter()
            .filter(|e| e.phase_before != e.phase_after || e.kind == EventKind::LeftHeelStrike)
            .map(|e| {
                let i = samples.iter().rposition(|s| s.t < e.t).unwrap_or(0);
                (i, e.t)
            })
            .collect();
        assert!(!changes.is_empty(), "reference step has phase changes");
        Reference {
            model,
            moments,
            start,
            samples,
            changes,
        }
    })
}

/// A simulator issue this target found (reproducer
/// `regressions/simulate/stale-final-sample-after-abort`), now fixed in `simulator.rs`: when a
/// phase ended with an error from the integration (event chattering, the wall-clock budget,
/// an error in the right-hand side), `simulate` reported the phase's start as the final time
/// and state and appended it as a last sample behind those already recorded. Kept as a
/// switch (false: the time-order check is strict) so the exemption can be restored to
/// reproduce the old behaviour's report.
const TOLERATE_STALE_FINAL_SAMPLE: bool = false;

/// Bit-for-bit equality of two results (`f64` compared by bits, so NaN = NaN).
fn bitwise_equal(a: &SimResult, b: &SimResult) -> bool {
    let same_sample = |x: &Sample, y: &Sample| {
        x.t.to_bits() == y.t.to_bits()
            && x.phase == y.phase
            && x.phase_start.to_bits() == y.phase_start.to_bits()
            && x.y
                .iter()
                .zip(y.y.iter())
                .all(|(u, v)| u.to_bits() == v.to_bits())
    };
    // The summary's Debug text spells every f64 exactly (shortest round trip).
    format!("{:?}", a.summary) == format!("{:?}", b.summary)
        && a.trajectory.samples.len() == b.trajectory.samples.len()
        && a.trajectory
            .samples
            .iter()
            .zip(&b.trajectory.samples)
            .all(|(x, y)| same_sample(x, y))
}

fuzz_target!(|data: &[u8]| {
    let reference = reference();
    let mut b = Bytes(data);
    let flags = b.byte();

    let mut params = reference.model.params().clone();
    for (name, value) in params.clone().entries() {
        if matches!(name, "C" | "gamma") {
            continue;
        }
        let factor = 0.5 * 4f64.powf(b.unit()); // [0.5, 2]
        let _ = params.set(name, value * factor);
    }
    if flags & 0x81 != 0x81 {
        let sin_alpha = params.heel_to_ankle * params.beta.sin() / (2.0 * params.ankle_to_foot_cg);
        if (0.0..=1.0).contains(&sin_alpha) {
            params.alpha = std::f64::consts::PI - sin_alpha.asin();
        }
    }
    let foot = FootGeometry::new(&params);
    params.heel_to_foot_cg = foot.heel_to_cg();
    params.gamma = foot.cg_angle();
    let Ok(model) = OnyshkoWinter::new(params) else {
        return; // e.g. beta ≥ alpha after scaling: rejected, which is the point
    };

    let t_max = b.log(1e-3, 30e-3);
    let samples = &reference.samples;
    let mut start = if flags & 2 == 0 {
        let i = if flags & 8 == 0 {
            // Anywhere in the reference step.
            ((b.unit() * samples.len() as f64) as usize).min(samples.len() - 1)
        } else {
            // Within t_max before one of the reference step's phase changes.
            let changes = &reference.changes;
            let (i_change, t_change) = changes[usize::from(b.byte()) % changes.len()];
            let t_want = t_change - b.unit() * t_max;
            (0..=i_change)
                .rev()
                .find(|&i| samples[i].t <= t_want)
                .unwrap_or(0)
        };
        let smp = samples[i];
        let (q, qd) = split(&smp.y);
        InitialState {
            phase: smp.phase,
            theta: q.into(),
            omega: qd.into(),
            s: reference.start.s,
            t0: smp.t,
        }
    } else {
        InitialState {
            phase: Phase::ALL[usize::from(b.byte() % 4)],
            ..reference.start
        }
    };
    let amplitude = b.unit();
    for th in &mut start.theta {
        *th += 0.3 * amplitude * b.sym();
    }
    for om in &mut start.omega {
        *om += 3.0 * amplitude * b.sym();
    }
    start.s += 0.1 * amplitude * b.sym();
    let mut moments = reference.moments;
    for m in &mut moments {
        *m += 200.0 * amplitude * b.sym();
    }
    let schedule = MomentSchedule::Constant { moments };

    let q = Q::from(start.theta);
    let qd = Q::from(start.omega);
    for phase in Phase::ALL {
        if let Ok(qdd) = model.accelerations(phase, &q, &qd, &Moments::from(moments), start.s) {
            let _ = qdd.iter().all(|v| v.is_finite());
        }
    }

    let integrator = match b.byte() % 4 {
        0 => IntegratorChoice::Dopri5 {
            rtol: b.log(1e-9, 1e-3),
            atol: b.log(1e-12, 1e-6),
            h_max: b.log(1e-4, 1e-2),
        },
        1 => IntegratorChoice::Rk4 {
            h: b.log(1e-4, 10f64.powf(-2.5)),
        },
        2 => IntegratorChoice::Dopri5Fixed {
            h: b.log(1e-4, 10f64.powf(-2.5)),
        },
        _ => IntegratorChoice::Euler {
            h: b.log(1e-4, 1e-3),
        },
    };
    let opts = b.byte();
    let options = SimOptions {
        integrator,
        t_max,
        event_tol: b.log(1e-14, 1e-6),
        impact: if opts & 1 == 0 {
            ImpactModel::Momentum
        } else {
            ImpactModel::ZeroVelocity
        },
        fall: FallCriteria {
            max_hat_tilt: 0.05 + 1.45 * b.unit(),
            min_hip_height: 0.9 * b.unit(),
            knee_below_floor: opts & 2 == 0,
            leg_inverted: opts & 4 != 0,
        },
        recording: match (opts >> 3) % 3 {
            0 => Recording::None,
            1 => Recording::Steps,
            _ => Recording::Interval {
                dt: b.log(1e-4, 1e-2),
            },
        },
        max_steps: if flags & 16 == 0 {
            20_000
        } else {
            b.log(1.0, 20_000.0).round() as u64
        },
        max_events: if flags & 4 == 0 {
            1000
        } else {
            1 + usize::from(b.byte() % 8)
        },
        wall_clock_budget: None,
        track_peak_grf: opts & 32 == 0,
        strict_contacts: opts & 64 != 0,
        stop_at_breakpoints: opts & 128 == 0,
    };

    let first = simulate(&model, &schedule, &start, &options);
    let second = simulate(&model, &schedule, &start, &options);
    match (&first, &second) {
        (Ok(a), Ok(b)) => assert!(bitwise_equal(a, b), "not reproducible: {a:?} then {b:?}"),
        (Err(a), Err(b)) => assert_eq!(a.to_string(), b.to_string(), "not reproducible"),
        _ => panic!("not reproducible: {first:?} then {second:?}"),
    }
    match first {
        Ok(result) => {
            let t_end = start.t0 + options.t_max;
            let inside = |t: f64| t >= start.t0 && t <= t_end;
            let events = &result.summary.events;
            assert!(
                events.iter().all(|e| inside(e.t)) && events.windows(2).all(|w| w[0].t <= w[1].t),
                "event times out of order or outside [{}, {t_end}]: {events:?}",
                start.t0
            );
            let mut samples = &result.trajectory.samples[..];
            if TOLERATE_STALE_FINAL_SAMPLE
                && matches!(
                    result.summary.status,
                    Status::Aborted { .. } | Status::Diverged { .. }
                )
            {
                if let Some((last, rest)) = samples.split_last() {
                    if last.t == last.phase_start {
                        samples = rest;
                    }
                }
            }
            assert!(
                samples.iter().all(|s| inside(s.t)) && samples.windows(2).all(|w| w[0].t <= w[1].t),
                "sample times out of order or outside [{}, {t_end}]: {:?} {:?}",
                start.t0,
                result.summary.status,
                samples.iter().map(|s| s.t).collect::<Vec<_>>()
            );
            let _ = result.summary.status.name();
            let _ = result.summary.event_table();
            let _ = result.summary.to_json();
            if !samples.is_empty() {
                let _ = result.trajectory.derived(&model, &schedule, start.s);
            }
        }
        Err(e) => {
            let _ = e.to_string();
        }
    }
});
