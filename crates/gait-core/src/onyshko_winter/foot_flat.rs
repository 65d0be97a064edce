//! Phase 3, RFF → RHO: the right foot is held flat; the other six segments pivot on the right
//! ankle at `B·e(β)` (Onyshko & Winter 1980: "equation (5) with the first row and column
//! eliminated"; Table A3 with K = Z = 0).

use super::chain::PointMap;
use super::foot::FootGeometry;
use super::heel_pivot::single_support;
use super::params::Params;
use super::phase::{Phase, PhaseLayout};
use crate::math::Vec2;

/// Build the Phase 3 layout. θ1 does not enter any point: the foot's points are constants.
pub fn layout(p: &Params, foot: &FootGeometry) -> PhaseLayout {
    let heel = PointMap::fixed(Vec2::zeros());
    let ankle = PointMap::fixed(foot.ankle);
    let toe = PointMap::fixed(foot.toe);
    let cg = PointMap::fixed(foot.cg);
    single_support(Phase::FootFlat, [heel, ankle, toe, cg], p, foot)
}
