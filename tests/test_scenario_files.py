"""Scenario files (design §4.1): round trips, every kind of malformed file, and the CLI.

The contract: ``load_scenario`` either returns a :class:`Scenario` or raises
:class:`ScenarioError` (a ``ValueError``) whose message is one line,
``"FILE: FIELD: PROBLEM"`` (``"FILE: PROBLEM"`` for whole-file problems); ``namo-edu show``
turns that into exit code 2 and that one line on stderr, never a traceback (design §4.3).
"""

from __future__ import annotations

import copy
import importlib.util
import json
import math
import os
import re
import subprocess
import sys
from collections.abc import Callable, Iterator
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from namo_edu import scenarios
from namo_edu.files import SCENARIO_FORMAT, load_scenario, save_scenario, scenario_from_dict, scenario_to_dict
from namo_edu.model import Obstacle, PathSpec, Pose, PusherSpec, RobotSpec, Scenario, ScenarioError

# ---------------------------------------------------------------------------- the contract

TOP_KEYS = {
    "format", "units", "name", "room", "obstacles", "robot", "path", "pusher", "start", "goal",
}
OBSTACLE_KEYS = {"name", "vertices", "movable"}
SPEC_KEYS = {"robot": {"length", "width"}, "path": {"length", "width"},
             "pusher": {"depth", "width"}}


def square(x0: float, y0: float, side: float) -> list[list[float]]:
    """Counter-clockwise corners of an axis-aligned square with lower-left corner (x0, y0)."""
    return [[x0, y0], [x0 + side, y0], [x0 + side, y0 + side], [x0, y0 + side]]


#: A small valid document; every malformed case below is one change to it.
BASE_DOC: dict[str, Any] = {
    "format": SCENARIO_FORMAT,
    "units": "cm",
    "name": "base",
    "room": [0.0, 0.0, 20.0, 10.0],
    "obstacles": [
        {"name": "o1", "vertices": square(2.0, 2.0, 2.0), "movable": True},
        {"name": "o2", "vertices": square(10.0, 2.0, 2.0), "movable": False},
    ],
    "robot": {"length": 4.5, "width": 2.25},
    "path": {"length": 17.5, "width": 1.5},
    "pusher": {"depth": 1.0, "width": 4.0},
    "start": [1.0, 5.0, 0.0],
    "goal": [19.0, 5.0, math.pi],
}


def base_doc() -> dict[str, Any]:
    return copy.deepcopy(BASE_DOC)


def write_doc(path: Path, doc: Any) -> Path:
    path.write_text(json.dumps(doc, indent=1), encoding="utf-8")
    return path


def assert_contract_keys(doc: dict[str, Any]) -> None:
    assert set(doc) == TOP_KEYS
    assert doc["format"] == SCENARIO_FORMAT
    assert doc["units"] == "cm"
    assert len(doc["room"]) == 4
    assert len(doc["start"]) == 3
    assert len(doc["goal"]) == 3
    for key, keys in SPEC_KEYS.items():
        assert set(doc[key]) == keys
    for o in doc["obstacles"]:
        assert set(o) == OBSTACLE_KEYS
        assert isinstance(o["movable"], bool)
        assert all(len(v) == 2 for v in o["vertices"])


# ---------------------------------------------------------------------------- 1. round trips

ROUND_TRIP_SCENES: list[Any] = [
    pytest.param(scenarios.fig3_scene, id="fig3"),
    pytest.param(scenarios.fig4_scene, id="fig4"),
    pytest.param(scenarios.level3_scene, id="level3"),
    *(
        pytest.param(lambda c=c, s=s: scenarios.paper_room(c, s, layout="grid"), id=f"paper_room-c{c}-s{s}")
        for c, s in [(0.18, 0), (0.37, 3), (0.56, 7)]
    ),
    pytest.param(
        lambda: scenarios.paper_room(0.43, 2, layout="scatter", rotation=0.6),
        id="paper_room-scatter-rotated",
    ),
]


@pytest.mark.parametrize("make", ROUND_TRIP_SCENES)
def test_save_then_load_gives_an_equal_scenario(
    make: Callable[[], Scenario], tmp_path: Path
) -> None:
    scene = make()
    path = tmp_path / "scene.json"
    save_scenario(scene, path)
    assert load_scenario(path) == scene
    assert load_scenario(str(path)) == scene
    doc = json.loads(path.read_text(encoding="utf-8"))
    assert_contract_keys(doc)
    assert doc == scenario_to_dict(scene)
    assert [o["name"] for o in doc["obstacles"]] == list(scene.names)


def test_the_base_document_is_valid(tmp_path: Path) -> None:
    scene = load_scenario(write_doc(tmp_path / "base.json", base_doc()))
    assert scene.name == "base"
    assert scene.room == (0.0, 0.0, 20.0, 10.0)
    assert scene.names == ("o1", "o2")
    assert [o.movable for o in scene.obstacles] == [True, False]
    assert scene.start == Pose(1.0, 5.0, 0.0)
    assert scene.goal == Pose(19.0, 5.0, math.pi)
    assert scene.robot == RobotSpec(4.5, 2.25)
    assert scene.path == PathSpec(17.5, 1.5)
    assert scene.pusher == PusherSpec(1.0, 4.0)


def test_optional_keys_take_their_defaults(tmp_path: Path) -> None:
    doc = base_doc()
    for key in ("units", "name", "robot", "path", "pusher"):
        del doc[key]
    del doc["obstacles"][0]["movable"]
    scene = load_scenario(write_doc(tmp_path / "minimal.json", doc))
    assert scene.name == "minimal"  # the file's stem
    assert scene.obstacles[0].movable is True
    assert (scene.robot, scene.path, scene.pusher) == (RobotSpec(), PathSpec(), PusherSpec())


# ---------------------------------------------------------------------------- 2. malformed files

Mutation = Callable[[dict[str, Any]], Any]

DIRECTORY = object()  # the path is a directory
MISSING = object()  # the path does not exist


@dataclass(frozen=True)
class RawText:
    """File content written verbatim (str as UTF-8, bytes as they are)."""

    content: str | bytes


def at(doc: Any, path: tuple[Any, ...]) -> tuple[Any, Any]:
    """The container holding ``path`` in ``doc`` and the last key."""
    for key in path[:-1]:
        doc = doc[key]
    return doc, path[-1]


def set_(path: tuple[Any, ...], value: Any) -> Mutation:
    def mutate(doc: dict[str, Any]) -> Any:
        parent, key = at(doc, path)
        parent[key] = value
        return doc

    return mutate


def delete(path: tuple[Any, ...]) -> Mutation:
    def mutate(doc: dict[str, Any]) -> Any:
        parent, key = at(doc, path)
        del parent[key]
        return doc

    return mutate


def token(path: tuple[Any, ...], literal: str) -> Mutation:
    """Write ``literal`` (e.g. ``NaN``, ``1e400``) verbatim as the JSON value at ``path``."""

    def mutate(doc: dict[str, Any]) -> Any:
        parent, key = at(doc, path)
        parent[key] = "@@TOKEN@@"
        return RawText(json.dumps(doc, indent=1).replace('"@@TOKEN@@"', literal))

    return mutate


def raw(content: str | bytes) -> Mutation:
    return lambda doc: RawText(content)


def const(value: Any) -> Mutation:
    return lambda doc: value


V = ("obstacles", 0, "vertices")  # the first obstacle's vertices
PENTAGRAM = [
    [5.0 + 2.0 * math.cos(math.radians(90 + 144 * k)),
     5.0 + 2.0 * math.sin(math.radians(90 + 144 * k))]
    for k in range(5)
]


@dataclass(frozen=True)
class Case:
    id: str
    mutate: Mutation
    field: str  # expected ``err.field``; "" for problems of the whole file
    problem: str  # regular expression (case-insensitive) that ``err.problem`` must match


CASES: list[Case] = [
    # the file itself
    Case("empty-file", raw(""), "", "empty"),
    Case("whitespace-only", raw(" \n\t \r\n "), "", "empty"),
    Case("not-json", raw('{"format": "namo-edu/scenario@1", "room": [0, 0, 20, 10]'), "",
         "not valid JSON"),
    Case("json-syntax-error", raw("{'format': 1}"), "", "not valid JSON"),
    Case("trailing-garbage", lambda d: RawText(json.dumps(d) + " }"), "", "not valid JSON"),
    Case("top-level-list", const([BASE_DOC]), "", "must be a JSON object, got a list"),
    Case("top-level-null", raw("null"), "", "must be a JSON object, got null"),
    Case("top-level-string", raw('"namo-edu/scenario@1"'), "", "JSON object, got a string"),
    Case("non-utf8", raw(b'{"name": "caf\xe9"}'), "", "UTF-8"),
    Case("directory", const(DIRECTORY), "", "directory"),
    Case("missing-file", const(MISSING), "", "no such file"),
    # format and units
    Case("wrong-format", set_(("format",), "namo-edu/scenario@2"), "format",
         "must be 'namo-edu/scenario@1'"),
    Case("format-plan", set_(("format",), "namo-edu/plan@1"), "format", "scenario@1"),
    Case("format-number", set_(("format",), 1), "format", "scenario@1"),
    Case("missing-format", delete(("format",)), "format", "missing"),
    Case("units-mm", set_(("units",), "mm"), "units", "'cm'"),
    # required keys and unknown keys
    Case("missing-room", delete(("room",)), "room", "missing"),
    Case("missing-obstacles", delete(("obstacles",)), "obstacles", "missing"),
    Case("missing-start", delete(("start",)), "start", "missing"),
    Case("missing-goal", delete(("goal",)), "goal", "missing"),
    Case("unknown-top-level-key", set_(("colour",), "red"), "colour", "unknown key"),
    Case("unknown-key-in-obstacle", set_(("obstacles", 0, "colour"), "red"),
         "obstacles[0].colour", "unknown key"),
    Case("unknown-key-in-robot", set_(("robot", "height"), 1.0), "robot.height", "unknown key"),
    Case("missing-key-in-pusher", delete(("pusher", "width")), "pusher.width", "missing"),
    Case("missing-obstacle-vertices", delete(("obstacles", 1, "vertices")),
         "obstacles[1].vertices", "missing"),
    Case("robot-not-object", set_(("robot",), [4.5, 2.25]), "robot", "JSON object, got a list"),
    # the room
    Case("room-3-numbers", set_(("room",), [0.0, 0.0, 20.0]), "room", "4 numbers, got 3"),
    Case("room-xmin-ge-xmax", set_(("room",), [20.0, 0.0, 20.0, 10.0]), "room", "xmin < xmax"),
    Case("room-ymin-gt-ymax", set_(("room",), [0.0, 10.0, 20.0, 0.0]), "room", "ymin < ymax"),
    Case("room-string", set_(("room",), "0 0 20 10"), "room", "must be a list"),
    Case("boolean-for-number", set_(("room", 2), True), "room[2]", "number, got a boolean"),
    Case("string-for-number", set_(("room", 3), "10"), "room[3]", "number, got a string"),
    # numbers that are not finite
    Case("nan-in-vertex", token((*V, 1, 0), "NaN"), "obstacles[0].vertices[1][0]", "nan"),
    Case("infinity-in-start", token(("start", 0), "Infinity"), "start[0]", "inf"),
    Case("minus-infinity-in-room", token(("room", 0), "-Infinity"), "room[0]", "inf"),
    Case("1e400-in-goal", token(("goal", 1), "1e400"), "goal[1]", "finite"),
    Case("null-for-number", set_(("start", 2), None), "start[2]", "number, got null"),
    # obstacle lists and polygons
    Case("obstacles-not-list", set_(("obstacles",), {"o1": {}}), "obstacles", "must be a list"),
    Case("obstacle-not-object", set_(("obstacles", 1), "o2"), "obstacles[1]", "JSON object"),
    Case("vertices-not-list", set_(V, "2,2 4,2 4,4"), "obstacles[0].vertices", "must be a list"),
    Case("vertex-3-numbers", set_((*V, 1), [4.0, 2.0, 0.0]), "obstacles[0].vertices[1]",
         "2 numbers, got 3"),
    Case("vertex-coordinate-string", set_((*V, 0, 1), "2"), "obstacles[0].vertices[0][1]",
         "must be a number"),
    Case("polygon-2-vertices", set_(V, [[2.0, 2.0], [4.0, 4.0]]), "obstacles[0].vertices",
         "at least 3 vertices, got 2"),
    Case("polygon-no-vertices", set_(V, []), "obstacles[0].vertices", "at least 3"),
    Case("non-convex-dart", set_(V, [[2, 2], [6, 3], [2, 4], [3, 3]]), "obstacles[0].vertices",
         "not convex"),
    Case("bow-tie", set_(V, [[2, 2], [4, 4], [4, 2], [2, 4]]), "obstacles[0].vertices",
         "not convex|self-intersecting"),
    Case("pentagram", set_(V, PENTAGRAM), "obstacles[0].vertices", "self-intersecting"),
    Case("collinear-vertex", set_(V, [[2, 2], [3, 2], [4, 2], [4, 4], [2, 4]]),
         "obstacles[0].vertices", "collinear|degenerate"),
    Case("all-collinear", set_(V, [[2, 2], [3, 3], [4, 4]]), "obstacles[0].vertices",
         "collinear|degenerate"),
    Case("repeated-vertex", set_(V, [[2, 2], [4, 2], [4, 2], [4, 4], [2, 4]]),
         "obstacles[0].vertices", "coincide"),
    Case("vertex-outside-room", set_(V, [[2, 8], [4, 8], [4, 11], [2, 11]]),
         "obstacles[0].vertices[2]", "outside the room"),
    Case("overlapping-obstacles", set_(("obstacles", 1, "vertices"), square(3.0, 3.0, 2.0)),
         "obstacles[1]", "'o2' overlaps 'o1'"),
    Case("obstacle-inside-another", set_(("obstacles", 1, "vertices"), square(2.5, 2.5, 1.0)),
         "obstacles[1]", "overlaps"),
    Case("duplicate-obstacle-name", set_(("obstacles", 1, "name"), "o1"), "obstacles[1].name",
         "duplicate name 'o1'"),
    Case("empty-obstacle-name", set_(("obstacles", 0, "name"), ""), "obstacles[0].name",
         "empty"),
    Case("blank-obstacle-name", set_(("obstacles", 0, "name"), "   "), "obstacles[0].name",
         "empty"),
    Case("obstacle-name-number", set_(("obstacles", 0, "name"), 1), "obstacles[0].name",
         "must be a string"),
    Case("empty-scenario-name", set_(("name",), ""), "name", "empty"),
    Case("movable-not-boolean", set_(("obstacles", 0, "movable"), "yes"),
         "obstacles[0].movable", "true or false"),
    Case("movable-is-1", set_(("obstacles", 0, "movable"), 1), "obstacles[0].movable",
         "true or false"),
    # start, goal and the bodies
    Case("start-outside-room", set_(("start",), [-1.0, 5.0, 0.0]), "start", "outside the room"),
    Case("goal-outside-room", set_(("goal",), [19.0, 10.5, 0.0]), "goal", "outside the room"),
    Case("goal-2-numbers", set_(("goal",), [19.0, 5.0]), "goal", "3 numbers, got 2"),
    Case("start-string", set_(("start",), "1 5 0"), "start", "must be a list"),
    Case("robot-length-negative", set_(("robot", "length"), -4.5), "robot.length", "positive"),
    Case("robot-width-zero", set_(("robot", "width"), 0), "robot.width", "positive"),
    Case("path-width-negative", set_(("path", "width"), -1.5), "path.width", "positive"),
    Case("pusher-depth-string", set_(("pusher", "depth"), "1"), "pusher.depth",
         "must be a number"),
]


def case_params() -> list[Any]:
    return [
        pytest.param(case, id=case.id) for case in CASES
    ]


def materialize(case: Case, directory: Path) -> Path:
    """Write ``case``'s file into ``directory`` and return its path."""
    content = case.mutate(base_doc())
    path = directory / f"{case.id}.json"
    if content is MISSING:
        return path
    if content is DIRECTORY:
        path.mkdir()
        return path
    if isinstance(content, RawText):
        data = content.content
        path.write_bytes(data if isinstance(data, bytes) else data.encode("utf-8"))
        return path
    return write_doc(path, content)


def assert_one_line_error(err: ScenarioError, path: Path, case: Case) -> None:
    assert isinstance(err, ValueError)
    assert err.field == case.field
    assert err.source == str(path)
    msg = str(err)
    prefix = f"{path}: {case.field}: " if case.field else f"{path}: "
    assert msg == prefix + err.problem
    assert "\n" not in msg and "\r" not in msg
    assert re.search(case.problem, err.problem, re.IGNORECASE), err.problem


def test_the_table_covers_enough_distinct_kinds() -> None:
    ids = [c.id for c in CASES]
    assert len(set(ids)) == len(ids) >= 24


@pytest.mark.parametrize("case", case_params())
def test_malformed_file_is_a_one_line_scenario_error(case: Case, tmp_path: Path) -> None:
    path = materialize(case, tmp_path)
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    assert_one_line_error(info.value, path, case)


# ---------------------------------------------------------------------------- edge cases


def test_integer_too_large_for_a_float_is_a_scenario_error(tmp_path: Path) -> None:
    case = Case("huge-int", token(("start", 0), "1" + "0" * 400), "start[0]", "finite|large")
    path = materialize(case, tmp_path)
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    assert_one_line_error(info.value, path, case)


def test_integer_literal_over_4300_digits_is_a_scenario_error(tmp_path: Path) -> None:
    path = materialize(Case("long-int", token(("goal", 0), "9" * 5000), "", ""), tmp_path)
    try:
        load_scenario(path)
    except ScenarioError as err:
        assert str(err).startswith(f"{path}: ")
        assert "\n" not in str(err)
    else:  # pragma: no cover - loading must fail
        pytest.fail("a 5000-digit coordinate loaded")


@pytest.mark.parametrize(
    "where", [(), ("obstacles", 0), ("robot",)], ids=["top", "obstacle", "robot"]
)
def test_unknown_key_with_a_newline_still_gives_one_line(
    where: tuple[Any, ...], tmp_path: Path
) -> None:
    doc = base_doc()
    target: Any = doc
    for key in where:
        target = target[key]
    target["bad\nkey"] = 1
    path = write_doc(tmp_path / "newline-key.json", doc)
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    assert "unknown key" in info.value.problem
    assert "\n" not in str(info.value)


@pytest.mark.skipif(os.name != "posix", reason="file modes are POSIX")
def test_saved_file_mode_follows_the_umask(tmp_path: Path) -> None:
    umask = os.umask(0o022)
    os.umask(umask)
    path = tmp_path / "scene.json"
    save_scenario(scenarios.fig3_scene(), path)
    assert path.stat().st_mode & 0o777 == 0o666 & ~umask


# ---------------------------------------------------------------------------- 3. touching


def load_with_obstacles(tmp_path: Path, *polys: list[list[float]], **top: Any) -> Scenario:
    doc = base_doc()
    doc["obstacles"] = [{"name": f"t{k}", "vertices": p} for k, p in enumerate(polys)]
    doc.update(top)
    return load_scenario(write_doc(tmp_path / "touching.json", doc))


def test_squares_sharing_an_edge_load(tmp_path: Path) -> None:
    scene = load_with_obstacles(tmp_path, square(2.0, 2.0, 2.0), square(4.0, 2.0, 2.0),
                                square(4.0, 4.0, 2.0))
    assert scene.names == ("t0", "t1", "t2")


def test_squares_touching_at_a_corner_or_part_of_an_edge_load(tmp_path: Path) -> None:
    scene = load_with_obstacles(tmp_path, square(2.0, 2.0, 2.0), square(4.0, 4.0, 2.0),
                                [[4.0, 3.0], [5.0, 2.5], [5.0, 3.5]])
    assert len(scene.obstacles) == 3


def test_squares_touching_the_walls_load(tmp_path: Path) -> None:
    scene = load_with_obstacles(tmp_path, square(0.0, 0.0, 2.0), square(18.0, 8.0, 2.0),
                                square(9.0, 0.0, 1.0))
    assert scene.obstacles[0].vertices[0] == (0.0, 0.0)
    assert scene.obstacles[1].vertices[2] == (20.0, 10.0)


def test_start_and_goal_on_the_walls_load(tmp_path: Path) -> None:
    scene = load_with_obstacles(tmp_path, square(2.0, 2.0, 2.0),
                                start=[0.0, 0.0, 0.0], goal=[20.0, 10.0, -1.0])
    assert scene.start == Pose(0.0, 0.0, 0.0)
    assert scene.goal == Pose(20.0, 10.0, -1.0)


def test_clockwise_vertices_load_as_given(tmp_path: Path) -> None:
    cw = [[2.0, 2.0], [2.0, 4.0], [4.0, 4.0], [4.0, 2.0]]
    scene = load_with_obstacles(tmp_path, cw)
    o = scene.obstacles[0]
    assert o.vertices == tuple(tuple(v) for v in cw)
    assert o.area == pytest.approx(4.0)
    assert o.centroid == pytest.approx((3.0, 3.0))
    assert o == Obstacle("t0", ((2.0, 2.0), (2.0, 4.0), (4.0, 4.0), (4.0, 2.0)), True)


def test_integers_load_as_numbers(tmp_path: Path) -> None:
    doc = base_doc()
    doc["room"] = [0, 0, 20, 10]
    doc["start"] = [1, 5, 0]
    scene = load_scenario(write_doc(tmp_path / "ints.json", doc))
    assert scene.room == (0.0, 0.0, 20.0, 10.0)
    assert scene.start == Pose(1.0, 5.0, 0.0)


# ---------------------------------------------------------------------------- 4. hypothesis

HYPOTHESIS = settings(max_examples=200, deadline=None,
                      suppress_health_check=[HealthCheck.too_slow])

#: Text without control or line-separator characters (those have their own test).
SAFE_TEXT = st.text(st.characters(blacklist_categories=("Cs", "Cc", "Zl", "Zp")), max_size=8)
NAMES = st.text(st.characters(blacklist_categories=("Cs",)), min_size=1, max_size=8).filter(
    str.strip
)


@st.composite
def valid_scenarios(draw: st.DrawFn) -> Scenario:
    """A random room with non-overlapping convex objects, one per cell of a random grid."""
    xmin = draw(st.floats(-1000, 1000))
    ymin = draw(st.floats(-1000, 1000))
    xmax = xmin + draw(st.floats(1, 1000))
    ymax = ymin + draw(st.floats(1, 1000))
    nx, ny = draw(st.integers(1, 4)), draw(st.integers(1, 4))
    xs = [xmin + (xmax - xmin) * i / nx for i in range(nx)] + [xmax]
    ys = [ymin + (ymax - ymin) * j / ny for j in range(ny)] + [ymax]
    cells = draw(st.lists(st.tuples(st.integers(0, nx - 1), st.integers(0, ny - 1)),
                          unique=True, max_size=nx * ny))
    names = draw(st.lists(NAMES, min_size=len(cells), max_size=len(cells), unique=True))
    obstacles = []
    for (i, j), name in zip(cells, names, strict=True):
        def inside(lo: float, hi: float) -> tuple[float, float]:
            a = lo + draw(st.floats(0, 0.45)) * (hi - lo)
            b = lo + draw(st.floats(0.55, 1)) * (hi - lo)
            return max(lo, min(hi, a)), max(lo, min(hi, b))

        x0, x1 = inside(xs[i], xs[i + 1])
        y0, y1 = inside(ys[j], ys[j + 1])
        xm, ym = (x0 + x1) / 2, (y0 + y1) / 2
        shape = draw(st.sampled_from([
            [(x0, y0), (x1, y0), (x1, y1), (x0, y1)],
            [(xm, y0), (x1, ym), (xm, y1), (x0, ym)],
            [(x0, y0), (x1, y0), (x0, y1)],
        ]))
        if draw(st.booleans()):
            shape.reverse()  # clockwise
        k = draw(st.integers(0, len(shape) - 1))
        obstacles.append(Obstacle(name, tuple(shape[k:] + shape[:k]), draw(st.booleans())))

    def pose() -> Pose:
        return Pose(draw(st.floats(xmin, xmax)), draw(st.floats(ymin, ymax)),
                    draw(st.floats(-10, 10)))

    def positive() -> float:
        return draw(st.floats(1e-3, 100))

    return Scenario(
        draw(NAMES), (xmin, ymin, xmax, ymax), tuple(obstacles), pose(), pose(),
        RobotSpec(positive(), positive()), PathSpec(positive(), positive()),
        PusherSpec(positive(), positive()),
    )


@pytest.fixture(scope="module")
def hypothesis_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("hypothesis")


@HYPOTHESIS
@given(scene=valid_scenarios())
def test_random_valid_scenarios_round_trip_exactly(scene: Scenario, hypothesis_dir: Path) -> None:
    path = hypothesis_dir / "random.json"
    save_scenario(scene, path)
    assert load_scenario(path) == scene
    doc = json.loads(path.read_text(encoding="utf-8"))
    assert_contract_keys(doc)
    assert scenario_from_dict(doc) == scene


@dataclass(frozen=True)
class RawNumber:
    """A JSON number written verbatim: ``1e400``, ``NaN``, …"""

    text: str


LITERALS = ["1e400", "-1e400", "1e-400", "1E+999", "-0.0", "NaN", "Infinity", "-Infinity",
            "1" + "0" * 300]
JSON_LEAVES = (
    st.none() | st.booleans() | st.integers(-(10**300), 10**300)
    | st.floats(allow_nan=False, allow_infinity=False) | st.text(max_size=8)
    | st.sampled_from(LITERALS).map(RawNumber)
)
JSON_VALUES = st.recursive(
    JSON_LEAVES,
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(SAFE_TEXT, inner, max_size=4),
    max_leaves=8,
)


def json_type(value: Any) -> str:
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "bool"
    if isinstance(value, int | float | RawNumber):
        return "number"
    return type(value).__name__


def nodes(doc: Any, path: tuple[Any, ...] = ()) -> Iterator[tuple[tuple[Any, ...], Any]]:
    """Every (path, value) in ``doc``, the root included."""
    yield path, doc
    if isinstance(doc, dict):
        items: Any = doc.items()
    elif isinstance(doc, list):
        items = enumerate(doc)
    else:
        items = ()
    for key, value in items:
        yield from nodes(value, (*path, key))


def dump_with_literals(doc: Any) -> str:
    literals: list[str] = []

    def default(value: Any) -> str:
        if not isinstance(value, RawNumber):  # pragma: no cover
            raise TypeError(value)
        literals.append(value.text)
        return f"@@LITERAL{len(literals) - 1}@@"

    text = json.dumps(doc, default=default)
    for k, lit in enumerate(literals):
        text = text.replace(f'"@@LITERAL{k}@@"', lit)
    return text


def corrupt(data: st.DataObject, doc: Any) -> Any:
    """One random corruption of ``doc`` (in place where possible); returns the new root."""
    everything = list(nodes(doc))
    op = data.draw(st.sampled_from(["delete", "retype", "renumber", "add-key", "duplicate"]))
    if op == "delete" and len(everything) > 1:
        path, _ = data.draw(st.sampled_from(everything[1:]))
        parent, key = at(doc, path)
        del parent[key]
    elif op == "retype":
        path, old = data.draw(st.sampled_from(everything))
        new = data.draw(JSON_VALUES.filter(lambda v: json_type(v) != json_type(old)))
        if not path:
            return new
        parent, key = at(doc, path)
        parent[key] = new
    elif op == "renumber":
        numeric = [(p, v) for p, v in everything if json_type(v) == "number" and p]
        if numeric:
            path, old = data.draw(st.sampled_from(numeric))
            parent, key = at(doc, path)
            nearby = st.just(-old) if isinstance(old, int | float) else st.nothing()
            parent[key] = data.draw(
                st.floats(-50, 50) | nearby | st.just(0) | st.sampled_from(LITERALS).map(RawNumber)
            )
    elif op == "add-key":
        dicts = [v for _, v in everything if isinstance(v, dict)]
        if dicts:
            target = data.draw(st.sampled_from(dicts))
            target[data.draw(SAFE_TEXT)] = data.draw(JSON_VALUES)
    else:
        lists = [v for _, v in everything if isinstance(v, list) and v]
        if lists:
            target = data.draw(st.sampled_from(lists))
            target.insert(data.draw(st.integers(0, len(target))),
                          copy.deepcopy(data.draw(st.sampled_from(target))))
    return doc


@HYPOTHESIS
@given(data=st.data())
def test_random_corruptions_load_or_raise_scenario_error(
    data: st.DataObject, hypothesis_dir: Path
) -> None:
    doc = data.draw(st.sampled_from(["base", "fig3"]).map(
        lambda name: base_doc() if name == "base" else scenario_to_dict(scenarios.fig3_scene())
    ))
    for _ in range(data.draw(st.integers(1, 3))):
        doc = corrupt(data, doc)
    path = hypothesis_dir / "corrupt.json"
    path.write_text(dump_with_literals(doc), encoding="utf-8")
    try:
        scene = load_scenario(path)
    except ScenarioError as err:  # any other exception fails the test
        msg = str(err)
        assert msg.startswith(f"{path}: ")
        assert "\n" not in msg and "\r" not in msg
        event("ScenarioError")
    else:
        assert isinstance(scene, Scenario)
        event("loaded")


# ---------------------------------------------------------------------------- 5. the CLI


def require_cli() -> None:
    """Skip, saying why, until ``namo_edu/cli.py`` (and ``namo_edu/__main__.py``) exist."""
    pytest.importorskip("namo_edu.cli", reason="namo_edu/cli.py does not exist yet")
    if importlib.util.find_spec("namo_edu.__main__") is None:
        pytest.skip("namo_edu/__main__.py does not exist yet, so `python -m namo_edu` cannot run")


@dataclass(frozen=True)
class CliRun:
    path: Path
    out: Path
    result: subprocess.CompletedProcess[str]


def run_show(path: Path, out: Path) -> CliRun:
    env = {**os.environ, "MPLBACKEND": "Agg"}
    result = subprocess.run(
        [sys.executable, "-m", "namo_edu", "show", str(path), "-o", str(out)],
        capture_output=True, text=True, timeout=120, env=env, cwd=out.parent,
    )
    return CliRun(path, out, result)


@pytest.fixture(scope="module")
def cli_runs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, CliRun]:
    """``namo-edu show`` on every malformed file and on the valid base file, in parallel."""
    require_cli()
    jobs: dict[str, tuple[Path, Path]] = {}
    for case in CASES:
        directory = tmp_path_factory.mktemp(f"cli-{case.id}")
        jobs[case.id] = (materialize(case, directory), directory / "out.png")
    for case in CLI_EDGE_CASES:
        directory = tmp_path_factory.mktemp(f"cli-{case.id}")
        jobs[case.id] = (materialize(case, directory), directory / "out.png")
    good = tmp_path_factory.mktemp("cli-valid")
    jobs["valid"] = (write_doc(good / "base.json", base_doc()), good / "out.png")
    with ThreadPoolExecutor(max_workers=max(2, os.cpu_count() or 2)) as pool:
        futures = {key: pool.submit(run_show, *args) for key, args in jobs.items()}
        return {key: f.result() for key, f in futures.items()}


#: Edge-case files (huge numbers, control characters in keys), checked through the CLI.
CLI_EDGE_CASES = [
    Case("huge-int-in-start", token(("start", 0), "1" + "0" * 400), "", ""),
    Case("5000-digit-int-in-goal", token(("goal", 0), "9" * 5000), "", ""),
    Case("newline-in-unknown-key", set_(("bad\nkey",), 1), "", ""),
]


def test_cli_show_draws_a_valid_scenario(cli_runs: dict[str, CliRun]) -> None:
    run = cli_runs["valid"]
    assert run.result.returncode == 0, run.result.stderr
    assert "Traceback" not in run.result.stderr
    assert run.out.is_file() and run.out.stat().st_size > 0


@pytest.mark.parametrize("case", case_params())
def test_cli_show_rejects_malformed_file_with_one_line(
    case: Case, cli_runs: dict[str, CliRun]
) -> None:
    run = cli_runs[case.id]
    r = run.result
    assert "Traceback" not in r.stderr, r.stderr
    assert r.returncode == 2, r.stderr
    assert r.stdout == ""
    lines = r.stderr.splitlines()
    assert len(lines) == 1, r.stderr
    assert str(run.path) in lines[0]
    assert case.field in lines[0]
    if case.field:
        assert f"{case.field}: " in lines[0]
    assert re.search(case.problem, lines[0], re.IGNORECASE), lines[0]
    assert not run.out.exists()


@pytest.mark.parametrize("case", [
    pytest.param(case, id=case.id) for case in CLI_EDGE_CASES
])
def test_cli_show_rejects_edge_case_files_with_one_line(
    case: Case, cli_runs: dict[str, CliRun]
) -> None:
    run = cli_runs[case.id]
    r = run.result
    assert "Traceback" not in r.stderr, r.stderr
    assert r.returncode == 2, r.stderr
    assert r.stdout == ""
    assert len(r.stderr.splitlines()) == 1, r.stderr
    assert str(run.path) in r.stderr
    assert not run.out.exists()
