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

