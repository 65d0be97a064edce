//! `gaitdyn.sweep`: many independent steps, in parallel on a local rayon pool.
//!
//! 1. Under the GIL, every input is parsed and copied into owned Rust values. Shared inputs
//!    (start state, options, schedule) that are bad raise at once; a bad per-variant input
//!    (a malformed perturbation string, a bad parameter) becomes that row's `error`.
//! 2. Without the GIL, the variants run on a pool of `threads` threads, in chunks. Each
//!    variant is independent and deterministic, so the results do not depend on the thread
//!    count. A panic inside one variant is caught and becomes that row's error.
//! 3. After each chunk the GIL is taken back to call `progress(done, total)` and to check for
//!    signals: Ctrl-C stops the sweep after the running chunk and returns every row
//!    finished so far; the rows not run have status `interrupted` (the `KeyboardInterrupt`
//!    is consumed so that nothing computed is lost). An exception raised by `progress`
//!    stops the sweep and propagates.
//! 4. The rows become one dict of numpy columns, in input order.

use std::panic::{catch_unwind, AssertUnwindSafe};

use gait_core::onyshko_winter as ow;
use gait_core::schedule::{MomentSchedule, Perturbation};
use gait_core::simulate::{simulate, EventKind, InitialState, Recording, SimOptions};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyList, PyMapping, PyString};
use rayon::prelude::*;

use crate::convert::arg;
use crate::errors::{value_error, GaitError};
use crate::model::PyOnyshkoWinter;
use crate::schedule::PyMomentSchedule;
use crate::simulate::{initial_state, options, IntegratorArgs, Limits};

/// Variants per chunk: at least this many, or 16 per thread.
const CHUNK: usize = 64;

/// One variant's own inputs, or why they are bad.
type Variant = Result<(Vec<Perturbation>, Vec<(String, f64)>), String>;

/// One row of the result table.
struct Row {
    status: String,
    reason: String,
    /// LTO, RFF, RHO, LHS times (s), NaN if absent.
    events: [f64; 4],
    step_time: f64,
    step_length: f64,
    peak_vertical_grf: f64,
    final_theta: [f64; 7],
    error: String,
}

impl Row {
    fn error(message: String) -> Self {
        Self {
            status: "error".to_owned(),
            reason: String::new(),
            events: [f64::NAN; 4],
            step_time: f64::NAN,
            step_length: f64::NAN,
            peak_vertical_grf: f64::NAN,
            final_theta: [f64::NAN; 7],
            error: message,
        }
    }
}

/// Everything shared by the variants (owned, no Python objects).
struct Shared {
    model: ow::OnyshkoWinter,
    schedule: MomentSchedule,
    init: InitialState,
    options: SimOptions,
}

const TRANSITIONS: [EventKind; 4] = [
    EventKind::LeftToeOff,
    EventKind::RightFootFlat,
    EventKind::RightHeelOff,
    EventKind::LeftHeelStrike,
];

/// Simulate one variant (no GIL). Errors and panics become the row's `error`.
fn run_one(shared: &Shared, variant: &Variant) -> Row {
    let (perturbations, overrides) = match variant {
        Ok(v) => v,
        Err(message) => return Row::error(message.clone()),
    };
    let attempt = catch_unwind(AssertUnwindSafe(|| -> Result<Row, String> {
        let own_model;
        let model = if overrides.is_empty() {
            &shared.model
        } else {
            let mut params = shared.model.params().clone();
            for (name, value) in overrides {
                params
                    .set(name, *value)
                    .map_err(|e| format!("params: {e}"))?;
            }
            own_model = ow::OnyshkoWinter::new(params).map_err(|e| format!("params: {e}"))?;
            &own_model
        };
        let own_schedule;
        let schedule = if perturbations.is_empty() {
            &shared.schedule
        } else {
            own_schedule = shared
                .schedule
                .clone()
                .perturbed(perturbations.clone())
                .map_err(|e| format!("perturbations: {e}"))?;
            &own_schedule
        };
        let result =
            simulate(model, schedule, &shared.init, &shared.options).map_err(|e| e.to_string())?;
        let s = result.summary;
        Ok(Row {
            status: s.status.name().to_owned(),
            reason: s.status.reason().to_owned(),
            events: TRANSITIONS.map(|k| s.event_time(k).unwrap_or(f64::NAN)),
            step_time: s.step_time,
            step_length: s.step_length,
            peak_vertical_grf: s.peak_vertical_grf,
            final_theta: s.final_theta,
            error: String::new(),
        })
    }));
    match attempt {
        Ok(Ok(row)) => row,
        Ok(Err(message)) => Row::error(message),
        Err(payload) => {
            let detail = payload
                .downcast_ref::<&str>()
                .map(|s| (*s).to_owned())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic payload".to_owned());
            Row::error(format!("internal error (Rust panic): {detail}"))
        }
    }
}

/// `type(obj).__name__`, for messages.
fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map_or_else(|_| "?".to_owned(), |n| n.to_string())
}

/// Variant `i`'s perturbation strings, parsed.
fn parse_perturbations(i: usize, obj: &Bound<'_, PyAny>) -> Result<Vec<Perturbation>, String> {
    if obj.is_instance_of::<PyString>() {
        return Err(format!(
            "perturbations[{i}]: expected a list of str, got str (wrap it in a list)"
        ));
    }
    let specs: Vec<String> = obj.extract().map_err(|_| {
        format!(
            "perturbations[{i}]: expected a list of str, got {}",
            type_name(obj)
        )
    })?;
    specs
        .iter()
        .enumerate()
        .map(|(j, spec)| {
            spec.parse::<Perturbation>()
                .map_err(|e| format!("perturbations[{i}][{j}]: {e}"))
        })
        .collect()
}

/// Variant `i`'s parameter overrides, as `(symbol, value)` (checked when the variant runs).
fn parse_overrides(i: usize, obj: Option<&Bound<'_, PyAny>>) -> Result<Vec<(String, f64)>, String> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(Vec::new());
    };
    let mapping = obj.cast::<PyMapping>().map_err(|_| {
        format!(
            "params[{i}]: expected a dict of Table A1 symbols to numbers, got {}",
            type_name(obj)
        )
    })?;
    let items = mapping.items().map_err(|e| format!("params[{i}]: {e}"))?;
    let mut out = Vec::new();
    for item in items.iter() {
        let (key, value): (String, Bound<'_, PyAny>) = item
            .extract()
            .map_err(|_| format!("params[{i}]: keys must be str"))?;
        if value.is_instance_of::<pyo3::types::PyBool>() {
            return Err(format!(
                "params[{i}]: `{key}`: expected a real number, got bool"
            ));
        }
        let v: f64 = value.extract().map_err(|_| {
            format!(
                "params[{i}]: `{key}`: expected a real number, got {}",
                type_name(&value)
            )
        })?;
        out.push((key, v));
    }
    Ok(out)
}

/// `numpy.array(list, dtype=object)`.
static NP_ARRAY: PyOnceLock<Py<PyAny>> = PyOnceLock::new();

fn object_column<'py>(py: Python<'py>, values: Vec<&str>) -> PyResult<Bound<'py, PyAny>> {
    let array = NP_ARRAY.import(py, "numpy", "array")?;
    let kwargs = PyDict::new(py);
    kwargs.set_item("dtype", py.get_type::<PyAny>())?;
    array.call((PyList::new(py, values)?,), Some(&kwargs))
}

/// Run one step per variant, in parallel; see the module docs. `max_events` and
/// `wall_clock_budget` (s, per variant) end a variant with status `aborted` and its reason.
#[pyfunction]
#[pyo3(signature = (
    model, schedule, theta, omega, *, S = None, perturbations, params = None, phase = None,
    threads = None, integrator = "dopri5".to_owned(), rtol = 1e-6, atol = 1e-9, h = 1e-4,
    t_max = 1.5, impact = "momentum".to_owned(), max_events = 1000, wall_clock_budget = None,
    progress = None
))]
#[allow(clippy::too_many_arguments, non_snake_case)]
pub(crate) fn sweep<'py>(
    py: Python<'py>,
    model: &PyOnyshkoWinter,
    schedule: &PyMomentSchedule,
    theta: &Bound<'py, PyAny>,
    omega: &Bound<'py, PyAny>,
    S: Option<&Bound<'py, PyAny>>,
    perturbations: &Bound<'py, PyAny>,
    params: Option<&Bound<'py, PyAny>>,
    phase: Option<&Bound<'py, PyAny>>,
    #[pyo3(from_py_with = arg::threads)] threads: Option<usize>,
    #[pyo3(from_py_with = arg::integrator)] integrator: String,
    #[pyo3(from_py_with = arg::rtol)] rtol: f64,
    #[pyo3(from_py_with = arg::atol)] atol: f64,
    #[pyo3(from_py_with = arg::h)] h: f64,
    #[pyo3(from_py_with = arg::t_max)] t_max: f64,
    #[pyo3(from_py_with = arg::impact)] impact: String,
    #[pyo3(from_py_with = arg::max_events)] max_events: usize,
    #[pyo3(from_py_with = arg::wall_clock_budget)] wall_clock_budget: Option<f64>,
    progress: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    // 1. Shared inputs: bad ones raise.
    let one = 1_i64.into_pyobject(py)?.into_any();
    let init = initial_state(py, phase.unwrap_or(&one), theta, omega, S)?;
    let args = IntegratorArgs {
        name: &integrator,
        rtol,
        atol,
        h,
    };
    let limits = Limits {
        max_events,
        wall_clock_budget,
    };
    let mut options = options(py, &args, t_max, Recording::None, &impact, limits)?;
    options.track_peak_grf = true;
    let shared = Shared {
        model: model.inner.clone(),
        schedule: schedule.inner.clone(),
        init,
        options,
    };
    if perturbations.is_instance_of::<PyString>() {
        return Err(value_error(
            py,
            "perturbations",
            "expected a list of lists of str (one list per variant), got str",
        ));
    }
    let per_variant: Vec<Bound<'py, PyAny>> = perturbations.extract().map_err(|_| {
        value_error(
            py,
            "perturbations",
            format!(
                "expected a list of lists of str (one list per variant), got {}",
                type_name(perturbations)
            ),
        )
    })?;
    let total = per_variant.len();
    let overrides: Option<Vec<Bound<'py, PyAny>>> = match params.filter(|p| !p.is_none()) {
        None => None,
        Some(p) => {
            let list: Vec<Bound<'py, PyAny>> = p.extract().map_err(|_| {
                value_error(
                    py,
                    "params",
                    format!(
                        "expected a list of dicts (one per variant) or None, got {}",
                        type_name(p)
                    ),
                )
            })?;
            if list.len() != total {
                return Err(value_error(
                    py,
                    "params",
                    format!("{} entries but {total} perturbation lists", list.len()),
                ));
            }
            Some(list)
        }
    };
    let variants: Vec<Variant> = per_variant
        .iter()
        .enumerate()
        .map(|(i, obj)| {
            let perts = parse_perturbations(i, obj)?;
            let over = parse_overrides(i, overrides.as_ref().map(|o| &o[i]))?;
            Ok((perts, over))
        })
        .collect();

    // 2–3. The pool, in chunks, with progress and signal checks in between.
    let threads = match threads {
        Some(0) => {
            return Err(value_error(
                py,
                "threads",
                "must be ≥ 1, or None for all cores",
            ))
        }
        Some(n) => n,
        None => std::thread::available_parallelism().map_or(1, std::num::NonZero::get),
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| GaitError::new_err(format!("cannot start {threads} threads: {e}")))?;
    let chunk = CHUNK.max(16 * threads);
    let mut rows: Vec<Row> = Vec::with_capacity(total);
    for batch in variants.chunks(chunk) {
        let done: Vec<Row> =
            py.detach(|| pool.install(|| batch.par_iter().map(|v| run_one(&shared, v)).collect()));
        rows.extend(done);
        if let Some(callback) = progress {
            callback.call1((rows.len(), total))?;
        }
        if py.check_signals().is_err() {
            break;
        }
    }
    while rows.len() < total {
        let mut row = Row::error("not run: the sweep was interrupted (Ctrl-C)".to_owned());
        row.status = "interrupted".to_owned();
        rows.push(row);
    }

    // 4. Columns.
    let out = PyDict::new(py);
    out.set_item(
        "status",
        object_column(py, rows.iter().map(|r| r.status.as_str()).collect())?,
    )?;
    out.set_item(
        "reason",
        object_column(py, rows.iter().map(|r| r.reason.as_str()).collect())?,
    )?;
    for (k, name) in ["t_LTO", "t_RFF", "t_RHO", "t_LHS"].iter().enumerate() {
        let col: Vec<f64> = rows.iter().map(|r| r.events[k]).collect();
        out.set_item(*name, PyArray1::from_vec(py, col))?;
    }
    let float = |f: fn(&Row) -> f64| PyArray1::from_vec(py, rows.iter().map(f).collect());
    out.set_item("step_time", float(|r| r.step_time))?;
    out.set_item("step_length", float(|r| r.step_length))?;
    out.set_item("peak_vertical_grf", float(|r| r.peak_vertical_grf))?;
    let final_theta = Array2::from_shape_fn((rows.len(), 7), |(i, j)| rows[i].final_theta[j]);
    out.set_item("final_theta", final_theta.into_pyarray(py))?;
    out.set_item(
        "error",
        object_column(py, rows.iter().map(|r| r.error.as_str()).collect())?,
    )?;
    Ok(out)
}
