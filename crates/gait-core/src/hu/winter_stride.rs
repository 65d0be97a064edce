//! Whole-body inverse dynamics of the nine-segment model over Winter's stride (Appendix A,
//! right heel contact frame 28 → frame 97) and the ground reaction forces it implies.
//!
//! # Kinematics
//!
//! Winter's trial has the right side only; the left leg is the right leg half a stride
//! (34.5 frames of 69, 0.4936 s) later — the usual symmetry assumption
//! (`data/winter/README.md`). Per right-leg segment the absolute angle series over frames
//! 1–106 (69.9 Hz) is
//!
//! | nine-segment segment | angle | source |
//! |---|---|---|
//! | stance toe (tip → MTP) | constant: the mean θ(toe → mt5) over [`FLAT_FOOT`] | A.1 raw `toe`, `mt5` markers |
//! | hindfoot / swing foot (MTP → ankle) | `foot_theta_deg` (mt5 → ankle) | A.3 |
//! | shank (ankle → knee) | `leg_theta_deg` | A.3 |
//! | thigh (knee → hip) | `thigh_theta_deg` | A.3 |
//! | HAT (hip → rib cage) | `halfhat_theta_deg` | A.3 |
//!
//! each smoothed by the zero-lag Butterworth at [`CUTOFF_HZ`] and differentiated by central
//! differences ([`crate::filter`]) (A.3 is already filtered by Winter). The stance toes lie
//! flat, so the MTP joint is a fixed point and the hindfoot rotates about it: the raw toe
//! and mt5 markers (A.2(d), their filtered version, is missing) scatter by ±3 mm, ±0.04 rad on
//! the 7 cm toe, which the pinned chain would carry, as ≈ 100 rad/s² after a 6 Hz filter, into
//! every segment above. The toe tip's horizontal position x_t is the toe marker's (smoothed
//! the same way; ẍ_t enters eq. (5) through E). The left leg's values at frame f are the right
//! leg's at f ± 34.5, by cubic Hermite interpolation (θ, θ̇) and linear for θ̈.
//!
//! # How well a pinned chain fits marker data
//!
//! The chain has constant segment lengths; Winter's markers do not (knee–ankle varies by
//! 3.2 cm over the stride, hip–knee by 0.8 cm), and before the force plate reads zero at
//! toe-off the toe marker already moves 1.5 cm per frame. The chain's vertical accelerations
//! inherit these errors (≈ 0.1–0.2 g in mid single support, more within ≈ 4 frames of a
//! change of stance foot, where the pinned toe is about to leave the floor), and its vertical
//! momentum jumps where the chain is re-rooted on the other toe: the stride integral of the
//! vertical force, W T for a periodic motion, comes out ≈ 18 % low (`tests/hu_winter_grf.rs`
//! prints the numbers).
//!
//! # Which foot is the stance toe
//!
//! The nine-segment chain is rooted at the stance toe tip (pinned, ẍ_t = 0) with the other
//! foot's heel as the second contact (Hu et al. Sect. II). Over the stride (right-foot events
//! from A.5: RHC 28, RTO 70; left by symmetry: LTO 35.5, LHC 62.5):
//!
//! | frames | stance toe | swing heel | case |
//! |---|---|---|---|
//! | 28–35 | left | right (on the floor) | double support |
//! | 36–62 | right | left (in the air) | single support |
//! | 63–69 | right | left (on the floor) | double support |
//! | 70–97 | left | right (in the air) | single support |
//!
//! # Ground reactions
//!
//! Newton for the whole body fixes F_g1 + F_g8 = Σ m_i (ẍ_i + g ŷ) with ẍ from eq. (5) of the
//! stance-rooted chain; in single support F_g8 = 0. In double support the split is
//! [`DoubleSupportSplit::Measured`] — the swing heel carries Winter's force-plate reading of
//! that foot (A.5 for the right foot, A.5 half a stride away for the left) — or
//! [`DoubleSupportSplit::Friction`], the sliding relations (12), (13)
//! ([`RawModel::heel_force_from_friction`]). Every force and moment then follows from
//! [`RawModel::inverse_dynamics`] (eqs. (22), (4)).
//!
//! # Body
//!
//! Segment lengths are the mean marker distances of the trial (toe–mt5 from A.1, mt5–ankle
//! from A.1, ankle–knee and knee–hip from A.2); masses and inertias are Winter's fitted values
//! (`data/winter/README.md`, [`crate::hu::leg_inverse::LegParams::winter_fitted`]) with the HAT
//! = 56.7 kg − both legs; the stance foot is split as [`crate::hu::body::FootSplit`] (toe 10 %
//! of the mass, a uniform rod); the HAT CG is placed where A.3 puts it relative to the hip and
//! the hip → rib-cage line (mean over the trial).

use crate::filter::{central_differences, Butterworth};
use crate::hu::body::{BodyParams, FootSplit, LocalPoint, SegmentParams};
use crate::hu::cases::HuState;
use crate::hu::leg_inverse::LegParams;
use crate::hu::raw::{Angles, RawModel, Torques};
use crate::hu::winter_trial::{Table, BODY_MASS, FRAME_RATE};
use crate::math::{Real, Vec2};
use crate::{GaitError, Result};

/// First and last frame of the stride: right heel contact to the next right heel contact.
pub const STRIDE: core::ops::RangeInclusive<usize> = 28..=97;
/// Half a stride in frames (69 / 2).
pub const HALF_STRIDE_FRAMES: Real = 34.5;
/// Frames with the right foot flat and still (A.3 foot ω ≈ 0), where the stance toe tip and
/// MTP joint are located.
pub const FLAT_FOOT: core::ops::RangeInclusive<usize> = 38..=55;
/// Butterworth cut-off for the angles (Hz): Winter's choice for gait markers.
pub const CUTOFF_HZ: Real = 6.0;
/// Gravity (m/s²) used with Winter's data (as `tests/hu_winter.rs`).
pub const GRAVITY: Real = 9.81;

/// Which foot.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// Right (the measured one).
    Right,
    /// Left (the right half a stride away).
    Left,
}

/// How double support splits the load (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DoubleSupportSplit {
    /// The swing heel carries that foot's force-plate reading.
    Measured,
    /// Both contacts at the sliding ratios: F_x = `toe` F_y at the stance toe, F_x = `heel` F_y
    /// at the swing heel (eqs. (12), (13)).
    Friction {
        /// k_t (> 0: the trailing toe pushes forward).
        toe: Real,
        /// k_h (< 0: the leading heel brakes).
        heel: Real,
    },
}

/// Smoothed series of one right-leg segment angle over frames 1…n.
#[derive(Clone, Debug, PartialEq)]
struct Series {
    theta: Vec<Real>,
    omega: Vec<Real>,
    alpha: Vec<Real>,
}

impl Series {
    fn smooth(raw: &[Real]) -> Result<Self> {
        let mut unwrapped = raw.to_vec();
        let two_pi = 2.0 * std::f64::consts::PI;
        for k in 1..unwrapped.len() {
            let d = unwrapped[k] - unwrapped[k - 1];
            unwrapped[k] -= two_pi * (d / two_pi).round();
        }
        let theta = Butterworth::new(CUTOFF_HZ, FRAME_RATE)?.filter(&unwrapped)?;
        let (omega, alpha) = central_differences(&theta, 1.0 / FRAME_RATE)?;
        Ok(Self {
            theta,
            omega,
            alpha,
        })
    }

    /// (θ, θ̇, θ̈) at the (1-based, fractional) frame `u`: cubic Hermite in θ with the θ̇
    /// slopes, linear in θ̈.
    fn at(&self, u: Real) -> (Real, Real, Real) {
        let n = self.theta.len();
        let x = (u - 1.0).clamp(0.0, (n - 1) as Real);
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let k = (x.floor() as usize).min(n.saturating_sub(2));
        let s = x - k as Real;
        let h = 1.0 / FRAME_RATE;
        let (p0, p1) = (self.theta[k], self.theta[k + 1]);
        let (m0, m1) = (self.omega[k] * h, self.omega[k + 1] * h);
        let (s2, s3) = (s * s, s * s * s);
        let theta = (2.0 * s3 - 3.0 * s2 + 1.0) * p0
            + (s3 - 2.0 * s2 + s) * m0
            + (-2.0 * s3 + 3.0 * s2) * p1
            + (s3 - s2) * m1;
        let dtheta = ((6.0 * s2 - 6.0 * s) * p0
            + (3.0 * s2 - 4.0 * s + 1.0) * m0
            + (-6.0 * s2 + 6.0 * s) * p1
            + (3.0 * s2 - 2.0 * s) * m1)
            / h;
        let alpha = (1.0 - s) * self.alpha[k] + s * self.alpha[k + 1];
        (theta, dtheta, alpha)
    }
}

/// Winter's stride prepared for the nine-segment model.
#[derive(Clone, Debug, PartialEq)]
pub struct WinterStride {
    /// The body (module docs).
    pub body: BodyParams,
    /// Right-leg stance toe, stance hindfoot, shank, thigh, HAT and swing-foot angle series.
    series: [Series; 7],
    /// A.5 right-foot ground reaction per frame (N).
    grf: Vec<Vec2>,
}

/// One frame of the whole-body inverse dynamics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StrideFrame {
    /// Frame number (1-based, as in the book).
    pub frame: usize,
    /// Time since right heel contact (s).
    pub t: Real,
    /// Percentage of the stride (0 at frame 28, 100 at frame 97).
    pub percent: Real,
    /// The stance-toe foot of the nine-segment chain.
    pub stance: Side,
    /// Whether the swing heel is on the floor.
    pub double_support: bool,
    /// Model ground force on the right foot (N).
    pub right: Vec2,
    /// Model ground force on the left foot (N).
    pub left: Vec2,
    /// Winter's force plate under the right foot (A.5), N.
    pub measured_right: Vec2,
    /// Winter's right plate half a stride away: the left foot by symmetry (N).
    pub measured_left: Vec2,
    /// The nine-segment moments τ (N·m).
    pub tau: Torques,
}

impl StrideFrame {
    /// Total model ground force (N).
    pub fn total(&self) -> Vec2 {
        self.right + self.left
    }
}

fn mean<I: Iterator<Item = Real>>(it: I) -> Real {
    let (s, n) = it.fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    s / n.max(1) as Real
}

impl WinterStride {
    /// Parses Tables A.1, A.2, A.3 and A.5 (CSV text as in `data/winter/`).
    ///
    /// # Errors
    /// [`GaitError::Parse`] naming the file, line and column of a missing or malformed value.
    pub fn parse(a1: &str, a2: &str, a3: &str, a5: &str) -> Result<Self> {
        let t1 = Table::parse("winter_A1_raw_coordinates.csv", a1)?;
        let t2 = Table::parse("winter_A2_filtered_marker_kinematics.csv", a2)?;
        let t3 = Table::parse("winter_A3_segment_kinematics.csv", a3)?;
        let t5 = Table::parse("winter_A5_reaction_forces_moments.csv", a5)?;
        let n = t3.rows.len();
        for t in [&t1, &t2, &t5] {
            if t.rows.len() != n {
                return Err(GaitError::Parse {
                    file: t.file.into(),
                    line: 0,
                    column: String::new(),
                    reason: format!("{} frames, A.3 has {n}", t.rows.len()),
                });
            }
        }
        let marker = |t: &Table, r: usize, name: &str, unit: &str, scale: Real| -> Result<Vec2> {
            Ok(Vec2::new(
                t.get(r, &format!("{name}_x_{unit}"))? * scale,
                t.get(r, &format!("{name}_y_{unit}"))? * scale,
            ))
        };
        let mut raw: [Vec<Real>; 5] = Default::default();
        let mut grf = Vec::with_capacity(n);
        let (mut hind_len, mut shank_len, mut thigh_len) = (vec![], vec![], vec![]);
        let (mut toe_pts, mut mt5_pts, mut ankle_pts) = (vec![], vec![], vec![]);
        let (mut hat_along, mut hat_normal) = (vec![], vec![]);
        let (mut heel_along, mut heel_normal) = (vec![], vec![]);
        for r in 0..n {
            let toe = marker(&t1, r, "toe", "cm", 0.01)?;
            let mt5 = marker(&t1, r, "mt5", "cm", 0.01)?;
            let ankle1 = marker(&t1, r, "ankle", "cm", 0.01)?;
            let heel1 = marker(&t1, r, "heel", "cm", 0.01)?;
            let ankle = marker(&t2, r, "ankle", "m", 1.0)?;
            let knee = marker(&t2, r, "knee", "m", 1.0)?;
            let hip = marker(&t2, r, "hip", "m", 1.0)?;
            for (j, seg) in ["foot", "leg", "thigh", "halfhat"].iter().enumerate() {
                raw[j + 1].push(t3.get(r, &format!("{seg}_theta_deg"))?.to_radians());
            }
            toe_pts.push(toe);
            mt5_pts.push(mt5);
            ankle_pts.push(ankle);
            hind_len.push((ankle1 - mt5).norm());
            shank_len.push((knee - ankle).norm());
            thigh_len.push((hip - knee).norm());
            // HAT CG in the hip → rib-cage frame (e along the line, n turned +90°).
            let e = crate::math::unit(raw[4][r]);
            let nrm = Vec2::new(-e.y, e.x);
            let cg = marker(&t3, r, "halfhat_cm", "m", 1.0)?;
            hat_along.push((cg - hip).dot(&e));
            hat_normal.push((cg - hip).dot(&nrm));
            // Heel in the mt5 → ankle frame, from mt5.
            let ef = (ankle1 - mt5).normalize();
            let nf = Vec2::new(-ef.y, ef.x);
            heel_along.push((heel1 - mt5).dot(&ef));
            heel_normal.push((heel1 - mt5).dot(&nf));
            grf.push(Vec2::new(
                t5.get(r, "foot_ground_Rx_N")?,
                t5.get(r, "foot_ground_Ry_N")?,
            ));
        }
        // The stance toes lie flat on the floor: the toe segment (tip → MTP) keeps its mean
        // flat-foot marker direction, so the MTP joint is a fixed point and the hindfoot
        // (A.3's mt5 → ankle line) rotates about it. The raw toe and mt5 markers move by
        // ±3 mm (±0.04 rad on the 7 cm toe) — noise that the chain would otherwise carry, as
        // ≈ 100 rad/s² at 6 Hz, into every segment above the toe.
        let flat: Vec<usize> = FLAT_FOOT.map(|f| f - 1).collect();
        let avg = |pts: &[Vec2]| flat.iter().map(|&r| pts[r]).sum::<Vec2>() / flat.len() as Real;
        let toe_vec = avg(&mt5_pts) - avg(&toe_pts);
        let series = [
            Series {
                theta: vec![toe_vec.y.atan2(toe_vec.x); n],
                omega: vec![0.0; n],
                alpha: vec![0.0; n],
            },
            Series::smooth(&raw[1])?,
            Series::smooth(&raw[2])?,
            Series::smooth(&raw[3])?,
            Series::smooth(&raw[4])?,
            Series::smooth(&raw[1])?,
            Series::smooth(&toe_pts.iter().map(|p| p.x).collect::<Vec<_>>())?,
        ];
        let toe_len = toe_vec.norm();
        let leg = LegParams::winter_fitted();
        let split = FootSplit::default();
        let (lt, lh) = (toe_len, mean(hind_len.into_iter()));
        let swing_len = lh;
        let (ls, lth) = (mean(shank_len.into_iter()), mean(thigh_len.into_iter()));
        let toe_mass = split.toe_mass_fraction * leg.foot.mass;
        let toe = SegmentParams {
            mass: toe_mass,
            inertia: toe_mass * lt * lt / 12.0,
            length: lt,
            cg_from_distal: 0.5 * lt,
            cg_normal: 0.0,
        };
        let hindfoot = SegmentParams {
            mass: leg.foot.mass - toe_mass,
            inertia: (1.0 - split.toe_mass_fraction) * leg.foot.inertia,
            length: lh,
            cg_from_distal: 0.5 * lh,
            cg_normal: 0.0,
        };
        let shank = SegmentParams {
            mass: leg.leg.mass,
            inertia: leg.leg.inertia,
            length: ls,
            cg_from_distal: (1.0 - crate::hu::body::winter_table_4_1::SHANK_CG_FROM_PROXIMAL) * ls,
            cg_normal: 0.0,
        };
        let thigh = SegmentParams {
            mass: leg.thigh.mass,
            inertia: leg.thigh.inertia,
            length: lth,
            cg_from_distal: (1.0 - crate::hu::body::winter_table_4_1::THIGH_CG_FROM_PROXIMAL) * lth,
            cg_normal: 0.0,
        };
        let hat_mass = BODY_MASS - 2.0 * (leg.foot.mass + leg.leg.mass + leg.thigh.mass);
        let along = mean(hat_along.into_iter());
        let hat_len = along / crate::hu::body::winter_table_4_1::HAT_CG_FROM_TROCHANTER;
        let hat = SegmentParams {
            mass: hat_mass,
            inertia: hat_mass * (crate::hu::body::winter_table_4_1::HAT_RG_CG * hat_len).powi(2),
            length: hat_len,
            cg_from_distal: along,
            cg_normal: mean(hat_normal.into_iter()),
        };
        let swing_foot = SegmentParams {
            mass: leg.foot.mass,
            inertia: leg.foot.inertia,
            length: swing_len,
            cg_from_distal: 0.5 * swing_len,
            cg_normal: 0.0,
        };
        let body = BodyParams::from_segments(
            [toe, hindfoot, shank, thigh, hat, thigh, shank, swing_foot],
            LocalPoint {
                along: mean(heel_along.into_iter()),
                normal: mean(heel_normal.into_iter()),
            },
        )?;
        Ok(Self { body, series, grf })
    }

    /// Right-leg (stance toe, stance hindfoot, shank, thigh, swing foot) angles, rates and
    /// accelerations at frame `u`.
    fn leg(&self, u: Real) -> [(Real, Real, Real); 5] {
        [0, 1, 2, 3, 5].map(|j| self.series[j].at(u))
    }

    /// The right plate at fractional frame `u` (linear), zero outside the table.
    fn plate(&self, u: Real) -> Vec2 {
        let n = self.grf.len();
        let x = u - 1.0;
        if !(0.0..=(n - 1) as Real).contains(&x) {
            return Vec2::zeros();
        }
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let k = (x.floor() as usize).min(n - 2);
        let s = x - k as Real;
        self.grf[k] * (1.0 - s) + self.grf[k + 1] * s
    }

    /// The frame of the right leg that the left leg repeats at frame `f` (module docs).
    fn left_source(f: usize) -> Real {
        let f = f as Real;
        if f + HALF_STRIDE_FRAMES <= 96.5 {
            f + HALF_STRIDE_FRAMES
        } else {
            f - HALF_STRIDE_FRAMES
        }
    }

    /// Whole-body inverse dynamics over the stride (module docs), one [`StrideFrame`] per
    /// frame 28…97.
    ///
    /// ```
    /// # use gait_core::hu::winter_stride::{WinterStride, DoubleSupportSplit};
    /// # let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/src/hu/testdata/");
    /// # let read = |f: &str| std::fs::read_to_string(format!("{dir}{f}")).unwrap();
    /// let stride = WinterStride::parse(
    ///     &read("winter_A1_raw_coordinates.csv"),
    ///     &read("winter_A2_filtered_marker_kinematics.csv"),
    ///     &read("winter_A3_segment_kinematics.csv"),
    ///     &read("winter_A5_reaction_forces_moments.csv"),
    /// )?;
    /// let frames = stride.ground_reactions(DoubleSupportSplit::Measured)?;
    /// assert_eq!(frames.len(), 70);
    /// # Ok::<(), gait_core::GaitError>(())
    /// ```
    ///
    /// # Errors
    /// From the model or the friction split.
    pub fn ground_reactions(&self, split: DoubleSupportSplit) -> Result<Vec<StrideFrame>> {
        let model = RawModel::new(&self.body, GRAVITY)?;
        let first = *STRIDE.start();
        let span = (STRIDE.end() - first) as Real;
        let mut out = Vec::with_capacity(STRIDE.count());
        for f in STRIDE {
            let right = self.leg(f as Real);
            let u_left = Self::left_source(f);
            let left = self.leg(u_left);
            let hat = self.series[4].at(f as Real);
            // Stance and contact (module table).
            let (stance, double_support) = match f {
                28..=35 => (Side::Left, true),
                36..=62 => (Side::Right, false),
                63..=69 => (Side::Right, true),
                _ => (Side::Left, false),
            };
            let (st, sw) = match stance {
                Side::Right => (right, left),
                Side::Left => (left, right),
            };
            // θ: stance toe, hindfoot, shank, thigh, HAT, swing thigh, shank, foot.
            let rows = [st[0], st[1], st[2], st[3], hat, sw[3], sw[2], sw[4]];
            let toe_x = self.series[6].at(match stance {
                Side::Right => f as Real,
                Side::Left => u_left,
            });
            let state = HuState {
                theta: Angles::from_fn(|i, _| rows[i].0),
                theta_dot: Angles::from_fn(|i, _| rows[i].1),
                x_t: toe_x.0,
                x_t_dot: toe_x.1,
            };
            let x_t_ddot = toe_x.2;
            let theta_ddot = Angles::from_fn(|i, _| rows[i].2);
            let measured_right = self.plate(f as Real);
            let measured_left = self.plate(u_left);
            let heel = if double_support {
                match split {
                    DoubleSupportSplit::Measured => match stance {
                        Side::Right => measured_left,
                        Side::Left => measured_right,
                    },
                    DoubleSupportSplit::Friction { toe, heel } => {
                        model.heel_force_from_friction(&state, &theta_ddot, x_t_ddot, toe, heel)?
                    }
                }
            } else {
                Vec2::zeros()
            };
            let sol = model.inverse_dynamics(&state, &theta_ddot, x_t_ddot, heel);
            let toe_force = Vec2::new(sol.forces[0], sol.forces[1]);
            let heel_force = Vec2::new(sol.forces[16], sol.forces[17]);
            let (r, l) = match stance {
                Side::Right => (toe_force, heel_force),
                Side::Left => (heel_force, toe_force),
            };
            out.push(StrideFrame {
                frame: f,
                t: (f - first) as Real / FRAME_RATE,
                percent: 100.0 * (f - first) as Real / span,
                stance,
                double_support,
                right: r,
                left: l,
                measured_right,
                measured_left,
                tau: sol.tau,
            });
        }
        Ok(out)
    }
}

/// ∫ F_y dt over the frames by the trapezoidal rule (N·s), with `force` picking the component.
pub fn vertical_impulse(frames: &[StrideFrame], force: impl Fn(&StrideFrame) -> Vec2) -> Real {
    frames
        .windows(2)
        .map(|w| 0.5 * (force(&w[0]).y + force(&w[1]).y) * (w[1].t - w[0].t))
        .sum()
}
