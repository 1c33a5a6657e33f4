"""Misuse raises a NamoError naming the field; clockwise obstacles keep their vertex order."""

from __future__ import annotations

import math

import pytest

from namo_edu import NamoError, Obstacle, Pose, Push, Scenario
from namo_edu.model import state_from_polygons
from namo_edu.physics import PushError, World
from namo_edu.planners import PlanError, plan, plan_to_dict
from namo_edu.scenarios import fig3_scene
from namo_edu.validate import validate_plan

CW_BOX = ((8.0, 6.0), (10.0, 6.0), (10.0, 4.0), (8.0, 4.0))  # clockwise


def _clockwise_scene() -> Scenario:
    return Scenario("cw", (0.0, 0.0, 19.0, 8.0), (Obstacle("o1", CW_BOX),), Pose(1.5, 1.5), Pose(17.5, 1.5))


def test_a_clockwise_obstacle_keeps_its_vertex_order() -> None:
    scene = _clockwise_scene()
    placed = scene.polygons(scene.initial_state())[0]
    assert [c for p in placed for c in p] == pytest.approx([c for p in CW_BOX for c in p])
    moved = scene.obstacles[0].placed(Pose(5.0, 5.0, math.pi / 2))
    pose = state_from_polygons(scene, [moved]).poses[0]
    assert (pose.x, pose.y, pose.theta) == pytest.approx((5.0, 5.0, math.pi / 2))


def test_a_plan_in_a_room_with_a_clockwise_obstacle_validates() -> None:
    result = plan(_clockwise_scene(), "straight", seed=0)
    assert result.success and result.pushes == ()
    check = validate_plan(result.scenario, plan_to_dict(result))
    assert check.ok, check.problems


def test_a_push_of_a_clockwise_obstacle_moves_it_rigidly() -> None:
    scene = _clockwise_scene()
    out = World(scene).simulate_push(scene.initial_state(), Push("o1", 0.0), None)
    assert out.status in ("capped", "blocked") and out.distance > 1.0
    after = scene.polygons(out.state)[0]
    sides = [math.dist(after[i], after[i - 1]) for i in range(4)]
    assert sides == pytest.approx([math.dist(CW_BOX[i], CW_BOX[i - 1]) for i in range(4)])


def test_an_unknown_search_setting_is_a_plan_error_naming_it() -> None:
    with pytest.raises(PlanError, match=r"^plan: max_levle: is not a search setting"):
        plan(fig3_scene(), "straight", max_levle=2)


@pytest.mark.parametrize(("push", "field"), [
    (Push("zz", 0.0), "object"),
    (Push("o13", math.nan), "angle"),
    (Push("o13", 0.0, -1.0), "distance"),
])
def test_a_push_that_cannot_be_simulated_is_a_push_error(push: Push, field: str) -> None:
    scene = fig3_scene()
    with pytest.raises(PushError) as err:
        World(scene).simulate_push(scene.initial_state(), push)
    assert isinstance(err.value, NamoError) and err.value.field == field
