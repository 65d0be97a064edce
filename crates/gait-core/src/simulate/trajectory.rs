//! What a simulation returns: status, events, samples, summary; derived quantities and CSV.

use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::Path;

use super::events::EventKind;
use super::system::{split, PhaseSystem, State};
use crate::error::{GaitError, Result};
use crate::onyshko_winter::{OnyshkoWinter, Phase, Point, MOMENT_NAMES, Q};
use crate::schedule::MomentSchedule;

/// How a step ended.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum Status {
    /// LHS reached: a complete step.
    Completed,
    /// A FALL criterion (or, with strict contacts, a contact diagnostic) ended the step.
    Fell {
        /// Which criterion.
        reason: String,
    },
    /// Non-finite state, step-size underflow, step cap or singular mass matrix.
    Diverged {
        /// What happened, with the time.
        reason: String,
    },
    /// `t_max` reached without LHS.
    TimeLimit,
    /// Stopped by a limit of [`super::SimOptions`]: the wall-clock budget, or event
    /// chattering (more than `max_events` events).
    Aborted {
        /// Which limit, with the time.
        reason: String,
    },
}

impl Status {
    /// `completed`, `fell`, `diverged`, `time_limit` or `aborted`.
    pub fn name(&self) -> &'static str {
        match self {
            Status::Completed => "completed",
            Status::Fell { .. } => "fell",
            Status::Diverged { .. } => "diverged",
            Status::TimeLimit => "time_limit",
            Status::Aborted { .. } => "aborted",
        }
    }
    /// The reason, if any.
    pub fn reason(&self) -> &str {
        match self {
            Status::Fell { reason } | Status::Diverged { reason } | Status::Aborted { reason } => {
                reason
            }
            _ => "",
        }
    }
}

/// One event as data.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EventRecord {
    /// What happened.
    pub kind: EventKind,
    /// `LTO`, `RFF`, … .
    pub name: String,
    /// Time (s).
    pub t: f64,
    /// Percent of the step (t / step time × 100); `None` unless the step completed.
    pub percent: Option<f64>,
    /// Phase before.
    pub phase_before: Phase,
    /// Phase after (the same for a diagnostic).
    pub phase_after: Phase,
}

/// One recorded state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// Time (s).
    pub t: f64,
    /// Phase.
    pub phase: Phase,
    /// When that phase began (s), for per-phase moment histories.
    pub phase_start: f64,
    /// `[θ, θ̇]` (θ̇1 = 0 in Phase 3).
    pub y: State,
}

/// The recorded samples.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trajectory {
    /// Samples in time order. At a transition both the pre- and post-reset states appear
    /// with the same time.
    pub samples: Vec<Sample>,
}

/// Quantities derived from one sample.
#[derive(Clone, Debug, PartialEq)]
pub struct Derived {
    /// θ̈ (rad/s²).
    pub qdd: Q,
    /// Joint moments (N·m).
    pub moments: crate::onyshko_winter::Moments,
    /// Named points (m).
    pub points: crate::onyshko_winter::Points,
    /// Floor reactions (N): right contact, and the left toe in Phase 1.
    pub grf: crate::onyshko_winter::FloorReactions,
    /// Hip spring-damper force on the left hip (N), zero outside Phase 1.
    pub hip_spring: crate::math::Vec2,
    /// Energies (J).
    pub energy: crate::onyshko_winter::Energy,
}

impl Trajectory {
    /// Derived quantities for every sample.
    pub fn derived(
        &self,
        model: &OnyshkoWinter,
        schedule: &MomentSchedule,
        s: f64,
    ) -> Result<Vec<Derived>> {
        self.samples
            .iter()
            .map(|smp| derive(model, schedule, s, smp))
            .collect()
    }

    /// Write one CSV row per sample, header with units.
    pub fn write_csv(
        &self,
        path: impl AsRef<Path>,
        model: &OnyshkoWinter,
        schedule: &MomentSchedule,
        s: f64,
    ) -> Result<()> {
        let path = path.as_ref();
        let io = |source| GaitError::Io {
            path: path.display().to_string(),
            source,
        };
        let file = std::fs::File::create(path).map_err(io)?;
        let mut w = std::io::BufWriter::new(file);
        self.write_csv_to(&mut w, model, schedule, s).map_err(io)?;
        w.flush().map_err(io)
    }

    /// The CSV header.
    pub fn csv_header() -> Vec<String> {
        let mut h = vec!["t_s".to_string(), "phase".to_string()];
        for kind in ["theta", "omega", "alpha"] {
            let unit = match kind {
                "theta" => "rad",
                "omega" => "rad_s",
                _ => "rad_s2",
            };
            for i in 1..=7 {
                h.push(format!("{kind}{i}_{unit}"));
            }
        }
        for m in MOMENT_NAMES {
            h.push(format!("{m}_Nm"));
        }
        for p in Point::ALL {
            h.push(format!("{}_x_m", p.name()));
            h.push(format!("{}_y_m", p.name()));
        }
        for c in [
            "grf_right_x_N",
            "grf_right_y_N",
            "grf_left_x_N",
            "grf_left_y_N",
            "hip_spring_x_N",
            "hip_spring_y_N",
            "kinetic_J",
            "gravitational_J",
            "spring_J",
            "total_J",
        ] {
            h.push(c.to_string());
        }
        h
    }

    fn write_csv_to(
        &self,
        w: &mut impl Write,
        model: &OnyshkoWinter,
        schedule: &MomentSchedule,
        s: f64,
    ) -> std::io::Result<()> {
        writeln!(w, "{}", Self::csv_header().join(","))?;
        for smp in &self.samples {
            let d = derive(model, schedule, s, smp)
                .map_err(|e| std::io::Error::other(e.to_string()))?;
            let (q, qd) = split(&smp.y);
            let mut row: Vec<String> = vec![format!("{}", smp.t), smp.phase.number().to_string()];
            row.extend(
                q.iter()
                    .chain(qd.iter())
                    .chain(d.qdd.iter())
                    .map(|v| v.to_string()),
            );
            row.extend(d.moments.iter().map(|v| v.to_string()));
            for (_, p) in d.points.named() {
                row.push(p.x.to_string());
                row.push(p.y.to_string());
            }
            let left = d.grf.left.unwrap_or_else(crate::math::Vec2::zeros);
            for v in [
                d.grf.right.x,
                d.grf.right.y,
                left.x,
                left.y,
                d.hip_spring.x,
                d.hip_spring.y,
                d.energy.kinetic,
                d.energy.gravitational,
                d.energy.spring,
                d.energy.total(),
            ] {
                row.push(v.to_string());
            }
            writeln!(w, "{}", row.join(","))?;
        }
        Ok(())
    }
}

fn derive(
    model: &OnyshkoWinter,
    schedule: &MomentSchedule,
    s: f64,
    smp: &Sample,
) -> Result<Derived> {
    let sys = PhaseSystem::new(model, schedule, smp.phase, smp.phase_start, s);
    let (q, qd, qdd) = sys.kinematics(smp.t, &smp.y)?;
    let phase = smp.phase;
    Ok(Derived {
        qdd,
        moments: sys.moments(smp.t, &smp.y),
        points: model.points(phase, &q, s),
        grf: model.floor_reactions(phase, &q, &qd, &qdd, s),
        hip_spring: if phase == Phase::DoubleSupport {
            model.hip_spring_force(&q, &qd, s)
        } else {
            crate::math::Vec2::zeros()
        },
        energy: model.energy(phase, &q, &qd, s),
    })
}

/// The step summary.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// How it ended.
    pub status: Status,
    /// Step time (s): LHS time when completed, else the time it stopped.
    pub step_time: f64,
    /// Horizontal distance from the right heel to the left heel at the end (m).
    pub step_length: f64,
    /// Events in time order.
    pub events: Vec<EventRecord>,
    /// Phase at the end.
    pub final_phase: Phase,
    /// θ at the end (rad).
    pub final_theta: [f64; 7],
    /// θ̇ at the end (rad/s).
    pub final_omega: [f64; 7],
    /// Largest vertical floor reaction seen at the step ends (N) — from the recorded samples
    /// when there are any, else from the events.
    pub peak_vertical_grf: f64,
    /// Integrator right-hand-side evaluations.
    pub n_rhs: u64,
}

impl Summary {
    /// Time of the first event of `kind`, if any.
    pub fn event_time(&self, kind: EventKind) -> Option<f64> {
        self.events.iter().find(|e| e.kind == kind).map(|e| e.t)
    }

    /// As pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    /// A plain-text event table: name, time, % of step.
    pub fn event_table(&self) -> String {
        let mut out = String::from("event       t (s)    % of step  phase\n");
        for e in &self.events {
            let pct = e.percent.map_or("-".to_string(), |p| format!("{p:.1}"));
            out.push_str(&format!(
                "{:<10} {:>8.4} {:>10}  {} → {}\n",
                e.name,
                e.t,
                pct,
                e.phase_before.number(),
                e.phase_after.number()
            ));
        }
        out.push_str(&format!(
            "status {}{}; step time {:.4} s; step length {:.4} m\n",
            self.status.name(),
            if self.status.reason().is_empty() {
                String::new()
            } else {
                format!(" ({})", self.status.reason())
            },
            self.step_time,
            self.step_length
        ));
        out
    }
}

/// Everything a simulation produced.
#[derive(Clone, Debug, PartialEq)]
pub struct SimResult {
    /// Summary (status, events, step time and length, final state).
    pub summary: Summary,
    /// Recorded samples.
    pub trajectory: Trajectory,
}
