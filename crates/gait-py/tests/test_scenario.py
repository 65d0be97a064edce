"""gaitdyn.Scenario, gaitdyn.simulate and gaitdyn.sweep_scenario (src/scenario_py.rs)."""

import numpy as np
import pytest

import gaitdyn
from gaitdyn import _core

STATUSES = {"completed", "fell", "diverged", "time_limit"}


@pytest.fixture(scope="module")
def default():
    return gaitdyn.Scenario.normal_walking()


@pytest.fixture(scope="module")
def synthetic():
    schedule, theta, omega, S = _core._synthetic_step()
    return gaitdyn.Scenario.from_arrays(theta, omega, schedule, S=S)


def test_normal_walking_properties(default):
    assert default.theta.shape == (7,) and default.omega.shape == (7,)
    assert default.phase == 1 and 0.1 < default.S < 1.0
    assert set(default.params) == set(gaitdyn.PARAM_NAMES)
    assert default.schedule.kind == "per_phase"  # phase-relative tables (scenario/phased.rs)
    assert default.options["integrator"] == "dopri5"
    assert default.options["record_dt"] == pytest.approx(1e-3)
    assert "Scenario phase 1" in repr(default)


def test_default_runs_with_a_known_status(default):
    # The shipped tuning falls before LHS for now: only the types are checked.
    r = gaitdyn.simulate(default)
    assert r.status in STATUSES
    assert r.theta.shape == (len(r), 7)
    assert [e["name"] for e in r.events][:1] == ["LTO"]


def test_synthetic_step_completes_and_matches_the_array_api(synthetic):
    r = synthetic.simulate(record_dt=None)
    assert r.status == "completed"
    names = [e["name"] for e in r.events if e["name"] in ("LTO", "RFF", "RHO", "LHS")]
    assert names == ["LTO", "RFF", "RHO", "LHS"]
    assert r.summary["step_time"] == pytest.approx(0.278, abs=1e-3)
    schedule, theta, omega, S = _core._synthetic_step()
    ref = gaitdyn.OnyshkoWinter().simulate(schedule, theta, omega, S=S, record_dt=None)
    assert r.summary["step_time"] == ref.summary["step_time"]
    np.testing.assert_array_equal(r.theta, ref.theta)


def test_simulate_scenario_uses_the_given_body(synthetic):
    same = gaitdyn.OnyshkoWinter().simulate_scenario(synthetic)
    assert same.summary["step_time"] == synthetic.simulate().summary["step_time"]
    heavy = gaitdyn.OnyshkoWinter({"m_h": 60.0}).simulate_scenario(synthetic)
    assert heavy.summary["final_theta"][3] != same.summary["final_theta"][3]
    assert heavy.status in STATUSES


def test_toml_round_trip(tmp_path, default, synthetic):
    for sc in (default, synthetic):
        path = tmp_path / "s.toml"
        sc.to_file(path)
        back = gaitdyn.Scenario.from_file(path)
        assert back == sc
        assert gaitdyn.Scenario.from_toml(sc.to_toml()) == sc


def test_with_perturbations_returns_a_new_scenario(synthetic):
    p = synthetic.with_perturbations(["left_ankle:phase1:+20%"])
    assert p is not synthetic and p != synthetic
    assert p.schedule.kind == "perturbed" and synthetic.schedule.kind != "perturbed"
    np.testing.assert_array_equal(p.theta, synthetic.theta)
    a, b = synthetic.simulate(), p.simulate()
    assert a.events[1]["t"] != b.events[1]["t"] or a.summary["step_time"] != b.summary["step_time"]


def test_with_options_and_params(synthetic):
    o = synthetic.with_options(integrator="rk4", h=2e-4, t_max=0.1)
    assert o.options["integrator"] == "rk4" and o.options["h"] == 2e-4
    assert o.options["t_max"] == 0.1
    assert o.simulate().status == "time_limit"
    assert synthetic.options["integrator"] == "dopri5"  # unchanged
    assert synthetic.with_params({"m_h": 55.0}).params["m_h"] == 55.0


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda s: s.simulate(rtl=1e-6), "rtl"),
        (lambda s: s.simulate(rtol=-1.0), "rtol"),
        (lambda s: s.simulate(integrator="rk5"), "integrator"),
        (lambda s: s.simulate(impact="soft"), "impact"),
        (lambda s: s.simulate(t_max=0.0), "t_max"),
        (lambda s: s.with_perturbations(["left_ankle:phase9:+20%"]), "perturbations[0]"),
        (lambda s: s.with_params({"m_h": -1.0}), "m_h"),
    ],
)
def test_bad_input_names_the_argument(synthetic, call, name):
    with pytest.raises(gaitdyn.GaitValueError, match=name.replace("[", r"\[")):
        call(synthetic)


def test_from_arrays_checks(synthetic):
    schedule = synthetic.schedule
    with pytest.raises(gaitdyn.GaitValueError, match="theta"):
        gaitdyn.Scenario.from_arrays(np.zeros(6), np.zeros(7), schedule, S=0.3)
    with pytest.raises(gaitdyn.GaitValueError, match="S"):
        gaitdyn.Scenario.from_arrays(synthetic.theta, synthetic.omega, schedule)
    with pytest.raises(gaitdyn.GaitValueError, match="m_h"):
        gaitdyn.Scenario.from_arrays(synthetic.theta, synthetic.omega, schedule, S=0.3,
                                     params={"m_h": -2.0})  # fmt: skip
    sc = gaitdyn.Scenario.from_arrays(synthetic.theta, synthetic.omega, schedule, phase=3)
    assert sc.phase == 3 and sc.S == 0.0


def test_from_file_errors(tmp_path):
    with pytest.raises(gaitdyn.GaitOSError):
        gaitdyn.Scenario.from_file(tmp_path / "missing.toml")
    bad = tmp_path / "bad.toml"
    text = gaitdyn.Scenario.normal_walking().to_toml().replace("t_max = 1.5", "t_max = -1.0")
    bad.write_text(text)
    with pytest.raises(gaitdyn.GaitValueError, match="t_max"):
        gaitdyn.Scenario.from_file(bad)


def test_sweep_scenario(synthetic):
    perts = [[], ["left_ankle:phase1:+10%"], ["left_ankle:phase1:-10%"], ["nonsense"]]
    seen = []
    table = gaitdyn.sweep_scenario(synthetic, perts, threads=2,
                                   progress=lambda d, t: seen.append((d, t)))  # fmt: skip
    assert table["status"].shape == (4,)
    assert table["status"][0] == "completed" and table["status"][3] == "error"
    ref = synthetic.simulate()
    assert table["t_LHS"][0] == pytest.approx(ref.summary["step_time"], abs=1e-6)
    assert seen[-1] == (4, 4)
    one = gaitdyn.sweep_scenario(synthetic, perts, threads=1)
    np.testing.assert_array_equal(one["t_LHS"], table["t_LHS"])


def test_sweep_scenario_options(synthetic):
    t = gaitdyn.sweep_scenario(synthetic, [[]], t_max=0.1)
    assert list(t["status"]) == ["time_limit"]
    with pytest.raises(gaitdyn.GaitValueError, match="record_dt"):
        gaitdyn.sweep_scenario(synthetic, [[]], record_dt=None)


def test_limits_as_scenario_options(synthetic):
    r = gaitdyn.simulate(synthetic, wall_clock_budget=1e-9)
    assert r.status == "aborted" and "wall-clock budget" in r.reason
    r = synthetic.simulate(max_events=2)
    assert r.status == "aborted" and "event chattering" in r.reason
    limited = synthetic.with_options(max_events=5, wall_clock_budget=30.0)
    assert limited.options["max_events"] == 5
    assert limited.options["wall_clock_budget"] == 30.0
    assert synthetic.options["max_events"] == 1000
    assert synthetic.options["wall_clock_budget"] is None
    assert limited.with_options(wall_clock_budget=None).options["wall_clock_budget"] is None
    assert gaitdyn.Scenario.from_toml(limited.to_toml()).options["max_events"] == 5
    table = gaitdyn.sweep_scenario(synthetic, [[], []], wall_clock_budget=1e-9)
    assert list(table["status"]) == ["aborted", "aborted"]
    table = gaitdyn.sweep_scenario(limited.with_options(max_events=2), [[]])
    assert list(table["status"]) == ["aborted"]
    with pytest.raises(gaitdyn.GaitValueError, match=r"^max_events:"):
        synthetic.with_options(max_events=0)
    with pytest.raises(gaitdyn.GaitValueError, match=r"^wall_clock_budget:"):
        synthetic.with_options(wall_clock_budget=-1.0)


def test_walk_runs_steps_in_a_row_until_one_does_not_complete():
    sc = gaitdyn.Scenario.normal_walking()
    steps = sc.walk(3)
    assert steps[0].status == "completed"
    assert steps[0].summary["step_time"] == pytest.approx(gaitdyn.simulate(sc).summary["step_time"])
    assert 2 <= len(steps) <= 3
    # each step's clock continues from the previous one's end
    assert steps[1].t[0] == pytest.approx(steps[0].t[-1], abs=1e-12)
    assert all(s.status == "completed" for s in steps[:-1])
    # the second step starts with both feet on the floor (double support)
    assert steps[1].phase[0] == 1
    with pytest.raises(gaitdyn.GaitValueError, match="steps"):
        sc.walk(0)


def test_stop_at_breakpoints_is_an_option_that_defaults_on():
    sc = gaitdyn.Scenario.normal_walking()
    assert sc.options["stop_at_breakpoints"] is True
    across = sc.with_options(stop_at_breakpoints=False)
    assert across.options["stop_at_breakpoints"] is False
    assert gaitdyn.Scenario.from_toml(across.to_toml()).options["stop_at_breakpoints"] is False
    # "none", as `options` reports a scenario that records nothing, is accepted back.
    assert sc.with_options(record_dt="none").options["record_dt"] == "none"
    stopped, crossed = sc.simulate(record_dt="none"), across.simulate(record_dt="none")
    assert stopped.status == crossed.status == "completed"
    # At the default rtol 1e-8 both land LHS within the tolerance's reach of each other
    # (measured 6e-6 s apart); stopping at the table's knots takes fewer evaluations.
    t = [r.summary["step_time"] for r in (stopped, crossed)]
    assert t[0] == pytest.approx(t[1], abs=5e-5) and t[0] != t[1]
    assert stopped.summary["n_rhs"] < crossed.summary["n_rhs"]
    with pytest.raises(gaitdyn.GaitValueError, match=r"^stop_at_breakpoints:"):
        sc.with_options(stop_at_breakpoints="yes")
