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
    "HuLinAbelAllaire",
    "HuResult",
    "MomentSchedule",
    "OnyshkoWinter",
    "Result",
    "Scenario",
    "SimulationError",
    "__version__",
    "_panic_for_tests",
    "_synthetic_step",
    "_time_simulate",
    "leg_inverse_dynamics",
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
        max_events: int = 1000,
        wall_clock_budget: float | None = None,
    ) -> Result:
        """One step (GIL released). ``phase`` defaults to 1, where ``S`` is required;
        ``record_dt=None`` records every integrator step; ``h`` is the fixed-step size.
        More than ``max_events`` events, or more than ``wall_clock_budget`` s of run time,
        end the step with status ``"aborted"`` and the reason (not an exception)."""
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
        """A new schedule with CLI-grammar perturbations, e.g. ``["left_ankle:phase1:+20%"]``
        (a list: a bare str raises TypeError)."""
    def at(self, t: float, phase: _Phase, phase_start: float = 0.0) -> _FloatArray:
        """The six moments (N·m), shape (6,)."""
    @property
    def kind(self) -> Literal["constant", "fourier", "table", "per_phase", "perturbed"]: ...
    def __eq__(self, other: object) -> bool: ...

@final
class Result:
    """The outcome of ``OnyshkoWinter.simulate``; arrays are read-only, one row per sample,
    built on first access and cached."""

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
    max_events: int = 1000,
    wall_clock_budget: float | None = None,
    progress: Callable[[int, int], object] | None = None,
) -> _SweepTable:
    """One step per variant, in parallel with the GIL released; rows in input order and
    independent of ``threads``. A variant with bad inputs gets status ``"error"`` and a
    message in ``error``. ``progress(done, total)`` is called after each chunk; Ctrl-C
    stops after the running chunk and returns every finished row, the others with status
    ``"interrupted"``. ``max_events`` and ``wall_clock_budget`` (s, per variant) end a
    variant with status ``"aborted"`` and its ``reason``."""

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
    stop_at_breakpoints: bool
    event_tol: float
    max_steps: int
    max_events: int
    wall_clock_budget: float | None

@final
class Scenario:
    """Body (Table A1), initial state, moment schedule and options. Immutable.

    Keyword options of ``simulate`` / ``with_options``: ``integrator, rtol, atol, h, h_max,
    t_max, record_dt, impact, strict_contacts, stop_at_breakpoints, max_events,
    wall_clock_budget``; the others keep the scenario's values. ``stop_at_breakpoints``
    (default True): DOPRI5 ends a step at every knot of a tabulated moment input and at
    the edges of a perturbation's time window (turn it off for a table sampled much more
    finely than DOPRI5's steps)."""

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
    def walk(self, steps: int, **options: Any) -> list[Result]:
        """Up to ``steps`` steps: heel-strike impact and left/right swap at each LHS; stops
        at the first step that does not complete; one Result per step."""
    def __eq__(self, other: object) -> bool: ...

def simulate(scenario: Scenario, **options: Any) -> Result:
    """The scenario's step with its own parameters (``Scenario.simulate``)."""

def _time_simulate(scenario: Scenario, repeats: int, **options: Any) -> list[float]:
    """Seconds of each of ``repeats`` bare gait-core simulate calls (benchmarks)."""

_HuCase: TypeAlias = Literal[
    "single_support_toe_fixed",
    "single_support_toe_sliding",
    "double_support_fixed",
    "double_support_sliding",
    "toe_sliding_heel_fixed",
    "toe_fixed_heel_sliding",
]
# None (k = 0), a constant ratio k = F_x / F_y, {"mu": μ, "v0": m/s} (k = −μ tanh(ẋ / v0)) or
# {"velocities": [...], "ratios": [...]} (a table k(ẋ)).
_Friction: TypeAlias = float | Mapping[str, Any] | None
# None (zero), (8,) constant, (times (n,), values (n, 8)) table, or tau(t, theta, omega).
_HuMoments: TypeAlias = (
    _ArrayLike
    | tuple[_ArrayLike, _ArrayLike]
    | Callable[[float, _FloatArray, _FloatArray], _ArrayLike]
    | None
)

class _HuForward(TypedDict):
    theta_ddot: _FloatArray  # (8,) rad/s²
    x_t_ddot: float  # m/s²
    forces: _FloatArray  # (18,) N, FORCES order
    toe_force: _FloatArray  # (2,) N, ground on the stance toe
    heel_force: _FloatArray  # (2,) N, ground on the swing heel
    heel_velocity: _FloatArray  # (2,) m/s
    heel_acceleration: _FloatArray  # (2,) m/s²
    cg_accelerations: _FloatArray  # (16,) m/s²

class _HuInverse(TypedDict):
    tau: _FloatArray  # (8,) or (n, 8) N·m, TORQUES order
    forces: _FloatArray  # (18,) or (n, 18) N
    toe_force: _FloatArray  # (2,) or (n, 2) N
    heel_force: _FloatArray  # (2,) or (n, 2) N

class _HuInverseCsv(TypedDict):
    t: _FloatArray  # (n,) s
    line: _IntArray  # (n,) 1-based CSV line of each sample
    theta: _FloatArray  # (n, 8) rad, smoothed
    omega: _FloatArray  # (n, 8) rad/s
    alpha: _FloatArray  # (n, 8) rad/s²
    x_t: _FloatArray  # (n,) m
    x_t_dot: _FloatArray  # (n,) m/s
    x_t_ddot: _FloatArray  # (n,) m/s²
    tau: _FloatArray  # (n, 8) N·m, TORQUES order
    forces: _FloatArray  # (n, 18) N, FORCES order
    toe_force: _FloatArray  # (n, 2) N, ground on the stance toe
    heel_force: _FloatArray  # (n, 2) N, ground on the swing heel

# "free" / None (single support, F_g8 = 0), "measured" (the F_g8x, F_g8y columns) or
# {"toe": k_t, "heel": k_h} (both contacts sliding, Hu et al. eqs. (12), (13)).
_HeelLoad: TypeAlias = Literal["free", "measured"] | Mapping[str, float] | None

class _HuEnergy(TypedDict):
    kinetic: float
    potential: float
    total: float

class _HuEvent(TypedDict):
    t: float
    kind: Literal[
        "heel_strike", "heel_off", "toe_off", "toe_slip", "toe_stick", "heel_slip", "heel_stick"
    ]
    case_before: _HuCase
    case_after: _HuCase

class _HuPiece(TypedDict):
    case: _HuCase
    t_start: float
    t_end: float
    samples: int
    constraint_drift: float  # m

@final
class HuLinAbelAllaire:
    """The nine-segment walker of Hu, Lin, Abel & Allaire: eight segments (stance toe,
    hindfoot, shank, thigh, HAT, swing thigh, shank, foot), θ absolute (rad), contacts at the
    stance toe tip (x_t, 0) and the swing heel eliminated per contact case.

    ``HuLinAbelAllaire(height=1.8, mass=75.0)`` (m, kg; Winter's tables) or
    ``HuLinAbelAllaire(body=dict_or_json)``; keyword-only."""

    CASES: Final[tuple[_HuCase, ...]]
    SEGMENTS: Final[tuple[str, ...]]
    TORQUES: Final[tuple[str, ...]]
    FORCES: Final[tuple[str, ...]]
    LANDMARKS: Final[tuple[str, ...]]

    def __new__(
        cls,
        *,
        height: float | None = None,
        mass: float | None = None,
        body: Mapping[str, Any] | str | None = None,
        gravity: float | None = None,
        toe_length_fraction: float | None = None,
        toe_mass_fraction: float | None = None,
        ankle_from_heel_fraction: float | None = None,
    ) -> HuLinAbelAllaire: ...
    @property
    def body(self) -> dict[str, Any]:
        """``segments`` (8 × mass kg, inertia kg·m², length m, cg_from_distal m, cg_normal m)
        and ``swing_heel`` (along, normal m)."""
    def to_json(self) -> str: ...
    @property
    def total_mass(self) -> float:
        """kg."""
    @property
    def gravity(self) -> float:
        """m/s²."""
    def accelerations(
        self,
        case: _HuCase,
        theta: _ArrayLike,
        omega: _ArrayLike,
        tau: _ArrayLike,
        *,
        x_t: float | None = None,
        x_t_dot: float | None = None,
        toe_friction: _Friction = None,
        heel_friction: _Friction = None,
    ) -> _FloatArray:
        """θ̈ (8,) rad/s² from θ (8,) rad, θ̇ (8,) rad/s, τ (8,) N·m."""
    def forward_dynamics(
        self,
        case: _HuCase,
        theta: _ArrayLike,
        omega: _ArrayLike,
        tau: _ArrayLike,
        *,
        x_t: float | None = None,
        x_t_dot: float | None = None,
        toe_friction: _Friction = None,
        heel_friction: _Friction = None,
    ) -> _HuForward: ...
    def inverse_dynamics(
        self,
        case: _HuCase,
        theta: _ArrayLike,
        omega: _ArrayLike,
        alpha: _ArrayLike,
        *,
        x_t: _ArrayLike | None = None,
        x_t_dot: _ArrayLike | None = None,
        x_t_ddot: _ArrayLike | None = None,
        heel_force: _ArrayLike | None = None,
    ) -> _HuInverse:
        """τ and F for θ̈ = ``alpha``; ``heel_force`` (2,) N is required in double support.
        (n, 8) kinematics (x_t… (n,), heel_force (n, 2)) give (n, 8), (n, 18), (n, 2)."""
    def inverse_dynamics_csv(
        self,
        path: str | PathLike[str],
        *,
        cutoff_hz: float,
        heel_load: _HeelLoad = None,
    ) -> _HuInverseCsv:
        """Inverse dynamics of every sample of a kinematics CSV (``t``, ``theta1`` …
        ``theta8`` in rad or deg, optional ``x_t``, ``F_g8x``, ``F_g8y``): Butterworth
        zero-lag smoothing at ``cutoff_hz``, central differences, then τ and F. Bad files
        raise GaitValueError naming file:line:column."""
    def inverse_dynamics_csv_text(
        self,
        text: str,
        *,
        cutoff_hz: float,
        heel_load: _HeelLoad = None,
        file_label: str = "<string>",
    ) -> _HuInverseCsv:
        """As ``inverse_dynamics_csv``, from CSV text named ``file_label`` in errors."""
    def inverse_forward_divergence(
        self,
        checkpoints: _ArrayLike,
        *,
        gravity: float | None = None,
        sample_dt: float | None = None,
        rtol: float | None = None,
        atol: float | None = None,
        motion: Mapping[str, _ArrayLike] | None = None,
    ) -> _FloatArray:
        """Hu et al. Sect. V: max_i |θ_i − θ_ref,i| (rad) at each checkpoint (s) when the
        inverse moments of a smooth single-support motion are fed forward. Defaults: the
        model's gravity, sample_dt 1e-3 s, rtol 1e-10, atol 1e-12, the built-in motion
        (``motion``: theta0, rate, amplitude, frequency, phase, each (8,))."""
    def energy(
        self,
        theta: _ArrayLike,
        omega: _ArrayLike,
        *,
        x_t: float | None = None,
        x_t_dot: float | None = None,
    ) -> _HuEnergy:
        """J."""
    def landmarks(self, theta: _ArrayLike, *, x_t: float | None = None) -> dict[str, _FloatArray]:
        """LANDMARKS → (2,) m."""
    def simulate(
        self,
        case: _HuCase,
        theta: _ArrayLike,
        omega: _ArrayLike,
        *,
        t_end: float,
        tau: _HuMoments = None,
        x_t: float | None = None,
        x_t_dot: float | None = None,
        t0: float | None = None,
        rtol: float | None = None,
        atol: float | None = None,
        h_max: float | None = None,
        toe_mu_static: float | None = None,
        toe_mu_kinetic: float | None = None,
        heel_mu_static: float | None = None,
        heel_mu_kinetic: float | None = None,
        max_transitions: int | None = None,
        samples_per_step: int | None = None,
    ) -> HuResult:
        """Forward simulation with contact-case switching until ``t_end`` (s) or toe-off.
        Defaults: rtol 1e-10, atol 1e-12, h_max 2e-3 s, μ_s 0.8, μ_k 0.6, 50 transitions."""

@final
class HuResult:
    """The outcome of ``HuLinAbelAllaire.simulate``; arrays are read-only, one row per sample."""

    @property
    def status(self) -> Literal["toe_off", "end_time", "gave_up", "max_transitions"]: ...
    @property
    def reason(self) -> str: ...
    @property
    def t_final(self) -> float:
        """s."""
    @property
    def final_case(self) -> _HuCase: ...
    @property
    def t(self) -> _FloatArray:
        """(n,) s."""
    @property
    def theta(self) -> _FloatArray:
        """(n, 8) rad."""
    @property
    def omega(self) -> _FloatArray:
        """(n, 8) rad/s."""
    @property
    def x_t(self) -> _FloatArray:
        """(n,) m."""
    @property
    def x_t_dot(self) -> _FloatArray:
        """(n,) m/s."""
    @property
    def heel(self) -> _FloatArray:
        """(n, 2) m, swing heel."""
    @property
    def case(self) -> _ObjectArray:
        """(n,) case names."""
    @property
    def events(self) -> list[_HuEvent]: ...
    @property
    def pieces(self) -> list[_HuPiece]: ...
    def __len__(self) -> int: ...

class _LegLoads(TypedDict):
    ankle_force: _FloatArray  # (2,) or (n, 2) N, on the foot
    ankle_moment: float | _FloatArray  # N·m, on the foot (< 0 plantarflexor)
    knee_force: _FloatArray
    knee_moment: float | _FloatArray  # on the leg (> 0 extensor)
    hip_force: _FloatArray
    hip_moment: float | _FloatArray  # on the thigh (< 0 extensor)

def leg_inverse_dynamics(
    *,
    foot_cg: _ArrayLike,
    foot_cg_acceleration: _ArrayLike,
    foot_alpha: _ArrayLike,
    leg_cg: _ArrayLike,
    leg_cg_acceleration: _ArrayLike,
    leg_alpha: _ArrayLike,
    thigh_cg: _ArrayLike,
    thigh_cg_acceleration: _ArrayLike,
    thigh_alpha: _ArrayLike,
    ankle: _ArrayLike,
    knee: _ArrayLike,
    hip: _ArrayLike,
    ground_force: _ArrayLike | None = None,
    cop: _ArrayLike | None = None,
    params: Mapping[str, Mapping[str, float]] | None = None,
    gravity: float = 9.81,
) -> _LegLoads:
    """Winter's bottom-up leg inverse dynamics (foot → leg → thigh) for one frame ((2,),
    scalars) or n frames ((n, 2), (n,)); m, m/s², rad/s², N."""
