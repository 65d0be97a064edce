"""The explorer's HTTP server: the static page plus a small JSON API (standard library only).

Endpoints (all on one ``ThreadingHTTPServer``, bound to 127.0.0.1 by default):

``GET /``
    The page (``static/index.html``, ``app.js``, ``style.css``; nothing is fetched from the
    internet).
``GET /api/default``
    The default scenario's payload (see :func:`result_payload`), computed once.
``POST /api/simulate`` (JSON body) or ``GET /api/simulate?QUERY`` (share-URL query)
    One step with the request's changes; the same payload. Bad input gives HTTP 400 with
    ``{"errors": {"field": "message"}}``; a fall or a divergence is a normal answer whose
    ``summary.status`` says so.
``GET /api/csv?QUERY``
    The trajectory (every recorded sample) as CSV, as ``Result.to_csv`` writes it.
``GET /api/scenario?QUERY``
    The scenario/perturbation file (JSON, see :func:`scenario_file`).

The request body (every part optional)::

    {"perturbations": [{"joint": "left_ankle", "phase": 1, "scale": 20, "offset": 0},
                       "right_knee:phase2:-10%"],
     "initial": {"dtheta": [0, 0, 0, 2, 0, 0, 0], "omega_scale": 0},
     "params": {"m_h": 60.0},
     "integrator": {"integrator": "dopri5", "rtol": 1e-8, "atol": 1e-10, "h": 1e-4,
                    "t_max": 1.5, "impact": "momentum"}}

``scale`` is the change of the moment in percent (20 → ×1.2, as the CLI's ``+20%``) and
``offset`` is added after scaling (N·m): ``M ← (1 + scale/100)·M + offset`` while the model is
in ``phase`` (1-4, or ``"always"``). A perturbation may also be a string in the CLI grammar
(``"left_ankle:phase1:+20%"``, ``"la:p1:*1.2"``, ``"M_la:always:+5Nm"``); time windows are
not shown by the explorer's grid and are refused. ``initial.dtheta`` adds degrees to θ1…θ7 and
``initial.omega_scale`` scales θ̇ by (1 + omega_scale/100); a changed posture (or a changed
segment length) is projected back onto the double-support constraints with
``OnyshkoWinter.make_consistent``.

The share-URL query carries the same request: ``p=left_ankle:phase1:+20%`` (repeated),
``dth1``…``dth7`` (deg), ``wscale`` (%), ``param.m_h=60``, ``integrator``, ``rtol``, ``atol``,
``h``, ``t_max``, ``impact``.
"""

from __future__ import annotations

import concurrent.futures
import json
import math
import os
import tempfile
import threading
import time
from dataclasses import dataclass, field
from http import HTTPStatus
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from typing import Any
from urllib.parse import parse_qs, urlencode, urlsplit

import numpy as np

import gaitdyn

STATIC_DIR = Path(__file__).resolve().parent / "static"
STATIC_FILES = {
    "index.html": "text/html; charset=utf-8",
    "app.js": "text/javascript; charset=utf-8",
    "style.css": "text/css; charset=utf-8",
}

#: Joints in ``MOMENT_NAMES`` order (the CLI grammar's long names).
JOINTS = ("right_ankle", "right_knee", "right_hip", "left_hip", "left_knee", "left_ankle")
PHASES = (1, 2, 3, 4)
PHASE_NAMES = {1: "double support", 2: "heel pivot", 3: "foot flat", 4: "toe pivot"}
_WINDOW_PHASE = {"DoubleSupport": 1, "HeelPivot": 2, "FootFlat": 3, "ToePivot": 4}
#: The events drawn on the timeline (the others are diagnostics, listed only).
KEY_EVENTS = ("LTO", "RFF", "RHO", "LHS")

MAX_FRAMES = 200
SIM_TIMEOUT = 10.0  # s: a request waits at most this long for its worker
MAX_BODY = 1 << 20
MAX_PENDING = 8

INTEGRATORS = ("dopri5", "rk4", "euler", "dopri5_fixed")
IMPACTS = ("momentum", "zero_velocity")
DEFAULT_INTEGRATOR: dict[str, Any] = {
    "integrator": "dopri5",
    "rtol": 1e-8,
    "atol": 1e-10,
    "h": 1e-4,
    "t_max": 1.5,
    "impact": "momentum",
}
# (low, high) inclusive bounds that keep one request well under the timeout.
_NUM_BOUNDS = {
    "rtol": (1e-12, 1e-2),
    "atol": (1e-14, 1e-2),
    "h": (1e-5, 5e-3),
    "t_max": (0.01, 3.0),
}
SCALE_BOUND = 500.0  # %
OFFSET_BOUND = 500.0  # N·m
DTHETA_BOUND = 30.0  # deg
OMEGA_SCALE_BOUND = 100.0  # %
# Parameters that change no point of the geometry (a changed one keeps the state consistent).
_NON_GEOMETRIC = {"m_f", "I_f", "m_s", "I_s", "m_t", "I_t", "m_h", "I_h", "S_k", "f", "g"}
#: Parameters the page offers as sliders: (symbol, label, min, max, step).
PAGE_PARAMS = (
    ("m_h", "HAT mass m_h (kg)", 30.0, 90.0, 0.5),
    ("m_t", "thigh mass m_t (kg)", 4.0, 14.0, 0.1),
)


class RequestError(Exception):
    """Bad input: ``errors`` maps each field (an API path such as ``params.m_h``) to a message."""

    def __init__(self, errors: dict[str, str]):
        super().__init__("; ".join(f"{k}: {v}" for k, v in errors.items()))
        self.errors = errors


# --------------------------------------------------------------------------- the base scenario


@dataclass(frozen=True)
class BaseScenario:
    """The unperturbed step every request modifies."""

    name: str
    label: str
    note: str
    fallback: bool
    schedule: gaitdyn.MomentSchedule
    theta: np.ndarray
    omega: np.ndarray
    S: float
    params: dict[str, float] = field(default_factory=dict)
    #: The scenario's own integrator settings (the page's defaults).
    integrator: dict[str, Any] = field(default_factory=lambda: dict(DEFAULT_INTEGRATOR))
    record_dt: float | None = 1e-3
    phase: int = 1

    def simulate_kwargs(self, integrator: dict[str, Any]) -> dict[str, Any]:
        return {**integrator, "record_dt": self.record_dt, "phase": self.phase}


def _synthetic() -> BaseScenario:
    schedule, theta, omega, S = gaitdyn._core._synthetic_step()
    return BaseScenario(
        name="synthetic_step",
        label="synthetic step (gait-core test fixture)",
        note="",
        fallback=True,
        schedule=schedule,
        theta=np.asarray(theta, dtype=float),
        omega=np.asarray(omega, dtype=float),
        S=float(S),
    )


def _scenario_params(p: Any) -> dict[str, float]:
    if p is None:
        return {}
    if isinstance(p, gaitdyn.OnyshkoWinter):
        return dict(p.params)
    return {str(k): float(v) for k, v in dict(p).items()}


def _scenario_options(sc: Any) -> tuple[dict[str, Any], float | None]:
    """The integrator settings of ``sc.options`` that ``OnyshkoWinter.simulate`` takes."""
    opts = dict(getattr(sc, "options", None) or {})
    integ = dict(DEFAULT_INTEGRATOR)
    for k in DEFAULT_INTEGRATOR:
        if k in opts and opts[k] is not None:
            integ[k] = opts[k] if isinstance(opts[k], str) else float(opts[k])
    rd = opts.get("record_dt", 1e-3)
    record_dt = None if rd in (None, "none") else float(rd)
    return integ, record_dt


def load_base_scenario() -> BaseScenario:
    """``gaitdyn.Scenario.normal_walking()`` if the binding exists and its step completes as
    a walk (every shank and thigh keeps pointing up the body, i.e. no folded or spinning
    leg); otherwise gait-core's synthetic four-transition step
    (``gaitdyn._core._synthetic_step``)."""
    scenario_cls = getattr(gaitdyn, "Scenario", None)
    if scenario_cls is None:
        fb = _synthetic()
        return _with_note(fb, "gaitdyn.Scenario is not available in this build")
    try:
        sc = scenario_cls.normal_walking()
        integ, record_dt = _scenario_options(sc)
        base = BaseScenario(
            name="normal_walking",
            label="normal walking (Winter's gait-lab data)",
            note="",
            fallback=False,
            schedule=sc.schedule,
            theta=np.asarray(sc.theta, dtype=float),
            omega=np.asarray(sc.omega, dtype=float),
            S=float(sc.S),
            params=_scenario_params(getattr(sc, "params", None)),
            integrator=integ,
            record_dt=record_dt,
            phase=int(getattr(sc, "phase", 1) or 1),
        )
        res = gaitdyn.OnyshkoWinter(base.params or None).simulate(
            base.schedule, base.theta, base.omega, S=base.S, **base.simulate_kwargs(integ)
        )
    except Exception as e:  # any failure of the new binding: fall back, and say why
        return _with_note(_synthetic(), f"Scenario.normal_walking() failed ({e})")
    if res.status != "completed":
        why = f"Scenario.normal_walking() does not complete a step (status {res.status})"
        return _with_note(_synthetic(), why)
    if not _walks_without_folding(res):
        why = (
            "Scenario.normal_walking() completes the step but a leg folds past horizontal "
            "on the way (see the README, 'The default step')"
        )
        return _with_note(_synthetic(), why)
    return base


def _walks_without_folding(res) -> bool:
    """Every shank and thigh (θ2, θ3, θ5, θ6) keeps pointing up the body (sin θ > 0)."""
    legs = np.sin(np.asarray(res.theta)[:, [1, 2, 4, 5]])
    return legs.size == 0 or float(legs.min()) > 0.0


def _with_note(b: BaseScenario, why: str) -> BaseScenario:
    note = (
        f"Default: the synthetic step of gait-core's tests (constant joint moments, a 0.278 s "
        f"step LTO → RFF → RHO → LHS), because {why}."
    )
    return BaseScenario(
        b.name,
        b.label,
        note,
        True,
        b.schedule,
        b.theta,
        b.omega,
        b.S,
        b.params,
        b.integrator,
        b.record_dt,
        b.phase,
    )


# ------------------------------------------------------------------------------------ requests


@dataclass
class SimRequest:
    """A validated request. ``grid[(joint, phase)] = (scale factor, offset N·m)``."""

    grid: dict[tuple[int, int], tuple[float, float]] = field(default_factory=dict)
    dtheta: list[float] = field(default_factory=lambda: [0.0] * 7)  # deg
    omega_scale: float = 0.0  # %
    params: dict[str, float] = field(default_factory=dict)
    integrator: dict[str, Any] = field(default_factory=lambda: dict(DEFAULT_INTEGRATOR))
    #: The base scenario's integrator settings (what "default" means in ``query``).
    defaults: dict[str, Any] = field(default_factory=lambda: dict(DEFAULT_INTEGRATOR))

    # -- derived forms
    def perturbation_strings(self) -> list[str]:
        """The grid in the CLI grammar (scale first, then offset: ``M ← s·M + o``)."""
        out = []
        for (j, p), (s, o) in sorted(self.grid.items()):
            pct = _clean((s - 1.0) * 100.0)
            if pct != 0.0:
                out.append(f"{JOINTS[j]}:phase{p}:{_fmt(pct, signed=True)}%")
            if o != 0.0:
                out.append(f"{JOINTS[j]}:phase{p}:{_fmt(_clean(o), signed=True)}Nm")
        return out

    def perturbation_dicts(self) -> list[dict[str, Any]]:
        return [
            {
                "joint": JOINTS[j],
                "phase": p,
                "scale": _clean((s - 1.0) * 100.0),
                "offset": _clean(o),
            }
            for (j, p), (s, o) in sorted(self.grid.items())
            if s != 1.0 or o != 0.0
        ]

    def initial_dict(self) -> dict[str, Any]:
        return {"dtheta": [_clean(v) for v in self.dtheta], "omega_scale": _clean(self.omega_scale)}

    def is_default(self) -> bool:
        return (
            not self.perturbation_strings()
            and not any(self.dtheta)
            and self.omega_scale == 0.0
            and not self.params
            and self.integrator == self.defaults
        )

    def query(self) -> str:
        """The share-URL query string (without ``?``)."""
        items: list[tuple[str, str]] = [("p", s) for s in self.perturbation_strings()]
        items += [(f"dth{i + 1}", _fmt(v)) for i, v in enumerate(self.dtheta) if v]
        if self.omega_scale:
            items.append(("wscale", _fmt(self.omega_scale)))
        items += [(f"param.{k}", _fmt(v)) for k, v in sorted(self.params.items())]
        for k, v in self.integrator.items():
            if v != self.defaults[k]:
                items.append((k, v if isinstance(v, str) else _fmt(v)))
        return urlencode(items, safe=":")

    def as_json(self) -> dict[str, Any]:
        return {
            "perturbations": self.perturbation_dicts(),
            "strings": self.perturbation_strings(),
            "initial": self.initial_dict(),
            "params": dict(self.params),
            "integrator": dict(self.integrator),
            "query": self.query(),
        }


def _clean(v: float) -> float:
    r = round(float(v), 9)
    return 0.0 if r == 0 else r


def _fmt(v: float, signed: bool = False) -> str:
    s = format(float(v), "+.12g" if signed else ".12g")
    return s


def _number(v: Any, name: str, errors: dict[str, str], lo: float, hi: float) -> float | None:
    if isinstance(v, bool) or v is None:
        errors[name] = "must be a number"
        return None
    try:
        x = float(v)
    except (TypeError, ValueError):
        errors[name] = f"must be a number, got {v!r}"
        return None
    if not math.isfinite(x):
        errors[name] = "must be finite"
        return None
    if not lo <= x <= hi:
        errors[name] = f"must be between {lo:g} and {hi:g}, got {x:g}"
        return None
    return x


_ZERO = gaitdyn.MomentSchedule.constant([0.0] * 6)


def _parse_string(s: str) -> list[tuple[int, int, float, float]]:
    """A CLI-grammar perturbation → [(joint, phase, scale, offset)], parsed by gait-core."""
    try:
        d = json.loads(_ZERO.perturbed([s]).to_json())["perturbations"][0]
    except gaitdyn.GaitValueError as e:
        msg = str(e)
        raise ValueError(msg.split("invalid argument `perturbation`: ", 1)[-1]) from None
    joint = gaitdyn.MOMENT_NAMES.index(d["joint"])
    w = d["window"]
    if w == "always":
        phases = list(PHASES)
    elif isinstance(w, dict) and "phase" in w:
        phases = [_WINDOW_PHASE[w["phase"]]]
    else:
        raise ValueError(f"`{s}`: the explorer shows phase windows only (phase1…phase4, always)")
    return [(joint, p, float(d["scale"]), float(d["offset"])) for p in phases]


def _joint(v: Any) -> int:
    if isinstance(v, bool):
        raise ValueError("expected a joint name")
    if isinstance(v, int):
        v = str(v)
    if not isinstance(v, str):
        raise ValueError("expected a joint name such as left_ankle")
    try:
        return _parse_string(f"{v}:always:*1")[0][0]
    except ValueError:
        raise ValueError(f"unknown joint {v!r} (expected one of {', '.join(JOINTS)})") from None


def _phases(v: Any) -> list[int]:
    if isinstance(v, str):
        t = v.strip().lower()
        if t in ("always", "all", "*"):
            return list(PHASES)
        t = t.removeprefix("phase").removeprefix("p")
        if t.isdigit():
            v = int(t)
    if isinstance(v, (int, float)) and not isinstance(v, bool) and v in PHASES:
        return [int(v)]
    raise ValueError(f"expected a phase 1…4 or 'always', got {v!r}")


def parse_request(body: Any, defaults: dict[str, Any] | None = None) -> SimRequest:
    """Validates a request (the JSON body); raises :class:`RequestError` naming each bad field.
    ``defaults``: the base scenario's integrator settings (``DEFAULT_INTEGRATOR`` if None)."""
    if body is None:
        body = {}
    if not isinstance(body, dict):
        raise RequestError({"body": "expected a JSON object"})
    errors: dict[str, str] = {}
    d = dict(defaults if defaults is not None else DEFAULT_INTEGRATOR)
    req = SimRequest(integrator=dict(d), defaults=d)
    known = {"perturbations", "initial", "params", "integrator"}
    for k in body:
        if k not in known:
            errors[str(k)] = f"unknown field (expected {', '.join(sorted(known))})"

    # perturbations
    perts = body.get("perturbations") or []
    if not isinstance(perts, list):
        errors["perturbations"] = "expected a list"
        perts = []
    for i, p in enumerate(perts):
        name = f"perturbations[{i}]"
        entries: list[tuple[int, int, float, float]] = []
        if isinstance(p, str):
            try:
                entries = _parse_string(p)
            except ValueError as e:
                errors[name] = str(e)
                continue
        elif isinstance(p, dict):
            bad = False
            for k in p:
                if k not in ("joint", "phase", "scale", "offset"):
                    errors[f"{name}.{k}"] = "unknown field (expected joint, phase, scale, offset)"
                    bad = True
            try:
                j = _joint(p.get("joint"))
            except ValueError as e:
                errors[f"{name}.joint"] = str(e)
                bad = True
            try:
                phases = _phases(p.get("phase"))
            except ValueError as e:
                errors[f"{name}.phase"] = str(e)
                bad = True
            sc = _number(p.get("scale", 0.0), f"{name}.scale", errors, -SCALE_BOUND, SCALE_BOUND)
            of = _number(
                p.get("offset", 0.0), f"{name}.offset", errors, -OFFSET_BOUND, OFFSET_BOUND
            )
            if bad or sc is None or of is None:
                continue
            entries = [(j, ph, 1.0 + sc / 100.0, of) for ph in phases]
        else:
            errors[name] = "expected an object {joint, phase, scale, offset} or a string"
            continue
        for j, ph, s, o in entries:  # compose in order: s2·(s1·M + o1) + o2
            s0, o0 = req.grid.get((j, ph), (1.0, 0.0))
            req.grid[(j, ph)] = (s0 * s, o0 * s + o)

    # initial-state tweaks
    init = body.get("initial") or {}
    if not isinstance(init, dict):
        errors["initial"] = "expected an object {dtheta, omega_scale}"
        init = {}
    for k in init:
        if k not in ("dtheta", "omega_scale"):
            errors[f"initial.{k}"] = "unknown field (expected dtheta, omega_scale)"
    dth = init.get("dtheta", [0.0] * 7)
    if isinstance(dth, dict):  # {"4": 2.0} or {"theta4": 2.0}
        lst = [0.0] * 7
        for k, v in dth.items():
            key = str(k).removeprefix("theta")
            if key.isdigit() and 1 <= int(key) <= 7:
                lst[int(key) - 1] = v
            else:
                errors[f"initial.dtheta.{k}"] = "expected a segment number 1…7"
        dth = lst
    if not isinstance(dth, list) or len(dth) != 7:
        errors["initial.dtheta"] = "expected 7 numbers (deg, θ1…θ7)"
    else:
        for i, v in enumerate(dth):
            x = _number(v, f"initial.dtheta[{i}]", errors, -DTHETA_BOUND, DTHETA_BOUND)
            if x is not None:
                req.dtheta[i] = x
    ws = _number(
        init.get("omega_scale", 0.0),
        "initial.omega_scale",
        errors,
        -OMEGA_SCALE_BOUND,
        OMEGA_SCALE_BOUND,
    )
    if ws is not None:
        req.omega_scale = ws

    # parameter overrides
    params = body.get("params") or {}
    if not isinstance(params, dict):
        errors["params"] = "expected an object {symbol: value}"
        params = {}
    for k, v in params.items():
        name = f"params.{k}"
        if k not in gaitdyn.PARAM_NAMES:
            errors[name] = f"unknown parameter (expected one of {', '.join(gaitdyn.PARAM_NAMES)})"
            continue
        x = _number(v, name, errors, -math.inf, math.inf)
        if x is None:
            continue
        try:
            gaitdyn.OnyshkoWinter({k: x})
        except gaitdyn.GaitValueError as e:
            errors[name] = str(e).split(": ", 1)[-1]
            continue
        req.params[k] = x

    # integrator settings
    integ = body.get("integrator") or {}
    if not isinstance(integ, dict):
        errors["integrator"] = "expected an object"
        integ = {}
    for k, v in integ.items():
        name = f"integrator.{k}"
        if k == "integrator":
            if v not in INTEGRATORS:
                errors[name] = f"expected one of {', '.join(INTEGRATORS)}"
            else:
                req.integrator[k] = v
        elif k == "impact":
            if v not in IMPACTS:
                errors[name] = f"expected one of {', '.join(IMPACTS)}"
            else:
                req.integrator[k] = v
        elif k in _NUM_BOUNDS:
            x = _number(v, name, errors, *_NUM_BOUNDS[k])
            if x is not None:
                req.integrator[k] = x
        else:
            errors[name] = f"unknown setting (expected {', '.join(DEFAULT_INTEGRATOR)})"
    if errors:
        raise RequestError(errors)
    return req


def body_from_query(query: str) -> dict[str, Any]:
    """The share-URL query as a request body (see the module docs)."""
    qs = parse_qs(query, keep_blank_values=True)
    body: dict[str, Any] = {}
    if "p" in qs:
        body["perturbations"] = [s for s in qs["p"] if s.strip()]
    dth: list[Any] = [0.0] * 7
    init: dict[str, Any] = {}
    params: dict[str, Any] = {}
    integ: dict[str, Any] = {}
    unknown: dict[str, str] = {}
    for k, vals in qs.items():
        v = vals[-1]
        if k == "p":
            continue
        if k.startswith("dth") and k[3:].isdigit() and 1 <= int(k[3:]) <= 7:
            dth[int(k[3:]) - 1] = v
            init["dtheta"] = dth
        elif k == "wscale":
            init["omega_scale"] = v
        elif k.startswith("param."):
            params[k[6:]] = v
        elif k in DEFAULT_INTEGRATOR:
            integ[k] = v
        else:
            unknown[k] = "unknown query parameter"
    if unknown:
        raise RequestError(unknown)
    if init:
        body["initial"] = init
    if params:
        body["params"] = params
    if integ:
        body["integrator"] = integ
    return body


# ---------------------------------------------------------------------------------- simulation


@dataclass
class Run:
    request: SimRequest
    result: Any  # gaitdyn.Result, or None after a numerical failure
    error: str
    theta0: np.ndarray
    omega0: np.ndarray
    S0: float
    schedule: gaitdyn.MomentSchedule
    projection: float  # max |Δθ| (rad) of the double-support projection, 0 if none
    elapsed: float


def run(base: BaseScenario, req: SimRequest) -> Run:
    """Simulates one request (in the calling thread; ``simulate`` releases the GIL)."""
    t0 = time.perf_counter()
    params = {**base.params, **req.params}
    try:
        model = gaitdyn.OnyshkoWinter(params or None)
    except gaitdyn.GaitValueError as e:
        raise RequestError({"params": str(e)}) from None
    schedule = base.schedule.perturbed(req.perturbation_strings())
    theta = base.theta + np.radians(req.dtheta)
    omega = base.omega * (1.0 + req.omega_scale / 100.0)
    S = base.S
    projection = 0.0
    geometric = any(k not in _NON_GEOMETRIC for k in req.params)
    if (any(req.dtheta) or req.omega_scale or geometric) and base.phase == 1:
        try:
            theta, omega, S, report = model.make_consistent(theta, omega)
        except gaitdyn.GaitError as e:
            raise RequestError(
                {"initial": f"no double-support posture near this one: {e}"}
            ) from None
        projection = float(report["max_delta_theta"])
    ig = req.integrator
    result, error = None, ""
    try:
        result = model.simulate(schedule, theta, omega, S=S, **base.simulate_kwargs(ig))
    except gaitdyn.GaitValueError as e:
        raise RequestError({"integrator": str(e)}) from None
    except gaitdyn.GaitError as e:  # a numerical failure is shown as a status, not an error
        error = str(e)
    return Run(
        req,
        result,
        error,
        np.asarray(theta),
        np.asarray(omega),
        float(S),
        schedule,
        projection,
        time.perf_counter() - t0,
    )


def _finite_list(a: np.ndarray, digits: int = 5) -> list[Any]:
    a = np.asarray(a, dtype=float)
    ok = np.isfinite(a) & (np.abs(a) < 1e12)
    r = np.round(np.where(ok, a, 0.0), digits).tolist()
    if ok.all():
        return r
    flat_ok = ok.tolist()

    def fix(x: Any, m: Any) -> Any:
        if isinstance(x, list):
            return [fix(xi, mi) for xi, mi in zip(x, m)]
        return x if m else None

    return fix(r, flat_ok)


def _scalar(v: Any) -> Any:
    if isinstance(v, (float, np.floating)):
        v = float(v)
        return v if math.isfinite(v) else None
    if isinstance(v, np.integer):
        return int(v)
    if isinstance(v, np.ndarray):
        return _finite_list(v, 9)
    return v


def joint_angles(theta: np.ndarray) -> np.ndarray:
    """(n, 6) deg in ``MOMENT_NAMES`` order: the segment above minus the segment below,
    wrapped to [-180, 180)."""
    th = np.degrees(np.asarray(theta, dtype=float))
    a, b = [1, 2, 3, 3, 4, 5], [0, 1, 2, 4, 5, 6]
    return np.mod(th[:, a] - th[:, b] + 180.0, 360.0) - 180.0


def result_payload(base: BaseScenario, r: Run) -> dict[str, Any]:
    """The JSON answer: summary, events, ~200 frames of points and the curves."""
    res = r.result
    scenario = {
        "name": base.name,
        "label": base.label,
        "note": base.note,
        "fallback": base.fallback,
    }
    common: dict[str, Any] = {
        "scenario": scenario,
        "request": r.request.as_json(),
        "initial": {
            "theta": _finite_list(r.theta0, 9),
            "omega": _finite_list(r.omega0, 9),
            "S": _scalar(r.S0),
            "projection_deg": _clean(math.degrees(r.projection)),
        },
        "elapsed_ms": round(r.elapsed * 1e3, 2),
    }
    if res is None:
        common.update(
            summary={
                "status": "error",
                "reason": r.error,
                "step_time": None,
                "step_length": None,
                "peak_vertical_grf": None,
                "final_phase": None,
                "n_samples": 0,
            },
            events=[],
            frames={"t": [], "phase": [], "points": {}},
            curves={"t": [], "joint_angles": [], "moments": [], "grf": []},
        )
        return common
    n = len(res)
    idx = np.unique(np.linspace(0, n - 1, min(n, MAX_FRAMES)).round().astype(int))
    s = res.summary
    summary = {
        "status": s["status"],
        "reason": s["reason"],
        "step_time": _scalar(s["step_time"]),
        "step_length": _scalar(s["step_length"]),
        "peak_vertical_grf": _scalar(s["peak_vertical_grf"]),
        "final_phase": int(s["final_phase"]),
        "n_samples": n,
        "t_end": _scalar(res.t[-1]) if n else None,
    }
    events = [{k: _scalar(v) for k, v in e.items()} for e in res.events]
    for name in KEY_EVENTS:
        summary[f"t_{name}"] = next((e["t"] for e in events if e["name"] == name), None)
    fall = next((e for e in events if e["name"].startswith("FALL")), None)
    summary["t_FALL"] = fall["t"] if fall else None
    t = res.t[idx]
    pts = res.points
    common.update(
        summary=summary,
        events=events,
        frames={
            "t": _finite_list(t, 6),
            "phase": res.phase[idx].astype(int).tolist(),
            "points": {k: _finite_list(v[idx], 5) for k, v in pts.items()},
        },
        curves={
            "t": _finite_list(t, 6),
            "joint_angles": _finite_list(joint_angles(res.theta[idx]), 3),
            "moments": _finite_list(res.moments[idx], 3),
            "grf": _finite_list(res.grf[idx], 2),
        },
    )
    return common


def scenario_file(base: BaseScenario, r: Run) -> dict[str, Any]:
    """The scenario/perturbation file: ``perturbations`` (CLI grammar, for
    ``python -m gaitdyn`` and ``Scenario.with_perturbations``) plus everything needed to
    reproduce the step with the Python API (``MomentSchedule.from_json(json.dumps(d["schedule"]))``,
    ``OnyshkoWinter(d["params"] or None).simulate(schedule, d["theta"], d["omega"], S=d["S"],
    **d["integrator"])``)."""
    req = r.request
    return {
        "gaitdyn": "scenario",
        "version": 1,
        "base": base.name,
        "perturbations": req.perturbation_strings(),
        "initial": req.initial_dict(),
        "params": {**base.params, **req.params},
        "param_overrides": dict(req.params),
        "integrator": dict(req.integrator),
        "record_dt": base.record_dt,
        "phase": base.phase,
        "theta": [float(v) for v in r.theta0],
        "omega": [float(v) for v in r.omega0],
        "S": float(r.S0),
        "schedule": json.loads(r.schedule.to_json()),
        "query": req.query(),
    }


class Explorer:
    """The state shared by the request handlers: the base scenario, the worker pool, caches."""

    def __init__(self, base: BaseScenario | None = None, timeout: float = SIM_TIMEOUT):
        self.base = base if base is not None else load_base_scenario()
        self.timeout = timeout
        self.pool = concurrent.futures.ThreadPoolExecutor(
            max_workers=max(2, min(8, os.cpu_count() or 2)), thread_name_prefix="gaitdyn-sim"
        )
        self._pending = 0
        self._lock = threading.Lock()
        self._default: dict[str, Any] | None = None

    def run(self, req: SimRequest) -> Run:
        """Runs ``req`` in a worker thread and waits at most ``timeout`` s."""
        with self._lock:
            if self._pending >= MAX_PENDING:
                raise Busy("too many simulations in progress; try again")
            self._pending += 1
        fut = self.pool.submit(run, self.base, req)

        def done(_f: Any) -> None:
            with self._lock:
                self._pending -= 1

        fut.add_done_callback(done)
        try:
            return fut.result(timeout=self.timeout)
        except concurrent.futures.TimeoutError:
            raise Timeout(
                f"the simulation did not finish within {self.timeout:g} s; "
                "use a larger step h, a looser tolerance or a shorter t_max"
            ) from None

    def payload(self, req: SimRequest) -> dict[str, Any]:
        if req.is_default():
            return self.default_payload()
        return result_payload(self.base, self.run(req))

    def default_payload(self) -> dict[str, Any]:
        with self._lock:
            cached = self._default
        if cached is None:
            d = dict(self.base.integrator)
            cached = result_payload(self.base, self.run(SimRequest(integrator=dict(d), defaults=d)))
            cached["meta"] = self.meta()
            with self._lock:
                self._default = cached
        return cached

    def meta(self) -> dict[str, Any]:
        model = gaitdyn.OnyshkoWinter(self.base.params or None)
        return {
            "joints": list(JOINTS),
            "moment_names": list(gaitdyn.MOMENT_NAMES),
            "phases": [{"number": p, "name": PHASE_NAMES[p]} for p in PHASES],
            "params": [
                {
                    "symbol": k,
                    "label": lab,
                    "min": lo,
                    "max": hi,
                    "step": st,
                    "default": model.params[k],
                }
                for k, lab, lo, hi, st in PAGE_PARAMS
            ],
            "integrator": dict(self.base.integrator),
            "integrators": list(INTEGRATORS),
            "impacts": list(IMPACTS),
            "bounds": {
                "scale": SCALE_BOUND,
                "offset": OFFSET_BOUND,
                "dtheta": DTHETA_BOUND,
                "omega_scale": OMEGA_SCALE_BOUND,
                **{k: list(v) for k, v in _NUM_BOUNDS.items()},
            },
            "theta0_deg": _finite_list(np.degrees(self.base.theta), 3),
            "version": gaitdyn.__version__,
        }

    def close(self) -> None:
        self.pool.shutdown(wait=False, cancel_futures=True)


class Busy(Exception):
    pass


class Timeout(Exception):
    pass


# ------------------------------------------------------------------------------------- the HTTP


_LOOPBACK_NAMES = {"127.0.0.1", "localhost", "::1", "[::1]"}


class Handler(BaseHTTPRequestHandler):
    server: ExplorerServer
    server_version = "gaitdyn-explore"
    protocol_version = "HTTP/1.1"

    def log_message(self, format: str, *args: Any) -> None:
        if self.server.verbose:
            super().log_message(format, *args)

    # -- helpers
    def _send(self, status: int, body: bytes, ctype: str, extra: dict[str, str] | None = None):
        self.send_response(status)
        self.send_header("Content-Type", ctype)
        self.send_header("Content-Length", str(len(body)))
        self.send_header("Cache-Control", "no-store")
        self.send_header("X-Content-Type-Options", "nosniff")
        self.send_header(
            "Content-Security-Policy",
            "default-src 'self'; img-src 'self' data:; style-src 'self'; script-src 'self'",
        )
        for k, v in (extra or {}).items():
            self.send_header(k, v)
        self.end_headers()
        if self.command != "HEAD":
            self.wfile.write(body)

    def _json(self, status: int, obj: Any, extra: dict[str, str] | None = None) -> None:
        body = json.dumps(obj, allow_nan=False, separators=(",", ":")).encode()
        self._send(status, body, "application/json; charset=utf-8", extra)

    def _errors(self, status: int, errors: dict[str, str]) -> None:
        self._json(status, {"errors": errors})

    def _host_ok(self) -> bool:
        if not self.server.loopback:
            return True
        host = (self.headers.get("Host") or "").strip()
        name = host.rsplit(":", 1)[0] if not host.endswith("]") else host
        return name in _LOOPBACK_NAMES

    def _guard(self, fn: Any, *args: Any) -> None:
        try:
            fn(*args)
        except RequestError as e:
            self._errors(HTTPStatus.BAD_REQUEST, e.errors)
        except Busy as e:
            self._errors(HTTPStatus.SERVICE_UNAVAILABLE, {"server": str(e)})
        except Timeout as e:
            self._errors(HTTPStatus.GATEWAY_TIMEOUT, {"integrator": str(e)})
        except (BrokenPipeError, ConnectionResetError):
            pass
        except Exception as e:  # never an unhandled traceback page
            self._errors(HTTPStatus.INTERNAL_SERVER_ERROR, {"server": f"{type(e).__name__}: {e}"})

    # -- verbs
    def do_HEAD(self) -> None:
        self.do_GET()

    def do_GET(self) -> None:
        if not self._host_ok():
            return self._errors(HTTPStatus.FORBIDDEN, {"host": "unexpected Host header"})
        url = urlsplit(self.path)
        path = url.path
        if path in ("/", "/index.html"):
            return self._static("index.html")
        if path.startswith("/static/"):
            return self._static(path[len("/static/") :])
        if path == "/api/default":
            return self._guard(lambda: self._json(200, self.server.explorer.default_payload()))
        if path == "/api/simulate":
            return self._guard(self._simulate, body_from_query, url.query)
        if path == "/api/csv":
            return self._guard(self._csv, url.query)
        if path == "/api/scenario":
            return self._guard(self._scenario, url.query)
        if path == "/favicon.ico":
            return self._send(HTTPStatus.NO_CONTENT, b"", "image/x-icon")
        return self._errors(HTTPStatus.NOT_FOUND, {"path": f"no such page: {path}"})

    def do_POST(self) -> None:
        if not self._host_ok():
            return self._errors(HTTPStatus.FORBIDDEN, {"host": "unexpected Host header"})
        path = urlsplit(self.path).path
        if path != "/api/simulate":
            return self._errors(HTTPStatus.NOT_FOUND, {"path": f"no such endpoint: {path}"})
        try:
            n = int(self.headers.get("Content-Length") or 0)
        except ValueError:
            n = -1
        if not 0 <= n <= MAX_BODY:
            return self._errors(HTTPStatus.BAD_REQUEST, {"body": "missing or too large body"})
        raw = self.rfile.read(n) if n else b"{}"
        try:
            body = json.loads(raw.decode("utf-8") or "{}")
        except (UnicodeDecodeError, json.JSONDecodeError) as e:
            return self._errors(HTTPStatus.BAD_REQUEST, {"body": f"not JSON: {e}"})
        return self._guard(self._simulate, lambda b: b, body)

    # -- endpoints
    def _static(self, name: str) -> None:
        if name not in STATIC_FILES:
            return self._errors(HTTPStatus.NOT_FOUND, {"path": f"no such file: {name}"})
        body = (STATIC_DIR / name).read_bytes()
        self._send(HTTPStatus.OK, body, STATIC_FILES[name])

    def _simulate(self, to_body: Any, raw: Any) -> None:
        req = parse_request(to_body(raw), self.server.explorer.base.integrator)
        self._json(HTTPStatus.OK, self.server.explorer.payload(req))

    def _csv(self, query: str) -> None:
        ex = self.server.explorer
        r = ex.run(parse_request(body_from_query(query), ex.base.integrator))
        if r.result is None:
            raise RequestError({"simulation": r.error})
        with tempfile.TemporaryDirectory(prefix="gaitdyn-explore-") as d:
            p = Path(d) / "trajectory.csv"
            r.result.to_csv(p)
            body = p.read_bytes()
        fname = f"gaitdyn-{ex.base.name}{'-perturbed' if query else ''}.csv"
        self._send(
            HTTPStatus.OK,
            body,
            "text/csv; charset=utf-8",
            {"Content-Disposition": f'attachment; filename="{fname}"'},
        )

    def _scenario(self, query: str) -> None:
        ex = self.server.explorer
        r = ex.run(parse_request(body_from_query(query), ex.base.integrator))
        body = json.dumps(scenario_file(ex.base, r), indent=2, allow_nan=False).encode()
        self._send(
            HTTPStatus.OK,
            body + b"\n",
            "application/json; charset=utf-8",
            {"Content-Disposition": f'attachment; filename="gaitdyn-{ex.base.name}-scenario.json"'},
        )


class ExplorerServer(ThreadingHTTPServer):
    """``ThreadingHTTPServer`` with the :class:`Explorer` state; ``port=0`` picks a free port."""

    daemon_threads = True
    allow_reuse_address = True

    def __init__(
        self,
        host: str = "127.0.0.1",
        port: int = 0,
        *,
        explorer: Explorer | None = None,
        verbose: bool = False,
    ):
        super().__init__((host, port), Handler)
        self.explorer = explorer if explorer is not None else Explorer()
        self.verbose = verbose
        self.loopback = host in ("127.0.0.1", "localhost", "::1")

    @property
    def url(self) -> str:
        host, port = self.server_address[:2]
        if ":" in str(host):
            host = f"[{host}]"
        return f"http://{host}:{port}/"

    def start_background(self) -> threading.Thread:
        """Serves in a daemon thread (tests); stop with ``shutdown()`` then ``server_close()``."""
        th = threading.Thread(target=self.serve_forever, name="gaitdyn-explore", daemon=True)
        th.start()
        return th

    def server_close(self) -> None:
        super().server_close()
        self.explorer.close()
