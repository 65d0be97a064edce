//! Body-segment parameters of the Hu–Lin–Abel–Allaire nine-segment walker.
//!
//! # Segments
//!
//! Numbered from the stance toe as in Hu et al., Sect. II-A (code index = paper number − 1):
//!
//! | index | paper | segment | distal end → proximal end (direction of θ) |
//! |---|---|---|---|
//! | 0 | 1 | stance toe | toe tip → metatarsophalangeal (MTP) joint |
//! | 1 | 2 | stance hindfoot | MTP joint → ankle |
//! | 2 | 3 | stance shank | ankle → knee |
//! | 3 | 4 | stance thigh | knee → hip |
//! | 4 | 5 | HAT (head, arms, trunk) | hip → shoulder (glenohumeral joint) |
//! | 5 | 6 | swing thigh | knee → hip |
//! | 6 | 7 | swing shank | ankle → knee |
//! | 7 | 8 | swing foot (toe merged) | MTP joint → ankle |
//!
//! Every angle θ_i is **absolute**, counter-clockwise from the forward horizontal (+x), of the
//! unit vector e(θ_i) = (cos θ_i, sin θ_i) pointing from the segment's **distal end to its
//! proximal end** — "up the body" — for all eight segments. In particular
//!
//! * the HAT angle θ5 is the direction hip → shoulder (≈ π/2 when upright), and
//! * the swing-leg angles are measured the same way as the stance leg's, *not* along the
//!   kinematic chain: θ6 is knee → hip, θ7 ankle → knee, θ8 MTP → ankle. A vertical swing
//!   thigh has θ6 = π/2, even though the chain runs hip → knee along −e(θ6).
//!
//! With the stance foot flat the toe points backwards from its tip: θ1 = π.
//!
//! Each segment's centre of gravity (CG) lies at `cg_from_distal` along e(θ_i) from the
//! distal end plus `cg_normal` along n(θ_i) = (−sin θ_i, cos θ_i) (0 for every segment built
//! from Winter's table).
//!
//! # Sources
//!
//! * Mass fractions, CG fractions and radii of gyration: D. A. Winter, *Biomechanics and Motor
//!   Control of Human Movement*, Table 4.1 (Dempster via Winter), as transcribed in
//!   `data/winter/BSP_DempsterWinter.txt`; the numbers used are the constants in
//!   [`winter_table_4_1`].
//! * Segment lengths: Winter, Fig. 4.1 (Drillis & Contini), landmark heights as fractions of
//!   the body height H; see [`drillis_contini`].
//! * The toe / hindfoot split is not in either source; it is the documented, overridable
//!   [`FootSplit`].

use serde::{Deserialize, Serialize};

use crate::math::Real;
use crate::{GaitError, Result};

/// Number of segments that carry equations of motion (the swing toe is merged into the foot).
pub const NUM_SEGMENTS: usize = 8;

/// Segment names in code order, used in error messages and output headers.
pub const SEGMENT_NAMES: [&str; NUM_SEGMENTS] = [
    "stance_toe",
    "stance_hindfoot",
    "stance_shank",
    "stance_thigh",
    "hat",
    "swing_thigh",
    "swing_shank",
    "swing_foot",
];

/// Winter, *Biomechanics and Motor Control of Human Movement*, Table 4.1 (Dempster's data),
/// from `data/winter/BSP_DempsterWinter.txt`. Mass as a fraction of body mass; CG location
/// and radius of gyration about the CG as fractions of the segment length.
pub mod winter_table_4_1 {
    use crate::math::Real;

    /// Foot (lateral malleolus → 2nd metatarsal head): mass fraction.
    pub const FOOT_MASS: Real = 0.0145;
    /// Foot: CG from the ankle (proximal) end, fraction of length.
    pub const FOOT_CG_FROM_PROXIMAL: Real = 0.5;
    /// Foot: radius of gyration about the CG, fraction of length.
    pub const FOOT_RG_CG: Real = 0.475;
    /// Leg = shank (knee → medial malleolus): mass fraction.
    pub const SHANK_MASS: Real = 0.0465;
    /// Shank: CG from the knee (proximal) end.
    pub const SHANK_CG_FROM_PROXIMAL: Real = 0.433;
    /// Shank: radius of gyration about the CG.
    pub const SHANK_RG_CG: Real = 0.302;
    /// Thigh (greater trochanter → knee): mass fraction.
    pub const THIGH_MASS: Real = 0.100;
    /// Thigh: CG from the hip (proximal) end.
    pub const THIGH_CG_FROM_PROXIMAL: Real = 0.433;
    /// Thigh: radius of gyration about the CG.
    pub const THIGH_RG_CG: Real = 0.323;
    /// HAT (greater trochanter → glenohumeral joint): mass fraction.
    pub const HAT_MASS: Real = 0.678;
    /// HAT: CG from the greater trochanter (the table's "proximal" end, listed first).
    pub const HAT_CG_FROM_TROCHANTER: Real = 0.626;
    /// HAT: radius of gyration about the CG.
    pub const HAT_RG_CG: Real = 0.496;
}

/// Winter, Fig. 4.1 (Drillis & Contini): landmark heights and foot dimensions as fractions of
/// the body height H. Lengths used here: thigh = hip − knee = 0.245 H, shank = knee − ankle =
/// 0.246 H, HAT = shoulder − hip = 0.288 H, foot (heel → toe tip) 0.152 H, ankle height above
/// the sole 0.039 H.
pub mod drillis_contini {
    use crate::math::Real;

    /// Glenohumeral (shoulder) joint height.
    pub const SHOULDER_HEIGHT: Real = 0.818;
    /// Hip (greater trochanter) height.
    pub const HIP_HEIGHT: Real = 0.530;
    /// Knee height.
    pub const KNEE_HEIGHT: Real = 0.285;
    /// Ankle height (above the sole).
    pub const ANKLE_HEIGHT: Real = 0.039;
    /// Foot length, heel to toe tip.
    pub const FOOT_LENGTH: Real = 0.152;
}

/// Mass, inertia and geometry of one segment (SI units).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SegmentParams {
    /// Mass m_i (kg).
    pub mass: Real,
    /// Moment of inertia about the CG, I_i (kg·m²).
    pub inertia: Real,
    /// Distal-to-proximal joint distance (m). For the HAT, hip → shoulder (only the CG matters
    /// dynamically).
    pub length: Real,
    /// CG distance from the distal end along e(θ_i) (m).
    pub cg_from_distal: Real,
    /// CG offset along the normal n(θ_i) = (−sin θ_i, cos θ_i) (m); 0 by default.
    #[serde(default)]
    pub cg_normal: Real,
}

impl SegmentParams {
    fn validate(&self, index: usize) -> Result<()> {
        let name = |field: &str| format!("segments[{index}].{field} ({})", SEGMENT_NAMES[index]);
        positive(&name("mass"), self.mass)?;
        positive(&name("inertia"), self.inertia)?;
        positive(&name("length"), self.length)?;
        if !self.cg_from_distal.is_finite()
            || self.cg_from_distal < 0.0
            || self.cg_from_distal > self.length
        {
            return Err(GaitError::invalid_parameter(
                name("cg_from_distal"),
                format!(
                    "must lie in [0, length = {}] m, got {}",
                    self.length, self.cg_from_distal
                ),
            ));
        }
        finite(&name("cg_normal"), self.cg_normal)
    }
}

/// A point fixed in a segment, in that segment's frame: `along` e(θ) from its distal end plus
/// `normal` n(θ) = (−sin θ, cos θ) (m).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LocalPoint {
    /// Component along the distal → proximal axis (m).
    pub along: Real,
    /// Component along the axis turned +90° (m).
    pub normal: Real,
}

/// How the stance foot is split into toe (segment 1) and hindfoot (segment 2).
///
/// Not in Winter's table (model-notes §2). Default: the toe is the front 25 % of the foot
/// length (the MTP joint lies on the sole at 75 % of the heel → toe-tip length) and carries
/// 10 % of the foot mass as a uniform rod (CG at its midpoint, I = m l² / 12). The hindfoot
/// keeps the rest of the mass with Winter's foot CG (0.5) and radius of gyration (0.475) on
/// its ankle–MTP length — Winter's foot segment is ankle → 2nd metatarsal head, the same line.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FootSplit {
    /// Toe length / foot length (heel → toe tip), in (0, 1).
    pub toe_length_fraction: Real,
    /// Toe mass / foot mass, in (0, 1).
    pub toe_mass_fraction: Real,
}

impl Default for FootSplit {
    fn default() -> Self {
        Self {
            toe_length_fraction: 0.25,
            toe_mass_fraction: 0.10,
        }
    }
}

fn default_ankle_from_heel() -> Real {
    0.25
}

/// Whole-body inputs for [`BodyParams::from_anthropometry`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Anthropometry {
    /// Body height H (m).
    pub height: Real,
    /// Body mass (kg).
    pub mass: Real,
    /// Toe / hindfoot split.
    #[serde(default)]
    pub foot_split: FootSplit,
    /// Horizontal heel → ankle distance / foot length with the foot flat. Not in Fig. 4.1;
    /// default 0.25 (documented assumption).
    #[serde(default = "default_ankle_from_heel")]
    pub ankle_from_heel_fraction: Real,
}

impl Anthropometry {
    /// Height and mass with the default foot split and ankle position.
    pub fn new(height: Real, mass: Real) -> Self {
        Self {
            height,
            mass,
            foot_split: FootSplit::default(),
            ankle_from_heel_fraction: default_ankle_from_heel(),
        }
    }

    /// Checks every field, naming the first bad one.
    pub fn validate(&self) -> Result<()> {
        positive("height", self.height)?;
        positive("mass", self.mass)?;
        open_unit(
            "foot_split.toe_length_fraction",
            self.foot_split.toe_length_fraction,
        )?;
        open_unit(
            "foot_split.toe_mass_fraction",
            self.foot_split.toe_mass_fraction,
        )?;
        let mtp = 1.0 - self.foot_split.toe_length_fraction;
        let a = self.ankle_from_heel_fraction;
        if !a.is_finite() || a <= 0.0 || a >= mtp {
            return Err(GaitError::invalid_parameter(
                "ankle_from_heel_fraction",
                format!("must lie in (0, 1 − toe_length_fraction = {mtp}), got {a}"),
            ));
        }
        Ok(())
    }
}

/// Parameters of the eight segments plus the swing heel (the double-support contact point).
///
/// Immutable model data; build the dynamics with [`crate::hu::raw::RawModel::new`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodyParams {
    /// Segments in code order (see the module table).
    pub segments: [SegmentParams; NUM_SEGMENTS],
    /// The swing heel in the swing-foot frame (distal end = swing MTP joint).
    pub swing_heel: LocalPoint,
}

impl BodyParams {
    /// Parameters from body height (m) and mass (kg), with the default [`FootSplit`].
    ///
    /// ```
    /// # use gait_core::hu::body::BodyParams;
    /// let body = BodyParams::from_height_mass(1.80, 75.0)?;
    /// assert!((body.total_mass() - 75.0).abs() < 1e-12);
    /// assert!((body.segments[3].length - 0.245 * 1.80).abs() < 1e-12); // thigh
    /// # Ok::<(), gait_core::GaitError>(())
    /// ```
    pub fn from_height_mass(height: Real, mass: Real) -> Result<Self> {
        Self::from_anthropometry(&Anthropometry::new(height, mass))
    }

    /// Parameters from [`Anthropometry`]: Winter Table 4.1 masses, CGs and radii of gyration,
    /// Winter Fig. 4.1 lengths, and the foot geometry described on [`FootSplit`].
    ///
    /// Foot (flat, heel at the origin, sole on y = 0, foot length L_f = 0.152 H): ankle at
    /// (a L_f, 0.039 H), MTP at ((1 − t) L_f, 0), toe tip at (L_f, 0), with `a` the
    /// `ankle_from_heel_fraction` and `t` the `toe_length_fraction`.
    pub fn from_anthropometry(anthro: &Anthropometry) -> Result<Self> {
        use drillis_contini as dc;
        use winter_table_4_1 as w;
        anthro.validate()?;
        let h = anthro.height;
        let m = anthro.mass;

        let foot_length = dc::FOOT_LENGTH * h;
        let ankle_height = dc::ANKLE_HEIGHT * h;
        let toe_length = anthro.foot_split.toe_length_fraction * foot_length;
        let mtp_x = foot_length - toe_length;
        let ankle_x = anthro.ankle_from_heel_fraction * foot_length;
        // MTP → ankle (Winter's foot segment).
        let (ux, uy) = (ankle_x - mtp_x, ankle_height);
        let hindfoot_length = ux.hypot(uy);
        let (ux, uy) = (ux / hindfoot_length, uy / hindfoot_length);
        // Heel relative to the MTP joint, in the foot frame (e, n = e turned +90°).
        let (hx, hy) = (-mtp_x, 0.0);
        let swing_heel = LocalPoint {
            along: hx * ux + hy * uy,
            normal: -hx * uy + hy * ux,
        };

        let foot_mass = w::FOOT_MASS * m;
        let toe_mass = anthro.foot_split.toe_mass_fraction * foot_mass;
        let hindfoot_mass = foot_mass - toe_mass;
        let rod = |mass: Real, length: Real, cg: Real, rg: Real| SegmentParams {
            mass,
            inertia: mass * (rg * length).powi(2),
            length,
            cg_from_distal: cg * length,
            cg_normal: 0.0,
        };
        let toe = rod(toe_mass, toe_length, 0.5, (1.0_f64 / 12.0).sqrt());
        let hindfoot = rod(
            hindfoot_mass,
            hindfoot_length,
            1.0 - w::FOOT_CG_FROM_PROXIMAL,
            w::FOOT_RG_CG,
        );
        let shank = rod(
            w::SHANK_MASS * m,
            (dc::KNEE_HEIGHT - dc::ANKLE_HEIGHT) * h,
            1.0 - w::SHANK_CG_FROM_PROXIMAL,
            w::SHANK_RG_CG,
        );
        let thigh = rod(
            w::THIGH_MASS * m,
            (dc::HIP_HEIGHT - dc::KNEE_HEIGHT) * h,
            1.0 - w::THIGH_CG_FROM_PROXIMAL,
            w::THIGH_RG_CG,
        );
        let hat = rod(
            w::HAT_MASS * m,
            (dc::SHOULDER_HEIGHT - dc::HIP_HEIGHT) * h,
            w::HAT_CG_FROM_TROCHANTER,
            w::HAT_RG_CG,
        );
        let swing_foot = rod(
            foot_mass,
            hindfoot_length,
            1.0 - w::FOOT_CG_FROM_PROXIMAL,
            w::FOOT_RG_CG,
        );
        Self::from_segments(
            [toe, hindfoot, shank, thigh, hat, thigh, shank, swing_foot],
            swing_heel,
        )
    }

    /// Parameters given segment by segment (e.g. another model's geometry for a
    /// cross-check), validated.
    pub fn from_segments(
        segments: [SegmentParams; NUM_SEGMENTS],
        swing_heel: LocalPoint,
    ) -> Result<Self> {
        let body = Self {
            segments,
            swing_heel,
        };
        body.validate()?;
        Ok(body)
    }

    /// Checks every field (positive masses, inertias and lengths, CG within the segment,
    /// finite offsets), naming the first bad one, e.g. `segments[2].mass (stance_shank)`.
    pub fn validate(&self) -> Result<()> {
        for (i, s) in self.segments.iter().enumerate() {
            s.validate(i)?;
        }
        finite("swing_heel.along", self.swing_heel.along)?;
        finite("swing_heel.normal", self.swing_heel.normal)
    }

    /// Sum of the eight segment masses (kg).
    pub fn total_mass(&self) -> Real {
        self.segments.iter().map(|s| s.mass).sum()
    }

    /// Parses and validates JSON.
    pub fn from_json_str(text: &str) -> Result<Self> {
        let body: Self = serde_json::from_str(text).map_err(|e| GaitError::Parse {
            file: "<string>".into(),
            line: e.line(),
            column: e.column().to_string(),
            reason: e.to_string(),
        })?;
        body.validate()?;
        Ok(body)
    }

    /// Parses and validates TOML.
    pub fn from_toml_str(text: &str) -> Result<Self> {
        let body: Self = toml::from_str(text).map_err(|e| {
            let (line, column) = e.span().map_or((0, String::new()), |span| {
                let before = text.get(..span.start).unwrap_or(text);
                let line = before.matches('\n').count() + 1;
                let column = before.len() - before.rfind('\n').map_or(0, |p| p + 1) + 1;
                (line, column.to_string())
            });
            GaitError::Parse {
                file: "<string>".into(),
                line,
                column,
                reason: e.message().to_string(),
            }
        })?;
        body.validate()?;
        Ok(body)
    }

    /// Serialises to pretty JSON.
    pub fn to_json_string(&self) -> Result<String> {
        serde_json::to_string_pretty(self)
            .map_err(|e| GaitError::invalid_argument("body", e.to_string()))
    }

    /// Serialises to TOML.
    pub fn to_toml_string(&self) -> Result<String> {
        toml::to_string(self).map_err(|e| GaitError::invalid_argument("body", e.to_string()))
    }
}

fn finite(name: &str, value: Real) -> Result<()> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(GaitError::invalid_parameter(
            name,
            format!("must be finite, got {value}"),
        ))
    }
}

fn positive(name: &str, value: Real) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(GaitError::invalid_parameter(
            name,
            format!("must be positive and finite, got {value}"),
        ))
    }
}

fn open_unit(name: &str, value: Real) -> Result<()> {
    if value.is_finite() && value > 0.0 && value < 1.0 {
        Ok(())
    } else {
        Err(GaitError::invalid_parameter(
            name,
            format!("must lie in (0, 1), got {value}"),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn masses_sum_to_body_mass_and_lengths_follow_fig_4_1() {
        let body = BodyParams::from_height_mass(1.8, 75.0).unwrap();
        assert!((body.total_mass() - 75.0).abs() < 1e-12);
        let s = &body.segments;
        assert!((s[2].length - 0.246 * 1.8).abs() < 1e-12);
        assert!((s[3].length - 0.245 * 1.8).abs() < 1e-12);
        assert!((s[4].length - 0.288 * 1.8).abs() < 1e-12);
        assert!((s[0].length - 0.25 * 0.152 * 1.8).abs() < 1e-12);
        // Hindfoot: MTP (0.75 L_f, 0) → ankle (0.25 L_f, 0.039 H).
        let lf: Real = 0.152 * 1.8;
        assert!((s[1].length - (0.5 * lf).hypot(0.039 * 1.8)).abs() < 1e-12);
        // Thigh CG 0.433 L from the hip.
        assert!((s[3].length - s[3].cg_from_distal - 0.433 * s[3].length).abs() < 1e-12);
        // Swing heel: back at the heel, the foot flat.
        let (l, h) = (s[7].length, body.swing_heel);
        let theta8 = (0.039_f64 * 1.8).atan2(-0.5 * lf);
        let (sn, cs) = theta8.sin_cos();
        // Ankle at (0.25 L_f, 0.039 H); heel = ankle + (−l + along) e8 + normal n8 = (0, 0).
        let heel_x = 0.25 * lf + (-l + h.along) * cs - h.normal * sn;
        let heel_y = 0.039 * 1.8 + (-l + h.along) * sn + h.normal * cs;
        assert!(heel_x.abs() < 1e-12, "{heel_x}");
        assert!(heel_y.abs() < 1e-12, "{heel_y}");
    }

    #[test]
    fn validation_names_the_bad_field() {
        let mut body = BodyParams::from_height_mass(1.7, 60.0).unwrap();
        body.segments[2].mass = -1.0;
        let e = body.validate().unwrap_err().to_string();
        assert!(e.contains("segments[2].mass (stance_shank)"), "{e}");
        body.segments[2].mass = 1.0;
        body.segments[4].cg_from_distal = 9.0;
        let e = body.validate().unwrap_err().to_string();
        assert!(e.contains("segments[4].cg_from_distal (hat)"), "{e}");
        let e = BodyParams::from_height_mass(0.0, 60.0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("`height`"), "{e}");
        let mut a = Anthropometry::new(1.7, 60.0);
        a.ankle_from_heel_fraction = 0.8;
        let e = BodyParams::from_anthropometry(&a).unwrap_err().to_string();
        assert!(e.contains("ankle_from_heel_fraction"), "{e}");
    }

    #[test]
    fn json_and_toml_round_trip() {
        let body = BodyParams::from_height_mass(1.75, 70.0).unwrap();
        let json = body.to_json_string().unwrap();
        // serde_json parses floats to within 1 ulp unless its `float_roundtrip` feature is on.
        let back = BodyParams::from_json_str(&json).unwrap();
        for (a, b) in back.segments.iter().zip(&body.segments) {
            for (x, y) in [
                (a.mass, b.mass),
                (a.inertia, b.inertia),
                (a.length, b.length),
                (a.cg_from_distal, b.cg_from_distal),
                (a.cg_normal, b.cg_normal),
            ] {
                assert!((x - y).abs() <= 1e-15 * y.abs(), "{x} vs {y}");
            }
        }
        let toml_text = body.to_toml_string().unwrap();
        assert_eq!(BodyParams::from_toml_str(&toml_text).unwrap(), body);
        let bad = json.replacen("\"mass\"", "\"mas\"", 1);
        assert!(matches!(
            BodyParams::from_json_str(&bad),
            Err(GaitError::Parse { .. })
        ));
        let a: Anthropometry = toml::from_str("height = 1.8\nmass = 80.0").unwrap();
        assert_eq!(a, Anthropometry::new(1.8, 80.0));
    }
}
