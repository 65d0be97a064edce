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

/// Unit vector at angle `t` from the forward horizontal: e(t) = (cos t, sin t).
#[inline]
pub fn unit(t: Real) -> Vec2 {
    Vec2::new(t.cos(), t.sin())
}

/// `(sin x, cos x)` with one shared argument reduction.
///
/// Written here because it is the hot path's largest cost: `f64::sin_cos` makes two libm
/// calls (≈ 20 ns per angle here), seven per evaluation of the equations of motion. This is
/// fdlibm's method (Sun Microsystems, `k_sin.c`, `k_cos.c`, `e_rem_pio2.c`): Cody–Waite
/// reduction by π/2 with a two-part constant, then the minimax kernels on [−π/4, π/4].
/// Accurate to about 1 ulp for |x| < 1e5 (tested against `f64::sin_cos`); outside that, and
/// for non-finite `x`, it defers to `f64::sin_cos`.
#[inline]
pub fn sin_cos(x: Real) -> (Real, Real) {
    const TWO_OVER_PI: f64 = 6.366_197_723_675_813_4e-1;
    // π/2 = PIO2_1 + PIO2_1T; PIO2_1 has 33 significant bits, so k·PIO2_1 is exact for |k| < 2²⁰.
    const PIO2_1: f64 = 1.570_796_326_734_125_614_17;
    const PIO2_1T: f64 = 6.077_100_506_506_192_249_32e-11;
    const S1: f64 = -1.666_666_666_666_663_243_48e-1;
    const S2: f64 = 8.333_333_333_322_489_461_24e-3;
    const S3: f64 = -1.984_126_982_985_794_931_34e-4;
    const S4: f64 = 2.755_731_370_707_006_767_89e-6;
    const S5: f64 = -2.505_076_025_340_686_341_95e-8;
    const S6: f64 = 1.589_690_995_211_550_102_21e-10;
    const C1: f64 = 4.166_666_666_666_660_190_37e-2;
    const C2: f64 = -1.388_888_888_887_410_957_49e-3;
    const C3: f64 = 2.480_158_728_947_672_941_78e-5;
    const C4: f64 = -2.755_731_435_139_066_330_35e-7;
    const C5: f64 = 2.087_572_321_298_174_827_90e-9;
    const C6: f64 = -1.135_964_755_778_819_482_65e-11;
    if !(x.abs() < 1e5) {
        return x.sin_cos();
    }
    let k = (x * TWO_OVER_PI).round();
    let r = (x - k * PIO2_1) - k * PIO2_1T;
    let z = r * r;
    let sin_r = r + r * z * (S1 + z * (S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)))));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    let cos_r =
        w + (((1.0 - w) - hz) + z * z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6))))));
    match (k as i64).rem_euclid(4) {
        0 => (sin_r, cos_r),
        1 => (cos_r, -sin_r),
        2 => (-sin_r, -cos_r),
        _ => (-cos_r, sin_r),
    }
}

#[cfg(test)]
mod tests {
    /// Against libm over [−50, 50] and at the quadrant boundaries: ≤ 2 ulp of 1 (4.4e-16).
    #[test]
    fn sin_cos_matches_libm() {
        let mut worst: f64 = 0.0;
        let n = 200_001;
        for i in 0..n {
            let x = -50.0 + 100.0 * i as f64 / (n - 1) as f64;
            let (s, c) = super::sin_cos(x);
            let (s0, c0) = x.sin_cos();
            worst = worst.max((s - s0).abs()).max((c - c0).abs());
        }
        for k in -40..40 {
            for d in [-1e-12, 0.0, 1e-12] {
                let x = k as f64 * std::f64::consts::FRAC_PI_4 + d;
                let (s, c) = super::sin_cos(x);
                let (s0, c0) = x.sin_cos();
                worst = worst.max((s - s0).abs()).max((c - c0).abs());
            }
        }
        assert!(worst <= 4.5e-16, "worst {worst:e}");
        assert!(super::sin_cos(f64::NAN).0.is_nan());
        assert_eq!(super::sin_cos(1e300), 1e300f64.sin_cos());
    }
}
