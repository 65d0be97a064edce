//! Butcher tableaux of explicit Runge–Kutta methods and the stage kernel they share.
//!
//! ```text
//!  c1 |                          stage i:  Y_i = y + h Σ_{j<i} a_ij k_j
//!  c2 | a21                                k_i = f(t + c_i h, Y_i)
//!  c3 | a31 a32                 solution:  y_new = y + h Σ_i b_i k_i
//!  …  | …        ⋱
//! ----+----------------
//!     | b1  b2  …  bs
//! ```
//!
//! Hairer, Nørsett & Wanner, *Solving Ordinary Differential Equations I* (2nd ed., 1993),
//! §II.1, eq. (1.8).

use super::OdeSystem;
use crate::math::Vector;
use crate::Result;

/// The Butcher tableau `(A, b, c)` of an explicit Runge–Kutta method with `S` stages.
/// `a[i][j]` is zero for `j ≥ i`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExplicitTableau<const S: usize> {
    /// Stage coefficients `a_ij` (strictly lower triangular).
    pub a: [[f64; S]; S],
    /// Weights `b_i` of the propagated solution.
    pub b: [f64; S],
    /// Nodes `c_i = Σ_j a_ij`.
    pub c: [f64; S],
}

impl<const S: usize> ExplicitTableau<S> {
    /// Stage `i ≥ 1`: `k[i] = f(t + c_i h, y + h Σ_{j<i} a_ij k_j)`, given `k[0..i]`.
    #[inline]
    pub(crate) fn eval_stage<Sys: OdeSystem<N> + ?Sized, const N: usize>(
        &self,
        i: usize,
        sys: &mut Sys,
        t: f64,
        y: &Vector<N>,
        h: f64,
        k: &mut [Vector<N>; S],
    ) -> Result<()> {
        // a_ij = 0 for j ≥ i: only the stages already known.
        let y_i = weighted_sum(y, h, &self.a[i][..i], &k[..i]);
        sys.rhs(t + self.c[i] * h, &y_i, &mut k[i])
    }
}

/// `y + h Σ_j w_j k_j`, skipping zero weights.
#[inline]
pub(crate) fn weighted_sum<const N: usize>(
    y: &Vector<N>,
    h: f64,
    w: &[f64],
    k: &[Vector<N>],
) -> Vector<N> {
    let mut out = *y;
    for (w_j, k_j) in w.iter().zip(k) {
        if *w_j != 0.0 {
            out.axpy(h * w_j, k_j, 1.0);
        }
    }
    out
}

#[cfg(test)]
pub(crate) mod order_conditions {
    //! The order conditions of Hairer–Nørsett–Wanner §II.2, Table 2.2, for trees up to order 5.

    /// `A v`.
    fn mul<const S: usize>(a: &[[f64; S]; S], v: &[f64; S]) -> [f64; S] {
        let mut out = [0.0; S];
        for (o, row) in out.iter_mut().zip(a) {
            *o = row.iter().zip(v).map(|(x, y)| x * y).sum();
        }
        out
    }

    /// Element-wise product.
    fn had<const S: usize>(u: &[f64; S], v: &[f64; S]) -> [f64; S] {
        let mut out = [0.0; S];
        for i in 0..S {
            out[i] = u[i] * v[i];
        }
        out
    }

    fn dot<const S: usize>(u: &[f64; S], v: &[f64; S]) -> f64 {
        u.iter().zip(v).map(|(x, y)| x * y).sum()
    }

    /// Largest defect `|Φ(τ) − 1/γ(τ)|` over all trees of order ≤ `p` (p ≤ 5).
    pub(crate) fn max_defect<const S: usize>(
        a: &[[f64; S]; S],
        b: &[f64; S],
        c: &[f64; S],
        p: usize,
    ) -> f64 {
        let one = [1.0; S];
        let c2 = had(c, c);
        let c3 = had(&c2, c);
        let ac = mul(a, c);
        let ac2 = mul(a, &c2);
        let aac = mul(a, &ac);
        // (weights vector, 1/γ, order)
        let trees: [([f64; S], f64, usize); 17] = [
            (one, 1.0, 1),
            (*c, 1.0 / 2.0, 2),
            (c2, 1.0 / 3.0, 3),
            (ac, 1.0 / 6.0, 3),
            (c3, 1.0 / 4.0, 4),
            (had(c, &ac), 1.0 / 8.0, 4),
            (ac2, 1.0 / 12.0, 4),
            (aac, 1.0 / 24.0, 4),
            (had(&c3, c), 1.0 / 5.0, 5),
            (had(&c2, &ac), 1.0 / 10.0, 5),
            (had(c, &ac2), 1.0 / 15.0, 5),
            (had(c, &aac), 1.0 / 30.0, 5),
            (had(&ac, &ac), 1.0 / 20.0, 5),
            (mul(a, &c3), 1.0 / 20.0, 5),
            (mul(a, &had(c, &ac)), 1.0 / 40.0, 5),
            (mul(a, &ac2), 1.0 / 60.0, 5),
            (mul(a, &aac), 1.0 / 120.0, 5),
        ];
        trees
            .iter()
            .filter(|(_, _, order)| *order <= p)
            .map(|(v, inv_gamma, _)| (dot(b, v) - inv_gamma).abs())
            .fold(0.0, f64::max)
    }

    /// Largest `|c_i − Σ_j a_ij|` and largest `|a_ij|` on or above the diagonal.
    pub(crate) fn row_sum_defect<const S: usize>(a: &[[f64; S]; S], c: &[f64; S]) -> f64 {
        let mut worst = 0.0_f64;
        for i in 0..S {
            worst = worst.max((a[i].iter().sum::<f64>() - c[i]).abs());
            for a_ij in &a[i][i..] {
                worst = worst.max(a_ij.abs());
            }
        }
        worst
    }
}
