"""The planners under the readings of design §1.1: corridor width, sampled endpoints, footprints."""

from __future__ import annotations

import math

import pytest
import shapely

from namo_edu import scenarios
from namo_edu.geometry import overlapping
from namo_edu.planners import path_footprint, plan, plan_to_dict
from namo_edu.polygon import rectangle
from namo_edu.readings import Reading
from namo_edu.validate import check_plan_document, validate_plan
from namo_edu.views import step_ends

SMALL = {"samples": 3, "max_level": 1, "time_limit": 60.0}


def _validate(scene: scenarios.Scenario, result: object) -> tuple[str, ...]:
    doc = check_plan_document(plan_to_dict(result), scene)  # type: ignore[arg-type]
    return validate_plan(scene, doc, stationary=False).problems


def test_a_body_corridor_is_as_wide_as_the_robot_and_the_validator_judges_it_so() -> None:
    scene = scenarios.paper_room(0.37, 1, layout="scatter")
    narrow = plan(scene, "straight", seed=1)
    wide = plan(scene, "straight", seed=1, corridor="body")
    assert narrow.success and wide.success
    assert (narrow.corridor.width, wide.corridor.width) == (1.5, 2.25)  # type: ignore[union-attr]
    doc = plan_to_dict(wide)
    assert (doc["corridor"]["width"], doc["reading"]["corridor"]) == (2.25, "body")
    assert wide.trace.scene is not None and wide.trace.scene.path.width == 2.25  # the explorer draws it
    assert _validate(scene, wide) == ()
    # The same wide corridor, presented as the paper's 1.5 cm path, is refused.
    doc["reading"]["corridor"] = "path"
    problems = validate_plan(scene, check_plan_document(doc, scene), stationary=False).problems
    assert problems == ("corridor is 17.5 × 2.25 cm, not the reading's path 17.5 × 1.5",)


@pytest.mark.parametrize(("planner", "seed"), [("mincol", 2), ("rrt", 0)])
def test_sampled_endpoints_lie_in_their_zones_differ_and_are_the_plan_s(planner: str, seed: int) -> None:
    scene = scenarios.paper_room(0.18, seed, layout="grid")
    result = plan(scene, planner, seed=seed, endpoints="sampled", **SMALL)
    assert result.success, result.reason
    assert result.reading["endpoints"] == "sampled"
    ends = {ev.data["index"]: (tuple(ev.data["start"]), tuple(ev.data["goal"]))
            for ev in result.trace.events if ev.kind == "placement" and "start" in ev.data}
    if planner == "mincol":  # a candidate keeps its endpoints at every IDBFS depth
        assert len(ends) >= 2
        assert len(set(ends.values())) == len(ends)  # every sample its own
        roots = {tuple(a["start_tree"]["q"][0]) for a in result.trace.rrt}
        assert len(roots) >= 2
    path = result.robot_path
    x0, _, x1, _ = scene.room
    assert x0 <= path[0].x <= x0 + 2.0 and x1 - 2.0 <= path[-1].x <= x1
    assert (path[0], path[-1]) != (scene.start, scene.goal)
    assert _validate(scene, result) == ()
    if planner == "mincol":  # the explorer's world view shows the chosen start and goal
        last = max(k for k, ev in enumerate(result.trace.events) if ev.kind == "placement")
        shown = step_ends(result.trace, last)
        assert shown is not None
        d = result.trace.events[last].data
        assert [p.as_list() for p in shown] == [d["start"], d["goal"]]


def test_sampled_endpoints_free_rule_puts_the_body_on_no_object() -> None:
    scene = scenarios.paper_room(0.18, 4, layout="grid")
    result = plan(scene, "mincol", seed=4, endpoints="sampled", start_goal="free", **SMALL)
    state = scene.initial_state()
    r = scene.robot
    for ev in result.trace.events:
        if ev.kind == "placement":
            for q in (ev.data["start"], ev.data["goal"]):
                body = shapely.Polygon(rectangle(scenarios.Pose(*q), r.length, r.width))
                assert overlapping(scene, state, body) == ()


def test_a_fixed_endpoint_plan_starts_and_ends_at_the_scenario_s_poses() -> None:
    scene = scenarios.paper_room(0.18, 2, layout="grid")
    result = plan(scene, "mincol", seed=2, **SMALL)
    assert result.success
    assert (result.robot_path[0], result.robot_path[-1]) == (scene.start, scene.goal)
    assert result.reading == {"endpoints": "fixed", "contact": "chain", "corridor": "path",
                              "start_goal": "free", "push_cap": 10.0, "footprint": "swept"}
    assert plan_to_dict(result)["reading"] == result.reading == result.trace.reading


def test_a_waypoints_footprint_is_the_body_at_the_path_s_own_poses() -> None:
    scene = scenarios.paper_room(0.43, 1, layout="grid")
    path = (scenarios.Pose(2.0, 5.0, 0.0), scenarios.Pose(9.0, 12.0, 1.0), scenarios.Pose(17.0, 30.0, 0.0))
    poses, fp = path_footprint(scene, path, waypoints=True)
    assert poses == list(path)
    bodies = shapely.union_all([shapely.Polygon(rectangle(p, 4.5, 2.25)) for p in path])
    assert fp.symmetric_difference(bodies).area < 1e-9
    swept_poses, swept = path_footprint(scene, path)
    assert len(swept_poses) > 100 and swept.area > 4 * fp.area


def test_the_reading_changes_the_physics_of_the_search() -> None:
    """Fig. 3 under the stop contact rule: the push that clears o13 differs from chain's."""
    scene = scenarios.fig3_scene()
    chain = plan(scene, "straight", seed=0)
    stop = plan(scene, "straight", seed=0, physics=Reading(contact="stop").physics())
    assert [(p.object, round(math.degrees(p.angle))) for p in chain.pushes][0] == ("o13", 60)
    assert [(p.object, round(math.degrees(p.angle))) for p in stop.pushes][0] == ("o13", 75)
    assert (chain.reading["contact"], stop.reading["contact"]) == ("chain", "stop")
