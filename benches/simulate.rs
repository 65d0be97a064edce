//! One simulated step through all four transitions with each integrator, recording off: the
//! synthetic step of `simulate::fixtures` (0.278 s) and the shipped default scenario
//! (0.555 s), LTO → RFF → RHO → LHS. Also: every event function of a phase at a new state,
//! and a sweep of 64 variants of the default step on 1 and 2 threads.

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use gait_core::integrate::EventFunction;
use gait_core::onyshko_winter::Phase;
use gait_core::schedule::{MomentSchedule, Perturbation, Window};
use gait_core::simulate::events::{watched, Watch};
use gait_core::simulate::fixtures::synthetic_step;
use gait_core::simulate::system::{join, PhaseSystem};
use gait_core::simulate::{simulate, IntegratorChoice, Recording, SimOptions};
use rayon::prelude::*;
use std::hint::black_box;

fn one_step(c: &mut Criterion) {
    let (model, schedule, init) = synthetic_step();
    let mut group = c.benchmark_group("simulate/synthetic_step");
    for (name, integrator) in [
        ("euler_h1e-5", IntegratorChoice::Euler { h: 1e-5 }),
        ("rk4_h1e-4", IntegratorChoice::Rk4 { h: 1e-4 }),
        (
            "dopri5_rtol1e-8",
            IntegratorChoice::Dopri5 {
                rtol: 1e-8,
                atol: 1e-10,
                h_max: 5e-3,
            },
        ),
    ] {
        let options = SimOptions {
            integrator,
            recording: Recording::None,
            ..SimOptions::default()
        };
        group.bench_function(name, |b| {
            b.iter(|| black_box(simulate(&model, &schedule, &init, &options)))
        });
    }
    group.finish();
}

/// The shipped default scenario (0.567 s, all four events), as a user runs it.
fn default_step(c: &mut Criterion) {
    let Ok(sc) = gait_core::scenario::Scenario::normal_walking() else {
        return;
    };
    let Ok(model) = sc.model() else { return };
    let mut group = c.benchmark_group("simulate/default_step");
    for (name, integrator) in [
        ("rk4_h1e-4", IntegratorChoice::Rk4 { h: 1e-4 }),
        (
            "dopri5_rtol1e-8",
            IntegratorChoice::Dopri5 {
                rtol: 1e-8,
                atol: 1e-10,
                h_max: 5e-3,
            },
        ),
        (
            "dopri5_rtol1e-6",
            IntegratorChoice::Dopri5 {
                rtol: 1e-6,
                atol: 1e-8,
                h_max: 5e-3,
            },
        ),
    ] {
        let options = SimOptions {
            integrator,
            recording: Recording::None,
            ..sc.options
        };
        group.bench_function(name, |b| {
            b.iter(|| black_box(simulate(&model, &sc.schedule, &sc.initial, &options)))
        });
    }
    group.finish();
}

/// `simulate/event_functions/phase<n>`: every event function the simulator watches in a
/// phase (transitions, falls, contact diagnostics), at a new state each time, so that the
/// trigonometry and, for the reaction-based ones, one θ̈ solve are included.
fn event_functions(c: &mut Criterion) {
    let Ok(sc) = gait_core::scenario::Scenario::normal_walking() else {
        return;
    };
    let Ok(model) = sc.model() else { return };
    let mut group = c.benchmark_group("simulate/event_functions");
    for phase in Phase::ALL {
        let mut watch = watched(phase, sc.options.fall, false);
        let mut sys = PhaseSystem::new(&model, &sc.schedule, phase, 0.0, sc.initial.s);
        let mut g = vec![0.0; watch.len()];
        let mut n = 0u32;
        group.bench_function(format!("phase{}", phase.number()), |b| {
            b.iter_batched(
                || {
                    n = n.wrapping_add(1);
                    let wobble = 1e-6 * f64::from(n % 1000);
                    let theta = sc.initial.theta.map(|v| v + wobble).into();
                    join(&theta, &sc.initial.omega.into())
                },
                |y| {
                    // One batch, as the simulator asks at every step's end.
                    let _ = black_box(Watch::values(&mut watch, 0.01, &y, &mut sys, &mut g));
                },
                BatchSize::SmallInput,
            )
        });
    }
    group.finish();
}

/// `simulate/sweep64/threads<k>`: 64 variants of the default step (left ankle moment in
/// Phase 1 × 0.7 … 1.3; DOPRI5 rtol 1e-6, as `gaitdyn.sweep` runs it) on a rayon pool of
/// `k` threads. The schedules are built outside the timing.
fn sweep(c: &mut Criterion) {
    let Ok(sc) = gait_core::scenario::Scenario::normal_walking() else {
        return;
    };
    let Ok(model) = sc.model() else { return };
    let options = SimOptions {
        integrator: IntegratorChoice::Dopri5 {
            rtol: 1e-6,
            atol: 1e-8,
            h_max: 5e-3,
        },
        recording: Recording::None,
        ..sc.options
    };
    let variants: Vec<MomentSchedule> = (0..64)
        .filter_map(|i| {
            let p = Perturbation {
                joint: 5,
                window: Window::Phase(Phase::DoubleSupport),
                scale: 0.7 + 0.6 * f64::from(i) / 63.0,
                offset: 0.0,
            };
            sc.schedule.clone().perturbed(vec![p]).ok()
        })
        .collect();
    let mut group = c.benchmark_group("simulate/sweep64");
    group.sample_size(20);
    for threads in [1, 2] {
        let Ok(pool) = rayon::ThreadPoolBuilder::new().num_threads(threads).build() else {
            continue;
        };
        group.bench_function(format!("threads{threads}"), |b| {
            b.iter(|| {
                pool.install(|| {
                    variants
                        .par_iter()
                        .map(|s| {
                            simulate(&model, s, &sc.initial, &options).map(|r| r.summary.step_time)
                        })
                        .collect::<Vec<_>>()
                })
            })
        });
    }
    group.finish();
}

criterion_group!(benches, one_step, default_step, event_functions, sweep);
criterion_main!(benches);
