"""Type stubs for the extension module ``gaitdyn._core`` (built from crates/gait-py/src)."""

from collections.abc import Callable, Mapping, Sequence
from os import PathLike
from typing import Any, Final, Literal, TypeAlias, TypedDict, final

import numpy as np
import numpy.typing as npt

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
    "Scenario",
    "SimulationError",
    "__version__",
    "_panic_for_tests",
    "_synthetic_step",
    "_time_simulate",
    "simulate",
    "sweep",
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

_IntArray = npt.NDArray[np.int64]
_ObjectArray = npt.NDArray[np.object_]
_Integrator: TypeAlias = Literal["dopri5", "rk4", "euler", "dopri5_fixed"]
_Impact: TypeAlias = Literal["momentum", "zero_velocity"]
_Interpolation: TypeAlias = Literal["linear", "cubic", "cubic_spline", "spline"]

class _Event(TypedDict):
    name: str  # LTO, RFF, RHO, LHS, FALL_*, or a diagnostic RIGHT_* / LEFT_*
    t: float
    percent: float | None  # % of the step; None unless the step completed
    phase_before: int
    phase_after: int

class _Summary(TypedDict):
    status: str
    reason: str
    step_time: float
    step_length: float
    peak_vertical_grf: float
    final_phase: int
    final_theta: _FloatArray
    final_omega: _FloatArray
    n_rhs: int
    events: list[_Event]

class _ConsistencyReport(TypedDict):
    delta_theta: _FloatArray
    delta_omega: _FloatArray
    max_delta_theta: float
    max_delta_omega: float
    S: float
    residual: tuple[float, float]

class _SweepTable(TypedDict):
    status: _ObjectArray  # completed / fell / diverged / time_limit / aborted / error / interrupted
    reason: _ObjectArray
    t_LTO: _FloatArray  # NaN if absent
    t_RFF: _FloatArray
    t_RHO: _FloatArray
    t_LHS: _FloatArray
    step_time: _FloatArray
    step_length: _FloatArray
    peak_vertical_grf: _FloatArray
    final_theta: _FloatArray  # (n, 7)
    error: _ObjectArray  # "" unless the variant's inputs were bad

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
    def accelerations_exact_double_support(
        self, theta: _ArrayLike, omega: _ArrayLike, moments: _ArrayLike, *, S: float
    ) -> tuple[_FloatArray, _FloatArray]:
        """Exact double support: θ̈ (7,) and the hip constraint force (2,), N."""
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

    def simulate(
        self,
        schedule: MomentSchedule,
        theta: _ArrayLike,
        omega: _ArrayLike,
        *,
        S: float | None = None,
        phase: _Phase | None = None,
        integrator: _Integrator = "dopri5",
        rtol: float = 1e-8,
        atol: float = 1e-10,
        h: float = 1e-4,
        t_max: float = 1.5,
        record_dt: float | None = 1e-3,
        impact: _Impact = "momentum",
    ) -> Result:
        """One step (GIL released). ``phase`` defaults to 1, where ``S`` is required;
        ``record_dt=None`` records every integrator step; ``h`` is the fixed-step size."""
    def simulate_scenario(self, scenario: Scenario, **options: Any) -> Result:
        """The scenario's step (start, schedule, options) with this body; keywords as
        ``Scenario.simulate``."""
    def make_consistent(
        self, theta: _ArrayLike, omega: _ArrayLike
    ) -> tuple[_FloatArray, _FloatArray, float, _ConsistencyReport]:
        """(θ, θ̇, S, report) consistent with double support, by the smallest change."""

@final
class MomentSchedule:
    """Joint moments M_ra … M_la (N·m) as a function of time (s) and phase. Immutable."""

    @staticmethod
    def constant(moments: _ArrayLike) -> MomentSchedule: ...
    @staticmethod
    def from_csv(
        path: str | PathLike[str],
        *,
        interpolation: _Interpolation = "cubic",
        step_time: float | None = None,
    ) -> MomentSchedule:
        """A table from CSV (``t`` or ``percent`` column + M_ra … M_la); ``step_time`` (s)
        is required with a ``percent`` column."""
    @staticmethod
    def from_arrays(
        t: _ArrayLike,
        moments: _ArrayLike,
        *,
        interpolation: _Interpolation = "cubic",
        percent: bool = False,
        step_time: float | None = None,
    ) -> MomentSchedule:
        """A table from knots ``t`` (n,) (s, or % of ``step_time`` s) and moments (n, 6)."""
    @staticmethod
    def from_json(text: str) -> MomentSchedule: ...
    def to_json(self) -> str: ...
    def perturbed(self, perturbations: Sequence[str]) -> MomentSchedule:
        """A new schedule with CLI-grammar perturbations, e.g. ``"left_ankle:phase1:+20%"``."""
    def at(self, t: float, phase: _Phase, phase_start: float = 0.0) -> _FloatArray:
        """The six moments (N·m), shape (6,)."""
    @property
    def kind(self) -> Literal["constant", "fourier", "table", "per_phase", "perturbed"]: ...
    def __eq__(self, other: object) -> bool: ...

@final
class Result:
    """The outcome of ``OnyshkoWinter.simulate``; arrays are read-only, one row per sample."""

    @property
    def status(self) -> Literal["completed", "fell", "diverged", "time_limit", "aborted"]: ...
    @property
    def reason(self) -> str: ...
    @property
    def t(self) -> _FloatArray:
        """(n,) s."""
    @property
    def phase(self) -> _IntArray:
        """(n,) phase number 1-4."""
    @property
    def theta(self) -> _FloatArray:
        """(n, 7) rad."""
    @property
    def omega(self) -> _FloatArray:
        """(n, 7) rad/s."""
    @property
    def alpha(self) -> _FloatArray:
        """(n, 7) rad/s²."""
    @property
    def moments(self) -> _FloatArray:
        """(n, 6) N·m."""
    @property
    def grf(self) -> _FloatArray:
        """(n, 4) N: right x, y, left x, y."""
    @property
    def hip_spring(self) -> _FloatArray:
        """(n, 2) N, on the left hip; 0 outside Phase 1."""
    @property
    def energy(self) -> _FloatArray:
        """(n, 4) J: kinetic, gravitational, spring, total."""
    @property
    def points(self) -> dict[str, _FloatArray]:
        """POINT_NAMES → (n, 2) m."""
    @property
    def events(self) -> list[_Event]: ...
    @property
    def summary(self) -> _Summary: ...
    def event_table(self) -> str: ...
    def to_csv(self, path: str | PathLike[str]) -> None:
        """One row per sample; the header carries units."""
    def to_pandas(self) -> Any:
        """A pandas.DataFrame with the CSV's columns (needs the ``pandas`` extra)."""
    def __len__(self) -> int: ...

def sweep(
    model: OnyshkoWinter,
    schedule: MomentSchedule,
    theta: _ArrayLike,
    omega: _ArrayLike,
    *,
    S: float | None = None,
    perturbations: Sequence[Sequence[str]],
    params: Sequence[Mapping[str, float] | None] | None = None,
    phase: _Phase | None = None,
    threads: int | None = None,
    integrator: _Integrator = "dopri5",
    rtol: float = 1e-6,
    atol: float = 1e-9,
    h: float = 1e-4,
    t_max: float = 1.5,
    impact: _Impact = "momentum",
    progress: Callable[[int, int], object] | None = None,
) -> _SweepTable:
    """One step per variant, in parallel with the GIL released; rows in input order and
    independent of ``threads``. A variant with bad inputs gets status ``"error"`` and a
    message in ``error``. ``progress(done, total)`` is called after each chunk; Ctrl-C
    stops after the running chunk and returns every finished row, the others with status
    ``"interrupted"``."""

def _synthetic_step() -> tuple[MomentSchedule, _FloatArray, _FloatArray, float]:
    """A fast four-transition step of gait-core's fixtures (tests): (schedule, θ, θ̇, S)."""

def _panic_for_tests(message: str) -> None:
    """Panic inside Rust (for tests: it must arrive as ``GaitError``)."""

class _ScenarioOptions(TypedDict):
    integrator: _Integrator
    rtol: float
    atol: float
    h: float
    h_max: float
    t_max: float
    record_dt: float | None | Literal["none"]
    impact: _Impact
    strict_contacts: bool
    event_tol: float
    max_steps: int

@final
class Scenario:
    """Body (Table A1), initial state, moment schedule and options. Immutable.

    Keyword options of ``simulate`` / ``with_options``: ``integrator, rtol, atol, h, h_max,
    t_max, record_dt, impact, strict_contacts``; the others keep the scenario's values."""

    @staticmethod
    def normal_walking() -> Scenario: ...
    @staticmethod
    def from_file(path: str | PathLike[str]) -> Scenario: ...
    @staticmethod
    def from_toml(text: str) -> Scenario: ...
    @staticmethod
    def from_arrays(
        theta: _ArrayLike,
        omega: _ArrayLike,
        schedule: MomentSchedule,
        *,
        S: float | None = None,
        params: Mapping[str, float] | None = None,
        phase: _Phase | None = None,
    ) -> Scenario: ...
    def to_file(self, path: str | PathLike[str]) -> None: ...
    def to_toml(self) -> str: ...
    @property
    def theta(self) -> _FloatArray:
        """(7,) rad."""
    @property
    def omega(self) -> _FloatArray:
        """(7,) rad/s."""
    @property
    def S(self) -> float: ...
    @property
    def phase(self) -> int: ...
    @property
    def schedule(self) -> MomentSchedule: ...
    @property
    def params(self) -> dict[str, float]: ...
    @property
    def options(self) -> _ScenarioOptions: ...
    def model(self) -> OnyshkoWinter: ...
    def with_perturbations(self, perturbations: Sequence[str]) -> Scenario: ...
    def with_schedule(self, schedule: MomentSchedule) -> Scenario: ...
    def with_params(self, params: Mapping[str, float]) -> Scenario: ...
    def with_options(self, **options: Any) -> Scenario: ...
    def simulate(self, **options: Any) -> Result: ...
    def __eq__(self, other: object) -> bool: ...

def simulate(scenario: Scenario, **options: Any) -> Result:
    """The scenario's step with its own parameters (``Scenario.simulate``)."""

def _time_simulate(scenario: Scenario, repeats: int, **options: Any) -> list[float]:
    """Seconds of each of ``repeats`` bare gait-core simulate calls (benchmarks)."""
