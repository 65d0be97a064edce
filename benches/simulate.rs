//! One simulated step through all four transitions with each integrator, recording off: the
//! synthetic step of `simulate::fixtures` (0.278 s) and the shipped default scenario
//! (0.567 s), LTO → RFF → RHO → LHS.

use criterion::{criterion_group, criterion_main, Criterion};
use gait_core::simulate::fixtures::synthetic_step;
use gait_core::simulate::{simulate, IntegratorChoice, Recording, SimOptions};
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

criterion_group!(benches, one_step, default_step);
criterion_main!(benches);
