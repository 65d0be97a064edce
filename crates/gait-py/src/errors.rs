//! Python exception types and the conversion from [`gait_core::GaitError`].
//!
//! ```text
//! Exception
//! └── gaitdyn.GaitError                      every error raised by gaitdyn
//!     ├── gaitdyn.GaitValueError (+ ValueError)  InvalidParameter, InvalidArgument, Parse
//!     ├── gaitdyn.GaitOSError    (+ OSError)     Io
//!     └── gaitdyn.SimulationError               SingularMassMatrix, other numerical failures
//! ```
//!
//! The orphan rule forbids `impl From<GaitError> for PyErr` here, so [`to_py_err`] and the
//! [`IntoPyResult`] extension trait do the mapping (as tokenizers' `ToPyResult` does).
//! A Rust panic never reaches Python as pyo3's `PanicException` (a `BaseException`):
//! [`guard`] catches it and raises `gaitdyn.GaitError` instead.

use std::panic::{catch_unwind, AssertUnwindSafe};

use gait_core::GaitError as CoreError;
use pyo3::exceptions::{PyException, PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyTuple, PyType};

pyo3::create_exception!(
    gaitdyn,
    GaitError,
    PyException,
    "Base class of every error raised by gaitdyn."
);
pyo3::create_exception!(
    gaitdyn,
    SimulationError,
    GaitError,
    "A numerical failure, e.g. a mass matrix that is not positive definite."
);

static GAIT_VALUE_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();
static GAIT_OS_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();

/// `class name(GaitError, builtin): __doc__ = doc`, in module `gaitdyn`. `create_exception!`
/// takes one base only, so the two-base classes are built with `type(...)`.
fn two_base_type<'py>(
    py: Python<'py>,
    name: &str,
    builtin: Bound<'py, PyType>,
    doc: &str,
) -> PyResult<Py<PyType>> {
    let bases = PyTuple::new(py, [py.get_type::<GaitError>(), builtin])?;
    let namespace = PyDict::new(py);
    namespace.set_item("__module__", "gaitdyn")?;
    namespace.set_item("__doc__", doc)?;
    let ty = py
        .get_type::<PyType>()
        .call1((name, bases, namespace))?
        .cast_into::<PyType>()?;
    Ok(ty.unbind())
}

/// `gaitdyn.GaitValueError(GaitError, ValueError)`.
pub(crate) fn gait_value_error(py: Python<'_>) -> PyResult<&Bound<'_, PyType>> {
    GAIT_VALUE_ERROR
        .get_or_try_init(py, || {
            two_base_type(
                py,
                "GaitValueError",
                py.get_type::<PyValueError>(),
                "A bad parameter, argument or input file (also a ValueError).",
            )
        })
        .map(|ty| ty.bind(py))
}

/// `gaitdyn.GaitOSError(GaitError, OSError)`.
pub(crate) fn gait_os_error(py: Python<'_>) -> PyResult<&Bound<'_, PyType>> {
    GAIT_OS_ERROR
        .get_or_try_init(py, || {
            two_base_type(
                py,
                "GaitOSError",
                py.get_type::<PyOSError>(),
                "An operating-system error while reading or writing a file (also an OSError).",
            )
        })
        .map(|ty| ty.bind(py))
}

/// An error of a lazily created class; falls back to the class-creation error itself.
fn raise(ty: PyResult<&Bound<'_, PyType>>, message: String) -> PyErr {
    match ty {
        Ok(ty) => PyErr::from_type(ty.clone(), message),
        Err(e) => e,
    }
}

/// `gaitdyn.GaitValueError` whose message starts with the argument's name:
/// `"theta: expected shape (7,), got (6,)"`.
pub(crate) fn value_error(py: Python<'_>, name: &str, reason: impl std::fmt::Display) -> PyErr {
    raise(gait_value_error(py), format!("{name}: {reason}"))
}

/// Map a gait-core error to its Python exception.
pub(crate) fn to_py_err(py: Python<'_>, err: CoreError) -> PyErr {
    match err {
        CoreError::InvalidArgument { name, reason } => value_error(py, &name, reason),
        e @ (CoreError::InvalidParameter { .. } | CoreError::Parse { .. }) => {
            raise(gait_value_error(py), e.to_string())
        }
        CoreError::Io { path, source } => {
            // OSError(errno, strerror, filename) fills `.errno` and `.filename` too.
            let message = format!("{path}: {source}");
            match (gait_os_error(py), source.raw_os_error()) {
                (Ok(ty), Some(errno)) => {
                    // std appends " (os error N)"; OSError prints "[Errno N]" itself.
                    let text = source.to_string();
                    let strerror = text
                        .strip_suffix(&format!(" (os error {errno})"))
                        .unwrap_or(&text)
                        .to_owned();
                    PyErr::from_type(ty.clone(), (errno, strerror, path))
                }
                (ty, _) => raise(ty, message),
            }
        }
        e @ (CoreError::SingularMassMatrix { .. } | CoreError::Aborted { .. }) => {
            SimulationError::new_err(e.to_string())
        }
    }
}

/// `Result<T, GaitError>` → `PyResult<T>`.
pub(crate) trait IntoPyResult<T> {
    /// Convert the error with [`to_py_err`].
    fn into_py_result(self, py: Python<'_>) -> PyResult<T>;
}

impl<T> IntoPyResult<T> for gait_core::Result<T> {
    fn into_py_result(self, py: Python<'_>) -> PyResult<T> {
        self.map_err(|e| to_py_err(py, e))
    }
}

/// Run one entry point; a Rust panic inside becomes `gaitdyn.GaitError` rather than pyo3's
/// `PanicException`.
pub(crate) fn guard<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(result) => result,
        Err(payload) => {
            let detail = payload
                .downcast_ref::<&str>()
                .map(|s| (*s).to_owned())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic payload".to_owned());
            Err(GaitError::new_err(format!(
                "internal error in gaitdyn (Rust panic): {detail}; please report it"
            )))
        }
    }
}
