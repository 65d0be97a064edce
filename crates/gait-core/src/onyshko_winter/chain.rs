//! A generic planar chain in absolute segment angles, built once from the segment geometry.
//!
//! Every point of the model is an affine function of the seven unit phasors `e^{iθ_j}`:
//!
//! ```text
//! p(θ) = p₀ + S·p_S + Σ_j  w_j ⊙ e^{iθ_j}        (w_j ∈ ℂ ≅ ℝ², constant; ⊙ complex product)
//! ```
//!
//! `p₀` is where the chain is rooted (a pivot on the floor), `p_S` carries the Phase 1 toe
//! offset `(−S, 0)`, and `w_j` is the vector from the joint where segment `j` is entered to
//! where the path to `p` leaves it, written in segment `j`'s frame (x along the segment, up
//! the body). With `P_jk = Σ_b m_b w_bj w̄_bk + I_j δ_jk` (a Hermitian matrix of constants,
//! `c_jk + i s_jk`) the Lagrangian of the chain gives
//!
//! ```text
//! a_jk = c_jk cos(θ_j − θ_k) − s_jk sin(θ_j − θ_k)                     (mass matrix, eq. (4))
//! b_j  = −Σ_k [c_jk sin(θ_j − θ_k) + s_jk cos(θ_j − θ_k)] θ̇_k²        (velocity terms, (A4))
//!        − g Re(Γ_j e^{iθ_j}),   Γ_j = Σ_b m_b w_bj                      (gravity, (A5)/(A12))
//! ```
//!
//! Derivation: `T = ½ Σ_b m_b |ṗ_b|² + ½ Σ_j I_j θ̇_j²`, `|ṗ_b|² = Σ_jk θ̇_j θ̇_k
//! Re(w_bj w̄_bk e^{i(θ_j−θ_k)})`; Lagrange's equations (2) then give the lines above (the
//! `∂T/∂θ` terms and half of `dM/dt θ̇` cancel, leaving `Re(i P_jk e^{iΔ}) θ̇_k²`). For the
//! Onyshko–Winter geometry all `s_jk` vanish, which is the paper's form (4); the tests check
//! that instead of assuming it. This is the one construction behind Tables A2 and A3.

use crate::math::{Matrix, Vec2};

/// Number of segment angles θ1…θ7.
pub const N_SEG: usize = 7;

/// Lanes of [`Trig`]: the seven angles and a padding lane (θ = 0), a whole number of
/// vector registers.
pub const TRIG_LANES: usize = 8;

/// Cosines and sines of the seven segment angles: the only trigonometry an evaluation does.
/// Index 7 is padding (cos 1, sin 0), so that whole-row products need no copy.
#[derive(Clone, Copy, Debug)]
pub struct Trig {
    /// cos θ_j (j < 7), then 1.
    pub cos: [f64; TRIG_LANES],
    /// sin θ_j (j < 7), then 0.
    pub sin: [f64; TRIG_LANES],
}

impl Trig {
    /// Every angle zero (cos 1, sin 0), padding lane included: a value to overwrite.
    pub const PADDING: Self = Self {
        cos: [1.0; TRIG_LANES],
        sin: [0.0; TRIG_LANES],
    };

    /// The seven `sin_cos` side by side ([`crate::math::sin_cos_array`]); on a CPU with
    /// AVX2 and FMA, compiled for them with the multiply-adds fused (within an ulp or two
    /// of the portable values, tested), picked at run time.
    #[inline]
    pub fn new(theta: &crate::math::Vector<N_SEG>) -> Self {
        #[cfg(target_arch = "x86_64")]
        if crate::math::has_avx2_fma() {
            // SAFETY: the CPU supports AVX2 and FMA (run-time check above).
            return unsafe { Self::new_avx2(theta) };
        }
        Self::new_portable::<false>(theta)
    }

    /// [`Self::new_portable`] compiled for AVX2 and FMA, fused.
    ///
    /// # Safety
    /// The CPU must support AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    #[doc(hidden)]
    pub unsafe fn new_avx2(theta: &crate::math::Vector<N_SEG>) -> Self {
        Self::new_portable::<true>(theta)
    }

    /// The body of [`Self::new`], inlined into each compiled variant; `FUSED` as in
    /// [`crate::math::madd`].
    #[inline(always)]
    #[doc(hidden)]
    pub fn new_portable<const FUSED: bool>(theta: &crate::math::Vector<N_SEG>) -> Self {
        let lanes: [f64; TRIG_LANES] =
            std::array::from_fn(|j| if j < N_SEG { theta[j] } else { 0.0 });
        let (sin, cos) = crate::math::sin_cos_array_with::<FUSED, TRIG_LANES>(&lanes);
        Self { cos, sin }
    }

    /// `w ⊙ e^{iθ_j}`.
    #[inline]
    pub fn rotate(&self, j: usize, w: Vec2) -> Vec2 {
        let (c, s) = (self.cos[j], self.sin[j]);
        Vec2::new(w.x * c - w.y * s, w.x * s + w.y * c)
    }

    /// `cos(θ_j − θ_k)` and `sin(θ_j − θ_k)` by the angle-difference identities.
    #[inline]
    pub fn diff(&self, j: usize, k: usize) -> (f64, f64) {
        let (cj, sj, ck, sk) = (self.cos[j], self.sin[j], self.cos[k], self.sin[k]);
        (cj * ck + sj * sk, sj * ck - cj * sk)
    }
}

/// `i·v`: the vector turned a quarter turn counter-clockwise.
#[inline]
pub fn perp(v: Vec2) -> Vec2 {
    Vec2::new(-v.y, v.x)
}

/// One point of the chain as an affine function of the phasors (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointMap {
    /// `p₀` (m).
    pub origin: Vec2,
    /// `p_S`: the point moves by `S·p_S` with the Phase 1 toe offset `S` (dimensionless).
    pub per_s: Vec2,
    /// `w_j` in segment `j`'s frame (m).
    pub coef: [Vec2; N_SEG],
}

impl PointMap {
    /// A point fixed at `origin` (a pivot, or anything on a foot held flat).
    pub fn fixed(origin: Vec2) -> Self {
        Self {
            origin,
            per_s: Vec2::zeros(),
            coef: [Vec2::zeros(); N_SEG],
        }
    }

    /// This point moved by `w` along segment `j` (in `j`'s frame).
    #[must_use]
    pub fn along(mut self, j: usize, w: Vec2) -> Self {
        self.coef[j] += w;
        self
    }

    /// This point moved by `a` along segment `j`'s own axis.
    #[must_use]
    pub fn along_axis(self, j: usize, a: f64) -> Self {
        self.along(j, Vec2::new(a, 0.0))
    }

    /// `self − other` (e.g. the Phase 1 hip gap Δ = hip_R − hip_L).
    #[must_use]
    pub fn minus(&self, other: &Self) -> Self {
        let mut coef = self.coef;
        for (c, o) in coef.iter_mut().zip(other.coef.iter()) {
            *c -= o;
        }
        Self {
            origin: self.origin - other.origin,
            per_s: self.per_s - other.per_s,
            coef,
        }
    }

    /// Position (m).
    #[inline]
    pub fn position(&self, trig: &Trig, s: f64) -> Vec2 {
        let mut p = self.origin + s * self.per_s;
        for j in 0..N_SEG {
            p += trig.rotate(j, self.coef[j]);
        }
        p
    }

    /// `∂p/∂θ_j = i w_j e^{iθ_j}` (m/rad).
    #[inline]
    pub fn partial(&self, trig: &Trig, j: usize) -> Vec2 {
        perp(trig.rotate(j, self.coef[j]))
    }

    /// Velocity (m/s).
    #[inline]
    pub fn velocity(&self, trig: &Trig, qd: &crate::math::Vector<N_SEG>) -> Vec2 {
        let mut v = Vec2::zeros();
        for j in 0..N_SEG {
            v += qd[j] * self.partial(trig, j);
        }
        v
    }

    /// Acceleration (m/s²): `Σ_j (i θ̈_j − θ̇_j²) w_j e^{iθ_j}`.
    #[inline]
    pub fn acceleration(
        &self,
        trig: &Trig,
        qd: &crate::math::Vector<N_SEG>,
        qdd: &crate::math::Vector<N_SEG>,
    ) -> Vec2 {
        let mut a = Vec2::zeros();
        for j in 0..N_SEG {
            let r = trig.rotate(j, self.coef[j]);
            a += qdd[j] * perp(r) - qd[j] * qd[j] * r;
        }
        a
    }
}

/// The height (y) of one point as a dot product with the padded trigonometry lanes: the y
/// part of [`PointMap::position`], `p₀.y + S·p_S.y + Σ_j (w_jx sin θ_j + w_jy cos θ_j)`.
///
/// The event functions ask for heights only (heel strike, hip, knees, swing toe) at every
/// step; laid out by lanes this is a few vector products instead of seven 2-D rotations
/// (≈ 25 instructions instead of ≈ 170). The sum is in another order than `position`'s, so
/// the two agree to rounding, not bitwise (tested).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeightMap {
    /// `p₀.y` (m).
    pub origin: f64,
    /// `p_S.y` (dimensionless).
    pub per_s: f64,
    /// `w_jx`, the coefficient of sin θ_j (m); lane 7 is zero.
    pub on_sin: [f64; TRIG_LANES],
    /// `w_jy`, the coefficient of cos θ_j (m); lane 7 is zero.
    pub on_cos: [f64; TRIG_LANES],
}

impl HeightMap {
    /// The height part of `map`.
    pub fn new(map: &PointMap) -> Self {
        let lane = |f: fn(&Vec2) -> f64| {
            std::array::from_fn(|j| if j < N_SEG { f(&map.coef[j]) } else { 0.0 })
        };
        Self {
            origin: map.origin.y,
            per_s: map.per_s.y,
            on_sin: lane(|w| w.x),
            on_cos: lane(|w| w.y),
        }
    }

    /// Vertical velocity (m/s): `Σ_j θ̇_j (w_jx cos θ_j − w_jy sin θ_j)`.
    #[inline]
    pub fn rate(&self, trig: &Trig, qd: &crate::math::Vector<N_SEG>) -> f64 {
        let terms: [f64; TRIG_LANES] = std::array::from_fn(|j| {
            let rate = if j < N_SEG { qd[j] } else { 0.0 };
            rate * (self.on_sin[j] * trig.cos[j] - self.on_cos[j] * trig.sin[j])
        });
        fold_lanes(&terms)
    }

    /// Vertical acceleration (m/s²): `Σ_j θ̈_j (w_jx cos θ_j − w_jy sin θ_j) − θ̇_j² (w_jx
    /// sin θ_j + w_jy cos θ_j)`.
    #[inline]
    pub fn second_rate(
        &self,
        trig: &Trig,
        qd: &crate::math::Vector<N_SEG>,
        qdd: &crate::math::Vector<N_SEG>,
    ) -> f64 {
        let terms: [f64; TRIG_LANES] = std::array::from_fn(|j| {
            let (rate, accel) = if j < N_SEG {
                (qd[j], qdd[j])
            } else {
                (0.0, 0.0)
            };
            let (c, s) = (trig.cos[j], trig.sin[j]);
            accel * (self.on_sin[j] * c - self.on_cos[j] * s)
                - rate * rate * (self.on_sin[j] * s + self.on_cos[j] * c)
        });
        fold_lanes(&terms)
    }

    /// Height (m) with offset `S` (Phase 1; any value otherwise).
    #[inline]
    pub fn height(&self, trig: &Trig, s: f64) -> f64 {
        let terms: [f64; TRIG_LANES] =
            std::array::from_fn(|j| self.on_sin[j] * trig.sin[j] + self.on_cos[j] * trig.cos[j]);
        self.origin + s * self.per_s + fold_lanes(&terms)
    }
}

/// The sum of the lanes, pairwise as vector lanes fold.
#[inline]
fn fold_lanes(t: &[f64; TRIG_LANES]) -> f64 {
    ((t[0] + t[4]) + (t[2] + t[6])) + ((t[1] + t[5]) + (t[3] + t[7]))
}

/// The constant coefficients of one phase, built from its bodies.
#[derive(Clone, Debug, PartialEq)]
pub struct ChainCoefficients {
    /// `c_jk` (kg·m²), symmetric: Tables A2 / A3.
    pub c: Matrix<N_SEG, N_SEG>,
    /// `s_jk` (kg·m²), antisymmetric; zero for the Onyshko–Winter geometry.
    pub s: Matrix<N_SEG, N_SEG>,
    /// `Γ_j = Σ_b m_b w_bj` (kg·m): gravity levers of (A5)/(A12), `−g Re(Γ_j e^{iθ_j})`.
    pub gravity_lever: [Vec2; N_SEG],
}

impl ChainCoefficients {
    /// Build `c`, `s` and `Γ` from bodies `(mass, CG point)` and the rotational inertias of the
    /// segments whose angle is a coordinate (`inertia[j] = 0` for a segment held fixed).
    pub fn build(bodies: &[(f64, PointMap)], inertia: &[f64; N_SEG]) -> Self {
        let mut c = Matrix::<N_SEG, N_SEG>::zeros();
        let mut s = Matrix::<N_SEG, N_SEG>::zeros();
        let mut gravity_lever = [Vec2::zeros(); N_SEG];
        for (m, point) in bodies {
            for j in 0..N_SEG {
                let wj = point.coef[j];
                gravity_lever[j] += *m * wj;
                for k in 0..N_SEG {
                    let wk = point.coef[k];
                    // w_j w̄_k = (wj.x wk.x + wj.y wk.y) + i (wj.y wk.x − wj.x wk.y)
                    c[(j, k)] += m * (wj.x * wk.x + wj.y * wk.y);
                    s[(j, k)] += m * (wj.y * wk.x - wj.x * wk.y);
                }
            }
        }
        for j in 0..N_SEG {
            c[(j, j)] += inertia[j];
        }
        Self {
            c,
            s,
            gravity_lever,
        }
    }

    /// True when every `|s_jk|` is below `tol` (the paper's `a_ij = c_ij cos(θ_i − θ_j)`).
    pub fn is_cosine_only(&self, tol: f64) -> bool {
        self.s.iter().all(|v| v.abs() <= tol)
    }
}
