"""gaitdyn: planar human-gait dynamics with a Rust core.

The 7-segment model of Onyshko & Winter (1980), J. Biomechanics 13, 361-368:

>>> import numpy as np, gaitdyn
>>> model = gaitdyn.OnyshkoWinter()           # Table A1
>>> theta = [0.967, 1.6, 1.5, 1.57, 1.6, 1.5, 2.621]
>>> model.accelerations(2, theta, np.zeros(7), np.zeros(6)).shape
(7,)

Angles are absolute (rad, counter-clockwise from the forward horizontal), units SI, and the
world frame is fixed to the floor with its origin at the right heel's contact point.
Moments are ordered as in ``MOMENT_NAMES``; phases are the paper's numbers 1-4.

A step simulation and a parallel sweep:

>>> schedule = gaitdyn.MomentSchedule.constant([0.0] * 6)
>>> th, om, S, report = model.make_consistent(theta, np.zeros(7))
>>> model.simulate(schedule, th, om, S=S).status   # no joint moments: the body collapses
'fell'
>>> table = gaitdyn.sweep(model, schedule, th, om, S=S, perturbations=[[], ["la:p1:+20%"]])
>>> list(table["status"])
['fell', 'fell']

Scenarios bundle the body, start state, moments and options (``Scenario.normal_walking()``,
``Scenario.from_file(path)``); ``gaitdyn.simulate(scenario)`` runs one, and
``gaitdyn.sweep_scenario(scenario, [[...], ...])`` runs perturbed variants in parallel:

>>> sc = gaitdyn.Scenario.from_arrays(th, om, schedule, S=S)
>>> gaitdyn.simulate(sc, t_max=0.5).status
'fell'
>>> gaitdyn.sweep_scenario(sc, [[], ["left_ankle:phase1:+20%"]], t_max=0.5)["status"].shape
(2,)

The 9-segment model of Hu, Lin, Abel & Allaire, built from body height (m) and mass (kg):

>>> hu = gaitdyn.HuLinAbelAllaire(height=1.8, mass=75.0)
>>> q = [3.14159, 2.3, 1.45, 1.5, 1.5708, 1.75, 1.65, 2.67]
>>> qdd = hu.accelerations("single_support_toe_fixed", q, np.zeros(8), np.zeros(8))
>>> inv = hu.inverse_dynamics("single_support_toe_fixed", q, np.zeros(8), qdd)
>>> bool(np.abs(inv["tau"]).max() < 1e-9)
True
>>> hu.simulate("single_support_toe_fixed", q, np.zeros(8), t_end=0.05).status
'end_time'

Measured kinematics (a CSV of ``t``, ``theta1`` … ``theta8``) give the moments, and the
paper's inverse → forward check gives the divergence (rad) at chosen times:

>>> rows = ["t,theta1,theta2,theta3,theta4,theta5,theta6,theta7,theta8"]
>>> rows += [f"{0.01 * k},3.14159,2.3,1.45,1.5,1.5708,1.75,1.65,2.67" for k in range(20)]
>>> inv = hu.inverse_dynamics_csv_text("\\n".join(rows), cutoff_hz=6.0)  # or _csv(path, ...)
>>> inv["tau"].shape, bool(np.allclose(inv["tau"][0], hu.inverse_dynamics(
...     "single_support_toe_fixed", q, np.zeros(8), np.zeros(8))["tau"], atol=1e-6))
((20, 8), True)
>>> bool(hu.inverse_forward_divergence([0.1], gravity=0.0)[0] < 1e-6)
True

Plots (``gaitdyn.plot``, needs the ``plot`` extra) and a command line (``python -m gaitdyn
--help``) sit on top.
"""

from collections.abc import Callable, Mapping, Sequence
from typing import Any, Optional

from ._core import (
    MOMENT_NAMES,
    PARAM_NAMES,
    POINT_NAMES,
    GaitError,
    GaitOSError,
    GaitValueError,
    HuLinAbelAllaire,
    HuResult,
    MomentSchedule,
    OnyshkoWinter,
    Result,
    Scenario,
    SimulationError,
    __version__,
    leg_inverse_dynamics,
    simulate,
    sweep,
)

__all__ = [
    "MOMENT_NAMES",
    "PARAM_NAMES",
    "POINT_NAMES",
    "GaitError",
    "GaitOSError",
    "GaitValueError",
    "HuLinAbelAllaire",
    "HuResult",
    "MomentSchedule",
    "OnyshkoWinter",
    "Result",
    "Scenario",
    "SimulationError",
    "__version__",
    "leg_inverse_dynamics",
    "simulate",
    "sweep",
    "sweep_scenario",
]

#: Options of ``sweep`` that ``sweep_scenario`` takes from the scenario unless given.
_SWEEP_OPTIONS = (
    "integrator",
    "rtol",
    "atol",
    "h",
    "t_max",
    "impact",
    "max_events",
    "wall_clock_budget",
)


def sweep_scenario(
    scenario: Scenario,
    perturbations: Sequence[Sequence[str]],
    *,
    threads: Optional[int] = None,
    params: Optional[Sequence[Optional[Mapping[str, float]]]] = None,
    progress: Optional[Callable[[int, int], object]] = None,
    **options: Any,
) -> dict:
    """One step per variant of ``scenario`` (``gaitdyn.sweep`` with the scenario's body,
    start state, schedule and options): variant ``i`` applies ``perturbations[i]`` (a list of
    CLI-grammar strings, e.g. ``["left_ankle:phase1:+20%"]``) and the Table A1 overrides
    ``params[i]``. ``options`` (``integrator, rtol, atol, h, t_max, impact, max_events,
    wall_clock_budget``) replace the scenario's. The scenario's ``h_max``, fall criteria and
    ``strict_contacts`` are not passed (``sweep`` uses its defaults). Returns ``sweep``'s dict of numpy columns."""
    if not isinstance(scenario, Scenario):
        raise GaitValueError(f"scenario: expected a gaitdyn.Scenario, got {type(scenario).__name__}")
    unknown = sorted(set(options) - set(_SWEEP_OPTIONS))
    if unknown:
        raise GaitValueError(
            f"{unknown[0]}: unknown option (expected one of {', '.join(_SWEEP_OPTIONS)})"
        )
    base = scenario.options
    kw = {k: base[k] for k in _SWEEP_OPTIONS}
    kw.update({k: v for k, v in options.items() if v is not None})
    return sweep(
        scenario.model(),
        scenario.schedule,
        scenario.theta,
        scenario.omega,
        S=scenario.S,
        phase=scenario.phase,
        perturbations=perturbations,
        params=params,
        threads=threads,
        progress=progress,
        **kw,
    )
