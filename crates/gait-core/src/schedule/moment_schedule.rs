//! [`MomentSchedule`]: the joint-moment input `M(t, phase)` of the hybrid simulator.

use serde::{Deserialize, Serialize};

use super::fourier::{fundamental, FourierJoint};
use super::perturbation::{Perturbation, Window};
use super::table::{MomentTable, TablePiece};
use crate::error::{GaitError, Result};
use crate::onyshko_winter::{Moments, Phase, MOMENT_NAMES, N_MOMENTS};

/// Joint moments `M_ra, M_rk, M_rh, M_lh, M_lk, M_la` (N·m) as a function of time `t` (s)
/// and phase. A tree: `PerPhase` and `Perturbed` hold inner schedules.
///
/// Serialized with a `kind` tag (`constant`, `fourier`, `table`, `per_phase`, `perturbed`);
/// deserialization validates (see [`MomentSchedule::validate`]), so a schedule read from JSON
/// or TOML evaluates without surprises. Building the enum by hand skips validation: call
/// [`MomentSchedule::validate`] (or use the constructors). Even then, [`MomentSchedule::at`]
/// never panics; an invalid schedule yields NaN or ignores an out-of-range joint.
///
/// ```toml
/// kind = "perturbed"
/// [base]
/// kind = "fourier"
/// period = 1.1
/// terms = [{ a0 = -20.0, a = [5.0], b = [0.0] }, { a0 = 0.0 }, { a0 = 0.0 },
///          { a0 = 0.0 }, { a0 = 0.0 }, { a0 = -20.0, a = [-5.0], b = [0.0] }]
/// [[perturbations]]
/// joint = "M_la"
/// window = { phase = "DoubleSupport" }
/// scale = 1.2
/// ```
// The Fourier variant is ~340 bytes; a schedule is built once and evaluated in place, so
// boxing it would only add an indirection on the hot path.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(
    tag = "kind",
    rename_all = "snake_case",
    try_from = "MomentScheduleRepr"
)]
pub enum MomentSchedule {
    /// The same moments (N·m) at all times.
    Constant {
        /// `[M_ra, M_rk, M_rh, M_lh, M_lk, M_la]` (N·m).
        moments: [f64; N_MOMENTS],
    },
    /// Per joint `a0 + Σ_k (a_k cos(2πkt/T) + b_k sin(2πkt/T))` (N·m), evaluated in closed form
    /// at absolute `t`.
    Fourier {
        /// T (s), > 0.
        period: f64,
        /// One series per joint, in [`Moments`] order.
        terms: [FourierJoint; N_MOMENTS],
    },
    /// A tabulated history; see [`MomentTable`] (holds the end values outside its range).
    Table(MomentTable),
    /// A schedule per phase: `phases[phase.index()]` is evaluated.
    ///
    /// With `relative_time = false` (default) the inner schedule gets the absolute time `t`
    /// and `phase_start` unchanged; with `relative_time = true` it gets `t − phase_start` and
    /// a phase start of 0, so a table or time window inside counts from the phase's start.
    PerPhase {
        /// Schedules for phases 1…4, in order.
        phases: [Box<MomentSchedule>; 4],
        /// Whether inner schedules see phase-relative time (s).
        #[serde(default)]
        relative_time: bool,
    },
    /// `base` with `perturbations` applied in order, each `M_j ← scale · M_j + offset` inside
    /// its window (windows see the same `t` and phase as `base`).
    Perturbed {
        /// The unperturbed schedule.
        base: Box<MomentSchedule>,
        /// Applied in order.
        perturbations: Vec<Perturbation>,
    },
}

/// Deserialization mirror of [`MomentSchedule`]; converted with validation.
#[allow(clippy::large_enum_variant)]
#[derive(Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
enum MomentScheduleRepr {
    Constant {
        moments: [f64; N_MOMENTS],
    },
    Fourier {
        period: f64,
        terms: [FourierJoint; N_MOMENTS],
    },
    Table(MomentTable),
    PerPhase {
        phases: [Box<MomentSchedule>; 4],
        #[serde(default)]
        relative_time: bool,
    },
    Perturbed {
        base: Box<MomentSchedule>,
        #[serde(default)]
        perturbations: Vec<Perturbation>,
    },
}

impl TryFrom<MomentScheduleRepr> for MomentSchedule {
    type Error = GaitError;
    fn try_from(r: MomentScheduleRepr) -> Result<Self> {
        let s = match r {
            MomentScheduleRepr::Constant { moments } => Self::Constant { moments },
            MomentScheduleRepr::Fourier { period, terms } => Self::Fourier { period, terms },
            MomentScheduleRepr::Table(t) => Self::Table(t),
            MomentScheduleRepr::PerPhase {
                phases,
                relative_time,
            } => Self::PerPhase {
                phases,
                relative_time,
            },
            MomentScheduleRepr::Perturbed {
                base,
                perturbations,
            } => Self::Perturbed {
                base,
                perturbations,
            },
        };
        // Inner schedules were validated when they were deserialized.
        s.validate_node("schedule")?;
        Ok(s)
    }
}

impl Default for MomentSchedule {
    /// All moments zero (passive joints).
    fn default() -> Self {
        Self::zero()
    }
}

impl MomentSchedule {
    /// All six moments zero.
    pub fn zero() -> Self {
        Self::Constant {
            moments: [0.0; N_MOMENTS],
        }
    }

    /// A validated [`MomentSchedule::Fourier`].
    pub fn fourier(period: f64, terms: [FourierJoint; N_MOMENTS]) -> Result<Self> {
        Self::Fourier { period, terms }.validated()
    }

    /// A validated [`MomentSchedule::PerPhase`] from schedules for phases 1…4.
    pub fn per_phase(phases: [MomentSchedule; 4], relative_time: bool) -> Result<Self> {
        Self::PerPhase {
            phases: phases.map(Box::new),
            relative_time,
        }
        .validated()
    }

    /// `self` with `perturbations` applied (validated).
    pub fn perturbed(self, perturbations: Vec<Perturbation>) -> Result<Self> {
        Self::Perturbed {
            base: Box::new(self),
            perturbations,
        }
        .validated()
    }

    /// `self` if [`MomentSchedule::validate`] passes.
    pub fn validated(self) -> Result<Self> {
        self.validate()?;
        Ok(self)
    }

    /// Checks the whole tree: finite values, `period > 0`, Fourier `a`/`b` of equal length,
    /// joint indices < 6, time windows with finite `start < end`. The error's name is the
    /// path to the fault, e.g. `schedule.phases[2].period`.
    pub fn validate(&self) -> Result<()> {
        self.validate_tree("schedule")
    }

    fn validate_tree(&self, path: &str) -> Result<()> {
        self.validate_node(path)?;
        match self {
            Self::PerPhase { phases, .. } => phases
                .iter()
                .enumerate()
                .try_for_each(|(i, p)| p.validate_tree(&format!("{path}.phases[{i}]"))),
            Self::Perturbed { base, .. } => base.validate_tree(&format!("{path}.base")),
            _ => Ok(()),
        }
    }

    /// Checks this node only (not inner schedules).
    fn validate_node(&self, path: &str) -> Result<()> {
        match self {
            Self::Constant { moments } => {
                if let Some(j) = moments.iter().position(|v| !v.is_finite()) {
                    return Err(GaitError::invalid_argument(
                        format!("{path}.moments[{j}]"),
                        format!("{} = {} N·m is not finite", MOMENT_NAMES[j], moments[j]),
                    ));
                }
            }
            Self::Fourier { period, terms } => {
                if !(period.is_finite() && *period > 0.0) {
                    return Err(GaitError::invalid_argument(
                        format!("{path}.period"),
                        format!("must be finite and > 0 s, got {period}"),
                    ));
                }
                for (j, term) in terms.iter().enumerate() {
                    term.validate(&format!("{path}.terms[{j}] ({})", MOMENT_NAMES[j]))?;
                }
            }
            // A MomentTable cannot be built invalid.
            Self::Table(_) | Self::PerPhase { .. } => {}
            Self::Perturbed { perturbations, .. } => {
                for (i, p) in perturbations.iter().enumerate() {
                    p.validate(&format!("{path}.perturbations[{i}]"))?;
                }
            }
        }
        Ok(())
    }

    /// The first time after `t` (s) at which the schedule, evaluated as [`Self::at`] is in
    /// `phase`, is not smooth: a table knot, or the edge of a perturbation's time window;
    /// `∞` if there is none. Adaptive integrators stop there (their error estimates assume
    /// a smooth right-hand side); a window's phase edges are phase changes, which the
    /// simulator handles anyway.
    pub fn next_breakpoint(&self, t: f64, phase: Phase, phase_start: f64) -> f64 {
        match self {
            Self::Constant { .. } | Self::Fourier { .. } => f64::INFINITY,
            Self::Table(table) => table.next_knot_time(t),
            Self::PerPhase {
                phases,
                relative_time,
            } => {
                let inner = &phases[phase.index().min(3)];
                if *relative_time {
                    // Back in absolute time a breakpoint can round onto `t`: then it is
                    // passed, and the next one is asked for (each answer is later).
                    let mut tau = t - phase_start;
                    loop {
                        let next = inner.next_breakpoint(tau, phase, 0.0);
                        if !next.is_finite() || next + phase_start > t {
                            return next + phase_start;
                        }
                        tau = next;
                    }
                } else {
                    inner.next_breakpoint(t, phase, phase_start)
                }
            }
            Self::Perturbed {
                base,
                perturbations,
            } => {
                let passed = t + 4.0 * f64::EPSILON * t.abs().max(1.0);
                perturbations
                    .iter()
                    .filter_map(|p| match p.window {
                        Window::Time { start, end } => {
                            [start, end].into_iter().find(|&edge| edge > passed)
                        }
                        Window::Always | Window::Phase(_) => None,
                    })
                    .fold(base.next_breakpoint(t, phase, phase_start), f64::min)
            }
        }
    }

    /// The table piece that [`Self::at`] evaluates at `(t, phase, phase_start)` before any
    /// perturbation ([`Self::perturbations`], applied after it in order), for a caller that
    /// evaluates at many nearby times: [`TablePiece::at`] then gives bitwise what `at` gives
    /// (perturbations aside) while `t` stays in the piece. `None` unless the schedule is a
    /// table, a per-phase schedule whose phase is a table, or one of those perturbed, and
    /// `t` falls strictly inside a table interval.
    pub fn local_piece(&self, t: f64, phase: Phase, phase_start: f64) -> Option<TablePiece> {
        match self {
            Self::Perturbed { base, .. } => base.unperturbed_piece(t, phase, phase_start),
            _ => self.unperturbed_piece(t, phase, phase_start),
        }
    }

    /// [`Self::local_piece`] of a schedule that is not itself perturbed.
    fn unperturbed_piece(&self, t: f64, phase: Phase, phase_start: f64) -> Option<TablePiece> {
        match self {
            Self::Table(table) => table.piece_at(t, 0.0),
            Self::PerPhase {
                phases,
                relative_time,
            } => match &*phases[phase.index().min(3)] {
                // `at` hands the inner table `t − phase_start` (relative) or `t`.
                Self::Table(table) => {
                    table.piece_at(t, if *relative_time { phase_start } else { 0.0 })
                }
                _ => None,
            },
            _ => None,
        }
    }

    /// The perturbations [`Self::at`] applies last (none unless `Perturbed`).
    pub fn perturbations(&self) -> &[Perturbation] {
        match self {
            Self::Perturbed { perturbations, .. } => perturbations,
            _ => &[],
        }
    }

    /// The moments (N·m) at time `t` (s) in `phase`, which began at `phase_start` (s).
    ///
    /// Hot path: no allocation, no panic. Times are absolute except inside a
    /// `PerPhase { relative_time: true, .. }` (see [`MomentSchedule::PerPhase`]).
    ///
    /// ```
    /// use gait_core::onyshko_winter::Phase;
    /// use gait_core::schedule::MomentSchedule;
    /// let c = |m| MomentSchedule::Constant { moments: [m; 6] };
    /// let s = MomentSchedule::per_phase([c(1.0), c(2.0), c(3.0), c(4.0)], false)?;
    /// assert_eq!(s.at(0.5, Phase::FootFlat, 0.4)[0], 3.0);
    /// # Ok::<(), gait_core::GaitError>(())
    /// ```
    pub fn at(&self, t: f64, phase: Phase, phase_start: f64) -> Moments {
        match self {
            Self::Constant { moments } => Moments::from(*moments),
            Self::Fourier { period, terms } => {
                let (c, s) = fundamental(t, *period);
                Moments::from_fn(|j, _| terms[j].eval(c, s))
            }
            Self::Table(table) => table.at_time(t),
            Self::PerPhase {
                phases,
                relative_time,
            } => {
                let inner = &phases[phase.index().min(3)];
                if *relative_time {
                    inner.at(t - phase_start, phase, 0.0)
                } else {
                    inner.at(t, phase, phase_start)
                }
            }
            Self::Perturbed {
                base,
                perturbations,
            } => {
                let mut m = base.at(t, phase, phase_start);
                for p in perturbations {
                    p.apply(&mut m, t, phase);
                }
                m
            }
        }
    }
}
