//! The right-hand side y' = f(t, y) that every integrator steps.

use crate::math::Vector;
use crate::Result;

/// A first-order system y' = f(t, y) with a fixed state size `N`.
///
/// For the gait models `y = [q, qd]` (size `2·nq`) and `f` solves the mass-matrix system
/// `M(q) qdd = b(q, qd, tau)`; that solve may fail, so `rhs` is fallible. An `Err` stops the
/// step and is returned unchanged by [`Integrator::step`](super::Integrator::step).
///
/// Closures `FnMut(f64, &Vector<N>, &mut Vector<N>) -> Result<()>` implement this trait.
///
/// ```
/// use gait_core::integrate::OdeSystem;
/// use gait_core::math::Vector;
///
/// // Harmonic oscillator x'' = -x as y = [x, v].
/// let mut sys = |_t: f64, y: &Vector<2>, dydt: &mut Vector<2>| {
///     *dydt = Vector::<2>::new(y[1], -y[0]);
///     Ok(())
/// };
/// let mut dydt = Vector::<2>::zeros();
/// sys.rhs(0.0, &Vector::<2>::new(1.0, 0.0), &mut dydt)?;
/// assert_eq!(dydt, Vector::<2>::new(0.0, -1.0));
/// # Ok::<(), gait_core::GaitError>(())
/// ```
pub trait OdeSystem<const N: usize> {
    /// Writes f(t, y) into `dydt` (size `N`).
    ///
    /// # Errors
    /// Whatever the model reports, e.g. [`GaitError::SingularMassMatrix`](crate::GaitError::SingularMassMatrix).
    fn rhs(&mut self, t: f64, y: &Vector<N>, dydt: &mut Vector<N>) -> Result<()>;

    /// The first time after `t` (s) where f is continuous but not smooth (say a knot of a
    /// spline input, where its highest derivative jumps); `∞` (the default) if there is
    /// none. An adaptive integrator driven by [`integrate_to`](super::integrate_to) ends a
    /// step there instead of stepping across it: its error estimate assumes f is smooth
    /// within a step (Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.6, "discontinuities").
    fn breakpoint_after(&self, t: f64) -> f64 {
        let _ = t;
        f64::INFINITY
    }

    /// Told by [`integrate_to`](super::integrate_to) after every accepted step, before the
    /// event functions are evaluated at its end: `dydt` is f(t, y) there, as the integrator
    /// computed it. A system may keep what its event functions will ask at that point (the
    /// 7-segment model keeps θ̈ rather than caching every stage's); the default does nothing.
    fn accepted(&mut self, t: f64, y: &Vector<N>, dydt: &Vector<N>) {
        let _ = (t, y, dydt);
    }
}

impl<F, const N: usize> OdeSystem<N> for F
where
    F: FnMut(f64, &Vector<N>, &mut Vector<N>) -> Result<()>,
{
    #[inline]
    fn rhs(&mut self, t: f64, y: &Vector<N>, dydt: &mut Vector<N>) -> Result<()> {
        self(t, y, dydt)
    }
}
