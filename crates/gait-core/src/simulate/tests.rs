//! Tests of the hybrid step simulation.

use super::fixtures::synthetic_step;
use super::system::{join, split};
use super::*;
use crate::onyshko_winter::fixtures::{double_support_s, SplitMix};
use crate::onyshko_winter::{cross, OnyshkoWinter, Phase, Point, Q};
use crate::schedule::MomentSchedule;

fn constant(m: [f64; 6]) -> MomentSchedule {
    MomentSchedule::Constant { moments: m }
}

fn start() -> (OnyshkoWinter, InitialState) {
    let model = OnyshkoWinter::table_a1();
    let (q, s) = double_support_s(&model);
    let init = InitialState {
        phase: Phase::DoubleSupport,
        theta: q.into(),
        omega: [0.0; 7],
        s,
        t0: 0.0,
    };
    (model, init)
}

/// The RFF impact conserves the angular momentum of the six upper segments about the right
/// ankle (the impulse acts on the foot, which the ankle joins to them) and cannot add energy.
#[test]
fn rff_impact_conserves_ankle_momentum_and_dissipates() {
    let model = OnyshkoWinter::table_a1();
    let mut rng = SplitMix(21);
    for _ in 0..50 {
        let (mut q, qd) = rng.state(0.2, 2.0);
        q[0] = model.params().beta;
        let y = join(&q, &qd);
        let after = transitions::right_foot_flat(&model, &y, ImpactModel::Momentum).unwrap();
        let (q2, qd2) = split(&after);
        assert_eq!(qd2[0], 0.0);
        let ankle = model.foot().ankle;
        // Segments 2–7 about the ankle, computed from positions and velocities.
        let upper = |phase: Phase, q: &Q, qd: &Q| -> f64 {
            let layout = model.layout(phase);
            (1..7)
                .map(|j| {
                    let p = Point::SEGMENT_CG[j];
                    let r = model.point(phase, p, q, 0.0) - ankle;
                    let v = model.point_velocity(phase, p, q, qd);
                    layout.masses[j] * cross(r, v) + layout.inertias[j] * qd[j]
                })
                .sum()
        };
        let before = upper(Phase::HeelPivot, &q, &qd);
        let after_h = upper(Phase::FootFlat, &q2, &qd2);
        assert!(
            (before - after_h).abs() < 1e-10 * (1.0 + before.abs()),
            "{before} vs {after_h}"
        );
        let e_before = model.energy(Phase::HeelPivot, &q, &qd, 0.0).kinetic;
        let e_after = model.energy(Phase::FootFlat, &q2, &qd2, 0.0).kinetic;
        assert!(
            e_after <= e_before + 1e-12,
            "impact added energy: {e_before} → {e_after}"
        );
    }
}

/// Euler at the paper's scheme: the first recorded step is y0 + h f(y0), hand-computed from
/// the model's accelerations.
#[test]
fn euler_reproduces_the_papers_scheme() {
    let (model, mut init) = start();
    init.omega = [0.5, -0.5, 0.2, 0.0, 0.1, 0.3, -0.2];
    let schedule = constant([-5.0, 10.0, -8.0, 6.0, 4.0, -40.0]);
    let h = 1e-3;
    let options = SimOptions {
        integrator: IntegratorChoice::Euler { h },
        recording: Recording::Steps,
        t_max: 0.01,
        ..SimOptions::default()
    };
    let result = simulate(&model, &schedule, &init, &options).unwrap();
    let q0 = Q::from(init.theta);
    let qd0 = Q::from(init.omega);
    let qdd0 = model
        .accelerations(
            Phase::DoubleSupport,
            &q0,
            &qd0,
            &schedule.at(0.0, Phase::DoubleSupport, 0.0),
            init.s,
        )
        .unwrap();
    let s1 = result.trajectory.samples[1];
    assert_eq!(s1.t, h);
    let (q1, qd1) = split(&s1.y);
    assert!((q1 - (q0 + h * qd0)).amax() < 1e-15);
    assert!((qd1 - (qd0 + h * qdd0)).amax() < 1e-12);
}

/// Bad options are errors naming the field; a collapse is a status, never a panic.
#[test]
fn bad_options_and_failures() {
    let (model, init) = start();
    let zero = constant([0.0; 6]);
    let bad = SimOptions {
        integrator: IntegratorChoice::Rk4 { h: 0.0 },
        ..SimOptions::default()
    };
    let msg = simulate(&model, &zero, &init, &bad)
        .unwrap_err()
        .to_string();
    assert!(msg.contains("`h`"), "{msg}");
    let bad = SimOptions {
        t_max: -1.0,
        ..SimOptions::default()
    };
    assert!(simulate(&model, &zero, &init, &bad)
        .unwrap_err()
        .to_string()
        .contains("t_max"));
    let mut nan = init;
    nan.theta[2] = f64::NAN;
    assert!(simulate(&model, &zero, &nan, &SimOptions::default())
        .unwrap_err()
        .to_string()
        .contains("theta[2]"));
    // No moments: the body collapses and the step does not complete.
    let result = simulate(&model, &zero, &init, &SimOptions::default()).unwrap();
    assert!(
        matches!(result.summary.status, Status::Fell { .. }),
        "{:?}",
        result.summary.status
    );
    // Huge moments: whatever happens is a status.
    let wild = constant([1e6, -1e6, 1e6, -1e6, 1e6, -1e6]);
    let result = simulate(&model, &wild, &init, &SimOptions::default()).unwrap();
    assert_ne!(result.summary.status, Status::Completed);
}

/// Consistency helper: both hips together and moving together afterwards, by a small change.
#[test]
fn consistency_helper_closes_the_hips() {
    let model = OnyshkoWinter::table_a1();
    let (q, _) = double_support_s(&model);
    let mut rng = SplitMix(2);
    let dq = Q::from_fn(|_, _| rng.uniform(-0.01, 0.01));
    let qd = Q::from_fn(|_, _| rng.uniform(-1.0, 1.0));
    let (q2, qd2, s, report) = make_consistent(&model, &(q + dq), &qd).unwrap();
    assert!(
        report.residual.0 < 1e-12 && report.residual.1 < 1e-12,
        "{report:?}"
    );
    // The change is at most the perturbation we made (the minimum-norm correction).
    assert!(report.max_delta_theta < 0.02, "{report:?}");
    let gap = model.point(Phase::DoubleSupport, Point::RightHip, &q2, s)
        - model.point(Phase::DoubleSupport, Point::LeftHip, &q2, s);
    assert!(gap.norm() < 1e-12);
    let (_, rate) = model.hip_gap(&q2, &qd2, s);
    assert!(rate.norm() < 1e-12);
}

fn transition_times(
    model: &OnyshkoWinter,
    schedule: &MomentSchedule,
    init: &InitialState,
    integrator: IntegratorChoice,
) -> Vec<f64> {
    let options = SimOptions {
        integrator,
        recording: Recording::None,
        ..SimOptions::default()
    };
    let result = simulate(model, schedule, init, &options).unwrap();
    assert_eq!(result.summary.status, Status::Completed);
    let names: Vec<&str> = result
        .summary
        .events
        .iter()
        .filter(|e| !e.kind.is_diagnostic())
        .map(|e| e.name.as_str())
        .collect();
    assert_eq!(names, ["LTO", "RFF", "RHO", "LHS"], "{integrator:?}");
    result
        .summary
        .events
        .iter()
        .filter(|e| !e.kind.is_diagnostic())
        .map(|e| e.t)
        .collect()
}

fn reference_times() -> Vec<f64> {
    let (model, schedule, init) = synthetic_step();
    transition_times(
        &model,
        &schedule,
        &init,
        IntegratorChoice::Dopri5Fixed { h: 2e-5 },
    )
}

fn max_error(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// RK4 converges at order 4 through all transitions: halving h divides the worst event-time
/// error by ≈ 16. Accepted range 11–22: event times mix the step's error with the cubic
/// Hermite interpolant's O(h⁴), and the stiff Phase 1 hip-spring mode (ω ≈ 300 rad/s, hω ≈
/// 0.06 at h = 2e-4) keeps the largest step slightly pre-asymptotic (measured ≈ 20 → 17).
/// The reference is fixed-step DOPRI5 at h = 2e-5 (error ≈ 1e-15 s).
#[test]
fn rk4_event_times_converge_at_order_four() {
    let (model, schedule, init) = synthetic_step();
    let reference = reference_times();
    let errors: Vec<f64> = [2e-4, 1e-4, 5e-5]
        .iter()
        .map(|&h| {
            max_error(
                &transition_times(&model, &schedule, &init, IntegratorChoice::Rk4 { h }),
                &reference,
            )
        })
        .collect();
    for w in errors.windows(2) {
        let ratio = w[0] / w[1];
        assert!(
            (11.0..22.0).contains(&ratio),
            "RK4 error ratios: {errors:?}"
        );
    }
}

/// Dormand–Prince at a fixed step converges at order ≥ 5 through all transitions: each
/// halving of h divides the worst event-time error by more than 25 (measured 280 and 122 at
/// h = 1e-3 → 5e-4 → 2.5e-4, above the asymptotic 32: the error is dominated by the Phase 4
/// toe-pivot foot mode, pre-asymptotic at these steps; below 1.25e-4 it reaches the 1e-12 s
/// event tolerance). With error control the event-time error follows the tolerance.
#[test]
fn dopri5_converges_at_order_five_and_with_tolerance() {
    let (model, schedule, init) = synthetic_step();
    let reference = reference_times();
    let errors: Vec<f64> = [1e-3, 5e-4, 2.5e-4]
        .iter()
        .map(|&h| {
            max_error(
                &transition_times(
                    &model,
                    &schedule,
                    &init,
                    IntegratorChoice::Dopri5Fixed { h },
                ),
                &reference,
            )
        })
        .collect();
    for w in errors.windows(2) {
        let ratio = w[0] / w[1];
        assert!(ratio > 25.0, "DOPRI5 fixed-step error ratios: {errors:?}");
    }
    let adaptive: Vec<f64> = [1e-6, 1e-8, 1e-10]
        .iter()
        .map(|&tol| {
            max_error(
                &transition_times(
                    &model,
                    &schedule,
                    &init,
                    IntegratorChoice::Dopri5 {
                        rtol: tol,
                        atol: tol * 1e-2,
                        h_max: 5e-3,
                    },
                ),
                &reference,
            )
        })
        .collect();
    // 100× tighter tolerance: at least 20× smaller error, and below 1e-9 s at rtol 1e-10.
    assert!(
        adaptive[0] / adaptive[1] > 20.0 && adaptive[1] / adaptive[2] > 20.0,
        "{adaptive:?}"
    );
    assert!(adaptive[2] < 1e-9, "{adaptive:?}");
}

/// The opt-in folded-leg criterion: the synthetic step (constant moments) completes
/// formally, but a leg segment turns past horizontal on the way; with the criterion on it is
/// a fall, at the first time any of sin θ2, sin θ3, sin θ5, sin θ6 reaches zero.
#[test]
fn folded_leg_is_a_fall_when_asked() {
    let (model, schedule, init) = synthetic_step();
    let mut options = SimOptions {
        recording: Recording::Steps,
        ..SimOptions::default()
    };
    options.fall.leg_inverted = true;
    let result = simulate(&model, &schedule, &init, &options).unwrap();
    assert!(
        matches!(&result.summary.status, Status::Fell { reason } if reason.contains("FALL_LEG_INVERTED")),
        "{:?}",
        result.summary.status
    );
    let t_fall = result.summary.step_time;
    // Up to the fall every shank and thigh points up the body.
    for s in result
        .trajectory
        .samples
        .iter()
        .filter(|s| s.t < t_fall - 1e-9)
    {
        for j in [1, 2, 4, 5] {
            assert!(s.y[j].sin() > 0.0, "segment {j} at t = {}", s.t);
        }
    }
    let (q_end, _) = split(&result.trajectory.samples.last().unwrap().y);
    let min_sin = [1, 2, 4, 5]
        .iter()
        .map(|&j| q_end[j].sin())
        .fold(f64::INFINITY, f64::min);
    assert!(min_sin.abs() < 1e-9, "fall located at sin θ = {min_sin}");
}

/// Event chattering and the wall-clock budget end a step with `Aborted`, never a hang: a
/// limit of 2 events is exceeded by the synthetic step's contact diagnostics; a 1 µs budget
/// by any step (checked every 64 evaluations).
#[test]
fn chattering_and_wall_clock_budget_abort_the_step() {
    let (model, schedule, init) = synthetic_step();
    let options = SimOptions {
        max_events: 2,
        recording: Recording::None,
        ..SimOptions::default()
    };
    let result = simulate(&model, &schedule, &init, &options).unwrap();
    match &result.summary.status {
        Status::Aborted { reason } => assert!(reason.contains("event chattering"), "{reason}"),
        other => panic!("{other:?}"),
    }
    // Diagnostics stop at the limit; the (at most four) phase transitions are always kept.
    assert!(
        result.summary.events.len() <= 2 + 4,
        "{:?}",
        result.summary.events
    );
    let options = SimOptions {
        wall_clock_budget: Some(1e-6),
        recording: Recording::None,
        ..SimOptions::default()
    };
    let result = simulate(&model, &schedule, &init, &options).unwrap();
    match &result.summary.status {
        Status::Aborted { reason } => assert!(reason.contains("wall-clock budget"), "{reason}"),
        other => panic!("{other:?}"),
    }
    let bad = SimOptions {
        wall_clock_budget: Some(0.0),
        ..SimOptions::default()
    };
    assert!(simulate(&model, &schedule, &init, &bad)
        .unwrap_err()
        .to_string()
        .contains("wall_clock_budget"));
}

/// Feedback that adds fixed moments, whatever the state.
struct ConstantFeedback(crate::onyshko_winter::Moments);

impl MomentFeedback for ConstantFeedback {
    fn moments(&self, _t: f64, _phase: Phase, _q: &Q, _qd: &Q) -> crate::onyshko_winter::Moments {
        self.0
    }
}

/// Feedback is added to the schedule's moments and nothing else: splitting constant moments
/// `a + b` into a schedule `a` and a feedback `b` gives the bitwise same step through all
/// four transitions (the RHO criterion and the recorded moments included).
#[test]
fn feedback_adds_to_the_schedule_and_nothing_else() {
    let (model, schedule, init) = synthetic_step();
    let MomentSchedule::Constant { moments } = schedule else {
        unreachable!("the synthetic step has constant moments")
    };
    let b = [3.0, -2.0, 1.5, -1.0, 0.5, 2.5];
    let a: [f64; 6] = std::array::from_fn(|j| moments[j] - b[j]);
    let feedback = ConstantFeedback(crate::onyshko_winter::Moments::from(b));
    let options = SimOptions {
        recording: Recording::Interval { dt: 1e-3 },
        ..SimOptions::default()
    };
    let summed: [f64; 6] = std::array::from_fn(|j| a[j] + b[j]);
    let whole = simulate(&model, &constant(summed), &init, &options).unwrap();
    let split_run =
        simulate_with_feedback(&model, &constant(a), Some(&feedback), &init, &options).unwrap();
    assert_eq!(whole.summary.status, Status::Completed);
    assert_eq!(whole.summary, split_run.summary);
    assert_eq!(
        whole.trajectory.samples.len(),
        split_run.trajectory.samples.len()
    );
    for (w, s) in whole
        .trajectory
        .samples
        .iter()
        .zip(&split_run.trajectory.samples)
    {
        assert_eq!(w.y, s.y);
    }
    // Without feedback the schedule `a` alone gives another step.
    let alone = simulate(&model, &constant(a), &init, &options).unwrap();
    assert_ne!(alone.summary.final_theta, whole.summary.final_theta);
}

/// The LHS impact stops the left heel, conserves the generalised momentum along every motion
/// that keeps the heel still (a null-space basis of J from its SVD), and loses exactly the
/// Carnot energy ½ Δθ̇ᵀ A Δθ̇ (never gains).
#[test]
fn heel_strike_stops_the_heel_and_conserves_momentum_off_it() {
    let model = OnyshkoWinter::table_a1();
    let mut rng = SplitMix(33);
    for _ in 0..50 {
        let (q, qd) = rng.state(0.2, 2.0);
        let y = join(&q, &qd);
        let (_, qd2) = split(&transitions::left_heel_strike(&model, &y).unwrap());
        let heel = model.point_velocity(Phase::ToePivot, Point::LeftHeel, &q, &qd2);
        assert!(heel.norm() < 1e-12, "heel velocity after impact {heel}");
        let a = model.mass_matrix(Phase::ToePivot, &q);
        let jac = model.point_jacobian(Phase::ToePivot, Point::LeftHeel, &q);
        let svd = jac.transpose().svd(true, false);
        let u = svd.u.unwrap();
        let p_before = a * qd;
        let p_after = a * qd2;
        // U (7 × 2) spans range(Jᵀ); projecting the unit vectors off it spans null(J).
        let mut basis = Vec::new();
        for k in 0..7 {
            let mut v = Q::zeros();
            v[k] = 1.0;
            let proj = v - u * (u.transpose() * v);
            if proj.norm() > 1e-6 {
                basis.push(proj);
            }
        }
        assert!(basis.len() >= 5);
        for v in &basis {
            let (b, c) = (v.dot(&p_before), v.dot(&p_after));
            assert!(
                (b - c).abs() < 1e-11 * p_before.norm().max(1.0),
                "{b} vs {c}"
            );
        }
        let dq = qd - qd2;
        let carnot = 0.5 * dq.dot(&(a * dq));
        let (t1, t2) = (0.5 * qd.dot(&p_before), 0.5 * qd2.dot(&p_after));
        assert!(t2 <= t1 + 1e-12);
        assert!(
            ((t1 - t2) - carnot).abs() < 1e-10 * t1.max(1.0),
            "{t1} − {t2} vs {carnot}"
        );
    }
}

/// A step's end state, after the heel strike and the left/right swap, is a consistent Phase 1
/// state: both hips meet (|Δ| ≤ 1e-9 m, |Δ̇| ≤ 1e-9 m/s: one kinematic chain toe → heel becomes
/// two chains from the pins), both feet are on the floor, and a two-step walk of the
/// synthetic step runs its second step from there, its clock continuing.
#[test]
fn next_step_is_a_consistent_double_support_state() {
    let (model, schedule, init) = synthetic_step();
    let w = walk(&model, &schedule, &init, &SimOptions::default(), 2).unwrap();
    let (_, first) = &w.steps[0];
    assert_eq!(first.summary.status, Status::Completed);
    assert_eq!(first.summary.final_phase, Phase::ToePivot);
    let y = join(
        &Q::from(first.summary.final_theta),
        &Q::from(first.summary.final_omega),
    );
    let after = transitions::left_heel_strike(&model, &y).unwrap();
    let (q, qd, s) = transitions::next_step(&model, &after);
    let (gap, gap_rate) = model.hip_gap(&q, &qd, s);
    assert!(gap.norm() < 1e-9, "hip gap {gap}");
    assert!(gap_rate.norm() < 1e-9, "hip gap rate {gap_rate}");
    for point in [Point::RightHeel, Point::LeftToe] {
        let p = model.point(Phase::DoubleSupport, point, &q, s);
        assert!(p.y.abs() < 1e-9, "{point:?} at {p}");
    }
    assert!(w.steps.len() == 2);
    let (start2, _) = &w.steps[1];
    assert_eq!(start2.t0, first.summary.step_time + init.t0);
    assert_eq!(start2.theta, <[f64; 7]>::from(q));
    assert_eq!(w.start_changes().len(), 1);
}

/// A step aborted mid-phase (event chattering here; the wall-clock budget and a failing
/// right-hand side take the same path) reports the state where the integrator stopped: its
/// step time is the time in the reason, and the recorded samples stay in time order. (Found
/// by the `simulate` fuzz target: the summary used to describe the phase's start.)
#[test]
fn an_aborted_step_reports_where_it_stopped() {
    let (model, schedule, init) = synthetic_step();
    let options = SimOptions {
        max_events: 1,
        recording: Recording::Steps,
        ..SimOptions::default()
    };
    let result = simulate(&model, &schedule, &init, &options).unwrap();
    let Status::Aborted { reason } = &result.summary.status else {
        panic!("{:?}", result.summary.status)
    };
    let samples = &result.trajectory.samples;
    let last = samples.last().unwrap();
    assert!(result.summary.step_time > 0.0, "{reason}");
    assert_eq!(last.t, init.t0 + result.summary.step_time);
    assert!(
        reason.contains(&format!("{:.6}", last.t)),
        "{reason} vs t {}",
        last.t
    );
    assert!(samples.windows(2).all(|w| w[0].t <= w[1].t));
    let y_last: [f64; 7] = std::array::from_fn(|i| last.y[i]);
    assert_eq!(result.summary.final_theta, y_last);
}

/// The step-end check evaluates a phase's events in one batch (`Watch::values`: the dynamic
/// ones, then every geometric one under one look-up of the trigonometry). It must give each
/// event exactly what that event gives alone on a fresh system (no cache shared): the same
/// formulas, so bitwise equal, in every phase and with every optional event watched.
#[test]
fn batch_event_values_equal_one_at_a_time() {
    use crate::integrate::EventFunction;
    use events::{watched, Watch};
    use system::PhaseSystem;

    let (model, _, init) = synthetic_step();
    let schedule = constant([12.0, -8.0, 15.0, -20.0, 5.0, 3.0]);
    let fall = FallCriteria {
        knee_below_floor: true,
        leg_inverted: true,
        ..FallCriteria::default()
    };
    let mut rng = SplitMix(17);
    for phase in Phase::ALL {
        for strict in [false, true] {
            let mut events = watched(phase, fall, strict);
            assert!(events.len() >= 5, "{phase:?}");
            for _ in 0..20 {
                let (q, qd) = rng.state(0.05, 1.0);
                let y = join(&q, &qd);
                let t = rng.uniform(0.0, 0.5);
                let mut sys = PhaseSystem::new(&model, &schedule, phase, 0.0, init.s);
                let mut batch = vec![f64::NAN; events.len()];
                Watch::values(&mut events, t, &y, &mut sys, &mut batch).unwrap();
                for (event, &g) in events.iter_mut().zip(&batch) {
                    let mut alone = PhaseSystem::new(&model, &schedule, phase, 0.0, init.s);
                    let g_alone = event.g.value(t, &y, &mut alone).unwrap();
                    assert!(g.is_finite(), "{:?} in {phase:?}", event.g.kind);
                    assert_eq!(
                        g.to_bits(),
                        g_alone.to_bits(),
                        "{:?} in {phase:?}: batch {g}, alone {g_alone}",
                        event.g.kind
                    );
                }
            }
        }
    }
}

/// A state where `[a_ij]` cannot be solved (a NaN angle: the solves refuse a matrix that is
/// not positive definite, NaN included) is an error naming the time and the phase, from the
/// integrators' path (`rhs`, which makes the error in a cold path) and from the event
/// functions' (`accelerations`, which solves and caches) alike; a state that can be solved
/// at the same time is not.
#[test]
fn unsolvable_state_is_an_error_naming_time_and_phase() {
    use crate::integrate::OdeSystem;
    use system::PhaseSystem;

    let (model, _, init) = synthetic_step();
    let schedule = constant([12.0, -8.0, 15.0, -20.0, 5.0, 3.0]);
    for phase in Phase::ALL {
        let mut sys = PhaseSystem::new(&model, &schedule, phase, 0.0, init.s);
        let (mut q, qd) = (Q::from(init.theta), Q::from(init.omega));
        let mut dydt = system::State::zeros();
        assert!(sys.rhs(0.25, &join(&q, &qd), &mut dydt).is_ok(), "{phase}");
        q[3] = f64::NAN;
        let y = join(&q, &qd);
        let named = |e: crate::GaitError, at: f64| {
            matches!(e, crate::GaitError::SingularMassMatrix { t, phase: ref named }
                if t == at && *named == phase.to_string())
        };
        assert!(
            named(sys.rhs(0.25, &y, &mut dydt).unwrap_err(), 0.25),
            "{phase}"
        );
        assert!(
            named(sys.accelerations(0.5, &y).unwrap_err(), 0.5),
            "{phase}"
        );
    }
}

/// The phase system's moments (through its cached table piece) are bitwise the schedule's,
/// for the shipped per-phase schedule and for it perturbed, at the times an RK4 step of
/// 1e-4 s visits in each phase (stages included) and at random times in any order.
#[test]
fn phase_system_moments_are_bitwise_the_schedules() {
    use system::PhaseSystem;

    let sc = crate::scenario::Scenario::normal_walking().unwrap();
    let model = sc.model().unwrap();
    let perturbed = sc
        .schedule
        .clone()
        .perturbed(vec![
            crate::schedule::Perturbation::parse("left_ankle:phase1:+20%").unwrap(),
            crate::schedule::Perturbation::parse("M_rh:t0.2-0.3:-4Nm").unwrap(),
        ])
        .unwrap();
    let y = join(&Q::from(sc.initial.theta), &Q::from(sc.initial.omega));
    let mut rng = SplitMix(5);
    for schedule in [&sc.schedule, &perturbed] {
        for (phase, phase_start) in Phase::ALL.into_iter().zip([0.0, 0.07, 0.13, 0.35]) {
            let sys = PhaseSystem::new(&model, schedule, phase, phase_start, sc.initial.s);
            let mut times: Vec<f64> = (0..3000)
                .flat_map(|n| [0.0, 0.5, 1.0].map(|c| phase_start + (n as f64 + c) * 1e-4))
                .collect();
            times.extend((0..500).map(|_| rng.uniform(phase_start - 0.05, phase_start + 0.4)));
            for t in times {
                let cached = sys.moments(t, &y);
                let full = schedule.at(t, phase, phase_start);
                assert_eq!(
                    cached.map(f64::to_bits),
                    full.map(f64::to_bits),
                    "{phase} t = {t}"
                );
            }
        }
    }
}
