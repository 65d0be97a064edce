//! Inverse dynamics from a kinematics CSV, end to end: a known forward simulation of the
//! nine-segment model is sampled, written as CSV, noised slightly, read back, smoothed by the
//! zero-lag Butterworth, differentiated, and fed to the inverse dynamics; the recovered
//! moments and floor force are compared with the ones that drove the simulation.

use gait_core::hu::cases::StateVector;
use gait_core::hu::kinematics_csv::{HeelLoad, KinematicsTable};
use gait_core::hu::validation::ReferenceMotion;
use gait_core::hu::{BodyParams, ContactCase, ContactFriction, HuState, RawModel, Torques};
use gait_core::integrate::{integrate_to, Dopri5, Dopri5Options, Event, NoEvent, Progress};
use gait_core::integrate::{RootOptions, Stop};

const RATE_HZ: f64 = 200.0;
const DURATION: f64 = 0.4;
const CUTOFF_HZ: f64 = 8.0;
/// Standard deviation of the added angle noise (rad): 0.01°.
const NOISE: f64 = 1.75e-4;

/// Seeded normal deviates (64-bit LCG + Box–Muller).
struct Noise(u64);
impl Noise {
    fn uniform(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        ((self.0 >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn normal(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    }
}

struct Run {
    t: Vec<f64>,
    states: Vec<HuState>,
    tau: Vec<Torques>,
    toe_force: Vec<nalgebra::Vector2<f64>>,
}

/// Forward simulation (toe fixed, eq. (24)) driven by τ(t) = the inverse dynamics of the smooth
/// [`ReferenceMotion::single_support`], evaluated analytically at every t; sampled at 200 Hz.
fn forward_run(model: &RawModel) -> Run {
    let motion = ReferenceMotion::single_support();
    let tau_of = |t: f64| motion.single_support_torques(model, t);
    let fr = ContactFriction::frictionless();
    let case = ContactCase::SingleSupportToeFixed;
    let mut sys = |t: f64, y: &StateVector, dy: &mut StateVector| {
        *dy = model.state_derivative(case, y, &tau_of(t), fr)?;
        Ok(())
    };
    let mut solver = Dopri5::new(Dopri5Options::default().rtol(1e-11).atol(1e-13)).unwrap();
    let no_events: &mut [Event<NoEvent, 18>] = &mut [];
    let mut y = motion.state(0.0).to_vector();
    let mut t = 0.0;
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let n = (DURATION * RATE_HZ).round() as usize + 1;
    let mut run = Run {
        t: Vec::new(),
        states: Vec::new(),
        tau: Vec::new(),
        toe_force: Vec::new(),
    };
    for k in 0..n {
        let tk = k as f64 / RATE_HZ;
        if k > 0 {
            let fin = integrate_to(
                &mut solver,
                &mut sys,
                t,
                &y,
                tk,
                no_events,
                &RootOptions::default(),
                |_p: Progress<'_, _, 18>| {},
            )
            .unwrap();
            assert!(matches!(fin.stop, Stop::EndTime));
            (t, y) = (fin.t, fin.y);
        }
        let s = HuState::from_vector(&y);
        let tau = tau_of(tk);
        let sol = model.forward_dynamics(case, &s, &tau, fr).unwrap();
        run.t.push(tk);
        run.states.push(s);
        run.tau.push(tau);
        run.toe_force.push(sol.toe_force());
    }
    run
}

fn csv_text(run: &Run, noise: &mut Noise) -> String {
    let mut out = String::from("t (s),theta1_deg,theta2_deg,theta3_deg,theta4_deg,theta5_deg,theta6_deg,theta7_deg,theta8_deg,comment\n");
    for (t, s) in run.t.iter().zip(&run.states) {
        out += &format!("{t:.6}");
        for i in 0..8 {
            let v = s.theta[i] + NOISE * noise.normal();
            out += &format!(",{:.7}", v.to_degrees());
        }
        out += ",ignored\n";
    }
    out
}

/// 0.4 s of single support (the run is stopped before the inverted-pendulum mode, growing as
/// e^{50 t} from round-off, reaches 1e-6 rad), sampled at 200 Hz, angles written in degrees with
/// Gaussian noise σ = 0.01°, filtered at 8 Hz.
///
/// Tolerances, interior (≥ 0.1 s, ≈ one cut-off period, from the ends): RMS moment error
/// ≤ 8 N·m per joint (peak |τ| ≈ 255 N·m, the toe moment carrying the body). Budget: the noise
/// the filter passes into θ̈, σ (2π)² √(2 f_c⁵ / (5 f_s)) ≈ 0.056 rad/s² per angle, acts on
/// the whole body's inertia about the toe (≈ 75 kg·m²) for the stance-side joints: ≈ 4–6 N·m,
/// smaller up the chain. Measured ≤ 5.4 N·m (toe, MTP, ankle), 3.2 (knee), 1.4 (hip), ≤ 0.24
/// (swing side). The floor force within 1 % of body weight RMS (measured 0.6 %). Noise-free,
/// the interior error is the filter's distortion and the O(Δ²) differences: ≤ 0.5 N·m
/// (measured 0.24). Ends (first and last 0.1 s): ≤ 40 N·m (measured ≤ 23): the padding's
/// quadratic trend does not follow the motion's third derivative (≈ 300 rad/s³ here), the
/// end effect every finite filter has — record extra frames beyond the period analysed.
#[test]
fn csv_inverse_dynamics_recovers_the_driving_moments() {
    let model = RawModel::new(&BodyParams::from_height_mass(1.80, 75.0).unwrap(), 9.81).unwrap();
    let run = forward_run(&model);
    let dir = std::env::temp_dir().join(format!("gaitdyn-hu-csv-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("single_support.csv");
    std::fs::write(&path, csv_text(&run, &mut Noise(42))).unwrap();
    let table = KinematicsTable::from_csv_path(&path).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    assert_eq!(table.t.len(), run.t.len());
    assert!((table.sample_interval() - 1.0 / RATE_HZ).abs() < 1e-9);
    let frames = model
        .inverse_from_kinematics(&table, CUTOFF_HZ, HeelLoad::Free)
        .unwrap();

    let weight = model.body().total_mass() * 9.81;
    let edge = (0.1 * RATE_HZ) as usize;
    let n = frames.len();
    let mut sq = [0.0; 8];
    let mut worst_inner = [0.0_f64; 8];
    let mut worst_end = [0.0_f64; 8];
    let mut sq_force = 0.0;
    for (k, f) in frames.iter().enumerate() {
        let d = f.solution.tau - run.tau[k];
        let inner = k >= edge && k < n - edge;
        for i in 0..8 {
            if inner {
                sq[i] += d[i] * d[i];
                worst_inner[i] = worst_inner[i].max(d[i].abs());
            } else {
                worst_end[i] = worst_end[i].max(d[i].abs());
            }
        }
        if inner {
            let df = nalgebra::Vector2::new(f.solution.forces[0], f.solution.forces[1])
                - run.toe_force[k];
            sq_force += df.norm_squared();
        }
    }
    let m = (n - 2 * edge) as f64;
    let rms: Vec<f64> = sq.iter().map(|s| (s / m).sqrt()).collect();
    let rms_force = (sq_force / m).sqrt();
    let peak: f64 = run.tau.iter().map(|t| t.amax()).fold(0.0, f64::max);
    println!("τ RMS error (interior), N·m: {rms:.3?}");
    println!("τ worst (interior), N·m: {worst_inner:.3?}");
    println!("τ worst (first/last 0.1 s), N·m: {worst_end:.3?}");
    println!(
        "toe floor force RMS error {rms_force:.2} N = {:.3} % of body weight; peak |τ| {peak:.1} N·m",
        100.0 * rms_force / weight
    );
    let noisy_ok =
        (0..8).all(|i| rms[i] <= 8.0 && worst_end[i] <= 40.0) && rms_force <= 0.01 * weight;

    // Without noise the same pipeline is limited by the filter and the differences alone.
    let mut clean = Noise(1);
    let exact_text =
        csv_text(&run, &mut clean)
            .lines()
            .enumerate()
            .fold(String::new(), |mut acc, (k, line)| {
                if k == 0 {
                    acc += line;
                } else {
                    // Rewrite each angle without noise.
                    let s = &run.states[k - 1];
                    acc += &format!("{:.6}", run.t[k - 1]);
                    for i in 0..8 {
                        acc += &format!(",{:.9}", s.theta[i].to_degrees());
                    }
                    acc += ",x";
                }
                acc += "\n";
                acc
            });
    let table = KinematicsTable::from_csv_str(&exact_text, "clean.csv").unwrap();
    let frames = model
        .inverse_from_kinematics(&table, CUTOFF_HZ, HeelLoad::Free)
        .unwrap();
    let worst_clean = frames[edge..n - edge]
        .iter()
        .zip(&run.tau[edge..n - edge])
        .map(|(f, t)| (f.solution.tau - t).amax())
        .fold(0.0, f64::max);
    println!("noise-free: worst interior τ error {worst_clean:.3} N·m");
    assert!(
        noisy_ok,
        "noisy: RMS {rms:?}, ends {worst_end:?}, force {rms_force}"
    );
    assert!(worst_clean <= 0.5, "{worst_clean}");
}

/// Bad files: every error names the file, the line and the column.
#[test]
fn bad_csv_errors_name_file_line_and_column() {
    let header = "t,theta1,theta2,theta3,theta4,theta5,theta6,theta7,theta8";
    let row = |t: f64| format!("{t},3.14,2.3,1.25,1.45,1.57,1.9,1.75,2.6");
    let body = |rows: &[String]| format!("{header}\n{}\n", rows.join("\n"));
    let good: Vec<String> = (0..6).map(|k| row(0.01 * k as f64)).collect();
    assert!(KinematicsTable::from_csv_str(&body(&good), "k.csv").is_ok());
    let err = |text: &str| {
        KinematicsTable::from_csv_str(text, "k.csv")
            .unwrap_err()
            .to_string()
    };

    let mut r = good.clone();
    r[2] = r[2].replacen("1.25", "abc", 1);
    assert_eq!(err(&body(&r)), "k.csv:4:theta3: not a number: \"abc\"");

    let mut r = good.clone();
    r[3] = "0.03,3.14,2.3".into();
    assert_eq!(
        err(&body(&r)),
        "k.csv:5:theta3: missing cell (row too short)"
    );

    let mut r = good.clone();
    r[4] = row(0.045);
    let e = err(&body(&r));
    assert!(e.starts_with("k.csv:6:t: non-uniform sampling"), "{e}");

    let mut r = good.clone();
    r[1] = row(0.0);
    let e = err(&body(&r));
    assert!(e.starts_with("k.csv:3:t: time 0 is not after 0"), "{e}");

    let e = err(&body(&good).replacen("theta5", "theta_5", 1));
    assert_eq!(e, "k.csv:1:theta5: missing column");

    // After comment lines the header is named on its own line, the rows on theirs.
    let commented = format!("# trial 3\n# 200 Hz\n{}", body(&good));
    let e = err(&commented.replacen("theta5", "theta_5", 1));
    assert_eq!(e, "k.csv:3:theta5: missing column");
    let e = err(&commented.replacen("1.45", "x", 1));
    assert_eq!(e, "k.csv:4:theta4: not a number: \"x\"");

    let e = err(&body(&good).replacen("theta2", "theta2 (grad)", 1));
    assert_eq!(
        e,
        "k.csv:1:theta2 (grad): unknown unit `grad`; expected rad or deg"
    );

    let e = err(&body(&good).replacen("theta8", "theta8,F_g8x", 1));
    assert_eq!(e, "k.csv:1:F_g8y: missing column (F_g8x is given)");

    let e = err(&body(&good).replacen("theta8", "theta8,theta8_rad", 1));
    assert!(e.starts_with("k.csv:1:theta8_rad: duplicate column"), "{e}");

    let e = err(&body(&good[..3]));
    assert!(e.starts_with("k.csv:4:t: 3 data rows"), "{e}");

    let mut r = good.clone();
    r[0] = r[0].replacen("2.3", "inf", 1);
    assert_eq!(err(&body(&r)), "k.csv:2:theta2: not finite: \"inf\"");

    // Measured heel load without the columns.
    let model = RawModel::new(&BodyParams::from_height_mass(1.80, 75.0).unwrap(), 9.81).unwrap();
    let table = KinematicsTable::from_csv_str(&body(&good), "k.csv").unwrap();
    let e = model
        .inverse_from_kinematics(&table, 6.0, HeelLoad::Measured)
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("k.csv:1:F_g8x: missing column"), "{e}");
    // A cut-off above Nyquist is named.
    let e = model
        .inverse_from_kinematics(&table, 60.0, HeelLoad::Free)
        .unwrap_err()
        .to_string();
    assert!(e.contains("cutoff_hz"), "{e}");
    // An unreadable path is an I/O error naming it.
    let e = KinematicsTable::from_csv_path("/nonexistent/k.csv")
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("/nonexistent/k.csv:"), "{e}");
}
