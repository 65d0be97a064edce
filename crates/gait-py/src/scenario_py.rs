//! `gaitdyn.Scenario` and `gaitdyn.simulate`: thin wrappers over
//! [`gait_core::scenario::Scenario`] (body, initial state, moment schedule, options).
//!
//! | Python | Rust |
//! |---|---|
//! | `Scenario.normal_walking()` | [`Scenario::normal_walking`] |
//! | `Scenario.from_file(path)` / `.to_file(path)` | [`Scenario::from_toml_path`] / [`Scenario::save_toml`] |
//! | `Scenario.from_toml(text)` / `.to_toml()` | [`Scenario::from_toml_str`] / [`Scenario::to_toml_string`] |
//! | `Scenario.from_arrays(theta, omega, schedule, *, S, params, phase)` | a [`Scenario`] with [`default_options`] |
//! | `.with_perturbations([...])` | [`MomentSchedule::perturbed`] |
//! | `.with_options(**opts)` | [`SimOptions`] with the given keys replaced |
//! | `.simulate(**opts)`, `gaitdyn.simulate(scenario, **opts)` | [`simulate`](gait_core::simulate::simulate) with the scenario's model |
//!
//! Options given as keywords (`integrator, rtol, atol, h, h_max, t_max, record_dt, impact,
//! strict_contacts, stop_at_breakpoints, max_events, wall_clock_budget`) replace the scenario's; the others keep the scenario's values (so
//! `record_dt=None`, "record every step", differs from leaving `record_dt` out;
//! `record_dt="none"` records nothing, as `options` reports it).

use std::sync::{Arc, OnceLock};
use std::time::Instant;

use gait_core::onyshko_winter::{self as ow, Phase};
use gait_core::scenario::{default_options, Scenario};
use gait_core::schedule::MomentSchedule;
use gait_core::simulate::{simulate, ImpactModel, IntegratorChoice, Recording, SimOptions};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyString};

use crate::convert;
use crate::errors::{guard, value_error, IntoPyResult};
use crate::model::PyOnyshkoWinter;
use crate::schedule::{self, PyMomentSchedule};
use crate::simulate::{run_with, PySimResult};

/// Keywords accepted by `simulate` and `with_options`.
const OPTION_KEYS: [&str; 12] = [
    "integrator",
    "rtol",
    "atol",
    "h",
    "h_max",
    "t_max",
    "record_dt",
    "impact",
    "strict_contacts",
    "stop_at_breakpoints",
    "max_events",
    "wall_clock_budget",
];

/// A simulation set-up: Table A1 parameters, the initial state, the joint-moment schedule and
/// the simulation options. Immutable: `with_*` return a new scenario.
#[pyclass(name = "Scenario", module = "gaitdyn", frozen)]
#[derive(Clone)]
pub(crate) struct PyScenario {
    pub(crate) inner: Scenario,
    /// The model of `inner.params`, built on first use (a scenario is immutable; building
    /// it is most of the per-call cost of `simulate` beyond the simulation itself).
    model: OnceLock<Arc<ow::OnyshkoWinter>>,
}

/// `(name, h, rtol, atol, h_max)` of an integrator choice, with the defaults of the others.
fn integrator_parts(choice: &IntegratorChoice) -> (&'static str, f64, f64, f64, f64) {
    let (h, rtol, atol, h_max) = (1e-4, 1e-8, 1e-10, 5e-3);
    match *choice {
        IntegratorChoice::Euler { h } => ("euler", h, rtol, atol, h_max),
        IntegratorChoice::Rk4 { h } => ("rk4", h, rtol, atol, h_max),
        IntegratorChoice::Dopri5Fixed { h } => ("dopri5_fixed", h, rtol, atol, h_max),
        IntegratorChoice::Dopri5 { rtol, atol, h_max } => ("dopri5", h, rtol, atol, h_max),
    }
}

/// A real number (not bool) for option `name`.
fn real(py: Python<'_>, name: &str, v: &Bound<'_, PyAny>) -> PyResult<f64> {
    if v.is_instance_of::<PyBool>() {
        return Err(value_error(py, name, "expected a real number, got bool"));
    }
    v.extract::<f64>()
        .map_err(|_| value_error(py, name, "expected a real number"))
}

/// `base` with the keys of `kwargs` replaced; unknown keys and bad values raise
/// `GaitValueError` naming the key.
pub(crate) fn apply_options(
    py: Python<'_>,
    base: &SimOptions,
    kwargs: Option<&Bound<'_, PyDict>>,
) -> PyResult<SimOptions> {
    let mut options = *base;
    let Some(kwargs) = kwargs else {
        return Ok(options);
    };
    let (mut name, mut h, mut rtol, mut atol, mut h_max) = integrator_parts(&base.integrator);
    let mut name_owned = String::new();
    let mut integrator_changed = false;
    for (key, value) in kwargs.iter() {
        let key: String = key.extract()?;
        match key.as_str() {
            "integrator" => {
                if value.is_none() {
                    continue;
                }
                name_owned = value.extract::<String>().map_err(|_| {
                    value_error(
                        py,
                        "integrator",
                        "expected a str (dopri5, rk4, euler, dopri5_fixed)",
                    )
                })?;
                integrator_changed = true;
            }
            "rtol" | "atol" | "h" | "h_max" => {
                if value.is_none() {
                    continue;
                }
                let v = real(py, &key, &value)?;
                match key.as_str() {
                    "rtol" => rtol = v,
                    "atol" => atol = v,
                    "h" => h = v,
                    _ => h_max = v,
                }
                integrator_changed = true;
            }
            "t_max" => {
                if !value.is_none() {
                    options.t_max = real(py, "t_max", &value)?;
                }
            }
            "record_dt" => {
                options.recording = if value.is_none() {
                    Recording::Steps
                } else if value
                    .cast::<PyString>()
                    .is_ok_and(|v| v.to_cow().is_ok_and(|v| v == "none"))
                {
                    // What `options` reports for a scenario that records nothing. (A type
                    // check, not `extract::<String>`: a failed extraction builds a Python
                    // exception, microseconds on every call that passes a number.)
                    Recording::None
                } else {
                    Recording::Interval {
                        dt: real(py, "record_dt", &value)?,
                    }
                };
            }
            "impact" => {
                if value.is_none() {
                    continue;
                }
                let text: String = value.extract().map_err(|_| {
                    value_error(py, "impact", "expected \"momentum\" or \"zero_velocity\"")
                })?;
                options.impact = match text.as_str() {
                    "momentum" => ImpactModel::Momentum,
                    "zero_velocity" => ImpactModel::ZeroVelocity,
                    other => {
                        return Err(value_error(
                            py,
                            "impact",
                            format!("expected \"momentum\" or \"zero_velocity\", got {other:?}"),
                        ))
                    }
                };
            }
            "max_events" => {
                if !value.is_none() {
                    options.max_events = crate::convert::count_arg(&value, "max_events")
                        .map_err(|_| value_error(py, "max_events", "expected an int ≥ 1"))?;
                }
            }
            "wall_clock_budget" => {
                options.wall_clock_budget = if value.is_none() {
                    None
                } else {
                    Some(real(py, "wall_clock_budget", &value)?)
                };
            }
            "strict_contacts" => {
                options.strict_contacts = value
                    .extract::<bool>()
                    .map_err(|_| value_error(py, "strict_contacts", "expected a bool"))?;
            }
            "stop_at_breakpoints" => {
                options.stop_at_breakpoints = value
                    .extract::<bool>()
                    .map_err(|_| value_error(py, "stop_at_breakpoints", "expected a bool"))?;
            }
            other => {
                return Err(value_error(
                    py,
                    other,
                    format!(
                        "unknown option (expected one of {})",
                        OPTION_KEYS.join(", ")
                    ),
                ))
            }
        }
    }
    if integrator_changed {
        if !name_owned.is_empty() {
            name = match name_owned.as_str() {
                "dopri5" => "dopri5",
                "rk4" => "rk4",
                "euler" => "euler",
                "dopri5_fixed" => "dopri5_fixed",
                other => {
                    return Err(value_error(
                        py,
                        "integrator",
                        format!(
                        "unknown integrator `{other}`; expected dopri5, rk4, euler or dopri5_fixed"
                    ),
                    ))
                }
            };
        }
        options.integrator = match name {
            "euler" => IntegratorChoice::Euler { h },
            "rk4" => IntegratorChoice::Rk4 { h },
            "dopri5_fixed" => IntegratorChoice::Dopri5Fixed { h },
            _ => IntegratorChoice::Dopri5 { rtol, atol, h_max },
        };
    }
    options.validate().into_py_result(py)?;
    Ok(options)
}

/// A flat dict of the options (the keys `with_options` accepts, plus `event_tol`,
/// `max_steps`).
fn options_dict<'py>(py: Python<'py>, o: &SimOptions) -> PyResult<Bound<'py, PyDict>> {
    let (name, h, rtol, atol, h_max) = integrator_parts(&o.integrator);
    let d = PyDict::new(py);
    d.set_item("integrator", name)?;
    d.set_item("rtol", rtol)?;
    d.set_item("atol", atol)?;
    d.set_item("h", h)?;
    d.set_item("h_max", h_max)?;
    d.set_item("t_max", o.t_max)?;
    match o.recording {
        Recording::Interval { dt } => d.set_item("record_dt", dt)?,
        Recording::Steps => d.set_item("record_dt", py.None())?,
        Recording::None => d.set_item("record_dt", "none")?,
    }
    d.set_item(
        "impact",
        match o.impact {
            ImpactModel::Momentum => "momentum",
            ImpactModel::ZeroVelocity => "zero_velocity",
        },
    )?;
    d.set_item("strict_contacts", o.strict_contacts)?;
    d.set_item("stop_at_breakpoints", o.stop_at_breakpoints)?;
    d.set_item("event_tol", o.event_tol)?;
    d.set_item("max_steps", o.max_steps)?;
    d.set_item("max_events", o.max_events)?;
    d.set_item("wall_clock_budget", o.wall_clock_budget)?;
    Ok(d)
}

impl PyScenario {
    /// A scenario (not validated again).
    pub(crate) fn new(inner: Scenario) -> Self {
        Self {
            inner,
            model: OnceLock::new(),
        }
    }

    fn checked(py: Python<'_>, inner: Scenario) -> PyResult<Self> {
        inner.validate().into_py_result(py)?;
        Ok(Self::new(inner))
    }

    /// `inner`, which has this scenario's parameters, with the cached model kept.
    fn same_body(&self, inner: Scenario) -> Self {
        debug_assert!(inner.params == self.inner.params);
        Self {
            inner,
            model: self.model.clone(),
        }
    }

    /// The model of the scenario's parameters, cached and shared (≈ 30 kB: a copy per
    /// call would cost more than the rest of a short simulation's binding overhead).
    pub(crate) fn model_of(&self, py: Python<'_>) -> PyResult<Arc<ow::OnyshkoWinter>> {
        if let Some(m) = self.model.get() {
            return Ok(Arc::clone(m));
        }
        let m = Arc::new(self.inner.model().into_py_result(py)?);
        Ok(Arc::clone(self.model.get_or_init(|| m)))
    }

    /// Simulate with `model` (the scenario's own unless given) and option overrides.
    pub(crate) fn run(
        &self,
        py: Python<'_>,
        model: Option<ow::OnyshkoWinter>,
        kwargs: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<PySimResult> {
        let options = apply_options(py, &self.inner.options, kwargs)?;
        let model = match model {
            Some(m) => Arc::new(m),
            None => self.model_of(py)?,
        };
        run_with(
            py,
            model,
            self.inner.schedule.clone(),
            &self.inner.initial,
            &options,
        )
    }
}

#[pymethods]
impl PyScenario {
    /// The embedded normal-walking step (Winter's gait-lab data, tuned; see gait-core's
    /// `scenario` module). Table A1 body, DOPRI5 rtol 1e-8, recording every 1 ms.
    #[staticmethod]
    fn normal_walking(py: Python<'_>) -> PyResult<Self> {
        guard(|| Ok(Self::new(Scenario::normal_walking().into_py_result(py)?)))
    }

    /// Load a scenario TOML file (`[params]`, `[initial]`, `[schedule]`, `[options]`).
    #[staticmethod]
    fn from_file(py: Python<'_>, path: std::path::PathBuf) -> PyResult<Self> {
        guard(|| {
            Ok(Self::new(
                Scenario::from_toml_path(&path).into_py_result(py)?,
            ))
        })
    }

    /// Parse scenario TOML text.
    #[staticmethod]
    fn from_toml(py: Python<'_>, text: &str) -> PyResult<Self> {
        guard(|| {
            Ok(Self::new(
                Scenario::from_toml_str(text, "<string>").into_py_result(py)?,
            ))
        })
    }

    /// A scenario from a start state (`theta`, `omega`, shape (7,); `S` (m) required in
    /// Phase 1), a schedule and Table A1 overrides; the options are the shipped defaults.
    #[staticmethod]
    #[pyo3(signature = (theta, omega, schedule, *, S = None, params = None, phase = None))]
    #[allow(non_snake_case)]
    fn from_arrays(
        py: Python<'_>,
        theta: &Bound<'_, PyAny>,
        omega: &Bound<'_, PyAny>,
        schedule: &PyMomentSchedule,
        S: Option<&Bound<'_, PyAny>>,
        params: Option<&Bound<'_, PyAny>>,
        phase: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        guard(|| {
            let one = 1_i64.into_pyobject(py)?.into_any();
            let init = crate::simulate::initial_state(py, phase.unwrap_or(&one), theta, omega, S)?;
            let params = convert::params(params.filter(|p| !p.is_none()))?;
            Self::checked(
                py,
                Scenario {
                    params,
                    initial: init,
                    schedule: schedule.inner.clone(),
                    options: default_options(),
                },
            )
        })
    }

    /// Save as a TOML file (readable by `Scenario.from_file` and the Rust examples).
    fn to_file(&self, py: Python<'_>, path: std::path::PathBuf) -> PyResult<()> {
        guard(|| self.inner.save_toml(&path).into_py_result(py))
    }

    /// The scenario as TOML text.
    fn to_toml(&self, py: Python<'_>) -> PyResult<String> {
        guard(|| self.inner.to_toml_string().into_py_result(py))
    }

    /// Initial θ (rad), shape (7,).
    #[getter]
    fn theta<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        convert::array1(py, &self.inner.initial.theta)
    }

    /// Initial θ̇ (rad/s), shape (7,).
    #[getter]
    fn omega<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        convert::array1(py, &self.inner.initial.omega)
    }

    /// Phase 1 left-toe → right-heel distance S (m).
    #[getter]
    #[allow(non_snake_case)]
    fn S(&self) -> f64 {
        self.inner.initial.s
    }

    /// Starting phase, 1–4.
    #[getter]
    fn phase(&self) -> u8 {
        self.inner.initial.phase.number()
    }

    /// The joint-moment schedule.
    #[getter]
    fn schedule(&self) -> PyMomentSchedule {
        PyMomentSchedule {
            inner: self.inner.schedule.clone(),
        }
    }

    /// The Table A1 parameters, a new dict.
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        convert::params_dict(py, &self.inner.params)
    }

    /// The simulation options as a flat dict (`integrator, rtol, atol, h, h_max, t_max,
    /// record_dt, impact, strict_contacts, stop_at_breakpoints, event_tol, max_steps, max_events,
    /// wall_clock_budget`).
    #[getter]
    fn options<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        options_dict(py, &self.inner.options)
    }

    /// The model of the scenario's parameters.
    fn model(&self, py: Python<'_>) -> PyResult<PyOnyshkoWinter> {
        guard(|| {
            Ok(PyOnyshkoWinter {
                inner: (*self.model_of(py)?).clone(),
            })
        })
    }

    /// A new scenario whose schedule has `perturbations` (CLI grammar, e.g.
    /// `"left_ankle:phase1:+20%"`) applied in order.
    fn with_perturbations(
        &self,
        py: Python<'_>,
        perturbations: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        guard(|| {
            let perturbations = crate::convert::str_list_arg(perturbations, "perturbations")?;
            let list = schedule::perturbations(py, &perturbations)?;
            let sched: MomentSchedule = self
                .inner
                .schedule
                .clone()
                .perturbed(list)
                .into_py_result(py)?;
            Ok(self.same_body(self.inner.with_schedule(sched)))
        })
    }

    /// A new scenario with another schedule.
    fn with_schedule(&self, schedule: &PyMomentSchedule) -> Self {
        self.same_body(self.inner.with_schedule(schedule.inner.clone()))
    }

    /// A new scenario with Table A1 overrides (`{"m_h": 60.0}`) on top of its parameters.
    fn with_params(&self, py: Python<'_>, params: &Bound<'_, PyDict>) -> PyResult<Self> {
        guard(|| {
            let mut p = self.inner.params.clone();
            for (key, value) in params.iter() {
                let key: String = key
                    .cast_into::<PyString>()
                    .map_err(|_| value_error(py, "params", "keys must be str"))?
                    .to_string();
                let v = real(py, &format!("params.{key}"), &value)?;
                p.set(&key, v).into_py_result(py)?;
            }
            let mut inner = self.inner.clone();
            inner.params = p;
            Self::checked(py, inner)
        })
    }

    /// A new scenario with some options replaced (keywords as `simulate`).
    #[pyo3(signature = (**options))]
    fn with_options(&self, py: Python<'_>, options: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        guard(|| {
            let mut inner = self.inner.clone();
            inner.options = apply_options(py, &self.inner.options, options)?;
            Ok(self.same_body(inner))
        })
    }

    /// Simulate the step (GIL released). Keywords `integrator, rtol, atol, h, h_max, t_max,
    /// record_dt, impact, strict_contacts, stop_at_breakpoints, max_events, wall_clock_budget` (s) replace the
    /// scenario's options for this run; `max_events` and `wall_clock_budget` end a step with
    /// status `aborted` and the reason, not an exception.
    #[pyo3(signature = (**options))]
    fn simulate(
        &self,
        py: Python<'_>,
        options: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<PySimResult> {
        guard(|| self.run(py, None, options))
    }

    /// Walk up to `steps` steps (GIL released): at each LHS the left heel strikes (an
    /// impulse that stops it, the right toe still pinned), left and right swap and the next
    /// step starts in Phase 1 under the same schedule, its clock continuing. Stops at the
    /// first step that does not complete; returns one `Result` per step simulated (each in
    /// its own frame, origin at its right heel). Keywords as `simulate`.
    #[pyo3(signature = (steps, **options))]
    fn walk(
        &self,
        py: Python<'_>,
        steps: usize,
        options: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Vec<PySimResult>> {
        guard(|| {
            if steps == 0 {
                return Err(crate::errors::value_error(
                    py,
                    "steps",
                    "must be at least 1",
                ));
            }
            let options = apply_options(py, &self.inner.options, options)?;
            let model = self.model_of(py)?;
            let schedule = self.inner.schedule.clone();
            let initial = self.inner.initial;
            let walked = py
                .detach(|| gait_core::simulate::walk(&model, &schedule, &initial, &options, steps))
                .into_py_result(py)?;
            Ok(walked
                .steps
                .into_iter()
                .map(|(start, result)| {
                    PySimResult::new(result, Arc::clone(&model), schedule.clone(), start.s)
                })
                .collect())
        })
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<Self>()
            .is_ok_and(|o| o.get().inner == self.inner)
    }

    fn __repr__(&self) -> String {
        let i = &self.inner.initial;
        let (name, ..) = integrator_parts(&self.inner.options.integrator);
        let s = if i.phase == Phase::DoubleSupport {
            format!(", S = {:.4} m", i.s)
        } else {
            String::new()
        };
        format!(
            "<gaitdyn.Scenario phase {}{s}, {} schedule, {name}, t_max {} s>",
            i.phase.number(),
            kind_name(&self.inner.schedule),
            self.inner.options.t_max
        )
    }
}

/// The schedule's kind, as `MomentSchedule.kind`.
fn kind_name(s: &MomentSchedule) -> &'static str {
    match s {
        MomentSchedule::Constant { .. } => "constant",
        MomentSchedule::Fourier { .. } => "fourier",
        MomentSchedule::Table(_) => "table",
        MomentSchedule::PerPhase { .. } => "per_phase",
        MomentSchedule::Perturbed { .. } => "perturbed",
    }
}

/// `gaitdyn.simulate(scenario, **options)`: the scenario's step with its own parameters.
#[pyfunction]
#[pyo3(name = "simulate", signature = (scenario, **options))]
pub(crate) fn simulate_py(
    py: Python<'_>,
    scenario: &PyScenario,
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<PySimResult> {
    guard(|| scenario.run(py, None, options))
}

/// `OnyshkoWinter.simulate_scenario`: the scenario's start, schedule and options with
/// another body.
pub(crate) fn simulate_with_model(
    py: Python<'_>,
    model: &ow::OnyshkoWinter,
    scenario: &PyScenario,
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<PySimResult> {
    guard(|| scenario.run(py, Some(model.clone()), options))
}

/// Wall-clock seconds of `repeats` bare gait-core `simulate` calls (no Python objects, no
/// derived quantities), for `bench/python_overhead.py`.
#[pyfunction]
#[pyo3(signature = (scenario, repeats, **options))]
pub(crate) fn _time_simulate(
    py: Python<'_>,
    scenario: &PyScenario,
    repeats: usize,
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<Vec<f64>> {
    guard(|| {
        let options = apply_options(py, &scenario.inner.options, options)?;
        let model = scenario.model_of(py)?;
        let s = &scenario.inner;
        py.detach(|| {
            (0..repeats)
                .map(|_| {
                    let start = Instant::now();
                    let r = simulate(&model, &s.schedule, &s.initial, &options)?;
                    std::hint::black_box(r);
                    Ok(start.elapsed().as_secs_f64())
                })
                .collect::<gait_core::Result<Vec<f64>>>()
        })
        .into_py_result(py)
    })
}
