//! Python values ⇄ gait-core types, with the checks that name the argument at fault.
//!
//! | Python | Rust | check |
//! |---|---|---|
//! | `phase: int` 1–4 | [`Phase`] | an int (not bool), 1–4 |
//! | `theta`, `omega`: array-like (7,) | [`Q`] | shape, float64 coercion, finite |
//! | `moments`: array-like (6,) | [`Moments`] | shape, float64 coercion, finite |
//! | `S: float \| None` | `f64` | required in Phase 1, finite |
//! | `params: Mapping[str, float] \| None` | [`Params`] | known Table A1 symbols; missing keys keep Table A1 |

use gait_core::math::{Vec2, Vector};
use gait_core::onyshko_winter::{Matrix7, Moments, Params, Phase, Q};
use gait_core::GaitError as CoreError;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyBool, PyDict, PyMapping, PyString};

use crate::errors::{to_py_err, value_error};

/// `type(obj).__name__`, for messages.
fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map_or_else(|_| "?".to_owned(), |n| n.to_string())
}

/// A shape as Python prints it: `(7,)`, `(2, 3)`, `()`.
pub(crate) fn shape_str(shape: &[usize]) -> String {
    if let [n] = shape {
        format!("({n},)")
    } else {
        let dims: Vec<String> = shape.iter().map(ToString::to_string).collect();
        format!("({})", dims.join(", "))
    }
}

/// The walking phase, an int 1–4.
pub(crate) fn phase(obj: &Bound<'_, PyAny>) -> PyResult<Phase> {
    let py = obj.py();
    if obj.is_instance_of::<PyBool>() {
        return Err(value_error(py, "phase", "expected an int 1–4, got bool"));
    }
    let n: i64 = obj.extract().map_err(|_| {
        value_error(
            py,
            "phase",
            format!("expected an int 1–4, got {}", type_name(obj)),
        )
    })?;
    Phase::from_number(n).map_err(|e| to_py_err(py, e))
}

/// `numpy.asarray`, looked up once.
static ASARRAY: PyOnceLock<Py<PyAny>> = PyOnceLock::new();

/// A length-`N` float vector from any array-like: coerced to float64, shape `(N,)`, finite.
pub(crate) fn vector<const N: usize>(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vector<N>> {
    let py = obj.py();
    if obj.is_none() {
        // numpy.asarray(None, float) is a 0-d NaN; say what is wrong instead.
        return Err(value_error(
            py,
            name,
            format!("expected an array of {N} real numbers, got NoneType"),
        ));
    }
    let array = float_array(obj, name, &format!("an array of {N} real numbers"))?;
    if array.shape() != [N] {
        return Err(value_error(
            py,
            name,
            format!("expected shape ({N},), got {}", shape_str(array.shape())),
        ));
    }
    let view = array.readonly();
    let mut out = Vector::<N>::zeros();
    for (i, (slot, &value)) in out.iter_mut().zip(view.as_array().iter()).enumerate() {
        if !value.is_finite() {
            return Err(value_error(
                py,
                name,
                format!("must be finite, got {value} at index {i}"),
            ));
        }
        *slot = value;
    }
    Ok(out)
}

/// `numpy.asarray(obj, "float64")` as a float64 array of any shape; the error names `name`.
/// `expected` reads "an array of 7 real numbers" and the like.
pub(crate) fn float_array<'py>(
    obj: &Bound<'py, PyAny>,
    name: &str,
    expected: &str,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let py = obj.py();
    let asarray = ASARRAY.import(py, "numpy", "asarray")?;
    let coerced = asarray.call1((obj, "float64")).map_err(|e| {
        value_error(
            py,
            name,
            format!("expected {expected}, got {}: {e}", type_name(obj)),
        )
    })?;
    coerced
        .cast_into::<PyArrayDyn<f64>>()
        .map_err(|e| value_error(py, name, format!("expected a float64 array: {e}")))
}

/// θ, θ̇ or θ̈: shape (7,).
pub(crate) fn q(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Q> {
    vector::<7>(obj, name)
}

/// Joint moments `M_ra, M_rk, M_rh, M_lh, M_lk, M_la`: shape (6,).
pub(crate) fn moments(obj: &Bound<'_, PyAny>) -> PyResult<Moments> {
    vector::<6>(obj, "moments")
}

/// A finite real number (not a bool).
fn real(obj: &Bound<'_, PyAny>) -> Result<f64, String> {
    if obj.is_instance_of::<PyBool>() {
        return Err("expected a real number, got bool".to_owned());
    }
    let value: f64 = obj
        .extract()
        .map_err(|_| format!("expected a real number, got {}", type_name(obj)))?;
    if value.is_finite() {
        Ok(value)
    } else {
        Err(format!("must be finite, got {value}"))
    }
}

/// `S` (m): required in Phase 1, where the left toe sits at (−S, 0); checked but unused in
/// the other phases (0 is passed on).
pub(crate) fn s(py: Python<'_>, phase: Phase, obj: Option<&Bound<'_, PyAny>>) -> PyResult<f64> {
    match obj {
        None if phase == Phase::DoubleSupport => Err(value_error(
            py,
            "S",
            "required in Phase 1 (double support): the distance (m) from the left toe \
             back to the right heel; pass S=...",
        )),
        None => Ok(0.0),
        Some(obj) => {
            let value = real(obj).map_err(|reason| value_error(py, "S", reason))?;
            Ok(if phase == Phase::DoubleSupport {
                value
            } else {
                0.0
            })
        }
    }
}

/// Table A1 with the entries of `obj` (a mapping of symbol → number) replaced, validated
/// by gait-core.
pub(crate) fn params(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Params> {
    let mut params = Params::default();
    let Some(obj) = obj else {
        return Ok(params);
    };
    let py = obj.py();
    let mapping = obj.cast::<PyMapping>().map_err(|_| {
        pyo3::exceptions::PyTypeError::new_err(format!(
            "params: expected a dict of Table A1 symbols to numbers, got {}",
            type_name(obj)
        ))
    })?;
    for item in mapping.items()?.iter() {
        let (key, value): (Bound<'_, PyAny>, Bound<'_, PyAny>) = item.extract()?;
        let key = key.cast_into::<PyString>().map_err(|e| {
            value_error(
                py,
                "params",
                format!(
                    "keys must be str, got {}",
                    type_name(e.into_inner().as_any())
                ),
            )
        })?;
        let key = key.to_cow()?;
        let key = key.as_ref();
        let value = real(&value)
            .map_err(|reason| to_py_err(py, CoreError::invalid_parameter(key, reason)))?;
        params.set(key, value).map_err(|e| to_py_err(py, e))?;
    }
    Ok(params)
}

/// A new `dict` of the parameters by Table A1 symbol.
pub(crate) fn params_dict<'py>(py: Python<'py>, params: &Params) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    for (name, value) in params.entries() {
        dict.set_item(name, value)?;
    }
    Ok(dict)
}

/// A 1-D float64 array.
pub(crate) fn array1<'py>(py: Python<'py>, values: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, values)
}

/// A point or force `(x, y)` as an array of shape (2,).
pub(crate) fn vec2<'py>(py: Python<'py>, v: &Vec2) -> Bound<'py, PyArray1<f64>> {
    array1(py, v.as_slice())
}

/// A 7 × 7 matrix as a C-ordered (7, 7) array.
pub(crate) fn matrix7<'py>(py: Python<'py>, m: &Matrix7) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((7, 7), |(i, j)| m[(i, j)]).into_pyarray(py)
}
