//! The allocation-free hot path of [`super::OnyshkoWinter::accelerations`]: plain fixed-size
//! arrays, loops with constant bounds (fully unrolled, no bounds checks) and a hand-written
//! `L D Lᵀ` solve.
//!
//! Written by hand because it is the simulator's inner loop: nalgebra's generic `Cholesky`
//! and `(i, j)` indexing cost ≈ 3× more on these 3–7 sized systems. The public
//! `mass_matrix`/`rhs` use nalgebra; a test checks this path against them.

use super::chain::{perp, ChainCoefficients, PointMap, Trig, N_SEG};
use crate::math::Vec2;

/// `[c_jk]`, `[s_jk]` and `Γ_j` as plain arrays, plus whether every `s_jk` is zero.
#[derive(Clone, Debug, PartialEq)]
pub struct FastCoefficients {
    c: [[f64; N_SEG]; N_SEG],
    s: [[f64; N_SEG]; N_SEG],
    lever_x: [f64; N_SEG],
    lever_y: [f64; N_SEG],
    cosine_only: bool,
}

impl FastCoefficients {
    /// From the generic coefficients.
    pub fn new(k: &ChainCoefficients) -> Self {
        let mut c = [[0.0; N_SEG]; N_SEG];
        let mut s = [[0.0; N_SEG]; N_SEG];
        for i in 0..N_SEG {
            for j in 0..N_SEG {
                c[i][j] = k.c[(i, j)];
                s[i][j] = k.s[(i, j)];
            }
        }
        Self {
            c,
            s,
            lever_x: k.gravity_lever.map(|v| v.x),
            lever_y: k.gravity_lever.map(|v| v.y),
            cosine_only: k.is_cosine_only(0.0),
        }
    }

    /// `([a_ij], b)` without the joint-moment and spring terms (added by the caller).
    #[inline(always)]
    #[allow(clippy::needless_range_loop)] // constant-bound loops over several arrays at once
    pub fn assemble(
        &self,
        trig: &Trig,
        qd: &[f64; N_SEG],
        gravity: f64,
        a: &mut [[f64; N_SEG]; N_SEG],
        b: &mut [f64; N_SEG],
    ) {
        let qd2: [f64; N_SEG] = std::array::from_fn(|j| qd[j] * qd[j]);
        for i in 0..N_SEG {
            a[i][i] = self.c[i][i];
            b[i] -= gravity * (self.lever_x[i] * trig.cos[i] - self.lever_y[i] * trig.sin[i]);
        }
        for i in 0..N_SEG {
            for j in (i + 1)..N_SEG {
                let cos_ij = trig.cos[i] * trig.cos[j] + trig.sin[i] * trig.sin[j];
                let sin_ij = trig.sin[i] * trig.cos[j] - trig.cos[i] * trig.sin[j];
                let cij = self.c[i][j];
                let (a_ij, v) = if self.cosine_only {
                    (cij * cos_ij, cij * sin_ij)
                } else {
                    let sij = self.s[i][j];
                    (cij * cos_ij - sij * sin_ij, cij * sin_ij + sij * cos_ij)
                };
                a[i][j] = a_ij;
                a[j][i] = a_ij;
                b[i] -= v * qd2[j];
                b[j] += v * qd2[i];
            }
        }
    }
}

/// Hip spring-damper generalised forces added to `b` (Phase 1): `F·∂Δ/∂θ_j` with
/// `F = −S_k Δ − f Δ̇` on the right hip.
#[inline(always)]
pub fn add_hip_spring(
    gap: &PointMap,
    trig: &Trig,
    qd: &[f64; N_SEG],
    s: f64,
    stiffness: f64,
    damping: f64,
    b: &mut [f64; N_SEG],
) {
    let mut delta = gap.origin + s * gap.per_s;
    let mut delta_rate = Vec2::zeros();
    let mut partials = [Vec2::zeros(); N_SEG];
    for j in 0..N_SEG {
        let r = trig.rotate(j, gap.coef[j]);
        delta += r;
        partials[j] = perp(r);
        delta_rate += qd[j] * partials[j];
    }
    let force = -stiffness * delta - damping * delta_rate;
    for j in 0..N_SEG {
        b[j] += force.dot(&partials[j]);
    }
}

/// Solve the `N × N` diagonal block of `a` starting at `start` for the same rows of `b`, in
/// place, by the square-root-free Cholesky factorisation `L D Lᵀ` (unit lower `L`): one
/// division per column and no square roots, which are the latency-bound part of `L Lᵀ` at
/// these sizes. `false` if the block is not positive definite (or not finite).
#[inline(always)]
#[allow(clippy::needless_range_loop)] // index loops read as the textbook algorithm
pub fn cholesky_solve_block<const N: usize>(
    a: &[[f64; N_SEG]; N_SEG],
    b: &mut [f64; N_SEG],
    start: usize,
) -> bool {
    // l[i][k] (k < i) holds L; ld[i][k] = l[i][k]·d[k]; loops run over the full constant
    // range with the triangle as a condition so that they unroll completely.
    let mut l = [[0.0f64; N]; N];
    let mut ld = [[0.0f64; N]; N];
    let mut inv_d = [0.0f64; N];
    for j in 0..N {
        let mut dj = a[start + j][start + j];
        for k in 0..N {
            if k < j {
                dj -= l[j][k] * ld[j][k];
            }
        }
        if dj.is_nan() || dj <= 0.0 {
            return false;
        }
        inv_d[j] = 1.0 / dj;
        for i in 0..N {
            if i > j {
                let mut v = a[start + i][start + j];
                for k in 0..N {
                    if k < j {
                        v -= ld[i][k] * l[j][k];
                    }
                }
                ld[i][j] = v;
                l[i][j] = v * inv_d[j];
            }
        }
    }
    let mut x = [0.0f64; N];
    for i in 0..N {
        let mut v = b[start + i];
        for k in 0..N {
            if k < i {
                v -= l[i][k] * x[k];
            }
        }
        x[i] = v;
    }
    for i in 0..N {
        x[i] *= inv_d[i];
    }
    for i in (0..N).rev() {
        let mut v = x[i];
        for k in 0..N {
            if k > i {
                v -= l[k][i] * x[k];
            }
        }
        x[i] = v;
    }
    b[start..start + N].copy_from_slice(&x);
    true
}
