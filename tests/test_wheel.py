"""The wheel a learner installs: it carries the notebooks, and they run from it.

The test builds the wheel (``uv build``, hatchling as the backend), installs it into a
fresh venv — not editable, the dependencies from uv's local cache (``--offline``, pinned to
the versions of the running environment; from the index if the cache lacks one) — runs
``namo-edu notebooks OUT`` there and executes the copied notebook 01 with nbclient in a
kernel of that venv, with ``NAMO_EDU_FAST=1``. The kernel's ``namo_edu`` must be the wheel's
(its ``__file__`` inside the venv), never this source tree. About 20 s.
"""

from __future__ import annotations

import importlib.metadata
import json
import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient", reason="needs the test extra: pip install -e '.[test]'")

pytestmark = pytest.mark.notebooks

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))
UV = shutil.which("uv", path=os.pathsep.join([str(Path(sys.executable).parent), os.environ.get("PATH", "")]))
TIMEOUT = 300  # s per command and per cell: a safety net on a loaded machine


def _run(cmd: list[str], **kw: object) -> subprocess.CompletedProcess[str]:
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=TIMEOUT, **kw)  # type: ignore[call-overload]
    assert proc.returncode == 0, f"{' '.join(cmd)} → {proc.returncode}\n{proc.stdout}\n{proc.stderr}"
    return proc


def _clean_env() -> dict[str, str]:
    """This environment without what would let the source tree in (PYTHONPATH, a venv's)."""
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV", "PYTHONHOME")}
    return {**env, "NAMO_EDU_FAST": "1", "MPLBACKEND": "Agg"}


def _pins(path: Path) -> Path:
    """Constraints: every distribution of the running environment at its version (not namo-edu)."""
    pins = sorted({f"{d.metadata['Name']}=={d.version}" for d in importlib.metadata.distributions()
                   if d.metadata["Name"] and d.metadata["Name"].lower().replace("_", "-") != "namo-edu"})
    path.write_text("\n".join(pins) + "\n")
    return path


@pytest.mark.skipif(UV is None, reason="needs uv (the dev extra installs it: pip install uv)")
def test_the_wheel_carries_the_notebooks_and_they_run_from_it(tmp_path: Path,
                                                              monkeypatch: pytest.MonkeyPatch) -> None:
    assert UV is not None
    dist = tmp_path / "dist"
    _run([UV, "build", "--wheel", "--no-build-logs", "-p", sys.executable, "-o", str(dist), str(ROOT)],
         env=_clean_env())
    (wheel,) = dist.glob("namo_edu-*.whl")
    with zipfile.ZipFile(wheel) as z:
        shipped = {n: z.read(n) for n in z.namelist() if n.startswith("namo_edu/notebooks/")}
    assert {n.rsplit("/", 1)[1]: data for n, data in shipped.items()} == {
        p.name: p.read_bytes() for p in NOTEBOOKS}  # the one source, byte for byte

    venv = tmp_path / "venv"
    _run([sys.executable, "-m", "venv", "--without-pip", str(venv)])
    python = venv / "bin" / "python"
    install = [UV, "pip", "install", "-q", "-p", str(python), "-c", str(_pins(tmp_path / "pins.txt")),
               str(wheel), "ipykernel"]
    proc = subprocess.run([*install, "--offline"], capture_output=True, text=True, timeout=TIMEOUT,
                          env=_clean_env())
    if proc.returncode != 0:  # something is not in uv's cache: fetch it
        print(f"uv --offline could not install from the cache, using the index:\n{proc.stderr}")
        _run(install, env=_clean_env())

    out = tmp_path / "learner"
    out.mkdir()
    copied = _run([str(venv / "bin" / "namo-edu"), "notebooks", "course"], cwd=out, env=_clean_env())
    assert copied.stdout.startswith(f"notebooks in course: {len(NOTEBOOKS)} copied")
    course = out / "course"
    assert sorted(p.name for p in course.glob("*.ipynb")) == [p.name for p in NOTEBOOKS]
    where = _run([str(python), "-c", "import namo_edu; print(namo_edu.__file__)"], cwd=out, env=_clean_env())
    assert Path(where.stdout.strip()).is_relative_to(venv), where.stdout

    # Notebook 01 from the learner's folder, in a kernel of the venv; a last cell says where
    # namo_edu came from.
    kernels = tmp_path / "jupyter" / "kernels" / "namo-wheel"
    kernels.mkdir(parents=True)
    (kernels / "kernel.json").write_text(json.dumps({
        "argv": [str(python), "-m", "ipykernel_launcher", "-f", "{connection_file}"],
        "display_name": "namo-edu (wheel)", "language": "python"}))
    nb = nbformat.read(course / "01_world_and_push.ipynb", as_version=4)
    nb.cells.append(nbformat.v4.new_code_cell("import namo_edu; print(namo_edu.__file__)"))
    env = {**_clean_env(), "JUPYTER_PATH": str(tmp_path / "jupyter")}
    monkeypatch.setenv("JUPYTER_PATH", env["JUPYTER_PATH"])  # the kernel spec is looked up here
    client = nbclient.NotebookClient(nb, kernel_name="namo-wheel", timeout=TIMEOUT,
                                     resources={"metadata": {"path": str(course)}})
    client.execute(env=env)  # the kernel's environment: no PYTHONPATH to the source tree
    errors = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs if o.output_type == "error"]
    assert not errors, errors
    last = "".join(o.get("text", "") for o in nb.cells[-1].outputs if o.output_type == "stream")
    assert Path(last.strip()).is_relative_to(venv), last
    mimes = {m for c in nb.cells if c.cell_type == "code" for o in c.outputs for m in o.get("data", {})}
    assert {"image/png", "image/gif"} <= mimes
