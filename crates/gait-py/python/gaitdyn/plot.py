"""Figures of a step: stick figures (as Figs. 3 and 4 of Onyshko & Winter 1980), curves
against % of step with the event lines, sweep scatter plots and animations.

Needs matplotlib (``pip install 'gaitdyn[plot]'``), imported on first use; every function
takes an optional ``ax`` and returns what it drew on.

>>> import gaitdyn, gaitdyn.plot as gplot                   # doctest: +SKIP
>>> r = gaitdyn.simulate(gaitdyn.Scenario.normal_walking())  # doctest: +SKIP
>>> gplot.stick_figure(r, ["start", "LTO", "RFF", "RHO", "end"])  # doctest: +SKIP
>>> gplot.curves(r, "moments")                              # doctest: +SKIP
"""

from __future__ import annotations

import math
import os
import shutil
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, Union

import numpy as np

__all__ = [
    "animate",
    "animation",
    "curves",
    "resolve_times",
    "step_figure",
    "stick_figure",
    "sweep_plot",
    "to_jshtml",
]

#: Events drawn as vertical lines (diagnostics such as RIGHT_REACTION_NEGATIVE are not).
TRANSITION_EVENTS = ("LTO", "RFF", "RHO", "LHS")

RIGHT = "#c0392b"
LEFT = "#2e6fb7"

#: Polylines of the stick figure: (points, side).
_SEGMENTS = (
    (("right_heel", "right_ankle", "right_toe", "right_heel"), "right"),
    (("right_ankle", "right_knee", "right_hip"), "right"),
    (("left_heel", "left_ankle", "left_toe", "left_heel"), "left"),
    (("left_ankle", "left_knee", "left_hip"), "left"),
)

_SEGMENT_NAMES = (
    "θ1 R foot", "θ2 R shank", "θ3 R thigh", "θ4 HAT", "θ5 L thigh", "θ6 L shank", "θ7 L foot",
)  # fmt: skip

TimeSpec = Union[float, int, str]


def _plt() -> Any:
    """``matplotlib.pyplot``, or an ImportError naming the extra."""
    try:
        import matplotlib.pyplot as plt
    except ImportError as e:  # pragma: no cover - exercised only without matplotlib
        raise ImportError(
            f"gaitdyn.plot needs matplotlib: pip install 'gaitdyn[plot]' ({e})"
        ) from e
    return plt


def _axes(ax: Any, **subplot_kw: Any) -> Any:
    if ax is not None:
        return ax
    _, ax = _plt().subplots(**subplot_kw)
    return ax


def _step_time(result: Any) -> float:
    """The step time (s) that 100 % refers to: the summary's, else the last sample time."""
    st = result.summary["step_time"]
    if st is not None and math.isfinite(st) and st > 0:
        return float(st)
    t = result.t
    return float(t[-1]) if len(t) and t[-1] > 0 else 1.0


def resolve_times(result: Any, specs: Sequence[TimeSpec]) -> list[tuple[str, int]]:
    """``(label, sample index)`` for each spec: a time in s (number), an event name
    (``"RFF"``, the first such event; ``"FALL"`` matches any fall), ``"start"``, ``"end"``
    or a percentage of the step (``"82%"``). At an event the post-transition sample is used.
    An unknown event name raises ``ValueError`` naming it."""
    t = np.asarray(result.t)
    if len(t) == 0:
        raise ValueError("result: no samples recorded (record_dt)")
    events = result.events
    out = []
    for spec in specs:
        if isinstance(spec, (int, float)) and not isinstance(spec, bool):
            ts, label = float(spec), f"{float(spec):.3f} s"
        elif isinstance(spec, str):
            s = spec.strip()
            if s.lower() == "start":
                out.append(("start", 0))
                continue
            if s.lower() == "end":
                out.append((f"end {t[-1]:.3f} s", len(t) - 1))
                continue
            if s.endswith("%"):
                try:
                    pct = float(s[:-1])
                except ValueError:
                    raise ValueError(f"times: bad percentage {spec!r}") from None
                ts, label = pct / 100.0 * _step_time(result), f"{pct:g} %"
            else:
                name = s.upper()
                match = [
                    e for e in events
                    if e["name"] == name or (name == "FALL" and e["name"].startswith("FALL"))
                ]  # fmt: skip
                if not match:
                    have = ", ".join(dict.fromkeys(e["name"] for e in events)) or "none"
                    raise ValueError(f"times: no event {spec!r} in this result (events: {have})")
                ev = match[0]
                ts = ev["t"]
                pct = ev["percent"]
                label = f"{ev['name']} {pct:.0f} %" if pct is not None else f"{ev['name']}"
        else:
            raise ValueError(f"times: expected a number, an event name or 'N%', got {spec!r}")
        # Last sample at or before ts (post-reset duplicate at a transition), clamped.
        i = int(np.searchsorted(t, ts + 1e-12, side="right")) - 1
        out.append((label, min(max(i, 0), len(t) - 1)))
    return out


def _draw_pose(ax: Any, pts: Mapping[str, np.ndarray], i: int, dx: float, **kw: Any) -> list:
    lines = []
    lw = kw.pop("linewidth", 2.5)
    for names, side in _SEGMENTS:
        xy = np.array([pts[n][i] for n in names])
        style = {"color": RIGHT, "linestyle": "-"} if side == "right" else {
            "color": LEFT, "linestyle": "--"}  # fmt: skip
        (ln,) = ax.plot(xy[:, 0] + dx, xy[:, 1], linewidth=lw, **style, **kw)
        lines.append(ln)
    hip, cg = pts["left_hip"][i], pts["hat_cg"][i]
    (ln,) = ax.plot([hip[0] + dx, cg[0] + dx], [hip[1], cg[1]], color="k", linewidth=lw, **kw)
    lines.append(ln)
    lines.append(ax.plot(cg[0] + dx, cg[1], "ko", markersize=4, **kw)[0])
    return lines


def stick_figure(
    result: Any,
    times_or_events: Sequence[TimeSpec] = ("start", "LTO", "RFF", "RHO", "end"),
    ax: Any = None,
    *,
    spacing: float = 0.9,
    labels: bool = True,
) -> Any:
    """Stick figures of ``result.points`` at the given times (s), event names (``"RFF"``) or
    percentages (``"82%"``), side by side ``spacing`` m apart (0 overlays them at their
    floor positions). Right side solid red, left dashed blue, HAT black (hip → HAT CG)."""
    ax = _axes(ax, figsize=(2.0 + 1.6 * len(times_or_events), 3.2))
    pts = result.points
    frames = resolve_times(result, times_or_events)
    for k, (label, i) in enumerate(frames):
        dx = k * spacing
        _draw_pose(ax, pts, i, dx)
        if labels:
            x = pts["hat_cg"][i][0] + dx
            ax.text(x, -0.12, label, ha="center", va="top", fontsize=9)
    ax.axhline(0.0, color="0.5", linewidth=1)
    ax.set_aspect("equal")
    ax.set_ylim(-0.25, None)
    ax.set_axis_off()
    return ax


def _percent(result: Any) -> np.ndarray:
    return 100.0 * np.asarray(result.t) / _step_time(result)


def _event_lines(ax: Any, result: Any, **kw: Any) -> None:
    st = _step_time(result)
    for e in result.events:
        name = e["name"]
        if name in TRANSITION_EVENTS or name.startswith("FALL"):
            x = 100.0 * e["t"] / st
            ax.axvline(x, color="0.6", linewidth=0.8, linestyle=":", **kw)
            ax.text(x, 1.0, f" {name}", transform=ax.get_xaxis_transform(), rotation=90,
                    va="top", ha="left", fontsize=7, color="0.35")  # fmt: skip


_CURVES = {
    "angles": ("θ (deg)", _SEGMENT_NAMES),
    "moments": ("moment (N·m)", ("M_ra", "M_rk", "M_rh", "M_lh", "M_lk", "M_la")),
    "grf": ("floor reaction (N)", ("R x", "R y", "L x", "L y")),
    "energy": ("energy (J)", ("kinetic", "gravitational", "spring", "total")),
}


def curves(
    result: Any,
    what: str = "angles",
    ax: Any = None,
    *,
    linestyle: str = "-",
    label: str | None = None,
    events: bool = True,
    legend: bool = True,
) -> Any:
    """``what`` = ``"angles"`` (θ1…θ7, deg), ``"moments"`` (N·m), ``"grf"`` (N) or
    ``"energy"`` (J) against % of step, with dotted lines at LTO, RFF, RHO, LHS and a fall.
    ``label`` prefixes the legend entries (to overlay runs with another ``linestyle``)."""
    if what not in _CURVES:
        raise ValueError(f"what: expected one of {', '.join(_CURVES)}, got {what!r}")
    ax = _axes(ax, figsize=(6, 3.5))
    ylabel, names = _CURVES[what]
    data = {"angles": lambda: np.degrees(result.theta), "moments": lambda: result.moments,
            "grf": lambda: result.grf, "energy": lambda: result.energy}[what]()  # fmt: skip
    x = _percent(result)
    colors = _plt().rcParams["axes.prop_cycle"].by_key()["color"]
    for j, name in enumerate(names):
        ax.plot(x, data[:, j], linestyle=linestyle, color=colors[j % len(colors)],
                label=f"{label}: {name}" if label else name, linewidth=1.3)  # fmt: skip
    if events:
        _event_lines(ax, result)
    ax.set_xlabel("% of step")
    ax.set_ylabel(ylabel)
    ax.set_title(what)
    if legend:
        ax.legend(fontsize=7, ncol=2, loc="best")
    return ax


def sweep_plot(columns: Any, x: Any, y: str = "t_LHS", ax: Any = None) -> Any:
    """``columns[y]`` against ``x`` (a column name or an array, e.g. the swept percents),
    completed variants as filled dots, the others (fell, …) as crosses at their value
    (NaN values are not drawn). ``columns`` is ``sweep``'s dict or a pandas DataFrame."""
    ax = _axes(ax, figsize=(5, 3.5))
    xs = np.asarray(columns[x] if isinstance(x, str) else x, dtype=float)
    ys = np.asarray(columns[y], dtype=float)
    if xs.shape != ys.shape:
        raise ValueError(f"x: {xs.shape[0] if xs.ndim else 0} values but {ys.shape[0]} rows")
    status = np.asarray(columns["status"], dtype=object)
    done = status == "completed"
    ax.plot(xs[done], ys[done], "o", label="completed")
    if (~done).any():
        ax.plot(xs[~done], ys[~done], "x", color="0.4", label="not completed")
    ax.set_xlabel(x if isinstance(x, str) else "x")
    ax.set_ylabel(y)
    ax.legend(fontsize=8)
    return ax


def step_figure(results: Mapping[str, Any], *, times: Sequence[TimeSpec] | None = None) -> Any:
    """One figure for ``{label: result}``: a row of stick figures per run, then angles,
    moments, floor reactions and energy, the runs overlaid (solid, dashed, dotted …)."""
    plt = _plt()
    n = len(results)
    fig = plt.figure(figsize=(12, 3.0 * n + 7), layout="constrained")
    grid = fig.add_gridspec(n + 2, 2, height_ratios=[1.1] * n + [1.2, 1.2])
    styles = ["-", "--", ":", "-."]
    for k, (label, r) in enumerate(results.items()):
        ax = fig.add_subplot(grid[k, :])
        specs = times or _default_times(r)
        stick_figure(r, specs, ax=ax)
        ax.set_title(f"{label}: {r.status}" + (f" ({r.reason})" if r.reason else ""), fontsize=10)
    for j, what in enumerate(("angles", "moments", "grf", "energy")):
        ax = fig.add_subplot(grid[n + j // 2, j % 2])
        for k, (label, r) in enumerate(results.items()):
            curves(r, what, ax=ax, linestyle=styles[k % 4], label=label if n > 1 else None,
                   events=(k == 0), legend=(k == 0 or n == 1))  # fmt: skip
    return fig


def _default_times(result: Any) -> list[TimeSpec]:
    names = [e["name"] for e in result.events if e["name"] in TRANSITION_EVENTS]
    specs: list[TimeSpec] = ["start", *dict.fromkeys(names)]
    if "LHS" not in names:
        specs.append("end")
    return specs


def animation(
    result: Any, *, fps: int = 25, speed: float = 0.25, figsize: tuple = (5, 4)
) -> Any:
    """A ``matplotlib.animation.FuncAnimation`` of the step: ``speed`` × real time at ``fps``
    frames per second (call ``.to_jshtml()`` on it in Jupyter, or use ``to_jshtml``)."""
    plt = _plt()
    from matplotlib.animation import FuncAnimation

    t = np.asarray(result.t)
    if len(t) == 0:
        raise ValueError("result: no samples recorded (record_dt)")
    frame_times = np.arange(t[0], t[-1] + 1e-12, speed / fps)
    idx = np.minimum(np.searchsorted(t, frame_times, side="right") - 1, len(t) - 1)
    pts = result.points
    fig, ax = plt.subplots(figsize=figsize)
    allx = np.concatenate([p[:, 0] for p in pts.values()])
    ally = np.concatenate([p[:, 1] for p in pts.values()])
    ax.set_xlim(np.nanmin(allx) - 0.2, np.nanmax(allx) + 0.2)
    ax.set_ylim(-0.1, max(np.nanmax(ally), 1.2) + 0.1)
    ax.set_aspect("equal")
    ax.axhline(0.0, color="0.5", linewidth=1)
    ax.set_xlabel("x (m)")
    lines = _draw_pose(ax, pts, 0, 0.0)
    title = ax.set_title("")

    def update(k: int) -> list:
        i = idx[k]
        xs = [[pts[n][i] for n in names] for names, _ in _SEGMENTS]
        for ln, seg in zip(lines, xs):
            a = np.array(seg)
            ln.set_data(a[:, 0], a[:, 1])
        hip, cg = pts["left_hip"][i], pts["hat_cg"][i]
        lines[4].set_data([hip[0], cg[0]], [hip[1], cg[1]])
        lines[5].set_data([cg[0]], [cg[1]])
        title.set_text(f"t = {t[i]:.3f} s  (phase {int(result.phase[i])})")
        return [*lines, title]

    anim = FuncAnimation(fig, update, frames=len(idx), interval=1000 / fps, blit=False)
    anim._gaitdyn_fig = fig  # keep the figure with the animation
    return anim


def animate(
    result: Any, path: Union[str, os.PathLike], *, fps: int = 25, speed: float = 0.25
) -> Path:
    """Write an animation of the step and return the path written: a GIF with pillow
    (``.gif``, or any suffix but ``.mp4``), else an MP4 with ffmpeg (the suffix becomes
    ``.mp4``); ``.mp4`` asks for ffmpeg. Raises ``RuntimeError`` when neither is there."""
    path = Path(path)
    plt = _plt()
    from matplotlib import animation as manim

    have_pillow = manim.writers.is_available("pillow")
    have_ffmpeg = manim.writers.is_available("ffmpeg") or shutil.which("ffmpeg") is not None
    if path.suffix.lower() == ".mp4" and have_ffmpeg:
        writer: Any = manim.FFMpegWriter(fps=fps)
    elif path.suffix.lower() != ".mp4" and have_pillow:
        writer = manim.PillowWriter(fps=fps)
    elif have_ffmpeg:
        path = path.with_suffix(".mp4")
        writer = manim.FFMpegWriter(fps=fps)
    elif have_pillow:
        path = path.with_suffix(".gif")
        writer = manim.PillowWriter(fps=fps)
    else:
        raise RuntimeError(
            "animate: no movie writer: install pillow (GIF, pip install pillow) or ffmpeg (MP4)"
        )
    anim = animation(result, fps=fps, speed=speed)
    try:
        anim.save(str(path), writer=writer)
    finally:
        plt.close(anim._gaitdyn_fig)
    return path


def to_jshtml(result: Any, *, fps: int = 25, speed: float = 0.25) -> str:
    """The animation as HTML + JavaScript for a Jupyter cell (``IPython.display.HTML``)."""
    plt = _plt()
    anim = animation(result, fps=fps, speed=speed)
    try:
        return anim.to_jshtml()
    finally:
        plt.close(anim._gaitdyn_fig)
