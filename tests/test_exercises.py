"""The exercises (issue #13): every checker passes the reference and the notebooks' worked
answers, and fails a deliberately wrong implementation with the exact first difference."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from namo_edu import exercises
from namo_edu.model import NamoError

NOTEBOOKS = Path(__file__).resolve().parents[1] / "notebooks"

#: name → (a wrong implementation a learner might write, the message its check must give)
WRONG: dict[str, tuple[Any, str]] = {
    "push_termination": (
        lambda hit, touched, clear, at_cap: "cleared" if clear else "blocked" if hit or touched
        else "capped" if at_cap else None,
        "✗ push_termination: after a step where it hit a wall or a fixed object; it left the region: "
        "yours gives 'cleared', the reference 'blocked'"),
    "overlap_map": (
        lambda grid, mask: grid * mask.sum(),
        "✗ overlap_map: Fig. 3, the path at 0° (0.5 cm cells): at cell (row 0, column 0) yours counts 0, "
        "the reference 2"),
    "subgoal_test": (
        lambda before, after: before[-1] not in after,
        "✗ subgoal_test: the push took o13 off but pushed o12 onto the footprint (before: o11, o13; "
        "after: o11, o12): yours gives True, the reference False"),
    "shrink_ladder": (
        lambda min_area=0.05, factor=0.9: [factor**k for k in range(29)] + [0.0],
        "✗ shrink_ladder: min_area=0.05, factor=0.9: rung 1: yours 0.9000, the reference 0.9487 — a "
        "shrink step scales the area by the factor, so each side by its square root"),
}


def test_every_exercise_is_listed_with_a_stub_and_a_wrong_answer() -> None:
    assert exercises.names()[:2] == ["push_termination", "overlap_map"]
    assert set(WRONG) <= set(exercises.names())
    for name in exercises.names():
        source = exercises.stub(name)
        assert source.startswith("def ") and source.rstrip().endswith("raise NotImplementedError")


@pytest.mark.parametrize("name", exercises.names())
def test_the_reference_passes(name: str) -> None:
    report = exercises.check(name, exercises.reference(name))
    assert report.passed and report.cases > 0
    assert report.message == f"✓ {name}: your function agrees with the reference on {report.cases} cases"


@pytest.mark.parametrize("name", sorted(WRONG))
def test_a_wrong_answer_fails_with_the_first_difference(name: str) -> None:
    wrong, message = WRONG[name]
    report = exercises.check(name, wrong)
    assert not report.passed
    assert report.message == message


@pytest.mark.parametrize("name", exercises.names())
def test_the_stub_is_not_implemented_yet(name: str) -> None:
    namespace: dict[str, Any] = {}
    exec(exercises.stub(name), namespace)  # noqa: S102 (the package's own stub)
    fn = next(v for k, v in namespace.items() if not k.startswith("__"))
    report = exercises.check(name, fn)
    assert (report.passed, report.message) == (
        False, f"✗ {name}: not implemented yet (the stub raises NotImplementedError)")


def test_a_function_that_raises_is_reported_not_raised() -> None:
    report = exercises.check("shrink_ladder", lambda min_area, factor: [1.0 / 0.0])
    assert report.message == ("✗ shrink_ladder: your function raised ZeroDivisionError: float division by "
                              "zero (case 1)")


def test_an_unknown_exercise_names_the_field() -> None:
    with pytest.raises(NamoError, match=r"exercises: name: unknown exercise 'level4' \(known: push_"):
        exercises.check("level4", print)


def _answer(name: str) -> Any:
    """The worked answer of the notebook that teaches ``name``: its hidden cell, executed."""
    notebook = NOTEBOOKS / f"{exercises.EXERCISES[name].notebook}.ipynb"
    cells = json.loads(notebook.read_text(encoding="utf-8"))["cells"]
    for cell in cells:
        source = "".join(cell["source"])
        hidden = cell["metadata"].get("jupyter", {}).get("source_hidden")
        if hidden and re.search(rf"^def {name}\(", source, re.M):
            head = source[:source.index("exercises.check(")] if "exercises.check(" in source else source
            namespace: dict[str, Any] = {"np": np, "math": math}
            exec(head, namespace)  # noqa: S102 (the repository's own notebook)
            return namespace[name]
    pytest.fail(f"{notebook.name}: no hidden answer cell defines {name}()")


@pytest.mark.parametrize("name", exercises.names())
def test_the_notebooks_worked_answer_passes(name: str) -> None:
    report = exercises.check(name, _answer(name))
    assert report.passed, report.message
