"""Polygon and point maths: areas, centroids, rigid placement, convexity and overlap.

Plain functions of vertex lists, below the data model: :mod:`namo_edu.model` builds its
objects' centroids, areas and placed corners from them, the scenario reader checks objects
with :func:`convexity_problem` and :func:`polygons_overlap`, and the physics and the
validator reuse them. Lengths in cm, angles in rad.

A pose here is anything with ``x``, ``y`` and ``theta`` (:class:`PoseLike`): the
:class:`~namo_edu.model.Pose` of the data model, which is defined above this module.

Examples
--------
>>> from namo_edu.model import Pose
>>> square = rectangle(Pose(0.0, 0.0), 2.0, 2.0)
>>> polygon_signed_area(square), polygon_centroid(square)
(4.0, (0.0, 0.0))
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from typing import Protocol

Point = tuple[float, float]

#: Overlap areas below this (cm²) count as touching, not overlapping.
AREA_EPS = 1e-6


class PoseLike(Protocol):
    """A pose in SE(2) as this module reads it: position ``x``, ``y`` (cm), heading ``theta`` (rad).

    :class:`~namo_edu.model.Pose` is one; the protocol keeps this module below the model.

    Attributes
    ----------
    x, y : float
        The position (cm).
    theta : float
        The heading (rad).
    """

    @property
    def x(self) -> float:
        """Position along the room's x axis (cm)."""

    @property
    def y(self) -> float:
        """Position along the room's y axis (cm)."""

    @property
    def theta(self) -> float:
        """Heading (rad), counter-clockwise from the x axis."""


# ---------------------------------------------------------------------------- areas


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


# ---------------------------------------------------------------------------- placement


def place_points(local: Iterable[Point], pose: PoseLike) -> tuple[Point, ...]:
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
    >>> from namo_edu.model import Pose
    >>> place_points([(1.0, 0.0)], Pose(1.0, 1.0, math.pi / 2))
    ((1.0, 2.0),)
    """
    c, s = math.cos(pose.theta), math.sin(pose.theta)
    return tuple((pose.x + c * x - s * y, pose.y + s * x + c * y) for x, y in local)


def rectangle(center: PoseLike, length: float, width: float) -> tuple[Point, ...]:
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
    >>> from namo_edu.model import Pose
    >>> rectangle(Pose(0.0, 0.0, 0.0), 4.0, 2.0)
    ((-2.0, -1.0), (2.0, -1.0), (2.0, 1.0), (-2.0, 1.0))
    """
    hl, hw = length / 2.0, width / 2.0
    return place_points(((-hl, -hw), (hl, -hw), (hl, hw), (-hl, hw)), center)


# ---------------------------------------------------------------------------- convexity and overlap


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
    >>> from namo_edu.model import Pose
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
