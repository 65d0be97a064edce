//! The five contact cases of Hu et al. Sect. IV as control-system models
//! q̈ = f(q, q̇, τ), q = (θ, x_t), with every ground and joint force recovered (eq. (22)).
//!
//! | case | paper | toe tip | swing heel | unknowns solved for |
//! |---|---|---|---|---|
//! | [`ContactCase::SingleSupportToeFixed`] | IV-A case 1, eq. (24) | fixed | free | θ̈ |
//! | [`ContactCase::SingleSupportToeSliding`] | IV-A case 2, Q/S1/S2 | slides, (18) | free | θ̈, ẍ_t |
//! | [`ContactCase::DoubleSupportFixed`] | IV-B case 1, eq. (29) | fixed | fixed, (28) | θ̈, F_g8 |
//! | [`ContactCase::DoubleSupportSliding`] | IV-B case 2, eq. (36) | slides, (34) | slides, (33), (35) | θ̈, ẍ_t, F_g8 |
//! | [`ContactCase::ToeSlidingHeelFixed`] | "omitted", derived here | slides | fixed, (6) | θ̈, ẍ_t, F_g8 |
//! | [`ContactCase::ToeFixedHeelSliding`] | not in the paper, same rows | fixed | slides, (33), (35) | θ̈, F_g8 |
//!
//! The sixth combination is not among the paper's five (it assumes the toe of the hind leg
//! slides whenever the heel does) but a simulation that switches contacts by friction
//! ([`crate::hu::simulate`]) can reach it, so it is built from the same rows.
//!
//! # Derivation (Newton–Euler, then virtual work)
//!
//! Take q = (θ, x_t) ∈ R⁹ and A = [X2 | E] (16×9) so that ẍ = X1 θ̇² + A q̈ (eq. (5)). Every
//! joint force acts at one point of two segments whose velocities agree there, so its
//! virtual work vanishes: X2ᵀ R_col + W_col = 0 and Eᵀ R_col = 0 (checked in the raw-model
//! tests). Multiplying (3) by Aᵀ and adding (4) removes all joint forces and the toe's F_g1y:
//!
//! ```text
//! H q̈ = −Aᵀ (M X1 θ̇² + G) + [B τ; 0] + [0; F_g1x] + [X4ᵀ; e_xᵀ] F_g8,
//! H = Aᵀ M A + diag(I, 0)                          (9×9, symmetric positive definite)
//! ```
//!
//! For the fixed toe this is exactly eq. (24): W1 R1⁻¹ = −X2ᵀ turns (I − W1 R1⁻¹ M X2) into
//! I + X2ᵀ M X2. The sliding toe needs F_g1y, which the generalised equations do not contain;
//! the vertical rows of (3) summed give it, F_g1y = Σ m_i (ÿ_i + g) − F_g8y (linear in q̈).
//! Each case then closes the system with its constraint rows, giving one fixed-size 11×11
//! linear system K z = f in z = (θ̈, ẍ_t, F_g8x, F_g8y):
//!
//! ```text
//! | H_θθ      H_θt          −X4ᵀ      |  rows 0–7: rotation + translation (Aᵀ·(3) + (4))
//! | toe row: ẍ_t = 0  or  (H_t − k_t m_y) q̈ − F_g8x + k_t F_g8y = rhs_t + k_t c_y |  row 8
//! | heel rows: F_g8 = 0 | X4 θ̈ + (ẍ_t, 0) = −X3 θ̇² | ÿ_h = −X5 θ̇², F_g8x = k_h F_g8y | rows 9–10
//! ```
//!
//! with m_y q̈ + c_y = Σ m_i (ÿ_i + g). Then ẍ follows from (5) and all forces from (3) by
//! back-substitution ([`RawModel::forces_from_accelerations`], eq. (22)). The friction rows
//! make K non-symmetric, so K is factorised by LU with partial pivoting (stack-allocated).
//!
//! A fixed contact is a pin: its reaction is whatever the motion needs (the vertical one can
//! come out negative); check [`ForwardSolution::toe_force`] / [`ForwardSolution::heel_force`].
//! In toe-fixed cases ẋ_t should be 0; ẍ_t is set to 0 whatever it is.

use crate::hu::friction::{ConstantFriction, FrictionLaw};
use crate::hu::raw::{Angles, Forces, Positions, RawModel, Torques};
use crate::math::{Matrix, Real, Vec2, Vector};
use crate::{GaitError, Result};

/// Dimension of the ODE state (θ, x_t, θ̇, ẋ_t).
pub const STATE_DIM: usize = 18;
/// ODE state vector: θ (0..8), x_t (8), θ̇ (9..17), ẋ_t (17).
pub type StateVector = Vector<STATE_DIM>;

/// How the stance toe tip meets the floor.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ToeContact {
    /// Pinned: ẋ_t ≡ ẍ_t ≡ 0.
    Fixed,
    /// Sliding along the floor with F_g1x = k_t(ẋ_t) F_g1y, eq. (12).
    Sliding,
}

/// How the swing heel meets the floor.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HeelContact {
    /// Off the floor: F_g8 = 0 (single support).
    Free,
    /// Pinned: ẍ_h = ÿ_h = 0, eq. (6).
    Fixed,
    /// Sliding: ÿ_h = 0 (eq. (7)) and F_g8x = k_h(ẋ_h) F_g8y (eq. (13)).
    Sliding,
}

/// The five contact cases of a half gait cycle (Hu et al. Sect. IV), plus the sixth
/// combination (toe fixed, heel sliding).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ContactCase {
    /// Single support, toe fixed: eq. (24), 8 degrees of freedom.
    SingleSupportToeFixed,
    /// Single support, toe sliding backward: the Q, S1, S2 form of IV-A case 2, 9 DOF.
    SingleSupportToeSliding,
    /// Double support, both contacts fixed: eq. (29), 6 DOF.
    DoubleSupportFixed,
    /// Double support, toe and heel sliding: eq. (36), 8 DOF.
    DoubleSupportSliding,
    /// Double support, toe sliding and heel fixed (omitted in the paper), 7 DOF.
    ToeSlidingHeelFixed,
    /// Double support, toe fixed and heel sliding (not in the paper), 7 DOF.
    ToeFixedHeelSliding,
}

impl ContactCase {
    /// The paper's five cases and the sixth combination.
    pub const ALL: [ContactCase; 6] = [
        ContactCase::SingleSupportToeFixed,
        ContactCase::SingleSupportToeSliding,
        ContactCase::DoubleSupportFixed,
        ContactCase::DoubleSupportSliding,
        ContactCase::ToeSlidingHeelFixed,
        ContactCase::ToeFixedHeelSliding,
    ];

    /// The toe contact.
    pub fn toe(self) -> ToeContact {
        match self {
            Self::SingleSupportToeFixed | Self::DoubleSupportFixed | Self::ToeFixedHeelSliding => {
                ToeContact::Fixed
            }
            _ => ToeContact::Sliding,
        }
    }

    /// The heel contact.
    pub fn heel(self) -> HeelContact {
        match self {
            Self::SingleSupportToeFixed | Self::SingleSupportToeSliding => HeelContact::Free,
            Self::DoubleSupportFixed | Self::ToeSlidingHeelFixed => HeelContact::Fixed,
            Self::DoubleSupportSliding | Self::ToeFixedHeelSliding => HeelContact::Sliding,
        }
    }

    /// The case with the given toe and heel contacts.
    pub fn from_contacts(toe: ToeContact, heel: HeelContact) -> Self {
        match (toe, heel) {
            (ToeContact::Fixed, HeelContact::Free) => Self::SingleSupportToeFixed,
            (ToeContact::Sliding, HeelContact::Free) => Self::SingleSupportToeSliding,
            (ToeContact::Fixed, HeelContact::Fixed) => Self::DoubleSupportFixed,
            (ToeContact::Sliding, HeelContact::Sliding) => Self::DoubleSupportSliding,
            (ToeContact::Sliding, HeelContact::Fixed) => Self::ToeSlidingHeelFixed,
            (ToeContact::Fixed, HeelContact::Sliding) => Self::ToeFixedHeelSliding,
        }
    }

    /// A short name for messages.
    pub fn name(self) -> &'static str {
        match self {
            Self::SingleSupportToeFixed => "single support, toe fixed",
            Self::SingleSupportToeSliding => "single support, toe sliding",
            Self::DoubleSupportFixed => "double support, both fixed",
            Self::DoubleSupportSliding => "double support, both sliding",
            Self::ToeSlidingHeelFixed => "double support, toe sliding, heel fixed",
            Self::ToeFixedHeelSliding => "double support, toe fixed, heel sliding",
        }
    }
}

/// Positions and velocities of the generalised coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HuState {
    /// Segment angles θ (rad, dim 8).
    pub theta: Angles,
    /// Angular velocities θ̇ (rad/s, dim 8).
    pub theta_dot: Angles,
    /// Toe-tip position x_t (m).
    pub x_t: Real,
    /// Toe-tip velocity ẋ_t (m/s).
    pub x_t_dot: Real,
}

impl HuState {
    /// Packs into (θ, x_t, θ̇, ẋ_t).
    pub fn to_vector(&self) -> StateVector {
        let mut y = StateVector::zeros();
        y.fixed_rows_mut::<8>(0).copy_from(&self.theta);
        y[8] = self.x_t;
        y.fixed_rows_mut::<8>(9).copy_from(&self.theta_dot);
        y[17] = self.x_t_dot;
        y
    }

    /// Unpacks (θ, x_t, θ̇, ẋ_t).
    pub fn from_vector(y: &StateVector) -> Self {
        Self {
            theta: y.fixed_rows::<8>(0).into_owned(),
            x_t: y[8],
            theta_dot: y.fixed_rows::<8>(9).into_owned(),
            x_t_dot: y[17],
        }
    }
}

/// Friction laws at the two contacts (used only where a contact slides).
#[derive(Clone, Copy)]
pub struct ContactFriction<'a> {
    /// k_t(ẋ_t) at the toe tip, eq. (12).
    pub toe: &'a dyn FrictionLaw,
    /// k_h(ẋ_h) at the swing heel, eq. (13).
    pub heel: &'a dyn FrictionLaw,
}

static NO_FRICTION: ConstantFriction = ConstantFriction { k: 0.0 };

impl ContactFriction<'static> {
    /// Frictionless sliding (k = 0) at both contacts; what fixed-contact cases need.
    pub fn frictionless() -> Self {
        Self {
            toe: &NO_FRICTION,
            heel: &NO_FRICTION,
        }
    }
}

impl core::fmt::Debug for ContactFriction<'_> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str("ContactFriction { .. }")
    }
}

/// Accelerations and forces of one forward-dynamics evaluation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForwardSolution {
    /// θ̈ (rad/s², dim 8).
    pub theta_ddot: Angles,
    /// ẍ_t (m/s²); 0 when the toe is fixed.
    pub x_t_ddot: Real,
    /// Heel acceleration (ẍ_h, ÿ_h) (m/s²); zero where the heel is constrained to it.
    pub heel_acceleration: Vec2,
    /// Heel velocity (ẋ_h, ẏ_h) (m/s).
    pub heel_velocity: Vec2,
    /// CG accelerations ẍ (dim 16), eq. (5).
    pub cg_accelerations: Positions,
    /// All forces F (dim 18), eq. (22).
    pub forces: Forces,
}

impl ForwardSolution {
    /// Ground force on the stance toe, F_g1.
    pub fn toe_force(&self) -> Vec2 {
        Vec2::new(self.forces[0], self.forces[1])
    }
    /// Ground force on the swing heel, F_g8.
    pub fn heel_force(&self) -> Vec2 {
        Vec2::new(self.forces[16], self.forces[17])
    }
}

impl RawModel {
    /// The eliminated system's inertia, shared by the contact cases and the impact map:
    /// `A = [X2 | E]` (16 × 9: CG accelerations per θ̈ and ẍ_t), `M A`, and
    /// `H = Aᵀ M A + diag(I, 0)`.
    pub(crate) fn eliminated_inertia(
        &self,
        x2: &Matrix<16, 8>,
    ) -> (Matrix<16, 9>, Matrix<16, 9>, Matrix<9, 9>) {
        let mut a = Matrix::<16, 9>::zeros();
        a.fixed_columns_mut::<8>(0).copy_from(x2);
        a.set_column(8, self.e());
        let mut ma = a;
        for (r, m) in self.mass_diagonal().iter().enumerate() {
            ma.row_mut(r).scale_mut(*m);
        }
        let mut h = a.transpose() * ma;
        for i in 0..8 {
            h[(i, i)] += self.inertias()[i];
        }
        (a, ma, h)
    }

    /// Forward dynamics of one contact case: q̈ and all forces from (θ, θ̇, x_t, ẋ_t) and τ.
    /// Allocation-free; one 11×11 LU.
    ///
    /// ```
    /// # use gait_core::hu::{body::BodyParams, raw::RawModel};
    /// # use gait_core::hu::cases::{ContactCase, ContactFriction, HuState};
    /// # use gait_core::hu::raw::{Angles, Torques};
    /// let model = RawModel::new(&BodyParams::from_height_mass(1.8, 75.0)?, 9.81)?;
    /// let state = HuState {
    ///     theta: Angles::from_column_slice(&[3.14, 2.2, 1.3, 1.4, 1.57, 1.8, 1.6, 2.6]),
    ///     theta_dot: Angles::zeros(),
    ///     x_t: 0.0,
    ///     x_t_dot: 0.0,
    /// };
    /// let sol = model.forward_dynamics(
    ///     ContactCase::SingleSupportToeFixed,
    ///     &state,
    ///     &Torques::zeros(),
    ///     ContactFriction::frictionless(),
    /// )?;
    /// // At rest the floor carries the weight.
    /// assert!((sol.toe_force().y - 75.0 * 9.81).abs() < 75.0 * 9.81);
    /// # Ok::<(), gait_core::GaitError>(())
    /// ```
    pub fn forward_dynamics(
        &self,
        case: ContactCase,
        state: &HuState,
        tau: &Torques,
        friction: ContactFriction<'_>,
    ) -> Result<ForwardSolution> {
        let theta = &state.theta;
        let theta_dot = &state.theta_dot;
        let theta_dot_sq = theta_dot.component_mul(theta_dot);
        let x2 = self.x2(theta);
        let bias = self.x1(theta) * theta_dot_sq; // X1 θ̇²
        let x3_bias = self.x3(theta) * theta_dot_sq; // X3 θ̇²
        let x4 = self.x4(theta);

        // A = [X2 | E], H = Aᵀ M A + diag(I, 0), rhs = −Aᵀ (M X1 θ̇² + G) + [B τ; 0].
        let (a, ma, h) = self.eliminated_inertia(&x2);
        let load = bias.component_mul(self.mass_diagonal()) + self.gravity_vector();
        let mut rhs = -(a.transpose() * load);
        let b_tau = self.torque_map() * tau;
        for i in 0..8 {
            rhs[i] += b_tau[i];
        }

        let mut k = Matrix::<11, 11>::zeros();
        let mut f = Vector::<11>::zeros();
        k.fixed_view_mut::<8, 9>(0, 0)
            .copy_from(&h.fixed_view::<8, 9>(0, 0));
        k.fixed_view_mut::<8, 2>(0, 9).copy_from(&(-x4.transpose()));
        f.fixed_rows_mut::<8>(0).copy_from(&rhs.fixed_rows::<8>(0));

        let heel_velocity = x4 * theta_dot + Vec2::new(state.x_t_dot, 0.0);
        match case.toe() {
            ToeContact::Fixed => {
                k[(8, 8)] = 1.0;
            }
            ToeContact::Sliding => {
                // Σ m_i (ÿ_i + g) = m_y q̈ + c_y: sum of the y rows of M A and of the load.
                let kt = friction.toe.ratio(state.x_t_dot);
                for j in 0..9 {
                    let m_y: Real = (0..8).map(|i| ma[(2 * i + 1, j)]).sum();
                    k[(8, j)] = h[(8, j)] - kt * m_y;
                }
                let c_y: Real = (0..8).map(|i| load[2 * i + 1]).sum();
                k[(8, 9)] = -1.0;
                k[(8, 10)] = kt;
                f[8] = rhs[8] + kt * c_y;
            }
        }
        heel_rows(
            &mut k,
            &mut f,
            case.heel(),
            &x4,
            x3_bias,
            friction.heel.ratio(heel_velocity.x),
        );

        let singular = || GaitError::SingularMassMatrix {
            t: 0.0,
            phase: case.name().to_string(),
        };
        let z = k.lu().solve(&f).ok_or_else(singular)?;
        if !z.iter().all(|v| v.is_finite()) {
            return Err(singular());
        }
        let theta_ddot: Angles = z.fixed_rows::<8>(0).into_owned();
        let x_t_ddot = z[8];
        let heel_force = Vec2::new(z[9], z[10]);
        let cg_accelerations = bias + x2 * theta_ddot + self.e() * x_t_ddot;
        let forces = self.forces_from_accelerations(&cg_accelerations, heel_force);
        let heel_acceleration = x3_bias + x4 * theta_ddot + Vec2::new(x_t_ddot, 0.0);
        Ok(ForwardSolution {
            theta_ddot,
            x_t_ddot,
            heel_acceleration,
            heel_velocity,
            cg_accelerations,
            forces,
        })
    }

    /// Right-hand side of the ODE ẏ = f(y, τ) for y = (θ, x_t, θ̇, ẋ_t): the control-system
    /// form (14) of the chosen case.
    pub fn state_derivative(
        &self,
        case: ContactCase,
        y: &StateVector,
        tau: &Torques,
        friction: ContactFriction<'_>,
    ) -> Result<StateVector> {
        let state = HuState::from_vector(y);
        let sol = self.forward_dynamics(case, &state, tau, friction)?;
        let mut dy = StateVector::zeros();
        dy.fixed_rows_mut::<8>(0).copy_from(&state.theta_dot);
        dy[8] = state.x_t_dot;
        dy.fixed_rows_mut::<8>(9).copy_from(&sol.theta_ddot);
        dy[17] = sol.x_t_ddot;
        Ok(dy)
    }
}

/// Rows 9–10 of the 11 × 11 elimination for the heel contact (shared by the accelerations
/// and the impact map, which differ only in the right-hand side): free — the heel force is
/// zero; fixed — `X4 θ̈ + ẍ_t ê_x = −bias` (both components); sliding — `F_x = k_h F_y` and the
/// vertical row of the fixed case. `bias` is `X3 θ̇²` for accelerations, the pre-impact heel
/// velocity for the impact; `k_h` the friction ratio at the heel's sliding velocity.
pub(crate) fn heel_rows(
    k: &mut Matrix<11, 11>,
    f: &mut Vector<11>,
    heel: HeelContact,
    x4: &Matrix<2, 8>,
    bias: Vec2,
    k_h: Real,
) {
    match heel {
        HeelContact::Free => {
            k[(9, 9)] = 1.0;
            k[(10, 10)] = 1.0;
        }
        HeelContact::Fixed => {
            for r in 0..2 {
                for j in 0..8 {
                    k[(9 + r, j)] = x4[(r, j)];
                }
                f[9 + r] = -bias[r];
            }
            k[(9, 8)] = 1.0;
        }
        HeelContact::Sliding => {
            k[(9, 9)] = 1.0;
            k[(9, 10)] = -k_h;
            for j in 0..8 {
                k[(10, j)] = x4[(1, j)];
            }
            f[10] = -bias.y;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hu::friction::TanhFriction;
    use crate::hu::test_support::{consistent_state, model, rk4_step, Lcg};

    fn friction_pair() -> (TanhFriction, TanhFriction) {
        (
            TanhFriction::new(0.4, 0.02).unwrap(),
            TanhFriction::new(0.3, 0.02).unwrap(),
        )
    }

    /// (i) Recovered F, θ̈, ẍ_t satisfy (3), (4), the constraint rows and the friction laws.
    #[test]
    fn every_case_satisfies_the_raw_equations() {
        let m = model();
        let (ft, fh) = friction_pair();
        let fr = ContactFriction {
            toe: &ft,
            heel: &fh,
        };
        let mut rng = Lcg::new(21);
        let mut worst: Real = 0.0;
        for case in ContactCase::ALL {
            for _ in 0..50 {
                let mut s = consistent_state(&m, case, &mut rng);
                // The algebraic identities hold at any state, consistent or not.
                s.theta_dot += Angles::from_fn(|_, _| rng.uniform(-0.2, 0.2));
                let tau = Torques::from_fn(|_, _| rng.uniform(-60.0, 60.0));
                let sol = m.forward_dynamics(case, &s, &tau, fr).unwrap();
                let scale_f = m.body().total_mass() * 9.81
                    + sol.forces.amax()
                    + sol.cg_accelerations.amax() * 50.0;
                let r3 = m.translation_residual(&sol.cg_accelerations, &sol.forces);
                let r4 = m.rotation_residual(&s.theta, &sol.theta_ddot, &sol.forces, &tau);
                let scale_m = scale_f * 1.0 + tau.amax();
                // ẍ must also be the kinematic acceleration (5).
                let r5 = sol.cg_accelerations
                    - m.cg_accelerations(&s.theta, &s.theta_dot, &sol.theta_ddot, sol.x_t_ddot);
                let mut rel = (r3.amax() / scale_f)
                    .max(r4.amax() / scale_m)
                    .max(r5.amax() / (1.0 + sol.cg_accelerations.amax()));
                let acc_scale = 1.0 + sol.heel_acceleration.amax() + sol.theta_ddot.amax();
                match case.toe() {
                    ToeContact::Fixed => assert_eq!(sol.x_t_ddot, 0.0),
                    ToeContact::Sliding => {
                        let fx = ft.ratio(s.x_t_dot) * sol.toe_force().y;
                        rel = rel.max((sol.toe_force().x - fx).abs() / scale_f);
                    }
                }
                match case.heel() {
                    HeelContact::Free => assert_eq!(sol.heel_force(), Vec2::zeros()),
                    HeelContact::Fixed => rel = rel.max(sol.heel_acceleration.amax() / acc_scale),
                    HeelContact::Sliding => {
                        rel = rel.max(sol.heel_acceleration.y.abs() / acc_scale);
                        let fx = fh.ratio(sol.heel_velocity.x) * sol.heel_force().y;
                        rel = rel.max((sol.heel_force().x - fx).abs() / scale_f);
                    }
                }
                worst = worst.max(rel);
                assert!(rel < 1e-9, "{}: {rel:e}", case.name());
            }
        }
        eprintln!("raw-equation residuals: worst relative {worst:.2e}");
    }

    /// (ii) Σ ground forces = Σ m_i (a_i + g ŷ), a_i by the fourth-order central second
    /// difference (−x₋₂ + 16x₋₁ − 30x₀ + 16x₁ − x₂) / 12h² of the CG positions along an RK4
    /// run (h = 1e-4 s). Truncation h⁴ |x⁽⁶⁾| / 90 plus rounding ≈ 5 ε |x| / h² ≈ 1e-7 m/s²;
    /// measured ≈ 3e-6 N; the bound is 1e-7 of the body weight (7e-5 N).
    #[test]
    fn ground_forces_balance_whole_body_momentum() {
        let m = model();
        // Constant ratios: a steep tanh law near zero slip (v0 = 0.02 m/s) has jerks that
        // swamp the finite differences without testing anything more.
        let (ft, fh) = (ConstantFriction { k: 0.3 }, ConstantFriction { k: -0.2 });
        let fr = ContactFriction {
            toe: &ft,
            heel: &fh,
        };
        let weight = m.body().total_mass() * m.gravity();
        let mut rng = Lcg::new(33);
        for case in ContactCase::ALL {
            let s0 = consistent_state(&m, case, &mut rng);
            // No moments on the 0.1 kg toe: random τ_0, τ_21 whip it at ~1e4 rad/s², which
            // makes any finite difference of its CG meaningless.
            let tau = Torques::from_fn(|i, _| if i < 2 { 0.0 } else { rng.uniform(-20.0, 20.0) });
            let h = 1e-4;
            let mut y = s0.to_vector();
            let mut cg = Vec::new();
            let mut ground = Vec::new();
            for _ in 0..21 {
                let st = HuState::from_vector(&y);
                cg.push(m.positions(&st.theta, st.x_t));
                let sol = m.forward_dynamics(case, &st, &tau, fr).unwrap();
                ground.push(sol.toe_force() + sol.heel_force());
                y = rk4_step(&y, h, |y| m.state_derivative(case, y, &tau, fr).unwrap());
            }
            let mut worst: Real = 0.0;
            let mut scale = weight;
            for n in 2..19 {
                let a = (-cg[n + 2] + cg[n + 1] * 16.0 - cg[n] * 30.0 + cg[n - 1] * 16.0
                    - cg[n - 2])
                    / (12.0 * h * h);
                let mut total = Vec2::zeros();
                for i in 0..8 {
                    let mi = m.mass_diagonal()[2 * i];
                    total += mi * Vec2::new(a[2 * i], a[2 * i + 1] + m.gravity());
                    scale = scale.max(mi * a.fixed_rows::<2>(2 * i).amax());
                }
                worst = worst.max((total - ground[n]).amax());
            }
            eprintln!(
                "{}: |ΣF_ground − Σ m(a + g)| ≤ {worst:.2e} N (largest m_i|a_i| or weight {scale:.1} N)",
                case.name()
            );
            assert!(worst < 1e-7 * scale, "{}: {worst}", case.name());
        }
    }

    /// (iii) τ = 0, fixed contacts: energy conserved along 0.5 s of RK4 at h = 1e-5.
    #[test]
    fn energy_is_conserved_with_fixed_contacts() {
        let m = model();
        let fr = ContactFriction::frictionless();
        let mut rng = Lcg::new(44);
        for case in [
            ContactCase::SingleSupportToeFixed,
            ContactCase::DoubleSupportFixed,
        ] {
            let s0 = consistent_state(&m, case, &mut rng);
            let tau = Torques::zeros();
            let e0 = m.energy(&s0.theta, &s0.theta_dot, s0.x_t, s0.x_t_dot);
            let mut y = s0.to_vector();
            let h = 1e-5;
            let mut worst: Real = 0.0;
            let mut max_ke: Real = e0.kinetic;
            for step in 1..=50_000 {
                y = rk4_step(&y, h, |y| m.state_derivative(case, y, &tau, fr).unwrap());
                if step % 100 == 0 {
                    let s = HuState::from_vector(&y);
                    let e = m.energy(&s.theta, &s.theta_dot, s.x_t, s.x_t_dot);
                    worst = worst.max((e.total() - e0.total()).abs());
                    max_ke = max_ke.max(e.kinetic);
                }
            }
            let rel = worst / e0.total().abs();
            eprintln!(
                "{}: E0 = {:.3} J, max KE = {max_ke:.3} J, |ΔE| ≤ {worst:.2e} J ({rel:.2e} rel.)",
                case.name(),
                e0.total()
            );
            assert!(rel < 1e-8, "{}: {rel:e}", case.name());
            assert!(max_ke > 1.0, "the test must move: max KE {max_ke}");
        }
    }

    /// (iii) With sliding friction opposing the slip the energy falls, and by exactly the
    /// friction work ∫ (F_g1x ẋ_t + F_g8x ẋ_h) dt (integrated as an extra RK4 state).
    #[test]
    fn sliding_friction_dissipates_energy() {
        let m = model();
        let (ft, fh) = friction_pair();
        let fr = ContactFriction {
            toe: &ft,
            heel: &fh,
        };
        let mut rng = Lcg::new(55);
        for case in [
            ContactCase::SingleSupportToeSliding,
            ContactCase::DoubleSupportSliding,
            ContactCase::ToeSlidingHeelFixed,
        ] {
            let mut s0 = consistent_state(&m, case, &mut rng);
            s0.x_t_dot = -0.05;
            let s0 = crate::hu::test_support::project_velocity(&m, case, s0);
            let tau = Torques::zeros();
            let e0 = m
                .energy(&s0.theta, &s0.theta_dot, s0.x_t, s0.x_t_dot)
                .total();
            // z = (y, W): W = friction work.
            let mut z = Vector::<19>::zeros();
            z.fixed_rows_mut::<18>(0).copy_from(&s0.to_vector());
            let rhs = |z: &Vector<19>| {
                let y: StateVector = z.fixed_rows::<18>(0).into_owned();
                let st = HuState::from_vector(&y);
                let sol = m.forward_dynamics(case, &st, &tau, fr).unwrap();
                let dy = m.state_derivative(case, &y, &tau, fr).unwrap();
                let mut dz = Vector::<19>::zeros();
                dz.fixed_rows_mut::<18>(0).copy_from(&dy);
                dz[18] = sol.toe_force().x * st.x_t_dot + sol.heel_force().x * sol.heel_velocity.x;
                (dz, sol)
            };
            let h = 1e-5;
            let mut prev_e = e0;
            let mut worst: Real = 0.0;
            for _ in 0..10_000 {
                let (_, sol) = rhs(&z);
                assert!(sol.toe_force().y > 0.0, "{}: toe unloaded", case.name());
                z = rk4_step(&z, h, |z| rhs(z).0);
                let st = HuState::from_vector(&z.fixed_rows::<18>(0).into_owned());
                let e = m
                    .energy(&st.theta, &st.theta_dot, st.x_t, st.x_t_dot)
                    .total();
                assert!(e <= prev_e + 1e-9 * e0, "{}: energy rose", case.name());
                prev_e = e;
                worst = worst.max((e - e0 - z[18]).abs());
            }
            eprintln!(
                "{}: dissipated {:.3e} J in 0.1 s, |ΔE − W_friction| ≤ {worst:.2e} J",
                case.name(),
                -z[18]
            );
            assert!(z[18] < 0.0);
            assert!(worst < 1e-8 * e0, "{}: {worst:e}", case.name());
        }
    }
}
