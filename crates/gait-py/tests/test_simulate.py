"""OnyshkoWinter.simulate / make_consistent and gaitdyn.Result, on gait-core's synthetic step."""

import csv

import numpy as np
import pytest

import gaitdyn
from gaitdyn import _core


@pytest.fixture(scope="module")
def step():
    return _core._synthetic_step()


@pytest.fixture(scope="module")
def result(model, step):
    schedule, theta, omega, S = step
    return model.simulate(schedule, theta, omega, S=S)


def _transitions(events):
    return [e["name"] for e in events if not e["name"].startswith(("RIGHT_", "LEFT_"))]


def test_synthetic_step_completes_through_all_transitions(result):
    assert result.status == "completed"
    assert result.reason == ""
    assert _transitions(result.events) == ["LTO", "RFF", "RHO", "LHS"]
    times = [e["t"] for e in result.events]
    assert times == sorted(times)
    lhs = result.events[-1]
    assert lhs["name"] == "LHS" and lhs["percent"] == pytest.approx(100.0)
    assert (lhs["phase_before"], lhs["phase_after"]) == (4, 4)
    assert result.summary["step_time"] == pytest.approx(0.278, abs=2e-3)


def test_arrays_have_consistent_shapes(result):
    n = len(result.t)
    assert n == len(result) > 100
    assert result.theta.shape == result.omega.shape == result.alpha.shape == (n, 7)
    assert result.phase.shape == (n,) and result.phase.dtype == np.int64
    # Phase 3 lasts 0 s in this fixture (RFF and RHO coincide), so it may have no sample.
    assert {1, 2, 4} <= set(np.unique(result.phase).tolist()) <= {1, 2, 3, 4}
    assert np.all(np.diff(result.phase) >= 0)
    assert result.moments.shape == (n, 6)
    assert result.grf.shape == result.energy.shape == (n, 4)
    assert set(result.points) == set(gaitdyn.POINT_NAMES)
    assert all(p.shape == (n, 2) for p in result.points.values())
    assert np.all(np.isfinite(result.energy))
    np.testing.assert_allclose(result.energy[:, 3], result.energy[:, :3].sum(axis=1))
    assert np.all(np.diff(result.t) >= 0)
    np.testing.assert_array_equal(result.summary["final_theta"], result.theta[-1])
    assert not result.theta.flags.writeable  # cached: copy before changing


def test_arrays_agree_with_the_point_functions(model, result, step):
    S = step[3]
    i = len(result.t) // 10
    phase = int(result.phase[i])
    expected = model.points(phase, result.theta[i], S=S)
    for name, xy in expected.items():
        np.testing.assert_allclose(result.points[name][i], xy, atol=1e-12)


def test_to_csv_writes_units_and_one_row_per_sample(result, tmp_path):
    path = tmp_path / "step.csv"
    result.to_csv(path)
    with path.open() as f:
        rows = list(csv.reader(f))
    header = rows[0]
    assert header[:3] == ["t_s", "phase", "theta1_rad"]
    assert "M_la_Nm" in header and "total_J" in header
    assert len(rows) - 1 == len(result.t)
    np.testing.assert_allclose([float(r[0]) for r in rows[1:]], result.t)


def test_to_pandas_has_the_csv_columns(result, tmp_path):
    pd = pytest.importorskip("pandas")
    df = result.to_pandas()
    path = tmp_path / "step.csv"
    result.to_csv(path)
    assert list(df.columns) == list(pd.read_csv(path).columns)
    assert len(df) == len(result.t)
    np.testing.assert_array_equal(df["theta2_rad"].to_numpy(), result.theta[:, 1])


def test_zero_moments_fall(model, step):
    _, theta, omega, S = step
    r = model.simulate(gaitdyn.MomentSchedule.constant(np.zeros(6)), theta, omega, S=S)
    assert r.status == "fell"
    assert r.reason
    assert r.summary["status"] == "fell"
    assert "status fell" in r.event_table()


def test_options_are_checked(model, step):
    schedule, theta, omega, S = step
    with pytest.raises(gaitdyn.GaitValueError, match=r"^S: required in Phase 1"):
        model.simulate(schedule, theta, omega)
    with pytest.raises(gaitdyn.GaitValueError, match=r"^integrator: unknown integrator"):
        model.simulate(schedule, theta, omega, S=S, integrator="leapfrog")
    with pytest.raises(gaitdyn.GaitValueError, match=r"^impact:"):
        model.simulate(schedule, theta, omega, S=S, impact="bounce")
    with pytest.raises(gaitdyn.GaitValueError, match=r"^t_max:"):
        model.simulate(schedule, theta, omega, S=S, t_max=-1.0)


def test_fixed_step_rk4_and_step_recording(model, step):
    schedule, theta, omega, S = step
    r = model.simulate(schedule, theta, omega, S=S, integrator="rk4", h=1e-4, record_dt=None)
    assert r.status == "completed"
    assert r.summary["step_time"] == pytest.approx(0.278, abs=5e-3)


def test_make_consistent(model, step):
    _, theta, omega, S = step
    th, om, s, report = model.make_consistent(theta + 1e-3, omega)
    assert th.shape == om.shape == (7,)
    assert s == report["S"]
    assert report["max_delta_theta"] < 1e-2
    assert max(report["residual"]) < 1e-8
    np.testing.assert_allclose(theta + 1e-3 + report["delta_theta"], th)


# --- lazy arrays -----------------------------------------------------------------------


def test_arrays_are_built_once_and_cached(model, step):
    """The Result builds its arrays on first access; later reads return the same object, and
    a fresh result's arrays equal those of a result whose arrays were read at once."""
    schedule, theta, omega, S = step
    a = model.simulate(schedule, theta, omega, S=S)
    assert a.status == "completed" and a.summary["n_rhs"] > 0  # no array read yet
    b = model.simulate(schedule, theta, omega, S=S)
    for name in ("t", "phase", "theta", "omega", "alpha", "moments", "grf", "hip_spring",
                 "energy"):
        first = getattr(a, name)
        assert getattr(a, name) is first, name
        assert not first.flags.writeable, name
        assert np.array_equal(first, getattr(b, name), equal_nan=True), name
    assert a.points is a.points
    assert set(a.points) == set(gaitdyn.POINT_NAMES)
    for p in gaitdyn.POINT_NAMES:
        assert np.array_equal(a.points[p], b.points[p])


def test_derived_arrays_agree_with_the_model(model, result, step):
    """θ̈ of recorded samples is the model's accelerations at that state and moment."""
    for i in (len(result.t) // 10, len(result.t) // 2):
        phase = int(result.phase[i])
        qdd = model.accelerations(
            phase, result.theta[i], result.omega[i], result.moments[i], S=step[3]
        )
        assert np.allclose(qdd, result.alpha[i], rtol=1e-12, atol=1e-9)


def test_to_pandas_before_any_array_access(model, step):
    pytest.importorskip("pandas")
    schedule, theta, omega, S = step
    r = model.simulate(schedule, theta, omega, S=S)
    df = r.to_pandas()
    assert len(df) == len(r) and np.array_equal(df.iloc[:, 0].to_numpy(), r.t)


# --- limits: max_events, wall_clock_budget ---------------------------------------------


def test_max_events_and_wall_clock_budget_end_the_step_as_aborted(model, step):
    schedule, theta, omega, S = step
    r = model.simulate(schedule, theta, omega, S=S, max_events=2)
    assert r.status == "aborted" and "event chattering" in r.reason
    assert "aborted" in repr(r)
    r = model.simulate(schedule, theta, omega, S=S, wall_clock_budget=1e-9)
    assert r.status == "aborted" and "wall-clock budget" in r.reason
    assert r.summary["status"] == "aborted"
    r = model.simulate(schedule, theta, omega, S=S, max_events=1000, wall_clock_budget=60.0)
    assert r.status == "completed"


def test_limits_are_checked(model, step):
    schedule, theta, omega, S = step
    with pytest.raises(gaitdyn.GaitValueError, match=r"^max_events: must be ≥ 1"):
        model.simulate(schedule, theta, omega, S=S, max_events=0)
    with pytest.raises(gaitdyn.GaitValueError, match=r"^max_events: must be ≥ 0, got -3"):
        model.simulate(schedule, theta, omega, S=S, max_events=-3)
    with pytest.raises(gaitdyn.GaitValueError, match=r"^wall_clock_budget: must be finite and > 0"):
        model.simulate(schedule, theta, omega, S=S, wall_clock_budget=0.0)
    with pytest.raises(TypeError, match=r"^wall_clock_budget: expected a real number or None"):
        model.simulate(schedule, theta, omega, S=S, wall_clock_budget="1s")
    with pytest.raises(TypeError, match=r"^max_events: expected an int ≥ 0, got float"):
        model.simulate(schedule, theta, omega, S=S, max_events=2.5)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"rtol": "tight"}, r"^rtol: expected a real number, got str"),
        ({"atol": None}, r"^atol: expected a real number, got NoneType"),
        ({"h": [1e-4]}, r"^h: expected a real number, got list"),
        ({"t_max": True}, r"^t_max: expected a real number, got bool"),
        ({"record_dt": "1ms"}, r"^record_dt: expected a real number or None, got str"),
        ({"integrator": 4}, r"^integrator: expected a str, got int"),
        ({"impact": None}, r"^impact: expected a str, got NoneType"),
    ],
)
def test_wrongly_typed_keywords_name_the_argument(model, step, kwargs, message):
    schedule, theta, omega, S = step
    with pytest.raises(TypeError, match=message):
        model.simulate(schedule, theta, omega, S=S, **kwargs)
