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
}
