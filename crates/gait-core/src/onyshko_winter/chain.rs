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

/// Largest angle difference (rad) over which [`Trig::rotated`] carries an anchor's
/// trigonometry: 1/64, where four terms of each series reach full precision, and RK4 at
/// h = 1e-4 moves the anchor every ten to twenty steps.
pub const ROTATION_REACH: f64 = 1.0 / 64.0;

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

    /// The trigonometry of `theta` from that of a nearby `anchor` (at `anchor_theta`, lane 7
    /// zero) by the angle-sum identities, `cos(a + δ) = cos a + (cos a·(cos δ − 1) − sin a
    /// ·sin δ)` and likewise for the sine, with the Taylor series of `sin δ` and `cos δ − 1`
    /// for the differences `δ = θ − θ_anchor`; `None` if some `|δ| > ROTATION_REACH` (or is
    /// NaN). `FUSED` as in [`crate::math::madd`].
    ///
    /// Within [`ROTATION_REACH`] = 1/64 rad the first omitted terms, δ⁹/9! and δ⁸/8!, are
    /// below 1e-19, and the result is within half an ulp (plus the anchor's own error) of
    /// the true value: the sum of a value and a small correction. Eight lanes without a
    /// branch, about a third of the instructions of [`crate::math::sin_cos_array_with`]'s
    /// reduction and kernels, and a shorter chain of dependent operations.
    #[inline(always)]
    #[doc(hidden)]
    pub fn rotated<const FUSED: bool>(
        anchor: &Self,
        anchor_theta: &[f64; TRIG_LANES],
        theta: &crate::math::Vector<N_SEG>,
    ) -> Option<Self> {
        use crate::math::madd;
        let lanes: [f64; TRIG_LANES] =
            std::array::from_fn(|j| if j < N_SEG { theta[j] } else { 0.0 });
        let delta: [f64; TRIG_LANES] = std::array::from_fn(|j| lanes[j] - anchor_theta[j]);
        let near = delta
            .iter()
            .fold(true, |near, d| near & (d.abs() <= ROTATION_REACH));
        if !near {
            return None;
        }
        let mut out = Self::PADDING;
        for (j, &d) in delta.iter().enumerate() {
            let z = d * d;
            // sin δ = δ − δ³/6 + δ⁵/120 − δ⁷/5040; cos δ − 1 = −δ²/2 + δ⁴/24 − δ⁶/720.
            let sin_p = madd::<FUSED>(z, madd::<FUSED>(z, -1.0 / 5040.0, 1.0 / 120.0), -1.0 / 6.0);
            let sin_d = madd::<FUSED>(d * z, sin_p, d);
            let cos_m1 = z * madd::<FUSED>(z, madd::<FUSED>(z, -1.0 / 720.0, 1.0 / 24.0), -0.5);
            let (c, s) = (anchor.cos[j], anchor.sin[j]);
            out.cos[j] = c + madd::<FUSED>(c, cos_m1, -(s * sin_d));
            out.sin[j] = s + madd::<FUSED>(s, cos_m1, c * sin_d);
        }
        Some(out)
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

/// The last trigonometry computed in full, from which nearby angles' is carried
/// ([`Trig::rotated`]). Starts empty (NaN angles: nothing is near it).
#[derive(Clone, Copy, Debug)]
pub struct TrigAnchor {
    /// The angles (lane 7 zero).
    pub theta: [f64; TRIG_LANES],
    /// Their trigonometry.
    pub trig: Trig,
}

impl Default for TrigAnchor {
    fn default() -> Self {
        Self {
            theta: [f64::NAN; TRIG_LANES],
            trig: Trig::PADDING,
        }
    }
}

impl TrigAnchor {
    /// The trigonometry of `theta`: carried from the anchor if it is near, else computed in
    /// full, and the anchor moved there.
    #[inline(always)]
    #[doc(hidden)]
    pub fn trig_of<const FUSED: bool>(&mut self, theta: &crate::math::Vector<N_SEG>) -> Trig {
        if let Some(trig) = Trig::rotated::<FUSED>(&self.trig, &self.theta, theta) {
            return trig;
        }
        let trig = Trig::new_portable::<FUSED>(theta);
        self.theta = std::array::from_fn(|j| if j < N_SEG { theta[j] } else { 0.0 });
        self.trig = trig;
        trig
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vector;
    use crate::onyshko_winter::fixtures::SplitMix;

    /// Worst |carried − libm| over `n` random anchors in [−50, 50] rad, each carried by
    /// random differences up to the reach (and exactly at it), in both arithmetic variants.
    fn worst_carried_error<const FUSED: bool>(n: usize) -> f64 {
        let mut rng = SplitMix(3);
        let mut worst: f64 = 0.0;
        for i in 0..n {
            let theta_a = Vector::<N_SEG>::from_fn(|_, _| rng.uniform(-50.0, 50.0));
            let mut anchor = TrigAnchor::default();
            let exact = anchor.trig_of::<FUSED>(&theta_a);
            // At the reach, less what rounding θ_a + δ − θ_a may add (≤ an ulp of 50).
            let edge = if i % 2 == 0 { 1.0 } else { -1.0 } * (ROTATION_REACH - 1e-14);
            for k in 0..4 {
                let theta = theta_a.map(|t| {
                    t + if k == 0 {
                        edge
                    } else {
                        rng.uniform(-ROTATION_REACH, ROTATION_REACH)
                    }
                });
                let carried = Trig::rotated::<FUSED>(&anchor.trig, &anchor.theta, &theta)
                    .expect("within reach");
                for j in 0..N_SEG {
                    let (s0, c0) = theta[j].sin_cos();
                    worst = worst
                        .max((carried.sin[j] - s0).abs())
                        .max((carried.cos[j] - c0).abs());
                }
                assert_eq!((carried.cos[7], carried.sin[7]), (1.0, 0.0), "padding");
            }
            assert_eq!(
                exact.cos, anchor.trig.cos,
                "the anchor keeps what it computed"
            );
        }
        worst
    }

    /// Carried trigonometry stays within 3.4e-16 of libm (the full kernel's bound, 2.3e-16,
    /// for the anchor, plus the final rounding of the angle-sum: half an ulp of 1, 1.1e-16;
    /// the truncated series terms, δ⁹/9! and δ⁸/8! at δ = 1/64, are below 1e-19), for both
    /// the portable and the fused arithmetic, 2·10⁴ anchors × 4 angles × 7 lanes each.
    #[test]
    fn carried_trigonometry_matches_libm() {
        let portable = worst_carried_error::<false>(20_000);
        let fused = worst_carried_error::<true>(20_000);
        assert!(portable <= 3.4e-16, "portable {portable:e}");
        assert!(fused <= 3.4e-16, "fused {fused:e}");
        eprintln!("carried trig: worst portable {portable:e}, fused {fused:e}");
    }

    /// Angles beyond the reach, or NaN, are not carried; the anchor then moves to them.
    #[test]
    fn far_or_nan_angles_are_computed_in_full() {
        let theta_a = Vector::<N_SEG>::from_fn(|j, _| 0.3 * j as f64);
        let mut anchor = TrigAnchor::default();
        assert!(Trig::rotated::<false>(&anchor.trig, &anchor.theta, &theta_a).is_none());
        anchor.trig_of::<false>(&theta_a);
        let mut far = theta_a;
        far[6] += 1.01 * ROTATION_REACH;
        assert!(Trig::rotated::<false>(&anchor.trig, &anchor.theta, &far).is_none());
        let mut nan = theta_a;
        nan[2] = f64::NAN;
        assert!(Trig::rotated::<false>(&anchor.trig, &anchor.theta, &nan).is_none());
        let full = anchor.trig_of::<false>(&far);
        assert_eq!(anchor.theta[6], far[6], "moved");
        assert_eq!(full.cos, Trig::new_portable::<false>(&far).cos);
        assert!(anchor.trig_of::<false>(&nan).cos[2].is_nan());
    }
}
