//! The four walking phases and the named points of the 7-segment model.

use serde::{Deserialize, Serialize};

use super::chain::{ChainCoefficients, HeightMap, PointMap, N_SEG};
use super::foot::FootGeometry;
use super::params::Params;
use crate::error::{GaitError, Result};
use crate::math::Vec2;

/// A walking phase of Onyshko & Winter (1980).
///
/// | phase | from → to | root(s) | coordinates |
/// |---|---|---|---|
/// | 1 `DoubleSupport` | RHS → LTO | right heel pin; left toe pin at (−S, 0); hip spring-damper | θ1…θ7, block 3 + 4 |
/// | 2 `HeelPivot` | LTO → RFF | right heel pin | θ1…θ7 |
/// | 3 `FootFlat` | RFF → RHO | right foot fixed, right ankle at B·e(β) | θ2…θ7 |
/// | 4 `ToePivot` | RHO → LHS | right toe pin at (L, 0); θ1 is toe→ankle | θ1…θ7 |
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Phase {
    /// Phase 1: double support, RHS → LTO.
    DoubleSupport = 1,
    /// Phase 2: right heel pivot, LTO → RFF.
    HeelPivot = 2,
    /// Phase 3: right foot flat, RFF → RHO.
    FootFlat = 3,
    /// Phase 4: right toe pivot, RHO → LHS.
    ToePivot = 4,
}

impl Phase {
    /// All phases in walking order.
    pub const ALL: [Phase; 4] = [
        Phase::DoubleSupport,
        Phase::HeelPivot,
        Phase::FootFlat,
        Phase::ToePivot,
    ];

    /// The paper's phase number 1…4.
    pub fn number(self) -> u8 {
        self as u8
    }

    /// Phase from its number 1…4.
    pub fn from_number(n: i64) -> Result<Self> {
        match n {
            1 => Ok(Phase::DoubleSupport),
            2 => Ok(Phase::HeelPivot),
            3 => Ok(Phase::FootFlat),
            4 => Ok(Phase::ToePivot),
            other => Err(GaitError::invalid_argument(
                "phase",
                format!("must be 1, 2, 3 or 4, got {other}"),
            )),
        }
    }

    /// 0-based index.
    pub fn index(self) -> usize {
        self as usize - 1
    }

    /// Number of free coordinates (6 in Phase 3, else 7).
    pub fn dof(self) -> usize {
        if self == Phase::FootFlat {
            6
        } else {
            7
        }
    }

    /// Whether the hip spring-damper (soft double-support constraint) is present.
    pub fn has_hip_spring(self) -> bool {
        self == Phase::DoubleSupport
    }
}

impl std::fmt::Display for Phase {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let name = match self {
            Phase::DoubleSupport => "1 (double support)",
            Phase::HeelPivot => "2 (heel pivot)",
            Phase::FootFlat => "3 (foot flat)",
            Phase::ToePivot => "4 (toe pivot)",
        };
        f.write_str(name)
    }
}

/// Segment indices (0-based; the paper's θ1…θ7).
pub mod seg {
    /// θ1: right foot (heel→ankle in phases 1–3, toe→ankle in phase 4).
    pub const RIGHT_FOOT: usize = 0;
    /// θ2: right shank, ankle→knee.
    pub const RIGHT_SHANK: usize = 1;
    /// θ3: right thigh, knee→hip.
    pub const RIGHT_THIGH: usize = 2;
    /// θ4: HAT, hip→HAT CG.
    pub const HAT: usize = 3;
    /// θ5: left thigh, knee→hip.
    pub const LEFT_THIGH: usize = 4;
    /// θ6: left shank, ankle→knee.
    pub const LEFT_SHANK: usize = 5;
    /// θ7: left foot, toe→ankle.
    pub const LEFT_FOOT: usize = 6;
}

/// Named points of the model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[allow(missing_docs)]
pub enum Point {
    RightHeel,
    RightAnkle,
    RightToe,
    RightKnee,
    RightHip,
    LeftHeel,
    LeftAnkle,
    LeftToe,
    LeftKnee,
    LeftHip,
    RightFootCg,
    RightShankCg,
    RightThighCg,
    HatCg,
    LeftThighCg,
    LeftShankCg,
    LeftFootCg,
}

/// Number of named points.
pub const N_POINTS: usize = 17;

impl Point {
    /// Every point, in a fixed order.
    pub const ALL: [Point; N_POINTS] = [
        Point::RightHeel,
        Point::RightAnkle,
        Point::RightToe,
        Point::RightKnee,
        Point::RightHip,
        Point::LeftHeel,
        Point::LeftAnkle,
        Point::LeftToe,
        Point::LeftKnee,
        Point::LeftHip,
        Point::RightFootCg,
        Point::RightShankCg,
        Point::RightThighCg,
        Point::HatCg,
        Point::LeftThighCg,
        Point::LeftShankCg,
        Point::LeftFootCg,
    ];

    /// The CG point of each segment θ1…θ7.
    pub const SEGMENT_CG: [Point; N_SEG] = [
        Point::RightFootCg,
        Point::RightShankCg,
        Point::RightThighCg,
        Point::HatCg,
        Point::LeftThighCg,
        Point::LeftShankCg,
        Point::LeftFootCg,
    ];

    /// snake_case name (`"right_heel"`, `"hat_cg"`, …).
    pub fn name(self) -> &'static str {
        match self {
            Point::RightHeel => "right_heel",
            Point::RightAnkle => "right_ankle",
            Point::RightToe => "right_toe",
            Point::RightKnee => "right_knee",
            Point::RightHip => "right_hip",
            Point::LeftHeel => "left_heel",
            Point::LeftAnkle => "left_ankle",
            Point::LeftToe => "left_toe",
            Point::LeftKnee => "left_knee",
            Point::LeftHip => "left_hip",
            Point::RightFootCg => "right_foot_cg",
            Point::RightShankCg => "right_shank_cg",
            Point::RightThighCg => "right_thigh_cg",
            Point::HatCg => "hat_cg",
            Point::LeftThighCg => "left_thigh_cg",
            Point::LeftShankCg => "left_shank_cg",
            Point::LeftFootCg => "left_foot_cg",
        }
    }

    /// Index into [`Point::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }
}

/// The topology of one phase: every named point as a [`PointMap`], the bodies, and the
/// constant coefficients built from them.
#[derive(Clone, Debug, PartialEq)]
pub struct PhaseLayout {
    /// Which phase.
    pub phase: Phase,
    /// Every named point, indexed by [`Point::index`].
    pub points: [PointMap; N_POINTS],
    /// The heights of the same points, for the event functions.
    pub heights: [HeightMap; N_POINTS],
    /// Segment masses m_j (kg), θ1…θ7 order.
    pub masses: [f64; N_SEG],
    /// Rotational inertias of the free segments (0 for a segment held fixed).
    pub inertias: [f64; N_SEG],
    /// The constant coefficients `c_jk`, `s_jk`, `Γ_j`.
    pub coefficients: ChainCoefficients,
    /// Phase 1: the hip gap Δ = hip_R − hip_L across the spring-damper.
    pub hip_gap: Option<PointMap>,
}

impl PhaseLayout {
    /// Assemble a layout from its points (the bodies are the seven segment CGs).
    pub(crate) fn assemble(
        phase: Phase,
        points: [PointMap; N_POINTS],
        p: &Params,
        hip_gap: Option<PointMap>,
    ) -> Self {
        let masses = [
            p.foot_mass,
            p.shank_mass,
            p.thigh_mass,
            p.hat_mass,
            p.thigh_mass,
            p.shank_mass,
            p.foot_mass,
        ];
        let mut inertias = [
            p.foot_inertia,
            p.shank_inertia,
            p.thigh_inertia,
            p.hat_inertia,
            p.thigh_inertia,
            p.shank_inertia,
            p.foot_inertia,
        ];
        if phase == Phase::FootFlat {
            inertias[seg::RIGHT_FOOT] = 0.0;
        }
        let bodies: Vec<(f64, PointMap)> = Point::SEGMENT_CG
            .iter()
            .zip(masses.iter())
            .map(|(pt, m)| (*m, points[pt.index()]))
            .collect();
        let coefficients = ChainCoefficients::build(&bodies, &inertias);
        Self {
            phase,
            points,
            heights: points.map(|p| HeightMap::new(&p)),
            masses,
            inertias,
            coefficients,
            hip_gap,
        }
    }

    /// The map of one named point.
    pub fn point(&self, point: Point) -> &PointMap {
        &self.points[point.index()]
    }

    /// The height map of one named point.
    pub fn height(&self, point: Point) -> &HeightMap {
        &self.heights[point.index()]
    }
}

/// Points of a stance right foot pivoting on its heel at the origin, θ1 = heel→ankle
/// (phases 1 and 2). Returns (heel, ankle, toe, cg). The flat-frame vectors are turned by −β
/// into the heel→ankle frame.
pub(crate) fn right_foot_on_heel(foot: &FootGeometry, p: &Params) -> [PointMap; 4] {
    let to_frame = |v: Vec2| rotate(v, -p.beta);
    let heel = PointMap::fixed(Vec2::zeros());
    let ankle = heel.along(seg::RIGHT_FOOT, to_frame(foot.ankle));
    let toe = heel.along(seg::RIGHT_FOOT, to_frame(foot.toe));
    let cg = heel.along(seg::RIGHT_FOOT, to_frame(foot.cg));
    [heel, ankle, toe, cg]
}

/// Right shank and thigh above a right ankle: (knee, hip, shank cg, thigh cg).
pub(crate) fn right_leg_above(ankle: PointMap, p: &Params) -> [PointMap; 4] {
    let knee = ankle.along_axis(seg::RIGHT_SHANK, p.shank_length());
    let hip = knee.along_axis(seg::RIGHT_THIGH, p.thigh_length());
    let shank_cg = ankle.along_axis(seg::RIGHT_SHANK, p.ankle_to_shank_cg);
    let thigh_cg = knee.along_axis(seg::RIGHT_THIGH, p.knee_to_thigh_cg);
    [knee, hip, shank_cg, thigh_cg]
}

/// The swinging left leg hanging from a hip, θ5–θ7 pointing up the body (phases 2–4):
/// (knee, ankle, toe, heel, thigh cg, shank cg, foot cg).
pub(crate) fn left_leg_below(hip: PointMap, foot: &FootGeometry, p: &Params) -> [PointMap; 7] {
    let knee = hip.along_axis(seg::LEFT_THIGH, -p.thigh_length());
    let ankle = knee.along_axis(seg::LEFT_SHANK, -p.shank_length());
    let toe = ankle.along_axis(seg::LEFT_FOOT, -2.0 * p.ankle_to_foot_cg);
    let heel = ankle.along(seg::LEFT_FOOT, left_heel_from_ankle(foot, p));
    let thigh_cg = hip.along_axis(seg::LEFT_THIGH, -p.thigh_cg_to_hip);
    let shank_cg = knee.along_axis(seg::LEFT_SHANK, -p.shank_cg_to_knee);
    let foot_cg = ankle.along_axis(seg::LEFT_FOOT, -p.ankle_to_foot_cg);
    [knee, ankle, toe, heel, thigh_cg, shank_cg, foot_cg]
}

/// Ankle→heel in the toe→ankle frame: `−K` turned by −α (model-notes: heel = ankle −
/// B·e(θ7 − α + β)).
pub(crate) fn left_heel_from_ankle(foot: &FootGeometry, p: &Params) -> Vec2 {
    rotate(-foot.ankle, -p.alpha)
}

/// `v` turned by `angle`.
pub(crate) fn rotate(v: Vec2, angle: f64) -> Vec2 {
    let (s, c) = angle.sin_cos();
    Vec2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

/// Points array from the named maps, in [`Point::ALL`] order.
#[allow(clippy::too_many_arguments)]
pub(crate) fn points_array(f: impl Fn(Point) -> PointMap) -> [PointMap; N_POINTS] {
    Point::ALL.map(f)
}
