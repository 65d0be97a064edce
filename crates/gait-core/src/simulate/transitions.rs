//! Reset maps between phases.
//!
//! | transition | map |
//! |---|---|
//! | 1 → 2 at LTO | θ, θ̇ unchanged. The spring-damper is removed and the left chain (HAT, left leg), rooted at the left toe in Phase 1, is re-rooted at the right hip: its points shift by the hip gap Δ (≈ mm: the spring carried HAT and left leg) and the spring energy ½S_kΔ² leaves the model. |
//! | 2 → 3 at RFF | θ1 := β; [`ImpactModel::Momentum`]: θ̇1⁺ = 0 and rows 2–7 of `[a_ij] θ̇` are conserved; or [`ImpactModel::ZeroVelocity`]: θ̇1 := 0. |
//! | 3 → 4 at RHO | θ1 := α (toe→ankle of a flat foot), θ̇1 = 0: continuous in velocity; the ankle moves by the foot triangle's 0.15 mm closing error. |
//! | 4 → next step's 1 at LHS | [`left_heel_strike`]: the left heel stops, by an impulse at the heel with the right toe still pinned (`A(θ̇⁺ − θ̇⁻) = Jᵀλ`, `J θ̇⁺ = 0`); then [`next_step`] swaps left and right into the next step's Phase 1 coordinates. |

use nalgebra::Cholesky;

use super::options::ImpactModel;
use super::system::{join, split, State};
use crate::error::{GaitError, Result};
use crate::math::{Matrix, Vector};
use crate::onyshko_winter::{OnyshkoWinter, Phase};

/// 1 → 2: identity on (θ, θ̇).
pub fn left_toe_off(y: &State) -> State {
    *y
}

/// 2 → 3: the right foot stops flat on the floor.
///
/// The impulsive impact acts through the floor on the foot only, so in the heel-pivot
/// coordinates its generalised impulse is along θ1 alone: `[a_ij](θ̇⁺ − θ̇⁻) = e₁ λ`. With
/// θ̇1⁺ = 0 this leaves `A_rr θ̇_r⁺ = A_r· θ̇⁻` for the rows r = 2…7 (a 6 × 6 SPD solve): the
/// angular momentum of the six upper segments about the right ankle is conserved, and the
/// kinetic energy can only drop (tests).
pub fn right_foot_flat(model: &OnyshkoWinter, y: &State, impact: ImpactModel) -> Result<State> {
    let (mut q, qd) = split(y);
    q[0] = model.params().beta;
    let mut qd_after = qd;
    qd_after[0] = 0.0;
    if impact == ImpactModel::Momentum {
        let a = model.mass_matrix(Phase::HeelPivot, &q);
        let momentum = a * qd;
        let a_rr: Matrix<6, 6> = a.fixed_view::<6, 6>(1, 1).into_owned();
        let p_r: Vector<6> = momentum.fixed_rows::<6>(1).into_owned();
        let rest = Cholesky::new(a_rr)
            .ok_or_else(|| GaitError::SingularMassMatrix {
                t: f64::NAN,
                phase: Phase::FootFlat.to_string(),
            })?
            .solve(&p_r);
        qd_after.fixed_rows_mut::<6>(1).copy_from(&rest);
    }
    Ok(join(&q, &qd_after))
}

/// 3 → 4: the pivot moves from the ankle to the toe.
pub fn right_heel_off(model: &OnyshkoWinter, y: &State) -> State {
    let (mut q, mut qd) = split(y);
    q[0] = model.params().alpha;
    qd[0] = 0.0;
    join(&q, &qd)
}

/// LHS impact, in Phase 4 coordinates: the left heel, reaching the floor with velocity
/// `J θ̇⁻` (J = ∂p_heel/∂θ), is stopped by an impulse λ at the heel while the right toe stays
/// pinned (its impulse is carried by the Phase 4 equations, which are rooted there):
///
/// `A (θ̇⁺ − θ̇⁻) = Jᵀ λ`, `J θ̇⁺ = 0` ⇒ `θ̇⁺ = θ̇⁻ − A⁻¹Jᵀ (J A⁻¹ Jᵀ)⁻¹ J θ̇⁻`,
///
/// A the Phase 4 mass matrix. It conserves the generalised momentum `δθᵀ A θ̇` along every
/// motion δθ that keeps the heel still (`J δθ = 0`) and loses the kinetic energy
/// `½ (θ̇⁻ − θ̇⁺)ᵀ A (θ̇⁻ − θ̇⁺)` (Carnot), both tested. θ is unchanged.
pub fn left_heel_strike(model: &OnyshkoWinter, y: &State) -> Result<State> {
    let (q, qd) = split(y);
    let singular = || GaitError::SingularMassMatrix {
        t: f64::NAN,
        phase: Phase::ToePivot.to_string(),
    };
    let a = Cholesky::new(model.mass_matrix(Phase::ToePivot, &q)).ok_or_else(singular)?;
    let jac = model.point_jacobian(Phase::ToePivot, crate::onyshko_winter::Point::LeftHeel, &q);
    let a_inv_jt: Matrix<7, 2> = a.solve(&jac.transpose());
    let lambda = Cholesky::new(jac * a_inv_jt)
        .ok_or_else(singular)?
        .solve(&(jac * qd));
    Ok(join(&q, &(qd - a_inv_jt * lambda)))
}

/// The next step's initial state from a Phase 4 state at LHS (after [`left_heel_strike`]):
/// left and right swap, so the step that follows is again "right heel strike → left heel
/// strike" and the same moment schedule applies.
///
/// | next step (Phase 1) | from this step (Phase 4) |
/// |---|---|
/// | θ1 right foot, heel→ankle | θ7 − α + β (the landed left foot, from toe→ankle to heel→ankle) |
/// | θ2, θ3 right shank, thigh | θ6, θ5 |
/// | θ4 HAT | θ4 |
/// | θ5, θ6 left thigh, shank | θ3, θ2 |
/// | θ7 left foot, toe→ankle | θ1 (the right foot on its toe: the same line) |
///
/// θ̇ swaps the same way. S, the left toe → right heel distance, is the landed heel's x minus
/// the pinned toe's. Returns `(θ, θ̇, S)`.
pub fn next_step(
    model: &OnyshkoWinter,
    y: &State,
) -> (crate::onyshko_winter::Q, crate::onyshko_winter::Q, f64) {
    use crate::onyshko_winter::{Point, Q};
    let (q, qd) = split(y);
    let p = model.params();
    let swap = |v: &Q| Q::from([v[6], v[5], v[4], v[3], v[2], v[1], v[0]]);
    let mut q_next = swap(&q);
    q_next[0] = q[6] - p.alpha + p.beta;
    let heel = model.point(Phase::ToePivot, Point::LeftHeel, &q, 0.0);
    let toe = model.point(Phase::ToePivot, Point::RightToe, &q, 0.0);
    (q_next, swap(&qd), heel.x - toe.x)
}
