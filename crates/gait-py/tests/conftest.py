"""Shared fixtures: the Table A1 model and a walking posture (as gait-core's fixtures)."""

import numpy as np
import pytest

import gaitdyn

# θ1…θ7 (rad): a mid-stance posture, every segment pointing up the body.
THETA = np.array([0.967, 1.6, 1.5, 1.57, 1.6, 1.5, 2.621])
OMEGA = np.array([0.3, -0.8, 0.5, 0.1, -1.2, 0.9, 0.4])
MOMENTS = np.array([-20.0, 15.0, -10.0, 5.0, -3.0, 1.0])
S = 0.6


@pytest.fixture(scope="session")
def model() -> gaitdyn.OnyshkoWinter:
    return gaitdyn.OnyshkoWinter()


@pytest.fixture()
def theta() -> np.ndarray:
    return THETA.copy()


@pytest.fixture()
def omega() -> np.ndarray:
    return OMEGA.copy()


@pytest.fixture()
def moments() -> np.ndarray:
    return MOMENTS.copy()
