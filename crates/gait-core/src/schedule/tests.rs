//! Tests of the moment schedules: interpolation accuracy, Fourier closed form, perturbation
//! windows, the CLI grammar, CSV errors and serde round trips.

use super::*;
use crate::onyshko_winter::{Moments, Phase};
use crate::GaitError;

const FOURIER_K: usize = 8;

/// Deterministic pseudo-random numbers in [−1, 1) (SplitMix64).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

fn table(interp: Interpolation, x: &[f64], f: impl Fn(usize, f64) -> f64) -> MomentTable {
    let rows = x
        .iter()
        .map(|&t| std::array::from_fn(|j| f(j, t)))
        .collect();
    MomentTable::new(TimeBase::Seconds, interp, x.to_vec(), rows).unwrap()
}

/// Non-uniform knots on [0, 1].
fn uneven_knots() -> Vec<f64> {
    vec![0.0, 0.07, 0.2, 0.21, 0.4, 0.55, 0.8, 0.93, 1.0]
}

fn linear_fn(j: usize, t: f64) -> f64 {
    (j as f64 + 1.0) * 10.0 * t - 3.0 * j as f64
}

// ---------------------------------------------------------------- tables

/// The guessed interval lookup picks the binary search's interval on even, slightly uneven
/// and very uneven knots, at random points, on the knots and one ulp either side of them.
#[test]
fn interval_lookup_matches_binary_search() {
    let mut rng = Rng(3);
    let even: Vec<f64> = (0..=460).map(|i| f64::from(i) * 5e-4).collect();
    let mut grid_plus_end = even.clone();
    grid_plus_end.push(0.2301234);
    let jittered: Vec<f64> = (0..=200)
        .map(|i| f64::from(i) + if i % 200 == 0 { 0.0 } else { 0.3 * rng.next() })
        .collect();
    let geometric: Vec<f64> = (0..60).map(|i| 1.2f64.powi(i) - 1.0).collect();
    for knots in [even, grid_plus_end, jittered, geometric, uneven_knots()] {
        let t = table(Interpolation::Linear, &knots, linear_fn);
        let (first, last) = (knots[0], knots[knots.len() - 1]);
        let reference = |x: f64| {
            knots
                .partition_point(|&k| k <= x)
                .saturating_sub(1)
                .min(knots.len() - 2)
        };
        let mut probes: Vec<f64> = (0..2000)
            .map(|_| first + (last - first) * 0.5 * (rng.next() + 1.0))
            .collect();
        for &k in &knots {
            probes.extend([
                k,
                f64::from_bits(k.to_bits() + 1),
                f64::from_bits(k.to_bits().max(1) - 1),
            ]);
        }
        for x in probes.into_iter().filter(|&x| first < x && x < last) {
            assert_eq!(t.interval(x, first), reference(x), "x = {x:e}");
        }
        assert_eq!(t.interval(f64::NAN, first), 0);
    }
}

/// Linear interpolation of linear data is exact up to rounding: a few flops on values of
/// size ≤ 60 N·m, so 1e-12 N·m is ~100 ulp.
#[test]
fn linear_interpolation_exact_on_linear_data() {
    let tab = table(Interpolation::Linear, &uneven_knots(), linear_fn);
    for k in 0..=1000 {
        let t = f64::from(k) / 1000.0;
        let m = tab.at_time(t);
        for j in 0..6 {
            assert!((m[j] - linear_fn(j, t)).abs() < 1e-12, "t={t} j={j}");
        }
    }
}

/// A natural spline has σ = 0 for linear data (the right-hand side is 6 × a slope difference
/// that vanishes up to rounding), so it reproduces the line; 1e-12 N·m as above.
#[test]
fn cubic_spline_reproduces_linear_data() {
    let tab = table(Interpolation::CubicSpline, &uneven_knots(), linear_fn);
    for k in 0..=1000 {
        let t = f64::from(k) / 1000.0;
        let m = tab.at_time(t);
        for j in 0..6 {
            assert!((m[j] - linear_fn(j, t)).abs() < 1e-12, "t={t} j={j}");
        }
    }
}

/// Value, first and second derivative of interval `i`'s cubic at `dx`.
fn derivs(c: [f64; 4], dx: f64) -> [f64; 3] {
    let [c0, c1, c2, c3] = c;
    [
        c0 + dx * (c1 + dx * (c2 + dx * c3)),
        c1 + dx * (2.0 * c2 + dx * 3.0 * c3),
        2.0 * c2 + 6.0 * c3 * dx,
    ]
}

/// C² continuity at every interior knot (left piece at its end vs right piece at its start),
/// interpolation of the knots, and the natural end conditions s''(x_0) = s''(x_{n−1}) = 0.
/// Data are O(1) N·m on spacings ≥ 0.01 s, so s'' is O(10⁴); rounding in the Thomas solve and
/// in the coefficients is ~1e-16 relative, tolerance 1e-9 relative to each quantity's scale.
#[test]
fn cubic_spline_is_c2_at_knots() {
    let mut rng = Rng(7);
    let x = uneven_knots();
    let vals: Vec<[f64; 6]> = x
        .iter()
        .map(|_| std::array::from_fn(|_| rng.next()))
        .collect();
    let tab = MomentTable::new(
        TimeBase::Seconds,
        Interpolation::CubicSpline,
        x.clone(),
        vals.clone(),
    )
    .unwrap();
    // `[c0, c1, c2, c3]` of joint `j` (pieces are stored by power).
    let joint = |piece: &[[f64; 6]; 4], j: usize| piece.map(|by_power| by_power[j]);
    let pieces: Vec<[[f64; 4]; 6]> = tab
        .pieces()
        .iter()
        .map(|p| std::array::from_fn(|j| joint(p, j)))
        .collect();
    assert_eq!(pieces.len(), x.len() - 1);
    for j in 0..6 {
        let scale = [1.0, 1e2, 1e4];
        for i in 1..x.len() - 1 {
            let h = x[i] - x[i - 1];
            let left = derivs(pieces[i - 1][j], h);
            let right = derivs(pieces[i][j], 0.0);
            for d in 0..3 {
                assert!(
                    (left[d] - right[d]).abs() < 1e-9 * scale[d],
                    "joint {j} knot {i} derivative {d}: {} vs {}",
                    left[d],
                    right[d]
                );
            }
            assert_eq!(tab.at_time(x[i])[j], vals[i][j], "knot value");
        }
        assert_eq!(derivs(pieces[0][j], 0.0)[2], 0.0);
        let n = x.len() - 1;
        let end = derivs(pieces[n - 1][j], x[n] - x[n - 1])[2];
        assert!(end.abs() < 1e-9 * scale[2], "natural end s'' = {end}");
    }
    // The stored derivatives agree with central differences of `at_time` (δ = 1e-5 s:
    // truncation δ²|s'''|/6 ≲ 1e-6, rounding ε/δ ≈ 1e-11 → 1e-4 relative to s' scale 1e2).
    let delta = 1e-5;
    for &t in &[0.1, 0.3, 0.47, 0.7, 0.9] {
        let i = x.partition_point(|&k| k <= t) - 1;
        let fd = (tab.at_time(t + delta) - tab.at_time(t - delta)) / (2.0 * delta);
        for j in 0..6 {
            let exact = derivs(pieces[i][j], t - x[i])[1];
            assert!((fd[j] - exact).abs() < 1e-4 * 1e2, "t={t} j={j}");
        }
    }
}

/// Max interior error of the natural spline of sin(t) on [0.5, 3.5] with spacing h,
/// measured on [1.5, 2.5], where the O(h²) end error (sin'' ≠ 0 at the ends) has decayed by
/// 0.27 per knot over ≥ 10 knots.
fn sin_spline_error(h: f64) -> f64 {
    let n = (3.0 / h).round() as usize;
    let x: Vec<f64> = (0..=n).map(|i| 0.5 + i as f64 * h).collect();
    let tab = table(Interpolation::CubicSpline, &x, |j, t| {
        (t + 0.1 * j as f64).sin()
    });
    let mut err: f64 = 0.0;
    for k in 0..=2000 {
        let t = 1.5 + f64::from(k) / 2000.0;
        let m = tab.at_time(t);
        for j in 0..6 {
            err = err.max((m[j] - (t + 0.1 * j as f64).sin()).abs());
        }
    }
    err
}

/// Interior convergence O(h⁴): halving h divides the error by ≈ 16 (accept 12–20: the
/// ratio of max-norms at two finite h is 16 only asymptotically). Errors are ~1e-6 and
/// ~6e-8, far above rounding.
#[test]
fn cubic_spline_converges_fourth_order_on_sin() {
    let e1 = sin_spline_error(0.1);
    let e2 = sin_spline_error(0.05);
    let e3 = sin_spline_error(0.025);
    let (r1, r2) = (e1 / e2, e2 / e3);
    assert!((12.0..=20.0).contains(&r1), "ratio {r1} ({e1:e} → {e2:e})");
    assert!((12.0..=20.0).contains(&r2), "ratio {r2} ({e2:e} → {e3:e})");
    assert!(e1 < 1e-5, "h = 0.1 error {e1:e}");
}

#[test]
fn table_holds_end_values_and_propagates_nan() {
    for interp in [Interpolation::Linear, Interpolation::CubicSpline] {
        let tab = table(interp, &uneven_knots(), linear_fn);
        let first = Moments::from_fn(|j, _| linear_fn(j, 0.0));
        let last = Moments::from_fn(|j, _| linear_fn(j, 1.0));
        assert_eq!(tab.at_time(-5.0), first);
        assert_eq!(tab.at_time(0.0), first);
        assert_eq!(tab.at_time(1.0), last);
        assert_eq!(tab.at_time(1e9), last);
        assert!(tab.at_time(f64::NAN)[0].is_nan());
        assert_eq!(tab.time_range(), (0.0, 1.0));
    }
}

#[test]
fn percent_time_base_scales_by_step_time() {
    let text = include_str!("testdata/percent.csv");
    let tab = MomentTable::from_csv_reader(
        text.as_bytes(),
        "percent.csv",
        Interpolation::Linear,
        Some(0.8),
    )
    .unwrap();
    assert_eq!(tab.time_base(), TimeBase::Percent { step_time: 0.8 });
    // 50 % of 0.8 s = 0.4 s; 25 % = 0.2 s.
    assert_eq!(tab.at_time(0.4)[0], 10.0);
    assert!((tab.at_time(0.2)[5] + 5.0).abs() < 1e-12);
    assert_eq!(tab.time_range(), (0.0, 0.8));
    let e =
        MomentTable::from_csv_reader(text.as_bytes(), "percent.csv", Interpolation::Linear, None)
            .unwrap_err()
            .to_string();
    assert!(
        e.contains("percent.csv:1:percent_%") && e.contains("step_time"),
        "{e}"
    );
    assert!(MomentTable::from_csv_reader(
        text.as_bytes(),
        "percent.csv",
        Interpolation::Linear,
        Some(-1.0)
    )
    .is_err());
}

#[test]
fn table_new_rejects_bad_input() {
    let ok_rows = vec![[0.0; 6]; 4];
    let x = vec![0.0, 0.1, 0.2, 0.3];
    let new = |x: Vec<f64>, rows: Vec<[f64; 6]>, interp| {
        MomentTable::new(TimeBase::Seconds, interp, x, rows)
    };
    assert!(new(x.clone(), ok_rows.clone(), Interpolation::CubicSpline).is_ok());
    assert!(new(
        x[..3].to_vec(),
        ok_rows[..3].to_vec(),
        Interpolation::CubicSpline
    )
    .is_err());
    assert!(new(
        x[..1].to_vec(),
        ok_rows[..1].to_vec(),
        Interpolation::Linear
    )
    .is_err());
    assert!(new(x.clone(), ok_rows[..3].to_vec(), Interpolation::Linear).is_err());
    assert!(new(
        vec![0.0, 0.1, 0.1, 0.3],
        ok_rows.clone(),
        Interpolation::Linear
    )
    .is_err());
    assert!(new(
        vec![0.0, f64::NAN, 0.2, 0.3],
        ok_rows.clone(),
        Interpolation::Linear
    )
    .is_err());
    let mut bad = ok_rows;
    bad[2][3] = f64::INFINITY;
    assert!(new(x, bad, Interpolation::Linear).is_err());
}

// ---------------------------------------------------------------- CSV

/// Reads a fixture and returns the error text.
fn csv_error(name: &str, text: &str, interp: Interpolation) -> String {
    match MomentTable::from_csv_reader(text.as_bytes(), name, interp, None) {
        Ok(_) => panic!("{name}: expected an error"),
        Err(e @ GaitError::Parse { .. }) => e.to_string(),
        Err(other) => panic!("{name}: expected a parse error, got {other:?}"),
    }
}

/// Every bad file gives `file:line:column: reason`.
#[test]
fn bad_csv_errors_name_file_line_and_column() {
    let cases: &[(&str, &str, Interpolation, &str, &str)] = &[
        (
            "missing_column.csv",
            include_str!("testdata/missing_column.csv"),
            Interpolation::Linear,
            "missing_column.csv:1:M_lk:",
            "missing column",
        ),
        (
            "non_monotonic.csv",
            include_str!("testdata/non_monotonic.csv"),
            Interpolation::Linear,
            "non_monotonic.csv:4:t_s:",
            "must increase",
        ),
        (
            "duplicate_time.csv",
            include_str!("testdata/duplicate_time.csv"),
            Interpolation::Linear,
            "duplicate_time.csv:4:t_s:",
            "duplicate time",
        ),
        (
            "nan.csv",
            include_str!("testdata/nan.csv"),
            Interpolation::Linear,
            "nan.csv:3:M_rh_Nm:",
            "not finite",
        ),
        (
            "non_numeric.csv",
            include_str!("testdata/non_numeric.csv"),
            Interpolation::Linear,
            "non_numeric.csv:4:M_lk_Nm:",
            "not a number: \"abc\"",
        ),
        (
            "unknown_unit.csv",
            include_str!("testdata/unknown_unit.csv"),
            Interpolation::Linear,
            "unknown_unit.csv:1:M_ra (kN·m):",
            "unknown unit `kN·m`",
        ),
        (
            "unknown_time_unit.csv",
            include_str!("testdata/unknown_time_unit.csv"),
            Interpolation::Linear,
            "unknown_time_unit.csv:1:t (ms):",
            "unknown unit `ms`",
        ),
        (
            "too_few_rows.csv",
            include_str!("testdata/too_few_rows.csv"),
            Interpolation::Linear,
            "too_few_rows.csv:2:t_s:",
            "1 data rows",
        ),
        (
            "non_monotonic.csv",
            include_str!("testdata/non_numeric.csv"),
            Interpolation::CubicSpline,
            "non_monotonic.csv:4:M_lk_Nm:",
            "not a number",
        ),
        (
            "duplicate_column.csv",
            include_str!("testdata/duplicate_column.csv"),
            Interpolation::Linear,
            "duplicate_column.csv:1:M_rk_Nm:",
            "duplicate column",
        ),
        (
            "inline.csv",
            "M_ra,M_rk,M_rh,M_lh,M_lk,M_la\n1,2,3,4,5,6\n",
            Interpolation::Linear,
            "inline.csv:1:t:",
            "missing time column",
        ),
        (
            "inline.csv",
            "t,M_ra,M_rk,M_rh,M_lh,M_lk,M_la\n0,1,2,3,4,5,6\n1,2,3,4,5,6,7\n2,2,3,4,5,6,7\n",
            Interpolation::CubicSpline,
            "inline.csv:4:t:",
            "at least 4",
        ),
        (
            "inline.csv",
            "t,M_ra,M_rk,M_rh,M_lh,M_lk,M_la\n0,1,2,3,4,5,6\n1,2,3,4,5\n",
            Interpolation::Linear,
            "inline.csv:3:M_lk:",
            "missing cell",
        ),
        (
            "inline.csv",
            "t,M_ra,M_rk,M_rh,M_lh,M_lk,M_la\n0,1,2,3,,5,6\n1,2,3,4,5,6,7\n",
            Interpolation::Linear,
            "inline.csv:2:M_lh:",
            "empty cell",
        ),
        (
            "inline.csv",
            "t,percent,M_ra,M_rk,M_rh,M_lh,M_lk,M_la\n0,0,1,2,3,4,5,6\n",
            Interpolation::Linear,
            "inline.csv:1:percent:",
            "duplicate column",
        ),
        (
            "inline.csv",
            "t,M_ra,M_rk,M_rh,M_lh,M_lk,M_la\n0,1,2,3,4,5,inf\n1,2,3,4,5,6,7\n",
            Interpolation::Linear,
            "inline.csv:2:M_la:",
            "not finite",
        ),
    ];
    for (name, text, interp, prefix, reason) in cases {
        let e = csv_error(name, text, *interp);
        assert!(
            e.starts_with(prefix),
            "{name}: `{e}` should start with `{prefix}`"
        );
        assert!(
            e.contains(reason),
            "{name}: `{e}` should contain `{reason}`"
        );
    }
}

/// Unit spellings, shuffled columns, case-insensitive names and ignored extra columns.
#[test]
fn csv_accepts_units_and_ignores_extra_columns() {
    let tab = MomentTable::from_csv_reader(
        include_str!("testdata/good_units.csv").as_bytes(),
        "good_units.csv",
        Interpolation::Linear,
        None,
    )
    .unwrap();
    assert_eq!(tab.knots(), &[0.0, 0.1, 0.2]);
    assert_eq!(tab.rows()[0], [-1.0, 2.0, 3.0, 4.0, 5.0, -60.0]);
    assert_eq!(tab.rows()[2], [-3.0, 2.0, 3.0, 4.0, 5.0, -40.0]);
}

/// from_csv_path names the path in errors; to_csv → from_csv_path is exact (shortest
/// round-trip float formatting).
#[test]
fn csv_path_and_round_trip() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/src/schedule/testdata");
    let path = format!("{dir}/nan.csv");
    let e = MomentTable::from_csv_path(&path, Interpolation::Linear, None)
        .unwrap_err()
        .to_string();
    assert!(e.starts_with(&format!("{path}:3:M_rh_Nm:")), "{e}");
    let missing = format!("{dir}/no_such_file.csv");
    let e = MomentTable::from_csv_path(&missing, Interpolation::Linear, None).unwrap_err();
    assert!(
        matches!(e, GaitError::Io { ref path, .. } if path == &missing),
        "{e:?}"
    );

    let mut rng = Rng(11);
    let x: Vec<f64> = (0..6).map(|i| f64::from(i) * 0.0137 + 0.003).collect();
    let rows: Vec<[f64; 6]> = x
        .iter()
        .map(|_| std::array::from_fn(|_| 100.0 * rng.next()))
        .collect();
    let tab = MomentTable::new(TimeBase::Seconds, Interpolation::CubicSpline, x, rows).unwrap();
    let out = std::env::temp_dir().join(format!("gaitdyn-schedule-{}.csv", std::process::id()));
    tab.to_csv(&out).unwrap();
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.starts_with("t_s,M_ra_Nm,M_rk_Nm,M_rh_Nm,M_lh_Nm,M_lk_Nm,M_la_Nm\n"));
    let back = MomentTable::from_csv_path(&out, Interpolation::CubicSpline, None).unwrap();
    std::fs::remove_file(&out).ok();
    assert_eq!(back, tab);
}

// ---------------------------------------------------------------- Fourier

fn random_terms(rng: &mut Rng) -> [FourierJoint; 6] {
    std::array::from_fn(|_| FourierJoint {
        a0: 10.0 * rng.next(),
        a: (0..FOURIER_K).map(|_| 10.0 * rng.next()).collect(),
        b: (0..FOURIER_K).map(|_| 10.0 * rng.next()).collect(),
    })
}

/// The recurrence matches direct `cos(2πkt/T)`, `sin(2πkt/T)` evaluation. Both have
/// rounding ~K·ε·Σ|coef| plus ε·|2πkt/T| from the direct arguments (≤ 1e-13 for |t| ≤ 10 s);
/// coefficients ≤ 10 N·m, Σ|coef| ≤ 170 N·m → 1e-11 N·m.
#[test]
fn fourier_closed_form_matches_direct_sum() {
    let mut rng = Rng(3);
    let period = 1.13;
    let terms = random_terms(&mut rng);
    let s = MomentSchedule::fourier(period, terms.clone()).unwrap();
    for k in 0..500 {
        let t = -3.0 + 13.0 * f64::from(k) / 500.0;
        let m = s.at(t, Phase::HeelPivot, 0.0);
        for (j, term) in terms.iter().enumerate() {
            let w = std::f64::consts::TAU * t / period;
            let direct = term.a0
                + (1..=FOURIER_K)
                    .map(|k| {
                        let kf = k as f64;
                        term.a[k - 1] * (kf * w).cos() + term.b[k - 1] * (kf * w).sin()
                    })
                    .sum::<f64>();
            assert!(
                (m[j] - direct).abs() < 1e-11,
                "t={t} j={j}: {} vs {direct}",
                m[j]
            );
        }
        // Periodic in T (to rounding of t + T).
        let m2 = s.at(t + period, Phase::HeelPivot, 0.0);
        assert!((m - m2).amax() < 1e-11);
    }
}

#[test]
fn fourier_validation() {
    let mut rng = Rng(5);
    assert!(MomentSchedule::fourier(0.0, random_terms(&mut rng)).is_err());
    assert!(MomentSchedule::fourier(f64::NAN, random_terms(&mut rng)).is_err());
    let mut t = random_terms(&mut rng);
    t[4].b.pop();
    let e = MomentSchedule::fourier(1.0, t).unwrap_err().to_string();
    assert!(e.contains("terms[4]") && e.contains("M_lk"), "{e}");
    let mut t = random_terms(&mut rng);
    t[1].a[2] = f64::INFINITY;
    assert!(MomentSchedule::fourier(1.0, t).is_err());
    // K = 0 is a constant.
    let c: [FourierJoint; 6] = std::array::from_fn(|j| FourierJoint::constant(j as f64));
    let s = MomentSchedule::fourier(1.0, c).unwrap();
    assert_eq!(s.at(0.3, Phase::FootFlat, 0.0)[4], 4.0);
}

// ---------------------------------------------------------------- perturbations

fn base() -> MomentSchedule {
    MomentSchedule::Constant {
        moments: [-10.0, 20.0, -30.0, 40.0, -50.0, 60.0],
    }
}

fn base_at() -> Moments {
    Moments::from([-10.0, 20.0, -30.0, 40.0, -50.0, 60.0])
}

#[test]
fn phase_window_touches_only_its_joint_and_phase() {
    let p = Perturbation {
        joint: 5,
        window: Window::Phase(Phase::DoubleSupport),
        scale: 1.2,
        offset: 0.0,
    };
    let s = base().perturbed(vec![p]).unwrap();
    for phase in Phase::ALL {
        let m = s.at(0.1, phase, 0.0);
        for j in 0..6 {
            let expect = if j == 5 && phase == Phase::DoubleSupport {
                60.0 * 1.2
            } else {
                base_at()[j]
            };
            assert_eq!(m[j], expect, "{phase} joint {j}");
        }
    }
}

#[test]
fn time_window_is_half_open_and_scale_then_offset() {
    let p = Perturbation {
        joint: 1,
        window: Window::Time {
            start: 0.1,
            end: 0.2,
        },
        scale: 0.5,
        offset: 5.0,
    };
    let s = base().perturbed(vec![p]).unwrap();
    for (t, inside) in [
        (0.05, false),
        (0.1, true),
        (0.15, true),
        (0.2, false),
        (0.3, false),
    ] {
        for phase in Phase::ALL {
            let m = s.at(t, phase, 0.0);
            for j in 0..6 {
                let expect = if j == 1 && inside {
                    0.5 * 20.0 + 5.0
                } else {
                    base_at()[j]
                };
                assert_eq!(m[j], expect, "t={t} {phase} joint {j}");
            }
        }
    }
}

#[test]
fn perturbations_apply_in_order_and_always_window() {
    let ps = vec![
        Perturbation {
            joint: 3,
            window: Window::Always,
            scale: 2.0,
            offset: 0.0,
        },
        Perturbation {
            joint: 3,
            window: Window::Always,
            scale: 1.0,
            offset: -1.0,
        },
    ];
    let s = base().perturbed(ps).unwrap();
    let m = s.at(123.0, Phase::ToePivot, 100.0);
    assert_eq!(m[3], 2.0 * 40.0 - 1.0);
    assert_eq!(m[2], -30.0);
}

#[test]
fn perturbation_validation() {
    let good = Perturbation {
        joint: 0,
        window: Window::Always,
        scale: 1.0,
        offset: 0.0,
    };
    let bad = [
        Perturbation { joint: 6, ..good },
        Perturbation {
            scale: f64::NAN,
            ..good
        },
        Perturbation {
            offset: f64::INFINITY,
            ..good
        },
        Perturbation {
            window: Window::Time {
                start: 0.2,
                end: 0.2,
            },
            ..good
        },
        Perturbation {
            window: Window::Time {
                start: 0.3,
                end: 0.2,
            },
            ..good
        },
    ];
    for p in bad {
        let e = base().perturbed(vec![good, p]).unwrap_err().to_string();
        assert!(e.contains("schedule.perturbations[1]"), "{e}");
    }
}

/// The paper's example and the brief's three CLI forms.
#[test]
fn cli_grammar_good_strings() {
    let la_p1 = Perturbation {
        joint: 5,
        window: Window::Phase(Phase::DoubleSupport),
        scale: 1.2,
        offset: 0.0,
    };
    assert_eq!(
        Perturbation::parse("left_ankle:phase1:+20%").unwrap(),
        la_p1
    );
    assert_eq!(Perturbation::parse("M_la:phase1:*1.2").unwrap(), la_p1);
    assert_eq!(Perturbation::parse(" la : p1 : x1.2 ").unwrap(), la_p1);
    assert_eq!(Perturbation::parse("5:phase1:*1.2").unwrap(), la_p1);
    assert_eq!(
        Perturbation::parse("right_knee:t0.1-0.2:+5Nm").unwrap(),
        Perturbation {
            joint: 1,
            window: Window::Time {
                start: 0.1,
                end: 0.2
            },
            scale: 1.0,
            offset: 5.0
        }
    );
    let p = Perturbation::parse("Right-Hip:t0.1s-0.25s:-2.5 N·m").unwrap();
    assert_eq!((p.joint, p.offset), (2, -2.5));
    assert_eq!(
        p.window,
        Window::Time {
            start: 0.1,
            end: 0.25
        }
    );
    let p = Perturbation::parse("M_lh:always:-10%").unwrap();
    assert_eq!((p.joint, p.window, p.scale), (3, Window::Always, 0.9));
    let p = Perturbation::parse("lk:t1e-3-2e-2:*0").unwrap();
    assert_eq!(
        (p.joint, p.window, p.scale),
        (
            4,
            Window::Time {
                start: 1e-3,
                end: 2e-2
            },
            0.0
        )
    );
    let p: Perturbation = "ra:phase4:-3N*m".parse().unwrap();
    assert_eq!(
        (p.joint, p.window, p.offset),
        (0, Window::Phase(Phase::ToePivot), -3.0)
    );
}

/// Each bad string's error quotes the bad part.
#[test]
fn cli_grammar_bad_strings_name_the_bad_part() {
    let cases = [
        ("left_elbow:phase1:+20%", "`left_elbow`"),
        ("6:phase1:+20%", "`6`"),
        ("left_ankle:phase5:+20%", "`phase5`"),
        ("left_ankle:stance:+20%", "`stance`"),
        ("left_ankle:t0.2-0.1:+20%", "`t0.2-0.1`"),
        ("left_ankle:t0.2:+20%", "`t0.2`"),
        ("left_ankle:tabc-1:+20%", "`tabc-1`"),
        ("left_ankle:phase1:+20", "`+20`"),
        ("left_ankle:phase1:20%", "`20%`"),
        ("left_ankle:phase1:*abc", "`*abc`"),
        ("left_ankle:phase1:+5kNm", "`+5kNm`"),
        ("left_ankle:phase1:+inf%", "`+inf%`"),
        ("left_ankle:phase1", "2 part(s)"),
        ("a:b:c:d", "4 part(s)"),
    ];
    for (s, part) in cases {
        let e = Perturbation::parse(s).unwrap_err();
        let text = e.to_string();
        assert!(matches!(e, GaitError::InvalidArgument { .. }), "{s}");
        assert!(text.contains(part), "`{s}`: `{text}` should name {part}");
    }
}

// ---------------------------------------------------------------- per phase

#[test]
fn per_phase_absolute_and_relative_time() {
    // A ramp M = 100 t (N·m) on every joint, t in [0, 1] s.
    let ramp = MomentSchedule::Table(table(Interpolation::Linear, &[0.0, 1.0], |_, t| 100.0 * t));
    let c = |v: f64| MomentSchedule::Constant { moments: [v; 6] };
    let phases = [c(1.0), ramp.clone(), c(3.0), c(4.0)];
    let abs = MomentSchedule::per_phase(phases.clone(), false).unwrap();
    let rel = MomentSchedule::per_phase(phases, true).unwrap();
    assert_eq!(abs.at(0.5, Phase::DoubleSupport, 0.0)[0], 1.0);
    assert_eq!(abs.at(0.5, Phase::FootFlat, 0.4)[0], 3.0);
    assert_eq!(abs.at(0.5, Phase::ToePivot, 0.4)[0], 4.0);
    assert!((abs.at(0.5, Phase::HeelPivot, 0.3)[2] - 50.0).abs() < 1e-12);
    assert!((rel.at(0.5, Phase::HeelPivot, 0.3)[2] - 20.0).abs() < 1e-12);
    // A time window inside a relative PerPhase counts from the phase start.
    let inner = c(10.0)
        .perturbed(vec![Perturbation {
            joint: 0,
            window: Window::Time {
                start: 0.0,
                end: 0.05,
            },
            scale: 1.0,
            offset: 1.0,
        }])
        .unwrap();
    let rel =
        MomentSchedule::per_phase([c(0.0), inner.clone(), inner.clone(), inner], true).unwrap();
    assert_eq!(rel.at(0.32, Phase::HeelPivot, 0.3)[0], 11.0);
    assert_eq!(rel.at(0.40, Phase::HeelPivot, 0.3)[0], 10.0);
}

#[test]
fn validate_reports_path_of_nested_fault() {
    let c = |v: f64| MomentSchedule::Constant { moments: [v; 6] };
    let bad = MomentSchedule::PerPhase {
        phases: [
            Box::new(c(0.0)),
            Box::new(c(0.0)),
            Box::new(MomentSchedule::Fourier {
                period: -1.0,
                terms: Default::default(),
            }),
            Box::new(c(0.0)),
        ],
        relative_time: false,
    };
    let e = bad.validate().unwrap_err().to_string();
    assert!(e.contains("schedule.phases[2].period"), "{e}");
    let mut m = [0.0; 6];
    m[3] = f64::NAN;
    let e = MomentSchedule::Constant { moments: m }
        .validate()
        .unwrap_err()
        .to_string();
    assert!(e.contains("moments[3]") && e.contains("M_lh"), "{e}");
    // Evaluation of an invalid hand-built schedule still does not panic.
    let _ = bad.at(0.1, Phase::FootFlat, 0.0);
    let wild = c(1.0);
    let wild = MomentSchedule::Perturbed {
        base: Box::new(wild),
        perturbations: vec![Perturbation {
            joint: 99,
            window: Window::Always,
            scale: 2.0,
            offset: 0.0,
        }],
    };
    assert_eq!(
        wild.at(f64::NAN, Phase::DoubleSupport, f64::NAN),
        Moments::repeat(1.0)
    );
}

// ---------------------------------------------------------------- serde

fn composite() -> MomentSchedule {
    let mut rng = Rng(9);
    let x = vec![0.0, 0.1, 0.25, 0.3, 0.5];
    let rows = x
        .iter()
        .map(|_| std::array::from_fn(|_| 50.0 * rng.next()))
        .collect();
    let cubic = MomentTable::new(
        TimeBase::Percent { step_time: 1.1 },
        Interpolation::CubicSpline,
        x,
        rows,
    )
    .unwrap();
    let fourier = MomentSchedule::fourier(1.1, random_terms(&mut rng)).unwrap();
    let inner_perturbed = MomentSchedule::Constant {
        moments: [1.0, -2.0, 3.0, -4.0, 5.0, -6.0],
    }
    .perturbed(vec!["right_knee:t0.1-0.2:+5Nm".parse().unwrap()])
    .unwrap();
    let linear = MomentSchedule::Table(table(Interpolation::Linear, &[0.0, 0.7], linear_fn));
    MomentSchedule::per_phase(
        [
            fourier,
            MomentSchedule::Table(cubic),
            inner_perturbed,
            linear,
        ],
        true,
    )
    .unwrap()
    .perturbed(vec![
        "left_ankle:phase1:+20%".parse().unwrap(),
        "M_rh:always:-3Nm".parse().unwrap(),
    ])
    .unwrap()
}

/// Compares evaluations of `a` and `b` over two steps in every phase, to `rel_tol` relative
/// to max(1 N·m, |M|).
fn same_values(a: &MomentSchedule, b: &MomentSchedule, rel_tol: f64) {
    for k in 0..200 {
        let t = f64::from(k) * 0.007;
        for phase in Phase::ALL {
            let (ma, mb) = (a.at(t, phase, 0.05), b.at(t, phase, 0.05));
            for j in 0..6 {
                let tol = rel_tol * ma[j].abs().max(1.0);
                assert!(
                    (ma[j] - mb[j]).abs() <= tol,
                    "t={t} {phase} j={j}: {} vs {}",
                    ma[j],
                    mb[j]
                );
            }
        }
    }
}

/// serde_json without its `float_roundtrip` feature (not enabled in this workspace) may
/// parse a float 1 ulp off, so the JSON round trip is checked structurally and to 1e-12
/// relative (1-ulp input changes move a 5-knot spline by ≲ 1e-14 relative); TOML is exact.
#[test]
fn serde_round_trip_json() {
    let s = composite();
    let json = serde_json::to_string_pretty(&s).unwrap();
    assert!(json.contains("\"kind\": \"per_phase\"") && json.contains("\"M_la\""));
    let back: MomentSchedule = serde_json::from_str(&json).unwrap();
    let shape = |m: &MomentSchedule| {
        serde_json::to_value(m)
            .unwrap()
            .to_string()
            .chars()
            .filter(|c| !c.is_ascii_digit() && *c != '.' && *c != '-' && *c != 'e')
            .collect::<String>()
    };
    assert_eq!(shape(&back), shape(&s));
    same_values(&s, &back, 1e-12);
}

#[test]
fn serde_round_trip_toml() {
    let s = composite();
    let text = toml::to_string(&s).unwrap();
    let back: MomentSchedule = toml::from_str(&text).unwrap();
    assert_eq!(back, s, "{text}");
    same_values(&s, &back, 0.0);
}

/// The TOML example of the `MomentSchedule` docs parses and means what it says.
#[test]
fn toml_doc_example() {
    let text = r#"
kind = "perturbed"
[base]
kind = "fourier"
period = 1.1
terms = [{ a0 = -20.0, a = [5.0], b = [0.0] }, { a0 = 0.0 }, { a0 = 0.0 },
         { a0 = 0.0 }, { a0 = 0.0 }, { a0 = -20.0, a = [-5.0], b = [0.0] }]
[[perturbations]]
joint = "M_la"
window = { phase = "DoubleSupport" }
scale = 1.2
"#;
    let s: MomentSchedule = toml::from_str(text).unwrap();
    let m = s.at(0.0, Phase::DoubleSupport, 0.0);
    assert!((m[5] - (-25.0 * 1.2)).abs() < 1e-12 && (m[0] + 15.0).abs() < 1e-12);
}

/// Deserialization validates: bad values and bad joints are rejected with a message.
#[test]
fn deserialization_validates() {
    let bad_period = r#"{"kind":"fourier","period":-1,"terms":[{},{},{},{},{},{}]}"#;
    let e = serde_json::from_str::<MomentSchedule>(bad_period)
        .unwrap_err()
        .to_string();
    assert!(e.contains("period"), "{e}");
    let bad_joint = r#"{"kind":"perturbed","base":{"kind":"constant","moments":[0,0,0,0,0,0]},
        "perturbations":[{"joint":7,"window":"always"}]}"#;
    let e = serde_json::from_str::<MomentSchedule>(bad_joint)
        .unwrap_err()
        .to_string();
    assert!(e.contains("out of range"), "{e}");
    let by_index = r#"{"kind":"perturbed","base":{"kind":"constant","moments":[0,0,0,0,0,1]},
        "perturbations":[{"joint":5,"window":{"time":{"start":0.0,"end":1.0}},"offset":2}]}"#;
    let s: MomentSchedule = serde_json::from_str(by_index).unwrap();
    assert_eq!(s.at(0.5, Phase::FootFlat, 0.0)[5], 3.0);
    let bad_window = r#"{"kind":"perturbed","base":{"kind":"constant","moments":[0,0,0,0,0,0]},
        "perturbations":[{"joint":"left_knee","window":{"time":{"start":1.0,"end":0.5}}}]}"#;
    assert!(serde_json::from_str::<MomentSchedule>(bad_window).is_err());
    let bad_table = r#"{"kind":"table","time_base":"seconds","time":[0,0],
        "moments":[[0,0,0,0,0,0],[0,0,0,0,0,0]]}"#;
    assert!(serde_json::from_str::<MomentSchedule>(bad_table).is_err());
}

#[test]
fn schedule_is_send_and_sync() {
    fn assert_send_sync<T: Send + Sync + Clone + std::fmt::Debug>() {}
    assert_send_sync::<MomentSchedule>();
    assert_send_sync::<MomentTable>();
}

/// The breakpoints an adaptive integrator stops at: every knot after `t` (not `t` itself,
/// nor a knot a rounding away from it), in seconds for both time bases; ∞ after the last;
/// table knots shifted by a phase-relative start; perturbation window edges merged in.
#[test]
fn breakpoints_are_the_knots_and_window_edges_after_t() {
    let knots = [0.0, 0.1, 0.25, 0.4];
    let tab = table(Interpolation::CubicSpline, &knots, linear_fn);
    assert_eq!(tab.next_knot_time(-1.0), 0.0);
    assert_eq!(tab.next_knot_time(0.0), 0.1);
    assert_eq!(tab.next_knot_time(0.05), 0.1);
    assert_eq!(tab.next_knot_time(0.1), 0.25);
    // One ulp short of a knot counts as on it: an integrator that stopped there by a
    // rounded time is not sent back to it.
    assert_eq!(tab.next_knot_time(0.25 - f64::EPSILON / 4.0), 0.4);
    assert_eq!(tab.next_knot_time(0.4), f64::INFINITY);
    assert_eq!(tab.next_knot_time(f64::NAN), f64::INFINITY);

    // Percent knots 0, 50, 100 of a 0.8 s step: 0, 0.4, 0.8 s.
    let text = include_str!("testdata/percent.csv");
    let pct = MomentTable::from_csv_reader(
        text.as_bytes(),
        "percent.csv",
        Interpolation::Linear,
        Some(0.8),
    )
    .unwrap();
    let times: Vec<f64> = pct
        .knots()
        .iter()
        .map(|&x| pct.time_base().to_seconds(x))
        .collect();
    let mut t: f64 = -1.0;
    let mut visited = Vec::new();
    while t.is_finite() {
        t = pct.next_knot_time(t);
        visited.push(t);
    }
    assert_eq!(visited.len(), times.len() + 1, "{visited:?}");
    for (v, k) in visited.iter().zip(&times) {
        assert!((v - k).abs() <= 1e-15, "{v} vs {k}");
    }

    // Phase-relative: Phase 3 began at 0.3 s, so its table's knots are at 0.3 + knots.
    let c = |m| MomentSchedule::Constant { moments: [m; 6] };
    let phased = MomentSchedule::per_phase(
        [c(1.0), c(2.0), MomentSchedule::Table(tab.clone()), c(4.0)],
        true,
    )
    .unwrap();
    assert_eq!(
        phased.next_breakpoint(0.31, Phase::HeelPivot, 0.3),
        f64::INFINITY
    );
    assert_eq!(
        phased.next_breakpoint(0.31, Phase::FootFlat, 0.3),
        0.3 + 0.1
    );
    let on_knot = 0.3 + 0.1;
    assert_eq!(
        phased.next_breakpoint(on_knot, Phase::FootFlat, 0.3),
        0.3 + 0.25
    );

    // A time window adds its two edges; a phase window none.
    let windowed = MomentSchedule::Table(tab)
        .perturbed(vec![
            Perturbation {
                joint: 0,
                window: Window::Time {
                    start: 0.12,
                    end: 0.2,
                },
                scale: 2.0,
                offset: 0.0,
            },
            Perturbation {
                joint: 1,
                window: Window::Phase(Phase::FootFlat),
                scale: 2.0,
                offset: 0.0,
            },
        ])
        .unwrap();
    let mut t: f64 = 0.0;
    let mut stops = Vec::new();
    while t.is_finite() {
        t = windowed.next_breakpoint(t, Phase::FootFlat, 0.0);
        stops.push(t);
    }
    assert_eq!(stops, [0.1, 0.12, 0.2, 0.25, 0.4, f64::INFINITY]);
}

// ---------------------------------------------------------------- cached pieces

/// A table piece gives bitwise what the schedule gives at every time inside it, and `None`
/// outside it: for a plain table in seconds and in percent, a phase-relative and an
/// absolute per-phase table, and those perturbed (the pieces are the base's; the
/// perturbations come after). 4 000 random times each, each tried at twenty nearby times
/// ±2 % of the table's span (so many fall outside the piece). The held end rows have no
/// piece; schedules that are not tables (or a perturbed perturbed one) have none.
#[test]
fn table_pieces_give_bitwise_the_schedules_values_inside_and_none_outside() {
    let knots = uneven_knots();
    let cubic = table(Interpolation::CubicSpline, &knots, |j, t| {
        (3.0 * t + j as f64).sin()
    });
    let linear = table(Interpolation::Linear, &knots, linear_fn);
    let percent = MomentTable::new(
        TimeBase::Percent { step_time: 0.55 },
        Interpolation::CubicSpline,
        vec![0.0, 10.0, 35.0, 60.0, 100.0],
        (0..5)
            .map(|i| [i as f64, -2.0 * i as f64, 1.0, 0.5, (i * i) as f64, 3.0])
            .collect(),
    )
    .unwrap();
    let tab = |t: &MomentTable| MomentSchedule::Table(t.clone());
    let per_phase = |relative| {
        MomentSchedule::per_phase(
            [tab(&cubic), tab(&linear), tab(&percent), tab(&cubic)],
            relative,
        )
        .unwrap()
    };
    let perturb = |s: MomentSchedule| {
        s.perturbed(vec![
            Perturbation::parse("left_ankle:phase1:+20%").unwrap(),
            Perturbation::parse("right_knee:t0.3-0.6:+5Nm").unwrap(),
        ])
        .unwrap()
    };
    let schedules = [
        tab(&cubic),
        tab(&linear),
        tab(&percent),
        per_phase(true),
        per_phase(false),
        perturb(per_phase(true)),
        perturb(tab(&percent)),
    ];
    let mut rng = Rng(41);
    let (mut inside, mut outside) = (0usize, 0usize);
    for schedule in &schedules {
        for _ in 0..4000 {
            let phase = Phase::ALL[(rng.next().abs() * 4.0) as usize % 4];
            let phase_start = 0.2 * rng.next().abs();
            let t = phase_start + 0.6 * rng.next();
            let Some(piece) = schedule.local_piece(t, phase, phase_start) else {
                continue;
            };
            for _ in 0..20 {
                let u = t + 0.02 * rng.next();
                let full = schedule.at(u, phase, phase_start);
                match piece.at(u) {
                    Some(mut m) => {
                        for p in schedule.perturbations() {
                            p.apply(&mut m, u, phase);
                        }
                        assert_eq!(m.map(f64::to_bits), full.map(f64::to_bits), "t = {u}");
                        inside += 1;
                    }
                    None => outside += 1,
                }
            }
        }
    }
    assert!(
        inside > 100_000 && outside > 10_000,
        "{inside} inside, {outside} outside"
    );

    // The held ends and the knots bounding a piece.
    let plain = tab(&cubic);
    for t in [-1.0, 0.0, 1.0, 2.0, f64::NAN] {
        assert!(plain.local_piece(t, Phase::HeelPivot, 0.0).is_none(), "{t}");
    }
    let first = plain.local_piece(0.01, Phase::HeelPivot, 0.0).unwrap();
    assert!(first.at(0.0).is_none() && first.at(0.07).is_none());
    assert!(first.at(0.0f64.next_up()).is_some() && first.at(0.07f64.next_down()).is_some());
    let inner = plain.local_piece(0.3, Phase::HeelPivot, 0.0).unwrap();
    assert!(inner.at(0.21).is_some() && inner.at(0.4).is_none());
    // No piece for what is not a table.
    let c = MomentSchedule::Constant { moments: [1.0; 6] };
    assert!(c.local_piece(0.5, Phase::HeelPivot, 0.0).is_none());
    assert!(perturb(perturb(tab(&cubic)))
        .local_piece(0.5, Phase::HeelPivot, 0.0)
        .is_none());
}
