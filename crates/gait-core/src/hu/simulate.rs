//! Forward simulation of the nine-segment walker with contact-case switching: integrate one
//! [`ContactCase`] with [`integrate_to`] until a terminal event, apply the transition (impact
//! map, new contact, new friction direction) and restart in the new case.
//!
//! # State
//!
//! y = (θ, x_t, θ̇, ẋ_t) ∈ R¹⁸ in every case ([`StateVector`]); the swing-heel position and
//! velocity are functions of it (J3, J4, X4), so a case's constraints restrict y rather than
//! removing entries. Fixed-toe cases keep ẋ_t = ẍ_t = 0 exactly.
//!
//! # Events (all terminal) and transitions
//!
//! | event | watched when | g(t, y), falls through 0 | next |
//! |---|---|---|---|
//! | [`Transition::HeelStrike`] | heel free | y_h, swing-heel height | impact map ([`crate::hu::impact`]), heel fixed |
//! | [`Transition::HeelOff`] | heel on floor | F_g8y | heel free |
//! | [`Transition::ToeOff`] | always | F_g1y, stance-toe vertical force | end (half cycle over) |
//! | [`Transition::ToeSlip`] | toe fixed | μ_s F_g1y − \|F_g1x\| | toe slides opposite to F_g1x |
//! | [`Transition::HeelSlip`] | heel fixed | μ_s F_g8y − \|F_g8x\| | heel slides opposite to F_g8x |
//! | [`Transition::ToeStick`] | toe sliding | s_t ẋ_t (s_t = slide direction) | toe fixed |
//! | [`Transition::HeelStick`] | heel sliding | s_h ẋ_h | heel fixed |
//!
//! Toe-off ends the simulation: after it the model's numbering (stance toe = segment 1) no
//! longer fits — the next half cycle starts with the legs swapped.
//!
//! Sliding friction is Coulomb's (Hu et al. eq. (1) with a constant ratio): F_x = k F_y with
//! k = −μ_k s, s = ±1 the slide direction, fixed for the whole sliding piece. After every
//! transition the fixed contacts are checked against the static cone |F_x| ≤ μ_s F_y and
//! released (to sliding, opposite to F_x) if they violate it.
//!
//! # Restarts
//!
//! At every restart with the heel on the floor, θ is projected (Gauss–Newton, minimum norm)
//! onto the heel constraint (y_h = 0, and x_h at its anchor when fixed) to remove the event
//! tolerance, and the velocities are made consistent with the impact map (the identity when
//! they already are). Between restarts the constraints are only enforced at acceleration
//! level, so their drift is what the integrator leaves: see [`Piece::constraint_drift`].

use crate::hu::cases::{
    ContactCase, ContactFriction, ForwardSolution, HeelContact, HuState, StateVector, ToeContact,
    STATE_DIM,
};
use crate::hu::friction::ConstantFriction;
use crate::hu::raw::{RawModel, Torques};
use crate::integrate::{
    integrate_to, DenseOutput, Direction, Dopri5, Dopri5Options, Event, EventFunction, OdeSystem,
    Progress, RootOptions, StepOutcome, Stop,
};
use crate::math::{Matrix, Real, Vec2};
use crate::{GaitError, Result};

/// Static and kinetic Coulomb coefficients of one contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Coulomb {
    /// Static coefficient μ_s: a fixed contact slips when |F_x| reaches μ_s F_y.
    pub mu_static: Real,
    /// Kinetic coefficient μ_k ≤ μ_s: |F_x| = μ_k F_y while sliding.
    pub mu_kinetic: Real,
}

impl Default for Coulomb {
    fn default() -> Self {
        Self {
            mu_static: 0.8,
            mu_kinetic: 0.6,
        }
    }
}

/// Options of [`simulate`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimOptions {
    /// Integrator options (default rtol 1e-10, atol 1e-12, h_max 2 ms).
    pub integrator: Dopri5Options,
    /// Event location.
    pub root: RootOptions,
    /// Toe friction.
    pub toe: Coulomb,
    /// Heel friction.
    pub heel: Coulomb,
    /// Transitions allowed before giving up (guards against stick–slip chatter).
    pub max_transitions: usize,
    /// Extra samples recorded inside each accepted step (besides its end).
    pub samples_per_step: usize,
}

impl Default for SimOptions {
    fn default() -> Self {
        Self {
            integrator: Dopri5Options::default()
                .rtol(1e-10)
                .atol(1e-12)
                .h_max(Some(2e-3)),
            root: RootOptions::default(),
            toe: Coulomb::default(),
            heel: Coulomb::default(),
            max_transitions: 50,
            samples_per_step: 1,
        }
    }
}

/// A contact change.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Transition {
    /// The swing heel reaches the floor.
    HeelStrike,
    /// The heel's vertical force falls to zero.
    HeelOff,
    /// The stance toe's vertical force falls to zero.
    ToeOff,
    /// The fixed toe reaches the static friction limit.
    ToeSlip,
    /// The sliding toe stops.
    ToeStick,
    /// The fixed heel reaches the static friction limit.
    HeelSlip,
    /// The sliding heel stops.
    HeelStick,
}

/// One recorded point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// Time (s).
    pub t: Real,
    /// State.
    pub state: HuState,
    /// Swing-heel position (m).
    pub heel: Vec2,
}

/// One smooth piece of the trajectory, in one contact case.
#[derive(Clone, Debug, PartialEq)]
pub struct Piece {
    /// The contact case.
    pub case: ContactCase,
    /// Slide direction of the toe (±1) when it slides.
    pub toe_direction: Real,
    /// Slide direction of the heel (±1) when it slides.
    pub heel_direction: Real,
    /// Toe position at the start (m).
    pub toe_anchor: Real,
    /// Heel position at the start (m).
    pub heel_anchor: Vec2,
    /// Samples, the start first.
    pub samples: Vec<Sample>,
}

impl Piece {
    /// Largest violation of the case's position constraints over the samples (m): toe fixed
    /// |x_t − x_t(start)|; heel fixed |p_h − p_h(start)|; heel sliding |y_h|.
    pub fn constraint_drift(&self) -> Real {
        let mut worst: Real = 0.0;
        for s in &self.samples {
            if self.case.toe() == ToeContact::Fixed {
                worst = worst.max((s.state.x_t - self.toe_anchor).abs());
            }
            match self.case.heel() {
                HeelContact::Free => {}
                HeelContact::Fixed => worst = worst.max((s.heel - self.heel_anchor).amax()),
                HeelContact::Sliding => worst = worst.max(s.heel.y.abs()),
            }
        }
        worst
    }
}

/// A transition that happened.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TransitionRecord {
    /// Time (s).
    pub t: Real,
    /// What happened.
    pub kind: Transition,
    /// Case before.
    pub from: ContactCase,
    /// Case after (after any cone check).
    pub to: ContactCase,
}

/// Why [`simulate`] stopped.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum EndReason {
    /// `t_end` reached.
    EndTime,
    /// Toe-off: the half cycle is over.
    ToeOff,
    /// The integrator gave up.
    GaveUp(StepOutcome),
    /// [`SimOptions::max_transitions`] reached.
    MaxTransitions,
}

/// The result of [`simulate`].
#[derive(Clone, Debug, PartialEq)]
pub struct HuTrajectory {
    /// Pieces in time order.
    pub pieces: Vec<Piece>,
    /// Transitions in time order.
    pub transitions: Vec<TransitionRecord>,
    /// Why it stopped.
    pub end: EndReason,
    /// Final time (s).
    pub t: Real,
    /// Final state.
    pub state: HuState,
}

impl HuTrajectory {
    /// The case the simulation ended in.
    pub fn final_case(&self) -> Option<ContactCase> {
        self.pieces.last().map(|p| p.case)
    }
}

/// One case's ODE with its moment input and friction.
struct CaseSystem<'a, F> {
    model: &'a RawModel,
    case: ContactCase,
    toe_k: ConstantFriction,
    heel_k: ConstantFriction,
    moments: &'a mut F,
}

impl<F: FnMut(Real, &HuState) -> Torques> CaseSystem<'_, F> {
    fn solve(&mut self, t: Real, y: &StateVector) -> Result<ForwardSolution> {
        let state = HuState::from_vector(y);
        let tau = (self.moments)(t, &state);
        let fr = ContactFriction {
            toe: &self.toe_k,
            heel: &self.heel_k,
        };
        self.model
            .forward_dynamics(self.case, &state, &tau, fr)
            .map_err(|e| with_time(e, t))
    }
}

fn with_time(e: GaitError, t: Real) -> GaitError {
    match e {
        GaitError::SingularMassMatrix { phase, .. } => GaitError::SingularMassMatrix { t, phase },
        other => other,
    }
}

impl<F: FnMut(Real, &HuState) -> Torques> OdeSystem<STATE_DIM> for CaseSystem<'_, F> {
    fn rhs(&mut self, t: Real, y: &StateVector, dydt: &mut StateVector) -> Result<()> {
        let sol = self.solve(t, y)?;
        dydt.fixed_rows_mut::<8>(0).copy_from(&y.fixed_rows::<8>(9));
        dydt[8] = y[17];
        dydt.fixed_rows_mut::<8>(9).copy_from(&sol.theta_ddot);
        dydt[17] = sol.x_t_ddot;
        Ok(())
    }
}

/// An event of the table in the module docs.
#[derive(Clone, Copy, Debug)]
struct Watch {
    kind: Transition,
    direction: Real,
    mu_static: Real,
}

impl<F: FnMut(Real, &HuState) -> Torques> EventFunction<CaseSystem<'_, F>, STATE_DIM> for Watch {
    fn value(&mut self, t: Real, y: &StateVector, sys: &mut CaseSystem<'_, F>) -> Result<Real> {
        if self.kind == Transition::HeelStrike {
            let s = HuState::from_vector(y);
            return Ok(sys.model.heel_position(&s.theta, s.x_t).y);
        }
        if self.kind == Transition::ToeStick {
            return Ok(self.direction * y[17]);
        }
        let sol = sys.solve(t, y)?;
        Ok(match self.kind {
            Transition::HeelOff => sol.heel_force().y,
            Transition::ToeOff => sol.toe_force().y,
            Transition::ToeSlip => self.mu_static * sol.toe_force().y - sol.toe_force().x.abs(),
            Transition::HeelSlip => self.mu_static * sol.heel_force().y - sol.heel_force().x.abs(),
            Transition::HeelStick => self.direction * sol.heel_velocity.x,
            Transition::HeelStrike | Transition::ToeStick => unreachable_zero(),
        })
    }
}

/// Handled above; kept total without a panic.
fn unreachable_zero() -> Real {
    1.0
}

/// Contact modes carried between pieces.
#[derive(Clone, Copy, Debug)]
struct Contacts {
    toe: ToeContact,
    heel: HeelContact,
    toe_direction: Real,
    heel_direction: Real,
}

impl Contacts {
    fn case(&self) -> ContactCase {
        ContactCase::from_contacts(self.toe, self.heel)
    }
    fn friction(&self, opts: &SimOptions) -> (ConstantFriction, ConstantFriction) {
        (
            ConstantFriction {
                k: -opts.toe.mu_kinetic * self.toe_direction,
            },
            ConstantFriction {
                k: -opts.heel.mu_kinetic * self.heel_direction,
            },
        )
    }
}

fn sign(x: Real) -> Real {
    if x >= 0.0 {
        1.0
    } else {
        -1.0
    }
}

/// Projects θ onto the heel constraint: y_h = 0, and x_h = `anchor_x` if given (Gauss–Newton,
/// minimum-norm steps on θ).
fn project_positions(model: &RawModel, state: &mut HuState, anchor_x: Option<Real>) {
    for _ in 0..5 {
        let p = model.heel_position(&state.theta, state.x_t);
        let x4 = model.x4(&state.theta);
        match anchor_x {
            Some(x) => {
                let r = Vec2::new(p.x - x, p.y);
                if r.amax() < 1e-15 {
                    return;
                }
                let jjt: Matrix<2, 2> = x4 * x4.transpose();
                let Some(inv) = jjt.try_inverse() else { return };
                state.theta -= x4.transpose() * (inv * r);
            }
            None => {
                if p.y.abs() < 1e-15 {
                    return;
                }
                let row = x4.row(1).transpose();
                state.theta -= row * (p.y / row.norm_squared());
            }
        }
    }
}

/// Simulates from `(t0, state)` in `case` until `t_end`, toe-off, or a give-up, switching
/// contact cases at the events of the module table. `moments(t, state)` gives τ (dim 8).
///
/// ```
/// # use gait_core::hu::{BodyParams, RawModel, HuState, Angles, Torques, ContactCase};
/// # use gait_core::hu::simulate::{simulate, SimOptions};
/// let model = RawModel::new(&BodyParams::from_height_mass(1.8, 75.0)?, 9.81)?;
/// let state = HuState {
///     theta: Angles::from_column_slice(&[3.14159, 2.3, 1.45, 1.5, 1.5708, 1.75, 1.65, 2.67]),
///     theta_dot: Angles::zeros(),
///     x_t: 0.0,
///     x_t_dot: 0.0,
/// };
/// let run = simulate(&model, ContactCase::SingleSupportToeFixed, state, 0.0, 0.05,
///                    |_t, _s| Torques::zeros(), &SimOptions::default())?;
/// assert!(run.t > 0.0);
/// # Ok::<(), gait_core::GaitError>(())
/// ```
///
/// # Errors
/// Errors of the integrator, the dynamics (singular contact systems) or the options.
pub fn simulate<F>(
    model: &RawModel,
    case: ContactCase,
    state: HuState,
    t0: Real,
    t_end: Real,
    mut moments: F,
    opts: &SimOptions,
) -> Result<HuTrajectory>
where
    F: FnMut(Real, &HuState) -> Torques,
{
    let mut solver = Dopri5::<STATE_DIM>::new(opts.integrator)?;
    let mut contacts = Contacts {
        toe: case.toe(),
        heel: case.heel(),
        toe_direction: sign(state.x_t_dot),
        heel_direction: 1.0,
    };
    let mut state = state;
    if contacts.heel != HeelContact::Free {
        let hv = model.x4(&state.theta) * state.theta_dot + Vec2::new(state.x_t_dot, 0.0);
        contacts.heel_direction = sign(hv.x);
    }
    if contacts.toe == ToeContact::Fixed {
        state.x_t_dot = 0.0;
    }
    let mut t = t0;
    let mut pieces = Vec::new();
    let mut transitions = Vec::new();
    loop {
        // Restart: project onto the constraints, make velocities consistent.
        if contacts.heel != HeelContact::Free {
            let p = model.heel_position(&state.theta, state.x_t);
            let anchor = (contacts.heel == HeelContact::Fixed).then_some(p.x);
            project_positions(model, &mut state, anchor);
            let (kt, kh) = contacts.friction(opts);
            let fr = ContactFriction {
                toe: &kt,
                heel: &kh,
            };
            state = model.impact(&state, contacts.toe, contacts.heel, fr)?.state;
        }
        let case = contacts.case();
        let (toe_k, heel_k) = contacts.friction(opts);
        let mut watches = vec![Watch {
            kind: Transition::ToeOff,
            direction: 1.0,
            mu_static: 0.0,
        }];
        match contacts.toe {
            ToeContact::Fixed => watches.push(Watch {
                kind: Transition::ToeSlip,
                direction: 1.0,
                mu_static: opts.toe.mu_static,
            }),
            ToeContact::Sliding => watches.push(Watch {
                kind: Transition::ToeStick,
                direction: contacts.toe_direction,
                mu_static: 0.0,
            }),
        }
        match contacts.heel {
            HeelContact::Free => watches.push(Watch {
                kind: Transition::HeelStrike,
                direction: 1.0,
                mu_static: 0.0,
            }),
            HeelContact::Fixed => {
                watches.push(Watch {
                    kind: Transition::HeelSlip,
                    direction: 1.0,
                    mu_static: opts.heel.mu_static,
                });
                watches.push(Watch {
                    kind: Transition::HeelOff,
                    direction: 1.0,
                    mu_static: 0.0,
                });
            }
            HeelContact::Sliding => {
                watches.push(Watch {
                    kind: Transition::HeelStick,
                    direction: contacts.heel_direction,
                    mu_static: 0.0,
                });
                watches.push(Watch {
                    kind: Transition::HeelOff,
                    direction: 1.0,
                    mu_static: 0.0,
                });
            }
        }
        let mut events: Vec<Event<Watch, STATE_DIM>> = watches
            .iter()
            .map(|w| Event::terminal(*w, Direction::Falling))
            .collect();
        let mut piece = Piece {
            case,
            toe_direction: contacts.toe_direction,
            heel_direction: contacts.heel_direction,
            toe_anchor: state.x_t,
            heel_anchor: model.heel_position(&state.theta, state.x_t),
            samples: vec![Sample {
                t,
                state,
                heel: model.heel_position(&state.theta, state.x_t),
            }],
        };
        let mut sys = CaseSystem {
            model,
            case,
            toe_k,
            heel_k,
            moments: &mut moments,
        };
        let extra = opts.samples_per_step;
        let mut record_error = None;
        let finish = integrate_to(
            &mut solver,
            &mut sys,
            t,
            &state.to_vector(),
            t_end,
            &mut events,
            &opts.root,
            |p: Progress<'_, Dopri5<STATE_DIM>, STATE_DIM>| {
                if let Progress::Step {
                    solver,
                    t_old,
                    t_new,
                } = p
                {
                    for k in 1..=extra + 1 {
                        let tk = t_old + (t_new - t_old) * (k as Real) / ((extra + 1) as Real);
                        match solver.interpolate(tk) {
                            Ok(y) => {
                                let s = HuState::from_vector(&y);
                                piece.samples.push(Sample {
                                    t: tk,
                                    state: s,
                                    heel: model.heel_position(&s.theta, s.x_t),
                                });
                            }
                            Err(e) => record_error = Some(e),
                        }
                    }
                }
            },
        )?;
        if let Some(e) = record_error {
            return Err(e);
        }
        pieces.push(piece);
        t = finish.t;
        state = HuState::from_vector(&finish.y);
        let hit = match finish.stop {
            Stop::EndTime => {
                return Ok(HuTrajectory {
                    pieces,
                    transitions,
                    end: EndReason::EndTime,
                    t,
                    state,
                })
            }
            Stop::GaveUp(outcome) => {
                return Ok(HuTrajectory {
                    pieces,
                    transitions,
                    end: EndReason::GaveUp(outcome),
                    t,
                    state,
                })
            }
            Stop::Event(hit) => hit,
        };
        let kind = watches[hit.index].kind;
        let sol = sys.solve(t, &finish.y)?;
        match kind {
            Transition::ToeOff => {
                transitions.push(TransitionRecord {
                    t,
                    kind,
                    from: case,
                    to: case,
                });
                return Ok(HuTrajectory {
                    pieces,
                    transitions,
                    end: EndReason::ToeOff,
                    t,
                    state,
                });
            }
            Transition::HeelStrike => {
                // Impact with the toe as it was; project the heel onto the floor first.
                let mut s = state;
                project_positions(model, &mut s, None);
                let (kt, kh) = contacts.friction(opts);
                let fr = ContactFriction {
                    toe: &kt,
                    heel: &kh,
                };
                state = model
                    .impact(&s, contacts.toe, HeelContact::Fixed, fr)?
                    .state;
                contacts.heel = HeelContact::Fixed;
            }
            Transition::HeelOff => contacts.heel = HeelContact::Free,
            Transition::ToeSlip => {
                contacts.toe = ToeContact::Sliding;
                contacts.toe_direction = -sign(sol.toe_force().x);
            }
            Transition::HeelSlip => {
                contacts.heel = HeelContact::Sliding;
                contacts.heel_direction = -sign(sol.heel_force().x);
            }
            Transition::ToeStick => {
                contacts.toe = ToeContact::Fixed;
                state.x_t_dot = 0.0;
            }
            Transition::HeelStick => contacts.heel = HeelContact::Fixed,
        }
        resolve_cone(model, &mut contacts, &state, t, &mut moments, opts)?;
        transitions.push(TransitionRecord {
            t,
            kind,
            from: case,
            to: contacts.case(),
        });
        if transitions.len() >= opts.max_transitions {
            return Ok(HuTrajectory {
                pieces,
                transitions,
                end: EndReason::MaxTransitions,
                t,
                state,
            });
        }
    }
}

/// Releases fixed contacts whose required friction lies outside the static cone.
fn resolve_cone<F: FnMut(Real, &HuState) -> Torques>(
    model: &RawModel,
    contacts: &mut Contacts,
    state: &HuState,
    t: Real,
    moments: &mut F,
    opts: &SimOptions,
) -> Result<()> {
    for _ in 0..2 {
        let (kt, kh) = contacts.friction(opts);
        let tau = moments(t, state);
        let fr = ContactFriction {
            toe: &kt,
            heel: &kh,
        };
        let sol = model
            .forward_dynamics(contacts.case(), state, &tau, fr)
            .map_err(|e| with_time(e, t))?;
        let mut changed = false;
        let f1 = sol.toe_force();
        if contacts.toe == ToeContact::Fixed && f1.x.abs() > opts.toe.mu_static * f1.y {
            contacts.toe = ToeContact::Sliding;
            contacts.toe_direction = -sign(f1.x);
            changed = true;
        }
        let f8 = sol.heel_force();
        if contacts.heel == HeelContact::Fixed && f8.x.abs() > opts.heel.mu_static * f8.y {
            contacts.heel = HeelContact::Sliding;
            contacts.heel_direction = -sign(f8.x);
            changed = true;
        }
        if !changed {
            break;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hu::raw::Angles;
    use crate::hu::test_support::{model, NOMINAL_THETA};

    /// A double-support posture: the nominal one with the swing heel put on the floor.
    fn double_support_theta(m: &RawModel) -> Angles {
        let mut s = HuState {
            theta: Angles::from_column_slice(&NOMINAL_THETA),
            theta_dot: Angles::zeros(),
            x_t: 0.0,
            x_t_dot: 0.0,
        };
        project_positions(m, &mut s, None);
        s.theta
    }

    /// PD moments holding the initial joint angles (and the toe flat).
    fn hold(theta0: Angles, kp: Real, kd: Real) -> impl FnMut(Real, &HuState) -> Torques {
        move |_t, s| {
            let mut tau = Torques::zeros();
            tau[0] = -kp * (s.theta[0] - theta0[0]) - kd * s.theta_dot[0];
            for c in 1..8 {
                let phi = s.theta[c] - s.theta[c - 1] - (theta0[c] - theta0[c - 1]);
                let phid = s.theta_dot[c] - s.theta_dot[c - 1];
                tau[c] = kp * phi + kd * phid;
            }
            tau
        }
    }

    /// Velocities with the toe at `x_t_dot` and the heel at (`heel_x_dot`, 0), minimum norm.
    fn velocities(m: &RawModel, theta: &Angles, x_t_dot: Real, heel_x_dot: Real) -> Angles {
        let x4 = m.x4(theta);
        let target = Vec2::new(heel_x_dot - x_t_dot, 0.0);
        let inv = (x4 * x4.transpose()).try_inverse().unwrap();
        x4.transpose() * (inv * target)
    }

    /// Hu et al. observe both feet sliding early in double support, then the heel fixed. With
    /// Coulomb friction (μ_k = 0.5) the forward-sliding heel decelerates and sticks; the
    /// simulation then continues with the heel fixed.
    #[test]
    fn both_sliding_double_support_ends_with_heel_fixed() {
        let m = model();
        let theta = double_support_theta(&m);
        let state = HuState {
            theta,
            theta_dot: velocities(&m, &theta, -0.05, 0.15),
            x_t: 0.0,
            x_t_dot: -0.05,
        };
        let c = Coulomb {
            mu_static: 0.6,
            mu_kinetic: 0.5,
        };
        let opts = SimOptions {
            toe: c,
            heel: c,
            ..SimOptions::default()
        };
        let run = simulate(
            &m,
            ContactCase::DoubleSupportSliding,
            state,
            0.0,
            0.15,
            hold(theta, 400.0, 40.0),
            &opts,
        )
        .unwrap();
        for tr in &run.transitions {
            eprintln!(
                "t = {:.4} s: {:?}: {} → {}",
                tr.t,
                tr.kind,
                tr.from.name(),
                tr.to.name()
            );
        }
        eprintln!("end {:?} at t = {:.4}", run.end, run.t);
        let stick = run
            .transitions
            .iter()
            .find(|tr| tr.kind == Transition::HeelStick)
            .expect("the heel sticks");
        assert_eq!(stick.from.heel(), HeelContact::Sliding);
        assert_eq!(stick.to.heel(), HeelContact::Fixed);
        assert_eq!(run.final_case().unwrap().heel(), HeelContact::Fixed);
        for p in &run.pieces {
            let d = p.constraint_drift();
            eprintln!(
                "{}: drift {d:.2e} m over {} samples",
                p.case.name(),
                p.samples.len()
            );
            assert!(d <= 1e-9, "{}: {d:e}", p.case.name());
        }
    }

    /// Each case's position constraints hold along its simulated trajectory to ≤ 1e-9 m.
    #[test]
    fn constraints_hold_along_every_case() {
        let m = model();
        let ds = double_support_theta(&m);
        let ss = Angles::from_column_slice(&NOMINAL_THETA);
        let no_slip = Coulomb {
            mu_static: 100.0,
            mu_kinetic: 0.1,
        };
        let opts = SimOptions {
            toe: no_slip,
            heel: no_slip,
            ..SimOptions::default()
        };
        for case in ContactCase::ALL {
            let (theta, toe_v, heel_v) = match case.heel() {
                HeelContact::Free => (ss, -0.3, 0.0),
                _ => (ds, -0.3, 0.3),
            };
            let toe_v = if case.toe() == ToeContact::Fixed {
                0.0
            } else {
                toe_v
            };
            let heel_v = if case.heel() == HeelContact::Fixed {
                0.0
            } else {
                heel_v
            };
            let mut theta_dot = match case.heel() {
                HeelContact::Free => Angles::zeros(),
                _ => velocities(&m, &theta, toe_v, heel_v),
            };
            theta_dot[5] += 0.3; // some motion of the swing thigh
            let state = HuState {
                theta,
                theta_dot,
                x_t: 0.0,
                x_t_dot: toe_v,
            };
            let run = simulate(&m, case, state, 0.0, 0.2, hold(theta, 400.0, 40.0), &opts).unwrap();
            let first = &run.pieces[0];
            assert_eq!(first.case, case);
            let span = first.samples.last().unwrap().t;
            let worst = run
                .pieces
                .iter()
                .map(Piece::constraint_drift)
                .fold(0.0, Real::max);
            eprintln!(
                "{}: first piece {span:.3} s, {} pieces, end {:?}, drift {worst:.2e} m",
                case.name(),
                run.pieces.len(),
                run.end
            );
            assert!(span > 0.01, "{}: {span}", case.name());
            assert!(worst <= 1e-9, "{}: {worst:e}", case.name());
        }
    }
}
