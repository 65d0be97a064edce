//! Tables A2 and A3 and the gravity terms of (A5)/(A12), typed from the paper, against the
//! coefficients the generic chain builds from the geometry. Each entry is
//! `(i, j, as printed, as derived)`; where the two differ the entry is a misprint that the
//! derivation confirms, and the test asserts that it differs (so a "fix" to the generic code
//! that reproduced a misprint would fail).
//!
//! Misprints confirmed (model-notes §1):
//! * Table A2 omits `c_57 = 2A[m_t F + m_h(F + G)]` (5.450756 kg·m²).
//! * Table A3 `c_13 = K[m_t + F + …]` should read `K[m_t F + (m_h + m_t + m_s + m_f)(F + G)]`.
//! * Table A3 `c_55 = [m_s E + m_f(D + E)](F + G)²` should read `I_t + m_t G² + (m_s + m_f)(F + G)²`.
//! * Table A3 omits `c_27 = −m_f A (D + E)`.
//! * (A12) `R_1` prints `B` for `C` (and `2A` for `A` in Phase 4) and drops `g·K` on the second
//!   term; `R_2 … R_7` print `c_1i` where the lever sums `c_1i / K` are meant (and `R_2` lacks
//!   `g`); (A5) `C_21`, `C_31` are those lever sums.
//!
//! The foot CG here is the ankle–toe midpoint, so the heel→CG distance `C` in the formulas
//! is the triangle's (0.18908 m), not the printed 0.189; with that, every other entry agrees
//! to 1e-12.
#![allow(clippy::field_reassign_with_default, clippy::needless_range_loop)]

use super::model::OnyshkoWinter;
use super::params::Params;
use super::phase::Phase;

/// One coefficient: `(i, j)` 1-based, printed value (`None` when the table omits a non-zero
/// entry), derived value.
type Entry = (usize, usize, Option<f64>, f64);

fn table_a2(p: &Params, c_heel: f64) -> Vec<Entry> {
    let (a, b, d, e, f, g, h) = (
        p.ankle_to_foot_cg,
        p.heel_to_ankle,
        p.ankle_to_shank_cg,
        p.shank_cg_to_knee,
        p.knee_to_thigh_cg,
        p.thigh_cg_to_hip,
        p.hip_to_hat_cg,
    );
    let (mf, ms, mt, mh) = (p.foot_mass, p.shank_mass, p.thigh_mass, p.hat_mass);
    let (i_f, i_s, i_t, i_h) = (
        p.foot_inertia,
        p.shank_inertia,
        p.thigh_inertia,
        p.hat_inertia,
    );
    let same = |v: f64| (Some(v), v);
    let rows: Vec<(usize, usize, (Option<f64>, f64))> = vec![
        (1, 1, same(mf * c_heel * c_heel + i_f + (ms + mt) * b * b)),
        (1, 2, same(ms * d * b + mt * (d + e) * b)),
        (1, 3, same(mt * f * b)),
        (2, 2, same(i_s + ms * d * d + mt * (d + e).powi(2))),
        (2, 3, same(mt * f * (d + e))),
        (3, 3, same(i_t + mt * f * f)),
        (4, 4, same(i_h + mh * h * h)),
        (4, 5, same(mh * h * (f + g))),
        (4, 6, same(mh * h * (d + e))),
        (4, 7, same(2.0 * mh * h * a)),
        (5, 5, same(i_t + mt * f * f + mh * (f + g).powi(2))),
        (5, 6, same(mt * f * (d + e) + mh * (d + e) * (f + g))),
        // Omitted from Table A2; the left foot pivots on its toe and carries thigh and HAT.
        (5, 7, (None, 2.0 * a * (mt * f + mh * (f + g)))),
        (6, 6, same(i_s + ms * d * d + (mh + mt) * (d + e).powi(2))),
        (6, 7, same(2.0 * (mh + mt) * (d + e) * a + 2.0 * ms * a * d)),
        (7, 7, same(i_f + (0.25 * mf + mh + mt + ms) * 4.0 * a * a)),
    ];
    rows.into_iter()
        .map(|(i, j, (pr, de))| (i, j, pr, de))
        .collect()
}

fn table_a3(p: &Params, k: f64, z: f64) -> Vec<Entry> {
    let (a, d, e, f, g, h) = (
        p.ankle_to_foot_cg,
        p.ankle_to_shank_cg,
        p.shank_cg_to_knee,
        p.knee_to_thigh_cg,
        p.thigh_cg_to_hip,
        p.hip_to_hat_cg,
    );
    let (mf, ms, mt, mh) = (p.foot_mass, p.shank_mass, p.thigh_mass, p.hat_mass);
    let (i_f, i_s, i_t, i_h) = (
        p.foot_inertia,
        p.shank_inertia,
        p.thigh_inertia,
        p.hat_inertia,
    );
    let same = |v: f64| (Some(v), v);
    let mut rows: Vec<(usize, usize, (Option<f64>, f64))> = vec![
        (
            1,
            1,
            same(k * k * (2.0 * ms + 2.0 * mt + mh + mf) + mf * z * z + i_f),
        ),
        (
            1,
            2,
            same(k * (ms * d + (2.0 * mt + mh + ms + mf) * (d + e))),
        ),
        // Printed `K[m_t + F + (…)(F + G)]`: a `+` for a product.
        (
            1,
            3,
            (
                Some(k * (mt + f + (mh + mt + ms + mf) * (f + g))),
                k * (mt * f + (mh + mt + ms + mf) * (f + g)),
            ),
        ),
        (1, 4, same(k * mh * h)),
        (1, 5, same(-k * (mt * g + (ms + mf) * (f + g)))),
        (1, 6, same(-k * (ms * e + mf * (d + e)))),
        (1, 7, same(-k * mf * a)),
        (
            2,
            2,
            same(i_s + ms * d * d + (ms + 2.0 * mt + mh + mf) * (d + e).powi(2)),
        ),
        (
            2,
            3,
            same((mt * f + (mh + mt + ms + mf) * (f + g)) * (d + e)),
        ),
        (2, 4, same(mh * h * (d + e))),
        (2, 5, same(-(mt * g + (ms + mf) * (f + g)) * (d + e))),
        (2, 6, same(-(ms * e + mf * (d + e)) * (d + e))),
        // Omitted from Table A3.
        (2, 7, (None, -mf * a * (d + e))),
        (
            3,
            3,
            same(i_t + mt * f * f + (mh + mt + ms + mf) * (f + g).powi(2)),
        ),
        (3, 4, same(mh * h * (f + g))),
        (3, 5, same(-(mt * g + (ms + mf) * (f + g)) * (f + g))),
        (3, 6, same(-(ms * e + mf * (d + e)) * (f + g))),
        (3, 7, same(-mf * a * (f + g))),
        (4, 4, same(i_h + mh * h * h)),
        (4, 5, same(0.0)),
        (4, 6, same(0.0)),
        (4, 7, same(0.0)),
        // Printed `[m_s E + m_f(D + E)](F + G)²`, not even kg·m².
        (
            5,
            5,
            (
                Some((ms * e + mf * (d + e)) * (f + g).powi(2)),
                i_t + mt * g * g + (ms + mf) * (f + g).powi(2),
            ),
        ),
        (5, 6, same((ms * e + mf * (d + e)) * (f + g))),
        (5, 7, same(mf * a * (f + g))),
        (6, 6, same(i_s + ms * e * e + mf * (d + e).powi(2))),
        (6, 7, same(mf * a * (d + e))),
        (7, 7, same(i_f + mf * a * a)),
    ];
    if k == 0.0 {
        // Phase 3: row 1 vanishes (K = Z = 0) and so does I_f's place in c_11.
        rows.retain(|(i, _, _)| *i != 1);
    }
    rows.into_iter()
        .map(|(i, j, (pr, de))| (i, j, pr, de))
        .collect()
}

/// Gravity levers `Γ_i` (the `g cos θ_i` coefficients of R_i, kg·m), derived, per phase.
fn gravity_levers(p: &Params, phase: Phase, c_heel: f64) -> [f64; 7] {
    let (a, b, d, e, f, g, h) = (
        p.ankle_to_foot_cg,
        p.heel_to_ankle,
        p.ankle_to_shank_cg,
        p.shank_cg_to_knee,
        p.knee_to_thigh_cg,
        p.thigh_cg_to_hip,
        p.hip_to_hat_cg,
    );
    let (mf, ms, mt, mh) = (p.foot_mass, p.shank_mass, p.thigh_mass, p.hat_mass);
    let all_above = 2.0 * ms + 2.0 * mt + mh + mf;
    match phase {
        // (A5): R_1 … R_7 of Phase 1; the right foot's own CG term is handled separately
        // (it has the angle offset γ − β), so index 0 is the `B cos θ1` part only.
        Phase::DoubleSupport => [
            (ms + mt) * b,
            ms * d + mt * (d + e),
            mt * f,
            mh * h,
            mh * (f + g) + mt * f,
            (mh + mt) * (d + e) + ms * d,
            2.0 * a * (mh + mt + ms) + a * mf,
        ],
        _ => {
            let k = match phase {
                Phase::HeelPivot => b,
                Phase::FootFlat => 0.0,
                _ => 2.0 * a,
            };
            let first = match phase {
                Phase::ToePivot => a * mf + k * all_above,
                _ => k * all_above,
            };
            let _ = c_heel;
            [
                first,
                ms * d + (2.0 * mt + mh + ms + mf) * (d + e),
                mt * f + (mh + mt + ms + mf) * (f + g),
                mh * h,
                -(mt * g + (ms + mf) * (f + g)),
                -(ms * e + mf * (d + e)),
                -mf * a,
            ]
        }
    }
}

#[test]
fn generic_coefficients_match_tables_a2_a3_and_name_the_misprints() {
    let model = OnyshkoWinter::table_a1();
    let p = model.params();
    let c_heel = model.foot().heel_to_cg();
    let mut misprints = Vec::new();
    for phase in Phase::ALL {
        let built = &model.layout(phase).coefficients;
        assert!(built.is_cosine_only(1e-12), "phase {phase}: s_ij ≠ 0");
        let entries = match phase {
            Phase::DoubleSupport => table_a2(p, c_heel),
            Phase::HeelPivot => table_a3(p, p.heel_to_ankle, c_heel),
            Phase::FootFlat => table_a3(p, 0.0, 0.0),
            Phase::ToePivot => table_a3(p, 2.0 * p.ankle_to_foot_cg, p.ankle_to_foot_cg),
        };
        let mut listed = [[false; 7]; 7];
        for (i, j, printed, derived) in entries {
            let ours = built.c[(i - 1, j - 1)];
            assert!(
                (ours - derived).abs() < 1e-12,
                "phase {phase} c_{i}{j}: generic {ours} vs derived {derived}"
            );
            assert_eq!(ours, built.c[(j - 1, i - 1)], "c symmetric");
            match printed {
                Some(v) if (v - derived).abs() < 1e-12 => {}
                Some(v) => misprints.push(format!(
                    "phase {phase} c_{i}{j}: printed {v:.6}, derived {derived:.6}"
                )),
                None => misprints.push(format!(
                    "phase {phase} c_{i}{j}: omitted, derived {derived:.6}"
                )),
            }
            listed[i - 1][j - 1] = true;
            listed[j - 1][i - 1] = true;
        }
        // Every entry the tables leave out is zero (Table A2's block structure).
        for i in 0..7 {
            for j in 0..7 {
                if !listed[i][j] {
                    assert!(
                        built.c[(i, j)].abs() < 1e-14,
                        "phase {phase} c_{}{} = {}",
                        i + 1,
                        j + 1,
                        built.c[(i, j)]
                    );
                }
            }
        }
        // Gravity: Γ_i is real (all levers along segment axes) except the right foot's CG.
        let levers = gravity_levers(p, phase, c_heel);
        for (i, want) in levers.iter().enumerate() {
            let mut got = built.gravity_lever[i];
            if i == 0 && matches!(phase, Phase::DoubleSupport | Phase::HeelPivot) {
                // Subtract m_f C e^{i(γ−β)}: R_1's `m_f g C cos(θ1 − β + γ)`.
                let foot = model.foot();
                let cg_in_frame = super::phase::rotate(foot.cg, -p.beta);
                got -= p.foot_mass * cg_in_frame;
                assert!((cg_in_frame.norm() - c_heel).abs() < 1e-15);
            }
            if phase == Phase::FootFlat && i == 0 {
                assert!(got.norm() < 1e-15);
                continue;
            }
            assert!(
                (got.x - want).abs() < 1e-12 && got.y.abs() < 1e-12,
                "phase {phase} Γ_{}: {got} vs {want}",
                i + 1
            );
        }
    }
    // The four misprints of the tables (c_57 of A2; c_13, c_55, c_27 of A3, each in phases
    // 2 and 4, and c_55, c_27 again in Phase 3).
    let expected = [
        "phase 1 (double support) c_57: omitted",
        "phase 2 (heel pivot) c_13: printed",
        "phase 2 (heel pivot) c_27: omitted",
        "phase 2 (heel pivot) c_55: printed",
        "phase 3 (foot flat) c_27: omitted",
        "phase 3 (foot flat) c_55: printed",
        "phase 4 (toe pivot) c_13: printed",
        "phase 4 (toe pivot) c_27: omitted",
        "phase 4 (toe pivot) c_55: printed",
    ];
    assert_eq!(misprints.len(), expected.len(), "{misprints:#?}");
    for (got, want) in misprints.iter().zip(expected.iter()) {
        assert!(got.starts_with(want), "{got} vs {want}");
    }
    // Figures quoted in model-notes §1.
    let c = &model.layout(Phase::HeelPivot).coefficients.c;
    assert!((c[(0, 2)] - 4.009969).abs() < 5e-7, "{}", c[(0, 2)]);
    assert!((c[(4, 4)] - 1.152412).abs() < 5e-7, "{}", c[(4, 4)]);
    assert!((c[(1, 6)] + 0.058483).abs() < 5e-7, "{}", c[(1, 6)]);
    let c1 = &model.layout(Phase::DoubleSupport).coefficients.c;
    assert!((c1[(4, 6)] - 5.450756).abs() < 5e-7, "{}", c1[(4, 6)]);
}
