//! Phase 1, RHS → LTO: double support with the hip spring-damper soft constraint
//! (Onyshko & Winter 1980, eq. (3), Table A2, (A4)–(A10)).
//!
//! ```text
//! right heel (0,0) ─θ1─ ankle ─θ2─ knee ─θ3─ hip_R        rows 1–3
//!                                              ⟂ spring S_k, damper f  (Δ = hip_R − hip_L)
//! left toe (−S,0) ─θ7─ ankle ─θ6─ knee ─θ5─ hip_L ─θ4─ HAT CG   rows 4–7
//! ```
//!
//! The right thigh's top is joined to the left hip (where HAT and the left thigh meet) by a
//! spring of stiffness `S_k` and a damper `f`, so the mass matrix is block-diagonal 3 + 4 and
//! the two chains couple only through the spring force in `b`.

use super::chain::PointMap;
use super::foot::FootGeometry;
use super::params::Params;
use super::phase::{
    left_heel_from_ankle, points_array, right_foot_on_heel, right_leg_above, seg, Phase,
    PhaseLayout, Point,
};
use crate::math::Vec2;

/// Build the Phase 1 layout (the left toe sits at `(−S, 0)`; `S` enters at evaluation).
pub fn layout(p: &Params, foot: &FootGeometry) -> PhaseLayout {
    let [heel, ankle, toe, foot_cg] = right_foot_on_heel(foot, p);
    let [knee, hip_r, shank_cg, thigh_cg] = right_leg_above(ankle, p);

    let mut l_toe = PointMap::fixed(Vec2::zeros());
    l_toe.per_s = Vec2::new(-1.0, 0.0);
    let l_ankle = l_toe.along_axis(seg::LEFT_FOOT, 2.0 * p.ankle_to_foot_cg);
    let l_foot_cg = l_toe.along_axis(seg::LEFT_FOOT, p.ankle_to_foot_cg);
    let l_heel = l_ankle.along(seg::LEFT_FOOT, left_heel_from_ankle(foot, p));
    let l_knee = l_ankle.along_axis(seg::LEFT_SHANK, p.shank_length());
    let l_shank_cg = l_ankle.along_axis(seg::LEFT_SHANK, p.ankle_to_shank_cg);
    let hip_l = l_knee.along_axis(seg::LEFT_THIGH, p.thigh_length());
    let l_thigh_cg = l_knee.along_axis(seg::LEFT_THIGH, p.knee_to_thigh_cg);
    let hat_cg = hip_l.along_axis(seg::HAT, p.hip_to_hat_cg);

    let points = points_array(|pt| match pt {
        Point::RightHeel => heel,
        Point::RightAnkle => ankle,
        Point::RightToe => toe,
        Point::RightKnee => knee,
        Point::RightHip => hip_r,
        Point::LeftHeel => l_heel,
        Point::LeftAnkle => l_ankle,
        Point::LeftToe => l_toe,
        Point::LeftKnee => l_knee,
        Point::LeftHip => hip_l,
        Point::RightFootCg => foot_cg,
        Point::RightShankCg => shank_cg,
        Point::RightThighCg => thigh_cg,
        Point::HatCg => hat_cg,
        Point::LeftThighCg => l_thigh_cg,
        Point::LeftShankCg => l_shank_cg,
        Point::LeftFootCg => l_foot_cg,
    });
    PhaseLayout::assemble(Phase::DoubleSupport, points, p, Some(hip_r.minus(&hip_l)))
}
