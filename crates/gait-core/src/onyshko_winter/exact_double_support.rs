//! Exact (holonomic) double support: Phase 1 with the hip spring-damper replaced by the
//! constraint it stands for, `Δ(θ) = hip_R − hip_L = 0`, eliminated as Hu et al. eliminate
//! their contact constraints. Side by side with the paper's soft constraint (Onyshko &
//! Winter follow Hemami et al. 1975 and use a stiff spring); the soft solution converges to
//! this one as the stiffness grows (test: error ∝ 1/S_k).
//!
//! ```text
//! [a_ij] θ̈ = b₀ + Jᵀ λ        b₀: the Phase 1 right side without spring and damper
//! J θ̈ = −J̇ θ̇                 Δ̈ = 0, J = ∂Δ/∂θ (2 × 7)
//! (J A⁻¹ Jᵀ) λ = −J̇θ̇ − J A⁻¹ b₀   (2 × 2 SPD)
//! ```
//!
//! `λ` is the force the left chain exerts on the right thigh's top at the hip (N): the
//! spring force of the soft model in the limit.

use nalgebra::{Cholesky, Matrix2, SMatrix};

use super::chain::{Trig, N_SEG};
use super::model::{Moments, OnyshkoWinter, Q};
use super::phase::Phase;
use crate::error::{GaitError, Result};
use crate::math::Vec2;

impl OnyshkoWinter {
    /// θ̈ of exact double support and the constraint force on the right hip (N), at a state
    /// that satisfies the constraint (hips together, `Δ̇ = 0`; see
    /// [`crate::simulate::make_consistent`]). `s` places the left toe as in Phase 1.
    pub fn accelerations_exact_double_support(
        &self,
        q: &Q,
        qd: &Q,
        moments: &Moments,
        s: f64,
    ) -> Result<(Q, Vec2)> {
        let phase = Phase::DoubleSupport;
        let singular = || GaitError::SingularMassMatrix {
            t: 0.0,
            phase: "1 (exact double support)".into(),
        };
        let layout = self.layout(phase);
        let gap = layout.hip_gap.as_ref().ok_or_else(singular)?;
        let trig = Trig::new(q);
        let (a, b0) = self.equations_of_motion(phase, &trig, qd, moments, s, false);
        let mut jac = SMatrix::<f64, 2, N_SEG>::zeros();
        for j in 0..N_SEG {
            jac.set_column(j, &gap.partial(&trig, j));
        }
        let chol = Cholesky::new(a).ok_or_else(singular)?;
        let a_inv_b0 = chol.solve(&b0);
        let a_inv_jt = chol.solve(&jac.transpose());
        // J̇θ̇ = Δ̈ at θ̈ = 0.
        let jdot_qd = gap.acceleration(&trig, qd, &Q::zeros());
        let schur: Matrix2<f64> = jac * a_inv_jt;
        let rhs = -jdot_qd - jac * a_inv_b0;
        let lambda = Cholesky::new(schur).ok_or_else(singular)?.solve(&rhs);
        let qdd = a_inv_b0 + a_inv_jt * lambda;
        Ok((qdd, Vec2::new(lambda[0], lambda[1])))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::onyshko_winter::fixtures::{double_support_s, SplitMix};
    use crate::onyshko_winter::Params;

    /// The constraint holds to second order: J θ̈ + J̇ θ̇ = 0 at random consistent states.
    #[test]
    fn constraint_acceleration_vanishes() {
        let m = OnyshkoWinter::table_a1();
        let (q0, _) = double_support_s(&m);
        let mut rng = SplitMix(4);
        for _ in 0..50 {
            let dq = Q::from_fn(|_, _| rng.uniform(-0.05, 0.05));
            let qd = Q::from_fn(|_, _| rng.uniform(-1.0, 1.0));
            let (q, qd, s, _) = crate::simulate::make_consistent(&m, &(q0 + dq), &qd).unwrap();
            let mo = rng.moments(50.0);
            let (qdd, _) = m
                .accelerations_exact_double_support(&q, &qd, &mo, s)
                .unwrap();
            let gap = m.layout(Phase::DoubleSupport).hip_gap.unwrap();
            let acc = gap.acceleration(&Trig::new(&q), &qd, &qdd);
            assert!(acc.norm() < 1e-9, "Δ̈ = {acc}");
        }
    }

    /// The soft constraint converges to the exact one as the stiffness grows: from the same
    /// consistent state, the largest angle difference over 20 ms of RK4 (h = 2e-6, both;
    /// the fastest spring mode at S_k = 1e8 has hω ≈ 0.02) falls ≈ 10× per decade of S_k
    /// (error ∝ 1/S_k: the spring stretch is force / S_k; accepted 7–13 per decade from 1e6
    /// on), damper off.
    #[test]
    fn soft_spring_converges_to_exact_double_support() {
        let rk4 = |f: &dyn Fn(&Q, &Q) -> Q, q: &mut Q, qd: &mut Q, h: f64| {
            let (k1q, k1v) = (*qd, f(q, qd));
            let (k2q, k2v) = (
                *qd + 0.5 * h * k1v,
                f(&(*q + 0.5 * h * k1q), &(*qd + 0.5 * h * k1v)),
            );
            let (k3q, k3v) = (
                *qd + 0.5 * h * k2v,
                f(&(*q + 0.5 * h * k2q), &(*qd + 0.5 * h * k2v)),
            );
            let (k4q, k4v) = (*qd + h * k3v, f(&(*q + h * k3q), &(*qd + h * k3v)));
            *q += h / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
            *qd += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        };
        let base = OnyshkoWinter::table_a1();
        let (q0, _) = double_support_s(&base);
        let omega = Q::from([-0.5, -1.0, -0.3, 0.0, -0.5, -0.2, -0.8]);
        let (q0, qd0, s, _) = crate::simulate::make_consistent(&base, &q0, &omega).unwrap();
        let mo = Moments::from([-10.0, 20.0, -15.0, 10.0, 10.0, -60.0]);
        let (h, steps) = (2e-6, 10_000);
        let exact = |q: &Q, qd: &Q| {
            base.accelerations_exact_double_support(q, qd, &mo, s)
                .unwrap()
                .0
        };
        let mut errors = Vec::new();
        for k in [1e5, 1e6, 1e7, 1e8] {
            let soft_model = OnyshkoWinter::new(Params {
                hip_stiffness: k,
                hip_damping: 0.0,
                ..Params::default()
            })
            .unwrap();
            let soft = |q: &Q, qd: &Q| {
                soft_model
                    .accelerations(Phase::DoubleSupport, q, qd, &mo, s)
                    .unwrap()
            };
            let (mut q, mut qd, mut qe, mut qde) = (q0, qd0, q0, qd0);
            let mut worst: f64 = 0.0;
            for _ in 0..steps {
                rk4(&soft, &mut q, &mut qd, h);
                rk4(&exact, &mut qe, &mut qde, h);
                worst = worst.max((q - qe).amax());
            }
            errors.push(worst);
        }
        eprintln!("max angle difference per S_k = 1e5…1e8: {errors:?}");
        // Measured 1.2e-2, 2.1e-3, 2.5e-4, 2.4e-5 rad: ratios 5.7 (pre-asymptotic near the
        // paper's 2.7e5), 8.4, 10.2.
        assert!(errors.windows(2).all(|w| w[1] < w[0] / 4.0), "{errors:?}");
        for w in errors[1..].windows(2) {
            let ratio = w[0] / w[1];
            assert!(
                (7.0..13.0).contains(&ratio),
                "errors per decade of S_k: {errors:?}"
            );
        }
    }
}
