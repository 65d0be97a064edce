//! `onyshko_winter/accelerations/<phase>`: one `[a_ij] θ̈ = b` evaluation (mass matrix, right
//! side, structured Cholesky solve) per phase, at seeded states near the walking posture.

use criterion::{criterion_group, criterion_main, Criterion};
use gait_core::onyshko_winter::fixtures::{double_support_s, SplitMix};
use gait_core::onyshko_winter::{OnyshkoWinter, Phase};
use std::hint::black_box;

fn accelerations(c: &mut Criterion) {
    let model = OnyshkoWinter::table_a1();
    let (_, s) = double_support_s(&model);
    let mut group = c.benchmark_group("onyshko_winter/accelerations");
    for phase in Phase::ALL {
        // A new state at every call, from a ring of 1 024 made beforehand: `iter` has
        // next-to-zero overhead, where `iter_batched` adds ≈ 15–20 ns of moving inputs and
        // outputs per call (measured side by side), a fifth of what is measured here.
        let mut rng = SplitMix(42);
        let inputs: Vec<_> = (0..1024)
            .map(|_| {
                let (q, qd) = rng.state(0.2, 2.0);
                (q, qd, rng.moments(50.0))
            })
            .collect();
        let mut i = 0usize;
        group.bench_function(format!("phase{}", phase.number()), |b| {
            b.iter(|| {
                i = (i + 1) % inputs.len();
                let (q, qd, m) = &inputs[i];
                black_box(model.accelerations(phase, black_box(q), qd, m, s))
            })
        });
    }
    group.finish();
}

fn reactions(c: &mut Criterion) {
    let model = OnyshkoWinter::table_a1();
    let (q, s) = double_support_s(&model);
    let mut rng = SplitMix(1);
    let (_, qd) = rng.state(0.0, 1.0);
    let m = rng.moments(30.0);
    let qdd = model
        .accelerations(Phase::DoubleSupport, &q, &qd, &m, s)
        .unwrap();
    c.bench_function("onyshko_winter/floor_reactions/phase1", |b| {
        b.iter(|| {
            black_box(model.floor_reactions(Phase::DoubleSupport, black_box(&q), &qd, &qdd, s))
        })
    });
    c.bench_function("onyshko_winter/energy/phase1", |b| {
        b.iter(|| black_box(model.energy(Phase::DoubleSupport, black_box(&q), &qd, s)))
    });
}

criterion_group!(benches, accelerations, reactions);
criterion_main!(benches);
