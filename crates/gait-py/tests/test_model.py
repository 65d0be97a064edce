"""gaitdyn.OnyshkoWinter (src/model.rs): shapes, structure and invariants of each method."""

import math

import numpy as np
import pytest

import gaitdyn

from conftest import S

PHASES = [1, 2, 3, 4]
TABLE_A1 = {
    "B": 0.140, "C": 0.189, "A": 0.116, "m_f": 1.159, "I_f": 0.010, "alpha": 2.621,
    "beta": 0.967, "gamma": 0.310, "D": 0.247, "E": 0.188, "m_s": 3.717, "I_s": 0.064,
    "F": 0.227, "G": 0.173, "m_t": 7.994, "I_t": 0.133, "H": 0.325, "m_h": 54.2,
    "I_h": 3.591, "S_k": 274_400.0, "f": 1_000.0, "g": 9.807,
}  # fmt: skip


def s_for(phase):
    return S if phase == 1 else None


# --- module ---------------------------------------------------------------------------


def test_module_constants():
    assert gaitdyn.MOMENT_NAMES == ("M_ra", "M_rk", "M_rh", "M_lh", "M_lk", "M_la")
    assert gaitdyn.PARAM_NAMES == tuple(TABLE_A1)
    assert len(gaitdyn.POINT_NAMES) == 17
    assert {"right_heel", "right_ankle", "left_toe", "hat_cg"} <= set(gaitdyn.POINT_NAMES)
    assert isinstance(gaitdyn.__version__, str) and gaitdyn.__version__.count(".") == 2


def test_all_is_exported():
    for name in gaitdyn.__all__:
        assert hasattr(gaitdyn, name), name
    assert gaitdyn.OnyshkoWinter.__module__ == "gaitdyn"


# --- params ---------------------------------------------------------------------------


def test_default_params_are_table_a1(model):
    assert list(model.params) == list(TABLE_A1)
    assert model.params == pytest.approx(TABLE_A1)
    assert gaitdyn.OnyshkoWinter(None).params == model.params
    assert model.total_mass == pytest.approx(79.9, abs=0.05)
    assert repr(model) == "OnyshkoWinter()"


def test_missing_keys_default_to_table_a1():
    m = gaitdyn.OnyshkoWinter({"m_h": 60.0, "g": 9.81})
    expected = dict(TABLE_A1, m_h=60.0, g=9.81)
    assert m.params == pytest.approx(expected)
    assert repr(m) == "OnyshkoWinter({'m_h': 60.0, 'g': 9.81})"


def test_params_accept_ints_and_numpy_scalars():
    m = gaitdyn.OnyshkoWinter({"m_h": 60, "S_k": np.float32(1e5), "f": np.int64(0)})
    assert m.params["m_h"] == 60.0 and isinstance(m.params["m_h"], float)
    assert m.params["f"] == 0.0


def test_params_is_a_copy(model):
    p = model.params
    p["m_h"] = -1.0
    assert model.params["m_h"] == TABLE_A1["m_h"]


def test_params_round_trip_through_constructor(model):
    assert gaitdyn.OnyshkoWinter(model.params).params == model.params


def test_from_file(tmp_path, model):
    import json

    path = tmp_path / "params.json"
    path.write_text(json.dumps(dict(TABLE_A1, m_h=50.0)))
    m = gaitdyn.OnyshkoWinter.from_file(path)
    assert m.params["m_h"] == 50.0
    assert gaitdyn.OnyshkoWinter.from_file(str(path)).params == m.params


# --- accelerations --------------------------------------------------------------------


@pytest.mark.parametrize("phase", PHASES)
def test_accelerations_shape_and_finite(model, theta, omega, moments, phase):
    qdd = model.accelerations(phase, theta, omega, moments, S=s_for(phase))
    assert isinstance(qdd, np.ndarray)
    assert qdd.shape == (7,) and qdd.dtype == np.float64
    assert np.all(np.isfinite(qdd))


def test_phase3_ignores_theta1_and_has_zero_qdd1(model, theta, omega, moments):
    qdd = model.accelerations(3, theta, omega, moments)
    assert qdd[0] == 0.0
    other = theta.copy()
    other[0] += 0.4
    omega2 = omega.copy()
    omega2[0] = 7.0
    np.testing.assert_array_equal(model.accelerations(3, other, omega2, moments), qdd)


def test_accelerations_accept_sequences_and_other_dtypes(model, theta, omega, moments):
    ref = model.accelerations(2, theta, omega, moments)
    as_lists = model.accelerations(2, theta.tolist(), tuple(omega), list(moments))
    np.testing.assert_array_equal(as_lists, ref)
    # int moments, float32 arrays and a non-contiguous view are coerced to float64.
    zeros = model.accelerations(2, theta, omega, [0, 0, 0, 0, 0, 0])
    np.testing.assert_array_equal(zeros, model.accelerations(2, theta, omega, np.zeros(6)))
    strided = np.empty(14)
    strided[::2] = theta
    np.testing.assert_array_equal(model.accelerations(2, strided[::2], omega, moments), ref)
    f32 = model.accelerations(2, theta.astype(np.float32), omega, moments)
    np.testing.assert_allclose(f32, ref, rtol=1e-4, atol=1e-4)


def test_accelerations_do_not_modify_inputs(model, theta, omega, moments):
    before = (theta.copy(), omega.copy(), moments.copy())
    model.accelerations(1, theta, omega, moments, S=S)
    for a, b in zip(before, (theta, omega, moments)):
        np.testing.assert_array_equal(a, b)


def test_s_is_ignored_outside_phase1(model, theta, omega, moments):
    np.testing.assert_array_equal(
        model.accelerations(2, theta, omega, moments, S=0.3),
        model.accelerations(2, theta, omega, moments),
    )


def test_phase1_depends_on_s(model, theta, omega, moments):
    a = model.accelerations(1, theta, omega, moments, S=0.60)
    b = model.accelerations(1, theta, omega, moments, S=0.61)
    assert not np.array_equal(a, b)


# (distal, proximal) segment of each joint, 0-based θ index, in MOMENT_NAMES order.
JOINTS = [(0, 1), (1, 2), (2, 3), (4, 3), (5, 4), (6, 5)]


@pytest.mark.parametrize("phase", PHASES)
def test_accelerations_solve_with_mass_matrix(model, theta, omega, phase):
    """b is affine in the moments, +M on the distal and −M on the proximal segment, so
    mass_matrix · (θ̈(e_j) − θ̈(0)) must be e_distal − e_proximal for each joint j."""
    s = s_for(phase)
    base = model.accelerations(phase, theta, omega, np.zeros(6), S=s)
    a = model.mass_matrix(phase, theta)
    for j, (distal, proximal) in enumerate(JOINTS):
        unit = np.zeros(6)
        unit[j] = 1.0
        qdd = model.accelerations(phase, theta, omega, unit, S=s)
        expected = np.zeros(7)
        expected[distal] += 1.0
        expected[proximal] -= 1.0
        if phase == 3:  # the right foot is held: no equation for θ1
            expected[0] = 0.0
        np.testing.assert_allclose(a @ (qdd - base), expected, atol=1e-9, err_msg=f"joint {j}")


# --- mass matrix ----------------------------------------------------------------------


@pytest.mark.parametrize("phase", PHASES)
def test_mass_matrix_symmetric_positive_definite(model, theta, phase):
    a = model.mass_matrix(phase, theta)
    assert a.shape == (7, 7) and a.dtype == np.float64
    np.testing.assert_allclose(a, a.T, rtol=0, atol=1e-12)
    if phase == 3:
        assert np.all(a[0, :] == 0) and np.all(a[:, 0] == 0)
        a = a[1:, 1:]
    np.linalg.cholesky(a)


def test_mass_matrix_block_structure_in_phase1(model, theta):
    a = model.mass_matrix(1, theta)
    assert np.all(a[0:3, 3:7] == 0)
    assert np.all(a[3:7, 0:3] == 0)


def test_mass_matrix_random_postures_spd(model):
    rng = np.random.default_rng(1980)
    for _ in range(50):
        th = rng.uniform(-math.pi, math.pi, 7)
        for phase in (1, 2, 4):
            np.linalg.cholesky(model.mass_matrix(phase, th))


# --- energy ---------------------------------------------------------------------------


@pytest.mark.parametrize("phase", PHASES)
def test_energy_matches_terms(model, theta, omega, phase):
    e = model.energy(phase, theta, omega, S=s_for(phase))
    terms = model.energy_terms(phase, theta, omega, S=s_for(phase))
    assert isinstance(e, float) and math.isfinite(e)
    assert set(terms) == {"kinetic", "gravitational", "spring", "total"}
    assert terms["total"] == e
    assert terms["kinetic"] + terms["gravitational"] + terms["spring"] == pytest.approx(e)
    a = model.mass_matrix(phase, theta)
    assert terms["kinetic"] == pytest.approx(0.5 * omega @ a @ omega, rel=1e-12)
    assert terms["gravitational"] > 0  # everything is above the floor
    if phase != 1:
        assert terms["spring"] == 0.0


def test_kinetic_energy_zero_at_rest(model, theta):
    assert model.energy_terms(2, theta, np.zeros(7))["kinetic"] == 0.0


# --- points ---------------------------------------------------------------------------


@pytest.mark.parametrize("phase", PHASES)
def test_points_has_every_name(model, theta, phase):
    pts = model.points(phase, theta, S=s_for(phase))
    assert list(pts) == list(gaitdyn.POINT_NAMES)
    for name, p in pts.items():
        assert p.shape == (2,) and p.dtype == np.float64, name
        assert np.all(np.isfinite(p)), name


def test_phase1_left_toe_at_minus_s(model, theta):
    pts = model.points(1, theta, S=S)
    np.testing.assert_allclose(pts["left_toe"], [-S, 0.0], atol=1e-12)
    np.testing.assert_allclose(pts["right_heel"], [0.0, 0.0], atol=1e-12)


def test_phase3_right_ankle_fixed(model, theta):
    p = model.params
    expected = p["B"] * np.array([math.cos(p["beta"]), math.sin(p["beta"])])
    np.testing.assert_allclose(model.points(3, theta)["right_ankle"], expected, atol=1e-12)
    theta[0] += 1.0  # θ1 is ignored in Phase 3
    np.testing.assert_allclose(model.points(3, theta)["right_ankle"], expected, atol=1e-12)


def test_phase2_right_heel_at_origin(model, theta):
    np.testing.assert_allclose(model.points(2, theta)["right_heel"], [0.0, 0.0], atol=1e-12)


# --- floor reactions ------------------------------------------------------------------


def test_floor_reactions_phase1_has_both_feet(model, theta, omega, moments):
    r = model.floor_reactions(1, theta, omega, moments, S=S)
    assert set(r) == {"right", "left"}
    assert r["right"].shape == (2,) and r["left"].shape == (2,)
    assert np.all(np.isfinite(r["right"])) and np.all(np.isfinite(r["left"]))


@pytest.mark.parametrize("phase", [2, 3, 4])
def test_floor_reactions_single_support(model, theta, phase):
    r = model.floor_reactions(phase, theta, np.zeros(7), np.zeros(6))
    assert r["left"] is None
    assert r["right"].shape == (2,)
    assert np.all(np.isfinite(r["right"]))


def test_exact_double_support_keeps_the_hips_together():
    """Exact double support from Python: the constraint force balances the hip, and a short
    explicit step keeps the hip gap second-order small."""
    model = gaitdyn.OnyshkoWinter()
    theta = np.array([1.05, 1.75, 1.85, 1.57, 1.30, 1.10, 2.30])
    th, om, S, _ = model.make_consistent(theta, np.array([-0.5, -1.0, -0.3, 0, -0.5, -0.2, -0.8]))
    qdd, force = model.accelerations_exact_double_support(th, om, np.zeros(6), S=S)
    assert qdd.shape == (7,) and force.shape == (2,) and np.all(np.isfinite(qdd))
    h = 1e-4
    th2 = th + h * om + 0.5 * h * h * qdd
    pts = model.points(1, th2, S=S)
    assert np.linalg.norm(pts["right_hip"] - pts["left_hip"]) < 1e-9
    with pytest.raises(ValueError, match="S"):
        model.accelerations_exact_double_support(th, om, np.zeros(6), S=float("nan"))
