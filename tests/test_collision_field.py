"""The clearance-field collision check (RRT-Connect's edge check) against shapely and the exact test."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from namo_edu import scenarios
from namo_edu.geometry import ClearanceField, CollisionChecker
from namo_edu.model import Scenario, WorldState
from namo_edu.planners import FIELD_STEP  # the spacing the planners use
from namo_edu.rrt import first_hit

TOL = 1e-4  # cm: a pose whose answer flips when the body grows or shrinks by this is borderline
SCALES = (1.0, 0.6, 0.3, 0.0)


def _rectangles(q: np.ndarray, length: float, width: float) -> np.ndarray:
    c, s = np.cos(q[:, 2]), np.sin(q[:, 2])
    corners = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]]) * [length / 2, width / 2]
    x = q[:, 0:1] + c[:, None] * corners[:, 0] - s[:, None] * corners[:, 1]
    y = q[:, 1:2] + s[:, None] * corners[:, 0] + c[:, None] * corners[:, 1]
    return shapely.polygons(np.stack([x, y], axis=-1))


def _shapely_truth(scene: scenarios.Scenario, q: np.ndarray, length: float, width: float) -> tuple:
    objects = shapely.union_all([shapely.Polygon(v) for v in scene.polygons(scene.initial_state())])
    room = shapely.box(*scene.room)
    shapely.prepare(objects)
    if length == 0.0:
        pts = shapely.points(q[:, :2])
        grown = shapely.buffer(pts, TOL)
        sure_hit = shapely.within(pts, objects.buffer(-TOL)) | ~shapely.within(pts, room.buffer(-TOL))
        sure_free = ~shapely.intersects(grown, objects) & shapely.within(grown, room)
        return sure_hit, sure_free
    shrunk = _rectangles(q, length - 2 * TOL, width - 2 * TOL)
    grown = _rectangles(q, length + 2 * TOL, width + 2 * TOL)
    sure_hit = shapely.intersects(shrunk, objects) | ~shapely.within(shrunk, room)
    sure_free = ~shapely.intersects(grown, objects) & shapely.within(grown, room)
    return sure_hit, sure_free


@pytest.mark.parametrize("clutter", scenarios.PAPER_CLUTTER)
def test_field_check_agrees_with_shapely_on_10000_poses_per_scale(clutter: float) -> None:
    """Zero disagreements with shapely beyond ±1e-4 cm, at every scale of the shrink ladder."""
    scene = scenarios.paper_room(clutter, 5, layout="scatter")
    checker = CollisionChecker(scene, scene.initial_state(), field_step=FIELD_STEP, field_after=0)
    rng = np.random.default_rng(int(clutter * 100))
    x0, y0, x1, y1 = scene.room
    for scale in SCALES:
        q = np.column_stack([rng.uniform(x0, x1, 10_000), rng.uniform(y0, y1, 10_000),
                             rng.uniform(-math.pi, math.pi, 10_000)])
        length, width = scene.robot.length * scale, scene.robot.width * scale
        got = checker.collides(q, length, width)
        sure_hit, sure_free = _shapely_truth(scene, q, length, width)
        assert not (sure_hit & ~got).any(), f"missed collisions at scale {scale}"
        assert not (sure_free & got).any(), f"false collisions at scale {scale}"
        assert 0.05 < got.mean() < 0.999  # both answers occur: the test can fail either way


def _exact_and_field(field_after: int) -> tuple[Scenario, WorldState, CollisionChecker, CollisionChecker]:
    """A 43 % grid room, its start state, and a checker without and one with the planners' field."""
    scene = scenarios.paper_room(0.43, 1, layout="grid")
    state = scene.initial_state()
    fast = CollisionChecker(scene, state, field_step=FIELD_STEP, field_after=field_after)
    return scene, state, CollisionChecker(scene, state), fast


def test_field_answers_equal_the_exact_test_near_obstacles() -> None:
    """Poses sampled close to the objects, where the field must defer: same answers as without it."""
    scene, state, exact, fast = _exact_and_field(field_after=0)
    rng = np.random.default_rng(3)
    corners = np.array([p for poly in scene.polygons(state) for p in poly])
    base = corners[rng.integers(len(corners), size=20_000)]
    q = np.column_stack([base + rng.normal(0.0, 1.2, size=base.shape),
                         rng.uniform(-math.pi, math.pi, 20_000)])
    for scale in SCALES:
        length, width = scene.robot.length * scale, scene.robot.width * scale
        assert np.array_equal(fast.collides(q, length, width), exact.collides(q, length, width))


def test_first_hit_is_the_first_colliding_edge() -> None:
    scene = scenarios.paper_room(0.37, 2, layout="scatter")
    checker = CollisionChecker(scene, scene.initial_state(), field_step=FIELD_STEP, field_after=0)
    rng = np.random.default_rng(0)
    x0, y0, x1, y1 = scene.room
    for _ in range(300):
        a = np.array([rng.uniform(x0, x1), rng.uniform(y0, y1), rng.uniform(-math.pi, math.pi)])
        b = a + rng.normal(0.0, 3.0, 3)
        poses = a + np.linspace(0.02, 1.0, 120)[:, None] * (b - a)
        for scale in (1.0, 0.5):
            length, width = scene.robot.length * scale, scene.robot.width * scale
            hits = checker.collides(poses, length, width)
            want = int(np.argmax(hits)) // 10 if hits.any() else -1
            assert checker.first_hit(poses, length, width, group=10) == want
            def fn(p: np.ndarray, length: float = length, width: float = width) -> np.ndarray:
                return checker.collides(p, length, width)

            assert first_hit(fn, poses) == (int(np.argmax(hits)) if hits.any() else -1)


def test_clearance_field_is_the_signed_distance() -> None:
    square = np.array([[1.0, 1.0], [3.0, 1.0], [3.0, 3.0], [1.0, 3.0]])
    field = ClearanceField([square[::-1]], (0.0, 0.0, 10.0, 10.0), 0.05, cap=3.0)  # clockwise too
    pts = np.array([[2.0, 2.0], [2.0, 1.25], [4.0, 2.0], [4.0, 4.0], [8.0, 5.0], [9.5, 5.0], [10.5, 5.0]])
    want = [-1.0, -0.25, 1.0, math.sqrt(2.0), 2.0, 0.5, -0.5]  # inside, outside, walls
    assert field.at(pts) == pytest.approx(want, abs=1e-9)


def test_clearance_field_of_many_polygons_is_their_signed_distance() -> None:
    """Polygons of 3 to 8 sides and many sizes, overlapping, some across a wall: every node
    holds min(walls, cap, signed distance to each polygon), the polygons' distances by shapely."""
    rng = np.random.default_rng(7)
    room, step, cap = (0.0, 0.0, 19.0, 38.0), 0.1, 1.0
    polys = []
    for k in (3, 4, 5, 6, 8, 4, 3, 7, 4, 4):
        ang = np.sort(rng.uniform(0.0, 2 * math.pi, k))
        r, c = rng.uniform(0.3, 5.0), rng.uniform((-1.0, -1.0), (20.0, 39.0))
        p = np.column_stack([c[0] + r * np.cos(ang), c[1] + r * np.sin(ang)])
        polys.append(p if k % 2 else p[::-1])  # both orientations
    field = ClearanceField(polys, room, step, cap=cap)
    nodes = np.stack(np.meshgrid(*(field.origin[i] + step * np.arange(field.shape[i]) for i in (0, 1)),
                                 indexing="ij"), axis=-1).reshape(-1, 2)
    x, y = nodes[:, 0], nodes[:, 1]
    walls = np.minimum(np.minimum(x - room[0], room[2] - x), np.minimum(y - room[1], room[3] - y))
    want = np.minimum(walls, cap)
    pts = shapely.points(nodes)
    for p in polys:
        shape = shapely.Polygon(p)
        near = shapely.distance(pts, shape.exterior)
        want = np.minimum(want, np.where(shapely.contains(shape, pts), -near, near))
    assert np.abs(field.values.ravel() - want).max() < 1e-9


@pytest.mark.parametrize("field_step", [FIELD_STEP, None])
def test_any_hit_is_any_collision_of_each_run(field_step: float | None) -> None:
    """Runs of poses near the objects: True exactly where the exact test finds a colliding pose."""
    scene = scenarios.paper_room(0.43, 3, layout="scatter")
    state = scene.initial_state()
    exact = CollisionChecker(scene, state)
    checker = CollisionChecker(scene, state, field_step=field_step, field_after=0)
    rng = np.random.default_rng(11)
    corners = np.array([p for poly in scene.polygons(state) for p in poly])
    lengths = rng.integers(1, 30, size=400)
    base = corners[rng.integers(len(corners), size=len(lengths))]
    heading = rng.uniform(-math.pi, math.pi, size=len(lengths))
    runs = [np.column_stack([b[0] + rng.normal(0.0, 1.0) + 0.1 * np.arange(n),
                             np.full(n, b[1] + rng.normal(0.0, 1.0)), np.full(n, h)])
            for b, h, n in zip(base, heading, lengths, strict=True)]
    starts = np.cumsum([0, *lengths[:-1]])
    poses = np.concatenate(runs)
    for scale in SCALES:
        length, width = scene.robot.length * scale, scene.robot.width * scale
        want = [bool(exact.collides(r, length, width).any()) for r in runs]
        assert checker.any_hit(poses, starts, length, width).tolist() == want
        few = checker.any_hit(poses[: starts[10]], starts[:10], length, width)  # few runs: read whole at once
        assert few.tolist() == want[:10]
        assert 0 < sum(want) < len(want)  # both answers occur


def test_the_field_is_built_after_field_after_calls_and_changes_no_answer() -> None:
    """A query answered in a few calls never builds the field; later calls read it, with the same answers."""
    scene, _, exact, lazy = _exact_and_field(field_after=3)
    rng = np.random.default_rng(5)
    x0, y0, x1, y1 = scene.room
    built = []
    for _ in range(6):
        q = np.column_stack([rng.uniform(x0, x1, 300), rng.uniform(y0, y1, 300), rng.uniform(-3.2, 3.2, 300)])
        r = scene.robot
        assert lazy.collides(q, r.length, r.width).tolist() == exact.collides(q, r.length, r.width).tolist()
        built.append(lazy._field is not None)
    assert built == [False, False, False, True, True, True]
