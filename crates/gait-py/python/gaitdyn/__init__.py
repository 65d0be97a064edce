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
"""

from ._core import (
    MOMENT_NAMES,
    PARAM_NAMES,
    POINT_NAMES,
    GaitError,
    GaitOSError,
    GaitValueError,
    OnyshkoWinter,
    SimulationError,
    __version__,
)

__all__ = [
    "MOMENT_NAMES",
    "PARAM_NAMES",
    "POINT_NAMES",
    "GaitError",
    "GaitOSError",
    "GaitValueError",
    "OnyshkoWinter",
    "SimulationError",
    "__version__",
]
