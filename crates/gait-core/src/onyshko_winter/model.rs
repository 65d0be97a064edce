//! The Onyshko & Winter (1980) 7-segment model: equations of motion `[a_ij] θ̈ = b` in every
//! phase, kinematics, floor and joint reactions, energy and power.
//!
//! | code | paper | meaning |
//! |---|---|---|
//! | `q`, `qd`, `qdd` (dim 7) | θ_i, θ̇_i, θ̈_i | absolute segment angles, up the body, CCW from +x |
//! | `moments` (dim 6) | M_ra, M_rk, M_rh, M_lh, M_lk, M_la | joint moments, +M on the distal segment |
//! | `s` | S | Phase 1: initial left-toe → right-heel distance (left toe at (−S, 0)) |
//! | `mass_matrix` | a_ij = c_ij cos(θ_i − θ_j), eq. (4), (A2) | |
//! | `rhs` | b_i, (A4) and (A11) | velocity, spring, gravity, moment and damper terms |

use nalgebra::Cholesky;

use super::chain::{HeightMap, PointMap, Trig, TrigAnchor, N_SEG};
use super::fast::{
    add_hip_spring, cholesky_solve_block, solve_arrow, solve_spd3, solve_spd4, FastCoefficients,
    LANES,
};
use super::foot::FootGeometry;
use super::params::Params;
use super::phase::{seg, Phase, PhaseLayout, Point, N_POINTS};
use super::{double_support, foot_flat, heel_pivot, toe_pivot};
use crate::error::{GaitError, Result};
use crate::math::{Matrix, Vec2, Vector};

/// Segment angles, velocities or accelerations θ1…θ7 (rad, rad/s, rad/s²).
pub type Q = Vector<N_SEG>;
/// Number of joint moments.
pub const N_MOMENTS: usize = 6;
/// Joint moments `M_ra, M_rk, M_rh, M_lh, M_lk, M_la` (N·m).
///
/// Sign convention (the paper's R_i terms): a joint moment acts `+M` on the segment below
/// the joint (distal) and `−M` on the one above (proximal), counter-clockwise positive with
/// x forward and y up, as in Winter's tables. So `M_ra < 0` is a plantarflexor moment on the
/// foot (it turns the toe down), `M_rk > 0` turns the shank counter-clockwise against the
/// thigh (a knee extensor), `M_rh < 0` turns the thigh clockwise against HAT (a hip
/// extensor).
pub type Moments = Vector<N_MOMENTS>;
/// A 7 × 7 matrix.
pub type Matrix7 = Matrix<N_SEG, N_SEG>;

/// Joint names in [`Moments`] order.
pub const MOMENT_NAMES: [&str; N_MOMENTS] = ["M_ra", "M_rk", "M_rh", "M_lh", "M_lk", "M_la"];

/// (distal, proximal) segment of each joint, in [`Moments`] order.
pub const JOINTS: [(usize, usize); N_MOMENTS] = [
    (seg::RIGHT_FOOT, seg::RIGHT_SHANK),
    (seg::RIGHT_SHANK, seg::RIGHT_THIGH),
    (seg::RIGHT_THIGH, seg::HAT),
    (seg::LEFT_THIGH, seg::HAT),
    (seg::LEFT_SHANK, seg::LEFT_THIGH),
    (seg::LEFT_FOOT, seg::LEFT_SHANK),
];

/// Energy of the model (J).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct Energy {
    /// Kinetic energy `½ θ̇ᵀ[a_ij]θ̇`.
    pub kinetic: f64,
    /// Gravitational potential energy Σ m g y (floor y = 0).
    pub gravitational: f64,
    /// Hip spring energy ½ S_k |Δ|² (Phase 1 only).
    pub spring: f64,
}

impl Energy {
    /// Total mechanical energy.
    pub fn total(&self) -> f64 {
        self.kinetic + self.gravitational + self.spring
    }
}

/// Floor reactions (N), the force the floor exerts on the body at each contact.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct FloorReactions {
    /// On the right foot: at the heel (phases 1–2), the whole foot (3), the toe (4).
    pub right: Vec2,
    /// On the left toe (Phase 1 only).
    pub left: Option<Vec2>,
}

/// Named point positions (m) in the floor frame (origin at the right heel's contact point).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Points(pub [Vec2; N_POINTS]);

impl Points {
    /// One point.
    pub fn get(&self, point: Point) -> Vec2 {
        self.0[point.index()]
    }
    /// `(name, position)` pairs.
    pub fn named(&self) -> impl Iterator<Item = (&'static str, Vec2)> + '_ {
        Point::ALL.iter().map(move |p| (p.name(), self.get(*p)))
    }
}

/// The 7-segment model: parameters plus the four phase layouts built from them.
///
/// ```
/// use gait_core::onyshko_winter::{OnyshkoWinter, Phase, Q, Moments};
/// let model = OnyshkoWinter::table_a1();
/// let q = Q::from([0.967, 1.6, 1.5, 1.57, 1.6, 1.5, 2.621]);
/// let qdd = model.accelerations(Phase::HeelPivot, &q, &Q::zeros(), &Moments::zeros(), 0.0).unwrap();
/// assert!(qdd.iter().all(|v| v.is_finite()));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct OnyshkoWinter {
    params: Params,
    foot: FootGeometry,
    layouts: [PhaseLayout; 4],
    fast: [FastCoefficients; 4],
    /// Per phase and [`Carried`] set: `(Σ_b m_b p_b as a point map, Σ_b m_b)`.
    carried: [[(PointMap, f64); 4]; 4],
    /// The heights of the same maps, for the vertical reactions.
    carried_heights: [[HeightMap; 4]; 4],
    /// Phase 1's hip gap Δ as a height map.
    hip_gap_height: HeightMap,
}

/// Sets of segments whose required external force the reactions need.
#[derive(Clone, Copy, Debug)]
enum Carried {
    /// Right foot, shank, thigh (Phase 1's right chain).
    RightLeg = 0,
    /// HAT and the left leg (Phase 1's left chain).
    LeftChain = 1,
    /// Every segment.
    All = 2,
    /// The six segments above the right ankle.
    AboveRightAnkle = 3,
}

impl Carried {
    const SEGMENTS: [&'static [usize]; 4] = [
        &[seg::RIGHT_FOOT, seg::RIGHT_SHANK, seg::RIGHT_THIGH],
        &[seg::HAT, seg::LEFT_THIGH, seg::LEFT_SHANK, seg::LEFT_FOOT],
        &[0, 1, 2, 3, 4, 5, 6],
        &[1, 2, 3, 4, 5, 6],
    ];
}

/// `(Σ_b m_b p_b, Σ_b m_b)` over `segments` of a layout.
fn mass_weighted(layout: &PhaseLayout, segments: &[usize]) -> (PointMap, f64) {
    let mut sum = PointMap::fixed(Vec2::zeros());
    let mut mass = 0.0;
    for &j in segments {
        let m = layout.masses[j];
        let cg = layout.point(Point::SEGMENT_CG[j]);
        sum.origin += m * cg.origin;
        sum.per_s += m * cg.per_s;
        for k in 0..N_SEG {
            sum.coef[k] += m * cg.coef[k];
        }
        mass += m;
    }
    (sum, mass)
}

impl OnyshkoWinter {
    /// Validate `params` and build the four phase layouts (once).
    pub fn new(params: Params) -> Result<Self> {
        params.validate()?;
        let foot = FootGeometry::new(&params);
        let layouts = [
            double_support::layout(&params, &foot),
            heel_pivot::layout(&params, &foot),
            foot_flat::layout(&params, &foot),
            toe_pivot::layout(&params, &foot),
        ];
        let fast = layouts
            .each_ref()
            .map(|l| FastCoefficients::new(&l.coefficients));
        let carried = layouts
            .each_ref()
            .map(|l| Carried::SEGMENTS.map(|set| mass_weighted(l, set)));
        let carried_heights = carried
            .each_ref()
            .map(|sets| sets.each_ref().map(|(map, _)| HeightMap::new(map)));
        let hip_gap = layouts[0].hip_gap.unwrap_or(PointMap::fixed(Vec2::zeros()));
        Ok(Self {
            params,
            foot,
            layouts,
            fast,
            carried,
            carried_heights,
            hip_gap_height: HeightMap::new(&hip_gap),
        })
    }

    /// The model with Table A1's constants.
    pub fn table_a1() -> Self {
        // Table A1 validates (tested), so this cannot fail.
        Self::new(Params::default()).unwrap_or_else(|e| unreachable!("Table A1 invalid: {e}"))
    }

    /// The parameters.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The foot triangle.
    pub fn foot(&self) -> &FootGeometry {
        &self.foot
    }

    /// The layout (points, bodies and constant coefficients) of a phase.
    pub fn layout(&self, phase: Phase) -> &PhaseLayout {
        &self.layouts[phase.index()]
    }

    /// `[a_ij]`, eq. (4): `a_ij = c_ij cos(θ_i − θ_j)` (plus the `s_ij` term of the generic
    /// chain, zero here). In Phase 3 row and column 1 are zero (the foot is fixed).
    pub fn mass_matrix(&self, phase: Phase, q: &Q) -> Matrix7 {
        self.mass_matrix_trig(phase, &Trig::new(q))
    }

    fn mass_matrix_trig(&self, phase: Phase, trig: &Trig) -> Matrix7 {
        let k = &self.layouts[phase.index()].coefficients;
        let mut a = Matrix7::zeros();
        for i in 0..N_SEG {
            a[(i, i)] = k.c[(i, i)];
            for j in (i + 1)..N_SEG {
                let (cos_ij, sin_ij) = trig.diff(i, j);
                let v = k.c[(i, j)] * cos_ij - k.s[(i, j)] * sin_ij;
                a[(i, j)] = v;
                a[(j, i)] = v;
            }
        }
        a
    }

    /// Generalised forces of the joint moments: `+M` on the distal, `−M` on the proximal
    /// segment's equation (the paper's `R_i`), N·m.
    #[inline]
    pub fn moment_forces(&self, phase: Phase, moments: &Moments) -> Q {
        let mut q = Q::zeros();
        for (m, (distal, proximal)) in moments.iter().zip(JOINTS.iter()) {
            q[*distal] += m;
            q[*proximal] -= m;
        }
        if phase == Phase::FootFlat {
            q[seg::RIGHT_FOOT] = 0.0;
        }
        q
    }

    /// The hip gap Δ = hip_R − hip_L and its rate (Phase 1), m and m/s.
    pub fn hip_gap(&self, q: &Q, qd: &Q, s: f64) -> (Vec2, Vec2) {
        let trig = Trig::new(q);
        self.hip_gap_trig(&trig, qd, s)
    }

    fn hip_gap_trig(&self, trig: &Trig, qd: &Q, s: f64) -> (Vec2, Vec2) {
        match &self.layouts[0].hip_gap {
            Some(gap) => (gap.position(trig, s), gap.velocity(trig, qd)),
            None => (Vec2::zeros(), Vec2::zeros()),
        }
    }

    /// Phase 1 hip spring-damper force on the left hip, `S_k Δ + f Δ̇` (N); the right thigh
    /// receives the opposite. (A7)–(A8): the damper force is `−f (v_R − v_L)` on the right.
    pub fn hip_spring_force(&self, q: &Q, qd: &Q, s: f64) -> Vec2 {
        let (gap, gap_rate) = self.hip_gap(q, qd, s);
        self.params.hip_stiffness * gap + self.params.hip_damping * gap_rate
    }

    /// `b`, (A4) / (A11): velocity (centrifugal) terms, gravity, joint moments and, in
    /// Phase 1, the hip spring `S_k d_i [S sin θ_i + Σ_j d_j sin(θ_i − θ_j)]` and damper
    /// moments `D_i` of (A10), all derived from the generic chain. N·m.
    pub fn rhs(&self, phase: Phase, q: &Q, qd: &Q, moments: &Moments, s: f64) -> Q {
        self.equations_of_motion(phase, &Trig::new(q), qd, moments, s, true)
            .1
    }

    /// `([a_ij], b)` in one pass: each `cos(θ_i − θ_j)`, `sin(θ_i − θ_j)` is formed once (by
    /// the angle-difference identities) and used for both. `with_hip_spring = false` leaves
    /// out the Phase 1 spring and damper (exact double support replaces them).
    pub(crate) fn equations_of_motion(
        &self,
        phase: Phase,
        trig: &Trig,
        qd: &Q,
        moments: &Moments,
        s: f64,
        with_hip_spring: bool,
    ) -> (Matrix7, Q) {
        let layout = &self.layouts[phase.index()];
        let k = &layout.coefficients;
        let g = self.params.gravity;
        let mut a = Matrix7::zeros();
        let mut b = self.moment_forces(phase, moments);
        let qd2 = qd.component_mul(qd);
        for i in 0..N_SEG {
            a[(i, i)] = k.c[(i, i)];
            // Gravity: −g Re(Γ_i e^{iθ_i}).
            let lever = k.gravity_lever[i];
            b[i] -= g * (lever.x * trig.cos[i] - lever.y * trig.sin[i]);
            for j in (i + 1)..N_SEG {
                let (cos_ij, sin_ij) = trig.diff(i, j);
                let (cij, sij) = (k.c[(i, j)], k.s[(i, j)]);
                let a_ij = cij * cos_ij - sij * sin_ij;
                a[(i, j)] = a_ij;
                a[(j, i)] = a_ij;
                // −[c sin(θi−θj) + s cos(θi−θj)] θ̇j² on row i; antisymmetric on row j.
                let v = cij * sin_ij + sij * cos_ij;
                b[i] -= v * qd2[j];
                b[j] += v * qd2[i];
            }
        }
        if let Some(gap) = layout.hip_gap.as_ref().filter(|_| with_hip_spring) {
            // ∂Δ/∂θ_j = i w_j e^{iθ_j}: rotate each w_j once.
            let mut delta = gap.origin + s * gap.per_s;
            let mut delta_rate = Vec2::zeros();
            let mut partials = [Vec2::zeros(); N_SEG];
            for j in 0..N_SEG {
                let r = trig.rotate(j, gap.coef[j]);
                delta += r;
                partials[j] = super::chain::perp(r);
                delta_rate += qd[j] * partials[j];
            }
            // Force on the right hip: −S_k Δ − f Δ̇; virtual work F·δΔ.
            let force = -self.params.hip_stiffness * delta - self.params.hip_damping * delta_rate;
            for j in 0..N_SEG {
                b[j] += force.dot(&partials[j]);
            }
        }
        if phase == Phase::FootFlat {
            b[seg::RIGHT_FOOT] = 0.0;
        }
        (a, b)
    }

    /// Angular accelerations θ̈ from `[a_ij] θ̈ = b` by symmetric solves that follow the
    /// phase's structure: 3 + 4 blocks in Phase 1 (eq. (3)), 6 × 6 in Phase 3 (θ̈1 = 0,
    /// θ1 ignored), 7 × 7 otherwise (eq. (5)), each eliminated along the body's tree
    /// ([`super::fast`]). No allocation.
    ///
    /// `s` is used in Phase 1 only. Non-finite inputs give
    /// [`GaitError::SingularMassMatrix`] or non-finite outputs.
    pub fn accelerations(
        &self,
        phase: Phase,
        q: &Q,
        qd: &Q,
        moments: &Moments,
        s: f64,
    ) -> Result<Q> {
        #[cfg(target_arch = "x86_64")]
        if crate::math::has_avx2_fma() {
            // SAFETY: the CPU supports AVX2 and FMA (run-time check above).
            let solved = unsafe { self.accelerations_q_avx2(phase, q, qd, moments, s) };
            return Self::solved(phase, solved);
        }
        let trig = Trig::new_portable::<false>(q);
        Self::solved(
            phase,
            self.accelerations_portable(phase, &trig, qd, moments, s),
        )
    }

    /// [`Self::accelerations`] compiled for AVX2 and FMA, fused: one call, the trigonometry
    /// kept in registers.
    ///
    /// # Safety
    /// The CPU must support AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    #[doc(hidden)]
    pub unsafe fn accelerations_q_avx2(
        &self,
        phase: Phase,
        q: &Q,
        qd: &Q,
        moments: &Moments,
        s: f64,
    ) -> Option<Q> {
        let trig = Trig::new_portable::<true>(q);
        self.accelerations_with::<true>(phase, &trig, qd, moments, s)
    }

    /// [`Self::accelerations`], also writing the trigonometry of θ into `trig` (the
    /// simulator keeps it for the event functions at the same state), carried from
    /// `anchor` when θ is near it ([`TrigAnchor::trig_of`]; a fresh `TrigAnchor` gives the
    /// full computation, and the anchor then holds it).
    ///
    /// The simulator's evaluations follow the state in small steps (RK4 at h = 1e-4 moves
    /// an angle ≈ 1e-3 rad per step), so most of them carry the last full computation by
    /// the angle-sum identities instead of reducing and evaluating seven sines and cosines:
    /// −1.4 M instructions and ≈ −5 % time on a simulated RK4 step. Carried values stay
    /// within 3.4e-16 of libm (tested; 2.2e-16 measured, as for the full kernel), but they
    /// are not bitwise those of the full kernel, so an evaluation's last bits depend on
    /// where the anchor was.
    ///
    /// On an x86-64 CPU with AVX2 and FMA (checked at run time) the trigonometry and the
    /// solve run as one function compiled for them: wider vectors, three-operand
    /// instructions, the trigonometry's and the assembly's multiply-adds fused
    /// ([`crate::math::madd`]; −4 % and −2.5 % on a simulated step), and no copies of the
    /// trigonometry or of θ̈ between layers. Fusing rounds once where the portable path
    /// rounds twice, so the two paths agree to rounding, not bitwise (tested: 1e-12 of the
    /// largest component). (Session 4 measured the fused assembly ≈ 4 ns slower per
    /// evaluation; with the trigonometry carried and the evaluation in one function it is
    /// 0.7 M instructions and ≈ 2.5 % faster on the RK4 step.)
    #[allow(clippy::too_many_arguments)] // the inputs of an evaluation plus its two outputs
    pub fn accelerations_and_trig(
        &self,
        phase: Phase,
        q: &Q,
        qd: &Q,
        moments: &Moments,
        s: f64,
        trig: &mut Trig,
        anchor: &mut TrigAnchor,
    ) -> Result<Q> {
        #[cfg(target_arch = "x86_64")]
        if crate::math::has_avx2_fma() {
            // SAFETY: the CPU supports AVX2 and FMA (run-time check above).
            let solved =
                unsafe { self.accelerations_and_trig_avx2(phase, q, qd, moments, s, trig, anchor) };
            return Self::solved(phase, solved);
        }
        *trig = anchor.trig_of::<false>(q);
        Self::solved(
            phase,
            self.accelerations_portable(phase, trig, qd, moments, s),
        )
    }

    /// [`Self::accelerations`] with the trigonometry of θ already done (the simulator
    /// shares it between an evaluation and the event functions at the same state). AVX2 as
    /// in [`Self::accelerations_and_trig`].
    pub fn accelerations_trig(
        &self,
        phase: Phase,
        trig: &Trig,
        qd: &Q,
        moments: &Moments,
        s: f64,
    ) -> Result<Q> {
        #[cfg(target_arch = "x86_64")]
        if crate::math::has_avx2_fma() {
            // SAFETY: the CPU supports AVX2 and FMA (run-time check above).
            let solved = unsafe { self.accelerations_avx2(phase, trig, qd, moments, s) };
            return Self::solved(phase, solved);
        }
        Self::solved(
            phase,
            self.accelerations_portable(phase, trig, qd, moments, s),
        )
    }

    /// θ̈, or the error for a mass matrix that is not positive definite.
    #[inline(always)]
    fn solved(phase: Phase, solved: Option<Q>) -> Result<Q> {
        solved.ok_or_else(|| GaitError::SingularMassMatrix {
            t: 0.0,
            phase: phase.to_string(),
        })
    }

    /// [`Self::accelerations_portable`] compiled for AVX2 and FMA (the trigonometry comes
    /// in done).
    ///
    /// # Safety
    /// The CPU must support AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    #[doc(hidden)]
    pub unsafe fn accelerations_avx2(
        &self,
        phase: Phase,
        trig: &Trig,
        qd: &Q,
        moments: &Moments,
        s: f64,
    ) -> Option<Q> {
        self.accelerations_with::<true>(phase, trig, qd, moments, s)
    }

    /// [`TrigAnchor::trig_of`] then [`Self::accelerations_with`], compiled for AVX2 and
    /// FMA as one function, fused.
    ///
    /// # Safety
    /// The CPU must support AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    #[doc(hidden)]
    #[allow(clippy::too_many_arguments)] // the inputs of an evaluation plus its two outputs
    pub unsafe fn accelerations_and_trig_avx2(
        &self,
        phase: Phase,
        q: &Q,
        qd: &Q,
        moments: &Moments,
        s: f64,
        trig: &mut Trig,
        anchor: &mut TrigAnchor,
    ) -> Option<Q> {
        *trig = anchor.trig_of::<true>(q);
        self.accelerations_with::<true>(phase, trig, qd, moments, s)
    }

    /// The body of the portable variants: θ̈, or `None` if the mass matrix is not positive
    /// definite ([`Self::accelerations_with`], unfused).
    #[inline(always)]
    #[doc(hidden)]
    pub fn accelerations_portable(
        &self,
        phase: Phase,
        trig: &Trig,
        qd: &Q,
        moments: &Moments,
        s: f64,
    ) -> Option<Q> {
        self.accelerations_with::<false>(phase, trig, qd, moments, s)
    }

    /// The body of every variant, inlined into each, the assembly's multiply-adds fused
    /// when `FUSED` ([`crate::math::madd`]; the AVX2 variants).
    #[inline(always)]
    #[doc(hidden)]
    pub fn accelerations_with<const FUSED: bool>(
        &self,
        phase: Phase,
        trig: &Trig,
        qd: &Q,
        moments: &Moments,
        s: f64,
    ) -> Option<Q> {
        let qd: [f64; N_SEG] = (*qd).into();
        let mut a = [[0.0; LANES]; N_SEG];
        let mut b: [f64; N_SEG] = self.moment_forces(phase, moments).into();
        self.fast[phase.index()].assemble::<FUSED>(trig, &qd, self.params.gravity, &mut a, &mut b);
        if let Some(gap) = &self.layouts[phase.index()].hip_gap {
            add_hip_spring(
                gap,
                trig,
                &qd,
                s,
                self.params.hip_stiffness,
                self.params.hip_damping,
                &mut b,
            );
        }
        let arrow = self.fast[phase.index()].arrow();
        let solved = match phase {
            Phase::DoubleSupport => {
                solve_spd3::<FUSED>(&a, &mut b, 0) && solve_spd4::<FUSED>(&a, &mut b, 3)
            }
            Phase::FootFlat => {
                b[seg::RIGHT_FOOT] = 0.0;
                if arrow {
                    solve_arrow::<2, FUSED>(&a, &mut b)
                } else {
                    cholesky_solve_block::<6>(&a, &mut b, 1)
                }
            }
            Phase::HeelPivot | Phase::ToePivot if arrow => solve_arrow::<3, FUSED>(&a, &mut b),
            Phase::HeelPivot | Phase::ToePivot => cholesky_solve_block::<7>(&a, &mut b, 0),
        };
        solved.then(|| Q::from(b))
    }

    /// θ̈ by the straightforward route: nalgebra's `[a_ij]`, `b` and `Cholesky`. The
    /// reference the hand-written hot path of [`Self::accelerations`] is tested against.
    #[doc(hidden)]
    pub fn accelerations_reference(
        &self,
        phase: Phase,
        q: &Q,
        qd: &Q,
        moments: &Moments,
        s: f64,
    ) -> Result<Q> {
        let (a, b) = self.equations_of_motion(phase, &Trig::new(q), qd, moments, s, true);
        solve_phase(phase, &a, &b)
    }

    /// Positions of every named point (m).
    pub fn points(&self, phase: Phase, q: &Q, s: f64) -> Points {
        let trig = Trig::new(q);
        let layout = &self.layouts[phase.index()];
        Points(layout.points.map(|p| p.position(&trig, s)))
    }

    /// Position of one point (m).
    pub fn point(&self, phase: Phase, point: Point, q: &Q, s: f64) -> Vec2 {
        self.layouts[phase.index()]
            .point(point)
            .position(&Trig::new(q), s)
    }

    /// Velocity of one point (m/s).
    pub fn point_velocity(&self, phase: Phase, point: Point, q: &Q, qd: &Q) -> Vec2 {
        self.layouts[phase.index()]
            .point(point)
            .velocity(&Trig::new(q), qd)
    }

    /// Acceleration of one point (m/s²).
    pub fn point_acceleration(&self, phase: Phase, point: Point, q: &Q, qd: &Q, qdd: &Q) -> Vec2 {
        self.layouts[phase.index()]
            .point(point)
            .acceleration(&Trig::new(q), qd, qdd)
    }

    /// Height of the left heel above the floor (m): the LHS event function.
    pub fn left_heel_height(&self, phase: Phase, q: &Q, s: f64) -> f64 {
        self.point(phase, Point::LeftHeel, q, s).y
    }

    /// Energy (J). `s` is used in Phase 1 only.
    pub fn energy(&self, phase: Phase, q: &Q, qd: &Q, s: f64) -> Energy {
        let trig = Trig::new(q);
        let layout = &self.layouts[phase.index()];
        let a = self.mass_matrix_trig(phase, &trig);
        let kinetic = 0.5 * qd.dot(&(a * qd));
        let gravitational = Point::SEGMENT_CG
            .iter()
            .zip(layout.masses.iter())
            .map(|(pt, m)| m * self.params.gravity * layout.point(*pt).position(&trig, s).y)
            .sum();
        let spring = match &layout.hip_gap {
            Some(gap) => 0.5 * self.params.hip_stiffness * gap.position(&trig, s).norm_squared(),
            None => 0.0,
        };
        // In Phase 3 row and column 1 of [a_ij] are zero, so θ̇1 drops out by itself.
        Energy {
            kinetic,
            gravitational,
            spring,
        }
    }

    /// Power of the joint moments `Σ_joints M (θ̇_distal − θ̇_proximal)` (W).
    pub fn moment_power(&self, phase: Phase, qd: &Q, moments: &Moments) -> f64 {
        self.moment_forces(phase, moments).dot(qd)
    }

    /// Power of the hip damper `−f |Δ̇|²` (W, ≤ 0); zero outside Phase 1.
    pub fn damper_power(&self, phase: Phase, q: &Q, qd: &Q, s: f64) -> f64 {
        if !phase.has_hip_spring() {
            return 0.0;
        }
        let (_, gap_rate) = self.hip_gap(q, qd, s);
        -self.params.hip_damping * gap_rate.norm_squared()
    }

    /// `Σ_b m_b (a_b + g ŷ)` over a set of segments: the external force they need (N).
    /// One precomputed map `Σ_b m_b p_b` (7 rotations) instead of one per segment.
    fn required_force(&self, phase: Phase, set: Carried, trig: &Trig, qd: &Q, qdd: &Q) -> Vec2 {
        let (weighted, mass) = &self.carried[phase.index()][set as usize];
        weighted.acceleration(trig, qd, qdd) + Vec2::new(0.0, mass * self.params.gravity)
    }

    /// Floor reactions from Newton's second law on the segments each contact carries
    /// (the paper's LTO criterion uses the left one: "the vertical reaction force on the left
    /// toe depends on the vertical accelerations of the four segments connected to the left
    /// toe …, the gravitational forces on these segments, and the vertical force of the
    /// spring-damper"). Needs θ̈ from [`Self::accelerations`].
    pub fn floor_reactions(&self, phase: Phase, q: &Q, qd: &Q, qdd: &Q, s: f64) -> FloorReactions {
        self.floor_reactions_trig(phase, &Trig::new(q), qd, qdd, s)
    }

    /// [`Self::floor_reactions`] with the trigonometry already done.
    pub fn floor_reactions_trig(
        &self,
        phase: Phase,
        trig: &Trig,
        qd: &Q,
        qdd: &Q,
        s: f64,
    ) -> FloorReactions {
        let trig = *trig;
        if phase == Phase::DoubleSupport {
            let (gap, gap_rate) = self.hip_gap_trig(&trig, qd, s);
            let on_left_hip = self.params.hip_stiffness * gap + self.params.hip_damping * gap_rate;
            FloorReactions {
                right: self.required_force(phase, Carried::RightLeg, &trig, qd, qdd) + on_left_hip,
                left: Some(
                    self.required_force(phase, Carried::LeftChain, &trig, qd, qdd) - on_left_hip,
                ),
            }
        } else {
            FloorReactions {
                right: self.required_force(phase, Carried::All, &trig, qd, qdd),
                left: None,
            }
        }
    }

    /// The vertical components of [`Self::floor_reactions_trig`] (N): `(right, left)`, the
    /// left one in Phase 1 only. What the simulator watches at every step (the LTO
    /// criterion, a pulling right pin, the peak vertical reaction), by lanes and without
    /// the horizontal parts: about a third of the work (tested against the full reactions).
    pub fn vertical_floor_reactions_trig(
        &self,
        phase: Phase,
        trig: &Trig,
        qd: &Q,
        qdd: &Q,
        s: f64,
    ) -> (f64, Option<f64>) {
        let lift = |set: Carried| {
            let (_, mass) = &self.carried[phase.index()][set as usize];
            let map = &self.carried_heights[phase.index()][set as usize];
            map.second_rate(trig, qd, qdd) + mass * self.params.gravity
        };
        if phase == Phase::DoubleSupport {
            let gap = &self.hip_gap_height;
            let on_left_hip = self.params.hip_stiffness * gap.height(trig, s)
                + self.params.hip_damping * gap.rate(trig, qd);
            (
                lift(Carried::RightLeg) + on_left_hip,
                Some(lift(Carried::LeftChain) - on_left_hip),
            )
        } else {
            (lift(Carried::All), None)
        }
    }

    /// Phase 3: force of the right foot on the right shank at the ankle (N), from the
    /// accelerations of and gravity on the six segments the ankle carries.
    pub fn right_ankle_reaction(&self, q: &Q, qd: &Q, qdd: &Q) -> Vec2 {
        self.required_force(
            Phase::FootFlat,
            Carried::AboveRightAnkle,
            &Trig::new(q),
            qd,
            qdd,
        )
    }

    /// [`Self::right_foot_moment_about_toe`] with the trigonometry of θ already done.
    pub fn right_foot_moment_about_toe_trig(
        &self,
        trig: &Trig,
        qd: &Q,
        qdd: &Q,
        moments: &Moments,
    ) -> f64 {
        let ankle = self.required_force(Phase::FootFlat, Carried::AboveRightAnkle, trig, qd, qdd);
        self.moment_about_toe(ankle, moments)
    }

    /// Phase 3: net moment on the fixed right foot about its toe from everything but the
    /// floor (N·m, CCW positive): the ankle reaction, the ankle moment `M_ra` and the foot's
    /// weight. Positive presses the heel into the floor; RHO is when it falls through zero
    /// ("as soon as this moment changes sign to lift the heel, Phase 3 ends"). The heel's
    /// share of the floor load is this moment divided by the heel–toe length.
    pub fn right_foot_moment_about_toe(&self, q: &Q, qd: &Q, qdd: &Q, moments: &Moments) -> f64 {
        self.moment_about_toe(self.right_ankle_reaction(q, qd, qdd), moments)
    }

    /// The net moment on the fixed right foot about its toe, given the ankle reaction.
    fn moment_about_toe(&self, right_ankle_reaction: Vec2, moments: &Moments) -> f64 {
        let on_foot_from_shank = -right_ankle_reaction;
        let weight = Vec2::new(0.0, -self.params.foot_mass * self.params.gravity);
        let toe = self.foot.toe;
        let r_ankle = self.foot.ankle - toe;
        let r_cg = self.foot.cg - toe;
        cross(r_ankle, on_foot_from_shank) + cross(r_cg, weight) + moments[0]
    }

    /// Angular momentum about `about` (kg·m²/s): Σ m r × v + Σ I θ̇.
    pub fn angular_momentum(&self, phase: Phase, q: &Q, qd: &Q, s: f64, about: Vec2) -> f64 {
        let trig = Trig::new(q);
        let layout = &self.layouts[phase.index()];
        (0..N_SEG)
            .map(|j| {
                let cg = layout.point(Point::SEGMENT_CG[j]);
                let r = cg.position(&trig, s) - about;
                layout.masses[j] * cross(r, cg.velocity(&trig, qd)) + layout.inertias[j] * qd[j]
            })
            .sum()
    }

    /// Centre of mass of the whole body (m).
    pub fn centre_of_mass(&self, phase: Phase, q: &Q, s: f64) -> Vec2 {
        let trig = Trig::new(q);
        let layout = &self.layouts[phase.index()];
        let total: f64 = layout.masses.iter().sum();
        (0..N_SEG)
            .map(|j| layout.masses[j] * layout.point(Point::SEGMENT_CG[j]).position(&trig, s))
            .sum::<Vec2>()
            / total
    }

    /// `∂p/∂θ` of one point (2 × 7, m/rad).
    pub fn point_jacobian(&self, phase: Phase, point: Point, q: &Q) -> Matrix<2, N_SEG> {
        let trig = Trig::new(q);
        let map = self.layouts[phase.index()].point(point);
        let mut jac = Matrix::<2, N_SEG>::zeros();
        for j in 0..N_SEG {
            jac.set_column(j, &map.partial(&trig, j));
        }
        jac
    }
}

/// 2-D cross product `a × b`.
#[inline]
pub fn cross(a: Vec2, b: Vec2) -> f64 {
    a.x * b.y - a.y * b.x
}

/// Solve `a x = b` following the phase's structure (see [`OnyshkoWinter::accelerations`]).
fn solve_phase(phase: Phase, a: &Matrix7, b: &Q) -> Result<Q> {
    let singular = || GaitError::SingularMassMatrix {
        t: 0.0,
        phase: phase.to_string(),
    };
    let mut x = Q::zeros();
    match phase {
        Phase::DoubleSupport => {
            let right = solve_block::<3>(a, b, 0).ok_or_else(singular)?;
            let left = solve_block::<4>(a, b, 3).ok_or_else(singular)?;
            x.fixed_rows_mut::<3>(0).copy_from(&right);
            x.fixed_rows_mut::<4>(3).copy_from(&left);
        }
        Phase::FootFlat => {
            let rest = solve_block::<6>(a, b, 1).ok_or_else(singular)?;
            x.fixed_rows_mut::<6>(1).copy_from(&rest);
        }
        Phase::HeelPivot | Phase::ToePivot => {
            x = solve_block::<7>(a, b, 0).ok_or_else(singular)?;
        }
    }
    Ok(x)
}

/// Cholesky solve of the `N × N` diagonal block starting at `start`.
#[inline]
fn solve_block<const N: usize>(a: &Matrix7, b: &Q, start: usize) -> Option<Vector<N>> {
    let block: Matrix<N, N> = a.fixed_view::<N, N>(start, start).into_owned();
    let rhs: Vector<N> = b.fixed_rows::<N>(start).into_owned();
    Cholesky::new(block).map(|c| c.solve(&rhs))
}
