//! Ready-to-run scenarios: a body, an initial state, a moment schedule and simulation options.
//!
//! [`Scenario::normal_walking`] is the embedded normal-walking step of Onyshko & Winter (1980)
//! built from Winter's gait-lab data (Appendix A of *Biomechanics and Motor Control of Human
//! Movement*; see [`winter`]) in three stages ([`pipeline`]): Winter's initial state and
//! moments; a closed-loop step (the moments plus PD tracking of Winter's kinematics,
//! [`tracking`]) tuned by CMA-ES ([`cma`], [`phased`]); and the moments that step applied,
//! played back **open loop** as phase-indexed histories (a [`MomentSchedule::PerPhase`] of
//! cubic splines with phase-relative time) and polished. The shipped step has no feedback:
//! like the paper's, it is driven by moment histories alone. The files live in the
//! workspace's `data/normal_walking/`:
//!
//! | file | what |
//! |---|---|
//! | `moments_raw.csv` | Winter's A.5 moments over one step, right side frames 28 → 62.5, left side shifted by half a stride, × (79.9/56.7)·(L_model/L_winter); percent of step |
//! | `initial_state.toml` | Winter's A.3 angles/velocities at right heel contact, made consistent with double support |
//! | `moments_phased.csv`, `initial_state_tuned.toml` | the result (`phase,t_s,…`: time since the phase began, every 2 ms), embedded at compile time (`include_str!`) |
//! | `tuning.json` | settings, cost breakdowns and optimiser variables of both tuned stages (embedded: a test rebuilds the two files above from the Winter tables and these variables) |
//!
//! `cargo run --release --example tune_normal_walking` regenerates all four from the Winter
//! tables (deterministic); `cargo run --release --example walk -- OUT_DIR` simulates it.
//!
//! # TOML form of a scenario
//! ```toml
//! [params]            # Table A1 symbols (B, C, A, m_f, …), see Params
//! [initial]           # phase = "DoubleSupport", theta = [7], omega = [7], S = …, t0 = 0
//! [schedule]          # a MomentSchedule, e.g. kind = "table", time_base = …, time = […], moments = [[6], …]
//! [options]           # SimOptions (all keys optional)
//! ```

pub mod cma;
pub mod driven;
pub mod phased;
pub mod pipeline;
pub mod svg;
pub mod tracking;
pub mod winter;

#[cfg(test)]
mod tests;

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::{GaitError, Result};
use crate::onyshko_winter::{OnyshkoWinter, Params, Phase};
use crate::schedule::MomentSchedule;
use crate::simulate::{
    simulate, EventKind, InitialState, IntegratorChoice, Recording, SimOptions, SimResult,
};

/// The four step events in their expected order.
pub const STEP_EVENTS: [EventKind; 4] = [
    EventKind::LeftToeOff,
    EventKind::RightFootFlat,
    EventKind::RightHeelOff,
    EventKind::LeftHeelStrike,
];

/// The tuned phase-indexed moment histories (`phase,t_s,M_ra…M_la`, time since the phase
/// began; see [`phased`]), embedded.
pub const NORMAL_WALKING_MOMENTS_CSV: &str =
    include_str!("../../../../data/normal_walking/moments_phased.csv");
/// The tuned initial state, embedded.
pub const NORMAL_WALKING_INITIAL_TOML: &str =
    include_str!("../../../../data/normal_walking/initial_state_tuned.toml");

/// The settings and optimiser variables of the shipped tuning ([`pipeline::ShippedTuning`]),
/// embedded.
pub const NORMAL_WALKING_TUNING_JSON: &str =
    include_str!("../../../../data/normal_walking/tuning.json");

/// A simulation set-up: body, initial state, moments, options.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Table A1 constants.
    pub params: Params,
    /// The state at the start of the step.
    pub initial: InitialState,
    /// The joint moments.
    pub schedule: MomentSchedule,
    /// Simulation options.
    #[serde(default)]
    pub options: SimOptions,
}

/// The content of an `initial_state*.toml` file: the nominal step time the moment table's
/// percent column refers to, and the initial state.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialStateFile {
    /// Nominal step duration (s): `percent` in the moment CSV is of this.
    pub step_time: f64,
    /// The state.
    pub initial: InitialState,
}

impl InitialStateFile {
    /// Parse TOML text; `file` names the source in errors.
    pub fn from_toml_str(text: &str, file: &str) -> Result<Self> {
        let v: Self = parse_toml(text, file)?;
        v.initial.validate().map_err(|e| prefix(e, "initial."))?;
        if !(v.step_time.is_finite() && v.step_time > 0.0) {
            return Err(GaitError::invalid_argument(
                "step_time",
                "must be finite and > 0 s",
            ));
        }
        Ok(v)
    }
    /// As TOML text, with a comment header.
    pub fn to_toml_string(&self, comment: &str) -> Result<String> {
        let body = toml::to_string(self)
            .map_err(|e| GaitError::invalid_argument("initial_state", e.to_string()))?;
        let mut out = String::new();
        for line in comment.lines() {
            out.push_str("# ");
            out.push_str(line);
            out.push('\n');
        }
        out.push_str(&body);
        Ok(out)
    }
}

/// Options used for the shipped scenario: DOPRI5 rtol 1e-8, atol 1e-10, recording every 1 ms,
/// `t_max` 1.5 s.
pub fn default_options() -> SimOptions {
    SimOptions {
        integrator: IntegratorChoice::Dopri5 {
            rtol: 1e-8,
            atol: 1e-10,
            h_max: 5e-3,
        },
        recording: Recording::Interval { dt: 1e-3 },
        ..SimOptions::default()
    }
}

impl Scenario {
    /// The embedded normal-walking step (tuned Winter data); see the module docs.
    pub fn normal_walking() -> Result<Self> {
        let init = InitialStateFile::from_toml_str(
            NORMAL_WALKING_INITIAL_TOML,
            "initial_state_tuned.toml",
        )?;
        let tables = phased::parse_phased_csv(NORMAL_WALKING_MOMENTS_CSV, "moments_phased.csv")?;
        Ok(Self {
            params: Params::table_a1(),
            initial: init.initial,
            schedule: pipeline::shipped_schedule(&tables)?,
            options: default_options(),
        })
    }

    /// The model of [`Scenario::params`].
    pub fn model(&self) -> Result<OnyshkoWinter> {
        OnyshkoWinter::new(self.params.clone())
    }

    /// Simulate the step.
    pub fn simulate(&self) -> Result<SimResult> {
        simulate(&self.model()?, &self.schedule, &self.initial, &self.options)
    }

    /// The same scenario with another schedule.
    pub fn with_schedule(&self, schedule: MomentSchedule) -> Self {
        Self {
            schedule,
            ..self.clone()
        }
    }

    /// Check every part; the error names the key (`params.B`, `initial.theta[2]`, `options.t_max`, …).
    pub fn validate(&self) -> Result<()> {
        self.params.validate().map_err(|e| prefix(e, "params."))?;
        self.initial.validate().map_err(|e| prefix(e, "initial."))?;
        self.schedule
            .validate()
            .map_err(|e| prefix(e, "schedule."))?;
        self.options.validate().map_err(|e| prefix(e, "options."))?;
        if self.initial.phase != Phase::DoubleSupport && self.initial.s != 0.0 {
            // S only matters in Phase 1; nothing to check otherwise.
        }
        Ok(())
    }

    /// Parse and validate TOML text; `file` names the source in errors. Syntax and type errors
    /// are [`GaitError::Parse`] with the line and the dotted key (`initial.theta`); range
    /// errors name the key too (`options.t_max`).
    pub fn from_toml_str(text: &str, file: &str) -> Result<Self> {
        let s: Self = parse_toml(text, file)?;
        s.validate()?;
        Ok(s)
    }

    /// Load a scenario TOML file.
    pub fn from_toml_path(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| GaitError::Io {
            path: path.display().to_string(),
            source,
        })?;
        Self::from_toml_str(&text, &path.display().to_string())
    }

    /// As TOML text.
    pub fn to_toml_string(&self) -> Result<String> {
        toml::to_string(self).map_err(|e| GaitError::invalid_argument("scenario", e.to_string()))
    }

    /// Save as a TOML file.
    pub fn save_toml(&self, path: impl AsRef<Path>) -> Result<()> {
        let path = path.as_ref();
        std::fs::write(path, self.to_toml_string()?).map_err(|source| GaitError::Io {
            path: path.display().to_string(),
            source,
        })
    }
}

fn prefix(e: GaitError, p: &str) -> GaitError {
    match e {
        GaitError::InvalidArgument { name, reason } => GaitError::InvalidArgument {
            name: format!("{p}{name}"),
            reason,
        },
        GaitError::InvalidParameter { name, reason } => GaitError::InvalidParameter {
            name: format!("{p}{name}"),
            reason,
        },
        other => other,
    }
}

/// 1-based line and column of byte offset `at`.
fn line_col(text: &str, at: usize) -> (usize, usize) {
    let at = at.min(text.len());
    let before = &text[..at];
    let line = before.matches('\n').count() + 1;
    let col = before.rfind('\n').map_or(at, |i| at - i - 1) + 1;
    (line, col)
}

/// The dotted key whose value starts on `line` (1-based): the nearest `[table]` header above
/// and the `key =` of the line (or of the last assignment above it, for multi-line values).
fn key_at(text: &str, line: usize) -> String {
    let lines: Vec<&str> = text.lines().collect();
    let mut key = String::new();
    let mut table = String::new();
    let upto = line.min(lines.len());
    for l in lines[..upto].iter().rev() {
        let t = l.trim();
        if t.starts_with('[') {
            table = t.trim_matches(|c| c == '[' || c == ']').trim().to_string();
            break;
        }
        if key.is_empty() {
            if let Some((k, _)) = t.split_once('=') {
                if !t.starts_with('#') {
                    key = k.trim().trim_matches('"').to_string();
                }
            }
        }
    }
    match (table.is_empty(), key.is_empty()) {
        (true, _) => key,
        (false, true) => table,
        (false, false) => format!("{table}.{key}"),
    }
}

fn parse_toml<T: serde::de::DeserializeOwned>(text: &str, file: &str) -> Result<T> {
    toml::from_str(text).map_err(|e| {
        let (line, column) = e.span().map(|s| line_col(text, s.start)).unwrap_or((0, 0));
        let key = if line > 0 {
            key_at(text, line)
        } else {
            String::new()
        };
        let _ = column;
        GaitError::Parse {
            file: file.to_string(),
            line,
            column: key,
            reason: e.message().trim().to_string(),
        }
    })
}

/// The state a step should end in, for the state at LHS to be "the initial state again, with
/// left and right swapped", in the conventions of Phase 4 (θ1 right foot toe→ankle, θ7 left
/// foot toe→ankle):
///
/// | final | compared with initial |
/// |---|---|
/// | θ1 (right toe→ankle) | θ7 (left toe→ankle): same line, same convention |
/// | θ2, θ3 (right shank, thigh) | θ6, θ5 (left shank, thigh) |
/// | θ4 (HAT) | θ4 |
/// | θ5, θ6 (left thigh, shank) | θ3, θ2 |
/// | θ7 − α (left foot rotation from flat) | θ1 − β (right foot rotation from flat) |
///
/// and the same permutation for θ̇ (no offsets). Returns `(θ_target, θ̇_target)`.
pub fn mirrored_target(
    params: &Params,
    theta: &[f64; 7],
    omega: &[f64; 7],
) -> ([f64; 7], [f64; 7]) {
    let t = [
        theta[6],
        theta[5],
        theta[4],
        theta[3],
        theta[2],
        theta[1],
        theta[0] - params.beta + params.alpha,
    ];
    let w = [
        omega[6], omega[5], omega[4], omega[3], omega[2], omega[1], omega[0],
    ];
    (t, w)
}

/// Final-vs-mirrored-initial mismatch of a completed step: per component (final − target),
/// θ in rad and θ̇ in rad/s.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Mismatch {
    /// θ_final − θ_target (rad).
    pub dtheta: [f64; 7],
    /// θ̇_final − θ̇_target (rad/s).
    pub domega: [f64; 7],
}

impl Mismatch {
    /// Of a final state against `initial` (see [`mirrored_target`]).
    pub fn of(
        params: &Params,
        initial: &InitialState,
        final_theta: &[f64; 7],
        final_omega: &[f64; 7],
    ) -> Self {
        let (t, w) = mirrored_target(params, &initial.theta, &initial.omega);
        Self {
            dtheta: std::array::from_fn(|i| final_theta[i] - t[i]),
            domega: std::array::from_fn(|i| final_omega[i] - w[i]),
        }
    }
    /// RMS of the angle differences (rad).
    pub fn rms_theta(&self) -> f64 {
        (self.dtheta.iter().map(|v| v * v).sum::<f64>() / 7.0).sqrt()
    }
    /// RMS of the velocity differences (rad/s).
    pub fn rms_omega(&self) -> f64 {
        (self.domega.iter().map(|v| v * v).sum::<f64>() / 7.0).sqrt()
    }
    /// A plain-text table (deg and deg/s).
    pub fn table(&self, params: &Params, initial: &InitialState) -> String {
        let (t, w) = mirrored_target(params, &initial.theta, &initial.omega);
        let names = [
            "θ1 R foot (toe→ankle)",
            "θ2 R shank",
            "θ3 R thigh",
            "θ4 HAT",
            "θ5 L thigh",
            "θ6 L shank",
            "θ7 L foot (toe→ankle)",
        ];
        let mut out = String::from("segment                  target(°)  final(°)   Δ(°)  | target(°/s) final(°/s)  Δ(°/s)\n");
        for i in 0..7 {
            let d = f64::to_degrees;
            out.push_str(&format!(
                "{:<24} {:>8.2} {:>9.2} {:>7.2} | {:>10.1} {:>10.1} {:>8.1}\n",
                names[i],
                d(t[i]),
                d(t[i] + self.dtheta[i]),
                d(self.dtheta[i]),
                d(w[i]),
                d(w[i] + self.domega[i]),
                d(self.domega[i])
            ));
        }
        out.push_str(&format!(
            "RMS: {:.2}° in angle, {:.1}°/s in angular velocity\n",
            self.rms_theta().to_degrees(),
            self.rms_omega().to_degrees()
        ));
        out
    }
}

/// Write a moment table `(percent, moments)` as CSV with a units header
/// (`percent_%,M_ra_Nm,…`), 6 decimals.
pub fn moments_csv(rows: &[(f64, [f64; 6])]) -> String {
    let mut out = String::from("percent_%,M_ra_Nm,M_rk_Nm,M_rh_Nm,M_lh_Nm,M_lk_Nm,M_la_Nm\n");
    for (p, m) in rows {
        out.push_str(&format!("{p:.6}"));
        for v in m {
            out.push_str(&format!(",{v:.6}"));
        }
        out.push('\n');
    }
    out
}
