"""The data of namo_edu: frozen dataclasses, and the errors that name the field.

Units, once for the whole package: lengths in **cm**, angles in **rad**, time in **s**.
The room's x axis is the 19 cm travel axis and y the 38 cm axis (design §1).

A *scenario* (paper Sec. III) is the room ``R``, the objects ``O_1 … O_{n-1}``, the robot
body, the straight path ``O_n``, the pusher ``O_g`` and the start and goal poses. A *world
state* ``q`` is the tuple of object poses; objects are stationary between pushes, so a
state is all a search node needs (design §3.1).

The polygon maths the objects use lives below, in :mod:`namo_edu.polygon` (re-exported
here); the JSON files of design §4 live above, in :mod:`namo_edu.files`. Every invalid
value raises a :class:`NamoError`, a :class:`ValueError` whose message is one line naming
the file, the field and the problem.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Literal

from .polygon import (
    AREA_EPS,
    Point,
    convexity_problem,
    place_points,
    polygon_centroid,
    polygon_signed_area,
    polygons_overlap,
    rectangle,
)

__all__ = [
    "AREA_EPS", "Frame", "NamoError", "Obstacle", "PathSpec", "Point", "Pose", "Push", "PushOutcome",
    "PushStatus", "PusherSpec", "RobotSpec", "Room", "Scenario", "ScenarioError", "WorldState",
    "convexity_problem", "place_points", "polygon_centroid", "polygon_signed_area", "polygons_overlap",
    "rectangle",
]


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

    Raised by :func:`~namo_edu.files.load_scenario` and
    :func:`~namo_edu.files.scenario_from_dict` for every invalid value of a
    ``namo-edu/scenario@1`` file (design §4.1), and by the scenario builders of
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
