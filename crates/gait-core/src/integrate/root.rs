//! Bracketing root finder for event location: regula falsi with the Anderson–Björck
//! modification and a bisection safeguard.
//!
//! Anderson, N. & Björck, Å. (1973), "A new high order method of regula falsi type for
//! computing a root of an equation", *BIT* 13, 253–264. The Illinois method (Dowell &
//! Jarratt 1972, *BIT* 12, 503–508) halves the value at an end point that is kept twice in a
//! row; Anderson–Björck scales it by `m = 1 − g(x)/g(replaced)` instead (0.5 when `m ≤ 0`).
//!
//! Two safeguards make the bracket width, not just `|g|`, converge:
//! * each trial point stays `tol/2` inside the bracket (as the Illinois root finder of
//!   SUNDIALS/CVODE does), so every iteration shrinks the bracket by at least `tol/2`;
//! * when two iterations have not halved the bracket, the next point is the midpoint, so at
//!   most `3 log2(width / tol)` iterations are needed (about 10 in practice).
//!
//! ```text
//!  g(lo) · sign_lo > 0          g(hi) zero or of the other sign
//!  lo ●───────────x──────────● hi      x = lo − g(lo) (hi − lo) / (g(hi) − g(lo))
//! ```

use serde::{Deserialize, Serialize};

use crate::{GaitError, Result};

/// Options of [`find_root`] and of event location.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RootOptions {
    /// Width of the final bracket (s). The located time is within `t_tol` of a root of the
    /// interpolated event function. Raised to 4 ulps of `|t|` when smaller. Default `1e-12`.
    pub t_tol: f64,
    /// Iteration cap; reaching it is an error. Default 300 (the safeguard needs at most
    /// `3 log2(width / t_tol)`, i.e. ~120 for a 1 s bracket).
    pub max_iter: usize,
}

impl Default for RootOptions {
    fn default() -> Self {
        Self {
            t_tol: 1e-12,
            max_iter: 300,
        }
    }
}

impl RootOptions {
    /// Sets [`t_tol`](RootOptions::t_tol).
    #[must_use]
    pub fn t_tol(mut self, t_tol: f64) -> Self {
        self.t_tol = t_tol;
        self
    }

    /// Sets [`max_iter`](RootOptions::max_iter).
    #[must_use]
    pub fn max_iter(mut self, max_iter: usize) -> Self {
        self.max_iter = max_iter;
        self
    }

    /// Checks the options.
    ///
    /// # Errors
    /// `InvalidArgument` unless `t_tol` is positive and finite and `max_iter ≥ 1`.
    pub fn validate(&self) -> Result<()> {
        if !(self.t_tol.is_finite() && self.t_tol > 0.0) {
            return Err(GaitError::invalid_argument(
                "t_tol",
                format!("must be positive and finite, got {}", self.t_tol),
            ));
        }
        if self.max_iter == 0 {
            return Err(GaitError::invalid_argument(
                "max_iter",
                "must be at least 1",
            ));
        }
        Ok(())
    }
}

/// The final bracket `[lo, hi]`: `g(lo)` has the sign of the starting `g(lo)`, `g(hi)` is zero
/// or of the other sign, and `hi − lo ≤ tol` (`lo == hi` when `g` was exactly zero there).
/// For events, `hi` is the first point past the crossing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bracket {
    /// Last point before the crossing.
    pub lo: f64,
    /// `g(lo)`.
    pub g_lo: f64,
    /// First point at or after the crossing.
    pub hi: f64,
    /// `g(hi)`.
    pub g_hi: f64,
    /// Evaluations of `g` made.
    pub iterations: usize,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Side {
    Lo,
    Hi,
}

/// The Anderson–Björck factor for the kept end point when the new point `g_new` replaced a
/// point `g_old` on the same side.
fn anderson_bjorck(g_new: f64, g_old: f64) -> f64 {
    let m = 1.0 - g_new / g_old;
    if m > 0.0 && m.is_finite() {
        m
    } else {
        0.5
    }
}

/// Finds a root of `g` in `[lo, hi]`, given `g(lo) ≠ 0` and `g(hi)` zero or of the other sign,
/// shrinking the bracket to `opts.t_tol` (Anderson & Björck 1973).
///
/// ```
/// use gait_core::integrate::{find_root, RootOptions};
///
/// let g = |t: f64| Ok(t.cos());
/// let b = find_root(g, (1.0, 1.0_f64.cos()), (2.0, 2.0_f64.cos()), &RootOptions::default())?;
/// assert!(b.hi - b.lo <= 1e-12 && b.lo <= std::f64::consts::FRAC_PI_2 + 1e-16);
/// assert!(b.hi.cos() <= 0.0 && b.lo.cos() > 0.0);
/// # Ok::<(), gait_core::GaitError>(())
/// ```
///
/// # Errors
/// `InvalidArgument` for a bad bracket or options, a non-finite `g`, or no convergence within
/// `max_iter`; any error of `g`.
pub fn find_root<F>(
    mut g: F,
    (lo, g_lo): (f64, f64),
    (hi, g_hi): (f64, f64),
    opts: &RootOptions,
) -> Result<Bracket>
where
    F: FnMut(f64) -> Result<f64>,
{
    opts.validate()?;
    let sign_lo = g_lo.signum();
    let crosses = g_hi == 0.0 || g_hi.signum() != sign_lo;
    if !(lo < hi && g_lo != 0.0 && g_lo.is_finite() && g_hi.is_finite() && crosses) {
        return Err(GaitError::invalid_argument(
            "bracket",
            format!(
                "need lo < hi, g(lo) ≠ 0 and a sign change; got g({lo}) = {g_lo}, g({hi}) = {g_hi}"
            ),
        ));
    }
    let tol = opts.t_tol.max(4.0 * f64::EPSILON * lo.abs().max(hi.abs()));
    // End points; `ga`, `gb` are the values the secant uses (scaled by Anderson–Björck),
    // `ga_true`, `gb_true` the values of g.
    let (mut a, mut ga, mut b, mut gb) = (lo, g_lo, hi, g_hi);
    let (mut ga_true, mut gb_true) = (g_lo, g_hi);
    let mut last_replaced: Option<Side> = None;
    // Bracket widths one and two iterations ago, for the bisection safeguard.
    let mut width_1 = f64::INFINITY;
    let mut width_2 = f64::INFINITY;
    let mut iterations = 0;

    while b - a > tol {
        if iterations == opts.max_iter {
            return Err(GaitError::invalid_argument(
                "max_iter",
                format!("root finder did not converge in {iterations} iterations on [{a}, {b}]"),
            ));
        }
        iterations += 1;
        let width = b - a;
        let x = if width > 0.5 * width_2 {
            0.5 * (a + b)
        } else {
            a - ga * (b - a) / (gb - ga)
        };
        // Stay tol/2 inside, so the bracket shrinks by at least tol/2 (also catches NaN from 0/0).
        let x = if x.is_nan() {
            0.5 * (a + b)
        } else {
            x.clamp(a + 0.5 * tol, b - 0.5 * tol)
        };
        let gx = g(x)?;
        if !gx.is_finite() {
            return Err(GaitError::invalid_argument(
                "event function",
                format!("returned {gx} at t = {x}"),
            ));
        }
        if gx == 0.0 {
            return Ok(Bracket {
                lo: x,
                g_lo: gx,
                hi: x,
                g_hi: gx,
                iterations,
            });
        }
        if gx.signum() == sign_lo {
            if last_replaced == Some(Side::Lo) {
                gb *= anderson_bjorck(gx, ga);
            }
            a = x;
            ga = gx;
            ga_true = gx;
            last_replaced = Some(Side::Lo);
        } else {
            if last_replaced == Some(Side::Hi) {
                ga *= anderson_bjorck(gx, gb);
            }
            b = x;
            gb = gx;
            gb_true = gx;
            last_replaced = Some(Side::Hi);
        }
        width_2 = width_1;
        width_1 = width;
    }
    Ok(Bracket {
        lo: a,
        g_lo: ga_true,
        hi: b,
        g_hi: gb_true,
        iterations,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn solve(g: impl Fn(f64) -> f64, lo: f64, hi: f64, tol: f64) -> Bracket {
        let opts = RootOptions::default().t_tol(tol);
        find_root(|t| Ok(g(t)), (lo, g(lo)), (hi, g(hi)), &opts).expect("root")
    }

    /// The bracket ends on both sides of the exact root and is no wider than `t_tol`.
    #[test]
    fn brackets_known_roots_to_tolerance() {
        // (g, lo, hi, exact root)
        type Case = (fn(f64) -> f64, f64, f64, f64);
        let cases: [Case; 5] = [
            (|t| t.cos(), 0.0, 3.0, std::f64::consts::FRAC_PI_2),
            (|t| t * t * t - 2.0, 0.0, 2.0, 2.0_f64.cbrt()),
            // Strongly curved: plain regula falsi keeps one end for hundreds of steps.
            (|t| t.powi(9) - 1e-9, 0.0, 1.0, 0.1),
            // Falling crossing (g(lo) > 0).
            (|t| (-t).exp() - 0.5, 0.0, 5.0, 2.0_f64.ln()),
            // Flat: g = (t − 0.3)³.
            (|t| (t - 0.3).powi(3), 0.0, 1.0, 0.3),
        ];
        for (g, lo, hi, root) in cases {
            let b = solve(g, lo, hi, 1e-12);
            assert!(b.hi - b.lo <= 1e-12, "width {}", b.hi - b.lo);
            // Exact root inside the bracket, up to the rounding of the root itself (1 ulp).
            assert!(
                b.lo <= root + 1e-15 && root - 1e-15 <= b.hi,
                "{b:?} vs {root}"
            );
            assert!(b.iterations < 100, "{} iterations", b.iterations);
            assert!(b.g_lo == 0.0 || g(b.lo).signum() == g(lo).signum(), "{b:?}");
        }
    }

    /// Anderson–Björck is superlinear: cos on [1, 2] needs far fewer than bisection's 40.
    #[test]
    fn converges_fast_on_a_smooth_root() {
        let b = solve(f64::cos, 1.0, 2.0, 1e-12);
        assert!(b.iterations <= 12, "{} iterations", b.iterations);
    }

    #[test]
    fn zero_at_hi_and_exact_zero() {
        // g(hi) = 0 is accepted as the crossing side.
        let b = solve(|t| 1.0 - t, 0.0, 1.0, 1e-12);
        assert!(b.hi - b.lo <= 1e-12 && b.hi <= 1.0 && b.lo < 1.0);
        // Hitting an exact zero returns a degenerate bracket.
        let b = solve(|t| t - 0.5, 0.0, 1.0, 1e-12);
        assert!((b.lo - 0.5).abs() < 1e-12);
    }

    #[test]
    fn rejects_bad_brackets_and_options() {
        let g = |t: f64| Ok(t - 0.5);
        let o = RootOptions::default();
        assert!(find_root(g, (0.0, -0.5), (0.4, -0.1), &o).is_err()); // no sign change
        assert!(find_root(g, (1.0, 0.5), (0.0, -0.5), &o).is_err()); // lo > hi
        assert!(find_root(g, (0.5, 0.0), (1.0, 0.5), &o).is_err()); // g(lo) = 0
        assert!(find_root(g, (0.0, -0.5), (1.0, 0.5), &o.t_tol(0.0)).is_err());
        assert!(find_root(g, (0.0, -0.5), (1.0, 0.5), &o.max_iter(0)).is_err());
        let nan = |_t: f64| Ok(f64::NAN);
        assert!(find_root(nan, (0.0, -0.5), (1.0, 0.5), &o).is_err());
        // Too few iterations is an error, not a silently wide bracket.
        assert!(find_root(
            |t: f64| Ok(t.powi(9) - 1e-9),
            (0.0, -1e-9),
            (1.0, 1.0),
            &o.max_iter(3)
        )
        .is_err());
    }
}
