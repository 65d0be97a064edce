"""gaitdyn.sweep: rows in input order, bad variants as error rows, thread-count invariance."""

import numpy as np
import pytest

import gaitdyn
from gaitdyn import _core

FLOAT_COLUMNS = [
    "t_LTO", "t_RFF", "t_RHO", "t_LHS",
    "step_time", "step_length", "peak_vertical_grf", "final_theta",
]  # fmt: skip
COLUMNS = {"status", "reason", "error", *FLOAT_COLUMNS}


@pytest.fixture(scope="module")
def step():
    return _core._synthetic_step()


def _variants(n=200):
    perts = [[f"left_ankle:phase1:{k:+d}%"] for k in range(-(n // 2), n - n // 2)]
    perts[0] = []  # unperturbed
    perts[10] = ["left_ankle:phase9:+20%"]  # malformed window
    perts[20] = ["nonsense"]
    params = [None] * n
    params[30] = {"m_h": -1.0}
    params[40] = {"m_h": 50.0}
    return perts, params


def _run(model, step, threads, progress=None):
    schedule, theta, omega, S = step
    perts, params = _variants()
    return gaitdyn.sweep(
        model, schedule, theta, omega, S=S, perturbations=perts, params=params,
        threads=threads, progress=progress,
    )  # fmt: skip


@pytest.fixture(scope="module")
def table(model, step):
    return _run(model, step, threads=1)


def test_rows_and_error_rows(table):
    assert set(table) == COLUMNS
    assert all(len(table[c]) == 200 for c in COLUMNS)
    assert table["final_theta"].shape == (200, 7)
    errors = {i for i, e in enumerate(table["error"]) if e}
    assert errors == {10, 20, 30}
    for i in errors:
        assert table["status"][i] == "error"
        assert np.isnan(table["step_time"][i])
    assert "perturbations[10][0]" in table["error"][10]
    assert "perturbations[20][0]" in table["error"][20]
    assert "m_h" in table["error"][30]
    assert set(table["status"]) - {"error"} <= {"completed", "fell", "diverged", "time_limit"}


def test_unperturbed_row_matches_simulate(model, step, table):
    schedule, theta, omega, S = step
    r = model.simulate(schedule, theta, omega, S=S, rtol=1e-6, atol=1e-9, record_dt=None)
    assert table["status"][0] == r.status == "completed"
    assert table["t_LHS"][0] == r.summary["step_time"] == table["step_time"][0]
    lto = next(e["t"] for e in r.events if e["name"] == "LTO")
    assert table["t_LTO"][0] == lto


def test_thread_count_does_not_change_results(model, step, table):
    two = _run(model, step, threads=2)
    for c in FLOAT_COLUMNS:
        assert np.array_equal(table[c], two[c], equal_nan=True), c
    for c in ("status", "reason", "error"):
        assert list(table[c]) == list(two[c]), c


def test_progress_reports_increasing_counts(model, step):
    calls = []
    _run(model, step, threads=2, progress=lambda done, total: calls.append((done, total)))
    done = [d for d, _ in calls]
    assert done == sorted(done) and len(set(done)) == len(done)
    assert calls[-1] == (200, 200)
    assert all(total == 200 for _, total in calls)


def test_progress_exception_stops_the_sweep(model, step):
    def stop(done, total):
        raise RuntimeError("stop")

    with pytest.raises(RuntimeError, match="stop"):
        _run(model, step, threads=1, progress=stop)


def test_shared_inputs_raise(model, step):
    schedule, theta, omega, S = step
    with pytest.raises(gaitdyn.GaitValueError, match=r"^S: required"):
        gaitdyn.sweep(model, schedule, theta, omega, perturbations=[[]])
    with pytest.raises(gaitdyn.GaitValueError, match=r"^params: 1 entries but 2"):
        gaitdyn.sweep(model, schedule, theta, omega, S=S, perturbations=[[], []], params=[{}])
    with pytest.raises(gaitdyn.GaitValueError, match=r"^threads:"):
        gaitdyn.sweep(model, schedule, theta, omega, S=S, perturbations=[[]], threads=0)
    with pytest.raises(gaitdyn.GaitValueError, match=r"^perturbations:"):
        gaitdyn.sweep(model, schedule, theta, omega, S=S, perturbations="la:p1:+5%")


def test_empty_sweep(model, step):
    schedule, theta, omega, S = step
    out = gaitdyn.sweep(model, schedule, theta, omega, S=S, perturbations=[])
    assert all(len(v) == 0 for v in out.values())
    assert out["final_theta"].shape == (0, 7)


def test_ctrl_c_returns_the_finished_rows_and_marks_the_rest(step):
    """SIGINT during a long sweep: it returns, finished rows intact, the rest "interrupted"."""
    import os
    import signal
    import threading

    schedule, theta, omega, S = step
    n = 4000  # ≈ 1.5 ms each: several seconds in all, the signal comes after 0.3 s
    perts = [[f"left_ankle:phase1:{k % 40 - 20:+d}%"] for k in range(n)]
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    try:
        table = gaitdyn.sweep(
            gaitdyn.OnyshkoWinter(), schedule, theta, omega, S=S, perturbations=perts, threads=1
        )
    finally:
        timer.cancel()
    status = list(table["status"])
    assert len(status) == n
    assert "interrupted" in status, "the sweep finished before the signal"
    first = status.index("interrupted")
    assert first > 0 and all(s == "interrupted" for s in status[first:])
    assert all(s != "interrupted" for s in status[:first])
    assert all("interrupted" in e for e in table["error"][first:])


def test_limits_give_aborted_rows_not_exceptions(model, step):
    schedule, theta, omega, S = step
    perts = [[], ["left_ankle:phase1:+10%"]]
    t = gaitdyn.sweep(
        model, schedule, theta, omega, S=S, perturbations=perts, wall_clock_budget=1e-9
    )
    assert list(t["status"]) == ["aborted", "aborted"]
    assert all("wall-clock budget" in r for r in t["reason"])
    assert list(t["error"]) == ["", ""]
    t = gaitdyn.sweep(model, schedule, theta, omega, S=S, perturbations=perts, max_events=2)
    assert list(t["status"]) == ["aborted", "aborted"]
    assert all("event chattering" in r for r in t["reason"])
    with pytest.raises(gaitdyn.GaitValueError, match=r"^max_events: must be ≥ 1"):
        gaitdyn.sweep(model, schedule, theta, omega, S=S, perturbations=perts, max_events=0)


def test_wrongly_typed_keywords_name_the_argument(model, step):
    schedule, theta, omega, S = step
    for kwargs, message in (
        ({"rtol": "x"}, "^rtol: expected a real number, got str"),
        ({"t_max": None}, "^t_max: expected a real number, got NoneType"),
        ({"threads": "2"}, "^threads: expected an int ≥ 0, got str"),
        ({"wall_clock_budget": "1"}, "^wall_clock_budget: expected a real number or None"),
    ):
        with pytest.raises(TypeError, match=message):
            gaitdyn.sweep(
                model, schedule, theta, omega, S=S, perturbations=[[]], **kwargs
            )
