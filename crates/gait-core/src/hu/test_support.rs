//! Test-only helpers: a seeded generator, plausible postures, consistent velocities and a
//! test-local classical RK4 step.

use crate::hu::body::BodyParams;
use crate::hu::cases::{ContactCase, HeelContact, HuState, ToeContact};
use crate::hu::raw::{Angles, RawModel};
use crate::math::{Real, Vector};

/// A 1.80 m, 75 kg walker at g = 9.81 m/s².
pub fn model() -> RawModel {
    RawModel::new(&BodyParams::from_height_mass(1.80, 75.0).unwrap(), 9.81).unwrap()
}

/// 64-bit linear congruential generator (Knuth's MMIX constants), seeded.
pub struct Lcg(u64);

impl Lcg {
    pub fn new(seed: u64) -> Self {
        Self(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ 0xD1B5_4A32_D192_ED03)
    }
    pub fn uniform(&mut self, lo: Real, hi: Real) -> Real {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        let u = (self.0 >> 11) as Real / (1u64 << 53) as Real;
        lo + (hi - lo) * u
    }
}

/// Mid-stance-ish posture: toe flat, heel up, stance leg behind, swing leg ahead, HAT upright.
pub const NOMINAL_THETA: [Real; 8] = [
    std::f64::consts::PI,
    2.3,
    1.25,
    1.45,
    std::f64::consts::FRAC_PI_2,
    1.9,
    1.75,
    2.67,
];

/// The nominal posture perturbed by up to ± `spread` rad per angle.
pub fn random_angles(rng: &mut Lcg, spread: Real) -> Angles {
    Angles::from_fn(|i, _| NOMINAL_THETA[i] + rng.uniform(-spread, spread))
}

/// A random state whose velocities satisfy the case's contact constraints.
pub fn consistent_state(m: &RawModel, case: ContactCase, rng: &mut Lcg) -> HuState {
    let theta = random_angles(rng, 0.15);
    let theta_dot = Angles::from_fn(|_, _| rng.uniform(-1.0, 1.0));
    let x_t_dot = match case.toe() {
        ToeContact::Fixed => 0.0,
        ToeContact::Sliding => rng.uniform(-0.08, -0.01),
    };
    project_velocity(
        m,
        case,
        HuState {
            theta,
            theta_dot,
            x_t: rng.uniform(-0.1, 0.1),
            x_t_dot,
        },
    )
}

/// Projects (θ̇, ẋ_t) onto the velocities the case's contacts allow (Gram–Schmidt).
pub fn project_velocity(m: &RawModel, case: ContactCase, s: HuState) -> HuState {
    let x4 = m.x4(&s.theta);
    let mut rows: Vec<Vector<9>> = Vec::new();
    if case.toe() == ToeContact::Fixed {
        let mut r = Vector::<9>::zeros();
        r[8] = 1.0;
        rows.push(r);
    }
    let heel_row = |k: usize, with_toe: bool| {
        let mut r = Vector::<9>::zeros();
        for j in 0..8 {
            r[j] = x4[(k, j)];
        }
        if with_toe {
            r[8] = 1.0;
        }
        r
    };
    match case.heel() {
        HeelContact::Free => {}
        HeelContact::Fixed => {
            rows.push(heel_row(0, true));
            rows.push(heel_row(1, false));
        }
        HeelContact::Sliding => rows.push(heel_row(1, false)),
    }
    let mut basis: Vec<Vector<9>> = Vec::new();
    for mut r in rows {
        for b in &basis {
            r -= b * b.dot(&r);
        }
        basis.push(r.normalize());
    }
    let mut v = Vector::<9>::zeros();
    v.fixed_rows_mut::<8>(0).copy_from(&s.theta_dot);
    v[8] = s.x_t_dot;
    for b in &basis {
        v -= b * b.dot(&v);
    }
    HuState {
        theta_dot: v.fixed_rows::<8>(0).into_owned(),
        x_t_dot: v[8],
        ..s
    }
}

/// One classical fourth-order Runge–Kutta step.
pub fn rk4_step<const N: usize>(
    y: &Vector<N>,
    h: Real,
    f: impl Fn(&Vector<N>) -> Vector<N>,
) -> Vector<N> {
    let k1 = f(y);
    let k2 = f(&(y + k1 * (0.5 * h)));
    let k3 = f(&(y + k2 * (0.5 * h)));
    let k4 = f(&(y + k3 * h));
    y + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0)
}
