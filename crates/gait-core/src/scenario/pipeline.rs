//! How the shipped normal-walking step is made from Winter's tables: three stages, two of them tuned.
//!
//! 1. **Data** ([`NormalWalkingBuild::new`]): the initial state at right heel contact from
//!    Table A.3 (left leg half a stride later), made consistent with double support; the
//!    moment history of the step from Table A.5 (left side by half-stride symmetry), × the
//!    dynamic-similarity factor (mass ratio × leg-length ratio, [`Scaling`]).
//! 2. **Closed loop** ([`NormalWalkingBuild::closed_loop_problem`]): Winter's moments as
//!    phase-relative histories ([`super::phased::base_tables`]) plus PD tracking of Winter's
//!    kinematics ([`super::tracking`]), the feed-forward corrected per phase by CMA-ES
//!    ([`super::phased`]'s variables and cost, with the leg-inverted fall check on).
//! 3. **Open loop** ([`NormalWalkingBuild::open_loop_problem`]): the moments that closed-loop
//!    step applied, sampled every [`TABLE_DT`] on the dense output and tabulated per phase
//!    (cubic splines), played back with no feedback and polished by CMA-ES at the shipped
//!    tolerance (rtol 1e-8): piecewise-linear offsets of the Phase 4 moments (the toe pivot,
//!    where the open loop drifts), a swing toe through the floor costing as much as a missing
//!    event.
//!
//! The result (stage 3's histories and initial state) is the shipped default;
//! `cargo run --release --example tune_normal_walking` runs all three stages (deterministic)
//! and [`NormalWalkingBuild::rebuild`] recomputes the shipped files from the data and the
//! optimiser variables saved in `tuning.json`, which a test compares with the files.

use super::cma::CmaOptions;
use super::phased::{base_tables, PhaseRows, PhasedConfig, PhasedProblem};
use super::tracking::{applied_phase_tables, closed_loop_step, TrackingConfig, WinterTracking};
use super::winter::{raw_initial_state, raw_moments, Scaling, WinterData};
use super::{default_options, phased::schedule_with};
use crate::error::Result;
use crate::onyshko_winter::{OnyshkoWinter, Phase, N_MOMENTS, Q};
use crate::schedule::Interpolation;
use crate::simulate::{
    make_consistent, ConsistencyReport, InitialState, IntegratorChoice, Recording,
};

/// Sampling interval of the closed-loop moments that become the open-loop histories (s).
/// 2 ms rather than 0.5 ms: every knot's jump in the third derivative costs DOPRI5 accuracy,
/// so the default needs ≈ 12 % fewer evaluations at rtol 1e-8 (3 476 against 3 938), and the
/// playback stays within the bounds of `applied_moments_replay_the_closed_loop_step_open_loop`.
pub const TABLE_DT: f64 = 2e-3;

/// Winter's data turned into the model's initial state and moments (stage 1).
#[derive(Clone, Debug)]
pub struct NormalWalkingBuild {
    /// The Table A1 model.
    pub model: OnyshkoWinter,
    /// The data.
    pub data: WinterData,
    /// Winter's subject → the model.
    pub scaling: Scaling,
    /// `(θ, θ̇)` before [`make_consistent`].
    pub raw_state: ([f64; 7], [f64; 7]),
    /// What [`make_consistent`] changed.
    pub consistency: ConsistencyReport,
    /// The consistent initial state.
    pub initial: InitialState,
    /// `(percent of the step, moments)` at Winter's frames.
    pub raw_moments: Vec<(f64, [f64; N_MOMENTS])>,
    /// The tuning settings both stages start from.
    pub config: PhasedConfig,
    /// The closed-loop controller.
    pub tracking: WinterTracking,
}

impl NormalWalkingBuild {
    /// Stage 1 from Winter's tables.
    pub fn new(data: WinterData) -> Result<Self> {
        let model = OnyshkoWinter::table_a1();
        let config = PhasedConfig::default();
        let scaling = Scaling::dynamic_similarity(model.params(), &data, config.step_time);
        let raw_state = raw_initial_state(&data, model.params(), &scaling);
        let (q, qd, s, consistency) =
            make_consistent(&model, &Q::from(raw_state.0), &Q::from(raw_state.1))?;
        let initial = InitialState {
            phase: Phase::DoubleSupport,
            theta: q.into(),
            omega: qd.into(),
            s,
            t0: 0.0,
        };
        let raw_moments = raw_moments(&data, &scaling);
        let tracking =
            WinterTracking::new(&data, model.params(), &initial, TrackingConfig::default());
        Ok(Self {
            model,
            data,
            scaling,
            raw_state,
            consistency,
            initial,
            raw_moments,
            config,
            tracking,
        })
    }

    /// Stage 2: Winter's phased moments + PD tracking, tuned feed-forward (`generations` of
    /// one CMA-ES run, λ = 24).
    pub fn closed_loop_problem(&self, generations: usize) -> PhasedProblem {
        let c = &self.config;
        let starts = [
            0.0,
            c.targets_percent[0],
            c.targets_percent[1],
            c.targets_percent[2],
        ];
        let mut config = PhasedConfig {
            // The tracking's blend starts from the initial state: keep it fixed.
            omega_components: vec![],
            // A floor that pulls (or a swing toe through it) costs as much as a missing event.
            w_contact: 100.0,
            runs: vec![CmaOptions {
                sigma0: 0.5,
                lambda: 24,
                max_generations: generations,
                x_tol: 1e-4,
                seed: 1,
            }],
            ..c.clone()
        };
        config.options.fall.leg_inverted = true;
        PhasedProblem {
            model: self.model.clone(),
            base: base_tables(&self.raw_moments, starts, c.step_time),
            initial: self.initial,
            reference: None,
            feedback: Some(self.tracking.clone()),
            config,
        }
    }

    /// The moments the closed-loop step of `closed` with variables `x` applied, as phase
    /// histories sampled every [`TABLE_DT`].
    pub fn applied_tables(&self, closed: &PhasedProblem, x: &[f64]) -> Result<[PhaseRows; 4]> {
        let feedforward = closed.schedule(x)?;
        let mut o = default_options();
        o.fall.leg_inverted = true;
        o.recording = Recording::Interval { dt: TABLE_DT };
        let (_, applied) =
            closed_loop_step(&self.model, &feedforward, &self.tracking, &self.initial, &o)?;
        Ok(applied_phase_tables(&applied))
    }

    /// Stage 3: the applied moments of `closed` at `x_closed`, open loop, to be polished
    /// (`generations` per CMA-ES run; two runs, σ0 = 0.05 and 0.02).
    pub fn open_loop_problem(
        &self,
        closed: &PhasedProblem,
        x_closed: &[f64],
        generations: usize,
    ) -> Result<PhasedProblem> {
        let run = |sigma0: f64, seed: u64| CmaOptions {
            sigma0,
            lambda: 24,
            max_generations: generations,
            x_tol: 1e-4,
            seed,
        };
        let mut config = PhasedConfig {
            interpolation: Interpolation::CubicSpline,
            runs: vec![run(0.05, 2), run(0.02, 3)],
            // A swing toe through the floor costs as much as a missing event.
            w_contact: 100.0,
            // Only Phase 4 moment offsets (4 knots per joint): an offset of 0.1 N·m earlier
            // already moves the swing toe through the floor, and the time scales and initial
            // velocities shift the events, which the toe-pivot phase amplifies.
            knots: [0, 0, 0, 4],
            scale_unit: 0.0,
            omega_components: vec![],
            ..self.config.clone()
        };
        config.options.fall.leg_inverted = true;
        // The toe-pivot phase amplifies small differences (≈ e-fold per 35 ms): tune at the
        // shipped tolerance, and require completion at a tighter one.
        config.options.integrator = IntegratorChoice::Dopri5 {
            rtol: 1e-8,
            atol: 1e-10,
            h_max: 5e-3,
        };
        config.robust_rtols = vec![1e-10];
        Ok(PhasedProblem {
            model: self.model.clone(),
            base: self.applied_tables(closed, x_closed)?,
            initial: self.initial,
            reference: None,
            feedback: None,
            config,
        })
    }

    /// The shipped histories and initial state from the optimiser variables of both stages
    /// (`tuning.json`: `x_closed`, `x_open`), without tuning.
    pub fn rebuild(
        &self,
        closed_generations: usize,
        x_closed: &[f64],
        x_open: &[f64],
    ) -> Result<([PhaseRows; 4], InitialState)> {
        let closed = self.closed_loop_problem(closed_generations);
        let open = self.open_loop_problem(&closed, x_closed, 0)?;
        Ok((open.tables(x_open), open.initial_state(x_open)?))
    }
}

/// The shipped schedule of phase histories: cubic splines through the rows.
pub fn shipped_schedule(tables: &[PhaseRows; 4]) -> Result<crate::schedule::MomentSchedule> {
    schedule_with(tables, Interpolation::CubicSpline)
}

/// The optimiser variables of the shipped tuning (`tuning.json`).
#[derive(Clone, Debug, PartialEq)]
pub struct ShippedTuning {
    /// CMA-ES generations of the closed-loop stage (the problem's settings depend on it).
    pub closed_generations: usize,
    /// Closed-loop stage variables.
    pub x_closed: Vec<f64>,
    /// Open-loop stage variables.
    pub x_open: Vec<f64>,
}

impl ShippedTuning {
    /// From `tuning.json` text; `file` names the source in errors.
    pub fn from_json_str(text: &str, file: &str) -> Result<Self> {
        let bad = |reason: String| crate::error::GaitError::Parse {
            file: file.to_string(),
            line: 0,
            column: String::new(),
            reason,
        };
        let v: serde_json::Value = serde_json::from_str(text).map_err(|e| bad(e.to_string()))?;
        let vector = |key: &str| -> Result<Vec<f64>> {
            v.get(key)
                .and_then(|x| x.as_array())
                .and_then(|a| a.iter().map(|x| x.as_f64()).collect::<Option<Vec<f64>>>())
                .ok_or_else(|| bad(format!("`{key}` must be an array of numbers")))
        };
        Ok(Self {
            closed_generations: v
                .get("closed_generations")
                .and_then(|x| x.as_u64())
                .ok_or_else(|| bad("`closed_generations` must be a whole number".into()))?
                as usize,
            x_closed: vector("x_closed")?,
            x_open: vector("x_open")?,
        })
    }

    /// The embedded `tuning.json`.
    pub fn embedded() -> Result<Self> {
        Self::from_json_str(super::NORMAL_WALKING_TUNING_JSON, "tuning.json")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::phased::parse_phased_csv;
    use crate::scenario::{
        InitialStateFile, NORMAL_WALKING_INITIAL_TOML, NORMAL_WALKING_MOMENTS_CSV,
    };

    /// The tuning command's pipeline, replayed from Winter's tables and the saved optimiser
    /// variables, reproduces the shipped histories and initial state.
    ///
    /// Tolerances: the initial state is a closed form of the variables (1e-12 for the
    /// summation order of a different build). The moment histories are samples of the
    /// closed-loop step, integrated adaptively: a last-bit change in one evaluation (say, a
    /// reordered sum in the solver) changes the accepted steps, so the samples move at the
    /// integrator's tolerance, and the PD gains (≤ 300 N·m/rad) and the toe-pivot phase
    /// (e-fold ≈ 35 ms) magnify that. Measured when the solver's summation order last
    /// changed: 7.8e-6, 4.3e-5, 5.4e-5 and 1.2e-4 N·m in Phases 1–4, against moments of
    /// ≈ 100 N·m. Hence 1e-3 N·m (1e-5 of the moments): far below any change of the data,
    /// the variables or the pipeline, which move them by ≥ 0.01 N·m. The sample times are a
    /// [`TABLE_DT`] grid from each closed-loop event (phase-relative), and those moved by up to
    /// 1.3e-7 s (RHO, a slow crossing of the heel-off criterion): 1e-6 s.
    #[test]
    fn shipped_files_are_rebuilt_from_the_data_and_the_saved_variables() {
        let data =
            WinterData::from_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/src/hu/testdata")).unwrap();
        let build = NormalWalkingBuild::new(data).unwrap();
        let shipped = ShippedTuning::embedded().unwrap();
        let (tables, initial) = build
            .rebuild(
                shipped.closed_generations,
                &shipped.x_closed,
                &shipped.x_open,
            )
            .unwrap();
        let csv = parse_phased_csv(NORMAL_WALKING_MOMENTS_CSV, "moments_phased.csv").unwrap();
        for k in 0..4 {
            assert_eq!(tables[k].len(), csv[k].len(), "phase {} rows", k + 1);
            for (a, b) in tables[k].iter().zip(&csv[k]) {
                assert!(
                    (a.0 - b.0).abs() < 1e-6,
                    "phase {} t {} vs {}",
                    k + 1,
                    a.0,
                    b.0
                );
                for j in 0..N_MOMENTS {
                    assert!(
                        (a.1[j] - b.1[j]).abs() < 1e-3,
                        "phase {} t {} M{j}: {} vs {}",
                        k + 1,
                        a.0,
                        a.1[j],
                        b.1[j]
                    );
                }
            }
        }
        let file = InitialStateFile::from_toml_str(
            NORMAL_WALKING_INITIAL_TOML,
            "initial_state_tuned.toml",
        )
        .unwrap();
        for i in 0..7 {
            assert!((initial.theta[i] - file.initial.theta[i]).abs() < 1e-12);
            assert!((initial.omega[i] - file.initial.omega[i]).abs() < 1e-12);
        }
        assert!((initial.s - file.initial.s).abs() < 1e-12);
    }
}
