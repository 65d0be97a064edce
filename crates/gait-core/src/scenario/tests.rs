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
fn default_completes_a_step_with_all_events_in_order() {
    let sc = Scenario::normal_walking().unwrap();
    let s = run(&sc);
    assert_eq!(s.status, Status::Completed, "{}", s.event_table());
    let times: Vec<f64> = STEP_EVENTS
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

/// Paper: "the left ankle moment is increased by 20 % in Phase 1 … left-heel-strike occurs
/// quite early, at 0.45 s … a shorter time to complete the step and a shorter step size", then
/// a fall. Here: LHS earlier than the default's and a step forward that is shorter
/// (0 < step length < the default's). On the shipped default: LHS 0.347 s (default 0.557 s),
/// step 0.038 m (0.695 m); the forward step is short, and from +22 % the heel lands behind
/// the stance foot (the 0.5 ms-sampled default before it did so from +13 %).
#[test]
fn left_ankle_plus_20_percent_in_phase_1_ends_the_step_earlier() {
    let sc = Scenario::normal_walking().unwrap();
    let base = run(&sc);
    let p = left_ankle_in_phase_1(1.2);
    assert_eq!(p, "left_ankle:phase1:+20%".parse::<Perturbation>().unwrap());
    let pert = run(&sc.with_schedule(sc.schedule.clone().perturbed(vec![p]).unwrap()));
    let t0 = event(&base, EventKind::LeftHeelStrike);
    let t1 = pert
        .event_time(EventKind::LeftHeelStrike)
        .unwrap_or(f64::INFINITY);
    assert!(
        t1 < t0 && pert.step_length > 0.0 && pert.step_length < base.step_length,
        "default LHS {t0} s, {} m; perturbed LHS {t1} s, {} m\n{}",
        base.step_length,
        pert.step_length,
        pert.event_table()
    );
}

/// Claim (1), the rest of it: the trend and the fall.
/// * at +10 %, LHS earlier than the default's, with a step forward that is shorter
///   (0 < step length < the default's);
/// * at +20 %, LHS is earlier still and the step shorter still, and the step is not a
///   walkable one: before LHS the floor would have to pull the stance toe down
///   (`RIGHT_REACTION_NEGATIVE`, the body vaulting off the stance foot). The paper's "fall
///   soon after" comes within this step.
#[test]
fn left_ankle_more_in_phase_1_ends_the_step_earlier_and_shorter() {
    let sc = Scenario::normal_walking().unwrap();
    let base = run(&sc);
    let t0 = event(&base, EventKind::LeftHeelStrike);
    let at = |scale: f64| perturbed(&sc, left_ankle_in_phase_1(scale));
    let plus10 = at(1.1);
    let t10 = event(&plus10, EventKind::LeftHeelStrike);
    assert!(
        t10 < t0 && plus10.step_length > 0.0 && plus10.step_length < base.step_length,
        "+10 %: LHS {t10} s vs {t0} s, step {} m vs {} m\n{}",
        plus10.step_length,
        base.step_length,
        plus10.event_table()
    );
    let plus20 = at(1.2);
    let t20 = event(&plus20, EventKind::LeftHeelStrike);
    let pull = event(&plus20, EventKind::RightReactionNegative);
    assert!(
        t20 < t10 && plus20.step_length < plus10.step_length && pull < t20,
        "+20 %: LHS {t20} s, step {} m, floor pulling from {pull} s\n{}",
        plus20.step_length,
        plus20.event_table()
    );
}

/// `M_la × scale` throughout Phase 1.
fn left_ankle_in_phase_1(scale: f64) -> Perturbation {
    Perturbation {
        joint: 5,
        window: Window::Phase(Phase::DoubleSupport),
        scale,
        offset: 0.0,
    }
}

fn event(s: &crate::simulate::Summary, k: EventKind) -> f64 {
    s.event_time(k)
        .unwrap_or_else(|| panic!("no {k:?}\n{}", s.event_table()))
}

fn perturbed(sc: &Scenario, p: Perturbation) -> crate::simulate::Summary {
    run(&sc.with_schedule(sc.schedule.clone().perturbed(vec![p]).unwrap()))
}

/// Paper: "with less left ankle moment in late push-off the body does not progress over the
/// right leg … the step ends early and short". Here: M_la × 0.8 over the second half of
/// Phase 1 (the left push-off) gives a shorter step (step time or length).
#[test]
fn less_left_ankle_moment_in_late_push_off_shortens_the_step() {
    let sc = Scenario::normal_walking().unwrap();
    let base = run(&sc);
    let t_lto = event(&base, EventKind::LeftToeOff);
    let pert = perturbed(
        &sc,
        Perturbation {
            joint: 5,
            window: Window::Time {
                start: 0.5 * t_lto,
                end: t_lto + 0.05,
            },
            scale: 0.8,
            offset: 0.0,
        },
    );
    assert!(
        pert.step_time < base.step_time || pert.step_length < base.step_length,
        "default {} s / {} m, perturbed {} s / {} m\n{}",
        base.step_time,
        base.step_length,
        pert.step_time,
        pert.step_length,
        pert.event_table()
    );
}

/// Paper: "more right ankle dorsiflexion moment after right heel contact delays foot flat".
/// Here: M_ra + 10 N·m (dorsiflexor, M_ra larger) from RHS until the default's RFF delays RFF.
#[test]
fn more_right_ankle_dorsiflexion_after_heel_contact_delays_foot_flat() {
    let sc = Scenario::normal_walking().unwrap();
    let base = run(&sc);
    let t_rff = event(&base, EventKind::RightFootFlat);
    let pert = perturbed(
        &sc,
        Perturbation {
            joint: 0,
            window: Window::Time {
                start: 0.0,
                end: t_rff + 0.05,
            },
            scale: 1.0,
            offset: 10.0,
        },
    );
    let t1 = pert
        .event_time(EventKind::RightFootFlat)
        .unwrap_or(f64::INFINITY);
    assert!(
        t1 > t_rff,
        "default {t_rff} s, perturbed {t1} s\n{}",
        pert.event_table()
    );
}

/// Paper: "more initial left ankle moment raises the floor reaction force". Here: M_la × 1.2
/// in Phase 1 raises the peak vertical floor reaction over Phase 1 (both runs stopped at the
/// default's LTO, so a later fall cannot count).
#[test]
fn more_initial_left_ankle_moment_raises_the_peak_floor_reaction() {
    let mut sc = Scenario::normal_walking().unwrap();
    sc.options.t_max = event(&run(&sc), EventKind::LeftToeOff);
    let base = run(&sc);
    let pert = perturbed(&sc, left_ankle_in_phase_1(1.2));
    eprintln!(
        "peak vertical floor reaction over Phase 1: default {:.1} N, M_la × 1.2 {:.1} N",
        base.peak_vertical_grf, pert.peak_vertical_grf
    );
    assert!(
        pert.peak_vertical_grf > base.peak_vertical_grf,
        "default {} N, perturbed {} N",
        base.peak_vertical_grf,
        pert.peak_vertical_grf
    );
}

#[test]
fn phased_csv_round_trip() {
    let sc = Scenario::normal_walking().unwrap();
    let tables = phased::parse_phased_csv(NORMAL_WALKING_MOMENTS_CSV, "m.csv").unwrap();
    let again = phased::parse_phased_csv(&phased::phased_csv(&tables), "m.csv").unwrap();
    assert_eq!(tables, again);
    assert!(matches!(
        sc.schedule,
        MomentSchedule::PerPhase {
            relative_time: true,
            ..
        }
    ));
    let bad = "phase,t_s,a,b,c,d,e,f\n5,0,0,0,0,0,0,0\n";
    assert!(phased::parse_phased_csv(bad, "m.csv").is_err());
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

/// The shipped step walks: with the folded-leg fall check on it completes with no contact
/// diagnostic, the hip stays above 0.8 m (0.921 m measured), every knee
/// bends between −0.15 and 1.3 rad, every ankle stays within 50° of its angle at heel
/// strike, and the state at LHS matches the mirrored initial state
/// to RMS 4.86° and 67.4°/s (asserted < 6° and < 80°/s).
#[test]
fn default_walks_upright_and_nearly_periodic() {
    let mut sc = Scenario::normal_walking().unwrap();
    sc.options.fall.leg_inverted = true;
    let model = sc.model().unwrap();
    let r = sc.simulate().unwrap();
    let s = &r.summary;
    assert_eq!(s.status, Status::Completed, "{}", s.event_table());
    assert!(
        !s.events.iter().any(|e| e.kind.is_diagnostic()),
        "{}",
        s.event_table()
    );
    let mut hip_min = f64::INFINITY;
    let q0 = sc.initial.theta;
    let ankle_start = [
        q0[1] - (q0[0] - sc.params.beta),
        q0[5] - (q0[6] - sc.params.alpha),
    ];
    for smp in &r.trajectory.samples {
        let q: crate::onyshko_winter::Q = smp.y.fixed_rows::<7>(0).into_owned();
        hip_min = hip_min.min(
            model
                .point(
                    smp.phase,
                    crate::onyshko_winter::Point::RightHip,
                    &q,
                    sc.initial.s,
                )
                .y,
        );
        for knee in [q[2] - q[1], q[4] - q[5]] {
            assert!(
                (-0.15..1.3).contains(&knee),
                "knee {knee} rad at t {}",
                smp.t
            );
        }
        // Ankles: the shank's angle to the foot (its rotation from flat), within 50° of the
        // angle at heel strike. Winter's ankle moves through ≈ 30° in a stride; here the
        // largest excursion is 45.2°, the right foot slapping down in the heel rocker
        // (Phase 2; more than Winter's ≈ 10° there). The bound catches a foot turning over
        // (≈ 180°, as a softer swing-ankle controller once gave).
        let p = &sc.params;
        let foot_r = q[0]
            - if smp.phase == Phase::ToePivot {
                p.alpha
            } else {
                p.beta
            };
        let ankles = [q[1] - foot_r, q[5] - (q[6] - p.alpha)];
        for (ankle, start) in ankles.iter().zip(ankle_start) {
            assert!(
                (ankle - start).abs() < 50f64.to_radians(),
                "ankle {:.1}° vs {:.1}° at heel strike, t {}",
                ankle.to_degrees(),
                start.to_degrees(),
                smp.t
            );
        }
    }
    eprintln!("lowest hip {hip_min:.3} m");
    assert!(hip_min > 0.8, "lowest hip {hip_min} m");
    let m = Mismatch::of(&sc.params, &sc.initial, &s.final_theta, &s.final_omega);
    assert!(
        m.rms_theta().to_degrees() < 6.0,
        "{}",
        m.table(&sc.params, &sc.initial)
    );
    assert!(
        m.rms_omega().to_degrees() < 80.0,
        "{}",
        m.table(&sc.params, &sc.initial)
    );
}

/// Paper: "a small change in a knee moment can be compensated by changes at the hip and
/// ankle". Here: M_rk + 3 N·m through Phase 3 moves the state at RHO; constant offsets of
/// M_rh and M_ra in Phase 3 found by CMA-ES (2 variables, 240 simulations) bring it back:
/// the compensated distance is below a fifth of the uncompensated one.
#[test]
fn a_knee_moment_change_is_compensated_at_hip_and_ankle() {
    use super::cma::{minimize, CmaOptions};
    let sc = Scenario::normal_walking().unwrap();
    let rho_state = |extra: &[Perturbation]| -> Option<(f64, [f64; 7])> {
        let mut sc = sc.with_schedule(sc.schedule.clone().perturbed(extra.to_vec()).ok()?);
        sc.options.recording = Recording::None;
        sc.options.t_max = 0.4;
        let r = sc.simulate().ok()?;
        let e = r
            .summary
            .events
            .iter()
            .find(|e| e.kind == EventKind::RightHeelOff)?;
        // The step was stopped at t_max in Phase 4; integrate only to RHO instead.
        let mut at_rho = sc.clone();
        at_rho.options.t_max = e.t;
        let r = at_rho.simulate().ok()?;
        Some((e.t, r.summary.final_theta))
    };
    let distance = |a: (f64, [f64; 7]), b: (f64, [f64; 7])| -> f64 {
        // Time in units of 1 ms, angles in units of 0.01 rad (θ2…θ7; θ1 is fixed in Phase 3).
        let dt = (a.0 - b.0) / 1e-3;
        let dq: f64 = (1..7).map(|i| ((a.1[i] - b.1[i]) / 0.01).powi(2)).sum();
        (dt * dt + dq).sqrt()
    };
    let offset = |joint: usize, value: f64| Perturbation {
        joint,
        window: Window::Phase(Phase::FootFlat),
        scale: 1.0,
        offset: value,
    };
    let base = rho_state(&[]).expect("default reaches RHO");
    let knee = offset(1, 3.0);
    let moved = distance(rho_state(&[knee]).expect("RHO with the knee change"), base);
    assert!(
        moved > 1.0,
        "the knee change barely moves the state at RHO: {moved}"
    );
    let cost = |x: &[f64]| -> f64 {
        rho_state(&[knee, offset(2, x[0]), offset(0, x[1])])
            .map_or(1e9, |state| distance(state, base))
    };
    let options = CmaOptions {
        sigma0: 2.0,
        lambda: 8,
        max_generations: 30,
        x_tol: 1e-3,
        seed: 7,
    };
    let best = minimize(cost, &[0.0, 0.0], &options, |_, _| {});
    eprintln!(
        "knee +3 N·m: distance {moved:.2}; compensated {:.3} with M_rh {:+.3}, M_ra {:+.3} N·m",
        best.f, best.x[0], best.x[1]
    );
    assert!(
        best.f < 0.2 * moved,
        "compensated {} vs uncompensated {moved} (M_rh {:+.2}, M_ra {:+.2} N·m)",
        best.f,
        best.x[0],
        best.x[1]
    );
}

/// Several steps of the shipped default: the first completes; the heel strike and swap give
/// the second step a start that differs from the first's by the mirrored-state mismatch
/// (the tuned step is not periodic), and the report says how far the walk got.
#[test]
fn default_walk_reports_each_step() {
    let sc = Scenario::normal_walking().unwrap();
    let model = sc.model().unwrap();
    let mut o = sc.options;
    o.recording = Recording::None;
    let w = crate::simulate::walk(&model, &sc.schedule, &sc.initial, &o, 3).unwrap();
    assert_eq!(w.steps[0].1.summary.status, Status::Completed);
    assert!(w.steps.len() >= 2);
    let changes = w.start_changes();
    eprintln!(
        "walk: {} of {} steps completed, {:.3} m; step 2 ended {} at {:.3} s; start changes {:?}",
        w.completed(),
        w.steps.len(),
        w.distance(),
        w.steps[1].1.summary.status.name(),
        w.steps[1].0.t0 + w.steps[1].1.summary.step_time,
        changes
    );
    assert!(
        changes[0].0 > 1e-3,
        "a periodic gait would need no tuning report"
    );
    assert_eq!(w.steps[1].0.t0, w.steps[0].1.summary.step_time);
}

/// Stopping DOPRI5 at the moment table's knots (`stop_at_breakpoints`, the default) on the
/// shipped step, against a converged reference (rtol 1e-12, knots honoured; RK4 at h = 1e-4
/// agrees with it to 4e-9 s): at rtol 1e-8 every event lands closer to its converged time
/// and fewer evaluations are spent. Measured: LHS error 1.1e-7 s with 2 426 evaluations,
/// against 6.3e-6 s with 3 476 stepping across the knots. The bounds leave room for a
/// last-bit change (a factor 3 on the error and 20 % on the count).
#[test]
fn dopri5_stopped_at_the_knots_is_cheaper_and_more_accurate() {
    let sc = Scenario::normal_walking().unwrap();
    let with = |rtol: f64, stop: bool| {
        let mut sc = sc.clone();
        sc.options.integrator = IntegratorChoice::Dopri5 {
            rtol,
            atol: rtol * 1e-2,
            h_max: 5e-3,
        };
        sc.options.stop_at_breakpoints = stop;
        let s = run(&sc);
        assert_eq!(s.status, Status::Completed, "{}", s.event_table());
        let times: Vec<f64> = STEP_EVENTS.iter().map(|k| event(&s, *k)).collect();
        (times, s.n_rhs)
    };
    let (reference, _) = with(1e-12, true);
    let worst = |times: &[f64]| {
        times
            .iter()
            .zip(&reference)
            .map(|(t, r)| (t - r).abs())
            .fold(0.0, f64::max)
    };
    let (stopped, n_stopped) = with(1e-8, true);
    let (across, n_across) = with(1e-8, false);
    let (err_stopped, err_across) = (worst(&stopped), worst(&across));
    assert!(err_stopped < 3.3e-7, "stopped at knots: {err_stopped:e} s");
    assert!(
        err_across > 10.0 * err_stopped,
        "{err_across:e} vs {err_stopped:e}"
    );
    assert!(
        n_stopped < 2_900 && n_stopped < n_across,
        "{n_stopped} vs {n_across}"
    );
}
