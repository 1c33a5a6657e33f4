"""The data of namo_edu: frozen dataclasses and their JSON files.

Units, once for the whole package: lengths in **cm**, angles in **rad**, time in **s**.
The room's x axis is the 19 cm travel axis and y the 38 cm axis (design §1).

A *scenario* (paper Sec. III) is the room ``R``, the objects ``O_1 … O_{n-1}``, the robot
body, the straight path ``O_n``, the pusher ``O_g`` and the start and goal poses. A *world
state* ``q`` is the tuple of object poses; objects are stationary between pushes, so a
state is all a search node needs (design §3.1).

Files follow the contract of design §4: ``namo-edu/scenario@1`` and ``namo-edu/push@1``
(``namo-edu/plan@1`` lives with the planners). Every invalid value raises
:class:`ScenarioError`, a :class:`ValueError` whose message is one line naming the file,
the field and the problem.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import tempfile
from collections.abc import Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

SCENARIO_FORMAT = "namo-edu/scenario@1"
PUSH_FORMAT = "namo-edu/push@1"
PLAN_FORMAT = "namo-edu/plan@1"

#: Overlap areas below this (cm²) count as touching, not overlapping.
AREA_EPS = 1e-6


class NamoError(ValueError):
    """Bad input: one line that names the file, the field and the problem."""

    def __init__(self, source: str, field: str, problem: str) -> None:
        self.source = source
        self.field = field
        self.problem = problem
        super().__init__(f"{source}: {field}: {problem}" if field else f"{source}: {problem}")


class ScenarioError(NamoError):
    """An invalid scenario file or scenario value."""


# ---------------------------------------------------------------------------- data


@dataclass(frozen=True, slots=True)
class Pose:
    """A pose in SE(2): position in cm, heading ``theta`` in rad."""

    x: float
    y: float
    theta: float = 0.0

    def as_list(self) -> list[float]:
        return [self.x, self.y, self.theta]


Point = tuple[float, float]


@dataclass(frozen=True, slots=True)
class Obstacle:
    """A convex polygon object, its ``vertices`` in world coordinates at the initial state.

    The object's own frame has its origin at the polygon's centroid (its centre of mass:
    all objects have equal density, paper Sec. V), so its initial pose is
    ``Pose(cx, cy, 0)``.
    """

    name: str
    vertices: tuple[Point, ...]
    movable: bool = True

    @property
    def centroid(self) -> Point:
        return polygon_centroid(self.vertices)

    @property
    def area(self) -> float:
        return abs(polygon_signed_area(self.vertices))

    @property
    def local_vertices(self) -> tuple[Point, ...]:
        """Counter-clockwise vertices relative to the centroid (the body frame)."""
        cx, cy = self.centroid
        pts = [(x - cx, y - cy) for x, y in self.vertices]
        if polygon_signed_area(self.vertices) < 0:
            pts.reverse()
        return tuple(pts)

    def placed(self, pose: Pose) -> tuple[Point, ...]:
        """The polygon's world vertices when the object is at ``pose``."""
        return place_points(self.local_vertices, pose)


@dataclass(frozen=True, slots=True)
class RobotSpec:
    """The robot (human-robot team) body: a ``length`` × ``width`` rectangle, length along θ."""

    length: float = 4.5
    width: float = 2.25


@dataclass(frozen=True, slots=True)
class PathSpec:
    """The straight path ``O_n`` of the straight-line planner (paper Sec. V)."""

    length: float = 17.5
    width: float = 1.5


@dataclass(frozen=True, slots=True)
class PusherSpec:
    """The pusher ``O_g``: ``depth`` along the push direction, ``width`` across it."""

    depth: float = 1.0
    width: float = 4.0


Room = tuple[float, float, float, float]


@dataclass(frozen=True, slots=True)
class WorldState:
    """Poses of every object, in the scenario's object order (paper Sec. III: ``q``)."""

    poses: tuple[Pose, ...]

    def replace(self, changes: Mapping[int, Pose]) -> WorldState:
        poses = list(self.poses)
        for i, p in changes.items():
            poses[i] = p
        return WorldState(tuple(poses))


@dataclass(frozen=True, slots=True)
class Scenario:
    """A NAMO problem instance (paper Sec. III)."""

    name: str
    room: Room
    obstacles: tuple[Obstacle, ...]
    start: Pose
    goal: Pose
    robot: RobotSpec = field(default_factory=RobotSpec)
    path: PathSpec = field(default_factory=PathSpec)
    pusher: PusherSpec = field(default_factory=PusherSpec)

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(o.name for o in self.obstacles)

    def index(self, name: str) -> int:
        for i, o in enumerate(self.obstacles):
            if o.name == name:
                return i
        raise KeyError(name)

    def obstacle(self, name: str) -> Obstacle:
        return self.obstacles[self.index(name)]

    def initial_state(self) -> WorldState:
        return WorldState(tuple(Pose(*o.centroid, 0.0) for o in self.obstacles))

    def polygons(self, state: WorldState) -> list[tuple[Point, ...]]:
        """World vertices of every object at ``state``."""
        return [o.placed(p) for o, p in zip(self.obstacles, state.poses, strict=True)]

    @property
    def room_area(self) -> float:
        x0, y0, x1, y1 = self.room
        return (x1 - x0) * (y1 - y0)

    @property
    def clutter(self) -> float:
        """Object area / room area (paper Sec. V)."""
        return sum(o.area for o in self.obstacles) / self.room_area


@dataclass(frozen=True, slots=True)
class Push:
    """A linear push ``u = (O_j, φ, ·)`` of the object named ``object`` in direction ``angle``.

    The distance ``d`` is not chosen: the simulation finds it from the termination rules
    (paper Sec. IV-B), up to ``max_distance`` (rule 3, ours).
    """

    object: str
    angle: float
    max_distance: float | None = None


PushStatus = Literal["cleared", "blocked", "infeasible", "capped"]


@dataclass(frozen=True, slots=True)
class Frame:
    """One animation frame of a push: the pusher's pose and the poses of moving objects."""

    t: float
    pusher: Pose | None
    poses: tuple[tuple[str, Pose], ...]


@dataclass(frozen=True, slots=True)
class PushOutcome:
    """What a simulated push did (design §2.1).

    ``status``: ``cleared`` (rule 2: the object left the region to clear), ``blocked``
    (rule 1: an object hit a wall or an unpushable object), ``infeasible`` (the pusher could
    not be placed), ``capped`` (rule 3: the distance cap). ``blocking`` is the first movable
    object the pushed one touched, ``"wall"`` when a wall or fixed object stopped it before
    it touched any, or ``None``.
    """

    push: Push
    status: PushStatus
    distance: float
    state: WorldState
    blocking: str | None
    moved: tuple[str, ...]
    frames: tuple[Frame, ...] = ()


# ---------------------------------------------------------------------------- polygon math


def polygon_signed_area(pts: Sequence[Point]) -> float:
    s = 0.0
    n = len(pts)
    for i in range(n):
        x0, y0 = pts[i]
        x1, y1 = pts[(i + 1) % n]
        s += x0 * y1 - x1 * y0
    return 0.5 * s


def polygon_centroid(pts: Sequence[Point]) -> Point:
    a = polygon_signed_area(pts)
    cx = cy = 0.0
    n = len(pts)
    for i in range(n):
        x0, y0 = pts[i]
        x1, y1 = pts[(i + 1) % n]
        c = x0 * y1 - x1 * y0
        cx += (x0 + x1) * c
        cy += (y0 + y1) * c
    return (cx / (6.0 * a), cy / (6.0 * a))


def place_points(local: Iterable[Point], pose: Pose) -> tuple[Point, ...]:
    c, s = math.cos(pose.theta), math.sin(pose.theta)
    return tuple((pose.x + c * x - s * y, pose.y + s * x + c * y) for x, y in local)


def rectangle(center: Pose, length: float, width: float) -> tuple[Point, ...]:
    """Counter-clockwise corners of a ``length`` (along θ) × ``width`` rectangle."""
    hl, hw = length / 2.0, width / 2.0
    return place_points(((-hl, -hw), (hl, -hw), (hl, hw), (-hl, hw)), center)


def convexity_problem(pts: Sequence[Point]) -> str | None:
    """Why ``pts`` is not a strictly convex simple polygon, or ``None`` if it is."""
    n = len(pts)
    if n < 3:
        return f"a polygon needs at least 3 vertices, got {n}"
    for i in range(n):
        a, b = pts[i], pts[(i + 1) % n]
        if math.hypot(b[0] - a[0], b[1] - a[1]) < 1e-9:
            return f"vertices {i} and {(i + 1) % n} coincide"
    sign = 0.0
    turning = 0.0
    for i in range(n):
        a, b, c = pts[i - 1], pts[i], pts[(i + 1) % n]
        e1 = (b[0] - a[0], b[1] - a[1])
        e2 = (c[0] - b[0], c[1] - b[1])
        cross = e1[0] * e2[1] - e1[1] * e2[0]
        scale = math.hypot(*e1) * math.hypot(*e2)
        if abs(cross) <= 1e-12 * scale:
            return f"vertex {i} is collinear with its neighbours (degenerate polygon)"
        if sign == 0.0:
            sign = math.copysign(1.0, cross)
        elif math.copysign(1.0, cross) != sign:
            return f"polygon is not convex (it turns the other way at vertex {i})"
        turning += math.atan2(cross, e1[0] * e2[0] + e1[1] * e2[1])
    if abs(abs(turning) - 2 * math.pi) > 1e-6:
        return "polygon is self-intersecting (its edges wind around more than once)"
    if abs(polygon_signed_area(pts)) < 1e-9:
        return "polygon has zero area (degenerate)"
    return None


def polygons_overlap(a: Sequence[Point], b: Sequence[Point]) -> bool:
    """True if two convex polygons overlap by more than a touch (separating-axis test)."""
    for poly in (a, b):
        n = len(poly)
        for i in range(n):
            x0, y0 = poly[i]
            x1, y1 = poly[(i + 1) % n]
            nx, ny = y1 - y0, x0 - x1
            norm = math.hypot(nx, ny)
            pa = [(px * nx + py * ny) / norm for px, py in a]
            pb = [(px * nx + py * ny) / norm for px, py in b]
            if max(pa) <= min(pb) + 1e-9 or max(pb) <= min(pa) + 1e-9:
                return False
    return True


# ---------------------------------------------------------------------------- reading


class _Reader:
    """Field-by-field validation with error messages that name the field."""

    def __init__(self, source: str) -> None:
        self.source = source

    def fail(self, fld: str, problem: str) -> ScenarioError:
        return ScenarioError(self.source, fld, problem)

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
    """Parse JSON text, rejecting empty files, bad syntax, NaN and Infinity."""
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
    """Validate a decoded ``namo-edu/scenario@1`` document and build the :class:`Scenario`."""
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

    def spec(key: str, names: tuple[str, str], default: Any) -> Any:
        if key not in top:
            return default
        d = r.obj(top[key], key, set(names), set())
        return type(default)(*(r.number(d[k], f"{key}.{k}", positive=True) for k in names))

    robot = spec("robot", ("length", "width"), RobotSpec())
    path = spec("path", ("length", "width"), PathSpec())
    pusher = spec("pusher", ("depth", "width"), PusherSpec())

    if not isinstance(top["obstacles"], list):
        raise r.fail("obstacles", f"must be a list, got {_kind(top['obstacles'])}")
    obstacles: list[Obstacle] = []
    seen: dict[str, int] = {}
    for i, raw in enumerate(top["obstacles"]):
        fld = f"obstacles[{i}]"
        d = r.obj(raw, fld, {"name", "vertices"}, {"movable"})
        oname = r.string(d["name"], f"{fld}.name")
        if oname in seen:
            raise r.fail(f"{fld}.name", f"duplicate name {oname!r} (also obstacles[{seen[oname]}])")
        seen[oname] = i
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
            if not (xmin <= x <= xmax and ymin <= y <= ymax):
                raise r.fail(f"{fld}.vertices[{k}]", f"point ({x:g}, {y:g}) is outside the room")
        movable = d.get("movable", True)
        if not isinstance(movable, bool):
            raise r.fail(f"{fld}.movable", f"must be true or false, got {_kind(movable)}")
        obstacles.append(Obstacle(oname, verts, movable))  # type: ignore[arg-type]
    for i, a in enumerate(obstacles):
        for j in range(i + 1, len(obstacles)):
            if polygons_overlap(a.vertices, obstacles[j].vertices):
                raise r.fail(
                    f"obstacles[{j}]",
                    f"{obstacles[j].name!r} overlaps {a.name!r} (obstacles[{i}])",
                )

    poses = {}
    for key in ("start", "goal"):
        x, y, th = r.numbers(top[key], key, 3)
        if not (xmin <= x <= xmax and ymin <= y <= ymax):
            raise r.fail(key, f"({x:g}, {y:g}) is outside the room")
        poses[key] = Pose(x, y, th)
    return Scenario(name, room, tuple(obstacles), poses["start"], poses["goal"], robot, path, pusher)


def scenario_to_dict(scenario: Scenario) -> dict[str, Any]:
    """The ``namo-edu/scenario@1`` document for ``scenario``."""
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
    """Read and validate a scenario file; raises :class:`ScenarioError` naming the field."""
    source = str(path)
    return scenario_from_dict(parse_json_text(read_text(path), source), source)


def save_scenario(scenario: Scenario, path: str | os.PathLike[str]) -> None:
    write_json_atomic(path, scenario_to_dict(scenario))


def obstacles_to_list(scenario: Scenario, state: WorldState) -> list[dict[str, Any]]:
    """``final_obstacles`` as in plan and push files: every object's world vertices."""
    return [
        {"name": o.name, "vertices": [[x, y] for x, y in verts]}
        for o, verts in zip(scenario.obstacles, scenario.polygons(state), strict=True)
    ]


def state_from_polygons(scenario: Scenario, polygons: Sequence[Sequence[Point]]) -> WorldState:
    """The world state whose object polygons are ``polygons`` (rigid copies, in order)."""
    poses = []
    for o, verts in zip(scenario.obstacles, polygons, strict=True):
        cx, cy = polygon_centroid(verts)
        ox, oy = o.centroid
        (ax, ay), (bx, by) = o.vertices[0], verts[0]
        theta = math.atan2(by - cy, bx - cx) - math.atan2(ay - oy, ax - ox)
        poses.append(Pose(cx, cy, math.atan2(math.sin(theta), math.cos(theta))))
    return WorldState(tuple(poses))


def push_outcome_to_dict(scenario: Scenario, outcome: PushOutcome) -> dict[str, Any]:
    """The ``namo-edu/push@1`` document (design §4.3).

    ``status`` there is ``done`` (the distance was covered, or the object left the region),
    ``stopped`` (termination rule 1 ended it early) or ``infeasible``.
    """
    status = {"cleared": "done", "capped": "done", "blocked": "stopped"}.get(
        outcome.status, outcome.status
    )
    return {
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


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[Path]:
    """A temporary path beside ``path`` (same suffix), moved onto ``path`` on success.

    Whatever goes wrong while writing, no half-written file is left at ``path``. The file
    gets the usual permissions (``0o666`` less the umask).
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
    """Write JSON to ``path`` through a temporary file, so no half-written file is left."""
    text = json.dumps(data, indent=1, allow_nan=False) + "\n"
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
