"""The interactive explorer: perturb the joint moments and see the step in the browser.

>>> import gaitdyn.explore
>>> gaitdyn.explore.serve()                     # doctest: +SKIP
gaitdyn explorer at http://127.0.0.1:8765/  (Ctrl-C stops it)

The same from the shell: ``python -m gaitdyn explore [--port N] [--no-browser]``.

The server uses only the standard library (``http.server``) and the page is plain
JavaScript + SVG shipped inside the package; nothing is fetched from the internet. The
default step is ``gaitdyn.Scenario.normal_walking()`` when that binding exists and its step
completes, else gait-core's synthetic four-transition step (the page footer says which).
See :mod:`gaitdyn.explore.server` for the JSON API.
"""

from __future__ import annotations

import sys
import threading
import webbrowser

from .server import (
    BaseScenario,
    Explorer,
    ExplorerServer,
    RequestError,
    SimRequest,
    body_from_query,
    load_base_scenario,
    parse_request,
    result_payload,
    scenario_file,
)

__all__ = [
    "BaseScenario",
    "Explorer",
    "ExplorerServer",
    "RequestError",
    "SimRequest",
    "body_from_query",
    "load_base_scenario",
    "make_server",
    "parse_request",
    "result_payload",
    "scenario_file",
    "serve",
]


def make_server(
    port: int = 8765, host: str = "127.0.0.1", *, verbose: bool = False
) -> ExplorerServer:
    """A ready (bound, not yet serving) explorer server; ``port=0`` picks a free port."""
    return ExplorerServer(host, port, verbose=verbose)


def serve(port: int = 8765, open_browser: bool = True, host: str = "127.0.0.1") -> None:
    """Serves the explorer at ``http://host:port/`` until Ctrl-C (``port=0``: any free port).

    ``open_browser`` opens the page in the default browser once the server listens.
    """
    server = make_server(port, host, verbose=False)
    url = server.url
    print(f"gaitdyn explorer at {url}  (Ctrl-C stops it)", file=sys.stderr, flush=True)
    if open_browser:
        threading.Timer(0.3, webbrowser.open, args=(url,)).start()
    try:
        server.serve_forever()
    except KeyboardInterrupt:
        pass
    finally:
        server.server_close()
