"""Errors (src/errors.rs, src/convert.rs): every bad input raises gaitdyn.GaitValueError — a
ValueError — whose message names the argument or parameter; no Rust panic reaches Python."""

import json
import re

import numpy as np
import pytest

import gaitdyn

from conftest import MOMENTS, OMEGA, THETA, S


def raises_value_error(match):
    return pytest.raises(gaitdyn.GaitValueError, match=match)


# --- hierarchy ------------------------------------------------------------------------


def test_hierarchy():
    assert issubclass(gaitdyn.GaitError, Exception)
    assert issubclass(gaitdyn.GaitValueError, gaitdyn.GaitError)
    assert issubclass(gaitdyn.GaitValueError, ValueError)
    assert issubclass(gaitdyn.GaitOSError, gaitdyn.GaitError)
    assert issubclass(gaitdyn.GaitOSError, OSError)
    assert issubclass(gaitdyn.SimulationError, gaitdyn.GaitError)
    assert not issubclass(gaitdyn.SimulationError, ValueError)
    for cls in (gaitdyn.GaitError, gaitdyn.GaitValueError, gaitdyn.GaitOSError,
                gaitdyn.SimulationError):  # fmt: skip
        assert cls.__module__ == "gaitdyn"
        assert cls.__doc__


def test_panic_becomes_gait_error():
    with pytest.raises(gaitdyn.GaitError, match=r"\(Rust panic\): boom") as info:
        gaitdyn._core._panic_for_tests("boom")
    assert type(info.value) is gaitdyn.GaitError  # not pyo3's PanicException (a BaseException)


# --- arrays ---------------------------------------------------------------------------


def call(method, **overrides):
    """Call `method` on the Table A1 model with good arguments, `overrides` replacing some."""
    model = gaitdyn.OnyshkoWinter()
    kwargs = dict(phase=2, theta=THETA, omega=OMEGA, moments=MOMENTS, S=None)
    kwargs.update(overrides)
    phase, theta, omega, moments, s = (
        kwargs[k] for k in ("phase", "theta", "omega", "moments", "S")
    )
    if method == "accelerations":
        return model.accelerations(phase, theta, omega, moments, S=s)
    if method == "floor_reactions":
        return model.floor_reactions(phase, theta, omega, moments, S=s)
    if method == "energy":
        return model.energy(phase, theta, omega, S=s)
    if method == "energy_terms":
        return model.energy_terms(phase, theta, omega, S=s)
    if method == "points":
        return model.points(phase, theta, S=s)
    if method == "mass_matrix":
        return model.mass_matrix(phase, theta)
    raise AssertionError(method)


ALL_METHODS = [
    "accelerations",
    "floor_reactions",
    "energy",
    "energy_terms",
    "points",
    "mass_matrix",
]
WITH_OMEGA = ["accelerations", "floor_reactions", "energy", "energy_terms"]
WITH_MOMENTS = ["accelerations", "floor_reactions"]
WITH_S = ["accelerations", "floor_reactions", "energy", "energy_terms", "points"]


@pytest.mark.parametrize("method", ALL_METHODS)
@pytest.mark.parametrize(
    ("value", "got"),
    [
        (THETA[:6], "(6,)"),
        (np.zeros(8), "(8,)"),
        (THETA.reshape(7, 1), "(7, 1)"),
        (np.zeros((0,)), "(0,)"),
        (1.0, "()"),
    ],
)
def test_theta_wrong_shape(method, value, got):
    with raises_value_error(re.escape(f"theta: expected shape (7,), got {got}")):
        call(method, theta=value)


@pytest.mark.parametrize("method", WITH_OMEGA)
def test_omega_wrong_shape(method):
    with raises_value_error(re.escape("omega: expected shape (7,), got (6,)")):
        call(method, omega=OMEGA[:6])


@pytest.mark.parametrize("method", WITH_MOMENTS)
def test_moments_wrong_shape(method):
    with raises_value_error(re.escape("moments: expected shape (6,), got (7,)")):
        call(method, moments=np.zeros(7))


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
@pytest.mark.parametrize(
    ("argument", "methods", "good"),
    [
        ("theta", ALL_METHODS, THETA),
        ("omega", WITH_OMEGA, OMEGA),
        ("moments", WITH_MOMENTS, MOMENTS),
    ],
)
def test_non_finite_arrays(argument, methods, good, bad):
    value = good.copy()
    value[2] = bad
    for method in methods:
        with raises_value_error(rf"^{argument}: must be finite, got .* at index 2$"):
            call(method, **{argument: value})


def test_non_numeric_array():
    with raises_value_error(r"^theta: expected an array of 7 real numbers, got list"):
        call("accelerations", theta=["a"] * 7)
    with raises_value_error(r"^moments: expected an array of 6 real numbers, got NoneType"):
        call("accelerations", moments=None)
    with raises_value_error("^omega: "):
        call("accelerations", omega=[[1, 2], [3]])  # ragged


# --- phase ----------------------------------------------------------------------------


@pytest.mark.parametrize("method", ALL_METHODS)
@pytest.mark.parametrize("phase", [0, 5, -1, 10**30])
def test_unknown_phase(method, phase):
    with raises_value_error("^phase: "):
        call(method, phase=phase)


@pytest.mark.parametrize("phase", [2.0, "2", None, True, [2]])
def test_phase_must_be_int(phase):
    with raises_value_error(r"^phase: expected an int 1–4, got "):
        call("accelerations", phase=phase)


def test_phase_accepts_numpy_int():
    np.testing.assert_array_equal(call("accelerations", phase=np.int64(2)), call("accelerations"))


# --- S --------------------------------------------------------------------------------


@pytest.mark.parametrize("method", WITH_S)
def test_s_required_in_phase1(method):
    with raises_value_error(r"^S: required in Phase 1"):
        call(method, phase=1)
    call(method, phase=1, S=S)  # and fine with it


@pytest.mark.parametrize("phase", [1, 2])
@pytest.mark.parametrize(
    ("value", "reason"),
    [
        (np.nan, "must be finite"),
        ("0.6", "expected a real number"),
        (True, "expected a real number"),
    ],
)
def test_s_bad_value(phase, value, reason):
    with raises_value_error(f"^S: {reason}"):
        call("accelerations", phase=phase, S=value)


def test_s_is_keyword_only():
    model = gaitdyn.OnyshkoWinter()
    with pytest.raises(TypeError):
        model.accelerations(1, THETA, OMEGA, MOMENTS, S)  # type: ignore[misc]


# --- params ---------------------------------------------------------------------------


def test_unknown_param_key():
    with raises_value_error("`mass`: unknown parameter") as info:
        gaitdyn.OnyshkoWinter({"m_h": 50.0, "mass": 70.0})
    assert "m_f" in str(info.value)  # lists the valid symbols


@pytest.mark.parametrize("key", ["m_f", "m_s", "m_t", "m_h"])
def test_negative_mass(key):
    with raises_value_error(rf"`{key}`: must be > 0, got -1"):
        gaitdyn.OnyshkoWinter({key: -1.0})


@pytest.mark.parametrize(
    ("params", "match"),
    [
        ({"I_h": float("nan")}, "`I_h`: must be finite"),
        ({"g": "9.81"}, "`g`: expected a real number, got str"),
        ({"g": None}, "`g`: expected a real number, got NoneType"),
        ({"B": True}, "`B`: expected a real number, got bool"),
        ({"f": -1.0}, "`f`: must be >= 0"),
        ({"beta": 3.0}, "`alpha`"),
        ({"C": 0.25}, "`C`: inconsistent foot triangle"),
        ({1: 2.0}, "^params: keys must be str, got int"),
    ],
)
def test_bad_param_values(params, match):
    with raises_value_error(match):
        gaitdyn.OnyshkoWinter(params)


def test_params_must_be_a_mapping():
    with pytest.raises(TypeError, match=r"^params: expected a dict"):
        gaitdyn.OnyshkoWinter([("m_h", 50.0)])  # type: ignore[arg-type]


# --- files ----------------------------------------------------------------------------


def test_missing_file_is_os_error(tmp_path):
    path = tmp_path / "nope.json"
    with pytest.raises(gaitdyn.GaitOSError) as info:
        gaitdyn.OnyshkoWinter.from_file(path)
    assert isinstance(info.value, FileNotFoundError) or info.value.errno == 2
    assert info.value.filename == str(path)


def test_malformed_file_is_value_error(tmp_path):
    path = tmp_path / "bad.json"
    path.write_text('{"B": 0.14,\n  "C": }')
    with raises_value_error(re.escape(str(path)) + ":2:"):
        gaitdyn.OnyshkoWinter.from_file(path)


def test_invalid_value_in_file(tmp_path):
    params = gaitdyn.OnyshkoWinter().params
    params["m_t"] = -2.0
    path = tmp_path / "p.json"
    path.write_text(json.dumps(params))
    with raises_value_error("`m_t`: must be > 0"):
        gaitdyn.OnyshkoWinter.from_file(path)
