//! Winter's bottom-up inverse dynamics of one measured leg: foot, then leg (shank), then
//! thigh, from the ground reaction force and centre of pressure (Winter, *Biomechanics and
//! Motor Control of Human Movement*, §5.2, "link-segment model", and Appendix A.5).
//!
//! Each segment is a free body with the joint loads at its ends; Newton–Euler about its CG:
//!
//! ```text
//! R_p + R_d + m ĝ·(−g) = m a                  R_p = m (a + g ŷ) − R_d        (linear)
//! M_p + M_d + (r_p − c) × R_p + (r_d − c) × R_d = I α                         (angular)
//!
//! foot:  R_d = F_ground at (COP, 0), M_d = 0           → R_ankle, M_ankle  (on the foot)
//! leg:   R_d = −R_ankle at the ankle, M_d = −M_ankle    → R_knee,  M_knee   (on the leg)
//! thigh: R_d = −R_knee at the knee,   M_d = −M_knee     → R_hip,   M_hip    (on the thigh)
//! ```
//!
//! | code | Winter A.5 column | meaning |
//! |---|---|---|
//! | `ankle_force` | `foot_ankle_Rx_N`, `foot_ankle_Ry_N` | force on the foot at the ankle |
//! | `ankle_moment` | `foot_ankle_moment_Nm` | moment on the foot (< 0 plantarflexor) |
//! | `knee_force` | `leg_knee_Rx_N`, `leg_knee_Ry_N` | force on the leg at the knee |
//! | `knee_moment` | `leg_knee_moment_Nm` | moment on the leg (> 0 extensor) |
//! | `hip_force` | `thigh_hip_Rx_N`, `thigh_hip_Ry_N` | force on the thigh at the hip |
//! | `hip_moment` | `thigh_hip_moment_Nm` | moment on the thigh (< 0 extensor) |
//!
//! Every load acts **on the distal segment** of its joint, +x forward, +y up, counter-clockwise
//! positive — A.5's convention; the proximal segment receives the opposite load. The same
//! moments in the nine-segment model: the stance ankle moment on the hindfoot is τ_32, the knee
//! moment on the shank τ_43, the hip moment on the thigh τ_54 (see [`crate::hu::raw`]).
//!
//! Segment parameters: [`LegParams::winter_fitted`] are the values consistent with Winter's
//! tables (`data/winter/README.md`); [`LegParams::table_4_1`] are the nominal Dempster
//! fractions of Winter's Table 4.1 scaled by body mass and segment lengths.

use serde::{Deserialize, Serialize};

use crate::hu::body::winter_table_4_1 as w;
use crate::math::{Real, Vec2};

/// Mass and moment of inertia about the CG of one leg segment.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LegSegment {
    /// Mass (kg).
    pub mass: Real,
    /// Moment of inertia about the CG (kg·m²).
    pub inertia: Real,
}

/// Parameters of foot, leg (shank) and thigh.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LegParams {
    /// Foot (ankle → 5th metatarsal; CG midway).
    pub foot: LegSegment,
    /// Leg = shank (ankle → knee).
    pub leg: LegSegment,
    /// Thigh (knee → hip).
    pub thigh: LegSegment,
}

impl LegParams {
    /// The parameters consistent with Winter's Appendix A (fitted from the A.3/A.5 balances,
    /// `data/winter/README.md`): masses foot 0.794, leg 2.664, thigh 5.670 kg; inertias about
    /// the CG foot 0.0029, leg 0.0350, thigh 0.0535 kg·m².
    ///
    /// ```
    /// # use gait_core::hu::leg_inverse::LegParams;
    /// let p = LegParams::winter_fitted();
    /// assert_eq!(p.thigh.mass, 5.670);
    /// ```
    pub fn winter_fitted() -> Self {
        Self {
            foot: LegSegment {
                mass: 0.794,
                inertia: 0.0029,
            },
            leg: LegSegment {
                mass: 2.664,
                inertia: 0.0350,
            },
            thigh: LegSegment {
                mass: 5.670,
                inertia: 0.0535,
            },
        }
    }

    /// Nominal Table 4.1 (Dempster via Winter) parameters: m = fraction × `body_mass`,
    /// I = m (ρ L)² with ρ the radius-of-gyration fraction and L the segment length (m):
    /// foot 0.0145 / 0.475, leg 0.0465 / 0.302, thigh 0.100 / 0.323.
    ///
    /// ```
    /// # use gait_core::hu::leg_inverse::LegParams;
    /// let p = LegParams::table_4_1(56.7, 0.15, 0.40, 0.40);
    /// assert!((p.leg.mass - 0.0465 * 56.7).abs() < 1e-12);
    /// ```
    pub fn table_4_1(
        body_mass: Real,
        foot_length: Real,
        leg_length: Real,
        thigh_length: Real,
    ) -> Self {
        let seg = |frac: Real, rg: Real, len: Real| {
            let mass = frac * body_mass;
            LegSegment {
                mass,
                inertia: mass * (rg * len).powi(2),
            }
        };
        Self {
            foot: seg(w::FOOT_MASS, w::FOOT_RG_CG, foot_length),
            leg: seg(w::SHANK_MASS, w::SHANK_RG_CG, leg_length),
            thigh: seg(w::THIGH_MASS, w::THIGH_RG_CG, thigh_length),
        }
    }
}

/// Measured motion of one segment in one frame.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct SegmentMotion {
    /// CG position (m).
    pub cg: Vec2,
    /// CG acceleration (m/s²).
    pub cg_acceleration: Vec2,
    /// Angular acceleration (rad/s², counter-clockwise positive).
    pub alpha: Real,
}

/// One frame of measured leg data: segment motion (Winter A.3), joint centres (A.2 markers)
/// and the ground reaction (A.5).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct LegFrame {
    /// Foot motion.
    pub foot: SegmentMotion,
    /// Leg (shank) motion.
    pub leg: SegmentMotion,
    /// Thigh motion.
    pub thigh: SegmentMotion,
    /// Ankle centre (lateral malleolus) (m).
    pub ankle: Vec2,
    /// Knee centre (lateral femoral epicondyle) (m).
    pub knee: Vec2,
    /// Hip centre (greater trochanter) (m).
    pub hip: Vec2,
    /// Ground reaction force on the foot (N); zero in swing.
    pub ground_force: Vec2,
    /// Centre of pressure on the floor (m); irrelevant when the force is zero.
    pub cop: Vec2,
}

/// Joint loads on the distal segment of each joint (A.5 convention).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct LegJointLoads {
    /// Force on the foot at the ankle (N).
    pub ankle_force: Vec2,
    /// Moment on the foot at the ankle (N·m; < 0 plantarflexor).
    pub ankle_moment: Real,
    /// Force on the leg at the knee (N).
    pub knee_force: Vec2,
    /// Moment on the leg at the knee (N·m; > 0 extensor).
    pub knee_moment: Real,
    /// Force on the thigh at the hip (N).
    pub hip_force: Vec2,
    /// Moment on the thigh at the hip (N·m; < 0 extensor).
    pub hip_moment: Real,
}

/// z-component of the planar cross product r × F.
#[inline]
fn cross(r: Vec2, f: Vec2) -> Real {
    r.x * f.y - r.y * f.x
}

/// Newton–Euler for one segment: the proximal load (R_p, M_p) from the distal one, both on
/// this segment, R_d acting at `distal_point`, R_p at `proximal_point`.
fn segment_balance(
    seg: LegSegment,
    motion: &SegmentMotion,
    gravity: Real,
    distal_point: Vec2,
    distal_force: Vec2,
    distal_moment: Real,
    proximal_point: Vec2,
) -> (Vec2, Real) {
    let c = motion.cg;
    let r_p = seg.mass * (motion.cg_acceleration + Vec2::new(0.0, gravity)) - distal_force;
    let m_p = seg.inertia * motion.alpha
        - distal_moment
        - cross(distal_point - c, distal_force)
        - cross(proximal_point - c, r_p);
    (r_p, m_p)
}

impl LegParams {
    /// Bottom-up inverse dynamics of one frame (module docs), gravity `gravity` (m/s², −y).
    /// No allocation.
    ///
    /// ```
    /// # use gait_core::hu::leg_inverse::{LegFrame, LegParams};
    /// # use gait_core::math::Vec2;
    /// // A foot at rest on the floor, its weight carried under its CG: no ankle load.
    /// let p = LegParams::winter_fitted();
    /// let mut f = LegFrame::default();
    /// f.foot.cg = Vec2::new(0.1, 0.05);
    /// f.ground_force = Vec2::new(0.0, p.foot.mass * 9.81);
    /// f.cop = Vec2::new(0.1, 0.0);
    /// let loads = p.inverse(&f, 9.81);
    /// assert!(loads.ankle_force.norm() < 1e-12 && loads.ankle_moment.abs() < 1e-12);
    /// ```
    pub fn inverse(&self, frame: &LegFrame, gravity: Real) -> LegJointLoads {
        let (ankle_force, ankle_moment) = segment_balance(
            self.foot,
            &frame.foot,
            gravity,
            frame.cop,
            frame.ground_force,
            0.0,
            frame.ankle,
        );
        let (knee_force, knee_moment) = segment_balance(
            self.leg,
            &frame.leg,
            gravity,
            frame.ankle,
            -ankle_force,
            -ankle_moment,
            frame.knee,
        );
        let (hip_force, hip_moment) = segment_balance(
            self.thigh,
            &frame.thigh,
            gravity,
            frame.knee,
            -knee_force,
            -knee_moment,
            frame.hip,
        );
        LegJointLoads {
            ankle_force,
            ankle_moment,
            knee_force,
            knee_moment,
            hip_force,
            hip_moment,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A static leg standing on its foot under a 300 N hip load: the hip force is that load
    /// and the hip moment balances the moments of the weights and the ground force.
    #[test]
    fn static_leg_balances_weights() {
        let p = LegParams::winter_fitted();
        let g = 9.81;
        let mut f = LegFrame {
            ankle: Vec2::new(0.0, 0.08),
            knee: Vec2::new(0.05, 0.5),
            hip: Vec2::new(0.02, 0.9),
            cop: Vec2::new(0.03, 0.0),
            ..LegFrame::default()
        };
        f.foot.cg = Vec2::new(0.06, 0.04);
        f.leg.cg = Vec2::new(0.03, 0.3);
        f.thigh.cg = Vec2::new(0.035, 0.7);
        // Ground force: whatever holds up foot + leg + thigh plus a 300 N hip load.
        let total = (p.foot.mass + p.leg.mass + p.thigh.mass) * g;
        f.ground_force = Vec2::new(0.0, total + 300.0);
        let l = p.inverse(&f, g);
        // The hip force on the thigh is the 300 N body weight pushing down.
        assert!((l.hip_force - Vec2::new(0.0, -300.0)).norm() < 1e-9);
        // Moment balance of the whole leg about the hip.
        let moment_about = |o: Vec2| {
            cross(f.cop - o, f.ground_force)
                - [(&f.foot, p.foot), (&f.leg, p.leg), (&f.thigh, p.thigh)]
                    .iter()
                    .map(|(m, s)| cross(m.cg - o, Vec2::new(0.0, s.mass * g)))
                    .sum::<Real>()
        };
        assert!((l.hip_moment + moment_about(f.hip)).abs() < 1e-9);
    }
}
