"""The tutorial notebooks that come with the package, and copying them out for a learner.

The notebooks have one source, the repository's top-level ``notebooks/``; the wheel carries
them as package data in ``namo_edu/notebooks/`` (``pyproject.toml``, hatchling's
``force-include``). ``namo-edu notebooks DIR`` (:func:`copy_notebooks`) puts them into a
folder of the learner's, where they can be opened, run and changed.

A copy the learner has changed is theirs: it is never overwritten without ``force``. A copy
still as it was written (its hash is the one recorded in the folder's
``.namo-edu-notebooks.json`` when it was copied) is refreshed to the notebooks of the
installed version.

Examples
--------
>>> import tempfile
>>> folder = Path(tempfile.mkdtemp()) / "course"
>>> first = copy_notebooks(folder)
>>> first.copied[0], first.unchanged
('01_world_and_push.ipynb', ())
>>> again = copy_notebooks(folder)
>>> again.copied, len(again.unchanged) == len(first.copied)
((), True)
>>> import shutil; shutil.rmtree(folder.parent)
"""

from __future__ import annotations

import hashlib
import json
import os
from dataclasses import dataclass
from pathlib import Path

from .files import atomic_path
from .model import NamoError

#: The record, in the learner's folder, of what was copied there: ``{"files": {name: sha256}}``.
MANIFEST = ".namo-edu-notebooks.json"
MANIFEST_FORMAT = "namo-edu/notebooks@1"


def notebook_dir() -> Path:
    """The folder the tutorial notebooks are read from.

    ``namo_edu/notebooks`` inside an installed wheel; in a source checkout (an editable
    install, or ``PYTHONPATH``), the repository's own ``notebooks/``.

    Returns
    -------
    Path

    Raises
    ------
    FileNotFoundError
        Neither is there (an install made without them).
    """
    here = Path(__file__).resolve().parent
    for folder in (here / "notebooks", here.parent / "notebooks"):
        if folder.is_dir() and any(folder.glob("*.ipynb")):
            return folder
    raise FileNotFoundError(f"no tutorial notebooks next to {here} (this install was made without them)")


def notebook_files() -> list[Path]:
    """The tutorial notebooks, in order (``01_world_and_push.ipynb``, …).

    Returns
    -------
    list of Path
    """
    return sorted(notebook_dir().glob("*.ipynb"))


def _sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def _recorded(folder: Path) -> dict[str, str]:
    """The hashes of the copies written into ``folder`` before (empty when there is no record)."""
    try:
        data = json.loads((folder / MANIFEST).read_text(encoding="utf-8"))
        files = data["files"] if data.get("format") == MANIFEST_FORMAT else {}
        return {str(k): str(v) for k, v in files.items()}
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        return {}


@dataclass(frozen=True)
class CopyReport:
    """What :func:`copy_notebooks` did, notebook by notebook.

    Parameters
    ----------
    folder : Path
        The learner's folder.
    copied : tuple of str
        Notebooks that were not there and now are.
    refreshed : tuple of str
        Unchanged copies of an earlier version, replaced by the installed one.
    unchanged : tuple of str
        Copies already identical to the installed notebooks.
    overwritten : tuple of str
        Copies the learner had changed, overwritten because ``force`` was given.
    """

    folder: Path
    copied: tuple[str, ...] = ()
    refreshed: tuple[str, ...] = ()
    unchanged: tuple[str, ...] = ()
    overwritten: tuple[str, ...] = ()

    def summary(self) -> str:
        """One line: how many notebooks were copied, refreshed, kept or overwritten, and where.

        Returns
        -------
        str
        """
        parts = [f"{len(names)} {what}" for what, names in (
            ("copied", self.copied), ("refreshed", self.refreshed), ("already up to date", self.unchanged),
            ("overwritten (--force)", self.overwritten)) if names]
        return f"notebooks in {self.folder}: {', '.join(parts)}; open them with: jupyter lab {self.folder}"


def copy_notebooks(folder: str | os.PathLike[str], *, force: bool = False) -> CopyReport:
    """Copy the tutorial notebooks into ``folder`` (``namo-edu notebooks DIR``).

    A notebook that is not there is copied; a copy that is the installed notebook already is
    left as it is; a copy still as it was written by an earlier call (an older version's
    notebook) is refreshed. A copy the learner has changed is overwritten only with
    ``force``; without it nothing at all is written and :class:`NamoError` says which.

    Parameters
    ----------
    folder
        Created (with its parents) if missing.
    force
        Overwrite copies the learner has changed, too.

    Returns
    -------
    CopyReport

    Raises
    ------
    NamoError
        ``folder`` is a file, cannot be written, or holds changed copies (without ``force``).
    FileNotFoundError
        The notebooks are not installed (see :func:`notebook_dir`).
    """
    out = Path(folder)
    sources = notebook_files()
    if out.exists() and not out.is_dir():
        raise NamoError(str(out), "", "is a file, not a folder")
    recorded = _recorded(out) if out.is_dir() else {}
    plan: dict[str, list[str]] = {"copied": [], "refreshed": [], "unchanged": [], "overwritten": []}
    data = {src.name: src.read_bytes() for src in sources}
    for name, content in data.items():
        target = out / name
        if not target.exists():
            plan["copied"].append(name)
            continue
        have = _sha256(target.read_bytes())
        if have == _sha256(content):
            plan["unchanged"].append(name)
        elif recorded.get(name) == have:  # as an earlier call wrote it: not the learner's work
            plan["refreshed"].append(name)
        else:
            plan["overwritten"].append(name)
    edited = plan["overwritten"]
    if edited and not force:
        raise NamoError(str(out), "", f"{len(edited)} notebook(s) changed since they were copied "
                        f"({', '.join(edited)}); nothing was copied: move them away, or pass --force "
                        "to overwrite them")
    try:
        out.mkdir(parents=True, exist_ok=True)
        for name in plan["copied"] + plan["refreshed"] + plan["overwritten"]:
            with atomic_path(out / name) as tmp:
                tmp.write_bytes(data[name])
        hashes = {**recorded, **{n: _sha256(c) for n, c in data.items()}}
        record = {"format": MANIFEST_FORMAT, "files": hashes}
        with atomic_path(out / MANIFEST) as tmp:
            tmp.write_text(json.dumps(record, indent=1, sort_keys=True) + "\n", encoding="utf-8")
    except OSError as exc:
        raise NamoError(str(out), "", f"cannot write there ({exc.strerror or exc})") from None
    return CopyReport(out, *(tuple(plan[k]) for k in ("copied", "refreshed", "unchanged", "overwritten")))
