//! The simulation entry point on bounded random inputs decoded from the bytes: parameters
//! (each Table A1 value × [0.5, 2], foot triangle closed by setting C, γ from the geometry),
//! a perturbed start of `fixtures::synthetic_step()` in any phase, constant moments, and an
//! integrator; `simulate` with `t_max = 0.2`. It must never panic: bad inputs are an `Err`,
//! everything the body does is a `Status`.
#![no_main]

use gait_core::onyshko_winter::{FootGeometry, Moments, OnyshkoWinter, Phase, Q};
use gait_core::schedule::MomentSchedule;
use gait_core::simulate::fixtures::synthetic_step;
use gait_core::simulate::{simulate, ImpactModel, IntegratorChoice, Recording, SimOptions};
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
}

fuzz_target!(|data: &[u8]| {
    let mut b = Bytes(data);
    let (base_model, base_schedule, mut start) = synthetic_step();
    let MomentSchedule::Constant {
        moments: base_moments,
    } = base_schedule
    else {
        return;
    };

    let mut params = base_model.params().clone();
    for (name, value) in params.clone().entries() {
        if matches!(name, "C" | "gamma") {
            continue;
        }
        let factor = 0.5 * 4f64.powf(b.unit()); // [0.5, 2]
        let _ = params.set(name, value * factor);
    }
    let foot = FootGeometry::new(&params);
    params.heel_to_foot_cg = foot.heel_to_cg();
    params.gamma = foot.cg_angle();
    let Ok(model) = OnyshkoWinter::new(params) else {
        return; // e.g. beta ≥ alpha after scaling: rejected, which is the point
    };

    start.phase = Phase::ALL[usize::from(b.byte() % 4)];
    for th in &mut start.theta {
        *th += 0.3 * b.sym();
    }
    for om in &mut start.omega {
        *om += 3.0 * b.sym();
    }
    start.s += 0.1 * b.sym();
    let mut moments = base_moments;
    for m in &mut moments {
        *m += 200.0 * b.sym();
    }
    let schedule = MomentSchedule::Constant { moments };

    let q = Q::from(start.theta);
    let qd = Q::from(start.omega);
    for phase in Phase::ALL {
        if let Ok(qdd) = model.accelerations(phase, &q, &qd, &Moments::from(moments), start.s) {
            let _ = qdd.iter().all(|v| v.is_finite());
        }
    }

    let integrator = match b.byte() % 3 {
        0 => IntegratorChoice::Dopri5 {
            rtol: 10f64.powf(-3.0 - 6.0 * b.unit()),
            atol: 1e-9,
            h_max: 5e-3,
        },
        1 => IntegratorChoice::Rk4 {
            h: 10f64.powf(-4.0 + 1.5 * b.unit()),
        },
        _ => IntegratorChoice::Euler {
            h: 10f64.powf(-4.0 + b.unit()),
        },
    };
    let flags = b.byte();
    let options = SimOptions {
        integrator,
        t_max: 0.2,
        recording: if flags & 1 == 0 {
            Recording::None
        } else {
            Recording::Steps
        },
        impact: if flags & 2 == 0 {
            ImpactModel::Momentum
        } else {
            ImpactModel::ZeroVelocity
        },
        strict_contacts: flags & 4 != 0,
        track_peak_grf: flags & 8 != 0,
        max_steps: 20_000,
        ..SimOptions::default()
    };
    match simulate(&model, &schedule, &start, &options) {
        Ok(result) => {
            let _ = result.summary.status.name();
            let _ = result.summary.event_table();
            if !result.trajectory.samples.is_empty() {
                let _ = result.trajectory.derived(&model, &schedule, start.s);
            }
        }
        Err(e) => {
            let _ = e.to_string();
        }
    }
});
