//! Failure-mode properties (proptest, fixed seed, no persistence files): for random
//! parameters within their declared bounds, random states and moments, the dynamics and the
//! simulator never panic; every failure is an `Err` or a `Status`; runs are bitwise
//! reproducible. And a sweep of 10 000 perturbed variants of `fixtures::synthetic_step()` in
//! which at least 10 % diverge or fall, each row still getting a status.
//!
//! Bounds: every Table A1 value × [0.5, 2] (log-uniform), with `alpha` set so the flat
//! foot's toe is on the floor, and `C`, `gamma` set from `FootGeometry::heel_to_cg()`,
//! `.cg_angle()` so the triangle closes.
//!
//! The root package has no `rayon` dev-dependency, so the sweep runs on
//! `std::thread::scope` workers over fixed chunks (rows stay in input order).

use proptest::prelude::*;
use proptest::test_runner::{Config as ProptestConfig, RngAlgorithm, RngSeed};

use gaitdyn::onyshko_winter::{FootGeometry, Moments, OnyshkoWinter, Params, Phase, Q};
use gaitdyn::schedule::{MomentSchedule, Perturbation, Window};
use gaitdyn::simulate::fixtures::synthetic_step;
use gaitdyn::simulate::{simulate, IntegratorChoice, Recording, SimOptions, SimResult, Status};
use gaitdyn::GaitError;

fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        rng_algorithm: RngAlgorithm::ChaCha,
        rng_seed: RngSeed::Fixed(0x6a17_d1e5),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

fn sim_options() -> SimOptions {
    SimOptions {
        t_max: 0.3,
        recording: Recording::None,
        integrator: IntegratorChoice::Dopri5 {
            rtol: 1e-6,
            atol: 1e-8,
            h_max: 5e-3,
        },
        ..Default::default()
    }
}

/// `Params` from 22 numbers in [0, 1]: value × 0.5·4^u (so × [0.5, 2]); `alpha` then set so
/// that the flat foot's toe is on the floor (2A sin α = B sin β, the exterior angle), and
/// `C`, `gamma` from the foot triangle. NaN alpha when no such triangle exists (filtered).
fn params_from(u: &[f64]) -> Params {
    let mut p = Params::table_a1();
    for (k, (name, value)) in Params::table_a1().entries().into_iter().enumerate() {
        if matches!(name, "C" | "gamma") {
            continue;
        }
        let factor = 0.5 * 4f64.powf(u[k]);
        p.set(name, value * factor).unwrap();
    }
    let sin_alpha = p.heel_to_ankle * p.beta.sin() / (2.0 * p.ankle_to_foot_cg);
    p.alpha = std::f64::consts::PI - sin_alpha.asin();
    let foot = FootGeometry::new(&p);
    p.heel_to_foot_cg = foot.heel_to_cg();
    p.gamma = foot.cg_angle();
    p
}

/// Bounded parameters; draws with no closing foot triangle (B sin β > 2A) or an exterior
/// angle not above β are filtered out.
fn params_strategy() -> impl Strategy<Value = Params> {
    prop::collection::vec(0.0..=1.0f64, 22)
        .prop_map(|u| params_from(&u))
        .prop_filter("no closing foot triangle", |p| {
            p.alpha.is_finite() && p.alpha > p.beta && p.gamma >= 0.0
        })
}

fn phase_strategy() -> impl Strategy<Value = Phase> {
    (0usize..4).prop_map(|i| Phase::ALL[i])
}

/// A finite value, mostly moderate, sometimes huge.
fn wide(moderate: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => -moderate..moderate,
        1 => -1e6..1e6f64,
        1 => prop::num::f64::NORMAL,
    ]
}

/// Any f64 bit pattern, NaN and ±inf included.
fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -10.0..10.0f64,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => prop::num::f64::ANY,
    ]
}

fn q_of(v: Vec<f64>) -> Q {
    Q::from_iterator(v)
}

/// `Ok(θ̈)` must be finite for finite inputs; the only error is a singular mass matrix.
fn check_accelerations(r: Result<Q, GaitError>, finite_inputs: bool) -> Result<(), TestCaseError> {
    match r {
        Ok(qdd) => {
            if finite_inputs {
                prop_assert!(qdd.iter().all(|v| v.is_finite()), "non-finite θ̈ {qdd:?}");
            }
        }
        Err(GaitError::SingularMassMatrix { .. }) => {
            prop_assert!(!finite_inputs, "singular mass matrix for finite inputs");
        }
        Err(e) => prop_assert!(false, "unexpected error {e}"),
    }
    Ok(())
}

proptest! {
    #![proptest_config(config(256))]

    /// Bounded parameters build a model (the bounds are valid ones), and for finite random
    /// states and moments `accelerations` returns finite θ̈ in every phase.
    #[test]
    fn accelerations_are_finite_for_finite_inputs(
        p in params_strategy(),
        phase in phase_strategy(),
        q in prop::collection::vec(-7.0..7.0f64, 7),
        qd in prop::collection::vec(wide(30.0), 7),
        m in prop::collection::vec(wide(500.0), 6),
        s in 0.05..1.5f64,
    ) {
        let model = OnyshkoWinter::new(p.clone()).map_err(|e| TestCaseError::fail(format!("{e}: {p:?}")))?;
        let (q, qd, m) = (q_of(q), q_of(qd), Moments::from_iterator(m));
        let finite = qd.iter().chain(m.iter()).all(|v| v.abs() < 1e150);
        let r = model.accelerations(phase, &q, &qd, &m, s);
        if finite {
            check_accelerations(r, true)?;
        } else if let Err(e) = r {
            // Overflowing inputs may give inf/NaN or a singular-matrix error, nothing else.
            prop_assert!(matches!(e, GaitError::SingularMassMatrix { .. }), "{e}");
        }
    }

    /// Non-finite states and moments never panic: `Err(SingularMassMatrix)` or any output.
    #[test]
    fn accelerations_never_panic_on_non_finite_inputs(
        phase in phase_strategy(),
        q in prop::collection::vec(any_f64(), 7),
        qd in prop::collection::vec(any_f64(), 7),
        m in prop::collection::vec(any_f64(), 6),
        s in any_f64(),
    ) {
        let model = OnyshkoWinter::table_a1();
        let r = model.accelerations(phase, &q_of(q), &q_of(qd), &Moments::from_iterator(m), s);
        check_accelerations(r, false)?;
    }

    /// Scaling each Table A1 value × [0.5, 2] *without* clamping alpha or closing the foot:
    /// `OnyshkoWinter::new` never panics, and a rejection names a Table A1 symbol.
    #[test]
    fn unclamped_parameters_are_accepted_or_named(u in prop::collection::vec(0.0..=1.0f64, 22)) {
        let mut p = Params::table_a1();
        for (k, (name, value)) in Params::table_a1().entries().into_iter().enumerate() {
            p.set(name, value * 0.5 * 4f64.powf(u[k])).unwrap();
        }
        match OnyshkoWinter::new(p) {
            Ok(_) => {}
            Err(GaitError::InvalidParameter { name, .. }) => {
                prop_assert!(Params::table_a1().entries().iter().any(|(n, _)| *n == name), "{name}");
            }
            Err(e) => prop_assert!(false, "unexpected error kind: {e}"),
        }
    }
}

/// Everything a run reports, as bits (NaN-safe, so "identical" means bitwise).
fn fingerprint(r: &SimResult) -> String {
    let s = &r.summary;
    let bits = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{:016x}", x.to_bits()))
            .collect::<Vec<_>>()
            .join(",")
    };
    let events: Vec<String> = s
        .events
        .iter()
        .map(|e| format!("{}@{:016x}", e.name, e.t.to_bits()))
        .collect();
    format!(
        "{:?}|{}|{:016x}|{:016x}|{:016x}|{}|{}|{}|{}",
        s.status,
        s.final_phase,
        s.step_time.to_bits(),
        s.step_length.to_bits(),
        s.peak_vertical_grf.to_bits(),
        bits(&s.final_theta),
        bits(&s.final_omega),
        s.n_rhs,
        events.join(";")
    )
}

proptest! {
    #![proptest_config(config(256))]

    /// `simulate` on bounded random parameters, a perturbed start (any phase) and random
    /// constant moments: never panics, returns `Ok` with a status (inputs are valid), and the
    /// same run twice is bitwise identical.
    #[test]
    fn simulate_returns_a_status_and_is_reproducible(
        p in params_strategy(),
        phase in phase_strategy(),
        dtheta in prop::collection::vec(-0.3..0.3f64, 7),
        domega in prop::collection::vec(-3.0..3.0f64, 7),
        dm in prop::collection::vec(prop_oneof![4 => -50.0..50.0f64, 1 => -2000.0..2000.0f64], 6),
        ds in -0.1..0.1f64,
    ) {
        let (_, base, mut start) = synthetic_step();
        let MomentSchedule::Constant { moments } = base else { unreachable!("fixture is constant") };
        let model = OnyshkoWinter::new(p).map_err(|e| TestCaseError::fail(e.to_string()))?;
        start.phase = phase;
        for i in 0..7 {
            start.theta[i] += dtheta[i];
            start.omega[i] += domega[i];
        }
        start.s += ds;
        let schedule = MomentSchedule::Constant { moments: std::array::from_fn(|j| moments[j] + dm[j]) };
        let options = sim_options();
        let a = simulate(&model, &schedule, &start, &options).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert!(["completed", "fell", "diverged", "time_limit"].contains(&a.summary.status.name()));
        if a.summary.status == Status::TimeLimit {
            prop_assert!((a.summary.step_time - options.t_max).abs() < 1e-9, "{}", a.summary.step_time);
        }
        let b = simulate(&model, &schedule, &start, &options).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert_eq!(fingerprint(&a), fingerprint(&b));
    }
}

// --- sweep ----------------------------------------------------------------------------

/// SplitMix64 (Steele, Lea & Flood 2014): a tiny seeded generator for the sweep's variants.
struct SplitMix(u64);

impl SplitMix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
}

/// What kind of perturbation a variant got (for the report of the assertion).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Flavour {
    /// 0–2 mild perturbations (±20 %, ±10 N·m).
    Mild,
    /// A large constant offset (±150…400 N·m) on one joint at all times.
    LargeOffset,
    /// A huge moment (offset 1e200…1e300 N·m): θ̈ overflows, the state goes non-finite.
    Huge,
}

fn variant(i: u64) -> (Flavour, Vec<Perturbation>) {
    let mut rng = SplitMix(0x5eed_0000 + i);
    let roll = rng.below(100);
    let joint = rng.below(6) as usize;
    let window = |rng: &mut SplitMix| match rng.below(3) {
        0 => Window::Always,
        1 => Window::Phase(Phase::ALL[rng.below(4) as usize]),
        _ => {
            let start = rng.range(0.0, 0.25);
            Window::Time {
                start,
                end: start + rng.range(0.01, 0.1),
            }
        }
    };
    if roll < 8 {
        let sign = if rng.below(2) == 0 { -1.0 } else { 1.0 };
        let p = Perturbation {
            joint,
            window: Window::Always,
            scale: 1.0,
            offset: sign * rng.range(150.0, 400.0),
        };
        (Flavour::LargeOffset, vec![p])
    } else if roll < 12 {
        let p = Perturbation {
            joint,
            window: Window::Always,
            scale: 1.0,
            offset: 10f64.powf(rng.range(200.0, 300.0)),
        };
        (Flavour::Huge, vec![p])
    } else {
        let n = rng.below(3);
        let ps = (0..n)
            .map(|_| Perturbation {
                joint: rng.below(6) as usize,
                window: window(&mut rng),
                scale: rng.range(0.8, 1.2),
                offset: rng.range(-10.0, 10.0),
            })
            .collect();
        (Flavour::Mild, ps)
    }
}

/// One sweep row: the status and the bits of what the run reported.
#[derive(Clone, Debug, PartialEq, Eq)]
struct Row {
    flavour: Flavour,
    status: &'static str,
    fingerprint: String,
}

fn run_variant(i: u64) -> Row {
    let (model, base, start) = synthetic_step();
    let (flavour, ps) = variant(i);
    let options = SimOptions {
        t_max: 0.5,
        ..sim_options()
    };
    let (status, fingerprint) = match base.perturbed(ps) {
        Ok(schedule) => match simulate(&model, &schedule, &start, &options) {
            Ok(r) => (r.summary.status.name(), fingerprint(&r)),
            Err(e) => ("error", e.to_string()),
        },
        Err(e) => ("error", e.to_string()),
    };
    Row {
        flavour,
        status,
        fingerprint,
    }
}

/// The sweep on `threads` threads, in fixed chunks so rows keep input order.
fn sweep(n: u64, threads: u64) -> Vec<Row> {
    let chunk = n.div_ceil(threads);
    std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|k| {
                scope.spawn(move || {
                    (k * chunk..((k + 1) * chunk).min(n))
                        .map(run_variant)
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().expect("a sweep worker panicked"))
            .collect()
    })
}

#[test]
fn sweep_of_10_000_perturbed_steps_reports_every_failure() {
    const N: u64 = 10_000;
    let t0 = std::time::Instant::now();
    let rows = sweep(N, 2);
    let first = t0.elapsed();
    assert_eq!(rows.len(), N as usize);
    let mut counts: std::collections::BTreeMap<(Flavour, &str), usize> = Default::default();
    for r in &rows {
        *counts.entry((r.flavour, r.status)).or_default() += 1;
    }
    let not_completed = rows.iter().filter(|r| r.status != "completed").count();
    let errors = rows.iter().filter(|r| r.status == "error").count();
    eprintln!("sweep of {N} in {first:.2?}: {not_completed} not completed; {counts:?}");
    assert_eq!(errors, 0, "every variant's inputs are valid");
    assert!(
        not_completed * 10 >= N as usize,
        "only {not_completed} of {N} failed: {counts:?}"
    );
    assert!(
        not_completed * 2 < N as usize,
        "most variants should still walk: {counts:?}"
    );
    // Huge moments must end as a failure, never as a completed step.
    assert!(
        rows.iter()
            .filter(|r| r.flavour == Flavour::Huge)
            .all(|r| r.status != "completed"),
        "{counts:?}"
    );
    let again = sweep(N, 2);
    assert!(rows == again, "the sweep is not reproducible");
    let one_thread = sweep(N, 1);
    assert!(rows == one_thread, "1 and 2 threads differ");
}
