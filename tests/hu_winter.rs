//! Hu et al. nine-segment model against Winter's gait data and the paper's validation.
//!
//! * Winter's bottom-up leg inverse dynamics reproduces Table A.5's ankle, knee and hip
//!   moments over stance (fixtures copied into `crates/gait-core/src/hu/testdata/`).
//! * Inverse → forward (Hu et al. Sect. V): divergence vs gravity.

use gait_core::hu::fixtures::{winter_stance, winter_trial};
use gait_core::hu::leg_inverse::LegParams;
use gait_core::hu::validation::{inverse_forward_divergence, ReferenceMotion};
use gait_core::hu::winter_trial::{mean_segment_lengths, moment_errors, BODY_MASS};
use gait_core::hu::BodyParams;
use gait_core::integrate::Dopri5Options;

/// Fitted parameters (README: ≈ 0.1 N·m RMS): bound 0.5 N·m RMS per joint. Nominal Table 4.1
/// fractions are informational (README: ≈ 0.5 N·m RMS); bound 2 N·m RMS.
#[test]
fn winter_leg_inverse_dynamics_reproduces_a5_moments() {
    let frames = winter_stance().unwrap();
    let g = 9.81;
    let fitted = LegParams::winter_fitted();
    let loads: Vec<_> = frames.iter().map(|f| fitted.inverse(&f.input, g)).collect();
    let e = moment_errors(&frames, &loads);
    println!("fitted:   ankle/knee/hip (RMS, worst) N·m = {e:.3?}");
    for (rms, _) in e {
        assert!(rms <= 0.5, "{e:?}");
    }
    let all = winter_trial().unwrap();
    let [lf, ll, lt] = mean_segment_lengths(&all);
    let nominal = LegParams::table_4_1(BODY_MASS, lf, ll, lt);
    let loads: Vec<_> = frames
        .iter()
        .map(|f| nominal.inverse(&f.input, g))
        .collect();
    let e = moment_errors(&frames, &loads);
    println!("lengths foot/leg/thigh {lf:.3}/{ll:.3}/{lt:.3} m; nominal params {nominal:?}");
    println!("Table 4.1: ankle/knee/hip (RMS, worst) N·m = {e:.3?}");
    for (rms, _) in e {
        assert!(rms <= 2.0, "{e:?}");
    }
}

/// Moments sampled at 1 kHz. Measured (rad): g = 0: 8e-9, 2e-8, 4e-8; g = 2: 2e-8, 2e-8,
/// 5e-8; g = 9.8: 2e-6, 4e-4, 9e-2 at 0.1, 0.2, 0.3 s.
#[test]
fn inverse_forward_divergence_grows_with_gravity() {
    let body = BodyParams::from_height_mass(1.80, 75.0).unwrap();
    let motion = ReferenceMotion::single_support();
    let opts = Dopri5Options::default().rtol(1e-11).atol(1e-13);
    let cps = [0.1, 0.2, 0.3];
    let d = |g: f64| inverse_forward_divergence(&body, g, &motion, 1e-3, &cps, opts).unwrap();
    let (d0, d2, d98) = (d(0.0), d(2.0), d(9.8));
    println!("g = 0: {d0:?}\ng = 2: {d2:?}\ng = 9.8: {d98:?}");
    // g = 0: the trajectory matches to interpolation/integration accuracy.
    assert!(d0.iter().all(|&x| x < 1e-6), "{d0:?}");
    // g = 2: still close, and grows by less than 10× from 0.1 s to 0.3 s.
    assert!(d2[2] < 1e-6 && d2[2] < 10.0 * d2[0], "{d2:?}");
    // g = 9.8: inverted-pendulum divergence, > 1e3× growth from 0.1 s to 0.3 s.
    assert!(d98[2] > 1e-3 && d98[2] > 1e3 * d98[0], "{d98:?}");
    assert!(d98[2] > 1e4 * d2[2], "{d98:?} vs {d2:?}");
}
