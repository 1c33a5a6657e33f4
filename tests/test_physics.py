"""The push primitive (paper Sec. III, IV-B, V; design §2.1): exact behaviour on a small
hand-built room, determinism, and physical properties over random paper rooms."""

from __future__ import annotations

import itertools
import math

import pytest
import shapely
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from namo_edu import Obstacle, Pose, Push, Scenario, WorldState, scenarios
from namo_edu.geometry import outside_distance, penetration_depth
from namo_edu.physics import PhysicsSettings, World, backoff_distance
from namo_edu.polygon import rectangle

STEP = PhysicsSettings().speed * PhysicsSettings().dt  # pusher travel per step (cm)
TOUCH = 0.01  # resting contacts sit this close inside each other at most (cm)


def square(name: str, x: float, y: float, side: float = 2.0, movable: bool = True) -> Obstacle:
    return Obstacle(name, rectangle(Pose(x, y), side, side), movable)


@pytest.fixture(scope="module")
def room() -> Scenario:
    """a and b side by side, 2 cm apart; c above a; d below right of b; f fixed right of b."""
    return Scenario(
        "test-room", (0.0, 0.0, 20.0, 10.0),
        (square("a", 5, 5), square("b", 9, 5), square("c", 5, 8.5), square("d", 11.5, 2.5),
         square("f", 14, 5, movable=False)),
        Pose(1.5, 1.5, 0.0), Pose(18.5, 1.5, 0.0),
    )


@pytest.fixture(scope="module")
def world(room: Scenario) -> World:
    return World(room)


def pose_of(room: Scenario, state: WorldState, name: str) -> Pose:
    return state.poses[room.index(name)]


def assert_untouched_unchanged(room: Scenario, before: WorldState, after: WorldState,
                               moved: tuple[str, ...], tol: float = 0.0) -> None:
    """Objects not reported as moved keep their pose (exactly, where nothing touched them)."""
    for name, p0, p1 in zip(room.names, before.poses, after.poses, strict=True):
        if name not in moved:
            assert abs(p0.x - p1.x) <= tol and abs(p0.y - p1.y) <= tol, name
            assert abs(p0.theta - p1.theta) <= tol, name


def test_free_push_clears_the_object_and_stops_by_rule_2(room: Scenario, world: World) -> None:
    region = shapely.box(3.5, 3.5, 6.5, 6.5)  # a spans x 4..6: it must go 2.5 cm left
    start = room.initial_state()
    out = world.simulate_push(start, Push("a", math.pi), region)
    assert out.status == "cleared"
    assert out.blocking is None
    assert out.moved == ("a",)
    assert 2.5 <= out.distance <= 2.5 + STEP + 1e-9
    a = pose_of(room, out.state, "a")
    assert a.x + 1.0 <= 3.5 + 1e-9  # its right edge left the region
    assert abs(a.y - 5.0) < 1e-3  # a straight push stays straight
    assert_untouched_unchanged(room, start, out.state, out.moved)


def test_push_into_the_wall_stops_by_rule_1(room: Scenario, world: World) -> None:
    start = room.initial_state()
    out = world.simulate_push(start, Push("a", math.pi))  # 4 cm to the left wall
    assert out.status == "blocked"
    assert out.blocking == "wall"
    assert out.moved == ("a",)
    assert 4.0 - STEP <= out.distance <= 4.0 + 2 * STEP
    a = pose_of(room, out.state, "a")
    assert abs(a.x - 1.0) < TOUCH  # resting against the wall
    assert_untouched_unchanged(room, start, out.state, out.moved)


def test_shoving_a_second_object_reports_it_as_blocking(room: Scenario, world: World) -> None:
    start = room.initial_state()
    out = world.simulate_push(start, Push("a", 0.0))  # a hits b after 2 cm, b hits f after 3
    assert out.status == "blocked"  # rule 1: b touched the fixed object f
    assert out.blocking == "b"
    assert out.moved == ("a", "b")
    assert 5.0 - STEP <= out.distance <= 5.0 + 2 * STEP
    b, f = pose_of(room, out.state, "b"), pose_of(room, out.state, "f")
    assert f == pose_of(room, start, "f")
    assert abs((f.x - 1.0) - (b.x + 1.0)) < TOUCH
    assert_untouched_unchanged(room, start, out.state, out.moved)


def test_a_pusher_that_cannot_be_placed_is_infeasible(room: Scenario, world: World) -> None:
    start = room.initial_state()
    # Pushing b up puts the pusher below it, where d is.
    out = world.simulate_push(start, Push("b", math.pi / 2))
    assert (out.status, out.distance, out.state, out.moved, out.blocking) == (
        "infeasible", 0.0, start, (), None)
    # Pushing c down puts the pusher above it, outside the room.
    assert world.simulate_push(start, Push("c", -math.pi / 2)).status == "infeasible"
    # The fixed object cannot be pushed at all.
    assert world.simulate_push(start, Push("f", 0.0)).status == "infeasible"


def test_the_distance_cap_ends_a_push(room: Scenario, world: World) -> None:
    start = room.initial_state()
    out = world.simulate_push(start, Push("a", math.pi, max_distance=1.0))
    assert out.status == "capped"
    assert out.distance == pytest.approx(1.0)
    assert out.blocking is None
    # The object leads the pusher by up to one step of travel and slides on a little
    # (v²/2μg ≈ 0.1 cm) once it stops.
    assert 1.0 <= 5.0 - pose_of(room, out.state, "a").x <= 1.0 + STEP + 0.15


def test_an_object_resting_on_a_wall_stops_a_push_only_when_pushed_into_it(room: Scenario) -> None:
    world = World(room)
    start = room.initial_state()
    down = world.simulate_push(start, Push("a", -math.pi / 2))  # a slides to the floor
    assert (down.status, down.blocking, down.moved) == ("blocked", "wall", ("a",))
    resting = down.state
    assert pose_of(room, resting, "a").y == pytest.approx(1.0, abs=TOUCH)
    again = world.simulate_push(resting, Push("a", -math.pi / 2))  # into the floor: jammed
    assert (again.status, again.blocking) == ("blocked", "wall")
    assert again.distance <= 2 * STEP
    # Another push is not stopped by a's resting contact with the floor (begin events
    # fire for it on the first step, but it carries no force).
    past = world.simulate_push(resting, Push("b", -math.pi / 2, max_distance=3.0))
    assert past.status == "capped"
    assert "a" not in past.moved  # (the 4 cm pusher clips d on its way down)
    assert past.distance == pytest.approx(3.0)
    # The pusher would stick out of the room below an object on the floor.
    assert world.simulate_push(resting, Push("a", math.pi / 2)).status == "infeasible"


def test_frames_follow_the_push(room: Scenario, world: World) -> None:
    out = world.simulate_push(room.initial_state(), Push("a", 0.0))
    times = [f.t for f in out.frames]
    assert times == sorted(times)
    first, last = out.frames[0], out.frames[-1]
    assert first.pusher is not None and last.pusher is None
    # The pusher starts backed off along φ − π: centre 1 + 0.5 cm (+ gap) behind a's centre.
    assert first.pusher.x == pytest.approx(5.0 - 1.5, abs=2e-3)
    assert first.pusher.y == pytest.approx(5.0)
    assert dict(last.poses)["b"] == pose_of(room, out.state, "b")


def test_same_inputs_same_outcome_whatever_came_before(room: Scenario) -> None:
    start = room.initial_state()
    push = Push("a", 0.0)
    first = World(room).simulate_push(start, push)
    world = World(room)
    states = [start]
    for name, k in itertools.product(("a", "b", "c", "d"), range(0, 24, 5)):
        out = world.simulate_push(states[-1], Push(name, k * math.pi / 12))
        states.append(out.state)
    for s in states[::3]:
        world.simulate_push(s, Push("b", math.pi / 2))
        assert world.simulate_push(start, push) == first


def test_repeated_pushes_from_chained_states_are_bit_identical() -> None:
    scene = scenarios.paper_room(0.43, 1, layout="scatter")
    start = scene.initial_state()
    pushes = [Push(o.name, k * math.pi / 12) for o in scene.obstacles[::4] for k in range(0, 24, 7)]
    reference = World(scene)
    children = [reference.simulate_push(start, p).state for p in pushes[:4]]
    expected = {(i, p): reference.simulate_push(s, p)
                for i, s in enumerate([start, *children]) for p in pushes}
    other = World(scene)
    for (i, p), out in reversed(list(expected.items())):  # another order, another history
        assert other.simulate_push([start, *children][i], p) == out


def test_backoff_distance_is_exact() -> None:
    sq = rectangle(Pose(0, 0), 2.0, 2.0)
    assert backoff_distance(sq, (0.0, 0.0), 0.0, 1.0, 4.0) == pytest.approx(1.5)
    assert backoff_distance(sq, (0.0, 0.0), math.pi / 2, 1.0, 4.0) == pytest.approx(1.5)
    for angle in (0.3, math.pi / 4, 2.0, -2.5):
        d = backoff_distance(sq, (0.0, 0.0), angle, 1.0, 4.0)
        ux, uy = math.cos(angle), math.sin(angle)
        obj = shapely.Polygon(sq)

        def pusher_at(t: float, ux: float = ux, uy: float = uy, a: float = angle) -> shapely.Polygon:
            return shapely.Polygon(rectangle(Pose(-ux * t, -uy * t, a), 1.0, 4.0))

        assert obj.intersection(pusher_at(d - 1e-6)).area > 0
        assert obj.intersection(pusher_at(d + 1e-6)).area == 0


def test_unknown_object_is_an_error(room: Scenario, world: World) -> None:
    with pytest.raises(ValueError, match="no object named 'zz'"):
        world.simulate_push(room.initial_state(), Push("zz", 0.0))


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    clutter=st.sampled_from(scenarios.PAPER_CLUTTER),
    seed=st.integers(0, 50),
    layout=st.sampled_from(["grid", "scatter"]),
    pushes=st.lists(st.tuples(st.integers(0, 19), st.integers(0, 23)), min_size=1, max_size=4),
)
def test_after_any_push_objects_do_not_overlap_and_stay_in_the_room(
    clutter: float, seed: int, layout: str, pushes: list[tuple[int, int]]
) -> None:
    scene = scenarios.paper_room(clutter, seed, layout=layout)  # type: ignore[arg-type]
    world = World(scene)
    state = scene.initial_state()
    for k, d in pushes:
        out = world.simulate_push(state, Push(f"o{k + 1}", d * math.pi / 12))
        # Contacts that merely relax (a hair of overlap pushed out) stay under the
        # tolerance and are not reported as moved.
        assert_untouched_unchanged(scene, state, out.state, out.moved,
                                   world.settings.moved_tolerance)
        polys = scene.polygons(out.state)
        for a, b in itertools.combinations(polys, 2):
            assert penetration_depth(a, b) <= TOUCH
        for p in polys:
            assert outside_distance(p, scene.room) <= TOUCH
        state = out.state
