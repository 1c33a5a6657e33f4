"""Each teaching notebook executed once per test session, for every test that needs its outputs.

``tests/test_notebooks.py`` checks what an executed notebook shows, and the documentation
build (``tests/docs_build.py``) renders the same executed notebooks as the tutorial pages.
Executing them twice (about five minutes on a 2-core machine) bought nothing: the kernels,
the fast mode and the environment are the same. So the first caller executes a notebook in a
fresh ``python3`` kernel (``NAMO_EDU_FAST=1``, ``MPLBACKEND=Agg``, ``NAMO_EDU_STATIC_PLAYER=1``
so its explorers also carry the offline player the site shows, a temporary ``TMPDIR``) and
writes it, outputs and widget state included, into the session's base temporary directory;
every later caller reads that file. A notebook whose execution raised is written too, with
the error as its last output, so that each test reports it in its own words.
"""

from __future__ import annotations

import concurrent.futures
import contextlib
import os
import shutil
from pathlib import Path
from typing import Any

import pytest

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS_DIR = ROOT / "notebooks"
CELL_TIMEOUT = 300  # s per cell; a whole notebook takes well under 30 s in fast mode
ENV = {"NAMO_EDU_FAST": "1", "MPLBACKEND": "Agg", "NAMO_EDU_STATIC_PLAYER": "1"}
WORKERS = 2  # notebooks executed at once by executed_all


def _execute(source: Path, target: Path, workdir: Path) -> None:
    """Execute ``source`` (cwd: ``notebooks/``) and write it, with its outputs, to ``target``."""
    import nbclient
    import nbformat

    nb = nbformat.read(source, as_version=4)
    saved = {k: os.environ.get(k) for k in (*ENV, "TMPDIR")}
    os.environ.update({**ENV, "TMPDIR": str(workdir)})  # the kernel inherits these
    try:
        client = nbclient.NotebookClient(nb, timeout=CELL_TIMEOUT, kernel_name="python3",
                                         resources={"metadata": {"path": str(NOTEBOOKS_DIR)}})
        with contextlib.suppress(nbclient.exceptions.CellExecutionError):
            client.execute()  # an error is the failing cell's output: the tests read it there
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v
    partial = target.with_suffix(".partial")
    nbformat.write(nb, partial)
    partial.replace(target)


def executed_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The folder of this session's executed notebooks (created empty on the first call)."""
    out = tmp_path_factory.getbasetemp() / "executed-notebooks"
    out.mkdir(exist_ok=True)
    return out


def executed(source: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The executed copy of notebook ``source``: executed on the first call of the session."""
    out = executed_dir(tmp_path_factory)
    if not (out / source.name).exists():
        _execute_into(source, out)
    return out / source.name


def executed_all(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Every notebook of ``notebooks/`` executed; returns their folder.

    The ones not executed yet run two at a time, each in its own process (each has its own
    kernel too): the test process only waits meanwhile, and the machine has two cores.
    """
    out = executed_dir(tmp_path_factory)
    todo = [s for s in sorted(NOTEBOOKS_DIR.glob("*.ipynb")) if not (out / s.name).exists()]
    with concurrent.futures.ProcessPoolExecutor(max_workers=WORKERS) as pool:
        jobs = [pool.submit(_execute_into, s, out) for s in todo]
        for job in jobs:
            job.result()
    return out


def _execute_into(source: Path, out: Path) -> None:
    work = out / f"{source.stem}-tmp"
    work.mkdir(exist_ok=True)
    try:
        _execute(source, out / source.name, work)
    finally:
        shutil.rmtree(work, ignore_errors=True)


def read(path: Path) -> Any:
    """A notebook file as an ``nbformat`` node."""
    import nbformat

    return nbformat.read(path, as_version=4)
