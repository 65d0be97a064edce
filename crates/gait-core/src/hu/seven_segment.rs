//! The nine-segment model configured with the seven-segment geometry of Onyshko & Winter
//! (1980), toe merged into the foot: cross-check (a) between the two seeds.
//!
//! # The configuration
//!
//! Onyshko & Winter's Phase 4 (toe pivot) is a seven-link open chain rooted at the right toe
//! on the floor: right foot (toe → ankle, one rigid body), right shank, right thigh, HAT, left
//! thigh, left shank, left foot. Hu et al.'s single support with the toe fixed (eq. (24)) is
//! an eight-link chain rooted at the stance toe tip, with a toe joint (MTP) between the toe
//! (segment 1) and the hindfoot (segment 2). Locking the toe joint — θ1 − θ2 held constant,
//! here 0 so the two are collinear — turns the nine-segment chain into the seven-segment one.
//!
//! The lock is the holonomic constraint θ̈_1 = θ̈_2 (with θ̇_1 = θ̇_2). Its reaction is a pure
//! couple at the MTP joint, τ_21 acting +λ on the toe and −λ on the hindfoot: it does no work
//! on motions that respect the lock (power λ (θ̇_1 − θ̇_2) = 0), so it is the Lagrange
//! multiplier of the constraint. θ̈ is affine in τ (eq. (24) is linear in τ), so λ follows
//! from one probe solve: [`RawModel::forward_dynamics_locked_toe`].
//!
//! # The map (`ow` = Onyshko & Winter, Phase 4; `hu` = code index of [`crate::hu::body`])
//!
//! Both models measure every segment angle absolutely, counter-clockwise from +x, of the
//! segment vector pointing **up the body** (distal → proximal), also on the swing side
//! (model-notes §1; [`crate::hu::body`]). So the angles map one to one:
//!
//! | ow | segment | hu | segment | geometry (ow Table A1 symbols) |
//! |---|---|---|---|---|
//! | θ1 (toe → ankle, Phase 4) | right foot | θ\[0\] = θ\[1\] | toe, hindfoot | toe tip at the pivot; ankle 2A from the toe; CG at A |
//! | θ2 | right shank | θ\[2\] | stance shank | length D + E, CG D from the ankle |
//! | θ3 | right thigh | θ\[3\] | stance thigh | length F + G, CG F from the knee |
//! | θ4 | HAT | θ\[4\] | HAT | CG H from the hip (the HAT length is set to H: only its CG enters) |
//! | θ5 | left thigh | θ\[5\] | swing thigh | CG G below the hip, F above the knee |
//! | θ6 | left shank | θ\[6\] | swing shank | CG E below the knee, D above the ankle |
//! | θ7 | left foot (toe → ankle) | θ\[7\] | swing foot (MTP → ankle) | length 2A, CG A from the ankle; the ow left toe is the hu swing MTP |
//!
//! The right foot (m_f, I_f, CG midway toe–ankle) is split into a toe and a hindfoot with the
//! same total mass, CG and inertia about the CG (so the locked pair *is* the ow foot):
//! toe = the front [`TOE_LENGTH_FRACTION`] of the toe–ankle line with [`TOE_MASS_FRACTION`]
//! of m_f as a uniform rod; the hindfoot gets the rest, its CG and inertia solved from
//!
//! ```text
//! m_0 c_0 + m_1 (l_0 + c_1) = m_f A                                  (CG at A from the toe tip)
//! I_0 + m_0 (c_0 − A)² + I_1 + m_1 (l_0 + c_1 − A)² = I_f           (parallel-axis theorem)
//! ```
//!
//! The swing heel (only used by double support and the heel-strike event) is the ow left
//! heel: ankle + `rotate(−K, −α)` in the toe → ankle frame ([`crate::onyshko_winter::foot`]).
//!
//! # Moments
//!
//! ow: a joint moment acts +M on the distal segment and −M on the proximal one. hu
//! ([`crate::hu::raw`]): τ_{c+1,c} acts + on segment c (nearer the stance toe) and − on c+1.
//! On the stance side the segment nearer the toe is the distal one; on the swing side it is
//! the proximal one. Hence
//!
//! | ow | on (+, −) | hu | on (+, −) | map |
//! |---|---|---|---|---|
//! | M_ra | foot, shank | τ_32 = τ\[2\] | hindfoot, shank | τ\[2\] = M_ra |
//! | M_rk | shank, thigh | τ_43 = τ\[3\] | shank, thigh | τ\[3\] = M_rk |
//! | M_rh | thigh, HAT | τ_54 = τ\[4\] | thigh, HAT | τ\[4\] = M_rh |
//! | M_lh | left thigh, HAT | τ_65 = τ\[5\] | HAT, swing thigh | τ\[5\] = −M_lh |
//! | M_lk | left shank, left thigh | τ_76 = τ\[6\] | swing thigh, swing shank | τ\[6\] = −M_lk |
//! | M_la | left foot, left shank | τ_87 = τ\[7\] | swing shank, swing foot | τ\[7\] = −M_la |
//!
//! τ_0 = 0 (the ow toe is a frictionless pin, no distributed toe load) and τ_21 = λ, the lock.

use crate::hu::body::{BodyParams, LocalPoint, SegmentParams};
use crate::hu::cases::{ContactCase, ContactFriction, ForwardSolution, HuState};
use crate::hu::raw::{Angles, RawModel, Torques};
use crate::math::{Real, Vec2};
use crate::onyshko_winter::{FootGeometry, Moments, Params, Q};
use crate::{GaitError, Result};

/// Toe length / toe–ankle length of the split right foot (any value in (0, 1) gives the same
/// locked foot; 0.25 mirrors [`crate::hu::body::FootSplit`]).
pub const TOE_LENGTH_FRACTION: Real = 0.25;
/// Toe mass / foot mass of the split right foot (as [`crate::hu::body::FootSplit`]).
pub const TOE_MASS_FRACTION: Real = 0.10;

/// The nine-segment body with the seven-segment geometry and masses of `p` (module docs).
///
/// ```
/// # use gait_core::hu::seven_segment::body_from_onyshko_winter;
/// # use gait_core::onyshko_winter::Params;
/// let p = Params::default();
/// let body = body_from_onyshko_winter(&p)?;
/// assert!((body.total_mass() - p.total_mass()).abs() < 1e-12);
/// # Ok::<(), gait_core::GaitError>(())
/// ```
///
/// # Errors
/// [`GaitError::InvalidParameter`] if `p` is invalid or leaves the hindfoot no positive
/// inertia.
pub fn body_from_onyshko_winter(p: &Params) -> Result<BodyParams> {
    p.validate()?;
    let a = p.ankle_to_foot_cg;
    let foot_len = 2.0 * a;
    let l0 = TOE_LENGTH_FRACTION * foot_len;
    let l1 = foot_len - l0;
    let m0 = TOE_MASS_FRACTION * p.foot_mass;
    let m1 = p.foot_mass - m0;
    let c0 = 0.5 * l0;
    let i0 = m0 * l0 * l0 / 12.0;
    let c1 = (p.foot_mass * a - m0 * c0) / m1 - l0;
    let i1 = p.foot_inertia - i0 - m0 * (c0 - a).powi(2) - m1 * (l0 + c1 - a).powi(2);
    if i1 <= 0.0 {
        return Err(GaitError::invalid_parameter(
            "I_f",
            format!("too small to split the foot into toe and hindfoot (hindfoot I = {i1})"),
        ));
    }
    let toe = SegmentParams {
        mass: m0,
        inertia: i0,
        length: l0,
        cg_from_distal: c0,
        cg_normal: 0.0,
    };
    let hindfoot = SegmentParams {
        mass: m1,
        inertia: i1,
        length: l1,
        cg_from_distal: c1,
        cg_normal: 0.0,
    };
    let shank = SegmentParams {
        mass: p.shank_mass,
        inertia: p.shank_inertia,
        length: p.shank_length(),
        cg_from_distal: p.ankle_to_shank_cg,
        cg_normal: 0.0,
    };
    let thigh = SegmentParams {
        mass: p.thigh_mass,
        inertia: p.thigh_inertia,
        length: p.thigh_length(),
        cg_from_distal: p.knee_to_thigh_cg,
        cg_normal: 0.0,
    };
    let hat = SegmentParams {
        mass: p.hat_mass,
        inertia: p.hat_inertia,
        length: p.hip_to_hat_cg,
        cg_from_distal: p.hip_to_hat_cg,
        cg_normal: 0.0,
    };
    let swing_foot = SegmentParams {
        mass: p.foot_mass,
        inertia: p.foot_inertia,
        length: foot_len,
        cg_from_distal: a,
        cg_normal: 0.0,
    };
    // ow left heel = ankle + w, w = −K turned by −α, in the toe→ankle frame; the hu heel is
    // given from the swing MTP (= ow left toe = ankle − 2A e): along = 2A + w_x, normal = w_y.
    let foot = FootGeometry::new(p);
    let (s, c) = (-p.alpha).sin_cos();
    let k = -foot.ankle;
    let w = Vec2::new(c * k.x - s * k.y, s * k.x + c * k.y);
    let swing_heel = LocalPoint {
        along: foot_len + w.x,
        normal: w.y,
    };
    BodyParams::from_segments(
        [toe, hindfoot, shank, thigh, hat, thigh, shank, swing_foot],
        swing_heel,
    )
}

/// Nine-segment angles (or rates, accelerations) from Phase 4 seven-segment ones:
/// θ\[0\] = θ\[1\] = θ1, θ[k+1] = θ_{k+1} for k = 1…6 (module table).
pub fn angles_from_seven(q: &Q) -> Angles {
    Angles::from_fn(|i, _| if i == 0 { q[0] } else { q[i - 1] })
}

/// Seven-segment angles from nine-segment ones with the toe locked: θ1 = θ\[1\] (the hindfoot;
/// θ\[0\] is equal to it on the locked configuration).
pub fn angles_to_seven(theta: &Angles) -> Q {
    Q::from_fn(|i, _| theta[i + 1])
}

/// Nine-segment moments from the seven-segment ones (module table): τ_0 = τ_21 = 0.
pub fn torques_from_moments(m: &Moments) -> Torques {
    Torques::from_column_slice(&[0.0, 0.0, m[0], m[1], m[2], -m[3], -m[4], -m[5]])
}

/// Seven-segment moments from nine-segment ones (τ_0, τ_21 dropped).
pub fn moments_from_torques(tau: &Torques) -> Moments {
    Moments::from_column_slice(&[tau[2], tau[3], tau[4], -tau[5], -tau[6], -tau[7]])
}

/// A forward solution with the toe joint locked.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LockedToeSolution {
    /// The accelerations and forces, with τ_21 = λ applied.
    pub solution: ForwardSolution,
    /// λ: the toe-joint couple the lock needs (N·m, on the toe; −λ on the hindfoot).
    pub lock_moment: Real,
}

impl RawModel {
    /// Forward dynamics of `case` with the toe joint locked: θ̈_1 = θ̈_2 (module docs). The
    /// toe moment τ_21 of `tau` is replaced by the lock's multiplier λ; `state` should have
    /// θ̇_1 = θ̇_2. Three solves: θ̈ is affine in τ_21, so λ comes from the response to a unit
    /// probe, and the last solve applies it.
    ///
    /// ```
    /// # use gait_core::hu::seven_segment::{body_from_onyshko_winter, angles_from_seven};
    /// # use gait_core::hu::{RawModel, HuState, Torques, ContactCase, ContactFriction};
    /// # use gait_core::onyshko_winter::{Params, Q};
    /// let p = Params::default();
    /// let model = RawModel::new(&body_from_onyshko_winter(&p)?, p.gravity)?;
    /// let q = Q::from([2.4, 1.7, 1.6, 1.57, 1.8, 1.6, 2.6]);
    /// let state = HuState { theta: angles_from_seven(&q), theta_dot: Default::default(),
    ///                       x_t: 0.0, x_t_dot: 0.0 };
    /// let out = model.forward_dynamics_locked_toe(ContactCase::SingleSupportToeFixed, &state,
    ///     &Torques::zeros(), ContactFriction::frictionless())?;
    /// let qdd = out.solution.theta_ddot;
    /// assert!((qdd[0] - qdd[1]).abs() < 1e-9 * qdd.amax());
    /// # Ok::<(), gait_core::GaitError>(())
    /// ```
    ///
    /// # Errors
    /// As [`RawModel::forward_dynamics`]; [`GaitError::SingularMassMatrix`] if the toe joint
    /// does not respond to its moment.
    pub fn forward_dynamics_locked_toe(
        &self,
        case: ContactCase,
        state: &HuState,
        tau: &Torques,
        friction: ContactFriction<'_>,
    ) -> Result<LockedToeSolution> {
        let gap = |sol: &ForwardSolution| sol.theta_ddot[0] - sol.theta_ddot[1];
        let mut t = *tau;
        t[1] = 0.0;
        let free = self.forward_dynamics(case, state, &t, friction)?;
        t[1] = 1.0;
        let probe = self.forward_dynamics(case, state, &t, friction)?;
        let slope = gap(&probe) - gap(&free);
        if !(slope.is_finite() && slope != 0.0) {
            return Err(GaitError::SingularMassMatrix {
                t: 0.0,
                phase: format!("{} with the toe locked", case.name()),
            });
        }
        let lock_moment = -gap(&free) / slope;
        t[1] = lock_moment;
        Ok(LockedToeSolution {
            solution: self.forward_dynamics(case, state, &t, friction)?,
            lock_moment,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The split foot is the seven-segment foot: same mass, CG at A from the toe tip, same
    /// inertia about the CG (computed back from the two parts).
    #[test]
    fn split_foot_recombines_to_the_seven_segment_foot() {
        let p = Params::default();
        let b = body_from_onyshko_winter(&p).unwrap();
        let (t, h) = (b.segments[0], b.segments[1]);
        let m = t.mass + h.mass;
        let cg = (t.mass * t.cg_from_distal + h.mass * (t.length + h.cg_from_distal)) / m;
        let i = t.inertia
            + t.mass * (t.cg_from_distal - cg).powi(2)
            + h.inertia
            + h.mass * (t.length + h.cg_from_distal - cg).powi(2);
        assert!((m - p.foot_mass).abs() < 1e-15);
        assert!((cg - p.ankle_to_foot_cg).abs() < 1e-15, "{cg}");
        assert!((i - p.foot_inertia).abs() < 1e-15, "{i}");
        assert!((t.length + h.length - 2.0 * p.ankle_to_foot_cg).abs() < 1e-15);
    }

    #[test]
    fn moment_map_round_trips() {
        let m = Moments::from_column_slice(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        assert_eq!(moments_from_torques(&torques_from_moments(&m)), m);
        let q = Q::from_column_slice(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0]);
        assert_eq!(angles_to_seven(&angles_from_seven(&q)), q);
    }
}
