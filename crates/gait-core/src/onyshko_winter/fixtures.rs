//! Reference states used by tests, benches and examples (`#[doc(hidden)]` API).

use super::chain::N_SEG;
use super::model::{OnyshkoWinter, Q};
use super::phase::{Phase, Point};
use crate::math::Vec2;

/// A mid-stride posture (rad) that is sensible in every phase: right leg forward, left leg
/// behind, HAT upright. Phase 1 also needs `S` (see [`double_support_s`]).
pub fn walking_posture() -> Q {
    Q::from([
        1.05, // right foot, heel→ankle: toe raised by ≈ 0.08 rad
        1.75, // right shank tilted back
        1.85, // right thigh: knee ahead of the hip
        1.57, // HAT upright
        1.30, // left thigh: knee behind the hip
        1.10, // left shank
        2.30, // left foot, toe→ankle: heel raised by ≈ 0.32 rad
    ])
}

/// Adjust θ6 (left shank) by Newton's method so that both hips are at the same height with
/// the left toe on the floor, and return `(q, S)` with `S` closing the hip gap (Phase 1 at
/// rest: spring unloaded).
pub fn consistent_double_support(model: &OnyshkoWinter, mut q: Q) -> (Q, f64) {
    for _ in 0..50 {
        let gap = hip_gap_at_zero_s(model, &q);
        let h = 1e-7;
        let mut qp = q;
        qp[5] += h;
        let slope = (hip_gap_at_zero_s(model, &qp).y - gap.y) / h;
        let step = gap.y / slope;
        q[5] -= step;
        if step.abs() < 1e-15 {
            break;
        }
    }
    let gap = hip_gap_at_zero_s(model, &q);
    (q, -gap.x)
}

fn hip_gap_at_zero_s(model: &OnyshkoWinter, q: &Q) -> Vec2 {
    let hip_r = model.point(Phase::DoubleSupport, Point::RightHip, q, 0.0);
    let hip_l = model.point(Phase::DoubleSupport, Point::LeftHip, q, 0.0);
    hip_r - hip_l
}

/// Phase 1 S for [`walking_posture`] made consistent.
pub fn double_support_s(model: &OnyshkoWinter) -> (Q, f64) {
    consistent_double_support(model, walking_posture())
}

/// Deterministic pseudo-random numbers (SplitMix64) for seeded tests and benches.
#[derive(Clone, Debug)]
pub struct SplitMix(pub u64);

impl SplitMix {
    /// Next value in [0, 1).
    pub fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }

    /// A state near the walking posture: angles ± `spread` rad, rates ± `rate` rad/s.
    pub fn state(&mut self, spread: f64, rate: f64) -> (Q, Q) {
        let base = walking_posture();
        let mut q = Q::zeros();
        let mut qd = Q::zeros();
        for j in 0..N_SEG {
            q[j] = base[j] + self.uniform(-spread, spread);
            qd[j] = self.uniform(-rate, rate);
        }
        (q, qd)
    }

    /// Joint moments ± `scale` N·m.
    pub fn moments(&mut self, scale: f64) -> super::model::Moments {
        super::model::Moments::from_fn(|_, _| self.uniform(-scale, scale))
    }
}
