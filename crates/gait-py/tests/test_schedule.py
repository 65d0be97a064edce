"""gaitdyn.MomentSchedule: constructors, JSON round trip, perturbations, evaluation."""

import numpy as np
import pytest

import gaitdyn

M = [-10.0, 5.0, -2.0, 2.0, -5.0, -50.0]


def test_constant_and_perturbed_follow_the_cli_grammar():
    base = gaitdyn.MomentSchedule.constant(M)
    assert base.kind == "constant"
    np.testing.assert_array_equal(base.at(0.1, 2), M)
    s = base.perturbed(["left_ankle:phase1:+20%"])
    assert s.kind == "perturbed"
    assert s.at(0.05, 1)[5] == -60.0
    assert s.at(0.30, 2, 0.2)[5] == -50.0
    assert base.at(0.05, 1)[5] == -50.0  # the original is unchanged


def test_bad_perturbation_names_the_index():
    base = gaitdyn.MomentSchedule.constant(M)
    with pytest.raises(gaitdyn.GaitValueError, match=r"^perturbations\[1\]: .*perturbation"):
        base.perturbed(["la:p1:+5%", "nonsense"])


def test_from_arrays_linear_and_cubic():
    t = np.linspace(0.0, 1.0, 5)
    rows = np.outer(t, np.arange(1.0, 7.0))
    s = gaitdyn.MomentSchedule.from_arrays(t, rows, interpolation="linear")
    np.testing.assert_allclose(s.at(0.5, 1), 0.5 * np.arange(1.0, 7.0))
    cubic = gaitdyn.MomentSchedule.from_arrays(t, rows)  # a straight line: the spline is exact
    np.testing.assert_allclose(cubic.at(0.3, 1), 0.3 * np.arange(1.0, 7.0), atol=1e-12)
    pct = gaitdyn.MomentSchedule.from_arrays(
        100 * t, rows, interpolation="linear", percent=True, step_time=2.0
    )
    np.testing.assert_allclose(pct.at(1.0, 1), 0.5 * np.arange(1.0, 7.0))


def test_from_arrays_errors():
    t = np.linspace(0.0, 1.0, 5)
    with pytest.raises(gaitdyn.GaitValueError, match=r"^moments: expected shape \(n, 6\)"):
        gaitdyn.MomentSchedule.from_arrays(t, np.zeros((5, 5)))
    with pytest.raises(gaitdyn.GaitValueError, match=r"^step_time: required"):
        gaitdyn.MomentSchedule.from_arrays(t, np.zeros((5, 6)), percent=True)
    with pytest.raises(gaitdyn.GaitValueError, match=r"^interpolation:"):
        gaitdyn.MomentSchedule.from_arrays(t, np.zeros((5, 6)), interpolation="quadratic")
    with pytest.raises(gaitdyn.GaitValueError, match="strictly increase"):
        gaitdyn.MomentSchedule.from_arrays(t[::-1], np.zeros((5, 6)))


def test_json_round_trip():
    t = np.linspace(0.0, 1.0, 5)
    s = gaitdyn.MomentSchedule.from_arrays(t, np.outer(t, np.ones(6))).perturbed(["ra:t0.1-0.2:+5Nm"])
    back = gaitdyn.MomentSchedule.from_json(s.to_json())
    assert back == s
    np.testing.assert_array_equal(back.at(0.15, 1), s.at(0.15, 1))
    with pytest.raises(gaitdyn.GaitValueError, match=r"^from_json: invalid schedule"):
        gaitdyn.MomentSchedule.from_json('{"kind": "constant", "moments": [1, 2]}')


def test_from_csv(tmp_path):
    path = tmp_path / "walk.csv"
    path.write_text(
        "t_s,M_ra_Nm,M_rk_Nm,M_rh_Nm,M_lh_Nm,M_lk_Nm,M_la_Nm\n0,0,0,0,0,0,0\n1,1,2,3,4,5,6\n"
    )
    s = gaitdyn.MomentSchedule.from_csv(path, interpolation="linear")
    np.testing.assert_allclose(s.at(0.5, 3), [0.5, 1, 1.5, 2, 2.5, 3])
    with pytest.raises(gaitdyn.GaitValueError, match="walk.csv"):
        gaitdyn.MomentSchedule.from_csv(path)  # 2 rows: too few for a cubic spline
    with pytest.raises(gaitdyn.GaitOSError):
        gaitdyn.MomentSchedule.from_csv(tmp_path / "missing.csv")


def test_perturbed_wants_a_list_and_says_so():
    schedule = gaitdyn.MomentSchedule.constant([0.0] * 6)
    with pytest.raises(TypeError, match=r"^perturbations: expected a list of str, got str "
                       r"\(wrap a single one in a list: \['la:p1:\+20%'\]\)"):
        schedule.perturbed("la:p1:+20%")
    with pytest.raises(TypeError, match=r"^perturbations\[1\]: expected a str, got int"):
        schedule.perturbed(["la:p1:+20%", 5])
    with pytest.raises(TypeError, match=r"^perturbations: expected a list of str, got int"):
        schedule.perturbed(5)
    assert schedule.perturbed(("la:p1:+20%",)).kind == "perturbed"  # any sequence
    sc = gaitdyn.Scenario.normal_walking()
    with pytest.raises(TypeError, match=r"^perturbations: expected a list of str, got str"):
        sc.with_perturbations("left_ankle:phase1:+20%")


def test_wrongly_typed_floats_name_the_argument(tmp_path):
    schedule = gaitdyn.MomentSchedule.constant([1.0] * 6)
    with pytest.raises(TypeError, match=r"^t: expected a real number, got str"):
        schedule.at("0.1", 1)
    with pytest.raises(TypeError, match=r"^phase_start: expected a real number, got str"):
        schedule.at(0.1, 1, "0")
    with pytest.raises(TypeError, match=r"^step_time: expected a real number or None, got str"):
        gaitdyn.MomentSchedule.from_arrays([0, 50, 100], np.zeros((3, 6)), percent=True,
                                           step_time="0.6")
    with pytest.raises(TypeError, match=r"^interpolation: expected a str, got int"):
        gaitdyn.MomentSchedule.from_arrays([0, 1], np.zeros((2, 6)), interpolation=3)
