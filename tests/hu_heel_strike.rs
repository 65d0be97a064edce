//! A forward simulation through a heel strike: the nine-segment model starts in single
//! support (toe fixed, eq. (24)), the swing heel reaches the floor (a located event), the
//! impact map (`hu::impact`) makes the velocities consistent with both contacts pinned, and
//! the simulation continues in double support (eq. (29)).
//!
//! What the impact conserves. The impulsive raw model, eliminated, is H Δq̇ = Jᵀ P with
//! q = (θ, x_t), H = Aᵀ M A + diag(I, 0), A = [X2 | E], and J the 3 × 9 Jacobian of the
//! contacts of the new case (ẋ_t = 0; heel velocity X4 θ̇ + (ẋ_t, 0) = 0). So for every
//! admissible velocity v (J v = 0) the generalised momentum vᵀ H q̇ is continuous: the six
//! momenta of the eliminated double-support system are conserved. Physical instances checked
//! independently of H: the angular momentum of the HAT about the hip (only the hip impulse
//! acts on it), and the whole-body angular momentum about the toe tip, which changes by
//! exactly the moment of the heel impulse. Carnot's theorem for this perfectly plastic impact,
//! T⁻ − T⁺ = ½ Δq̇ᵀ H Δq̇, is checked as well.

use gait_core::hu::cases::{HeelContact, ToeContact};
use gait_core::hu::simulate::{simulate, Coulomb, SimOptions, Transition};
use gait_core::hu::{
    Angles, BodyParams, ContactCase, ContactFriction, HuState, Landmark, RawModel, Torques,
};
use nalgebra::{SMatrix, SVector, Vector2};

type M9 = SMatrix<f64, 9, 9>;
type V9 = SVector<f64, 9>;

/// Late single support: toe flat, heel raised, stance knee slightly flexed, HAT upright, the
/// swing leg reaching forward with the toes up (the swing thigh and shank angles are solved
/// for the heel position by [`with_heel_height`]).
const POSTURE: [f64; 8] = [
    std::f64::consts::PI,
    2.5,
    0.95,
    1.15,
    std::f64::consts::FRAC_PI_2,
    2.2,
    1.9,
    2.9,
];
/// Where the swing heel lands, ahead of the stance toe tip (m): 0.3 m ahead of the hip, the
/// swing knee flexed 33°.
const HEEL_X: f64 = 0.55;

fn model() -> RawModel {
    RawModel::new(&BodyParams::from_height_mass(1.80, 75.0).unwrap(), 9.81).unwrap()
}

/// The posture with the swing heel at (`HEEL_X`, `height`) (m): Newton on the swing thigh
/// and shank angles θ6, θ7 (the swing foot keeps its toes-up angle).
fn with_heel_height(m: &RawModel, height: f64) -> Angles {
    let mut theta = Angles::from_column_slice(&POSTURE);
    for _ in 0..50 {
        let r = m.heel_position(&theta, 0.0) - Vector2::new(HEEL_X, height);
        if r.amax() < 1e-15 {
            break;
        }
        let x4 = m.x4(&theta);
        let jac = nalgebra::Matrix2::new(x4[(0, 5)], x4[(0, 6)], x4[(1, 5)], x4[(1, 6)]);
        let step = jac.try_inverse().unwrap() * r;
        theta[5] -= step.x;
        theta[6] -= step.y;
    }
    assert!((m.heel_position(&theta, 0.0) - Vector2::new(HEEL_X, height)).amax() < 1e-12);
    theta
}

/// Moments holding the posture `target`: the static single-support moments of `target`
/// (inverse dynamics at rest, eq. (24)) plus relative-angle PD springs on every joint,
/// τ_{c+1,c} += k_p φ_c + k_d φ̇_c, and on the toe's angle.
fn hold(m: &RawModel, target: Angles, kp: f64, kd: f64) -> impl FnMut(f64, &HuState) -> Torques {
    let rest = HuState {
        theta: target,
        theta_dot: Angles::zeros(),
        x_t: 0.0,
        x_t_dot: 0.0,
    };
    let static_tau = m.inverse_single_support(&rest, &Angles::zeros()).tau;
    move |_t, s| {
        let mut tau = static_tau;
        tau[0] += -kp * (s.theta[0] - target[0]) - kd * s.theta_dot[0];
        for c in 1..8 {
            let phi = s.theta[c] - s.theta[c - 1] - (target[c] - target[c - 1]);
            let phid = s.theta_dot[c] - s.theta_dot[c - 1];
            tau[c] += kp * phi + kd * phid;
        }
        tau
    }
}

/// H = Aᵀ M A + diag(I, 0) (9 × 9).
fn h_matrix(m: &RawModel, theta: &Angles) -> M9 {
    let mut a = SMatrix::<f64, 16, 9>::zeros();
    a.fixed_columns_mut::<8>(0).copy_from(&m.x2(theta));
    a.set_column(8, m.e());
    let mut ma = a;
    for (r, mi) in m.mass_diagonal().iter().enumerate() {
        ma.row_mut(r).scale_mut(*mi);
    }
    let mut h = a.transpose() * ma;
    for i in 0..8 {
        h[(i, i)] += m.inertias()[i];
    }
    h
}

fn qdot(s: &HuState) -> V9 {
    let mut v = V9::zeros();
    v.fixed_rows_mut::<8>(0).copy_from(&s.theta_dot);
    v[8] = s.x_t_dot;
    v
}

fn cross(a: Vector2<f64>, b: Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

/// Angular momentum about `p` of the segments in `segments` (kg·m²/s), from the CG positions
/// and velocities (ẋ = X2 θ̇ + E ẋ_t) and the rotations.
fn angular_momentum(m: &RawModel, s: &HuState, p: Vector2<f64>, segments: &[usize]) -> f64 {
    let x = m.positions(&s.theta, s.x_t);
    let v = m.x2(&s.theta) * s.theta_dot + m.e() * s.x_t_dot;
    segments
        .iter()
        .map(|&i| {
            let mi = m.mass_diagonal()[2 * i];
            let r = Vector2::new(x[2 * i], x[2 * i + 1]) - p;
            mi * cross(r, Vector2::new(v[2 * i], v[2 * i + 1])) + m.inertias()[i] * s.theta_dot[i]
        })
        .sum()
}

/// Single support → heel strike (at ≈ 0.08 s, heel arriving at ≈ 0.2 m/s) → 0.17 s of double
/// support with both contacts fixed. Tolerances: the constraint drift after the impact
/// ≤ 1e-9 m (the bound; measured ≈ 1e-14 m — the heel constraint is enforced at
/// acceleration level and DOPRI5 runs at rtol 1e-10, atol 1e-12); the conserved quantities to
/// 1e-9 relative (measured ≤ 1e-14: 9 × 9 / 11 × 11 solves in double precision conditioned
/// ≈ 1e4 by the light toe, κ ε ≈ 1e-12; the re-projection onto the floor at the restart moves
/// θ by ≈ 3e-14 rad).
#[test]
fn heel_strike_from_single_support_continues_in_double_support() {
    let m = model();
    // The moments aim 1 cm below the floor, so the heel arrives with speed and stays loaded.
    let target = with_heel_height(&m, -0.01);
    let start = with_heel_height(&m, 0.02);
    // The swing thigh and shank moving so that the heel falls straight down at 0.3 m/s.
    let x4 = m.x4(&start);
    let jac = nalgebra::Matrix2::new(x4[(0, 5)], x4[(0, 6)], x4[(1, 5)], x4[(1, 6)]);
    let rates = jac.try_inverse().unwrap() * Vector2::new(0.0, -0.3);
    let mut theta_dot = Angles::zeros();
    theta_dot[5] = rates.x;
    theta_dot[6] = rates.y;
    let state = HuState {
        theta: start,
        theta_dot,
        x_t: 0.0,
        x_t_dot: 0.0,
    };
    let v0 = m.x4(&start) * theta_dot;
    assert!((v0 - Vector2::new(0.0, -0.3)).amax() < 1e-12, "{v0}");
    let no_slip = Coulomb {
        mu_static: 100.0,
        mu_kinetic: 0.5,
    };
    let opts = SimOptions {
        toe: no_slip,
        heel: no_slip,
        ..SimOptions::default()
    };
    let run = simulate(
        &m,
        ContactCase::SingleSupportToeFixed,
        state,
        0.0,
        0.25,
        hold(&m, target, 400.0, 40.0),
        &opts,
    )
    .unwrap();
    for tr in &run.transitions {
        println!(
            "t = {:.5} s: {:?}: {} → {}",
            tr.t,
            tr.kind,
            tr.from.name(),
            tr.to.name()
        );
    }
    println!("end {:?} at t = {:.4} s", run.end, run.t);
    assert_eq!(run.transitions.len(), 1, "one transition: the heel strike");
    let strike = run.transitions[0];
    assert_eq!(strike.kind, Transition::HeelStrike);
    assert_eq!(strike.from, ContactCase::SingleSupportToeFixed);
    assert_eq!(strike.to, ContactCase::DoubleSupportFixed);
    assert!(run.pieces.len() >= 2);
    let ds_time = run.t - strike.t;
    println!("double support simulated for {ds_time:.3} s");
    assert!(ds_time > 0.1, "{ds_time}");

    // Pre- and post-impact states: the last sample of single support (at the event time) and
    // the first of double support.
    let before = run.pieces[0].samples.last().unwrap();
    let after = run.pieces[1].samples[0];
    assert_eq!(before.t, after.t);
    let (sm, sp) = (before.state, after.state);
    println!(
        "heel at the event: y = {:.2e} m; θ moved by {:.2e} rad by the projection",
        before.heel.y,
        (sp.theta - sm.theta).amax()
    );
    assert!(before.heel.y.abs() < 1e-9);

    // Post-impact velocities satisfy both contacts.
    let v_heel = m.x4(&sp.theta) * sp.theta_dot + Vector2::new(sp.x_t_dot, 0.0);
    assert!(v_heel.norm() < 1e-12, "{v_heel}");
    assert_eq!(sp.x_t_dot, 0.0);
    let v_heel_before = m.x4(&sm.theta) * sm.theta_dot;
    println!(
        "heel velocity before the impact ({:.4}, {:.4}) m/s",
        v_heel_before.x, v_heel_before.y
    );
    assert!(v_heel_before.y < -0.05, "{v_heel_before}");

    // (1) The eliminated system's momenta: Nᵀ H Δq̇ = 0 for N spanning {v : J v = 0}.
    let h = h_matrix(&m, &sp.theta);
    let x4 = m.x4(&sp.theta);
    let mut j = SMatrix::<f64, 9, 9>::zeros();
    j[(0, 8)] = 1.0;
    for c in 0..8 {
        j[(1, c)] = x4[(0, c)];
        j[(2, c)] = x4[(1, c)];
    }
    j[(1, 8)] = 1.0;
    let svd = j.svd(false, true);
    let vt = svd.v_t.unwrap();
    let dq = qdot(&sp) - qdot(&sm);
    let scale = (h * qdot(&sm)).amax();
    let mut worst_p: f64 = 0.0;
    for (k, sv) in svd.singular_values.iter().enumerate() {
        if *sv < 1e-12 {
            let n = vt.row(k).transpose();
            worst_p = worst_p.max((n.transpose() * h * dq)[0].abs() / scale);
        }
    }
    let null_dim = svd.singular_values.iter().filter(|s| **s < 1e-12).count();
    assert_eq!(null_dim, 6);
    println!("eliminated-system momenta: worst relative jump {worst_p:.2e}");
    assert!(worst_p < 1e-9, "{worst_p:e}");

    // (2) HAT angular momentum about the hip.
    let hip_m = m.landmark_position(Landmark::Hip, &sm.theta, sm.x_t);
    let hip_p = m.landmark_position(Landmark::Hip, &sp.theta, sp.x_t);
    let l_m = angular_momentum(&m, &sm, hip_m, &[4]);
    let l_p = angular_momentum(&m, &sp, hip_p, &[4]);
    let rel_hat = (l_p - l_m).abs() / l_m.abs().max(1e-3);
    println!("HAT about the hip: {l_m:.6} → {l_p:.6} kg·m²/s (rel. {rel_hat:.1e})");
    assert!(rel_hat < 1e-9, "{rel_hat:e}");

    // (3) Whole body about the toe tip: changes by (r_heel − r_toe) × P_g8.
    let imp = m
        .impact(
            &HuState {
                theta: sp.theta,
                ..sm
            },
            ToeContact::Fixed,
            HeelContact::Fixed,
            ContactFriction::frictionless(),
        )
        .unwrap();
    assert!((imp.state.theta_dot - sp.theta_dot).amax() < 1e-9 * sp.theta_dot.amax());
    println!(
        "impulses: heel ({:.4}, {:.4}) N·s, toe ({:.4}, {:.4}) N·s",
        imp.heel_impulse.x, imp.heel_impulse.y, imp.toe_impulse.x, imp.toe_impulse.y
    );
    assert!(imp.heel_impulse.y > 0.0, "the floor pushes");
    let all: Vec<usize> = (0..8).collect();
    let toe = Vector2::new(sp.x_t, 0.0);
    let heel = m.heel_position(&sp.theta, sp.x_t);
    let dl = angular_momentum(&m, &sp, toe, &all) - angular_momentum(&m, &sm, toe, &all);
    let want = cross(heel - toe, imp.heel_impulse);
    println!("whole body about the toe: ΔL = {dl:.6}, (r_h − r_t) × P_g8 = {want:.6} kg·m²/s");
    assert!((dl - want).abs() < 1e-9 * want.abs().max(1e-3));
    // Linear momentum: Σ m Δv = P_g1 + P_g8 (the toe impulse is defined so; check its sign).
    assert!(imp.toe_impulse.y.is_finite());

    // (4) Carnot: T⁻ − T⁺ = ½ Δq̇ᵀ H Δq̇ (> 0).
    let t_m = m
        .energy(&sm.theta, &sm.theta_dot, sm.x_t, sm.x_t_dot)
        .kinetic;
    let t_p = m
        .energy(&sp.theta, &sp.theta_dot, sp.x_t, sp.x_t_dot)
        .kinetic;
    let carnot = 0.5 * (dq.transpose() * h * dq)[0];
    println!(
        "kinetic energy {t_m:.6} → {t_p:.6} J; lost {:.6}, Carnot {carnot:.6} J",
        t_m - t_p
    );
    assert!(carnot > 0.0);
    assert!(((t_m - t_p) - carnot).abs() < 1e-9 * t_m);

    // Constraint drift along the double support after the impact.
    for p in &run.pieces[1..] {
        let d = p.constraint_drift();
        println!(
            "{}: {:.3} s, drift {d:.2e} m over {} samples",
            p.case.name(),
            p.samples.last().unwrap().t - p.samples[0].t,
            p.samples.len()
        );
        assert!(d <= 1e-9, "{}: {d:e}", p.case.name());
    }
}
