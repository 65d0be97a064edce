//! One simulated step through all four transitions (the synthetic step of
//! `simulate::fixtures`, 0.278 s, LTO → RFF → RHO → LHS) with each integrator; recording off.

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

criterion_group!(benches, one_step);
criterion_main!(benches);
