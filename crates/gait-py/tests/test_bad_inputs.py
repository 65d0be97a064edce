"""The bad-input corpus (tests/bad_inputs/, manifest expected.toml) from Python: each bad input
raises the right class — GaitValueError for bad values, GaitOSError for a missing file,
TypeError for a wrong type — with a message naming the field; a sweep keeps going past a
variant with a malformed perturbation."""

import math
import sys
from pathlib import Path

import numpy as np
import pytest

import gaitdyn

CORPUS = Path(__file__).resolve().parents[3] / "tests" / "bad_inputs"

if sys.version_info >= (3, 11):
    import tomllib

    MANIFEST = tomllib.loads((CORPUS / "expected.toml").read_text(encoding="utf-8"))
else:  # pragma: no cover - the manifest needs tomllib (3.11+)
    MANIFEST = {}

needs_manifest = pytest.mark.skipif(
    not MANIFEST or not CORPUS.is_dir(), reason="needs tomllib (3.11+) and the repository's corpus"
)


def entries(table):
    return [pytest.param(e, id=e.get("file") or e.get("input") or e.get("field"))
            for e in MANIFEST.get(table, [])]  # fmt: skip


def expected_class(entry):
    return gaitdyn.GaitOSError if entry["kind"] == "Io" else gaitdyn.GaitValueError


def assert_message(entry, err):
    msg = str(err)
    if entry["kind"] == "Io":
        # OSError(errno, strerror, filename): the path is in `.filename`.
        assert Path(err.filename).name == Path(entry["file"]).name
        assert isinstance(err, OSError) and err.errno is not None
        return
    for fragment in entry.get("contains", []):
        assert fragment in msg, f"{fragment!r} not in {msg!r}"
    if entry.get("name"):
        assert entry["name"] in msg, msg
    if entry["kind"] == "Parse":
        # GaitError::Parse prints file:line:column: reason.
        assert f":{entry['line']}:{entry['column']}:" in msg, msg


# --- the manifest, entry by entry -----------------------------------------------------


@needs_manifest
@pytest.mark.parametrize("entry", entries("params"))
def test_params_file(entry):
    with pytest.raises(expected_class(entry)) as info:
        gaitdyn.OnyshkoWinter.from_file(CORPUS / entry["file"])
    assert_message(entry, info.value)
    assert isinstance(info.value, gaitdyn.GaitError)


@needs_manifest
@pytest.mark.parametrize("entry", entries("csv"))
def test_moment_csv(entry):
    with pytest.raises(expected_class(entry)) as info:
        gaitdyn.MomentSchedule.from_csv(
            CORPUS / entry["file"],
            interpolation=entry.get("interpolation", "linear"),
            step_time=entry.get("step_time"),
        )
    assert_message(entry, info.value)


@needs_manifest
@pytest.mark.parametrize("entry", entries("perturbation"))
def test_perturbation(entry):
    schedule = gaitdyn.MomentSchedule.constant([0.0] * 6)
    with pytest.raises(gaitdyn.GaitValueError) as info:
        schedule.perturbed([entry["input"]])
    msg = str(info.value)
    assert msg.startswith("perturbations[0]: "), msg
    for fragment in entry["contains"]:
        assert fragment in msg, f"{fragment!r} not in {msg!r}"


@needs_manifest
@pytest.mark.parametrize("entry", entries("initial"))
def test_initial_state(entry, synthetic):
    model, schedule, theta, omega, s = synthetic
    kwargs = {"theta": theta.copy(), "omega": omega.copy(), "S": s}
    if entry["field"] in ("theta", "omega"):
        kwargs[entry["field"]][entry["index"]] = entry["value"]
    elif entry["field"] == "S":
        kwargs["S"] = entry["value"]
    else:
        pytest.skip("t0 is not a Python argument")
    with pytest.raises(gaitdyn.GaitValueError) as info:
        model.simulate(schedule, kwargs["theta"], kwargs["omega"], S=kwargs["S"], t_max=0.3)
    msg = str(info.value)
    assert msg.startswith(f"{entry['field']}: "), msg
    assert "must be finite" in msg, msg
    if "index" in entry:
        assert f"index {entry['index']}" in msg, msg


# --- files --------------------------------------------------------------------------------


def test_missing_files_raise_gait_os_error(tmp_path):
    for call in (
        lambda p: gaitdyn.OnyshkoWinter.from_file(p),
        lambda p: gaitdyn.MomentSchedule.from_csv(p),
    ):
        path = tmp_path / "nowhere" / "missing.file"
        with pytest.raises(gaitdyn.GaitOSError) as info:
            call(path)
        assert isinstance(info.value, FileNotFoundError) or info.value.errno == 2
        assert info.value.filename == str(path)
        assert "No such file or directory" in str(info.value)


def test_a_directory_is_not_a_params_file(tmp_path):
    with pytest.raises(gaitdyn.GaitOSError):
        gaitdyn.OnyshkoWinter.from_file(tmp_path)


@pytest.mark.parametrize("path", [123, None, 4.5])
def test_path_of_wrong_type_is_a_type_error(path):
    with pytest.raises(TypeError):
        gaitdyn.OnyshkoWinter.from_file(path)
    with pytest.raises(TypeError):
        gaitdyn.MomentSchedule.from_csv(path)


# --- parameter dicts ----------------------------------------------------------------------


@pytest.mark.parametrize(
    ("params", "fragments"),
    [
        ({"m_s": -3.717}, ["`m_s`", "must be > 0"]),
        ({"I_h": float("nan")}, ["`I_h`", "must be finite, got NaN"]),
        ({"g": math.inf}, ["`g`", "must be finite"]),
        ({"f": -1.0}, ["`f`", "must be >= 0"]),
        ({"C": 0.25}, ["`C`", "inconsistent foot triangle"]),
        ({"alpha": 0.5}, ["`alpha`", "must lie in (beta, π)"]),
        ({"mass": 79.9}, ["`mass`", "unknown parameter"]),
        ({"m_h": "heavy"}, ["`m_h`", "expected a real number, got str"]),
        ({"m_h": None}, ["`m_h`", "got NoneType"]),
        ({1: 1.0}, ["params", "keys must be str"]),
    ],
)
def test_bad_parameter_values(params, fragments):
    with pytest.raises(gaitdyn.GaitValueError) as info:
        gaitdyn.OnyshkoWinter(params)
    assert isinstance(info.value, ValueError)
    for fragment in fragments:
        assert fragment in str(info.value), str(info.value)


@pytest.mark.parametrize("params", [[1.0, 2.0], "m_h=60", 3.0])
def test_params_of_wrong_type_is_a_type_error(params):
    with pytest.raises(TypeError, match=r"^params: expected a dict"):
        gaitdyn.OnyshkoWinter(params)


# --- simulation options -------------------------------------------------------------------


@pytest.fixture(scope="module")
def synthetic():
    schedule, theta, omega, s = gaitdyn._core._synthetic_step()
    return gaitdyn.OnyshkoWinter(), schedule, np.asarray(theta), np.asarray(omega), s


@pytest.mark.parametrize(
    ("options", "name", "fragment"),
    [
        ({"integrator": "rk4", "h": 0.0}, "h", "must be finite and > 0, got 0"),
        ({"integrator": "euler", "h": -1e-4}, "h", "got -0.0001"),
        ({"integrator": "dopri5_fixed", "h": 0.0}, "h", "got 0"),
        ({"rtol": 0.0}, "rtol", "must be finite and > 0"),
        ({"rtol": -1e-6}, "rtol", "got -0.000001"),
        ({"atol": 0.0}, "atol", "must be finite and > 0"),
        ({"t_max": 0.0}, "t_max", "must be finite and > 0, got 0"),
        ({"t_max": -0.5}, "t_max", "got -0.5"),
        ({"t_max": math.nan}, "t_max", "got NaN"),
        ({"record_dt": 0.0}, "recording.dt", "must be finite and > 0"),
        ({"integrator": "rk5"}, "integrator", "unknown integrator `rk5`"),
        ({"impact": "bounce"}, "impact", "bounce"),
        ({"phase": 5}, "phase", "5"),
    ],
)
def test_bad_options(synthetic, options, name, fragment):
    model, schedule, theta, omega, s = synthetic
    with pytest.raises(gaitdyn.GaitValueError) as info:
        model.simulate(schedule, theta, omega, S=s, **options)
    msg = str(info.value)
    assert msg.startswith(f"{name}: "), msg
    assert fragment in msg, msg


@pytest.mark.parametrize(
    ("options", "arg"),
    [({"t_max": "long"}, "t_max"), ({"rtol": [1e-6]}, "rtol"), ({"integrator": 4}, "integrator")],
)
def test_options_of_wrong_type_are_type_errors(synthetic, options, arg):
    model, schedule, theta, omega, s = synthetic
    with pytest.raises(TypeError):
        model.simulate(schedule, theta, omega, S=s, **options)


def test_schedule_of_wrong_type_is_a_type_error(synthetic):
    model, _, theta, omega, s = synthetic
    with pytest.raises(TypeError, match="MomentSchedule"):
        model.simulate("constant", theta, omega, S=s)


@pytest.mark.parametrize(
    ("theta", "fragment"),
    [
        (np.zeros(6), "theta: expected shape (7,), got (6,)"),
        ("abc", "theta: expected an array of 7 real numbers"),
    ],
)
def test_bad_state_arrays(synthetic, theta, fragment):
    model, schedule, _, omega, s = synthetic
    with pytest.raises(gaitdyn.GaitValueError) as info:
        model.simulate(schedule, theta, omega, S=s)
    assert fragment in str(info.value)


def test_perturbations_of_wrong_type_are_type_errors():
    schedule = gaitdyn.MomentSchedule.constant([0.0] * 6)
    with pytest.raises(TypeError):
        schedule.perturbed("la:p1:+20%")  # a str, not a list of str
    with pytest.raises(TypeError):
        schedule.perturbed([5])


# --- sweep --------------------------------------------------------------------------------


def test_sweep_marks_only_the_malformed_variant(synthetic):
    model, schedule, theta, omega, s = synthetic
    perturbations = [[], ["la:p1:+5%"], ["la:p1:20%"], ["rk:t0.05-0.1:+2Nm"], []]
    table = gaitdyn.sweep(model, schedule, theta, omega, S=s, perturbations=perturbations, t_max=0.5)
    status = list(table["status"])
    assert status == ["completed", "completed", "error", "completed", "completed"], status
    errors = list(table["error"])
    assert errors[2].startswith("perturbations[2][0]: "), errors[2]
    assert "bad change `20%`" in errors[2]
    assert [e for i, e in enumerate(errors) if i != 2] == [""] * 4
    assert math.isnan(table["t_LHS"][2]) and all(np.isfinite(np.delete(table["t_LHS"], 2)))


def test_sweep_with_a_bad_params_override_keeps_the_others(synthetic):
    model, schedule, theta, omega, s = synthetic
    table = gaitdyn.sweep(
        model, schedule, theta, omega, S=s, perturbations=[[], [], []],
        params=[None, {"m_s": -1.0}, {"mass": 1.0}], t_max=0.5,
    )  # fmt: skip
    assert list(table["status"]) == ["completed", "error", "error"]
    assert "`m_s`" in table["error"][1] and "`mass`" in table["error"][2]


def test_sweep_with_a_non_list_variant_is_an_error_row(synthetic):
    model, schedule, theta, omega, s = synthetic
    table = gaitdyn.sweep(model, schedule, theta, omega, S=s,
                          perturbations=[[], "la:p1:+5%"], t_max=0.5)  # fmt: skip
    assert list(table["status"]) == ["completed", "error"]
    assert "perturbations[1]" in table["error"][1]
