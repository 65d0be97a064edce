"""gaitdyn.HuLinAbelAllaire (the 9-segment model of Hu, Lin, Abel & Allaire), HuResult and
gaitdyn.leg_inverse_dynamics: witnesses with known answers (round trips, conservation,
statics, Winter's Appendix A), the case switching of simulate, and bad inputs naming the
field."""

import csv
import math
from pathlib import Path

import numpy as np
import pytest

import gaitdyn

Hu = gaitdyn.HuLinAbelAllaire
CASES = Hu.CASES

# Single support: the stance foot flat (θ1 = π), leg forward of it, swing leg behind (as in
# gait-core's doctests).
THETA = np.array([3.14159, 2.3, 1.45, 1.5, 1.5708, 1.75, 1.65, 2.67])
OMEGA = np.array([0.0, 0.4, -1.0, -0.8, 0.0, -1.2, -2.0, -1.5])
TAU = np.array([5.0, -40.0, 25.0, -30.0, 10.0, -15.0, 8.0, -4.0])
TESTDATA = Path(__file__).resolve().parents[2] / "gait-core" / "src" / "hu" / "testdata"


@pytest.fixture(scope="module")
def hu() -> gaitdyn.HuLinAbelAllaire:
    return Hu(height=1.8, mass=75.0)


def double_support_theta(hu):
    """gait-core's nominal test posture (stance leg behind, swing leg ahead) with the swing
    heel put on the floor: damped minimum-norm Newton steps on the swing-leg angles."""
    theta = np.array([math.pi, 2.3, 1.25, 1.45, math.pi / 2, 1.9, 1.75, 2.67])
    for _ in range(60):
        y = hu.landmarks(theta)["swing_heel"][1]
        if abs(y) < 1e-13:
            return theta
        grad = np.zeros(8)
        for j in (5, 6, 7):
            t2 = theta.copy()
            t2[j] += 1e-7
            grad[j] = (hu.landmarks(t2)["swing_heel"][1] - y) / 1e-7
        step = grad * (y / grad.dot(grad))
        theta -= step * min(1.0, 0.05 / np.abs(step).max())
    raise AssertionError("no double-support posture")


def test_constructs_from_height_and_mass(hu):
    assert hu.total_mass == pytest.approx(75.0, abs=1e-12)
    assert hu.gravity == 9.81
    assert len(CASES) == 6 and len(Hu.SEGMENTS) == 8 and len(Hu.TORQUES) == 8
    assert len(Hu.FORCES) == 18 and len(Hu.LANDMARKS) == 10
    body = hu.body
    assert len(body["segments"]) == 8
    # Winter Fig. 4.1: thigh length 0.245 H.
    assert body["segments"][3]["length"] == pytest.approx(0.245 * 1.8, abs=1e-12)
    assert "75.000 kg" in repr(hu)


def test_body_dict_and_json_give_the_same_model(hu):
    for body in (hu.body, hu.to_json()):
        other = Hu(body=body)
        a = hu.accelerations(CASES[0], THETA, OMEGA, TAU)
        b = other.accelerations(CASES[0], THETA, OMEGA, TAU)
        assert np.array_equal(a, b)
    heavier = hu.body
    heavier["segments"][4]["mass"] *= 2
    assert Hu(body=heavier).total_mass > hu.total_mass


def test_foot_split_keywords(hu):
    other = Hu(height=1.8, mass=75.0, toe_length_fraction=0.3, toe_mass_fraction=0.2)
    toe = other.body["segments"][0]
    assert toe["length"] == pytest.approx(0.3 * 0.152 * 1.8)
    assert toe["mass"] == pytest.approx(0.2 * 0.0145 * 75.0)
    assert other.total_mass == pytest.approx(75.0)


@pytest.mark.parametrize("case", CASES)
def test_forward_then_inverse_returns_the_moments(hu, case):
    """Pinocchio's aba/rnea round trip: τ → (θ̈, ẍ_t, F_g8) → τ, to 1e-9 relative."""
    rng = np.random.default_rng(CASES.index(case))
    fr = {"mu": 0.4, "v0": 0.02}
    theta = THETA if "single" in case else double_support_theta(hu)
    for _ in range(20):
        tau = rng.uniform(-80.0, 80.0, 8)
        omega = rng.uniform(-1.0, 1.0, 8)
        fwd = hu.forward_dynamics(
            case, theta, omega, tau, x_t_dot=-0.03, toe_friction=fr, heel_friction=fr
        )
        assert np.array_equal(
            fwd["theta_ddot"], hu.accelerations(
                case, theta, omega, tau, x_t_dot=-0.03, toe_friction=fr, heel_friction=fr
            )
        )
        kw = {}
        if "toe_sliding" in case or case == "double_support_sliding":
            kw["x_t_ddot"] = fwd["x_t_ddot"]
            kw["x_t_dot"] = -0.03
        else:
            assert fwd["x_t_ddot"] == 0.0
        if "single" not in case:
            kw["heel_force"] = fwd["heel_force"]
        else:
            assert np.array_equal(fwd["heel_force"], [0.0, 0.0])
        inv = hu.inverse_dynamics(case, theta, omega, fwd["theta_ddot"], **kw)
        assert np.abs(inv["tau"] - tau).max() <= 1e-9 * np.abs(tau).max()
        assert np.abs(inv["forces"] - fwd["forces"]).max() <= 1e-9 * np.abs(fwd["forces"]).max()
        assert np.array_equal(inv["toe_force"], inv["forces"][:2])


def test_static_single_support_the_toe_carries_the_weight(hu):
    inv = hu.inverse_dynamics(CASES[0], THETA, np.zeros(8), np.zeros(8))
    assert inv["toe_force"] == pytest.approx([0.0, 75.0 * 9.81], abs=1e-9)


def test_sliding_friction_law_holds_at_the_toe(hu):
    """F_g1x = k F_g1y (Hu et al. eq. (12)) for each friction form."""
    laws = [0.3, {"mu": 0.5, "v0": 0.01}, {"velocities": [-1.0, 1.0], "ratios": [0.6, -0.6]}]
    ks = [0.3, -0.5 * math.tanh(-0.05 / 0.01), 0.6 * 0.05]
    for law, k in zip(laws, ks):
        f = hu.forward_dynamics(
            "single_support_toe_sliding", THETA, OMEGA, TAU, x_t_dot=-0.05, toe_friction=law
        )
        fx, fy = f["toe_force"]
        assert fx == pytest.approx(k * fy, rel=1e-9, abs=1e-9)


def test_energy_is_conserved_with_the_toe_pinned_and_no_moments():
    """Zero moments, toe fixed (no slip: μ_s huge), no heel strike within 60 ms: the pin does
    no work, so kinetic + potential stays constant to the integrator's tolerance."""
    hu = Hu(height=1.75, mass=70.0)
    omega = np.zeros(8)
    omega[5:8] = [0.5, -0.3, 0.2]  # the swing leg moving, away from the floor
    run = hu.simulate(
        CASES[0], THETA, omega, t_end=0.06, toe_mu_static=1e6, toe_mu_kinetic=0.5
    )
    assert run.status == "end_time", run
    assert run.events == [] and len(run.pieces) == 1
    assert set(run.case) == {CASES[0]}
    energies = np.array(
        [hu.energy(q, w, x_t=x)["total"] for q, w, x in zip(run.theta, run.omega, run.x_t)]
    )
    drift = np.abs(energies - energies[0]).max() / abs(energies[0])
    assert drift < 1e-8, drift
    e0 = hu.energy(THETA, omega)
    assert e0["total"] == pytest.approx(e0["kinetic"] + e0["potential"])
    assert e0["kinetic"] > 0 and e0["potential"] > 0


def test_simulate_switches_cases_and_keeps_the_constraints(hu):
    run = hu.simulate(CASES[0], THETA, np.zeros(8), t_end=0.3)
    n = len(run)
    assert run.t.shape == (n,) and run.theta.shape == (n, 8) and run.omega.shape == (n, 8)
    assert run.x_t.shape == (n,) and run.heel.shape == (n, 2) and run.case.shape == (n,)
    assert not run.theta.flags.writeable
    assert np.all(np.diff(run.t) >= 0.0)
    assert run.t[0] == 0.0 and run.t_final == pytest.approx(run.t[-1])
    assert run.status in ("end_time", "toe_off")
    kinds = [e["kind"] for e in run.events]
    assert "heel_strike" in kinds
    # Piece i + 1 starts in the case event i switched to.
    for event, piece in zip(run.events, run.pieces[1:]):
        assert event["case_after"] == piece["case"]
        assert piece["t_start"] == event["t"]
    assert run.final_case == run.pieces[-1]["case"] == run.case[-1]
    assert max(p["constraint_drift"] for p in run.pieces) <= 1e-9
    assert sum(p["samples"] for p in run.pieces) == n
    # Toe fixed ⇒ x_t constant over that piece.
    fixed = np.array(["toe_fixed" in c or c == "double_support_fixed" for c in run.case])
    assert np.all(run.x_t_dot[fixed] == 0.0)
    assert "HuResult" in repr(run)


def test_moment_inputs_agree(hu):
    """A constant τ given as an array, a callable and a constant table give the same run."""
    theta = THETA
    a = hu.simulate(CASES[0], theta, OMEGA, t_end=0.05, tau=TAU)
    seen = []

    def tau(t, q, w):
        seen.append(t)
        assert q.shape == (8,) and w.shape == (8,)
        return TAU

    b = hu.simulate(CASES[0], theta, OMEGA, t_end=0.05, tau=tau)
    assert seen and np.array_equal(a.theta, b.theta) and np.array_equal(a.t, b.t)
    table = (np.array([0.0, 1.0]), np.vstack([TAU, TAU]))
    c = hu.simulate(CASES[0], theta, OMEGA, t_end=0.05, tau=table)
    assert np.allclose(a.theta, c.theta, atol=1e-9)


def test_callable_exception_propagates(hu):
    def tau(t, q, w):
        if t > 0.01:
            raise KeyError("controller failed")
        return np.zeros(8)

    with pytest.raises(KeyError, match=r"controller failed"):
        hu.simulate(CASES[0], THETA, OMEGA, t_end=0.05, tau=tau)
    with pytest.raises(gaitdyn.GaitValueError, match=r"^tau\(t, theta, omega\): expected shape"):
        hu.simulate(CASES[0], THETA, OMEGA, t_end=0.05, tau=lambda t, q, w: np.zeros(3))


def test_max_transitions_is_a_status(hu):
    run = hu.simulate(CASES[0], THETA, np.zeros(8), t_end=0.3, max_transitions=1)
    assert run.status == "max_transitions" and len(run.events) == 1
    assert run.reason


# --- Winter's leg inverse dynamics ----------------------------------------------------


def _table(name):
    with open(TESTDATA / name, newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0] if k != "event"}


def test_leg_inverse_dynamics_reproduces_winter_a5_over_stance():
    """Winter's Appendix A (frames 28-69, right stance): the A.5 moments from A.2/A.3 and
    the ground reaction, ≤ 0.5 N·m RMS (as gait-core's test)."""
    a2 = _table("winter_A2_filtered_marker_kinematics.csv")
    a3 = _table("winter_A3_segment_kinematics.csv")
    a5 = _table("winter_A5_reaction_forces_moments.csv")
    stance = (a3["frame"] >= 28) & (a3["frame"] <= 69)

    def xy(t, prefix, suffix_x, suffix_y):
        return np.column_stack([t[prefix + suffix_x], t[prefix + suffix_y]])[stance]

    kw = {}
    for seg in ("foot", "leg", "thigh"):
        kw[f"{seg}_cg"] = xy(a3, f"{seg}_cm_", "x_m", "y_m")
        kw[f"{seg}_cg_acceleration"] = xy(a3, f"{seg}_cm_", "ax_m_s2", "ay_m_s2")
        kw[f"{seg}_alpha"] = a3[f"{seg}_alpha_rad_s2"][stance]
    for joint in ("ankle", "knee", "hip"):
        kw[joint] = xy(a2, f"{joint}_", "x_m", "y_m")
    kw["ground_force"] = xy(a5, "foot_ground_", "Rx_N", "Ry_N")
    kw["cop"] = np.column_stack([a5["ground_cop_x_m"], np.zeros(len(stance))])[stance]
    loads = gaitdyn.leg_inverse_dynamics(**kw)
    assert loads["ankle_force"].shape == (42, 2) and loads["hip_moment"].shape == (42,)
    for ours, theirs in (
        ("ankle_moment", "foot_ankle_moment_Nm"),
        ("knee_moment", "leg_knee_moment_Nm"),
        ("hip_moment", "thigh_hip_moment_Nm"),
    ):
        d = loads[ours] - a5[theirs][stance]
        assert np.sqrt(np.mean(d**2)) < 0.5 and np.abs(d).max() < 1.0, (ours, d)
    # One frame gives floats and (2,) arrays; the same numbers.
    one = gaitdyn.leg_inverse_dynamics(**{k: v[5] for k, v in kw.items()})
    assert isinstance(one["knee_moment"], float)
    assert one["knee_moment"] == loads["knee_moment"][5]
    assert np.array_equal(one["hip_force"], loads["hip_force"][5])


def test_leg_inverse_dynamics_static_foot():
    """A foot at rest, its weight carried under its CG: no ankle load (gait-core doctest)."""
    z = np.zeros(2)
    loads = gaitdyn.leg_inverse_dynamics(
        foot_cg=[0.1, 0.05], foot_cg_acceleration=z, foot_alpha=0.0,
        leg_cg=[0.1, 0.3], leg_cg_acceleration=z, leg_alpha=0.0,
        thigh_cg=[0.1, 0.7], thigh_cg_acceleration=z, thigh_alpha=0.0,
        ankle=[0.1, 0.08], knee=[0.1, 0.5], hip=[0.1, 0.9],
        ground_force=[0.0, 0.794 * 9.81], cop=[0.1, 0.0],
    )
    assert np.abs(loads["ankle_force"]).max() < 1e-12 and abs(loads["ankle_moment"]) < 1e-12
    # The leg then carries its own weight at the knee.
    assert loads["knee_force"] == pytest.approx([0.0, 2.664 * 9.81])
    custom = gaitdyn.leg_inverse_dynamics(
        foot_cg=[0.1, 0.05], foot_cg_acceleration=z, foot_alpha=0.0,
        leg_cg=[0.1, 0.3], leg_cg_acceleration=z, leg_alpha=0.0,
        thigh_cg=[0.1, 0.7], thigh_cg_acceleration=z, thigh_alpha=0.0,
        ankle=[0.1, 0.08], knee=[0.1, 0.5], hip=[0.1, 0.9],
        params={"leg": {"mass": 3.0, "inertia": 0.04}},
    )
    assert custom["knee_force"][1] == pytest.approx((0.794 + 3.0) * 9.81)


# --- bad inputs -----------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "fragment"),
    [
        ({"height": -1.0, "mass": 70.0}, "`height`"),
        ({"height": 1.8, "mass": 0.0}, "`mass`"),
        ({"height": 1.8}, "mass: required"),
        ({"mass": 70.0}, "height: required"),
        ({"height": 1.8, "mass": 70.0, "toe_length_fraction": 1.5}, "toe_length_fraction"),
        ({"height": 1.8, "mass": 70.0, "gravity": -9.81}, "gravity"),
        ({"body": "{not json"}, "body:"),
        ({"body": {"segments": []}}, "body.segments: expected 8 segments"),
        ({"body": {"segments": [{}] * 8, "swing_heel": {}}}, "body.segments[0]: missing `mass`"),
    ],
)
def test_bad_construction_names_the_field(kwargs, fragment):
    with pytest.raises(gaitdyn.GaitValueError) as info:
        Hu(**kwargs)
    assert fragment in str(info.value)


def test_bad_body_segment_names_the_field(hu):
    body = hu.body
    body["segments"][2]["mass"] = -1.0
    with pytest.raises(gaitdyn.GaitValueError, match=r"segments\[2\]\.mass \(stance_shank\)"):
        Hu(body=body)
    body = hu.body
    body["segments"][0]["colour"] = "red"
    with pytest.raises(gaitdyn.GaitValueError, match=r"colour"):
        Hu(body=body)
    with pytest.raises(gaitdyn.GaitValueError, match=r"^body: give either"):
        Hu(body=hu.body, height=1.8)
    with pytest.raises(TypeError, match=r"^body: expected a dict or JSON"):
        Hu(body=42)
    with pytest.raises(TypeError, match=r"^gravity: expected a real number, got str"):
        Hu(height=1.8, mass=70.0, gravity="9.81")


@pytest.mark.parametrize(
    ("call", "fragment"),
    [
        (lambda h: h.accelerations("flying", THETA, OMEGA, TAU), "case: unknown contact case"),
        (lambda h: h.accelerations(3, THETA, OMEGA, TAU), "case: expected a str"),
        (lambda h: h.accelerations(CASES[0], THETA[:7], OMEGA, TAU), "theta: expected shape (8,)"),
        (lambda h: h.accelerations(CASES[0], THETA, [np.nan] * 8, TAU), "omega: must be finite"),
        (lambda h: h.accelerations(CASES[0], THETA, OMEGA, TAU[:6]), "tau: expected shape (8,)"),
        (lambda h: h.accelerations(CASES[0], THETA, OMEGA, TAU, x_t=math.inf), "x_t: must be"),
        (
            lambda h: h.forward_dynamics(CASES[1], THETA, OMEGA, TAU, toe_friction={"mu": 1}),
            "toe_friction: expected",
        ),
        (
            lambda h: h.forward_dynamics(
                CASES[1], THETA, OMEGA, TAU, toe_friction={"mu": -1, "v0": 0.1}
            ),
            "toe_friction: invalid parameter `mu`",
        ),
        (
            lambda h: h.forward_dynamics(
                CASES[3], THETA, OMEGA, TAU,
                heel_friction={"velocities": [1, 0], "ratios": [0, 0]},
            ),
            "heel_friction: invalid argument `velocities[1]`",
        ),
        (
            lambda h: h.inverse_dynamics(CASES[2], THETA, OMEGA, np.zeros(8)),
            "heel_force: required in double support",
        ),
        (
            lambda h: h.inverse_dynamics(CASES[0], THETA, OMEGA, np.zeros(8), heel_force=[0, 1]),
            "heel_force: must be left out in single support",
        ),
        (
            lambda h: h.inverse_dynamics(CASES[0], THETA, OMEGA, np.zeros(8), x_t_ddot=1.0),
            "x_t_ddot: must be 0",
        ),
        (
            lambda h: h.inverse_dynamics(CASES[0], THETA, OMEGA, np.zeros(7)),
            "alpha: expected an array of shape (8,) or (n, 8), got shape (7,)",
        ),
        (lambda h: h.simulate(CASES[0], THETA, OMEGA, t_end=0.0), "t_end: must be > t0"),
        (lambda h: h.simulate(CASES[0], THETA, OMEGA, t_end=0.1, rtol=0.0), "rtol: must be > 0"),
        (
            lambda h: h.simulate(CASES[0], THETA, OMEGA, t_end=0.1, toe_mu_kinetic=0.9),
            "toe_mu_kinetic: must lie in [0, toe_mu_static = 0.8]",
        ),
        (
            lambda h: h.simulate(CASES[0], THETA, OMEGA, t_end=0.1, max_transitions=0),
            "max_transitions: must be ≥ 1",
        ),
        (
            lambda h: h.simulate(
                CASES[0], THETA, OMEGA, t_end=0.1, tau=([0.0, 0.0], np.zeros((2, 8)))
            ),
            "tau: times[1]",
        ),
        (
            lambda h: h.simulate(CASES[0], THETA, OMEGA, t_end=0.1, tau=([0.0], np.zeros((1, 8)))),
            "tau: times: need ≥ 2 rows",
        ),
        (
            lambda h: h.simulate(CASES[0], THETA, OMEGA, t_end=0.1, tau=(1, 2, 3)),
            "tau: a table is a pair",
        ),
    ],
)
def test_bad_arguments_name_the_field(hu, call, fragment):
    with pytest.raises(gaitdyn.GaitValueError) as info:
        call(hu)
    assert fragment in str(info.value)
    assert isinstance(info.value, ValueError) and isinstance(info.value, gaitdyn.GaitError)


def test_wrong_types_are_type_errors_naming_the_argument(hu):
    with pytest.raises(TypeError, match=r"^t_end: expected a real number, got str"):
        hu.simulate(CASES[0], THETA, OMEGA, t_end="soon")
    with pytest.raises(TypeError, match=r"^max_transitions: expected an int"):
        hu.simulate(CASES[0], THETA, OMEGA, t_end=0.1, max_transitions=2.5)
    with pytest.raises(TypeError):
        hu.simulate(CASES[0], THETA, OMEGA)  # t_end is required
    with pytest.raises(TypeError):
        hu.accelerations(CASES[0], THETA, OMEGA, TAU, 0.0)  # x_t is keyword-only


def test_leg_inverse_bad_inputs():
    z = np.zeros(2)
    kw = dict(
        foot_cg=z, foot_cg_acceleration=z, foot_alpha=0.0, leg_cg=z, leg_cg_acceleration=z,
        leg_alpha=0.0, thigh_cg=z, thigh_cg_acceleration=z, thigh_alpha=0.0, ankle=z, knee=z,
        hip=z,
    )
    with pytest.raises(gaitdyn.GaitValueError, match=r"^knee: expected an array of shape"):
        gaitdyn.leg_inverse_dynamics(**{**kw, "knee": np.zeros(3)})
    with pytest.raises(gaitdyn.GaitValueError, match=r"^hip: 4 frames, but ankle has 3"):
        gaitdyn.leg_inverse_dynamics(**{**kw, "ankle": np.zeros((3, 2)), "hip": np.zeros((4, 2))})
    with pytest.raises(gaitdyn.GaitValueError, match=r"^leg_alpha: must be finite"):
        gaitdyn.leg_inverse_dynamics(**{**kw, "leg_alpha": math.nan})
    with pytest.raises(gaitdyn.GaitValueError, match=r"^params\.leg\.mass: must be > 0"):
        gaitdyn.leg_inverse_dynamics(**kw, params={"leg": {"mass": 0.0, "inertia": 0.1}})
    with pytest.raises(gaitdyn.GaitValueError, match=r"^params\.arm: unknown segment"):
        gaitdyn.leg_inverse_dynamics(**kw, params={"arm": {"mass": 1.0, "inertia": 0.1}})
    with pytest.raises(gaitdyn.GaitValueError, match=r"^gravity: must be finite"):
        gaitdyn.leg_inverse_dynamics(**kw, gravity=-1.0)
    with pytest.raises(TypeError):
        gaitdyn.leg_inverse_dynamics(**{k: v for k, v in kw.items() if k != "hip"})


def test_inverse_dynamics_of_a_trajectory_matches_frame_by_frame(hu):
    """(n, 8) kinematics give (n, 8) moments equal to the per-frame calls; the frames of a
    forward simulation give back its constant τ (Hu et al. Sect. V, on measured data)."""
    run = hu.simulate(CASES[0], THETA, OMEGA, t_end=0.04, tau=TAU)
    n = run.pieces[0]["samples"]  # the first piece, toe fixed
    assert n > 10 and set(run.case[:n]) == {CASES[0]}
    theta, omega, x_t = run.theta[:n], run.omega[:n], run.x_t[:n]
    alpha = np.array([hu.accelerations(CASES[0], q, w, TAU) for q, w in zip(theta, omega)])
    inv = hu.inverse_dynamics(CASES[0], theta, omega, alpha, x_t=x_t)
    assert inv["tau"].shape == (n, 8) and inv["forces"].shape == (n, 18)
    assert inv["toe_force"].shape == (n, 2) and inv["heel_force"].shape == (n, 2)
    assert np.abs(inv["tau"] - TAU).max() <= 1e-9 * np.abs(TAU).max()
    k = n // 2
    one = hu.inverse_dynamics(CASES[0], theta[k], omega[k], alpha[k], x_t=x_t[k])
    assert np.array_equal(one["tau"], inv["tau"][k])
    assert np.array_equal(one["forces"], inv["forces"][k])
    # Double support: a heel force per frame, or one for all.
    theta = double_support_theta(hu)
    thetas = np.vstack([theta, theta])
    fwd = hu.forward_dynamics(CASES[2], theta, np.zeros(8), TAU)
    both = hu.inverse_dynamics(
        CASES[2], thetas, np.zeros((2, 8)), np.vstack([fwd["theta_ddot"]] * 2),
        heel_force=fwd["heel_force"],
    )
    assert np.abs(both["tau"] - TAU).max() <= 1e-9 * np.abs(TAU).max()
    with pytest.raises(gaitdyn.GaitValueError, match=r"^omega: 3 frames, but theta has 2"):
        hu.inverse_dynamics(CASES[2], thetas, np.zeros((3, 8)), np.zeros(8), heel_force=[0, 1])
    with pytest.raises(gaitdyn.GaitValueError, match=r"^heel_force: expected an array of shape"):
        hu.inverse_dynamics(CASES[2], theta, np.zeros(8), np.zeros(8), heel_force=[0, 1, 2])
    with pytest.raises(gaitdyn.GaitValueError, match=r"^x_t: must be finite, got NaN in frame 1"):
        hu.inverse_dynamics(CASES[0], thetas, np.zeros((2, 8)), np.zeros(8), x_t=[0, math.nan])


# --- inverse dynamics from a kinematics CSV, and the inverse → forward validation ---------

RATE_HZ = 200.0
CUTOFF_HZ = 8.0
# The smooth single-support motion of gait-core's `ReferenceMotion::single_support`:
# θ_i(t) = θ0_i + rate_i t + A_i sin(2π f_i t + φ_i).
REF = {
    "theta0": np.array([math.pi, 2.3, 1.45, 1.5, 0.5 * math.pi, 1.75, 1.65, 2.67]),
    "rate": np.array([0.0, 0.4, -1.0, -0.8, 0.0, -1.2, -2.0, -1.5]),
    "amplitude": np.array([0.0, 0.05, 0.05, 0.05, 0.03, 0.2, 0.3, 0.2]),
    "frequency": np.array([1.0, 1.2, 1.0, 1.0, 1.8, 1.4, 1.6, 1.5]),
    "phase": np.array([0.0, 0.3, 0.1, 0.5, 1.0, 0.2, 0.7, 1.3]),
}


def _reference(t):
    """(θ, θ̇, θ̈) of REF at times t (n,): (n, 8) each, exact."""
    w = 2 * math.pi * REF["frequency"]
    arg = np.outer(t, w) + REF["phase"]
    a = REF["amplitude"]
    return (
        REF["theta0"] + np.outer(t, REF["rate"]) + a * np.sin(arg),
        REF["rate"] + a * w * np.cos(arg),
        -a * w * w * np.sin(arg),
    )


def _forward_run(hu, duration=0.3, substeps=10):
    """A forward simulation, toe pinned (Hu et al. eq. (24)), by classical RK4 on
    `accelerations` with h = 0.5 ms, sampled at 200 Hz. The moments τ(t) are the inverse
    dynamics of REF at t (so the walker follows REF closely); returns t (n,), θ (n, 8) and
    the τ (n, 8) that drove it at the samples."""
    case = CASES[0]

    def tau_of(t):
        q, w, a = _reference(np.array([t]))
        return hu.inverse_dynamics(case, q[0], w[0], a[0])["tau"]

    def f(t, q, w):
        return w, hu.accelerations(case, q, w, tau_of(t))

    n = round(duration * RATE_HZ) + 1
    h = 1.0 / (RATE_HZ * substeps)
    q, w = _reference(np.array([0.0]))[:2]
    q, w = q[0], w[0]
    ts, thetas, taus = [], [], []
    for k in range(n):
        t = k / RATE_HZ
        ts.append(t)
        thetas.append(q.copy())
        taus.append(tau_of(t))
        for j in range(substeps):
            s = t + j * h
            k1q, k1w = f(s, q, w)
            k2q, k2w = f(s + h / 2, q + h / 2 * k1q, w + h / 2 * k1w)
            k3q, k3w = f(s + h / 2, q + h / 2 * k2q, w + h / 2 * k2w)
            k4q, k4w = f(s + h, q + h * k3q, w + h * k3w)
            q = q + h / 6 * (k1q + 2 * k2q + 2 * k3q + k4q)
            w = w + h / 6 * (k1w + 2 * k2w + 2 * k3w + k4w)
    return np.array(ts), np.array(thetas), np.array(taus)


def _kinematics_csv(t, theta, extra_header="", extra=None):
    """CSV text: a comment line, then t (s), θ1…θ8 in degrees, an ignored column."""
    head = "t (s)," + ",".join(f"theta{i}_deg" for i in range(1, 9)) + ",note" + extra_header
    lines = ["# written by test_hu.py", head]
    for k, (tk, q) in enumerate(zip(t, theta)):
        row = f"{tk:.6f}," + ",".join(f"{v:.9f}" for v in np.degrees(q)) + ",x"
        if extra is not None:
            row += "," + ",".join(f"{v:.9g}" for v in extra[k])
        lines.append(row)
    return "\n".join(lines) + "\n"


@pytest.fixture(scope="module")
def forward_run(hu):
    return _forward_run(hu)


def test_inverse_dynamics_csv_recovers_the_moments_of_a_forward_run(hu, forward_run, tmp_path):
    """0.3 s of a forward simulation (RK4, toe pinned) written at 200 Hz in degrees (9
    decimals), read back, smoothed at 12 Hz, differentiated and inverted: the moments that
    drove it come back. Tolerance, interior samples (≥ 0.08 s from the ends, clear of the
    zero-lag filter's edge transient): 0.25 N·m worst case per joint against a peak |τ| ≈
    224 N·m (measured 0.05 N·m: the O(Δ²) central differences and the 1e-9° rounding).
    The cut-off is honoured: at 6 Hz the filter bites into the motion's 1–1.8 Hz content
    and the error grows more than 10× (measured 3 N·m). The toe force carries the body."""
    t, theta, tau = forward_run
    path = tmp_path / "walk.csv"
    path.write_text(_kinematics_csv(t, theta))
    out = hu.inverse_dynamics_csv(path, cutoff_hz=12.0)
    n = len(t)
    assert out["t"].shape == (n,) and np.allclose(out["t"], t, atol=1e-9)
    assert out["line"][0] == 3 and out["line"][-1] == n + 2
    for key, shape in [("theta", (n, 8)), ("omega", (n, 8)), ("alpha", (n, 8)),
                       ("tau", (n, 8)), ("forces", (n, 18)), ("toe_force", (n, 2)),
                       ("heel_force", (n, 2)), ("x_t", (n,)), ("x_t_dot", (n,))]:
        assert out[key].shape == shape, key
    interior = (t >= 0.08) & (t <= t[-1] - 0.08)
    err = np.abs(out["tau"][interior] - tau[interior]).max(axis=0)
    assert np.abs(tau).max() > 200
    assert err.max() <= 0.25, err
    low = hu.inverse_dynamics_csv(path, cutoff_hz=6.0)
    assert np.abs(low["tau"][interior] - tau[interior]).max() > 10 * err.max()
    # Smoothed angles are the written ones to well under a milliradian.
    assert np.abs(out["theta"][interior] - theta[interior]).max() < 1e-3
    # Single support: nothing under the swing heel, the stance toe carries the weight ± the
    # body's vertical acceleration (|Σ m ÿ| < 0.3 W over this motion).
    assert np.array_equal(out["heel_force"], np.zeros((n, 2)))
    assert np.array_equal(out["toe_force"], out["forces"][:, :2])
    weight = hu.total_mass * hu.gravity
    assert np.all(np.abs(out["toe_force"][interior, 1] / weight - 1) < 0.3)
    # The same text through the str entry point gives the same numbers.
    again = hu.inverse_dynamics_csv_text(path.read_text(), cutoff_hz=12.0)
    assert np.array_equal(again["tau"], out["tau"])


def test_inverse_dynamics_csv_heel_loads(hu, forward_run):
    """`measured` reads F_g8 from the file (zero columns: the `free` answer exactly; a
    given force: the heel force returned as read and the toe force short by it); the
    friction split satisfies F_g1x = k_t F_g1y and F_g8x = k_h F_g8y (eqs. (12), (13)) and
    its total ground force equals the free one."""
    t, theta, _ = forward_run
    n = len(t)
    free = hu.inverse_dynamics_csv_text(_kinematics_csv(t, theta), cutoff_hz=CUTOFF_HZ)
    zeros = _kinematics_csv(t, theta, ",F_g8x (N),F_g8y (N)", np.zeros((n, 2)))
    measured = hu.inverse_dynamics_csv_text(zeros, cutoff_hz=CUTOFF_HZ, heel_load="measured")
    assert np.array_equal(measured["tau"], free["tau"])
    plate = np.column_stack([np.full(n, -20.0), np.full(n, 150.0)])
    given = _kinematics_csv(t, theta, ",F_g8x,F_g8y", plate)
    loaded = hu.inverse_dynamics_csv_text(given, cutoff_hz=CUTOFF_HZ, heel_load="measured")
    assert np.allclose(loaded["heel_force"], plate, rtol=0, atol=1e-6)
    total = loaded["toe_force"] + loaded["heel_force"]
    assert np.allclose(total, free["toe_force"], rtol=0, atol=1e-6)
    k_t, k_h = 0.3, -0.4
    split = hu.inverse_dynamics_csv_text(
        _kinematics_csv(t, theta), cutoff_hz=CUTOFF_HZ, heel_load={"toe": k_t, "heel": k_h}
    )
    toe, heel = split["toe_force"], split["heel_force"]
    assert np.allclose(toe[:, 0], k_t * toe[:, 1], rtol=0, atol=1e-6)
    assert np.allclose(heel[:, 0], k_h * heel[:, 1], rtol=0, atol=1e-6)
    assert np.allclose(toe + heel, free["toe_force"], rtol=0, atol=1e-6)


def test_inverse_dynamics_csv_errors_name_file_line_and_column(hu, forward_run, tmp_path):
    t, theta, _ = forward_run
    text = _kinematics_csv(t[:20], theta[:20])
    lines = text.splitlines()
    # Line 7 of the file (a comment, the header, then samples from line 3).
    cells = lines[6].split(",")
    cells[3] = "x"
    lines[6] = ",".join(cells)
    path = tmp_path / "walk.csv"
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(gaitdyn.GaitValueError) as e:
        hu.inverse_dynamics_csv(path, cutoff_hz=CUTOFF_HZ)
    assert str(e.value) == f'{path}:7:theta3_deg: not a number: "x"'
    assert isinstance(e.value, ValueError) and isinstance(e.value, gaitdyn.GaitError)
    with pytest.raises(gaitdyn.GaitValueError, match=r"^<string>:2:theta5: missing column"):
        hu.inverse_dynamics_csv_text(text.replace("theta5_deg", "theta_5"), cutoff_hz=8.0)
    with pytest.raises(gaitdyn.GaitValueError, match=r"^a\.csv:2:t \(ms\): unknown unit `ms`"):
        hu.inverse_dynamics_csv_text(text.replace("t (s)", "t (ms)"), cutoff_hz=8.0,
                                     file_label="a.csv")
    with pytest.raises(gaitdyn.GaitValueError, match=r"^<string>:1:F_g8x: missing column"):
        hu.inverse_dynamics_csv_text(text, cutoff_hz=8.0, heel_load="measured")
    with pytest.raises(gaitdyn.GaitValueError, match="cutoff"):
        hu.inverse_dynamics_csv_text(text, cutoff_hz=150.0)  # above f_s / 2 = 100 Hz
    with pytest.raises(gaitdyn.GaitOSError) as e:
        hu.inverse_dynamics_csv(tmp_path / "missing.csv", cutoff_hz=8.0)
    assert isinstance(e.value, OSError) and e.value.filename == str(tmp_path / "missing.csv")
    with pytest.raises(gaitdyn.GaitValueError, match=r'^heel_load: unknown heel load "plate"'):
        hu.inverse_dynamics_csv_text(text, cutoff_hz=8.0, heel_load="plate")
    with pytest.raises(gaitdyn.GaitValueError, match=r"^heel_load: missing `heel`"):
        hu.inverse_dynamics_csv_text(text, cutoff_hz=8.0, heel_load={"toe": 0.3})
    with pytest.raises(gaitdyn.GaitValueError, match=r"^friction: toe and heel ratios"):
        hu.inverse_dynamics_csv_text(text, cutoff_hz=8.0, heel_load={"toe": 0.3, "heel": 0.3})
    with pytest.raises(TypeError, match=r"^heel_load: expected"):
        hu.inverse_dynamics_csv_text(text, cutoff_hz=8.0, heel_load=3)
    with pytest.raises(TypeError, match=r"^cutoff_hz: expected a real number"):
        hu.inverse_dynamics_csv_text(text, cutoff_hz="8")
    with pytest.raises(TypeError):
        hu.inverse_dynamics_csv_text(text)  # cutoff_hz is required


def test_inverse_forward_divergence_grows_with_gravity(hu):
    """Hu et al. Sect. V, as gait-core's tests/hu_winter.rs: at g = 0 the forward run of the
    inverse moments stays on the reference (< 1e-6 rad); at g = 9.8 the inverted pendulum
    amplifies the difference more than 1e3× from 0.1 s to 0.3 s. The default gravity is the
    model's, the default motion REF."""
    cps = [0.1, 0.2, 0.3]
    d0 = hu.inverse_forward_divergence(cps, gravity=0.0, rtol=1e-11, atol=1e-13)
    d98 = hu.inverse_forward_divergence(cps, gravity=9.8, rtol=1e-11, atol=1e-13)
    assert d0.shape == (3,) and np.all(d0 < 1e-6), d0
    assert d98[2] > 1e-3 and d98[2] > 1e3 * d98[0], d98
    default = hu.inverse_forward_divergence([0.1])
    same = hu.inverse_forward_divergence([0.1], gravity=hu.gravity, motion=REF)
    assert np.array_equal(default, same) and default[0] < 1e-3
    # A motion that stands still needs no prediction: zero amplitude and rate, g = 0.
    still = {"amplitude": np.zeros(8), "rate": np.zeros(8)}
    assert hu.inverse_forward_divergence([0.1], gravity=0.0, motion=still)[0] < 1e-9
    with pytest.raises(gaitdyn.GaitValueError, match=r"^checkpoints: must be finite, > 0"):
        hu.inverse_forward_divergence([0.2, 0.1])
    with pytest.raises(gaitdyn.GaitValueError, match=r"^checkpoints: need at least one"):
        hu.inverse_forward_divergence([])
    with pytest.raises(gaitdyn.GaitValueError, match=r"^sample_dt: must be > 0"):
        hu.inverse_forward_divergence([0.1], sample_dt=0.0)
    with pytest.raises(gaitdyn.GaitValueError, match=r"^motion\.speed: unknown field"):
        hu.inverse_forward_divergence([0.1], motion={"speed": 1.0})
    with pytest.raises(gaitdyn.GaitValueError, match=r"^motion\.rate: expected shape \(8,\)"):
        hu.inverse_forward_divergence([0.1], motion={"rate": np.zeros(7)})
