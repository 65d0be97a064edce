//! Where the time of the shipped default step goes at RK4, h = 1e-4 (the `default_step`
//! bench's `rk4_h1e-4`), by timing its parts alone, side by side on the same host:
//!
//! ```text
//! cargo run --release --example time_split
//! ```
//!
//! - `simulate`: the whole step, as the bench runs it (5 570 steps, 22 284 evaluations);
//! - `RK4 steps`: 5 570 bare RK4 steps of the Phase 2 system (no events, no observer);
//! - `right-hand sides`: 22 280 evaluations of that system (moments, θ̈, cache upkeep);
//! - `θ̈ alone`: 22 280 calls of [`OnyshkoWinter::accelerations_and_trig`], each at a state
//!   that depends on the previous result (as the stages of a step do), the trigonometry
//!   carried from an anchor as the simulator carries it;
//! - `schedule`: 22 280 look-ups of the moment table.
//!
//! The differences estimate the events and observer (simulate − RK4 steps), the integrator
//! (RK4 steps − right-hand sides) and the right-hand side's upkeep (right-hand sides − θ̈
//! alone). Each figure is the fastest of eight rounds of 40 repetitions, in ms per step.
//!
//! [`OnyshkoWinter::accelerations_and_trig`]:
//!     gait_core::onyshko_winter::OnyshkoWinter::accelerations_and_trig

use gait_core::integrate::{Integrator, OdeSystem, Rk4};
use gait_core::onyshko_winter::chain::{Trig, TrigAnchor};
use gait_core::onyshko_winter::Phase;
use gait_core::simulate::system::{join, PhaseSystem};
use gait_core::simulate::{simulate, IntegratorChoice, Recording, SimOptions};
use std::hint::black_box;
use std::time::Instant;

const STEPS: usize = 5_570;
const EVALUATIONS: usize = 4 * STEPS;

/// The fastest of eight rounds of 40 runs of `run`, in ms per run.
fn fastest(mut run: impl FnMut()) -> f64 {
    (0..8)
        .map(|_| {
            let start = Instant::now();
            for _ in 0..40 {
                run();
            }
            start.elapsed().as_secs_f64() / 40.0 * 1e3
        })
        .fold(f64::INFINITY, f64::min)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let sc = gait_core::scenario::Scenario::normal_walking()?;
    let model = sc.model()?;
    let options = SimOptions {
        integrator: IntegratorChoice::Rk4 { h: 1e-4 },
        recording: Recording::None,
        ..sc.options
    };
    let (q0, qd0) = (sc.initial.theta.into(), sc.initial.omega.into());
    let y0 = join(&q0, &qd0);
    let system = || PhaseSystem::new(&model, &sc.schedule, Phase::HeelPivot, 0.0, sc.initial.s);

    let whole = fastest(|| {
        black_box(simulate(&model, &sc.schedule, &sc.initial, &options).ok());
    });
    let steps = fastest(|| {
        let mut sys = system();
        let Ok(mut rk4) = Rk4::<14>::new(1e-4) else {
            return;
        };
        if rk4.init(&mut sys, 0.0, &y0).is_err() {
            return;
        }
        for _ in 0..STEPS {
            black_box(rk4.step(&mut sys, 10.0).ok());
        }
    });
    let right_hand_sides = fastest(|| {
        let mut sys = system();
        let (mut y, mut dydt) = (y0, y0);
        for k in 0..EVALUATIONS {
            y[0] = y0[0] + 1e-9 * k as f64 + 1e-20 * dydt[10];
            black_box(sys.rhs(1e-5 * k as f64, &y, &mut dydt).ok());
        }
    });
    let moments = sc.schedule.at(0.01, Phase::HeelPivot, 0.0);
    let accelerations = fastest(|| {
        let (mut q, mut trig, mut anchor) = (q0, Trig::PADDING, TrigAnchor::default());
        for k in 0..EVALUATIONS {
            let qdd = model.accelerations_and_trig(
                Phase::HeelPivot,
                &q,
                &qd0,
                &moments,
                sc.initial.s,
                &mut trig,
                &mut anchor,
            );
            q[0] = q0[0] + 1e-9 * k as f64 + 1e-20 * qdd.map_or(0.0, |a| a[3]);
        }
        black_box(q);
    });
    let schedule = fastest(|| {
        for k in 0..EVALUATIONS {
            black_box(
                sc.schedule
                    .at(black_box(1e-5 * k as f64), Phase::HeelPivot, 0.0),
            );
        }
    });
    let share = |part: f64| 100.0 * part / whole;
    println!("simulate          {whole:.3} ms");
    println!("RK4 steps         {steps:.3} ms");
    println!("right-hand sides  {right_hand_sides:.3} ms");
    println!("θ̈ alone           {accelerations:.3} ms");
    println!("schedule          {schedule:.3} ms");
    println!(
        "shares: θ̈ {:.0} %, right-hand side upkeep {:.0} %, integrator {:.0} %, events and observer {:.0} %",
        share(accelerations),
        share(right_hand_sides - accelerations),
        share(steps - right_hand_sides),
        share(whole - steps)
    );
    Ok(())
}
