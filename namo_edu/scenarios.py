"""Scenarios: the paper's experiment room and small teaching scenes.

:func:`paper_room` builds the room of the paper's experiments (Sec. V) as design §1
decides: a 19 × 38 cm room (x is the 19 cm travel axis), 20 squares of side
``√(c·A/20)`` for clutter ``c``, either on a 4 (x) × 5 (y) grid (``layout="grid"``), on
that grid with every square offset inside its cell in x and y (``layout="jittered"``), or
scattered at random without overlaps (``layout="scatter"``); start and goal poses drawn in
the first and last 2 cm of x (Sec. III) by :func:`sample_end_pose`. The layout and the
start/goal rule are readings of the paper (design §1.1).

:func:`fig3_scene` and :func:`fig4_scene` mirror the paper's Figs. 3 and 4: two objects on
the straight path, each cleared by one Level-1 push; and one object that cannot leave the
path until a second object has been moved (a Level-2 plan). :func:`level3_scene` goes one
level deeper: the object that blocks the blocking object must be moved first (a Level-3
plan).
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
import shapely

from .geometry import CollisionChecker, robot_bodies
from .model import Obstacle, Pose, Room, Scenario, ScenarioError, WorldState
from .polygon import polygons_overlap, rectangle
from .se2 import ZONE  # start/goal zones: the first and last 2 cm of x (Sec. III)

#: The clutter levels of the paper's experiments (Sec. V, Table I), as fractions.
PAPER_CLUTTER = (0.18, 0.37, 0.43, 0.49, 0.56)
#: The paper's room (Sec. V), 19 cm along x (the travel axis) by 38 cm along y (design §1).
PAPER_ROOM: Room = (0.0, 0.0, 19.0, 38.0)
GAP = 0.02  # smallest gap between objects, and between objects and walls (cm)

Layout = Literal["grid", "scatter", "jittered"]
#: The layouts of :func:`paper_room` (reading ``layout``, design §1.1), today's first.
LAYOUTS: tuple[Layout, ...] = ("grid", "scatter", "jittered")
StartGoal = Literal["free", "room"]
#: The start/goal rules of :func:`sample_end_pose` (reading ``start / goal``, design §1.1).
START_GOAL_RULES: tuple[StartGoal, ...] = ("free", "room")
Zone = Literal["start", "goal"]
#: A jittered grid's amplitude when ``paper_room(layout="jittered", jitter=None)``.
DEFAULT_JITTER = 0.5


def square_side(clutter: float, n_objects: int = 20, room: Room = PAPER_ROOM) -> float:
    """Side of each of ``n_objects`` equal squares covering ``clutter`` of the room.

    Design §1: side = √(c·A/20), A the room's area (paper Sec. V).

    Parameters
    ----------
    clutter
        Object area / room area, a fraction.
    n_objects
        How many squares share that area.
    room
        ``(xmin, ymin, xmax, ymax)`` (cm); the paper's 19 × 38 cm room by default.

    Returns
    -------
    float
        The side (cm).

    Examples
    --------
    >>> [round(square_side(c), 2) for c in PAPER_CLUTTER]
    [2.55, 3.65, 3.94, 4.21, 4.5]
    """
    x0, y0, x1, y1 = room
    return math.sqrt(clutter * (x1 - x0) * (y1 - y0) / n_objects)


#: The room generator's layout and start/goal rule when none is given: those of the package's
#: default reading (:data:`namo_edu.readings.DEFAULT`, which is built from them).
DEFAULT_LAYOUT: Layout = "scatter"
DEFAULT_START_GOAL: StartGoal = "free"


def paper_room(
    clutter: float = 0.37,
    seed: int = 0,
    *,
    layout: Layout | None = None,
    jitter: float | tuple[float, float] | None = None,
    rotation: float = 0.0,
    start_goal: StartGoal | None = None,
    name: str | None = None,
) -> Scenario:
    """The paper's experiment room (Sec. V) at ``clutter`` (object area / room area).

    Parameters
    ----------
    clutter
        Fraction of the room covered by the 20 squares, in (0, 0.6].
    seed
        Seeds every random choice (jitter, rotation, scatter, start and goal).
    layout
        Reading ``layout`` of design §1.1, for the paper's "20 squares that are near evenly
        distributed throughout the room" (Sec. V); None: :data:`DEFAULT_LAYOUT`, the
        default reading's (:data:`namo_edu.readings.DEFAULT`). ``"grid"``: one square per cell of a
        4 (x) × 5 (y) grid, offset inside its cell by ``jitter`` (fractions of the cell's
        slack in x and y). The default jitters x by half the slack and keeps the rows
        aligned: the free bands between rows then turn the full-size body at 18 % only, the
        paper's RRT-Connect column (design §1), and a square keeps enough room from a side
        wall for the 4 cm pusher to push it along the wall. ``"jittered"``: the same grid,
        each square offset uniformly inside its cell by the amplitude ``jitter`` = A in
        both x and y (A = 0: the aligned grid; A = 1: a square may go anywhere in its cell);
        by default A = 0.5. ``"scatter"``: the grid shaken at random (Monte-Carlo moves that
        keep every square inside the room and off the others), so no straight band stays
        free.
    jitter
        How far a square may be offset at random inside its grid cell, as fractions in
        [0, 1] of the cell's slack: a number A means (A, A); a pair means (x, y). None:
        the layout's default — ``(0.5, 0.0)`` for ``"grid"`` and ``"scatter"`` (whose
        shaking starts from that grid), ``(0.5, 0.5)`` for ``"jittered"``.
    rotation
        Each square turns by a uniform angle in ``[-rotation, rotation]`` (rad).
    start_goal
        Reading ``start / goal`` of design §1.1, the rule of :func:`sample_end_pose`
        (None: :data:`DEFAULT_START_GOAL`, the default reading's):
        ``"free"``, a pose whose full-size body touches no object where one exists (else
        one whose centre is free); ``"room"``, any pose whose body fits in the room (Sec.
        III: "only valid if … the rigid body … fits within the rectangle").
    name
        The scenario's name; by default ``paper_room-<layout>-c<clutter %>-s<seed>``.

    Returns
    -------
    Scenario
        The room with squares ``o1`` … ``o20``, a start pose in the first 2 cm of x and a
        goal pose in the last 2 cm (paper Sec. III), drawn by ``start_goal``'s rule.

    Raises
    ------
    ScenarioError
        For ``clutter`` outside (0, 0.6], an unknown ``layout`` or ``start_goal``,
        ``jitter`` outside [0, 1], ``rotation`` outside [0, π], or a room where no start or
        goal pose fits the body.

    Examples
    --------
    >>> scene = paper_room(0.37, seed=1)
    >>> len(scene.obstacles), round(scene.clutter, 3)
    (20, 0.37)
    >>> aligned = paper_room(0.37, seed=1, layout="jittered", jitter=0.0)
    >>> sorted({round(o.centroid[0], 6) for o in aligned.obstacles})  # the cell centres
    [2.375, 7.125, 11.875, 16.625]
    """
    if not 0.0 < clutter <= 0.6:
        raise ScenarioError("paper_room", "clutter", f"must be in (0, 0.6], got {clutter!r}")
    layout = DEFAULT_LAYOUT if layout is None else layout
    start_goal = DEFAULT_START_GOAL if start_goal is None else start_goal
    if layout not in LAYOUTS:
        raise ScenarioError("paper_room", "layout",
                            f"must be one of {', '.join(LAYOUTS)}, got {layout!r}")
    jx, jy = _jitter_pair(jitter, layout)
    if not 0.0 <= rotation <= math.pi:
        raise ScenarioError("paper_room", "rotation", f"must be in [0, π], got {rotation!r}")
    if start_goal not in START_GOAL_RULES:
        raise ScenarioError("paper_room", "start_goal",
                            f"must be one of {', '.join(START_GOAL_RULES)}, got {start_goal!r}")
    rng = np.random.default_rng(seed)
    room = PAPER_ROOM
    x0, y0, x1, y1 = room
    side = square_side(clutter)
    nx, ny = 4, 5
    cw, ch = (x1 - x0) / nx, (y1 - y0) / ny
    centers: list[list[float]] = []
    angles: list[float] = []
    for j in range(ny):
        for i in range(nx):
            ang = float(rng.uniform(-rotation, rotation)) if rotation else 0.0
            ext = _half_extent(side, ang)
            sx = max(0.0, cw / 2 - ext - GAP) * jx
            sy = max(0.0, ch / 2 - ext - GAP) * jy
            if ext + GAP > min(cw, ch) / 2:
                ang, ext, sx, sy = 0.0, side / 2, 0.0, 0.0  # a turned square would leave its cell
            cx = x0 + (i + 0.5) * cw + float(rng.uniform(-sx, sx))
            cy = y0 + (j + 0.5) * ch + float(rng.uniform(-sy, sy))
            centers.append([cx, cy])
            angles.append(ang)
    if layout == "scatter":
        _scatter(centers, angles, side, room, rng)
    obstacles = tuple(
        Obstacle(f"o{k + 1}", rectangle(Pose(c[0], c[1], a), side, side))
        for k, (c, a) in enumerate(zip(centers, angles, strict=True))
    )
    tag = name or f"paper_room-{layout}-c{round(clutter * 100)}-s{seed}"
    probe = Scenario(tag, room, obstacles, Pose(0, 0), Pose(0, 0))
    state = probe.initial_state()
    start = sample_end_pose(probe, state, rng, "start", start_goal)
    goal = sample_end_pose(probe, state, rng, "goal", start_goal)
    return Scenario(tag, room, obstacles, start, goal)


def _jitter_pair(jitter: float | tuple[float, float] | None, layout: str) -> tuple[float, float]:
    """``paper_room``'s ``jitter`` as (x, y) fractions, checked."""
    if jitter is None:
        return (DEFAULT_JITTER, DEFAULT_JITTER) if layout == "jittered" else (0.5, 0.0)
    if isinstance(jitter, int | float) and not isinstance(jitter, bool):
        pair = (float(jitter), float(jitter))
    elif (isinstance(jitter, tuple | list) and len(jitter) == 2
          and all(isinstance(v, int | float) and not isinstance(v, bool) for v in jitter)):
        pair = (float(jitter[0]), float(jitter[1]))
    else:
        raise ScenarioError("paper_room", "jitter", f"must be a number or an (x, y) pair, got {jitter!r}")
    if not all(0.0 <= v <= 1.0 for v in pair):
        raise ScenarioError("paper_room", "jitter", f"fractions must be in [0, 1], got {jitter!r}")
    return pair


def _half_extent(side: float, angle: float) -> float:
    return 0.5 * side * (abs(math.cos(angle)) + abs(math.sin(angle)))


def _scatter(
    centers: list[list[float]], angles: list[float], side: float, room: Room,
    rng: np.random.Generator, sweeps: int = 150,
) -> None:
    """Shake the squares: random moves accepted when they keep clear of walls and others."""
    x0, y0, x1, y1 = room
    ext = [_half_extent(side, a) for a in angles]
    polys = [rectangle(Pose(c[0], c[1], a), side, side) for c, a in zip(centers, angles, strict=True)]
    n = len(centers)
    step = 0.5 * (x1 - x0)
    for sweep in range(sweeps):
        scale = step * (1.0 - sweep / sweeps) + 0.05
        for k in rng.permutation(n):
            dx, dy = rng.uniform(-scale, scale, size=2)
            cx, cy = centers[k][0] + dx, centers[k][1] + dy
            e = ext[k] + GAP
            if not (x0 + e <= cx <= x1 - e and y0 + e <= cy <= y1 - e):
                continue
            cand = rectangle(Pose(cx, cy, angles[k]), side + 2 * GAP, side + 2 * GAP)
            if any(
                abs(cx - centers[m][0]) < ext[k] + ext[m] + GAP
                and abs(cy - centers[m][1]) < ext[k] + ext[m] + GAP
                and polygons_overlap(cand, polys[m])
                for m in range(n) if m != k
            ):
                continue
            centers[k] = [float(cx), float(cy)]
            polys[k] = rectangle(Pose(cx, cy, angles[k]), side, side)


def sample_end_pose(
    scene: Scenario, state: WorldState, rng: np.random.Generator, zone: Zone,
    rule: StartGoal = "free",
) -> Pose:
    """A start or goal pose drawn in its zone: x in the first (start) or last (goal) 2 cm.

    Paper Sec. III: "The start and goal position are sampled with the bounds of the
    rectangle (the room). The samples are allowed anywhere on the y-axis, however only
    within the first 2 cm (start positions) and the last 2 cm of the x-axis (goal
    positions). Also the sample is only valid if … the rigid body (for the minimal
    collision planner) fits within the rectangle." Any heading θ. The pose's centre lies in
    the zone, and the full-size robot body at the pose lies inside the room. Planners may
    call this once per footprint sample (reading ``endpoints = sampled``, design §1.1).

    Parameters
    ----------
    scene
        The room and the robot's size (and the objects, for ``"free"``).
    state
        The object poses the ``"free"`` rule keeps clear of.
    rng
        The random generator; every draw advances it.
    zone
        ``"start"`` (x in the first 2 cm) or ``"goal"`` (x in the last 2 cm).
    rule
        Reading ``start / goal`` (design §1.1). ``"free"``: prefer a pose whose full-size
        body touches no object; where none exists, look around the poses that overlap
        least, else take one whose centre is free (the rooms of :func:`paper_room` so far).
        ``"room"``: the paper's words and nothing else — a pose drawn uniformly among those
        whose body fits in the room. Its body may overlap objects, and even its centre may
        lie inside one: the minimal collision planner counts the objects under the
        full-size body at the start and goal as part of its footprint and pushes them off;
        a planner that cannot push (``rrt``) fails from such a pose, as it would in the
        paper.

    Returns
    -------
    Pose
        The pose (cm, rad).

    Raises
    ------
    ScenarioError
        For an unknown ``zone`` or ``rule``, a state of another scenario, or a room where
        no pose in the zone fits the body.

    Examples
    --------
    >>> scene = fig3_scene()
    >>> rng = np.random.default_rng(0)
    >>> q = sample_end_pose(scene, scene.initial_state(), rng, "goal", "room")
    >>> bool(17.0 <= q.x <= 19.0)
    True
    """
    if zone not in ("start", "goal"):
        raise ScenarioError(scene.name, "zone", f"must be 'start' or 'goal', got {zone!r}")
    if rule not in START_GOAL_RULES:
        raise ScenarioError(scene.name, "start_goal",
                            f"must be one of {', '.join(START_GOAL_RULES)}, got {rule!r}")
    if len(state.poses) != len(scene.obstacles):
        raise ScenarioError(scene.name, "state", f"has {len(state.poses)} poses for "
                            f"{len(scene.obstacles)} objects")
    x0, _, x1, _ = scene.room
    xlo, xhi = (x0, x0 + ZONE) if zone == "start" else (x1 - ZONE, x1)
    if rule == "free":
        return _free_end_pose(scene, state, rng, xlo, xhi)
    return _room_end_pose(scene, rng, xlo, xhi)


def _room_end_pose(
    scene: Scenario, rng: np.random.Generator, xlo: float, xhi: float, batch: int = 512,
    batches: int = 200,
) -> Pose:
    """The ``"room"`` rule of :func:`sample_end_pose`: uniform over the poses that fit.

    Rejection sampling: x uniform in [xlo, xhi], y uniform across the room, θ uniform in
    [−π, π); the first pose whose body lies inside the room is taken, so the pose is
    uniform over the valid set.
    """
    x0, y0, x1, y1 = scene.room
    r = scene.robot
    grid = np.linspace(-math.pi, math.pi, 3601)
    gx = 0.5 * (r.length * np.abs(np.cos(grid)) + r.width * np.abs(np.sin(grid)))
    gy = 0.5 * (r.length * np.abs(np.sin(grid)) + r.width * np.abs(np.cos(grid)))
    if not np.any((np.maximum(xlo, x0 + gx) <= np.minimum(xhi, x1 - gx)) & (2 * gy <= y1 - y0)):
        raise ScenarioError(scene.name, "start/goal", "no pose in the zone fits the robot in the room")
    for _ in range(batches):
        xs = rng.uniform(xlo, xhi, size=batch)
        ys = rng.uniform(y0, y1, size=batch)
        th = rng.uniform(-math.pi, math.pi, size=batch)
        c, s = np.abs(np.cos(th)), np.abs(np.sin(th))
        ex = 0.5 * (r.length * c + r.width * s)
        ey = 0.5 * (r.length * s + r.width * c)
        fits = np.flatnonzero((xs - ex >= x0) & (xs + ex <= x1) & (ys - ey >= y0) & (ys + ey <= y1))
        if fits.size:
            k = fits[0]
            return Pose(float(xs[k]), float(ys[k]), float(th[k]))
    raise ScenarioError(scene.name, "start/goal", "no pose in the zone fits the robot in the room")


def _free_end_pose(
    scene: Scenario, state: WorldState, rng: np.random.Generator, xlo: float, xhi: float,
    batch: int = 4000, batches: int = 25,
) -> Pose:
    """The ``"free"`` rule of :func:`sample_end_pose`, for x in [xlo, xhi].

    Prefers a pose whose full-size body touches no object; where none exists, one whose
    centre is free (design §1). Headings are drawn only where the body can fit in the zone
    (near a wall only a roughly upright body does), in batches until a free pose turns up.
    """
    x0, y0, x1, y1 = scene.room
    r = scene.robot
    grid = np.linspace(-math.pi, math.pi, 3601)[:-1]
    ex_grid = 0.5 * (r.length * np.abs(np.cos(grid)) + r.width * np.abs(np.sin(grid)))
    lo = np.maximum(xlo, x0 + ex_grid)
    hi = np.minimum(xhi, x1 - ex_grid)
    ok = np.flatnonzero(hi >= lo)
    if ok.size == 0:
        raise ScenarioError(scene.name, "start/goal", "no pose in the zone fits the robot in the room")
    checker = CollisionChecker(scene, state)
    objects = shapely.union_all([shapely.Polygon(v) for v in scene.polygons(state)])
    fallback: list[tuple[float, float, float]] = []
    for _ in range(batches):
        k = ok[rng.integers(ok.size, size=batch)]
        th = grid[k] + rng.uniform(0.0, grid[1] - grid[0], size=batch)
        c, s = np.abs(np.cos(th)), np.abs(np.sin(th))
        ex = 0.5 * (r.length * c + r.width * s)
        ey = 0.5 * (r.length * s + r.width * c)
        xmin = np.maximum(xlo, x0 + ex)
        xs = rng.uniform(xmin, np.maximum(np.minimum(xhi, x1 - ex), xmin))
        ys = rng.uniform(y0 + ey, np.maximum(y1 - ey, y0 + ey))
        q = np.column_stack([xs, ys, th])
        fits = (xs - ex >= x0) & (xs + ex <= x1) & (ys - ey >= y0) & (ys + ey <= y1)
        free = np.flatnonzero(fits & ~checker.collides(q, r.length, r.width))
        if free.size:
            x, y, t = q[free[0]]
            return Pose(float(x), float(y), float(t))
        if len(fallback) < 2000:
            centre = np.flatnonzero(fits & ~checker.collides(q, 0.0, 0.0))
            fallback.extend((float(q[k, 0]), float(q[k, 1]), float(q[k, 2]))
                            for k in centre[: 2000 - len(fallback)])
    if fallback:
        # No free body found: look around the poses that overlap least (free poses can be
        # rare, in small pockets); else the pose whose centre is free that overlaps least.
        bodies = robot_bodies([Pose(*f) for f in fallback], r)
        areas = shapely.area(shapely.intersection(bodies, objects))
        order = np.argsort(areas, kind="stable")
        for k in order[:50]:
            q = np.asarray(fallback[int(k)]) + rng.normal(0.0, [0.3, 0.3, 0.08], size=(400, 3))
            c, s_ = np.abs(np.cos(q[:, 2])), np.abs(np.sin(q[:, 2]))
            ex = 0.5 * (r.length * c + r.width * s_)
            ey = 0.5 * (r.length * s_ + r.width * c)
            fits = (q[:, 0] >= xlo) & (q[:, 0] <= xhi) & (q[:, 0] - ex >= x0) & (q[:, 0] + ex <= x1)
            fits &= (q[:, 1] - ey >= y0) & (q[:, 1] + ey <= y1)
            free = np.flatnonzero(fits & ~checker.collides(q, r.length, r.width))
            if free.size:
                x, y, t = q[free[0]]
                return Pose(float(x), float(y), float(t))
        return Pose(*fallback[int(order[0])])
    raise ScenarioError(scene.name, "start/goal", "no pose in the zone fits the robot in the room")


def _square(name: str, cx: float, cy: float, side: float, movable: bool = True) -> Obstacle:
    return Obstacle(name, rectangle(Pose(cx, cy, 0.0), side, side), movable)


def fig3_scene() -> Scenario:
    """Two objects, o13 and o11, on the straight path; each leaves it with one push (Fig. 3).

    o12 on the floor and o14 under the ceiling make every path that misses o13 and o11
    run over an object that cannot be pushed off it (no room for the pusher behind it).

    Returns
    -------
    Scenario
        A 19 × 8 cm room with four movable squares; start and goal face up (+y), 1.5 cm
        from the side walls.

    Examples
    --------
    >>> [o.name for o in fig3_scene().obstacles]
    ['o11', 'o12', 'o13', 'o14']
    """
    room: Room = (0.0, 0.0, 19.0, 8.0)
    obstacles = (
        _square("o11", 12.5, 4.0, 2.5),
        _square("o12", 9.25, 1.05, 2.0),
        _square("o13", 6.0, 4.0, 2.5),
        _square("o14", 9.25, 6.95, 2.0),
    )
    up = math.pi / 2
    return Scenario("fig3", room, obstacles, Pose(1.5, 4.0, up), Pose(17.5, 4.0, up))


def fig4_scene() -> Scenario:
    """o13 lies on the path and cannot leave it until o14 is moved: a Level-2 plan (Fig. 4).

    o13 sits under the tall o14, which sits under the ceiling: every push that could take
    o13 off the path stops when o14 hits the ceiling (o14 blocks it). Pushing o14 aside
    first — Level 2 — frees the way. Two fixed shelves (they cannot be pushed) keep the
    straight path low, through o13.

    Returns
    -------
    Scenario
        A 19 × 8 cm room with the movable o13 and o14 and the fixed ``shelf1`` and
        ``shelf2``.

    Examples
    --------
    >>> [(o.name, o.movable) for o in fig4_scene().obstacles]
    [('o13', True), ('o14', True), ('shelf1', False), ('shelf2', False)]
    """
    room: Room = (0.0, 0.0, 19.0, 8.0)
    obstacles = (
        _square("o13", 9.5, 2.35, 2.5),
        Obstacle("o14", rectangle(Pose(9.5, 5.8, 0.0), 2.5, 4.2)),
        Obstacle("shelf1", ((0.02, 3.5), (4.5, 3.5), (4.5, 7.98), (0.02, 7.98)), movable=False),
        Obstacle("shelf2", ((14.5, 3.5), (18.98, 3.5), (18.98, 7.98), (14.5, 7.98)), movable=False),
    )
    up = math.pi / 2
    return Scenario("fig4", room, obstacles, Pose(1.5, 2.25, up), Pose(17.5, 2.25, up))


def level3_scene() -> Scenario:
    """o21 leaves the path only after o23, then o22, have moved: a Level-3 plan (Sec. IV-B).

    The means-end chain of Fig. 4 (Sec. IV-B), one level deeper:

    * **Level 1.** o21 lies on the straight path and can leave it only upwards (+y), into
      the column above it, where the tall o22 stands under the fixed lid ``shelf3``: the
      push stops as soon as o22 meets the lid, and o22 is the blocking object.
    * **Level 2.** Back at the initial state, o22 must leave the region o21 would sweep.
      The pusher fits only on its right (the 1.3 cm left by ``shelf2``; on its left the
      plank o23 is in the way), so o22 can only be pushed left — and its top meets o23,
      which rests 0.1 cm from ``shelf1``: the push stops at once, and o23 is the blocking
      object. Searched to Level 2, the room has no plan.
    * **Level 3.** Back at the initial state again, o23 is pushed up out of the strip o22
      would sweep to the left. o22 is retried and slides left, out of o21's column
      (pushed right, it stops at ``shelf2`` after 1.3 cm); o21 is retried and rises off
      the path.

    The search records the retries at the chain's level, so the plan is three Level-3
    pushes: o23 at 90°, then o22 at 180°, then o21 at 90° (found at IDBFS depth 3 with the
    paper's settings); almost every other push leaves the pusher no room. o22 is 4 cm tall,
    the pusher's width, so the pusher that slides it left passes above o21 and under the
    lid. The fixed shelves keep every straight path low, through o21 alone, and leave the
    start and goal bodies free.

    Returns
    -------
    Scenario
        A 19 × 8 cm room with the movable o21, o22 and o23 and the fixed ``shelf1``,
        ``shelf2`` and ``shelf3``; start and goal face up (+y), 1.5 cm from the side walls.

    Examples
    --------
    >>> [(o.name, o.movable) for o in level3_scene().obstacles]  # doctest: +NORMALIZE_WHITESPACE
    [('o21', True), ('o22', True), ('o23', True),
     ('shelf1', False), ('shelf2', False), ('shelf3', False)]
    """
    room: Room = (0.0, 0.0, 19.0, 8.0)
    obstacles = (
        Obstacle("o21", rectangle(Pose(10.0, 2.1, 0.0), 2.5, 2.0)),
        Obstacle("o22", rectangle(Pose(10.0, 5.2, 0.0), 2.5, 4.0)),
        Obstacle("o23", rectangle(Pose(6.5, 7.0, 0.0), 4.1, 0.4)),
        Obstacle("shelf1", ((2.75, 3.2), (4.35, 3.2), (4.35, 7.98), (2.75, 7.98)), movable=False),
        Obstacle("shelf2", ((12.55, 3.2), (16.25, 3.2), (16.25, 7.98), (12.55, 7.98)), movable=False),
        Obstacle("shelf3", ((8.75, 7.3), (11.25, 7.3), (11.25, 7.98), (8.75, 7.98)), movable=False),
    )
    up = math.pi / 2
    return Scenario("level3", room, obstacles, Pose(1.5, 2.25, up), Pose(17.5, 2.25, up))


#: The teaching scenes by name (``namo-edu scenario --scene``).
TEACHING_SCENES = {"fig3": fig3_scene, "fig4": fig4_scene, "level3": level3_scene}
