"""The explorer's HTTP server and JSON API (no browser): ``gaitdyn.explore``."""

from __future__ import annotations

import concurrent.futures
import json
import threading
import time
import urllib.error
import urllib.request
from importlib import resources
from typing import Any

import numpy as np
import pytest

import gaitdyn
from gaitdyn import explore
from gaitdyn.explore import server as srv_mod

LA_P1_PLUS_20 = {"joint": "left_ankle", "phase": 1, "scale": 20, "offset": 0}


@pytest.fixture(scope="module")
def server():
    srv = explore.make_server(0)  # a free port
    th = srv.start_background()
    yield srv
    srv.shutdown()
    srv.server_close()
    th.join(5)


def get(srv, path: str) -> tuple[int, Any, dict[str, str]]:
    try:
        with urllib.request.urlopen(srv.url + path.lstrip("/"), timeout=30) as r:
            body = r.read()
            return r.status, body, dict(r.headers)
    except urllib.error.HTTPError as e:
        with e:
            return e.code, e.read(), dict(e.headers)


def get_json(srv, path: str) -> tuple[int, Any]:
    code, body, _ = get(srv, path)
    return code, json.loads(body)


def post(srv, body: Any, raw: bytes | None = None) -> tuple[int, Any]:
    data = raw if raw is not None else json.dumps(body).encode()
    req = urllib.request.Request(
        srv.url + "api/simulate", data=data, headers={"Content-Type": "application/json"}
    )
    try:
        with urllib.request.urlopen(req, timeout=30) as r:
            return r.status, json.loads(r.read())
    except urllib.error.HTTPError as e:
        with e:
            return e.code, json.loads(e.read())


@pytest.fixture(scope="module")
def default(server):
    code, d = get_json(server, "/api/default")
    assert code == 200
    return d


# ------------------------------------------------------------------------------ the page


def test_page_and_static_files_are_served(server):
    code, body, headers = get(server, "/")
    assert code == 200 and headers["Content-Type"].startswith("text/html")
    html = body.decode()
    assert "/static/app.js" in html and "/static/style.css" in html
    for name, ctype in [("app.js", "text/javascript"), ("style.css", "text/css")]:
        code, body, headers = get(server, f"/static/{name}")
        assert code == 200 and headers["Content-Type"].startswith(ctype) and body
    assert "default-src 'self'" in headers["Content-Security-Policy"]
    code, _, _ = get(server, "/static/../server.py")
    assert code == 404
    code, _, _ = get(server, "/nowhere")
    assert code == 404


def test_the_page_fetches_nothing_from_the_internet():
    static = resources.files("gaitdyn.explore") / "static"
    for name in ("index.html", "app.js", "style.css"):
        text = (static / name).read_text(encoding="utf-8")
        assert "http://" not in text.replace("http://www.w3.org/2000/svg", "")
        assert "https://" not in text
        assert "@import" not in text


# ------------------------------------------------------------------------------ the default


def test_default_payload(default):
    s = default["summary"]
    assert s["status"] == "completed"
    assert 0 < s["t_LTO"] < s["t_RFF"] <= s["t_RHO"] < s["t_LHS"] == pytest.approx(s["step_time"])
    names = [e["name"] for e in default["events"]]
    for n in ("LTO", "RFF", "RHO", "LHS"):
        assert n in names
    frames = default["frames"]
    n = len(frames["t"])
    assert 100 <= n <= 201  # downsampled to ~200 frames
    assert frames["t"][0] == 0.0 and frames["t"][-1] == pytest.approx(s["t_end"], abs=1e-6)
    assert set(frames["points"]) == set(gaitdyn.POINT_NAMES)
    assert all(len(v) == n and len(v[0]) == 2 for v in frames["points"].values())
    assert set(frames["phase"]) <= {1, 2, 3, 4} and frames["phase"][0] == 1
    c = default["curves"]
    assert len(c["joint_angles"]) == n and len(c["joint_angles"][0]) == 6
    assert len(c["moments"][0]) == 6 and len(c["grf"][0]) == 4
    meta = default["meta"]
    assert meta["joints"][5] == "left_ankle" and len(meta["phases"]) == 4
    assert any(p["symbol"] == "m_h" for p in meta["params"])
    sc = default["scenario"]
    if hasattr(gaitdyn, "Scenario") and not sc["fallback"]:
        assert sc["name"] == "normal_walking"
    else:
        assert sc["fallback"] and sc["name"] == "synthetic_step"
        assert "synthetic step" in sc["note"]  # the page footer shows it


def test_default_matches_the_python_api(default):
    base = explore.load_base_scenario()
    model = gaitdyn.OnyshkoWinter(base.params or None)
    r = model.simulate(base.schedule, base.theta, base.omega, S=base.S)
    assert default["summary"]["step_time"] == pytest.approx(r.summary["step_time"], rel=1e-12)
    assert default["summary"]["t_LHS"] == pytest.approx(r.summary["step_time"], rel=1e-12)


# ------------------------------------------------------------------------------ simulate


def test_left_ankle_plus_20_percent_in_phase1_matches_the_python_api(server, default):
    code, p = post(server, {"perturbations": [LA_P1_PLUS_20]})
    assert code == 200, p
    assert p["request"]["strings"] == ["left_ankle:phase1:+20%"]
    assert p["request"]["query"] == "p=left_ankle:phase1:%2B20%25"
    # the same as the Python API with the CLI string (on the shipped default this step
    # falls after RHO instead of striking earlier, as the paper's did: see the README)
    base = explore.load_base_scenario()
    r = gaitdyn.OnyshkoWinter(base.params or None).simulate(
        base.schedule.perturbed(["left_ankle:phase1:+20%"]), base.theta, base.omega, S=base.S
    )
    assert p["summary"]["status"] == r.status
    assert p["summary"]["step_time"] == pytest.approx(r.summary["step_time"], rel=1e-12)
    assert p["summary"]["step_time"] != pytest.approx(default["summary"]["step_time"])


def test_left_ankle_plus_5_percent_in_phase1_strikes_earlier(server, default):
    code, p = post(server, {"perturbations": ["left_ankle:phase1:+5%"]})
    assert code == 200, p
    assert p["summary"]["status"] == "completed"
    assert p["summary"]["t_LHS"] < default["summary"]["t_LHS"]


def test_cli_strings_and_share_query_give_the_same_step(server):
    _, a = post(server, {"perturbations": [LA_P1_PLUS_20]})
    _, b = post(server, {"perturbations": ["la:p1:*1.2"]})
    code, c = get_json(server, "/api/simulate?p=left_ankle:phase1:%2B20%25")
    assert code == 200
    assert a["summary"]["t_LHS"] == b["summary"]["t_LHS"] == c["summary"]["t_LHS"]
    assert b["request"]["perturbations"] == [LA_P1_PLUS_20 | {"scale": 20.0, "offset": 0.0}]


def test_offsets_always_windows_and_composition(server):
    code, p = post(
        server,
        {"perturbations": ["left_ankle:always:+5Nm", {"joint": "M_la", "phase": 2, "scale": 10}]},
    )
    assert code == 200, p
    got = {
        (d["joint"], d["phase"]): (d["scale"], d["offset"]) for d in p["request"]["perturbations"]
    }
    assert got == {
        ("left_ankle", 1): (0.0, 5.0),
        ("left_ankle", 2): (10.0, 5.5),  # 1.1·(M + 5) = 1.1·M + 5.5
        ("left_ankle", 3): (0.0, 5.0),
        ("left_ankle", 4): (0.0, 5.0),
    }
    assert "left_ankle:phase2:+10%" in p["request"]["strings"]
    assert "left_ankle:phase2:+5.5Nm" in p["request"]["strings"]


def test_params_initial_and_integrator_settings(server, default):
    body = {
        "params": {"m_h": 60.0},
        "initial": {"dtheta": [0, 0, 0, 1.0, 0, 0, 0], "omega_scale": 5},
        "integrator": {"integrator": "rk4", "h": 2e-4, "t_max": 1.0},
    }
    code, p = post(server, body)
    assert code == 200, p
    assert p["summary"]["status"] in ("completed", "fell", "diverged", "time_limit")
    assert p["summary"]["t_LHS"] != default["summary"]["t_LHS"]
    assert p["request"]["params"] == {"m_h": 60.0}
    assert p["request"]["integrator"]["integrator"] == "rk4"
    q = p["request"]["query"]
    assert "param.m_h=60" in q and "dth4=1" in q and "wscale=5" in q and "integrator=rk4" in q
    code, p2 = get_json(server, "/api/simulate?" + q)  # the share link reproduces it
    assert code == 200 and p2["summary"] == p["summary"]


def test_a_fall_is_a_status_not_an_error(server):
    code, p = post(server, {"perturbations": ["left_knee:always:-100%", "right_knee:always:-100%"]})
    assert code == 200, p
    assert p["summary"]["status"] != "completed"
    assert p["summary"]["reason"] or p["summary"]["status"] == "time_limit"
    json.dumps(p, allow_nan=False)  # NaN-free JSON


# ------------------------------------------------------------------------------ validation


@pytest.mark.parametrize(
    ("body", "field"),
    [
        (
            {"perturbations": [{"joint": "left_elbow", "phase": 1, "scale": 20}]},
            "perturbations[0].joint",
        ),
        (
            {"perturbations": [{"joint": "left_ankle", "phase": 5, "scale": 20}]},
            "perturbations[0].phase",
        ),
        (
            {"perturbations": [{"joint": "left_ankle", "phase": 1, "scale": "abc"}]},
            "perturbations[0].scale",
        ),
        (
            {"perturbations": [{"joint": "left_ankle", "phase": 1, "offset": 1e9}]},
            "perturbations[0].offset",
        ),
        ({"perturbations": ["left_ankle:phase1:+20"]}, "perturbations[0]"),
        ({"perturbations": ["left_ankle:t0.1-0.2:+20%"]}, "perturbations[0]"),
        ({"params": {"m_h": -5}}, "params.m_h"),
        ({"params": {"m_x": 5}}, "params.m_x"),
        ({"initial": {"dtheta": [0, 0, 0, 90, 0, 0, 0]}}, "initial.dtheta[3]"),
        ({"initial": {"dtheta": [0, 0]}}, "initial.dtheta"),
        ({"initial": {"omega_scale": None}}, "initial.omega_scale"),
        ({"integrator": {"rtol": -1}}, "integrator.rtol"),
        ({"integrator": {"h": 0}}, "integrator.h"),
        ({"integrator": {"integrator": "leapfrog"}}, "integrator.integrator"),
        ({"integrator": {"impact": "bounce"}}, "integrator.impact"),
        ({"colour": "red"}, "colour"),
    ],
)
def test_bad_field_is_400_naming_it(server, body, field):
    code, p = post(server, body)
    assert code == 400
    assert field in p["errors"], p
    assert p["errors"][field]


def test_every_bad_field_is_reported_at_once(server):
    code, p = post(server, {"params": {"m_h": -5}, "integrator": {"rtol": -1}})
    assert code == 400 and {"params.m_h", "integrator.rtol"} <= set(p["errors"])


def test_bad_bodies(server):
    assert post(server, None, raw=b"{not json")[0] == 400
    code, p = post(server, None, raw=b"[1, 2]")
    assert code == 400 and "body" in p["errors"]
    code, p = get_json(server, "/api/simulate?p=left_ankle:phase1:%2B20&zz=1")
    assert code == 400 and "zz" in p["errors"]
    code, p = get_json(server, "/api/csv?rtol=nope")
    assert code == 400 and "integrator.rtol" in p["errors"]


def test_foreign_host_header_is_refused(server):
    req = urllib.request.Request(server.url + "api/default", headers={"Host": "evil.example:80"})
    with pytest.raises(urllib.error.HTTPError) as e:
        urllib.request.urlopen(req, timeout=10)
    with e.value:
        assert e.value.code == 403


# ------------------------------------------------------------------------------ downloads


def test_csv_download(server, tmp_path, default):
    code, body, headers = get(server, "/api/csv?p=left_ankle:phase1:%2B20%25")
    assert code == 200
    assert headers["Content-Type"].startswith("text/csv")
    assert "attachment" in headers["Content-Disposition"]
    lines = body.decode().splitlines()
    assert lines[0].startswith("t_s,phase,theta1_rad")
    t_last = float(lines[-1].split(",")[0])
    _, p = post(server, {"perturbations": [LA_P1_PLUS_20]})
    assert len(lines) - 1 >= len(p["frames"]["t"])  # every recorded sample, not the frames
    assert t_last == pytest.approx(p["summary"]["step_time"], abs=1e-9)


def test_scenario_file_round_trips_through_the_python_api(server, tmp_path):
    code, body, headers = get(server, "/api/scenario?p=left_ankle:phase1:%2B20%25&param.m_h=56")
    assert code == 200 and "attachment" in headers["Content-Disposition"]
    d = json.loads(body)
    assert d["perturbations"] == ["left_ankle:phase1:+20%"]
    # the Python API reproduces the step from the file
    schedule = gaitdyn.MomentSchedule.from_json(json.dumps(d["schedule"]))
    model = gaitdyn.OnyshkoWinter(d["params"] or None)
    r = model.simulate(schedule, d["theta"], d["omega"], S=d["S"], **d["integrator"])
    _, p = post(server, {"perturbations": [LA_P1_PLUS_20], "params": {"m_h": 56}})
    assert r.summary["step_time"] == pytest.approx(p["summary"]["step_time"], rel=1e-12)
    # ... and from its CLI-grammar strings alone
    base = explore.load_base_scenario()
    s2 = base.schedule.perturbed(d["perturbations"])
    assert s2 == schedule
    # the file can be POSTed back (the page's "load file")
    code, p2 = post(
        server,
        {k: d[k] for k in ("perturbations", "initial", "integrator")}
        | {"params": d["param_overrides"]},
    )
    assert code == 200 and p2["summary"] == p["summary"]


# ------------------------------------------------------------------------------ concurrency


def test_simulations_run_in_workers_and_do_not_block(server):
    bodies = [
        {"perturbations": [{"joint": "left_ankle", "phase": 1, "scale": s}]}
        for s in range(-10, 11, 2)
    ]
    with concurrent.futures.ThreadPoolExecutor(6) as ex:
        results = list(ex.map(lambda b: post(server, b), bodies))
    assert all(code == 200 for code, _ in results)
    ends = [p["summary"]["step_time"] for _, p in results]  # t_LHS is None for a fall
    assert len(set(ends)) == len(ends)


def test_simulation_is_fast(server):
    t0 = time.perf_counter()
    code, _ = post(server, {"perturbations": [{"joint": "right_hip", "phase": 2, "scale": 7}]})
    assert code == 200
    assert time.perf_counter() - t0 < 1.0


def test_timeout_gives_504_and_the_server_stays_responsive(monkeypatch):
    release = threading.Event()
    real_run = srv_mod.run

    def slow_run(base, req):
        release.wait(10)
        return real_run(base, req)

    srv = explore.make_server(0)
    srv.explorer.timeout = 0.2
    srv.explorer._default = None
    srv.start_background()
    try:
        # cache the default first, then slow the workers down
        assert get_json(srv, "/api/default")[0] == 200
        monkeypatch.setattr(srv_mod, "run", slow_run)
        code, p = post(srv, {"perturbations": [LA_P1_PLUS_20]})
        assert code == 504 and "integrator" in p["errors"]
        t0 = time.perf_counter()
        assert get(srv, "/")[0] == 200  # the page still answers at once
        assert get_json(srv, "/api/default")[0] == 200
        assert time.perf_counter() - t0 < 1.0
    finally:
        release.set()
        srv.shutdown()
        srv.server_close()


# ------------------------------------------------------------------------------ pieces


def test_parse_request_and_query_round_trip():
    req = explore.parse_request(
        {
            "perturbations": [LA_P1_PLUS_20, "right_knee:phase3:-7.5Nm"],
            "initial": {"dtheta": {"theta2": 1.5}, "omega_scale": -3},
            "params": {"m_h": 50},
            "integrator": {"integrator": "dopri5_fixed", "h": 5e-4},
        }
    )
    again = explore.parse_request(explore.body_from_query(req.query()))
    assert again.as_json() == req.as_json()
    assert not explore.parse_request({}).perturbation_strings()
    assert explore.parse_request({}).is_default()


def test_joint_angles_are_wrapped():
    th = np.zeros((1, 7))
    th[0, 6] = np.radians(-1091.0)
    a = srv_mod.joint_angles(th)
    assert np.all((a >= -180) & (a < 180))


def test_fallback_is_documented_when_scenario_is_missing(monkeypatch):
    monkeypatch.delattr(gaitdyn, "Scenario", raising=False)
    b = explore.load_base_scenario()
    assert b.fallback and b.name == "synthetic_step"
    assert "gaitdyn.Scenario is not available" in b.note


def test_fallback_when_the_scenario_does_not_complete(monkeypatch):
    class Broken:
        @staticmethod
        def normal_walking():
            _sch, th, om, S = gaitdyn._core._synthetic_step()

            class Sc:
                schedule = gaitdyn.MomentSchedule.constant([0.0] * 6)
                theta, omega, params = th, om, {}

            Sc.S = S
            return Sc()

    monkeypatch.setattr(gaitdyn, "Scenario", Broken, raising=False)
    b = explore.load_base_scenario()
    assert b.fallback and "does not complete a step" in b.note


def test_uses_scenario_when_it_completes(monkeypatch):
    class Good:
        @staticmethod
        def normal_walking():
            sch, th, om, S = gaitdyn._core._synthetic_step()

            class Sc:
                schedule, theta, omega, params = sch, th, om, {"m_h": 54.2}

            Sc.S = S
            return Sc()

    monkeypatch.setattr(gaitdyn, "Scenario", Good, raising=False)
    # The synthetic step folds a leg on the way, so it is not credible as a walk...
    b = explore.load_base_scenario()
    assert b.fallback and "folds" in b.note
    # ...and is used once the walk check passes.
    monkeypatch.setattr(srv_mod, "_walks_without_folding", lambda res: True)
    b = explore.load_base_scenario()
    assert not b.fallback and b.name == "normal_walking" and b.note == ""


def test_static_files_ship_with_the_package():
    static = resources.files("gaitdyn.explore") / "static"
    for name in ("index.html", "app.js", "style.css"):
        assert (static / name).is_file()


def test_serve_signature():
    import inspect

    sig = inspect.signature(explore.serve)
    assert sig.parameters["port"].default == 8765
    assert sig.parameters["open_browser"].default is True
    assert sig.parameters["host"].default == "127.0.0.1"
