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
"""

from ._core import (
    MOMENT_NAMES,
    PARAM_NAMES,
    POINT_NAMES,
    GaitError,
    GaitOSError,
    GaitValueError,
    MomentSchedule,
    OnyshkoWinter,
    Result,
    SimulationError,
    __version__,
    sweep,
)

__all__ = [
    "MOMENT_NAMES",
    "PARAM_NAMES",
    "POINT_NAMES",
    "GaitError",
    "GaitOSError",
    "GaitValueError",
    "MomentSchedule",
    "OnyshkoWinter",
    "Result",
    "SimulationError",
    "__version__",
    "sweep",
]
