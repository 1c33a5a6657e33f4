"""RRT-Connect in SE(2) and the shrinking loop (paper Sec. IV-A)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from namo_edu import Obstacle, Pose, Scenario, scenarios
from namo_edu.geometry import CollisionChecker
from namo_edu.polygon import rectangle
from namo_edu.rrt import Tree, interpolate, plan_path, shrink_scales, shrinking_rrt, wrap

RES = 0.1


def checker_fn(scene: Scenario, scale: float = 1.0, margin: float = 0.0):  # type: ignore[no-untyped-def]
    """The body scaled by ``scale``, then ``margin`` cm thinner on every side."""
    ch = CollisionChecker(scene, scene.initial_state())
    r = scene.robot
    return lambda q: ch.collides(q, r.length * scale - 2 * margin, r.width * scale - 2 * margin)


def assert_valid_path(path: tuple[Pose, ...], start: Pose, goal: Pose, collision_fn, w: float) -> None:  # type: ignore[no-untyped-def]
    assert path[0] == start and path[-1] == goal
    for a, b in zip(path, path[1:], strict=False):
        edge = interpolate(np.array(a.as_list()), np.array(b.as_list()), w, RES)
        assert not collision_fn(edge).any()


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 10_000), clutter=st.sampled_from([0.1, 0.18]), scale=st.sampled_from([0.3, 0.6]))
def test_every_rrt_path_joins_start_to_goal_with_collision_free_edges(
    seed: int, clutter: float, scale: float
) -> None:
    scene = scenarios.paper_room(clutter, seed % 50, layout="grid")
    col = checker_fn(scene, scale)
    rng = np.random.default_rng(seed)
    starts = [scene.start, scene.goal]
    if col(np.array([p.as_list() for p in starts])).any():
        return  # the start or goal collides at this scale: nothing to plan
    w = scene.robot.length / 2
    res = plan_path(scene.start, scene.goal, collision_fn=col, bounds=scene.room, rng=rng, weight=w,
                    resolution=RES, max_iterations=4000, time_limit=20, shortcut=50)
    assert res.success, res.reason
    # The planner checked each edge at poses RES apart, not these (an edge of length
    # 1.0000000000000016 gets 11 steps here, 10 there): between two free poses RES apart a body
    # point moves about RES at most, so the body, RES thinner on every side, misses everything.
    assert_valid_path(res.path, scene.start, scene.goal, checker_fn(scene, scale, margin=RES), w)


def test_a_scene_with_no_path_fails_inside_the_budget() -> None:
    wall = Obstacle("wall", rectangle(Pose(9.5, 5.0), 1.0, 10.0), movable=False)  # splits the room
    scene = Scenario("split", (0.0, 0.0, 19.0, 10.0), (wall,), Pose(2.0, 5.0, 0.0), Pose(17.0, 5.0, 0.0))
    col = checker_fn(scene, 0.2)
    res = plan_path(scene.start, scene.goal, collision_fn=col, bounds=scene.room,
                    rng=np.random.default_rng(0), weight=0.45, max_iterations=300, time_limit=5.0)
    assert not res.success and res.reason == "no path within 300 iterations"
    res = plan_path(scene.start, scene.goal, collision_fn=col, bounds=scene.room,
                    rng=np.random.default_rng(0), weight=0.45, max_iterations=10**9, time_limit=0.3)
    assert not res.success and res.reason == "time limit of 0.3 s reached"
    assert res.time_s < 0.3 + 0.5


def test_start_in_collision_is_reported() -> None:
    scene = scenarios.fig4_scene()
    col = checker_fn(scene)
    bad = Pose(9.5, 2.35, 0.0)  # inside o13
    res = plan_path(bad, scene.goal, collision_fn=col, bounds=scene.room, rng=np.random.default_rng(0))
    assert (res.success, res.reason) == (False, "the start pose is in collision")


def test_same_seed_same_path() -> None:
    scene = scenarios.paper_room(0.18, 3, layout="grid")
    col = checker_fn(scene, 0.7)
    kw = dict(collision_fn=col, bounds=scene.room, weight=2.25, max_iterations=3000, shortcut=30)
    a = plan_path(scene.start, scene.goal, rng=np.random.default_rng(7), **kw)  # type: ignore[arg-type]
    b = plan_path(scene.start, scene.goal, rng=np.random.default_rng(7), **kw)  # type: ignore[arg-type]
    assert a.success and a.path == b.path and a.iterations == b.iterations
    assert np.array_equal(a.start_tree.q[: a.start_tree.n], b.start_tree.q[: b.start_tree.n])


def test_the_shrink_ladder_scales_area_by_point_nine() -> None:
    scales = shrink_scales()
    areas = [s * s for s in scales[:-1]]
    assert areas[0] == 1.0 and scales[-1] == 0.0
    assert all(a2 / a1 == pytest.approx(0.9) for a1, a2 in zip(areas, areas[1:], strict=False))
    assert areas[-1] >= 0.05 > areas[-1] * 0.9


def test_shrinking_finds_a_path_for_a_smaller_body_and_records_every_rung() -> None:
    # A gap 2 cm wide: the full body (2.25 wide) cannot pass, a body at 0.81 area (2.02) neither.
    top = Obstacle("top", ((9.0, 6.0), (10.0, 6.0), (10.0, 10.0), (9.0, 10.0)), movable=False)
    bottom = Obstacle("bottom", ((9.0, 0.0), (10.0, 0.0), (10.0, 4.0), (9.0, 4.0)), movable=False)
    scene = Scenario("gap", (0.0, 0.0, 19.0, 10.0), (top, bottom), Pose(2.0, 5.0, 0.0), Pose(17.0, 5.0, 0.0))
    ch = CollisionChecker(scene, scene.initial_state())
    r = scene.robot
    res = shrinking_rrt(scene.start, scene.goal,
                        collision_fn_for=lambda s: (lambda q: ch.collides(q, r.length * s, r.width * s)),
                        bounds=scene.room, rng=np.random.default_rng(1), weight=2.25,
                        max_iterations=1500, time_limit=3.0)
    assert res.success
    assert r.width * res.scale < 2.0  # only a body narrower than the gap gets through
    assert [a.scale for a in res.attempts] == shrink_scales()[: len(res.attempts)]
    assert all(not a.result.success for a in res.attempts[:-1]) and res.attempts[-1].result.success
    assert res.attempts[0].area_ratio == 1.0


def test_tree_grows_in_blocks_and_finds_its_nearest_node() -> None:
    tree = Tree(np.zeros(3), capacity=2)
    for k in range(1, 10):
        tree.add(np.array([float(k), 0.0, 0.0]), k - 1)
    assert tree.n == 10 and tree.q.shape[0] == 16
    assert tree.nearest(np.array([6.4, 0.3, 0.0]), 1.0) == 6
    assert [q[0] for q in tree.branch(4)] == [0.0, 1.0, 2.0, 3.0, 4.0]
    assert float(wrap(3 * math.pi)) == pytest.approx(-math.pi)
