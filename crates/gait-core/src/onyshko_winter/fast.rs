//! The allocation-free hot path of [`super::OnyshkoWinter::accelerations`]: plain fixed-size
//! arrays, loops with constant bounds (fully unrolled, no bounds checks) and hand-written
//! symmetric solves.
//!
//! Written by hand because it is the simulator's inner loop: nalgebra's generic `Cholesky`
//! and `(i, j)` indexing cost ≈ 3× more on these 3–7 sized systems. The public
//! `mass_matrix`/`rhs` use nalgebra; a test checks this path against them.
//!
//! ## The solve follows the tree of the body
//!
//! In Phases 2–4 the chain is rooted at the right foot and branches at the hip into the HAT
//! and the left leg. No body lies beyond both the HAT and a left segment, so `c_jk = 0`
//! between them (`P_jk = Σ_b m_b w_bj w̄_bk` has no term with both `w` non-zero), and the mass
//! matrix is an arrow:
//!
//! ```text
//!        ⎡ A_RR  a_RH  A_RL ⎤   R: right-leg segments below the hip (3, or 2 with the foot flat)
//!  [a] = ⎢ a_HR  a_HH   0   ⎥   H: the HAT
//!        ⎣ A_LR   0    A_LL ⎦   L: left thigh, shank, foot
//! ```
//!
//! Eliminating the two leaves first (Schur complement `S = A_RR − a_RH a_HR / a_HH − A_RL
//! A_LL⁻¹ A_LR`) leaves two small independent inverses and one small root solve, each a
//! closed-form adjugate with a single division. A dense `L D Lᵀ` of the 7 × 7 has seven
//! divisions in one dependent chain; this has three, two of them side by side. Phase 1 is
//! block-diagonal (3 + 4, the two legs joined only by the hip spring); its 4 × 4 block (left
//! chain from the toe up to the HAT) is solved the same way in 2 × 2 blocks.
//! [`FastCoefficients::arrow`] checks the zero pattern once; without it the dense
//! [`cholesky_solve_block`] is used.

use super::chain::{perp, ChainCoefficients, PointMap, Trig, N_SEG};
use crate::math::{madd, Matrix, Vec2, Vector};

/// Lanes of a padded row: seven entries and a zero, a whole number of vector registers (the
/// same lanes as [`Trig`]'s).
pub const LANES: usize = super::chain::TRIG_LANES;

/// `[a_ij]` as rows padded to [`LANES`] (the eighth column is zero).
pub type MassRows = [[f64; LANES]; N_SEG];

/// `[c_jk]` (padded rows), `[s_jk]` and `Γ_j` as plain arrays, plus whether every `s_jk` is
/// zero and whether the HAT–left-leg entries are.
#[derive(Clone, Debug, PartialEq)]
pub struct FastCoefficients {
    c: MassRows,
    s: [[f64; N_SEG]; N_SEG],
    lever_x: [f64; N_SEG],
    lever_y: [f64; N_SEG],
    cosine_only: bool,
    arrow: bool,
}

impl FastCoefficients {
    /// From the generic coefficients.
    pub fn new(k: &ChainCoefficients) -> Self {
        let mut c = [[0.0; LANES]; N_SEG];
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
            arrow: (HAT + 1..N_SEG).all(|j| k.c[(HAT, j)] == 0.0 && k.s[(HAT, j)] == 0.0),
        }
    }

    /// Whether the HAT and the left leg are uncoupled in `[a_ij]` (exactly zero entries),
    /// so that [`solve_arrow`] applies (Phases 2–4).
    pub fn arrow(&self) -> bool {
        self.arrow
    }

    /// `([a_ij], b)` without the joint-moment and spring terms (added by the caller);
    /// `FUSED` as in [`crate::math::madd`] (the cosine-only path's multiply-adds).
    #[inline(always)]
    #[allow(clippy::needless_range_loop)] // constant-bound loops over several arrays at once
    pub fn assemble<const FUSED: bool>(
        &self,
        trig: &Trig,
        qd: &[f64; N_SEG],
        gravity: f64,
        a: &mut MassRows,
        b: &mut [f64; N_SEG],
    ) {
        let qd2: [f64; N_SEG] = std::array::from_fn(|j| qd[j] * qd[j]);
        let (cos, sin) = (&trig.cos, &trig.sin);
        // Fused when `FUSED` (the AVX2 build): one rounding less per product and sum, and
        // fewer instructions (−0.7 M on a simulated RK4 step, ≈ −2.5 % time).
        let madd = crate::math::madd::<FUSED>;
        for i in 0..N_SEG {
            b[i] -= gravity * madd(self.lever_x[i], cos[i], -(self.lever_y[i] * sin[i]));
        }
        if self.cosine_only {
            // a_ij = c_ij cos(θ_i − θ_j), and the velocity terms by two products with the
            // symmetric [c_ij]:
            // Σ_j c_ij sin(θ_i − θ_j) θ̇_j² = sin θ_i Σ_j c_ij cos θ_j θ̇_j²
            //                              − cos θ_i Σ_j c_ij sin θ_j θ̇_j²
            // (the j = i terms cancel). Whole padded rows with constant bounds: no loop
            // control, and the compiler keeps the lanes in vector registers.
            let mut c_cos = [0.0; LANES];
            let mut c_sin = [0.0; LANES];
            for j in 0..N_SEG {
                let (cos_qd2, sin_qd2) = (cos[j] * qd2[j], sin[j] * qd2[j]);
                let column = &self.c[j];
                for i in 0..LANES {
                    a[j][i] = column[i] * madd(sin[j], sin[i], cos[j] * cos[i]);
                    c_cos[i] = madd(column[i], cos_qd2, c_cos[i]);
                    c_sin[i] = madd(column[i], sin_qd2, c_sin[i]);
                }
            }
            for i in 0..N_SEG {
                b[i] -= madd(sin[i], c_cos[i], -(cos[i] * c_sin[i]));
            }
            return;
        }
        for i in 0..N_SEG {
            a[i][i] = self.c[i][i];
            for j in (i + 1)..N_SEG {
                let (cos_ij, sin_ij) = trig.diff(i, j);
                let (cij, sij) = (self.c[i][j], self.s[i][j]);
                let a_ij = cij * cos_ij - sij * sin_ij;
                let v = cij * sin_ij + sij * cos_ij;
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
    a: &MassRows,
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

/// Row of the HAT (θ4) in `[a_ij]`; the left leg (θ5–θ7) follows it.
const HAT: usize = 3;

/// The inverse of a small symmetric positive definite matrix in closed form (its adjugate over
/// its determinant: one division, no dependent chain), reading the upper triangle only.
/// `None` unless every leading principal minor is positive (Sylvester's criterion), which
/// also rejects NaN. `FUSED` as in [`crate::math::madd`] (each cofactor one multiply-add).
pub trait SpdInverse: Sized {
    /// The inverse, or `None` if the matrix is not positive definite.
    fn spd_inverse<const FUSED: bool>(&self) -> Option<Self>;
}

impl SpdInverse for Matrix<2, 2> {
    #[inline(always)]
    fn spd_inverse<const FUSED: bool>(&self) -> Option<Self> {
        let madd = madd::<FUSED>;
        let (m00, m01, m11) = (self[(0, 0)], self[(0, 1)], self[(1, 1)]);
        let det = madd(m00, m11, -(m01 * m01));
        if !(m00 > 0.0 && det > 0.0) {
            return None;
        }
        let inv_det = 1.0 / det;
        let off = -m01 * inv_det;
        Some(Self::new(m11 * inv_det, off, off, m00 * inv_det))
    }
}

impl SpdInverse for Matrix<3, 3> {
    #[inline(always)]
    fn spd_inverse<const FUSED: bool>(&self) -> Option<Self> {
        let madd = madd::<FUSED>;
        let (m00, m01, m02) = (self[(0, 0)], self[(0, 1)], self[(0, 2)]);
        let (m11, m12, m22) = (self[(1, 1)], self[(1, 2)], self[(2, 2)]);
        // Cofactors (the adjugate of a symmetric matrix is symmetric).
        let c00 = madd(m11, m22, -(m12 * m12));
        let c01 = madd(m02, m12, -(m01 * m22));
        let c02 = madd(m01, m12, -(m02 * m11));
        let c11 = madd(m00, m22, -(m02 * m02));
        let c12 = madd(m01, m02, -(m00 * m12));
        let c22 = madd(m00, m11, -(m01 * m01));
        let det = madd(m02, c02, madd(m01, c01, m00 * c00));
        if !(m00 > 0.0 && c22 > 0.0 && det > 0.0) {
            return None;
        }
        let inv_det = 1.0 / det;
        let (i01, i02, i12) = (c01 * inv_det, c02 * inv_det, c12 * inv_det);
        Some(Self::new(
            c00 * inv_det,
            i01,
            i02,
            i01,
            c11 * inv_det,
            i12,
            i02,
            i12,
            c22 * inv_det,
        ))
    }
}

/// `c + Σ_k x(k)·y(k)`, the terms added in order of `k`, each a multiply-add (fused when
/// `FUSED`): the small matrix products of the tree solves, written out so that the AVX2
/// build fuses them (nalgebra's products round every product and every sum).
#[inline(always)]
fn sum_products<const FUSED: bool, const K: usize>(
    c: f64,
    x: impl Fn(usize) -> f64,
    y: impl Fn(usize) -> f64,
) -> f64 {
    let mut acc = c;
    for k in 0..K {
        acc = madd::<FUSED>(x(k), y(k), acc);
    }
    acc
}

/// The `R × C` matrix of `f(i, j)`, by loops in line (nalgebra's `from_fn` may stay a call,
/// compiled without the caller's target features: its multiply-adds would then be library
/// calls).
#[inline(always)]
fn filled<const R: usize, const C: usize>(f: impl Fn(usize, usize) -> f64) -> Matrix<R, C> {
    let mut m = Matrix::<R, C>::zeros();
    for i in 0..R {
        for j in 0..C {
            m[(i, j)] = f(i, j);
        }
    }
    m
}

/// The `R × C` block of `a` at (`row`, `col`).
#[inline(always)]
fn block<const R: usize, const C: usize>(a: &MassRows, row: usize, col: usize) -> Matrix<R, C> {
    filled::<R, C>(|i, j| a[row + i][col + j])
}

/// The `R` entries of `b` from `row`.
#[inline(always)]
fn segment<const R: usize>(b: &[f64; N_SEG], row: usize) -> Vector<R> {
    filled::<R, 1>(|i, _| b[row + i])
}

/// Solve the arrow-shaped system of Phases 2–4 (see the module docs) for `b`, in place. The
/// root block is the `R` rows before the HAT (`R = 3` with the right foot free, `R = 2` in
/// Phase 3, whose row 0 is not part of the system and is left alone). `false` if a block or
/// the Schur complement is not positive definite (so neither is `[a_ij]`). `FUSED` as in
/// [`crate::math::madd`].
#[inline(always)]
pub fn solve_arrow<const R: usize, const FUSED: bool>(a: &MassRows, b: &mut [f64; N_SEG]) -> bool
where
    Matrix<R, R>: SpdInverse,
{
    let root = HAT - R;
    let left = HAT + 1;
    let a_hat = a[HAT][HAT];
    let a_root_hat = block::<R, 1>(a, root, HAT);
    let a_root_left = block::<R, 3>(a, root, left);
    let (Some(left_inv), true) = (
        block::<3, 3>(a, left, left).spd_inverse::<FUSED>(),
        a_hat > 0.0,
    ) else {
        return false;
    };
    let hat_inv = 1.0 / a_hat;
    let (b_root, b_hat, b_left) = (segment::<R>(b, root), b[HAT], segment::<3>(b, left));
    // Eliminate the leaves: W = A_RL A_LL⁻¹, S = A_RR − a_RH a_HR / a_HH − W A_LR.
    let w = filled::<R, 3>(|i, j| {
        sum_products::<FUSED, 3>(0.0, |k| a_root_left[(i, k)], |k| left_inv[(k, j)])
    });
    let hat_scaled = a_root_hat * hat_inv;
    let schur = filled::<R, R>(|i, j| {
        let less_hat = madd::<FUSED>(-hat_scaled[i], a_root_hat[j], a[root + i][root + j]);
        sum_products::<FUSED, 3>(less_hat, |k| -w[(i, k)], |k| a_root_left[(j, k)])
    });
    let Some(schur_inv) = schur.spd_inverse::<FUSED>() else {
        return false;
    };
    let b_hat_scaled = b_hat * hat_inv;
    let reduced = filled::<R, 1>(|i, _| {
        let less_hat = madd::<FUSED>(-a_root_hat[i], b_hat_scaled, b_root[i]);
        sum_products::<FUSED, 3>(less_hat, |k| -w[(i, k)], |k| b_left[k])
    });
    let x_root =
        filled::<R, 1>(|i, _| sum_products::<FUSED, R>(0.0, |k| schur_inv[(i, k)], |k| reduced[k]));
    let x_hat = sum_products::<FUSED, R>(b_hat, |k| -a_root_hat[k], |k| x_root[k]) * hat_inv;
    let b_left_less = filled::<3, 1>(|i, _| {
        sum_products::<FUSED, R>(b_left[i], |k| -a_root_left[(k, i)], |k| x_root[k])
    });
    let x_left = filled::<3, 1>(|i, _| {
        sum_products::<FUSED, 3>(0.0, |k| left_inv[(i, k)], |k| b_left_less[k])
    });
    b[root..HAT].copy_from_slice(x_root.as_slice());
    b[HAT] = x_hat;
    b[left..].copy_from_slice(x_left.as_slice());
    true
}

/// Solve the 3 × 3 diagonal block of `a` at `start` for the same rows of `b`, in place, by
/// its closed-form inverse. `false` if the block is not positive definite.
#[inline(always)]
pub fn solve_spd3<const FUSED: bool>(a: &MassRows, b: &mut [f64; N_SEG], start: usize) -> bool {
    let Some(inv) = block::<3, 3>(a, start, start).spd_inverse::<FUSED>() else {
        return false;
    };
    let rhs = segment::<3>(b, start);
    let x = filled::<3, 1>(|i, _| sum_products::<FUSED, 3>(0.0, |k| inv[(i, k)], |k| rhs[k]));
    b[start..start + 3].copy_from_slice(x.as_slice());
    true
}

/// Solve the 4 × 4 diagonal block of `a` at `start` for the same rows of `b`, in place, in
/// 2 × 2 blocks: the first two rows are eliminated by their closed-form inverse, the Schur
/// complement of the last two is inverted the same way. `false` if the block is not
/// positive definite.
#[inline(always)]
pub fn solve_spd4<const FUSED: bool>(a: &MassRows, b: &mut [f64; N_SEG], start: usize) -> bool {
    let (first, second) = (start, start + 2);
    let Some(p_inv) = block::<2, 2>(a, first, first).spd_inverse::<FUSED>() else {
        return false;
    };
    let q = block::<2, 2>(a, second, first);
    let w = filled::<2, 2>(|i, j| sum_products::<FUSED, 2>(0.0, |k| q[(i, k)], |k| p_inv[(k, j)]));
    let schur = filled::<2, 2>(|i, j| {
        sum_products::<FUSED, 2>(a[second + i][second + j], |k| -w[(i, k)], |k| q[(j, k)])
    });
    let Some(schur_inv) = schur.spd_inverse::<FUSED>() else {
        return false;
    };
    let (b_first, b_second) = (segment::<2>(b, first), segment::<2>(b, second));
    let reduced = filled::<2, 1>(|i, _| {
        sum_products::<FUSED, 2>(b_second[i], |k| -w[(i, k)], |k| b_first[k])
    });
    let x_second =
        filled::<2, 1>(|i, _| sum_products::<FUSED, 2>(0.0, |k| schur_inv[(i, k)], |k| reduced[k]));
    let b_first_less = filled::<2, 1>(|i, _| {
        sum_products::<FUSED, 2>(b_first[i], |k| -q[(k, i)], |k| x_second[k])
    });
    let x_first = filled::<2, 1>(|i, _| {
        sum_products::<FUSED, 2>(0.0, |k| p_inv[(i, k)], |k| b_first_less[k])
    });
    b[first..second].copy_from_slice(x_first.as_slice());
    b[second..start + 4].copy_from_slice(x_second.as_slice());
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::onyshko_winter::fixtures::SplitMix;
    use crate::onyshko_winter::{OnyshkoWinter, Phase};

    /// The model's `[a_ij]` and a random right side at a random state of `phase`.
    fn system(
        model: &OnyshkoWinter,
        phase: Phase,
        rng: &mut SplitMix,
    ) -> (FastCoefficients, MassRows, [f64; N_SEG]) {
        let fast = FastCoefficients::new(&model.layout(phase).coefficients);
        let (q, qd) = rng.state(1.0, 5.0);
        let mut a = [[0.0; LANES]; N_SEG];
        let mut b: [f64; N_SEG] = std::array::from_fn(|_| rng.uniform(-100.0, 100.0));
        fast.assemble::<false>(&Trig::new(&q), &qd.into(), 9.81, &mut a, &mut b);
        (fast, a, b)
    }

    /// The tree-structured solves, with their multiply-adds fused (the AVX2 build) and not,
    /// agree with the dense `L D Lᵀ` on the same blocks to 1e-11 of the largest component,
    /// at random states ±1 rad about the posture (two backward-stable solves of a system
    /// with condition number κ differ by ≈ κ·ε in the solution; measured worst over these
    /// 8 000 systems 1.1e-13, so the bound leaves a factor 100 for other postures), and the
    /// zero pattern they rely on holds exactly in Phases 2–4 and not in Phase 1.
    #[test]
    fn tree_solves_match_the_dense_factorisation() {
        let model = OnyshkoWinter::table_a1();
        let mut rng = SplitMix(7);
        for phase in Phase::ALL {
            let fast = FastCoefficients::new(&model.layout(phase).coefficients);
            assert_eq!(fast.arrow(), phase != Phase::DoubleSupport, "{phase}");
        }
        let close = |x: &[f64], y: &[f64]| {
            let scale = y.iter().fold(1.0f64, |m, v| m.max(v.abs()));
            x.iter().zip(y).all(|(u, v)| (u - v).abs() <= 1e-11 * scale)
        };
        for _ in 0..2000 {
            for (phase, root) in [
                (Phase::HeelPivot, 0),
                (Phase::FootFlat, 1),
                (Phase::ToePivot, 0),
            ] {
                let (_, a, b) = system(&model, phase, &mut rng);
                let (mut tree, mut fused, mut dense) = (b, b, b);
                let ok = if root == 0 {
                    solve_arrow::<3, false>(&a, &mut tree)
                        && solve_arrow::<3, true>(&a, &mut fused)
                        && cholesky_solve_block::<7>(&a, &mut dense, 0)
                } else {
                    solve_arrow::<2, false>(&a, &mut tree)
                        && solve_arrow::<2, true>(&a, &mut fused)
                        && cholesky_solve_block::<6>(&a, &mut dense, 1)
                };
                assert!(ok, "{phase}");
                for x in [&tree, &fused] {
                    assert!(
                        close(&x[root..], &dense[root..]),
                        "{phase}: {x:?} vs {dense:?}"
                    );
                    assert_eq!(x[..root], b[..root], "row 0 untouched in Phase 3");
                }
            }
            let (_, a, b) = system(&model, Phase::DoubleSupport, &mut rng);
            let (mut blocks, mut fused, mut dense) = (b, b, b);
            assert!(
                solve_spd3::<false>(&a, &mut blocks, 0) && solve_spd4::<false>(&a, &mut blocks, 3)
            );
            assert!(solve_spd3::<true>(&a, &mut fused, 0) && solve_spd4::<true>(&a, &mut fused, 3));
            assert!(
                cholesky_solve_block::<3>(&a, &mut dense, 0)
                    && cholesky_solve_block::<4>(&a, &mut dense, 3)
            );
            assert!(close(&blocks, &dense), "{blocks:?} vs {dense:?}");
            assert!(close(&fused, &dense), "{fused:?} vs {dense:?}");
        }
    }

    /// A matrix that is not positive definite, or holds a NaN, is refused by every solve,
    /// whichever block carries the defect.
    #[test]
    fn tree_solves_refuse_indefinite_and_nan_matrices() {
        let model = OnyshkoWinter::table_a1();
        let mut rng = SplitMix(11);
        let (_, a, b) = system(&model, Phase::HeelPivot, &mut rng);
        for row in 0..N_SEG {
            for bad in [-1.0, 0.0, f64::NAN] {
                let mut broken = a;
                broken[row][row] = bad * a[row][row].abs();
                let mut x = b;
                assert!(
                    !solve_arrow::<3, false>(&broken, &mut x),
                    "row {row}, {bad}"
                );
                assert!(!solve_arrow::<3, true>(&broken, &mut x), "row {row}, {bad}");
                assert!(
                    !cholesky_solve_block::<7>(&broken, &mut x, 0),
                    "row {row}, {bad}"
                );
            }
        }
        let (_, a, b) = system(&model, Phase::DoubleSupport, &mut rng);
        for row in 0..N_SEG {
            let mut broken = a;
            broken[row][row] = -a[row][row];
            let mut x = b;
            assert!(
                !(solve_spd3::<false>(&broken, &mut x, 0)
                    && solve_spd4::<false>(&broken, &mut x, 3)),
                "{row}"
            );
        }
    }
}
