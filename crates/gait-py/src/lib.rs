//! Python bindings for gait-core: the extension module `gaitdyn._core`, re-exported by the
//! pure-Python package `gaitdyn` (`python/gaitdyn/__init__.py`).
//!
//! | file | holds |
//! |---|---|
//! | `errors.rs` | `GaitError` hierarchy, `GaitError` → Python exception, panic guard |
//! | `convert.rs` | argument checks and conversions (numpy ⇄ nalgebra) |
//! | `model.rs` | `OnyshkoWinter` |
//! | `schedule.rs` | `MomentSchedule` |
//! | `simulate.rs` | `OnyshkoWinter.simulate`, `.make_consistent`, `Result` |
//! | `sweep.rs` | `sweep`: many steps in parallel, GIL released |
//! | `scenario_py.rs` | `Scenario`, `simulate(scenario, **options)` |
//! | `hu_py.rs` | `HuLinAbelAllaire`, `HuResult`, `leg_inverse_dynamics` (the nine-segment model) |
//!
//! No physics here: each binding converts, calls gait-core and converts back.

mod convert;
mod errors;
mod hu_py;
mod model;
mod scenario_py;
mod schedule;
mod simulate;
mod sweep;

use pyo3::prelude::*;
use pyo3::types::PyTuple;

/// Raise a Rust panic inside a guarded entry point (tests check that it arrives as
/// `gaitdyn.GaitError`, not as pyo3's `PanicException`).
#[pyfunction]
fn _panic_for_tests(message: &str) -> PyResult<()> {
    errors::guard(|| panic!("{message}"))
}

/// The extension module `gaitdyn._core`.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<model::PyOnyshkoWinter>()?;
    m.add_class::<schedule::PyMomentSchedule>()?;
    m.add_class::<simulate::PySimResult>()?;
    m.add_function(wrap_pyfunction!(sweep::sweep, m)?)?;
    m.add_class::<scenario_py::PyScenario>()?;
    m.add_function(wrap_pyfunction!(scenario_py::simulate_py, m)?)?;
    m.add_function(wrap_pyfunction!(scenario_py::_time_simulate, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::_synthetic_step, m)?)?;
    m.add_class::<hu_py::PyHu>()?;
    m.add_class::<hu_py::PyHuResult>()?;
    m.add_function(wrap_pyfunction!(hu_py::leg_inverse_dynamics, m)?)?;
    m.add("GaitError", py.get_type::<errors::GaitError>())?;
    m.add("GaitValueError", errors::gait_value_error(py)?)?;
    m.add("GaitOSError", errors::gait_os_error(py)?)?;
    m.add("SimulationError", py.get_type::<errors::SimulationError>())?;
    m.add("MOMENT_NAMES", PyTuple::new(py, model::MOMENTS)?)?;
    m.add("POINT_NAMES", PyTuple::new(py, model::point_names())?)?;
    let params = gait_core::onyshko_winter::Params::default();
    let names: Vec<&str> = params.entries().iter().map(|(name, _)| *name).collect();
    m.add("PARAM_NAMES", PyTuple::new(py, names)?)?;
    m.add_function(wrap_pyfunction!(_panic_for_tests, m)?)?;
    Ok(())
}
