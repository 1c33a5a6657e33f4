"""The ``rrt`` baseline and the ``mincol`` minimal collision planner (design §2.5):
plans that the independent validator accepts, and the same plan for the same seed."""

from __future__ import annotations

import json

import pytest
from plan_helpers import timeless

from namo_edu import scenarios
from namo_edu.planners import PlanResult, plan, plan_to_dict
from namo_edu.push_search import SearchSettings
from namo_edu.validate import check_plan_document, validate_plan

FAST = SearchSettings(samples=3, max_level=1, time_limit=20.0, rrt_iterations=1500,
                      shortcut=50)


def validated(result: PlanResult) -> bool:
    doc = check_plan_document(plan_to_dict(result), result.scenario)
    report = validate_plan(result.scenario, doc)
    assert report.ok, report.problems
    return True


def test_rrt_baseline_plans_a_collision_free_path_at_18_percent() -> None:
    scene = scenarios.paper_room(0.18, 0, layout="grid")
    result = plan(scene, "rrt", 0, time_limit=20.0)
    assert result.success and not result.pushes
    assert result.robot_path[0] == scene.start and result.robot_path[-1] == scene.goal
    assert result.final_state == scene.initial_state()
    assert validated(result)


@pytest.mark.parametrize("seed", [6, 8])
def test_rrt_paths_survive_the_validators_denser_check(seed: int) -> None:
    # These rooms once gave paths whose edges, checked at the RRT's resolution, were free
    # while the body clipped an object between the checked poses.
    scene = scenarios.paper_room(0.18, seed, layout="grid")
    result = plan(scene, "rrt", seed, time_limit=60.0)
    assert result.success, result.reason
    assert validated(result)


def test_rrt_baseline_fails_where_the_start_overlaps_objects() -> None:
    scene = scenarios.paper_room(0.43, 0, layout="grid")  # no free start pose exists at 43 %
    result = plan(scene, "rrt", 0, time_limit=5.0)
    assert (result.success, result.reason) == (False, "the start pose is in collision")
    assert plan_to_dict(result)["stats"]["reason"] == "the start pose is in collision"


NO_PLAN = "no plan up to IDBFS depth 1 with 3 paths per depth"
#: (clutter, seed, the outcome of ``mincol`` with FAST): pushes made, or the reason it failed.
ROOMS = [(0.18, 1, 8), (0.18, 6, 2), (0.37, 2, NO_PLAN), (0.37, 5, 4), (0.43, 3, 3), (0.49, 4, 4),
         (0.56, 1, NO_PLAN)]


@pytest.mark.parametrize(("clutter", "seed", "outcome"), ROOMS)
def test_mincol_plans_pass_the_validator(clutter: float, seed: int, outcome: int | str) -> None:
    scene = scenarios.paper_room(clutter, seed, layout="grid")
    result = plan(scene, "mincol", seed, FAST)
    if isinstance(outcome, str):  # every candidate searched to depth 1, inside the budget
        assert (result.success, result.reason, result.pushes) == (False, outcome, ())
        return
    assert (result.success, result.reason, len(result.pushes)) == (True, "footprint cleared", outcome)
    assert validated(result)  # every success must survive the independent check
    assert result.robot_path[0] == scene.start and result.robot_path[-1] == scene.goal


def test_mincol_shrinks_and_pushes_at_43_percent() -> None:
    scene = scenarios.paper_room(0.43, 3, layout="grid")
    result = plan(scene, "mincol", 3, FAST)
    assert result.success, result.reason
    assert result.pushes, "at 43 % the full-size path cannot be free"
    assert validated(result)
    shrink = [ev for ev in result.trace.events if ev.kind == "shrink"]
    assert shrink and shrink[0].data["scale"] == 1.0
    assert result.trace.rrt[0]["start_tree"]["q"][0] == pytest.approx(scene.start.as_list(), abs=1e-5)


def test_mincol_same_seed_same_plan_and_trace() -> None:
    scene = scenarios.paper_room(0.43, 3, layout="grid")
    a, b = plan(scene, "mincol", 3, FAST), plan(scene, "mincol", 3, FAST)


    assert timeless(a) == timeless(b)
    assert json.dumps(a.trace.to_dict()) == json.dumps(b.trace.to_dict())
