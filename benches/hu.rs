//! `hu/forward_dynamics/<case>`: one eliminated-constraint forward-dynamics evaluation of the
//! Hu–Lin–Abel–Allaire 9-segment model per contact case (the paper's five and the sixth
//! combination), at seeded states near the standing posture; `hu/inverse_dynamics/stride`:
//! the whole-body ground reactions of Winter's stride (70 frames of inverse dynamics).

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use gait_core::hu::body::BodyParams;
use gait_core::hu::cases::{ContactCase, ContactFriction, HuState};
use gait_core::hu::friction::TanhFriction;
use gait_core::hu::raw::{Angles, RawModel, Torques};
use gait_core::hu::winter_stride::DoubleSupportSplit;
use gait_core::onyshko_winter::fixtures::SplitMix;
use std::hint::black_box;

fn forward_dynamics(c: &mut Criterion) {
    let Ok(body) = BodyParams::from_height_mass(1.8, 75.0) else {
        return;
    };
    let Ok(model) = RawModel::new(&body, 9.81) else {
        return;
    };
    let Ok(law) = TanhFriction::new(0.6, 0.05) else {
        return;
    };
    let friction = ContactFriction {
        toe: &law,
        heel: &law,
    };
    // The standing posture of the `forward_dynamics` doc example (rad).
    let standing = [std::f64::consts::PI, 2.2, 1.3, 1.4, 1.57, 1.8, 1.6, 2.6];
    let mut group = c.benchmark_group("hu/forward_dynamics");
    for case in ContactCase::ALL {
        let mut rng = SplitMix(42);
        group.bench_function(case.name().replace(", ", "_").replace(" ", "_"), |b| {
            b.iter_batched(
                || {
                    let state = HuState {
                        theta: Angles::from_fn(|i, _| standing[i] + 0.1 * rng.uniform(-1.0, 1.0)),
                        theta_dot: Angles::from_fn(|_, _| rng.uniform(-1.0, 1.0)),
                        x_t: 0.0,
                        x_t_dot: 0.1 * rng.uniform(-1.0, 1.0),
                    };
                    (
                        state,
                        Torques::from_fn(|_, _| 30.0 * rng.uniform(-1.0, 1.0)),
                    )
                },
                |(state, tau)| black_box(model.forward_dynamics(case, &state, &tau, friction)),
                BatchSize::SmallInput,
            )
        });
    }
    group.finish();
}

fn inverse_dynamics(c: &mut Criterion) {
    let Ok(stride) = gait_core::hu::fixtures::winter_stride() else {
        return;
    };
    c.bench_function("hu/inverse_dynamics/stride", |b| {
        b.iter(|| black_box(stride.ground_reactions(DoubleSupportSplit::Measured)))
    });
}

criterion_group!(benches, forward_dynamics, inverse_dynamics);
criterion_main!(benches);
