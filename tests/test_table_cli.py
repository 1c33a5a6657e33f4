"""``namo-edu table``: bad input is one line and exit code 2, and nothing is written."""

from __future__ import annotations

import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

BAD = [
    (["--planners", "teleport"], "--planners"),
    (["--clutter", "99"], "--clutter"),
    (["--clutter", "0"], "--clutter"),
    (["--trials", "0"], "--trials"),
    (["--trials", "-3"], "--trials"),
    (["--ablations", "no-physics"], "--ablations"),
    (["--jobs", "0"], "--jobs"),
    (["--time-limit", "0"], "--time-limit"),
    (["--max-level", "-1"], "--max-level"),
    (["--layout", "hex"], "--layout"),
]


def run(args: list[str], cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "namo_edu", "table", "--quick", "--no-progress", *args],
                          cwd=cwd, capture_output=True, text=True, timeout=120)


Result = tuple[list[str], str, Path, subprocess.CompletedProcess[str]]


@pytest.fixture(scope="module")
def results(tmp_path_factory: pytest.TempPathFactory) -> list[Result]:
    jobs = []
    for args, option in BAD:
        d = tmp_path_factory.mktemp("table")
        jobs.append((args + ["-o", str(d / "out")], option, d))
    d = tmp_path_factory.mktemp("table")
    (d / "file").write_text("not a folder")
    jobs.append((["-o", str(d / "file" / "out")], "-o", d))
    with ThreadPoolExecutor(2) as pool:
        done = list(pool.map(lambda j: run(j[0], j[2]), jobs))
    return [(a, o, d, r) for (a, o, d), r in zip(jobs, done, strict=True)]


def test_bad_table_input_is_one_line_and_exit_2(results: list[Result]) -> None:
    for args, option, folder, r in results:
        assert r.returncode == 2, (args, r.stderr)
        lines = r.stderr.splitlines()
        assert len(lines) == 1 and "Traceback" not in r.stderr, (args, r.stderr)
        assert option in lines[0], (args, lines[0])
        assert not (folder / "out").exists(), args
