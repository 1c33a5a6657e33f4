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
    """Bad input: one line that names the file, the field and the problem.

    The message reads ``"<source>: <field>: <problem>"`` (``"<source>: <problem>"`` when
    no single field is at fault). The three parts are kept as attributes of the same
    names, so callers can re-word them (the command line turns ``max_level`` into
    ``--max-level``); ``namo-edu`` prints the message and exits with code 2.

    Parameters
    ----------
    source
        The file, command or function the bad input came to.
    field
        The field that holds the bad value, e.g. ``"obstacles[3].vertices"``, or ``""``.
    problem
        What is wrong with it.

    Examples
    --------
    >>> err = NamoError("scene.json", "room", "must have 4 numbers, got 3")
    >>> str(err), err.field
    ('scene.json: room: must have 4 numbers, got 3', 'room')
    >>> str(NamoError("scene.json", "", "no such file"))
    'scene.json: no such file'
    """

    def __init__(self, source: str, field: str, problem: str) -> None:
        self.source = source
        self.field = field
        self.problem = problem
        super().__init__(f"{source}: {field}: {problem}" if field else f"{source}: {problem}")


class ScenarioError(NamoError):
    """An invalid scenario file or scenario value.

    Raised by :func:`load_scenario` and :func:`scenario_from_dict` for every invalid value
    of a ``namo-edu/scenario@1`` file (design §4.1), and by the scenario builders of
    :mod:`namo_edu.scenarios` for impossible arguments. Takes the arguments of
    :class:`NamoError`.
    """


# ---------------------------------------------------------------------------- data


@dataclass(frozen=True, slots=True)
class Pose:
    """A pose in SE(2): position in cm, heading ``theta`` in rad.

    Parameters
    ----------
    x : float
        Position along the room's x axis (cm).
    y : float
        Position along the room's y axis (cm).
    theta : float
        Heading (rad), counter-clockwise from the x axis; 0 by default.

    Examples
    --------
    >>> Pose(1.5, 4.0).as_list()
    [1.5, 4.0, 0.0]
    """

    x: float
    y: float
    theta: float = 0.0

    def as_list(self) -> list[float]:
        """The pose as the JSON files write it.

        Returns
        -------
        list of float
            ``[x, y, theta]``.
        """
        return [self.x, self.y, self.theta]


Point = tuple[float, float]


@dataclass(frozen=True, slots=True)
class Obstacle:
    """A convex polygon object, its ``vertices`` in world coordinates at the initial state.

    The object's own frame has its origin at the polygon's centroid (its centre of mass:
    all objects have equal density, paper Sec. V), so its initial pose is
    ``Pose(cx, cy, 0)``.

    Parameters
    ----------
    name : str
        The object's name (``"o13"``), unique in its scenario.
    vertices : tuple of (float, float)
        The convex polygon's corners (cm) in world coordinates at the initial state,
        counter-clockwise or clockwise.
    movable : bool
        False for an object that cannot be pushed (a fixed object: it stops a push by
        termination rule (1), paper Sec. IV-B); True by default.

    Examples
    --------
    >>> box = Obstacle("o1", ((0.0, 0.0), (2.0, 0.0), (2.0, 1.0), (0.0, 1.0)))
    >>> box.centroid, box.area
    ((1.0, 0.5), 2.0)
    >>> box.placed(Pose(5.0, 5.0, 0.0))
    ((4.0, 4.5), (6.0, 4.5), (6.0, 5.5), (4.0, 5.5))
    """

    name: str
    vertices: tuple[Point, ...]
    movable: bool = True

    @property
    def centroid(self) -> Point:
        """The polygon's centroid (cm), the origin of the object's frame."""
        return polygon_centroid(self.vertices)

    @property
    def area(self) -> float:
        """The polygon's area (cm²)."""
        return abs(polygon_signed_area(self.vertices))

    @property
    def local_vertices(self) -> tuple[Point, ...]:
        """The vertices relative to the centroid (the body frame), in the order given.

        Keeping the order (clockwise stays clockwise) makes :meth:`placed` a rigid motion of
        :attr:`vertices`: vertex ``i`` of a plan file's ``final_obstacles`` is vertex ``i``
        of the scenario file. Every consumer (SAT tests, shapely, pymunk's hull) is
        indifferent to the orientation.
        """
        cx, cy = self.centroid
        return tuple((x - cx, y - cy) for x, y in self.vertices)

    def placed(self, pose: Pose) -> tuple[Point, ...]:
        """The polygon's world vertices when the object is at ``pose``.

        Parameters
        ----------
        pose
            The pose of the object's frame (its centroid, cm, and its rotation, rad).

        Returns
        -------
        tuple of (float, float)
            The corners (cm), in the order of :attr:`vertices`.
        """
        return place_points(self.local_vertices, pose)


@dataclass(frozen=True, slots=True)
class RobotSpec:
    """The robot (human-robot team) body: a ``length`` × ``width`` rectangle, length along θ.

    The defaults are the paper's rigid body (Sec. V); shrinking scales both sides
    (Sec. IV-A).

    Parameters
    ----------
    length : float
        Side along the heading (cm); 4.5 by default.
    width : float
        Side across the heading (cm); 2.25 by default.
    """

    length: float = 4.5
    width: float = 2.25


@dataclass(frozen=True, slots=True)
class PathSpec:
    """The straight path ``O_n`` of the straight-line planner (paper Sec. V).

    Parameters
    ----------
    length : float
        Length along the path (cm); 17.5 by default.
    width : float
        Width across it (cm); 1.5 by default.
    """

    length: float = 17.5
    width: float = 1.5


@dataclass(frozen=True, slots=True)
class PusherSpec:
    """The pusher ``O_g``: ``depth`` along the push direction, ``width`` across it.

    Parameters
    ----------
    depth : float
        Side along the push direction (cm); 1 by default (paper Sec. V).
    width : float
        Side across the push direction (cm); 4 by default.
    """

    depth: float = 1.0
    width: float = 4.0


Room = tuple[float, float, float, float]


@dataclass(frozen=True, slots=True)
class WorldState:
    """Poses of every object, in the scenario's object order (paper Sec. III: ``q``).

    Objects are stationary between pushes, so this is all a search node needs
    (design §3.1). States are frozen and hashable: searches use them as dictionary keys.

    Parameters
    ----------
    poses : tuple of Pose
        One pose per object of the scenario, in :attr:`Scenario.obstacles` order.
    """

    poses: tuple[Pose, ...]

    def replace(self, changes: Mapping[int, Pose]) -> WorldState:
        """A copy of this state with some objects moved.

        Parameters
        ----------
        changes
            New poses by object index (:meth:`Scenario.index` gives the index of a name).

        Returns
        -------
        WorldState
            The new state; this one is unchanged.

        Examples
        --------
        >>> q = WorldState((Pose(0, 0), Pose(1, 1)))
        >>> q.replace({1: Pose(2, 2)}).poses
        (Pose(x=0, y=0, theta=0.0), Pose(x=2, y=2, theta=0.0))
        """
        poses = list(self.poses)
        for i, p in changes.items():
            poses[i] = p
        return WorldState(tuple(poses))


@dataclass(frozen=True, slots=True)
class Scenario:
    """A NAMO problem instance (paper Sec. III).

    Parameters
    ----------
    name : str
        The scenario's name; plan, push and trace files refer to it.
    room : tuple of float
        The room ``R`` as ``(xmin, ymin, xmax, ymax)`` (cm).
    obstacles : tuple of Obstacle
        The objects ``O_1 … O_{n-1}`` at their initial poses.
    start : Pose
        The robot's start pose.
    goal : Pose
        The robot's goal pose.
    robot : RobotSpec
        The robot body (4.5 × 2.25 cm by default).
    path : PathSpec
        The straight path ``O_n`` (17.5 × 1.5 cm by default).
    pusher : PusherSpec
        The pusher ``O_g`` (1 × 4 cm by default).

    Examples
    --------
    >>> scene = Scenario("tiny", (0.0, 0.0, 10.0, 5.0),
    ...                  (Obstacle("o1", ((4.0, 2.0), (6.0, 2.0), (6.0, 4.0), (4.0, 4.0))),),
    ...                  Pose(1.0, 2.5), Pose(9.0, 2.5))
    >>> scene.names, scene.room_area, scene.clutter
    (('o1',), 50.0, 0.08)
    >>> scene.initial_state().poses
    (Pose(x=5.0, y=3.0, theta=0.0),)
    """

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
        """The object names, in the scenario's order."""
        return tuple(o.name for o in self.obstacles)

    def index(self, name: str) -> int:
        """Where the object named ``name`` is in :attr:`obstacles` (and in a state's poses).

        Parameters
        ----------
        name
            An object name, e.g. ``"o13"``.

        Returns
        -------
        int
            Its index.

        Raises
        ------
        KeyError
            If the scenario has no object of that name.
        """
        for i, o in enumerate(self.obstacles):
            if o.name == name:
                return i
        raise KeyError(name)

    def obstacle(self, name: str) -> Obstacle:
        """The object named ``name``.

        Parameters
        ----------
        name
            An object name, e.g. ``"o13"``.

        Returns
        -------
        Obstacle
            The object, with its initial vertices.

        Raises
        ------
        KeyError
            If the scenario has no object of that name.
        """
        return self.obstacles[self.index(name)]

    def initial_state(self) -> WorldState:
        """The state ``q_init``: every object at its centroid, rotation 0.

        Returns
        -------
        WorldState
            The initial poses, in object order.
        """
        return WorldState(tuple(Pose(*o.centroid, 0.0) for o in self.obstacles))

    def polygons(self, state: WorldState) -> list[tuple[Point, ...]]:
        """World vertices of every object at ``state``.

        Parameters
        ----------
        state
            A state of this scenario.

        Returns
        -------
        list of tuple of (float, float)
            One polygon per object, in object order (cm).
        """
        return [o.placed(p) for o, p in zip(self.obstacles, state.poses, strict=True)]

    @property
    def room_area(self) -> float:
        """The room's area (cm²)."""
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

    Parameters
    ----------
    object : str
        The name of the pushed object ``O_j``.
    angle : float
        The push direction φ (rad).
    max_distance : float or None
        The distance cap (cm) of termination rule (3); None: the simulation's default;
        ``math.inf``: no cap (reading ``push cap = none``, design §1.1).
    """

    object: str
    angle: float
    max_distance: float | None = None


PushStatus = Literal["cleared", "blocked", "infeasible", "capped"]


@dataclass(frozen=True, slots=True)
class Frame:
    """One animation frame of a push: the pusher's pose and the poses of moving objects.

    Parameters
    ----------
    t : float
        Time since the push started (s).
    pusher : Pose or None
        The pusher's pose, or None once it has been withdrawn (the settling phase).
    poses : tuple of (str, Pose)
        ``(name, pose)`` of every object the push has touched so far; the others keep
        their poses from before the push.
    """

    t: float
    pusher: Pose | None
    poses: tuple[tuple[str, Pose], ...]


@dataclass(frozen=True, slots=True)
class PushOutcome:
    """What a simulated push did (design §2.1).

    Parameters
    ----------
    push : Push
        The push that was simulated.
    status : str
        ``cleared`` (rule 2: the object left the region to clear), ``blocked`` (rule 1: an
        object hit a wall or an unpushable object), ``infeasible`` (the pusher could not be
        placed), ``capped`` (rule 3: the distance cap). Paper Sec. IV-B.
    distance : float
        How far the pusher travelled (cm): the paper's ``d``.
    state : WorldState
        The settled state after the push (every body stationary).
    blocking : str or None
        The blocking object: the first movable object the pushed one touched, ``"wall"``
        when a wall or fixed object stopped it before it touched any, or ``None``.
    moved : tuple of str
        Names of the objects that moved, the pushed one included.
    frames : tuple of Frame
        A few animation frames, in time order; empty for a push that never ran.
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
    """The shoelace area of a polygon: positive counter-clockwise, negative clockwise.

    Parameters
    ----------
    pts
        The corners (cm), in order.

    Returns
    -------
    float
        The signed area (cm²).

    Examples
    --------
    >>> polygon_signed_area([(0, 0), (2, 0), (2, 1), (0, 1)])
    2.0
    >>> polygon_signed_area([(0, 0), (0, 1), (2, 1), (2, 0)])
    -2.0
    """
    s = 0.0
    n = len(pts)
    for i in range(n):
        x0, y0 = pts[i]
        x1, y1 = pts[(i + 1) % n]
        s += x0 * y1 - x1 * y0
    return 0.5 * s


def polygon_centroid(pts: Sequence[Point]) -> Point:
    """The centroid of a simple polygon (its centre of mass at uniform density).

    Parameters
    ----------
    pts
        The corners (cm), in order, either orientation; the area must not be zero.

    Returns
    -------
    tuple of (float, float)
        ``(cx, cy)`` (cm).

    Examples
    --------
    >>> polygon_centroid([(0, 0), (2, 0), (2, 1), (0, 1)])
    (1.0, 0.5)
    """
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
    """Points of a body frame in world coordinates: rotate by ``pose.theta``, then translate.

    Parameters
    ----------
    local
        Points in the body frame (cm).
    pose
        The body frame's pose in the world.

    Returns
    -------
    tuple of (float, float)
        The points in world coordinates (cm), in the same order.

    Examples
    --------
    >>> place_points([(1.0, 0.0)], Pose(1.0, 1.0, math.pi / 2))
    ((1.0, 2.0),)
    """
    c, s = math.cos(pose.theta), math.sin(pose.theta)
    return tuple((pose.x + c * x - s * y, pose.y + s * x + c * y) for x, y in local)


def rectangle(center: Pose, length: float, width: float) -> tuple[Point, ...]:
    """Counter-clockwise corners of a ``length`` (along θ) × ``width`` rectangle.

    The robot body, the straight path ``O_n`` and the pusher ``O_g`` are all such
    rectangles.

    Parameters
    ----------
    center
        The rectangle's centre and heading.
    length
        Side along the heading (cm).
    width
        Side across the heading (cm).

    Returns
    -------
    tuple of (float, float)
        Four corners (cm), counter-clockwise, starting behind and to the right.

    Examples
    --------
    >>> rectangle(Pose(0.0, 0.0, 0.0), 4.0, 2.0)
    ((-2.0, -1.0), (2.0, -1.0), (2.0, 1.0), (-2.0, 1.0))
    """
    hl, hw = length / 2.0, width / 2.0
    return place_points(((-hl, -hw), (hl, -hw), (hl, hw), (-hl, hw)), center)


def convexity_problem(pts: Sequence[Point]) -> str | None:
    """Why ``pts`` is not a strictly convex simple polygon, or ``None`` if it is.

    Scenario files must hold convex objects (design §4.1); this says what is wrong with one
    that is not, in words a scenario error can carry.

    Parameters
    ----------
    pts
        The corners, counter-clockwise or clockwise.

    Returns
    -------
    str or None
        The problem (too few vertices, coinciding or collinear vertices, not convex,
        self-intersecting, zero area), or None for a valid convex polygon.

    Examples
    --------
    >>> convexity_problem([(0, 0), (1, 0), (1, 1)]) is None
    True
    >>> convexity_problem([(0, 0), (2, 0), (1, 1), (2, 2), (0, 2)])
    'polygon is not convex (it turns the other way at vertex 2)'
    """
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
    """True if two convex polygons overlap by more than a touch (separating-axis test).

    Parameters
    ----------
    a, b
        The two convex polygons' corners (cm).

    Returns
    -------
    bool
        True when no edge normal of either polygon separates them; polygons that only
        share an edge or a corner (within 1e-9 cm) do not overlap.

    Examples
    --------
    >>> square = rectangle(Pose(0, 0), 2, 2)
    >>> polygons_overlap(square, rectangle(Pose(1, 0), 2, 2))
    True
    >>> polygons_overlap(square, rectangle(Pose(2, 0), 2, 2))  # they share an edge
    False
    """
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
