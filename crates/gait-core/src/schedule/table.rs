//! Tabulated moment histories: knots `x_0 < x_1 < … < x_{n−1}` (s or % of a step) and the six
//! moments at each, interpolated linearly or by a natural cubic spline.
//!
//! Every interval `[x_i, x_{i+1}]` stores its cubic `s(x) = c0 + c1 dx + c2 dx² + c3 dx³`
//! (`dx = x − x_i`, N·m), so evaluation is a binary search plus Horner's rule, whichever the
//! interpolation. For the natural spline (Burden & Faires, *Numerical Analysis*, §3.5), with
//! `h_i = x_{i+1} − x_i` and second derivatives `σ_i` (σ_0 = σ_{n−1} = 0):
//!
//! ```text
//! h_{i−1} σ_{i−1} + 2 (h_{i−1} + h_i) σ_i + h_i σ_{i+1}
//!     = 6 [ (y_{i+1} − y_i)/h_i − (y_i − y_{i−1})/h_{i−1} ],   i = 1 … n−2   (tridiagonal)
//! c0 = y_i,  c1 = (y_{i+1} − y_i)/h_i − h_i (2σ_i + σ_{i+1})/6,  c2 = σ_i/2,  c3 = (σ_{i+1} − σ_i)/(6 h_i)
//! ```
//!
//! The σ are solved once, at construction (Thomas algorithm; the system is strictly
//! diagonally dominant).

use serde::{Deserialize, Serialize};

use crate::error::{GaitError, Result};
use crate::onyshko_winter::{Moments, N_MOMENTS};

/// How a [`MomentTable`] interpolates between its rows.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Interpolation {
    /// Piecewise linear (C⁰). Needs ≥ 2 rows.
    #[default]
    Linear,
    /// Natural cubic spline (C², zero second derivative at both ends). Needs ≥ 4 rows.
    #[serde(alias = "cubic")]
    CubicSpline,
}

impl Interpolation {
    /// The fewest rows a table needs with this interpolation (2 linear, 4 cubic).
    pub fn min_rows(self) -> usize {
        match self {
            Interpolation::Linear => 2,
            Interpolation::CubicSpline => 4,
        }
    }

    fn name(self) -> &'static str {
        match self {
            Interpolation::Linear => "linear",
            Interpolation::CubicSpline => "cubic spline",
        }
    }
}

/// The unit of a [`MomentTable`]'s time column.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TimeBase {
    /// Knots are times in seconds; looked up at `t` itself.
    Seconds,
    /// Knots are percent of a nominal step of `step_time` seconds; looked up at
    /// `100 · t / step_time`.
    Percent {
        /// Nominal step duration (s), > 0.
        step_time: f64,
    },
}

impl TimeBase {
    /// The table coordinate (s or %) of time `t` (s).
    #[inline]
    pub fn to_table(self, t: f64) -> f64 {
        match self {
            TimeBase::Seconds => t,
            TimeBase::Percent { step_time } => 100.0 * t / step_time,
        }
    }

    /// The time (s) of table coordinate `x` (s or %).
    pub fn to_seconds(self, x: f64) -> f64 {
        match self {
            TimeBase::Seconds => x,
            TimeBase::Percent { step_time } => x * step_time / 100.0,
        }
    }

    fn validate(self) -> Result<()> {
        match self {
            TimeBase::Percent { step_time } if !(step_time.is_finite() && step_time > 0.0) => {
                Err(GaitError::invalid_argument(
                    "step_time",
                    format!("nominal step duration must be finite and > 0 s, got {step_time}"),
                ))
            }
            _ => Ok(()),
        }
    }
}

/// Interval polynomial coefficients by power: `piece[k][j]` is `c_k` of joint `j`, so that
/// Horner's rule runs over the six joints as vector lanes.
type Piece = [[f64; N_MOMENTS]; 4];

/// `Σ_k c_k dx^k` for each joint, by Horner's rule: the one evaluation of a piece, shared
/// by [`MomentTable::at_knot_coordinate`] and [`TablePiece::at`] so that they agree bitwise.
#[inline(always)]
fn cubic(piece: &Piece, dx: f64) -> Moments {
    let [c0, c1, c2, c3] = piece;
    let value: [f64; N_MOMENTS] =
        std::array::from_fn(|j| c0[j] + dx * (c1[j] + dx * (c2[j] + dx * c3[j])));
    Moments::from(value)
}

/// One interval of a [`MomentTable`] ([`MomentTable::piece_at`]): while the table
/// coordinate of `t − shift` stays in `[lo, hi)`, [`Self::at`] gives bitwise what the table
/// gives, without the look-up of the interval (a simulation asks at every evaluation, and
/// stays in one interval for many steps: RK4 at h = 1e-4 on the shipped 2 ms tables, 20).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TablePiece {
    time_base: TimeBase,
    /// Subtracted from `t` before the conversion to the table coordinate (s): the phase's
    /// start for a phase-relative table, else 0.
    shift: f64,
    /// Lowest coordinate of the piece (s or %): `x_i`, or the float after `x_0` for the
    /// first interval, whose left end is the held first row.
    lo: f64,
    /// `x_{i+1}` (s or %), excluded: the next interval (or the held last row) starts there.
    hi: f64,
    /// `x_i`, the origin of the cubic (s or %).
    origin: f64,
    piece: Piece,
}

impl TablePiece {
    /// Moments (N·m) at time `t` (s), or `None` if `t` is outside the piece: the table's
    /// own evaluation of the piece, so bitwise [`MomentTable::at_time`]'s.
    #[inline]
    pub fn at(&self, t: f64) -> Option<Moments> {
        let x = self.time_base.to_table(t - self.shift);
        if !(x >= self.lo && x < self.hi) {
            return None;
        }
        Some(cubic(&self.piece, x - self.origin))
    }
}

/// A tabulated moment history. Outside `[x_0, x_{n−1}]` it **holds the end values** (the first
/// row before the table, the last row after it): no extrapolation.
///
/// Built by [`MomentTable::new`], [`MomentTable::from_csv_path`],
/// [`MomentTable::from_csv_reader`] or deserialization (which validates), so a table is always
/// valid: ≥ `interpolation.min_rows()` rows, finite values, strictly increasing knots.
///
/// ```
/// use gait_core::schedule::{Interpolation, MomentTable, TimeBase};
/// let t = MomentTable::new(
///     TimeBase::Seconds,
///     Interpolation::Linear,
///     vec![0.0, 1.0],
///     vec![[0.0; 6], [10.0, 0.0, 0.0, 0.0, 0.0, -10.0]],
/// )?;
/// assert_eq!(t.at_time(0.25)[0], 2.5);
/// assert_eq!(t.at_time(7.0)[5], -10.0); // held after the end
/// # Ok::<(), gait_core::GaitError>(())
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "MomentTableData", into = "MomentTableData")]
pub struct MomentTable {
    time_base: TimeBase,
    interpolation: Interpolation,
    /// Knots (s or %), strictly increasing.
    x: Vec<f64>,
    /// Moments at the knots (N·m).
    y: Vec<[f64; N_MOMENTS]>,
    /// One cubic per interval, `x.len() − 1` of them.
    pieces: Vec<Piece>,
    /// Where to start looking for the interval of a coordinate ([`MomentTable::interval`]).
    buckets: Buckets,
}

/// An even grid over the knots' range, `2 × (intervals)` buckets, each holding the interval
/// that contains its left edge: the interval of `x` is then found from one multiplication
/// and a step or two, instead of a binary search (≈ 9 halvings on a shipped table, at every
/// evaluation of a simulation).
#[derive(Clone, Debug, PartialEq)]
struct Buckets {
    /// Buckets per unit of the knot coordinate.
    per_unit: f64,
    /// Interval at each bucket's left edge.
    first: Vec<u32>,
}

impl Buckets {
    fn new(x: &[f64]) -> Self {
        let (Some(&x_first), Some(&x_last)) = (x.first(), x.last()) else {
            return Self {
                per_unit: 0.0,
                first: vec![0],
            };
        };
        let n = 2 * x.len().saturating_sub(1).max(1);
        let per_unit = n as f64 / (x_last - x_first);
        let first = (0..n)
            .map(|k| {
                let edge = x_first + k as f64 / per_unit;
                x.partition_point(|&v| v <= edge).saturating_sub(1) as u32
            })
            .collect();
        Self { per_unit, first }
    }
}

/// The serialized form of a [`MomentTable`] (the spline coefficients are recomputed).
#[derive(Clone, Debug, Serialize, Deserialize)]
struct MomentTableData {
    time_base: TimeBase,
    #[serde(default)]
    interpolation: Interpolation,
    /// Knots, s or % per `time_base`.
    time: Vec<f64>,
    /// Rows `[M_ra, M_rk, M_rh, M_lh, M_lk, M_la]` (N·m).
    moments: Vec<[f64; N_MOMENTS]>,
}

impl TryFrom<MomentTableData> for MomentTable {
    type Error = GaitError;
    fn try_from(d: MomentTableData) -> Result<Self> {
        MomentTable::new(d.time_base, d.interpolation, d.time, d.moments)
    }
}

impl From<MomentTable> for MomentTableData {
    fn from(t: MomentTable) -> Self {
        Self {
            time_base: t.time_base,
            interpolation: t.interpolation,
            time: t.x,
            moments: t.y,
        }
    }
}

impl MomentTable {
    /// A table from knots `time` (s or %, per `time_base`) and rows of moments
    /// `[M_ra, M_rk, M_rh, M_lh, M_lk, M_la]` (N·m).
    ///
    /// Errors ([`GaitError::InvalidArgument`]): different lengths, fewer than
    /// `interpolation.min_rows()` rows, a non-finite value, knots not strictly increasing, a
    /// bad `step_time`.
    pub fn new(
        time_base: TimeBase,
        interpolation: Interpolation,
        time: Vec<f64>,
        moments: Vec<[f64; N_MOMENTS]>,
    ) -> Result<Self> {
        time_base.validate()?;
        if time.len() != moments.len() {
            return Err(GaitError::invalid_argument(
                "moments",
                format!("{} rows but {} times", moments.len(), time.len()),
            ));
        }
        if time.len() < interpolation.min_rows() {
            return Err(GaitError::invalid_argument(
                "time",
                format!(
                    "{} rows; {} interpolation needs at least {}",
                    time.len(),
                    interpolation.name(),
                    interpolation.min_rows()
                ),
            ));
        }
        for (i, (t, row)) in time.iter().zip(&moments).enumerate() {
            if !t.is_finite() {
                return Err(GaitError::invalid_argument(
                    "time",
                    format!("row {i}: {t} is not finite"),
                ));
            }
            if let Some(v) = row.iter().find(|v| !v.is_finite()) {
                return Err(GaitError::invalid_argument(
                    "moments",
                    format!("row {i}: {v} is not finite"),
                ));
            }
        }
        if let Some(i) = time.windows(2).position(|w| w[1] <= w[0]) {
            return Err(GaitError::invalid_argument(
                "time",
                format!(
                    "row {}: {} does not exceed the previous time {}; times must strictly increase",
                    i + 1,
                    time[i + 1],
                    time[i]
                ),
            ));
        }
        let pieces = match interpolation {
            Interpolation::Linear => linear_pieces(&time, &moments),
            Interpolation::CubicSpline => spline_pieces(&time, &moments),
        };
        Ok(Self {
            time_base,
            interpolation,
            buckets: Buckets::new(&time),
            x: time,
            y: moments,
            pieces,
        })
    }

    /// The time base (seconds, or percent of `step_time`).
    pub fn time_base(&self) -> TimeBase {
        self.time_base
    }

    /// The interpolation.
    pub fn interpolation(&self) -> Interpolation {
        self.interpolation
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// Always false (a table has at least 2 rows); for clippy's `len_without_is_empty`.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// The knots, in table units (s or %).
    pub fn knots(&self) -> &[f64] {
        &self.x
    }

    /// The tabulated moments (N·m), one row per knot.
    pub fn rows(&self) -> &[[f64; N_MOMENTS]] {
        &self.y
    }

    /// First and last knot converted to seconds.
    pub fn time_range(&self) -> (f64, f64) {
        let first = self.x.first().copied().unwrap_or(0.0);
        let last = self.x.last().copied().unwrap_or(0.0);
        (
            self.time_base.to_seconds(first),
            self.time_base.to_seconds(last),
        )
    }

    /// Moments (N·m) at time `t` (s). Holds the first/last row outside the table; `NaN` in
    /// gives `NaN` out. No allocation, no panic.
    #[inline]
    pub fn at_time(&self, t: f64) -> Moments {
        self.at_knot_coordinate(self.time_base.to_table(t))
    }

    /// The first knot after time `t` (s), as a time (s); `∞` after the last knot. Between
    /// knots the table is one polynomial; at a knot its highest derivative jumps (the third
    /// for cubic, the first for linear), which an adaptive integrator should not step across.
    ///
    /// Knots that round to within a few ulps of `t` count as passed, so that the time an
    /// integrator stopped at is never returned again.
    pub fn next_knot_time(&self, t: f64) -> f64 {
        let x = self.time_base.to_table(t);
        let after = self.x.partition_point(|&k| k <= x);
        let passed = t + 4.0 * f64::EPSILON * t.abs().max(1.0);
        self.x[after..]
            .iter()
            .map(|&k| self.time_base.to_seconds(k))
            .find(|&tk| tk > passed)
            .unwrap_or(f64::INFINITY)
    }

    /// Moments (N·m) at table coordinate `x` (s or %), holding the end rows outside.
    pub fn at_knot_coordinate(&self, x: f64) -> Moments {
        let (Some(&x_first), Some(&x_last)) = (self.x.first(), self.x.last()) else {
            return Moments::zeros();
        };
        if x <= x_first {
            return self.row(0);
        }
        if x >= x_last {
            return self.row(self.x.len() - 1);
        }
        // x_first < x < x_last (or NaN, which lands in interval 0 and propagates).
        let i = self.interval(x, x_first);
        let (Some(piece), Some(&xi)) = (self.pieces.get(i), self.x.get(i)) else {
            return Moments::zeros();
        };
        cubic(piece, x - xi)
    }

    /// The interval's cubic that [`Self::at_time`] evaluates at `t − shift`, to evaluate at
    /// nearby times without finding the interval again ([`TablePiece::at`]); `None` unless
    /// the coordinate is strictly inside the table (the held end rows are not pieces).
    pub fn piece_at(&self, t: f64, shift: f64) -> Option<TablePiece> {
        let x = self.time_base.to_table(t - shift);
        let (&x_first, &x_last) = (self.x.first()?, self.x.last()?);
        if !(x > x_first && x < x_last) {
            return None;
        }
        let i = self.interval(x, x_first);
        let (&origin, &hi) = (self.x.get(i)?, self.x.get(i + 1)?);
        Some(TablePiece {
            time_base: self.time_base,
            shift,
            // The first interval's left end is the held first row, not the cubic.
            lo: if i == 0 { x_first.next_up() } else { origin },
            hi,
            origin,
            piece: *self.pieces.get(i)?,
        })
    }

    /// The interval `i` with `x[i] ≤ x < x[i+1]` for `x_first < x < x_last` (0 for NaN).
    ///
    /// A simulation asks at every evaluation, so this is a hot path: start at the interval
    /// of `x`'s bucket and step forward (a bucket is half the mean interval wide, so once or
    /// not at all on an evenly sampled table like the shipped ones); after eight steps, or
    /// if rounding put the bucket's edge past `x`, fall back to the binary search. The same
    /// interval as the binary search in every case (tested).
    #[inline]
    pub(crate) fn interval(&self, x: f64, x_first: f64) -> usize {
        let last = self.pieces.len().saturating_sub(1);
        // `as usize` saturates (NaN → 0).
        let k =
            (((x - x_first) * self.buckets.per_unit) as usize).min(self.buckets.first.len() - 1);
        let mut i = self
            .buckets
            .first
            .get(k)
            .map_or(0, |&i| i as usize)
            .min(last);
        if self.x.get(i).is_some_and(|&lo| lo <= x) {
            for _ in 0..8 {
                match self.x.get(i + 1) {
                    Some(&hi) if x >= hi && i < last => i += 1,
                    _ => return i,
                }
            }
        }
        self.x
            .partition_point(|&k| k <= x)
            .saturating_sub(1)
            .min(last)
    }

    fn row(&self, i: usize) -> Moments {
        self.y
            .get(i)
            .map_or_else(Moments::zeros, |r| Moments::from(*r))
    }

    /// Interval `i`'s polynomial coefficients (tests check C² continuity with them).
    #[cfg(test)]
    pub(crate) fn pieces(&self) -> &[Piece] {
        &self.pieces
    }
}

fn linear_pieces(x: &[f64], y: &[[f64; N_MOMENTS]]) -> Vec<Piece> {
    x.windows(2)
        .zip(y.windows(2))
        .map(|(xw, yw)| {
            let h = xw[1] - xw[0];
            [
                yw[0],
                std::array::from_fn(|j| (yw[1][j] - yw[0][j]) / h),
                [0.0; N_MOMENTS],
                [0.0; N_MOMENTS],
            ]
        })
        .collect()
}

/// Natural-spline second derivatives σ of one joint (module docs), by the Thomas algorithm.
fn natural_second_derivatives(x: &[f64], y: &[f64]) -> Vec<f64> {
    let n = x.len();
    let mut sigma = vec![0.0; n];
    if n < 3 {
        return sigma;
    }
    // Unknowns σ_1 … σ_{n−2}; c' and d' of the forward sweep.
    let mut c_prime = vec![0.0; n];
    let mut d_prime = vec![0.0; n];
    for i in 1..n - 1 {
        let h_prev = x[i] - x[i - 1];
        let h = x[i + 1] - x[i];
        let sub = h_prev;
        let diag = 2.0 * (h_prev + h);
        let sup = h;
        let rhs = 6.0 * ((y[i + 1] - y[i]) / h - (y[i] - y[i - 1]) / h_prev);
        let denom = diag - sub * c_prime[i - 1];
        c_prime[i] = sup / denom;
        d_prime[i] = (rhs - sub * d_prime[i - 1]) / denom;
    }
    // σ_{n−1} = 0; back substitution.
    for i in (1..n - 1).rev() {
        sigma[i] = d_prime[i] - c_prime[i] * sigma[i + 1];
    }
    sigma
}

fn spline_pieces(x: &[f64], y: &[[f64; N_MOMENTS]]) -> Vec<Piece> {
    let mut pieces = vec![[[0.0; N_MOMENTS]; 4]; x.len() - 1];
    for j in 0..N_MOMENTS {
        let yj: Vec<f64> = y.iter().map(|r| r[j]).collect();
        let sigma = natural_second_derivatives(x, &yj);
        for (i, piece) in pieces.iter_mut().enumerate() {
            let h = x[i + 1] - x[i];
            let coefficients = [
                yj[i],
                (yj[i + 1] - yj[i]) / h - h * (2.0 * sigma[i] + sigma[i + 1]) / 6.0,
                sigma[i] / 2.0,
                (sigma[i + 1] - sigma[i]) / (6.0 * h),
            ];
            for (by_power, c) in piece.iter_mut().zip(coefficients) {
                by_power[j] = c;
            }
        }
    }
    pieces
}
