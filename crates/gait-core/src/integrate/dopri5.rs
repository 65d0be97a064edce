//! The adaptive Dormand–Prince 5(4) method with FSAL, error control and dense output.
//!
//! Dormand, J. R. & Prince, P. J. (1980), "A family of embedded Runge–Kutta formulae",
//! *J. Comput. Appl. Math.* 6, 19–26. Implementation after Hairer, Nørsett & Wanner,
//! *Solving Ordinary Differential Equations I* (2nd ed., 1993): tableau Table II.5.2, error
//! norm and step-size control §II.4, eqs. (4.10)–(4.13), starting step §II.4, dense output
//! §II.6, and their code `dopri5.f` (PI "Lund" stabilisation, `CONTD5`).
//!
//! | code        | HNW symbol    | meaning                                                       |
//! |-------------|---------------|---------------------------------------------------------------|
//! | `k[i]`      | `k_{i+1}`     | stage derivatives; `k[6] = f(t+h, y1)` is the next `k[0]` (FSAL) |
//! | `y1`        | `y_1`         | 5th-order solution, propagated (local extrapolation)          |
//! | `e`         | `b_i − b̂_i`   | error weights: `err_i = h Σ e_j k_j[i]`                       |
//! | `sk`        | `sc_i`        | `atol + rtol · max(abs(y0_i), abs(y1_i))`                     |
//! | `err`       | `err`         | `sqrt(1/N Σ (err_i / sk_i)²)`, accept when ≤ 1                |
//! | `d`         | `d_i`         | dense-output weights of the 4th-order interpolant             |
//!
//! Step-size control (`dopri5.f`, β = 0.04 by default; β = 0 is the classic I controller):
//!
//! ```text
//! h_new = h · clamp( safety · err^(−(1/5 − 0.75 β)) · err_old^β ,  fac_min, fac_max )
//! ```
//!
//! with a rejected step retried at `h · max(fac_min, safety · err^(−(1/5 − 0.75 β)))` and no
//! growth right after a rejection.

use serde::{Deserialize, Serialize};

use super::integrator::{all_finite, check_in_step, check_t_max, initial_derivative, not_ready};
use super::tableau::{weighted_sum, ExplicitTableau};
use super::{DenseOutput, Integrator, OdeSystem, Stats, StepOutcome};
use crate::math::Vector;
use crate::{GaitError, Result};

/// The DOPRI5 coefficients: the 7-stage tableau (its last row equals `b`, which makes the
/// method FSAL), the error weights and the dense-output weights.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dopri5Tableau {
    /// `A`, `b` (5th order) and `c` (Hairer–Nørsett–Wanner Table II.5.2).
    pub rk: ExplicitTableau<7>,
    /// `b_i − b̂_i`, the 5th-order minus the embedded 4th-order weights (`dopri5.f` `E1…E7`).
    pub e: [f64; 7],
    /// Dense-output weights `d_i` of `dopri5.f` (`D1…D7`), after Shampine (1986).
    pub d: [f64; 7],
}

/// Dormand & Prince (1980) 5(4), as in Hairer–Nørsett–Wanner Table II.5.2 and `dopri5.f`.
#[allow(clippy::unreadable_literal)] // digits as printed in `dopri5.f`
pub const DOPRI5_TABLEAU: Dopri5Tableau = Dopri5Tableau {
    rk: ExplicitTableau {
        a: [
            [0.0; 7],
            [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0, 0.0],
            [
                19372.0 / 6561.0,
                -25360.0 / 2187.0,
                64448.0 / 6561.0,
                -212.0 / 729.0,
                0.0,
                0.0,
                0.0,
            ],
            [
                9017.0 / 3168.0,
                -355.0 / 33.0,
                46732.0 / 5247.0,
                49.0 / 176.0,
                -5103.0 / 18656.0,
                0.0,
                0.0,
            ],
            [
                35.0 / 384.0,
                0.0,
                500.0 / 1113.0,
                125.0 / 192.0,
                -2187.0 / 6784.0,
                11.0 / 84.0,
                0.0,
            ],
        ],
        b: [
            35.0 / 384.0,
            0.0,
            500.0 / 1113.0,
            125.0 / 192.0,
            -2187.0 / 6784.0,
            11.0 / 84.0,
            0.0,
        ],
        c: [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0],
    },
    e: [
        71.0 / 57600.0,
        0.0,
        -71.0 / 16695.0,
        71.0 / 1920.0,
        -17253.0 / 339200.0,
        22.0 / 525.0,
        -1.0 / 40.0,
    ],
    d: [
        -12715105075.0 / 11282082432.0,
        0.0,
        87487479700.0 / 32700410799.0,
        -10690763975.0 / 1880347072.0,
        701980252875.0 / 199316789632.0,
        -1453857185.0 / 822651844.0,
        69997945.0 / 29380423.0,
    ],
};

/// Options of [`Dopri5`]. Build with `Dopri5Options::default().rtol(..).atol(..)`; the
/// defaults are those of `dopri5.f` except the tolerances.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Dopri5Options {
    /// Relative tolerance, ≥ 0. Default `1e-6`.
    pub rtol: f64,
    /// Absolute tolerance, > 0, in the units of `y` (rad and rad/s for the gait models).
    /// Default `1e-9`.
    pub atol: f64,
    /// First trial step (s); `None` picks one (Hairer–Nørsett–Wanner §II.4). Default `None`.
    pub h_init: Option<f64>,
    /// Smallest step (s) before [`StepOutcome::StepSizeTooSmall`]; `10 ε |t|` is always the
    /// floor. Default `0`.
    pub h_min: f64,
    /// Largest step (s); `None` for no bound. Bound it by the shortest time between two
    /// crossings of an event function, or a crossing pair may be missed. Default `None`.
    pub h_max: Option<f64>,
    /// Safety factor of the controller, in (0, 1]. Default `0.9`.
    pub safety: f64,
    /// Smallest step ratio `h_new / h`, in (0, 1]. Default `0.2`.
    pub fac_min: f64,
    /// Largest step ratio `h_new / h`, ≥ 1. Default `10`.
    pub fac_max: f64,
    /// Exponent β of the PI (Lund) stabilisation, in [0, 0.2]; 0 gives the I controller.
    /// Default `0.04`.
    pub beta: f64,
    /// Trial steps allowed per `init` before [`StepOutcome::MaxStepsReached`]. Default `100_000`.
    pub max_steps: u64,
    /// `Some(h)`: fixed step `h` (s), no error control (for convergence studies). Default `None`.
    pub fixed_step: Option<f64>,
    /// End steps at the system's breakpoints ([`OdeSystem::breakpoint_after`], e.g. the
    /// knots of a spline input) when driven by [`integrate_to`](super::integrate_to). Default
    /// `true`; ignored with `fixed_step`.
    #[serde(default = "yes")]
    pub stop_at_breakpoints: bool,
}

fn yes() -> bool {
    true
}

impl Default for Dopri5Options {
    fn default() -> Self {
        Self {
            rtol: 1e-6,
            atol: 1e-9,
            h_init: None,
            h_min: 0.0,
            h_max: None,
            safety: 0.9,
            fac_min: 0.2,
            fac_max: 10.0,
            beta: 0.04,
            max_steps: 100_000,
            fixed_step: None,
            stop_at_breakpoints: true,
        }
    }
}

macro_rules! setter {
    ($(#[$doc:meta] $name:ident: $ty:ty),* $(,)?) => {
        $(
            #[$doc]
            #[must_use]
            pub fn $name(mut self, $name: $ty) -> Self {
                self.$name = $name;
                self
            }
        )*
    };
}

impl Dopri5Options {
    setter! {
        /// Sets [`rtol`](Dopri5Options::rtol).
        rtol: f64,
        /// Sets [`atol`](Dopri5Options::atol).
        atol: f64,
        /// Sets [`h_init`](Dopri5Options::h_init).
        h_init: Option<f64>,
        /// Sets [`h_min`](Dopri5Options::h_min).
        h_min: f64,
        /// Sets [`h_max`](Dopri5Options::h_max).
        h_max: Option<f64>,
        /// Sets [`safety`](Dopri5Options::safety).
        safety: f64,
        /// Sets [`fac_min`](Dopri5Options::fac_min).
        fac_min: f64,
        /// Sets [`fac_max`](Dopri5Options::fac_max).
        fac_max: f64,
        /// Sets [`beta`](Dopri5Options::beta).
        beta: f64,
        /// Sets [`max_steps`](Dopri5Options::max_steps).
        max_steps: u64,
        /// Sets [`stop_at_breakpoints`](Dopri5Options::stop_at_breakpoints).
        stop_at_breakpoints: bool,
        /// Sets [`fixed_step`](Dopri5Options::fixed_step).
        fixed_step: Option<f64>,
    }

    /// Checks every option against its documented range.
    ///
    /// # Errors
    /// `InvalidArgument` naming the first option out of range.
    pub fn validate(&self) -> Result<()> {
        fn bad(name: &'static str, allowed: &str, got: impl std::fmt::Display) -> GaitError {
            GaitError::invalid_argument(name, format!("must be {allowed}, got {got}"))
        }
        let positive = |x: f64| x.is_finite() && x > 0.0;
        if !(self.rtol.is_finite() && self.rtol >= 0.0) {
            return Err(bad("rtol", "finite and ≥ 0", self.rtol));
        }
        if !positive(self.atol) {
            return Err(bad("atol", "positive and finite", self.atol));
        }
        if let Some(h) = self.h_init {
            if !positive(h) {
                return Err(bad("h_init", "positive and finite", h));
            }
        }
        if !(self.h_min.is_finite() && self.h_min >= 0.0) {
            return Err(bad("h_min", "finite and ≥ 0", self.h_min));
        }
        if let Some(h) = self.h_max {
            if !(positive(h) && h >= self.h_min) {
                return Err(bad("h_max", "positive, finite and ≥ h_min", h));
            }
        }
        if !(self.safety > 0.0 && self.safety <= 1.0) {
            return Err(bad("safety", "in (0, 1]", self.safety));
        }
        if !(self.fac_min > 0.0 && self.fac_min <= 1.0) {
            return Err(bad("fac_min", "in (0, 1]", self.fac_min));
        }
        if !(self.fac_max.is_finite() && self.fac_max >= 1.0) {
            return Err(bad("fac_max", "finite and ≥ 1", self.fac_max));
        }
        if !(0.0..=0.2).contains(&self.beta) {
            return Err(bad("beta", "in [0, 0.2]", self.beta));
        }
        if self.max_steps == 0 {
            return Err(bad("max_steps", "≥ 1", self.max_steps));
        }
        if let Some(h) = self.fixed_step {
            if !positive(h) {
                return Err(bad("fixed_step", "positive and finite", h));
            }
        }
        Ok(())
    }
}

/// Dense output of the last accepted step, `dopri5.f` `CONT`:
///
/// ```text
/// u(θ) = r0 + θ (r1 + (1−θ) (r2 + θ (r3 + (1−θ) r4))),   θ = (t − t_old)/h
/// r0 = y0   r1 = y1 − y0   r2 = h k1 − r1   r3 = r1 − h k7 − r2   r4 = h Σ d_i k_i
/// ```
#[derive(Debug, Clone, Copy)]
struct DenseStep<const N: usize> {
    t_old: f64,
    t_new: f64,
    h: f64,
    y_new: Vector<N>,
    r: [Vector<N>; 5],
}

impl<const N: usize> DenseStep<N> {
    fn eval(&self, t: f64) -> Vector<N> {
        if t == self.t_new {
            return self.y_new;
        }
        let th = (t - self.t_old) / self.h;
        let th1 = 1.0 - th;
        let [r0, r1, r2, r3, r4] = &self.r;
        let inner = r3 + r4 * th1;
        let inner = r2 + inner * th;
        let inner = r1 + inner * th1;
        r0 + inner * th
    }
}

/// The adaptive Dormand–Prince 5(4) integrator (Dormand & Prince 1980; Hairer–Nørsett–Wanner
/// §II.4–II.6): FSAL (six evaluations of f per step), Hairer's error norm and PI step-size
/// control, and dense output of order 4 on the last accepted step.
///
/// ```
/// use gait_core::integrate::{Dopri5, Dopri5Options, DenseOutput, Integrator, StepOutcome};
/// use gait_core::math::Vector;
///
/// // Harmonic oscillator: x = cos t.
/// let mut sys = |_t: f64, y: &Vector<2>, dydt: &mut Vector<2>| {
///     *dydt = Vector::<2>::new(y[1], -y[0]);
///     Ok(())
/// };
/// let mut solver = Dopri5::new(Dopri5Options::default().rtol(1e-10).atol(1e-12))?;
/// solver.init(&mut sys, 0.0, &Vector::<2>::new(1.0, 0.0))?;
/// while solver.t() < 3.0 {
///     match solver.step(&mut sys, 3.0)? {
///         StepOutcome::Accepted { t_old, t_new } => {
///             let t_mid = 0.5 * (t_old + t_new);
///             assert!((solver.interpolate(t_mid)?[0] - t_mid.cos()).abs() < 1e-8);
///         }
///         other => panic!("{other:?}"),
///     }
/// }
/// assert!((solver.y()[0] - 3.0_f64.cos()).abs() < 1e-9);
/// # Ok::<(), gait_core::GaitError>(())
/// ```
#[derive(Debug, Clone)]
pub struct Dopri5<const N: usize> {
    opts: Dopri5Options,
    t: f64,
    y: Vector<N>,
    /// f(t, y), the first stage of the next step (FSAL).
    f: Vector<N>,
    /// Next trial step (s).
    h: f64,
    /// `err` of the last accepted step, for the PI controller (`FACOLD`).
    err_old: f64,
    /// Whether the previous trial was rejected (then the step may not grow).
    rejected_last: bool,
    /// Trial steps since `init`.
    n_steps: u64,
    ready: bool,
    dense: Option<DenseStep<N>>,
    stats: Stats,
}

impl<const N: usize> Dopri5<N> {
    /// A new integrator; call [`Integrator::init`] before stepping.
    ///
    /// # Errors
    /// `InvalidArgument` if an option is out of range ([`Dopri5Options::validate`]).
    pub fn new(opts: Dopri5Options) -> Result<Self> {
        opts.validate()?;
        Ok(Self {
            opts,
            t: 0.0,
            y: Vector::zeros(),
            f: Vector::zeros(),
            h: 0.0,
            err_old: 1e-4,
            rejected_last: false,
            n_steps: 0,
            ready: false,
            dense: None,
            stats: Stats::default(),
        })
    }

    /// The options.
    #[must_use]
    pub fn options(&self) -> &Dopri5Options {
        &self.opts
    }

    /// The next trial step size (s); after `init`, the starting step.
    #[must_use]
    pub fn h_next(&self) -> f64 {
        self.h
    }

    /// Hairer's error norm `sqrt(1/N Σ (e_i / sk_i)²)`, `sk_i = atol + rtol max(|y0_i|, |y1_i|)`.
    fn error_norm(&self, e: &Vector<N>, y0: &Vector<N>, y1: &Vector<N>) -> f64 {
        let sum: f64 = (0..N)
            .map(|i| {
                let sk = self.opts.atol + self.opts.rtol * y0[i].abs().max(y1[i].abs());
                (e[i] / sk).powi(2)
            })
            .sum();
        (sum / N.max(1) as f64).sqrt()
    }

    /// Starting step, Hairer–Nørsett–Wanner §II.4 ("starting step size"), with RMS norms:
    /// `h0 = 0.01 ‖y0‖/‖f0‖`, one Euler step to estimate `‖y''‖`, then
    /// `h = min(100 h0, (0.01 / max(‖f0‖, ‖y''‖))^(1/5))`.
    fn initial_step<S: OdeSystem<N> + ?Sized>(&mut self, sys: &mut S) -> Result<f64> {
        let h_max = self.opts.h_max.unwrap_or(f64::INFINITY);
        let rms = |v: &Vector<N>| -> f64 {
            let sum: f64 = (0..N)
                .map(|i| (v[i] / (self.opts.atol + self.opts.rtol * self.y[i].abs())).powi(2))
                .sum();
            (sum / N.max(1) as f64).sqrt()
        };
        let d0 = rms(&self.y);
        let d1 = rms(&self.f);
        let h0 = if d0 < 1e-5 || d1 < 1e-5 {
            1e-6
        } else {
            0.01 * d0 / d1
        }
        .min(h_max);
        let y1 = self.y + self.f * h0;
        let mut f1 = Vector::zeros();
        sys.rhs(self.t + h0, &y1, &mut f1)?;
        self.stats.n_rhs += 1;
        let d2 = rms(&(f1 - self.f)) / h0;
        let d12 = d1.max(d2);
        let h1 = if !d12.is_finite() {
            h0
        } else if d12 <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            (0.01 / d12).powf(0.2)
        };
        Ok((100.0 * h0).min(h1).min(h_max))
    }
}

impl<const N: usize> DenseOutput<N> for Dopri5<N> {
    fn last_step(&self) -> Option<(f64, f64)> {
        self.dense.as_ref().map(|d| (d.t_old, d.t_new))
    }

    fn interpolate(&self, t: f64) -> Result<Vector<N>> {
        let d = self
            .dense
            .as_ref()
            .ok_or_else(|| not_ready("interpolate"))?;
        // The step's end first (what `eval` returns there): the event checks ask for it at
        // every step.
        if t == d.t_new {
            return Ok(d.y_new);
        }
        check_in_step(t, d.t_old, d.t_new)?;
        Ok(d.eval(t))
    }
}

impl<const N: usize> Integrator<N> for Dopri5<N> {
    fn init<S: OdeSystem<N> + ?Sized>(
        &mut self,
        sys: &mut S,
        t0: f64,
        y0: &Vector<N>,
    ) -> Result<()> {
        self.ready = false;
        self.dense = None;
        let f0 = initial_derivative(sys, t0, y0, &mut self.stats)?;
        self.t = t0;
        self.y = *y0;
        self.f = f0;
        self.err_old = 1e-4;
        self.rejected_last = false;
        self.n_steps = 0;
        self.h = match (self.opts.fixed_step, self.opts.h_init) {
            (Some(h), _) => h,
            (None, Some(h)) => h.min(self.opts.h_max.unwrap_or(f64::INFINITY)),
            (None, None) => self.initial_step(sys)?,
        };
        self.ready = true;
        Ok(())
    }

    fn step<S: OdeSystem<N> + ?Sized>(&mut self, sys: &mut S, t_max: f64) -> Result<StepOutcome> {
        if !self.ready {
            return Err(not_ready("step"));
        }
        check_t_max(self.t, t_max)?;
        let tab = &DOPRI5_TABLEAU;
        let o = self.opts;
        let expo = 0.2 - 0.75 * o.beta;
        let h_max = o.h_max.unwrap_or(f64::INFINITY);
        let mut last_was_non_finite = false;
        loop {
            let h_proposed = self.h.min(h_max);
            // Hairer's `0.1 |h| ≤ ε |t|` test, with a floor above zero for t = 0.
            let h_floor = o
                .h_min
                .max(10.0 * f64::EPSILON * self.t.abs())
                .max(f64::MIN_POSITIVE);
            if o.fixed_step.is_none() && h_proposed < h_floor {
                return Ok(if last_was_non_finite {
                    StepOutcome::NonFinite {
                        t: self.t,
                        h: h_proposed,
                    }
                } else {
                    StepOutcome::StepSizeTooSmall {
                        t: self.t,
                        h: h_proposed,
                    }
                });
            }
            if self.n_steps >= o.max_steps {
                return Ok(StepOutcome::MaxStepsReached { t: self.t });
            }
            self.n_steps += 1;
            // Hairer: stretch the last step by up to 1 % to land on t_max.
            let clipped = self.t + 1.01 * h_proposed >= t_max;
            let h = if clipped { t_max - self.t } else { h_proposed };

            let mut k = [Vector::<N>::zeros(); 7];
            k[0] = self.f;
            for i in 1..6 {
                tab.rk.eval_stage(i, sys, self.t, &self.y, h, &mut k)?;
            }
            let y1 = weighted_sum(&self.y, h, &tab.rk.b, &k);
            let t_new = if clipped { t_max } else { self.t + h };
            sys.rhs(t_new, &y1, &mut k[6])?;
            self.stats.n_rhs += 6;

            let err = if o.fixed_step.is_some() {
                0.0
            } else {
                let e = weighted_sum(&Vector::zeros(), h, &tab.e, &k);
                self.error_norm(&e, &self.y, &y1)
            };
            let finite = err.is_finite() && all_finite(&y1) && all_finite(&k[6]);
            if !finite {
                self.stats.n_rejected += 1;
                if o.fixed_step.is_some() {
                    return Ok(StepOutcome::NonFinite { t: self.t, h });
                }
                last_was_non_finite = true;
                self.rejected_last = true;
                self.h = h * o.fac_min;
                continue;
            }
            last_was_non_finite = false;
            let fac = err.powf(expo);
            if err > 1.0 {
                // Rejected: shrink, at most by fac_min.
                self.stats.n_rejected += 1;
                self.rejected_last = true;
                self.h = h / (1.0 / o.fac_min).min(fac / o.safety);
                continue;
            }

            // Accepted.
            let dy = y1 - self.y;
            let bspl = k[0] * h - dy;
            let r3 = dy - k[6] * h - bspl;
            let r4 = weighted_sum(&Vector::zeros(), h, &tab.d, &k);
            self.dense = Some(DenseStep {
                t_old: self.t,
                t_new,
                h,
                y_new: y1,
                r: [self.y, dy, bspl, r3, r4],
            });
            let t_old = self.t;
            self.t = t_new;
            self.y = y1;
            self.f = k[6];
            self.stats.n_accepted += 1;

            if o.fixed_step.is_none() {
                let ratio =
                    (o.safety / fac * self.err_old.powf(o.beta)).clamp(o.fac_min, o.fac_max);
                let mut h_new = h * ratio;
                if self.rejected_last {
                    h_new = h_new.min(h);
                }
                // A step cut short to reach t_max says nothing against the step before it.
                if clipped {
                    h_new = h_new.max(h_proposed);
                }
                self.h = h_new;
                self.err_old = err.max(1e-4);
            }
            self.rejected_last = false;
            return Ok(StepOutcome::Accepted { t_old, t_new });
        }
    }

    fn t(&self) -> f64 {
        self.t
    }

    fn y(&self) -> &Vector<N> {
        &self.y
    }

    fn derivative(&self) -> &Vector<N> {
        &self.f
    }

    fn stats(&self) -> Stats {
        self.stats
    }

    /// [`Dopri5Options::stop_at_breakpoints`], unless the step size is fixed.
    fn stops_at_breakpoints(&self) -> bool {
        self.opts.stop_at_breakpoints && self.opts.fixed_step.is_none()
    }
}

#[cfg(test)]
mod tests {
    use super::super::tableau::order_conditions::{max_defect, row_sum_defect};
    use super::*;

    /// Transcription check of the constants: `b` has order 5 and `b̂ = b − e` order 4 (all 17
    /// and 8 rooted-tree conditions, to 1e-14: sums of a few O(10) rationals rounded to f64),
    /// and row 7 of `A` is `b` (FSAL). The dense weights `d` are checked by the O(h⁵)
    /// mid-step test in `integrate::tests`.
    #[test]
    fn tableau_satisfies_order_conditions() {
        let t = DOPRI5_TABLEAU;
        assert!(row_sum_defect(&t.rk.a, &t.rk.c) < 1e-14);
        assert!(max_defect(&t.rk.a, &t.rk.b, &t.rk.c, 5) < 1e-14);
        let mut b_hat = t.rk.b;
        for (bh, e) in b_hat.iter_mut().zip(&t.e) {
            *bh -= e;
        }
        assert!(max_defect(&t.rk.a, &b_hat, &t.rk.c, 4) < 1e-14);
        assert!(max_defect(&t.rk.a, &b_hat, &t.rk.c, 5) > 1e-5);
        assert_eq!(t.rk.a[6], t.rk.b);
        assert!(t.e.iter().sum::<f64>().abs() < 1e-15);
    }

    #[test]
    fn rejects_out_of_range_options() {
        let d = Dopri5Options::default();
        let bad = [
            d.rtol(-1.0),
            d.rtol(f64::NAN),
            d.atol(0.0),
            d.h_init(Some(0.0)),
            d.h_min(-1.0),
            d.h_max(Some(0.0)),
            d.h_min(1.0).h_max(Some(0.5)),
            d.safety(0.0),
            d.safety(1.5),
            d.fac_min(0.0),
            d.fac_max(0.5),
            d.beta(0.3),
            d.max_steps(0),
            d.fixed_step(Some(-0.1)),
        ];
        for o in bad {
            assert!(
                matches!(Dopri5::<1>::new(o), Err(GaitError::InvalidArgument { .. })),
                "{o:?}"
            );
        }
        assert!(Dopri5::<1>::new(d).is_ok());
    }
}
