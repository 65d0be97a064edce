"""The command line, ``python -m gaitdyn`` (``--help`` on every subcommand).

| command | does |
|---|---|
| ``walk [--perturb SPEC ...] [--plot FILE] [--csv FILE]`` | the default (normal-walking) step, and a perturbed one |
| ``simulate SCENARIO.toml [--csv OUT.csv] [--plot FILE]`` | one scenario file |
| ``sweep SPEC.toml [--out FILE.csv/.parquet] [--threads N]`` | a grid of perturbations, in parallel |
| ``scenario [--out FILE.toml]`` | the default scenario as TOML (a starting point for files) |
| ``explore [--port N] [--no-browser]`` | the web explorer (``gaitdyn.explore``) |

Exit codes: 0 success, 1 a failure while running (numerical, a missing optional package),
2 bad input (the message on stderr names the argument or field), 130 interrupted.
"""

from __future__ import annotations

import argparse
import csv
import itertools
import math
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from . import _core

PROG = "python -m gaitdyn"
INTEGRATORS = ("dopri5", "rk4", "euler", "dopri5_fixed")
#: Keys of a sweep spec, and of its ``[options]`` table.
SPEC_KEYS = ("base", "threads", "out", "options", "grid")
SPEC_OPTIONS = ("integrator", "rtol", "atol", "h", "t_max", "impact")
GRID_CHANGES = ("percent", "scale", "offset")
TRANSITIONS = ("LTO", "RFF", "RHO", "LHS")


class UserError(Exception):
    """Bad input: printed without a traceback, exit code 2."""


class RunError(Exception):
    """A failure while running (missing optional package, …): exit code 1."""


# ---------------------------------------------------------------- output helpers


def event_table(result: Any, *, all_events: bool = False) -> str:
    """Name, time (s), % of step and phase change of the transition and fall events
    (``all_events`` adds diagnostics such as RIGHT_REACTION_NEGATIVE), then a status line."""
    rows = [
        e for e in result.events
        if all_events or e["name"] in TRANSITIONS or e["name"].startswith("FALL")
    ]  # fmt: skip
    width = max([5, *(len(e["name"]) for e in rows)])
    lines = [f"{'event':<{width}}  {'t (s)':>8}  {'% of step':>9}  phase"]
    for e in rows:
        pct = "–" if e["percent"] is None else f"{e['percent']:.1f}"
        lines.append(
            f"{e['name']:<{width}}  {e['t']:8.4f}  {pct:>9}  "
            f"{e['phase_before']} → {e['phase_after']}"
        )
    s = result.summary
    status = result.status + (f" ({result.reason})" if result.reason else "")
    lines.append(
        f"status: {status}; step time {s['step_time']:.4f} s; "
        f"step length {s['step_length']:.4f} m"
    )
    return "\n".join(lines)


def _write_csv(result: Any, path: Path) -> None:
    result.to_csv(path)
    print(f"wrote {path} ({len(result)} rows)")


def _sim_options(args: argparse.Namespace) -> dict:
    out = {}
    for key in ("integrator", "rtol", "atol", "h", "t_max"):
        v = getattr(args, key, None)
        if v is not None:
            out[key] = v
    return out


def _add_sim_options(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("integration (default: the scenario's)")
    g.add_argument("--integrator", choices=INTEGRATORS, help="integrator")
    g.add_argument("--rtol", type=float, help="DOPRI5 relative tolerance")
    g.add_argument("--atol", type=float, help="DOPRI5 absolute tolerance")
    g.add_argument("--h", type=float, help="fixed step (s) of rk4, euler, dopri5_fixed")
    g.add_argument("--t-max", dest="t_max", type=float, help="simulated time limit (s)")


def _save_figure(results: dict, path: Path) -> None:
    try:
        from . import plot
        import matplotlib

        if "matplotlib.pyplot" not in sys.modules:
            matplotlib.use("Agg")
        fig = plot.step_figure(results)
    except ImportError as e:
        raise RunError(f"--plot needs matplotlib: pip install 'gaitdyn[plot]' ({e})") from e
    fig.savefig(path, dpi=110)
    print(f"wrote {path}")


# ---------------------------------------------------------------- walk / simulate


def cmd_walk(args: argparse.Namespace) -> int:
    base = (_core.Scenario.from_file(args.scenario) if args.scenario
            else _core.Scenario.normal_walking())  # fmt: skip
    opts = _sim_options(args)
    results = {"default": base.simulate(**opts)}
    if args.perturb:
        perturbed = base.with_perturbations(args.perturb)  # GaitValueError names the spec
        results["perturbed"] = perturbed.simulate(**opts)
    for label, r in results.items():
        title = label if label == "default" else f"perturbed ({', '.join(args.perturb)})"
        print(f"== {title}")
        print(event_table(r, all_events=args.all_events))
        print()
    if len(results) == 2:
        _print_shift(results["default"], results["perturbed"])
    if args.csv:
        path = Path(args.csv)
        _write_csv(results["default"], path)
        if "perturbed" in results:
            _write_csv(results["perturbed"], path.with_name(f"{path.stem}.perturbed{path.suffix}"))
    if args.plot:
        _save_figure(results, Path(args.plot))
    return 0


def _print_shift(a: Any, b: Any) -> None:
    ta = {e["name"]: e["t"] for e in reversed(a.events)}
    tb = {e["name"]: e["t"] for e in reversed(b.events)}
    shifts = [f"{n} {1e3 * (tb[n] - ta[n]):+.1f} ms" for n in TRANSITIONS if n in ta and n in tb]
    if shifts:
        print("perturbed − default: " + ", ".join(shifts))
        print()


def cmd_simulate(args: argparse.Namespace) -> int:
    scenario = _core.Scenario.from_file(args.scenario)
    if args.perturb:
        scenario = scenario.with_perturbations(args.perturb)
    r = scenario.simulate(**_sim_options(args))
    print(event_table(r, all_events=args.all_events))
    if args.csv:
        _write_csv(r, Path(args.csv))
    if args.plot:
        _save_figure({Path(args.scenario).stem: r}, Path(args.plot))
    return 0


def cmd_scenario(args: argparse.Namespace) -> int:
    sc = _core.Scenario.normal_walking()
    if args.out:
        sc.to_file(args.out)
        print(f"wrote {args.out}")
    else:
        sys.stdout.write(sc.to_toml())
    return 0


# ---------------------------------------------------------------- sweep


def _load_toml(path: Path) -> dict:
    try:
        import tomllib  # Python ≥ 3.11
    except ImportError:  # pragma: no cover
        try:
            import tomli as tomllib
        except ImportError as e:
            raise RunError("reading TOML on Python < 3.11 needs tomli: pip install tomli") from e
    try:
        with open(path, "rb") as f:
            return tomllib.load(f)
    except tomllib.TOMLDecodeError as e:
        raise UserError(f"{path}: {e}") from None


def _number_list(v: Any, field: str) -> list[float]:
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        v = [v]
    if (not isinstance(v, list) or not v
            or any(isinstance(x, bool) or not isinstance(x, (int, float)) for x in v)):
        raise UserError(f"{field}: expected a non-empty list of numbers, got {v!r}")
    if any(not math.isfinite(x) for x in v):
        raise UserError(f"{field}: values must be finite")
    return [float(x) for x in v]


def _change(kind: str, value: float) -> str:
    if kind == "percent":
        return f"{value:+g}%"
    if kind == "scale":
        return f"*{value:g}"
    return f"{value:+g}Nm"


def parse_spec(path: Path) -> tuple[Any, list[dict], dict, dict]:
    """``(scenario, grids, options, spec)`` of a sweep spec; ``UserError`` names the field.

    ```toml
    base = "default"            # or a scenario TOML path, relative to the spec
    threads = 2                 # optional; --threads wins
    out = "sweep.csv"           # optional; --out wins
    [options]                   # optional: integrator, rtol, atol, h, t_max, impact
    rtol = 1e-6
    [[grid]]                    # the variants are the product of the grids
    joint = "left_ankle"        # any joint name of the perturbation grammar
    window = "phase1"           # always, phase1…4, t0.1-0.2 (default always)
    percent = [-20, -10, 0, 10, 20]   # or scale = [...] or offset = [...] (N·m)
    ```
    """
    spec = _load_toml(path)
    for key in spec:
        if key not in SPEC_KEYS:
            raise UserError(f"{key}: unknown key (expected {', '.join(SPEC_KEYS)})")
    base = spec.get("base", "default")
    if not isinstance(base, str):
        raise UserError(f"base: expected \"default\" or a scenario file path, got {base!r}")
    if base == "default":
        scenario = _core.Scenario.normal_walking()
    else:
        base_path = (path.parent / base) if not Path(base).is_absolute() else Path(base)
        try:
            scenario = _core.Scenario.from_file(base_path)
        except (_core.GaitValueError, OSError) as e:
            raise UserError(f"base: {e}") from None
    options = spec.get("options", {})
    if not isinstance(options, dict):
        raise UserError("options: expected a table")
    for key in options:
        if key not in SPEC_OPTIONS:
            raise UserError(f"options.{key}: unknown option (expected {', '.join(SPEC_OPTIONS)})")
    grids_in = spec.get("grid")
    if not isinstance(grids_in, list) or not grids_in:
        raise UserError("grid: expected at least one [[grid]] table")
    grids = []
    for k, g in enumerate(grids_in):
        where = f"grid[{k}]"
        if not isinstance(g, dict):
            raise UserError(f"{where}: expected a table")
        for key in g:
            if key not in ("joint", "window", *GRID_CHANGES):
                raise UserError(
                    f"{where}.{key}: unknown key (expected joint, window, "
                    f"{' or '.join(GRID_CHANGES)})"
                )
        joint = g.get("joint")
        if not isinstance(joint, (str, int)) or isinstance(joint, bool):
            raise UserError(f"{where}.joint: required, e.g. \"left_ankle\"")
        window = g.get("window", "always")
        if not isinstance(window, str):
            raise UserError(f"{where}.window: expected a str, e.g. \"phase1\"")
        kinds = [c for c in GRID_CHANGES if c in g]
        if len(kinds) != 1:
            raise UserError(f"{where}: give exactly one of {', '.join(GRID_CHANGES)}")
        kind = kinds[0]
        values = _number_list(g[kind], f"{where}.{kind}")
        specs = [f"{joint}:{window}:{_change(kind, v)}" for v in values]
        for v, s in zip(values, specs):
            try:
                scenario.schedule.perturbed([s])
            except _core.GaitValueError as e:
                raise UserError(f"{where}: {kind} = {v:g}: {e}") from None
        grids.append({"column": f"{joint}:{window}:{kind}", "values": values, "specs": specs})
    return scenario, grids, options, spec


class _Progress:
    """tqdm if installed, else a counter on stderr (only when stderr is a terminal, or at
    the end)."""

    def __init__(self, total: int, quiet: bool) -> None:
        self.total, self.quiet, self.bar = total, quiet, None
        if quiet:
            return
        try:
            from tqdm import tqdm

            self.bar = tqdm(total=total, unit="step", file=sys.stderr)
        except ImportError:
            self.bar = None
        self.done = 0

    def __call__(self, done: int, total: int) -> None:
        if self.quiet:
            return
        if self.bar is not None:
            self.bar.update(done - self.done)
        elif sys.stderr.isatty() or done == total:
            end = "\n" if done == total else ""
            sys.stderr.write(f"\rsweep: {done}/{total} ({100 * done / max(total, 1):.0f} %)"
                             + end)  # fmt: skip
            sys.stderr.flush()
        self.done = done

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def _sweep_rows(grids: list[dict], table: dict) -> tuple[list[str], list[list]]:
    header = [g["column"] for g in grids] + ["perturbations", "status", "reason"]
    header += [f"t_{n}_s" for n in TRANSITIONS]
    header += ["step_time_s", "step_length_m", "peak_vertical_grf_N"]
    header += [f"final_theta{j + 1}_rad" for j in range(7)] + ["error"]
    combos = list(itertools.product(*[range(len(g["values"])) for g in grids]))
    rows = []
    for i, combo in enumerate(combos):
        row: list = [grids[k]["values"][c] for k, c in enumerate(combo)]
        row.append(";".join(grids[k]["specs"][c] for k, c in enumerate(combo)))
        row += [table["status"][i], table["reason"][i]]
        row += [float(table[f"t_{n}"][i]) for n in TRANSITIONS]
        row += [float(table[k][i]) for k in ("step_time", "step_length", "peak_vertical_grf")]
        row += [float(x) for x in table["final_theta"][i]]
        row.append(table["error"][i])
        rows.append(row)
    return header, rows


def _write_table(path: Path, header: list[str], rows: list[list]) -> None:
    suffix = path.suffix.lower()
    if suffix == ".parquet":
        try:
            import pandas as pd

            pd.DataFrame(rows, columns=header).to_parquet(path)
        except ImportError as e:
            raise RunError(f"--out .parquet needs pandas and pyarrow ({e})") from e
    elif suffix in (".csv", ""):
        with open(path, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(header)
            w.writerows(rows)
    else:
        raise UserError(f"--out: expected a .csv or .parquet file, got {path.name!r}")


def cmd_sweep(args: argparse.Namespace) -> int:
    spec_path = Path(args.spec)
    if not spec_path.is_file():
        raise UserError(f"SPEC: no such file: {spec_path}")
    scenario, grids, options, spec = parse_spec(spec_path)
    out = args.out or spec.get("out")
    if out is not None and not isinstance(out, str):
        raise UserError("out: expected a file name")
    if out is not None:
        out_path = Path(out) if args.out or Path(out).is_absolute() else spec_path.parent / out
        if out_path.suffix.lower() not in (".csv", ".parquet", ""):
            raise UserError(f"out: expected a .csv or .parquet file, got {out_path.name!r}")
    threads = args.threads if args.threads is not None else spec.get("threads")
    if threads is not None and (isinstance(threads, bool) or not isinstance(threads, int)
                                or threads < 1):  # fmt: skip
        raise UserError(f"threads: expected an integer ≥ 1, got {threads!r}")
    perturbations = [
        [grids[k]["specs"][c] for k, c in enumerate(combo)]
        for combo in itertools.product(*[range(len(g["values"])) for g in grids])
    ]
    from . import sweep_scenario

    progress = _Progress(len(perturbations), args.quiet)
    try:
        table = sweep_scenario(scenario, perturbations, threads=threads, progress=progress,
                               **options)  # fmt: skip
    finally:
        progress.close()
    header, rows = _sweep_rows(grids, table)
    counts: dict[str, int] = {}
    for s in table["status"]:
        counts[s] = counts.get(s, 0) + 1
    print(f"{len(rows)} variants: " + ", ".join(f"{k} {v}" for k, v in sorted(counts.items())))
    if len(rows) <= args.max_print:
        cols = [g["column"] for g in grids]
        print(" | ".join([*cols, "status", "t_LHS (s)", "final time (s)"]))
        for row, i in zip(rows, range(len(rows))):
            vals = [f"{v:g}" for v in row[: len(cols)]]
            lhs = table["t_LHS"][i]
            print(" | ".join([*vals, table["status"][i],
                              "–" if np.isnan(lhs) else f"{lhs:.4f}",
                              f"{table['step_time'][i]:.4f}"]))  # fmt: skip
    if out is not None:
        _write_table(out_path, header, rows)
        print(f"wrote {out_path} ({len(rows)} rows)")
    return 0


# ---------------------------------------------------------------- explore


def cmd_explore(args: argparse.Namespace) -> int:
    try:
        from .explore import serve
    except ImportError as e:
        raise RunError(f"explore: the web explorer is not available ({e})") from e
    serve(port=args.port, open_browser=not args.no_browser)
    return 0


# ---------------------------------------------------------------- parser, main


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog=PROG,
        description="gaitdyn: planar human-gait dynamics (Onyshko & Winter 1980), Rust core.",
        epilog="Perturbation grammar: JOINT:WINDOW:CHANGE, e.g. left_ankle:phase1:+20%, "
        "M_la:p1:*1.2, right_knee:t0.1-0.2:+5Nm.",
    )
    p.add_argument("--version", action="version", version=f"gaitdyn {_core.__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True

    w = sub.add_parser("walk", help="simulate the default step (and a perturbed one)",
                       description="Simulate the shipped normal-walking scenario, print the "
                       "event table, optionally perturbed, and write a figure/CSV.")  # fmt: skip
    w.add_argument("--perturb", metavar="SPEC", action="extend", nargs="+", default=[],
                   help="perturbation(s), e.g. left_ankle:phase1:+20%% (repeatable)")  # fmt: skip
    w.add_argument("--plot", metavar="FILE", help="write stick figures + curves (PNG, PDF, SVG)")
    w.add_argument("--csv", metavar="FILE", help="write the samples (perturbed run: FILE stem "
                   "+ .perturbed)")  # fmt: skip
    w.add_argument("--scenario", metavar="FILE", help="start from this scenario TOML instead")
    w.add_argument("--all-events", action="store_true", help="list diagnostic events too")
    _add_sim_options(w)
    w.set_defaults(func=cmd_walk)

    s = sub.add_parser("simulate", help="simulate a scenario TOML file",
                       description="Simulate one scenario file (see `scenario` for the format).")
    s.add_argument("scenario", metavar="SCENARIO.toml")
    s.add_argument("--csv", metavar="OUT.csv", help="write the samples")
    s.add_argument("--plot", metavar="FILE", help="write stick figures + curves")
    s.add_argument("--perturb", metavar="SPEC", action="extend", nargs="+", default=[],
                   help="perturbation(s) applied to the scenario's schedule")
    s.add_argument("--all-events", action="store_true", help="list diagnostic events too")
    _add_sim_options(s)
    s.set_defaults(func=cmd_simulate)

    sw = sub.add_parser("sweep", help="run a grid of perturbations in parallel",
                        description="Run the product of the [[grid]] tables of SPEC.toml.\n\n"
                        + (parse_spec.__doc__ or "").split("```toml")[1].split("```")[0],
                        formatter_class=argparse.RawDescriptionHelpFormatter)  # fmt: skip
    sw.add_argument("spec", metavar="SPEC.toml")
    sw.add_argument("--out", metavar="FILE", help="write the table (.csv, or .parquet with "
                    "pandas + pyarrow)")  # fmt: skip
    sw.add_argument("--threads", type=int, help="worker threads (default: all cores)")
    sw.add_argument("--quiet", action="store_true", help="no progress bar")
    sw.add_argument("--max-print", type=int, default=40, metavar="N",
                    help="print the rows when there are at most N (default 40)")
    sw.set_defaults(func=cmd_sweep)

    sc = sub.add_parser("scenario", help="print or save the default scenario as TOML",
                        description="The shipped normal-walking scenario as TOML.")
    sc.add_argument("--out", metavar="FILE.toml", help="write it to a file")
    sc.set_defaults(func=cmd_scenario)

    e = sub.add_parser("explore", help="open the web explorer",
                       description="Serve the interactive explorer (gaitdyn.explore).")
    e.add_argument("--port", type=int, default=8050, help="port (default 8050)")
    e.add_argument("--no-browser", action="store_true", help="do not open a browser")
    e.set_defaults(func=cmd_explore)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit code (never a traceback for user errors)."""
    parser = build_parser()
    args = parser.parse_args(argv)
    prog = f"{PROG} {args.command}"
    try:
        return int(args.func(args) or 0)
    except UserError as e:
        print(f"{prog}: error: {e}", file=sys.stderr)
        return 2
    except (_core.GaitValueError, ValueError) as e:
        print(f"{prog}: error: {e}", file=sys.stderr)
        return 2
    except _core.GaitOSError as e:
        print(f"{prog}: error: {e}", file=sys.stderr)
        return 2
    except FileNotFoundError as e:
        print(f"{prog}: error: {e.filename or ''}: {e.strerror}", file=sys.stderr)
        return 2
    except (RunError, _core.GaitError, OSError) as e:
        print(f"{prog}: error: {e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print(f"{prog}: interrupted", file=sys.stderr)
        return 130
