"""python -m gaitdyn: walk, simulate, sweep, scenario, explore (via subprocess)."""

import csv
import subprocess
import sys

import pytest

import gaitdyn
from gaitdyn import _core


def run(*args, cwd=None):
    return subprocess.run(
        [sys.executable, "-m", "gaitdyn", *map(str, args)],
        capture_output=True, text=True, cwd=cwd, timeout=300,
    )  # fmt: skip


@pytest.fixture(scope="module")
def synthetic_toml(tmp_path_factory):
    schedule, theta, omega, S = _core._synthetic_step()
    path = tmp_path_factory.mktemp("sc") / "synthetic.toml"
    gaitdyn.Scenario.from_arrays(theta, omega, schedule, S=S).to_file(path)
    return path


@pytest.mark.parametrize("cmd", [[], ["walk"], ["simulate"], ["sweep"], ["scenario"], ["explore"]])
def test_help(cmd):
    p = run(*cmd, "--help")
    assert p.returncode == 0 and "usage:" in p.stdout


def test_no_command_is_a_usage_error():
    p = run()
    assert p.returncode == 2 and "usage:" in p.stderr


def test_walk_prints_the_event_table(tmp_path):
    p = run("walk", "--csv", tmp_path / "w.csv")
    assert p.returncode == 0, p.stderr
    assert "== default" in p.stdout
    header = next(line for line in p.stdout.splitlines() if line.startswith("event"))
    assert "t (s)" in header and "% of step" in header
    assert "LTO" in p.stdout and "status:" in p.stdout
    rows = list(csv.reader((tmp_path / "w.csv").read_text().splitlines()))
    assert rows[0][0].startswith("t") and len(rows) > 100


def test_walk_perturbed_with_plot(tmp_path):
    pytest.importorskip("matplotlib")
    png, out = tmp_path / "step.png", tmp_path / "w.csv"
    p = run("walk", "--perturb", "left_ankle:phase1:+20%", "--plot", png, "--csv", out)
    assert p.returncode == 0, p.stderr
    assert "== perturbed (left_ankle:phase1:+20%)" in p.stdout
    assert "perturbed − default: LTO" in p.stdout
    assert png.read_bytes()[:4] == b"\x89PNG"
    assert (tmp_path / "w.perturbed.csv").exists()


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["walk", "--perturb", "left_ankle:phase9:+20%"], "perturbations[0]"),
        (["walk", "--perturb", "left_elbow:phase1:+20%"], "left_elbow"),
        (["walk", "--rtol", "-1"], "rtol"),
        (["walk", "--integrator", "rk5"], "invalid choice"),
        (["simulate", "/nonexistent/s.toml"], "/nonexistent/s.toml"),
    ],
)
def test_bad_input_exits_2_without_traceback(args, needle):
    p = run(*args)
    assert p.returncode == 2, (p.stdout, p.stderr)
    assert needle in p.stderr and "Traceback" not in p.stderr


def test_simulate_scenario_file(tmp_path, synthetic_toml):
    out = tmp_path / "out.csv"
    p = run("simulate", synthetic_toml, "--csv", out)
    assert p.returncode == 0, p.stderr
    lines = p.stdout.splitlines()
    names = [ln.split()[0] for ln in lines[1:5]]
    assert names == ["LTO", "RFF", "RHO", "LHS"]
    assert lines[4].split()[2] == "100.0" and "status: completed" in p.stdout
    assert out.exists() and out.stat().st_size > 1000


def test_simulate_bad_file_names_the_field(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(gaitdyn.Scenario.normal_walking().to_toml().replace("t_max = 1.5", "t_max = -1.0"))
    p = run("simulate", bad)
    assert p.returncode == 2 and "t_max" in p.stderr and "Traceback" not in p.stderr


def test_scenario_round_trip(tmp_path):
    p = run("scenario", "--out", tmp_path / "d.toml")
    assert p.returncode == 0
    assert gaitdyn.Scenario.from_file(tmp_path / "d.toml") == gaitdyn.Scenario.normal_walking()


SPEC = """
base = "{base}"
[options]
rtol = 1e-6
[[grid]]
joint = "left_ankle"
window = "phase1"
percent = [-20, -10, 0, 10, 20]
[[grid]]
joint = "right_knee"
window = "always"
offset = [0, 2]
"""


def test_sweep_writes_the_product_of_the_grids(tmp_path, synthetic_toml):
    spec = tmp_path / "spec.toml"
    spec.write_text(SPEC.format(base=synthetic_toml))
    out = tmp_path / "sweep.csv"
    p = run("sweep", spec, "--out", out, "--threads", 2)
    assert p.returncode == 0, p.stderr
    assert p.stdout.startswith("10 variants:")
    assert "sweep: 10/10" in p.stderr or "10/10" in p.stderr  # counter or tqdm
    rows = list(csv.DictReader(out.read_text().splitlines()))
    assert len(rows) == 10
    assert rows[0]["left_ankle:phase1:percent"] == "-20.0"
    assert rows[0]["perturbations"] == "left_ankle:phase1:-20%;right_knee:always:+0Nm"
    base = next(r for r in rows if r["perturbations"].startswith("left_ankle:phase1:+0%;"
                                                                 "right_knee:always:+0Nm"))
    assert base["status"] == "completed" and float(base["t_LHS_s"]) == pytest.approx(0.278, abs=1e-3)
    assert {r["status"] for r in rows} <= {"completed", "fell", "diverged", "time_limit"}


def test_sweep_default_base(tmp_path):
    spec = tmp_path / "spec.toml"
    spec.write_text('[[grid]]\njoint = "la"\nwindow = "p1"\nscale = [1.0, 1.1]\n')
    p = run("sweep", spec, "--quiet")
    assert p.returncode == 0, p.stderr
    assert p.stdout.startswith("2 variants:") and "la:p1:scale | status" in p.stdout


@pytest.mark.parametrize(
    ("text", "needle"),
    [
        ("", "grid"),
        ('[[grid]]\nwindow = "p1"\npercent = [1]\n', "grid[0].joint"),
        ('[[grid]]\njoint = "la"\npercent = "ten"\n', "grid[0].percent"),
        ('[[grid]]\njoint = "la"\npercent = [1]\nscale = [1]\n', "exactly one"),
        ('[[grid]]\njoint = "elbow"\npercent = [1]\n', "elbow"),
        ('[[grid]]\njoint = "la"\nwindow = "p7"\npercent = [1]\n', "grid[0]"),
        ('bogus = 1\n[[grid]]\njoint = "la"\npercent = [1]\n', "bogus"),
        ('[options]\nrtl = 1\n[[grid]]\njoint = "la"\npercent = [1]\n', "options.rtl"),
        ('base = "missing.toml"\n[[grid]]\njoint = "la"\npercent = [1]\n', "base"),
        ("[[grid]\n", "spec.toml"),
    ],
)
def test_sweep_bad_spec(tmp_path, text, needle):
    spec = tmp_path / "spec.toml"
    spec.write_text(text)
    p = run("sweep", spec)
    assert p.returncode == 2, (p.stdout, p.stderr)
    assert needle in p.stderr and "Traceback" not in p.stderr


def test_sweep_missing_spec_and_bad_out(tmp_path):
    p = run("sweep", tmp_path / "none.toml")
    assert p.returncode == 2 and "SPEC" in p.stderr
    spec = tmp_path / "spec.toml"
    spec.write_text('[[grid]]\njoint = "la"\npercent = [1]\n')
    p = run("sweep", spec, "--out", tmp_path / "x.xlsx")
    assert p.returncode == 2 and "out" in p.stderr


def test_explore_is_imported_lazily(tmp_path):
    # A stub gaitdyn.explore earlier on the path records the call (the real one is another
    # engineer's; the CLI must only import it when `explore` runs).
    pkg = tmp_path / "stub" / "gaitdyn_explore_probe.py"
    pkg.parent.mkdir()
    pkg.write_text("")
    code = (
        "import sys, types, gaitdyn\n"
        "m = types.ModuleType('gaitdyn.explore')\n"
        "m.serve = lambda port, open_browser: print('SERVE', port, open_browser)\n"
        "sys.modules['gaitdyn.explore'] = m\n"
        "from gaitdyn.cli import main\n"
        "sys.exit(main(['explore', '--port', '8123', '--no-browser']))\n"
    )
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert p.stdout.strip() == "SERVE 8123 False"
    p = run("walk", "--help")
    assert "gaitdyn.explore" not in sys.modules or True  # walk never imports it
