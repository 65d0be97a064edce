//! `gaitdyn.OnyshkoWinter`: thin wrappers over [`gait_core::onyshko_winter::OnyshkoWinter`].
//!
//! Every method converts its arguments ([`crate::convert`]), calls gait-core once (twice for
//! `floor_reactions`, which needs θ̈ first) and converts the result; no physics lives here.

use gait_core::onyshko_winter::{self as ow, Point, MOMENT_NAMES};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{self, arg};
use crate::errors::{guard, IntoPyResult};
use crate::schedule::PyMomentSchedule;
use crate::simulate::{self as sim, IntegratorArgs, PySimResult};

/// Two 1-D arrays (θ̈ and a force).
type ArrayPair<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);

/// The 7-segment planar gait model of Onyshko & Winter (1980).
///
/// `params` maps Table A1 symbols (`B, C, A, m_f, I_f, alpha, beta, gamma, D, E, m_s, I_s,
/// F, G, m_t, I_t, H, m_h, I_h, S_k, f, g`) to values in SI units; missing keys keep
/// Table A1's values.
#[pyclass(name = "OnyshkoWinter", module = "gaitdyn", frozen)]
pub(crate) struct PyOnyshkoWinter {
    pub(crate) inner: ow::OnyshkoWinter,
}

#[pymethods]
impl PyOnyshkoWinter {
    #[new]
    #[pyo3(signature = (params = None))]
    fn new(py: Python<'_>, params: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        guard(|| {
            let params = convert::params(params)?;
            let inner = ow::OnyshkoWinter::new(params).into_py_result(py)?;
            Ok(Self { inner })
        })
    }

    /// Load parameters from a JSON or TOML file (Table A1 symbols as keys).
    #[staticmethod]
    fn from_file(py: Python<'_>, path: std::path::PathBuf) -> PyResult<Self> {
        guard(|| {
            let params = ow::Params::load(&path).into_py_result(py)?;
            let inner = ow::OnyshkoWinter::new(params).into_py_result(py)?;
            Ok(Self { inner })
        })
    }

    /// The parameters, a new `dict` keyed by Table A1 symbol.
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        guard(|| convert::params_dict(py, self.inner.params()))
    }

    /// Total body mass W (kg).
    #[getter]
    fn total_mass(&self) -> f64 {
        self.inner.params().total_mass()
    }

    /// θ̈ (shape (7,)) from `[a_ij] θ̈ = b`. Phase 3 ignores θ1 and returns θ̈1 = 0.
    #[pyo3(signature = (phase, theta, omega, moments, *, S = None))]
    #[allow(non_snake_case)]
    fn accelerations<'py>(
        &self,
        py: Python<'py>,
        phase: &Bound<'py, PyAny>,
        theta: &Bound<'py, PyAny>,
        omega: &Bound<'py, PyAny>,
        moments: &Bound<'py, PyAny>,
        S: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        guard(|| {
            let (_, _, _, qdd, _) = self.solve(py, phase, theta, omega, moments, S)?;
            Ok(convert::array1(py, qdd.as_slice()))
        })
    }

    /// Exact (holonomic) double support: θ̈ (shape (7,)) with the hip spring-damper replaced
    /// by the constraint "hips together", and the constraint force on the right hip (N,
    /// shape (2,)). The state must be consistent (see `make_consistent`).
    #[pyo3(signature = (theta, omega, moments, *, S))]
    #[allow(non_snake_case)]
    fn accelerations_exact_double_support<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
        omega: &Bound<'py, PyAny>,
        moments: &Bound<'py, PyAny>,
        S: &Bound<'py, PyAny>,
    ) -> PyResult<ArrayPair<'py>> {
        guard(|| {
            let q = convert::q(theta, "theta")?;
            let qd = convert::q(omega, "omega")?;
            let m = convert::moments(moments)?;
            let s = convert::s(py, ow::Phase::DoubleSupport, Some(S))?;
            let (qdd, force) = self
                .inner
                .accelerations_exact_double_support(&q, &qd, &m, s)
                .into_py_result(py)?;
            Ok((
                convert::array1(py, qdd.as_slice()),
                convert::array1(py, force.as_slice()),
            ))
        })
    }

    /// The mass matrix `[a_ij]`, shape (7, 7).
    fn mass_matrix<'py>(
        &self,
        py: Python<'py>,
        phase: &Bound<'py, PyAny>,
        theta: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        guard(|| {
            let phase = convert::phase(phase)?;
            let q = convert::q(theta, "theta")?;
            Ok(convert::matrix7(py, &self.inner.mass_matrix(phase, &q)))
        })
    }

    /// Total mechanical energy (J): kinetic + gravitational + hip spring.
    #[pyo3(signature = (phase, theta, omega, *, S = None))]
    #[allow(non_snake_case)]
    fn energy(
        &self,
        py: Python<'_>,
        phase: &Bound<'_, PyAny>,
        theta: &Bound<'_, PyAny>,
        omega: &Bound<'_, PyAny>,
        S: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<f64> {
        guard(|| Ok(self.energy_of(py, phase, theta, omega, S)?.total()))
    }

    /// Energy terms (J): `kinetic`, `gravitational`, `spring`, `total`.
    #[pyo3(signature = (phase, theta, omega, *, S = None))]
    #[allow(non_snake_case)]
    fn energy_terms<'py>(
        &self,
        py: Python<'py>,
        phase: &Bound<'py, PyAny>,
        theta: &Bound<'py, PyAny>,
        omega: &Bound<'py, PyAny>,
        S: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        guard(|| {
            let e = self.energy_of(py, phase, theta, omega, S)?;
            let dict = PyDict::new(py);
            dict.set_item("kinetic", e.kinetic)?;
            dict.set_item("gravitational", e.gravitational)?;
            dict.set_item("spring", e.spring)?;
            dict.set_item("total", e.total())?;
            Ok(dict)
        })
    }

    /// Named point positions (m), each of shape (2,), in the floor frame with its origin
    /// at the right heel's contact point.
    #[pyo3(signature = (phase, theta, *, S = None))]
    #[allow(non_snake_case)]
    fn points<'py>(
        &self,
        py: Python<'py>,
        phase: &Bound<'py, PyAny>,
        theta: &Bound<'py, PyAny>,
        S: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        guard(|| {
            let phase = convert::phase(phase)?;
            let q = convert::q(theta, "theta")?;
            let s = convert::s(py, phase, S)?;
            let dict = PyDict::new(py);
            for (name, position) in self.inner.points(phase, &q, s).named() {
                dict.set_item(name, convert::vec2(py, &position))?;
            }
            Ok(dict)
        })
    }

    /// Floor reactions (N) on the body: `"right"` (2,), `"left"` (2,) in Phase 1, else None.
    /// θ̈ comes from [`Self::accelerations`] with the same arguments.
    #[pyo3(signature = (phase, theta, omega, moments, *, S = None))]
    #[allow(non_snake_case)]
    fn floor_reactions<'py>(
        &self,
        py: Python<'py>,
        phase: &Bound<'py, PyAny>,
        theta: &Bound<'py, PyAny>,
        omega: &Bound<'py, PyAny>,
        moments: &Bound<'py, PyAny>,
        S: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        guard(|| {
            let (phase, q, qd, qdd, s) = self.solve(py, phase, theta, omega, moments, S)?;
            let reactions = self.inner.floor_reactions(phase, &q, &qd, &qdd, s);
            let dict = PyDict::new(py);
            dict.set_item("right", convert::vec2(py, &reactions.right))?;
            match reactions.left {
                Some(left) => dict.set_item("left", convert::vec2(py, &left))?,
                None => dict.set_item("left", py.None())?,
            }
            Ok(dict)
        })
    }

    /// Simulate one step from `(theta, omega)` in `phase` (S required in Phase 1) under
    /// `schedule`, until LHS, a fall, divergence or `t_max` (s). The GIL is released while
    /// it runs. `record_dt` (s) is the sampling grid; `None` records every integrator step.
    ///
    /// `max_events` (default 1000) bounds the events of one step (more is event chattering)
    /// and `wall_clock_budget` (s, default None) its run time; either ends the step with
    /// status `aborted` and the reason, not an exception.
    #[pyo3(signature = (
        schedule, theta, omega, *, S = None, phase = None, integrator = "dopri5".to_owned(),
        rtol = 1e-8, atol = 1e-10, h = 1e-4, t_max = 1.5, record_dt = Some(1e-3),
        impact = "momentum".to_owned(), max_events = 1000, wall_clock_budget = None
    ))]
    #[allow(clippy::too_many_arguments, non_snake_case)]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        schedule: &PyMomentSchedule,
        theta: &Bound<'py, PyAny>,
        omega: &Bound<'py, PyAny>,
        S: Option<&Bound<'py, PyAny>>,
        phase: Option<&Bound<'py, PyAny>>,
        #[pyo3(from_py_with = arg::integrator)] integrator: String,
        #[pyo3(from_py_with = arg::rtol)] rtol: f64,
        #[pyo3(from_py_with = arg::atol)] atol: f64,
        #[pyo3(from_py_with = arg::h)] h: f64,
        #[pyo3(from_py_with = arg::t_max)] t_max: f64,
        #[pyo3(from_py_with = arg::record_dt)] record_dt: Option<f64>,
        #[pyo3(from_py_with = arg::impact)] impact: String,
        #[pyo3(from_py_with = arg::max_events)] max_events: usize,
        #[pyo3(from_py_with = arg::wall_clock_budget)] wall_clock_budget: Option<f64>,
    ) -> PyResult<PySimResult> {
        guard(|| {
            let one = 1_i64.into_pyobject(py)?.into_any();
            let args = IntegratorArgs {
                name: &integrator,
                rtol,
                atol,
                h,
            };
            let limits = sim::Limits {
                max_events,
                wall_clock_budget,
            };
            sim::run(
                py,
                &self.inner,
                schedule,
                theta,
                omega,
                S,
                phase.unwrap_or(&one),
                &args,
                t_max,
                record_dt,
                &impact,
                limits,
            )
        })
    }

    /// Simulate a `gaitdyn.Scenario`'s step (start state, schedule, options) with this body
    /// instead of the scenario's parameters; keywords replace options as in
    /// `Scenario.simulate` (see `scenario_py.rs`).
    #[pyo3(signature = (scenario, **options))]
    fn simulate_scenario(
        &self,
        py: Python<'_>,
        scenario: &crate::scenario_py::PyScenario,
        options: Option<&Bound<'_, pyo3::types::PyDict>>,
    ) -> PyResult<PySimResult> {
        crate::scenario_py::simulate_with_model(py, &self.inner, scenario, options)
    }

    /// Make `(theta, omega)` consistent with double support (both feet on the floor, equal
    /// hip velocities) by the smallest change: `(theta, omega, S, report)`.
    fn make_consistent<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
        omega: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, pyo3::types::PyTuple>> {
        guard(|| sim::consistent(py, &self.inner, theta, omega))
    }

    fn __repr__(&self) -> String {
        let p = self.inner.params();
        let defaults = ow::Params::default();
        let changed: Vec<String> = p
            .entries()
            .iter()
            .zip(defaults.entries().iter())
            .filter(|((_, v), (_, d))| v.to_bits() != d.to_bits())
            .map(|((name, v), _)| format!("'{name}': {v:?}"))
            .collect();
        if changed.is_empty() {
            "OnyshkoWinter()".to_owned()
        } else {
            format!("OnyshkoWinter({{{}}})", changed.join(", "))
        }
    }
}

/// Phase, θ, θ̇, θ̈ and S of one evaluation.
type Solved = (ow::Phase, ow::Q, ow::Q, ow::Q, f64);

impl PyOnyshkoWinter {
    /// Convert the arguments and solve for θ̈: shared by `accelerations` and
    /// `floor_reactions`.
    #[allow(non_snake_case)]
    fn solve(
        &self,
        py: Python<'_>,
        phase: &Bound<'_, PyAny>,
        theta: &Bound<'_, PyAny>,
        omega: &Bound<'_, PyAny>,
        moments: &Bound<'_, PyAny>,
        S: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Solved> {
        let phase = convert::phase(phase)?;
        let q = convert::q(theta, "theta")?;
        let qd = convert::q(omega, "omega")?;
        let m = convert::moments(moments)?;
        let s = convert::s(py, phase, S)?;
        let qdd = self
            .inner
            .accelerations(phase, &q, &qd, &m, s)
            .into_py_result(py)?;
        Ok((phase, q, qd, qdd, s))
    }

    /// Shared by `energy` and `energy_terms`.
    #[allow(non_snake_case)]
    fn energy_of(
        &self,
        py: Python<'_>,
        phase: &Bound<'_, PyAny>,
        theta: &Bound<'_, PyAny>,
        omega: &Bound<'_, PyAny>,
        S: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<ow::Energy> {
        let phase = convert::phase(phase)?;
        let q = convert::q(theta, "theta")?;
        let qd = convert::q(omega, "omega")?;
        let s = convert::s(py, phase, S)?;
        Ok(self.inner.energy(phase, &q, &qd, s))
    }
}

/// Joint-moment names in `moments` order.
pub(crate) const MOMENTS: [&str; 6] = MOMENT_NAMES;

/// Named points, in the order `points()` returns them.
pub(crate) fn point_names() -> Vec<&'static str> {
    Point::ALL.iter().map(|p| p.name()).collect()
}
