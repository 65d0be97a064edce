//! Options of a step simulation.

use serde::{Deserialize, Serialize};

use crate::error::{GaitError, Result};
use crate::integrate::Dopri5Options;

/// The integrator.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum IntegratorChoice {
    /// Explicit Euler at step `h` (s): the paper's scheme, eq. (6).
    Euler {
        /// Step (s).
        h: f64,
    },
    /// Classic RK4 at step `h` (s).
    Rk4 {
        /// Step (s).
        h: f64,
    },
    /// Adaptive Dormand–Prince 5(4).
    Dopri5 {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance (rad, rad/s).
        atol: f64,
        /// Largest step (s); bounds how close two crossings of one event function may be.
        h_max: f64,
    },
    /// Dormand–Prince 5th order at a fixed step `h` (s), no error control: for convergence
    /// studies.
    Dopri5Fixed {
        /// Step (s).
        h: f64,
    },
}

impl Default for IntegratorChoice {
    fn default() -> Self {
        IntegratorChoice::Dopri5 {
            rtol: 1e-8,
            atol: 1e-10,
            h_max: 5e-3,
        }
    }
}

impl IntegratorChoice {
    /// Build from a name (`"euler"`, `"rk4"`, `"dopri5"`) and the relevant settings.
    pub fn from_name(name: &str, h: f64, rtol: f64, atol: f64) -> Result<Self> {
        let choice = match name {
            "euler" => IntegratorChoice::Euler { h },
            "rk4" => IntegratorChoice::Rk4 { h },
            "dopri5" => IntegratorChoice::Dopri5 {
                rtol,
                atol,
                h_max: 5e-3,
            },
            other => {
                return Err(GaitError::invalid_argument(
                    "integrator",
                    format!("unknown integrator `{other}`; expected euler, rk4 or dopri5"),
                ))
            }
        };
        choice.validate()?;
        Ok(choice)
    }

    /// Check the settings.
    pub fn validate(&self) -> Result<()> {
        let positive = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(GaitError::invalid_argument(
                    name,
                    format!("must be finite and > 0, got {v}"),
                ))
            }
        };
        match *self {
            IntegratorChoice::Euler { h }
            | IntegratorChoice::Rk4 { h }
            | IntegratorChoice::Dopri5Fixed { h } => positive("h", h),
            IntegratorChoice::Dopri5 { rtol, atol, h_max } => {
                positive("rtol", rtol)?;
                positive("atol", atol)?;
                positive("h_max", h_max)
            }
        }
    }

    /// The DOPRI5 options this choice stands for.
    pub(crate) fn dopri5_options(
        &self,
        max_steps: u64,
        stop_at_breakpoints: bool,
    ) -> Dopri5Options {
        match *self {
            IntegratorChoice::Dopri5 { rtol, atol, h_max } => Dopri5Options {
                rtol,
                atol,
                h_max: Some(h_max),
                max_steps,
                stop_at_breakpoints,
                ..Dopri5Options::default()
            },
            IntegratorChoice::Dopri5Fixed { h } => Dopri5Options {
                fixed_step: Some(h),
                max_steps,
                ..Dopri5Options::default()
            },
            _ => Dopri5Options::default(),
        }
    }
}

/// How the right foot is stopped at right foot flat (RFF, Phase 2 → 3).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ImpactModel {
    /// Impulsive impact: θ̇1⁺ = 0 and the generalised momentum of θ2…θ7 (rows 2–7 of
    /// `[a_ij] θ̇`) is conserved, i.e. the angular momentum of the six upper segments about
    /// the right ankle. Dissipates energy.
    #[default]
    Momentum,
    /// The paper's simplest reading: set the foot's angular velocity to zero, keep the rest.
    ZeroVelocity,
}

/// When the model is said to fall (the step then ends with [`super::Status::Fell`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FallCriteria {
    /// Largest HAT tilt from vertical, |θ4 − π/2| (rad). Default 1.0 (57°).
    pub max_hat_tilt: f64,
    /// Lowest hip height (m). Default 0.4.
    pub min_hip_height: f64,
    /// End the step when a knee goes below the floor. Default true.
    pub knee_below_floor: bool,
    /// End the step when a shank or thigh turns past horizontal to point down the body
    /// (its angle leaves (0, π)): a folded or spinning leg is not walking. Default false
    /// (opt-in): the synthetic test step of `simulate::fixtures` and the provisional default
    /// scenario both fold a leg; turn it on for physiological studies and for tuning.
    pub leg_inverted: bool,
}

impl Default for FallCriteria {
    fn default() -> Self {
        Self {
            max_hat_tilt: 1.0,
            min_hip_height: 0.4,
            knee_below_floor: true,
            leg_inverted: false,
        }
    }
}

/// What the trajectory keeps.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Recording {
    /// Events and the final state only (fastest; for sweeps).
    None,
    /// The end of every accepted step (and every event).
    Steps,
    /// A uniform grid of spacing `dt` (s) from the dense output, plus every event.
    Interval {
        /// Grid spacing (s).
        dt: f64,
    },
}

impl Default for Recording {
    fn default() -> Self {
        Recording::Interval { dt: 1e-3 }
    }
}

/// Options of [`super::simulate`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimOptions {
    /// The integrator. Default DOPRI5, rtol 1e-8, atol 1e-10.
    pub integrator: IntegratorChoice,
    /// Simulated time limit (s). Default 1.5.
    pub t_max: f64,
    /// Event-time tolerance of the root finder (s). Default 1e-12.
    pub event_tol: f64,
    /// The RFF impact. Default [`ImpactModel::Momentum`].
    pub impact: ImpactModel,
    /// Fall limits.
    pub fall: FallCriteria,
    /// What to record.
    pub recording: Recording,
    /// Integrator steps allowed per phase. Default 1 000 000.
    pub max_steps: u64,
    /// Most events (all kinds, diagnostics included) one step may record; more is event
    /// chattering and ends the step with [`super::Status::Aborted`]. Default 1000.
    pub max_events: usize,
    /// Wall-clock budget of one simulation (s); `None` for none. Exceeding it ends the step
    /// with [`super::Status::Aborted`] (checked every 64 right-hand-side evaluations, so the
    /// result of a run that stays within budget does not depend on it). Default `None`.
    pub wall_clock_budget: Option<f64>,
    /// Track the peak vertical floor reaction at every step end (one extra evaluation per
    /// step when the events do not need one). Default true.
    pub track_peak_grf: bool,
    /// Diagnostic events (negative vertical reaction at a pin, swing toe below the floor)
    /// end the step with [`super::Status::Fell`] when true. Default false (reported only).
    pub strict_contacts: bool,
    /// DOPRI5 (adaptive) ends a step at every knot of a tabulated moment input and at the
    /// edges of a perturbation's time window, where the input is not smooth and the error
    /// estimate of a step across it is wrong. Default true. On the default step at rtol
    /// 1e-8 it takes 2 426 instead of 3 476 evaluations, and LHS lands within 1e-7 s of
    /// the converged time instead of 6e-6 s; the price is at least one step per knot
    /// interval, so loose tolerances cost more (rtol 1e-6: 1 784 instead of 1 208
    /// evaluations, for 4.5e-6 s instead of 1.3e-4 s). A table sampled much more finely
    /// than the steps DOPRI5 would take (say 10 kHz) makes every step end on a knot: turn
    /// this off for such inputs. Fixed-step methods keep their grid.
    pub stop_at_breakpoints: bool,
}

impl Default for SimOptions {
    fn default() -> Self {
        Self {
            integrator: IntegratorChoice::default(),
            t_max: 1.5,
            event_tol: 1e-12,
            impact: ImpactModel::default(),
            fall: FallCriteria::default(),
            recording: Recording::default(),
            max_steps: 1_000_000,
            max_events: 1000,
            wall_clock_budget: None,
            track_peak_grf: true,
            strict_contacts: false,
            stop_at_breakpoints: true,
        }
    }
}

impl SimOptions {
    /// Check every option; the error names the field and the allowed range.
    pub fn validate(&self) -> Result<()> {
        self.integrator.validate()?;
        let positive = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(GaitError::invalid_argument(
                    name,
                    format!("must be finite and > 0, got {v}"),
                ))
            }
        };
        positive("t_max", self.t_max)?;
        positive("event_tol", self.event_tol)?;
        positive("fall.max_hat_tilt", self.fall.max_hat_tilt)?;
        if !self.fall.min_hip_height.is_finite() {
            return Err(GaitError::invalid_argument(
                "fall.min_hip_height",
                "must be finite",
            ));
        }
        if let Recording::Interval { dt } = self.recording {
            positive("recording.dt", dt)?;
        }
        if self.max_steps == 0 {
            return Err(GaitError::invalid_argument("max_steps", "must be ≥ 1"));
        }
        if self.max_events == 0 {
            return Err(GaitError::invalid_argument("max_events", "must be ≥ 1"));
        }
        if let Some(budget) = self.wall_clock_budget {
            positive("wall_clock_budget", budget)?;
        }
        Ok(())
    }
}
