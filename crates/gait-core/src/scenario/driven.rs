//! Feed-forward moments by inverse dynamics of Winter's kinematics ("computed torque").
//!
//! The actuated segments follow a smooth reference built from Winter's Table A.3 angles
//! ([`Reference`]: a least-squares Fourier series over the stride HCR 28 → 97, 8 harmonics,
//! left = right half a stride later), while the coordinates no moment can hold evolve freely
//! under the model's own dynamics:
//!
//! | phase | free (integrated) | prescribed | given moment | solved for |
//! |---|---|---|---|---|
//! | 1 | – | θ1…θ5; θ6, θ7 from the hip closure (gap = the spring's static deflection F/k) | M_la = `la_scale` × Winter's left ankle moment + `la_offset` | M_ra…M_lk and the hip force F (8 × 8 with the M_la row) |
//! | 2, 4 | θ1 (right foot on its heel / toe) | θ2…θ7 | – | θ̈1, six moments (7 × 7) |
//! | 3 | – (θ1 = β) | θ2…θ7 | – | six moments (rows 2–7, 6 × 6) |
//!
//! In Phase 1 both feet are pins, so the left toe's vertical load is fixed by the kinematics
//! (whole-body moment about the right heel); the one free quantity of the 8 unknowns is the
//! horizontal squeeze between the legs, fixed here by giving M_la. LTO is where that
//! kinematic left toe load reaches zero.
//!
//! **Status (experimental, not used by the shipped scenario):** the computed-torque step
//! itself reaches LTO (5.5 % of 0.55 s), RFF (15.4 %), RHO (15.8 %, right after the RFF
//! impact) and LHS (70.5 %) with the default [`DrivenConfig`]; played back open loop through
//! [`crate::simulate::simulate`] the tabulated moments do not reproduce it (LTO 6–7 %, then
//! the model falls at ≈ 0.25 s): the free heel/toe pivot amplifies the small Phase 1
//! mismatch (spring damper and finite-difference velocities). The shipped default is built
//! by [`super::tracking`] instead: PD tracking inside the simulator itself, so the applied
//! moments are exactly consistent with its dynamics; only [`Reference`] is shared.
//!
//! Per evaluation the equations `[a_ij] θ̈ = b(θ, θ̇, 0) + B m` of the phase (with the Phase 1
//! spring-damper from the current, slightly open, hip gap) are rearranged for the unknowns and
//! solved by LU. At each phase start the prescribed coordinates are blended from the actual
//! state onto the reference: `θ_i = W_i(t) + (e_i + ė_i (t − t_s)) σ((t − t_s)/τ)` with
//! `σ(u) = 1 − 3u² + 2u³` on [0, 1] (0 after), `e = θ(t_s) − W(t_s)`, `ė = θ̇(t_s) − Ẇ(t_s)`,
//! so θ, θ̇ stay continuous across the RFF impact and the change of the left foot from free
//! (Phase 1) to prescribed (Phase 2).
//!
//! The events are the simulator's (LTO: left toe vertical reaction through zero; RFF: θ1 = β;
//! RHO: the moment about the right toe through zero; LHS: left heel height zero) with the same
//! reset maps ([`crate::simulate::transitions`], momentum impact at RFF), located by RK4 step
//! plus secant refinement. The moments met along the way are tabulated; played back open loop
//! by [`crate::simulate::simulate`] from the same initial state they reproduce the motion up to
//! the growth of small errors (the model is an inverted pendulum on the foot).

use nalgebra::{DMatrix, DVector};

use super::winter::{WinterData, HALF_STRIDE_FRAMES, HCR};
use crate::error::{GaitError, Result};
use crate::onyshko_winter::{Moments, OnyshkoWinter, Phase, Point, Q};
use crate::simulate::system::join;
use crate::simulate::transitions::{right_foot_flat, right_heel_off};
use crate::simulate::{EventKind, ImpactModel, InitialState};

/// Harmonics of the Fourier fit of Winter's angles.
pub const HARMONICS: usize = 8;
/// Frames in one stride.
const STRIDE_FRAMES: f64 = 69.0;

/// Fourier series of Winter's foot, leg, thigh and ½HAT angles (rad) over one stride, as
/// functions of the 1-based frame number.
#[derive(Clone, Debug)]
pub struct Reference {
    /// Per segment `[a0, a1, b1, a2, b2, …]` (rad).
    coef: [Vec<f64>; 4],
    /// Winter's flat-foot angle (rad).
    flat: f64,
}

impl Reference {
    /// Least-squares fit to frames 28…96 of Table A.3 (one period).
    pub fn fit(data: &WinterData) -> Self {
        let frames: Vec<f64> = (HCR[0] as usize..HCR[1] as usize)
            .map(|f| f as f64)
            .collect();
        let nb = 2 * HARMONICS + 1;
        let basis = |f: f64| {
            let w = 2.0 * std::f64::consts::PI * (f - HCR[0]) / STRIDE_FRAMES;
            let mut v = vec![1.0; nb];
            for k in 1..=HARMONICS {
                v[2 * k - 1] = (k as f64 * w).cos();
                v[2 * k] = (k as f64 * w).sin();
            }
            v
        };
        let a = DMatrix::from_fn(frames.len(), nb, |r, c| basis(frames[r])[c]);
        let coef = std::array::from_fn(|s| {
            let y = DVector::from_fn(frames.len(), |r, _| {
                data.theta_at(frames[r])[s].to_radians()
            });
            let ata = a.transpose() * &a;
            let aty = a.transpose() * y;
            ata.lu()
                .solve(&aty)
                .map_or_else(|| vec![0.0; nb], |x| x.iter().copied().collect())
        });
        Self {
            coef,
            flat: data.foot_flat_angle().to_radians(),
        }
    }

    /// Winter's flat-foot angle (rad): the foot angle with the sole on the floor.
    pub fn flat(&self) -> f64 {
        self.flat
    }

    /// `(θ, dθ/df, d²θ/df²)` of segment `s` (0 foot, 1 leg, 2 thigh, 3 ½HAT) at frame `f`.
    pub fn eval(&self, s: usize, f: f64) -> (f64, f64, f64) {
        let c = &self.coef[s];
        let w0 = 2.0 * std::f64::consts::PI / STRIDE_FRAMES;
        let w = w0 * (f - HCR[0]);
        let (mut y, mut d, mut dd) = (c[0], 0.0, 0.0);
        for k in 1..=HARMONICS {
            let kw = k as f64 * w0;
            let (sn, cs) = (k as f64 * w).sin_cos();
            let (a, b) = (c[2 * k - 1], c[2 * k]);
            y += a * cs + b * sn;
            d += kw * (-a * sn + b * cs);
            dd += -kw * kw * (a * cs + b * sn);
        }
        (y, d, dd)
    }
}

/// Settings of the driven (computed-torque) step.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct DrivenConfig {
    /// Model time that Winter's half stride (34.5 frames) is mapped onto (s).
    pub reference_step: f64,
    /// Frame offset of the reference at t = 0 (0: right heel contact, frame 28).
    pub frame_offset: f64,
    /// Factor on Winter's left ankle moment in Phase 1 (× the dynamic-similarity factor).
    pub la_scale: f64,
    /// Constant added to the Phase 1 left ankle moment (N·m).
    pub la_offset: f64,
    /// Blend time τ (s).
    pub blend: f64,
    /// RK4 step (s).
    pub h: f64,
    /// Moment factor of the Winter moments (dynamic similarity).
    pub moment_factor: f64,
    /// Stop after this time (s).
    pub t_max: f64,
}

impl Default for DrivenConfig {
    fn default() -> Self {
        Self {
            reference_step: 0.55,
            frame_offset: 0.0,
            la_scale: 1.0,
            la_offset: 0.0,
            blend: 0.08,
            h: 2.5e-4,
            moment_factor: 1.61,
            t_max: 0.9,
        }
    }
}

/// The outcome of [`drive`].
#[derive(Clone, Debug)]
pub struct Driven {
    /// The consistent initial state.
    pub initial: InitialState,
    /// `(t, moments)` rows, strictly increasing in t (two rows a few µs apart at an event).
    pub rows: Vec<(f64, [f64; 6])>,
    /// Events `(kind, t)` met.
    pub events: Vec<(EventKind, f64)>,
    /// Final phase, θ, θ̇.
    pub final_state: (Phase, [f64; 7], [f64; 7]),
    /// Whether LHS was reached.
    pub completed: bool,
}

struct Blend {
    t_s: f64,
    e: [f64; 7],
    ed: [f64; 7],
}

struct Driver<'a> {
    model: &'a OnyshkoWinter,
    reference: &'a Reference,
    data: &'a WinterData,
    c: DrivenConfig,
    s: f64,
    /// Phase 1 hip gap the closure aims at: the spring's static deflection F/k.
    gap_target: crate::math::Vec2,
}

impl Driver<'_> {
    fn frame(&self, t: f64) -> (f64, f64) {
        (
            HCR[0] + self.c.frame_offset + HALF_STRIDE_FRAMES * t / self.c.reference_step,
            HALF_STRIDE_FRAMES / self.c.reference_step,
        )
    }

    /// Reference `(θ, θ̇, θ̈)` of the model's coordinates at time t (θ1 in heel coordinates).
    fn reference(&self, t: f64) -> ([f64; 7], [f64; 7], [f64; 7]) {
        let (f, k) = self.frame(t);
        let p = self.model.params();
        let fl = f + HALF_STRIDE_FRAMES;
        let src = [(0, f), (1, f), (2, f), (3, f), (2, fl), (1, fl), (0, fl)];
        let mut th = [0.0; 7];
        let mut w = [0.0; 7];
        let mut a = [0.0; 7];
        for (i, (s, ff)) in src.iter().enumerate() {
            let (y, d, dd) = self.reference.eval(*s, *ff);
            th[i] = y;
            w[i] = d * k;
            a[i] = dd * k * k;
        }
        th[0] += p.beta - self.reference.flat;
        th[6] += p.alpha - self.reference.flat;
        (th, w, a)
    }

    fn prescribed(&self, t: f64, b: &Blend, i: usize) -> (f64, f64, f64) {
        let (th, w, a) = self.reference(t);
        let x = t - b.t_s;
        let tau = self.c.blend;
        let (sg, sd, sdd) = if x < tau {
            let u = x / tau;
            (
                1.0 - 3.0 * u * u + 2.0 * u * u * u,
                (-6.0 * u + 6.0 * u * u) / tau,
                (-6.0 + 12.0 * u) / (tau * tau),
            )
        } else {
            (0.0, 0.0, 0.0)
        };
        let d = b.e[i] + b.ed[i] * x;
        (
            th[i] + d * sg,
            w[i] + b.ed[i] * sg + d * sd,
            a[i] + 2.0 * b.ed[i] * sd + d * sdd,
        )
    }

    fn la_given(&self, t: f64) -> f64 {
        let (f, _) = self.frame(t);
        self.c.la_scale * self.c.moment_factor * self.data.moments_at(f + HALF_STRIDE_FRAMES)[0]
            + self.c.la_offset
    }

    fn free(phase: Phase) -> &'static [usize] {
        match phase {
            Phase::DoubleSupport => &[0, 6],
            Phase::HeelPivot | Phase::ToePivot => &[0],
            Phase::FootFlat => &[],
        }
    }

    /// Full (q, qd, qdd, moments) at time t for the free coordinates' values.
    fn solve(
        &self,
        phase: Phase,
        t: f64,
        b: &Blend,
        xf: &[f64],
        vf: &[f64],
    ) -> Result<(Q, Q, Q, Moments)> {
        let free = Self::free(phase);
        let mut q = Q::zeros();
        let mut qd = Q::zeros();
        let mut qdd = Q::zeros();
        for i in 0..7 {
            if let Some(n) = free.iter().position(|&j| j == i) {
                q[i] = xf[n];
                qd[i] = vf[n];
            } else if i == 0 {
                q[0] = self.model.params().beta; // Phase 3
            } else {
                let (y, d, dd) = self.prescribed(t, b, i);
                q[i] = y;
                qd[i] = d;
                qdd[i] = dd;
            }
        }
        let a = self.model.mass_matrix(phase, &q);
        let b0 = self.model.rhs(phase, &q, &qd, &Moments::zeros(), self.s);
        let cols: Vec<Q> = (0..6)
            .map(|j| {
                let mut e = Moments::zeros();
                e[j] = 1.0;
                self.model.moment_forces(phase, &e)
            })
            .collect();
        let known_la = phase == Phase::DoubleSupport;
        let unknown_m: Vec<usize> = if known_la {
            (0..5).collect()
        } else {
            (0..6).collect()
        };
        let rows: Vec<usize> = if phase == Phase::FootFlat {
            (1..7).collect()
        } else {
            (0..7).collect()
        };
        let n = free.len() + unknown_m.len();
        let mut mat = DMatrix::zeros(rows.len(), n);
        let mut rhs = DVector::zeros(rows.len());
        let la = if known_la { self.la_given(t) } else { 0.0 };
        for (r, &i) in rows.iter().enumerate() {
            for (c, &j) in free.iter().enumerate() {
                mat[(r, c)] = a[(i, j)];
            }
            for (c, &j) in unknown_m.iter().enumerate() {
                mat[(r, free.len() + c)] = -cols[j][i];
            }
            let mut v = b0[i] + la * cols[5][i];
            for j in 0..7 {
                if !free.contains(&j) {
                    v -= a[(i, j)] * qdd[j];
                }
            }
            rhs[r] = v;
        }
        let x = mat.lu().solve(&rhs).ok_or(GaitError::SingularMassMatrix {
            t,
            phase: phase.to_string(),
        })?;
        let mut m = Moments::zeros();
        for (c, &j) in free.iter().enumerate() {
            qdd[j] = x[c];
        }
        for (c, &j) in unknown_m.iter().enumerate() {
            m[j] = x[free.len() + c];
        }
        if known_la {
            m[5] = la;
        }
        Ok((q, qd, qdd, m))
    }

    /// Phase 1 posture at t: θ1…θ5 from the reference, θ6, θ7 (and at t = 0, S with θ7 from
    /// the reference) from the hip closure Δ = 0 by Newton.
    fn closure(&self, t: f64, s: f64, guess: &Q) -> Result<Q> {
        let (th, _, _) = self.reference(t);
        let mut q = *guess;
        q.as_mut_slice()[..5].copy_from_slice(&th[..5]);
        for _ in 0..50 {
            let (gap, _) = self.model.hip_gap(&q, &Q::zeros(), s);
            let gap = gap - self.gap_target;
            if gap.norm() < 1e-14 {
                return Ok(q);
            }
            let j = self
                .model
                .point_jacobian(Phase::DoubleSupport, Point::RightHip, &q)
                - self
                    .model
                    .point_jacobian(Phase::DoubleSupport, Point::LeftHip, &q);
            let m = nalgebra::Matrix2::new(j[(0, 5)], j[(0, 6)], j[(1, 5)], j[(1, 6)]);
            let dx = m
                .lu()
                .solve(&gap)
                .ok_or_else(|| GaitError::invalid_argument("theta", "singular hip closure"))?;
            q[5] -= dx[0];
            q[6] -= dx[1];
        }
        Err(GaitError::invalid_argument(
            "theta",
            "hip closure did not converge",
        ))
    }

    /// Phase 1 kinematics by central differences of [`Self::closure`] (δ = 1 ms).
    fn phase1_kinematics(&self, t: f64, s: f64, guess: &Q) -> Result<(Q, Q, Q)> {
        let dt = 1e-3;
        let q = self.closure(t, s, guess)?;
        let qp = self.closure(t + dt, s, &q)?;
        let qm = self.closure(t - dt, s, &q)?;
        Ok((q, (qp - qm) / (2.0 * dt), (qp - 2.0 * q + qm) / (dt * dt)))
    }

    /// Phase 1 moments and spring force F (on the left hip) for prescribed (q, qd, qdd):
    /// with `left_fy = None` M_la is the given one, else the left toe's vertical reaction is.
    fn phase1_moments(
        &self,
        t: f64,
        q: &Q,
        qd: &Q,
        qdd: &Q,
        left_fy: Option<f64>,
    ) -> Result<(Moments, nalgebra::Vector2<f64>, f64)> {
        let ph = Phase::DoubleSupport;
        let a = self.model.mass_matrix(ph, q);
        let b0 = self.model.rhs(ph, q, qd, &Moments::zeros(), self.s);
        let jg = self.model.point_jacobian(ph, Point::RightHip, q)
            - self.model.point_jacobian(ph, Point::LeftHip, q);
        let lhs = a * qdd - b0; // = B m − Jᵀ F
        let cols: Vec<Q> = (0..6)
            .map(|j| {
                let mut e = Moments::zeros();
                e[j] = 1.0;
                self.model.moment_forces(ph, &e)
            })
            .collect();
        let r_left = self
            .model
            .floor_reactions(ph, q, qd, qdd, self.s)
            .left
            .map_or(0.0, |f| f.y);
        let mut mat = DMatrix::zeros(8, 8);
        let mut rhs = DVector::zeros(8);
        for i in 0..7 {
            for (j, col) in cols.iter().enumerate() {
                mat[(i, j)] = col[i];
            }
            mat[(i, 6)] = -jg[(0, i)];
            mat[(i, 7)] = -jg[(1, i)];
            rhs[i] = lhs[i];
        }
        match left_fy {
            // Left reaction = R_left − F_y.
            Some(fy) => {
                mat[(7, 7)] = 1.0;
                rhs[7] = r_left - fy;
            }
            None => {
                mat[(7, 5)] = 1.0;
                rhs[7] = self.la_given(t);
            }
        }
        let x = mat.lu().solve(&rhs).ok_or(GaitError::SingularMassMatrix {
            t,
            phase: ph.to_string(),
        })?;
        let m = Moments::from_fn(|j, _| x[j]);
        let f = nalgebra::Vector2::new(x[6], x[7]);
        Ok((m, f, r_left - f.y))
    }

    /// Event function of the phase (falls through zero).
    fn event(&self, phase: Phase, q: &Q, qd: &Q, qdd: &Q, m: &Moments) -> f64 {
        match phase {
            Phase::DoubleSupport => self
                .model
                .floor_reactions(phase, q, qd, qdd, self.s)
                .left
                .map_or(0.0, |f| f.y),
            Phase::HeelPivot => q[0] - self.model.params().beta,
            Phase::FootFlat => self.model.right_foot_moment_about_toe(q, qd, qdd, m),
            Phase::ToePivot => self.model.point(phase, Point::LeftHeel, q, self.s).y,
        }
    }
}

/// Run the driven step (see the module docs).
pub fn drive(model: &OnyshkoWinter, data: &WinterData, c: &DrivenConfig) -> Result<Driven> {
    let reference = Reference::fit(data);
    let mut d = Driver {
        model,
        reference: &reference,
        data,
        c: *c,
        s: 0.0,
        gap_target: crate::math::Vec2::zeros(),
    };
    // Phase 1, fully prescribed: θ1…θ5 from the reference, θ6, θ7 closing the hips up to the
    // spring's static deflection; M_la given; ends where the left toe load reaches zero.
    let (th, _, _) = d.reference(0.0);
    let mut q0 = Q::from(th);
    let (gap, _) = model.hip_gap(&q0, &Q::zeros(), 0.0);
    let s = -gap.x; // provisional; refined with θ6
    q0 = d.closure(0.0, s, &q0)?;
    d.s = s;
    let k_hip = model.params().hip_stiffness;
    let preload = |d: &mut Driver<'_>, t: f64, guess: &Q| -> Result<(Q, Q, Q, Moments, f64)> {
        let mut out = None;
        for _ in 0..4 {
            let (q, qd, qdd) = d.phase1_kinematics(t, d.s, guess)?;
            let (m, f, fy) = d.phase1_moments(t, &q, &qd, &qdd, None)?;
            d.gap_target += f / k_hip;
            out = Some((q, qd, qdd, m, fy));
        }
        out.ok_or_else(|| GaitError::invalid_argument("phase1", "no iteration"))
    };
    let (q0, qd0, _, _, _) = preload(&mut d, 0.0, &q0)?;
    let initial = InitialState {
        phase: Phase::DoubleSupport,
        theta: q0.into(),
        omega: qd0.into(),
        s,
        t0: 0.0,
    };
    let mut rows: Vec<(f64, [f64; 6])> = Vec::new();
    let mut guess = q0;
    let (mut q, mut qd);
    let mut t = 0.0;
    let mut fy_prev = f64::NAN;
    loop {
        let (qq, qqd, _, m, fy) = preload(&mut d, t, &guess)?;
        if fy <= 0.0 && t > 0.0 {
            // Secant/bisection between t − 1 ms and t for the zero of the left toe load.
            let (mut ta, mut fa, mut tb, mut fb) = (t - 1e-3, fy_prev, t, fy);
            let mut last = (qq, qqd, m);
            for _ in 0..40 {
                let tm = ta + (tb - ta) * fa / (fa - fb);
                let (q3, qd3, _, m3, f3) = preload(&mut d, tm, &guess)?;
                last = (q3, qd3, m3);
                t = tm;
                if f3.abs() < 1e-9 || tb - ta < 1e-12 {
                    break;
                }
                if f3 > 0.0 {
                    (ta, fa) = (tm, f3);
                } else {
                    (tb, fb) = (tm, f3);
                }
            }
            push_row(&mut rows, t, last.2);
            (q, qd) = (last.0, last.1);
            break;
        }
        push_row(&mut rows, t, m);
        guess = qq;
        fy_prev = fy;
        t += 1e-3;
        if t > c.t_max {
            return Err(GaitError::invalid_argument("lto", "no left toe-off"));
        }
    }
    let mut events = vec![(EventKind::LeftToeOff, t)];
    let mut phase = Phase::HeelPivot;
    let mut completed = false;
    'phases: loop {
        let (th, w, _) = d.reference(t);
        let blend = Blend {
            t_s: t,
            e: std::array::from_fn(|i| q[i] - th[i]),
            ed: std::array::from_fn(|i| qd[i] - w[i]),
        };
        let free = Driver::free(phase);
        let mut xf: Vec<f64> = free.iter().map(|&i| q[i]).collect();
        let mut vf: Vec<f64> = free.iter().map(|&i| qd[i]).collect();
        let (q1, qd1, qdd1, m1) = d.solve(phase, t, &blend, &xf, &vf)?;
        let mut g = d.event(phase, &q1, &qd1, &qdd1, &m1);
        push_row(&mut rows, t, m1);
        let mut last_out = t;
        loop {
            let step = |h: f64, xf: &[f64], vf: &[f64]| -> Result<(Vec<f64>, Vec<f64>)> {
                rk4(&d, phase, t, h, &blend, xf, vf)
            };
            let (nx, nv) = step(c.h, &xf, &vf)?;
            let (mut q2, mut qd2, qdd2, mut m2) = d.solve(phase, t + c.h, &blend, &nx, &nv)?;
            let g2 = d.event(phase, &q2, &qd2, &qdd2, &m2);
            let mut h = c.h;
            if g > 0.0 && g2 <= 0.0 {
                // Secant refinement of the event time.
                let (mut ha, mut ga, mut hb, mut gb) = (0.0, g, c.h, g2);
                for _ in 0..30 {
                    let hm = ha + (hb - ha) * ga / (ga - gb);
                    let (x3, v3) = step(hm, &xf, &vf)?;
                    let s3 = d.solve(phase, t + hm, &blend, &x3, &v3)?;
                    let g3 = d.event(phase, &s3.0, &s3.1, &s3.2, &s3.3);
                    h = hm;
                    (q2, qd2, _, m2) = s3;
                    if g3.abs() < 1e-10 || (hb - ha) < 1e-12 {
                        break;
                    }
                    if g3 > 0.0 {
                        (ha, ga) = (hm, g3);
                    } else {
                        (hb, gb) = (hm, g3);
                    }
                }
                t += h;
                push_row(&mut rows, t, m2);
                let kind = match phase {
                    Phase::DoubleSupport => EventKind::LeftToeOff,
                    Phase::HeelPivot => EventKind::RightFootFlat,
                    Phase::FootFlat => EventKind::RightHeelOff,
                    Phase::ToePivot => EventKind::LeftHeelStrike,
                };
                events.push((kind, t));
                let y = join(&q2, &qd2);
                let y = match phase {
                    Phase::DoubleSupport => y,
                    Phase::HeelPivot => right_foot_flat(model, &y, ImpactModel::Momentum)?,
                    Phase::FootFlat => right_heel_off(model, &y),
                    Phase::ToePivot => {
                        completed = true;
                        q = q2;
                        qd = qd2;
                        break 'phases;
                    }
                };
                q = y.fixed_rows::<7>(0).into_owned();
                qd = y.fixed_rows::<7>(7).into_owned();
                phase = match phase {
                    Phase::DoubleSupport => Phase::HeelPivot,
                    Phase::HeelPivot => Phase::FootFlat,
                    _ => Phase::ToePivot,
                };
                continue 'phases;
            }
            t += h;
            xf = nx;
            vf = nv;
            g = g2;
            q = q2;
            qd = qd2;
            if t - last_out >= 1e-3 - 1e-9 {
                push_row(&mut rows, t, m2);
                last_out = t;
            }
            let hip = model.point(phase, Point::RightHip, &q, d.s).y;
            if t > c.t_max || hip < 0.4 || !g.is_finite() {
                break 'phases;
            }
        }
    }
    Ok(Driven {
        initial,
        rows,
        events,
        final_state: (phase, q.into(), qd.into()),
        completed,
    })
}

fn push_row(rows: &mut Vec<(f64, [f64; 6])>, t: f64, m: Moments) {
    let m: [f64; 6] = m.into();
    match rows.last() {
        // At an event the new phase's first row goes 5 µs after the old phase's last.
        Some((t0, _)) if t <= *t0 + 5e-6 => rows.push((*t0 + 5e-6, m)),
        _ => rows.push((t, m)),
    }
}

fn rk4(
    d: &Driver<'_>,
    phase: Phase,
    t: f64,
    h: f64,
    b: &Blend,
    x: &[f64],
    v: &[f64],
) -> Result<(Vec<f64>, Vec<f64>)> {
    let free = Driver::free(phase);
    if free.is_empty() {
        return Ok((vec![], vec![]));
    }
    let acc = |tt: f64, x: &[f64], v: &[f64]| -> Result<Vec<f64>> {
        let (_, _, qdd, _) = d.solve(phase, tt, b, x, v)?;
        Ok(free.iter().map(|&i| qdd[i]).collect())
    };
    let add = |a: &[f64], b: &[f64], s: f64| -> Vec<f64> {
        a.iter().zip(b).map(|(x, y)| x + s * y).collect()
    };
    let a1 = acc(t, x, v)?;
    let (x2, v2) = (add(x, v, h / 2.0), add(v, &a1, h / 2.0));
    let a2 = acc(t + h / 2.0, &x2, &v2)?;
    let (x3, v3) = (add(x, &v2, h / 2.0), add(v, &a2, h / 2.0));
    let a3 = acc(t + h / 2.0, &x3, &v3)?;
    let (x4, v4) = (add(x, &v3, h), add(v, &a3, h));
    let a4 = acc(t + h, &x4, &v4)?;
    let nx = (0..x.len())
        .map(|i| x[i] + h / 6.0 * (v[i] + 2.0 * v2[i] + 2.0 * v3[i] + v4[i]))
        .collect();
    let nv = (0..x.len())
        .map(|i| v[i] + h / 6.0 * (a1[i] + 2.0 * a2[i] + 2.0 * a3[i] + a4[i]))
        .collect();
    Ok((nx, nv))
}
