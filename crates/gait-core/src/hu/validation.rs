//! The validation of Hu et al. Sect. V: inverse dynamics on smooth kinematics, then the
//! computed moments fed forward.
//!
//! 1. A smooth single-support reference θ_ref(t) (toe fixed): [`ReferenceMotion`], analytic,
//!    so θ̇ and θ̈ are exact.
//! 2. τ_k = inverse dynamics ([`RawModel::inverse_single_support`], eqs. (22), (24)) at the
//!    samples t_k = k Δ.
//! 3. τ(t) by cubic Hermite interpolation ([`TorqueTable`]) drives the forward model
//!    (eq. (24)) from the exact initial state with [`Dopri5`].
//! 4. Divergence d(t) = max_i |θ_i(t) − θ_ref,i(t)| (rad) at chosen times.
//!
//! The contact stays pinned as in the paper's Simulink model (no toe-off or slip events):
//! at g = 0 the floor force the motion needs can be negative.
//!
//! The only differences between the two runs are the interpolation error of τ and the
//! integration error; the forward model amplifies them. At g = 0 it is a driven chain with no
//! unstable equilibrium, so d stays at that level; with gravity the stance body is an inverted
//! pendulum and d grows exponentially, faster the larger g — Hu et al.: matches for ≈ 0.1 s at
//! g = 9.8, much longer at g = 2, exactly at g = 0.

use crate::hu::body::BodyParams;
use crate::hu::cases::{ContactCase, ContactFriction, HuState};
use crate::hu::raw::{Angles, RawModel, Torques};
use crate::hu::torque_table::TorqueTable;
use crate::integrate::{
    integrate_to, Dopri5, Dopri5Options, Event, NoEvent, Progress, RootOptions, Stop,
};
use crate::math::Real;
use crate::{GaitError, Result};

/// θ_i(t) = θ0_i + ω_i t + A_i sin(2π f_i t + φ_i), i = 1…8.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReferenceMotion {
    /// θ0 (rad).
    pub theta0: Angles,
    /// Steady rotation ω (rad/s).
    pub rate: Angles,
    /// Amplitude A (rad).
    pub amplitude: Angles,
    /// Frequency f (Hz).
    pub frequency: Angles,
    /// Phase φ (rad).
    pub phase: Angles,
}

impl ReferenceMotion {
    /// A single-support-like motion: toe flat (θ1 = π, still), the stance leg rotating
    /// forward over the foot, the HAT rocking slightly, the swing leg swinging forward.
    pub fn single_support() -> Self {
        let pi = std::f64::consts::PI;
        Self {
            theta0: Angles::from_column_slice(&[pi, 2.3, 1.45, 1.5, 0.5 * pi, 1.75, 1.65, 2.67]),
            rate: Angles::from_column_slice(&[0.0, 0.4, -1.0, -0.8, 0.0, -1.2, -2.0, -1.5]),
            amplitude: Angles::from_column_slice(&[0.0, 0.05, 0.05, 0.05, 0.03, 0.2, 0.3, 0.2]),
            frequency: Angles::from_column_slice(&[1.0, 1.2, 1.0, 1.0, 1.8, 1.4, 1.6, 1.5]),
            phase: Angles::from_column_slice(&[0.0, 0.3, 0.1, 0.5, 1.0, 0.2, 0.7, 1.3]),
        }
    }

    /// (θ, θ̇, θ̈) at `t`.
    pub fn at(&self, t: Real) -> (Angles, Angles, Angles) {
        let tau = 2.0 * std::f64::consts::PI;
        let mut q = Angles::zeros();
        let mut qd = Angles::zeros();
        let mut qdd = Angles::zeros();
        for i in 0..8 {
            let w = tau * self.frequency[i];
            let (s, c) = (w * t + self.phase[i]).sin_cos();
            q[i] = self.theta0[i] + self.rate[i] * t + self.amplitude[i] * s;
            qd[i] = self.rate[i] + self.amplitude[i] * w * c;
            qdd[i] = -self.amplitude[i] * w * w * s;
        }
        (q, qd, qdd)
    }

    /// The state at `t` (toe fixed at x_t = 0).
    pub fn state(&self, t: Real) -> HuState {
        let (theta, theta_dot, _) = self.at(t);
        HuState {
            theta,
            theta_dot,
            x_t: 0.0,
            x_t_dot: 0.0,
        }
    }

    /// The moments τ (N·m, dim 8) that produce this motion at `t` with the toe fixed:
    /// [`RawModel::inverse_single_support`] (eqs. (22), (24)) of the exact (θ, θ̇, θ̈).
    pub fn single_support_torques(&self, model: &RawModel, t: Real) -> Torques {
        let (theta, theta_dot, theta_ddot) = self.at(t);
        let s = HuState {
            theta,
            theta_dot,
            x_t: 0.0,
            x_t_dot: 0.0,
        };
        model.inverse_single_support(&s, &theta_ddot).tau
    }
}

/// Inverse → forward divergence (module docs) at `checkpoints` (s, increasing, > 0) for a
/// body at gravity `gravity`, moments sampled every `sample_dt` seconds.
///
/// ```
/// # use gait_core::hu::{BodyParams, validation::{inverse_forward_divergence, ReferenceMotion}};
/// # use gait_core::integrate::Dopri5Options;
/// let body = BodyParams::from_height_mass(1.8, 75.0)?;
/// let d = inverse_forward_divergence(&body, 0.0, &ReferenceMotion::single_support(), 1e-3,
///     &[0.1], Dopri5Options::default().rtol(1e-10).atol(1e-12))?;
/// assert!(d[0] < 1e-6);
/// # Ok::<(), gait_core::GaitError>(())
/// ```
///
/// # Errors
/// Bad arguments, a singular system, or the integrator giving up.
pub fn inverse_forward_divergence(
    body: &BodyParams,
    gravity: Real,
    motion: &ReferenceMotion,
    sample_dt: Real,
    checkpoints: &[Real],
    integrator: Dopri5Options,
) -> Result<Vec<Real>> {
    let model = RawModel::new(body, gravity)?;
    let t_end = checkpoints.last().copied().unwrap_or(0.0);
    if !(t_end.is_finite() && t_end > 0.0 && sample_dt.is_finite() && sample_dt > 0.0) {
        return Err(GaitError::invalid_argument(
            "checkpoints",
            "need a positive last checkpoint and sample_dt",
        ));
    }
    // Samples cover [0, t_end + 2Δ] so the end intervals interpolate like the others.
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let n = (t_end / sample_dt).ceil() as usize + 3;
    let times: Vec<Real> = (0..n).map(|k| k as Real * sample_dt).collect();
    let values: Vec<Torques> = times
        .iter()
        .map(|&t| motion.single_support_torques(&model, t))
        .collect();
    let table = TorqueTable::new(times, values)?;
    let mut sys =
        |t: Real, y: &crate::hu::cases::StateVector, dy: &mut crate::hu::cases::StateVector| {
            let tau = table.at(t);
            *dy = model.state_derivative(
                ContactCase::SingleSupportToeFixed,
                y,
                &tau,
                ContactFriction::frictionless(),
            )?;
            Ok(())
        };
    let mut solver = Dopri5::new(integrator)?;
    let mut out = Vec::with_capacity(checkpoints.len());
    let mut t = 0.0;
    let mut y = motion.state(0.0).to_vector();
    let no_events: &mut [Event<NoEvent, 18>] = &mut [];
    for &tc in checkpoints {
        let fin = integrate_to(
            &mut solver,
            &mut sys,
            t,
            &y,
            tc,
            no_events,
            &RootOptions::default(),
            |_p: Progress<'_, _, 18>| {},
        )?;
        if let Stop::GaveUp(o) = fin.stop {
            return Err(GaitError::invalid_argument(
                "integrator",
                format!("gave up before t = {tc}: {o:?}"),
            ));
        }
        t = fin.t;
        y = fin.y;
        let reference = motion.at(t).0;
        let theta = HuState::from_vector(&y).theta;
        out.push((theta - reference).amax());
    }
    Ok(out)
}
