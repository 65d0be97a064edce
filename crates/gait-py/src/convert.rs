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
pub(crate) fn type_name(obj: &Bound<'_, PyAny>) -> String {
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

/// A read-only numpy array (results cache their arrays; copy before changing them).
pub(crate) fn frozen<T>(array: Bound<'_, T>) -> PyResult<Py<T>> {
    array
        .as_any()
        .getattr("flags")?
        .setattr("writeable", false)?;
    Ok(array.unbind())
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

/// A keyword argument that must be a real number (not a bool), as `f64`; a wrong type is a
/// `TypeError` whose message starts with the argument's name (`"rtol: expected a real
/// number, got str"`; pyo3's own message omits it).
pub(crate) fn real_arg(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<f64> {
    if obj.is_instance_of::<PyBool>() {
        return Err(type_error(name, "expected a real number, got bool"));
    }
    obj.extract::<f64>().map_err(|_| {
        type_error(
            name,
            format!("expected a real number, got {}", type_name(obj)),
        )
    })
}

/// As [`real_arg`], `None` allowed.
pub(crate) fn opt_real_arg(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Option<f64>> {
    if obj.is_none() {
        Ok(None)
    } else {
        real_arg(obj, name).map(Some).map_err(|_| {
            type_error(
                name,
                format!("expected a real number or None, got {}", type_name(obj)),
            )
        })
    }
}

/// A keyword argument that must be a `str`.
pub(crate) fn str_arg(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<String> {
    obj.cast::<PyString>()
        .map_err(|_| type_error(name, format!("expected a str, got {}", type_name(obj))))?
        .to_cow()
        .map(std::borrow::Cow::into_owned)
}

/// A keyword argument that must be a non-negative int (not a bool).
pub(crate) fn count_arg(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<usize> {
    if obj.is_instance_of::<PyBool>() {
        return Err(type_error(name, "expected an int ≥ 0, got bool"));
    }
    if let Some(n) = obj.extract::<i64>().ok().filter(|n| *n < 0) {
        return Err(value_error(obj.py(), name, format!("must be ≥ 0, got {n}")));
    }
    obj.extract::<usize>()
        .map_err(|_| type_error(name, format!("expected an int ≥ 0, got {}", type_name(obj))))
}

/// As [`count_arg`], `None` allowed.
pub(crate) fn opt_count_arg(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Option<usize>> {
    if obj.is_none() {
        Ok(None)
    } else {
        count_arg(obj, name).map(Some)
    }
}

/// `TypeError("name: reason")`.
pub(crate) fn type_error(name: &str, reason: impl std::fmt::Display) -> PyErr {
    pyo3::exceptions::PyTypeError::new_err(format!("{name}: {reason}"))
}

/// A list of str, or a clear `TypeError` naming `name` (a bare str is refused, with a hint,
/// rather than pyo3's "Can't extract `str` to `Vec`").
pub(crate) fn str_list_arg(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<String>> {
    if obj.is_instance_of::<PyString>() {
        return Err(type_error(
            name,
            format!(
                "expected a list of str, got str (wrap a single one in a list: [{}])",
                obj.repr()
                    .map_or_else(|_| "...".to_owned(), |r| r.to_string())
            ),
        ));
    }
    let items: Vec<Bound<'_, PyAny>> = obj.extract().map_err(|_| {
        type_error(
            name,
            format!("expected a list of str, got {}", type_name(obj)),
        )
    })?;
    items
        .iter()
        .enumerate()
        .map(|(i, item)| str_arg(item, &format!("{name}[{i}]")))
        .collect()
}

/// `from_py_with` converters that name their argument in the error: `arg::rtol(obj)` is
/// `real_arg(obj, "rtol")`.
pub(crate) mod arg {
    use pyo3::prelude::*;

    macro_rules! named {
        ($conv:ident -> $ty:ty: $($name:ident),* $(,)?) => {
            $(
                pub(crate) fn $name(obj: &Bound<'_, PyAny>) -> PyResult<$ty> {
                    super::$conv(obj, stringify!($name))
                }
            )*
        };
    }

    named!(real_arg -> f64: rtol, atol, h, t_max, t, phase_start, gravity);
    named!(opt_real_arg -> Option<f64>: record_dt, step_time, wall_clock_budget);
    named!(str_arg -> String: integrator, impact, interpolation);
    named!(count_arg -> usize: max_events);
    named!(opt_count_arg -> Option<usize>: threads);
}
