"""Dedicated tests for three rules of the paper that the other tests only exercise in passing
(docs/paper_map.md): end-state condition 3 (objects stationary), k pushes per object, and a
Level 3 plan. Each one is pinned on a scene built so that the rule decides the outcome.

The hand-built scenes share one frame: a 19 cm long room whose straight path must run along
the floor (y < 3.5), because fixed shelves fill the room above it except where the
scene needs space. Two facts about the 1 × 4 cm pusher shape them:

* a box standing on the path at y = 1.1 can only be pushed straight up: for a slanted push
  the pusher's 4 cm side would reach below the floor (infeasible), and sideways it cannot
  leave the 17.5 cm path;
* a push is infeasible unless the pusher has 1 cm of free space behind the object, over
  4 cm across, so every push that a plan needs has that space.
"""

from __future__ import annotations

import copy
import dataclasses
import math
from typing import Any

import pytest

from namo_edu import scenarios
from namo_edu.model import Obstacle, Pose, Scenario
from namo_edu.physics import PhysicsSettings, World
from namo_edu.planners import PlanResult, plan, plan_to_dict
from namo_edu.trace import SearchTrace, TraceNode
from namo_edu.validate import TOUCH, check_plan_document, validate_plan

FAILED_UP_TO_3 = "no plan up to IDBFS depth 3 with 20 samples per depth"


def box(name: str, x0: float, y0: float, x1: float, y1: float, movable: bool = True) -> Obstacle:
    return Obstacle(name, ((x0, y0), (x1, y0), (x1, y1), (x0, y1)), movable)


def deg(angle: float | None) -> int | None:
    return None if angle is None else round(math.degrees(angle))


def plan_of(result: PlanResult) -> list[tuple[str, int | None, int]]:
    """The plan as (object, push direction in degrees, level)."""
    return [(p.object, deg(p.angle), p.level) for p in result.pushes]


def winning_round(trace: SearchTrace) -> list[TraceNode]:
    """The pushes simulated (or taken from the cache) for the placement that made the plan."""
    start = max(trace.steps("placement"))
    return [trace.nodes[ev.node] for ev in trace.events[start:] if ev.kind == "push" and ev.node is not None]


def is_valid(scene: Scenario, result: PlanResult) -> bool:
    report = validate_plan(scene, check_plan_document(plan_to_dict(result), scene))
    return report.ok and report.problems == ()


# ---------------------------------------------------------------------------- condition 3

#: How far each pressed contact sits inside its neighbour: within the validator's tolerance.
PRESS = 0.0099
SLOP = PhysicsSettings().collision_slop  # the overlap the solver leaves in a resting contact


@pytest.fixture(scope="module")
def fig4_plan() -> tuple[Scenario, dict[str, Any]]:
    scene = scenarios.fig4_scene()
    return scene, plan_to_dict(plan(scene, "straight", seed=0))


def _vertices(doc: dict[str, Any], name: str) -> list[list[float]]:
    vertices: list[list[float]] = next(o for o in doc["final_obstacles"] if o["name"] == name)["vertices"]
    return vertices


def _press_right_side(doc: dict[str, Any], name: str, x: float) -> None:
    """Slide ``name`` along x until its right side is PRESS cm past ``x`` (into what is there)."""
    vertices = _vertices(doc, name)
    dx = x + PRESS - max(v[0] for v in vertices)
    for v in vertices:
        v[0] += dx


def _settled(scene: Scenario, doc: dict[str, Any]) -> dict[str, tuple[float, float, float]]:
    """How far a fresh second of simulation moves each object of the plan's final state."""
    objects = tuple(Obstacle(o.name, tuple((x, y) for x, y in _vertices(doc, o.name)), o.movable)
                    for o in scene.obstacles)
    final = dataclasses.replace(scene, obstacles=objects)
    start = final.initial_state()
    after = World(final).settle(start, 60)
    return {o.name: (q.x - p.x, q.y - p.y, q.theta - p.theta)
            for o, p, q in zip(final.obstacles, start.poses, after.poses, strict=True)}


def test_condition_3_rejects_a_final_state_that_is_not_at_rest(
    fig4_plan: tuple[Scenario, dict[str, Any]],
) -> None:
    """Two contacts in series, each pressed 0.0099 cm deep, pass conditions 1 and 2 but not 3.

    The solver pushes an overlap back to its slop (0.002 cm). One contact pressed within the
    0.01 cm touch tolerance therefore moves its object by 0.0079 cm, under the validator's
    0.01 cm drift tolerance: at rest by the validator's measure. Two contacts in series add
    up: o14 pressed into the fixed shelf2 and o13 pressed into o14 make o13 drift 0.0158 cm.
    """
    scene, doc = fig4_plan
    untouched = validate_plan(scene, check_plan_document(doc, scene))
    assert untouched.ok and untouched.problems == ()
    assert "condition 3: objects stationary" in untouched.checked
    assert PRESS < TOUCH  # the presses below are within the touch tolerance of conditions 1, 2

    one = copy.deepcopy(doc)
    _press_right_side(one, "o14", 14.5)  # into shelf2, which starts at x = 14.5
    assert validate_plan(scene, check_plan_document(one, scene)).ok
    drift = _settled(scene, one)
    assert drift["o14"][0] == pytest.approx(-(PRESS - SLOP), abs=1e-6)  # 0.0079 cm: under TOUCH

    two = copy.deepcopy(one)
    _press_right_side(two, "o13", min(v[0] for v in _vertices(two, "o14")))  # into o14's left side
    report = validate_plan(scene, check_plan_document(two, scene))
    assert not report.ok
    assert report.problems == (
        "condition 3: o13 moves by itself (0.0158 cm in 1 s): the state is not at rest",)
    assert report.checked[:4] == ("objects moved rigidly", "condition 1: no objects intersect",
                                  "condition 2: objects inside the walls", "condition 3: objects stationary")
    # Conditions 1 and 2 (and the corridor) hold: only the fresh simulation catches it.
    assert validate_plan(scene, check_plan_document(two, scene), stationary=False).ok

    drift = _settled(scene, two)
    assert drift["o14"][0] == pytest.approx(-(PRESS - SLOP), abs=1e-6)
    assert drift["o13"][0] == pytest.approx(-2 * (PRESS - SLOP), abs=1e-6)  # 0.0158 cm > TOUCH
    for name, (_, dy, dtheta) in drift.items():  # straight back along x: no slide, no turn
        assert abs(dy) < 1e-6 and abs(dtheta) < 1e-9, name
    assert drift["shelf1"] == drift["shelf2"] == (0.0, 0.0, 0.0)


# ---------------------------------------------------------------------------- k pushes per object


def twice_scene() -> Scenario:
    """b has to be pushed twice: once off the path, then again out of c's way (Level 3).

    b and a stand on the path, b first along it. b's column is open up to the ceiling; above a
    stands the tall c, just under a fixed lid. c cannot go right (the shelf is 1.2 cm away)
    and cannot go up; its only way out of a's way is left, over b's place. So b leaves the
    path first (push up, Level 1) and stops just above it, in c's way, 0.8 cm from the left
    shelf; a's push up is blocked by c (Level 1), c's push left by b (Level 2), and b must be
    pushed a second time, up out of c's way (Level 3), before c goes left and a goes up.
    """
    obstacles = (
        box("a", 10.5, 1.1, 13.0, 3.6),
        box("b", 7.0, 1.1, 9.5, 3.6),
        box("c", 10.5, 3.7, 13.0, 7.9),
        box("left", 0.02, 3.5, 6.2, 10.98, movable=False),
        box("lid", 9.6, 8.0, 14.2, 10.98, movable=False),
        box("right", 14.2, 3.5, 18.98, 10.98, movable=False),
    )
    return Scenario("twice", (0.0, 0.0, 19.0, 11.0), obstacles, Pose(1.0, 1.75, 0.0), Pose(18.0, 1.75, 0.0))


@pytest.fixture(scope="module")
def twice() -> dict[int | None, PlanResult]:
    """The straight planner on twice_scene with k = 1, k = 2 and the paper's default k."""
    scene = twice_scene()
    return {k: plan(scene, "straight", seed=0, pushes_per_object=k) for k in (1, 2, None)}


def _used_up(trace: SearchTrace) -> list[dict[str, Any]]:
    return [ev.data for ev in trace.events if ev.kind == "pruned" and ev.data["rule"] == "k-pushes"]


def test_k_pushes_per_object_two_pushes_of_b_succeed_and_one_is_pruned(
    twice: dict[int | None, PlanResult],
) -> None:
    scene = twice_scene()
    one, two, default = twice[1], twice[2], twice[None]

    # k = 2: b is pushed twice, up off the path (Level 1) and up out of c's way (Level 3).
    assert two.success and two.reason == "footprint cleared"
    assert plan_of(two) == [("b", 90, 1), ("b", 90, 3), ("c", 180, 3), ("a", 90, 3)]
    assert all(p.distance > 0 for p in two.pushes)
    assert is_valid(scene, two)
    assert _used_up(two.trace) == []
    nodes = winning_round(two.trace)
    blocked = [(n.level, n.object, deg(n.angle), n.blocking) for n in nodes if n.status == "blocked"]
    assert (1, "a", 90, "c") in blocked and (2, "c", 180, "b") in blocked

    # k = 1: the same search, until b's Level 3 task is pruned instead of expanded.
    assert not one.success and one.reason == FAILED_UP_TO_3
    assert one.pushes == ()
    pruned = _used_up(one.trace)
    assert pruned and {(d["object"], d["reason"]) for d in pruned} == {("b", "b has used its 1 pushes")}
    # One per footprint searched at depth 3 (three of the 20 samples miss the shelves): each
    # under c's push left that b blocked, and each ends a's sub-goal there.
    failed = [ev.data for ev in one.trace.events
              if ev.kind == "subgoal_failed" and ev.data["depth_limit"] == 3]
    assert len(pruned) == len(failed) == 3
    assert {d["object"] for d in failed} == {"a"}
    for d in pruned:
        parent = one.trace.nodes[d["node"]]
        assert (parent.level, parent.object, deg(parent.angle), parent.status, parent.blocking,
                parent.depth_limit) == (2, "c", 180, "blocked", "b", 3)
    assert not any(n.level == 3 for n in one.trace.nodes)  # nothing was pushed at Level 3
    # b's first push was allowed: at each of those footprints (and at depths 1 and 2), b's own
    # sub-goal was solved first, by one push up at Level 1.
    solved = [one.trace.nodes[ev.data["node"]] for ev in one.trace.events if ev.kind == "solved"]
    assert [n.depth_limit for n in solved] == [1, 1, 1, 2, 2, 2, 3, 3, 3]
    assert {(n.subgoal, n.object, deg(n.angle), n.level) for n in solved} == {("b", "b", 90, 1)}
    e1, e2 = one.trace.events, two.trace.events
    first = next(k for k, (a, b) in enumerate(zip(e1, e2, strict=False)) if a != b)
    assert e1[first].kind == "pruned" and e1[first].data == pruned[0]
    assert (e1[first - 1].kind, e1[first - 1].data) == ("level", {"level": 3, "object": "b"})
    assert e2[first].kind == "push" and e2[first].data["object"] == "b"

    # The paper's k: the number of objects initially on the path, here a and b: k = 2.
    assert plan_of(default) == plan_of(two)
    assert [p.distance for p in default.pushes] == [p.distance for p in two.pushes]


def zero_push_scene() -> Scenario:
    """A scene (found by a random search) whose plan holds a push that moves nothing."""
    obstacles = (
        box("a", 3.45, 1.1, 5.95, 5.3),
        box("c", 6.8, 1.1, 8.8, 3.1),
        box("f0", 0.02, 5.8, 5.8, 10.98, movable=False),
        box("f1", 5.8, 6.6, 10.95, 10.98, movable=False),
        box("f2", 15.95, 5.8, 18.98, 10.98, movable=False),
    )
    return Scenario("zero_push", (0.0, 0.0, 19.0, 11.0), obstacles, Pose(1.0, 1.75, 0.0),
                    Pose(18.0, 1.75, 0.0))


def test_every_push_of_a_plan_moves_its_object() -> None:
    result = plan(zero_push_scene(), "straight", seed=0)
    assert result.success
    assert all(p.distance > 0 for p in result.pushes), [(p.object, deg(p.angle), p.distance)
                                                         for p in result.pushes]
    # The push of a that moved c out of its region also serves as c's move: no 0 cm push of c.
    assert [(p.object, deg(p.angle), p.level) for p in result.pushes] == [("a", 0, 3), ("a", 15, 3)]
    skipped = [e.data for e in result.trace.events if e.kind == "pruned"
               and e.data.get("reason") == "c is already out of its region: no push needed"]
    assert [d["object"] for d in skipped] == ["c"]
    assert validate_plan(result.scenario, plan_to_dict(result)).ok


# ---------------------------------------------------------------------------- Level 3


def level3_scene() -> Scenario:
    """a is blocked by b, and b's only useful push by c: the plan is c, then b, then a.

    a stands on the path; its only way off is up. Above it stands the tall b, just under a
    fixed lid, so a's push up is blocked by b (Level 1). b cannot go up (the lid) nor left
    (the shelf 1.05 cm away stops it); its push right runs into c, which the right shelf
    stops 0.2 cm later (Level 2). c can go up, into the open space above it, out of b's way
    (Level 3); then b goes right and a goes up.
    """
    obstacles = (
        box("a", 8.25, 1.1, 10.75, 3.6),
        box("b", 8.25, 3.7, 10.75, 7.9),
        box("c", 11.6, 3.75, 14.1, 6.25),
        box("left", 0.02, 3.5, 7.2, 10.98, movable=False),
        box("lid", 8.3, 8.0, 11.45, 10.98, movable=False),
        box("right", 14.3, 3.75, 18.98, 10.98, movable=False),
    )
    return Scenario("level3", (0.0, 0.0, 19.0, 11.0), obstacles, Pose(1.0, 1.75, 0.0), Pose(18.0, 1.75, 0.0))


def test_level3_plan_pushes_c_then_b_then_a() -> None:
    scene = level3_scene()
    result = plan(scene, "straight", seed=0)
    assert result.success and result.reason == "footprint cleared"
    assert plan_of(result) == [("c", 90, 3), ("b", 0, 3), ("a", 90, 3)]
    assert all(p.distance > 0 for p in result.pushes)
    assert is_valid(scene, result)
    tr = result.trace
    assert [ev.data["depth"] for ev in tr.events if ev.kind == "depth"] == [0, 1, 2, 3]
    assert result.stats["idbfs_depth"] == 3
    assert max(n.level for n in tr.nodes) == 3
    assert {"level": 3, "object": "c"} in [ev.data for ev in tr.events if ev.kind == "level"]

    # The means-end chain of the winning round: each push hangs under the one it unblocks.
    nodes = winning_round(tr)
    a_up = next(n for n in nodes if (n.level, n.object, deg(n.angle)) == (1, "a", 90))
    assert (a_up.status, a_up.blocking, a_up.depth_limit) == ("blocked", "b", 3)
    b_right = next(n for n in nodes if n.parent == a_up.id and deg(n.angle) == 0)
    assert (b_right.level, b_right.object, b_right.status, b_right.blocking) == (2, "b", "blocked", "c")
    c_up = next(n for n in nodes if n.parent == b_right.id and n.result == "subgoal")
    assert (c_up.level, c_up.object, deg(c_up.angle), c_up.goal) == (3, "c", 90, "b")
    b_retry = next(n for n in nodes if n.parent == c_up.id and n.result == "subgoal")
    assert (b_retry.level, b_retry.object, deg(b_retry.angle), b_retry.goal) == (3, "b", 0, "a")
    a_retry = next(n for n in nodes if n.parent == b_retry.id and n.result == "solved")
    assert (a_retry.level, a_retry.object, deg(a_retry.angle), a_retry.overlap_after) == (3, "a", 90, ())
    assert [n.before for n in (a_up, b_right, c_up)] == [a_up.before] * 3  # all from the start state
    assert (b_retry.before, a_retry.before) == (c_up.after, b_retry.after)

    # With L_max = 2 the search stops one level short: a blocked by b, b blocked by c.
    short = plan(scene, "straight", seed=0, max_level=2)
    assert not short.success
    assert short.reason == "no plan up to IDBFS depth 2 with 20 samples per depth"
    assert short.pushes == ()
    assert max(n.level for n in short.trace.nodes) == 2
    outcomes = {(n.level, n.object, deg(n.angle), n.status, n.blocking) for n in short.trace.nodes
                if n.status not in ("root", "infeasible")}
    assert outcomes == {(1, "a", 0, "blocked", "wall"), (1, "a", 90, "blocked", "b"),
                        (2, "b", 0, "blocked", "c")}
