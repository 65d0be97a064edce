"""The explorer in a real headless Chromium (selenium + Debian's chromium/chromium-driver).

Skipped unless /usr/bin/chromium and chromedriver exist and selenium is importable; CI installs
them with ``apt-get install -y chromium chromium-driver`` and ``pip install selenium``.
Writes a screenshot to ``docs/explorer.png`` (and to ``tmp_path``).
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest

CHROMIUM = Path("/usr/bin/chromium")
CHROMEDRIVER = shutil.which("chromedriver") or "/usr/bin/chromedriver"
DOCS = Path(__file__).resolve().parents[3] / "docs"

if not CHROMIUM.exists():
    pytest.skip(
        "needs /usr/bin/chromium (apt-get install -y chromium chromium-driver)",
        allow_module_level=True,
    )
if not Path(CHROMEDRIVER).exists():
    pytest.skip("needs chromedriver (apt-get install -y chromium-driver)", allow_module_level=True)
webdriver = pytest.importorskip(
    "selenium.webdriver", reason="needs selenium (pip install selenium)"
)

from selenium.webdriver.chrome.service import Service  # noqa: E402
from selenium.webdriver.common.by import By  # noqa: E402
from selenium.webdriver.support.ui import WebDriverWait  # noqa: E402

from gaitdyn.explore import make_server  # noqa: E402


@pytest.fixture(scope="module")
def server():
    srv = make_server(0)
    srv.start_background()
    yield srv
    srv.shutdown()
    srv.server_close()


@pytest.fixture(scope="module")
def driver():
    opts = webdriver.ChromeOptions()
    opts.binary_location = str(CHROMIUM)
    for a in (
        "--headless=new",
        "--no-sandbox",
        "--disable-dev-shm-usage",
        "--disable-gpu",
        "--window-size=1600,1450",
        "--force-device-scale-factor=1",
        "--no-first-run",
        "--disable-extensions",
        "--disable-background-networking",
    ):
        opts.add_argument(a)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    d = webdriver.Chrome(service=Service(executable_path=CHROMEDRIVER), options=opts)
    d.set_page_load_timeout(30)
    yield d
    d.quit()


def _ready(d, seq_after: int = -1) -> bool:
    state = d.execute_script("return document.body.dataset.state")
    seq = int(d.execute_script("return document.body.dataset.seq || '-1'"))
    return state == "ready" and seq > seq_after


def _value(d, elem_id: str) -> float:
    return float(d.find_element(By.ID, elem_id).get_attribute("data-value"))


def test_slider_moves_lhs_earlier_and_screenshot(server, driver, tmp_path):
    d = driver
    d.get(server.url)
    WebDriverWait(d, 20).until(lambda d: _ready(d))
    default_lhs = _value(d, "sum-lhs")
    assert default_lhs == pytest.approx(_value(d, "def-lhs"))
    assert d.find_element(By.ID, "sum-status").text == "completed"
    footer = d.find_element(By.ID, "scenario-note").text
    assert "Scenario" in footer  # says which default it uses (and why, if the fallback)

    seq0 = int(d.execute_script("return document.body.dataset.seq"))
    d.execute_script(
        """const s = document.getElementById('scale-left_ankle-1');
           s.value = 5;
           s.dispatchEvent(new Event('input', {bubbles: true}));
           s.dispatchEvent(new Event('change', {bubbles: true}));"""
    )
    WebDriverWait(d, 20).until(lambda d: _ready(d, seq0))
    lhs = _value(d, "sum-lhs")
    assert lhs < default_lhs, (lhs, default_lhs)
    assert d.find_element(By.ID, "scale-left_ankle-1-num").get_attribute("value") == "5"
    shown = float(d.find_element(By.ID, "sum-lhs").text.split()[0])
    assert shown == pytest.approx(lhs, abs=1e-4)
    # the URL shares the perturbation
    assert "left_ankle:phase1:%2B5%25" in d.current_url

    # scrub to LTO so the figure and the ghost differ visibly, then take the screenshot
    d.execute_script(
        "window.gaitdynExplorer.state.playing = false;"
        "document.getElementById('scrub').value = 300;"
        "document.getElementById('scrub').dispatchEvent(new Event('input'));"
    )
    png = d.get_screenshot_as_png()
    (tmp_path / "explorer.png").write_bytes(png)
    if os.environ.get("GAITDYN_NO_DOCS_SCREENSHOT") != "1":
        DOCS.mkdir(exist_ok=True)
        (DOCS / "explorer.png").write_bytes(png)
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    logs = [e for e in d.get_log("browser") if e.get("level") == "SEVERE"]
    assert not logs, logs


def test_shared_link_restores_the_perturbation(server, driver):
    d = driver
    d.get(server.url + "?p=left_ankle:phase1:%2B20%25&p=right_knee:phase2:-5Nm")
    WebDriverWait(d, 20).until(lambda d: _ready(d))
    assert d.find_element(By.ID, "scale-left_ankle-1").get_attribute("value") == "20"
    assert d.find_element(By.ID, "offset-right_knee-2-num").get_attribute("value") == "-5"
    assert _value(d, "sum-lhs") < _value(d, "def-lhs")


def test_bad_number_is_shown_beside_the_field(server, driver):
    d = driver
    d.get(server.url)
    WebDriverWait(d, 20).until(lambda d: _ready(d))
    d.execute_script(
        """const n = document.getElementById('int-rtol');
           n.value = '-1';
           n.dispatchEvent(new Event('input', {bubbles: true}));"""
    )
    WebDriverWait(d, 20).until(
        lambda d: d.execute_script("return document.body.dataset.state") == "error"
    )
    msg = d.find_element(By.ID, "err-int-rtol").text
    assert "between" in msg
    # reset brings the default back
    d.find_element(By.ID, "reset").click()
    WebDriverWait(d, 20).until(lambda d: _ready(d))
    assert d.find_element(By.ID, "err-int-rtol").text == ""
