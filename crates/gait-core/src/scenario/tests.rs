//! Tests of the embedded normal-walking scenario and the paper's perturbation claims.

use super::*;
use crate::schedule::{Perturbation, Window};
use crate::simulate::{EventKind, Status};

fn run(sc: &Scenario) -> crate::simulate::Summary {
    let mut sc = sc.clone();
    sc.options.recording = Recording::None;
    sc.simulate().expect("simulate").summary
}

#[test]
fn embedded_files_parse() {
    let sc = Scenario::normal_walking().unwrap();
    assert_eq!(sc.initial.phase, Phase::DoubleSupport);
    assert!(
        sc.initial.s > 0.3 && sc.initial.s < 0.7,
        "S = {}",
        sc.initial.s
    );
    // Hips together and equal hip velocities (consistent double support).
    let model = sc.model().unwrap();
    let q = crate::onyshko_winter::Q::from(sc.initial.theta);
    let qd = crate::onyshko_winter::Q::from(sc.initial.omega);
    let (gap, rate) = model.hip_gap(&q, &qd, sc.initial.s);
    assert!(gap.norm() < 1e-9 && rate.norm() < 1e-9, "{gap:?} {rate:?}");
}

#[test]
#[ignore = "the shipped tuning does not reach LHS yet (falls at 0.558 s after LTO, RFF, RHO)"]
fn default_completes_a_step_with_all_events_in_order() {
    let sc = Scenario::normal_walking().unwrap();
    let s = run(&sc);
    assert_eq!(s.status, Status::Completed, "{}", s.event_table());
    let times: Vec<f64> = tune::STEP_EVENTS
        .iter()
        .map(|k| s.event_time(*k).unwrap_or(f64::NAN))
        .collect();
    assert!(times.iter().all(|t| t.is_finite()), "{}", s.event_table());
    assert!(
        times.windows(2).all(|w| w[0] <= w[1]),
        "{}",
        s.event_table()
    );
}

#[test]
#[ignore = "needs a default that completes the step"]
fn left_ankle_plus_20_percent_in_phase_1_ends_the_step_earlier() {
    let sc = Scenario::normal_walking().unwrap();
    let base = run(&sc);
    let p = Perturbation {
        joint: 5,
        window: Window::Phase(Phase::DoubleSupport),
        scale: 1.2,
        offset: 0.0,
    };
    assert_eq!(p, "left_ankle:phase1:+20%".parse::<Perturbation>().unwrap());
    let pert = run(&sc.with_schedule(sc.schedule.clone().perturbed(vec![p]).unwrap()));
    let t0 = base
        .event_time(EventKind::LeftHeelStrike)
        .expect("default LHS");
    // Paper: LHS at ≈ 0.45 s instead of 0.55 s. Here: earlier LHS, or the step ends earlier.
    let t1 = pert
        .event_time(EventKind::LeftHeelStrike)
        .unwrap_or(pert.step_time);
    assert!(
        t1 < t0,
        "default {t0} s, perturbed {t1} s\n{}",
        pert.event_table()
    );
}

#[test]
fn toml_round_trip_and_key_in_errors() {
    let sc = Scenario::normal_walking().unwrap();
    let text = sc.to_toml_string().unwrap();
    let back = Scenario::from_toml_str(&text, "s.toml").unwrap();
    assert_eq!(back.initial, sc.initial);
    assert_eq!(back.params, sc.params);
    let bad = text.replacen("theta = [", "theta = [\"x\", ", 1);
    let e = Scenario::from_toml_str(&bad, "s.toml")
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("s.toml:") && e.contains("initial.theta"),
        "{e}"
    );
    let bad = text.replacen("[options]", "[options]\nt_max = -1.0", 1);
    let e = Scenario::from_toml_str(&bad, "s.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("t_max"), "{e}");
}

#[test]
fn mirrored_target_of_mirrored_is_identity_up_to_feet() {
    let p = Params::table_a1();
    let th = [1.3, 1.9, 1.9, 1.6, 1.2, 1.1, 2.2];
    let w = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0];
    let (t, v) = mirrored_target(&p, &th, &w);
    assert_eq!(t[1], th[5]);
    assert_eq!(t[0], th[6]);
    assert!((t[6] - p.alpha - (th[0] - p.beta)).abs() < 1e-15);
    assert_eq!(v, [7.0, 6.0, 5.0, 4.0, 3.0, 2.0, 1.0]);
}

/// Winter's A.5 sign against the model convention, one static check: a plantarflexor moment
/// (M_ra < 0, as in mid/late stance of A.5) on a flat foot pushes the toe into the floor, i.e.
/// lowers the net moment about the toe that keeps the heel down (`right_foot_moment_about_toe`
/// decreases), which is what lifts the heel at RHO.
#[test]
fn winter_sign_convention_static_check() {
    let model = crate::onyshko_winter::OnyshkoWinter::table_a1();
    let q = crate::onyshko_winter::fixtures::walking_posture();
    let mut q3 = q;
    q3[0] = model.params().beta;
    let qd = crate::onyshko_winter::Q::zeros();
    let m0 = crate::onyshko_winter::Moments::zeros();
    let mut m1 = m0;
    m1[0] = -50.0;
    let a0 = model
        .accelerations(Phase::FootFlat, &q3, &qd, &m0, 0.0)
        .unwrap();
    let a1 = model
        .accelerations(Phase::FootFlat, &q3, &qd, &m1, 0.0)
        .unwrap();
    let t0 = model.right_foot_moment_about_toe(&q3, &qd, &a0, &m0);
    let t1 = model.right_foot_moment_about_toe(&q3, &qd, &a1, &m1);
    assert!(t1 < t0, "{t0} {t1}");
}
