//! Phase 2, LTO → RFF: the right foot pivots on its heel (Onyshko & Winter 1980, eq. (5),
//! Table A3 with K = B, Z = C).
//!
//! ```text
//! right heel (0,0) ─θ1─ ankle ─θ2─ knee ─θ3─ hip ─┬─θ4─ HAT CG
//!                                                  └─θ5─ knee ─θ6─ ankle ─θ7─ toe (swinging)
//! ```

use super::foot::FootGeometry;
use super::params::Params;
use super::phase::{
    left_leg_below, points_array, right_foot_on_heel, right_leg_above, seg, Phase, PhaseLayout,
    Point,
};

/// Build the Phase 2 layout.
pub fn layout(p: &Params, foot: &FootGeometry) -> PhaseLayout {
    let [heel, ankle, toe, foot_cg] = right_foot_on_heel(foot, p);
    single_support(Phase::HeelPivot, [heel, ankle, toe, foot_cg], p, foot)
}

/// Everything above a stance right foot given as (heel, ankle, toe, cg): shared by phases
/// 2, 3 and 4, which differ only in how the right foot is held.
pub(crate) fn single_support(
    phase: Phase,
    right_foot: [super::chain::PointMap; 4],
    p: &Params,
    foot: &FootGeometry,
) -> PhaseLayout {
    let [heel, ankle, toe, foot_cg] = right_foot;
    let [knee, hip, shank_cg, thigh_cg] = right_leg_above(ankle, p);
    let hat_cg = hip.along_axis(seg::HAT, p.hip_to_hat_cg);
    let [l_knee, l_ankle, l_toe, l_heel, l_thigh_cg, l_shank_cg, l_foot_cg] =
        left_leg_below(hip, foot, p);
    let points = points_array(|pt| match pt {
        Point::RightHeel => heel,
        Point::RightAnkle => ankle,
        Point::RightToe => toe,
        Point::RightKnee => knee,
        Point::RightHip | Point::LeftHip => hip,
        Point::LeftHeel => l_heel,
        Point::LeftAnkle => l_ankle,
        Point::LeftToe => l_toe,
        Point::LeftKnee => l_knee,
        Point::RightFootCg => foot_cg,
        Point::RightShankCg => shank_cg,
        Point::RightThighCg => thigh_cg,
        Point::HatCg => hat_cg,
        Point::LeftThighCg => l_thigh_cg,
        Point::LeftShankCg => l_shank_cg,
        Point::LeftFootCg => l_foot_cg,
    });
    PhaseLayout::assemble(phase, points, p, None)
}
