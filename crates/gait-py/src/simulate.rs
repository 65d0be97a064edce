//! `OnyshkoWinter.simulate` and `OnyshkoWinter.make_consistent`, and the `gaitdyn.Result`
//! they return: thin wrappers over [`gait_core::simulate`].
//!
//! | Python | Rust |
//! |---|---|
//! | `integrator="dopri5"`, `rtol`, `atol`, `h` | [`IntegratorChoice::from_name`] (`"dopri5_fixed"` → `Dopri5Fixed { h }`) |
//! | `record_dt` | [`Recording::Interval`] (`None` → [`Recording::Steps`]) |
//! | `impact="momentum"` | [`ImpactModel`] |
//! | `Result.t`, `.theta`, … | [`Trajectory::samples`] and [`Trajectory::derived`] |
//! | `Result.summary`, `.events` | [`Summary`] |
//! | `Result.to_csv(path)` | [`Trajectory::write_csv`] |
//!
//! The simulation (and the derived quantities) run with the GIL released.

use std::sync::Arc;

use gait_core::onyshko_winter::{self as ow, Phase, Point, MOMENT_NAMES, N_MOMENTS};
use gait_core::schedule::MomentSchedule;
use gait_core::simulate::trajectory::Derived;
use gait_core::simulate::{
    make_consistent, simulate, ConsistencyReport, EventRecord, ImpactModel, InitialState,
    IntegratorChoice, Recording, SimOptions, SimResult, Summary, Trajectory,
};
use numpy::ndarray::{Array1, Array2};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayMethods};
use pyo3::exceptions::PyImportError;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyList, PyTuple};

use crate::convert;
use crate::errors::{guard, value_error, IntoPyResult};
use crate::schedule::PyMomentSchedule;

/// Integrator settings as Python passes them.
pub(crate) struct IntegratorArgs<'a> {
    pub name: &'a str,
    pub rtol: f64,
    pub atol: f64,
    pub h: f64,
}

/// The limits that end a step with status `aborted`: [`SimOptions::max_events`] and
/// [`SimOptions::wall_clock_budget`] (s).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Limits {
    pub max_events: usize,
    pub wall_clock_budget: Option<f64>,
}

/// [`SimOptions`] from the keyword arguments, validated (errors name the argument).
pub(crate) fn options(
    py: Python<'_>,
    integrator: &IntegratorArgs<'_>,
    t_max: f64,
    recording: Recording,
    impact: &str,
    limits: Limits,
) -> PyResult<SimOptions> {
    let choice = match integrator.name {
        "dopri5_fixed" => IntegratorChoice::Dopri5Fixed { h: integrator.h },
        name => IntegratorChoice::from_name(name, integrator.h, integrator.rtol, integrator.atol)
            .map_err(|e| match e {
            gait_core::GaitError::InvalidArgument { name, reason } if name == "integrator" => {
                value_error(py, "integrator", format!("{reason} (or dopri5_fixed)"))
            }
            e => crate::errors::to_py_err(py, e),
        })?,
    };
    let impact = match impact {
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
    let options = SimOptions {
        integrator: choice,
        t_max,
        impact,
        recording,
        max_events: limits.max_events,
        wall_clock_budget: limits.wall_clock_budget,
        ..SimOptions::default()
    };
    options.validate().into_py_result(py)?;
    Ok(options)
}

/// The start state from `phase`, `theta`, `omega`, `S` (required in Phase 1), validated.
#[allow(non_snake_case)]
pub(crate) fn initial_state(
    py: Python<'_>,
    phase: &Bound<'_, PyAny>,
    theta: &Bound<'_, PyAny>,
    omega: &Bound<'_, PyAny>,
    S: Option<&Bound<'_, PyAny>>,
) -> PyResult<InitialState> {
    let phase = convert::phase(phase)?;
    let theta = convert::q(theta, "theta")?;
    let omega = convert::q(omega, "omega")?;
    let s = convert::s(py, phase, S)?;
    let init = InitialState {
        phase,
        theta: theta.into(),
        omega: omega.into(),
        s,
        t0: 0.0,
    };
    init.validate().into_py_result(py)?;
    Ok(init)
}

/// `OnyshkoWinter.simulate`: one step, GIL released while it runs.
#[allow(clippy::too_many_arguments, non_snake_case)]
pub(crate) fn run<'py>(
    py: Python<'py>,
    model: &ow::OnyshkoWinter,
    schedule: &PyMomentSchedule,
    theta: &Bound<'py, PyAny>,
    omega: &Bound<'py, PyAny>,
    S: Option<&Bound<'py, PyAny>>,
    phase: &Bound<'py, PyAny>,
    integrator: &IntegratorArgs<'_>,
    t_max: f64,
    record_dt: Option<f64>,
    impact: &str,
    limits: Limits,
) -> PyResult<PySimResult> {
    let init = initial_state(py, phase, theta, omega, S)?;
    let recording = record_dt.map_or(Recording::Steps, |dt| Recording::Interval { dt });
    let options = options(py, integrator, t_max, recording, impact, limits)?;
    run_with(
        py,
        Arc::new(model.clone()),
        schedule.inner.clone(),
        &init,
        &options,
    )
}

/// One step from owned, validated inputs (GIL released while it runs); shared by
/// `OnyshkoWinter.simulate` and `Scenario.simulate` (`scenario_py.rs`).
pub(crate) fn run_with(
    py: Python<'_>,
    model: Arc<ow::OnyshkoWinter>,
    schedule: MomentSchedule,
    init: &InitialState,
    options: &SimOptions,
) -> PyResult<PySimResult> {
    let init = *init;
    let result = py
        .detach(|| simulate(&model, &schedule, &init, options))
        .into_py_result(py)?;
    Ok(PySimResult::new(result, model, schedule, init.s))
}

/// Derived quantities of every sample; a sample where they cannot be computed (e.g. the
/// singular last state of a diverged step) gets `None` (NaN rows in Python).
fn derive_all(
    trajectory: &Trajectory,
    model: &ow::OnyshkoWinter,
    schedule: &MomentSchedule,
    s: f64,
) -> Vec<Option<Derived>> {
    match trajectory.derived(model, schedule, s) {
        Ok(all) => all.into_iter().map(Some).collect(),
        Err(_) => trajectory
            .samples
            .iter()
            .map(|smp| {
                let one = Trajectory {
                    samples: vec![*smp],
                };
                one.derived(model, schedule, s)
                    .ok()
                    .and_then(|mut d| d.pop())
            })
            .collect(),
    }
}

/// `OnyshkoWinter.make_consistent`: `(theta, omega, S, report)`.
pub(crate) fn consistent<'py>(
    py: Python<'py>,
    model: &ow::OnyshkoWinter,
    theta: &Bound<'py, PyAny>,
    omega: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyTuple>> {
    let q = convert::q(theta, "theta")?;
    let qd = convert::q(omega, "omega")?;
    let (q, qd, s, report) = make_consistent(model, &q, &qd).into_py_result(py)?;
    PyTuple::new(
        py,
        [
            convert::array1(py, q.as_slice()).into_any(),
            convert::array1(py, qd.as_slice()).into_any(),
            s.into_pyobject(py)?.into_any(),
            report_dict(py, &report)?.into_any(),
        ],
    )
}

fn report_dict<'py>(py: Python<'py>, r: &ConsistencyReport) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("delta_theta", convert::array1(py, &r.delta_theta))?;
    d.set_item("delta_omega", convert::array1(py, &r.delta_omega))?;
    d.set_item("max_delta_theta", r.max_delta_theta)?;
    d.set_item("max_delta_omega", r.max_delta_omega)?;
    d.set_item("S", r.s)?;
    d.set_item("residual", r.residual)?;
    Ok(d)
}

/// One event as a dict: `name, t, percent, phase_before, phase_after`.
fn event_dict<'py>(py: Python<'py>, e: &EventRecord) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("name", &e.name)?;
    d.set_item("t", e.t)?;
    d.set_item("percent", e.percent)?;
    d.set_item("phase_before", e.phase_before.number())?;
    d.set_item("phase_after", e.phase_after.number())?;
    Ok(d)
}

fn events_list<'py>(py: Python<'py>, summary: &Summary) -> PyResult<Bound<'py, PyList>> {
    let list = PyList::empty(py);
    for e in &summary.events {
        list.append(event_dict(py, e)?)?;
    }
    Ok(list)
}

/// The outcome of `OnyshkoWinter.simulate`: status, events, summary and the recorded samples
/// as read-only numpy arrays (one row per sample; at a transition both the pre- and
/// post-reset states appear with the same time).
///
/// The arrays are built on first access and cached (the same array object every time):
/// `t, phase, theta, omega` together from the samples, and `alpha, moments, grf,
/// hip_spring, energy, points` together from the derived quantities of every sample
/// (computed then, GIL released). A call that only reads the status or the summary pays for
/// neither.
#[pyclass(name = "Result", module = "gaitdyn", frozen)]
pub(crate) struct PySimResult {
    summary: Summary,
    trajectory: Trajectory,
    /// Shared with the scenario it came from (read-only).
    model: Arc<ow::OnyshkoWinter>,
    schedule: MomentSchedule,
    s: f64,
    states: PyOnceLock<StateArrays>,
    derived: PyOnceLock<DerivedArrays>,
}

/// The sampled state, as numpy arrays.
struct StateArrays {
    t: Py<PyArray1<f64>>,
    phase: Py<PyArray1<i64>>,
    theta: Py<PyArray2<f64>>,
    omega: Py<PyArray2<f64>>,
}

/// The derived quantities of every sample, as numpy arrays (NaN rows where they cannot be
/// computed).
struct DerivedArrays {
    alpha: Py<PyArray2<f64>>,
    moments: Py<PyArray2<f64>>,
    grf: Py<PyArray2<f64>>,
    hip_spring: Py<PyArray2<f64>>,
    energy: Py<PyArray2<f64>>,
    points: Py<PyDict>,
}

impl PySimResult {
    pub(crate) fn new(
        result: SimResult,
        model: Arc<ow::OnyshkoWinter>,
        schedule: MomentSchedule,
        s: f64,
    ) -> Self {
        Self {
            summary: result.summary,
            trajectory: result.trajectory,
            model,
            schedule,
            s,
            states: PyOnceLock::new(),
            derived: PyOnceLock::new(),
        }
    }

    fn states(&self, py: Python<'_>) -> PyResult<&StateArrays> {
        self.states.get_or_try_init(py, || {
            let samples = &self.trajectory.samples;
            let n = samples.len();
            let t = Array1::from_iter(samples.iter().map(|smp| smp.t));
            let phase = Array1::from_iter(samples.iter().map(|smp| i64::from(smp.phase.number())));
            let theta = Array2::from_shape_fn((n, 7), |(i, j)| samples[i].y[j]);
            let omega = Array2::from_shape_fn((n, 7), |(i, j)| samples[i].y[7 + j]);
            Ok(StateArrays {
                t: convert::frozen(t.into_pyarray(py))?,
                phase: convert::frozen(phase.into_pyarray(py))?,
                theta: convert::frozen(theta.into_pyarray(py))?,
                omega: convert::frozen(omega.into_pyarray(py))?,
            })
        })
    }

    fn derived(&self, py: Python<'_>) -> PyResult<&DerivedArrays> {
        self.derived.get_or_try_init(py, || {
            let derived =
                py.detach(|| derive_all(&self.trajectory, &self.model, &self.schedule, self.s));
            let n = derived.len();
            let nan = f64::NAN;
            let get = |i: usize, f: &dyn Fn(&Derived) -> f64| derived[i].as_ref().map_or(nan, f);
            let alpha = Array2::from_shape_fn((n, 7), |(i, j)| get(i, &|d| d.qdd[j]));
            let moments = Array2::from_shape_fn((n, N_MOMENTS), |(i, j)| get(i, &|d| d.moments[j]));
            let grf = Array2::from_shape_fn((n, 4), |(i, j)| {
                get(i, &|d| {
                    let left = d.grf.left.unwrap_or_else(gait_core::math::Vec2::zeros);
                    [d.grf.right.x, d.grf.right.y, left.x, left.y][j]
                })
            });
            let hip_spring = Array2::from_shape_fn((n, 2), |(i, j)| get(i, &|d| d.hip_spring[j]));
            let energy = Array2::from_shape_fn((n, 4), |(i, j)| {
                get(i, &|d| {
                    let e = &d.energy;
                    [e.kinetic, e.gravitational, e.spring, e.total()][j]
                })
            });
            let points = PyDict::new(py);
            for p in Point::ALL {
                let xy = Array2::from_shape_fn((n, 2), |(i, j)| get(i, &|d| d.points.get(p)[j]));
                points.set_item(p.name(), convert::frozen(xy.into_pyarray(py))?)?;
            }
            Ok(DerivedArrays {
                alpha: convert::frozen(alpha.into_pyarray(py))?,
                moments: convert::frozen(moments.into_pyarray(py))?,
                grf: convert::frozen(grf.into_pyarray(py))?,
                hip_spring: convert::frozen(hip_spring.into_pyarray(py))?,
                energy: convert::frozen(energy.into_pyarray(py))?,
                points: points.unbind(),
            })
        })
    }
}

#[pymethods]
impl PySimResult {
    /// `completed`, `fell`, `diverged`, `time_limit` or `aborted`.
    #[getter]
    fn status(&self) -> &'static str {
        self.summary.status.name()
    }

    /// Why it fell or diverged (`""` otherwise).
    #[getter]
    fn reason(&self) -> &str {
        self.summary.status.reason()
    }

    /// Sample times (s), shape (n,).
    #[getter]
    fn t(&self, py: Python<'_>) -> PyResult<Py<PyArray1<f64>>> {
        guard(|| Ok(self.states(py)?.t.clone_ref(py)))
    }

    /// Phase number 1–4 of each sample, shape (n,), int64.
    #[getter]
    fn phase(&self, py: Python<'_>) -> PyResult<Py<PyArray1<i64>>> {
        guard(|| Ok(self.states(py)?.phase.clone_ref(py)))
    }

    /// θ (rad), shape (n, 7).
    #[getter]
    fn theta(&self, py: Python<'_>) -> PyResult<Py<PyArray2<f64>>> {
        guard(|| Ok(self.states(py)?.theta.clone_ref(py)))
    }

    /// θ̇ (rad/s), shape (n, 7).
    #[getter]
    fn omega(&self, py: Python<'_>) -> PyResult<Py<PyArray2<f64>>> {
        guard(|| Ok(self.states(py)?.omega.clone_ref(py)))
    }

    /// θ̈ (rad/s²), shape (n, 7).
    #[getter]
    fn alpha(&self, py: Python<'_>) -> PyResult<Py<PyArray2<f64>>> {
        guard(|| Ok(self.derived(py)?.alpha.clone_ref(py)))
    }

    /// Joint moments (N·m), shape (n, 6), `MOMENT_NAMES` order.
    #[getter]
    fn moments(&self, py: Python<'_>) -> PyResult<Py<PyArray2<f64>>> {
        guard(|| Ok(self.derived(py)?.moments.clone_ref(py)))
    }

    /// Floor reactions (N), shape (n, 4): right x, y, left x, y (left is 0 outside Phase 1).
    #[getter]
    fn grf(&self, py: Python<'_>) -> PyResult<Py<PyArray2<f64>>> {
        guard(|| Ok(self.derived(py)?.grf.clone_ref(py)))
    }

    /// Hip spring-damper force on the left hip (N), shape (n, 2); 0 outside Phase 1.
    #[getter]
    fn hip_spring(&self, py: Python<'_>) -> PyResult<Py<PyArray2<f64>>> {
        guard(|| Ok(self.derived(py)?.hip_spring.clone_ref(py)))
    }

    /// Energies (J), shape (n, 4): kinetic, gravitational, spring, total.
    #[getter]
    fn energy(&self, py: Python<'_>) -> PyResult<Py<PyArray2<f64>>> {
        guard(|| Ok(self.derived(py)?.energy.clone_ref(py)))
    }

    /// Named point positions (m): `POINT_NAMES` → shape (n, 2).
    #[getter]
    fn points(&self, py: Python<'_>) -> PyResult<Py<PyDict>> {
        guard(|| Ok(self.derived(py)?.points.clone_ref(py)))
    }

    /// Events in time order, each a dict `name, t, percent, phase_before, phase_after`
    /// (contact diagnostics such as `RIGHT_REACTION_NEGATIVE` included).
    #[getter]
    fn events<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        events_list(py, &self.summary)
    }

    /// `status, reason, step_time, step_length, peak_vertical_grf, final_phase,
    /// final_theta, final_omega, n_rhs, events`.
    #[getter]
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = &self.summary;
        let d = PyDict::new(py);
        d.set_item("status", s.status.name())?;
        d.set_item("reason", s.status.reason())?;
        d.set_item("step_time", s.step_time)?;
        d.set_item("step_length", s.step_length)?;
        d.set_item("peak_vertical_grf", s.peak_vertical_grf)?;
        d.set_item("final_phase", s.final_phase.number())?;
        d.set_item("final_theta", convert::array1(py, &s.final_theta))?;
        d.set_item("final_omega", convert::array1(py, &s.final_omega))?;
        d.set_item("n_rhs", s.n_rhs)?;
        d.set_item("events", events_list(py, s)?)?;
        Ok(d)
    }

    /// A plain-text event table (name, time, % of step, phases) and the status line.
    fn event_table(&self) -> String {
        self.summary.event_table()
    }

    /// Write one CSV row per sample; the header carries units (`t_s`, `theta1_rad`, …).
    fn to_csv(&self, py: Python<'_>, path: std::path::PathBuf) -> PyResult<()> {
        guard(|| {
            py.detach(|| {
                self.trajectory
                    .write_csv(&path, &self.model, &self.schedule, self.s)
            })
            .into_py_result(py)
        })
    }

    /// A `pandas.DataFrame` with the CSV's columns (needs the `pandas` extra).
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let pandas = py.import("pandas").map_err(|e| {
            PyImportError::new_err(format!(
                "Result.to_pandas needs pandas: pip install 'gaitdyn[pandas]' ({e})"
            ))
        })?;
        let header = Trajectory::csv_header();
        let mut names = header.iter();
        let columns = PyDict::new(py);
        let mut put = |values: Bound<'py, PyAny>| -> PyResult<()> {
            let name = names.next().map_or("?", String::as_str);
            columns.set_item(name, values)
        };
        let st = self.states(py)?;
        let dv = self.derived(py)?;
        put(st.t.bind(py).call_method0("copy")?)?;
        put(st.phase.bind(py).call_method0("copy")?)?;
        let column = |a: &Py<PyArray2<f64>>, j: usize| -> Bound<'py, PyAny> {
            a.bind(py)
                .readonly()
                .as_array()
                .column(j)
                .to_owned()
                .into_pyarray(py)
                .into_any()
        };
        for a in [&st.theta, &st.omega, &dv.alpha] {
            for j in 0..7 {
                put(column(a, j))?;
            }
        }
        for j in 0..MOMENT_NAMES.len() {
            put(column(&dv.moments, j))?;
        }
        let points = dv.points.bind(py);
        for p in Point::ALL {
            let xy = points
                .get_item(p.name())?
                .ok_or_else(|| PyImportError::new_err("missing point"))?;
            let xy = xy.cast_into::<PyArray2<f64>>()?.unbind();
            put(column(&xy, 0))?;
            put(column(&xy, 1))?;
        }
        for j in 0..4 {
            put(column(&dv.grf, j))?;
        }
        for j in 0..2 {
            put(column(&dv.hip_spring, j))?;
        }
        for j in 0..4 {
            put(column(&dv.energy, j))?;
        }
        pandas.getattr("DataFrame")?.call1((columns,))
    }

    fn __len__(&self) -> usize {
        self.trajectory.samples.len()
    }

    fn __repr__(&self) -> String {
        let reason = self.summary.status.reason();
        format!(
            "<gaitdyn.Result {}{}: {} samples, {} events, step time {:.4} s>",
            self.summary.status.name(),
            if reason.is_empty() {
                String::new()
            } else {
                format!(" ({reason})")
            },
            self.trajectory.samples.len(),
            self.summary.events.len(),
            self.summary.step_time
        )
    }
}

/// `(schedule, theta, omega, S)` of gait-core's synthetic four-transition step (tests).
#[pyfunction]
pub(crate) fn _synthetic_step(py: Python<'_>) -> PyResult<Bound<'_, PyTuple>> {
    let (_, schedule, init) = gait_core::simulate::fixtures::synthetic_step();
    debug_assert_eq!(init.phase, Phase::DoubleSupport);
    let schedule = Bound::new(py, PyMomentSchedule { inner: schedule })?;
    PyTuple::new(
        py,
        [
            schedule.into_any(),
            convert::array1(py, &init.theta).into_any(),
            convert::array1(py, &init.omega).into_any(),
            init.s.into_pyobject(py)?.into_any(),
        ],
    )
}
