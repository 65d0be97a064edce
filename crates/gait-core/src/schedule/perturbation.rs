//! Perturbations of one joint moment inside a window: `M_j ← scale · M_j + offset`.
//!
//! The CLI form `JOINT:WINDOW:CHANGE` is documented at [`Perturbation::parse`].

use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::error::{GaitError, Result};
use crate::onyshko_winter::{Moments, Phase, MOMENT_NAMES, N_MOMENTS};

/// When a [`Perturbation`] applies.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Window {
    /// At all times.
    Always,
    /// Whenever the model is in this phase.
    Phase(Phase),
    /// For `start ≤ t < end` (s), with `t` the time the enclosing [`MomentSchedule::Perturbed`]
    /// is evaluated at (absolute, unless it sits inside a phase-relative
    /// [`MomentSchedule::PerPhase`]).
    ///
    /// [`MomentSchedule::Perturbed`]: super::MomentSchedule::Perturbed
    /// [`MomentSchedule::PerPhase`]: super::MomentSchedule::PerPhase
    Time {
        /// Start (s), inclusive.
        start: f64,
        /// End (s), exclusive; > `start`.
        end: f64,
    },
}

impl Window {
    /// Whether the window contains time `t` (s) in `phase`.
    #[inline]
    pub fn contains(&self, t: f64, phase: Phase) -> bool {
        match *self {
            Window::Always => true,
            Window::Phase(p) => p == phase,
            Window::Time { start, end } => start <= t && t < end,
        }
    }
}

/// `M_joint ← scale · M_joint + offset` while `window` holds.
///
/// ```
/// use gait_core::onyshko_winter::Phase;
/// use gait_core::schedule::{Perturbation, Window};
/// let p: Perturbation = "left_ankle:phase1:+20%".parse()?;
/// assert_eq!(p, Perturbation { joint: 5, window: Window::Phase(Phase::DoubleSupport), scale: 1.2, offset: 0.0 });
/// # Ok::<(), gait_core::GaitError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Perturbation {
    /// Joint index 0…5 in [`Moments`] order (`M_ra, M_rk, M_rh, M_lh, M_lk, M_la`).
    /// Serialized as its name (`"M_la"`); read from an index or any name [`joint_index`]
    /// accepts.
    #[serde(with = "joint_serde")]
    pub joint: usize,
    /// When it applies.
    pub window: Window,
    /// Multiplier (1.0 = none).
    #[serde(default = "one")]
    pub scale: f64,
    /// Added moment (N·m), after scaling.
    #[serde(default)]
    pub offset: f64,
}

fn one() -> f64 {
    1.0
}

impl Perturbation {
    /// Parses the CLI form; the error ([`GaitError::InvalidArgument`]) quotes the bad part.
    ///
    /// # Grammar
    ///
    /// ```text
    /// PERTURBATION := JOINT ":" WINDOW ":" CHANGE
    /// JOINT  := 0 … 5 | M_ra | M_rk | M_rh | M_lh | M_lk | M_la        (case-insensitive)
    ///         | ra | rk | rh | lh | lk | la
    ///         | right_ankle | right_knee | right_hip | left_hip | left_knee | left_ankle
    ///                                                    ("-" may replace "_")
    /// WINDOW := always | all | "*"
    ///         | phase1 … phase4 | p1 … p4                (Onyshko & Winter phase numbers)
    ///         | t START "-" END  [with optional "s" after each number]   START < END, seconds
    /// CHANGE := ("+" | "-") P "%"                         scale = 1 ± P/100
    ///         | ("*" | "x") F                             scale = F
    ///         | ["+" | "-"] X UNIT, UNIT = Nm | N·m | N m | N*m   offset = ±X (N·m)
    /// ```
    ///
    /// Examples: `left_ankle:phase1:+20%` (the paper's "left ankle moment +20 % in Phase 1"),
    /// `M_la:phase1:*1.2` (the same), `right_knee:t0.1-0.2:+5Nm`, `3:always:-10%`.
    pub fn parse(s: &str) -> Result<Self> {
        let err = |reason: String| GaitError::invalid_argument("perturbation", reason);
        let parts: Vec<&str> = s.split(':').map(str::trim).collect();
        let [joint, window, change] = parts[..] else {
            return Err(err(format!(
                "`{s}`: expected JOINT:WINDOW:CHANGE (e.g. left_ankle:phase1:+20%), got {} part(s)",
                parts.len()
            )));
        };
        let joint = joint_index(joint).map_err(|e| err(format!("`{s}`: {}", reason_of(e))))?;
        let window = parse_window(window).map_err(|r| err(format!("`{s}`: {r}")))?;
        let (scale, offset) = parse_change(change).map_err(|r| err(format!("`{s}`: {r}")))?;
        let p = Self {
            joint,
            window,
            scale,
            offset,
        };
        p.validate("perturbation")?;
        Ok(p)
    }

    /// Checks joint < 6, finite scale and offset, a time window with finite `start < end`.
    pub(crate) fn validate(&self, name: &str) -> Result<()> {
        if self.joint >= N_MOMENTS {
            return Err(GaitError::invalid_argument(
                name,
                format!("joint index {} out of range 0…5", self.joint),
            ));
        }
        if !self.scale.is_finite() || !self.offset.is_finite() {
            return Err(GaitError::invalid_argument(
                name,
                format!(
                    "scale {} and offset {} N·m must be finite",
                    self.scale, self.offset
                ),
            ));
        }
        if let Window::Time { start, end } = self.window {
            if !(start.is_finite() && end.is_finite() && start < end) {
                return Err(GaitError::invalid_argument(
                    name,
                    format!("time window needs finite start < end, got {start} s to {end} s"),
                ));
            }
        }
        Ok(())
    }

    /// Applies the perturbation to `m` if the window holds at (`t`, `phase`).
    #[inline]
    pub fn apply(&self, m: &mut Moments, t: f64, phase: Phase) {
        if self.window.contains(t, phase) {
            if let Some(v) = m.get_mut(self.joint) {
                *v = self.scale * *v + self.offset;
            }
        }
    }
}

impl FromStr for Perturbation {
    type Err = GaitError;
    fn from_str(s: &str) -> Result<Self> {
        Self::parse(s)
    }
}

fn reason_of(e: GaitError) -> String {
    match e {
        GaitError::InvalidArgument { reason, .. } => reason,
        other => other.to_string(),
    }
}

const LONG_NAMES: [&str; N_MOMENTS] = [
    "right_ankle",
    "right_knee",
    "right_hip",
    "left_hip",
    "left_knee",
    "left_ankle",
];

/// Joint index 0…5 from an index (`"5"`), a [`MOMENT_NAMES`] entry (`"M_la"`), its short
/// form (`"la"`) or a long name (`"left_ankle"`, `"left-ankle"`); case-insensitive.
///
/// ```
/// use gait_core::schedule::joint_index;
/// assert_eq!(joint_index("left_ankle")?, 5);
/// assert_eq!(joint_index("M_rk")?, 1);
/// assert!(joint_index("left_elbow").is_err());
/// # Ok::<(), gait_core::GaitError>(())
/// ```
pub fn joint_index(name: &str) -> Result<usize> {
    let n = name.trim().to_ascii_lowercase().replace('-', "_");
    if let Ok(i) = n.parse::<usize>() {
        if i < N_MOMENTS {
            return Ok(i);
        }
    }
    let found = (0..N_MOMENTS).find(|&j| {
        let m = MOMENT_NAMES[j].to_ascii_lowercase();
        n == m || Some(n.as_str()) == m.strip_prefix("m_") || n == LONG_NAMES[j]
    });
    found.ok_or_else(|| {
        GaitError::invalid_argument(
            "joint",
            format!(
                "unknown joint `{name}` (expected 0…5, M_ra…M_la, ra…la or right_ankle…left_ankle)"
            ),
        )
    })
}

fn parse_window(w: &str) -> std::result::Result<Window, String> {
    let l = w.to_ascii_lowercase();
    if matches!(l.as_str(), "always" | "all" | "*") {
        return Ok(Window::Always);
    }
    if let Some(num) = l.strip_prefix("phase").or_else(|| l.strip_prefix('p')) {
        return num
            .parse::<i64>()
            .ok()
            .and_then(|n| Phase::from_number(n).ok())
            .map(Window::Phase)
            .ok_or_else(|| format!("bad window `{w}`: phase must be phase1…phase4"));
    }
    if let Some(range) = l.strip_prefix('t') {
        let bad = || format!("bad window `{w}`: expected tSTART-END in seconds, e.g. t0.1-0.2");
        // The separator is a '-' that does not follow an exponent marker.
        let bytes = range.as_bytes();
        let sep = (1..bytes.len())
            .find(|&i| bytes[i] == b'-' && !matches!(bytes[i - 1], b'e' | b'-'))
            .ok_or_else(bad)?;
        let num = |s: &str| -> Option<f64> {
            let s = s.trim();
            let s = s.strip_suffix('s').unwrap_or(s);
            s.parse::<f64>().ok().filter(|v| v.is_finite())
        };
        let start = num(&range[..sep]).ok_or_else(bad)?;
        let end = num(&range[sep + 1..]).ok_or_else(bad)?;
        if start >= end {
            return Err(format!(
                "bad window `{w}`: start {start} s must be before end {end} s"
            ));
        }
        return Ok(Window::Time { start, end });
    }
    Err(format!(
        "bad window `{w}` (expected always, phase1…phase4 or tSTART-END)"
    ))
}

/// `(scale, offset)` of a CHANGE.
fn parse_change(c: &str) -> std::result::Result<(f64, f64), String> {
    let bad =
        || format!("bad change `{c}` (expected +P% / -P%, *F or ±X Nm, e.g. +20%, *1.2, +5Nm)");
    let finite = |s: &str| s.trim().parse::<f64>().ok().filter(|v| v.is_finite());
    if let Some(f) = c.strip_prefix(['*', 'x', '×']) {
        return finite(f).map(|s| (s, 0.0)).ok_or_else(bad);
    }
    if let Some(p) = c.strip_suffix('%') {
        if !p.starts_with(['+', '-']) {
            return Err(bad());
        }
        return finite(p).map(|p| (1.0 + p / 100.0, 0.0)).ok_or_else(bad);
    }
    if let Some(k) = c.find(['N', 'n']) {
        let unit: String = c[k..]
            .chars()
            .filter(|ch| !matches!(ch, ' ' | '·' | '⋅' | '*' | '.'))
            .collect();
        if unit.eq_ignore_ascii_case("nm") {
            return finite(&c[..k]).map(|x| (1.0, x)).ok_or_else(bad);
        }
    }
    Err(bad())
}

/// Serde for [`Perturbation::joint`]: written as the name, read from an index or a name.
mod joint_serde {
    use serde::de::{self, Visitor};
    use serde::{Deserializer, Serializer};

    use super::{joint_index, reason_of};
    use crate::onyshko_winter::{MOMENT_NAMES, N_MOMENTS};

    pub fn serialize<S: Serializer>(j: &usize, s: S) -> std::result::Result<S::Ok, S::Error> {
        match MOMENT_NAMES.get(*j) {
            Some(name) => s.serialize_str(name),
            None => s.serialize_u64(*j as u64),
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> std::result::Result<usize, D::Error> {
        d.deserialize_any(JointVisitor)
    }

    struct JointVisitor;

    impl Visitor<'_> for JointVisitor {
        type Value = usize;
        fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            f.write_str("a joint index 0…5 or a name such as \"M_la\" or \"left_ankle\"")
        }
        fn visit_u64<E: de::Error>(self, v: u64) -> std::result::Result<usize, E> {
            usize::try_from(v)
                .ok()
                .filter(|&i| i < N_MOMENTS)
                .ok_or_else(|| E::custom(format!("joint index {v} out of range 0…5")))
        }
        fn visit_i64<E: de::Error>(self, v: i64) -> std::result::Result<usize, E> {
            u64::try_from(v)
                .map_err(|_| E::custom(format!("joint index {v} out of range 0…5")))
                .and_then(|u| self.visit_u64(u))
        }
        fn visit_str<E: de::Error>(self, v: &str) -> std::result::Result<usize, E> {
            joint_index(v).map_err(|e| E::custom(reason_of(e)))
        }
    }
}
