//! Sliding-friction laws for the sliding contacts, Hu et al. eqs. (1), (2), (12), (13):
//! F_x = k(ẋ) F_y, with ẋ the slip velocity of the contact point along the floor.
//!
//! [`FrictionLaw::ratio`] returns k(ẋ) **with its sign**: a law that opposes the slip returns
//! k < 0 for ẋ > 0 (heel sliding forward) and k > 0 for ẋ < 0 (toe sliding backward), so the
//! friction power F_x ẋ = k(ẋ) ẋ F_y is ≤ 0 whenever the floor pushes up (F_y ≥ 0).

use serde::{Deserialize, Serialize};

use crate::math::Real;
use crate::{GaitError, Result};

/// A friction law k(ẋ) = F_x / F_y. Implementations must not allocate in `ratio`.
pub trait FrictionLaw {
    /// The ratio F_x / F_y at slip velocity `slip_velocity` (m/s).
    fn ratio(&self, slip_velocity: Real) -> Real;
}

/// Constant ratio, eq. (1): k(ẋ) = k for every ẋ (rigid surfaces). The sign is the user's:
/// a toe sliding backward with the friction opposing it needs k > 0.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ConstantFriction {
    /// F_x / F_y.
    pub k: Real,
}

impl FrictionLaw for ConstantFriction {
    fn ratio(&self, _slip_velocity: Real) -> Real {
        self.k
    }
}

/// Smooth Coulomb-like law opposing the slip: k(ẋ) = −μ tanh(ẋ / v0).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TanhFriction {
    /// Sliding coefficient μ ≥ 0 (the limit of |k| at large slip).
    pub mu: Real,
    /// Velocity scale v0 > 0 (m/s) of the smooth transition through ẋ = 0.
    pub v0: Real,
}

impl TanhFriction {
    /// Validated constructor.
    pub fn new(mu: Real, v0: Real) -> Result<Self> {
        if !mu.is_finite() || mu < 0.0 {
            return Err(GaitError::invalid_parameter(
                "mu",
                format!("must be finite and ≥ 0, got {mu}"),
            ));
        }
        if !v0.is_finite() || v0 <= 0.0 {
            return Err(GaitError::invalid_parameter(
                "v0",
                format!("must be positive and finite, got {v0}"),
            ));
        }
        Ok(Self { mu, v0 })
    }
}

impl FrictionLaw for TanhFriction {
    fn ratio(&self, slip_velocity: Real) -> Real {
        -self.mu * (slip_velocity / self.v0).tanh()
    }
}

/// A user table k(ẋ), linearly interpolated, held constant beyond its ends (e.g. a law
/// fitted to measured (ẋ, F_x / F_y) pairs, as Hu et al. suggest).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "TableFrictionData")]
pub struct TableFriction {
    velocities: Vec<Real>,
    ratios: Vec<Real>,
}

/// Unvalidated serde form of [`TableFriction`].
#[derive(Deserialize)]
struct TableFrictionData {
    velocities: Vec<Real>,
    ratios: Vec<Real>,
}

impl TryFrom<TableFrictionData> for TableFriction {
    type Error = GaitError;
    fn try_from(d: TableFrictionData) -> Result<Self> {
        Self::new(d.velocities, d.ratios)
    }
}

impl TableFriction {
    /// Validated constructor: at least two points, equal lengths, finite values, strictly
    /// increasing velocities.
    pub fn new(velocities: Vec<Real>, ratios: Vec<Real>) -> Result<Self> {
        if velocities.len() < 2 || velocities.len() != ratios.len() {
            return Err(GaitError::invalid_argument(
                "velocities",
                format!(
                    "need ≥ 2 points and as many ratios ({} velocities, {} ratios)",
                    velocities.len(),
                    ratios.len()
                ),
            ));
        }
        if let Some(i) = velocities.windows(2).position(|w| {
            w[1].partial_cmp(&w[0]) != Some(core::cmp::Ordering::Greater)
                || !w[0].is_finite()
                || !w[1].is_finite()
        }) {
            return Err(GaitError::invalid_argument(
                format!("velocities[{}]", i + 1),
                "velocities must be finite and strictly increasing",
            ));
        }
        if let Some(i) = ratios.iter().position(|r| !r.is_finite()) {
            return Err(GaitError::invalid_argument(
                format!("ratios[{i}]"),
                "must be finite",
            ));
        }
        Ok(Self { velocities, ratios })
    }

    /// Parses and validates a table from JSON `{"velocities": [...], "ratios": [...]}`.
    pub fn from_json_str(text: &str) -> Result<Self> {
        serde_json::from_str(text).map_err(|e| GaitError::Parse {
            file: "<string>".into(),
            line: e.line(),
            column: e.column().to_string(),
            reason: e.to_string(),
        })
    }
}

impl FrictionLaw for TableFriction {
    fn ratio(&self, v: Real) -> Real {
        let (vs, ks) = (&self.velocities, &self.ratios);
        // The constructor guarantees ≥ 2 points; stay panic-free regardless.
        let (Some(&v_first), Some(&v_last), Some(&k_first), Some(&k_last)) =
            (vs.first(), vs.last(), ks.first(), ks.last())
        else {
            return 0.0;
        };
        if v <= v_first {
            return k_first;
        }
        if v >= v_last {
            return k_last;
        }
        // First index with vs[i] > v; 1 ≤ i ≤ n − 1 here.
        let i = vs.partition_point(|&x| x <= v).clamp(1, vs.len() - 1);
        let w = (v - vs[i - 1]) / (vs[i] - vs[i - 1]);
        ks[i - 1] + w * (ks[i] - ks[i - 1])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn laws_evaluate_as_documented() {
        assert_eq!(ConstantFriction { k: 0.3 }.ratio(-1.0), 0.3);
        let t = TanhFriction::new(0.5, 0.01).unwrap();
        assert!((t.ratio(-1.0) - 0.5).abs() < 1e-12);
        assert!(t.ratio(0.02) < 0.0);
        assert!(TanhFriction::new(0.5, 0.0).is_err());
        let tab = TableFriction::new(vec![-1.0, 0.0, 1.0], vec![0.6, 0.0, -0.6]).unwrap();
        assert_eq!(tab.ratio(-5.0), 0.6);
        assert!((tab.ratio(-0.25) - 0.15).abs() < 1e-15);
        assert!((tab.ratio(0.5) + 0.3).abs() < 1e-15);
        assert_eq!(tab.ratio(3.0), -0.6);
        let e = TableFriction::new(vec![0.0, 0.0], vec![1.0, 1.0]).unwrap_err();
        assert!(e.to_string().contains("velocities[1]"), "{e}");
        let j = TableFriction::from_json_str(r#"{"velocities":[0,1],"ratios":[0,-1]}"#).unwrap();
        assert_eq!(j.ratio(0.5), -0.5);
        let bad = TableFriction::from_json_str(r#"{"velocities":[1,0],"ratios":[0,-1]}"#);
        assert!(bad.is_err());
    }
}
