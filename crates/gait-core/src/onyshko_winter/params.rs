//! Table A1 of Onyshko & Winter (1980): anthropometric and related constants.
//!
//! Every field carries the paper's symbol as its serde name, so JSON/TOML files and the
//! Python `params` dict use `B, C, A, m_f, …` exactly as the table prints them.

use serde::{Deserialize, Serialize};
use std::path::Path;

use crate::error::{GaitError, Result};

/// Anthropometric constants of the 7-segment model (Onyshko & Winter 1980, Table A1). SI units.
///
/// Lengths are measured along the segment axes; the foot is a rigid triangle heel–ankle–toe
/// (see [`super::foot::FootGeometry`]). `C` and `gamma` are redundant given `B, A, alpha,
/// beta` (the foot CG sits midway between ankle and toe); they are kept because the table
/// prints them and validated for consistency.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// `B`: heel to ankle distance (m).
    #[serde(rename = "B")]
    pub heel_to_ankle: f64,
    /// `C`: heel to foot-CG distance (m). Redundant; checked against the foot triangle.
    #[serde(rename = "C")]
    pub heel_to_foot_cg: f64,
    /// `A`: ankle to foot-CG distance (m); the toe is 2A from the ankle.
    #[serde(rename = "A")]
    pub ankle_to_foot_cg: f64,
    /// `m_f`: foot mass (kg).
    #[serde(rename = "m_f")]
    pub foot_mass: f64,
    /// `I_f`: foot moment of inertia about its CG (kg·m²).
    #[serde(rename = "I_f")]
    pub foot_inertia: f64,
    /// `α`: angle between sole and toe→ankle line, measured at the toe (rad). The exterior
    /// angle: with the sole flat, toe→ankle points at α from the forward horizontal.
    #[serde(rename = "alpha")]
    pub alpha: f64,
    /// `β`: angle between sole and heel→ankle line, measured at the heel (rad).
    #[serde(rename = "beta")]
    pub beta: f64,
    /// `γ`: angle between sole and heel→CG line, measured at the heel (rad). Redundant.
    #[serde(rename = "gamma")]
    pub gamma: f64,
    /// `D`: ankle to shank-CG distance (m).
    #[serde(rename = "D")]
    pub ankle_to_shank_cg: f64,
    /// `E`: shank-CG to knee distance (m).
    #[serde(rename = "E")]
    pub shank_cg_to_knee: f64,
    /// `m_s`: shank mass (kg).
    #[serde(rename = "m_s")]
    pub shank_mass: f64,
    /// `I_s`: shank moment of inertia about its CG (kg·m²).
    #[serde(rename = "I_s")]
    pub shank_inertia: f64,
    /// `F`: knee to thigh-CG distance (m).
    #[serde(rename = "F")]
    pub knee_to_thigh_cg: f64,
    /// `G`: thigh-CG to hip distance (m).
    #[serde(rename = "G")]
    pub thigh_cg_to_hip: f64,
    /// `m_t`: thigh mass (kg).
    #[serde(rename = "m_t")]
    pub thigh_mass: f64,
    /// `I_t`: thigh moment of inertia about its CG (kg·m²).
    #[serde(rename = "I_t")]
    pub thigh_inertia: f64,
    /// `H`: hip to HAT-CG distance (m).
    #[serde(rename = "H")]
    pub hip_to_hat_cg: f64,
    /// `m_h`: head-arms-trunk (HAT) mass (kg).
    #[serde(rename = "m_h")]
    pub hat_mass: f64,
    /// `I_h`: HAT moment of inertia about its CG (kg·m²).
    #[serde(rename = "I_h")]
    pub hat_inertia: f64,
    /// `S_k`: hip spring stiffness of the Phase 1 soft constraint (N/m).
    #[serde(rename = "S_k")]
    pub hip_stiffness: f64,
    /// `f`: hip damper coefficient of the Phase 1 soft constraint (N·s/m).
    #[serde(rename = "f")]
    pub hip_damping: f64,
    /// `g`: gravitational acceleration (m/s²).
    #[serde(rename = "g")]
    pub gravity: f64,
}

impl Default for Params {
    /// Table A1 as printed (total body mass W = 79.9 kg).
    fn default() -> Self {
        Self {
            heel_to_ankle: 0.140,
            heel_to_foot_cg: 0.189,
            ankle_to_foot_cg: 0.116,
            foot_mass: 1.159,
            foot_inertia: 0.010,
            alpha: 2.621,
            beta: 0.967,
            gamma: 0.310,
            ankle_to_shank_cg: 0.247,
            shank_cg_to_knee: 0.188,
            shank_mass: 3.717,
            shank_inertia: 0.064,
            knee_to_thigh_cg: 0.227,
            thigh_cg_to_hip: 0.173,
            thigh_mass: 7.994,
            thigh_inertia: 0.133,
            hip_to_hat_cg: 0.325,
            hat_mass: 54.2,
            hat_inertia: 3.591,
            hip_stiffness: 274_400.0,
            hip_damping: 1_000.0,
            gravity: crate::math::G_TABLE_A1,
        }
    }
}

/// Largest accepted height (m) of a flat foot's toe above or below the floor
/// (`B sin β − 2A sin α`). Table A1 gives −0.15 mm; 2 mm still reads as a flat sole.
pub const TOE_HEIGHT_TOLERANCE: f64 = 2e-3;

/// Largest accepted distance (m) between the foot CG placed by `C, γ` from the heel and the
/// ankle–toe midpoint. Table A1 closes to 0.17 mm; 2 mm still reads as the same foot.
pub const FOOT_CG_TOLERANCE: f64 = 2e-3;

impl Params {
    /// Table A1 (the same as `Default`).
    pub fn table_a1() -> Self {
        Self::default()
    }

    /// Total body mass W = 2 m_f + 2 m_s + 2 m_t + m_h (kg); Table A1 prints 79.9.
    pub fn total_mass(&self) -> f64 {
        2.0 * (self.foot_mass + self.shank_mass + self.thigh_mass) + self.hat_mass
    }

    /// Shank length D + E (m).
    pub fn shank_length(&self) -> f64 {
        self.ankle_to_shank_cg + self.shank_cg_to_knee
    }

    /// Thigh length F + G (m).
    pub fn thigh_length(&self) -> f64 {
        self.knee_to_thigh_cg + self.thigh_cg_to_hip
    }

    /// `(symbol, value)` for every field, in Table A1 order.
    pub fn entries(&self) -> [(&'static str, f64); 22] {
        [
            ("B", self.heel_to_ankle),
            ("C", self.heel_to_foot_cg),
            ("A", self.ankle_to_foot_cg),
            ("m_f", self.foot_mass),
            ("I_f", self.foot_inertia),
            ("alpha", self.alpha),
            ("beta", self.beta),
            ("gamma", self.gamma),
            ("D", self.ankle_to_shank_cg),
            ("E", self.shank_cg_to_knee),
            ("m_s", self.shank_mass),
            ("I_s", self.shank_inertia),
            ("F", self.knee_to_thigh_cg),
            ("G", self.thigh_cg_to_hip),
            ("m_t", self.thigh_mass),
            ("I_t", self.thigh_inertia),
            ("H", self.hip_to_hat_cg),
            ("m_h", self.hat_mass),
            ("I_h", self.hat_inertia),
            ("S_k", self.hip_stiffness),
            ("f", self.hip_damping),
            ("g", self.gravity),
        ]
    }

    /// Set one field by its Table A1 symbol.
    pub fn set(&mut self, symbol: &str, value: f64) -> Result<()> {
        let slot = match symbol {
            "B" => &mut self.heel_to_ankle,
            "C" => &mut self.heel_to_foot_cg,
            "A" => &mut self.ankle_to_foot_cg,
            "m_f" => &mut self.foot_mass,
            "I_f" => &mut self.foot_inertia,
            "alpha" => &mut self.alpha,
            "beta" => &mut self.beta,
            "gamma" => &mut self.gamma,
            "D" => &mut self.ankle_to_shank_cg,
            "E" => &mut self.shank_cg_to_knee,
            "m_s" => &mut self.shank_mass,
            "I_s" => &mut self.shank_inertia,
            "F" => &mut self.knee_to_thigh_cg,
            "G" => &mut self.thigh_cg_to_hip,
            "m_t" => &mut self.thigh_mass,
            "I_t" => &mut self.thigh_inertia,
            "H" => &mut self.hip_to_hat_cg,
            "m_h" => &mut self.hat_mass,
            "I_h" => &mut self.hat_inertia,
            "S_k" => &mut self.hip_stiffness,
            "f" => &mut self.hip_damping,
            "g" => &mut self.gravity,
            other => {
                return Err(GaitError::invalid_parameter(
                    other,
                    "unknown parameter; expected one of the Table A1 symbols \
                     B, C, A, m_f, I_f, alpha, beta, gamma, D, E, m_s, I_s, F, G, m_t, I_t, \
                     H, m_h, I_h, S_k, f, g",
                ))
            }
        };
        *slot = value;
        Ok(())
    }

    /// Check every field: finite; masses, lengths, inertias, `S_k` and `g` positive;
    /// `f` non-negative; `0 < β < α < π`; a flat foot's toe within
    /// [`TOE_HEIGHT_TOLERANCE`] of the floor; and the foot triangle consistent with `C, γ`
    /// (foot CG within [`FOOT_CG_TOLERANCE`] of the ankle–toe midpoint).
    pub fn validate(&self) -> Result<()> {
        for (name, value) in self.entries() {
            if !value.is_finite() {
                return Err(GaitError::invalid_parameter(
                    name,
                    format!("must be finite, got {value}"),
                ));
            }
        }
        for (name, value) in self.entries() {
            let non_negative_ok = matches!(name, "f" | "gamma");
            let positive = if non_negative_ok {
                value >= 0.0
            } else {
                value > 0.0
            };
            if !positive {
                let want = if non_negative_ok { ">= 0" } else { "> 0" };
                return Err(GaitError::invalid_parameter(
                    name,
                    format!("must be {want}, got {value}"),
                ));
            }
        }
        let pi = std::f64::consts::PI;
        if self.beta >= pi {
            return Err(GaitError::invalid_parameter(
                "beta",
                format!("must lie in (0, π), got {}", self.beta),
            ));
        }
        if !(self.beta < self.alpha && self.alpha < pi) {
            return Err(GaitError::invalid_parameter(
                "alpha",
                format!(
                    "must lie in (beta, π) = ({}, {pi}) for a heel–ankle–toe triangle, got {}",
                    self.beta, self.alpha
                ),
            ));
        }
        let foot = super::foot::FootGeometry::new(self);
        if foot.toe.y.abs() > TOE_HEIGHT_TOLERANCE {
            return Err(GaitError::invalid_parameter(
                "alpha",
                format!(
                    "inconsistent foot triangle: with the sole flat the toe is {:.2} mm {} the floor (B sin(beta) − 2A sin(alpha); allowed ±{} mm): adjust alpha, A, B or beta",
                    foot.toe.y.abs() * 1e3,
                    if foot.toe.y > 0.0 { "above" } else { "below" },
                    TOE_HEIGHT_TOLERANCE * 1e3
                ),
            ));
        }
        let miss = foot.table_cg_discrepancy(self);
        if miss > FOOT_CG_TOLERANCE {
            return Err(GaitError::invalid_parameter(
                "C",
                format!(
                    "inconsistent foot triangle: the CG placed by C = {} m, gamma = {} rad \
                     lies {:.2} mm from the ankle–toe midpoint implied by B, A, alpha, beta \
                     (allowed {} mm)",
                    self.heel_to_foot_cg,
                    self.gamma,
                    miss * 1e3,
                    FOOT_CG_TOLERANCE * 1e3
                ),
            ));
        }
        Ok(())
    }

    /// Parse and validate JSON text.
    pub fn from_json_str(text: &str) -> Result<Self> {
        let params: Self = serde_json::from_str(text).map_err(|e| GaitError::Parse {
            file: "<json>".into(),
            line: e.line(),
            column: e.column().to_string(),
            reason: e.to_string(),
        })?;
        params.validate()?;
        Ok(params)
    }

    /// Parse and validate TOML text.
    pub fn from_toml_str(text: &str) -> Result<Self> {
        let params: Self = toml::from_str(text).map_err(|e| {
            let (line, column) = e.span().map(|s| line_col(text, s.start)).unwrap_or((0, 0));
            GaitError::Parse {
                file: "<toml>".into(),
                line,
                column: column.to_string(),
                reason: e.message().to_string(),
            }
        })?;
        params.validate()?;
        Ok(params)
    }

    /// Load and validate a `.json` or `.toml` file (chosen by extension).
    pub fn load(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| GaitError::Io {
            path: path.display().to_string(),
            source,
        })?;
        let parsed = match path.extension().and_then(|e| e.to_str()) {
            Some("toml") => Self::from_toml_str(&text),
            _ => Self::from_json_str(&text),
        };
        parsed.map_err(|e| match e {
            GaitError::Parse {
                line,
                column,
                reason,
                ..
            } => GaitError::Parse {
                file: path.display().to_string(),
                line,
                column,
                reason,
            },
            other => other,
        })
    }

    /// Serialise as pretty JSON.
    pub fn to_json_string(&self) -> String {
        // Serialising plain f64 fields cannot fail.
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    /// Serialise as TOML.
    pub fn to_toml_string(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }

    /// Save as `.json` or `.toml` (chosen by extension).
    pub fn save(&self, path: impl AsRef<Path>) -> Result<()> {
        let path = path.as_ref();
        let text = match path.extension().and_then(|e| e.to_str()) {
            Some("toml") => self.to_toml_string(),
            _ => self.to_json_string(),
        };
        std::fs::write(path, text).map_err(|source| GaitError::Io {
            path: path.display().to_string(),
            source,
        })
    }
}

/// 1-based (line, column) of a byte offset.
pub(crate) fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

#[cfg(test)]
#[allow(clippy::field_reassign_with_default)] // tests change one field at a time
mod tests {
    use super::*;

    #[test]
    fn table_a1_is_valid_and_weighs_79_9_kg() {
        let p = Params::default();
        p.validate().unwrap();
        // Table A1 prints W = 79.9 kg; the segment masses sum to 79.94 (rounding of the table).
        assert!((p.total_mass() - 79.9).abs() < 0.05, "{}", p.total_mass());
        assert!((p.shank_length() - 0.435).abs() < 1e-12);
        assert!((p.thigh_length() - 0.400).abs() < 1e-12);
    }

    #[test]
    fn json_and_toml_round_trip() {
        let p = Params::default();
        assert_eq!(Params::from_json_str(&p.to_json_string()).unwrap(), p);
        assert_eq!(Params::from_toml_str(&p.to_toml_string()).unwrap(), p);
        assert!(p.to_json_string().contains("\"m_f\""));
    }

    #[test]
    fn errors_name_the_field() {
        let mut p = Params::default();
        p.shank_mass = -1.0;
        let msg = p.validate().unwrap_err().to_string();
        assert!(msg.contains("`m_s`") && msg.contains("> 0"), "{msg}");

        let mut p = Params::default();
        p.hat_inertia = f64::NAN;
        assert!(p.validate().unwrap_err().to_string().contains("`I_h`"));

        let mut p = Params::default();
        p.heel_to_foot_cg = 0.25;
        let msg = p.validate().unwrap_err().to_string();
        assert!(
            msg.contains("`C`") && msg.contains("foot triangle"),
            "{msg}"
        );

        let mut p = Params::default();
        p.alpha = 0.5;
        assert!(p.validate().unwrap_err().to_string().contains("`alpha`"));

        // A longer toe lever with C, γ made consistent: the toe would sink 8 cm.
        let mut p = Params::default();
        p.ankle_to_foot_cg = 0.2;
        let foot = crate::onyshko_winter::FootGeometry::new(&p);
        p.heel_to_foot_cg = foot.heel_to_cg();
        p.gamma = foot.cg_angle();
        let msg = p.validate().unwrap_err().to_string();
        assert!(
            msg.contains("`alpha`") && msg.contains("below the floor"),
            "{msg}"
        );

        let text = Params::default()
            .to_json_string()
            .replace("\"B\"", "\"Bx\"");
        let msg = Params::from_json_str(&text).unwrap_err().to_string();
        assert!(msg.contains("Bx"), "{msg}");

        let text = Params::default()
            .to_toml_string()
            .replace("m_h = 54.2", "m_h = \"heavy\"");
        let msg = Params::from_toml_str(&text).unwrap_err().to_string();
        assert!(
            msg.contains("<toml>:") && msg.contains("m_h") || msg.contains("invalid type"),
            "{msg}"
        );
    }

    #[test]
    fn set_by_symbol() {
        let mut p = Params::default();
        p.set("m_h", 60.0).unwrap();
        assert_eq!(p.hat_mass, 60.0);
        assert!(p
            .set("mass", 1.0)
            .unwrap_err()
            .to_string()
            .contains("`mass`"));
    }
}
