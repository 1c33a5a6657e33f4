"""Tests of namo_edu.geometry: the collision check against shapely, footprints, overlaps,
clearing distances and swept regions.

The reference for :class:`CollisionChecker` is independent of the package: the robot
rectangle is built here from its pose, and shapely decides. An overlap area above 1e-9 cm²
is a collision (for a point robot: lying inside an object by at least 1e-7 cm); a
rectangle that the room box does not cover is a collision. Poses where the two tolerances
(the checker's 1e-9 cm penetration, the reference's areas) can disagree by construction are
knife edges and are dropped: overlap areas in (1e-12, 1e-6) cm², a rectangle within 1e-7 cm
of a wall, a point within (1e-12, 1e-7) cm of an object's boundary.
"""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest
import shapely
from hypothesis import HealthCheck, assume, event, given, settings
from hypothesis import strategies as st
from shapely.geometry import Point as SPoint
from shapely.geometry import Polygon, box

from namo_edu import scenarios
from namo_edu.geometry import (
    CollisionChecker,
    clearing_distance,
    overlapping,
    path_ends,
    push_sweep,
    robot_body,
    straight_path,
    swept_body,
    swept_region,
)
from namo_edu.model import Obstacle, PathSpec, Pose, RobotSpec, Scenario, WorldState
from namo_edu.polygon import AREA_EPS

SETTINGS = settings(
    max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow]
)

# ---------------------------------------------------------------------------- reference


def corners(x: float, y: float, theta: float, length: float, width: float) -> np.ndarray:
    """The rectangle's corners, computed here (not with namo_edu.polygon.rectangle)."""
    c, s = math.cos(theta), math.sin(theta)
    local = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]]) * [length / 2, width / 2]
    rot = np.array([[c, -s], [s, c]])
    return local @ rot.T + [x, y]


def reference_collides(
    room: tuple[float, float, float, float],
    polys: list[Polygon],
    pose: tuple[float, float, float],
    length: float,
    width: float,
) -> bool | None:
    """Shapely's verdict, or ``None`` for a case inside the tolerance band (a knife edge)."""
    x, y, th = pose
    pts = corners(x, y, th, length, width)
    x0, y0, x1, y1 = room
    # Walls: ambiguous within 1e-7 of a wall, on either side.
    margins = (
        pts[:, 0].min() - x0, x1 - pts[:, 0].max(), pts[:, 1].min() - y0, y1 - pts[:, 1].max()
    )
    if any(abs(m) < 1e-7 for m in margins):
        return None
    room_box = box(*room).buffer(1e-9, join_style="mitre")
    if length == 0 and width == 0:
        pt = SPoint(x, y)
        hit = not room_box.covers(pt)
        for poly in polys:
            depth = pt.distance(poly.exterior)
            if poly.contains(pt) and depth >= 1e-7:
                hit = True
            elif 1e-12 < depth < 1e-7:
                return None
        return hit
    rect = Polygon(pts)
    hit = not room_box.covers(rect)
    for poly in polys:
        area = rect.intersection(poly).area
        if 1e-12 < area < 1e-6:
            return None
        hit |= area > 1e-9
    return hit


def check_against_reference(
    scene: Scenario, state: WorldState, length: float, width: float, queries: list
) -> None:
    """The checker's batch answer, and its one-pose answers, equal the reference's."""
    polys = [Polygon(v) for v in scene.polygons(state)]
    ref = [reference_collides(scene.room, polys, q, length, width) for q in queries]
    kept = [(q, w) for q, w in zip(queries, ref, strict=True) if w is not None]
    assume(kept)
    qs = np.array([q for q, _ in kept])
    want = [w for _, w in kept]
    event(f"collisions in batch: {'none' if not any(want) else 'all' if all(want) else 'some'}")
    checker = CollisionChecker(scene, state)
    got = checker.collides(qs, length, width)
    assert got.shape == (len(kept),) and got.dtype == bool
    assert got.tolist() == want
    assert [bool(checker.collides(q, length, width)[0]) for q in qs] == want


# ---------------------------------------------------------------------------- strategies


@functools.cache
def paper_scene(clutter: float, seed: int, layout: str, rotation: float) -> Scenario:
    return scenarios.paper_room(clutter, seed, layout=layout, rotation=rotation)  # type: ignore[arg-type]


ROTATIONS = st.one_of(st.just(0.0), st.integers(1, 5).map(lambda k: k / 10))
SIZES = st.one_of(
    st.just((0.0, 0.0)),  # a point robot
    st.just((4.5, 2.25)),  # the paper's robot
    st.just((1.0, 1.0)),
    st.tuples(st.floats(0.01, 2.0), st.floats(0.01, 2.0)),
    st.tuples(st.floats(0.01, 6.0), st.floats(0.01, 6.0)),
)
OFFSETS = st.sampled_from([0.0, 0.0, 0.0, 1e-3, -1e-3, 0.01, -0.01, 0.3, -0.3])
KINDS = st.sampled_from(["random", "random", "edge", "vertex", "corner", "facing", "centre"])


def _outward(poly: np.ndarray, i: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    a, b = poly[i], poly[(i + 1) % len(poly)]
    e = (b - a) / np.linalg.norm(b - a)
    n = np.array([e[1], -e[0]])
    if np.dot(n, a - poly.mean(axis=0)) < 0:
        n = -n
    return a, b, n


@st.composite
def scene_and_queries(draw: st.DrawFn):  # noqa: ANN201
    clutter = draw(st.sampled_from(scenarios.PAPER_CLUTTER))
    seed = draw(st.integers(0, 7))
    layout = draw(st.sampled_from(["grid", "scatter"]))
    rotation = draw(ROTATIONS)
    scene = paper_scene(clutter, seed, layout, rotation)
    state = scene.initial_state()
    if draw(st.booleans()):
        # A state after some pushes: objects moved and turned (they may now overlap; the
        # checker does not care).
        k = draw(st.integers(0, len(scene.obstacles) - 1))
        p = state.poses[k]
        moved = Pose(
            p.x + draw(st.floats(-2, 2)), p.y + draw(st.floats(-2, 2)), draw(st.floats(-3, 3))
        )
        state = state.replace({k: moved})
    polys = [np.asarray(v) for v in scene.polygons(state)]
    length, width = draw(SIZES)
    n = draw(st.integers(1, 12))
    queries = [draw(query(polys, length, width)) for _ in range(n)]
    return scene, state, length, width, queries


def place(
    kind: str, poly: np.ndarray, i: int, length: float, width: float, delta: float, *,
    theta: float = 0.0, t: float = 0.5, twist: float = 0.0, flip: bool = False,
    long_side: bool = True,
) -> tuple[float, float, float]:
    """A rectangle pose built from vertex or edge ``i`` of a convex polygon.

    ``delta`` = 0 touches the polygon, > 0 stands off by ``delta``, < 0 pokes in by it:

    * ``edge``: a side of the rectangle on edge i (its midpoint at fraction ``t``);
    * ``facing``: vertex i faces the middle of a side (turned by ``twist`` from the outward
      bisector); the rectangle's own axis is then the only separating axis;
    * ``corner``: a corner of the rectangle on vertex i, the corner's right angle centred on
      the outward bisector (turned by ``twist``), so only the corners meet;
    * ``vertex``: a corner of the rectangle on vertex i at any ``theta`` (it may well overlap).

    ``flip`` turns the rectangle by π: the same rectangle with its axes reversed.
    """
    turn = math.pi if flip else 0.0
    if kind == "edge":
        a, b, n = _outward(poly, i)
        p = a + t * (b - a)
        edge_angle = math.atan2(b[1] - a[1], b[0] - a[0])
        if long_side:
            th, half = edge_angle, width / 2
        else:
            th, half = edge_angle + math.pi / 2, length / 2
        c = p + n * (half + delta)
        return (float(c[0]), float(c[1]), th + turn)
    v = poly[i]
    out = (v - poly.mean(axis=0)) / np.linalg.norm(v - poly.mean(axis=0))
    ang = math.atan2(out[1], out[0]) + twist
    u = np.array([math.cos(ang), math.sin(ang)])
    if kind == "facing":
        if long_side:
            th, half, slide = ang - math.pi / 2, width / 2, (t - 0.5) * 0.9 * length
        else:
            th, half, slide = ang, length / 2, (t - 0.5) * 0.9 * width
        c = v + (half + delta) * u + slide * np.array([-u[1], u[0]])
        return (float(c[0]), float(c[1]), th + turn)
    if kind == "corner":
        th = ang - math.pi / 4
        ct, st_ = math.cos(th), math.sin(th)
        hl, hw = length / 2, width / 2
        c = v + [ct * hl - st_ * hw, st_ * hl + ct * hw] + delta * u
        return (float(c[0]), float(c[1]), th + turn)
    assert kind == "vertex"
    sx, sy = (1, 1) if not flip else (-1, 1)
    sy = sy if long_side else -sy
    ct, st_ = math.cos(theta), math.sin(theta)
    lx, ly = sx * length / 2, sy * width / 2
    c = v + [ct * lx - st_ * ly, st_ * lx + ct * ly] + delta * u
    return (float(c[0]), float(c[1]), theta)


@st.composite
def query(  # noqa: ANN201
    draw: st.DrawFn, polys: list[np.ndarray], length: float, width: float,
    kinds: st.SearchStrategy[str] = KINDS, offsets: st.SearchStrategy[float] = OFFSETS,
):
    """A pose: anywhere, on an object's centre, or :func:`place`-d against one of its
    vertices or edges (touching, standing off or poking in)."""
    kind = draw(kinds)
    theta = draw(st.floats(-math.pi, math.pi))
    if kind == "random":
        return (draw(st.floats(-1.0, 20.0)), draw(st.floats(-1.0, 39.0)), theta)
    poly = polys[draw(st.integers(0, len(polys) - 1))]
    if kind == "centre":
        c = poly.mean(axis=0)
        return (float(c[0]), float(c[1]), theta)
    return place(
        kind, poly, draw(st.integers(0, len(poly) - 1)), length, width, draw(offsets),
        theta=theta, t=draw(st.floats(0.0, 1.0)), twist=draw(st.floats(-0.3, 0.3)),
        flip=draw(st.booleans()), long_side=draw(st.booleans()),
    )


# ---------------------------------------------------------------------------- CollisionChecker


@SETTINGS
@given(scene_and_queries())
def test_collides_matches_shapely_in_paper_rooms(case) -> None:  # noqa: ANN001
    scene, state, length, width, queries = case
    check_against_reference(scene, state, length, width, queries)


def _ngon(name: str, cx: float, cy: float, r: float, n: int, rot: float) -> Obstacle:
    pts = tuple(
        (cx + r * math.cos(rot + 2 * math.pi * k / n), cy + r * math.sin(rot + 2 * math.pi * k / n))
        for k in range(n)
    )
    return Obstacle(name, pts[::-1] if n % 2 else pts)  # odd ones clockwise


@SETTINGS
@given(
    st.integers(3, 8), st.floats(0.5, 3.0), st.floats(-math.pi, math.pi), st.data(),
    st.sampled_from(["edge", "facing", "corner"]),
)
def test_touching_is_not_a_collision_poking_is(
    n: int, r: float, rot: float, data: st.DataObject, kind: str
) -> None:
    """One regular polygon in a big room; one placement touching it, 0.01 cm off it and
    0.01 cm into it (the tolerance is 1e-9 cm). The twist (≤ 0.3 rad) stays inside every
    vertex's normal cone (≥ π/8), so touching really is touching."""
    scene = Scenario(
        "one", (0.0, 0.0, 40.0, 40.0), (_ngon("p", 20.0, 20.0, r, n, rot),), Pose(1, 1), Pose(2, 2)
    )
    poly = np.asarray(scene.polygons(scene.initial_state())[0])
    length, width = data.draw(st.tuples(st.floats(0.05, 6.0), st.floats(0.05, 6.0)))
    checker = CollisionChecker(scene, scene.initial_state())
    params = dict(
        theta=0.0, t=data.draw(st.floats(0.0, 1.0)), twist=data.draw(st.floats(-0.3, 0.3)),
        flip=data.draw(st.booleans()), long_side=data.draw(st.booleans()),
    )
    i = data.draw(st.integers(0, n - 1))
    results = []
    for delta in (0.0, 0.01, -0.01):
        q = place(kind, poly, i, length, width, delta, **params)  # type: ignore[arg-type]
        results.append(bool(checker.collides(np.array([q]), length, width)[0]))
    assert results == [False, False, True]


def _mixed_scene() -> Scenario:
    """Objects with 3 to 8 vertices (the checker pads shorter polygons), one fixed."""
    obstacles = (
        _ngon("tri", 4.0, 4.0, 2.0, 3, 0.3),
        _ngon("pent", 12.0, 5.0, 2.5, 5, 0.1),
        _ngon("oct", 6.0, 14.0, 3.0, 8, 0.0),
        Obstacle("wedge", ((14.0, 12.0), (18.0, 13.0), (15.0, 17.0)), movable=False),
    )
    return Scenario("mixed", (0.0, 0.0, 19.0, 20.0), obstacles, Pose(1, 1), Pose(18, 1))


@SETTINGS
@given(st.data())
def test_collides_matches_shapely_with_mixed_vertex_counts(data: st.DataObject) -> None:
    scene = _mixed_scene()
    state = scene.initial_state()
    polys = [np.asarray(v) for v in scene.polygons(state)]
    length, width = data.draw(SIZES)
    n = data.draw(st.integers(1, 8))
    queries = [data.draw(query(polys, length, width)) for _ in range(n)]
    check_against_reference(scene, state, length, width, queries)


def _square(name: str, x0: float, y0: float, side: float) -> Obstacle:
    return Obstacle(name, ((x0, y0), (x0 + side, y0), (x0 + side, y0 + side), (x0, y0 + side)))


@pytest.fixture(scope="module")
def fig3() -> Scenario:
    """A fixed copy of an early Fig. 3 layout, so the exact cases below do not move when the
    teaching scenes are tuned: room [0, 19] x [0, 12]; o11 [11.25, 13.75] x [5.05, 7.55],
    o13 [4.75, 7.25] x [4.55, 7.05], o12 [1.75, 4.25] x [8.75, 11.25],
    o14 [14.25, 16.75] x [0.75, 3.25]."""
    obstacles = (
        _square("o11", 11.25, 5.05, 2.5),
        _square("o13", 4.75, 4.55, 2.5),
        _square("o12", 1.75, 8.75, 2.5),
        _square("o14", 14.25, 0.75, 2.5),
    )
    up = math.pi / 2
    return Scenario("fig3-copy", (0.0, 0.0, 19.0, 12.0), obstacles, Pose(1.5, 6, up), Pose(17.5, 6, up))


@pytest.mark.parametrize(
    ("pose", "expected", "what"),
    [
        ((1.5, 3.0, 0.0), False, "free point"),
        ((6.0, 5.8, 0.0), True, "centred in o13"),
        ((6.0, 5.8, 0.7), True, "centred in o13, turned"),
        ((7.75, 5.8, 0.0), False, "touching o13's right edge"),
        ((7.74, 5.8, 0.0), True, "0.01 into o13's right edge"),
        ((6.0, 7.55, 0.0), False, "touching o13's top edge"),
        ((7.75, 7.55, 0.0), False, "corner on o13's corner"),
        ((7.74, 7.54, 0.0), True, "corner 0.01 into o13's corner"),
        ((6.0, 7.55, math.pi / 2), False, "touching o13's top edge, turned 90°"),
        ((0.5, 3.0, 0.0), False, "flush with the left wall"),
        ((0.49, 3.0, 0.0), True, "0.01 through the left wall"),
        ((18.5, 11.5, 0.0), False, "in the top-right corner"),
        ((-1.0, 5.0, 0.0), True, "outside the room"),
        ((9.5, 13.0, 0.0), True, "above the room"),
    ],
)
def test_collides_exact_cases(fig3: Scenario, pose, expected: bool, what: str) -> None:  # noqa: ANN001
    checker = CollisionChecker(fig3, fig3.initial_state())
    assert checker.collides(np.array([pose]), 1.0, 1.0).tolist() == [expected], what


def test_collides_point_robot(fig3: Scenario) -> None:
    checker = CollisionChecker(fig3, fig3.initial_state())
    q = np.array([[6.0, 5.8, 0.0], [4.75, 5.0, 0.0], [4.75, 4.55, 1.0], [4.7, 5.0, 0.0],
                  [4.76, 5.0, 0.0], [0.0, 0.0, 0.0], [-0.01, 3.0, 0.0]])
    # inside, on an edge, on a corner, just outside, just inside, room corner, outside
    assert checker.collides(q, 0.0, 0.0).tolist() == [True, False, False, False, True, False, True]


def test_collides_ignore_skips_named_objects(fig3: Scenario) -> None:
    state = fig3.initial_state()
    q = np.array([[6.0, 5.8, 0.0], [12.5, 6.3, 0.0]])  # in o13, in o11
    assert CollisionChecker(fig3, state).collides(q, 1.0, 1.0).tolist() == [True, True]
    assert CollisionChecker(fig3, state, ignore=["o13"]).collides(q, 1, 1).tolist() == [False, True]
    assert CollisionChecker(fig3, state, ignore=("o11", "o13")).collides(q, 1, 1).tolist() == [
        False, False,
    ]
    # Walls are never ignored; every object ignored leaves only the walls.
    everything = CollisionChecker(fig3, state, ignore=fig3.names)
    assert everything.collides(np.array([[6.0, 5.8, 0.0], [-1, 5, 0]]), 1, 1).tolist() == [
        False, True,
    ]


def test_collides_uses_the_state_not_the_initial_vertices(fig3: Scenario) -> None:
    state = fig3.initial_state().replace({fig3.index("o13"): Pose(6.0, 1.5, math.pi / 4)})
    checker = CollisionChecker(fig3, state)
    # o13's old place is free; its new place (a diamond of half-diagonal 1.77) is not.
    q = np.array([[6.0, 5.8, 0.0], [6.0, 1.5, 0.0], [7.6, 1.5, 0.0], [8.3, 1.5, 0.0]])
    assert checker.collides(q, 1.0, 1.0).tolist() == [False, True, True, False]


def test_collides_with_no_objects() -> None:
    scene = Scenario("empty", (0.0, 0.0, 10.0, 5.0), (), Pose(1, 1), Pose(9, 1))
    checker = CollisionChecker(scene, scene.initial_state())
    q = np.array([[5.0, 2.5, 0.0], [5.0, 2.5, math.pi / 2], [1.0, 1.0, 0.0]])
    assert checker.collides(q, 4.5, 2.25).tolist() == [False, False, True]


# ---------------------------------------------------------------------------- footprints


@SETTINGS
@given(
    st.floats(-20, 20), st.floats(-20, 20), st.floats(-2 * math.pi, 2 * math.pi),
    st.floats(0.1, 30), st.floats(0.1, 5),
)
def test_straight_path_and_its_ends(cx: float, cy: float, angle: float, length: float,
                                    width: float) -> None:
    spec = PathSpec(length, width)
    rect = straight_path((cx, cy), angle, spec)
    assert rect.area == pytest.approx(length * width, rel=1e-9)
    assert rect.centroid.x == pytest.approx(cx, abs=1e-9)
    assert rect.centroid.y == pytest.approx(cy, abs=1e-9)
    start, goal = path_ends((cx, cy), angle, spec)
    u = np.array([math.cos(angle), math.sin(angle)])
    for end, sign in ((start, -1), (goal, 1)):
        assert end.theta == angle
        assert np.allclose([end.x, end.y], np.array([cx, cy]) + sign * length / 2 * u, atol=1e-9)
        # On the centre line, at the middle of a short side of the rectangle.
        across = -u[1] * (end.x - cx) + u[0] * (end.y - cy)
        assert abs(across) < 1e-9
        assert rect.exterior.distance(SPoint(end.x, end.y)) < 1e-9
    assert math.hypot(goal.x - start.x, goal.y - start.y) == pytest.approx(length, rel=1e-12)
    # The long side is along the angle: the rectangle's extent along u is the length.
    pts = np.asarray(rect.exterior.coords)
    along = pts @ u
    assert along.max() - along.min() == pytest.approx(length, rel=1e-9)


@SETTINGS
@given(
    st.floats(-20, 20), st.floats(-20, 20), st.floats(-math.pi, math.pi),
    st.floats(0.1, 10), st.floats(0.1, 10), st.floats(0.01, 2),
)
def test_robot_body(x: float, y: float, th: float, length: float, width: float,
                    scale: float) -> None:
    body = robot_body(Pose(x, y, th), RobotSpec(length, width), scale)
    assert body.area == pytest.approx(length * width * scale**2, rel=1e-9)
    assert (body.centroid.x, body.centroid.y) == pytest.approx((x, y), abs=1e-9)
    # Length along theta.
    u = np.array([math.cos(th), math.sin(th)])
    along = np.asarray(body.exterior.coords) @ u
    assert along.max() - along.min() == pytest.approx(length * scale, rel=1e-9)
    ref = Polygon(corners(x, y, th, length * scale, width * scale))
    # Same rectangle. (Not by symmetric_difference: GEOS 3.14 overlays of two copies of a
    # polygon that differ by 1e-16 sometimes come out empty.)
    assert body.hausdorff_distance(ref) < 1e-9


def test_robot_body_default_spec_area() -> None:
    assert robot_body(Pose(3, 4, 0.3), RobotSpec()).area == pytest.approx(4.5 * 2.25)
    assert robot_body(Pose(3, 4, 0.3), RobotSpec(), math.sqrt(0.9)).area == pytest.approx(
        0.9 * 4.5 * 2.25
    )


@SETTINGS
@given(
    st.floats(-10, 10), st.floats(-10, 10), st.floats(-math.pi, math.pi),
    st.floats(0.0, 20.0), st.integers(1, 40), st.booleans(),
)
def test_swept_body_of_a_straight_translation(x: float, y: float, th: float, d: float,
                                              n: int, sideways: bool) -> None:
    robot = RobotSpec()
    L, W = robot.length, robot.width  # noqa: N806
    step_limit = W if sideways else L
    assume(d / n < step_limit)  # consecutive bodies overlap: the union is one band
    u_angle = th + (math.pi / 2 if sideways else 0.0)
    ux, uy = math.cos(u_angle), math.sin(u_angle)
    poses = [Pose(x + ux * d * k / n, y + uy * d * k / n, th) for k in range(n + 1)]
    region = swept_body(poses, robot)
    want = (W + d) * L if sideways else (L + d) * W
    assert region.area == pytest.approx(want, rel=1e-9, abs=1e-9)
    # It is exactly the band (the convex hull of the first and last bodies).
    band = shapely.union_all([robot_body(poses[0], robot), robot_body(poses[-1], robot)])
    assert region.hausdorff_distance(band.convex_hull) < 1e-7


def test_swept_body_single_pose_and_scale() -> None:
    pose = Pose(2.0, 3.0, 0.4)
    assert swept_body([pose], RobotSpec()).equals(robot_body(pose, RobotSpec()))
    half = swept_body([pose, Pose(2.0 + 1.0 * math.cos(0.4), 3.0 + math.sin(0.4), 0.4)],
                      RobotSpec(), scale=0.5)
    assert half.area == pytest.approx((2.25 + 1.0) * 1.125)


def test_swept_body_turning_in_place() -> None:
    # Turning a full half-turn in fine steps sweeps (nearly) the disc of the half-diagonal.
    poses = [Pose(0.0, 0.0, math.pi * k / 720) for k in range(721)]
    region = swept_body(poses, RobotSpec())
    r = math.hypot(4.5, 2.25) / 2
    assert math.pi * r * r * 0.995 < region.area <= math.pi * r * r + 1e-9


# ---------------------------------------------------------------------------- overlapping


def test_overlapping_fig3_straight_path(fig3: Scenario) -> None:
    state = fig3.initial_state()
    # The path [0.75, 18.25] x [5.25, 6.75] crosses o11 ([11.25, 13.75] x [5.05, 7.55]) and
    # o13 ([4.75, 7.25] x [4.55, 7.05]), and neither o12 (y >= 8.75) nor o14 (y <= 3.25).
    region = straight_path((9.5, 6.0), 0.0, fig3.path)
    assert overlapping(fig3, state, region) == ("o11", "o13")  # scenario order


def test_overlapping_touching_is_not_overlapping(fig3: Scenario) -> None:
    state = fig3.initial_state()
    # [0.75, 18.25] x [7.05, 8.55]: touches o13's top edge, crosses o11, misses o12.
    assert overlapping(fig3, state, straight_path((9.5, 7.8), 0.0, fig3.path)) == ("o11",)
    # [0.75, 18.25] x [7.55, 9.05] touches o11's top edge and crosses o12.
    assert overlapping(fig3, state, straight_path((9.5, 8.3), 0.0, fig3.path)) == ("o12",)
    # A region sharing only a corner with o13.
    assert overlapping(fig3, state, box(7.25, 7.05, 8.0, 8.0)) == ()
    # Overlap of ~1e-7 cm² counts as touching (AREA_EPS = 1e-6); 1e-4 cm² does not.
    assert overlapping(fig3, state, box(7.25 - 1e-7, 6.0, 8.0, 7.0)) == ()
    assert overlapping(fig3, state, box(7.25 - 1e-4, 6.0, 8.0, 7.0)) == ("o13",)


def test_overlapping_follows_the_state(fig3: Scenario) -> None:
    region = straight_path((9.5, 6.0), 0.0, fig3.path)
    moved = fig3.initial_state().replace({fig3.index("o13"): Pose(6.0, 1.0, 0.0)})
    assert overlapping(fig3, moved, region) == ("o11",)
    turned = fig3.initial_state().replace({fig3.index("o12"): Pose(3.0, 8.0, math.pi / 4)})
    # o12 turned 45° about (3, 8): its lowest corner is at 8 - 1.77 = 6.23 < 6.75.
    assert overlapping(fig3, turned, region) == ("o11", "o13", "o12")


def test_overlapping_vertical_path(fig3: Scenario) -> None:
    # x in [5.75, 7.25], y in [0.5, 11.5]: o13 (x <= 7.25) and o12 (x <= 4.25) — only o13.
    region = straight_path((6.5, 6.0), math.pi / 2, PathSpec(11.0, 1.5))
    assert overlapping(fig3, fig3.initial_state(), region) == ("o13",)
    # Shifted 0.75 right it only touches o13.
    region = straight_path((8.0, 6.0), math.pi / 2, PathSpec(11.0, 1.5))
    assert overlapping(fig3, fig3.initial_state(), region) == ()


def _start_goal_path(scene: Scenario):  # noqa: ANN202
    s, g = scene.start, scene.goal
    angle = math.atan2(g.y - s.y, g.x - s.x)
    center = ((s.x + g.x) / 2, (s.y + g.y) / 2)
    return straight_path(center, angle, scene.path)


def test_overlapping_teaching_scenes_as_their_docstrings_say() -> None:
    # Fig. 3: "two objects, o13 and o11, on the straight path"; Fig. 4: "o13 lies on the
    # path". The path here runs from the start to the goal pose.
    fig3 = scenarios.fig3_scene()
    want = tuple(n for n in fig3.names if n in {"o11", "o13"})
    assert overlapping(fig3, fig3.initial_state(), _start_goal_path(fig3)) == want
    fig4 = scenarios.fig4_scene()
    assert overlapping(fig4, fig4.initial_state(), _start_goal_path(fig4)) == ("o13",)


# ---------------------------------------------------------------------------- clearing distance

UNIT = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]
BISECTION = 2.0**-30  # clearing_distance bisects [0, cap] 30 times


def _assert_clearing(got: float, first_clear: float, cap: float) -> None:
    """``got`` is the first distance at which the overlap is at most AREA_EPS (bisected)."""
    assert first_clear - 1e-12 <= got <= first_clear + cap * BISECTION + 1e-12


def test_clearing_distance_push_up_out_of_a_band() -> None:
    region = box(-5.0, -5.0, 5.0, 2.0)  # y < 2
    d = clearing_distance(UNIT, math.pi / 2, region, 10.0)
    assert abs(d - 2.0) <= 1e-6
    # Exactly: the overlap (2 - d) * 1 must drop to AREA_EPS.
    _assert_clearing(d, 2.0 - AREA_EPS, 10.0)


def test_clearing_distance_push_right() -> None:
    d = clearing_distance(UNIT, 0.0, box(-5.0, -5.0, 5.0, 2.0), 10.0)
    assert abs(d - 5.0) <= 1e-6
    _assert_clearing(d, 5.0 - AREA_EPS, 10.0)


def test_clearing_distance_diagonal_corner_exit() -> None:
    # Along 45° out of [-1, 1]²: the overlap is the corner square (1 - t/√2)², so the
    # geometric answer √2 is reached up to √AREA_EPS·√2 ≈ 1.4e-3 (the touching tolerance).
    d = clearing_distance(UNIT, math.pi / 4, box(-1.0, -1.0, 1.0, 1.0), 10.0)
    _assert_clearing(d, math.sqrt(2) * (1 - math.sqrt(AREA_EPS)), 10.0)
    assert abs(d - math.sqrt(2)) < 1.5e-3


def test_clearing_distance_already_clear_and_touching() -> None:
    region = box(-1.0, -1.0, 1.0, 1.0)
    assert clearing_distance([(3, 3), (4, 3), (4, 4), (3, 4)], 0.3, region, 10.0) == 0.0
    assert clearing_distance([(1, 0), (2, 0), (2, 1), (1, 1)], 0.3, region, 10.0) == 0.0


def test_clearing_distance_cap_respected() -> None:
    region = box(-5.0, -5.0, 5.0, 2.0)
    assert clearing_distance(UNIT, math.pi / 2, region, 1.5) == 1.5
    assert clearing_distance(UNIT, math.pi / 2, region, 2.0 - 1e-3) == 2.0 - 1e-3
    # Pushing down never leaves within the cap.
    assert clearing_distance(UNIT, -math.pi / 2, region, 3.0) == 3.0


@SETTINGS
@given(st.floats(-math.pi, math.pi), st.floats(0.2, 3.0), st.floats(0.5, 5.0))
def test_clearing_distance_leaves_the_region(angle: float, side: float, cap: float) -> None:
    sq = [(0.0, 0.0), (side, 0.0), (side, side), (0.0, side)]
    region = box(-1.0, -1.0, 1.5, 1.5)
    d = clearing_distance(sq, angle, region, cap)
    assert 0.0 <= d <= cap
    ux, uy = math.cos(angle), math.sin(angle)
    at = Polygon([(x + ux * d, y + uy * d) for x, y in sq])
    if d < cap:
        assert at.intersection(region).area <= AREA_EPS
        back = max(0.0, d - 1e-3)
        before = Polygon([(x + ux * back, y + uy * back) for x, y in sq])
        assert before.intersection(region).area > AREA_EPS or back == 0.0


def test_clearing_distance_first_exit_of_a_non_convex_region() -> None:
    # Two bands y in [0, 2] and [4, 6]; the unit square at y in [0, 1] pushed up leaves the
    # region first at d = 2 (push termination rule 2 stops the push there) and re-enters it
    # at d = 3.
    region = shapely.union_all([box(-5.0, 0.0, 5.0, 2.0), box(-5.0, 4.0, 5.0, 6.0)])
    d = clearing_distance(UNIT, math.pi / 2, region, 10.0)
    assert abs(d - 2.0) <= 1e-5


def test_push_sweep_is_the_hull_of_start_and_cleared_square() -> None:
    region = box(-5.0, -5.0, 5.0, 2.0)
    sweep = push_sweep(UNIT, math.pi / 2, region, 10.0)  # margin 0.1
    d = clearing_distance(UNIT, math.pi / 2, region, 10.0) + 0.1
    assert sweep.area == pytest.approx(1.0 + d, abs=1e-12)
    assert sweep.bounds == pytest.approx((0.0, 0.0, 1.0, 1.0 + d), abs=1e-12)
    assert sweep.area == pytest.approx(3.1, abs=2e-6)
    # The cap bounds the sweep, margin included.
    capped = push_sweep(UNIT, math.pi / 2, region, 1.5)
    assert capped.area == pytest.approx(2.5)
    # Already clear: only the margin.
    clear = push_sweep([(6, 6), (7, 6), (7, 7), (6, 7)], 0.0, region, 10.0, margin=0.5)
    assert clear.area == pytest.approx(1.5)


# ---------------------------------------------------------------------------- swept_region


@SETTINGS
@given(
    st.floats(-10, 10), st.floats(-10, 10), st.floats(0.1, 5), st.floats(-math.pi, math.pi),
    st.floats(0.0, 10.0),
)
def test_swept_region_of_a_translated_square(x: float, y: float, side: float, angle: float,
                                             d: float) -> None:
    sq = [(x, y), (x + side, y), (x + side, y + side), (x, y + side)]
    ux, uy = math.cos(angle), math.sin(angle)
    moved = [(px + ux * d, py + uy * d) for px, py in sq]
    region = swept_region([sq, moved])
    # Square plus the band it sweeps: side² + d · (width of the square across the motion).
    across = side * (abs(math.cos(angle)) + abs(math.sin(angle)))
    assert region.area == pytest.approx(side * side + d * across, rel=1e-9, abs=1e-9)
    assert region.covers(Polygon(sq).buffer(-1e-9)) and region.covers(Polygon(moved).buffer(-1e-9))


def test_swept_region_exact_small_case() -> None:
    region = swept_region([UNIT, [(x + 3.0, y) for x, y in UNIT]])
    assert region.area == pytest.approx(4.0)
    assert region.bounds == (0.0, 0.0, 4.0, 1.0)
    diag = swept_region([UNIT, [(x + 2.0, y + 2.0) for x, y in UNIT]])
    assert diag.area == pytest.approx(1.0 + 2 * math.sqrt(2) * math.sqrt(2))  # 1 + d·√2


def test_shares_area_is_an_overlap_above_area_eps() -> None:
    """The cheap paths (disjoint, inside) give the answer of the intersection's area."""
    from namo_edu.geometry import overlap_area, shares_area
    from namo_edu.polygon import AREA_EPS

    region = shapely.union_all([shapely.box(0, 0, 6, 2), shapely.box(4, 0, 6, 6)])  # an L, not convex
    shapely.prepare(region)
    rng = np.random.default_rng(5)
    seen = set()
    corners = zip(rng.uniform(-2, 8, 500), rng.uniform(-2, 8, 500), rng.uniform(0.2, 2.0, 500), strict=True)
    for x, y, s in corners:
        poly = shapely.box(x, y, x + s, y + s)
        want = overlap_area(region, poly) > AREA_EPS
        assert shares_area(region, poly) == want
        seen.add((want, bool(region.contains(poly))))
    touching = shapely.box(6, 0, 7, 1)  # shares only an edge
    assert region.intersects(touching) and not shares_area(region, touching)
    assert seen == {(False, False), (True, False), (True, True)}  # outside, crossing, inside


def test_swept_body_is_the_union_of_the_bodies_bit_for_bit() -> None:
    """All corners at once give the very geometry of one robot_body per pose (footprints, region ids)."""
    from namo_edu.geometry import robot_bodies, robot_body, swept_body
    from namo_edu.model import Pose, RobotSpec

    rng = np.random.default_rng(0)
    robot = RobotSpec()
    for n in (1, 2, 40, 250):
        poses = [Pose(float(rng.uniform(0, 38)), float(rng.uniform(0, 19)), float(rng.uniform(-7, 7)))
                 for _ in range(n)]
        for scale in (1.0, 0.7):
            bodies = [robot_body(p, robot, scale) for p in poses]
            assert list(shapely.to_wkb(robot_bodies(poses, robot, scale))) == list(shapely.to_wkb(bodies))
            want = shapely.union_all(bodies)
            assert shapely.to_wkb(swept_body(poses, robot, scale)) == shapely.to_wkb(want)
    assert swept_body([], robot).is_empty and len(robot_bodies([], robot)) == 0
