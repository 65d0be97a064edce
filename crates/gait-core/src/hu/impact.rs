//! Impulsive contact (heel strike) and velocity projection for the nine-segment model.
//!
//! # Derivation: the impulsive raw model, eliminated as in Sect. IV
//!
//! During an impact of vanishing duration the positions do not change, the finite forces
//! (gravity, joint moments, velocity products) contribute no impulse, and the raw equations
//! (3)–(5) integrate to
//!
//! ```text
//! M Δẋ = R P,     I Δθ̇ = W(θ) P,     Δẋ = X2 Δθ̇ + E Δẋ_t
//! ```
//!
//! with P ∈ R¹⁸ the impulses of the forces F. Exactly as for the accelerations
//! ([`crate::hu::cases`]), premultiplying by Aᵀ = [X2 | E]ᵀ and adding removes every joint
//! impulse (their virtual power vanishes) and the toe's vertical impulse:
//!
//! ```text
//! H Δq̇ = [0; P_g1x] + [X4ᵀ; e_xᵀ] P_g8,      H = Aᵀ M A + diag(I, 0)
//! ```
//!
//! closed by the contact rows on the *post-impact* velocity:
//!
//! | contact | row(s) |
//! |---|---|
//! | toe fixed | ẋ_t⁺ = 0 (the toe is pinned through the impact) |
//! | toe sliding | P_g1x = k_t P_g1y, P_g1y = Σ m_i Δẏ_i − P_g8y (Coulomb on impulses) |
//! | heel fixed | v_h⁺ = X4 θ̇⁺ + (ẋ_t⁺, 0) = 0: perfectly inelastic, the heel stops |
//! | heel sliding | ẏ_h⁺ = 0 and P_g8x = k_h P_g8y |
//! | heel free | P_g8 = 0 |
//!
//! This is the same 11×11 system K z = f as the forward dynamics, with z = (Δθ̇, Δẋ_t, P_g8)
//! and right-hand sides made of the pre-impact velocities only. With the toe fixed and the
//! heel fixed it is the projection of q̇⁻ onto the constraint set in the kinetic-energy metric
//! H (the kinetic energy can only fall). The same map with a zero-velocity mismatch is the
//! identity, so it also serves to clean up round-off after a stick event.
//!
//! The vertical impulses should come out ≥ 0 (the floor pushes); check
//! [`ImpactSolution::heel_impulse`].

use super::cases::heel_rows;
use crate::hu::cases::{ContactFriction, HeelContact, HuState, ToeContact};
use crate::hu::raw::{Angles, RawModel};
use crate::math::{Matrix, Real, Vec2, Vector};
use crate::{GaitError, Result};

/// Result of [`RawModel::impact`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImpactSolution {
    /// The state just after the impact (positions unchanged).
    pub state: HuState,
    /// Ground impulse on the stance toe P_g1 (N·s).
    pub toe_impulse: Vec2,
    /// Ground impulse on the swing heel P_g8 (N·s).
    pub heel_impulse: Vec2,
}

impl RawModel {
    /// The impact map (module docs): post-impact velocities and the ground impulses for the
    /// given post-impact contacts. `friction` is used where a contact slides.
    ///
    /// ```
    /// # use gait_core::hu::{BodyParams, RawModel, HuState, Angles};
    /// # use gait_core::hu::cases::{ContactFriction, HeelContact, ToeContact};
    /// let model = RawModel::new(&BodyParams::from_height_mass(1.8, 75.0)?, 9.81)?;
    /// let mut theta_dot = Angles::zeros();
    /// theta_dot[7] = 1.0; // swing foot rotating
    /// let state = HuState {
    ///     theta: Angles::from_column_slice(&[3.14, 2.2, 1.3, 1.4, 1.57, 1.8, 1.6, 2.6]),
    ///     theta_dot,
    ///     x_t: 0.0,
    ///     x_t_dot: 0.0,
    /// };
    /// let after = model.impact(&state, ToeContact::Fixed, HeelContact::Fixed,
    ///                          ContactFriction::frictionless())?;
    /// let v_heel = model.x4(&after.state.theta) * after.state.theta_dot;
    /// assert!(v_heel.norm() < 1e-12);
    /// # Ok::<(), gait_core::GaitError>(())
    /// ```
    ///
    /// # Errors
    /// [`GaitError::SingularMassMatrix`] if the contact system is singular.
    pub fn impact(
        &self,
        state: &HuState,
        toe: ToeContact,
        heel: HeelContact,
        friction: ContactFriction<'_>,
    ) -> Result<ImpactSolution> {
        let theta = &state.theta;
        let x2 = self.x2(theta);
        let x4 = self.x4(theta);
        let (_, ma, h) = self.eliminated_inertia(&x2);
        let mut k = Matrix::<11, 11>::zeros();
        let mut f = Vector::<11>::zeros();
        k.fixed_view_mut::<8, 9>(0, 0)
            .copy_from(&h.fixed_view::<8, 9>(0, 0));
        k.fixed_view_mut::<8, 2>(0, 9).copy_from(&(-x4.transpose()));
        let v_heel = x4 * state.theta_dot + Vec2::new(state.x_t_dot, 0.0);
        match toe {
            ToeContact::Fixed => {
                k[(8, 8)] = 1.0;
                f[8] = -state.x_t_dot;
            }
            ToeContact::Sliding => {
                let kt = friction.toe.ratio(state.x_t_dot);
                for j in 0..9 {
                    let m_y: Real = (0..8).map(|i| ma[(2 * i + 1, j)]).sum();
                    k[(8, j)] = h[(8, j)] - kt * m_y;
                }
                k[(8, 9)] = -1.0;
                k[(8, 10)] = kt;
            }
        }
        heel_rows(
            &mut k,
            &mut f,
            heel,
            &x4,
            v_heel,
            friction.heel.ratio(v_heel.x),
        );
        let singular = || GaitError::SingularMassMatrix {
            t: 0.0,
            phase: "impact".to_string(),
        };
        let z = k.lu().solve(&f).ok_or_else(singular)?;
        if !z.iter().all(|v| v.is_finite()) {
            return Err(singular());
        }
        let d_theta_dot: Angles = z.fixed_rows::<8>(0).into_owned();
        let d_x_t_dot = z[8];
        let heel_impulse = Vec2::new(z[9], z[10]);
        // Whole-body momentum: P_g1 + P_g8 = Σ m_i Δẋ_i.
        let dv = x2 * d_theta_dot + self.e() * d_x_t_dot;
        let mut p_total = Vec2::zeros();
        for i in 0..8 {
            let m = self.mass_diagonal()[2 * i];
            p_total += m * Vec2::new(dv[2 * i], dv[2 * i + 1]);
        }
        Ok(ImpactSolution {
            state: HuState {
                theta_dot: state.theta_dot + d_theta_dot,
                x_t_dot: state.x_t_dot + d_x_t_dot,
                ..*state
            },
            toe_impulse: p_total - heel_impulse,
            heel_impulse,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hu::cases::ContactCase;
    use crate::hu::friction::ConstantFriction;
    use crate::hu::test_support::{model, random_angles, Lcg};

    /// The map satisfies its contact rows, loses kinetic energy when both contacts are pinned,
    /// and is the identity on velocities that already satisfy them.
    #[test]
    fn impact_zeros_heel_velocity_and_dissipates() {
        let m = model();
        let mut rng = Lcg::new(91);
        let kt = ConstantFriction { k: 0.4 };
        let kh = ConstantFriction { k: -0.4 };
        let fr = ContactFriction {
            toe: &kt,
            heel: &kh,
        };
        for case in ContactCase::ALL {
            if case.heel() == HeelContact::Free {
                continue;
            }
            for _ in 0..20 {
                let s = HuState {
                    theta: random_angles(&mut rng, 0.15),
                    theta_dot: Angles::from_fn(|_, _| rng.uniform(-1.0, 1.0)),
                    x_t: 0.0,
                    x_t_dot: if case.toe() == ToeContact::Fixed {
                        0.0
                    } else {
                        -0.05
                    },
                };
                let out = m.impact(&s, case.toe(), case.heel(), fr).unwrap();
                let p = out.state;
                let v = m.x4(&p.theta) * p.theta_dot + Vec2::new(p.x_t_dot, 0.0);
                match case.heel() {
                    HeelContact::Fixed => assert!(v.norm() < 1e-12, "{v}"),
                    _ => {
                        assert!(v.y.abs() < 1e-12);
                        let r = out.heel_impulse.x - kh.k * out.heel_impulse.y;
                        assert!(r.abs() < 1e-9 * out.heel_impulse.norm().max(1.0));
                    }
                }
                if case.toe() == ToeContact::Fixed {
                    assert_eq!(p.x_t_dot, 0.0);
                } else {
                    let r = out.toe_impulse.x - kt.k * out.toe_impulse.y;
                    assert!(r.abs() < 1e-9 * out.toe_impulse.norm().max(1.0), "{r}");
                }
                if case == ContactCase::DoubleSupportFixed {
                    let e0 = m.energy(&s.theta, &s.theta_dot, 0.0, 0.0).kinetic;
                    let e1 = m.energy(&p.theta, &p.theta_dot, 0.0, 0.0).kinetic;
                    assert!(e1 <= e0 + 1e-12, "{e1} > {e0}");
                }
                // Idempotent.
                let again = m.impact(&p, case.toe(), case.heel(), fr).unwrap();
                assert!((again.state.theta_dot - p.theta_dot).amax() < 1e-12);
                assert!(again.heel_impulse.norm() < 1e-9);
            }
        }
    }
}
