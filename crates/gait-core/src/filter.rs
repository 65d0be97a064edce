//! Smoothing and differentiation of sampled kinematics: the zero-lag fourth-order Butterworth
//! low-pass filter and central differences, as D. A. Winter, *Biomechanics and Motor Control
//! of Human Movement* (4th ed., Wiley 2009), does for gait data (the recursive second-order
//! Butterworth filter run once forward and once backward in time, with the cut-off corrected
//! for the two passes, p. 69; finite differences of the filtered data).
//!
//! # The second-order section
//!
//! The analogue prototype H(s) = Ω² / (s² + √2 Ω s + Ω²) mapped by the bilinear transform
//! s = (1 − z⁻¹)/(1 + z⁻¹), with the cut-off pre-warped to Ω = tan(π f_c / f_s) so the digital
//! filter has its corner exactly at f_c:
//!
//! ```text
//! y_n = a0 x_n + a1 x_{n−1} + a2 x_{n−2} + b1 y_{n−1} + b2 y_{n−2}
//! D = 1 + √2 Ω + Ω²,  a0 = a2 = Ω²/D,  a1 = 2 a0,  b1 = 2 (1 − Ω²)/D,  b2 = −(1 − √2 Ω + Ω²)/D
//! |H(e^{iω})|² = 1 / (1 + (tan(ω/2) / Ω)⁴)
//! ```
//!
//! (Winter's K1 = √2 ω_c, K2 = ω_c², K3 = 2a0/K2, b1 = −2a0 + K3, b2 = 1 − 2a0 − K3 are the
//! same numbers.)
//!
//! # Zero lag
//!
//! Running the section forward and then backward multiplies the response by its complex
//! conjugate: the phase cancels and the amplitude response is |H|² — a fourth-order roll-off.
//! Each pass lowers the −3 dB point, so (Winter) the pre-warped cut-off is divided by the
//! correction C = (2^{1/n} − 1)^{1/4} for n passes (C = 0.802 for n = 2):
//!
//! ```text
//! Ω = tan(π f_c / f_s) / C,     gain(f) = |H|² = 1 / (1 + (tan(π f / f_s) / Ω)⁴)
//! ```
//!
//! so gain(f_c) = 1/√2 exactly ([`Butterworth::gain`]).
//!
//! # Ends
//!
//! The signal is extended at both ends by reflection over [`Butterworth::pad_length`]
//! samples, and each pass starts from the steady state of its first input; the padding is cut
//! off afterwards. The reflection is odd (point) reflection about the local trend — the
//! least-squares quadratic q through the [`Butterworth::trend_window`] samples nearest the end:
//! x_{−k} = q(−k) − (x_k − q(k)). With a constant trend this is the plain odd reflection
//! x_{−k} = 2 x_0 − x_k; the quadratic keeps the end's curvature as well as its value and
//! slope, so the second derivative there is not pulled to zero (which plain odd reflection
//! does: its extension has zero curvature at the end). A quadratic passes unchanged and the
//! start-up transient stays in the padding.
//!
//! # Derivatives
//!
//! [`central_differences`]: ẋ_k = (x_{k+1} − x_{k−1}) / 2Δ and ẍ_k = (x_{k+1} − 2x_k +
//! x_{k−1}) / Δ² inside, the second-order one-sided formulas at the two end samples (all
//! O(Δ²)).

use crate::math::Real;
use crate::{GaitError, Result};

/// Winter's cut-off correction for a second-order Butterworth section run `passes` times,
/// C = (2^{1/n} − 1)^{1/4}.
pub fn cutoff_correction(passes: u32) -> Real {
    (Real::powf(2.0, 1.0 / Real::from(passes)) - 1.0).powf(0.25)
}

/// The zero-lag fourth-order Butterworth low-pass filter (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Butterworth {
    cutoff_hz: Real,
    sample_rate_hz: Real,
    omega: Real,
    a0: Real,
    b1: Real,
    b2: Real,
}

impl Butterworth {
    /// A filter with its −3 dB point (of the forward–backward pair) at `cutoff_hz`, for data
    /// sampled at `sample_rate_hz`.
    ///
    /// ```
    /// # use gait_core::filter::Butterworth;
    /// let f = Butterworth::new(6.0, 100.0)?;
    /// assert!((f.gain(6.0) - 0.5_f64.sqrt()).abs() < 1e-12);
    /// let x: Vec<f64> = (0..200).map(|k| (k as f64 * 0.01).sin()).collect();
    /// let y = f.filter(&x)?;
    /// assert!((y[100] - x[100]).abs() < 1e-3);
    /// # Ok::<(), gait_core::GaitError>(())
    /// ```
    ///
    /// # Errors
    /// [`GaitError::InvalidParameter`] unless `sample_rate_hz` > 0 and 0 < `cutoff_hz` <
    /// `sample_rate_hz` / 2 (the Nyquist frequency).
    pub fn new(cutoff_hz: Real, sample_rate_hz: Real) -> Result<Self> {
        if !(sample_rate_hz.is_finite() && sample_rate_hz > 0.0) {
            return Err(GaitError::invalid_parameter(
                "sample_rate_hz",
                format!("must be positive and finite, got {sample_rate_hz}"),
            ));
        }
        let warped = (std::f64::consts::PI * cutoff_hz / sample_rate_hz).tan();
        let omega = warped / cutoff_correction(2);
        if !(cutoff_hz.is_finite()
            && cutoff_hz > 0.0
            && cutoff_hz < 0.5 * sample_rate_hz
            && omega.is_finite())
        {
            return Err(GaitError::invalid_parameter(
                "cutoff_hz",
                format!(
                    "must lie in (0, {:.4}) Hz for data sampled at {sample_rate_hz} Hz, got {cutoff_hz}",
                    0.5 * sample_rate_hz
                ),
            ));
        }
        let d = 1.0 + std::f64::consts::SQRT_2 * omega + omega * omega;
        Ok(Self {
            cutoff_hz,
            sample_rate_hz,
            omega,
            a0: omega * omega / d,
            b1: 2.0 * (1.0 - omega * omega) / d,
            b2: -(1.0 - std::f64::consts::SQRT_2 * omega + omega * omega) / d,
        })
    }

    /// The cut-off (Hz).
    pub fn cutoff_hz(&self) -> Real {
        self.cutoff_hz
    }

    /// The sample rate (Hz).
    pub fn sample_rate_hz(&self) -> Real {
        self.sample_rate_hz
    }

    /// The amplitude response of the forward–backward pair at `f_hz`,
    /// 1 / (1 + (tan(π f / f_s) / Ω)⁴) (module docs); the phase response is zero.
    pub fn gain(&self, f_hz: Real) -> Real {
        let r = (std::f64::consts::PI * f_hz / self.sample_rate_hz).tan() / self.omega;
        1.0 / (1.0 + r.powi(4))
    }

    /// Samples of odd reflection added at each end: three periods of the cut-off, at most
    /// `n − 1` for an `n`-sample signal.
    pub fn pad_length(&self, n: usize) -> usize {
        // A positive, finite ratio (checked in `new`), rounded up.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let p = (3.0 * self.sample_rate_hz / self.cutoff_hz).ceil() as usize;
        p.min(n.saturating_sub(1))
    }

    /// Filters `x` forward and backward with reflected padding (module docs).
    ///
    /// # Errors
    /// [`GaitError::InvalidArgument`] for fewer than 2 samples or a non-finite sample.
    pub fn filter(&self, x: &[Real]) -> Result<Vec<Real>> {
        let n = x.len();
        if n < 2 {
            return Err(GaitError::invalid_argument(
                "x",
                format!("need at least 2 samples to filter, got {n}"),
            ));
        }
        if let Some(k) = x.iter().position(|v| !v.is_finite()) {
            return Err(GaitError::invalid_argument(
                "x",
                format!("sample {k} is not finite ({})", x[k]),
            ));
        }
        let p = self.pad_length(n);
        let w = self.trend_window(n);
        let head = QuadraticTrend::fit(x[..w].iter().copied());
        let tail = QuadraticTrend::fit(x[n - w..].iter().rev().copied());
        let mut y = Vec::with_capacity(n + 2 * p);
        // Sample −k (k = p … 1) mirrors sample k about the trend: trend(−k) − (x_k − trend(k)).
        y.extend((1..=p).rev().map(|k| head.reflect(k, x[k])));
        y.extend_from_slice(x);
        y.extend((1..=p).map(|k| tail.reflect(k, x[n - 1 - k])));
        self.pass(&mut y);
        y.reverse();
        self.pass(&mut y);
        y.reverse();
        Ok(y[p..p + n].to_vec())
    }

    /// Samples the end trends are fitted to: half a cut-off period, at least 3 (a quadratic),
    /// at most `n`. Shorter windows follow the end's curvature more closely (the fitted
    /// curvature is off by ≈ x‴ W / 2 over a window W) but average less noise.
    pub fn trend_window(&self, n: usize) -> usize {
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let w = (0.5 * self.sample_rate_hz / self.cutoff_hz).ceil() as usize;
        w.max(3).min(n)
    }

    /// One causal pass in place, starting from the steady state of the first sample (the
    /// section has unit gain at DC).
    fn pass(&self, x: &mut [Real]) {
        let Some(&first) = x.first() else { return };
        let (mut x1, mut x2, mut y1, mut y2) = (first, first, first, first);
        for v in x.iter_mut() {
            let x0 = *v;
            let y0 = self.a0 * (x0 + 2.0 * x1 + x2) + self.b1 * y1 + self.b2 * y2;
            (x2, x1, y2, y1) = (x1, x0, y1, y0);
            *v = y0;
        }
    }
}

/// The least-squares quadratic q(k) = c0 + c1 k + c2 k² through the first samples of an end
/// (k = 0 at the end sample, increasing inwards), for the padding.
#[derive(Clone, Copy, Debug)]
struct QuadraticTrend {
    c: [Real; 3],
}

impl QuadraticTrend {
    /// Fit to `samples` (k = 0, 1, …); fewer than 3 samples give the constant/line through
    /// them. Solved by the 3 × 3 normal equations (k ≤ a few hundred: well conditioned
    /// enough once scaled by the window length).
    fn fit(samples: impl Iterator<Item = Real> + Clone) -> Self {
        let m = samples.clone().count();
        if m < 3 {
            let first = samples.clone().next().unwrap_or(0.0);
            return Self {
                c: [first, 0.0, 0.0],
            };
        }
        // Scaled abscissa u = k / (m − 1) ∈ [0, 1].
        let scale = (m - 1) as Real;
        let mut a = crate::math::Matrix::<3, 3>::zeros();
        let mut b = crate::math::Vector::<3>::zeros();
        for (k, v) in samples.enumerate() {
            let u = k as Real / scale;
            let basis = [1.0, u, u * u];
            for i in 0..3 {
                b[i] += basis[i] * v;
                for j in 0..3 {
                    a[(i, j)] += basis[i] * basis[j];
                }
            }
        }
        let c = a
            .lu()
            .solve(&b)
            .unwrap_or_else(crate::math::Vector::<3>::zeros);
        Self {
            c: [c[0], c[1] / scale, c[2] / (scale * scale)],
        }
    }

    fn at(&self, k: Real) -> Real {
        self.c[0] + k * (self.c[1] + k * self.c[2])
    }

    /// The padding sample at −`k` mirroring the sample `x_k` at +`k` about the trend.
    fn reflect(&self, k: usize, x_k: Real) -> Real {
        let k = k as Real;
        self.at(-k) - (x_k - self.at(k))
    }
}

/// First and second derivatives of uniformly sampled `x` (step `dt`): central differences
/// inside, second-order one-sided at the ends (module docs).
///
/// ```
/// # use gait_core::filter::central_differences;
/// let x: Vec<f64> = (0..5).map(|k| (k as f64).powi(2)).collect(); // x = t², dt = 1
/// let (v, a) = central_differences(&x, 1.0)?;
/// assert_eq!(v, vec![0.0, 2.0, 4.0, 6.0, 8.0]);
/// assert_eq!(a, vec![2.0; 5]);
/// # Ok::<(), gait_core::GaitError>(())
/// ```
///
/// # Errors
/// [`GaitError::InvalidArgument`] for fewer than 4 samples or a non-positive `dt`.
pub fn central_differences(x: &[Real], dt: Real) -> Result<(Vec<Real>, Vec<Real>)> {
    let n = x.len();
    if n < 4 {
        return Err(GaitError::invalid_argument(
            "x",
            format!("need at least 4 samples to differentiate, got {n}"),
        ));
    }
    if !(dt.is_finite() && dt > 0.0) {
        return Err(GaitError::invalid_argument(
            "dt",
            format!("must be positive and finite, got {dt}"),
        ));
    }
    let mut v = vec![0.0; n];
    let mut a = vec![0.0; n];
    for k in 1..n - 1 {
        v[k] = (x[k + 1] - x[k - 1]) / (2.0 * dt);
        a[k] = (x[k + 1] - 2.0 * x[k] + x[k - 1]) / (dt * dt);
    }
    v[0] = (-3.0 * x[0] + 4.0 * x[1] - x[2]) / (2.0 * dt);
    v[n - 1] = (3.0 * x[n - 1] - 4.0 * x[n - 2] + x[n - 3]) / (2.0 * dt);
    a[0] = (2.0 * x[0] - 5.0 * x[1] + 4.0 * x[2] - x[3]) / (dt * dt);
    a[n - 1] = (2.0 * x[n - 1] - 5.0 * x[n - 2] + 4.0 * x[n - 3] - x[n - 4]) / (dt * dt);
    Ok((v, a))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// Least-squares amplitude and phase of `y ≈ A sin(2π f t + φ)` over samples `range`.
    fn fit(y: &[Real], f: Real, fs: Real, range: core::ops::Range<usize>) -> (Real, Real) {
        // Normal equations of y = s sin + c cos.
        let (mut ss, mut sc, mut cc, mut ys, mut yc) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for k in range {
            let w = 2.0 * PI * f * k as Real / fs;
            let (s, c) = w.sin_cos();
            ss += s * s;
            sc += s * c;
            cc += c * c;
            ys += y[k] * s;
            yc += y[k] * c;
        }
        let det = ss * cc - sc * sc;
        let a = (ys * cc - yc * sc) / det;
        let b = (yc * ss - ys * sc) / det;
        (a.hypot(b), b.atan2(a))
    }

    fn sine(f: Real, fs: Real, n: usize) -> Vec<Real> {
        (0..n)
            .map(|k| (2.0 * PI * f * k as Real / fs).sin())
            .collect()
    }

    /// Winter's correction C = 0.802 for two passes (printed to three digits).
    #[test]
    fn correction_is_winters() {
        assert!((cutoff_correction(2) - 0.802).abs() < 5e-4);
        assert_eq!(cutoff_correction(1), 1.0);
    }

    /// A sine at f_c / 4 passes with < 1 % amplitude error and no phase lag; one at 3 f_c is
    /// attenuated as gain(f) says (≈ 0.019 here); at f_c the gain is 1/√2. The fit uses the
    /// middle 80 % of 2000 samples, 200 samples (12 cut-off periods) from the ends, where the
    /// padding transient has decayed below rounding: the measured amplitudes agree with
    /// gain(f) to ≈ 2e-15 relative (bound 1e-9), the phase to ≈ 1e-16 rad (bound 1e-9 rad; a
    /// single pass would lag by ≈ 0.4 rad at f_c / 4).
    #[test]
    fn passes_low_frequencies_and_attenuates_high_ones_without_lag() {
        let (fc, fs, n) = (6.0, 100.0, 2000);
        let filt = Butterworth::new(fc, fs).unwrap();
        let inner = n / 10..n - n / 10;
        for (f, want_gain) in [
            (fc / 4.0, None),
            (fc, Some(0.5_f64.sqrt())),
            (3.0 * fc, None),
        ] {
            let y = filt.filter(&sine(f, fs, n)).unwrap();
            let (amp, phase) = fit(&y, f, fs, inner.clone());
            let g = filt.gain(f);
            if let Some(w) = want_gain {
                assert!((g - w).abs() < 1e-12, "{g}");
            }
            eprintln!(
                "f = {f:5.2} Hz: measured {amp:.6}, gain(f) {g:.6} (rel. diff {:.1e}), phase {phase:.1e} rad",
                (amp - g).abs() / g
            );
            assert!((amp - g).abs() <= 1e-9 * g, "f = {f}: {amp} vs {g}");
            assert!(phase.abs() < 1e-9, "f = {f}: phase {phase}");
            if f < fc {
                assert!((amp - 1.0).abs() < 0.01, "{amp}");
            }
        }
        // 4th-order roll-off: from 3 f_c to 6 f_c the gain falls by ≈ 2⁴ (tan-warped).
        let ratio = filt.gain(3.0 * fc) / filt.gain(6.0 * fc);
        assert!(ratio > 10.0, "{ratio}");
    }

    /// Reflection about the quadratic trend: a parabola passes unchanged, end samples
    /// included. What is left is the start-up transient of the first pass (started at rest,
    /// fed a ramp), decayed over the 3-period padding: measured ≈ 1e-9 on a signal changing
    /// by ≈ 1 over the padding; bound 1e-8.
    #[test]
    fn parabola_passes_unchanged() {
        let filt = Butterworth::new(5.0, 69.9).unwrap();
        let x: Vec<Real> = (0..50)
            .map(|k| 0.3 + 0.02 * k as Real - 4e-4 * (k as Real).powi(2))
            .collect();
        let y = filt.filter(&x).unwrap();
        let worst = x
            .iter()
            .zip(&y)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, Real::max);
        assert!(worst < 1e-8, "{worst}");
    }

    /// Central differences of sin t at Δ = 0.01: errors Δ²/6 (first) and Δ²/12 (second)
    /// inside, Δ²/3 and 11Δ²/12 at the ends, all × |derivative| ≤ 1.
    #[test]
    fn central_differences_are_second_order() {
        let dt = 0.01;
        let x: Vec<Real> = (0..100).map(|k| (k as Real * dt).sin()).collect();
        let (v, a) = central_differences(&x, dt).unwrap();
        for k in 0..100 {
            let t = k as Real * dt;
            assert!((v[k] - t.cos()).abs() < 0.5 * dt * dt, "{k}");
            assert!((a[k] + t.sin()).abs() < dt * dt, "{k}");
        }
        assert!(central_differences(&x[..3], dt).is_err());
        assert!(Butterworth::new(40.0, 69.9).is_err());
        assert!(Butterworth::new(0.0, 69.9).is_err());
    }
}
