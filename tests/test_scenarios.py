"""Tests of namo_edu.scenarios: the paper's experiment room and the teaching scenes.

What ``paper_room`` promises (its docstring, the module constants and design §1): 20
squares o1..o20 of side √(c·A/20) in the 19 × 38 room, none overlapping, every square at
least ``GAP`` from the others and from the walls, start and goal in the first and last
``ZONE`` cm of x with the robot body inside the room, a start/goal body that touches no
object whenever such a pose exists in the zone (otherwise one whose centre is free), and
the same scenario for the same arguments.
"""

from __future__ import annotations

import functools
import itertools
import math

import numpy as np
import pytest
import shapely
from shapely.geometry import Polygon, box

from namo_edu import scenarios
from namo_edu.files import load_scenario, save_scenario, scenario_from_dict, scenario_to_dict
from namo_edu.geometry import CollisionChecker, robot_body
from namo_edu.model import Pose, Scenario, ScenarioError
from namo_edu.planners import PlanResult, plan, plan_to_dict
from namo_edu.polygon import polygons_overlap
from namo_edu.scenarios import GAP, PAPER_CLUTTER, PAPER_ROOM, ZONE, paper_room
from namo_edu.trace import SearchTrace, TraceNode
from namo_edu.validate import validate_plan

ROOM_AREA = 19.0 * 38.0  # 722 cm²
ROBOT_DIAGONAL = math.hypot(4.5, 2.25)  # 5.031 cm: the circle the upright body turns in


@functools.cache
def room(clutter: float, seed: int, layout: str = "grid", rotation: float = 0.0) -> Scenario:
    return paper_room(clutter, seed, layout=layout, rotation=rotation)  # type: ignore[arg-type]


SEEDS = range(5)
CASES = [
    (c, layout, seed, rot)
    for c in PAPER_CLUTTER
    for layout, rot in (("grid", 0.0), ("grid", 0.3), ("scatter", 0.0), ("scatter", 0.3))
    for seed in SEEDS
    if not (layout == "scatter" and rot and seed > 1)  # turned scatter: two seeds suffice
]


def case_id(case: tuple[float, str, int, float]) -> str:
    c, layout, seed, rot = case
    return f"{layout}-c{round(c * 100)}-s{seed}-r{rot:g}"


# ---------------------------------------------------------------------------- the objects


@pytest.mark.parametrize("case", CASES, ids=case_id)
def test_paper_room_objects(case: tuple[float, str, int, float]) -> None:
    c, layout, seed, rot = case
    scene = room(c, seed, layout, rot)
    assert scene.room == PAPER_ROOM == (0.0, 0.0, 19.0, 38.0)
    assert scene.names == tuple(f"o{k}" for k in range(1, 21))
    assert all(o.movable for o in scene.obstacles)
    # Squares of side √(c·A/20): o1's edge, and every edge of every square.
    side = math.sqrt(c * ROOM_AREA / 20)
    v = scene.obstacles[0].vertices
    assert math.dist(v[0], v[1]) == pytest.approx(side, abs=1e-9)
    assert scenarios.square_side(c) == pytest.approx(side, abs=1e-12)
    for o in scene.obstacles:
        assert len(o.vertices) == 4
        edges = [math.dist(o.vertices[i], o.vertices[(i + 1) % 4]) for i in range(4)]
        assert edges == pytest.approx([side] * 4, abs=1e-9)
        assert math.dist(o.vertices[0], o.vertices[2]) == pytest.approx(side * math.sqrt(2))
        if rot == 0.0:  # axis-aligned
            xs = sorted({round(x, 9) for x, _ in o.vertices})
            assert len(xs) == 2
    # Clutter (object area / room area) on target.
    assert scene.clutter == pytest.approx(c, rel=0.005)
    assert scene.clutter == pytest.approx(c, rel=1e-9)
    # Inside the room, no overlaps, and the promised gap between objects and to the walls.
    x0, y0, x1, y1 = scene.room
    polys = [Polygon(o.vertices) for o in scene.obstacles]
    for o in scene.obstacles:
        for x, y in o.vertices:
            assert x0 <= x <= x1 and y0 <= y <= y1
            assert min(x - x0, x1 - x, y - y0, y1 - y) >= GAP - 1e-9, (o.name, x, y)
    for (i, a), (j, b) in itertools.combinations(enumerate(scene.obstacles), 2):
        assert not polygons_overlap(a.vertices, b.vertices), (a.name, b.name)
        assert polys[i].distance(polys[j]) >= GAP - 1e-9, (a.name, b.name)
    # A paper room is a valid scenario file.
    assert scenario_from_dict(scenario_to_dict(scene), "x.json") == scene


def test_gap_constant() -> None:
    assert GAP == 0.02 and ZONE == 2.0


def test_the_smallest_gaps_reach_gap_in_scatter() -> None:
    # The gap is a real lower bound, not an accident of the grid: scattered squares are
    # packed up to it (within 1 mm) somewhere in these rooms.
    smallest = min(
        Polygon(a.vertices).distance(Polygon(b.vertices))
        for seed in SEEDS
        for a, b in itertools.combinations(room(0.56, seed, "scatter").obstacles, 2)
    )
    assert GAP - 1e-9 <= smallest < GAP + 0.1


# ---------------------------------------------------------------------------- start and goal


def _body_free(scene: Scenario, pose, length: float, width: float) -> bool:  # noqa: ANN001
    checker = CollisionChecker(scene, scene.initial_state())
    return not bool(checker.collides(np.array([[pose.x, pose.y, pose.theta]]), length, width)[0])


@pytest.mark.parametrize("case", CASES, ids=case_id)
def test_paper_room_start_and_goal(case: tuple[float, str, int, float]) -> None:
    c, layout, seed, rot = case
    scene = room(c, seed, layout, rot)
    x0, _, x1, _ = scene.room
    assert x0 <= scene.start.x <= x0 + ZONE
    assert x1 - ZONE <= scene.goal.x <= x1
    room_box = box(*scene.room).buffer(1e-9, join_style="mitre")
    for pose in (scene.start, scene.goal):
        assert -math.pi <= pose.theta <= math.pi
        assert room_box.covers(robot_body(pose, scene.robot))
        # At worst the centre is free (design §1).
        assert _body_free(scene, pose, 0.0, 0.0)


def free_pose_in_zone(scene: Scenario, zone: tuple[float, float], n: int, seed: int):  # noqa: ANN201
    """A pose with x in ``zone`` whose full-size body is in the room and touches no object,
    found by sampling, or None.

    Only nearly upright poses can fit: the body's x half-extent ½(4.5|cos θ| + 2.25|sin θ|)
    must be at most 2 cm (the zone is at a wall), so |cos θ| ≤ 0.38, θ ∈ [1.17, 1.97] up to
    the body's symmetry θ → θ + π. x is drawn where the body fits.
    """
    rng = np.random.default_rng(seed)
    r = scene.robot
    x0, y0, x1, y1 = scene.room
    th = rng.uniform(1.17, 1.97, n)
    c, s = np.abs(np.cos(th)), np.abs(np.sin(th))
    ex = 0.5 * (r.length * c + r.width * s)
    ey = 0.5 * (r.length * s + r.width * c)
    lo, hi = np.maximum(zone[0], x0 + ex), np.minimum(zone[1], x1 - ex)
    ok = lo <= hi
    x = rng.uniform(np.where(ok, lo, 0.0), np.where(ok, hi, 0.0))
    y = rng.uniform(y0 + ey, y1 - ey)
    q = np.column_stack([x, y, th])[ok]
    hit = CollisionChecker(scene, scene.initial_state()).collides(q, r.length, r.width)
    free = q[~hit]
    return None if free.size == 0 else tuple(float(v) for v in free[0])




def _zone_params():  # noqa: ANN202
    out = []
    for case in CASES:
        if case[1] == "scatter" and case[3]:
            continue  # the brief's matrix: both layouts upright, and the turned grid
        for end in ("start", "goal"):
            out.append(pytest.param(case, end, id=f"{case_id(case)}-{end}"))
    return out


@pytest.mark.parametrize(("case", "end"), _zone_params())
def test_end_pose_is_free_when_a_free_pose_exists(case, end: str) -> None:  # noqa: ANN001
    c, layout, seed, rot = case
    scene = room(c, seed, layout, rot)
    pose = scene.start if end == "start" else scene.goal
    if _body_free(scene, pose, scene.robot.length, scene.robot.width):
        return
    zone = (0.0, ZONE) if end == "start" else (19.0 - ZONE, 19.0)
    n = 20_000 if layout == "scatter" else 5_000
    witness = free_pose_in_zone(scene, zone, n, seed=seed)
    assert witness is None, f"{end} {pose} touches an object, but {witness} is free"


def test_a_free_start_is_found_where_free_poses_are_rare() -> None:
    """paper_room(0.49, seed=2, layout="scatter"): free start poses exist (the witness is
    one, checked here against shapely too), and the scene's start is one of them."""
    scene = room(0.49, 2, "scatter")
    witness = free_pose_in_zone(scene, (0.0, ZONE), 20_000, seed=0)
    assert witness is not None
    body = robot_body(Pose(*witness), scene.robot)
    assert 0.0 <= witness[0] <= ZONE and box(*scene.room).covers(body)
    assert all(body.intersection(Polygon(o.vertices)).area == 0 for o in scene.obstacles)
    assert _body_free(scene, scene.start, scene.robot.length, scene.robot.width)


def test_free_start_pose_at_18_percent() -> None:
    # At 18 % the bands between rows (5.05 cm) take the upright body: every seed's start
    # and goal bodies touch nothing.
    for seed in range(10):
        scene = room(0.18, seed)
        for pose in (scene.start, scene.goal):
            assert _body_free(scene, pose, scene.robot.length, scene.robot.width)


# ---------------------------------------------------------------------------- determinism


@pytest.mark.parametrize("layout", ["grid", "scatter"])
def test_same_arguments_same_scenario(layout: str) -> None:
    for c in (0.18, 0.43):
        a = paper_room(c, 3, layout=layout)  # type: ignore[arg-type]
        b = paper_room(c, 3, layout=layout)  # type: ignore[arg-type]
        assert a == b
        assert scenario_to_dict(a) == scenario_to_dict(b)
    turned = dict(layout=layout, rotation=0.3, jitter=(0.5, 0.5))
    assert paper_room(0.37, 1, **turned) == paper_room(0.37, 1, **turned)  # type: ignore[arg-type]


@pytest.mark.parametrize("layout", ["grid", "scatter"])
def test_different_seeds_different_scenarios(layout: str) -> None:
    scenes = [paper_room(0.37, seed, layout=layout) for seed in range(5)]  # type: ignore[arg-type]
    for a, b in itertools.combinations(scenes, 2):
        assert a.obstacles != b.obstacles
        assert (a.start, a.goal) != (b.start, b.goal)
        assert a.name != b.name


def test_no_jitter_no_rotation_same_squares_for_every_seed() -> None:
    a = paper_room(0.37, 0, jitter=(0.0, 0.0), layout="grid")
    b = paper_room(0.37, 1, jitter=(0.0, 0.0), layout="grid")
    assert a.obstacles == b.obstacles  # nothing random left in the squares ...
    assert (a.start, a.goal) != (b.start, b.goal)  # ... but start and goal still are


def test_names() -> None:
    assert paper_room(0.37, 4, layout="grid").name == "paper_room-grid-c37-s4"
    assert paper_room(0.43, 2, layout="scatter").name == "paper_room-scatter-c43-s2"
    assert paper_room(0.43, 2, name="mine", layout="grid").name == "mine"


# ---------------------------------------------------------------------------- grid layout


def _centre(o) -> tuple[float, float]:  # noqa: ANN001
    return o.centroid


@pytest.mark.parametrize("c", PAPER_CLUTTER)
@pytest.mark.parametrize("rot", [0.0, 0.3])
def test_grid_rows_sit_on_their_cell_centres(c: float, rot: float) -> None:
    for seed in SEEDS:
        scene = room(c, seed, "grid", rot)
        side = scenarios.square_side(c)
        for k, o in enumerate(scene.obstacles):
            j, i = divmod(k, 4)  # o1..o4 the bottom row, left to right
            cx, cy = _centre(o)
            assert cy == pytest.approx(7.6 * j + 3.8, abs=1e-9), o.name
            # x stays in its cell (jitter 1: anywhere the cell's slack allows).
            xs = [x for x, _ in o.vertices]
            assert 4.75 * i + GAP - 1e-9 <= min(xs) and max(xs) <= 4.75 * (i + 1) - GAP + 1e-9
            if rot == 0.0:
                assert abs(cx - (4.75 * i + 2.375)) <= 2.375 - side / 2 - GAP + 1e-9


def _free_bands(scene: Scenario) -> list[float]:
    """Heights of the y-intervals that no object reaches (anywhere across the room)."""
    spans = sorted(
        (min(y for _, y in o.vertices), max(y for _, y in o.vertices)) for o in scene.obstacles
    )
    bands, top = [], scene.room[1]
    for lo, hi in spans:
        if lo > top:
            bands.append(lo - top)
        top = max(top, hi)
    bands.append(scene.room[3] - top)
    return bands


@pytest.mark.parametrize("c", PAPER_CLUTTER)
def test_grid_bands_between_rows(c: float) -> None:
    side = scenarios.square_side(c)
    for seed in SEEDS:
        bands = _free_bands(room(c, seed))
        # Four bands between the five rows, each 7.6 - side high; two half bands at the walls.
        assert len(bands) == 6
        assert bands[1:5] == pytest.approx([7.6 - side] * 4, abs=1e-9)
        assert [bands[0], bands[5]] == pytest.approx([3.8 - side / 2] * 2, abs=1e-9)


def test_grid_band_lets_the_body_turn_only_at_18_percent() -> None:
    # Design §1: 5.05 cm at 18 %, just enough for the 5.03 cm diagonal; too little from 37 %.
    assert 7.6 - scenarios.square_side(0.18) >= ROBOT_DIAGONAL
    assert 7.6 - scenarios.square_side(0.18) == pytest.approx(5.05, abs=0.005)
    assert 7.6 - scenarios.square_side(0.37) < ROBOT_DIAGONAL
    for c in PAPER_CLUTTER:
        assert (min(_free_bands(room(c, 0))[1:5]) >= ROBOT_DIAGONAL) == (c == 0.18)
    # And the body really turns there: a full turn in the middle of the first band is free.
    scene = room(0.18, 0)
    turn = np.array([[x, 7.6, th] for x in (2.6, 9.5, 16.4) for th in np.linspace(0, math.pi, 181)])
    checker = CollisionChecker(scene, scene.initial_state())
    assert not checker.collides(turn, 4.5, 2.25).any()
    # At 37 % the upright body does not fit in a band at all (4.5 > 3.95).
    assert 7.6 - scenarios.square_side(0.37) < 4.5


@pytest.mark.parametrize("c", PAPER_CLUTTER)
def test_grid_always_leaves_a_straight_corridor(c: float) -> None:
    # Design §1: "in any grid layout a 1.5 cm straight corridor still finds a free band at
    # every clutter level" — with default jitter, also with turned squares.
    for seed in SEEDS:
        for rot in (0.0, 0.3):
            assert max(_free_bands(room(c, seed, "grid", rot))) >= 1.5


# ---------------------------------------------------------------------------- scatter layout

CORRIDOR = (0.75, 18.25)  # the 17.5 cm straight path, centred in x
CORRIDOR_WIDTH = 1.5


def widest_horizontal_band(scene: Scenario, xa: float = CORRIDOR[0], xb: float = CORRIDOR[1]) -> float:
    """Exact height of the widest horizontal band across x in [xa, xb] free of objects: the
    gaps between the y-ranges of the objects' parts inside that strip."""
    strip = box(xa, scene.room[1], xb, scene.room[3])
    spans = []
    for o in scene.obstacles:
        part = Polygon(o.vertices).intersection(strip)
        if part.area > 1e-12:
            spans.append((part.bounds[1], part.bounds[3]))
    spans.sort()
    best, top = 0.0, scene.room[1]
    for lo, hi in spans:
        best = max(best, lo - top)
        top = max(top, hi)
    return max(best, scene.room[3] - top)


def band_free_by_scan(scene: Scenario, height: float, step: float = 0.01) -> bool:
    """The same question by scanning bands of ``height`` in y steps (shapely, vectorised)."""
    objects = np.array([Polygon(o.vertices) for o in scene.obstacles])
    ys = np.arange(scene.room[1], scene.room[3] - height + 1e-12, step)
    bands = shapely.box(CORRIDOR[0], ys, CORRIDOR[1], ys + height)
    shapely.prepare(bands)
    # Interiors meet: they intersect and do not merely touch.
    hit = shapely.intersects(bands[:, None], objects) & ~shapely.touches(bands[:, None], objects)
    return bool((~hit.any(axis=1)).any())


@pytest.mark.parametrize("c", [0.18, 0.43, 0.56])
def test_band_computation_agrees_with_a_scan(c: float) -> None:
    for layout in ("grid", "scatter"):
        for seed in range(3):
            scene = room(c, seed, layout)
            widest = widest_horizontal_band(scene)
            # A scan in 0.01 steps finds a band 0.011 lower than the exact widest one, and
            # none 0.001 higher (touching an object is free).
            assert band_free_by_scan(scene, max(widest - 0.011, 0.01))
            assert not band_free_by_scan(scene, widest + 0.001)


def _blocked_seeds(c: float, layout: str, seeds: range = range(10)) -> int:
    return sum(widest_horizontal_band(room(c, seed, layout)) < CORRIDOR_WIDTH for seed in seeds)


def test_scatter_blocks_more_than_grid() -> None:
    # What the scatter layout does (design §1 expects the corridor blocked from ~37 %): the grid
    # never blocks the horizontal corridor, the scatter does for most seeds from 37 % on.
    # Seeds 0-9 today: 2, 7, 6, 6, 9 of 10 blocked at 18, 37, 43, 49, 56 %.
    counts = {c: _blocked_seeds(c, "scatter") for c in (0.18, 0.43, 0.56)}
    assert all(_blocked_seeds(c, "grid") == 0 for c in (0.18, 0.43, 0.56))
    assert counts[0.18] <= 3
    assert counts[0.43] >= 6 and counts[0.56] >= 8, counts


def test_scatter_really_moves_the_squares() -> None:
    # Scattered squares leave their grid cells and rows: centres off the row lines.
    scene = room(0.43, 0, "scatter")
    off_row = [o for o in scene.obstacles if abs((_centre(o)[1] - 3.8) / 7.6 % 1) > 0.02]
    assert len(off_row) >= 15


# ---------------------------------------------------------------------------- bad input


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        (dict(clutter=0.0), "clutter"),
        (dict(clutter=0.7), "clutter"),
        (dict(clutter=-0.1), "clutter"),
        (dict(clutter=math.nan), "clutter"),
        (dict(clutter=0.37, layout="hex"), "layout"),
        (dict(clutter=0.37, jitter=(1.5, 0.0)), "jitter"),
        (dict(clutter=0.37, jitter=(-0.1, 0.0)), "jitter"),
        (dict(clutter=0.37, jitter=(0.0, 2.0)), "jitter"),
        (dict(clutter=0.37, jitter=(math.nan, 0.0)), "jitter"),
        (dict(clutter=0.37, rotation=-0.1), "rotation"),
        (dict(clutter=0.37, rotation=4.0), "rotation"),
        (dict(clutter=0.37, rotation=math.nan), "rotation"),
    ],
)
def test_bad_input_names_the_field(kwargs: dict, field: str) -> None:
    with pytest.raises(ScenarioError) as info:
        paper_room(**kwargs)
    assert isinstance(info.value, ValueError)
    assert info.value.field == field
    assert str(info.value).startswith(f"paper_room: {field}: ")
    assert "\n" not in str(info.value)


def test_edge_values_are_accepted() -> None:
    assert len(paper_room(0.6, 0, layout="grid").obstacles) == 20  # the documented maximum
    assert len(paper_room(0.37, 0, jitter=(0.0, 1.0), rotation=math.pi, layout="grid").obstacles) == 20


# ---------------------------------------------------------------------------- teaching scenes


@pytest.mark.parametrize("name", sorted(scenarios.TEACHING_SCENES))
def test_teaching_scene_round_trip_and_validity(name: str, tmp_path) -> None:  # noqa: ANN001
    scene = scenarios.TEACHING_SCENES[name]()
    assert scene.name == name
    path = tmp_path / f"{scene.name}.json"
    save_scenario(scene, path)
    assert load_scenario(path) == scene
    assert scenario_from_dict(scenario_to_dict(scene)) == scene
    x0, y0, x1, y1 = scene.room
    for o in scene.obstacles:
        assert all(x0 <= x <= x1 and y0 <= y <= y1 for x, y in o.vertices)
    for a, b in itertools.combinations(scene.obstacles, 2):
        assert not polygons_overlap(a.vertices, b.vertices)
        assert Polygon(a.vertices).intersection(Polygon(b.vertices)).area == 0
    for pose in (scene.start, scene.goal):
        assert _body_free(scene, pose, 0.0, 0.0)
    assert scenarios.TEACHING_SCENES[scene.name]() == scene


def test_paper_room_file_round_trip(tmp_path) -> None:  # noqa: ANN001
    for layout in ("grid", "scatter"):
        scene = room(0.49, 1, layout)
        save_scenario(scene, tmp_path / "room.json")
        assert load_scenario(tmp_path / "room.json") == scene


# ---------------------------------------------------------------------------- the Level-3 scene

#: level3_scene's plan, whatever the seed: (object, angle in degrees, level) of each push.
LEVEL3_CHAIN = [("o23", 90, 3), ("o22", 180, 3), ("o21", 90, 3)]


@functools.cache
def level3_plan(seed: int, max_level: int = 3) -> PlanResult:
    return plan(scenarios.level3_scene(), "straight", seed, max_level=max_level)


def _chain(result: PlanResult) -> list[tuple[str, int, int]]:
    return [(p.object, round(math.degrees(p.angle)), p.level) for p in result.pushes]


def _branch(trace: SearchTrace, node: TraceNode) -> list[TraceNode]:
    """The tree path from the sub-goal's root down to ``node``, root excluded."""
    path = [node]
    while path[-1].parent is not None:
        path.append(trace.nodes[path[-1].parent])
    return path[-2::-1]


def test_level3_scene_objects_and_free_ends() -> None:
    scene = scenarios.level3_scene()
    assert scene.room == (0.0, 0.0, 19.0, 8.0)
    assert [(o.name, o.movable) for o in scene.obstacles] == [
        ("o21", True), ("o22", True), ("o23", True),
        ("shelf1", False), ("shelf2", False), ("shelf3", False),
    ]
    up = math.pi / 2
    assert (scene.start, scene.goal) == (Pose(1.5, 2.25, up), Pose(17.5, 2.25, up))
    for pose in (scene.start, scene.goal):  # the full-size bodies, not only their centres
        assert _body_free(scene, pose, scene.robot.length, scene.robot.width)
    # o21 under o22 under the lid shelf3, 0.1 cm apart: o21 can rise 0.2 cm at most.
    bounds = {o.name: Polygon(o.vertices).bounds for o in scene.obstacles}
    assert bounds["o22"][1] - bounds["o21"][3] == pytest.approx(0.1)
    assert bounds["shelf3"][1] - bounds["o22"][3] == pytest.approx(0.1)
    # o22 is as tall as the pusher is wide: pushed sideways, the pusher clears o21 and shelf3.
    assert bounds["o22"][3] - bounds["o22"][1] == pytest.approx(scene.pusher.width)


def test_level3_scene_plans_the_chain_o23_then_o22_then_o21() -> None:
    result = level3_plan(0)
    assert result.success and result.reason == "footprint cleared"
    assert _chain(result) == LEVEL3_CHAIN
    assert result.stats["idbfs_depth"] == 3
    assert validate_plan(result.scenario, plan_to_dict(result)).ok
    # The branch of the search tree that found it: blocked by o22 (Level 1), blocked by o23
    # (Level 2), then o23 moved and the chain unwound, o22 then o21 retried at Level 3.
    trace = result.trace
    solved = trace.nodes[-1]
    branch = [(n.level, n.object, round(math.degrees(n.angle or 0.0)), n.goal, n.result, n.blocking)
              for n in _branch(trace, solved)]
    assert branch == [
        (1, "o21", 90, "o21", "failed", "o22"),
        (2, "o22", 180, "o21", "failed", "o23"),
        (3, "o23", 90, "o22", "subgoal", None),
        (3, "o22", 180, "o21", "subgoal", None),
        (3, "o21", 90, "o21", "solved", None),
    ]
    # Each Level-3 push clears its region (termination rule 2), in the order of the chain.
    assert [n.status for n in _branch(trace, solved)[2:]] == ["cleared"] * 3
    assert [round(p.distance, 2) for p in result.pushes] == [0.5, 2.67, 1.83]


def test_level3_scene_has_no_plan_within_level_2() -> None:
    result = level3_plan(0, max_level=2)
    assert not result.success and result.pushes == ()
    assert result.reason == "no plan up to IDBFS depth 2 with 20 samples per depth"
    nodes = [n for n in result.trace.nodes if n.object is not None]
    assert max(n.level for n in nodes) == 2
    # Level 2 did find why: o22's only push with room for the pusher is blocked by o23.
    level2 = {(n.object, round(math.degrees(n.angle or 0.0)), n.status, n.blocking)
              for n in nodes if n.level == 2 and n.status != "infeasible"}
    assert level2 == {("o22", 180, "blocked", "o23")}


@pytest.mark.parametrize("seed", range(5))
def test_level3_scene_needs_level_3_on_every_seed(seed: int) -> None:
    assert not level3_plan(seed, max_level=2).success
    result = level3_plan(seed)
    assert result.success and _chain(result) == LEVEL3_CHAIN
    # Every footprint sample the search could push on runs through o21 alone.
    sampled = [e.data["objects"] for e in result.trace.events if e.kind == "placement"]
    assert ["o21"] in sampled
    assert all(objs == ["o21"] or any(o.startswith("shelf") for o in objs) for objs in sampled)


def test_the_search_tree_explorer_replays_the_level3_chain() -> None:
    from namo_edu.widgets import SearchTreeExplorer

    trace = level3_plan(0).trace
    explorer = SearchTreeExplorer(trace)
    o23 = next(n for n in trace.nodes if n.object == "o23" and n.result == "subgoal")
    event = next(k for k, e in enumerate(trace.events) if e.kind == "push" and e.data["node"] == o23.id)
    explorer.goto(explorer.step_of(event))
    assert explorer.node == o23
    assert " · Level 3 · " in explorer.header.value
    assert ("o21 at 90° blocked by o22 → o22 at 180° blocked by o23 → first move: o23 at 90° "
            "→ retry o22") in explorer.narration_text(explorer.cursor)
    assert explorer.render(explorer.cursor).startswith(b"\x89PNG")
