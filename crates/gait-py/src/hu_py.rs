//! `gaitdyn.HuLinAbelAllaire`, `gaitdyn.HuResult` and `gaitdyn.leg_inverse_dynamics`: thin
//! wrappers over [`gait_core::hu`] (the nine-segment walker of Hu, Lin, Abel & Allaire, and
//! Winter's bottom-up leg inverse dynamics).
//!
//! | Python | Rust |
//! |---|---|
//! | `HuLinAbelAllaire(height=, mass=)` / `(body=dict or JSON)` | [`BodyParams::from_anthropometry`] / [`BodyParams::from_json_str`], [`RawModel::new`] |
//! | `case` (str, `HuLinAbelAllaire.CASES`) | [`ContactCase`] |
//! | `toe_friction=`, `heel_friction=` (None, float, `{"mu", "v0"}`, `{"velocities", "ratios"}`) | [`ConstantFriction`], [`TanhFriction`], [`TableFriction`] |
//! | `.accelerations(...)`, `.forward_dynamics(...)` | [`RawModel::forward_dynamics`] |
//! | `.inverse_dynamics(...)` | [`RawModel::inverse_dynamics`] |
//! | `.inverse_dynamics_csv(path, ...)`, `.inverse_dynamics_csv_text(text, ...)` | [`KinematicsTable::from_csv_path`] / [`KinematicsTable::from_csv_str`], [`RawModel::inverse_from_kinematics`] with a [`HeelLoad`] |
//! | `.inverse_forward_divergence(...)` | [`inverse_forward_divergence`] with a [`ReferenceMotion`] |
//! | `.energy(...)`, `.landmarks(...)` | [`RawModel::energy`], [`RawModel::landmark_position`] |
//! | `.simulate(...)` → `HuResult` | [`hu::simulate::simulate`] with [`TorqueTable`] or a callable |
//! | `leg_inverse_dynamics(...)` | [`LegParams::inverse`] per frame |
//!
//! The state is θ (8,) rad, θ̇ (8,) rad/s and the stance toe tip's x_t (m), ẋ_t (m/s); the
//! moments τ (8,) N·m are `τ_0, τ_21, …, τ_87` (see [`gait_core::hu::raw`] for the signs).

use gait_core::hu::kinematics_csv::{HeelLoad, InverseFrame, KinematicsTable};
use gait_core::hu::simulate::{
    simulate as hu_simulate, Coulomb, EndReason, HuTrajectory, SimOptions as HuOptions, Transition,
};
use gait_core::hu::torque_table::TorqueTable;
use gait_core::hu::validation::{inverse_forward_divergence, ReferenceMotion};
use gait_core::hu::{
    Angles, Anthropometry, BodyParams, ConstantFriction, ContactCase, ContactFriction, FootSplit,
    FrictionLaw, HeelContact, HuState, Landmark, LegFrame, LegParams, RawModel, SegmentMotion,
    TableFriction, TanhFriction, ToeContact, Torques,
};
use gait_core::integrate::Dopri5Options;
use gait_core::math::{Real, Vec2};
use gait_core::GaitError as CoreError;
use numpy::ndarray::{Array1, Array2};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyList, PyMapping, PyString, PyTuple};

use crate::convert::{self, real_arg, type_error, type_name};
use crate::errors::{guard, value_error, IntoPyResult};

/// Case names in [`ContactCase::ALL`] order.
const CASE_NAMES: [&str; 6] = [
    "single_support_toe_fixed",
    "single_support_toe_sliding",
    "double_support_fixed",
    "double_support_sliding",
    "toe_sliding_heel_fixed",
    "toe_fixed_heel_sliding",
];

/// Moment names in τ order (Hu et al.: τ_ji acts on segment i, −τ_ji on j).
const TORQUE_NAMES: [&str; 8] = [
    "tau_0", "tau_21", "tau_32", "tau_43", "tau_54", "tau_65", "tau_76", "tau_87",
];

/// Force components in F order (F_ji: on segment i from j).
const FORCE_NAMES: [&str; 18] = [
    "F_g1x", "F_g1y", "F_21x", "F_21y", "F_32x", "F_32y", "F_43x", "F_43y", "F_54x", "F_54y",
    "F_65x", "F_65y", "F_76x", "F_76y", "F_87x", "F_87y", "F_g8x", "F_g8y",
];

/// Landmark names in [`Landmark::ALL`] order.
const LANDMARK_NAMES: [&str; 10] = [
    "toe_tip",
    "stance_mtp",
    "stance_ankle",
    "stance_knee",
    "hip",
    "shoulder",
    "swing_knee",
    "swing_ankle",
    "swing_mtp",
    "swing_heel",
];

fn case_name(case: ContactCase) -> &'static str {
    let i = ContactCase::ALL
        .iter()
        .position(|c| *c == case)
        .unwrap_or_default();
    CASE_NAMES[i]
}

fn transition_name(kind: Transition) -> &'static str {
    match kind {
        Transition::HeelStrike => "heel_strike",
        Transition::HeelOff => "heel_off",
        Transition::ToeOff => "toe_off",
        Transition::ToeSlip => "toe_slip",
        Transition::ToeStick => "toe_stick",
        Transition::HeelSlip => "heel_slip",
        Transition::HeelStick => "heel_stick",
    }
}

/// The contact case from its name.
fn contact_case(obj: &Bound<'_, PyAny>) -> PyResult<ContactCase> {
    let py = obj.py();
    let expected = CASE_NAMES.join(", ");
    let Ok(name) = obj.cast::<PyString>() else {
        return Err(value_error(
            py,
            "case",
            format!("expected a str, one of {expected}; got {}", type_name(obj)),
        ));
    };
    let name = name.to_cow()?;
    CASE_NAMES
        .iter()
        .position(|n| *n == name.as_ref())
        .map(|i| ContactCase::ALL[i])
        .ok_or_else(|| {
            value_error(
                py,
                "case",
                format!("unknown contact case {name:?}; expected one of {expected}"),
            )
        })
}

/// A finite real keyword value, or a `GaitValueError` / `TypeError` naming it.
fn finite(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<f64> {
    let v = real_arg(obj, name)?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(value_error(
            obj.py(),
            name,
            format!("must be finite, got {v}"),
        ))
    }
}

/// A positive finite keyword value, `default` when left out.
fn positive(obj: Option<&Bound<'_, PyAny>>, name: &str, default: f64) -> PyResult<f64> {
    let Some(obj) = obj else { return Ok(default) };
    let v = finite(obj, name)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(value_error(obj.py(), name, format!("must be > 0, got {v}")))
    }
}

/// An owned friction law of one contact.
#[derive(Clone, Debug)]
enum Friction {
    Constant(ConstantFriction),
    Tanh(TanhFriction),
    Table(TableFriction),
}

impl Friction {
    fn law(&self) -> &dyn FrictionLaw {
        match self {
            Self::Constant(f) => f,
            Self::Tanh(f) => f,
            Self::Table(f) => f,
        }
    }
}

/// `None` (frictionless, k = 0), a number (constant ratio k = F_x / F_y, Hu et al. eq. (1)),
/// `{"mu": μ, "v0": v0}` (k = −μ tanh(ẋ / v0)) or `{"velocities": [...], "ratios": [...]}`
/// (a table, linear).
fn friction(obj: Option<&Bound<'_, PyAny>>, name: &str) -> PyResult<Friction> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(Friction::Constant(ConstantFriction { k: 0.0 }));
    };
    let py = obj.py();
    let expected = "None, a number (constant ratio k), {\"mu\": ..., \"v0\": ...} or \
                    {\"velocities\": [...], \"ratios\": [...]}";
    if let Ok(mapping) = obj.cast::<PyMapping>() {
        let get = |key: &str| -> PyResult<Option<Bound<'_, PyAny>>> {
            if mapping.contains(key)? {
                Ok(Some(mapping.get_item(key)?))
            } else {
                Ok(None)
            }
        };
        let n_keys = mapping.len()?;
        if let (Some(mu), Some(v0), 2) = (get("mu")?, get("v0")?, n_keys) {
            let mu = finite(&mu, &format!("{name}.mu"))?;
            let v0 = finite(&v0, &format!("{name}.v0"))?;
            return TanhFriction::new(mu, v0)
                .map(Friction::Tanh)
                .map_err(|e| value_error(py, name, e));
        }
        if let (Some(v), Some(r), 2) = (get("velocities")?, get("ratios")?, n_keys) {
            let velocities = float_list(&v, &format!("{name}.velocities"))?;
            let ratios = float_list(&r, &format!("{name}.ratios"))?;
            return TableFriction::new(velocities, ratios)
                .map(Friction::Table)
                .map_err(|e| value_error(py, name, e));
        }
        return Err(value_error(
            py,
            name,
            format!("expected {expected}; got a dict with other keys"),
        ));
    }
    let k = real_arg(obj, name).map_err(|_| {
        value_error(
            py,
            name,
            format!("expected {expected}; got {}", type_name(obj)),
        )
    })?;
    if !k.is_finite() {
        return Err(value_error(py, name, format!("must be finite, got {k}")));
    }
    Ok(Friction::Constant(ConstantFriction { k }))
}

/// A 1-D float array as a `Vec`.
fn float_list(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<f64>> {
    let array = convert::float_array(obj, name, "a 1-D array of real numbers")?;
    if array.ndim() != 1 {
        return Err(value_error(
            obj.py(),
            name,
            format!(
                "expected a 1-D array, got shape {}",
                convert::shape_str(array.shape())
            ),
        ));
    }
    Ok(array.readonly().as_array().iter().copied().collect())
}

/// A 2-D float array of shape (n, `cols`) as rows, finite.
fn rows<const C: usize>(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<[f64; C]>> {
    let py = obj.py();
    let array = convert::float_array(obj, name, &format!("an (n, {C}) array of real numbers"))?;
    let shape = array.shape().to_vec();
    if shape.len() != 2 || shape[1] != C {
        return Err(value_error(
            py,
            name,
            format!(
                "expected shape (n, {C}), got {}",
                convert::shape_str(&shape)
            ),
        ));
    }
    let view = array.readonly();
    let view = view.as_array();
    let mut out = Vec::with_capacity(shape[0]);
    for (i, row) in view.rows().into_iter().enumerate() {
        let r: [f64; C] = std::array::from_fn(|j| row[j]);
        if let Some(j) = r.iter().position(|v| !v.is_finite()) {
            return Err(value_error(
                py,
                name,
                format!("must be finite, got {} at [{i}, {j}]", r[j]),
            ));
        }
        out.push(r);
    }
    Ok(out)
}

/// θ, θ̇ or θ̈ of the nine-segment model: shape (8,), finite.
fn angles(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Angles> {
    convert::vector::<8>(obj, name)
}

fn array<'py>(py: Python<'py>, values: &[f64]) -> Bound<'py, PyArray1<f64>> {
    convert::array1(py, values)
}

/// The nine-segment planar walker of Hu, Lin, Abel & Allaire ("Human gait modeling: dealing
/// with holonomic constraints"): eight segments with equations of motion (stance toe,
/// hindfoot, shank, thigh, HAT, swing thigh, shank and foot), the holonomic contacts at the
/// stance toe tip and the swing heel eliminated for each contact case.
///
/// Build it from body height (m) and mass (kg), with Winter's segment tables
/// (`HuLinAbelAllaire(height=1.8, mass=75.0)`), or from explicit segment parameters
/// (`body=` a dict or JSON text of the form of `.body`). Keyword-only; SI units.
#[pyclass(name = "HuLinAbelAllaire", module = "gaitdyn", frozen)]
pub(crate) struct PyHu {
    model: RawModel,
}

/// Keyword options of the state: x_t (m) and ẋ_t (m/s) of the stance toe tip.
struct ToeState {
    x_t: f64,
    x_t_dot: f64,
}

fn toe_state(
    x_t: Option<&Bound<'_, PyAny>>,
    x_t_dot: Option<&Bound<'_, PyAny>>,
) -> PyResult<ToeState> {
    Ok(ToeState {
        x_t: x_t.map_or(Ok(0.0), |o| finite(o, "x_t"))?,
        x_t_dot: x_t_dot.map_or(Ok(0.0), |o| finite(o, "x_t_dot"))?,
    })
}

/// Python's `json` module, for dict ⇄ JSON text of the body parameters.
static JSON: PyOnceLock<Py<PyModule>> = PyOnceLock::new();

fn json(py: Python<'_>) -> PyResult<&Bound<'_, PyModule>> {
    JSON.get_or_try_init(py, || Ok(py.import("json")?.unbind()))
        .map(|m| m.bind(py))
}

#[pymethods]
impl PyHu {
    /// `HuLinAbelAllaire(*, height, mass)`: Winter's Table 4.1 masses, CGs and radii of
    /// gyration, Fig. 4.1 segment lengths (height in m, mass in kg), with the foot split
    /// `toe_length_fraction` (default 0.25 of the foot length), `toe_mass_fraction` (0.10 of
    /// the foot mass) and `ankle_from_heel_fraction` (0.25). Or `HuLinAbelAllaire(*, body)`
    /// with `body` a dict or JSON text `{"segments": [8 × {"mass", "inertia", "length",
    /// "cg_from_distal", "cg_normal"}], "swing_heel": {"along", "normal"}}` (kg, kg·m², m).
    /// `gravity` (m/s², default 9.81) acts along −y.
    #[new]
    #[pyo3(signature = (
        *, height = None, mass = None, body = None, gravity = None, toe_length_fraction = None,
        toe_mass_fraction = None, ankle_from_heel_fraction = None
    ))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        height: Option<&Bound<'_, PyAny>>,
        mass: Option<&Bound<'_, PyAny>>,
        body: Option<&Bound<'_, PyAny>>,
        gravity: Option<&Bound<'_, PyAny>>,
        toe_length_fraction: Option<&Bound<'_, PyAny>>,
        toe_mass_fraction: Option<&Bound<'_, PyAny>>,
        ankle_from_heel_fraction: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        guard(|| {
            let gravity = gravity.map_or(Ok(9.81), |g| real_arg(g, "gravity"))?;
            let anthro_given = height.is_some()
                || mass.is_some()
                || toe_length_fraction.is_some()
                || toe_mass_fraction.is_some()
                || ankle_from_heel_fraction.is_some();
            let params = match (body, anthro_given) {
                (Some(_), true) => {
                    return Err(value_error(
                        py,
                        "body",
                        "give either body= or height= and mass= (with the foot fractions), \
                         not both",
                    ))
                }
                (Some(body), false) => body_params(body)?,
                (None, _) => {
                    let (Some(height), Some(mass)) = (height, mass) else {
                        let missing = if height.is_none() { "height" } else { "mass" };
                        return Err(value_error(
                            py,
                            missing,
                            "required: HuLinAbelAllaire(height=..., mass=...) with the body \
                             height in m and mass in kg, or HuLinAbelAllaire(body=...)",
                        ));
                    };
                    let defaults = FootSplit::default();
                    let mut anthro =
                        Anthropometry::new(real_arg(height, "height")?, real_arg(mass, "mass")?);
                    anthro.foot_split = FootSplit {
                        toe_length_fraction: toe_length_fraction
                            .map_or(Ok(defaults.toe_length_fraction), |o| {
                                real_arg(o, "toe_length_fraction")
                            })?,
                        toe_mass_fraction: toe_mass_fraction
                            .map_or(Ok(defaults.toe_mass_fraction), |o| {
                                real_arg(o, "toe_mass_fraction")
                            })?,
                    };
                    if let Some(o) = ankle_from_heel_fraction {
                        anthro.ankle_from_heel_fraction = real_arg(o, "ankle_from_heel_fraction")?;
                    }
                    BodyParams::from_anthropometry(&anthro).into_py_result(py)?
                }
            };
            let model = RawModel::new(&params, gravity).into_py_result(py)?;
            Ok(Self { model })
        })
    }

    /// Contact-case names, the `case` argument: single support with the toe fixed (Hu et
    /// al. eq. (24)) or sliding; double support with both contacts fixed (eq. (29)), both
    /// sliding (eq. (36)), toe sliding / heel fixed, toe fixed / heel sliding.
    #[classattr]
    #[allow(non_snake_case)]
    fn CASES(py: Python<'_>) -> PyResult<Py<PyTuple>> {
        Ok(PyTuple::new(py, CASE_NAMES)?.unbind())
    }

    /// Segment names in θ order.
    #[classattr]
    #[allow(non_snake_case)]
    fn SEGMENTS(py: Python<'_>) -> PyResult<Py<PyTuple>> {
        Ok(PyTuple::new(py, gait_core::hu::body::SEGMENT_NAMES)?.unbind())
    }

    /// Moment names in τ order: `tau_0` (ground on the toe), `tau_21` … `tau_87` (τ_ji on
    /// segment i, −τ_ji on segment j; `tau_32` is the stance ankle moment on the hindfoot).
    #[classattr]
    #[allow(non_snake_case)]
    fn TORQUES(py: Python<'_>) -> PyResult<Py<PyTuple>> {
        Ok(PyTuple::new(py, TORQUE_NAMES)?.unbind())
    }

    /// Force-component names in F order (F_ji on segment i from segment j; F_g1 ground on the
    /// stance toe, F_g8 ground on the swing heel).
    #[classattr]
    #[allow(non_snake_case)]
    fn FORCES(py: Python<'_>) -> PyResult<Py<PyTuple>> {
        Ok(PyTuple::new(py, FORCE_NAMES)?.unbind())
    }

    /// Landmark names, the keys of `landmarks()`.
    #[classattr]
    #[allow(non_snake_case)]
    fn LANDMARKS(py: Python<'_>) -> PyResult<Py<PyTuple>> {
        Ok(PyTuple::new(py, LANDMARK_NAMES)?.unbind())
    }

    /// The body parameters, a new dict (`segments`: 8 dicts in θ order, `swing_heel`).
    #[getter]
    fn body<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            let text = self.model.body().to_json_string().into_py_result(py)?;
            json(py)?.call_method1("loads", (text,))
        })
    }

    /// The body parameters as JSON text (accepted by `body=`).
    fn to_json(&self, py: Python<'_>) -> PyResult<String> {
        guard(|| self.model.body().to_json_string().into_py_result(py))
    }

    /// Total body mass (kg).
    #[getter]
    fn total_mass(&self) -> f64 {
        self.model.body().total_mass()
    }

    /// Gravity (m/s², along −y).
    #[getter]
    fn gravity(&self) -> f64 {
        self.model.gravity()
    }

    /// θ̈ (rad/s², shape (8,)) of contact case `case` at θ (8,) rad, θ̇ (8,) rad/s under the
    /// moments τ (8,) N·m. `x_t` (m) and `x_t_dot` (m/s) are the stance toe tip's position
    /// and velocity (ẋ_t is set to 0 where the toe is fixed); `toe_friction`,
    /// `heel_friction` the sliding-friction laws (see `forward_dynamics`).
    #[pyo3(signature = (
        case, theta, omega, tau, *, x_t = None, x_t_dot = None, toe_friction = None,
        heel_friction = None
    ))]
    #[allow(clippy::too_many_arguments)]
    fn accelerations<'py>(
        &self,
        py: Python<'py>,
        case: &Bound<'py, PyAny>,
        theta: &Bound<'py, PyAny>,
        omega: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
        x_t: Option<&Bound<'py, PyAny>>,
        x_t_dot: Option<&Bound<'py, PyAny>>,
        toe_friction: Option<&Bound<'py, PyAny>>,
        heel_friction: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        guard(|| {
            let sol = self.forward(
                py,
                case,
                theta,
                omega,
                tau,
                x_t,
                x_t_dot,
                toe_friction,
                heel_friction,
            )?;
            Ok(array(py, sol.theta_ddot.as_slice()))
        })
    }

    /// Forward dynamics of one contact case (Hu et al. eq. (22) and the case's elimination):
    /// a dict with `theta_ddot` (8,) rad/s², `x_t_ddot` (m/s², 0 where the toe is fixed),
    /// `forces` (18,) N in `FORCES` order, `toe_force` (2,) and `heel_force` (2,) N (ground
    /// on the stance toe and on the swing heel), `heel_velocity` (2,) m/s,
    /// `heel_acceleration` (2,) m/s², `cg_accelerations` (16,) m/s².
    ///
    /// Friction (used only where a contact slides): `None` frictionless, a number k (F_x =
    /// k F_y, the sign is yours), `{"mu": μ, "v0": v0}` for k = −μ tanh(ẋ / v0), or
    /// `{"velocities": [...], "ratios": [...]}` for a table k(ẋ) (m/s → F_x / F_y).
    #[pyo3(signature = (
        case, theta, omega, tau, *, x_t = None, x_t_dot = None, toe_friction = None,
        heel_friction = None
    ))]
    #[allow(clippy::too_many_arguments)]
    fn forward_dynamics<'py>(
        &self,
        py: Python<'py>,
        case: &Bound<'py, PyAny>,
        theta: &Bound<'py, PyAny>,
        omega: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
        x_t: Option<&Bound<'py, PyAny>>,
        x_t_dot: Option<&Bound<'py, PyAny>>,
        toe_friction: Option<&Bound<'py, PyAny>>,
        heel_friction: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        guard(|| {
            let sol = self.forward(
                py,
                case,
                theta,
                omega,
                tau,
                x_t,
                x_t_dot,
                toe_friction,
                heel_friction,
            )?;
            let d = PyDict::new(py);
            d.set_item("theta_ddot", array(py, sol.theta_ddot.as_slice()))?;
            d.set_item("x_t_ddot", sol.x_t_ddot)?;
            d.set_item("forces", array(py, sol.forces.as_slice()))?;
            d.set_item("toe_force", array(py, sol.toe_force().as_slice()))?;
            d.set_item("heel_force", array(py, sol.heel_force().as_slice()))?;
            d.set_item("heel_velocity", array(py, sol.heel_velocity.as_slice()))?;
            d.set_item(
                "heel_acceleration",
                array(py, sol.heel_acceleration.as_slice()),
            )?;
            d.set_item(
                "cg_accelerations",
                array(py, sol.cg_accelerations.as_slice()),
            )?;
            Ok(d)
        })
    }

    /// Inverse dynamics (Hu et al. Sect. V, eqs. (4), (5), (22)): the moments and forces
    /// that produce θ̈ = `alpha` (8,) rad/s² at θ (8,) rad, θ̇ (8,) rad/s in contact case
    /// `case`. A dict with `tau` (8,) N·m in `TORQUES` order, `forces` (18,) N, `toe_force`
    /// and `heel_force` (2,) N.
    ///
    /// Measured kinematics: give `theta`, `omega`, `alpha` as (n, 8) arrays (and `x_t`,
    /// `x_t_dot`, `x_t_ddot` as (n,), `heel_force` as (n, 2), or single values for all
    /// frames); the results are then (n, 8), (n, 18) and (n, 2).
    ///
    /// `x_t_ddot` (m/s²) is the toe's acceleration where it slides (it must be 0 or left out
    /// where the toe is fixed). In double support 8 moments drive fewer degrees of freedom,
    /// so the ground force on the swing heel `heel_force` (2,) N — measured, or from
    /// `forward_dynamics` — is required; in single support it must be left out. The
    /// kinematics must satisfy the case's constraints (not checked).
    #[pyo3(signature = (
        case, theta, omega, alpha, *, x_t = None, x_t_dot = None, x_t_ddot = None,
        heel_force = None
    ))]
    #[allow(clippy::too_many_arguments)]
    fn inverse_dynamics<'py>(
        &self,
        py: Python<'py>,
        case: &Bound<'py, PyAny>,
        theta: &Bound<'py, PyAny>,
        omega: &Bound<'py, PyAny>,
        alpha: &Bound<'py, PyAny>,
        x_t: Option<&Bound<'py, PyAny>>,
        x_t_dot: Option<&Bound<'py, PyAny>>,
        x_t_ddot: Option<&Bound<'py, PyAny>>,
        heel_force: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        guard(|| {
            let case = contact_case(case)?;
            let mut inputs = Frames::default();
            let theta = inputs.add::<8>(theta, "theta")?;
            let omega = inputs.add::<8>(omega, "omega")?;
            let alpha = inputs.add::<8>(alpha, "alpha")?;
            let x_t = inputs.add_or::<1>(x_t, "x_t", [0.0])?;
            let x_t_dot = inputs.add_or::<1>(x_t_dot, "x_t_dot", [0.0])?;
            let x_t_ddot = inputs.add_or::<1>(x_t_ddot, "x_t_ddot", [0.0])?;
            if case.toe() == ToeContact::Fixed {
                if let Some(v) = x_t_ddot.iter().map(|r| r[0]).find(|v| *v != 0.0) {
                    return Err(value_error(
                        py,
                        "x_t_ddot",
                        format!(
                            "must be 0 (or left out) with the toe fixed in case {:?}, got {v}",
                            case_name(case)
                        ),
                    ));
                }
            }
            let heel = match (heel_force.filter(|o| !o.is_none()), case.heel()) {
                (None, HeelContact::Free) => vec![[0.0, 0.0]],
                (Some(_), HeelContact::Free) => {
                    return Err(value_error(
                        py,
                        "heel_force",
                        format!(
                            "must be left out in single support (case {:?}): the swing heel \
                             is off the floor",
                            case_name(case)
                        ),
                    ))
                }
                (None, _) => {
                    return Err(value_error(
                        py,
                        "heel_force",
                        format!(
                            "required in double support (case {:?}): the ground force on the \
                             swing heel (N, shape (2,) or (n, 2)), e.g. from a force plate or \
                             forward_dynamics()[\"heel_force\"]",
                            case_name(case)
                        ),
                    ))
                }
                (Some(o), _) => inputs.add::<2>(o, "heel_force")?,
            };
            let n = inputs.n();
            let pick = |rows: &[[f64; 8]], i: usize| {
                Angles::from_column_slice(&rows[if rows.len() == 1 { 0 } else { i }])
            };
            let one = |rows: &[[f64; 1]], i: usize| rows[if rows.len() == 1 { 0 } else { i }][0];
            let solutions: Vec<_> = (0..n)
                .map(|i| {
                    let state = HuState {
                        theta: pick(&theta, i),
                        theta_dot: pick(&omega, i),
                        x_t: one(&x_t, i),
                        x_t_dot: if case.toe() == ToeContact::Fixed {
                            0.0
                        } else {
                            one(&x_t_dot, i)
                        },
                    };
                    let h = heel[if heel.len() == 1 { 0 } else { i }];
                    self.model.inverse_dynamics(
                        &state,
                        &pick(&alpha, i),
                        one(&x_t_ddot, i),
                        Vec2::new(h[0], h[1]),
                    )
                })
                .collect();
            let table = |from: usize, to: usize, tau: bool| -> PyResult<Bound<'py, PyAny>> {
                let get = |i: usize, j: usize| {
                    if tau {
                        solutions[i].tau[j]
                    } else {
                        solutions[i].forces[j]
                    }
                };
                if inputs.batch {
                    Ok(
                        Array2::from_shape_fn((n, to - from), |(i, j)| get(i, from + j))
                            .into_pyarray(py)
                            .into_any(),
                    )
                } else {
                    let row: Vec<f64> = (from..to).map(|j| get(0, j)).collect();
                    Ok(array(py, &row).into_any())
                }
            };
            let d = PyDict::new(py);
            d.set_item("tau", table(0, 8, true)?)?;
            d.set_item("forces", table(0, 18, false)?)?;
            d.set_item("toe_force", table(0, 2, false)?)?;
            d.set_item("heel_force", table(16, 18, false)?)?;
            Ok(d)
        })
    }

    /// Inverse dynamics from a kinematics CSV file (Hu et al. Sect. V on measured
    /// kinematics): the angles are read, unwrapped, smoothed by Winter's zero-lag
    /// fourth-order Butterworth at `cutoff_hz` (Hz, below half the sampling rate),
    /// differentiated by central differences, and every sample solved for τ and F.
    ///
    /// The file: a header, then one row per sample, uniform in time; columns `t` (s),
    /// `theta1` … `theta8` (`rad` or `deg`, e.g. `theta3_deg`, `theta3 (deg)`), optional
    /// `x_t` (m; without it the toe is fixed) and `F_g8x`, `F_g8y` (N, the swing heel's force
    /// plate); other columns are ignored, `#` starts a comment line.
    ///
    /// `heel_load` says where the swing-heel ground force F_g8 comes from: `"free"` (single
    /// support, F_g8 = 0), `"measured"` (the `F_g8x`, `F_g8y` columns) or `{"toe": k_t,
    /// "heel": k_h}` (both contacts sliding: F_g1x = k_t F_g1y, F_g8x = k_h F_g8y, eqs. (12),
    /// (13)). The contact case follows from it and from the `x_t` column.
    ///
    /// Returns a dict of numpy arrays, one row per sample: `t` (n,) s, `line` (n,) the CSV
    /// line, the smoothed `theta`, `omega`, `alpha` (n, 8), `x_t`, `x_t_dot`, `x_t_ddot` (n,),
    /// and `tau` (n, 8) N·m (`TORQUES` order), `forces` (n, 18) N (`FORCES` order),
    /// `toe_force` and `heel_force` (n, 2) N. A bad file raises `GaitValueError` naming the
    /// file, line and column (`walk.csv:7:theta3_deg: not a number: "x"`); an unreadable one
    /// `GaitOSError`. The GIL is released.
    #[pyo3(signature = (path, *, cutoff_hz, heel_load = None))]
    fn inverse_dynamics_csv<'py>(
        &self,
        py: Python<'py>,
        path: std::path::PathBuf,
        cutoff_hz: &Bound<'py, PyAny>,
        heel_load: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        guard(|| {
            self.inverse_csv(py, cutoff_hz, heel_load, || {
                KinematicsTable::from_csv_path(&path)
            })
        })
    }

    /// As `inverse_dynamics_csv`, from CSV text; `file_label` names it in errors.
    #[pyo3(signature = (text, *, cutoff_hz, heel_load = None, file_label = "<string>"))]
    fn inverse_dynamics_csv_text<'py>(
        &self,
        py: Python<'py>,
        text: &str,
        cutoff_hz: &Bound<'py, PyAny>,
        heel_load: Option<&Bound<'py, PyAny>>,
        file_label: &str,
    ) -> PyResult<Bound<'py, PyDict>> {
        guard(|| {
            self.inverse_csv(py, cutoff_hz, heel_load, || {
                KinematicsTable::from_csv_str(text, file_label)
            })
        })
    }

    /// The validation of Hu et al. Sect. V for this body: inverse dynamics of a smooth
    /// single-support reference motion θ_ref(t) (toe fixed) sampled every `sample_dt` s,
    /// the moments interpolated (cubic Hermite) and fed forward from the exact initial
    /// state (DOPRI5, `rtol`, `atol`). Returns d(t) = max_i |θ_i(t) − θ_ref,i(t)| (rad) at
    /// each of `checkpoints` (s, increasing, > 0), shape (len(checkpoints),).
    ///
    /// `gravity` (m/s², default the model's): at 0 the two runs agree to integration
    /// accuracy; with gravity the stance body is an inverted pendulum and d grows
    /// exponentially (Hu et al.: ≈ 0.1 s at 9.8). `motion` (default the built-in
    /// single-support motion) is a dict of (8,) arrays `theta0` (rad), `rate` (rad/s),
    /// `amplitude` (rad), `frequency` (Hz), `phase` (rad): θ_i(t) = θ0_i + rate_i t +
    /// amplitude_i sin(2π frequency_i t + phase_i). The GIL is released.
    #[pyo3(signature = (
        checkpoints, *, gravity = None, sample_dt = None, rtol = None, atol = None,
        motion = None
    ))]
    #[allow(clippy::too_many_arguments)]
    fn inverse_forward_divergence<'py>(
        &self,
        py: Python<'py>,
        checkpoints: &Bound<'py, PyAny>,
        gravity: Option<&Bound<'py, PyAny>>,
        sample_dt: Option<&Bound<'py, PyAny>>,
        rtol: Option<&Bound<'py, PyAny>>,
        atol: Option<&Bound<'py, PyAny>>,
        motion: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        guard(|| {
            let checkpoints = float_list(checkpoints, "checkpoints")?;
            check_checkpoints(py, &checkpoints)?;
            let gravity = gravity.map_or(Ok(self.model.gravity()), |o| finite(o, "gravity"))?;
            let sample_dt = positive(sample_dt, "sample_dt", 1e-3)?;
            let opts = Dopri5Options::default()
                .rtol(positive(rtol, "rtol", 1e-10)?)
                .atol(positive(atol, "atol", 1e-12)?);
            let motion = reference_motion(motion)?;
            let body = self.model.body();
            let d = py
                .detach(|| {
                    inverse_forward_divergence(
                        body,
                        gravity,
                        &motion,
                        sample_dt,
                        &checkpoints,
                        opts,
                    )
                })
                .into_py_result(py)?;
            Ok(array(py, &d))
        })
    }

    /// Mechanical energy (J): `kinetic`, `potential` (Σ m g y, zero at the floor), `total`.
    #[pyo3(signature = (theta, omega, *, x_t = None, x_t_dot = None))]
    fn energy<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
        omega: &Bound<'py, PyAny>,
        x_t: Option<&Bound<'py, PyAny>>,
        x_t_dot: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        guard(|| {
            let q = angles(theta, "theta")?;
            let qd = angles(omega, "omega")?;
            let toe = toe_state(x_t, x_t_dot)?;
            let e = self.model.energy(&q, &qd, toe.x_t, toe.x_t_dot);
            let d = PyDict::new(py);
            d.set_item("kinetic", e.kinetic)?;
            d.set_item("potential", e.potential)?;
            d.set_item("total", e.total())?;
            Ok(d)
        })
    }

    /// Landmark positions (m), each (2,), keyed by `LANDMARKS`; the stance toe tip is at
    /// (x_t, 0).
    #[pyo3(signature = (theta, *, x_t = None))]
    fn landmarks<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
        x_t: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        guard(|| {
            let q = angles(theta, "theta")?;
            let x_t = x_t.map_or(Ok(0.0), |o| finite(o, "x_t"))?;
            let d = PyDict::new(py);
            for (name, lm) in LANDMARK_NAMES.iter().zip(Landmark::ALL) {
                let p = self.model.landmark_position(lm, &q, x_t);
                d.set_item(*name, array(py, p.as_slice()))?;
            }
            Ok(d)
        })
    }

    /// Forward simulation from (θ, θ̇, x_t, ẋ_t) in contact case `case`, switching cases at
    /// heel strike (impact map), heel off, toe and heel slip (Coulomb's static cone) and
    /// stick, until `t_end` (s) or toe-off. Returns a `HuResult`.
    ///
    /// Moments τ (N·m): `tau` is None (zero), an array (8,) (constant), an `(times (n,) s,
    /// values (n, 8) N·m)` pair (cubic Hermite in time, held beyond the ends), or a callable
    /// `tau(t, theta, omega) -> (8,)` (called with the GIL held; an exception it raises ends
    /// the simulation and is re-raised). Coulomb friction: `toe_mu_static`,
    /// `toe_mu_kinetic`, `heel_mu_static`, `heel_mu_kinetic` (μ_k ≤ μ_s). DOPRI5 with
    /// `rtol`, `atol`, `h_max` (s); `max_transitions` contact changes at most;
    /// `samples_per_step` extra samples inside each step. The GIL is released unless `tau`
    /// is a callable.
    #[pyo3(signature = (
        case, theta, omega, *, t_end, tau = None, x_t = None, x_t_dot = None, t0 = None,
        rtol = None, atol = None, h_max = None, toe_mu_static = None, toe_mu_kinetic = None,
        heel_mu_static = None, heel_mu_kinetic = None, max_transitions = None,
        samples_per_step = None
    ))]
    #[allow(clippy::too_many_arguments)]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        case: &Bound<'py, PyAny>,
        theta: &Bound<'py, PyAny>,
        omega: &Bound<'py, PyAny>,
        t_end: &Bound<'py, PyAny>,
        tau: Option<&Bound<'py, PyAny>>,
        x_t: Option<&Bound<'py, PyAny>>,
        x_t_dot: Option<&Bound<'py, PyAny>>,
        t0: Option<&Bound<'py, PyAny>>,
        rtol: Option<&Bound<'py, PyAny>>,
        atol: Option<&Bound<'py, PyAny>>,
        h_max: Option<&Bound<'py, PyAny>>,
        toe_mu_static: Option<&Bound<'py, PyAny>>,
        toe_mu_kinetic: Option<&Bound<'py, PyAny>>,
        heel_mu_static: Option<&Bound<'py, PyAny>>,
        heel_mu_kinetic: Option<&Bound<'py, PyAny>>,
        max_transitions: Option<&Bound<'py, PyAny>>,
        samples_per_step: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<PyHuResult> {
        guard(|| {
            let case = contact_case(case)?;
            let state = self.state(theta, omega, x_t, x_t_dot, case)?;
            let t0 = t0.map_or(Ok(0.0), |o| finite(o, "t0"))?;
            let t_end = finite(t_end, "t_end")?;
            if t_end <= t0 {
                return Err(value_error(
                    py,
                    "t_end",
                    format!("must be > t0 = {t0} s, got {t_end}"),
                ));
            }
            let mut opts = HuOptions::default();
            opts.integrator.rtol = positive(rtol, "rtol", opts.integrator.rtol)?;
            opts.integrator.atol = positive(atol, "atol", opts.integrator.atol)?;
            opts.integrator.h_max = Some(positive(
                h_max,
                "h_max",
                opts.integrator.h_max.unwrap_or(2e-3),
            )?);
            opts.toe = coulomb(py, "toe", toe_mu_static, toe_mu_kinetic, opts.toe)?;
            opts.heel = coulomb(py, "heel", heel_mu_static, heel_mu_kinetic, opts.heel)?;
            if let Some(o) = max_transitions {
                opts.max_transitions = convert::count_arg(o, "max_transitions")?;
                if opts.max_transitions == 0 {
                    return Err(value_error(py, "max_transitions", "must be ≥ 1"));
                }
            }
            if let Some(o) = samples_per_step {
                opts.samples_per_step = convert::count_arg(o, "samples_per_step")?;
            }
            let input = moments(tau)?;
            let model = &self.model;
            let run = match input {
                Moments::Constant(tau) => py
                    .detach(|| hu_simulate(model, case, state, t0, t_end, |_, _| tau, &opts))
                    .into_py_result(py)?,
                Moments::Table(table) => py
                    .detach(|| {
                        hu_simulate(model, case, state, t0, t_end, |t, _| table.at(t), &opts)
                    })
                    .into_py_result(py)?,
                Moments::Callable(f) => {
                    let mut failure: Option<PyErr> = None;
                    let outcome = hu_simulate(
                        model,
                        case,
                        state,
                        t0,
                        t_end,
                        |t, s| {
                            if failure.is_some() {
                                return Torques::repeat(f64::NAN);
                            }
                            match call_moments(py, &f, t, s) {
                                Ok(tau) => tau,
                                Err(e) => {
                                    failure = Some(e);
                                    Torques::repeat(f64::NAN)
                                }
                            }
                        },
                        &opts,
                    );
                    if let Some(e) = failure {
                        return Err(e);
                    }
                    outcome.into_py_result(py)?
                }
            };
            PyHuResult::new(py, &run)
        })
    }

    fn __repr__(&self) -> String {
        format!(
            "<gaitdyn.HuLinAbelAllaire: {:.3} kg, g = {} m/s²>",
            self.model.body().total_mass(),
            self.model.gravity()
        )
    }
}

impl PyHu {
    /// `inverse_dynamics_csv` once the table reader is chosen: read, smooth and solve with
    /// the GIL released.
    fn inverse_csv<'py>(
        &self,
        py: Python<'py>,
        cutoff_hz: &Bound<'py, PyAny>,
        heel_load: Option<&Bound<'py, PyAny>>,
        read: impl FnOnce() -> gait_core::Result<KinematicsTable> + Send,
    ) -> PyResult<Bound<'py, PyDict>> {
        let cutoff_hz = finite(cutoff_hz, "cutoff_hz")?;
        let heel = heel_load_arg(heel_load)?;
        let model = &self.model;
        let (table, frames) = py
            .detach(|| {
                let table = read()?;
                let frames = model.inverse_from_kinematics(&table, cutoff_hz, heel)?;
                Ok((table, frames))
            })
            .into_py_result(py)?;
        kinematics_dict(py, &table, &frames)
    }

    /// The state, validated; ẋ_t is forced to 0 where the toe is fixed.
    fn state(
        &self,
        theta: &Bound<'_, PyAny>,
        omega: &Bound<'_, PyAny>,
        x_t: Option<&Bound<'_, PyAny>>,
        x_t_dot: Option<&Bound<'_, PyAny>>,
        case: ContactCase,
    ) -> PyResult<HuState> {
        let theta = angles(theta, "theta")?;
        let theta_dot = angles(omega, "omega")?;
        let toe = toe_state(x_t, x_t_dot)?;
        Ok(HuState {
            theta,
            theta_dot,
            x_t: toe.x_t,
            x_t_dot: if case.toe() == ToeContact::Fixed {
                0.0
            } else {
                toe.x_t_dot
            },
        })
    }

    #[allow(clippy::too_many_arguments)]
    fn forward(
        &self,
        py: Python<'_>,
        case: &Bound<'_, PyAny>,
        theta: &Bound<'_, PyAny>,
        omega: &Bound<'_, PyAny>,
        tau: &Bound<'_, PyAny>,
        x_t: Option<&Bound<'_, PyAny>>,
        x_t_dot: Option<&Bound<'_, PyAny>>,
        toe_friction: Option<&Bound<'_, PyAny>>,
        heel_friction: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<gait_core::hu::ForwardSolution> {
        let case = contact_case(case)?;
        let state = self.state(theta, omega, x_t, x_t_dot, case)?;
        let tau: Torques = convert::vector::<8>(tau, "tau")?;
        let toe = friction(toe_friction, "toe_friction")?;
        let heel = friction(heel_friction, "heel_friction")?;
        let fr = ContactFriction {
            toe: toe.law(),
            heel: heel.law(),
        };
        self.model
            .forward_dynamics(case, &state, &tau, fr)
            .into_py_result(py)
    }
}

/// Inputs given for one frame or for n frames: collects the frame count and checks that
/// every per-frame input has the same.
#[derive(Default)]
struct Frames {
    n: Option<(usize, String)>,
    batch: bool,
}

impl Frames {
    /// An input of `C` values per frame: shape (C,) for one frame, (n, C) for n (for `C` =
    /// 1: a number, or shape (n,)); finite.
    fn add<const C: usize>(
        &mut self,
        obj: &Bound<'_, PyAny>,
        name: &str,
    ) -> PyResult<Vec<[f64; C]>> {
        let py = obj.py();
        let expected = if C == 1 {
            "a number or an array of shape (n,)".to_owned()
        } else {
            format!("an array of shape ({C},) or (n, {C})")
        };
        if obj.is_none() {
            return Err(value_error(
                py,
                name,
                format!("expected {expected}, got NoneType"),
            ));
        }
        let array = convert::float_array(obj, name, &expected)?;
        let shape = array.shape().to_vec();
        let view = array.readonly();
        let flat: Vec<f64> = view.as_array().iter().copied().collect();
        let (rows, batch): (Vec<[f64; C]>, bool) = match shape.as_slice() {
            [] if C == 1 => (vec![std::array::from_fn(|_| flat[0])], false),
            [c] if C > 1 && *c == C => (vec![std::array::from_fn(|j| flat[j])], false),
            [_] if C == 1 => (
                flat.iter().map(|&v| std::array::from_fn(|_| v)).collect(),
                true,
            ),
            [_, c] if C > 1 && *c == C => (
                flat.chunks(C)
                    .map(|r| std::array::from_fn(|j| r[j]))
                    .collect(),
                true,
            ),
            _ => {
                return Err(value_error(
                    py,
                    name,
                    format!(
                        "expected {expected}, got shape {}",
                        convert::shape_str(&shape)
                    ),
                ))
            }
        };
        for (i, r) in rows.iter().enumerate() {
            if let Some(v) = r.iter().find(|v| !v.is_finite()) {
                let at = if batch {
                    format!(" in frame {i}")
                } else {
                    String::new()
                };
                return Err(value_error(
                    py,
                    name,
                    format!("must be finite, got {v}{at}"),
                ));
            }
        }
        if batch {
            self.batch = true;
            match &self.n {
                None => self.n = Some((rows.len(), name.to_owned())),
                Some((m, first)) if *m != rows.len() => {
                    return Err(value_error(
                        py,
                        name,
                        format!("{} frames, but {first} has {m}", rows.len()),
                    ))
                }
                Some(_) => {}
            }
        }
        Ok(rows)
    }

    /// As [`Self::add`], `default` for one frame when `obj` is missing or None.
    fn add_or<const C: usize>(
        &mut self,
        obj: Option<&Bound<'_, PyAny>>,
        name: &str,
        default: [f64; C],
    ) -> PyResult<Vec<[f64; C]>> {
        match obj.filter(|o| !o.is_none()) {
            None => Ok(vec![default]),
            Some(o) => self.add::<C>(o, name),
        }
    }

    /// The frame count (1 without a frame axis).
    fn n(&self) -> usize {
        self.n.as_ref().map_or(1, |(n, _)| *n)
    }
}

/// Coulomb coefficients of one contact, defaults from `base`; μ_k ≤ μ_s, both ≥ 0.
fn coulomb(
    py: Python<'_>,
    contact: &str,
    mu_static: Option<&Bound<'_, PyAny>>,
    mu_kinetic: Option<&Bound<'_, PyAny>>,
    base: Coulomb,
) -> PyResult<Coulomb> {
    let s_name = format!("{contact}_mu_static");
    let k_name = format!("{contact}_mu_kinetic");
    let mu_static = mu_static.map_or(Ok(base.mu_static), |o| finite(o, &s_name))?;
    let mu_kinetic = mu_kinetic.map_or(Ok(base.mu_kinetic), |o| finite(o, &k_name))?;
    if mu_static < 0.0 {
        return Err(value_error(
            py,
            &s_name,
            format!("must be ≥ 0, got {mu_static}"),
        ));
    }
    if mu_kinetic < 0.0 || mu_kinetic > mu_static {
        return Err(value_error(
            py,
            &k_name,
            format!("must lie in [0, {s_name} = {mu_static}], got {mu_kinetic}"),
        ));
    }
    Ok(Coulomb {
        mu_static,
        mu_kinetic,
    })
}

/// The moment input of `simulate`.
enum Moments<'py> {
    Constant(Torques),
    Table(TorqueTable),
    Callable(Bound<'py, PyAny>),
}

fn moments<'py>(tau: Option<&Bound<'py, PyAny>>) -> PyResult<Moments<'py>> {
    let Some(tau) = tau.filter(|o| !o.is_none()) else {
        return Ok(Moments::Constant(Torques::zeros()));
    };
    let py = tau.py();
    if tau.is_callable() {
        return Ok(Moments::Callable(tau.clone()));
    }
    if let Ok(pair) = tau.cast::<PyTuple>() {
        if pair.len() != 2 {
            return Err(value_error(
                py,
                "tau",
                format!(
                    "a table is a pair (times (n,) s, values (n, 8) N·m); got a tuple of {}",
                    pair.len()
                ),
            ));
        }
        let times = float_list(&pair.get_item(0)?, "tau[0] (times)")?;
        let values: Vec<Torques> = rows::<8>(&pair.get_item(1)?, "tau[1] (values)")?
            .into_iter()
            .map(|r| Torques::from_column_slice(&r))
            .collect();
        let table = TorqueTable::new(times, values).map_err(|e| match e {
            CoreError::InvalidArgument { name, reason } => {
                value_error(py, &format!("tau: {name}"), reason)
            }
            e => value_error(py, "tau", e),
        })?;
        return Ok(Moments::Table(table));
    }
    Ok(Moments::Constant(convert::vector::<8>(tau, "tau")?))
}

/// `f(t, theta, omega)` → τ (8,).
fn call_moments(py: Python<'_>, f: &Bound<'_, PyAny>, t: Real, s: &HuState) -> PyResult<Torques> {
    let out = f.call1((
        t,
        array(py, s.theta.as_slice()),
        array(py, s.theta_dot.as_slice()),
    ))?;
    convert::vector::<8>(&out, "tau(t, theta, omega)")
}

/// The outcome of `HuLinAbelAllaire.simulate`: the samples of every piece (one contact case
/// each) as read-only numpy arrays, the contact transitions and why it stopped. At a
/// transition the last sample of one piece and the first of the next share the time.
#[pyclass(name = "HuResult", module = "gaitdyn", frozen)]
pub(crate) struct PyHuResult {
    /// `toe_off` (the half cycle is over), `end_time` (t_end reached), `gave_up` (the
    /// integrator gave up; see `reason`) or `max_transitions` (contact chatter).
    #[pyo3(get)]
    status: &'static str,
    /// Why it gave up or hit the transition limit (`""` otherwise).
    #[pyo3(get)]
    reason: String,
    /// Final time (s).
    #[pyo3(get)]
    t_final: f64,
    n: usize,
    /// Sample times (s), shape (n,).
    #[pyo3(get)]
    t: Py<PyArray1<f64>>,
    /// θ (rad), shape (n, 8).
    #[pyo3(get)]
    theta: Py<PyArray2<f64>>,
    /// θ̇ (rad/s), shape (n, 8).
    #[pyo3(get)]
    omega: Py<PyArray2<f64>>,
    /// Stance toe tip position x_t (m), shape (n,).
    #[pyo3(get)]
    x_t: Py<PyArray1<f64>>,
    /// Stance toe tip velocity ẋ_t (m/s), shape (n,).
    #[pyo3(get)]
    x_t_dot: Py<PyArray1<f64>>,
    /// Swing-heel position (m), shape (n, 2).
    #[pyo3(get)]
    heel: Py<PyArray2<f64>>,
    /// The contact case of each sample (names of `HuLinAbelAllaire.CASES`), shape (n,),
    /// dtype object.
    #[pyo3(get)]
    case: Py<PyAny>,
    /// Contact transitions in time order, each a dict `t, kind, case_before, case_after`
    /// (`kind`: heel_strike, heel_off, toe_off, toe_slip, toe_stick, heel_slip, heel_stick).
    #[pyo3(get)]
    events: Py<PyList>,
    /// The smooth pieces, each a dict `case, t_start, t_end, samples, constraint_drift` (m:
    /// the largest violation of the case's position constraints over its samples).
    #[pyo3(get)]
    pieces: Py<PyList>,
    /// The contact case at the end.
    #[pyo3(get)]
    final_case: &'static str,
}

/// `numpy.array(list, dtype=object)`.
static NP_ARRAY: PyOnceLock<Py<PyAny>> = PyOnceLock::new();

impl PyHuResult {
    fn new(py: Python<'_>, run: &HuTrajectory) -> PyResult<Self> {
        let samples: Vec<(ContactCase, &gait_core::hu::simulate::Sample)> = run
            .pieces
            .iter()
            .flat_map(|p| p.samples.iter().map(move |s| (p.case, s)))
            .collect();
        let n = samples.len();
        let t = Array1::from_iter(samples.iter().map(|(_, s)| s.t));
        let theta = Array2::from_shape_fn((n, 8), |(i, j)| samples[i].1.state.theta[j]);
        let omega = Array2::from_shape_fn((n, 8), |(i, j)| samples[i].1.state.theta_dot[j]);
        let x_t = Array1::from_iter(samples.iter().map(|(_, s)| s.state.x_t));
        let x_t_dot = Array1::from_iter(samples.iter().map(|(_, s)| s.state.x_t_dot));
        let heel = Array2::from_shape_fn((n, 2), |(i, j)| samples[i].1.heel[j]);
        let names: Vec<&str> = samples.iter().map(|(c, _)| case_name(*c)).collect();
        let np_array = NP_ARRAY.import(py, "numpy", "array")?;
        let kwargs = PyDict::new(py);
        kwargs.set_item("dtype", py.get_type::<PyAny>())?;
        let case = np_array.call((PyList::new(py, names)?,), Some(&kwargs))?;
        case.getattr("flags")?.setattr("writeable", false)?;
        let events = PyList::empty(py);
        for tr in &run.transitions {
            let d = PyDict::new(py);
            d.set_item("t", tr.t)?;
            d.set_item("kind", transition_name(tr.kind))?;
            d.set_item("case_before", case_name(tr.from))?;
            d.set_item("case_after", case_name(tr.to))?;
            events.append(d)?;
        }
        let pieces = PyList::empty(py);
        for p in &run.pieces {
            let d = PyDict::new(py);
            d.set_item("case", case_name(p.case))?;
            d.set_item("t_start", p.samples.first().map_or(f64::NAN, |s| s.t))?;
            d.set_item("t_end", p.samples.last().map_or(f64::NAN, |s| s.t))?;
            d.set_item("samples", p.samples.len())?;
            d.set_item("constraint_drift", p.constraint_drift())?;
            pieces.append(d)?;
        }
        let (status, reason) = match run.end {
            EndReason::EndTime => ("end_time", String::new()),
            EndReason::ToeOff => ("toe_off", String::new()),
            EndReason::GaveUp(outcome) => ("gave_up", format!("{outcome:?}")),
            EndReason::MaxTransitions => (
                "max_transitions",
                format!("{} contact transitions", run.transitions.len()),
            ),
        };
        Ok(Self {
            status,
            reason,
            t_final: run.t,
            n,
            t: convert::frozen(t.into_pyarray(py))?,
            theta: convert::frozen(theta.into_pyarray(py))?,
            omega: convert::frozen(omega.into_pyarray(py))?,
            x_t: convert::frozen(x_t.into_pyarray(py))?,
            x_t_dot: convert::frozen(x_t_dot.into_pyarray(py))?,
            heel: convert::frozen(heel.into_pyarray(py))?,
            case: case.unbind(),
            events: events.unbind(),
            pieces: pieces.unbind(),
            final_case: run.final_case().map_or("", case_name),
        })
    }
}

#[pymethods]
impl PyHuResult {
    fn __len__(&self) -> usize {
        self.n
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "<gaitdyn.HuResult {}{}: {} samples, {} transitions, t = {:.4} s, final case {}>",
            self.status,
            if self.reason.is_empty() {
                String::new()
            } else {
                format!(" ({})", self.reason)
            },
            self.n,
            self.events.bind(py).len(),
            self.t_final,
            self.final_case
        )
    }
}

/// `heel_load=`: None or `"free"`, `"measured"`, or `{"toe": k_t, "heel": k_h}`.
fn heel_load_arg(obj: Option<&Bound<'_, PyAny>>) -> PyResult<HeelLoad> {
    const EXPECTED: &str = "\"free\", \"measured\" or {\"toe\": k_t, \"heel\": k_h}";
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(HeelLoad::Free);
    };
    let py = obj.py();
    if let Ok(name) = obj.cast::<PyString>() {
        return match name.to_cow()?.as_ref() {
            "free" => Ok(HeelLoad::Free),
            "measured" => Ok(HeelLoad::Measured),
            other => Err(value_error(
                py,
                "heel_load",
                format!("unknown heel load {other:?}; expected {EXPECTED}"),
            )),
        };
    }
    if obj.cast::<PyMapping>().is_err() {
        return Err(type_error(
            "heel_load",
            format!("expected {EXPECTED}, got {}", type_name(obj)),
        ));
    }
    let m = mapping(obj, "heel_load")?;
    check_keys(&m, "heel_load", &["toe", "heel"])?;
    let toe = finite(&required(&m, "heel_load", "toe")?, "heel_load.toe")?;
    let heel = finite(&required(&m, "heel_load", "heel")?, "heel_load.heel")?;
    Ok(HeelLoad::Friction { toe, heel })
}

/// The dict returned by `inverse_dynamics_csv` (n samples).
fn kinematics_dict<'py>(
    py: Python<'py>,
    table: &KinematicsTable,
    frames: &[InverseFrame],
) -> PyResult<Bound<'py, PyDict>> {
    let n = frames.len();
    let column = |f: fn(&InverseFrame) -> f64| -> Bound<'py, PyArray1<f64>> {
        Array1::from_iter(frames.iter().map(f)).into_pyarray(py)
    };
    let rows = |k: usize, f: fn(&InverseFrame, usize) -> f64| -> Bound<'py, PyArray2<f64>> {
        Array2::from_shape_fn((n, k), |(i, j)| f(&frames[i], j)).into_pyarray(py)
    };
    let d = PyDict::new(py);
    d.set_item("t", column(|f| f.t))?;
    let lines: Vec<i64> = table
        .lines
        .iter()
        .map(|&l| i64::try_from(l).unwrap_or(i64::MAX))
        .collect();
    d.set_item("line", Array1::from(lines).into_pyarray(py))?;
    d.set_item("theta", rows(8, |f, j| f.state.theta[j]))?;
    d.set_item("omega", rows(8, |f, j| f.state.theta_dot[j]))?;
    d.set_item("alpha", rows(8, |f, j| f.theta_ddot[j]))?;
    d.set_item("x_t", column(|f| f.state.x_t))?;
    d.set_item("x_t_dot", column(|f| f.state.x_t_dot))?;
    d.set_item("x_t_ddot", column(|f| f.x_t_ddot))?;
    d.set_item("tau", rows(8, |f, j| f.solution.tau[j]))?;
    d.set_item("forces", rows(18, |f, j| f.solution.forces[j]))?;
    d.set_item("toe_force", rows(2, |f, j| f.solution.forces[j]))?;
    d.set_item("heel_force", rows(2, |f, j| f.solution.forces[16 + j]))?;
    Ok(d)
}

/// `checkpoints` of `inverse_forward_divergence`: non-empty, finite, > 0, increasing.
fn check_checkpoints(py: Python<'_>, checkpoints: &[f64]) -> PyResult<()> {
    if checkpoints.is_empty() {
        return Err(value_error(py, "checkpoints", "need at least one time (s)"));
    }
    let mut prev = 0.0;
    for (i, &t) in checkpoints.iter().enumerate() {
        if !(t.is_finite() && t > prev) {
            return Err(value_error(
                py,
                "checkpoints",
                format!("must be finite, > 0 and increasing; got {t} at index {i}"),
            ));
        }
        prev = t;
    }
    Ok(())
}

/// `motion=`: None → [`ReferenceMotion::single_support`]; else a dict of (8,) arrays
/// `theta0, rate, amplitude, frequency, phase` (missing keys keep the built-in motion).
fn reference_motion(obj: Option<&Bound<'_, PyAny>>) -> PyResult<ReferenceMotion> {
    let mut motion = ReferenceMotion::single_support();
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(motion);
    };
    const KEYS: [&str; 5] = ["theta0", "rate", "amplitude", "frequency", "phase"];
    if obj.cast::<PyMapping>().is_err() {
        return Err(type_error(
            "motion",
            format!(
                "expected a dict of (8,) arrays ({}), got {}",
                KEYS.join(", "),
                type_name(obj)
            ),
        ));
    }
    let m = mapping(obj, "motion")?;
    check_keys(&m, "motion", &KEYS)?;
    for key in KEYS {
        if !m.contains(key)? {
            continue;
        }
        let v = angles(&m.get_item(key)?, &format!("motion.{key}"))?;
        *match key {
            "theta0" => &mut motion.theta0,
            "rate" => &mut motion.rate,
            "amplitude" => &mut motion.amplitude,
            "frequency" => &mut motion.frequency,
            _ => &mut motion.phase,
        } = v;
    }
    Ok(motion)
}

/// Leg segment parameters: None → Winter's fitted values; else a dict `{"foot": {"mass",
/// "inertia"}, "leg": {...}, "thigh": {...}}` (kg, kg·m²).
fn leg_params(obj: Option<&Bound<'_, PyAny>>) -> PyResult<LegParams> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(LegParams::winter_fitted());
    };
    let py = obj.py();
    let mapping = obj.cast::<PyMapping>().map_err(|_| {
        type_error(
            "params",
            format!(
                "expected a dict {{\"foot\": {{\"mass\": kg, \"inertia\": kg·m²}}, \"leg\": \
                 ..., \"thigh\": ...}} or None, got {}",
                type_name(obj)
            ),
        )
    })?;
    let mut out = LegParams::winter_fitted();
    for key in mapping.keys()?.iter() {
        let key: String = key
            .extract()
            .map_err(|_| value_error(py, "params", "keys must be str"))?;
        let segment = match key.as_str() {
            "foot" => &mut out.foot,
            "leg" => &mut out.leg,
            "thigh" => &mut out.thigh,
            other => {
                return Err(value_error(
                    py,
                    &format!("params.{other}"),
                    "unknown segment (expected foot, leg, thigh)",
                ))
            }
        };
        let value = mapping.get_item(&key)?;
        let inner = value.cast::<PyMapping>().map_err(|_| {
            value_error(
                py,
                &format!("params.{key}"),
                "expected a dict {\"mass\": kg, \"inertia\": kg·m²}",
            )
        })?;
        let mut seen = (false, false);
        for field in inner.keys()?.iter() {
            let field: String = field
                .extract()
                .map_err(|_| value_error(py, &format!("params.{key}"), "keys must be str"))?;
            let name = format!("params.{key}.{field}");
            let v = finite(&inner.get_item(&field)?, &name)?;
            if v <= 0.0 {
                return Err(value_error(py, &name, format!("must be > 0, got {v}")));
            }
            match field.as_str() {
                "mass" => {
                    segment.mass = v;
                    seen.0 = true;
                }
                "inertia" => {
                    segment.inertia = v;
                    seen.1 = true;
                }
                _ => {
                    return Err(value_error(
                        py,
                        &name,
                        "unknown field (expected mass, inertia)",
                    ))
                }
            }
        }
        if !(seen.0 && seen.1) {
            return Err(value_error(
                py,
                &format!("params.{key}"),
                "needs both mass (kg) and inertia (kg·m²)",
            ));
        }
    }
    Ok(out)
}

/// One input of `leg_inverse_dynamics`: `K` = 2 for points and vectors ((2,) or (n, 2)),
/// `K` = 1 for angular accelerations (scalar or (n,)). Returns the frames and whether the
/// input had a frame axis.
fn frames_of(obj: &Bound<'_, PyAny>, name: &str, k: usize) -> PyResult<(Vec<[f64; 2]>, bool)> {
    let py = obj.py();
    let expected = if k == 2 {
        "an array of shape (2,) or (n, 2)"
    } else {
        "a number or an array of shape (n,)"
    };
    let array = convert::float_array(obj, name, expected)?;
    let shape = array.shape().to_vec();
    let view = array.readonly();
    let flat: Vec<f64> = view.as_array().iter().copied().collect();
    let (frames, batch) = match (k, shape.as_slice()) {
        (2, [2]) => (vec![[flat[0], flat[1]]], false),
        (2, [_, 2]) => (flat.chunks(2).map(|c| [c[0], c[1]]).collect(), true),
        (1, []) => (vec![[flat[0], 0.0]], false),
        (1, [_]) => (flat.iter().map(|&v| [v, 0.0]).collect(), true),
        _ => {
            return Err(value_error(
                py,
                name,
                format!(
                    "expected {expected}, got shape {}",
                    convert::shape_str(&shape)
                ),
            ))
        }
    };
    if let Some(i) = frames.iter().position(|f| !f.iter().all(|v| v.is_finite())) {
        return Err(value_error(py, name, format!("must be finite (frame {i})")));
    }
    Ok((frames, batch))
}

/// Winter's bottom-up inverse dynamics of one measured leg (*Biomechanics and Motor Control
/// of Human Movement*, §5.2 and Appendix A.5): foot, then leg (shank), then thigh, from the
/// ground reaction and the centre of pressure.
///
/// Inputs (m, m/s², rad/s², N), each for one frame — points and vectors (2,), angular
/// accelerations a number — or for n frames ((n, 2), (n,)): `{foot,leg,thigh}_cg`,
/// `{foot,leg,thigh}_cg_acceleration`, `{foot,leg,thigh}_alpha`, the joint centres `ankle`,
/// `knee`, `hip`, the ground reaction on the foot `ground_force` and the centre of pressure
/// `cop` (both default to zero: swing). `params`: segment masses and inertias, None for the
/// values consistent with Winter's Appendix A (foot 0.794 kg, leg 2.664 kg, thigh 5.670 kg)
/// or `{"foot": {"mass", "inertia"}, "leg": ..., "thigh": ...}`. `gravity` (m/s², −y).
///
/// Returns a dict of the loads on the distal segment of each joint (A.5's convention):
/// `ankle_force`, `knee_force`, `hip_force` (N, (2,) or (n, 2)) and `ankle_moment` (< 0
/// plantarflexor), `knee_moment` (> 0 extensor), `hip_moment` (< 0 extensor) (N·m, a float
/// or (n,)).
#[pyfunction]
#[pyo3(signature = (
    *, foot_cg, foot_cg_acceleration, foot_alpha, leg_cg, leg_cg_acceleration, leg_alpha,
    thigh_cg, thigh_cg_acceleration, thigh_alpha, ankle, knee, hip, ground_force = None,
    cop = None, params = None, gravity = 9.81
))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn leg_inverse_dynamics<'py>(
    py: Python<'py>,
    foot_cg: &Bound<'py, PyAny>,
    foot_cg_acceleration: &Bound<'py, PyAny>,
    foot_alpha: &Bound<'py, PyAny>,
    leg_cg: &Bound<'py, PyAny>,
    leg_cg_acceleration: &Bound<'py, PyAny>,
    leg_alpha: &Bound<'py, PyAny>,
    thigh_cg: &Bound<'py, PyAny>,
    thigh_cg_acceleration: &Bound<'py, PyAny>,
    thigh_alpha: &Bound<'py, PyAny>,
    ankle: &Bound<'py, PyAny>,
    knee: &Bound<'py, PyAny>,
    hip: &Bound<'py, PyAny>,
    ground_force: Option<&Bound<'py, PyAny>>,
    cop: Option<&Bound<'py, PyAny>>,
    params: Option<&Bound<'py, PyAny>>,
    #[pyo3(from_py_with = crate::convert::arg::gravity)] gravity: f64,
) -> PyResult<Bound<'py, PyDict>> {
    guard(|| {
        let params = leg_params(params)?;
        if !gravity.is_finite() || gravity < 0.0 {
            return Err(value_error(
                py,
                "gravity",
                format!("must be finite and ≥ 0, got {gravity}"),
            ));
        }
        let zero = PyTuple::new(py, [0.0_f64, 0.0])?.into_any();
        let inputs: [(&Bound<'py, PyAny>, &str, usize); 14] = [
            (foot_cg, "foot_cg", 2),
            (foot_cg_acceleration, "foot_cg_acceleration", 2),
            (foot_alpha, "foot_alpha", 1),
            (leg_cg, "leg_cg", 2),
            (leg_cg_acceleration, "leg_cg_acceleration", 2),
            (leg_alpha, "leg_alpha", 1),
            (thigh_cg, "thigh_cg", 2),
            (thigh_cg_acceleration, "thigh_cg_acceleration", 2),
            (thigh_alpha, "thigh_alpha", 1),
            (ankle, "ankle", 2),
            (knee, "knee", 2),
            (hip, "hip", 2),
            (ground_force.unwrap_or(&zero), "ground_force", 2),
            (cop.unwrap_or(&zero), "cop", 2),
        ];
        let mut columns = Vec::with_capacity(inputs.len());
        let mut n: Option<(usize, &str)> = None;
        let mut batch = false;
        for (obj, name, k) in inputs {
            let (frames, is_batch) = frames_of(obj, name, k)?;
            if is_batch {
                batch = true;
                match n {
                    None => n = Some((frames.len(), name)),
                    Some((m, first)) if m != frames.len() => {
                        return Err(value_error(
                            py,
                            name,
                            format!("{} frames, but {first} has {m}", frames.len()),
                        ))
                    }
                    Some(_) => {}
                }
            }
            columns.push(frames);
        }
        let n = n.map_or(1, |(m, _)| m);
        // A single-frame input is repeated over the frames of the others.
        let at = |c: usize, i: usize| -> [f64; 2] {
            let col = &columns[c];
            if col.len() == 1 {
                col[0]
            } else {
                col[i]
            }
        };
        let v = |c: usize, i: usize| {
            let [x, y] = at(c, i);
            Vec2::new(x, y)
        };
        let motion = |c: usize, i: usize| SegmentMotion {
            cg: v(c, i),
            cg_acceleration: v(c + 1, i),
            alpha: at(c + 2, i)[0],
        };
        let loads: Vec<_> = (0..n)
            .map(|i| {
                let frame = LegFrame {
                    foot: motion(0, i),
                    leg: motion(3, i),
                    thigh: motion(6, i),
                    ankle: v(9, i),
                    knee: v(10, i),
                    hip: v(11, i),
                    ground_force: v(12, i),
                    cop: v(13, i),
                };
                params.inverse(&frame, gravity)
            })
            .collect();
        let d = PyDict::new(py);
        let force = |f: &dyn Fn(usize) -> Vec2| -> PyResult<Bound<'py, PyAny>> {
            if batch {
                Ok(Array2::from_shape_fn((n, 2), |(i, j)| f(i)[j])
                    .into_pyarray(py)
                    .into_any())
            } else {
                Ok(array(py, f(0).as_slice()).into_any())
            }
        };
        let moment = |f: &dyn Fn(usize) -> f64| -> PyResult<Bound<'py, PyAny>> {
            if batch {
                Ok(PyArray1::from_iter(py, (0..n).map(f)).into_any())
            } else {
                Ok(f(0).into_pyobject(py)?.into_any())
            }
        };
        d.set_item("ankle_force", force(&|i| loads[i].ankle_force)?)?;
        d.set_item("ankle_moment", moment(&|i| loads[i].ankle_moment)?)?;
        d.set_item("knee_force", force(&|i| loads[i].knee_force)?)?;
        d.set_item("knee_moment", moment(&|i| loads[i].knee_moment)?)?;
        d.set_item("hip_force", force(&|i| loads[i].hip_force)?)?;
        d.set_item("hip_moment", moment(&|i| loads[i].hip_moment)?)?;
        Ok(d)
    })
}

/// Body parameters from a dict or JSON text (parsed by Python's `json`, which round-trips
/// floats exactly), validated by gait-core; errors name the field (`body.segments[2].mass`).
fn body_params(obj: &Bound<'_, PyAny>) -> PyResult<BodyParams> {
    let py = obj.py();
    let parsed;
    let obj = if obj.is_instance_of::<PyString>() {
        parsed = json(py)?
            .call_method1("loads", (obj,))
            .map_err(|e| value_error(py, "body", format!("invalid JSON: {e}")))?;
        &parsed
    } else {
        obj
    };
    if obj.cast::<PyMapping>().is_err() {
        return Err(type_error(
            "body",
            format!(
                "expected a dict or JSON text of the body parameters, got {}",
                type_name(obj)
            ),
        ));
    }
    let top = mapping(obj, "body")?;
    check_keys(&top, "body", &["segments", "swing_heel"])?;
    let segments_obj = required(&top, "body", "segments")?;
    if segments_obj.is_instance_of::<PyString>() {
        return Err(value_error(
            py,
            "body.segments",
            "expected a list of 8 dicts, got str",
        ));
    }
    let list: Vec<Bound<'_, PyAny>> = segments_obj
        .extract()
        .map_err(|_| value_error(py, "body.segments", "expected a list of 8 dicts"))?;
    if list.len() != gait_core::hu::body::NUM_SEGMENTS {
        return Err(value_error(
            py,
            "body.segments",
            format!(
                "expected 8 segments ({}), got {}",
                gait_core::hu::body::SEGMENT_NAMES.join(", "),
                list.len()
            ),
        ));
    }
    let mut segments = [gait_core::hu::SegmentParams {
        mass: 0.0,
        inertia: 0.0,
        length: 0.0,
        cg_from_distal: 0.0,
        cg_normal: 0.0,
    }; gait_core::hu::body::NUM_SEGMENTS];
    for (i, (slot, seg)) in segments.iter_mut().zip(&list).enumerate() {
        let name = format!("body.segments[{i}]");
        let m = mapping(seg, &name)?;
        check_keys(
            &m,
            &name,
            &["mass", "inertia", "length", "cg_from_distal", "cg_normal"],
        )?;
        let field = |key: &str| -> PyResult<f64> {
            real_value(&required(&m, &name, key)?, &format!("{name}.{key}"))
        };
        *slot = gait_core::hu::SegmentParams {
            mass: field("mass")?,
            inertia: field("inertia")?,
            length: field("length")?,
            cg_from_distal: field("cg_from_distal")?,
            cg_normal: if m.contains("cg_normal")? {
                field("cg_normal")?
            } else {
                0.0
            },
        };
    }
    let heel = mapping(&required(&top, "body", "swing_heel")?, "body.swing_heel")?;
    check_keys(&heel, "body.swing_heel", &["along", "normal"])?;
    let heel_field = |key: &str| -> PyResult<f64> {
        let name = format!("body.swing_heel.{key}");
        real_value(&required(&heel, "body.swing_heel", key)?, &name)
    };
    let swing_heel = gait_core::hu::LocalPoint {
        along: heel_field("along")?,
        normal: heel_field("normal")?,
    };
    BodyParams::from_segments(segments, swing_heel).map_err(|e| value_error(py, "body", e))
}

/// A real number (not a bool) inside a parameter structure; a `GaitValueError` naming the
/// field otherwise (range checks are gait-core's).
fn real_value(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<f64> {
    if obj.is_instance_of::<pyo3::types::PyBool>() {
        return Err(value_error(
            obj.py(),
            name,
            "expected a real number, got bool",
        ));
    }
    obj.extract::<f64>().map_err(|_| {
        value_error(
            obj.py(),
            name,
            format!("expected a real number, got {}", type_name(obj)),
        )
    })
}

/// `obj` as a mapping, or a `GaitValueError` naming `name`.
fn mapping<'py>(obj: &Bound<'py, PyAny>, name: &str) -> PyResult<Bound<'py, PyMapping>> {
    obj.cast::<PyMapping>().cloned().map_err(|_| {
        value_error(
            obj.py(),
            name,
            format!("expected a dict, got {}", type_name(obj)),
        )
    })
}

/// `m[key]`, or a `GaitValueError` "name: missing `key`".
fn required<'py>(m: &Bound<'py, PyMapping>, name: &str, key: &str) -> PyResult<Bound<'py, PyAny>> {
    if m.contains(key)? {
        m.get_item(key)
    } else {
        Err(value_error(m.py(), name, format!("missing `{key}`")))
    }
}

/// Every key of `m` is one of `allowed`.
fn check_keys(m: &Bound<'_, PyMapping>, name: &str, allowed: &[&str]) -> PyResult<()> {
    for key in m.keys()?.iter() {
        let ok = key
            .cast::<PyString>()
            .ok()
            .and_then(|k| k.to_cow().ok().map(|k| allowed.contains(&k.as_ref())))
            .unwrap_or(false);
        if !ok {
            return Err(value_error(
                m.py(),
                &format!("{name}.{key}"),
                format!("unknown field (expected {})", allowed.join(", ")),
            ));
        }
    }
    Ok(())
}
