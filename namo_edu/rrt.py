"""RRT-Connect in SE(2), written here (Kuffner & LaValle 2000; paper Sec. IV-A).

Two trees grow from the start and the goal. Each iteration samples a configuration
uniformly in the room, **extends** one tree one step towards it, then **connects** the other
tree to the new node (extending until it reaches it or is trapped); then the trees swap.
When they meet, the path runs from the start through the meeting point to the goal.

The planner knows nothing of the world: it takes ``collision_fn(poses (N, 3)) -> (N,)``
booleans, checked for a whole edge at once at a fixed resolution. Distances use a
weighted SE(2) metric: ``√(dx² + dy² + (w·dθ)²)``, ``w`` the robot's half-length, so a
turn counts as the arc its front end travels.

:func:`shrinking_rrt` wraps it as the paper does: full size first, then the body's area
×0.9 per attempt (both sides ×√0.9), and a point robot last (Sec. IV-A). Every attempt is
recorded: its scale, both trees, where they met and the path.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from .model import Pose

CollisionFn = Callable[[NDArray[np.float64]], NDArray[np.bool_]]
#: ``edge_fn(poses, group) -> int``: the first group of ``group`` consecutive poses (an edge)
#: holding a pose in collision, or −1 (e.g. :meth:`namo_edu.geometry.CollisionChecker.first_hit`).
EdgeFn = Callable[[NDArray[np.float64], int], int]
Bounds = tuple[float, float, float, float]


def wrap(a: NDArray[np.float64] | float) -> NDArray[np.float64]:
    """Angles wrapped into [−π, π).

    Parameters
    ----------
    a
        An angle or an array of angles (rad).

    Returns
    -------
    numpy.ndarray
        The wrapped angles, same shape (0-d for a number).

    Examples
    --------
    >>> float(wrap(3 * math.pi / 2)) == -math.pi / 2
    True
    """
    return np.asarray((np.asarray(a) + math.pi) % (2 * math.pi) - math.pi, dtype=np.float64)


class Tree:
    """An RRT: node poses in a numpy array grown in blocks, and parent indices.

    Parameters
    ----------
    root
        The root's pose ``(x, y, theta)``: the start or the goal.
    capacity
        Nodes allocated at first; the arrays double when full.

    Attributes
    ----------
    q : numpy.ndarray
        ``(capacity, 3)`` node poses; only the first ``n`` rows are nodes.
    parent : numpy.ndarray
        Each node's parent index (−1 for the root).
    n : int
        The number of nodes.

    Examples
    --------
    >>> tree = Tree(np.array([0.0, 0.0, 0.0]))
    >>> a = tree.add(np.array([1.0, 0.0, 0.0]), 0)
    >>> b = tree.add(np.array([1.0, 1.0, 0.0]), a)
    >>> tree.n, [p.tolist() for p in tree.branch(b)]
    (3, [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0]])
    >>> tree.nearest(np.array([0.9, 0.1, 0.0]), 1.0), tree.edges().shape
    (1, (2, 2, 3))
    """

    def __init__(self, root: NDArray[np.float64], capacity: int = 256) -> None:
        self.q = np.empty((capacity, 3))
        self.parent = np.empty(capacity, dtype=np.int64)
        self.q[0] = root
        self.parent[0] = -1
        self.n = 1

    def add(self, q: NDArray[np.float64], parent: int) -> int:
        """Add a node.

        Parameters
        ----------
        q
            Its pose ``(x, y, theta)``.
        parent
            Its parent's index.

        Returns
        -------
        int
            The new node's index.
        """
        if self.n == self.q.shape[0]:
            self.q = np.concatenate([self.q, np.empty_like(self.q)])
            self.parent = np.concatenate([self.parent, np.empty_like(self.parent)])
        self.q[self.n] = q
        self.parent[self.n] = parent
        self.n += 1
        return self.n - 1

    def nearest(self, q: NDArray[np.float64], w: float) -> int:
        """The node nearest ``q`` in the weighted SE(2) metric √(dx² + dy² + (w·dθ)²).

        Parameters
        ----------
        q
            A pose ``(x, y, theta)``.
        w
            The metric's weight on the heading difference (cm/rad).

        Returns
        -------
        int
            The nearest node's index (the first, on a tie).
        """
        d = self.q[: self.n] - q
        d[:, 2] = ((d[:, 2] + math.pi) % (2 * math.pi) - math.pi) * w
        return int(np.argmin(np.einsum("ij,ij->i", d, d)))

    def branch(self, i: int) -> list[NDArray[np.float64]]:
        """Poses from the root to node ``i``.

        Parameters
        ----------
        i
            A node index.

        Returns
        -------
        list of numpy.ndarray
            The poses (copies), root first.
        """
        out = []
        while i >= 0:
            out.append(self.q[i].copy())
            i = int(self.parent[i])
        return out[::-1]

    def edges(self) -> NDArray[np.float64]:
        """(n − 1, 2, 3): every edge as (parent pose, child pose).

        Returns
        -------
        numpy.ndarray
            One row per non-root node, in node order.
        """
        idx = np.arange(1, self.n)
        return np.stack([self.q[self.parent[idx]], self.q[idx]], axis=1)


@dataclass
class RRTResult:
    """One RRT-Connect run: success, path, both trees, and counts.

    Parameters
    ----------
    success
        True when the trees met and the path was accepted.
    reason
        ``"path found"``, or why not (a pose in collision, the iteration or time budget).
    path
        From the start to the goal through the meeting point; empty on failure.
    start_tree
        The tree rooted at the start.
    goal_tree
        The tree rooted at the goal.
    meet
        The pose where the trees met, or None.
    iterations
        Iterations run.
    collision_checks
        Poses passed to ``collision_fn``.
    time_s
        Seconds taken.
    events
        In order: ``("extend", side)`` and ``("connect", side)`` for each step, side 0 for
        the start tree and 1 for the goal tree; ``("rejected", iteration)`` when
        ``path_fn`` refused a path; ``("met", iteration)`` when the trees met.
    """

    success: bool
    reason: str
    path: tuple[Pose, ...]
    start_tree: Tree
    goal_tree: Tree
    meet: tuple[float, float, float] | None
    iterations: int
    collision_checks: int
    time_s: float
    events: list[tuple[str, int]] = field(default_factory=list)


def interpolate(
    a: NDArray[np.float64], b: NDArray[np.float64], w: float, resolution: float
) -> NDArray[np.float64]:
    """Poses from a to b (both included) at most ``resolution`` apart in the metric.

    The heading turns the short way round.

    Parameters
    ----------
    a, b
        Poses ``(x, y, theta)``.
    w
        The metric's weight on the heading difference (cm/rad).
    resolution
        The largest step in the metric.

    Returns
    -------
    numpy.ndarray
        ``(k, 3)`` poses, evenly spaced, headings in [−π, π).

    Examples
    --------
    >>> interpolate(np.array([0.0, 0.0, 0.0]), np.array([1.0, 0.0, 0.0]), 1.0, 0.25)[:, 0]
    array([0.  , 0.25, 0.5 , 0.75, 1.  ])
    >>> len(interpolate(np.array([0.0, 0.0, 3.0]), np.array([0.0, 0.0, -3.0]), 1.0, 0.1))
    4
    """
    d = b - a
    d[2] = _wrap1(float(d[2]))
    dist = math.sqrt(d[0] ** 2 + d[1] ** 2 + (w * d[2]) ** 2)
    n = max(1, math.ceil(dist / resolution))
    t = (np.arange(n + 1, dtype=np.float64) / n)[:, None]
    out = a + t * d
    out[:, 2] = (out[:, 2] + math.pi) % (2 * math.pi) - math.pi
    return out


def _wrap1(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def plan_path(
    start: Pose, goal: Pose, *, collision_fn: CollisionFn, bounds: Bounds,
    rng: np.random.Generator, weight: float = 1.0, step: float = 1.0, resolution: float = 0.1,
    max_iterations: int = 5000, time_limit: float = 10.0, shortcut: int = 0,
    path_fn: Callable[[NDArray[np.float64]], bool] | None = None, edge_fn: EdgeFn | None = None,
) -> RRTResult:
    """RRT-Connect between two SE(2) poses (Kuffner & LaValle 2000; paper Sec. IV-A).

    Parameters
    ----------
    start
        The start pose: the root of the start tree.
    goal
        The goal pose: the root of the goal tree.
    collision_fn
        ``poses (N, 3) -> (N,)`` booleans, True where the robot collides.
    bounds
        (xmin, ymin, xmax, ymax) for uniform position samples; θ is uniform in [−π, π).
    weight
        ``w`` in the metric √(dx² + dy² + (w·dθ)²).
    step
        The longest edge an extension adds.
    resolution
        Edge checking resolution in the metric: every edge is checked at poses at most this
        far apart, in one call of ``collision_fn``.
    max_iterations, time_limit
        The budget; running out ends the search with ``success=False`` and a reason.
    shortcut
        Shortcut attempts on the found path (0 = none).
    path_fn
        A last check of a whole path (poses (N, 3) → acceptable), e.g. a denser collision
        check than the edges get; a path it rejects is dropped and the search goes on.
    edge_fn
        The edge check: ``(poses, group) -> `` the first edge (a group of ``group``
        consecutive poses) holding a pose in collision, or −1. It must agree with
        ``collision_fn``; by default it calls ``collision_fn`` on growing chunks of poses
        and stops at the first hit (:func:`first_hit`). A faster one may settle an edge
        without an exact answer for every pose.
    rng
        The random generator of the samples (and shortcuts): same seed, same trees.

    Returns
    -------
    RRTResult
        Success or the reason for failure, the path, both trees and the counts.

    Examples
    --------
    In an empty 10 × 2 cm room:

    >>> free = lambda q: np.zeros(len(q), dtype=bool)
    >>> res = plan_path(Pose(1.0, 1.0), Pose(9.0, 1.0), collision_fn=free, bounds=(0.0, 0.0, 10.0, 2.0),
    ...                 rng=np.random.default_rng(0))
    >>> res.success, res.path[0], res.path[-1]
    (True, Pose(x=1.0, y=1.0, theta=0.0), Pose(x=9.0, y=1.0, theta=0.0))
    """
    t0 = time.perf_counter()
    qs = np.array([start.x, start.y, start.theta], dtype=float)
    qg = np.array([goal.x, goal.y, goal.theta], dtype=float)
    checks = 0
    ends = collision_fn(np.stack([qs, qg]))
    checks += 2
    ta, tb = Tree(qs), Tree(qg)
    events: list[tuple[str, int]] = []
    if ends[0] or ends[1]:
        which = "start" if ends[0] else "goal"
        return RRTResult(False, f"the {which} pose is in collision", (), ta, tb, None, 0, checks,
                         time.perf_counter() - t0, events)
    x0, y0, x1, y1 = bounds
    check_edges: EdgeFn = edge_fn or (lambda poses, group: _first_edge(collision_fn, poses, group))

    def grow(tree: Tree, q: NDArray[np.float64], connect: bool) -> tuple[str, int]:
        """EXTEND (one step towards q) or CONNECT (steps until q is reached or trapped).

        The stretch from the nearest node towards ``q`` is checked in one go, edge by edge
        at most ``resolution`` apart, stopping at the first pose in collision; CONNECT adds
        a node at the end of every edge before it, EXTEND only one edge, and only if free.
        """
        nonlocal checks
        i = tree.nearest(q, weight)
        near = tree.q[i]
        d = q - near
        d[2] = _wrap1(float(d[2]))
        dist = math.sqrt(d[0] ** 2 + d[1] ** 2 + (weight * d[2]) ** 2)
        ends, t, per = _stretch(dist, step, resolution, 0 if connect else 1)
        poses = near + t[:, None] * d  # headings unwrapped: the check needs only their sines and cosines
        hit = check_edges(poses, per)
        checks += len(poses) if hit < 0 else min(len(poses), (hit + 1) * per)
        free_edges = len(ends) if hit < 0 else min(hit, len(ends) - 1)
        j = i
        for e in range(free_edges):
            j = tree.add(q.copy() if ends[e] >= 1.0 else _pose_at(near, d, ends[e]), j)
        if free_edges and ends[free_edges - 1] >= 1.0:
            return "reached", j
        if free_edges == 0:
            return "trapped", -1
        return ("trapped" if connect else "advanced"), j

    lo = np.array([x0, y0, -math.pi])
    span = np.array([x1, y1, math.pi]) - lo
    samples = np.empty((0, 3))
    swapped = False
    for it in range(1, max_iterations + 1):
        if time.perf_counter() - t0 > time_limit:
            return RRTResult(False, f"time limit of {time_limit:g} s reached", (), *_order(ta, tb, swapped),
                             None, it - 1, checks, time.perf_counter() - t0, events)
        k = (it - 1) % _SAMPLE_BLOCK
        if k == 0:  # uniform samples in the room, drawn a block at a time
            samples = lo + span * rng.random((_SAMPLE_BLOCK, 3))
        q = samples[k].copy()
        status, j = grow(ta, q, False)
        events.append(("extend", int(swapped)))
        if status != "trapped":
            status2, k = grow(tb, ta.q[j].copy(), True)
            events.append(("connect", int(not swapped)))
            if status2 == "reached":
                a_branch, b_branch = ta.branch(j), tb.branch(k)
                start_side, goal_side = (b_branch, a_branch) if swapped else (a_branch, b_branch)
                poses = np.array(start_side + goal_side[::-1][1:])
                if shortcut:
                    poses, extra = _shortcut(poses, check_edges, rng, weight, resolution, shortcut)
                    checks += extra
                if path_fn is not None and not path_fn(poses):
                    events.append(("rejected", it))
                    ta, tb = tb, ta
                    swapped = not swapped
                    continue
                meet = tuple(float(v) for v in ta.q[j])
                events.append(("met", it))
                st, gt = _order(ta, tb, swapped)
                return RRTResult(True, "path found", tuple(Pose(*map(float, p)) for p in poses), st, gt,
                                 (meet[0], meet[1], meet[2]), it, checks, time.perf_counter() - t0, events)
        ta, tb = tb, ta
        swapped = not swapped
    st, gt = _order(ta, tb, swapped)
    return RRTResult(False, f"no path within {max_iterations} iterations", (), st, gt, None,
                     max_iterations, checks, time.perf_counter() - t0, events)


_SAMPLE_BLOCK = 256


def _order(ta: Tree, tb: Tree, swapped: bool) -> tuple[Tree, Tree]:
    return (tb, ta) if swapped else (ta, tb)


def _pose_at(near: NDArray[np.float64], d: NDArray[np.float64], f: float) -> NDArray[np.float64]:
    out = near + f * d
    out[2] = _wrap1(float(out[2]))
    return out


def _stretch(
    dist: float, step: float, resolution: float, max_edges: int,
) -> tuple[list[float], NDArray[np.float64], int]:
    """A straight stretch of length ``dist`` cut into edges of ``step``, and its poses to check.

    Returns the fraction of the stretch at each edge's end (the last is 1.0 unless
    ``max_edges`` cut it short), the fractions of the poses to check (each edge from its
    start, excluded, to its end, included, at most ``resolution`` apart), and the number of
    poses of each full edge (pose ``h`` lies on edge ``min(h // per, full edges)``).
    """
    per = max(1, math.ceil(step / resolution - 1e-9))
    local = _LOCAL.get((step, per))
    if local is None:
        local = _LOCAL.setdefault((step, per), step * np.arange(1, per + 1) / per)
    if max_edges == 1 and dist > step + 1e-9:  # EXTEND by one full step: the common case
        return [step / dist], local / dist, per
    full = int(dist / step + 1e-9) if dist > 0 else 0
    if full * step >= dist - 1e-9:
        full = max(0, full - 1) if dist > 0 else 0  # the last edge is the stretch's end
    if max_edges and full >= max_edges:
        full, rem = max_edges, 0.0
    else:
        rem = dist - full * step
    parts = [(np.arange(full)[:, None] * step + local[None, :]).ravel()] if full else []
    ends = [(e + 1) * step / dist for e in range(full)] if dist > 0 else []
    if rem > 0 or not ends:
        c = max(1, math.ceil(rem / resolution - 1e-9))
        parts.append(full * step + rem * np.arange(1, c + 1) / c)
        ends.append(1.0)
    t = np.concatenate(parts) / dist if dist > 0 else np.ones(1)
    return ends, t, per


_LOCAL: dict[tuple[float, int], NDArray[np.float64]] = {}


def _first_edge(collision_fn: CollisionFn, poses: NDArray[np.float64], group: int) -> int:
    h = first_hit(collision_fn, poses, 2 * group)
    return h // group if h >= 0 else -1


def first_hit(collision_fn: CollisionFn, poses: NDArray[np.float64], chunk: int = 16) -> int:
    """The index of the first pose in collision, or −1: checked in growing chunks, stopping early.

    Parameters
    ----------
    collision_fn
        ``poses (N, 3) -> (N,)`` booleans.
    poses
        The poses, in the order the robot would reach them.
    chunk
        The first chunk's size; each next one is twice as large.

    Returns
    -------
    int

    Examples
    --------
    >>> wall = lambda q: q[:, 0] > 2.5
    >>> first_hit(wall, np.array([[x, 0.0, 0.0] for x in range(5)], dtype=float))
    3
    """
    i, n = 0, len(poses)
    while i < n:
        j = min(n, i + chunk)
        h = collision_fn(poses[i:j])
        if h.any():
            return i + int(np.argmax(h))
        i, chunk = j, 2 * chunk
    return -1


def _shortcut(
    poses: NDArray[np.float64], edge_fn: EdgeFn, rng: np.random.Generator, w: float,
    resolution: float, attempts: int,
) -> tuple[NDArray[np.float64], int]:
    checks = 0
    for _ in range(attempts):
        if len(poses) < 3:
            break
        i, j = sorted(rng.choice(len(poses), size=2, replace=False))
        if j - i < 2:
            continue
        edge = interpolate(poses[i], poses[j], w, resolution)
        checks += len(edge)
        if edge_fn(edge, len(edge)) < 0:
            poses = np.concatenate([poses[: i + 1], poses[j:]])
    return poses, checks


@dataclass
class ShrinkAttempt:
    """One rung of the shrink ladder: the body's scale (sides) and its RRT-Connect run.

    Parameters
    ----------
    scale
        The factor on both sides of the body (1: full size, 0: a point).
    area_ratio
        ``scale²``: the area as a fraction of the full-size body's.
    result
        The RRT-Connect run at that size.
    """

    scale: float
    area_ratio: float
    result: RRTResult


@dataclass
class ShrinkResult:
    """The shrinking loop's outcome: the path of the first size that found one.

    Parameters
    ----------
    success
        True when some size found a path.
    reason
        At which share of the body's area the path was found, or why none was.
    path
        The path, from the start to the goal; empty on failure.
    scale
        The scale that found it (0.0 when none did; the rung reached when time ran out).
    attempts
        Every rung tried, in order.
    """

    success: bool
    reason: str
    path: tuple[Pose, ...]
    scale: float
    attempts: list[ShrinkAttempt]


def shrink_scales(min_area: float = 0.05, factor: float = 0.9) -> list[float]:
    """Side scales of the shrink ladder: area 1, 0.9, 0.81, … down to ``min_area``, then 0.

    Each shrink step is ``A_n = 0.9 A_{n−1}`` (paper Sec. IV-A): both sides ×√0.9. The
    last rung, 0, is the point robot.

    Parameters
    ----------
    min_area
        The smallest area (fraction of the full-size body's) before the point robot.
    factor
        The area's factor per shrink step.

    Returns
    -------
    list of float
        Side scales, from 1 down, then 0.0.

    Examples
    --------
    >>> [round(s * s, 3) for s in shrink_scales(min_area=0.7)]  # the areas
    [1.0, 0.9, 0.81, 0.729, 0.0]
    """
    scales, area = [], 1.0
    while area >= min_area - 1e-12:
        scales.append(math.sqrt(area))
        area *= factor
    return [*scales, 0.0]


def shrinking_rrt(
    start: Pose, goal: Pose, *, collision_fn_for: Callable[[float], CollisionFn], bounds: Bounds,
    rng: np.random.Generator, weight: float, scales: list[float] | None = None,
    edge_fn_for: Callable[[float], EdgeFn] | None = None,
    max_iterations: int = 2000, time_limit: float = 2.0, deadline: float | None = None,
    **kw: float,
) -> ShrinkResult:
    """The paper's shrinking loop (Sec. IV-A): full size, then area ×0.9 per attempt, a point last.

    ``collision_fn_for(scale)`` gives the collision check of the body scaled by ``scale``.
    Each attempt has its own budget; ``deadline`` (a ``time.perf_counter()`` value) ends the
    whole ladder.

    Parameters
    ----------
    start, goal
        The start and goal poses.
    collision_fn_for
        ``scale -> collision_fn`` for the body with both sides multiplied by ``scale``.
    edge_fn_for
        ``scale -> edge_fn`` (see :func:`plan_path`), or None for the default.
    bounds
        ``(xmin, ymin, xmax, ymax)`` for the samples.
    rng
        The random generator, shared by every attempt.
    weight
        The metric's weight on the heading (cm/rad).
    scales
        The ladder; :func:`shrink_scales` if None.
    max_iterations, time_limit
        The budget of each attempt.
    deadline
        A ``time.perf_counter()`` time at which the whole loop stops.
    **kw
        Passed on to :func:`plan_path` (``step``, ``resolution``, ``shortcut``).

    Returns
    -------
    ShrinkResult
        The path of the first size that found one, and every attempt.

    Examples
    --------
    A body that collides everywhere at full size, and nowhere once shrunk:

    >>> fn_for = lambda s: (lambda q: np.full(len(q), s > 0.95))
    >>> res = shrinking_rrt(Pose(1.0, 1.0), Pose(9.0, 1.0), collision_fn_for=fn_for,
    ...                     bounds=(0.0, 0.0, 10.0, 2.0), rng=np.random.default_rng(0), weight=1.0)
    >>> res.reason, [a.result.reason for a in res.attempts]
    ("path found at 90% of the body's area", ['the start pose is in collision', 'path found'])
    """
    attempts: list[ShrinkAttempt] = []
    for s in scales if scales is not None else shrink_scales():
        limit = time_limit
        if deadline is not None:
            limit = min(limit, deadline - time.perf_counter())
            if limit <= 0:
                return ShrinkResult(False, "time limit reached while shrinking", (), s, attempts)
        res = plan_path(start, goal, collision_fn=collision_fn_for(s), bounds=bounds, rng=rng,
                        weight=weight, max_iterations=max_iterations, time_limit=limit,
                        edge_fn=edge_fn_for(s) if edge_fn_for else None, **kw)  # type: ignore[arg-type]
        attempts.append(ShrinkAttempt(s, s * s, res))
        if res.success:
            return ShrinkResult(True, f"path found at {s * s:.0%} of the body's area", res.path, s, attempts)
    return ShrinkResult(False, "no path even for a point robot", (), 0.0, attempts)
