"""Build the documentation site once per test session, for ``tests/test_docs.py`` and
``tests/browser/test_docs_site.py``.

The site is built the way a developer builds it (``sphinx-build -W --keep-going -b html``,
offline, notebooks executed with ``NAMO_EDU_FAST=1`` and ``MPLBACKEND=Agg`` — the session's one
execution of them, shared with ``tests/test_notebooks.py``, see ``executed_notebooks``) into the
session's base temporary directory. The first caller builds and records the result in
``build.json`` beside the output; every later caller in the same session reads that file,
whichever test module it is in.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import pytest
from executed_notebooks import executed_all

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
BUILD_TIMEOUT = 1800  # s: eight notebooks and three executed pages on a loaded 2-core machine

#: The one line every kernel prints on stderr at start-up; it is jupyter_client's notice about
#: its local TCP transport, not a warning about the site.
KERNEL_NOTICE = "[IPKernelApp] WARNING | Kernel is running over TCP without encryption"


@dataclass(frozen=True)
class SiteBuild:
    """One build of the site: where the HTML is, the exit code, everything it printed."""

    html: Path
    returncode: int
    output: str
    seconds: float

    def warnings(self) -> list[str]:
        """Lines of the build's output that report a warning or an error, less the kernels'
        start-up notice (see :data:`KERNEL_NOTICE`)."""
        return [line for line in self.output.splitlines()
                if ("WARNING" in line or "ERROR" in line) and KERNEL_NOTICE not in line]


def build_site(out: Path, executed: Path | None = None) -> SiteBuild:
    """Run ``sphinx-build -W --keep-going -b html docs <out>/html`` in a subprocess.

    ``executed``: a folder holding every notebook already executed (``executed_notebooks``);
    the build renders those instead of executing the notebooks again (``docs/conf.py``).
    """
    env = {**os.environ, "NAMO_EDU_FAST": "1", "MPLBACKEND": "Agg"}
    if executed is not None:
        env["NAMO_EDU_EXECUTED_NOTEBOOKS"] = str(executed)
    cmd = [sys.executable, "-m", "sphinx", "-W", "--keep-going", "-b", "html",
           "-d", str(out / "doctrees"), str(DOCS), str(out / "html")]
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True, timeout=BUILD_TIMEOUT)
    return SiteBuild(out / "html", proc.returncode, proc.stdout + proc.stderr, time.perf_counter() - t0)


def session_site(tmp_path_factory: pytest.TempPathFactory) -> SiteBuild:
    """The site built for this test session: built on the first call, then read back."""
    out = tmp_path_factory.getbasetemp() / "docs-site"
    record = out / "build.json"
    if record.exists():
        data = json.loads(record.read_text(encoding="utf-8"))
        return SiteBuild(Path(data["html"]), data["returncode"], data["output"], data["seconds"])
    out.mkdir(parents=True, exist_ok=True)
    site = build_site(out, executed_all(tmp_path_factory))
    record.write_text(json.dumps({**asdict(site), "html": str(site.html)}), encoding="utf-8")
    return site
