//! Reset maps between phases.
//!
//! | transition | map |
//! |---|---|
//! | 1 → 2 at LTO | θ, θ̇ unchanged. The spring-damper is removed and the left chain (HAT, left leg), rooted at the left toe in Phase 1, is re-rooted at the right hip: its points shift by the hip gap Δ (≈ mm: the spring carried HAT and left leg) and the spring energy ½S_kΔ² leaves the model. |
//! | 2 → 3 at RFF | θ1 := β; [`ImpactModel::Momentum`]: θ̇1⁺ = 0 and rows 2–7 of `[a_ij] θ̇` are conserved; or [`ImpactModel::ZeroVelocity`]: θ̇1 := 0. |
//! | 3 → 4 at RHO | θ1 := α (toe→ankle of a flat foot), θ̇1 = 0: continuous in velocity; the ankle moves by the foot triangle's 0.15 mm closing error. |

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
