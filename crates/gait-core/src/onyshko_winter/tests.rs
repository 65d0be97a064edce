//! Independent witnesses for every equation of the 7-segment model.
#![allow(clippy::field_reassign_with_default, clippy::needless_range_loop)]

use super::chain::{Trig, TrigAnchor, N_SEG, ROTATION_REACH};
use super::fixtures::{double_support_s, walking_posture, SplitMix};
use super::model::{cross, Moments, OnyshkoWinter, Q};
use super::params::Params;
use super::phase::{seg, Phase, Point};
use crate::math::Vec2;
use proptest::prelude::*;

fn model() -> OnyshkoWinter {
    OnyshkoWinter::table_a1()
}

/// Model with the hip damper off (energy tests).
fn undamped() -> OnyshkoWinter {
    let mut p = Params::default();
    p.hip_damping = 0.0;
    OnyshkoWinter::new(p).unwrap()
}

/// Table A1 with α chosen so the foot triangle closes exactly (toe on the floor when flat) and
/// C, γ taken from the triangle: lets the Phase 3 ↔ Phase 4 witness be exact.
fn closed_foot() -> OnyshkoWinter {
    let mut p = Params::default();
    p.alpha =
        std::f64::consts::PI - (p.heel_to_ankle * p.beta.sin() / (2.0 * p.ankle_to_foot_cg)).asin();
    let foot = super::foot::FootGeometry::new(&p);
    p.heel_to_foot_cg = foot.heel_to_cg();
    p.gamma = foot.cg_angle();
    OnyshkoWinter::new(p).unwrap()
}

/// State derivative (q̇, q̈) for a test-local RK4.
fn deriv(m: &OnyshkoWinter, phase: Phase, q: &Q, qd: &Q, mo: &Moments, s: f64) -> (Q, Q) {
    let qdd = m.accelerations(phase, q, qd, mo, s).unwrap();
    let mut qd = *qd;
    if phase == Phase::FootFlat {
        qd[0] = 0.0;
    }
    (qd, qdd)
}

/// One classic RK4 step (test-local; the simulator has its own).
fn rk4(m: &OnyshkoWinter, phase: Phase, q: &mut Q, qd: &mut Q, mo: &Moments, s: f64, h: f64) {
    let (k1q, k1v) = deriv(m, phase, q, qd, mo, s);
    let (k2q, k2v) = deriv(
        m,
        phase,
        &(*q + 0.5 * h * k1q),
        &(*qd + 0.5 * h * k1v),
        mo,
        s,
    );
    let (k3q, k3v) = deriv(
        m,
        phase,
        &(*q + 0.5 * h * k2q),
        &(*qd + 0.5 * h * k2v),
        mo,
        s,
    );
    let (k4q, k4v) = deriv(m, phase, &(*q + h * k3q), &(*qd + h * k3v), mo, s);
    *q += h / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
    *qd += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
}

/// d/dt f(θ, θ̇) along the flow: Richardson extrapolation of central differences at ε and ε/2
/// (ε = 1e-4), O(ε⁴).
fn rate_along_flow(f: impl Fn(&Q, &Q) -> f64, q: &Q, qd: &Q, qdd: &Q) -> f64 {
    let central = |eps: f64| {
        (f(&(q + eps * qd), &(qd + eps * qdd)) - f(&(q - eps * qd), &(qd - eps * qdd)))
            / (2.0 * eps)
    };
    let eps = 1e-4;
    (4.0 * central(eps / 2.0) - central(eps)) / 3.0
}

fn start(phase: Phase, m: &OnyshkoWinter) -> (Q, f64) {
    let (q, s) = double_support_s(m);
    if phase == Phase::DoubleSupport {
        (q, s)
    } else {
        let mut q = walking_posture();
        if phase == Phase::ToePivot {
            q[seg::RIGHT_FOOT] = m.params().alpha - 0.3;
        }
        (q, 0.0)
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 10_000, failure_persistence: None, .. ProptestConfig::default() })]
    /// [a_ij] is symmetric positive definite for any angles (it is a Gram matrix plus
    /// positive inertias); checked by Cholesky and by the smallest eigenvalue > 0.
    #[test]
    fn mass_matrix_is_spd(angles in proptest::array::uniform7(-10.0f64..10.0), phase in 1i64..=4) {
        let m = model();
        let phase = Phase::from_number(phase).unwrap();
        let q = Q::from(angles);
        let a = m.mass_matrix(phase, &q);
        prop_assert!((a - a.transpose()).amax() == 0.0);
        let a = if phase == Phase::FootFlat {
            let mut a = a; a[(0, 0)] = 1.0; a
        } else { a };
        let min_eig = a.symmetric_eigenvalues().min();
        prop_assert!(min_eig > 1e-6, "min eigenvalue {min_eig}");
        prop_assert!(a.cholesky().is_some());
    }
}

/// With zero moments and the damper off, total energy along 1 s of RK4 at h = 1e-5 is
/// conserved to < 1e-8 relative in every phase. RK4's local error is O(h⁵ ω⁵) with the
/// stiffest mode ω ≈ 300 rad/s (hip spring on ≈ 3 kg): per step ≈ 1e-13 relative, ≤ 1e-8 over
/// 10⁵ steps even if it all adds up.
#[test]
fn energy_is_conserved_without_moments_and_damping() {
    let m = undamped();
    for phase in Phase::ALL {
        let (mut q, s) = start(phase, &m);
        let mut qd = Q::from([0.3, -0.5, 0.4, 0.1, -0.2, 0.6, -0.4]);
        if phase == Phase::FootFlat {
            qd[0] = 0.0;
        }
        let zero = Moments::zeros();
        let e0 = m.energy(phase, &q, &qd, s);
        let scale = e0.kinetic.abs() + e0.gravitational.abs() + e0.spring.abs();
        let mut worst: f64 = 0.0;
        for _ in 0..100_000 {
            rk4(&m, phase, &mut q, &mut qd, &zero, s, 1e-5);
            let e = m.energy(phase, &q, &qd, s).total();
            worst = worst.max((e - e0.total()).abs() / scale);
        }
        assert!(
            worst < 1e-8,
            "phase {phase}: relative energy drift {worst:e}"
        );
    }
}

/// dE/dt along the dynamics equals the joint-moment power plus the damper power, at random
/// states, with dE/dt from a Richardson-extrapolated central difference along (θ̇, θ̈)
/// (error O(ε⁴) ≈ 1e-12 relative; the stiff hip spring makes plain O(ε²) differences too
/// coarse at random, stretched Phase 1 states); tolerance 1e-7 of the power scale.
#[test]
fn energy_rate_equals_moment_and_damper_power() {
    let m = model();
    let mut rng = SplitMix(7);
    for phase in Phase::ALL {
        let (_, s) = start(phase, &m);
        for _ in 0..200 {
            let (q, mut qd) = rng.state(0.3, 3.0);
            if phase == Phase::FootFlat {
                qd[0] = 0.0;
            }
            let mo = rng.moments(80.0);
            let qdd = m.accelerations(phase, &q, &qd, &mo, s).unwrap();
            let energy = |q: &Q, qd: &Q| m.energy(phase, q, qd, s).total();
            let de_dt = rate_along_flow(energy, &q, &qd, &qdd);
            let power = m.moment_power(phase, &qd, &mo) + m.damper_power(phase, &q, &qd, s);
            let scale = 1.0 + power.abs() + m.damper_power(phase, &q, &qd, s).abs();
            assert!(
                (de_dt - power).abs() < 1e-7 * scale,
                "phase {phase}: dE/dt {de_dt} vs power {power}"
            );
        }
    }
}

/// Newton's second law on the whole body, convention-free: the floor reactions computed by
/// the model equal Σ m_i (a_i + g ŷ) with a_i from second differences of CG positions along
/// an RK4 trajectory (h = 1e-5: the hip-spring mode at ω ≈ 300 rad/s makes the difference
/// error (hω)²/12 ≈ 1e-6 of the oscillating part; round-off 1e-16 m / h² ≈ 1e-6 m/s²;
/// tolerance 1e-3 N on forces of ≈ 800 N, i.e. ≈ 1e-6 relative).
#[test]
fn floor_reactions_obey_newtons_second_law() {
    let m = model();
    let mut rng = SplitMix(11);
    for phase in Phase::ALL {
        let (q0, s) = start(phase, &m);
        let mo = rng.moments(40.0);
        let mut q = q0;
        let mut qd = Q::from([0.2, -0.4, 0.3, 0.05, -0.3, 0.5, -0.2]);
        if phase == Phase::FootFlat {
            qd[0] = 0.0;
        }
        let h = 1e-5;
        let mut cg = Vec::new();
        let mut states = Vec::new();
        for _ in 0..3 {
            cg.push(Point::SEGMENT_CG.map(|p| m.point(phase, p, &q, s)));
            states.push((q, qd));
            rk4(&m, phase, &mut q, &mut qd, &mo, s, h);
        }
        let (qm, qdm) = states[1];
        let qdd = m.accelerations(phase, &qm, &qdm, &mo, s).unwrap();
        let reactions = m.floor_reactions(phase, &qm, &qdm, &qdd, s);
        let g = Vec2::new(0.0, m.params().gravity);
        let masses = m.layout(phase).masses;
        let fd_force = |segs: &[usize]| -> Vec2 {
            segs.iter()
                .map(|&j| masses[j] * ((cg[2][j] - 2.0 * cg[1][j] + cg[0][j]) / (h * h) + g))
                .sum()
        };
        let total = reactions.right + reactions.left.unwrap_or_else(Vec2::zeros);
        let want = fd_force(&[0, 1, 2, 3, 4, 5, 6]);
        assert!(
            (total - want).norm() < 1e-3,
            "phase {phase}: {total} vs {want}"
        );
        if let Some(left) = reactions.left {
            // The left chain alone: floor + spring-damper force on the left hip.
            let spring = m.hip_spring_force(&qm, &qdm, s);
            let want_left = fd_force(&[3, 4, 5, 6]) - spring;
            assert!(
                (left - want_left).norm() < 1e-3,
                "left toe {left} vs {want_left}"
            );
        }
    }
}

/// Euler's law for the whole body about the stance pivot (an independent witness of the
/// Lagrangian equations themselves): dH/dt = Σ r × (−m g ŷ) + moments of the other external
/// forces. Phase 1: about the right heel, with the left-toe reaction and the damper's
/// internal couple −f Δ × Δ̇. Phase 3: segments 2–7 about the right ankle, plus the ankle
/// moment on the shank, −M_ra. dH/dt by a Richardson-extrapolated difference along the flow
/// (error ≈ 1e-12); tolerance 1e-7 of the moment scale.
#[test]
fn angular_momentum_balance_about_the_pivot() {
    let m = model();
    let mut rng = SplitMix(5);
    for phase in Phase::ALL {
        let (_, s) = start(phase, &m);
        for _ in 0..100 {
            let (q, mut qd) = rng.state(0.3, 2.0);
            if phase == Phase::FootFlat {
                qd[0] = 0.0;
            }
            let mo = rng.moments(60.0);
            let qdd = m.accelerations(phase, &q, &qd, &mo, s).unwrap();
            let pivot = match phase {
                Phase::DoubleSupport | Phase::HeelPivot => Vec2::zeros(),
                Phase::FootFlat => m.foot().ankle,
                Phase::ToePivot => Vec2::new(m.foot().heel_toe_length(), 0.0),
            };
            // In Phase 3 the fixed foot has no momentum (θ̇1 = 0, CG fixed).
            let h_of = |q: &Q, qd: &Q| m.angular_momentum(phase, q, qd, s, pivot);
            let dh = rate_along_flow(h_of, &q, &qd, &qdd);
            let layout = m.layout(phase);
            let g = m.params().gravity;
            let mut torque = 0.0;
            for j in 0..N_SEG {
                if phase == Phase::FootFlat && j == seg::RIGHT_FOOT {
                    continue;
                }
                let r = m.point(phase, Point::SEGMENT_CG[j], &q, s) - pivot;
                torque += cross(r, Vec2::new(0.0, -layout.masses[j] * g));
            }
            match phase {
                Phase::DoubleSupport => {
                    let left = m.floor_reactions(phase, &q, &qd, &qdd, s).left.unwrap();
                    torque += cross(m.point(phase, Point::LeftToe, &q, s) - pivot, left);
                    let (gap, gap_rate) = m.hip_gap(&q, &qd, s);
                    torque -= m.params().hip_damping * cross(gap, gap_rate);
                }
                Phase::FootFlat => torque -= mo[0],
                _ => {}
            }
            assert!(
                (dh - torque).abs() < 1e-7 * (1.0 + torque.abs()),
                "phase {phase}: dH/dt {dh} vs torque {torque}"
            );
        }
    }
}

/// Phase 3's heel-off criterion against Phase 4's dynamics: holding the foot flat needs a
/// heel force whose moment about the toe is −M_toe, so releasing it gives exactly
/// θ̈1⁽⁴⁾ = (A⁻¹)₁₁ · M_toe (Phase 4 at the same state, θ1 = α, θ̇1 = 0). With a foot triangle
/// that closes exactly the two models describe the same body: agreement to 1e-9 relative.
#[test]
fn heel_off_moment_matches_toe_pivot_dynamics() {
    let m = closed_foot();
    let mut rng = SplitMix(3);
    for _ in 0..100 {
        let (mut q, mut qd) = rng.state(0.2, 2.0);
        qd[0] = 0.0;
        let mo = rng.moments(60.0);
        let qdd3 = m.accelerations(Phase::FootFlat, &q, &qd, &mo, 0.0).unwrap();
        let m_toe = m.right_foot_moment_about_toe(&q, &qd, &qdd3, &mo);
        q[0] = m.params().alpha;
        let qdd4 = m.accelerations(Phase::ToePivot, &q, &qd, &mo, 0.0).unwrap();
        let a_inv = m.mass_matrix(Phase::ToePivot, &q).try_inverse().unwrap();
        let want = a_inv[(0, 0)] * m_toe;
        assert!(
            (qdd4[0] - want).abs() < 1e-9 * (1.0 + want.abs()),
            "θ̈1 {} vs {}",
            qdd4[0],
            want
        );
    }
}

/// Phase 3's matrix is Phase 2's without row and column 1 (the paper's statement).
#[test]
fn phase3_is_phase2_without_row_and_column_one() {
    let m = model();
    let (c2, c3) = (
        &m.layout(Phase::HeelPivot).coefficients.c,
        &m.layout(Phase::FootFlat).coefficients.c,
    );
    for i in 1..N_SEG {
        for j in 1..N_SEG {
            assert!((c2[(i, j)] - c3[(i, j)]).abs() < 1e-14);
        }
        assert_eq!(c3[(0, i)], 0.0);
    }
}

/// Points: Phase 1 has the left toe at (−S, 0), Phase 3 the right ankle at B·e(β), Phase 4
/// the right toe at (L, 0); segment lengths are preserved at any angles.
#[test]
fn points_follow_the_conventions() {
    let m = model();
    let p = m.params();
    let (q, s) = double_support_s(&m);
    let pts = m.points(Phase::DoubleSupport, &q, s);
    assert!((pts.get(Point::LeftToe) - Vec2::new(-s, 0.0)).norm() < 1e-15);
    assert!(pts.get(Point::RightHeel).norm() < 1e-15);
    assert!((pts.get(Point::RightHip) - pts.get(Point::LeftHip)).norm() < 1e-12);
    let pts3 = m.points(Phase::FootFlat, &q, 0.0);
    assert!(
        (pts3.get(Point::RightAnkle) - p.heel_to_ankle * crate::math::unit(p.beta)).norm() < 1e-15
    );
    let pts4 = m.points(Phase::ToePivot, &q, 0.0);
    assert!(
        (pts4.get(Point::RightToe) - Vec2::new(m.foot().heel_toe_length(), 0.0)).norm() < 1e-15
    );
    for phase in Phase::ALL {
        let pts = m.points(phase, &q, s);
        let d = |a: Point, b: Point| (pts.get(a) - pts.get(b)).norm();
        assert!((d(Point::RightAnkle, Point::RightKnee) - p.shank_length()).abs() < 1e-12);
        assert!((d(Point::LeftKnee, Point::LeftHip) - p.thigh_length()).abs() < 1e-12);
        assert!((d(Point::LeftAnkle, Point::LeftToe) - 2.0 * p.ankle_to_foot_cg).abs() < 1e-12);
        assert!((d(Point::LeftAnkle, Point::LeftHeel) - p.heel_to_ankle).abs() < 1e-12);
        assert!((d(Point::RightAnkle, Point::RightHeel) - p.heel_to_ankle).abs() < 1e-12);
        assert!((d(Point::HatCg, Point::LeftHip) - p.hip_to_hat_cg).abs() < 1e-12);
        // Foot CG midway between ankle and toe on both feet.
        let mid = 0.5 * (pts.get(Point::LeftAnkle) + pts.get(Point::LeftToe));
        assert!((pts.get(Point::LeftFootCg) - mid).norm() < 1e-12);
        let mid = 0.5 * (pts.get(Point::RightAnkle) + pts.get(Point::RightToe));
        assert!(
            (pts.get(Point::RightFootCg) - mid).norm() < 1e-12,
            "phase {phase}"
        );
    }
}

/// Velocities and Jacobians agree with finite differences of positions (ε = 1e-6, central:
/// error ≈ 1e-12 m/s).
#[test]
fn point_velocities_match_finite_differences() {
    let m = model();
    let mut rng = SplitMix(9);
    let (q, qd) = rng.state(0.3, 2.0);
    for phase in Phase::ALL {
        for point in Point::ALL {
            let eps = 1e-6;
            let fd = (m.point(phase, point, &(q + eps * qd), 0.3)
                - m.point(phase, point, &(q - eps * qd), 0.3))
                / (2.0 * eps);
            let v = m.point_velocity(phase, point, &q, &qd);
            assert!((fd - v).norm() < 1e-8, "{phase} {point:?}");
            assert!((m.point_jacobian(phase, point, &q) * qd - v).norm() < 1e-12);
        }
    }
}

/// The hand-written hot path (plain arrays, tree-structured solves) against nalgebra's mass
/// matrix, right side and Cholesky: 1000 random states per phase, agreement to 1e-12 relative
/// (both are backward-stable solves of systems with condition numbers ≈ 1e3).
#[test]
fn fast_path_matches_nalgebra_reference() {
    let m = model();
    let mut rng = SplitMix(17);
    for phase in Phase::ALL {
        for _ in 0..1000 {
            let (q, qd) = rng.state(0.5, 4.0);
            let mo = rng.moments(100.0);
            let fast = m.accelerations(phase, &q, &qd, &mo, 0.31).unwrap();
            let reference = m
                .accelerations_reference(phase, &q, &qd, &mo, 0.31)
                .unwrap();
            let scale = 1.0 + reference.amax();
            assert!(
                (fast - reference).amax() < 1e-12 * scale,
                "phase {phase}: {fast} vs {reference}"
            );
        }
    }
    let mut q = walking_posture();
    q[2] = f64::NAN;
    assert!(m
        .accelerations(Phase::HeelPivot, &q, &Q::zeros(), &Moments::zeros(), 0.0)
        .is_err());
}

/// The AVX2 + FMA build of the hot path agrees with the portable one to rounding, at 4 000
/// random states in every phase: fusing the trigonometry's multiply-adds rounds once
/// instead of twice, so each sine and cosine may move by an ulp (≤ 2.3e-16, as both are
/// within 1.2e-16 of libm), and θ̈ by the conditioning of `[a_ij]` times that (≤ 1e-12 of
/// its largest component, the bound of the tree-against-dense test). The fused
/// trigonometry-and-θ̈ call gives bitwise what the separate fused calls give from a fresh
/// anchor; carried from an anchor 0.9 of the reach away, its trigonometry is within 4.5e-16
/// of the full computation's (two ulps of 1: each within an ulp of the true value, the
/// carried bound being tested in `chain`) and θ̈ within 1e-12 as above. Skipped (passes trivially, with a note) on a CPU
/// without AVX2 and FMA.
#[test]
fn avx2_fma_and_portable_paths_agree_to_rounding() {
    #[cfg(target_arch = "x86_64")]
    {
        if !crate::math::has_avx2_fma() {
            eprintln!("no AVX2 and FMA on this CPU: only the portable path exists here");
            return;
        }
        let m = model();
        let mut rng = SplitMix(23);
        let (mut worst_trig, mut worst_qdd) = (0.0f64, 0.0f64);
        let (mut worst_carried_trig, mut worst_carried) = (0.0f64, 0.0f64);
        for phase in Phase::ALL {
            for _ in 0..1000 {
                let (q, qd) = rng.state(1.0, 5.0);
                let mo = rng.moments(100.0);
                let portable = Trig::new_portable::<false>(&q);
                // SAFETY: AVX2 and FMA checked above.
                let wide = unsafe { Trig::new_avx2(&q) };
                for j in 0..N_SEG {
                    worst_trig = worst_trig
                        .max((portable.sin[j] - wide.sin[j]).abs())
                        .max((portable.cos[j] - wide.cos[j]).abs());
                }
                let a = m.accelerations_portable(phase, &portable, &qd, &mo, 0.31);
                // SAFETY: AVX2 and FMA checked above.
                let b = unsafe { m.accelerations_avx2(phase, &wide, &qd, &mo, 0.31) };
                let mut fused = Trig::PADDING;
                let mut anchor = TrigAnchor::default();
                // SAFETY: AVX2 and FMA checked above.
                let c = unsafe {
                    m.accelerations_and_trig_avx2(
                        phase,
                        &q,
                        &qd,
                        &mo,
                        0.31,
                        &mut fused,
                        &mut anchor,
                    )
                };
                // Near the anchor just set: carried, not computed in full.
                let near = q.map(|t| t + 0.9 * ROTATION_REACH);
                let (mut carried, mut full) = (Trig::PADDING, Trig::PADDING);
                // SAFETY: AVX2 and FMA checked above.
                let e = unsafe {
                    m.accelerations_and_trig_avx2(
                        phase,
                        &near,
                        &qd,
                        &mo,
                        0.31,
                        &mut carried,
                        &mut anchor,
                    )
                };
                assert_eq!(anchor.theta[0], q[0], "the anchor stays where it was");
                let mut fresh = TrigAnchor::default();
                // SAFETY: AVX2 and FMA checked above.
                let f = unsafe {
                    m.accelerations_and_trig_avx2(
                        phase, &near, &qd, &mo, 0.31, &mut full, &mut fresh,
                    )
                };
                let (e, f) = (e.unwrap(), f.unwrap());
                worst_carried = worst_carried.max((e - f).amax() / f.amax());
                for j in 0..N_SEG {
                    worst_carried_trig = worst_carried_trig
                        .max((carried.sin[j] - full.sin[j]).abs())
                        .max((carried.cos[j] - full.cos[j]).abs());
                }
                // SAFETY: AVX2 and FMA checked above.
                let d = unsafe { m.accelerations_q_avx2(phase, &q, &qd, &mo, 0.31) };
                let (a, b, c, d) = (a.unwrap(), b.unwrap(), c.unwrap(), d.unwrap());
                assert_eq!(b.map(f64::to_bits), d.map(f64::to_bits), "phase {phase}");
                assert_eq!(b.map(f64::to_bits), c.map(f64::to_bits), "phase {phase}");
                worst_qdd = worst_qdd.max((a - b).amax() / a.amax());
                assert_eq!(wide.sin.map(f64::to_bits), fused.sin.map(f64::to_bits));
                assert_eq!(wide.cos.map(f64::to_bits), fused.cos.map(f64::to_bits));
            }
        }
        assert!(worst_trig <= 2.3e-16, "trigonometry {worst_trig:e}");
        assert!(
            worst_carried_trig <= 4.5e-16,
            "carried {worst_carried_trig:e}"
        );
        assert!(worst_qdd <= 1e-12, "θ̈ {worst_qdd:e}");
        assert!(worst_carried <= 1e-12, "θ̈ carried {worst_carried:e}");
    }
}

/// The lane-wise heights the event functions use equal the y of the 2-D positions for every
/// named point in every phase, at 1 000 random states each. Both sum the same ≤ 16 products
/// of magnitude ≤ 1 m in another order: rounding ≤ 16 ulps of 1 m ≈ 3.6e-15, so 1e-14.
#[test]
fn heights_equal_the_positions_y() {
    let m = model();
    let mut rng = SplitMix(5);
    let mut worst: f64 = 0.0;
    for phase in Phase::ALL {
        let layout = m.layout(phase);
        for _ in 0..1000 {
            let (q, _) = rng.state(1.0, 0.0);
            let trig = Trig::new(&q);
            for (map, height) in layout.points.iter().zip(&layout.heights) {
                let d = (map.position(&trig, 0.31).y - height.height(&trig, 0.31)).abs();
                worst = worst.max(d);
            }
        }
    }
    assert!(worst <= 1e-14, "worst {worst:e}");
}

/// The lane-wise vertical velocities and accelerations equal the y of the 2-D ones for
/// every named point, and the vertical floor reactions the y of the full ones, in every
/// phase at 1 000 random states each (|θ̇| ≤ 5 rad/s, |θ̈| ≤ 50 rad/s²). Sums of ≤ 16
/// products in another order: velocities ≤ 16 ulps of 5 m/s, accelerations of 50 m/s²
/// (1e-13, 1e-12); the reactions scale those by the ≤ 80 kg carried plus the spring
/// (S_k·Δ ≲ 1e4 N in Phase 1), so 1e-9 N.
#[test]
fn vertical_rates_and_reactions_equal_the_full_ones() {
    let m = model();
    let mut rng = SplitMix(7);
    let (mut worst_v, mut worst_a, mut worst_r): (f64, f64, f64) = (0.0, 0.0, 0.0);
    for phase in Phase::ALL {
        let layout = m.layout(phase);
        for _ in 0..1000 {
            let (q, qd) = rng.state(1.0, 5.0);
            let (_, qdd) = rng.state(0.0, 50.0);
            let trig = Trig::new(&q);
            for (map, height) in layout.points.iter().zip(&layout.heights) {
                worst_v = worst_v.max((map.velocity(&trig, &qd).y - height.rate(&trig, &qd)).abs());
                let a = map.acceleration(&trig, &qd, &qdd).y;
                worst_a = worst_a.max((a - height.second_rate(&trig, &qd, &qdd)).abs());
            }
            let full = m.floor_reactions_trig(phase, &trig, &qd, &qdd, 0.31);
            let (right, left) = m.vertical_floor_reactions_trig(phase, &trig, &qd, &qdd, 0.31);
            worst_r = worst_r.max((full.right.y - right).abs());
            assert_eq!(full.left.is_some(), left.is_some(), "phase {phase}");
            if let (Some(f), Some(l)) = (full.left, left) {
                worst_r = worst_r.max((f.y - l).abs());
            }
        }
    }
    assert!(worst_v <= 1e-13, "velocity {worst_v:e}");
    assert!(worst_a <= 1e-12, "acceleration {worst_a:e}");
    assert!(worst_r <= 1e-9, "reactions {worst_r:e}");
}
