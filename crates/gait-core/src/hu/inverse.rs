//! Inverse dynamics: joint moments τ and all forces F from θ, θ̇, θ̈ (and ẍ_t), as Hu et al.
//! do with (22) and (24) on measured kinematics (Sect. V).
//!
//! ```text
//! ẍ = X1 θ̇² + X2 θ̈ + E ẍ_t          (5)
//! F = eq. (22): back-substitution of (3) from the swing foot, given F_g8
//! B τ = I θ̈ − W F                    (4), B upper-bidiagonal → back-substitution
//! ```
//!
//! Single support: F_g8 = 0 and the answer is unique. Double support closes a loop: 8
//! moments drive 6 (both fixed) or 7–8 degrees of freedom, so τ is only determined once the
//! heel force F_g8 is given — e.g. measured by a force plate, as in the paper's experiments.
//! The kinematics must satisfy the case's constraints (heel acceleration zero, etc.); this is
//! not checked.

use crate::hu::cases::HuState;
use crate::hu::raw::{Angles, Forces, RawModel, Torques};
use crate::math::{Real, Vec2};
use crate::{GaitError, Result};

/// Moments and forces recovered by inverse dynamics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InverseSolution {
    /// τ = (τ_0, τ_21, …, τ_87) (N·m, dim 8).
    pub tau: Torques,
    /// F (N, dim 18), eq. (22).
    pub forces: Forces,
}

impl RawModel {
    /// General inverse dynamics given θ̈, ẍ_t and the heel ground force F_g8.
    /// Allocation-free; exact back-substitutions, no factorisation.
    pub fn inverse_dynamics(
        &self,
        state: &HuState,
        theta_ddot: &Angles,
        x_t_ddot: Real,
        heel_force: Vec2,
    ) -> InverseSolution {
        let x_ddot = self.cg_accelerations(&state.theta, &state.theta_dot, theta_ddot, x_t_ddot);
        let forces = self.forces_from_accelerations(&x_ddot, heel_force);
        let rhs =
            theta_ddot.component_mul(self.inertias()) - self.moment_arms(&state.theta) * forces;
        InverseSolution {
            tau: self.solve_torque_map(&rhs),
            forces,
        }
    }

    /// Case (a), single support with the toe fixed: inverse of eq. (24); F by eq. (22).
    ///
    /// ```
    /// # use gait_core::hu::{BodyParams, RawModel, HuState, Angles};
    /// let model = RawModel::new(&BodyParams::from_height_mass(1.8, 75.0)?, 9.81)?;
    /// let state = HuState {
    ///     theta: Angles::from_column_slice(&[3.14, 2.2, 1.3, 1.4, 1.57, 1.8, 1.6, 2.6]),
    ///     theta_dot: Angles::zeros(),
    ///     x_t: 0.0,
    ///     x_t_dot: 0.0,
    /// };
    /// let inv = model.inverse_single_support(&state, &Angles::zeros());
    /// // Static: the toe carries the body weight.
    /// assert!((inv.forces[1] - 75.0 * 9.81).abs() < 1e-9);
    /// # Ok::<(), gait_core::GaitError>(())
    /// ```
    pub fn inverse_single_support(&self, state: &HuState, theta_ddot: &Angles) -> InverseSolution {
        self.inverse_dynamics(state, theta_ddot, 0.0, Vec2::zeros())
    }

    /// Total ground force F_g1 + F_g8 = Σ m_i (ẍ_i + g ŷ) the motion needs (N): the sum of the
    /// y and x rows of eq. (3) (every joint force cancels by Newton's third law).
    pub fn total_ground_force(&self, state: &HuState, theta_ddot: &Angles, x_t_ddot: Real) -> Vec2 {
        let x_ddot = self.cg_accelerations(&state.theta, &state.theta_dot, theta_ddot, x_t_ddot);
        let mut total = Vec2::zeros();
        for i in 0..8 {
            let m = self.mass_diagonal()[2 * i];
            total += m * Vec2::new(x_ddot[2 * i], x_ddot[2 * i + 1] + self.gravity());
        }
        total
    }

    /// The double-support heel force F_g8 when both contacts slide with friction ratios
    /// `k_t`, `k_h` (eqs. (12), (13)): with T = F_g1 + F_g8 from [`Self::total_ground_force`],
    ///
    /// ```text
    /// F_g1x = k_t F_g1y,  F_g8x = k_h F_g8y,  F_g1 + F_g8 = T
    /// ⇒ F_g8y = (T_x − k_t T_y) / (k_h − k_t),  F_g8x = k_h F_g8y
    /// ```
    ///
    /// # Errors
    /// [`GaitError::InvalidArgument`] if k_h = k_t (the split is then undetermined) or a
    /// ratio is not finite.
    pub fn heel_force_from_friction(
        &self,
        state: &HuState,
        theta_ddot: &Angles,
        x_t_ddot: Real,
        k_t: Real,
        k_h: Real,
    ) -> Result<Vec2> {
        let denom = k_h - k_t;
        if !(k_t.is_finite() && k_h.is_finite() && denom.abs() > 1e-12) {
            return Err(GaitError::invalid_argument(
                "friction",
                format!(
                    "toe and heel ratios must be finite and differ, got k_t = {k_t}, k_h = {k_h}"
                ),
            ));
        }
        let total = self.total_ground_force(state, theta_ddot, x_t_ddot);
        let fy = (total.x - k_t * total.y) / denom;
        Ok(Vec2::new(k_h * fy, fy))
    }

    /// Case (c), double support with both contacts fixed, given the heel force F_g8.
    pub fn inverse_double_support(
        &self,
        state: &HuState,
        theta_ddot: &Angles,
        heel_force: Vec2,
    ) -> InverseSolution {
        self.inverse_dynamics(state, theta_ddot, 0.0, heel_force)
    }
}

#[cfg(test)]
mod tests {
    use crate::hu::cases::{ContactCase, ContactFriction};
    use crate::hu::friction::TanhFriction;
    use crate::hu::raw::Torques;
    use crate::hu::test_support::{consistent_state, model, Lcg};
    use crate::math::Real;

    /// Forward θ̈ from τ, fed back, gives τ again (Pinocchio's aba/rnea round trip), for
    /// all six cases (double support with the forward heel force).
    #[test]
    fn forward_then_inverse_returns_the_moments() {
        let m = model();
        let ft = TanhFriction::new(0.4, 0.02).unwrap();
        let fr = ContactFriction {
            toe: &ft,
            heel: &ft,
        };
        let mut rng = Lcg::new(77);
        let mut worst: Real = 0.0;
        for case in ContactCase::ALL {
            for _ in 0..50 {
                let s = consistent_state(&m, case, &mut rng);
                let tau = Torques::from_fn(|_, _| rng.uniform(-80.0, 80.0));
                let fwd = m.forward_dynamics(case, &s, &tau, fr).unwrap();
                let inv = match case {
                    ContactCase::SingleSupportToeFixed => {
                        m.inverse_single_support(&s, &fwd.theta_ddot)
                    }
                    ContactCase::DoubleSupportFixed => {
                        m.inverse_double_support(&s, &fwd.theta_ddot, fwd.heel_force())
                    }
                    _ => m.inverse_dynamics(&s, &fwd.theta_ddot, fwd.x_t_ddot, fwd.heel_force()),
                };
                let rel = (inv.tau - tau).amax() / tau.amax();
                worst = worst.max(rel);
                assert!(rel < 1e-9, "{}: {rel:e}", case.name());
                assert!((inv.forces - fwd.forces).amax() < 1e-9 * fwd.forces.amax());
            }
        }
        eprintln!("inverse-dynamics round trip: worst relative τ error {worst:.2e}");
    }

    /// Both feet sliding with constant ratios: the friction split recovers the forward
    /// solution's heel force, hence every moment (witness: the forward 11 × 11 solve, which
    /// imposes the friction rows directly).
    #[test]
    fn friction_split_recovers_sliding_double_support() {
        use crate::hu::friction::ConstantFriction;
        let m = model();
        let (kt, kh) = (ConstantFriction { k: 0.5 }, ConstantFriction { k: -0.4 });
        let fr = ContactFriction {
            toe: &kt,
            heel: &kh,
        };
        let mut rng = Lcg::new(78);
        let mut worst: Real = 0.0;
        for _ in 0..50 {
            let s = consistent_state(&m, ContactCase::DoubleSupportSliding, &mut rng);
            let tau = Torques::from_fn(|_, _| rng.uniform(-80.0, 80.0));
            let fwd = m
                .forward_dynamics(ContactCase::DoubleSupportSliding, &s, &tau, fr)
                .unwrap();
            let f8 = m
                .heel_force_from_friction(&s, &fwd.theta_ddot, fwd.x_t_ddot, kt.k, kh.k)
                .unwrap();
            let total = m.total_ground_force(&s, &fwd.theta_ddot, fwd.x_t_ddot);
            assert!((total - fwd.toe_force() - fwd.heel_force()).amax() < 1e-9 * total.amax());
            let inv = m.inverse_dynamics(&s, &fwd.theta_ddot, fwd.x_t_ddot, f8);
            let rel = (inv.tau - tau).amax() / tau.amax();
            worst = worst.max(rel);
            assert!(rel < 1e-9, "{rel:e}");
        }
        eprintln!("friction split: worst relative τ error {worst:.2e}");
        assert!(m
            .heel_force_from_friction(
                &consistent_state(&m, ContactCase::DoubleSupportSliding, &mut rng),
                &crate::hu::raw::Angles::zeros(),
                0.0,
                0.3,
                0.3
            )
            .is_err());
    }
}
