"""gaitdyn.plot: stick figures, curves, sweep plots, animations (Agg backend)."""

import pytest

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402

import gaitdyn  # noqa: E402
from gaitdyn import _core  # noqa: E402
from gaitdyn import plot as gplot  # noqa: E402


@pytest.fixture(scope="module")
def result():
    schedule, theta, omega, S = _core._synthetic_step()
    return gaitdyn.Scenario.from_arrays(theta, omega, schedule, S=S).simulate()


@pytest.fixture(autouse=True)
def _close():
    yield
    plt.close("all")


def test_resolve_times(result):
    frames = gplot.resolve_times(result, ["start", "RFF", "82%", 0.1, "end"])
    labels = [f[0] for f in frames]
    idx = [f[1] for f in frames]
    assert labels[0] == "start" and labels[1].startswith("RFF")
    assert labels[2] == "82 %" and labels[3] == "0.100 s"
    assert idx[0] == 0 and idx[-1] == len(result) - 1
    assert result.t[idx[3]] <= 0.1 < result.t[idx[3] + 1]
    rff = next(e["t"] for e in result.events if e["name"] == "RFF")
    assert result.t[idx[1]] == pytest.approx(rff)
    assert result.t[idx[2]] == pytest.approx(0.82 * result.summary["step_time"], abs=2e-3)
    with pytest.raises(ValueError, match="FALL"):
        gplot.resolve_times(result, ["FALL"])
    with pytest.raises(ValueError, match="times"):
        gplot.resolve_times(result, [None])


def test_stick_figure(result):
    ax = gplot.stick_figure(result, ["RFF", "RHO", "82%"])
    assert len(ax.lines) >= 3 * 6  # 6 artists per figure + floor
    assert [t.get_text() for t in ax.texts][2] == "82 %"
    _, ax2 = plt.subplots()
    assert gplot.stick_figure(result, ["LHS"], ax=ax2) is ax2


@pytest.mark.parametrize(("what", "n"), [("angles", 7), ("moments", 6), ("grf", 4), ("energy", 4)])
def test_curves(result, what, n):
    ax = gplot.curves(result, what)
    assert len(ax.lines) == n + 4  # + LTO, RFF, RHO, LHS
    assert ax.get_xlabel() == "% of step"
    assert max(ax.lines[0].get_xdata()) == pytest.approx(100.0)


def test_curves_rejects_unknown(result):
    with pytest.raises(ValueError, match="what"):
        gplot.curves(result, "power")


def test_sweep_plot():
    cols = {"status": ["completed", "fell", "completed"], "t_LHS": [0.5, float("nan"), 0.52]}
    ax = gplot.sweep_plot(cols, [-10, 0, 10])
    assert ax.get_ylabel() == "t_LHS" and len(ax.lines) == 2
    with pytest.raises(ValueError, match="x"):
        gplot.sweep_plot(cols, [1, 2])


def test_step_figure(tmp_path, result):
    fig = gplot.step_figure({"a": result, "b": result})
    fig.savefig(tmp_path / "f.png")
    assert (tmp_path / "f.png").stat().st_size > 10_000


def test_animate_gif_and_jshtml(tmp_path, result):
    pytest.importorskip("PIL")
    out = gplot.animate(result, tmp_path / "step.gif", fps=10, speed=1.0)
    assert out.suffix == ".gif" and out.read_bytes()[:3] == b"GIF"
    html = gplot.to_jshtml(result, fps=5, speed=1.0)
    assert "<script" in html


def test_animate_without_writers(tmp_path, result, monkeypatch):
    from matplotlib import animation

    monkeypatch.setattr(animation.writers, "is_available", lambda name: False)
    monkeypatch.setattr(gplot.shutil, "which", lambda name: None)
    with pytest.raises(RuntimeError, match="pillow"):
        gplot.animate(result, tmp_path / "x.gif")
