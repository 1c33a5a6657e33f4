"""The file formats of namo_edu: scenario and push files, and the readers that name the field.

Files follow the contract of design §4: ``namo-edu/scenario@1`` (:func:`load_scenario`,
:func:`save_scenario`) and ``namo-edu/push@1`` (:func:`push_outcome_to_dict`);
``namo-edu/plan@1`` is written by the planners with :func:`obstacles_to_list` and read
back with :func:`state_from_polygons`. Every invalid value raises a
:class:`~namo_edu.model.NamoError` (for scenarios a :class:`~namo_edu.model.ScenarioError`)
whose message is one line naming the file, the field and the problem. Files are written
atomically (:func:`atomic_path`, :func:`write_json_atomic`): no half-written file is left.

This module sits above the data model (:mod:`namo_edu.model`), which knows nothing of
files.

Examples
--------
>>> scene = scenario_from_dict({"format": SCENARIO_FORMAT, "room": [0, 0, 10, 5], "obstacles": [],
...                             "start": [1, 2.5, 0], "goal": [9, 2.5, 0]}, "demo.json")
>>> scene.name, scenario_to_dict(scene)["units"]
('demo', 'cm')
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import tempfile
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

from .model import (
    NamoError,
    Obstacle,
    PathSpec,
    Point,
    Pose,
    PusherSpec,
    PushOutcome,
    RobotSpec,
    Room,
    Scenario,
    ScenarioError,
    WorldState,
)
from .polygon import convexity_problem, polygon_centroid, polygons_overlap

SCENARIO_FORMAT = "namo-edu/scenario@1"
PUSH_FORMAT = "namo-edu/push@1"
PLAN_FORMAT = "namo-edu/plan@1"


# ---------------------------------------------------------------------------- reading


class _Reader:
    """Field-by-field validation with error messages that name the field.

    ``error`` is the :class:`NamoError` subclass raised (the trace reader gives its own).
    """

    def __init__(self, source: str, error: type[NamoError] = ScenarioError) -> None:
        self.source = source
        self.error = error

    def fail(self, fld: str, problem: str) -> NamoError:
        return self.error(self.source, fld, problem)

    def obj(self, value: Any, fld: str, required: set[str], optional: set[str]) -> dict[str, Any]:
        if not isinstance(value, dict):
            raise self.fail(fld, f"must be a JSON object, got {_kind(value)}")
        for k in value:
            if k not in required and k not in optional:
                allowed = ", ".join(sorted(required | optional))
                raise self.fail(_join(fld, k), f"unknown key (allowed: {allowed})")
        for k in sorted(required):
            if k not in value:
                raise self.fail(_join(fld, k), "missing required key")
        return value

    def number(self, value: Any, fld: str, *, positive: bool = False) -> float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise self.fail(fld, f"must be a number, got {_kind(value)}")
        try:
            v = float(value)
        except OverflowError:
            raise self.fail(fld, "must be finite, got an integer too large for a float") from None
        if not math.isfinite(v):
            raise self.fail(fld, f"must be finite, got {value!r}")
        if positive and v <= 0:
            raise self.fail(fld, f"must be positive, got {v:g}")
        return v

    def numbers(self, value: Any, fld: str, n: int) -> list[float]:
        if not isinstance(value, list):
            raise self.fail(fld, f"must be a list of {n} numbers, got {_kind(value)}")
        if len(value) != n:
            raise self.fail(fld, f"must have {n} numbers, got {len(value)}")
        return [self.number(v, f"{fld}[{i}]") for i, v in enumerate(value)]

    def string(self, value: Any, fld: str) -> str:
        if not isinstance(value, str):
            raise self.fail(fld, f"must be a string, got {_kind(value)}")
        if not value.strip():
            raise self.fail(fld, "must not be empty")
        return value


def _kind(value: Any) -> str:
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, int | float):
        return f"the number {value!r}"
    if isinstance(value, str):
        return "a string"
    if isinstance(value, list):
        return "a list"
    if isinstance(value, dict):
        return "an object"
    return type(value).__name__


def _join(fld: str, key: str) -> str:
    key = key if key.isprintable() else repr(key)
    return f"{fld}.{key}" if fld else key


def parse_json_text(text: str, source: str, error: type[NamoError] = ScenarioError) -> Any:
    """Parse JSON text, rejecting empty files, bad syntax, NaN and Infinity.

    ``NaN`` and ``Infinity`` are parsed into floats here and rejected by the readers, which
    know the field that holds them.

    Parameters
    ----------
    text
        The file's text.
    source
        The file name, for error messages.
    error
        The :class:`NamoError` subclass to raise.

    Returns
    -------
    Any
        The decoded JSON value.

    Raises
    ------
    NamoError
        An ``error`` naming ``source`` and the line and column of a syntax error.

    Examples
    --------
    >>> parse_json_text('{"a": [1, 2]}', "x.json")
    {'a': [1, 2]}
    >>> parse_json_text('{"a": ', "x.json")
    Traceback (most recent call last):
    ...
    namo_edu.model.ScenarioError: x.json: not valid JSON: Expecting value at line 1, column 7
    """
    if not text.strip():
        raise error(source, "", "file is empty (expected a JSON object)")

    try:
        # NaN and Infinity parse to floats here; every reader rejects non-finite numbers
        # with the name of the field that holds them.
        return json.loads(text, parse_constant=float)
    except json.JSONDecodeError as exc:
        where = f"line {exc.lineno}, column {exc.colno}"
        raise error(source, "", f"not valid JSON: {exc.msg} at {where}") from None
    except RecursionError:
        raise error(source, "", "not valid JSON: nested too deeply") from None
    except ValueError as exc:  # e.g. integers too long to convert
        raise error(source, "", f"not valid JSON: {exc}") from None


def read_text(path: str | os.PathLike[str], error: type[NamoError] = ScenarioError) -> str:
    """Read a UTF-8 text file, turning every way it can fail into one clear error.

    Parameters
    ----------
    path
        The file to read.
    error
        The :class:`NamoError` subclass to raise.

    Returns
    -------
    str
        The file's text.

    Raises
    ------
    NamoError
        An ``error`` naming the file: no such file, a directory, unreadable, not UTF-8.
    """
    source = str(path)
    try:
        raw = Path(path).read_bytes()
    except FileNotFoundError:
        raise error(source, "", "no such file") from None
    except IsADirectoryError:
        raise error(source, "", "is a directory, not a file") from None
    except OSError as exc:
        raise error(source, "", f"cannot be read ({exc.strerror})") from None
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError:
        raise error(source, "", "is not UTF-8 text") from None


def scenario_from_dict(data: Any, source: str = "<scenario>") -> Scenario:
    """Validate a decoded ``namo-edu/scenario@1`` document and build the :class:`Scenario`.

    Every rule of design §4.1 is checked: no unknown or missing keys, finite numbers,
    positive sizes, convex non-degenerate objects inside the room, unique names, no two
    objects overlapping, start and goal inside the room.

    Parameters
    ----------
    data
        The decoded JSON document.
    source
        Where it came from, for error messages; without a ``name`` key the scenario is
        named after this file's stem.

    Returns
    -------
    Scenario
        The scenario.

    Raises
    ------
    ScenarioError
        For the first invalid value, naming its field.

    Examples
    --------
    >>> doc = {"format": "namo-edu/scenario@1", "room": [0, 0, 10, 5], "obstacles": [],
    ...        "start": [1, 2.5, 0], "goal": [9, 2.5, 0]}
    >>> scenario_from_dict(doc, "demo.json").name
    'demo'
    >>> scenario_from_dict({**doc, "room": [0, 0, 10]}, "demo.json")
    Traceback (most recent call last):
    ...
    namo_edu.model.ScenarioError: demo.json: room: must have 4 numbers, got 3
    """
    r = _Reader(source)
    top = r.obj(
        data, "", {"format", "room", "obstacles", "start", "goal"},
        {"units", "name", "robot", "path", "pusher"},
    )
    if top["format"] != SCENARIO_FORMAT:
        raise r.fail("format", f"must be {SCENARIO_FORMAT!r}, got {top['format']!r}")
    if "units" in top and top["units"] != "cm":
        raise r.fail("units", f"must be 'cm', got {top['units']!r}")
    name = r.string(top["name"], "name") if "name" in top else Path(source).stem or "scenario"

    xmin, ymin, xmax, ymax = r.numbers(top["room"], "room", 4)
    if not (xmin < xmax and ymin < ymax):
        raise r.fail("room", "must be [xmin, ymin, xmax, ymax] with xmin < xmax and ymin < ymax")
    room: Room = (xmin, ymin, xmax, ymax)

    robot = _read_spec(r, top, "robot", ("length", "width"), RobotSpec())
    path = _read_spec(r, top, "path", ("length", "width"), PathSpec())
    pusher = _read_spec(r, top, "pusher", ("depth", "width"), PusherSpec())
    obstacles = _read_obstacles(r, top["obstacles"], room)
    start, goal = (_read_pose(r, top[key], key, room) for key in ("start", "goal"))
    return Scenario(name, room, obstacles, start, goal, robot, path, pusher)


def _inside(room: Room, x: float, y: float) -> bool:
    xmin, ymin, xmax, ymax = room
    return xmin <= x <= xmax and ymin <= y <= ymax


def _read_spec(r: _Reader, top: dict[str, Any], key: str, names: tuple[str, str], default: Any) -> Any:
    """The optional ``robot``, ``path`` or ``pusher`` object: two positive sizes (cm)."""
    if key not in top:
        return default
    d = r.obj(top[key], key, set(names), set())
    return type(default)(*(r.number(d[k], f"{key}.{k}", positive=True) for k in names))


def _read_obstacle(r: _Reader, raw: Any, fld: str, room: Room, seen: Mapping[str, int]) -> Obstacle:
    """One entry of ``obstacles``: a convex polygon inside the room, its name not in ``seen``."""
    d = r.obj(raw, fld, {"name", "vertices"}, {"movable"})
    oname = r.string(d["name"], f"{fld}.name")
    if oname in seen:
        raise r.fail(f"{fld}.name", f"duplicate name {oname!r} (also obstacles[{seen[oname]}])")
    verts_raw = d["vertices"]
    if not isinstance(verts_raw, list):
        raise r.fail(f"{fld}.vertices", f"must be a list of [x, y] points, got {_kind(verts_raw)}")
    verts = tuple(
        tuple(r.numbers(v, f"{fld}.vertices[{k}]", 2)) for k, v in enumerate(verts_raw)
    )
    problem = convexity_problem(verts)  # type: ignore[arg-type]
    if problem:
        raise r.fail(f"{fld}.vertices", problem)
    for k, (x, y) in enumerate(verts):
        if not _inside(room, x, y):
            raise r.fail(f"{fld}.vertices[{k}]", f"point ({x:g}, {y:g}) is outside the room")
    movable = d.get("movable", True)
    if not isinstance(movable, bool):
        raise r.fail(f"{fld}.movable", f"must be true or false, got {_kind(movable)}")
    return Obstacle(oname, verts, movable)  # type: ignore[arg-type]


def _read_obstacles(r: _Reader, value: Any, room: Room) -> tuple[Obstacle, ...]:
    """The ``obstacles`` list: valid objects with unique names, no two overlapping."""
    if not isinstance(value, list):
        raise r.fail("obstacles", f"must be a list, got {_kind(value)}")
    obstacles: list[Obstacle] = []
    seen: dict[str, int] = {}
    for i, raw in enumerate(value):
        obstacles.append(_read_obstacle(r, raw, f"obstacles[{i}]", room, seen))
        seen[obstacles[-1].name] = i
    for i, a in enumerate(obstacles):
        for j in range(i + 1, len(obstacles)):
            if polygons_overlap(a.vertices, obstacles[j].vertices):
                raise r.fail(
                    f"obstacles[{j}]",
                    f"{obstacles[j].name!r} overlaps {a.name!r} (obstacles[{i}])",
                )
    return tuple(obstacles)


def _read_pose(r: _Reader, value: Any, key: str, room: Room) -> Pose:
    """``start`` or ``goal``: ``[x, y, theta]`` with ``(x, y)`` inside the room."""
    x, y, th = r.numbers(value, key, 3)
    if not _inside(room, x, y):
        raise r.fail(key, f"({x:g}, {y:g}) is outside the room")
    return Pose(x, y, th)


def scenario_to_dict(scenario: Scenario) -> dict[str, Any]:
    """The ``namo-edu/scenario@1`` document for ``scenario`` (design §4.1).

    Parameters
    ----------
    scenario
        The scenario to write.

    Returns
    -------
    dict
        Plain JSON-able data; :func:`scenario_from_dict` reads it back unchanged.

    Examples
    --------
    >>> scene = Scenario("tiny", (0.0, 0.0, 10.0, 5.0), (), Pose(1.0, 2.5), Pose(9.0, 2.5))
    >>> doc = scenario_to_dict(scene)
    >>> doc["format"], doc["robot"]
    ('namo-edu/scenario@1', {'length': 4.5, 'width': 2.25})
    >>> scenario_from_dict(doc) == scene
    True
    """
    return {
        "format": SCENARIO_FORMAT,
        "units": "cm",
        "name": scenario.name,
        "room": list(scenario.room),
        "obstacles": [
            {"name": o.name, "vertices": [list(v) for v in o.vertices], "movable": o.movable}
            for o in scenario.obstacles
        ],
        "robot": {"length": scenario.robot.length, "width": scenario.robot.width},
        "path": {"length": scenario.path.length, "width": scenario.path.width},
        "pusher": {"depth": scenario.pusher.depth, "width": scenario.pusher.width},
        "start": scenario.start.as_list(),
        "goal": scenario.goal.as_list(),
    }


def load_scenario(path: str | os.PathLike[str]) -> Scenario:
    """Read and validate a scenario file; raises :class:`ScenarioError` naming the field.

    Parameters
    ----------
    path
        A ``namo-edu/scenario@1`` JSON file.

    Returns
    -------
    Scenario
        The scenario.

    Raises
    ------
    ScenarioError
        If the file cannot be read, is not JSON, or holds an invalid value.
    """
    source = str(path)
    return scenario_from_dict(parse_json_text(read_text(path), source), source)


def save_scenario(scenario: Scenario, path: str | os.PathLike[str]) -> None:
    """Write ``scenario`` as a ``namo-edu/scenario@1`` file, atomically.

    Parameters
    ----------
    scenario
        The scenario to write.
    path
        The file to write; no half-written file is left there on error.
    """
    write_json_atomic(path, scenario_to_dict(scenario))


def obstacles_to_list(scenario: Scenario, state: WorldState) -> list[dict[str, Any]]:
    """``final_obstacles`` as in plan and push files: every object's world vertices.

    Parameters
    ----------
    scenario
        The scenario.
    state
        The state to write.

    Returns
    -------
    list of dict
        ``{"name": ..., "vertices": [[x, y], ...]}`` per object, in object order.

    Examples
    --------
    >>> scene = Scenario("tiny", (0.0, 0.0, 10.0, 5.0),
    ...                  (Obstacle("o1", ((4.0, 2.0), (6.0, 2.0), (6.0, 4.0), (4.0, 4.0))),),
    ...                  Pose(1.0, 2.5), Pose(9.0, 2.5))
    >>> obstacles_to_list(scene, scene.initial_state())
    [{'name': 'o1', 'vertices': [[4.0, 2.0], [6.0, 2.0], [6.0, 4.0], [4.0, 4.0]]}]
    """
    return [
        {"name": o.name, "vertices": [[x, y] for x, y in verts]}
        for o, verts in zip(scenario.obstacles, scenario.polygons(state), strict=True)
    ]


def state_from_polygons(scenario: Scenario, polygons: Sequence[Sequence[Point]]) -> WorldState:
    """The world state whose object polygons are ``polygons`` (rigid copies, in order).

    It reads the ``final_obstacles`` of a plan file back into a state: the inverse of
    :meth:`Scenario.polygons`. Each pose is found from the polygon's centroid and the direction of its first
    vertex; the polygons are not checked to be rigid copies (the validator does that).

    Parameters
    ----------
    scenario
        The scenario the polygons belong to.
    polygons
        One polygon per object, in object order, with the vertices in the scenario's order.

    Returns
    -------
    WorldState
        The poses, rotations in (−π, π].

    Examples
    --------
    >>> scene = Scenario("tiny", (0.0, 0.0, 10.0, 5.0),
    ...                  (Obstacle("o1", ((4.0, 2.0), (6.0, 2.0), (6.0, 4.0), (4.0, 4.0))),),
    ...                  Pose(1.0, 2.5), Pose(9.0, 2.5))
    >>> from namo_edu.polygon import rectangle
    >>> state_from_polygons(scene, [rectangle(Pose(7.0, 3.0, 0.0), 2.0, 2.0)]).poses
    (Pose(x=7.0, y=3.0, theta=0.0),)
    """
    from .se2 import wrap  # here, not at the top: the model loads without numpy

    poses = []
    for o, verts in zip(scenario.obstacles, polygons, strict=True):
        cx, cy = polygon_centroid(verts)
        ox, oy = o.centroid
        (ax, ay), (bx, by) = o.vertices[0], verts[0]
        theta = math.atan2(by - cy, bx - cx) - math.atan2(ay - oy, ax - ox)
        poses.append(Pose(cx, cy, wrap(theta)))
    return WorldState(tuple(poses))


def push_outcome_to_dict(
    scenario: Scenario, outcome: PushOutcome, reading: Mapping[str, Any] | None = None
) -> dict[str, Any]:
    """The ``namo-edu/push@1`` document (design §4.3).

    ``status`` there is ``done`` (the distance was covered, or the object left the region),
    ``stopped`` (termination rule 1 ended it early — or, under the contact rule ``stop``,
    the pushed object touched another one) or ``infeasible``.

    Parameters
    ----------
    scenario
        The scenario the push ran in.
    outcome
        What the simulation returned.
    reading
        The readings of design §1.1 the simulation used, ``{"contact": "chain" | "stop",
        "push_cap": cm | None}``; written as the ``reading`` key (left out if None).

    Returns
    -------
    dict
        Plain JSON-able data: format, scenario, object, angle, status, distance, blocking,
        moved and ``final_obstacles`` (and ``reading`` if given).

    Examples
    --------
    >>> scene = Scenario("tiny", (0.0, 0.0, 10.0, 5.0),
    ...                  (Obstacle("o1", ((4.0, 2.0), (6.0, 2.0), (6.0, 4.0), (4.0, 4.0))),),
    ...                  Pose(1.0, 2.5), Pose(9.0, 2.5))
    >>> from namo_edu.model import Push
    >>> out = PushOutcome(Push("o1", 0.0), "blocked", 1.5, scene.initial_state(), "wall", ("o1",))
    >>> doc = push_outcome_to_dict(scene, out)
    >>> doc["status"], doc["blocking"], doc["moved"]
    ('stopped', 'wall', ['o1'])
    """
    status = {"cleared": "done", "capped": "done", "blocked": "stopped"}.get(
        outcome.status, outcome.status
    )
    doc: dict[str, Any] = {
        "format": PUSH_FORMAT,
        "scenario": scenario.name,
        "object": outcome.push.object,
        "angle": outcome.push.angle,
        "status": status,
        "distance": outcome.distance,
        "blocking": outcome.blocking,
        "moved": list(outcome.moved),
        "final_obstacles": obstacles_to_list(scenario, outcome.state),
    }
    if reading is not None:
        doc["reading"] = {"contact": reading["contact"], "push_cap": reading["push_cap"]}
    return doc


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[Path]:
    """A temporary path beside ``path`` (same suffix), moved onto ``path`` on success.

    Whatever goes wrong while writing, no half-written file is left at ``path``. The file
    gets the usual permissions (``0o666`` less the umask).

    Parameters
    ----------
    path
        The file to write in the end.

    Yields
    ------
    pathlib.Path
        The temporary file to write to (it exists, empty). When the ``with`` block ends
        normally it replaces ``path``; when it raises, it is deleted.

    Examples
    --------
    >>> import tempfile
    >>> folder = Path(tempfile.mkdtemp())
    >>> with atomic_path(folder / "out.txt") as tmp:
    ...     _ = tmp.write_text("done")
    >>> (folder / "out.txt").read_text(), sorted(p.name for p in folder.iterdir())
    ('done', ['out.txt'])
    >>> import shutil; shutil.rmtree(folder)
    """
    target = Path(path)
    parent = target.parent if str(target.parent) else Path(".")
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=target.suffix, dir=parent)
    os.close(fd)
    try:
        yield Path(tmp)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, target)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_json_atomic(path: str | os.PathLike[str], data: Any) -> None:
    """Write JSON to ``path`` through a temporary file, so no half-written file is left.

    Parameters
    ----------
    path
        The file to write.
    data
        JSON-able data; NaN and infinities are refused (``ValueError``), as every reader
        here would refuse them.
    """
    text = json.dumps(data, indent=1, allow_nan=False) + "\n"
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
