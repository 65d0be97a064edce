//! Phase 4, RHO → LHS: the right foot pivots on its toe at `(L, 0)`, θ1 now the toe→ankle
//! line (Onyshko & Winter 1980, eq. (5), Table A3 with K = 2A, Z = A).

use super::chain::PointMap;
use super::foot::FootGeometry;
use super::heel_pivot::single_support;
use super::params::Params;
use super::phase::{left_heel_from_ankle, seg, Phase, PhaseLayout};
use crate::math::Vec2;

/// Build the Phase 4 layout.
pub fn layout(p: &Params, foot: &FootGeometry) -> PhaseLayout {
    let toe = PointMap::fixed(Vec2::new(foot.heel_toe_length(), 0.0));
    let ankle = toe.along_axis(seg::RIGHT_FOOT, 2.0 * p.ankle_to_foot_cg);
    let cg = toe.along_axis(seg::RIGHT_FOOT, p.ankle_to_foot_cg);
    let heel = ankle.along(seg::RIGHT_FOOT, left_heel_from_ankle(foot, p));
    single_support(Phase::ToePivot, [heel, ankle, toe, cg], p, foot)
}
