//! Event functions of the step (Onyshko & Winter 1980, "Implementation"), each a zero
//! crossing located on the dense output.
//!
//! | event | g(t, y) | crossing | watched in | effect |
//! |---|---|---|---|---|
//! | LTO | vertical floor reaction at the left toe | falling | 1 | → Phase 2 |
//! | RFF | right foot angle from flat, θ1 − β | falling | 1, 2 | → Phase 3 (from 1: deferred to LTO) |
//! | RHO | net moment on the fixed right foot about the toe | falling | 3 | → Phase 4 |
//! | LHS | left heel height | falling | 2, 3, 4 | step completed |
//! | FALL | HAT tilt, hip height, knee height against limits; a shank or thigh pointing down | — | all | step ends, fell |
//! | diagnostics | vertical reaction at a right-foot pin; swing toe height | falling | all / 2–4 | reported |
//!
//! The paper checks "every integration interval"; here the sign change found at the end of a
//! step is then located by the root finder to the event tolerance (default 1e-12 s).
//! RFF is watched in Phase 1 too, so that a foot that goes flat before the left toe leaves is
//! not missed: it is reported at once and the Phase 3 contact is taken at LTO.

use serde::{Deserialize, Serialize};

use super::options::FallCriteria;
use super::system::{PhaseSystem, State, VerticalReactions, NY};
use crate::integrate::{Direction, Event, EventFunction};
use crate::onyshko_winter::chain::Trig;
use crate::onyshko_winter::{Phase, Point};
use crate::Result;

/// What an event is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum EventKind {
    /// Left toe off: end of Phase 1.
    #[serde(rename = "LTO")]
    LeftToeOff,
    /// Right foot flat: end of Phase 2.
    #[serde(rename = "RFF")]
    RightFootFlat,
    /// Right heel off: end of Phase 3.
    #[serde(rename = "RHO")]
    RightHeelOff,
    /// Left heel strike: end of the step.
    #[serde(rename = "LHS")]
    LeftHeelStrike,
    /// HAT tilted past the limit.
    #[serde(rename = "FALL_HAT_TILT")]
    FallHatTilt,
    /// Hip below the height limit.
    #[serde(rename = "FALL_HIP_LOW")]
    FallHipLow,
    /// A knee below the floor.
    #[serde(rename = "FALL_KNEE_BELOW_FLOOR")]
    FallKneeBelowFloor,
    /// A shank or thigh turned past horizontal to point down the body (sin θ < 0): the leg
    /// has folded over or is spinning.
    #[serde(rename = "FALL_LEG_INVERTED")]
    FallLegInverted,
    /// The vertical floor reaction at a right-foot pin became negative (the floor would
    /// have to pull).
    #[serde(rename = "RIGHT_REACTION_NEGATIVE")]
    RightReactionNegative,
    /// The swinging left toe went below the floor (toe scuff; the model has no contact there).
    #[serde(rename = "LEFT_TOE_BELOW_FLOOR")]
    LeftToeBelowFloor,
}

impl EventKind {
    /// Short name: `LTO`, `RFF`, `RHO`, `LHS`, `FALL_…`, diagnostics.
    pub fn name(self) -> &'static str {
        match self {
            EventKind::LeftToeOff => "LTO",
            EventKind::RightFootFlat => "RFF",
            EventKind::RightHeelOff => "RHO",
            EventKind::LeftHeelStrike => "LHS",
            EventKind::FallHatTilt => "FALL_HAT_TILT",
            EventKind::FallHipLow => "FALL_HIP_LOW",
            EventKind::FallKneeBelowFloor => "FALL_KNEE_BELOW_FLOOR",
            EventKind::FallLegInverted => "FALL_LEG_INVERTED",
            EventKind::RightReactionNegative => "RIGHT_REACTION_NEGATIVE",
            EventKind::LeftToeBelowFloor => "LEFT_TOE_BELOW_FLOOR",
        }
    }

    /// True for the FALL events.
    pub fn is_fall(self) -> bool {
        matches!(
            self,
            EventKind::FallHatTilt
                | EventKind::FallHipLow
                | EventKind::FallKneeBelowFloor
                | EventKind::FallLegInverted
        )
    }

    /// True for the contact diagnostics.
    pub fn is_diagnostic(self) -> bool {
        matches!(
            self,
            EventKind::RightReactionNegative | EventKind::LeftToeBelowFloor
        )
    }
}

/// An event function of the step: evaluates g for its kind at `(t, y)`.
#[derive(Clone, Copy, Debug)]
pub struct Watch {
    /// What it watches.
    pub kind: EventKind,
    /// Fall limits (for the FALL kinds).
    pub fall: FallCriteria,
}

/// What the kinds that need the model's dynamics (θ̈) read, found before the trigonometry
/// is borrowed (θ̈ and the reactions come from the system's cache, which may solve there).
#[derive(Clone, Copy, Debug)]
struct Dynamics {
    /// Vertical floor reactions (N), for LTO and a pulling right pin.
    reactions: VerticalReactions,
    /// Net moment on the fixed right foot about the toe (N·m), for RHO.
    heel_off_moment: f64,
}

impl Dynamics {
    /// What `kinds` need at `(t, y)`, each part computed at most once; NaN for the rest.
    fn of<'k>(
        kinds: impl Iterator<Item = &'k EventKind>,
        t: f64,
        y: &State,
        sys: &PhaseSystem<'_>,
    ) -> Result<Self> {
        // Which kinds are present, as one bit each (a branch-free pass).
        const { assert!((EventKind::LeftToeBelowFloor as u32) < u32::BITS) };
        let present = kinds.fold(0u32, |bits, &kind| bits | 1 << kind as u32);
        let has = |kind: EventKind| present & (1 << kind as u32) != 0;
        let reactions = has(EventKind::LeftToeOff) || has(EventKind::RightReactionNegative);
        let heel_off = has(EventKind::RightHeelOff);
        let mut dynamics = Self {
            reactions: (f64::NAN, None),
            heel_off_moment: f64::NAN,
        };
        if reactions {
            dynamics.reactions = sys.vertical_reactions(t, y)?;
        }
        if heel_off {
            let qdd = sys.accelerations(t, y)?;
            let qd = sys.velocities(y);
            let moments = sys.moments(t, y);
            let model = sys.model;
            dynamics.heel_off_moment = sys.with_trig(y, |trig| {
                model.right_foot_moment_about_toe_trig(trig, &qd, &qdd, &moments)
            });
        }
        Ok(dynamics)
    }
}

impl Watch {
    /// g at `y`, with `trig` the cosines and sines of θ there and `dynamics` what the
    /// θ̈-dependent kinds read.
    #[inline(always)]
    fn g(&self, y: &State, trig: &Trig, sys: &PhaseSystem<'_>, dynamics: &Dynamics) -> f64 {
        let layout = sys.model.layout(sys.phase);
        let height = |point: Point| layout.height(point).height(trig, sys.s);
        match self.kind {
            EventKind::LeftToeOff => dynamics.reactions.1.unwrap_or(0.0),
            EventKind::RightFootFlat => y[0] - sys.model.params().beta,
            EventKind::RightHeelOff => dynamics.heel_off_moment,
            EventKind::LeftHeelStrike => height(Point::LeftHeel),
            EventKind::FallHatTilt => {
                self.fall.max_hat_tilt - (y[3] - std::f64::consts::FRAC_PI_2).abs()
            }
            EventKind::FallHipLow => height(Point::RightHip) - self.fall.min_hip_height,
            EventKind::FallKneeBelowFloor => height(Point::RightKnee).min(height(Point::LeftKnee)),
            // θ2, θ3 (right shank, thigh), θ5, θ6 (left thigh, shank).
            EventKind::FallLegInverted => trig.sin[1]
                .min(trig.sin[2])
                .min(trig.sin[4].min(trig.sin[5])),
            EventKind::RightReactionNegative => dynamics.reactions.0,
            EventKind::LeftToeBelowFloor => height(Point::LeftToe),
        }
    }
}

impl<'a> EventFunction<PhaseSystem<'a>, NY> for Watch {
    fn value(&mut self, t: f64, y: &State, sys: &mut PhaseSystem<'a>) -> Result<f64> {
        let dynamics = Dynamics::of(std::iter::once(&self.kind), t, y, sys)?;
        Ok(sys.with_trig(y, |trig| self.g(y, trig, sys, &dynamics)))
    }

    /// All of a phase's events at one step end: what needs θ̈ first, each part once, then
    /// every value under a single look-up of the trigonometry.
    fn values(
        events: &mut [Event<Self, NY>],
        t: f64,
        y: &State,
        sys: &mut PhaseSystem<'a>,
        g: &mut [f64],
    ) -> Result<()> {
        let dynamics = Dynamics::of(events.iter().map(|e| &e.g.kind), t, y, sys)?;
        sys.with_trig(y, |trig| {
            for (event, g) in events.iter().zip(g.iter_mut()) {
                *g = event.g.g(y, trig, sys, &dynamics);
            }
        });
        Ok(())
    }
}

/// The events watched in `phase`, in priority order (earlier wins a tie).
pub fn watched(phase: Phase, fall: FallCriteria, strict_contacts: bool) -> Vec<Event<Watch, NY>> {
    let mut kinds = match phase {
        Phase::DoubleSupport => vec![EventKind::LeftToeOff, EventKind::RightFootFlat],
        Phase::HeelPivot => vec![EventKind::RightFootFlat, EventKind::LeftHeelStrike],
        Phase::FootFlat => vec![EventKind::RightHeelOff, EventKind::LeftHeelStrike],
        Phase::ToePivot => vec![EventKind::LeftHeelStrike],
    };
    kinds.extend([EventKind::FallHatTilt, EventKind::FallHipLow]);
    if fall.knee_below_floor {
        kinds.push(EventKind::FallKneeBelowFloor);
    }
    if fall.leg_inverted {
        kinds.push(EventKind::FallLegInverted);
    }
    kinds.push(EventKind::RightReactionNegative);
    if phase != Phase::DoubleSupport {
        kinds.push(EventKind::LeftToeBelowFloor);
    }
    kinds
        .into_iter()
        .map(|kind| {
            let watch = Watch { kind, fall };
            // Diagnostics are reported only, unless strict; RFF in Phase 1 is reported and
            // its contact deferred to LTO.
            let deferred_rff = phase == Phase::DoubleSupport && kind == EventKind::RightFootFlat;
            let terminal = (!kind.is_diagnostic() || strict_contacts) && !deferred_rff;
            if terminal {
                Event::terminal(watch, Direction::Falling)
            } else {
                Event::new(watch, Direction::Falling)
            }
        })
        .collect()
}
