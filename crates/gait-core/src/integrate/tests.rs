//! Cross-integrator tests: convergence orders, dense output, event location, failure outcomes
//! and the no-allocation guarantee. Each tolerance says where it comes from.

use std::f64::consts::{FRAC_PI_2, PI};

use super::*;
use crate::math::Vector;
use crate::{GaitError, Result};

// ---------------------------------------------------------------------------------------------
// Reference problems with known answers.
// ---------------------------------------------------------------------------------------------

/// x'' = −x as y = [x, v]; from [1, 0] the exact solution is x = cos t, v = −sin t.
struct Oscillator;

impl OdeSystem<2> for Oscillator {
    fn rhs(&mut self, _t: f64, y: &Vector<2>, dydt: &mut Vector<2>) -> Result<()> {
        *dydt = Vector::<2>::new(y[1], -y[0]);
        Ok(())
    }
}

fn oscillator_exact(t: f64) -> Vector<2> {
    Vector::<2>::new(t.cos(), -t.sin())
}

/// Nonlinear pendulum θ'' = −sin θ as y = [θ, ω].
struct Pendulum;

impl OdeSystem<2> for Pendulum {
    fn rhs(&mut self, _t: f64, y: &Vector<2>, dydt: &mut Vector<2>) -> Result<()> {
        *dydt = Vector::<2>::new(y[1], -y[0].sin());
        Ok(())
    }
}

/// Vertical throw y = [height, velocity] under gravity `G`.
struct Projectile;
const G: f64 = 9.81;

impl OdeSystem<2> for Projectile {
    fn rhs(&mut self, _t: f64, y: &Vector<2>, dydt: &mut Vector<2>) -> Result<()> {
        *dydt = Vector::<2>::new(y[1], -G);
        Ok(())
    }
}

/// Runs `integ` from `(t0, y0)` to `t_end`, panicking on any non-accepted outcome.
fn run<I: Integrator<2>, S: OdeSystem<2>>(
    integ: &mut I,
    sys: &mut S,
    y0: Vector<2>,
    t_end: f64,
) -> Vector<2> {
    integ.init(sys, 0.0, &y0).unwrap();
    while integ.t() < t_end {
        let outcome = integ.step(sys, t_end).unwrap();
        assert!(
            matches!(outcome, StepOutcome::Accepted { .. }),
            "{outcome:?}"
        );
    }
    assert_eq!(integ.t(), t_end);
    *integ.y()
}

fn max_abs(v: Vector<2>) -> f64 {
    v.amax()
}

/// Global errors at `t_end` of the oscillator for the step sizes `hs`.
fn oscillator_errors<I: Integrator<2>>(
    make: impl Fn(f64) -> I,
    hs: &[f64],
    t_end: f64,
) -> Vec<f64> {
    hs.iter()
        .map(|&h| {
            let y = run(
                &mut make(h),
                &mut Oscillator,
                Vector::<2>::new(1.0, 0.0),
                t_end,
            );
            max_abs(y - oscillator_exact(t_end))
        })
        .collect()
}

fn ratios(errors: &[f64]) -> Vec<f64> {
    errors.windows(2).map(|w| w[0] / w[1]).collect()
}

// ---------------------------------------------------------------------------------------------
// Convergence orders.
// ---------------------------------------------------------------------------------------------

/// Euler is first order: halving h halves the global error at t = 1. The ratio is
/// 2 (1 + O(h)); measured 1.998–1.9995 for h = 0.01 … 0.00125, so ±2.5 % is ample.
#[test]
fn euler_converges_with_order_one() {
    let hs = [0.01, 0.005, 0.0025, 0.00125];
    let r = ratios(&oscillator_errors(|h| Euler::new(h).unwrap(), &hs, 1.0));
    assert!(r.iter().all(|r| (1.95..2.05).contains(r)), "{r:?}");
}

/// RK4 is fourth order: ratio 2⁴ (1 + O(h)) = 16. Measured 16.10–16.38 on t ∈ [0, 10] for
/// h = 0.1 … 0.0125 (the O(h) term shrinks as h does); 15–17.5 accepts that and would still
/// reject order 3 (ratio 8) or 5 (32). The smallest error (1.7e-9) is far above round-off
/// (~800 steps × 1e-16).
#[test]
fn rk4_converges_with_order_four() {
    let hs = [0.1, 0.05, 0.025, 0.0125];
    let r = ratios(&oscillator_errors(|h| Rk4::new(h).unwrap(), &hs, 10.0));
    assert!(r.iter().all(|r| (15.0..17.5).contains(r)), "{r:?}");
}

/// The same on the nonlinear pendulum (θ0 = 1 rad) against a DOPRI5 reference at
/// rtol = atol = 1e-13, which differs from one at 1e-14 by 4e-13, < 0.1 % of the smallest RK4
/// error (1.2e-9). Measured 15.4–15.9 for h = 0.1 … 0.0125; 14–18 as for the oscillator,
/// a little wider below because the ratio approaches 16 from below here. (With θ0 = 2 rad the
/// asymptotic range starts only near h = 0.02: ratios 9.0, 13.1, 14.7, 15.2.)
#[test]
fn rk4_converges_with_order_four_on_the_pendulum() {
    let y0 = Vector::<2>::new(1.0, 0.0);
    let t_end = 10.0;
    let mut reference = Dopri5::new(Dopri5Options::default().rtol(1e-13).atol(1e-13)).unwrap();
    let y_ref = run(&mut reference, &mut Pendulum, y0, t_end);
    let errors: Vec<f64> = [0.1, 0.05, 0.025, 0.0125]
        .iter()
        .map(|&h| max_abs(run(&mut Rk4::new(h).unwrap(), &mut Pendulum, y0, t_end) - y_ref))
        .collect();
    let r = ratios(&errors);
    assert!(errors[3] > 100.0 * 1e-12, "{errors:?}");
    assert!(
        r.iter().all(|r| (14.0..18.0).contains(r)),
        "{r:?} {errors:?}"
    );
}

/// DOPRI5 with a forced fixed step is fifth order: ratio 2⁵ = 32 (1 + O(h)). Measured
/// 33.4–34.2 for h = 0.4 … 0.05 on t ∈ [0, 10]; 29–36 accepts that and rejects order 4 (16)
/// or 6 (64).
#[test]
fn dopri5_fixed_step_converges_with_order_five() {
    let hs = [0.4, 0.2, 0.1, 0.05];
    let r = ratios(&oscillator_errors(
        |h| Dopri5::new(Dopri5Options::default().fixed_step(Some(h))).unwrap(),
        &hs,
        10.0,
    ));
    assert!(r.iter().all(|r| (29.0..36.0).contains(r)), "{r:?}");
}

/// With error control the global error is proportional to the tolerance (HNW §II.4: the
/// local error per step is held at ~tol and the propagated 5th-order solution is more
/// accurate than the estimate). Measured: each 10× tighter rtol = atol gives 9.4–10.5×
/// smaller error for tol = 1e-4 … 1e-10. Bounds 7–14 per decade (an exponent of 0.85–1.15),
/// and the error stays within 0.1–10× tol·t_end.
#[test]
fn dopri5_global_error_scales_with_tolerance() {
    let t_end = 10.0;
    let tols = [1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10];
    let errors: Vec<f64> = tols
        .iter()
        .map(|&tol| {
            let mut s = Dopri5::new(Dopri5Options::default().rtol(tol).atol(tol)).unwrap();
            max_abs(
                run(&mut s, &mut Oscillator, Vector::<2>::new(1.0, 0.0), t_end)
                    - oscillator_exact(t_end),
            )
        })
        .collect();
    let r = ratios(&errors);
    assert!(
        r.iter().all(|r| (7.0..14.0).contains(r)),
        "{r:?} {errors:?}"
    );
    for (e, tol) in errors.iter().zip(tols) {
        assert!(*e > 0.1 * tol && *e < 10.0 * tol * t_end, "{e} vs {tol}");
    }
}

/// Work counters add up: init costs 1 evaluation and the starting-step guess 1 more; each
/// trial step 6 (FSAL).
#[test]
fn dopri5_counts_evaluations() {
    let mut s = Dopri5::new(Dopri5Options::default().rtol(1e-8)).unwrap();
    run(&mut s, &mut Pendulum, Vector::<2>::new(2.0, 0.0), 10.0);
    let st = s.stats();
    assert_eq!(st.n_rhs, 2 + 6 * (st.n_accepted + st.n_rejected));
    assert!(st.n_accepted > 10);
}

// ---------------------------------------------------------------------------------------------
// Dense output.
// ---------------------------------------------------------------------------------------------

/// Error of the interpolant at the middle of one step of size `h` taken from the exact state
/// at t0 = 0.3 on the oscillator.
fn mid_step_error<I: Integrator<2>>(mut integ: I) -> f64 {
    let t0 = 0.3;
    integ
        .init(&mut Oscillator, t0, &oscillator_exact(t0))
        .unwrap();
    let StepOutcome::Accepted { t_old, t_new } = integ.step(&mut Oscillator, 100.0).unwrap() else {
        panic!("step failed");
    };
    let t_mid = 0.5 * (t_old + t_new);
    max_abs(integ.interpolate(t_mid).unwrap() - oscillator_exact(t_mid))
}

/// DOPRI5's dense output has order 4, so its local error is O(h⁵): halving h divides the
/// mid-step error by 2⁵ = 32 (1 + O(h)). Bounds 28–37 as for the step itself; the errors
/// themselves (h = 0.2: ~1e-7 … h = 0.025: ~4e-12) stay far above round-off.
#[test]
fn dopri5_dense_output_is_locally_fifth_order() {
    let errors: Vec<f64> = [0.2, 0.1, 0.05, 0.025]
        .iter()
        .map(|&h| {
            mid_step_error(Dopri5::<2>::new(Dopri5Options::default().fixed_step(Some(h))).unwrap())
        })
        .collect();
    let r = ratios(&errors);
    assert!(
        r.iter().all(|r| (28.0..37.0).contains(r)),
        "{r:?} {errors:?}"
    );
    assert!(errors[0] < 1e-6, "{errors:?}");
}

/// The cubic Hermite interpolant has local error O(h⁴) (θ²(1−θ)² h⁴ y⁗/24 at most), which
/// dominates RK4's O(h⁵) end-point error: ratio 16 at mid-step, bounds 14–18.
#[test]
fn rk4_dense_output_is_locally_fourth_order() {
    let errors: Vec<f64> = [0.2, 0.1, 0.05, 0.025]
        .iter()
        .map(|&h| mid_step_error(Rk4::<2>::new(h).unwrap()))
        .collect();
    let r = ratios(&errors);
    assert!(
        r.iter().all(|r| (14.0..18.0).contains(r)),
        "{r:?} {errors:?}"
    );
}

/// The interpolant returns the stored end values exactly and refuses times outside the step.
#[test]
fn interpolate_hits_the_step_ends_and_checks_its_range() {
    let mut s = Dopri5::new(Dopri5Options::default()).unwrap();
    assert!(s.interpolate(0.0).is_err()); // no step yet
    s.init(&mut Oscillator, 0.0, &Vector::<2>::new(1.0, 0.0))
        .unwrap();
    let y0 = *s.y();
    let StepOutcome::Accepted { t_old, t_new } = s.step(&mut Oscillator, 1.0).unwrap() else {
        panic!()
    };
    assert_eq!(s.last_step(), Some((t_old, t_new)));
    assert_eq!(s.interpolate(t_old).unwrap(), y0);
    assert_eq!(s.interpolate(t_new).unwrap(), *s.y());
    assert!(matches!(
        s.interpolate(t_new + 1e-3),
        Err(GaitError::InvalidArgument { .. })
    ));
    assert!(s.interpolate(t_old - 1e-3).is_err());

    let mut e = Euler::new(0.1).unwrap();
    e.init(&mut Oscillator, 0.0, &y0).unwrap();
    e.step(&mut Oscillator, 1.0).unwrap();
    assert_eq!(e.interpolate(0.1).unwrap(), *e.y());
    assert!(e.interpolate(0.2).is_err());
}

/// Fixed-step methods land on `t_max` exactly and keep their grid otherwise.
#[test]
fn fixed_step_lands_on_t_max() {
    let mut rk = Rk4::new(0.3).unwrap();
    rk.init(&mut Oscillator, 0.0, &Vector::<2>::new(1.0, 0.0))
        .unwrap();
    let mut ends = Vec::new();
    while rk.t() < 1.0 {
        if let StepOutcome::Accepted { t_new, .. } = rk.step(&mut Oscillator, 1.0).unwrap() {
            ends.push(t_new);
        }
    }
    assert_eq!(ends.len(), 4);
    assert!((ends[2] - 0.9).abs() < 1e-15);
    assert_eq!(ends[3], 1.0);
}

// ---------------------------------------------------------------------------------------------
// Event location.
// ---------------------------------------------------------------------------------------------

fn position<S: ?Sized>(_t: f64, y: &Vector<2>, _sys: &mut S) -> Result<f64> {
    Ok(y[0])
}

type PositionEvent<S> = fn(f64, &Vector<2>, &mut S) -> Result<f64>;

fn tight() -> Dopri5<2> {
    Dopri5::new(Dopri5Options::default().rtol(1e-12).atol(1e-12)).unwrap()
}

/// x = cos t falls through 0 at t = π/2. With rtol = atol = 1e-12 the state error near π/2
/// is ~1e-12 and the dense output's is smaller, so the located time is within ~1e-12 of π/2
/// (|dx/dt| = 1 there); required ≤ 1e-10.
#[test]
fn locates_the_oscillator_zero_at_half_pi() {
    let mut events = [Event::terminal(
        position::<Oscillator> as PositionEvent<Oscillator>,
        Direction::Falling,
    )];
    let mut s = tight();
    let end = integrate_to(
        &mut s,
        &mut Oscillator,
        0.0,
        &Vector::<2>::new(1.0, 0.0),
        10.0,
        &mut events,
        &RootOptions::default(),
        |_| {},
    )
    .unwrap();
    let Stop::Event(hit) = end.stop else {
        panic!("{:?}", end.stop)
    };
    assert_eq!(
        (hit.index, hit.crossing, hit.terminal),
        (0, Direction::Falling, true)
    );
    assert!((hit.t - FRAC_PI_2).abs() <= 1e-10, "{}", hit.t - FRAC_PI_2);
    assert!((hit.y - oscillator_exact(hit.t)).amax() < 1e-10);
    // Reported past the crossing: x(t_e) ≤ 0.
    assert!(hit.y[0] <= 0.0);
    assert_eq!((end.t, end.y), (hit.t, hit.y));
}

/// x = cos t crossing the level `self.0` (falling for t in (0, π)).
struct Level(f64);

impl<S: ?Sized> EventFunction<S, 2> for Level {
    fn value(&mut self, _t: f64, y: &Vector<2>, _sys: &mut S) -> Result<f64> {
        Ok(y[0] - self.0)
    }
}

/// Many non-terminal events in one step, then a terminal one: the driver reports every
/// crossing, in time order, each located within 1e-9 s of the exact time (the levels are
/// cos t_k for t_k = 0.3 + 0.001 k, a few DOPRI5 steps), whether it keeps the
/// events' values on the stack (10 events) or on the heap (more than its 16).
#[test]
fn many_events_in_one_step_are_all_reported_in_order() {
    for n in [10, 40] {
        let t_k = |k: usize| 0.3 + 0.001 * k as f64;
        let mut events: Vec<Event<Level, 2>> = (0..n)
            .rev() // out of time order in the slice
            .map(|k| Event::new(Level(t_k(k).cos()), Direction::Falling))
            .collect();
        events.push(Event::terminal(Level(0.0), Direction::Falling));
        let mut hits = Vec::new();
        let mut steps = Vec::new();
        let end = integrate_to(
            &mut tight(),
            &mut Oscillator,
            0.0,
            &Vector::<2>::new(1.0, 0.0),
            10.0,
            &mut events,
            &RootOptions::default(),
            |p| match p {
                Progress::Event(hit) => hits.push((hit.index, hit.t)),
                Progress::Step { t_old, t_new, .. } => steps.push((t_old, t_new)),
            },
        )
        .unwrap();
        assert!(
            matches!(end.stop, Stop::Event(hit) if hit.index == n),
            "{n}"
        );
        assert!((end.t - FRAC_PI_2).abs() < 1e-9);
        assert_eq!(hits.len(), n + 1, "{n}");
        for (i, &(index, t)) in hits[..n].iter().enumerate() {
            assert_eq!(index, n - 1 - i, "{n}: hit {i}");
            assert!((t - t_k(i)).abs() < 1e-9, "{n}: hit {i} at {t}");
        }
        // Several crossings in one step: the search went on from non-terminal hits.
        let most_in_a_step = steps
            .iter()
            .map(|(a, b)| hits.iter().filter(|&&(_, t)| *a < t && t <= *b).count())
            .max();
        assert!(most_in_a_step >= Some(3), "{n}: {most_in_a_step:?}");
    }
}

/// `sys` integrated from `(0, y0)` to `t_end` without events: the end of every step, and
/// where it finished.
fn step_ends<I, S, const N: usize>(
    integ: &mut I,
    sys: &mut S,
    y0: &Vector<N>,
    t_end: f64,
) -> (Vec<f64>, Finish<N>)
where
    I: Integrator<N>,
    S: OdeSystem<N>,
{
    let mut ends = Vec::new();
    let end = integrate_to(
        integ,
        sys,
        0.0,
        y0,
        t_end,
        &mut [] as &mut [Event<NoEvent, N>],
        &RootOptions::default(),
        |p| {
            if let Progress::Step { t_new, .. } = p {
                ends.push(t_new);
            }
        },
    )
    .unwrap();
    (ends, end)
}

/// The oscillator, recording what `integrate_to` tells it after each accepted step.
#[derive(Default)]
struct Told {
    accepted: Vec<(f64, Vector<2>, Vector<2>)>,
}

impl OdeSystem<2> for Told {
    fn rhs(&mut self, t: f64, y: &Vector<2>, dydt: &mut Vector<2>) -> Result<()> {
        Oscillator.rhs(t, y, dydt)
    }

    fn accepted(&mut self, t: f64, y: &Vector<2>, dydt: &Vector<2>) {
        self.accepted.push((t, *y, *dydt));
    }
}

/// `OdeSystem::accepted` hears of the start and of every accepted step's end, in order, with
/// the integrator's state there and f at it (`Integrator::derivative`, the next step's first
/// stage): bitwise f(t, y), for each method.
#[test]
fn accepted_hears_every_step_end_with_its_derivative() {
    fn check<I: Integrator<2>>(mut integ: I) {
        let mut sys = Told::default();
        let (mut ends, _) = step_ends(&mut integ, &mut sys, &Vector::<2>::new(1.0, 0.0), 1.0);
        ends.insert(0, 0.0);
        assert!(ends.len() > 5);
        let told: Vec<f64> = sys.accepted.iter().map(|a| a.0).collect();
        assert_eq!(told, ends);
        assert_eq!(sys.accepted.last().unwrap().1, *integ.y());
        for (t, y, dydt) in &sys.accepted {
            let mut f = Vector::<2>::zeros();
            Oscillator.rhs(*t, y, &mut f).unwrap();
            assert_eq!(*dydt, f, "t = {t}");
        }
        assert_eq!(*integ.derivative(), sys.accepted.last().unwrap().2);
    }
    check(Euler::new(0.1).unwrap());
    check(Rk4::new(0.1).unwrap());
    check(tight());
}

/// y = v t − g t²/2 returns to 0 at 2v/g. The solution is a quadratic, which DOPRI5 (order 5,
/// dense order 4) and RK4 + Hermite (cubic) reproduce to round-off, so only the root finder's
/// 1e-12 bracket remains. The throw starts at g = 0 exactly: that must not count as an event.
#[test]
fn locates_the_projectile_landing_to_1e_12() {
    let v = 3.0;
    let t_land = 2.0 * v / G;
    let y0 = Vector::<2>::new(0.0, v);
    let opts = RootOptions::default();
    type Run<'a> = &'a mut dyn FnMut(&mut [Event<PositionEvent<Projectile>, 2>]) -> Finish<2>;
    let check = |integ: Run<'_>| {
        let mut events = [Event::terminal(
            position::<Projectile> as PositionEvent<Projectile>,
            Direction::Falling,
        )];
        let end = integ(&mut events);
        let Stop::Event(hit) = end.stop else {
            panic!("{:?}", end.stop)
        };
        assert!((hit.t - t_land).abs() <= 1e-12, "{:e}", hit.t - t_land);
        assert!((hit.y[1] + v).abs() < 1e-11);
    };
    check(&mut |ev| {
        integrate_to(
            &mut Dopri5::new(Dopri5Options::default()).unwrap(),
            &mut Projectile,
            0.0,
            &y0,
            5.0,
            ev,
            &opts,
            |_| {},
        )
        .unwrap()
    });
    check(&mut |ev| {
        integrate_to(
            &mut Rk4::new(0.05).unwrap(),
            &mut Projectile,
            0.0,
            &y0,
            5.0,
            ev,
            &opts,
            |_| {},
        )
        .unwrap()
    });
}

/// On x = cos t over [0, 10]: falling zeros at π/2, 5π/2; a rising one at 3π/2. Non-terminal
/// events are all reported, in time order, and only in their direction. Tolerance 1e-10 as
/// for the single event.
#[test]
fn direction_filters_crossings() {
    let cases = [
        (Direction::Falling, vec![FRAC_PI_2, 2.5 * PI]),
        (Direction::Rising, vec![1.5 * PI]),
        (Direction::Either, vec![FRAC_PI_2, 1.5 * PI, 2.5 * PI]),
    ];
    for (direction, expected) in cases {
        let mut events = [Event::new(
            position::<Oscillator> as PositionEvent<Oscillator>,
            direction,
        )];
        let mut found = Vec::new();
        let end = integrate_to(
            &mut tight(),
            &mut Oscillator,
            0.0,
            &Vector::<2>::new(1.0, 0.0),
            10.0,
            &mut events,
            &RootOptions::default(),
            |p| {
                if let Progress::Event(hit) = p {
                    assert!(direction.accepts(hit.crossing));
                    found.push(hit.t);
                }
            },
        )
        .unwrap();
        assert_eq!(end.stop, Stop::EndTime);
        assert_eq!(end.t, 10.0);
        assert_eq!(found.len(), expected.len(), "{direction:?}: {found:?}");
        for (t, t_exact) in found.iter().zip(&expected) {
            assert!(
                (t - t_exact).abs() < 1e-10,
                "{direction:?}: {t} vs {t_exact}"
            );
        }
    }
}

/// g exactly zero at a step end: reported there once, and the next step, which starts at
/// g = 0, is not armed. g = t − 1 with RK4 steps of 0.5 s crosses at the grid point t = 1.
#[test]
fn zero_at_a_step_end_fires_once() {
    let g = |t: f64, _y: &Vector<2>, _: &mut Oscillator| Ok(t - 1.0);
    let mut events = [Event::new(g, Direction::Either)];
    let mut found = Vec::new();
    integrate_to(
        &mut Rk4::new(0.5).unwrap(),
        &mut Oscillator,
        0.0,
        &Vector::<2>::new(1.0, 0.0),
        3.0,
        &mut events,
        &RootOptions::default(),
        |p| {
            if let Progress::Event(hit) = p {
                found.push((hit.t, hit.crossing));
            }
        },
    )
    .unwrap();
    assert_eq!(found, vec![(1.0, Direction::Rising)]);
}

/// A throw from the floor (g = 0 at t0) with `Direction::Either`: the start is not an event,
/// the first one is the landing.
#[test]
fn zero_at_the_start_is_not_an_event() {
    let mut events = [Event::terminal(
        position::<Projectile> as PositionEvent<Projectile>,
        Direction::Either,
    )];
    let end = integrate_to(
        &mut Dopri5::new(Dopri5Options::default()).unwrap(),
        &mut Projectile,
        0.0,
        &Vector::<2>::new(0.0, 3.0),
        5.0,
        &mut events,
        &RootOptions::default(),
        |_| {},
    )
    .unwrap();
    let Stop::Event(hit) = end.stop else {
        panic!("{:?}", end.stop)
    };
    assert_eq!(hit.crossing, Direction::Falling);
    assert!((hit.t - 6.0 / G).abs() <= 1e-12);
}

/// Two events in one step: the earliest is returned, whatever its index. x = cos t crosses
/// 0.5 at π/3 and 0 at π/2; a single fixed step of 2 s contains both.
#[test]
fn returns_the_earliest_event_of_a_step() {
    let late = |_t: f64, y: &Vector<2>, _: &mut Oscillator| Ok(y[0]);
    let early = |_t: f64, y: &Vector<2>, _: &mut Oscillator| Ok(y[0] - 0.5);
    type DynEvent<'a> = &'a dyn Fn(f64, &Vector<2>, &mut Oscillator) -> Result<f64>;
    let mut events: [Event<DynEvent<'_>, 2>; 2] = [
        Event::terminal(&late, Direction::Falling),
        Event::terminal(&early, Direction::Falling),
    ];
    let mut s = Dopri5::new(Dopri5Options::default().fixed_step(Some(2.0))).unwrap();
    s.init(&mut Oscillator, 0.0, &Vector::<2>::new(1.0, 0.0))
        .unwrap();
    s.step(&mut Oscillator, 10.0).unwrap();
    let hit = locate_event(
        &mut events,
        &mut Oscillator,
        &s,
        0.0,
        &RootOptions::default(),
    )
    .unwrap()
    .unwrap();
    assert_eq!(hit.index, 1);
    // One 2 s step of DOPRI5 is accurate to ~3e-2 only (measured 2.8e-2 at the root); the
    // root is that of the interpolant, checked next.
    assert!((hit.t - PI / 3.0).abs() < 0.05, "{}", hit.t);
    let g = s.interpolate(hit.t).unwrap()[0] - 0.5;
    assert!(g <= 0.0 && g > -1e-11, "{g}");
}

/// A terminal event stops the driver, and restarting at the event (t_e, y_e) with the same
/// event finds the next falling zero (5π/2), not the one just handled. The restart state is
/// past the crossing, or exactly on it: both must not re-trigger.
#[test]
fn terminal_event_stops_and_restart_does_not_retrigger() {
    let mut events = [Event::terminal(
        position::<Oscillator> as PositionEvent<Oscillator>,
        Direction::Falling,
    )];
    let mut s = tight();
    let opts = RootOptions::default();
    let first = integrate_to(
        &mut s,
        &mut Oscillator,
        0.0,
        &Vector::<2>::new(1.0, 0.0),
        20.0,
        &mut events,
        &opts,
        |_| {},
    )
    .unwrap();
    assert!(
        s.t() > first.t,
        "the integrator's own state is past the event"
    );
    for y_restart in [first.y, Vector::<2>::new(0.0, first.y[1])] {
        let second = integrate_to(
            &mut s,
            &mut Oscillator,
            first.t,
            &y_restart,
            20.0,
            &mut events,
            &opts,
            |_| {},
        )
        .unwrap();
        let Stop::Event(hit) = second.stop else {
            panic!("{:?}", second.stop)
        };
        assert!((hit.t - 2.5 * PI).abs() < 1e-9, "{}", hit.t);
    }
}

/// A bouncing ball as a hybrid simulation: height event (falling, terminal), reset v ← −e v.
/// Impact times are exact: t1 = sqrt(2 h0/g), then flights of 2 eᵏ v1 / g. Each restart starts
/// at height ≤ 0 (past the crossing) and must not re-trigger; the 1e-9 bound allows the
/// accumulation of 1e-12 per impact over 10 impacts.
#[test]
fn bouncing_ball_impact_times() {
    let (h0, e) = (1.0, 0.8);
    let mut events = [Event::terminal(
        position::<Projectile> as PositionEvent<Projectile>,
        Direction::Falling,
    )];
    let mut s = Dopri5::new(Dopri5Options::default()).unwrap();
    let (mut t, mut y) = (0.0, Vector::<2>::new(h0, 0.0));
    let t1 = (2.0 * h0 / G).sqrt();
    let mut t_exact = t1;
    let mut v = G * t1;
    for _bounce in 0..10 {
        let end = integrate_to(
            &mut s,
            &mut Projectile,
            t,
            &y,
            100.0,
            &mut events,
            &RootOptions::default(),
            |_| {},
        )
        .unwrap();
        assert!(matches!(end.stop, Stop::Event(_)), "{:?}", end.stop);
        assert!((end.t - t_exact).abs() < 1e-9, "{} vs {}", end.t, t_exact);
        (t, y) = (end.t, end.y);
        y[1] *= -e;
        v *= e;
        t_exact += 2.0 * v / G;
    }
}

/// An event function that needs the system: it asks for the acceleration (here the
/// oscillator's v' = −x, so the event is x = 0 again) through `&mut S`.
#[test]
fn event_functions_can_call_the_system() {
    let accel = |t: f64, y: &Vector<2>, sys: &mut Oscillator| {
        let mut dydt = Vector::<2>::zeros();
        sys.rhs(t, y, &mut dydt)?;
        Ok(-dydt[1])
    };
    let mut events = [Event::terminal(accel, Direction::Falling)];
    let end = integrate_to(
        &mut tight(),
        &mut Oscillator,
        0.0,
        &Vector::<2>::new(1.0, 0.0),
        10.0,
        &mut events,
        &RootOptions::default(),
        |_| {},
    )
    .unwrap();
    assert!((end.t - FRAC_PI_2).abs() < 1e-10);
}

#[test]
fn locate_event_checks_its_arguments() {
    let mut events = [Event::terminal(
        position::<Oscillator> as PositionEvent<Oscillator>,
        Direction::Falling,
    )];
    let mut s = tight();
    let opts = RootOptions::default();
    assert!(locate_event(&mut events, &mut Oscillator, &s, 0.0, &opts).is_err()); // no step
    s.init(&mut Oscillator, 0.0, &Vector::<2>::new(1.0, 0.0))
        .unwrap();
    s.step(&mut Oscillator, 1.0).unwrap();
    let (t_old, t_new) = s.last_step().unwrap();
    assert!(locate_event(&mut events, &mut Oscillator, &s, t_new + 1.0, &opts).is_err());
    assert_eq!(
        locate_event(&mut events, &mut Oscillator, &s, t_old, &opts).unwrap(),
        None
    );
    assert_eq!(
        locate_event(&mut events, &mut Oscillator, &s, t_new, &opts).unwrap(),
        None
    );
    let nan = |_t: f64, _y: &Vector<2>, _: &mut Oscillator| Ok(f64::NAN);
    assert!(locate_event(
        &mut [Event::new(nan, Direction::Either)],
        &mut Oscillator,
        &s,
        t_old,
        &opts
    )
    .is_err());
    let empty: &mut [Event<NoEvent, 2>] = &mut [];
    assert_eq!(
        locate_event(empty, &mut Oscillator, &s, t_old, &opts).unwrap(),
        None
    );
}

// ---------------------------------------------------------------------------------------------
// Failures are outcomes or errors, never panics.
// ---------------------------------------------------------------------------------------------

/// y' = y², y(0) = 1 blows up at t = 1 (y = 1/(1 − t)). DOPRI5 shrinks h until it hits the
/// 10 ε |t| floor and reports `StepSizeTooSmall` near t = 1 (the numerical solution, with
/// its O(tol) error, blows up a little off t = 1: measured 1 + 2.4e-7 at rtol = 1e-6); with
/// `h_min = 1e-6` it gives up earlier, also with y ≫ 1. Nothing panics.
#[test]
fn blow_up_reports_step_size_too_small() {
    let mut sys = |_t: f64, y: &Vector<1>, dydt: &mut Vector<1>| {
        dydt[0] = y[0] * y[0];
        Ok(())
    };
    for (h_min, t_lo, t_hi) in [(0.0, 1.0 - 1e-5, 1.0 + 1e-5), (1e-6, 0.99, 1.0 + 1e-5)] {
        let mut s = Dopri5::new(Dopri5Options::default().h_min(h_min)).unwrap();
        s.init(&mut sys, 0.0, &Vector::<1>::new(1.0)).unwrap();
        let outcome = loop {
            match s.step(&mut sys, 2.0).unwrap() {
                StepOutcome::Accepted { .. } => {}
                other => break other,
            }
        };
        let StepOutcome::StepSizeTooSmall { t, h } = outcome else {
            panic!("{outcome:?}")
        };
        assert!(t > t_lo && t < t_hi, "t = {t}");
        assert!(h < h_min.max(10.0 * f64::EPSILON * t), "h = {h}");
        assert_eq!(s.t(), t);
        assert!(s.y()[0].is_finite() && s.y()[0] > 1e3, "y = {}", s.y()[0]);
    }
}

/// A right-hand side that turns NaN for t > 0.5: the fixed-step methods report `NonFinite`
/// at the first step that reaches past it; DOPRI5 rejects such trials, shrinks toward 0.5
/// and reports `NonFinite` when the step underflows. The state stays at the last good point.
#[test]
fn non_finite_state_is_reported() {
    fn nan_after_half(t: f64, _y: &Vector<1>, dydt: &mut Vector<1>) -> Result<()> {
        dydt[0] = if t > 0.5 { f64::NAN } else { 1.0 };
        Ok(())
    }
    let mut sys = nan_after_half;
    let y0 = Vector::<1>::new(0.0);

    let mut euler = Euler::new(0.2).unwrap();
    euler.init(&mut sys, 0.0, &y0).unwrap();
    euler.step(&mut sys, 1.0).unwrap();
    euler.step(&mut sys, 1.0).unwrap();
    assert!(
        matches!(euler.step(&mut sys, 1.0).unwrap(), StepOutcome::NonFinite { t, .. } if (t - 0.4).abs() < 1e-15)
    );
    assert!((euler.t() - 0.4).abs() < 1e-15 && euler.y()[0].is_finite());

    let mut s = Dopri5::new(Dopri5Options::default()).unwrap();
    s.init(&mut sys, 0.0, &y0).unwrap();
    let outcome = loop {
        match s.step(&mut sys, 1.0).unwrap() {
            StepOutcome::Accepted { .. } => {}
            other => break other,
        }
    };
    let StepOutcome::NonFinite { t, .. } = outcome else {
        panic!("{outcome:?}")
    };
    assert!(t <= 0.5 && t > 0.5 - 1e-9, "t = {t}");
    assert!((s.y()[0] - t).abs() < 1e-12);

    // DOPRI5 with a fixed step reports at once.
    let mut s = Dopri5::new(Dopri5Options::default().fixed_step(Some(0.3))).unwrap();
    s.init(&mut sys, 0.0, &y0).unwrap();
    s.step(&mut sys, 1.0).unwrap();
    assert!(matches!(
        s.step(&mut sys, 1.0).unwrap(),
        StepOutcome::NonFinite { .. }
    ));

    // The driver hands the outcome back.
    let end = integrate_to(
        &mut Rk4::new(0.2).unwrap(),
        &mut sys,
        0.0,
        &y0,
        1.0,
        &mut [] as &mut [Event<NoEvent, 1>],
        &RootOptions::default(),
        |_| {},
    )
    .unwrap();
    assert!(
        matches!(end.stop, Stop::GaveUp(StepOutcome::NonFinite { .. })),
        "{:?}",
        end.stop
    );
}

#[test]
fn max_steps_is_an_outcome() {
    let mut s = Dopri5::new(Dopri5Options::default().max_steps(3).h_max(Some(0.01))).unwrap();
    s.init(&mut Oscillator, 0.0, &Vector::<2>::new(1.0, 0.0))
        .unwrap();
    for _ in 0..3 {
        assert!(matches!(
            s.step(&mut Oscillator, 1.0).unwrap(),
            StepOutcome::Accepted { .. }
        ));
    }
    assert_eq!(
        s.step(&mut Oscillator, 1.0).unwrap(),
        StepOutcome::MaxStepsReached { t: s.t() }
    );
}

/// Errors of the right-hand side come back unchanged; the state stays where it was.
#[test]
fn rhs_errors_propagate() {
    let mut sys = |t: f64, y: &Vector<1>, dydt: &mut Vector<1>| {
        if t > 0.25 {
            return Err(GaitError::SingularMassMatrix {
                t,
                phase: "test".into(),
            });
        }
        *dydt = *y;
        Ok(())
    };
    let y0 = Vector::<1>::new(1.0);
    let mut s = Dopri5::new(Dopri5Options::default().h_init(Some(0.1))).unwrap();
    s.init(&mut sys, 0.0, &y0).unwrap();
    let mut result = Ok(StepOutcome::MaxStepsReached { t: 0.0 });
    for _ in 0..10 {
        result = s.step(&mut sys, 1.0);
        if result.is_err() {
            break;
        }
    }
    assert!(matches!(result, Err(GaitError::SingularMassMatrix { .. })));
    assert!(s.t() <= 0.25);
    let mut rk = Rk4::new(0.5).unwrap();
    rk.init(&mut sys, 0.0, &y0).unwrap();
    assert!(rk.step(&mut sys, 1.0).is_err());
    assert_eq!(rk.t(), 0.0);
}

#[test]
fn bad_calls_are_invalid_arguments() {
    let y0 = Vector::<2>::new(1.0, 0.0);
    let mut s = Dopri5::new(Dopri5Options::default()).unwrap();
    assert!(s.step(&mut Oscillator, 1.0).is_err()); // before init
    assert!(s.init(&mut Oscillator, f64::NAN, &y0).is_err());
    assert!(s
        .init(&mut Oscillator, 0.0, &Vector::<2>::new(f64::INFINITY, 0.0))
        .is_err());
    s.init(&mut Oscillator, 0.0, &y0).unwrap();
    assert!(matches!(
        s.step(&mut Oscillator, 0.0),
        Err(GaitError::InvalidArgument { .. })
    )); // backwards
    let mut rk = Rk4::new(0.1).unwrap();
    assert!(rk.step(&mut Oscillator, 1.0).is_err());
    let none: &mut [Event<NoEvent, 2>] = &mut [];
    assert!(integrate_to(
        &mut s,
        &mut Oscillator,
        1.0,
        &y0,
        1.0,
        none,
        &RootOptions::default(),
        |_| {}
    )
    .is_err());
}

// ---------------------------------------------------------------------------------------------
// No allocation per step.
// ---------------------------------------------------------------------------------------------

mod allocations {
    //! A counting global allocator for this test binary (it forwards to `System`). Counts are
    //! per thread, so tests running in parallel do not disturb each other.

    use std::alloc::{GlobalAlloc, Layout, System};
    use std::cell::Cell;

    struct Counting;

    thread_local! {
        static COUNT: Cell<u64> = const { Cell::new(0) };
    }

    fn bump() {
        let _ = COUNT.try_with(|c| c.set(c.get() + 1));
    }

    // SAFETY: forwards every call to `System` unchanged; only counts.
    unsafe impl GlobalAlloc for Counting {
        unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
            bump();
            // SAFETY: same contract as the caller's.
            unsafe { System.alloc(layout) }
        }
        unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
            bump();
            // SAFETY: same contract as the caller's.
            unsafe { System.alloc_zeroed(layout) }
        }
        unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
            bump();
            // SAFETY: same contract as the caller's.
            unsafe { System.realloc(ptr, layout, new_size) }
        }
        unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
            // SAFETY: same contract as the caller's.
            unsafe { System.dealloc(ptr, layout) }
        }
    }

    #[global_allocator]
    static GLOBAL: Counting = Counting;

    /// Allocations made on this thread so far.
    pub(super) fn count() -> u64 {
        COUNT.with(Cell::get)
    }
}

/// init, step, interpolate, event location and the driver allocate nothing (14-state system,
/// the size of the 7-segment model's [q, qd]).
#[test]
fn stepping_does_not_allocate() {
    const N: usize = 14;
    let mut sys = |_t: f64, y: &Vector<N>, dydt: &mut Vector<N>| {
        for i in 0..N / 2 {
            dydt[i] = y[i + N / 2];
            dydt[i + N / 2] = -(y[i]).sin();
        }
        Ok(())
    };
    let mut y0 = Vector::<N>::zeros();
    y0[0] = 1.0;
    let first = |_t: f64, y: &Vector<N>, _: &mut _| Ok(y[0]);
    let mut events = [Event::terminal(first, Direction::Falling)];
    let opts = RootOptions::default();
    let mut dopri = Dopri5::new(Dopri5Options::default()).unwrap();
    let mut rk4 = Rk4::new(0.01).unwrap();
    let mut euler = Euler::new(0.01).unwrap();

    let before = allocations::count();
    let end = integrate_to(
        &mut dopri,
        &mut sys,
        0.0,
        &y0,
        5.0,
        &mut events,
        &opts,
        |p| {
            if let Progress::Step {
                solver,
                t_old,
                t_new,
            } = p
            {
                let _ = solver.interpolate(0.5 * (t_old + t_new));
            }
        },
    )
    .unwrap();
    let end_rk4 = integrate_to(
        &mut rk4,
        &mut sys,
        0.0,
        &y0,
        5.0,
        &mut events,
        &opts,
        |_| {},
    )
    .unwrap();
    euler.init(&mut sys, 0.0, &y0).unwrap();
    while euler.t() < 1.0 {
        euler.step(&mut sys, 1.0).unwrap();
    }
    let after = allocations::count();

    assert!(matches!(end.stop, Stop::Event(_)) && matches!(end_rk4.stop, Stop::Event(_)));
    assert_eq!(after - before, 0, "allocations during integration");
}

// ---------------------------------------------------------------------------------------------
// Breakpoints.
// ---------------------------------------------------------------------------------------------

/// y' = Σ_k (t − t_k)₊³: a C² input whose third derivative jumps at each knot t_k, like a
/// cubic-spline moment table. Exact: y = Σ_k (t − t_k)₊⁴ / 4.
struct TruncatedCubics;
const KNOTS: [f64; 3] = [0.3, 0.71, 1.234];

impl OdeSystem<1> for TruncatedCubics {
    fn rhs(&mut self, t: f64, _y: &Vector<1>, dydt: &mut Vector<1>) -> Result<()> {
        dydt[0] = KNOTS.iter().map(|&k| (t - k).max(0.0).powi(3)).sum();
        Ok(())
    }

    fn breakpoint_after(&self, t: f64) -> f64 {
        KNOTS.into_iter().find(|&k| k > t).unwrap_or(f64::INFINITY)
    }
}

/// The step ends and the final error of one run to t = 2.
fn truncated_cubics_run<I: Integrator<1>>(integ: &mut I) -> (Vec<f64>, f64) {
    let (ends, end) = step_ends(integ, &mut TruncatedCubics, &Vector::<1>::zeros(), 2.0);
    let exact: f64 = KNOTS.iter().map(|&k| (2.0 - k).powi(4) / 4.0).sum();
    (ends, (end.y[0] - exact).abs())
}

/// DOPRI5 ends a step on every breakpoint the system reports, and the input is then one
/// cubic within every step, which a fifth-order method integrates exactly: the error is
/// rounding (≤ 1e-13 on y ≈ 1.1, a few hundred ulps of accumulated sums; measured 4e-16).
/// Stepping across the knots instead (the option off) lands on none of them and leaves an
/// error the tolerance allows, ≥ 100× larger (measured 8e-6). RK4 keeps its grid.
#[test]
fn adaptive_steps_end_on_breakpoints_and_fixed_steps_keep_their_grid() {
    let opts = Dopri5Options::default().rtol(1e-6).atol(1e-9);
    let (ends, err_stopped) = truncated_cubics_run(&mut Dopri5::new(opts).unwrap());
    for k in KNOTS {
        assert!(ends.contains(&k), "no step ends at {k}: {ends:?}");
    }
    assert!(err_stopped <= 1e-13, "{err_stopped:e}");

    let across = opts.stop_at_breakpoints(false);
    let (ends, err_across) = truncated_cubics_run(&mut Dopri5::new(across).unwrap());
    assert!(KNOTS.iter().all(|k| !ends.contains(k)), "{ends:?}");
    assert!(
        err_across >= 100.0 * err_stopped.max(1e-15),
        "{err_across:e} vs {err_stopped:e}"
    );

    let (ends, _) = truncated_cubics_run(&mut Rk4::new(0.1).unwrap());
    for (n, t) in ends.iter().enumerate() {
        assert!((t - 0.1 * (n + 1) as f64).abs() < 1e-12, "{t}");
    }
}
