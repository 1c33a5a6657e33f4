"""``namo-edu notebooks DIR``: the tutorial notebooks copied out, a learner's changes kept.

These run from the source tree (the notebooks come from ``notebooks/``);
``tests/test_wheel.py`` checks the same command from an installed wheel.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from namo_edu import course
from namo_edu.cli import main

SOURCE = Path(__file__).resolve().parents[1] / "notebooks"
NAMES = sorted(p.name for p in SOURCE.glob("*.ipynb"))


def run(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    code = main(["notebooks", *args])
    out, err = capsys.readouterr()
    return code, out, err


def test_the_notebooks_come_from_the_one_source() -> None:
    assert course.notebook_dir() == SOURCE  # in a checkout; in a wheel, namo_edu/notebooks
    assert [p.name for p in course.notebook_files()] == NAMES and len(NAMES) >= 8


def test_copies_every_notebook_then_keeps_them(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "my" / "course"  # parents are created
    code, stdout, err = run(capsys, str(out))
    assert (code, err) == (0, "")
    assert stdout == f"notebooks in {out}: {len(NAMES)} copied; open them with: jupyter lab {out}\n"
    assert sorted(p.name for p in out.glob("*.ipynb")) == NAMES
    assert all((out / n).read_bytes() == (SOURCE / n).read_bytes() for n in NAMES)
    record = json.loads((out / course.MANIFEST).read_text())
    assert record["format"] == "namo-edu/notebooks@1" and sorted(record["files"]) == NAMES
    code, stdout, _ = run(capsys, str(out))
    assert code == 0 and f"{len(NAMES)} already up to date" in stdout


def test_a_changed_copy_is_kept_unless_forced(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "course"
    run(capsys, str(out))
    mine = out / NAMES[2]
    mine.write_text('{"cells": [], "my": "work"}')
    (out / NAMES[0]).unlink()  # a missing one is not copied either: nothing is written
    code, stdout, err = run(capsys, str(out))
    assert (code, stdout) == (2, "")
    assert err == (f"namo-edu notebooks: error: {out}: 1 notebook(s) changed since they were copied "
                   f"({NAMES[2]}); nothing was copied: move them away, or pass --force to overwrite them\n")
    assert mine.read_text() == '{"cells": [], "my": "work"}' and not (out / NAMES[0]).exists()
    code, stdout, err = run(capsys, str(out), "--force")
    assert (code, err) == (0, "")
    assert "1 copied" in stdout and "1 overwritten (--force)" in stdout
    assert mine.read_bytes() == (SOURCE / NAMES[2]).read_bytes()


def test_an_unchanged_copy_of_an_older_version_is_refreshed(tmp_path: Path,
                                                            capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "course"
    run(capsys, str(out))
    # as an older version would have left it: another text, recorded as what was copied
    old = b'{"cells": [], "nbformat": 4, "nbformat_minor": 5, "metadata": {}}'
    (out / NAMES[1]).write_bytes(old)
    record = json.loads((out / course.MANIFEST).read_text())
    record["files"][NAMES[1]] = course._sha256(old)
    (out / course.MANIFEST).write_text(json.dumps(record))
    code, stdout, _ = run(capsys, str(out))
    assert code == 0 and "1 refreshed" in stdout
    assert (out / NAMES[1]).read_bytes() == (SOURCE / NAMES[1]).read_bytes()


def test_a_file_is_not_a_folder(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    target = tmp_path / "notes.txt"
    target.write_text("mine")
    code, stdout, err = run(capsys, str(target))
    assert (code, stdout) == (2, "")
    assert err == f"namo-edu notebooks: error: {target}: is a file, not a folder\n"
    assert target.read_text() == "mine"
