//! Cross-check (a) between the seeds: the nine-segment Newton–Euler model of Hu et al.,
//! configured with the seven-segment geometry of Onyshko & Winter (Table A1, toe merged into
//! the foot by locking the toe joint, `hu::seven_segment`), gives the same single-support
//! (toe pivot) accelerations as the Lagrangian model's Phase 4.
//!
//! Independent witnesses: the two models share no code — the seven-segment equations come
//! from the phasor chain and Lagrange's equations (`onyshko_winter::chain`) solved by a
//! hand-written Cholesky, the nine-segment ones from Newton–Euler with explicit joint forces
//! eliminated by virtual work (`hu::cases`) solved by LU. Positions, energies and the floor
//! reaction are compared as well, so a wrong geometry map cannot hide behind the dynamics.

use gait_core::hu::seven_segment::{
    angles_from_seven, angles_to_seven, body_from_onyshko_winter, moments_from_torques,
    torques_from_moments,
};
use gait_core::hu::{ContactCase, ContactFriction, HuState, Landmark, RawModel};
use gait_core::onyshko_winter::fixtures::SplitMix;
use gait_core::onyshko_winter::{OnyshkoWinter, Params, Phase, Point, Q};

/// A toe-pivot posture: right heel raised (toe→ankle at 2.3 rad, Table A1's flat foot is
/// α = 2.621), right leg behind, left leg swinging ahead, HAT upright.
const TOE_PIVOT_POSTURE: [f64; 7] = [2.3, 1.35, 1.45, 1.57, 1.85, 1.7, 2.5];

fn models() -> (OnyshkoWinter, RawModel, f64) {
    let p = Params::default();
    let ow = OnyshkoWinter::new(p.clone()).unwrap();
    let hu = RawModel::new(&body_from_onyshko_winter(&p).unwrap(), p.gravity).unwrap();
    // The ow toe pivot sits at (L, 0); put the hu toe tip there too.
    let toe_x = ow.foot().heel_toe_length();
    (ow, hu, toe_x)
}

fn random_state(rng: &mut SplitMix) -> (Q, Q) {
    let q = Q::from_fn(|i, _| TOE_PIVOT_POSTURE[i] + rng.uniform(-0.3, 0.3));
    let qd = Q::from_fn(|_, _| rng.uniform(-3.0, 3.0));
    (q, qd)
}

fn hu_state(q: &Q, qd: &Q, toe_x: f64) -> HuState {
    HuState {
        theta: angles_from_seven(q),
        theta_dot: angles_from_seven(qd),
        x_t: toe_x,
        x_t_dot: 0.0,
    }
}

/// The geometry map: every named point of the seven-segment Phase 4 layout, and every CG,
/// where the nine-segment model puts it (m). Both are exact chain sums of ≤ 7 terms of size
/// < 1 m, so agreement to 1e-14 m (≈ 50 ulp) is the rounding level.
#[test]
fn configured_nine_segment_geometry_is_the_seven_segment_one() {
    let (ow, hu, toe_x) = models();
    let mut rng = SplitMix(1);
    let pairs = [
        (Point::RightToe, Landmark::ToeTip),
        (Point::RightAnkle, Landmark::StanceAnkle),
        (Point::RightKnee, Landmark::StanceKnee),
        (Point::RightHip, Landmark::Hip),
        (Point::LeftHip, Landmark::Hip),
        (Point::LeftKnee, Landmark::SwingKnee),
        (Point::LeftAnkle, Landmark::SwingAnkle),
        (Point::LeftToe, Landmark::SwingMtp),
        (Point::LeftHeel, Landmark::SwingHeel),
    ];
    let mut worst: f64 = 0.0;
    for _ in 0..100 {
        let (q, _) = random_state(&mut rng);
        let theta = angles_from_seven(&q);
        for (p7, p9) in pairs {
            let d =
                ow.point(Phase::ToePivot, p7, &q, 0.0) - hu.landmark_position(p9, &theta, toe_x);
            worst = worst.max(d.amax());
        }
        let x = hu.positions(&theta, toe_x);
        // The locked toe + hindfoot pair's mass centre is the seven-segment foot CG.
        let (m0, m1) = (hu.mass_diagonal()[0], hu.mass_diagonal()[2]);
        let foot_cg = (x.fixed_rows::<2>(0) * m0 + x.fixed_rows::<2>(2) * m1) / (m0 + m1);
        worst =
            worst.max((foot_cg - ow.point(Phase::ToePivot, Point::RightFootCg, &q, 0.0)).amax());
        for j in 1..7 {
            let cg7 = ow.point(Phase::ToePivot, Point::SEGMENT_CG[j], &q, 0.0);
            worst = worst.max((x.fixed_rows::<2>(2 * (j + 1)) - cg7).amax());
        }
    }
    println!("largest point / CG difference {worst:.2e} m");
    assert!(worst < 1e-14, "{worst:e}");
}

/// The accelerations. Tolerance 1e-9 relative (max-norm, over 2000 random states with
/// |θ̇| ≤ 3 rad/s and |M| ≤ 100 N·m): both sides solve well-posed linear systems in double
/// precision, so each is within ≈ κ ε of the exact answer. The measured condition numbers
/// (printed) are ≈ 2e3 for the ow mass matrix and ≈ 1.5e4 for the hu mass matrix H_θθ of
/// eq. (24) (its 0.12 kg toe), so κ ε ≈ 3e-12; measured worst 9e-12, a 100× margin. The seven-segment Table A1 foot CG
/// discrepancy (0.17 mm, `onyshko_winter::foot`) does not enter: both models place the CG
/// midway toe–ankle.
#[test]
fn locked_toe_single_support_accelerations_equal_toe_pivot() {
    let (ow, hu, toe_x) = models();
    let mut rng = SplitMix(2024);
    let fr = ContactFriction::frictionless();
    let (mut worst, mut worst_force, mut worst_energy): (f64, f64, f64) = (0.0, 0.0, 0.0);
    let (mut kappa_ow, mut kappa_hu): (f64, f64) = (0.0, 0.0);
    for _ in 0..2000 {
        let (q, qd) = random_state(&mut rng);
        let m = rng.moments(100.0);
        let qdd7 = ow.accelerations(Phase::ToePivot, &q, &qd, &m, 0.0).unwrap();
        let s = hu_state(&q, &qd, toe_x);
        let tau = torques_from_moments(&m);
        assert_eq!(moments_from_torques(&tau), m);
        let locked = hu
            .forward_dynamics_locked_toe(ContactCase::SingleSupportToeFixed, &s, &tau, fr)
            .unwrap();
        let sol = locked.solution;
        // The lock holds and the 9-seg θ̈ maps onto the 7-seg one.
        let lock_gap = (sol.theta_ddot[0] - sol.theta_ddot[1]).abs();
        let qdd9 = angles_to_seven(&sol.theta_ddot);
        let rel = ((qdd9 - qdd7).amax().max(lock_gap)) / qdd7.amax();
        worst = worst.max(rel);
        assert!(
            rel <= 1e-9,
            "relative θ̈ error {rel:e}\nq {q}\nqd {qd}\nm {m}"
        );
        // The floor reaction on the stance toe (ow: Newton's law on all seven segments).
        let r7 = ow
            .floor_reactions(Phase::ToePivot, &q, &qd, &qdd7, 0.0)
            .right;
        let rf = (sol.toe_force() - r7).amax() / r7.amax();
        worst_force = worst_force.max(rf);
        assert!(rf <= 1e-9, "floor reaction {rf:e}");
        // Kinetic and potential energy of the same state.
        let e7 = ow.energy(Phase::ToePivot, &q, &qd, 0.0);
        let e9 = hu.energy(&s.theta, &s.theta_dot, s.x_t, 0.0);
        let re = ((e9.kinetic - e7.kinetic).abs() / e7.kinetic)
            .max((e9.potential - e7.gravitational).abs() / e7.gravitational);
        worst_energy = worst_energy.max(re);
        assert!(re <= 1e-12, "energy {re:e}");
        let a = ow.mass_matrix(Phase::ToePivot, &q);
        let sv = a.singular_values();
        kappa_ow = kappa_ow.max(sv.max() / sv.min());
        // H_θθ = X2ᵀ M X2 + I of eq. (24), the nine-segment fixed-toe mass matrix.
        let x2 = hu.x2(&s.theta);
        let mut mx2 = x2;
        for (r, mi) in hu.mass_diagonal().iter().enumerate() {
            mx2.row_mut(r).scale_mut(*mi);
        }
        let h = x2.transpose() * mx2 + nalgebra::SMatrix::<f64, 8, 8>::from_diagonal(hu.inertias());
        let sv = h.singular_values();
        kappa_hu = kappa_hu.max(sv.max() / sv.min());
    }
    println!(
        "2000 states: worst relative θ̈ difference {worst:.2e}, floor reaction {worst_force:.2e}, \
         energy {worst_energy:.2e}; largest κ: ow mass matrix {kappa_ow:.1e}, hu H_θθ {kappa_hu:.1e}"
    );
}

/// What locking means: without the lock (the toe joint free, τ_21 = 0) the nine-segment
/// accelerations are *not* the seven-segment ones — the cross-check has teeth.
#[test]
fn without_the_lock_the_models_differ() {
    let (ow, hu, toe_x) = models();
    let mut rng = SplitMix(5);
    let (q, qd) = random_state(&mut rng);
    let m = rng.moments(100.0);
    let qdd7 = ow.accelerations(Phase::ToePivot, &q, &qd, &m, 0.0).unwrap();
    let free = hu
        .forward_dynamics(
            ContactCase::SingleSupportToeFixed,
            &hu_state(&q, &qd, toe_x),
            &torques_from_moments(&m),
            ContactFriction::frictionless(),
        )
        .unwrap();
    let rel = (angles_to_seven(&free.theta_ddot) - qdd7).amax() / qdd7.amax();
    println!("free toe joint: relative θ̈ difference {rel:.2e}");
    assert!(rel > 1e-3, "{rel:e}");
}
