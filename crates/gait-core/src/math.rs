//! Scalar and fixed-size linear-algebra aliases.

/// The scalar type.
pub type Real = f64;
/// A fixed-size column vector.
pub type Vector<const N: usize> = nalgebra::SVector<Real, N>;
/// A fixed-size matrix.
pub type Matrix<const R: usize, const C: usize> = nalgebra::SMatrix<Real, R, C>;
/// A point or vector in the sagittal plane (x forward, y up).
pub type Vec2 = nalgebra::Vector2<Real>;

/// Standard gravity used by Table A1 of Onyshko & Winter (m/s²).
pub const G_TABLE_A1: Real = 9.807;

/// Whether two vectors hold the same values (`==` on every component, so never for NaN),
/// compared without early exit: one vector compare per register instead of a branch per
/// component (the evaluation caches compare a state at every look-up). `a` is compared
/// with the first `M` components of `b` (`M ≤ N`, checked at compile time).
#[inline]
pub fn same_values<const M: usize, const N: usize>(a: &Vector<M>, b: &Vector<N>) -> bool {
    const { assert!(M <= N) };
    a.iter()
        .zip(b.iter())
        .fold(true, |same, (x, y)| same & (x == y))
}
/// Unit vector at angle `t` from the forward horizontal: e(t) = (cos t, sin t).
#[inline]
pub fn unit(t: Real) -> Vec2 {
    Vec2::new(t.cos(), t.sin())
}

/// Whether the CPU has AVX2 and FMA (x86-64; detected once by `std`, then a load and a
/// test; every AVX2 CPU made has FMA too). The hot paths that are worth it
/// ([`crate::onyshko_winter::OnyshkoWinter::accelerations_trig`],
/// [`crate::onyshko_winter::chain::Trig::new`]) are compiled twice and pick a variant with
/// it; the wheel and the library stay runnable on any x86-64.
#[cfg(target_arch = "x86_64")]
#[inline]
pub fn has_avx2_fma() -> bool {
    std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
}

/// `a·b + c`: one fused multiply-add (a single rounding) when `FUSED`, else a product and a
/// sum. The hot paths take `FUSED` as a parameter: `true` only inside functions compiled
/// with the `fma` target feature, where it is one instruction (elsewhere `mul_add` would be
/// a slow library call). Rust never fuses by itself, so each variant's arithmetic is what
/// its source says.
#[inline(always)]
pub fn madd<const FUSED: bool>(a: Real, b: Real, c: Real) -> Real {
    if FUSED {
        a.mul_add(b, c)
    } else {
        a * b + c
    }
}

/// `(sin x, cos x)` with one shared argument reduction.
///
/// Written here because the seven `sin_cos` calls are the largest single cost of an
/// equations-of-motion evaluation (glibc's `sincos`: ≈ 170 instructions each; this: ≈ 40,
/// measured ≈ 17 % less time for the seven). It is fdlibm's method (Sun Microsystems,
/// `e_rem_pio2.c`, `k_sin.c`, `k_cos.c`): Cody–Waite reduction by π/2 with a two-part
/// constant (round-to-nearest by the 1.5·2⁵² shift), then the minimax kernels on
/// [−π/4, π/4]. Within 1.2e-16 of libm on [−50, 50] (tested); for |x| ≥ 1e5 and non-finite
/// `x` it defers to `f64::sin_cos`.
#[inline]
pub fn sin_cos(x: Real) -> (Real, Real) {
    if x.is_nan() || x.abs() >= 1e5 {
        return x.sin_cos();
    }
    let (s, c) = sin_cos_reduced::<false>(x);
    (Real::from_bits(s), Real::from_bits(c))
}

/// [`sin_cos`] of every element, bitwise the same values. The kernel has no branch per
/// element (the quadrant is applied by bit masks), so the compiler evaluates the elements
/// side by side in vector registers: the seven angles of a model evaluation cost about half
/// of seven scalar calls. Falls back to the scalar calls if any element is NaN or
/// `|x| ≥ 1e5`.
#[inline(always)]
pub fn sin_cos_array<const N: usize>(x: &[Real; N]) -> ([Real; N], [Real; N]) {
    sin_cos_array_with::<false, N>(x)
}

/// [`sin_cos_array`] with the kernels' multiply-adds fused when `FUSED` (see [`madd`]):
/// within an ulp or two of the unfused values (tested against libm), and shorter chains of
/// dependent operations.
#[inline(always)]
pub fn sin_cos_array_with<const FUSED: bool, const N: usize>(
    x: &[Real; N],
) -> ([Real; N], [Real; N]) {
    let mut sin = [0.0; N];
    let mut cos = [0.0; N];
    if x.iter().any(|v| v.is_nan() || v.abs() >= 1e5) {
        for i in 0..N {
            (sin[i], cos[i]) = sin_cos(x[i]);
        }
        return (sin, cos);
    }
    for i in 0..N {
        let (s, c) = sin_cos_reduced::<FUSED>(x[i]);
        sin[i] = Real::from_bits(s);
        cos[i] = Real::from_bits(c);
    }
    (sin, cos)
}

/// The kernel of [`sin_cos`] for a finite `|x| < 1e5`: the bit patterns of (sin x, cos x).
#[inline(always)]
fn sin_cos_reduced<const FUSED: bool>(x: Real) -> (u64, u64) {
    const TWO_OVER_PI: f64 = std::f64::consts::FRAC_2_PI;
    const PIO2_1: f64 = 1.570_796_326_734_125_6;
    const PIO2_1T: f64 = 6.077_100_506_506_192e-11;
    const ROUND: f64 = 6_755_399_441_055_744.0; // 1.5 · 2⁵²
    const S1: f64 = -1.666_666_666_666_663_2e-1;
    const S2: f64 = 8.333_333_333_322_49e-3;
    const S3: f64 = -1.984_126_982_985_795e-4;
    const S4: f64 = 2.755_731_370_707_006_8e-6;
    const S5: f64 = -2.505_076_025_340_686_3e-8;
    const S6: f64 = 1.589_690_995_211_55e-10;
    const C1: f64 = 4.166_666_666_666_66e-2;
    const C2: f64 = -1.388_888_888_887_411e-3;
    const C3: f64 = 2.480_158_728_947_673e-5;
    const C4: f64 = -2.755_731_435_139_066_3e-7;
    const C5: f64 = 2.087_572_321_298_175e-9;
    const C6: f64 = -1.135_964_755_778_819_5e-11;
    let shifted = x * TWO_OVER_PI + ROUND;
    // The low bits of the shifted mantissa are the quadrant k mod 4 (two's complement).
    let quadrant = shifted.to_bits();
    let k = shifted - ROUND;
    // k·PIO2_1 is exact (PIO2_1 has 33 significant bits), so fusing the first product
    // changes nothing; the second is the small correction.
    let r = madd::<FUSED>(-k, PIO2_1T, madd::<FUSED>(-k, PIO2_1, x));
    let z = r * r;
    let horner = |c: [f64; 6]| {
        let p = madd::<FUSED>(z, c[5], c[4]);
        let p = madd::<FUSED>(z, p, c[3]);
        let p = madd::<FUSED>(z, p, c[2]);
        let p = madd::<FUSED>(z, p, c[1]);
        madd::<FUSED>(z, p, c[0])
    };
    let sin_r = madd::<FUSED>(r * z, horner([S1, S2, S3, S4, S5, S6]), r);
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    let cos_r = w + madd::<FUSED>(z * z, horner([C1, C2, C3, C4, C5, C6]), (1.0 - w) - hz);
    // Odd quadrant: (sin, cos) = (cos_r, −sin_r); quadrants 2 and 3: both negated.
    let odd = 0u64.wrapping_sub(quadrant & 1);
    let (sin_bits, cos_bits) = (sin_r.to_bits(), cos_r.to_bits());
    let neg_sin_bits = (-sin_r).to_bits();
    let flip = (quadrant & 2) << 62;
    (
        ((sin_bits & !odd) | (cos_bits & odd)) ^ flip,
        ((cos_bits & !odd) | (neg_sin_bits & odd)) ^ flip,
    )
}

#[cfg(test)]
mod tests {
    /// Against libm over [−50, 50] (2·10⁵ points) and at the octant boundaries: ≤ 2.3e-16.
    #[test]
    fn sin_cos_matches_libm() {
        let mut worst: f64 = 0.0;
        let n = 200_001;
        for i in 0..n {
            let x = -50.0 + 100.0 * f64::from(i) / f64::from(n - 1);
            let (s, c) = super::sin_cos(x);
            let (s0, c0) = x.sin_cos();
            worst = worst.max((s - s0).abs()).max((c - c0).abs());
        }
        for k in -40..40 {
            for d in [-1e-12, 0.0, 1e-12] {
                let x = f64::from(k) * std::f64::consts::FRAC_PI_4 + d;
                let (s, c) = super::sin_cos(x);
                let (s0, c0) = x.sin_cos();
                worst = worst.max((s - s0).abs()).max((c - c0).abs());
            }
        }
        assert!(worst <= 2.3e-16, "worst {worst:e}");
        assert!(super::sin_cos(f64::NAN).0.is_nan());
        assert_eq!(super::sin_cos(1e300), 1e300f64.sin_cos());
    }

    /// The fused kernel (as the AVX2 + FMA build runs it; `mul_add` is exact everywhere)
    /// is as close to libm as the unfused one, over [−50, 50] (2·10⁵ points).
    #[test]
    fn fused_sin_cos_matches_libm() {
        let n = 200_001;
        let mut worst: f64 = 0.0;
        for i in 0..n / 8 {
            let x: [f64; 8] = std::array::from_fn(|k| {
                -50.0 + 100.0 * f64::from(i * 8 + k as i32) / f64::from(n - 1)
            });
            let (s, c) = super::sin_cos_array_with::<true, 8>(&x);
            for k in 0..8 {
                let (s0, c0) = x[k].sin_cos();
                worst = worst.max((s[k] - s0).abs()).max((c[k] - c0).abs());
            }
        }
        assert!(worst <= 2.3e-16, "worst {worst:e}");
    }

    /// The branch-free array form gives bitwise the scalar values, also on the fallback
    /// (NaN, ±∞, |x| ≥ 1e5) and at ±0.
    #[test]
    fn sin_cos_array_is_bitwise_the_scalar() {
        let mut x = [0.0f64; 7];
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        for round in 0..20_000 {
            for v in &mut x {
                state = state
                    .wrapping_mul(6_364_136_223_846_793_005)
                    .wrapping_add(1);
                *v = ((state >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 100.0;
            }
            if round % 1000 == 1 {
                x[round % 7] = [f64::NAN, f64::INFINITY, 2e5, -0.0][round / 1000 % 4];
            }
            if round == 2 {
                x = [
                    0.0,
                    -0.0,
                    1e-300,
                    -1e-300,
                    std::f64::consts::FRAC_PI_4,
                    1e5 - 1.0,
                    -3.0,
                ];
            }
            let (s, c) = super::sin_cos_array(&x);
            for i in 0..7 {
                let (s0, c0) = super::sin_cos(x[i]);
                assert_eq!(s[i].to_bits(), s0.to_bits(), "sin {}", x[i]);
                assert_eq!(c[i].to_bits(), c0.to_bits(), "cos {}", x[i]);
            }
        }
    }
}
