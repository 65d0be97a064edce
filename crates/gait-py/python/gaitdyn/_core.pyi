"""Type stubs for the extension module ``gaitdyn._core`` (built from crates/gait-py/src)."""

from collections.abc import Mapping
from os import PathLike
from typing import Final, TypeAlias, TypedDict, final

import numpy as np
import numpy.typing as npt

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
    "_panic_for_tests",
]

__version__: Final[str]

MOMENT_NAMES: Final[tuple[str, ...]]
"""Joint moments in ``moments`` order: M_ra, M_rk, M_rh, M_lh, M_lk, M_la (N·m)."""
POINT_NAMES: Final[tuple[str, ...]]
"""Keys of the dict returned by ``OnyshkoWinter.points``."""
PARAM_NAMES: Final[tuple[str, ...]]
"""Table A1 symbols, the keys of ``OnyshkoWinter.params``."""

_Phase: TypeAlias = int  # 1-4: the paper's phase number
_ArrayLike: TypeAlias = npt.ArrayLike  # sequences of numbers included
_FloatArray = npt.NDArray[np.float64]

class _EnergyTerms(TypedDict):
    kinetic: float
    gravitational: float
    spring: float
    total: float

class _FloorReactions(TypedDict):
    right: _FloatArray
    left: _FloatArray | None

class GaitError(Exception):
    """Base class of every error raised by gaitdyn."""

class GaitValueError(GaitError, ValueError):
    """A bad parameter, argument or input file (also a ValueError)."""

class GaitOSError(GaitError, OSError):
    """An operating-system error while reading or writing a file (also an OSError)."""

class SimulationError(GaitError):
    """A numerical failure, e.g. a mass matrix that is not positive definite."""

@final
class OnyshkoWinter:
    """The 7-segment planar gait model of Onyshko & Winter (1980).

    ``params`` maps Table A1 symbols to SI values; missing keys keep Table A1's values.
    Unknown keys or invalid values raise ``GaitValueError`` naming the key.
    """

    def __new__(cls, params: Mapping[str, float] | None = None) -> OnyshkoWinter: ...
    @staticmethod
    def from_file(path: str | PathLike[str]) -> OnyshkoWinter: ...
    @property
    def params(self) -> dict[str, float]: ...
    @property
    def total_mass(self) -> float: ...
    def accelerations(
        self,
        phase: _Phase,
        theta: _ArrayLike,
        omega: _ArrayLike,
        moments: _ArrayLike,
        *,
        S: float | None = None,
    ) -> _FloatArray:
        """θ̈, shape (7,). ``S`` is required in _Phase 1; _Phase 3 ignores θ1, θ̈1 = 0."""
    def mass_matrix(self, phase: _Phase, theta: _ArrayLike) -> _FloatArray:
        """The mass matrix [a_ij], shape (7, 7)."""
    def energy(
        self, phase: _Phase, theta: _ArrayLike, omega: _ArrayLike, *, S: float | None = None
    ) -> float:
        """Total mechanical energy (J)."""
    def energy_terms(
        self, phase: _Phase, theta: _ArrayLike, omega: _ArrayLike, *, S: float | None = None
    ) -> _EnergyTerms:
        """Kinetic, gravitational, spring and total energy (J)."""
    def points(
        self, phase: _Phase, theta: _ArrayLike, *, S: float | None = None
    ) -> dict[str, _FloatArray]:
        """Named point positions (m), each shape (2,), floor frame (origin: right heel contact)."""
    def floor_reactions(
        self,
        phase: _Phase,
        theta: _ArrayLike,
        omega: _ArrayLike,
        moments: _ArrayLike,
        *,
        S: float | None = None,
    ) -> _FloorReactions:
        """Floor reactions (N) on the body; ``left`` is None outside _Phase 1."""

def _panic_for_tests(message: str) -> None:
    """Panic inside Rust (for tests: it must arrive as ``GaitError``)."""
