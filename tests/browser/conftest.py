"""Real-browser fixtures: Debian's chromium driven by Playwright (pytest-playwright's ``page``),
a Voilà server and a JupyterLab server, each on a free port, serving a scratch copy of a notebook.

Chromium is Debian's ``/usr/bin/chromium`` (``apt-get install chromium``), launched through
``executable_path``: never ``playwright install``. Without it every test in this directory is
skipped (CI installs it, see ``.ci/run``). ``CHROMIUM`` overrides the binary.

The notebook under test is ``notebooks/04_level2_search.ipynb``; ``NAMO_EDU_BROWSER_NOTEBOOK``
points the fixtures at another notebook (for developing these tests before notebook 04
exists). Either way it is copied into a temporary directory as ``04_level2_search.ipynb``
with its stored outputs and widget state stripped, so the browser only ever sees what a fresh
run produces. A test module that drives another notebook overrides the ``notebook``
fixture (the notebook's path): it is then served under its own file name. The servers run
with ``NAMO_EDU_FAST=1`` and ``MPLBACKEND=Agg`` (the kernel inherits them); their Jupyter
state (config, runtime, settings, workspaces) lives next to that directory, never in it and
never in the user's home.

Server logs: ``<tmp_path>/nb-state/{voila,lab}.log`` (pytest keeps the last three runs'
tmp dirs; the path is printed when a server fails to start).
"""

from __future__ import annotations

import json
import os
import shutil
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import IO, Any

import pytest

REPO = Path(__file__).resolve().parents[2]
NOTEBOOK_NAME = "04_level2_search.ipynb"
NOTEBOOK = Path(os.environ.get("NAMO_EDU_BROWSER_NOTEBOOK") or REPO / "notebooks" / NOTEBOOK_NAME)

CHROMIUM = os.environ.get("CHROMIUM", "/usr/bin/chromium")
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",  # CI runs as root
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]
SERVER_START_TIMEOUT = 90.0

_chromium_path = shutil.which(CHROMIUM)


@pytest.fixture(scope="session", autouse=True)
def _require_chromium() -> None:
    """Skip every test in this directory when chromium is missing.

    A fixture, not a module-level ``pytest.skip`` in this conftest: that aborts the whole pytest
    run when the conftest is loaded at start-up (``pytest tests/browser ...``). Session-scoped and
    autouse, so it runs before pytest-playwright's session ``browser`` fixture tries to launch.
    """
    if _chromium_path is None:
        if os.environ.get("NAMO_EDU_REQUIRE_BROWSER") == "1":  # CI: a missing browser is a failure
            pytest.fail(f"NAMO_EDU_REQUIRE_BROWSER=1 but there is no chromium at {CHROMIUM}")
        pytest.skip(
            f"browser tests need Debian's chromium at {CHROMIUM} (apt-get install -y chromium, "
            "or set CHROMIUM=/path/to/chromium); never `playwright install`"
        )


@pytest.fixture(scope="session")
def browser_type_launch_args(browser_type_launch_args: dict[str, Any]) -> dict[str, Any]:
    """pytest-playwright hook: launch Debian's chromium instead of a Playwright download.

    Playwright gives every launch its own fresh temporary ``--user-data-dir``.
    """
    return {**browser_type_launch_args, "executable_path": _chromium_path, "args": CHROMIUM_ARGS}


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port: int = s.getsockname()[1]
        return port


def _log_tail(log_path: Path, n: int = 40) -> str:
    try:
        lines = log_path.read_text(errors="replace").splitlines()
    except OSError:
        return "(no log)"
    return "\n".join(lines[-n:])


def _wait_http(url: str, proc: subprocess.Popen[bytes], log_path: Path,
               timeout: float = SERVER_START_TIMEOUT) -> None:
    """Poll ``url`` until it answers (any status below 500), or fail with the server log's tail."""
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        if proc.poll() is not None:
            raise RuntimeError(f"server exited rc={proc.returncode}; log {log_path}:\n{_log_tail(log_path)}")
        try:
            with urllib.request.urlopen(url, timeout=2):
                return
        except urllib.error.HTTPError as e:
            if e.code < 500:
                return
        except (OSError, ValueError):
            pass
        time.sleep(0.3)
    raise TimeoutError(f"{url} not up after {timeout:.0f} s; log {log_path}:\n{_log_tail(log_path)}")


def _spawn(cmd: list[str], root: Path, log_name: str) -> tuple[subprocess.Popen[bytes], IO[str], Path]:
    state = root.parent / (root.name + "-state")  # keep Jupyter state out of the served root_dir
    settings = state / "lab-settings"
    toast = settings / "@jupyterlab" / "apputils-extension"
    toast.mkdir(parents=True, exist_ok=True)
    # no "Would you like to get notified about official Jupyter news?" toast over the notebook
    (toast / "notification.jupyterlab-settings").write_text('{"fetchNews": "false"}')
    env = dict(
        os.environ,
        JUPYTER_CONFIG_DIR=str(state / "cfg"),
        JUPYTER_RUNTIME_DIR=str(state / "rt"),
        IPYTHONDIR=str(state / "ipy"),
        JUPYTERLAB_SETTINGS_DIR=str(settings),
        JUPYTERLAB_WORKSPACES_DIR=str(state / "lab-ws"),
        MPLBACKEND="Agg",
        NAMO_EDU_FAST="1",
        PYTHONUNBUFFERED="1",
    )
    log_path = state / log_name
    log = open(log_path, "w")  # noqa: SIM115 - closed by _stop
    proc = subprocess.Popen(cmd, cwd=root, env=env, stdout=log, stderr=subprocess.STDOUT)
    return proc, log, log_path


def _stop(proc: subprocess.Popen[bytes], log: IO[str]) -> None:
    if proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(15)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
    log.close()


@pytest.fixture
def notebook() -> Path:
    """The notebook under test: notebook 04 (or ``NAMO_EDU_BROWSER_NOTEBOOK``); a module may override it."""
    return NOTEBOOK


def _served_name(notebook: Path) -> str:
    """The notebook's file name in the served directory (notebook 04's stays fixed, see above)."""
    return NOTEBOOK_NAME if notebook == NOTEBOOK else notebook.name


@pytest.fixture
def nb_dir(tmp_path: Path, notebook: Path) -> Path:
    """A scratch directory holding a clean copy of the notebook under test (outputs stripped)."""
    if not notebook.is_file():
        pytest.skip(f"{notebook} does not exist yet (set NAMO_EDU_BROWSER_NOTEBOOK to test another notebook)")
    root = tmp_path / "nb"
    root.mkdir()
    nb = json.loads(notebook.read_text(encoding="utf-8"))
    for cell in nb.get("cells", []):
        if cell.get("cell_type") == "code":
            cell["outputs"] = []
            cell["execution_count"] = None
    # stored widget state would let JupyterLab draw a dead explorer before anything runs
    nb.get("metadata", {}).pop("widgets", None)
    (root / _served_name(notebook)).write_text(json.dumps(nb, indent=1, ensure_ascii=False), encoding="utf-8")
    return root


@pytest.fixture
def voila_server(nb_dir: Path, notebook: Path) -> Iterator[str]:
    """Base URL of a Voilà server rendering the notebook at ``/`` (executed on page load)."""
    port = _free_port()
    proc, log, log_path = _spawn(
        [sys.executable, "-m", "voila", _served_name(notebook), "--no-browser", "--Voila.ip=127.0.0.1",
         f"--port={port}", "--show_tracebacks=True"],
        nb_dir, "voila.log",
    )
    try:  # try/finally: a startup failure must not leak the server
        # /voila/static/: "/" would execute the notebook, /api/* answers 403 in single-notebook mode
        _wait_http(f"http://127.0.0.1:{port}/voila/static/", proc, log_path)
        yield f"http://127.0.0.1:{port}"
    finally:
        _stop(proc, log)


@pytest.fixture
def lab_server(nb_dir: Path) -> Iterator[str]:
    """Base URL of a JupyterLab server (no token, no password) whose root is ``nb_dir``."""
    port = _free_port()
    # JupyterLab 4 renders only the cells near the viewport ("windowing"), and Run All scrolls
    # to the running cell: an explorer above it would lose its text. The tests read the whole
    # notebook, so every cell stays rendered.
    settings = nb_dir.parent / "lab-user-settings"
    tracker = settings / "@jupyterlab" / "notebook-extension" / "tracker.jupyterlab-settings"
    tracker.parent.mkdir(parents=True, exist_ok=True)
    tracker.write_text(json.dumps({"windowingMode": "none"}), encoding="utf-8")
    proc, log, log_path = _spawn(
        [sys.executable, "-m", "jupyterlab", "--no-browser", "--allow-root",
         f"--LabApp.user_settings_dir={settings}",
         "--ServerApp.ip=127.0.0.1", f"--ServerApp.port={port}", "--ServerApp.port_retries=0",
         "--IdentityProvider.token=", "--ServerApp.password=", "--ServerApp.disable_check_xsrf=True",
         f"--ServerApp.root_dir={nb_dir}", "--LabApp.news_url=None",
         "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate"],
        nb_dir, "lab.log",
    )
    try:
        _wait_http(f"http://127.0.0.1:{port}/api/status", proc, log_path)
        yield f"http://127.0.0.1:{port}"
    finally:
        _stop(proc, log)


@pytest.fixture
def serve_folder(tmp_path: Path) -> Iterator[Callable[[Path], str]]:
    """A function that serves a folder with ``python -m http.server`` on 127.0.0.1; returns its URL.

    Every server it starts is stopped when the test ends.
    """
    servers: list[tuple[subprocess.Popen[bytes], IO[str]]] = []

    def serve(folder: Path) -> str:
        port = _free_port()
        log_path = tmp_path / f"http-{port}.log"
        log = open(log_path, "w")  # noqa: SIM115 (closed by _stop at teardown)
        proc = subprocess.Popen(
            [sys.executable, "-m", "http.server", str(port), "--bind", "127.0.0.1",
             "--directory", str(folder)], stdout=log, stderr=subprocess.STDOUT)
        servers.append((proc, log))
        _wait_http(f"http://127.0.0.1:{port}/", proc, log_path)
        return f"http://127.0.0.1:{port}"

    try:
        yield serve
    finally:
        for proc, log in servers:
            _stop(proc, log)
