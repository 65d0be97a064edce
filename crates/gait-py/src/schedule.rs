//! `gaitdyn.MomentSchedule`: thin wrappers over [`gait_core::schedule::MomentSchedule`].
//!
//! | Python | Rust |
//! |---|---|
//! | `MomentSchedule.constant(moments)` | `MomentSchedule::Constant { moments }` |
//! | `.from_csv(path, *, interpolation, step_time)` | `MomentTable::from_csv_path` → `Table` |
//! | `.from_arrays(t, moments, *, interpolation, percent, step_time)` | `MomentTable::new` → `Table` |
//! | `.from_json(text)` / `.to_json()` | serde_json (deserialization validates) |
//! | `.perturbed(["left_ankle:phase1:+20%", …])` | `Perturbation::parse`, `MomentSchedule::perturbed` |
//! | `.at(t, phase, phase_start)` | `MomentSchedule::at` |

use gait_core::onyshko_winter::N_MOMENTS;
use gait_core::schedule::{Interpolation, MomentSchedule, MomentTable, Perturbation, TimeBase};
use numpy::{PyArray1, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::convert::{self, arg};
use crate::errors::{guard, value_error, IntoPyResult};

/// Joint moments `M_ra, M_rk, M_rh, M_lh, M_lk, M_la` (N·m) as a function of time (s) and
/// walking phase. Immutable: `perturbed` returns a new schedule.
#[pyclass(name = "MomentSchedule", module = "gaitdyn", frozen)]
#[derive(Clone)]
pub(crate) struct PyMomentSchedule {
    pub(crate) inner: MomentSchedule,
}

/// `"linear"` or `"cubic"` (also `"cubic_spline"`, `"spline"`).
fn interpolation(py: Python<'_>, name: &str) -> PyResult<Interpolation> {
    match name {
        "linear" => Ok(Interpolation::Linear),
        "cubic" | "cubic_spline" | "spline" => Ok(Interpolation::CubicSpline),
        other => Err(value_error(
            py,
            "interpolation",
            format!("expected \"linear\" or \"cubic\", got {other:?}"),
        )),
    }
}

/// Parse each string with the CLI grammar; the error names the list index.
pub(crate) fn perturbations(py: Python<'_>, specs: &[String]) -> PyResult<Vec<Perturbation>> {
    specs
        .iter()
        .enumerate()
        .map(|(i, spec)| {
            spec.parse::<Perturbation>()
                .map_err(|e| value_error(py, &format!("perturbations[{i}]"), e))
        })
        .collect()
}

/// A float64 array of shape `(n, 6)` as rows.
fn moment_rows(obj: &Bound<'_, PyAny>) -> PyResult<Vec<[f64; N_MOMENTS]>> {
    let py = obj.py();
    let array = convert::float_array(obj, "moments", "an (n, 6) array of real numbers")?;
    let shape = array.shape().to_vec();
    if shape.len() != 2 || shape[1] != N_MOMENTS {
        return Err(value_error(
            py,
            "moments",
            format!(
                "expected shape (n, {N_MOMENTS}), got {}",
                convert::shape_str(&shape)
            ),
        ));
    }
    let view = array.readonly();
    let view = view.as_array();
    Ok(view
        .rows()
        .into_iter()
        .map(|row| std::array::from_fn(|j| row[j]))
        .collect())
}

/// A float64 array of shape `(n,)`.
fn times(obj: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    let array: Bound<'_, PyArrayDyn<f64>> =
        convert::float_array(obj, "t", "an (n,) array of real numbers")?;
    if array.ndim() != 1 {
        return Err(value_error(
            obj.py(),
            "t",
            format!(
                "expected shape (n,), got {}",
                convert::shape_str(array.shape())
            ),
        ));
    }
    Ok(array.readonly().as_array().iter().copied().collect())
}

#[pymethods]
impl PyMomentSchedule {
    /// The same six moments (N·m) at all times.
    #[staticmethod]
    fn constant(moments: &Bound<'_, PyAny>) -> PyResult<Self> {
        guard(|| {
            let m = convert::moments(moments)?;
            let mut values = [0.0; N_MOMENTS];
            values.copy_from_slice(m.as_slice());
            Ok(Self {
                inner: MomentSchedule::Constant { moments: values },
            })
        })
    }

    /// A table read from CSV (columns `t` or `percent`, then `M_ra … M_la`; see the docs).
    /// `step_time` (s) is required for a `percent` column.
    #[staticmethod]
    #[pyo3(signature = (path, *, interpolation = "cubic".to_owned(), step_time = None))]
    fn from_csv(
        py: Python<'_>,
        path: std::path::PathBuf,
        #[pyo3(from_py_with = arg::interpolation)] interpolation: String,
        #[pyo3(from_py_with = arg::step_time)] step_time: Option<f64>,
    ) -> PyResult<Self> {
        guard(|| {
            let interp = self::interpolation(py, &interpolation)?;
            let table = MomentTable::from_csv_path(&path, interp, step_time).into_py_result(py)?;
            Ok(Self {
                inner: MomentSchedule::Table(table),
            })
        })
    }

    /// A table from knots `t` (n,) — seconds, or percent of a step of `step_time` s when
    /// `percent=True` — and `moments` (n, 6) in N·m.
    #[staticmethod]
    #[pyo3(signature = (
        t, moments, *, interpolation = "cubic".to_owned(), percent = false, step_time = None
    ))]
    fn from_arrays(
        py: Python<'_>,
        t: &Bound<'_, PyAny>,
        moments: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = arg::interpolation)] interpolation: String,
        percent: bool,
        #[pyo3(from_py_with = arg::step_time)] step_time: Option<f64>,
    ) -> PyResult<Self> {
        guard(|| {
            let interp = self::interpolation(py, &interpolation)?;
            let time_base = match (percent, step_time) {
                (false, _) => TimeBase::Seconds,
                (true, Some(step_time)) => TimeBase::Percent { step_time },
                (true, None) => {
                    return Err(value_error(
                        py,
                        "step_time",
                        "required with percent=True: the nominal step duration (s)",
                    ))
                }
            };
            let table = MomentTable::new(time_base, interp, times(t)?, moment_rows(moments)?)
                .into_py_result(py)?;
            Ok(Self {
                inner: MomentSchedule::Table(table),
            })
        })
    }

    /// A schedule from its JSON form (a `kind`-tagged tree); validated.
    #[staticmethod]
    fn from_json(py: Python<'_>, text: &str) -> PyResult<Self> {
        guard(|| {
            let inner: MomentSchedule = serde_json::from_str(text)
                .map_err(|e| value_error(py, "from_json", format!("invalid schedule: {e}")))?;
            Ok(Self { inner })
        })
    }

    /// The JSON form (pretty-printed), readable by `from_json` and the CLI.
    fn to_json(&self, py: Python<'_>) -> PyResult<String> {
        guard(|| {
            serde_json::to_string_pretty(&self.inner)
                .map_err(|e| value_error(py, "to_json", e.to_string()))
        })
    }

    /// A new schedule with `perturbations` (CLI grammar, e.g. `"left_ankle:phase1:+20%"`)
    /// applied in order.
    fn perturbed(&self, py: Python<'_>, perturbations: &Bound<'_, PyAny>) -> PyResult<Self> {
        guard(|| {
            let perturbations = convert::str_list_arg(perturbations, "perturbations")?;
            let list = self::perturbations(py, &perturbations)?;
            let inner = self.inner.clone().perturbed(list).into_py_result(py)?;
            Ok(Self { inner })
        })
    }

    /// The six moments (N·m), shape (6,), at time `t` (s) in `phase` (1–4), which began at
    /// `phase_start` (s).
    #[pyo3(signature = (t, phase, phase_start = 0.0))]
    fn at<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg::t)] t: f64,
        phase: &Bound<'py, PyAny>,
        #[pyo3(from_py_with = arg::phase_start)] phase_start: f64,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        guard(|| {
            let phase = convert::phase(phase)?;
            Ok(convert::array1(
                py,
                self.inner.at(t, phase, phase_start).as_slice(),
            ))
        })
    }

    /// The schedule's `kind`: constant, fourier, table, per_phase or perturbed.
    #[getter]
    fn kind(&self) -> &'static str {
        match self.inner {
            MomentSchedule::Constant { .. } => "constant",
            MomentSchedule::Fourier { .. } => "fourier",
            MomentSchedule::Table(_) => "table",
            MomentSchedule::PerPhase { .. } => "per_phase",
            MomentSchedule::Perturbed { .. } => "perturbed",
        }
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<Self>()
            .is_ok_and(|o| o.get().inner == self.inner)
    }

    fn __repr__(&self) -> String {
        match &self.inner {
            MomentSchedule::Constant { moments } => {
                format!("MomentSchedule.constant({moments:?})")
            }
            MomentSchedule::Table(t) => format!(
                "<MomentSchedule table: {} rows, {:?}>",
                t.len(),
                t.interpolation()
            ),
            MomentSchedule::Perturbed { perturbations, .. } => format!(
                "<MomentSchedule perturbed: {} perturbation(s)>",
                perturbations.len()
            ),
            _ => format!("<MomentSchedule {}>", self.kind()),
        }
    }
}
