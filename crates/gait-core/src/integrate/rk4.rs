//! The classic fourth-order Runge–Kutta method with a fixed step.
//!
//! Kutta (1901); Hairer–Nørsett–Wanner, *Solving ODEs I*, §II.1, Table 1.2, left:
//!
//! ```text
//!   0  |
//!  1/2 | 1/2                  k1 = f(t, y)
//!  1/2 |  0   1/2             k2 = f(t + h/2, y + h/2 k1)
//!   1  |  0    0    1         k3 = f(t + h/2, y + h/2 k2)
//! -----+--------------------  k4 = f(t + h,   y + h k3)
//!      | 1/6  1/3  1/3  1/6   y_new = y + h (k1 + 2 k2 + 2 k3 + k4)/6     global error O(h⁴)
//! ```

use super::fixed_step::FixedStep;
use super::tableau::ExplicitTableau;

/// The tableau of the classic Runge–Kutta method (Hairer–Nørsett–Wanner Table II.1.2).
pub const RK4_TABLEAU: ExplicitTableau<4> = ExplicitTableau {
    a: [
        [0.0, 0.0, 0.0, 0.0],
        [0.5, 0.0, 0.0, 0.0],
        [0.0, 0.5, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
    ],
    b: [1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0],
    c: [0.0, 0.5, 0.5, 1.0],
};

/// Classic RK4 (Kutta 1901; Hairer–Nørsett–Wanner §II.1) with a fixed step `h` and cubic
/// Hermite dense output on the last step (O(h⁴), consistent with the method).
///
/// Each step costs four evaluations of f: `k1` is f at the end of the previous step.
///
/// ```
/// use gait_core::integrate::{Integrator, Rk4};
/// use gait_core::math::Vector;
///
/// // y' = −y, y(0) = 1, to t = 1 in ten steps.
/// let mut sys = |_t: f64, y: &Vector<1>, dydt: &mut Vector<1>| {
///     *dydt = -*y;
///     Ok(())
/// };
/// let mut rk4 = Rk4::new(0.1)?;
/// rk4.init(&mut sys, 0.0, &Vector::<1>::new(1.0))?;
/// while rk4.t() < 1.0 {
///     rk4.step(&mut sys, 1.0)?;
/// }
/// assert_eq!(rk4.t(), 1.0);
/// assert!((rk4.y()[0] - (-1.0_f64).exp()).abs() < 1e-6);
/// # Ok::<(), gait_core::GaitError>(())
/// ```
#[derive(Debug, Clone)]
pub struct Rk4<const N: usize> {
    core: FixedStep<N>,
}

super::fixed_step::fixed_step_method!(Rk4, RK4_TABLEAU, "RK4");

#[cfg(test)]
mod tests {
    use super::super::tableau::order_conditions::{max_defect, row_sum_defect};
    use super::*;

    /// RK4 satisfies all 8 conditions of order 4 (exactly in binary: 1e-15) and fails order 5.
    #[test]
    fn tableau_has_order_four() {
        let t = RK4_TABLEAU;
        assert!(row_sum_defect(&t.a, &t.c) < 1e-15);
        assert!(max_defect(&t.a, &t.b, &t.c, 4) < 1e-15);
        assert!(max_defect(&t.a, &t.b, &t.c, 5) > 1e-3);
    }
}
