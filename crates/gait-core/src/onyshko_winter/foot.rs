//! The foot triangle heel–ankle–toe of Onyshko & Winter (1980), Fig. 1(a) and Table A1.
//!
//! Definition used throughout (model-notes §1): in the *flat frame* (sole on the floor,
//! heel at the origin, x forward) the ankle is `K = B·e(β)`, the toe is `T = K − 2A·e(α)` and
//! the foot CG is the ankle–toe midpoint `K − A·e(α)`. Table A1's `C, γ` place the CG
//! 0.17 mm away from that midpoint and the toe then sits 0.15 mm below the floor; both figures
//! are pinned by tests. The toe-pivot phase puts the toe on the floor at `(L, 0)` with
//! `L = |T|` the heel–toe length.

use super::params::Params;
use crate::math::{unit, Vec2};

/// Heel, ankle, toe and CG of one foot in its flat frame (heel at the origin).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FootGeometry {
    /// Ankle `K = B·e(β)` (m).
    pub ankle: Vec2,
    /// Toe `T = K − 2A·e(α)` (m).
    pub toe: Vec2,
    /// Foot CG, the ankle–toe midpoint (m).
    pub cg: Vec2,
}

impl FootGeometry {
    /// Build the triangle from `B, A, α, β`.
    pub fn new(p: &Params) -> Self {
        let ankle = p.heel_to_ankle * unit(p.beta);
        let toe = ankle - 2.0 * p.ankle_to_foot_cg * unit(p.alpha);
        let cg = ankle - p.ankle_to_foot_cg * unit(p.alpha);
        Self { ankle, toe, cg }
    }

    /// Heel–toe length `L = |T|` (m): the toe pivot's x in Phase 4.
    pub fn heel_toe_length(&self) -> f64 {
        self.toe.norm()
    }

    /// Heel→CG distance implied by the triangle (Table A1's `C`), m.
    pub fn heel_to_cg(&self) -> f64 {
        self.cg.norm()
    }

    /// Angle of the heel→CG line above the sole implied by the triangle (Table A1's `γ`), rad.
    pub fn cg_angle(&self) -> f64 {
        self.cg.y.atan2(self.cg.x)
    }

    /// Distance (m) between the CG placed by Table A1's `C, γ` and the triangle's CG.
    pub fn table_cg_discrepancy(&self, p: &Params) -> f64 {
        (p.heel_to_foot_cg * unit(p.gamma) - self.cg).norm()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Table A1 is self-consistent to a fraction of a millimetre (model-notes §1).
    #[test]
    fn table_a1_triangle_closes_to_a_fraction_of_a_millimetre() {
        let p = Params::default();
        let foot = FootGeometry::new(&p);
        // C from the triangle agrees with the printed 0.189 m to half a unit in the last
        // printed digit (0.5 mm); γ comes out 0.3092 rad against the printed 0.310: the
        // 0.75 mrad is the 0.17 mm CG discrepancy seen from 0.189 m (0.17/189 = 0.9 mrad).
        assert!(
            (foot.heel_to_cg() - p.heel_to_foot_cg).abs() < 5e-4,
            "{}",
            foot.heel_to_cg()
        );
        assert!(
            (foot.cg_angle() - p.gamma).abs() < 1e-3,
            "{}",
            foot.cg_angle()
        );
        // The CG placed by (C, γ) is 0.17 mm from the midpoint, the toe 0.15 mm below the
        // floor: pin both figures at that size (±0.05 mm).
        let miss = foot.table_cg_discrepancy(&p);
        assert!((miss - 0.17e-3).abs() < 0.05e-3, "CG discrepancy {miss}");
        assert!(
            (foot.toe.y + 0.15e-3).abs() < 0.05e-3,
            "toe height {}",
            foot.toe.y
        );
        // Heel–toe length ≈ 0.2809 m.
        assert!(
            (foot.heel_toe_length() - 0.2809).abs() < 5e-4,
            "{}",
            foot.heel_toe_length()
        );
    }
}
