"""The README's sweep figure: the shipped default step under left-ankle Phase 1 changes of
−30 … +30 % (61 variants, one sweep call). Run from the repository root with gaitdyn and
matplotlib installed: ``python docs/make_sweep_figure.py`` (writes
``docs/sweep_left_ankle_phase1.png`` and prints the table)."""

import matplotlib
import numpy as np

import gaitdyn

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sc = gaitdyn.Scenario.normal_walking()
pcts = np.arange(-30, 31)
t = gaitdyn.sweep_scenario(sc, [[f"left_ankle:phase1:{p:+d}%"] for p in pcts], threads=2)
status = np.asarray(t["status"], dtype=object)
t_lhs = np.asarray(t["t_LHS"], dtype=float)
t_end = np.asarray(t["step_time"], dtype=float)
length = np.asarray(t["step_length"], dtype=float)
for row in zip(pcts, status, t_lhs, t_end, length):
    print("%+3d %-10s LHS %.4f s  end %.4f s  step %.3f m" % row)

done = status == "completed"
fig, ax = plt.subplots(figsize=(7, 3.5))
ax.plot(pcts[done], t_lhs[done], "o", color="#1f77b4", label="LHS (completed)")
ax.plot(pcts[~done], t_end[~done], "x", color="#d62728", label="end of a step that fell")
base = gaitdyn.simulate(sc).summary["step_time"]
ax.axhline(base, color="#888", lw=1, ls="--", label=f"default LHS {base:.3f} s")
ax.axhline(0.45, color="#2ca02c", lw=1, ls=":", label="paper, +20 %: LHS 0.45 s")
ax.set_xlabel("left ankle moment in Phase 1 (% change)")
ax.set_ylabel("t (s)")
ax.legend(fontsize=8, loc="upper right")
ax.set_title(f"Default step: left ankle Phase 1 sweep ({len(pcts)} variants)", fontsize=10)
fig.tight_layout()
fig.savefig("docs/sweep_left_ankle_phase1.png", dpi=110)
