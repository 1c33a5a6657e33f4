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
from namo_edu.push_search import TaskView
from namo_edu.widgets import exercise_explorer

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
    "level1_expansion": (
        lambda push: "solved" if push.status == "cleared" else
        ("push", push.blocking) if push.pushable else None,
        "✗ level1_expansion: o13 pushed at 0° ended cleared, Level 1 of IDBFS depth 1, the sub-goal test "
        "fails: yours gives 'solved', the reference None (the next direction)"),
    "level2_expansion": (
        lambda task, push, sweep: None if push.status != "cleared" else
        ("back", TaskView(task.stack[-1][0], task.stack[-1][1], push.state, task.stack[:-1], task.level)),
        "✗ level2_expansion: o14 pushed at 0° ended cleared, Level 2 of IDBFS depth 2, blocking o13 "
        "(o14's region: 1, its sweep along 0°: 99): yours queues o13 at the back of the queue, to leave "
        "o13's region, from the state after the push, Level 2 (chain above it: none); the reference o13 at "
        "the front of the queue, to leave o13's region, from the state after the push, Level 2 (chain above "
        "it: none)"),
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


def _level2_blocker_in_its_own_region(task: TaskView, push: Any, sweep: Any) -> Any:
    """A wrong Level 2 rule: the blocking object must leave the pushed object's region, not its sweep."""
    if push.status == "cleared":
        (up, region), rest = task.stack[-1], task.stack[:-1]
        return "front", TaskView(up, region, push.state, rest, task.level)
    if push.pushable and push.level < push.depth_limit:
        chain = (*task.stack, (task.object, task.region))
        return "back", TaskView(push.blocking, task.region, task.start, chain, task.level + 1)
    return None


def test_the_level2_check_catches_the_wrong_blocker_region() -> None:
    report = exercises.check("level2_expansion", _level2_blocker_in_its_own_region)
    assert report.message.endswith(
        "yours queues o15 at the back of the queue, to leave o14's own region, from the state before it, "
        "Level 3 (chain above it: o13, o14); the reference o15 at the back of the queue, to leave region 99, "
        "from the state before it, Level 3 (chain above it: o13, o14)")


def test_the_explorer_steps_the_learners_run_beside_the_reference() -> None:
    # A Level 1 rule that never queues a blocking object: Fig. 4 then has no plan (it needs Level 2).
    w = exercise_explorer("level1_expansion", lambda push: "solved" if push.status == "cleared" and
                          push.subgoal_met else None)
    yours, ref = w.explorers
    assert yours is not None and ref is not None and w.labels == ["yours", "reference"]
    assert yours.trace.events[-1].data["success"] is False and ref.trace.events[-1].data["success"] is True
    w.step_btn.click()
    assert (yours.cursor, ref.cursor) == (1, 1)


def test_the_explorer_shows_the_reference_alone_for_a_stub() -> None:
    namespace: dict[str, Any] = {}
    exec(exercises.stub("level2_expansion"), namespace)  # noqa: S102 (the package's own stub)
    w = exercise_explorer("level2_expansion", namespace["level2_expansion"])
    assert w.explorers[0] is None and w.explorers[1] is not None
    assert w.text().splitlines()[0] == "yours: not implemented yet"


def test_a_learners_rule_runs_inside_the_planner() -> None:
    # In the Level 3 scene, o23 must leave the strip o22 would sweep; pushed out of o22's own
    # region instead, it frees nothing, and the learner's search finds no plan.
    mine, ref = exercises.runs("level2_expansion", _level2_blocker_in_its_own_region)
    assert ref.success and [p.object for p in ref.pushes] == ["o23", "o22", "o21"]
    assert (mine.success, mine.reason) == (False, "no plan up to IDBFS depth 3 with 20 samples per depth")
