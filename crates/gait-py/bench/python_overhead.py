"""Python-call overhead of gaitdyn on the synthetic step (gait-core's fixture: LTO → RFF → RHO
→ LHS in 0.278 s, DOPRI5 rtol 1e-8, atol 1e-10), printed as a markdown table.

    python crates/gait-py/bench/python_overhead.py [--runs 20] [--variants 10000]

1. ``gaitdyn.simulate(scenario, record_dt=...)`` from Python, median of ``--runs`` calls
   (``time.perf_counter``), against the "Rust time": ``gaitdyn._core._time_simulate``, which
   times the same gait-core ``simulate`` call inside Rust (``std::time::Instant``, GIL
   released, no argument conversion, no derived quantities, no numpy arrays). The difference
   is what the binding adds: argument/option conversion, the derived quantities of every
   sample (θ̈, moments, floor reactions, energy, 17 points) and the numpy arrays.
   ``record_dt=None`` records every integrator step; ``record_dt=1.0`` is the minimal
   recording available from Python (start, the transitions and the end). The Result builds
   its arrays (and the derived quantities) on first access, so a call that reads only the
   status or summary pays for neither; "paired" columns interleave the Python call and a
   bare Rust call and take the median of the differences (robust to a loaded machine), once
   without and once with reading every array.
2. ``gaitdyn.sweep_scenario`` over ``--variants`` variants (random left-ankle percent
   perturbations in Phase 1, seeded), threads=1 and threads=2, median of 3.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

import numpy as np

import gaitdyn
from gaitdyn import _core


def scenario() -> gaitdyn.Scenario:
    schedule, theta, omega, S = _core._synthetic_step()
    return gaitdyn.Scenario.from_arrays(theta, omega, schedule, S=S)


def median_call(f, runs: int) -> float:
    f()  # warm-up
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


ARRAYS = ("t", "phase", "theta", "omega", "alpha", "moments", "grf", "hip_spring", "energy",
          "points")


def touch_all(res: gaitdyn.Result) -> None:
    """Read every array of a result (what the eager Result built on every call)."""
    for name in ARRAYS:
        getattr(res, name)


def paired_overhead(sc: gaitdyn.Scenario, record_dt, runs: int, touch: bool) -> float:
    """Median over ``runs`` of (Python call time − Rust time of the next bare call), the two
    interleaved so that both see the same machine load."""
    diffs = []
    for _ in range(runs):
        t0 = time.perf_counter()
        res = gaitdyn.simulate(sc, record_dt=record_dt)
        if touch:
            touch_all(res)
        py = time.perf_counter() - t0
        rust = _core._time_simulate(sc, 1, record_dt=record_dt)[0]
        diffs.append(py - rust)
    return statistics.median(diffs)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--runs", type=int, default=20)
    ap.add_argument("--variants", type=int, default=10_000)
    ap.add_argument("--sweep-repeats", type=int, default=3)
    args = ap.parse_args()
    sc = scenario()

    rows = []
    for label, record_dt in (("every step (record_dt=None)", None), ("minimal (record_dt=1.0)", 1.0)):
        n = len(gaitdyn.simulate(sc, record_dt=record_dt))
        py = median_call(lambda rd=record_dt: gaitdyn.simulate(sc, record_dt=rd), args.runs)
        _core._time_simulate(sc, 1, record_dt=record_dt)
        rust = statistics.median(_core._time_simulate(sc, args.runs, record_dt=record_dt))
        paired = paired_overhead(sc, record_dt, args.runs, touch=False)
        touched = paired_overhead(sc, record_dt, args.runs, touch=True)
        rows.append((label, n, py, rust, paired, touched))

    print(f"## one simulate call, synthetic step (median of {args.runs})\n")
    print("| recording | samples | Python `gaitdyn.simulate` | Rust `simulate` (inside) | "
          "overhead | paired overhead | paired, every array read |")
    print("|---|---|---|---|---|---|---|")
    for label, n, py, rust, paired, touched in rows:
        print(f"| {label} | {n} | {py * 1e3:.3f} ms | {rust * 1e3:.3f} ms | "
              f"{(py - rust) * 1e3:+.3f} ms ({py / rust:.2f}×) | {paired * 1e6:+.1f} µs | "
              f"{touched * 1e6:+.1f} µs |")
    print("\n(paired: each Python call followed by one bare Rust call, median of the "
          "differences; the arrays are built on first access, so the last column is what a "
          "caller that reads them all pays)")

    # The fixed cost of a call, without the noise of a 1 ms simulation: a 10 µs step.
    tiny = {"t_max": 1e-5, "record_dt": 1.0}
    n_tiny = 50 * args.runs
    py = median_call(lambda: gaitdyn.simulate(sc, **tiny), n_tiny)
    _core._time_simulate(sc, 1, **tiny)
    rust = statistics.median(_core._time_simulate(sc, n_tiny, **tiny))
    print(f"\n## fixed cost of one call (t_max = 10 µs, median of {n_tiny})\n")
    print("| Python `gaitdyn.simulate` | Rust `simulate` (inside) | overhead |")
    print("|---|---|---|")
    print(f"| {py * 1e6:.1f} µs | {rust * 1e6:.1f} µs | {(py - rust) * 1e6:+.1f} µs |")

    rng = np.random.default_rng(20240611)
    pct = rng.uniform(-30.0, 30.0, args.variants)
    perts = [[f"left_ankle:phase1:{p:+.3f}%"] for p in pct]
    print(f"\n## sweep of {args.variants} variants (median of {args.sweep_repeats})\n")
    print("| threads | wall time | per variant | speed-up | completed |")
    print("|---|---|---|---|---|")
    base = None
    for threads in (1, 2):
        times = []
        for _ in range(args.sweep_repeats):
            t0 = time.perf_counter()
            table = gaitdyn.sweep_scenario(sc, perts, threads=threads)
            times.append(time.perf_counter() - t0)
        t = statistics.median(times)
        base = base or t
        done = int((table["status"] == "completed").sum())
        print(f"| {threads} | {t:.2f} s | {t / args.variants * 1e3:.3f} ms | "
              f"{base / t:.2f}× | {done}/{args.variants} |")
    print(f"\n(os.cpu_count() = {os.cpu_count()}, load average {os.getloadavg()})")


if __name__ == "__main__":
    main()
