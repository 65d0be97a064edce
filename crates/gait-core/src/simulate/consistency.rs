//! Initial conditions consistent with double support (Onyshko & Winter 1980: "the initial
//! angular conditions had to be adjusted slightly … both feet on the floor … the top of the
//! right thigh moves at the same velocity as the top of the left thigh").
//!
//! With the right heel pinned at the origin and the left toe at (−S, 0), both feet are on the
//! floor when the two hips meet: Δ(θ, S) = hip_R − hip_L = 0. Δ_x = 0 fixes S; Δ_y(θ) = 0 is
//! met by the smallest change of θ (Gauss–Newton with the minimum-norm step
//! δθ = −Jᵀ(JJᵀ)⁻¹Δ_y, which converges to the nearest consistent θ in the Euclidean norm);
//! the velocities are then projected on the null space of ∂Δ/∂θ (2 × 7), the smallest
//! change that makes Δ̇ = 0.

use serde::Serialize;

use crate::error::{GaitError, Result};
use crate::onyshko_winter::{OnyshkoWinter, Phase, Point, Q};

/// What [`make_consistent`] changed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ConsistencyReport {
    /// Change of θ (rad).
    pub delta_theta: [f64; 7],
    /// Change of θ̇ (rad/s).
    pub delta_omega: [f64; 7],
    /// Largest |δθ_i| (rad).
    pub max_delta_theta: f64,
    /// Largest |δθ̇_i| (rad/s).
    pub max_delta_omega: f64,
    /// The resulting S (m).
    pub s: f64,
    /// Remaining |Δ| (m) and |Δ̇| (m/s).
    pub residual: (f64, f64),
}

/// Make `(θ, θ̇)` consistent with Phase 1 (hips together, equal hip velocities), by the
/// smallest least-squares change; returns the new θ, θ̇, S and a report.
pub fn make_consistent(
    model: &OnyshkoWinter,
    theta: &Q,
    omega: &Q,
) -> Result<(Q, Q, f64, ConsistencyReport)> {
    let phase = Phase::DoubleSupport;
    let gap = |q: &Q| {
        model.point(phase, Point::RightHip, q, 0.0) - model.point(phase, Point::LeftHip, q, 0.0)
    };
    let gap_jacobian = |q: &Q| {
        model.point_jacobian(phase, Point::RightHip, q)
            - model.point_jacobian(phase, Point::LeftHip, q)
    };
    let mut q = *theta;
    for _ in 0..50 {
        let dy = gap(&q).y;
        if dy.abs() < 1e-14 {
            break;
        }
        let row = gap_jacobian(&q).row(1).transpose();
        let norm2 = row.norm_squared();
        if norm2.is_nan() || norm2 <= 0.0 {
            return Err(GaitError::invalid_argument(
                "theta",
                "hip height does not depend on the angles here",
            ));
        }
        q -= row * (dy / norm2);
    }
    let residual_gap = gap(&q).y.abs();
    if residual_gap.is_nan() || residual_gap >= 1e-9 {
        return Err(GaitError::invalid_argument(
            "theta",
            format!("cannot put both feet on the floor (hip height mismatch {residual_gap:e} m after 50 iterations)"),
        ));
    }
    let s = -gap(&q).x;
    let jac = gap_jacobian(&q);
    let jjt = jac * jac.transpose();
    let inv = jjt
        .try_inverse()
        .ok_or_else(|| GaitError::invalid_argument("theta", "singular hip-gap Jacobian"))?;
    let qd = omega - jac.transpose() * (inv * (jac * omega));
    let dq = q - theta;
    let dqd = qd - omega;
    let (_, rate) = model.hip_gap(&q, &qd, s);
    let report = ConsistencyReport {
        delta_theta: dq.into(),
        delta_omega: dqd.into(),
        max_delta_theta: dq.amax(),
        max_delta_omega: dqd.amax(),
        s,
        residual: (model.hip_gap(&q, &qd, s).0.norm(), rate.norm()),
    };
    Ok((q, qd, s, report))
}
