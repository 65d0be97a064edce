//! A time table of the eight moments τ (dim 8) with piecewise-cubic (Catmull–Rom / cubic
//! Hermite) interpolation, C¹ in time: the input Hu et al. feed forward after inverse
//! dynamics (Sect. V).
//!
//! ```text
//! τ(t) = h00(s) τ_k + h10(s) Δ m_k + h01(s) τ_{k+1} + h11(s) Δ m_{k+1},  s = (t − t_k)/Δ
//! m_k = (τ_{k+1} − τ_{k−1}) / (t_{k+1} − t_{k−1})   (one-sided at the ends)
//! ```
//!
//! Interpolation error O(Δ³) for smooth τ. Outside the table τ is held at the end values.

use crate::hu::raw::Torques;
use crate::math::Real;
use crate::{GaitError, Result};

/// Moments sampled at increasing times.
#[derive(Clone, Debug, PartialEq)]
pub struct TorqueTable {
    times: Vec<Real>,
    values: Vec<Torques>,
    slopes: Vec<Torques>,
}

impl TorqueTable {
    /// Builds the table; times must be finite and strictly increasing, at least two rows.
    ///
    /// ```
    /// # use gait_core::hu::torque_table::TorqueTable;
    /// # use gait_core::hu::raw::Torques;
    /// let t: Vec<f64> = (0..11).map(|k| 0.1 * k as f64).collect();
    /// let v: Vec<Torques> = t.iter().map(|&t| Torques::repeat(t * t)).collect();
    /// let table = TorqueTable::new(t, v)?;
    /// assert!((table.at(0.55)[3] - 0.3025).abs() < 1e-12);
    /// # Ok::<(), gait_core::GaitError>(())
    /// ```
    ///
    /// # Errors
    /// `InvalidArgument` for fewer than two rows, mismatched lengths or bad times.
    pub fn new(times: Vec<Real>, values: Vec<Torques>) -> Result<Self> {
        let n = times.len();
        if n < 2 || values.len() != n {
            return Err(GaitError::invalid_argument(
                "times",
                format!(
                    "need ≥ 2 rows and as many values ({n} times, {} values)",
                    values.len()
                ),
            ));
        }
        if let Some(i) = times.windows(2).position(|w| {
            w[1].partial_cmp(&w[0]) != Some(core::cmp::Ordering::Greater)
                || !w[0].is_finite()
                || !w[1].is_finite()
        }) {
            return Err(GaitError::invalid_argument(
                format!("times[{}]", i + 1),
                "times must be finite and strictly increasing",
            ));
        }
        let slopes = (0..n)
            .map(|k| {
                let (a, b) = match k {
                    0 => (0, 1),
                    k if k == n - 1 => (n - 2, n - 1),
                    k => (k - 1, k + 1),
                };
                (values[b] - values[a]) / (times[b] - times[a])
            })
            .collect();
        Ok(Self {
            times,
            values,
            slopes,
        })
    }

    /// τ(t) (module docs). No allocation.
    pub fn at(&self, t: Real) -> Torques {
        let n = self.times.len();
        if t <= self.times[0] {
            return self.values[0];
        }
        if t >= self.times[n - 1] {
            return self.values[n - 1];
        }
        let k = (self.times.partition_point(|&x| x <= t) - 1).min(n - 2);
        let dt = self.times[k + 1] - self.times[k];
        let s = (t - self.times[k]) / dt;
        let (s2, s3) = (s * s, s * s * s);
        let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
        let h10 = s3 - 2.0 * s2 + s;
        let h01 = -2.0 * s3 + 3.0 * s2;
        let h11 = s3 - s2;
        self.values[k] * h00
            + self.slopes[k] * (h10 * dt)
            + self.values[k + 1] * h01
            + self.slopes[k + 1] * (h11 * dt)
    }

    /// The first and last sample times (s).
    pub fn time_range(&self) -> (Real, Real) {
        (self.times[0], self.times[self.times.len() - 1])
    }
}
