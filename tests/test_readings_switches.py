"""The reading switches of design §1.1 that the physics, the push search, the paper room and
the command line implement: the contact rule (``chain`` / ``stop``), the push cap (a
distance or none), the layouts (``grid`` / ``scatter`` / ``jittered``) and the start/goal
rule (``free`` / ``room``) — exact behaviour on small hand-built scenes."""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import numpy as np
import pytest
import shapely
from shapely.geometry.base import BaseGeometry

from namo_edu import Obstacle, Pose, Push, PushOutcome, Scenario, WorldState, scenarios
from namo_edu.cli import UsageError, _read_push_file, main
from namo_edu.files import load_scenario, save_scenario, scenario_to_dict
from namo_edu.geometry import penetration_depth
from namo_edu.model import ScenarioError
from namo_edu.physics import PhysicsSettings, PhysicsSettingsError, World
from namo_edu.planners import plan
from namo_edu.polygon import rectangle
from namo_edu.push_search import Budget, PushSearch, SearchSettings, free_travel
from namo_edu.readings import DEFAULT
from namo_edu.scenarios import GAP, PAPER_ROOM, ZONE, paper_room, sample_end_pose
from namo_edu.trace import SearchTrace

STEP = PhysicsSettings().speed * PhysicsSettings().dt  # pusher travel per step (cm)
TOUCH = 0.01  # resting contacts sit this close inside (or apart from) each other at most (cm)
CHAIN, STOP = PhysicsSettings(contact="chain"), PhysicsSettings(contact="stop")


def square(name: str, x: float, y: float, side: float = 2.0) -> Obstacle:
    return Obstacle(name, rectangle(Pose(x, y), side, side))


@pytest.fixture(scope="module")
def pair() -> Scenario:
    """o1 and o2, 2 × 2 cm squares 2 cm apart on the line y = 5; o3 a little above o1."""
    return Scenario("pair", (0.0, 0.0, 20.0, 10.0),
                    (square("o1", 5, 5), square("o2", 9, 5), square("o3", 5, 8.5)),
                    Pose(1.5, 1.5), Pose(18.5, 1.5))


@pytest.fixture(scope="module")
def resting() -> Scenario:
    """o1 (5 × 2 cm) with o2 (2 × 2 cm) resting against its right side, no gap at all.

    The pusher (4 cm across) fits under o1 without touching o2, so o1 can be pushed up
    along o2 as well as into it.
    """
    return Scenario("resting", (0.0, 0.0, 20.0, 10.0),
                    (Obstacle("o1", rectangle(Pose(5, 5), 5, 2)), square("o2", 8.5, 5)),
                    Pose(1.5, 1.5), Pose(18.5, 1.5))


def pose(scene: Scenario, state: WorldState, name: str) -> Pose:
    return state.poses[scene.index(name)]


def moved_by(scene: Scenario, before: WorldState, after: WorldState, name: str) -> float:
    a, b = pose(scene, before, name), pose(scene, after, name)
    return math.hypot(b.x - a.x, b.y - a.y)


# ---------------------------------------------------------------------------- contact rule


def test_stop_ends_the_push_where_o1_first_touches_o2(pair: Scenario) -> None:
    start = pair.initial_state()
    out = World(pair, STOP).simulate_push(start, Push("o1", 0.0))  # o1 meets o2 after 2 cm
    assert (out.status, out.blocking, out.moved) == ("blocked", "o2", ("o1",))
    assert moved_by(pair, start, out.state, "o2") < 0.05
    assert 2.0 - STEP <= out.distance <= 2.0 + STEP
    o1, o2 = pose(pair, out.state, "o1"), pose(pair, out.state, "o2")
    assert abs((o2.x - 1.0) - (o1.x + 1.0)) <= TOUCH  # o1 ends touching o2, not inside it
    assert abs(o1.y - 5.0) < 1e-3 and abs(o1.theta) < 1e-3


def test_chain_pushes_o2_on_in_the_same_scene(pair: Scenario) -> None:
    start = pair.initial_state()
    out = World(pair, CHAIN).simulate_push(start, Push("o1", 0.0))
    assert (out.status, out.blocking, out.moved) == ("capped", "o2", ("o1", "o2"))
    assert moved_by(pair, start, out.state, "o2") > 0.5
    assert out.distance == pytest.approx(10.0)


def test_chain_is_the_default_contact_rule(pair: Scenario) -> None:
    start = pair.initial_state()
    for angle in (0.0, 0.3, math.pi / 2):
        assert (World(pair).simulate_push(start, Push("o1", angle))
                == World(pair, CHAIN).simulate_push(start, Push("o1", angle)))


def test_under_stop_a_push_into_a_wall_still_reports_the_wall(pair: Scenario) -> None:
    start = pair.initial_state()
    out = World(pair, STOP).simulate_push(start, Push("o1", math.pi))  # 4 cm to the left wall
    assert (out.status, out.blocking, out.moved) == ("blocked", "wall", ("o1",))
    assert 4.0 - STEP <= out.distance <= 4.0 + 2 * STEP
    assert abs(pose(pair, out.state, "o1").x - 1.0) < TOUCH


@pytest.mark.parametrize("degrees", [0, 10, -10, 20, 30])
def test_under_stop_settled_contacts_interpenetrate_at_most_touch(pair: Scenario, degrees: int) -> None:
    out = World(pair, STOP).simulate_push(pair.initial_state(), Push("o1", math.radians(degrees)))
    assert (out.status, out.blocking) == ("blocked", "o2")
    polys = pair.polygons(out.state)
    assert penetration_depth(polys[0], polys[1]) <= TOUCH
    assert shapely.Polygon(polys[0]).distance(shapely.Polygon(polys[1])) <= TOUCH  # in contact
    assert "o2" not in out.moved


def test_under_stop_a_push_into_an_object_it_rests_against_is_blocked_at_once(resting: Scenario) -> None:
    start = resting.initial_state()
    for degrees in (0, 45, -45):  # every direction with a component into o2
        out = World(resting, STOP).simulate_push(start, Push("o1", math.radians(degrees)))
        assert (out.status, out.blocking, out.moved) == ("blocked", "o2", ()), degrees
        assert out.distance <= STEP + 1e-9
        for name in ("o1", "o2"):
            assert moved_by(resting, start, out.state, name) < 1e-6, (degrees, name)


def test_under_stop_a_push_along_an_object_it_rests_against_goes_on(resting: Scenario) -> None:
    start = resting.initial_state()
    out = World(resting, STOP).simulate_push(start, Push("o1", math.pi / 2))  # up, along o2
    assert out.status == "blocked" and out.moved == ("o1",)
    assert 4.0 - STEP <= out.distance <= 4.0 + 2 * STEP  # to the ceiling, 4 cm above o1
    assert abs(pose(resting, out.state, "o1").y - 9.0) < TOUCH
    assert moved_by(resting, start, out.state, "o2") < 1e-9


def test_under_chain_a_push_into_an_object_it_rests_against_moves_it(resting: Scenario) -> None:
    start = resting.initial_state()
    out = World(resting, CHAIN).simulate_push(start, Push("o1", 0.0))
    assert out.moved == ("o1", "o2") and moved_by(resting, start, out.state, "o2") > 5.0


def test_a_stop_push_depends_on_its_inputs_only(pair: Scenario) -> None:
    world = World(pair, STOP)
    start = pair.initial_state()
    first = world.simulate_push(start, Push("o1", 0.2))
    world.simulate_push(start, Push("o3", -math.pi / 2))  # o3 pushed down onto o1
    world.simulate_push(first.state, Push("o2", 0.0))
    assert world.simulate_push(start, Push("o1", 0.2)) == first
    assert World(pair, STOP).simulate_push(start, Push("o1", 0.2)) == first


def test_under_stop_a_push_ends_at_the_first_of_two_objects(pair: Scenario) -> None:
    out = World(pair, STOP).simulate_push(pair.initial_state(), Push("o1", math.pi / 2))
    assert (out.status, out.blocking, out.moved) == ("blocked", "o3", ("o1",))  # 1.5 cm up
    assert 1.5 - STEP <= out.distance <= 1.5 + STEP


@pytest.mark.parametrize(("kwargs", "field"), [
    ({"contact": "glue"}, "contact"),
    ({"max_distance": 0.0}, "max_distance"),
    ({"max_distance": -1.0}, "max_distance"),
    ({"max_distance": math.nan}, "max_distance"),
])
def test_impossible_physics_settings_name_the_field(kwargs: dict[str, object], field: str) -> None:
    with pytest.raises(PhysicsSettingsError) as info:
        PhysicsSettings(**kwargs)  # type: ignore[arg-type]
    assert info.value.field == field


# ---------------------------------------------------------------------------- push cap


@pytest.fixture(scope="module")
def open_room() -> Scenario:
    """One 2 × 2 cm square in a 30 × 10 cm room, 24 cm from the right wall."""
    return Scenario("open", (0.0, 0.0, 30.0, 10.0), (square("o1", 5, 5),), Pose(1.5, 1.5), Pose(28.5, 1.5))


def test_with_no_cap_a_push_runs_past_10_cm_to_the_wall(open_room: Scenario) -> None:
    start = open_room.initial_state()
    out = World(open_room, PhysicsSettings(max_distance=None)).simulate_push(start, Push("o1", 0.0))
    assert (out.status, out.blocking) == ("blocked", "wall")  # rule (1)
    assert out.distance > 10.0
    assert 24.0 - STEP <= out.distance <= 24.0 + 2 * STEP
    assert abs(pose(open_room, out.state, "o1").x - 29.0) < TOUCH
    capped = World(open_room).simulate_push(start, Push("o1", 0.0))  # the default 10 cm cap
    assert capped.status == "capped" and capped.distance == pytest.approx(10.0)


def test_an_infinite_push_cap_is_no_cap_whatever_the_settings(open_room: Scenario) -> None:
    start = open_room.initial_state()
    out = World(open_room).simulate_push(start, Push("o1", 0.0, math.inf))
    uncapped = World(open_room, PhysicsSettings(max_distance=None)).simulate_push(start, Push("o1", 0.0))
    assert out == dataclasses.replace(uncapped, push=Push("o1", 0.0, math.inf))
    assert out.status == "blocked" and out.distance > 10.0


def test_with_no_cap_and_a_region_rule_2_stops_the_push(open_room: Scenario) -> None:
    region = shapely.box(3.0, 3.0, 20.0, 7.0)  # o1 (x 4 … 6) must go 16 cm right to leave it
    out = World(open_room, PhysicsSettings(max_distance=None)).simulate_push(
        open_room.initial_state(), Push("o1", 0.0), region)
    assert (out.status, out.blocking) == ("cleared", None)
    assert 16.0 <= out.distance <= 16.0 + STEP
    assert pose(open_room, out.state, "o1").x - 1.0 >= 20.0 - 1e-9


def test_with_no_cap_every_push_ends_within_the_safety_limit() -> None:
    scene = paper_room(0.37, 0, layout="grid")
    world = World(scene, PhysicsSettings(max_distance=None))
    x0, y0, x1, y1 = scene.room
    diagonal, pusher = math.hypot(x1 - x0, y1 - y0), 0.5 * math.hypot(1.0, 4.0)
    assert world.safety_limit == pytest.approx(diagonal + pusher + 1.0)
    for name in ("o1", "o6", "o11"):
        for k in range(0, 24, 4):
            out = world.simulate_push(scene.initial_state(), Push(name, k * math.pi / 12))
            assert out.status in ("blocked", "infeasible"), (name, k)  # rule (1), never the limit
            assert out.distance <= world.safety_limit


def _recording_search(scene: Scenario, cap: float | None) -> tuple[PushSearch, list[Push]]:
    pushes: list[Push] = []
    world = World(scene)

    def simulate_fn(state: WorldState, push: Push, region: BaseGeometry | None) -> PushOutcome:
        pushes.append(push)
        return world.simulate_push(state, push, region)

    settings = SearchSettings(push_distance=cap)
    return PushSearch(scene, simulate_fn, settings, SearchTrace(), Budget(60.0, 10_000)), pushes


def test_the_search_asks_for_uncapped_pushes_when_push_distance_is_none() -> None:
    scene = scenarios.fig3_scene()
    for cap, asked in ((10.0, 10.0), (None, math.inf)):
        search, pushes = _recording_search(scene, cap)
        res = search.clear_footprint(scene.initial_state(), shapely.box(0.5, 3.25, 18.5, 4.75), 1, 0)
        assert res.success and pushes
        assert {p.max_distance for p in pushes} == {asked}


def test_the_search_reaches_to_the_wall_without_a_cap() -> None:
    scene = scenarios.fig3_scene()  # o13 spans x 4.75 … 7.25, y 2.75 … 5.25 in a 19 × 8 cm room
    start = scene.initial_state()
    with_cap, without = _recording_search(scene, 10.0)[0], _recording_search(scene, None)[0]
    assert with_cap.reach(start, "o13", 0.0) == 10.0
    assert without.reach(start, "o13", 0.0) == pytest.approx(11.75)
    assert without.reach(start, "o13", math.pi / 2) == pytest.approx(2.75)
    assert without.reach(start, "o13", math.pi) == pytest.approx(4.75)
    diagonal = free_travel(scene.obstacle("o13").vertices, math.pi / 4, scene.room)
    assert diagonal == pytest.approx(2.75 * math.sqrt(2))


def test_fig4_level_2_plan_under_stop_and_no_cap() -> None:
    """The Level-2 plan of Fig. 4 survives both readings: o14 aside, then o13 up."""
    result = plan(scenarios.fig4_scene(), "straight", 0, push_distance=None,
                  physics=PhysicsSettings(contact="stop", max_distance=None))
    assert result.success
    assert [(p.object, round(math.degrees(p.angle)), p.level) for p in result.pushes] == [
        ("o14", 0, 2), ("o13", 90, 2)]


def test_fig3_plan_under_stop_pushes_o13_where_it_touches_nothing() -> None:
    """Under chain o13 is pushed at 60° (it touches o14 on the way and goes on); under stop
    that push ends at o14, and the first push that clears o13 is the one at 75°."""
    chain = plan(scenarios.fig3_scene(), "straight", 0)
    stop = plan(scenarios.fig3_scene(), "straight", 0, physics=STOP)
    assert [(p.object, round(math.degrees(p.angle))) for p in chain.pushes] == [("o13", 60), ("o11", 240)]
    assert [(p.object, round(math.degrees(p.angle))) for p in stop.pushes] == [("o13", 75), ("o11", 240)]


# ---------------------------------------------------------------------------- layouts


def test_grid_and_scatter_rooms_are_those_of_before_the_readings() -> None:
    grid = paper_room(0.37, 3, layout="grid")
    assert [tuple(round(v, 9) for v in grid.obstacles[k].centroid) for k in (0, 9, 19)] == [
        (2.156372542, 3.8), (7.228531117, 19.0), (16.742222709, 34.2)]
    assert grid.start.as_list() == pytest.approx([1.9978628209105764, 15.195716419134397,
                                                  -1.1182746027338788])
    assert grid.goal.as_list() == pytest.approx([17.00082095049726, 7.622974704850174,
                                                 -2.0213863915298598])
    scatter = paper_room(0.49, 2, layout="scatter")
    assert [tuple(round(v, 9) for v in scatter.obstacles[k].centroid) for k in (0, 9, 19)] == [
        (2.758266816, 7.67823467), (7.83429122, 13.868223826), (16.652484577, 33.404459145)]
    assert scatter.start.as_list() == pytest.approx([1.4495911696534773, 35.548333519592695,
                                                     1.5466253989045275])
    assert paper_room(0.37, 3, jitter=None, layout="grid") == grid
    assert paper_room(0.37, 3, jitter=(0.5, 0.0), layout="grid") == grid


def _cell_offsets(scene: Scenario) -> np.ndarray:
    x0, y0, x1, y1 = PAPER_ROOM
    cw, ch = (x1 - x0) / 4, (y1 - y0) / 5
    out = []
    for k, o in enumerate(scene.obstacles):
        i, j = k % 4, k // 4
        cx, cy = o.centroid
        out.append((cx - (x0 + (i + 0.5) * cw), cy - (y0 + (j + 0.5) * ch)))
    return np.array(out)


def test_jittered_amplitude_zero_is_the_aligned_grid() -> None:
    scene = paper_room(0.37, 5, layout="jittered", jitter=0.0)
    assert np.abs(_cell_offsets(scene)).max() < 1e-12
    assert scene.name == "paper_room-jittered-c37-s5"


@pytest.mark.parametrize("amplitude", [0.5, 1.0])
def test_jittered_squares_stay_in_their_cells_offset_in_x_and_y(amplitude: float) -> None:
    scene = paper_room(0.37, 1, layout="jittered", jitter=amplitude)
    side = scenarios.square_side(0.37)
    slack_x, slack_y = 19.0 / 8 - side / 2 - GAP, 38.0 / 10 - side / 2 - GAP
    off = _cell_offsets(scene)
    assert (np.abs(off[:, 0]) <= amplitude * slack_x + 1e-12).all()
    assert (np.abs(off[:, 1]) <= amplitude * slack_y + 1e-12).all()
    assert np.abs(off[:, 0]).max() > 0.5 * amplitude * slack_x  # really offset, in x …
    assert np.abs(off[:, 1]).max() > 0.5 * amplitude * slack_y  # … and in y (grid: y = 0)
    assert np.abs(_cell_offsets(paper_room(0.37, 1, layout="grid"))[:, 1]).max() < 1e-9
    polys = [shapely.Polygon(o.vertices) for o in scene.obstacles]
    assert all(a.distance(b) >= 2 * GAP - 1e-9 for k, a in enumerate(polys) for b in polys[k + 1:])


def test_a_jitter_number_means_the_same_amplitude_in_x_and_y() -> None:
    one = paper_room(0.37, 2, jitter=0.3, layout="grid")
    assert one == paper_room(0.37, 2, jitter=(0.3, 0.3), layout="grid")
    assert paper_room(0.37, 2, layout="jittered") == paper_room(0.37, 2, layout="jittered", jitter=0.5)
    jittered = paper_room(0.37, 2, layout="jittered", jitter=(0.5, 0.0))
    assert jittered.obstacles == paper_room(0.37, 2, layout="grid").obstacles  # the tuple form stays accepted


@pytest.mark.parametrize(("kwargs", "field"), [
    ({"layout": "hex"}, "layout"),
    ({"layout": "jittered", "jitter": 1.5}, "jitter"),
    ({"layout": "jittered", "jitter": -0.1}, "jitter"),
    ({"layout": "jittered", "jitter": "0.5"}, "jitter"),
    ({"layout": "jittered", "jitter": (0.5, 0.5, 0.5)}, "jitter"),
    ({"start_goal": "wall"}, "start_goal"),
])
def test_bad_reading_values_of_the_room_name_the_field(kwargs: dict[str, object], field: str) -> None:
    with pytest.raises(ScenarioError) as info:
        paper_room(0.37, 0, **kwargs)  # type: ignore[arg-type]
    assert info.value.field == field
    assert str(info.value).startswith(f"paper_room: {field}: ")


# ---------------------------------------------------------------------------- start / goal


def _body(q: Pose, scene: Scenario) -> shapely.Polygon:
    return shapely.Polygon(rectangle(q, scene.robot.length, scene.robot.width))


def _in_zone(q: Pose, zone: str) -> bool:
    return 0.0 <= q.x <= ZONE if zone == "start" else 19.0 - ZONE <= q.x <= 19.0


def test_free_start_goal_is_the_rule_of_before_the_readings() -> None:
    assert paper_room(0.37, 3, start_goal="free", layout="grid") == paper_room(0.37, 3, layout="grid")


def test_sample_end_pose_free_overlaps_nothing_and_lies_in_its_zone() -> None:
    scene = paper_room(0.18, 0, layout="grid")  # free poses exist at 18 % (design §1)
    state = scene.initial_state()
    objects = [shapely.Polygon(v) for v in scene.polygons(state)]
    room = shapely.box(*scene.room)
    rng = np.random.default_rng(7)
    for zone in ("start", "goal"):
        draws = [sample_end_pose(scene, state, rng, zone, "free") for _ in range(5)]
        for q in draws:
            body = _body(q, scene)
            assert _in_zone(q, zone), q
            assert room.buffer(1e-9).contains(body), q
            assert all(body.intersection(o).area <= 1e-9 for o in objects), q
        assert draws[0] != draws[1]  # two draws from one rng differ


def test_sample_end_pose_keeps_clear_of_the_objects_where_the_state_puts_them() -> None:
    """o1 covers the middle of the start zone; a state with o1 moved away frees it."""
    scene = Scenario("zone", (0.0, 0.0, 19.0, 16.0), (square("o1", 1.5, 8.0, 3.0),), Pose(1.5, 1.0),
                     Pose(17.5, 1.0))
    where_o1_was = shapely.Polygon(scene.obstacles[0].vertices)
    away = WorldState((Pose(10.0, 8.0, 0.0),))
    rng = np.random.default_rng(0)
    at_start = [sample_end_pose(scene, scene.initial_state(), rng, "start") for _ in range(20)]
    moved = [sample_end_pose(scene, away, rng, "start") for _ in range(20)]
    assert not any(_body(q, scene).intersection(where_o1_was).area > 1e-9 for q in at_start)
    assert any(_body(q, scene).intersection(where_o1_was).area > 1e-9 for q in moved)


def test_sample_end_pose_room_only_fits_the_body_in_the_room() -> None:
    scene = paper_room(0.56, 0, layout="grid")
    state = scene.initial_state()
    objects = shapely.union_all([shapely.Polygon(v) for v in scene.polygons(state)])
    room = shapely.box(*scene.room)
    rng = np.random.default_rng(1)
    draws = {zone: [sample_end_pose(scene, state, rng, zone, "room") for _ in range(30)]
             for zone in ("start", "goal")}
    for zone, qs in draws.items():
        assert all(_in_zone(q, zone) and room.buffer(1e-9).contains(_body(q, scene)) for q in qs)
    every = [q for qs in draws.values() for q in qs]
    overlapping = [q for q in every if _body(q, scene).intersection(objects).area > 1e-9]
    assert len(overlapping) >= 10  # "room" does not keep clear of the objects
    assert len({q.x for q in every}) == 60  # all different


def test_a_room_start_goal_room_has_the_same_objects() -> None:
    free, room = paper_room(0.49, 1, layout="grid"), paper_room(0.49, 1, start_goal="room", layout="grid")
    assert room.obstacles == free.obstacles and room.name == free.name
    assert (room.start, room.goal) != (free.start, free.goal)
    assert _in_zone(room.start, "start") and _in_zone(room.goal, "goal")


@pytest.mark.parametrize(("zone", "rule", "field"), [
    ("middle", "free", "zone"), ("start", "anywhere", "start_goal")])
def test_sample_end_pose_rejects_an_unknown_zone_or_rule(zone: str, rule: str, field: str) -> None:
    scene = scenarios.fig3_scene()
    with pytest.raises(ScenarioError) as info:
        sample_end_pose(scene, scene.initial_state(), np.random.default_rng(0), zone, rule)  # type: ignore[arg-type]
    assert info.value.field == field


# ---------------------------------------------------------------------------- command line

PUSH_KEYS = {"format", "scenario", "object", "angle", "status", "distance", "blocking", "moved",
             "final_obstacles"}


@pytest.fixture()
def pair_file(pair: Scenario, tmp_path: Path) -> Path:
    path = tmp_path / "pair.json"
    save_scenario(pair, path)
    return path


@pytest.mark.parametrize(("options", "reading", "status", "blocking"), [
    ([], {"contact": "chain", "push_cap": 10.0}, "done", "o2"),
    (["--contact", "stop"], {"contact": "stop", "push_cap": 10.0}, "stopped", "o2"),
    (["--push-cap", "none"], {"contact": "chain", "push_cap": None}, "stopped", "o2"),
    (["--push-cap", "3"], {"contact": "chain", "push_cap": 3.0}, "done", "o2"),
    (["--distance", "1.5"], {"contact": "chain", "push_cap": 1.5}, "done", None),
])
def test_cli_push_records_the_reading_it_used(pair_file: Path, tmp_path: Path, options: list[str],
                                              reading: dict[str, object], status: str,
                                              blocking: str | None) -> None:
    out = tmp_path / "push.json"
    assert main(["push", str(pair_file), "--object", "o1", "--angle", "0", *options, "-o", str(out)]) == 0
    doc = json.loads(out.read_text())
    assert set(doc) == PUSH_KEYS | {"reading"}  # the old keys, and the new one
    assert doc["reading"] == reading
    assert (doc["status"], doc["blocking"]) == (status, blocking)
    replay = _read_push_file(str(out), load_scenario(pair_file))
    assert replay == ("o1", 0.0, reading["push_cap"], reading["contact"])


def test_cli_push_without_a_cap_runs_to_the_wall(pair_file: Path, tmp_path: Path) -> None:
    out = tmp_path / "push.json"
    main(["push", str(pair_file), "--object", "o1", "--angle", "3.141592653589793", "--push-cap", "none",
          "-o", str(out)])
    doc = json.loads(out.read_text())
    assert (doc["status"], doc["blocking"]) == ("stopped", "wall")  # 4 cm to the left wall
    assert 4.0 - STEP <= doc["distance"] <= 4.0 + 2 * STEP


def test_a_push_file_of_before_the_readings_replays_as_chain(pair: Scenario, tmp_path: Path) -> None:
    path = tmp_path / "old.json"
    path.write_text(json.dumps({"format": "namo-edu/push@1", "scenario": "pair", "object": "o1", "angle": 0.0,
                                "status": "done", "distance": 2.5, "blocking": None, "moved": ["o1"],
                                "final_obstacles": []}))
    assert _read_push_file(str(path), pair) == ("o1", 0.0, 2.5, "chain")
    doc = json.loads(path.read_text())
    path.write_text(json.dumps({**doc, "reading": {"contact": "glue", "push_cap": None}}))
    with pytest.raises(UsageError) as info:
        _read_push_file(str(path), pair)
    assert info.value.field == "reading.contact"


@pytest.mark.parametrize(("argv", "option"), [
    (["push", "{scene}", "--object", "o1", "--angle", "0", "--push-cap", "far"], "--push-cap"),
    (["push", "{scene}", "--object", "o1", "--angle", "0", "--push-cap", "0"], "--push-cap"),
    (["push", "{scene}", "--object", "o1", "--angle", "0", "--push-cap", "3", "--distance", "3"],
     "--push-cap"),
    (["push", "{scene}", "--object", "o1", "--angle", "0", "--contact", "glue"], "--contact"),
    (["scenario", "--layout", "hex"], "--layout"),
    (["scenario", "--layout", "jittered", "--jitter", "1.5"], "--jitter"),
    (["scenario", "--jitter", "0.1,0.2,0.3"], "--jitter"),
    (["scenario", "--jitter", "lots"], "--jitter"),
    (["scenario", "--start-goal", "wall"], "--start-goal"),
])
def test_cli_bad_reading_values_are_one_line_naming_the_option(
    argv: list[str], option: str, pair_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    args = [a.replace("{scene}", str(pair_file)) for a in argv] + ["-o", str(tmp_path / "out.json")]
    try:
        code = main(args)
    except SystemExit as exc:  # argparse's own errors (choices) exit from the parser
        code = exc.code  # type: ignore[assignment]
    assert code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and option in err and "Traceback" not in err
    assert not (tmp_path / "out.json").exists()


def test_cli_scenario_jittered_room_writes_a_plain_scenario_file(tmp_path: Path) -> None:
    out = tmp_path / "room.json"
    assert main(["scenario", "--clutter", "37", "--seed", "2", "--layout", "jittered", "--jitter", "0.8",
                 "--start-goal", "room", "-o", str(out)]) == 0
    doc = json.loads(out.read_text())
    assert doc["format"] == "namo-edu/scenario@1"
    assert set(doc) <= {"format", "units", "name", "room", "obstacles", "robot", "path", "pusher", "start",
                        "goal"}
    expected = paper_room(0.37, 2, layout="jittered", jitter=0.8, start_goal="room")
    assert scenario_to_dict(load_scenario(out)) == scenario_to_dict(expected)


def test_cli_scenario_defaults_are_the_default_reading_s_rooms(tmp_path: Path) -> None:
    out = tmp_path / "room.json"
    assert main(["scenario", "--clutter", "37", "--seed", "3", "-o", str(out)]) == 0
    want = paper_room(0.37, 3, layout=DEFAULT.layout, start_goal=DEFAULT.start_goal)  # type: ignore[arg-type]
    assert scenario_to_dict(load_scenario(out)) == scenario_to_dict(want)
    assert want == paper_room(0.37, 3)
