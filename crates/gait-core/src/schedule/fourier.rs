//! One joint's truncated Fourier series.
//!
//! ```text
//! M(t) = a0 + Σ_{k=1..K} ( a_k cos(2πkt/T) + b_k sin(2πkt/T) )      (N·m), T = period (s)
//! ```

use serde::{Deserialize, Serialize};

use crate::error::{GaitError, Result};

/// Coefficients of one joint's series (all N·m); `a[k-1]`, `b[k-1]` multiply harmonic `k`.
///
/// `a` and `b` must have the same length `K` (pad with zeros); `K = 0` is a constant `a0`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct FourierJoint {
    /// Mean value (N·m).
    #[serde(default)]
    pub a0: f64,
    /// Cosine coefficients a_1…a_K (N·m).
    #[serde(default)]
    pub a: Vec<f64>,
    /// Sine coefficients b_1…b_K (N·m).
    #[serde(default)]
    pub b: Vec<f64>,
}

impl FourierJoint {
    /// A constant `a0` (N·m), no harmonics.
    pub fn constant(a0: f64) -> Self {
        Self {
            a0,
            ..Self::default()
        }
    }

    /// Checks finite coefficients and `a.len() == b.len()`; `name` prefixes the error.
    pub(crate) fn validate(&self, name: &str) -> Result<()> {
        if self.a.len() != self.b.len() {
            return Err(GaitError::invalid_argument(
                name,
                format!(
                    "`a` has {} cosine terms but `b` has {} sine terms; pad with zeros",
                    self.a.len(),
                    self.b.len()
                ),
            ));
        }
        let all = std::iter::once(&self.a0).chain(&self.a).chain(&self.b);
        if let Some(v) = all.into_iter().find(|v| !v.is_finite()) {
            return Err(GaitError::invalid_argument(
                name,
                format!("coefficient {v} is not finite"),
            ));
        }
        Ok(())
    }

    /// The series at phase angle `theta = 2πt/T` (rad), by the angle-addition recurrence
    /// `cos((k+1)θ) = cos kθ cos θ − sin kθ sin θ`, `sin((k+1)θ) = sin kθ cos θ + cos kθ sin θ`:
    /// one `sin_cos` per call, no allocation. The rounding error grows like `K·ε`.
    #[inline]
    pub(crate) fn eval(&self, cos1: f64, sin1: f64) -> f64 {
        let mut sum = self.a0;
        let (mut ck, mut sk) = (cos1, sin1);
        for (ak, bk) in self.a.iter().zip(&self.b) {
            sum += ak * ck + bk * sk;
            let next_c = ck * cos1 - sk * sin1;
            sk = sk * cos1 + ck * sin1;
            ck = next_c;
        }
        sum
    }
}

/// `(cos θ, sin θ)` with `θ = 2π (t mod T) / T`; the reduction mod T keeps θ in [0, 2π)
/// so large `t` loses no accuracy.
#[inline]
pub(crate) fn fundamental(t: f64, period: f64) -> (f64, f64) {
    let theta = std::f64::consts::TAU * t.rem_euclid(period) / period;
    let (s, c) = theta.sin_cos();
    (c, s)
}
