"""Geometry: footprints, overlaps, swept regions and a vectorised collision check.

Everything here is plain shapely and numpy; nothing knows about physics or planners.

* **footprint** — the region the robot needs clear (paper Sec. IV-B): the straight path
  rectangle ``O_n`` (:func:`straight_path`), or the full-size body swept along the poses
  of a path (:func:`swept_body`).
* :func:`overlapping` — which objects overlap a footprint; a sub-goal succeeds when this
  count goes down (Sec. IV-C).
* :func:`push_sweep` — the region an object would sweep when pushed along φ until it
  leaves the footprint: the Level-2 goal of its blocking objects (Sec. IV-B).
* :class:`CollisionChecker` — many robot poses against all objects and the walls at
  once, by the separating-axis test in numpy.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence

import numpy as np
import shapely
from numpy.typing import NDArray
from shapely.geometry import Polygon
from shapely.geometry.base import BaseGeometry

from .model import PathSpec, Pose, RobotSpec, Room, Scenario, WorldState
from .polygon import AREA_EPS, Point, polygon_signed_area, rectangle

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]


def polygon(vertices: Sequence[Point]) -> Polygon:
    """A shapely polygon of an object's (or any) vertices.

    Parameters
    ----------
    vertices
        The corners (cm), in order.

    Returns
    -------
    shapely.Polygon
        The polygon.

    Examples
    --------
    >>> polygon([(0, 0), (2, 0), (2, 1)]).area
    1.0
    """
    return Polygon(vertices)


def room_polygon(room: Room) -> Polygon:
    """The room ``R`` as a shapely box.

    Parameters
    ----------
    room
        ``(xmin, ymin, xmax, ymax)`` (cm).

    Returns
    -------
    shapely.Polygon
        The room's rectangle.

    Examples
    --------
    >>> room_polygon((0.0, 0.0, 19.0, 38.0)).area
    722.0
    """
    x0, y0, x1, y1 = room
    return shapely.box(x0, y0, x1, y1)


def robot_body(pose: Pose, robot: RobotSpec, scale: float = 1.0) -> Polygon:
    """The robot rectangle at ``pose``; ``scale`` multiplies both sides (shrinking, Sec. IV-A).

    Parameters
    ----------
    pose
        The body's centre and heading; its length lies along the heading.
    robot
        The full-size body.
    scale
        Multiplies both sides: the area shrinks by ``scale²`` (one shrink step is
        ``scale = √0.9``).

    Returns
    -------
    shapely.Polygon
        The body's rectangle.

    Examples
    --------
    >>> robot_body(Pose(0.0, 0.0, 0.0), RobotSpec()).area  # 4.5 × 2.25 cm
    10.125
    >>> round(robot_body(Pose(0.0, 0.0, 0.0), RobotSpec(), math.sqrt(0.9)).area, 4)
    9.1125
    """
    return Polygon(rectangle(pose, robot.length * scale, robot.width * scale))


def straight_path(center: Point, angle: float, path: PathSpec) -> Polygon:
    """The straight path footprint ``O_n``: a ``path.length`` × ``path.width`` rectangle.

    Parameters
    ----------
    center
        The path's centre (cm).
    angle
        The direction of its length (rad).
    path
        Its size.

    Returns
    -------
    shapely.Polygon
        The footprint the straight-line planner clears (paper Sec. IV-B).

    Examples
    --------
    >>> straight_path((9.5, 4.0), 0.0, PathSpec()).bounds
    (0.75, 3.25, 18.25, 4.75)
    """
    return Polygon(rectangle(Pose(center[0], center[1], angle), path.length, path.width))


def path_ends(center: Point, angle: float, path: PathSpec) -> tuple[Pose, Pose]:
    """Start and goal ends of a straight path (on its centre line).

    Parameters
    ----------
    center
        The path's centre (cm).
    angle
        The direction of its length (rad), from the start end to the goal end.
    path
        Its size.

    Returns
    -------
    tuple of (Pose, Pose)
        The start end and the goal end, both heading along ``angle``.

    Examples
    --------
    >>> path_ends((9.5, 4.0), 0.0, PathSpec())
    (Pose(x=0.75, y=4.0, theta=0.0), Pose(x=18.25, y=4.0, theta=0.0))
    """
    h = path.length / 2.0
    c, s = math.cos(angle), math.sin(angle)
    return (
        Pose(center[0] - c * h, center[1] - s * h, angle),
        Pose(center[0] + c * h, center[1] + s * h, angle),
    )


def swept_body(poses: Iterable[Pose], robot: RobotSpec, scale: float = 1.0) -> BaseGeometry:
    """Union of the robot body over ``poses``: the footprint of a path (Sec. IV-A).

    The minimal collision planner clears this footprint, swept by the full-size body along
    the poses of a path the shrunk body found. The poses must be dense enough for the
    union to cover the motion between them (``planners.densify``).

    Parameters
    ----------
    poses
        The path's poses.
    robot
        The body.
    scale
        Multiplies both sides of the body (1: full size).

    Returns
    -------
    shapely.geometry.base.BaseGeometry
        A polygon (or multipolygon, for poses far apart); empty for no poses.

    Examples
    --------
    >>> swept_body([Pose(0.0, 0.0, 0.0), Pose(1.0, 0.0, 0.0)], RobotSpec()).area  # 5.5 × 2.25
    12.375
    """
    return shapely.union_all(robot_bodies(poses, robot, scale))


def robot_bodies(poses: Iterable[Pose], robot: RobotSpec, scale: float = 1.0) -> NDArray[np.object_]:
    """The robot body at each of ``poses``, made all at once: :func:`robot_body` of each.

    Every corner is computed as :func:`robot_body` computes it, so the polygons are the
    same, bit for bit.

    Parameters
    ----------
    poses
        The poses.
    robot
        The body.
    scale
        Multiplies both sides of the body (1: full size).

    Returns
    -------
    numpy.ndarray of shapely.Polygon
        One polygon per pose, in order.

    Examples
    --------
    >>> [b.area for b in robot_bodies([Pose(0.0, 0.0, 0.0), Pose(3.0, 1.0, 0.5)], RobotSpec())]
    [10.125, 10.125]
    """
    poses = list(poses)
    if not poses:
        return np.empty(0, dtype=object)
    hl, hw = robot.length * scale / 2.0, robot.width * scale / 2.0
    lx, ly = np.array([-hl, hl, hl, -hl]), np.array([-hw, -hw, hw, hw])
    c = np.array([math.cos(p.theta) for p in poses])[:, None]
    s = np.array([math.sin(p.theta) for p in poses])[:, None]
    x0 = np.array([p.x for p in poses])[:, None]
    y0 = np.array([p.y for p in poses])[:, None]
    corners = np.stack([x0 + c * lx - s * ly, y0 + s * lx + c * ly], axis=-1)
    return np.asarray(shapely.polygons(corners))


def overlap_area(a: BaseGeometry, b: BaseGeometry) -> float:
    """The area (cm²) of the intersection of two regions.

    Parameters
    ----------
    a, b
        Two shapely geometries.

    Returns
    -------
    float
        The area they share; 0 for regions that only touch.

    Examples
    --------
    >>> overlap_area(shapely.box(0, 0, 2, 2), shapely.box(1, 1, 3, 3))
    1.0
    """
    return float(a.intersection(b).area)


def shares_area(region: BaseGeometry, poly: BaseGeometry) -> bool:
    """True when ``region`` and ``poly`` share more than :data:`~namo_edu.polygon.AREA_EPS` of area.

    The same answer as ``overlap_area(region, poly) > AREA_EPS``, computed cheaply where
    it can be: no overlap is built for a ``poly`` disjoint from the region or inside it
    (both are fast tests on a prepared region); only one that crosses its boundary gets
    the intersection.

    Parameters
    ----------
    region
        A region, ideally prepared (``shapely.prepare``).
    poly
        A polygon, e.g. an object.

    Returns
    -------
    bool

    Examples
    --------
    >>> region = shapely.box(0, 0, 4, 4)
    >>> [shares_area(region, shapely.box(*b)) for b in ((1, 1, 2, 2), (3, 3, 5, 5), (4, 0, 5, 1))]
    [True, True, False]
    """
    if not region.intersects(poly):
        return False
    if region.contains(poly):
        return bool(poly.area > AREA_EPS)
    return overlap_area(region, poly) > AREA_EPS


def overlapping(scenario: Scenario, state: WorldState, region: BaseGeometry) -> tuple[str, ...]:
    """Names of the objects whose overlap with ``region`` exceeds :data:`~namo_edu.polygon.AREA_EPS`.

    With a footprint as ``region`` these are the sub-goals; a sub-goal succeeds when their
    number goes down (paper Sec. IV-C).

    Parameters
    ----------
    scenario
        The scenario.
    state
        The object poses.
    region
        The region, e.g. a footprint; it is prepared in place for fast repeated tests.

    Returns
    -------
    tuple of str
        The names, in object order.

    Examples
    --------
    >>> from namo_edu import scenarios
    >>> scene = scenarios.fig3_scene()
    >>> overlapping(scene, scene.initial_state(), straight_path((9.5, 4.0), 0.0, scene.path))
    ('o11', 'o13')
    """
    shapely.prepare(region)
    out = []
    for obstacle, verts in zip(scenario.obstacles, scenario.polygons(state), strict=True):
        if shares_area(region, Polygon(verts)):
            out.append(obstacle.name)
    return tuple(out)


def swept_region(polygons: Iterable[Sequence[Point]]) -> BaseGeometry:
    """Convex hull of an object's poses along a straight push: the region it swept.

    Parameters
    ----------
    polygons
        The object's polygon at two or more poses along the push (a translation, so the
        hull of the first and last is the whole sweep).

    Returns
    -------
    shapely.geometry.base.BaseGeometry
        The convex hull of all their vertices.

    Examples
    --------
    >>> swept_region([[(0, 0), (1, 0), (1, 1), (0, 1)], [(3, 0), (4, 0), (4, 1), (3, 1)]]).area
    4.0
    """
    pts = [p for poly in polygons for p in poly]
    return shapely.MultiPoint(pts).convex_hull


def clearing_distance(
    vertices: Sequence[Point], angle: float, region: BaseGeometry, cap: float
) -> float:
    """How far the polygon must translate along ``angle`` to leave ``region`` (≤ ``cap``).

    Steps forward to the first sample clear of the region (a footprint need not be
    convex), then bisects; the answer is within about 1e-9 of the true distance.

    Parameters
    ----------
    vertices
        The polygon (cm).
    angle
        The direction of translation (rad).
    region
        The region to leave.
    cap
        The longest distance considered (cm).

    Returns
    -------
    float
        The distance (cm): 0 if the polygon does not overlap the region, ``cap`` if it
        still overlaps it there.

    Examples
    --------
    >>> square = rectangle(Pose(0.0, 0.0), 2.0, 2.0)
    >>> round(clearing_distance(square, 0.0, shapely.box(-1, -1, 3, 1), 10.0), 3)
    4.0
    >>> clearing_distance(square, 0.0, shapely.box(5, 5, 6, 6), 10.0)
    0.0
    """
    poly = Polygon(vertices)
    if overlap_area(poly, region) <= AREA_EPS:
        return 0.0
    ux, uy = math.cos(angle), math.sin(angle)

    def overlaps(t: float) -> bool:
        moved = shapely.affinity.translate(poly, ux * t, uy * t)
        return bool(overlap_area(moved, region) > AREA_EPS)

    # Step forward to the first clear sample (a footprint need not be convex), then bisect.
    minx, miny, maxx, maxy = poly.bounds
    step = max(1e-3, 0.25 * min(maxx - minx, maxy - miny))
    lo, hi = 0.0, math.nan
    t = 0.0
    while t < cap:
        t = min(cap, t + step)
        if not overlaps(t):
            hi = t
            break
        lo = t
    if math.isnan(hi):
        return cap
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        if overlaps(mid):
            lo = mid
        else:
            hi = mid
    return hi


def push_sweep(
    vertices: Sequence[Point], angle: float, region: BaseGeometry, cap: float, margin: float = 0.1
) -> BaseGeometry:
    """The region the object would sweep if pushed along ``angle`` until it left ``region``.

    Level 2 (paper Sec. IV-B) moves the blocking object out of this region — "the path of
    o13" — before the Level-1 object's pushes are retried.

    Parameters
    ----------
    vertices
        The Level-1 object's polygon (cm).
    angle
        The direction of its push (rad).
    region
        The region it must leave (the footprint, or the region of the level above).
    cap
        The longest push considered (cm).
    margin
        Extra distance (cm) beyond :func:`clearing_distance`, so that the object ends
        clear of ``region`` and not just touching it.

    Returns
    -------
    shapely.geometry.base.BaseGeometry
        The convex hull of the object before and after that translation.

    Examples
    --------
    >>> square = rectangle(Pose(0.0, 0.0), 2.0, 2.0)
    >>> [round(b, 3) for b in push_sweep(square, 0.0, shapely.box(-1, -1, 3, 1), 10.0).bounds]
    [-1.0, -1.0, 5.1, 1.0]
    """
    d = min(cap, clearing_distance(vertices, angle, region, cap) + margin)
    ux, uy = math.cos(angle), math.sin(angle)
    moved = [(x + ux * d, y + uy * d) for x, y in vertices]
    return swept_region([vertices, moved])


def penetration_depth(a: Sequence[Point], b: Sequence[Point]) -> float:
    """How deep two convex polygons overlap: their smallest overlap over all SAT axes.

    Zero or less means they are disjoint or touching. The paper's end-state condition 1
    (no objects intersect) is checked with this against a small tolerance, since a
    simulated resting contact sits a hair inside (pymunk's collision slop).

    Parameters
    ----------
    a, b
        The two convex polygons' corners (cm).

    Returns
    -------
    float
        The penetration depth (cm); negative: minus the gap along the best separating axis.

    Examples
    --------
    >>> square = rectangle(Pose(0.0, 0.0), 2.0, 2.0)
    >>> penetration_depth(square, rectangle(Pose(1.5, 0.0), 2.0, 2.0))
    0.5
    >>> penetration_depth(square, rectangle(Pose(3.0, 0.0), 2.0, 2.0))
    -1.0
    """
    best = math.inf
    for poly in (a, b):
        n = len(poly)
        for i in range(n):
            (x0, y0), (x1, y1) = poly[i], poly[(i + 1) % n]
            nx, ny = y1 - y0, x0 - x1
            norm = math.hypot(nx, ny)
            if norm == 0:
                continue
            nx, ny = nx / norm, ny / norm
            pa = [x * nx + y * ny for x, y in a]
            pb = [x * nx + y * ny for x, y in b]
            best = min(best, min(max(pa), max(pb)) - max(min(pa), min(pb)))
    return best


def outside_distance(vertices: Sequence[Point], room: Room) -> float:
    """How far the polygon reaches outside the room (0 if inside).

    Parameters
    ----------
    vertices
        The polygon (cm).
    room
        ``(xmin, ymin, xmax, ymax)`` (cm).

    Returns
    -------
    float
        The largest distance (cm) of a vertex beyond a wall, or 0.

    Examples
    --------
    >>> outside_distance(rectangle(Pose(0.5, 5.0), 2.0, 2.0), (0.0, 0.0, 19.0, 38.0))
    0.5
    """
    x0, y0, x1, y1 = room
    return max([0.0] + [max(x0 - x, x - x1, y0 - y, y - y1) for x, y in vertices])


FIELD_AFTER = 250  # calls a CollisionChecker answers exactly before it builds its clearance field


class CollisionChecker:
    """Collision check of many robot rectangles at once against objects and walls.

    The separating-axis theorem, vectorised with numpy: a rectangle and a convex polygon are
    disjoint if their projections are disjoint on one of the rectangle's two axes or one of
    the polygon's edge normals. Touching (penetration under ``tol``) is not a collision.
    The objects are fixed when the checker is made: a planner makes one per world state.

    Parameters
    ----------
    scenario
        The scenario: its room (the walls) and objects.
    state
        The object poses to check against.
    ignore
        Names of objects to leave out (e.g. those under the start or goal body).
    tol
        Penetration (cm) below which a contact is a touch, not a collision.
    field_step
        Grid spacing (cm) of a **clearance field**, the broad phase for checkers that
        answer many calls (RRT-Connect's): the signed distance from each grid node to the
        nearest object, built once, at the first call after ``field_after`` (a query
        answered in fewer calls is quicker without it). A pose is then settled by the field
        alone where the body — covered by a few disks along its length — is clear of every
        object with a margin, or where a point of it lies deep inside one; only the poses
        in between get the separating-axis test, against the objects near them. The
        answers are the same as without the field. None: no field (one-off checks).
    field_after
        Calls answered by the exact test alone before the field is built (0: the first
        call builds it).

    Examples
    --------
    >>> from namo_edu import scenarios
    >>> scene = scenarios.fig3_scene()
    >>> checker = CollisionChecker(scene, scene.initial_state())
    >>> checker.collides(np.array([[1.5, 1.0, 0.0], [6.0, 4.0, 0.0]]), 1.0, 1.0).tolist()
    [False, True]
    """

    def __init__(
        self, scenario: Scenario, state: WorldState, *, ignore: Iterable[str] = (), tol: float = 1e-9,
        field_step: float | None = None, field_after: int = FIELD_AFTER,
    ) -> None:
        skip = set(ignore)
        polys = [
            np.asarray(v, dtype=float)
            for o, v in zip(scenario.obstacles, scenario.polygons(state), strict=True)
            if o.name not in skip
        ]
        self.room = scenario.room
        self.tol = tol
        k = max((len(p) for p in polys), default=3)
        m = len(polys)
        verts = np.zeros((m, k, 2))
        for i, p in enumerate(polys):
            verts[i, : len(p)] = p
            verts[i, len(p) :] = p[-1]  # repeated vertex: a zero edge, never a separating axis
        edges = np.roll(verts, -1, axis=1) - verts
        normals = np.stack([edges[..., 1], -edges[..., 0]], axis=-1)
        norm = np.linalg.norm(normals, axis=-1, keepdims=True)
        normals = np.divide(normals, norm, out=np.zeros_like(normals), where=norm > 0)
        proj = np.einsum("mkd,mjd->mkj", normals, verts)  # (m, k axes, k verts)
        self._verts = verts
        zero = norm[..., 0] == 0
        # What the exact test gathers per (pose, object) pair, in one take: for each vertex
        # k, its x and y, the normal of edge k, and the polygon's extent along that normal
        # with the tolerance in (max − tol, min + tol; ±inf for a zero edge). Vertex-major,
        # (6, k, m), so that the gathered rows are long and every reduction over the
        # vertices runs along them.
        self._objects = np.ascontiguousarray(np.stack([
            verts[..., 0], verts[..., 1], normals[..., 0], normals[..., 1],
            np.where(zero, np.inf, proj.max(axis=2) - tol), np.where(zero, -np.inf, proj.min(axis=2) + tol),
        ]).transpose(0, 2, 1))
        self._center = verts.mean(axis=1)
        self._cx, self._cy = self._center[:, 0].copy(), self._center[:, 1].copy()
        self._radius = np.linalg.norm(verts - self._center[:, None, :], axis=-1).max(axis=1)
        # Per body size: the bounding circles' squared reach, the half sides less the
        # tolerance, the half sides.
        self._per_body: dict[tuple[float, float], tuple[FloatArray, FloatArray, FloatArray]] = {}
        x0, y0, x1, y1 = self.room
        self._room_lo = np.array([[x0 - tol], [y0 - tol]])
        self._room_hi = np.array([[x1 + tol], [y1 + tol]])
        self._polys = polys
        self._field_step = field_step
        self._field: ClearanceField | None = None
        self._field_after = field_after
        self._unfielded = 0  # checks answered by the exact test alone, before the field is built

    def collides(self, poses: FloatArray, length: float, width: float) -> BoolArray:
        """``poses`` (N, 3) → (N,) booleans: the rectangle collides with an object or a wall.

        The ``collision_fn`` of RRT-Connect (:func:`namo_edu.rrt.plan_path`) is this with
        the body's (scaled) size bound in.

        Parameters
        ----------
        poses
            Rows ``(x, y, theta)`` (cm, rad) of the rectangle's centre and heading.
        length
            Rectangle side along the heading (cm); 0 with ``width`` 0 checks a point.
        width
            Rectangle side across the heading (cm).

        Returns
        -------
        numpy.ndarray of bool
            True where the rectangle at that pose overlaps an object or leaves the room.
        """
        q = np.asarray(poses, dtype=float).reshape(-1, 3)
        hl, hw = 0.5 * length, 0.5 * width
        field = self._field_for_call()
        if field is None:
            return self._exact(q, hl, hw)
        hit, todo = field.classify(q, hl, hw, self.tol)
        if todo.size:
            hit[todo] = self._exact(q[todo], hl, hw)
        return hit

    def _field_for_call(self) -> ClearanceField | None:
        """The clearance field for this call, built at the first call after ``field_after``
        (a query answered in fewer calls does not pay for it); None before, or without one."""
        if self._field is None and self._field_step is not None:
            self._unfielded += 1
            if self._unfielded > self._field_after:
                # The free test compares the field with a disk's radius (at most
                # DISK_SPACING/√2) plus the margin and the tolerance: larger values never
                # change an answer, and a lower cap makes smaller windows to fill.
                step = self._field_step
                cap = (DISK_SPACING + step) / math.sqrt(2.0) + self.tol + 0.01
                self._field = ClearanceField(self._polys, self.room, step, cap=cap)
        return self._field

    def first_hit(self, poses: FloatArray, length: float, width: float, group: int = 1) -> int:
        """The first group of poses in which the rectangle collides, or −1 — RRT-Connect's edge check.

        ``poses`` are the checked poses of consecutive edges, ``group`` per edge (a last,
        shorter edge may follow). The poses are checked in growing chunks, stopping at the
        first chunk with a collision (the first chunk is two edges, or before the field is
        built :data:`EXACT_CHUNK` poses); with a clearance field, a pose the field cannot settle
        gets the exact test only if it comes before the first edge the field already knows
        collides. Same answer as :meth:`collides` on every pose.

        Parameters
        ----------
        poses
            ``(N, 3)`` poses, in the order the robot reaches them.
        length, width
            The rectangle (cm).
        group
            Poses per edge.

        Returns
        -------
        int
            The index of the first edge (``pose index // group``) with a colliding pose, or
            −1 when every pose is free.

        Examples
        --------
        >>> from namo_edu import scenarios
        >>> scene = scenarios.fig3_scene()
        >>> checker = CollisionChecker(scene, scene.initial_state(), field_step=0.1, field_after=0)
        >>> line = np.array([[x, 4.0, 0.0] for x in np.arange(1.0, 9.0, 0.1)])
        >>> first = int(np.argmax(checker.collides(line, 1.0, 1.0)))
        >>> checker.first_hit(line, 1.0, 1.0, group=10), first // 10
        (3, 3)
        """
        q = np.asarray(poses, dtype=float).reshape(-1, 3)
        hl, hw = 0.5 * length, 0.5 * width
        field = self._field_for_call()
        # Without the field, one more call of the exact test costs as much as a hundred
        # poses or so more in a call: its first chunk is larger.
        n, i, chunk = len(q), 0, 2 * group if field is not None else max(2 * group, EXACT_CHUNK)
        while i < n:
            j = min(n, i + chunk)
            part = q[i:j]
            if field is None or self._verts.shape[0] == 0:
                h = self._exact(part, hl, hw)
                if h.any():
                    return (i + int(np.argmax(h))) // group
            else:
                deep, todo = field.classify(part, hl, hw, self.tol)
                first = -1
                if deep.any():
                    first = (i + int(deep.argmax())) // group
                    if todo.size:
                        todo = todo[(i + todo) // group < first]
                if todo.size:
                    h = self._exact(part[todo], hl, hw)
                    if h.any():
                        return (i + int(todo[int(h.argmax())])) // group
                if first >= 0:
                    return first
            i, chunk = j, 2 * chunk
        return -1

    def any_hit(self, poses: FloatArray, starts: NDArray[np.intp], length: float, width: float) -> BoolArray:
        """Runs of poses → True where the rectangle collides at one of the run's poses.

        Run ``k`` is ``poses[starts[k]:starts[k + 1]]`` (the last runs to the end): e.g. the
        edges of many RRT-Connect tries, checked in one call. The same answer as
        :meth:`collides` on every pose, any per run; with a clearance field, the poses it
        cannot settle get the exact test only in runs it does not already know collide.
        Of 16 runs or more, the field reads each run's last pose first (a colliding edge
        mostly ends inside an object) and the runs that leaves open whole.

        Parameters
        ----------
        poses
            ``(N, 3)`` poses, run after run.
        starts
            ``(K,)`` increasing indices, the first 0: where each run begins.
        length, width
            The rectangle (cm).

        Returns
        -------
        numpy.ndarray of bool
            ``(K,)``.

        Examples
        --------
        >>> from namo_edu import scenarios
        >>> scene = scenarios.fig3_scene()
        >>> checker = CollisionChecker(scene, scene.initial_state(), field_step=0.1, field_after=0)
        >>> edges = np.array([[x, 4.0, 0.0] for x in (1.5, 1.6, 5.0, 5.1)])
        >>> checker.any_hit(edges, np.array([0, 2]), 1.0, 1.0).tolist()  # the second edge runs into o13
        [False, True]
        """
        q = np.asarray(poses, dtype=float).reshape(-1, 3)
        hl, hw = 0.5 * length, 0.5 * width
        field = self._field_for_call()
        if field is None:
            return np.asarray(np.logical_or.reduceat(self._exact(q, hl, hw), starts))
        lengths = np.diff(np.append(starts, len(q)))
        if len(starts) < 16:
            return self._any_of_runs(field, q, lengths, hl, hw)
        # A run that collides mostly does so at its last pose, deep inside an object: of
        # many runs, the last poses are read first, and only the other runs are read whole.
        hit = field.classify(q[starts + lengths - 1], hl, hw, self.tol)[0]
        rest = np.flatnonzero(~hit)
        if rest.size:
            hit[rest] = self._any_of_runs(field, q[np.repeat(~hit, lengths)], lengths[rest], hl, hw)
        return hit

    def _any_of_runs(self, field: ClearanceField, q: FloatArray, lengths: NDArray[np.intp], hl: float,
                     hw: float) -> BoolArray:
        """Runs of ``lengths`` poses → any pose collides: the field first, the exact test
        only for the poses it cannot settle in runs it does not know collide."""
        starts = np.cumsum(lengths) - lengths
        deep, todo = field.classify(q, hl, hw, self.tol)
        hit = np.asarray(np.logical_or.reduceat(deep, starts))
        if todo.size:
            run = np.searchsorted(starts, todo, side="right") - 1
            keep = ~hit[run]
            todo, run = todo[keep], run[keep]
            if todo.size:
                hit[run[self._exact(q[todo], hl, hw)]] = True
        return hit

    def _exact(self, q: FloatArray, hl: float, hw: float) -> BoolArray:
        """The walls and the separating-axis test, for every pose of ``q``."""
        n = q.shape[0]
        # A row per quantity, a column per pose: x, y, cos θ, sin θ, −sin θ; the x and y terms
        # of every test below are then one pass over two rows.
        f = np.empty((5, n))
        f[0], f[1] = q[:, 0], q[:, 1]
        np.cos(q[:, 2], out=f[2])
        np.sin(q[:, 2], out=f[3])
        np.negative(f[3], out=f[4])
        a = np.abs(f[2:4])
        e = hl * a
        e += hw * a[::-1]  # the half extents along x and y: hl|c| + hw|s|, hl|s| + hw|c|
        out = (f[0:2] - e < self._room_lo) | (f[0:2] + e > self._room_hi)
        hit: BoolArray = out[0] | out[1]
        if self._verts.shape[0] == 0:
            return hit
        return hit | self._sat(f, hl, hw)

    def _sat(self, f: FloatArray, hl: float, hw: float) -> BoolArray:
        """The separating-axis test of the rectangles of ``f`` (see :meth:`_exact`) against
        the objects near them.

        The arrays of the (pose, object) pairs are ``(2, k, pairs)``: the x and y (or u and
        v) terms, vertex by vertex, pair by pair. numpy reduces over a short axis of a long
        array many times slower than along it, and the two terms take one pass each.
        """
        tol = self.tol
        got = self._per_body.get((hl, hw))
        if got is None:
            reach = self._radius + math.hypot(hl, hw) + tol
            got = self._per_body.setdefault((hl, hw), (
                reach * reach, np.array([[hl - tol], [hw - tol]]), np.array([[[hl]], [[hw]]])))
        reach2, half, sides = got
        # Broad phase: bounding circles.
        dx = f[0][:, None] - self._cx[None, :]
        dy = f[1][:, None] - self._cy[None, :]
        dx *= dx
        dy *= dy
        dx += dy
        n_idx, m_idx = np.nonzero(dx < reach2[None, :])
        collide = np.zeros(f.shape[1], dtype=bool)
        if not n_idx.size:
            return collide
        fp = f.take(n_idx, axis=1)[:, None, :]  # (5, 1, pairs)
        obj = self._objects.take(m_idx, axis=2)  # (6, k, pairs): vx, vy, nx, ny, max − tol, min + tol
        ca, sin2 = fp[2], fp[3:5]  # cos θ; (sin θ, −sin θ)
        # Axes of the rectangle: the vertices, relative, on u = (c, s) and v = (−s, c).
        r = obj[0:2] - fp[0:2]
        uv = r * ca
        uv += r[::-1] * sin2  # rx·c + ry·s, ry·c − rx·s
        sep2 = (np.minimum.reduce(uv, axis=1) >= half) | (np.maximum.reduce(uv, axis=1) <= -half)
        sep = sep2[0] | sep2[1]
        # Edge normals of the polygon: the centre's projection ± the rectangle's extent.
        nrm = obj[2:4]
        centre2 = nrm * fp[0:2]
        centre = centre2[0] + centre2[1]
        ab = nrm * ca
        ab += nrm[::-1] * sin2  # n·u, n·v
        np.abs(ab, out=ab)
        ab *= sides
        ext = ab[0] + ab[1]
        sep |= np.logical_or.reduce((centre - ext >= obj[4]) | (centre + ext <= obj[5]), axis=0)
        collide[n_idx[~sep]] = True
        return collide


EXACT_CHUNK = 256  # the poses first_hit gives the exact test at once when there is no field
DISK_SPACING = 0.75  # cm between the centres of the disks that cover a body (free test)
EDGE_SPACING = 0.5  # cm between the points of a body's edge read for deep contacts


class ClearanceField:
    """Signed distance from the nodes of a grid to the nearest of some convex polygons.

    Negative inside a polygon (minus the depth), positive outside, capped at ``cap``. The
    broad phase of :class:`CollisionChecker`: the distance is 1-Lipschitz, so a point's
    true clearance differs from its nearest node's by at most ``step/√2``, the margin every
    decision keeps.

    Parameters
    ----------
    polygons
        Convex polygons as ``(k, 2)`` vertex arrays, either orientation.
    room
        ``(xmin, ymin, xmax, ymax)``; the grid covers it with ``pad`` to spare.
    step
        Grid spacing (cm).
    cap
        Distances beyond this (cm) are stored as ``cap``: the disks that cover a body are
        at most ``DISK_SPACING/√2`` wide, so larger clearances never change an answer.
    pad
        How far (cm) the grid reaches beyond the room; bodies larger than ``pad − 1`` from
        their centre to a corner are left to the exact test.

    Examples
    --------
    >>> square = np.array([[1.0, 1.0], [2.0, 1.0], [2.0, 2.0], [1.0, 2.0]])
    >>> f = ClearanceField([square], (0.0, 0.0, 4.0, 4.0), 0.05)
    >>> [round(float(f.at(np.array([[x, 1.5]]))[0]), 2) for x in (1.5, 2.75, 3.5)]
    [-0.5, 0.75, 0.5]
    """

    def __init__(
        self, polygons: Sequence[FloatArray], room: Room, step: float, cap: float = 1.0, pad: float = 5.0,
    ) -> None:
        x0, y0, x1, y1 = room
        self.step, self.cap, self.pad = step, cap, pad
        self.origin = (x0 - pad, y0 - pad)
        nx = int(math.ceil((x1 - x0 + 2 * pad) / step)) + 1
        ny = int(math.ceil((y1 - y0 + 2 * pad) / step)) + 1
        self.shape = (nx, ny)
        self.margin = step / math.sqrt(2.0)
        gx: FloatArray = self.origin[0] + step * np.arange(nx, dtype=np.float64)
        gy: FloatArray = self.origin[1] + step * np.arange(ny, dtype=np.float64)
        # The walls: distance to the nearest one inside the room, negative outside.
        wx = np.minimum(np.minimum(gx - x0, x1 - gx), cap)
        wy = np.minimum(np.minimum(gy - y0, y1 - gy), cap)
        field = np.minimum(wx[:, None], wy[None, :])
        # Each polygon changes only the nodes within ``cap`` of it: a window around it.
        windows = []
        for p in polygons:
            p = np.asarray(p, dtype=float)
            if polygon_signed_area([(float(x), float(y)) for x, y in p]) < 0:
                p = p[::-1]
            lo = np.floor((p.min(axis=0) - cap - np.array(self.origin)) / step).astype(int)
            hi = np.ceil((p.max(axis=0) + cap - np.array(self.origin)) / step).astype(int) + 1
            lo = np.maximum(lo, 0)
            hi = np.minimum(hi, [nx, ny])
            if (hi > lo).all():
                windows.append((p, lo, hi))
        _add_polygons(field, windows, gx, gy)
        self.values = field
        self._flat = field.ravel()
        self._inv = 1.0 / step
        # x/step − shift, truncated, is the nearest node
        self._shift = np.array([self.origin[0] / step - 0.5, self.origin[1] / step - 0.5])
        self._ny = ny
        self._bodies: dict[tuple[float, float], tuple[NDArray[np.complex128], int, float]] = {}
        self.room = room

    def at(self, xy: FloatArray) -> FloatArray:
        """The field at the grid node nearest each point of ``xy`` (..., 2).

        Parameters
        ----------
        xy
            Points (cm).

        Returns
        -------
        numpy.ndarray
            Signed distances (cm), capped; points off the grid read its edge.
        """
        return self._lookup(xy[..., 0], xy[..., 1])

    def _lookup(self, x: FloatArray, y: FloatArray) -> FloatArray:
        i = ((x - self.origin[0]) * self._inv + 0.5).astype(np.intp)
        j = ((y - self.origin[1]) * self._inv + 0.5).astype(np.intp)
        np.minimum(np.maximum(i, 0, out=i), self.shape[0] - 1, out=i)
        np.minimum(np.maximum(j, 0, out=j), self._ny - 1, out=j)
        i *= self._ny
        i += j
        out: FloatArray = self._flat[i]
        return out

    def classify(self, q: FloatArray, hl: float, hw: float, tol: float) -> tuple[BoolArray, NDArray[np.intp]]:
        """Rectangles the field settles, and the indices of those it cannot.

        The rectangle (half sides ``hl`` along the heading, ``hw`` across) is covered by
        small disks on a grid of its own; it is **free** if every disk clears every object
        and wall by the field's margin. It surely **collides** if one of its points — the
        disk centres and points around its edge, a step apart — lies deeper than ``tol``
        plus the margin inside an object or outside the room: no translation shorter than
        that depth separates them. Any other pose is left to the exact test.

        Parameters
        ----------
        q
            Poses (N, 3).
        hl, hw
            Half length and half width (cm).
        tol
            Penetration that counts as a touch (cm).

        Returns
        -------
        tuple
            ``(hit, todo)``: True where the rectangle surely collides, and the indices of
            the poses that need the exact test.
        """
        pts, n_disks, radius = self._body_points(hl, hw)
        if math.hypot(hl, hw) > self.pad - 1.0 or not len(q):
            return np.zeros(len(q), dtype=bool), np.arange(len(q))  # a body too large for the grid
        # Poses whose centre lies beyond the grid's pad go to the exact test; for the rest
        # every body point is on the grid, so node indices need no clipping.
        x0, y0, x1, y1 = self.room
        x, y = q[:, 0], q[:, 1]
        if x0 - 1.0 < x.min() and x.max() < x1 + 1.0 and y0 - 1.0 < y.min() and y.max() < y1 + 1.0:
            deep, free = self._settled(q, pts, n_disks, radius + self.margin + tol, tol)
            return deep, np.flatnonzero(~(deep | free))
        on = (x > x0 - 1.0) & (x < x1 + 1.0) & (y > y0 - 1.0) & (y < y1 + 1.0)
        hit = np.zeros(len(q), dtype=bool)
        rows = np.flatnonzero(on)
        deep, free = self._settled(q[on], pts, n_disks, radius + self.margin + tol, tol)
        hit[rows] = deep
        return hit, np.sort(np.concatenate([np.flatnonzero(~on), rows[~(deep | free)]]))

    def _settled(self, q: FloatArray, pts: NDArray[np.complex128], n_disks: int, clear: float,
                 tol: float) -> tuple[BoolArray, BoolArray]:
        """(deep, free) of poses whose body points all lie on the grid: the field read at each point."""
        centre = q[:, :2] * self._inv - self._shift  # grid units, (N, 2) → complex (N,)
        z = centre.view(np.complex128) + np.exp(1j * q[:, 2:3]) * pts[None, :]
        ij = z.view(np.float64).astype(np.intp)  # node (i, j) of every point, interleaved
        d = self._flat[ij[:, 0::2] * self._ny + ij[:, 1::2]]
        deep: BoolArray = d.min(axis=1) < -(self.margin + tol)
        free: BoolArray = d[:, :n_disks].min(axis=1) > clear
        return deep, free

    def _body_points(self, hl: float, hw: float) -> tuple[NDArray[np.complex128], int, float]:
        """Body-frame points of a rectangle in grid units, as complex numbers: disk centres
        first, then points of its edge; and the disks' radius (cm)."""
        key = (hl, hw)
        got = self._bodies.get(key)
        if got is None:
            k = max(1, math.ceil(2 * hw / DISK_SPACING))  # rows of disks across
            m = max(1, math.ceil(2 * hl / DISK_SPACING))  # columns along
            a, b = hl / m, hw / k  # each disk covers a 2a × 2b cell
            gx = -hl + a * (2 * np.arange(m) + 1)
            gy = -hw + b * (2 * np.arange(k) + 1)
            disks = np.stack(np.meshgrid(gx, gy, indexing="ij"), axis=-1).reshape(-1, 2)
            n_side = max(1, math.ceil(2 * hl / EDGE_SPACING)), max(1, math.ceil(2 * hw / EDGE_SPACING))
            ex = np.linspace(-hl, hl, n_side[0] + 1)
            ey = np.linspace(-hw, hw, n_side[1] + 1)
            edge = np.concatenate([
                np.column_stack([ex, np.full_like(ex, -hw)]), np.column_stack([ex, np.full_like(ex, hw)]),
                np.column_stack([np.full_like(ey, -hl), ey]), np.column_stack([np.full_like(ey, hl), ey]),
            ])
            allp = np.concatenate([disks, edge]) * self._inv
            got = (allp[:, 0] + 1j * allp[:, 1], len(disks), math.hypot(a, b))
            self._bodies[key] = got
        return got


def _add_polygons(
    field: FloatArray, windows: list[tuple[FloatArray, NDArray[np.intp], NDArray[np.intp]]],
    gx: FloatArray, gy: FloatArray, most: int = 1 << 15,
) -> None:
    """Lower ``field`` (over the nodes ``gx × gy``) to each polygon's signed distance, in its window.

    ``windows`` holds counter-clockwise convex polygons with the node ranges ``[lo, hi)``
    around them beyond which they change nothing. Polygons of about the same size are done
    together, on windows of one shape (a larger window changes nothing more), by
    :func:`_signed_distances`: a few numpy passes for many polygons, at most ``most``
    values per pass (arrays that small reuse freed memory: larger ones cost a fresh
    process more in page faults than the passes they save).
    """
    order = sorted(windows, key=lambda w: int(np.prod(w[2] - w[1])))
    n = np.array(field.shape)
    while order:
        group: list[tuple[FloatArray, NDArray[np.intp], NDArray[np.intp]]] = []
        size = np.zeros(2, dtype=int)
        edges = 0
        while order:
            p, lo, hi = order[0]
            grown, k = np.maximum(size, hi - lo), max(edges, len(p))
            if group and (len(group) + 1) * k * int(np.prod(grown)) > most:
                break
            group.append(order.pop(0))
            size, edges = grown, k
        starts = [np.minimum(lo, n - size) for _, lo, _ in group]
        xs = np.stack([gx[a[0]: a[0] + size[0]] for a in starts])
        ys = np.stack([gy[a[1]: a[1] + size[1]] for a in starts])
        d = _signed_distances([p for p, _, _ in group], xs, ys)
        for a, dm in zip(starts, d, strict=True):
            sub = field[a[0]: a[0] + size[0], a[1]: a[1] + size[1]]
            np.minimum(sub, dm, out=sub)


def _signed_distances(polygons: Sequence[FloatArray], xs: FloatArray, ys: FloatArray) -> FloatArray:
    """Signed distance of the nodes ``xs[m] × ys[m]`` to counter-clockwise convex polygon ``m``.

    ``xs`` (M, W), ``ys`` (M, H) → (M, W, H); negative inside. Edge by edge, every term is
    an outer sum of a function of x and one of y, so all the polygons' edges take a few
    passes: the distance to the nearest point of each edge, and the side of each edge's
    line (inside, every side is ≤ 0). A polygon with fewer edges repeats its first one.
    """
    starts, vectors = [], []
    for p in polygons:
        e = np.roll(p, -1, axis=0) - p
        keep = np.einsum("ij,ij->i", e, e) > 1e-18
        starts.append(p[keep])
        vectors.append(e[keep])
    k = max(len(v) for v in vectors)
    a = np.stack([np.concatenate([v, np.repeat(v[:1], k - len(v), axis=0)]) for v in starts])
    e = np.stack([np.concatenate([v, np.repeat(v[:1], k - len(v), axis=0)]) for v in vectors])
    ex, ey = e[..., 0, None], e[..., 1, None]  # (M, E, 1)
    l2 = np.einsum("mkd,mkd->mk", e, e)[..., None]
    length = np.sqrt(l2)
    rx = xs[:, None, :] - a[..., 0, None]  # (M, E, W)
    ry = ys[:, None, :] - a[..., 1, None]  # (M, E, H)
    # Where the nearest point of each edge lies on it, then the squared distance to it.
    t = (rx * (ex / l2))[..., :, None] + (ry * (ey / l2))[..., None, :]
    np.maximum(t, 0.0, out=t)
    np.minimum(t, 1.0, out=t)
    dx = t * ex[..., None]
    np.subtract(rx[..., :, None], dx, out=dx)
    t *= ey[..., None]
    np.subtract(ry[..., None, :], t, out=t)
    dx *= dx
    t *= t
    dx += t
    dist = np.sqrt(np.minimum.reduce(dx, axis=1))
    side = np.maximum.reduce((rx * (ey / length))[..., :, None] + (ry * (-ex / length))[..., None, :], axis=1)
    out: FloatArray = np.where(side <= 0, -dist, dist)  # along the outward normal (e_y, −e_x)
    return out
