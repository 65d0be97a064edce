//! The raw model of Hu et al., eqs. (3)–(13): Newton–Euler equations of the eight segments
//! with the inter-segment and ground forces still unknown, plus the holonomic constraints.
//!
//! ```text
//! M ẍ = R F − G                                  (3)  translation, 16 equations
//! I θ̈ = W(θ) F + B τ                             (4)  rotation about each CG, 8 equations
//! x   = J1 s + J2 c + E x_t                           CG positions
//! ẍ   = X1 θ̇² + X2 θ̈ + E ẍ_t                     (5)
//! [x_h, y_h]ᵀ = J3 s + J4 c + [x_t, 0]ᵀ                swing heel
//! X3 θ̇² + X4 θ̈ + [ẍ_t, 0]ᵀ = 0                   (6)  heel fixed
//! X5 θ̇² + X6 θ̈ = 0                               (7)  heel sliding (ÿ_h = 0)
//! F_g1x = k_t(ẋ_t) F_g1y,  F_g8x = k_h(ẋ_h) F_g8y  (12), (13)  sliding friction
//! ```
//!
//! | code | paper | size | meaning |
//! |---|---|---|---|
//! | `theta` | θ | 8 | absolute segment angles (see [`crate::hu::body`]) |
//! | `x_t` | x_t | 1 | horizontal position of the stance toe tip (on y = 0) |
//! | [`Positions`] | x | 16 | CG positions (x_1, y_1, …, x_8, y_8) |
//! | [`Forces`] | F | 18 | F_g1, F_21, F_32, F_43, F_54, F_65, F_76, F_87, F_g8 (x, y each) |
//! | [`Torques`] | τ | 8 | τ_0, τ_21, τ_32, τ_43, τ_54, τ_65, τ_76, τ_87 |
//! | [`RawModel::mass_matrix`] | M | 16×16 | diag(m_1, m_1, …, m_8, m_8) |
//! | [`RawModel::gravity_vector`] | G | 16 | (0, m_1 g, …, 0, m_8 g) |
//! | [`RawModel::inertia_matrix`] | I | 8×8 | diag(I_1, …, I_8) |
//! | [`RawModel::force_map`] | R | 16×18 | which force acts on which segment |
//! | [`RawModel::moment_arms`] | W(θ) | 8×18 | moment of each force about each CG |
//! | [`RawModel::torque_map`] | B | 8×8 | which joint moment acts on which segment |
//!
//! Signs: F_ji is the force **on segment i from segment j** (Hu et al. Sect. III), so
//! segment j receives −F_ji (Newton's third law). The joint moments follow the same rule:
//! τ_ji acts on segment i (the one nearer the stance toe) and −τ_ji on segment j; τ_0 acts
//! on the toe from the ground (the paper's fictitious distributed-load moment). Anatomically:
//! τ_32 is the stance ankle moment on the hindfoot (< 0 plantarflexor, as Winter's
//! `foot_ankle_moment`), τ_43 the stance knee moment on the shank (> 0 extensor), τ_54 the
//! stance hip moment on the thigh (< 0 extensor). On the swing side the chain runs the other
//! way, so τ_65, τ_76, τ_87 act on the *proximal* segment: the moment on the swing thigh at
//! the hip is −τ_65, on the swing shank at the knee −τ_76, on the swing foot −τ_87.
//!
//! The hip joins three segments (4, 5, 6); F_54 and F_65 both act at the hip point.

use crate::hu::body::{BodyParams, NUM_SEGMENTS};
use crate::math::{Matrix, Real, Vec2, Vector};
use crate::{GaitError, Result};

/// Number of CG coordinates, dim x.
pub const NUM_POSITIONS: usize = 2 * NUM_SEGMENTS;
/// Number of force components, dim F.
pub const NUM_FORCES: usize = 18;
/// Segment angles θ (or θ̇, θ̈), dim 8.
pub type Angles = Vector<NUM_SEGMENTS>;
/// CG coordinates x (or ẋ, ẍ), dim 16.
pub type Positions = Vector<NUM_POSITIONS>;
/// Force vector F, dim 18.
pub type Forces = Vector<NUM_FORCES>;
/// Moment vector τ, dim 8.
pub type Torques = Vector<NUM_SEGMENTS>;

/// Named points of the walker.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Landmark {
    /// Stance toe tip (x_t, 0): distal end of segment 1, ground contact.
    ToeTip,
    /// Stance MTP joint (segments 1–2).
    StanceMtp,
    /// Stance ankle (2–3).
    StanceAnkle,
    /// Stance knee (3–4).
    StanceKnee,
    /// Hip (4–5–6).
    Hip,
    /// Top of the HAT (shoulder), proximal end of segment 5.
    Shoulder,
    /// Swing knee (6–7).
    SwingKnee,
    /// Swing ankle (7–8).
    SwingAnkle,
    /// Swing MTP joint, distal end of segment 8.
    SwingMtp,
    /// Swing heel, the double-support contact point of segment 8.
    SwingHeel,
}

impl Landmark {
    /// All landmarks, toe tip first.
    pub const ALL: [Landmark; 10] = [
        Landmark::ToeTip,
        Landmark::StanceMtp,
        Landmark::StanceAnkle,
        Landmark::StanceKnee,
        Landmark::Hip,
        Landmark::Shoulder,
        Landmark::SwingKnee,
        Landmark::SwingAnkle,
        Landmark::SwingMtp,
        Landmark::SwingHeel,
    ];
}

/// A body-fixed point written along the chain from the toe tip:
/// p = (x_t, 0) + Σ_j along_j e(θ_j) + normal_j n(θ_j), with e = (cos, sin), n = (−sin, cos).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChainPoint {
    /// Coefficients of e(θ_j) (m).
    pub along: [Real; NUM_SEGMENTS],
    /// Coefficients of n(θ_j) (m).
    pub normal: [Real; NUM_SEGMENTS],
}

impl ChainPoint {
    const TOE_TIP: Self = Self {
        along: [0.0; NUM_SEGMENTS],
        normal: [0.0; NUM_SEGMENTS],
    };

    fn plus(mut self, segment: usize, along: Real, normal: Real) -> Self {
        self.along[segment] += along;
        self.normal[segment] += normal;
        self
    }

    /// World position at angles `theta` (dim 8) and toe position `x_t`.
    pub fn position(&self, theta: &Angles, x_t: Real) -> Vec2 {
        let mut p = Vec2::new(x_t, 0.0);
        for j in 0..NUM_SEGMENTS {
            let (s, c) = theta[j].sin_cos();
            p.x += self.along[j] * c - self.normal[j] * s;
            p.y += self.along[j] * s + self.normal[j] * c;
        }
        p
    }
}

/// One force's point of action on one segment, relative to that segment's CG.
#[derive(Clone, Copy, Debug, PartialEq)]
struct MomentArm {
    segment: usize,
    force_pair: usize,
    sign: Real,
    along: Real,
    normal: Real,
}

/// The raw model: constant matrices built once from [`BodyParams`] and the θ-dependent ones
/// (W, X1…X6) evaluated without allocation.
#[derive(Clone, Debug)]
pub struct RawModel {
    body: BodyParams,
    gravity: Real,
    /// diag(M) as a vector.
    mass_diag: Positions,
    inertias: Angles,
    landmarks: [ChainPoint; 10],
    cg_points: [ChainPoint; NUM_SEGMENTS],
    arms: [MomentArm; 16],
    g: Positions,
    r: Matrix<NUM_POSITIONS, NUM_FORCES>,
    b: Matrix<NUM_SEGMENTS, NUM_SEGMENTS>,
    j1: Matrix<NUM_POSITIONS, NUM_SEGMENTS>,
    j2: Matrix<NUM_POSITIONS, NUM_SEGMENTS>,
    e: Positions,
    j3: Matrix<2, NUM_SEGMENTS>,
    j4: Matrix<2, NUM_SEGMENTS>,
}

/// J1 and J2 rows of one point: x = Σ (a c − b s), y = Σ (a s + b c).
fn j_rows(p: &ChainPoint) -> ([[Real; NUM_SEGMENTS]; 2], [[Real; NUM_SEGMENTS]; 2]) {
    let mut j_sin = [[0.0; NUM_SEGMENTS]; 2];
    let mut j_cos = [[0.0; NUM_SEGMENTS]; 2];
    for j in 0..NUM_SEGMENTS {
        j_sin[0][j] = -p.normal[j];
        j_sin[1][j] = p.along[j];
        j_cos[0][j] = p.along[j];
        j_cos[1][j] = p.normal[j];
    }
    (j_sin, j_cos)
}

impl RawModel {
    /// Builds R, B, J1, J2, E, J3, J4 and the moment arms from the body parameters.
    /// `gravity` (m/s², ≥ 0) acts along −y; Hu et al. also use reduced values (2 m/s², 0).
    ///
    /// ```
    /// # use gait_core::hu::{body::BodyParams, raw::RawModel};
    /// let model = RawModel::new(&BodyParams::from_height_mass(1.8, 75.0)?, 9.81)?;
    /// assert_eq!(model.force_map().shape(), (16, 18));
    /// # Ok::<(), gait_core::GaitError>(())
    /// ```
    pub fn new(body: &BodyParams, gravity: Real) -> Result<Self> {
        body.validate()?;
        if !gravity.is_finite() || gravity < 0.0 {
            return Err(GaitError::invalid_parameter(
                "gravity",
                format!("must be finite and ≥ 0, got {gravity}"),
            ));
        }
        let seg = &body.segments;
        let len = |i: usize| seg[i].length;
        let toe = ChainPoint::TOE_TIP;
        let mtp = toe.plus(0, len(0), 0.0);
        let ankle = mtp.plus(1, len(1), 0.0);
        let knee = ankle.plus(2, len(2), 0.0);
        let hip = knee.plus(3, len(3), 0.0);
        let shoulder = hip.plus(4, len(4), 0.0);
        let swing_knee = hip.plus(5, -len(5), 0.0);
        let swing_ankle = swing_knee.plus(6, -len(6), 0.0);
        let swing_mtp = swing_ankle.plus(7, -len(7), 0.0);
        let heel = swing_mtp.plus(7, body.swing_heel.along, body.swing_heel.normal);
        let landmarks = [
            toe,
            mtp,
            ankle,
            knee,
            hip,
            shoulder,
            swing_knee,
            swing_ankle,
            swing_mtp,
            heel,
        ];
        let distal = [
            toe,
            mtp,
            ankle,
            knee,
            hip,
            swing_knee,
            swing_ankle,
            swing_mtp,
        ];
        let cg_points: [ChainPoint; NUM_SEGMENTS] =
            core::array::from_fn(|i| distal[i].plus(i, seg[i].cg_from_distal, seg[i].cg_normal));

        // Where each force pair acts: pair 0 = F_g1 at the toe tip on segment 1; pair c
        // (1..=7) = F_{c+1,c} at joint c, + on segment c, − on segment c+1 (paper numbers);
        // pair 8 = F_g8 at the swing heel on segment 8.
        let joint = [mtp, ankle, knee, hip, hip, swing_knee, swing_ankle];
        let arm = |segment: usize, force_pair: usize, sign: Real, p: &ChainPoint| MomentArm {
            segment,
            force_pair,
            sign,
            along: p.along[segment] - cg_points[segment].along[segment],
            normal: p.normal[segment] - cg_points[segment].normal[segment],
        };
        let mut arms = [arm(0, 0, 1.0, &toe); 16];
        for c in 1..=7 {
            arms[2 * c - 1] = arm(c - 1, c, 1.0, &joint[c - 1]);
            arms[2 * c] = arm(c, c, -1.0, &joint[c - 1]);
        }
        arms[15] = arm(7, 8, 1.0, &heel);

        let mut r = Matrix::<NUM_POSITIONS, NUM_FORCES>::zeros();
        for a in &arms {
            r[(2 * a.segment, 2 * a.force_pair)] = a.sign;
            r[(2 * a.segment + 1, 2 * a.force_pair + 1)] = a.sign;
        }
        let mut b = Matrix::<NUM_SEGMENTS, NUM_SEGMENTS>::zeros();
        b[(0, 0)] = 1.0;
        for c in 1..NUM_SEGMENTS {
            b[(c - 1, c)] = 1.0;
            b[(c, c)] = -1.0;
        }
        let mut j1 = Matrix::<NUM_POSITIONS, NUM_SEGMENTS>::zeros();
        let mut j2 = Matrix::<NUM_POSITIONS, NUM_SEGMENTS>::zeros();
        let mut e = Positions::zeros();
        let mut mass_diag = Positions::zeros();
        let mut g = Positions::zeros();
        for (i, p) in cg_points.iter().enumerate() {
            let (js, jc) = j_rows(p);
            for k in 0..2 {
                for j in 0..NUM_SEGMENTS {
                    j1[(2 * i + k, j)] = js[k][j];
                    j2[(2 * i + k, j)] = jc[k][j];
                }
                mass_diag[2 * i + k] = seg[i].mass;
            }
            e[2 * i] = 1.0;
            g[2 * i + 1] = seg[i].mass * gravity;
        }
        let (js, jc) = j_rows(&heel);
        let j3 = Matrix::<2, NUM_SEGMENTS>::from_fn(|k, j| js[k][j]);
        let j4 = Matrix::<2, NUM_SEGMENTS>::from_fn(|k, j| jc[k][j]);
        Ok(Self {
            body: *body,
            gravity,
            mass_diag,
            inertias: Angles::from_fn(|i, _| seg[i].inertia),
            landmarks,
            cg_points,
            arms,
            g,
            r,
            b,
            j1,
            j2,
            e,
            j3,
            j4,
        })
    }

    /// The body parameters the model was built from.
    pub fn body(&self) -> &BodyParams {
        &self.body
    }
    /// Gravitational acceleration g (m/s², along −y).
    pub fn gravity(&self) -> Real {
        self.gravity
    }
    /// Segment masses repeated per coordinate, diag(M) (dim 16).
    pub fn mass_diagonal(&self) -> &Positions {
        &self.mass_diag
    }
    /// Segment inertias about the CG, diag(I) (dim 8).
    pub fn inertias(&self) -> &Angles {
        &self.inertias
    }
    /// M = diag(m_1, m_1, …, m_8, m_8), eq. (3).
    pub fn mass_matrix(&self) -> Matrix<NUM_POSITIONS, NUM_POSITIONS> {
        Matrix::from_diagonal(&self.mass_diag)
    }
    /// G = (0, m_1 g, …, 0, m_8 g), eq. (3).
    pub fn gravity_vector(&self) -> &Positions {
        &self.g
    }
    /// I = diag(I_1, …, I_8), eq. (4).
    pub fn inertia_matrix(&self) -> Matrix<NUM_SEGMENTS, NUM_SEGMENTS> {
        Matrix::from_diagonal(&self.inertias)
    }
    /// R (16×18), eq. (3): column pair c of F adds ±identity to the rows of the segments it
    /// acts on (+ on segment c, − on segment c+1 for the joint forces).
    pub fn force_map(&self) -> &Matrix<NUM_POSITIONS, NUM_FORCES> {
        &self.r
    }
    /// B (8×8), eq. (4): τ_0 on segment 1; τ_{c+1,c} + on segment c, − on segment c+1.
    pub fn torque_map(&self) -> &Matrix<NUM_SEGMENTS, NUM_SEGMENTS> {
        &self.b
    }
    /// J1 (16×8): coefficients of s = sin θ in x.
    pub fn j1(&self) -> &Matrix<NUM_POSITIONS, NUM_SEGMENTS> {
        &self.j1
    }
    /// J2 (16×8): coefficients of c = cos θ in x.
    pub fn j2(&self) -> &Matrix<NUM_POSITIONS, NUM_SEGMENTS> {
        &self.j2
    }
    /// E (16): coefficients of x_t in x (1 on every x row).
    pub fn e(&self) -> &Positions {
        &self.e
    }
    /// J3 (2×8): coefficients of s in the heel position.
    pub fn j3(&self) -> &Matrix<2, NUM_SEGMENTS> {
        &self.j3
    }
    /// J4 (2×8): coefficients of c in the heel position.
    pub fn j4(&self) -> &Matrix<2, NUM_SEGMENTS> {
        &self.j4
    }
    /// The chain coefficients of a landmark.
    pub fn landmark(&self, landmark: Landmark) -> &ChainPoint {
        &self.landmarks[landmark as usize]
    }
    /// The chain coefficients of segment `i`'s CG (`i` in 0..8).
    pub fn cg_point(&self, i: usize) -> Option<&ChainPoint> {
        self.cg_points.get(i)
    }
    /// World position of a landmark.
    pub fn landmark_position(&self, landmark: Landmark, theta: &Angles, x_t: Real) -> Vec2 {
        self.landmark(landmark).position(theta, x_t)
    }

    /// CG positions x = J1 s + J2 c + E x_t (dim 16).
    pub fn positions(&self, theta: &Angles, x_t: Real) -> Positions {
        let s = theta.map(Real::sin);
        let c = theta.map(Real::cos);
        self.j1 * s + self.j2 * c + self.e * x_t
    }

    /// Heel position J3 s + J4 c + (x_t, 0).
    pub fn heel_position(&self, theta: &Angles, x_t: Real) -> Vec2 {
        let s = theta.map(Real::sin);
        let c = theta.map(Real::cos);
        self.j3 * s + self.j4 * c + Vec2::new(x_t, 0.0)
    }

    /// W(θ) (8×18), eq. (4): W[i, 2c] = −σ r_y, W[i, 2c+1] = σ r_x, with r the vector from
    /// the CG of segment i to where force pair c acts on it and σ = ±1 its sign in R.
    pub fn moment_arms(&self, theta: &Angles) -> Matrix<NUM_SEGMENTS, NUM_FORCES> {
        let mut w = Matrix::<NUM_SEGMENTS, NUM_FORCES>::zeros();
        for a in &self.arms {
            let (s, c) = theta[a.segment].sin_cos();
            let rx = a.along * c - a.normal * s;
            let ry = a.along * s + a.normal * c;
            w[(a.segment, 2 * a.force_pair)] -= a.sign * ry;
            w[(a.segment, 2 * a.force_pair + 1)] += a.sign * rx;
        }
        w
    }

    /// X1 = −J1 diag(s) − J2 diag(c) (16×8), eq. (5).
    pub fn x1(&self, theta: &Angles) -> Matrix<NUM_POSITIONS, NUM_SEGMENTS> {
        velocity_product_matrix(&self.j1, &self.j2, theta)
    }
    /// X2 = J1 diag(c) − J2 diag(s) (16×8) = ∂x/∂θ, eq. (5).
    pub fn x2(&self, theta: &Angles) -> Matrix<NUM_POSITIONS, NUM_SEGMENTS> {
        jacobian_matrix(&self.j1, &self.j2, theta)
    }
    /// X3 = −J3 diag(s) − J4 diag(c) (2×8), eq. (6).
    pub fn x3(&self, theta: &Angles) -> Matrix<2, NUM_SEGMENTS> {
        velocity_product_matrix(&self.j3, &self.j4, theta)
    }
    /// X4 = J3 diag(c) − J4 diag(s) (2×8) = ∂(x_h, y_h)/∂θ, eq. (6).
    pub fn x4(&self, theta: &Angles) -> Matrix<2, NUM_SEGMENTS> {
        jacobian_matrix(&self.j3, &self.j4, theta)
    }
    /// X5 = second row of X3 (1×8), eq. (7).
    pub fn x5(&self, theta: &Angles) -> Matrix<1, NUM_SEGMENTS> {
        self.x3(theta).fixed_rows::<1>(1).into_owned()
    }
    /// X6 = second row of X4 (1×8), eq. (7).
    pub fn x6(&self, theta: &Angles) -> Matrix<1, NUM_SEGMENTS> {
        self.x4(theta).fixed_rows::<1>(1).into_owned()
    }

    /// CG accelerations ẍ = X1 θ̇² + X2 θ̈ + E ẍ_t, eq. (5).
    pub fn cg_accelerations(
        &self,
        theta: &Angles,
        theta_dot: &Angles,
        theta_ddot: &Angles,
        x_t_ddot: Real,
    ) -> Positions {
        self.x1(theta) * theta_dot.component_mul(theta_dot)
            + self.x2(theta) * theta_ddot
            + self.e * x_t_ddot
    }

    /// Residual of eq. (3), M ẍ − R F + G (dim 16).
    pub fn translation_residual(&self, x_ddot: &Positions, forces: &Forces) -> Positions {
        x_ddot.component_mul(&self.mass_diag) - self.r * forces + self.g
    }

    /// Residual of eq. (4), I θ̈ − W F − B τ (dim 8).
    pub fn rotation_residual(
        &self,
        theta: &Angles,
        theta_ddot: &Angles,
        forces: &Forces,
        tau: &Torques,
    ) -> Angles {
        theta_ddot.component_mul(&self.inertias) - self.moment_arms(theta) * forces - self.b * tau
    }

    /// Solves eq. (3) for the inter-segment and toe forces (eq. (22)), given ẍ and the heel
    /// force F_g8: R_1 is block upper-bidiagonal, so back-substitution from the swing foot:
    /// F_87 = F_g8 − m_8(a_8 + g ŷ), …, F_g1 = m_1(a_1 + g ŷ) − F_21. No allocation.
    pub fn forces_from_accelerations(&self, x_ddot: &Positions, heel_force: Vec2) -> Forces {
        let net = x_ddot.component_mul(&self.mass_diag) + self.g;
        let mut f = Forces::zeros();
        f[16] = heel_force.x;
        f[17] = heel_force.y;
        for i in (1..NUM_SEGMENTS).rev() {
            for k in 0..2 {
                f[2 * i + k] = f[2 * i + 2 + k] - net[2 * i + k];
            }
        }
        for k in 0..2 {
            f[k] = net[k] - f[2 + k];
        }
        f
    }

    /// Solves B τ = b for τ by back-substitution (B is upper-bidiagonal with unit entries).
    pub fn solve_torque_map(&self, rhs: &Angles) -> Torques {
        let mut tau = Torques::zeros();
        tau[7] = -rhs[7];
        for i in (1..7).rev() {
            tau[i] = tau[i + 1] - rhs[i];
        }
        tau[0] = rhs[0] - tau[1];
        tau
    }

    /// Kinetic and potential energy (J) for CG velocities ẋ = X2 θ̇ + E ẋ_t; the potential is
    /// Σ m_i g y_i (zero at the floor).
    pub fn energy(&self, theta: &Angles, theta_dot: &Angles, x_t: Real, x_t_dot: Real) -> Energy {
        let v = self.x2(theta) * theta_dot + self.e * x_t_dot;
        let kinetic = 0.5 * v.component_mul(&v).dot(&self.mass_diag)
            + 0.5 * theta_dot.component_mul(theta_dot).dot(&self.inertias);
        let potential = self.g.dot(&self.positions(theta, x_t));
        Energy { kinetic, potential }
    }
}

/// Mechanical energy split (J).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Energy {
    /// Translational plus rotational kinetic energy.
    pub kinetic: Real,
    /// Gravitational potential energy, zero at y = 0.
    pub potential: Real,
}

impl Energy {
    /// Kinetic + potential.
    pub fn total(&self) -> Real {
        self.kinetic + self.potential
    }
}

fn velocity_product_matrix<const R: usize>(
    j_sin: &Matrix<R, NUM_SEGMENTS>,
    j_cos: &Matrix<R, NUM_SEGMENTS>,
    theta: &Angles,
) -> Matrix<R, NUM_SEGMENTS> {
    let mut x = Matrix::<R, NUM_SEGMENTS>::zeros();
    for j in 0..NUM_SEGMENTS {
        let (s, c) = theta[j].sin_cos();
        for i in 0..R {
            x[(i, j)] = -j_sin[(i, j)] * s - j_cos[(i, j)] * c;
        }
    }
    x
}

fn jacobian_matrix<const R: usize>(
    j_sin: &Matrix<R, NUM_SEGMENTS>,
    j_cos: &Matrix<R, NUM_SEGMENTS>,
    theta: &Angles,
) -> Matrix<R, NUM_SEGMENTS> {
    let mut x = Matrix::<R, NUM_SEGMENTS>::zeros();
    for j in 0..NUM_SEGMENTS {
        let (s, c) = theta[j].sin_cos();
        for i in 0..R {
            x[(i, j)] = j_sin[(i, j)] * c - j_cos[(i, j)] * s;
        }
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hu::test_support::{model, random_angles, Lcg};

    #[test]
    fn internal_forces_obey_newtons_third_law() {
        let m = model();
        let mut rng = Lcg::new(7);
        for _ in 0..20 {
            let theta = random_angles(&mut rng, 0.6);
            let w = m.moment_arms(&theta);
            let x = m.positions(&theta, 0.3);
            // Joint pairs 1..=7: net force and net moment about the origin vanish.
            for c in 1..=7 {
                for k in 0..2 {
                    let col = 2 * c + k;
                    let fx: Real = (0..8).map(|i| m.r[(2 * i, col)]).sum();
                    let fy: Real = (0..8).map(|i| m.r[(2 * i + 1, col)]).sum();
                    assert_eq!((fx, fy), (0.0, 0.0));
                    let moment: Real = (0..8)
                        .map(|i| {
                            x[2 * i] * m.r[(2 * i + 1, col)] - x[2 * i + 1] * m.r[(2 * i, col)]
                                + w[(i, col)]
                        })
                        .sum();
                    assert!(moment.abs() < 1e-14, "pair {c} comp {k}: {moment}");
                }
            }
            // Each joint moment acts equal and opposite on two segments; τ_0 only on 1.
            for c in 1..8 {
                assert_eq!(m.b.column(c).sum(), 0.0);
            }
            assert_eq!(m.b.column(0).sum(), 1.0);
        }
    }

    #[test]
    fn chain_points_are_rigid_in_their_segment() {
        let m = model();
        // Each force acts at a point of the segment it is applied to: its chain coefficients
        // differ from the CG's only in that segment's own column.
        for a in &m.arms {
            let cg = &m.cg_points[a.segment];
            let joint = match a.force_pair {
                0 => m.landmark(Landmark::ToeTip),
                1 => m.landmark(Landmark::StanceMtp),
                2 => m.landmark(Landmark::StanceAnkle),
                3 => m.landmark(Landmark::StanceKnee),
                4 | 5 => m.landmark(Landmark::Hip),
                6 => m.landmark(Landmark::SwingKnee),
                7 => m.landmark(Landmark::SwingAnkle),
                _ => m.landmark(Landmark::SwingHeel),
            };
            for j in 0..8 {
                if j != a.segment {
                    assert_eq!(joint.along[j], cg.along[j]);
                    assert_eq!(joint.normal[j], cg.normal[j]);
                }
            }
        }
    }

    /// Virtual work: the workless forces (all but F_g1x when the toe slides and F_g8) satisfy
    /// W_col = −X2ᵀ R_col; this is what makes (I − W1 R1⁻¹ M X2) of eq. (24) equal to the
    /// symmetric I + X2ᵀ M X2.
    #[test]
    fn moment_arms_equal_minus_x2_transpose_r() {
        let m = model();
        let mut rng = Lcg::new(11);
        for _ in 0..20 {
            let theta = random_angles(&mut rng, 0.6);
            let lhs = m.moment_arms(&theta).fixed_columns::<16>(0).into_owned();
            let rhs = -(m.x2(&theta).transpose() * m.r.fixed_columns::<16>(0));
            assert!((lhs - rhs).amax() < 1e-14);
            // The heel columns: W_2 = −X4ᵀ (heel is a point of segment 8).
            let lhs = m.moment_arms(&theta).fixed_columns::<2>(16).into_owned();
            let rhs =
                -(m.x2(&theta).transpose() * m.r.fixed_columns::<2>(16)) + m.x4(&theta).transpose();
            // W_2 + X2ᵀ R_2 = X4ᵀ: the heel moves with θ.
            assert!((lhs - rhs).amax() < 1e-14);
        }
    }

    /// X2 = ∂x/∂θ by central first differences (error ≈ h² |x'''| / 6 ≈ 1e-11 at h = 1e-5,
    /// rounding ≈ ε |x| / h ≈ 1e-11); X1 columns = ∂²x/∂θ_j² (x is a sum of one-angle terms)
    /// by central second differences (h = 1e-4: truncation h² |x''''| / 12 ≈ 1e-9, rounding
    /// 4 ε |x| / h² ≈ 1e-7). The heel's X3, X4 likewise.
    #[test]
    fn x1_x2_x3_x4_match_finite_differences() {
        let m = model();
        let mut rng = Lcg::new(3);
        let mut worst = (0.0_f64, 0.0_f64);
        for _ in 0..10 {
            let theta = random_angles(&mut rng, 0.6);
            let x_t = rng.uniform(-0.5, 0.5);
            let (x1, x2, x3, x4) = (m.x1(&theta), m.x2(&theta), m.x3(&theta), m.x4(&theta));
            for j in 0..8 {
                let mut tp = theta;
                let mut tm = theta;
                let h = 1e-5;
                tp[j] += h;
                tm[j] -= h;
                let d1 = (m.positions(&tp, x_t) - m.positions(&tm, x_t)) / (2.0 * h);
                let d1h = (m.heel_position(&tp, x_t) - m.heel_position(&tm, x_t)) / (2.0 * h);
                worst.0 = worst.0.max((d1 - x2.column(j)).amax());
                worst.0 = worst.0.max((d1h - x4.column(j)).amax());
                let h = 1e-4;
                let mut tp = theta;
                let mut tm = theta;
                tp[j] += h;
                tm[j] -= h;
                let d2 = (m.positions(&tp, x_t) - 2.0 * m.positions(&theta, x_t)
                    + m.positions(&tm, x_t))
                    / (h * h);
                let d2h = (m.heel_position(&tp, x_t) - 2.0 * m.heel_position(&theta, x_t)
                    + m.heel_position(&tm, x_t))
                    / (h * h);
                worst.1 = worst.1.max((d2 - x1.column(j)).amax());
                worst.1 = worst.1.max((d2h - x3.column(j)).amax());
            }
            // ∂x/∂x_t = E.
            let d = (m.positions(&theta, x_t + 1e-3) - m.positions(&theta, x_t - 1e-3)) / 2e-3;
            assert!((d - m.e).amax() < 1e-12);
        }
        eprintln!(
            "X2/X4 FD error {:.2e}, X1/X3 FD error {:.2e}",
            worst.0, worst.1
        );
        assert!(worst.0 < 1e-9, "{worst:?}");
        assert!(worst.1 < 1e-6, "{worst:?}");
    }

    /// ẍ = X1 θ̇² + X2 θ̈ along θ(t) = θ0 + ω t + α t²/2, by a central second difference in
    /// time (h = 1e-4 s; error ≈ h² |x''''| / 12 + 4 ε |x| / h² ≲ 1e-7 m/s²).
    #[test]
    fn acceleration_formula_matches_second_difference_in_time() {
        let m = model();
        let mut rng = Lcg::new(5);
        let theta = random_angles(&mut rng, 0.6);
        let omega = Angles::from_fn(|_, _| rng.uniform(-2.0, 2.0));
        let alpha = Angles::from_fn(|_, _| rng.uniform(-5.0, 5.0));
        let at = |t: Real| theta + omega * t + alpha * (0.5 * t * t);
        let h = 1e-4;
        let fd = (m.positions(&at(h), 0.0) - 2.0 * m.positions(&at(0.0), 0.0)
            + m.positions(&at(-h), 0.0))
            / (h * h);
        let exact = m.cg_accelerations(&theta, &omega, &alpha, 0.0);
        let err = (fd - exact).amax();
        eprintln!("ẍ second-difference error {err:.2e} m/s²");
        assert!(err < 1e-5, "{err}");
    }

    #[test]
    fn back_substitution_inverts_r1_and_b() {
        let m = model();
        let mut rng = Lcg::new(9);
        let xdd = Positions::from_fn(|_, _| rng.uniform(-3.0, 3.0));
        let heel = Vec2::new(rng.uniform(-50.0, 50.0), rng.uniform(0.0, 500.0));
        let f = m.forces_from_accelerations(&xdd, heel);
        assert!(m.translation_residual(&xdd, &f).amax() < 1e-12);
        assert_eq!((f[16], f[17]), (heel.x, heel.y));
        let rhs = Angles::from_fn(|_, _| rng.uniform(-50.0, 50.0));
        let tau = m.solve_torque_map(&rhs);
        assert!((m.b * tau - rhs).amax() < 1e-12);
    }
}
