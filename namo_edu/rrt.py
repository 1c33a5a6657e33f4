"""RRT-Connect, written here (Kuffner & LaValle 2000; paper Sec. IV-A).

Two trees grow from the start and the goal. Each iteration samples a configuration,
**extends** one tree one step towards it, then **connects** the other tree to the new node
(extending until it reaches it or is trapped); then the trees swap. When they meet, the
path runs from the start through the meeting point to the goal.

The planner knows nothing of the world, nor of SE(2) (caelan/motion-planners' style): it
takes ``sample_fn() -> q``, ``distance_fn(nodes (N, 3), q) -> (N,)`` (only compared, to
find the nearest node), ``extend_fn(near, q, max_edges) -> Stretch`` (the way from a node
towards ``q``, cut into edges) and ``collision_fn(poses (N, 3)) -> (N,)`` booleans, a whole
stretch checked at once. By default they are the SE(2) ones built from :mod:`namo_edu.se2`:
uniform samples in the room, the weighted metric ``√(dx² + dy² + (w·dθ)²)`` (``w`` the
robot's half-length, so a turn counts as the arc its front end travels), straight edges
of one ``step`` checked every ``resolution``.

:func:`shrinking_rrt` wraps it as the paper does: full size first, then the body's area
×0.9 per attempt (both sides ×√0.9), and a point robot last (Sec. IV-A). Every attempt is
recorded: its scale, both trees, where they met and the path.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from . import se2
from .model import Pose
from .se2 import interpolate as interpolate  # re-exported: rrt.interpolate, rrt.wrap stay importable
from .se2 import wrap as wrap

CollisionFn = Callable[[NDArray[np.float64]], NDArray[np.bool_]]
#: ``edge_fn(poses, group) -> int``: the first group of ``group`` consecutive poses (an edge)
#: holding a pose in collision, or −1 (e.g. :meth:`namo_edu.geometry.CollisionChecker.first_hit`).
EdgeFn = Callable[[NDArray[np.float64], int], int]
#: ``any_fn(poses (N, 3), starts (K,)) -> (K,)``: True where a run of poses — run ``k`` is
#: ``poses[starts[k]:starts[k + 1]]`` — holds one in collision (e.g.
#: :meth:`namo_edu.geometry.CollisionChecker.any_hit`).
AnyFn = Callable[[NDArray[np.float64], NDArray[np.intp]], NDArray[np.bool_]]
#: ``distance_fn(nodes (N, 3), q) -> (N,)``: how far each node is from ``q``; only compared.
DistanceFn = Callable[[NDArray[np.float64], NDArray[np.float64]], NDArray[np.float64]]
#: ``sample_fn() -> q``: the next random configuration.
SampleFn = Callable[[], NDArray[np.float64]]
Bounds = tuple[float, float, float, float]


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
        self._reserve(1)
        self.q[self.n] = q
        self.parent[self.n] = parent
        self.n += 1
        return self.n - 1

    def add_chain(self, qs: NDArray[np.float64], parent: int) -> int:
        """Add nodes one after another, each the parent of the next: a CONNECT's free edges.

        Parameters
        ----------
        qs
            ``(k, 3)`` poses, ``k ≥ 1``.
        parent
            The first node's parent.

        Returns
        -------
        int
            The last new node's index.
        """
        n, k = self.n, len(qs)
        self._reserve(k)
        self.q[n: n + k] = qs
        self.parent[n] = parent
        self.parent[n + 1: n + k] = np.arange(n, n + k - 1)
        self.n = n + k
        return n + k - 1

    def _reserve(self, k: int) -> None:
        """Room for ``k`` more nodes: the arrays double until they hold them."""
        while self.n + k > self.q.shape[0]:
            self.q = np.concatenate([self.q, np.empty_like(self.q)])
            self.parent = np.concatenate([self.parent, np.empty_like(self.parent)])

    def nearest(
        self, q: NDArray[np.float64], w: float = 1.0, *, distance_fn: DistanceFn | None = None,
    ) -> int:
        """The node nearest ``q``: in the weighted SE(2) metric √(dx² + dy² + (w·dθ)²), or by ``distance_fn``.

        Parameters
        ----------
        q
            A pose ``(x, y, theta)``.
        w
            The metric's weight on the heading difference (cm/rad).
        distance_fn
            ``(nodes (N, 3), q) -> (N,)`` values to compare instead of the metric.

        Returns
        -------
        int
            The nearest node's index (the first, on a tie).
        """
        nodes = self.q[: self.n]
        d = se2.squared_distances(nodes, q, w) if distance_fn is None else distance_fn(nodes, q)
        return int(np.argmin(d))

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
        return list(self.q[self.path_to(i)])

    def path_to(self, i: int) -> list[int]:
        """The node indices from the root to node ``i``.

        Parameters
        ----------
        i
            A node index.

        Returns
        -------
        list of int
            Root first.
        """
        parent = self.parent
        out = []
        while i >= 0:
            out.append(i)
            i = int(parent[i])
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
        ``path_fn`` refused a path; ``("met", iteration)`` when the trees met. The sides
        show the trees swap: iteration ``i`` extends side ``(i − 1) mod 2``.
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


@dataclass(frozen=True)
class Stretch:
    """The way from a tree node towards a target, cut into edges: what ``extend_fn`` returns.

    Parameters
    ----------
    nodes
        ``(k, 3)``: the pose each edge ends at, in order; each becomes a tree node if its
        edge, and every edge before it, is free.
    poses
        ``(m, 3)``: the poses to check, edge by edge (the start node excluded, each edge's
        end included); pose ``h`` lies on edge ``min(h // per, k − 1)``.
    per
        The number of poses of each full edge (the last edge may have fewer).
    reaches
        True when the last node is the target itself.
    """

    nodes: NDArray[np.float64]
    poses: NDArray[np.float64]
    per: int
    reaches: bool


#: ``extend_fn(near, q, max_edges) -> Stretch``: from node ``near`` towards ``q``, at most
#: ``max_edges`` edges (0: as many as it takes to reach ``q``).
ExtendFn = Callable[[NDArray[np.float64], NDArray[np.float64], int], Stretch]


def se2_distance_fn(weight: float) -> DistanceFn:
    """The SE(2) metric as a ``distance_fn``: the squared distances :func:`se2.squared_distances`.

    Squares order nodes as the distances do, without a square root per node.

    Parameters
    ----------
    weight
        ``w`` in √(dx² + dy² + (w·dθ)²) (cm/rad).

    Returns
    -------
    DistanceFn
        ``(nodes (N, 3), q) -> (N,)``.

    Examples
    --------
    >>> se2_distance_fn(2.0)(np.array([[3.0, 0.0, 0.0], [0.0, 0.0, 1.0]]), np.zeros(3)).tolist()
    [9.0, 4.0]
    """
    return lambda qs, q: se2.squared_distances(qs, q, weight)


class UniformSampleFn:
    """A ``sample_fn``: poses uniform in the room, θ uniform in [−π, π), drawn a block at a time.

    Parameters
    ----------
    bounds
        ``(xmin, ymin, xmax, ymax)`` of the positions.
    rng
        The random generator; ``block`` samples (3 numbers each) are drawn at once.
    block
        The samples drawn per call of ``rng.random``.

    Examples
    --------
    >>> sample = UniformSampleFn((0.0, 0.0, 10.0, 2.0), np.random.default_rng(0))
    >>> q = sample()
    >>> bool(0 <= q[0] <= 10 and 0 <= q[1] <= 2 and -math.pi <= q[2] < math.pi)
    True
    """

    def __init__(self, bounds: Bounds, rng: np.random.Generator, block: int = 256) -> None:
        x0, y0, x1, y1 = bounds
        self.lo = np.array([x0, y0, -math.pi])
        self.span: NDArray[np.float64] = np.array([x1, y1, math.pi]) - self.lo
        self.rng, self.block = rng, block
        self.samples: NDArray[np.float64] = np.empty((0, 3))
        self.drawn = 0
        self._ahead = False  # the block the next call starts was drawn already, by peek
        self._before: Mapping[str, Any] = {}  # the generator's state before that draw

    def __call__(self) -> NDArray[np.float64]:
        """The next sample.

        Returns
        -------
        numpy.ndarray
            A pose ``(x, y, theta)`` (a copy).
        """
        k = self.drawn % self.block
        if k == 0 and not self._ahead:
            self._draw()
        self._ahead = False
        self.drawn += 1
        q: NDArray[np.float64] = self.samples[k].copy()
        return q

    def peek(self, most: int) -> NDArray[np.float64]:
        """The samples the next calls return: up to ``most``, not taken.

        When the next call starts a new block, the block is drawn now instead (the same
        numbers from ``rng``; the caller must make that call before it draws anything
        else from ``rng``).

        Parameters
        ----------
        most
            How many to look at.

        Returns
        -------
        numpy.ndarray
            ``(k, 3)``, ``k ≤ most``, at most the rest of the block.
        """
        k = self.drawn % self.block
        if k == 0 and not self._ahead:
            self._before = self.rng.bit_generator.state
            self._draw()
            self._ahead = True
        return self.samples[k: k + most]

    def unpeek(self) -> None:
        """Undo the draw of a block that :meth:`peek` drew and no call has taken yet.

        The generator is left as it was before that peek; nothing happens otherwise.
        """
        if self._ahead and self.drawn % self.block == 0:
            self.rng.bit_generator.state = self._before
            self._ahead = False

    def _draw(self) -> None:
        self.samples = self.lo + self.span * self.rng.random((self.block, 3))


def se2_extend_fn(weight: float, step: float, resolution: float) -> ExtendFn:
    """Straight SE(2) edges of ``step`` in the metric, checked at most ``resolution`` apart.

    Parameters
    ----------
    weight
        ``w`` in √(dx² + dy² + (w·dθ)²) (cm/rad).
    step
        The longest edge.
    resolution
        The largest gap between two checked poses, in the metric.

    Returns
    -------
    ExtendFn
        ``(near, q, max_edges) -> Stretch``; the heading turns the short way round.

    Examples
    --------
    >>> s = se2_extend_fn(1.0, 1.0, 0.5)(np.zeros(3), np.array([2.5, 0.0, 0.0]), 0)
    >>> s.nodes[:, 0].tolist(), s.poses[:, 0].tolist(), s.per, s.reaches
    ([1.0, 2.0, 2.5], [0.5, 1.0, 1.5, 2.0, 2.5], 2, True)
    """

    def extend(near: NDArray[np.float64], q: NDArray[np.float64], max_edges: int) -> Stretch:
        d = se2.difference(near, q)
        ends, t, per = _stretch(se2.norm(d, weight), step, resolution, max_edges)
        poses = near + t[:, None] * d  # headings unwrapped: the check needs only their sines and cosines
        nodes = near + np.asarray(ends)[:, None] * d
        nodes[:, 2] = se2.wrap(nodes[:, 2])
        reaches = ends[-1] >= 1.0
        if reaches:
            nodes[-1] = q
        return Stretch(nodes, poses, per, reaches)

    return extend


def plan_path(
    start: Pose, goal: Pose, *, collision_fn: CollisionFn, rng: np.random.Generator,
    bounds: Bounds | None = None, sample_fn: SampleFn | None = None,
    distance_fn: DistanceFn | None = None, extend_fn: ExtendFn | None = None,
    weight: float = 1.0, step: float = 1.0, resolution: float = 0.1,
    max_iterations: int = 5000, time_limit: float = 10.0, shortcut: int = 0,
    path_fn: Callable[[NDArray[np.float64]], bool] | None = None, edge_fn: EdgeFn | None = None,
    any_fn: AnyFn | None = None,
) -> RRTResult:
    """RRT-Connect between two poses (Kuffner & LaValle 2000; paper Sec. IV-A).

    Parameters
    ----------
    start
        The start pose: the root of the start tree.
    goal
        The goal pose: the root of the goal tree.
    collision_fn
        ``poses (N, 3) -> (N,)`` booleans, True where the robot collides.
    rng
        The random generator of the samples (and shortcuts): same seed, same trees.
    bounds
        (xmin, ymin, xmax, ymax) for the default ``sample_fn``.
    sample_fn
        ``() -> q``: the random configurations; by default :class:`UniformSampleFn` in
        ``bounds`` (θ uniform in [−π, π)).
    distance_fn
        ``(nodes (N, 3), q) -> (N,)``, compared to find the node nearest ``q``; by default
        :func:`se2_distance_fn` of ``weight``.
    extend_fn
        ``(near, q, max_edges) -> Stretch``: the edges from ``near`` towards ``q``; by default
        :func:`se2_extend_fn` of ``weight``, ``step`` and ``resolution``.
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
        Shortcut attempts on the found path (0 = none); a shortcut is a straight SE(2) edge
        (:func:`namo_edu.se2.interpolate`).
    path_fn
        A last check of a whole path (poses (N, 3) → acceptable), e.g. a denser collision
        check than the edges get; a path it rejects is dropped and the search goes on.
    edge_fn
        The edge check: ``(poses, group) -> `` the first edge (a group of ``group``
        consecutive poses) holding a pose in collision, or −1. It must agree with
        ``collision_fn``; by default it calls ``collision_fn`` on growing chunks of poses
        and stops at the first hit (:func:`first_hit`). A faster one may settle an edge
        without an exact answer for every pose.
    any_fn
        The check of many edges at once — EXTENDs worked out ahead, shortcut tries:
        ``(poses (N, 3), starts (K,)) -> (K,)``, True where the run of poses from
        ``starts[k]`` to the next start holds a pose in collision. It must agree with
        ``collision_fn``; by default ``collision_fn`` of every pose.

    Returns
    -------
    RRTResult
        Success or the reason for failure, the path, both trees and the counts.

    Raises
    ------
    ValueError
        When neither ``bounds`` nor ``sample_fn`` is given.

    Examples
    --------
    In an empty 10 × 2 cm room:

    >>> free = lambda q: np.zeros(len(q), dtype=bool)
    >>> res = plan_path(Pose(1.0, 1.0), Pose(9.0, 1.0), collision_fn=free, bounds=(0.0, 0.0, 10.0, 2.0),
    ...                 rng=np.random.default_rng(0))
    >>> res.success, res.path[0], res.path[-1]
    (True, Pose(x=1.0, y=1.0, theta=0.0), Pose(x=9.0, y=1.0, theta=0.0))
    """
    if sample_fn is None:
        if bounds is None:
            raise ValueError("plan_path needs bounds (for the default sample_fn) or a sample_fn")
        sample_fn = UniformSampleFn(bounds, rng)
    run = _Run(start, goal, _Checks(collision_fn, edge_fn, any_fn), distance_fn or se2_distance_fn(weight),
               extend_fn or se2_extend_fn(weight, step, resolution))
    run.probe = extend_fn is None  # its first edge is EXTEND's stretch: CONNECT may check that first
    ends = np.array([[start.x, start.y, start.theta], [goal.x, goal.y, goal.theta]], dtype=float)
    if isinstance(sample_fn, UniformSampleFn) and distance_fn is None and extend_fn is None:
        run.look = _Lookahead((run.start_tree, run.goal_tree), sample_fn, run.checks.any_fn,
                              weight, step, resolution)
        run.checks.count += len(ends)
        blocked = run.blocked(run.look.start(ends))  # checked with the first batch, in one call
        if blocked is not None:
            sample_fn.unpeek()  # no sample was taken: the generator is as the caller gave it
    else:
        blocked = run.blocked(run.checks.poses(ends))
    if blocked is not None:
        return run.result(0, f"the {blocked} pose is in collision")
    ta, tb = run.start_tree, run.goal_tree
    for it in range(1, max_iterations + 1):
        if time.perf_counter() - run.t0 > time_limit:
            if it == 1 and run.look is not None:
                run.look.sample_fn.unpeek()
            return run.result(it - 1, f"time limit of {time_limit:g} s reached")
        known = run.look.extension(it) if run.look is not None else None  # before the draw: it peeks
        q_rand = sample_fn()
        status, j = run.extend(ta, q_rand, known)  # EXTEND(T_a, q_rand): one step towards the sample
        if status != TRAPPED:
            first = run.look.connection() if known is not None and run.look is not None else None
            # CONNECT(T_b, q_new): until reached or trapped
            status, k = run.connect(tb, ta.q[j].copy(), first)
            if status == REACHED:
                poses = run.joined(ta, j, tb, k)
                if shortcut:
                    poses = _shortcut(poses, run.checks, rng, weight, resolution, shortcut)
                if path_fn is None or path_fn(poses):
                    run.events.append(("met", it))
                    return run.result(it, "path found", poses, ta.q[j])
                run.events.append(("rejected", it))
        # SWAP(T_a, T_b): the other tree extends next
        ta, tb = tb, ta
    return run.result(max_iterations, f"no path within {max_iterations} iterations")


#: What a growth step ends in (Kuffner & LaValle's EXTEND: Reached, Advanced, Trapped).
REACHED, ADVANCED, TRAPPED = "reached", "advanced", "trapped"


class _Checks:
    """``collision_fn``, the edge check and the check of many edges; counting the poses asked about."""

    def __init__(self, collision_fn: CollisionFn, edge_fn: EdgeFn | None, any_fn: AnyFn | None) -> None:
        self.collision_fn = collision_fn
        self.edge_fn: EdgeFn = edge_fn or (lambda poses, group: _first_edge(collision_fn, poses, group))
        self.any_fn: AnyFn = any_fn or _any_of(collision_fn)
        self.count = 0

    def poses(self, poses: NDArray[np.float64]) -> NDArray[np.bool_]:
        """``collision_fn`` of every pose."""
        self.count += len(poses)
        return self.collision_fn(poses)

    def edges(self, poses: NDArray[np.float64], group: int) -> int:
        """The first edge (``group`` poses) in collision, or −1; counts the poses it settled."""
        hit = self.edge_fn(poses, group)
        self.count += len(poses) if hit < 0 else min(len(poses), (hit + 1) * group)
        return hit


class _Run:
    """One RRT-Connect run's bookkeeping: both trees, the fns, the clock, the events."""

    def __init__(self, start: Pose, goal: Pose, checks: _Checks, distance_fn: DistanceFn,
                 extend_fn: ExtendFn) -> None:
        self.t0 = time.perf_counter()
        self.start_tree = Tree(np.array([start.x, start.y, start.theta], dtype=float))
        self.goal_tree = Tree(np.array([goal.x, goal.y, goal.theta], dtype=float))
        self.checks, self.distance_fn, self.extend_fn = checks, distance_fn, extend_fn
        self.events: list[tuple[str, int]] = []
        self.look: _Lookahead | None = None
        self.probe = False

    @staticmethod
    def blocked(ends: NDArray[np.bool_]) -> str | None:
        """``"start"`` or ``"goal"`` if that pose is in collision (the start first), else None."""
        return "start" if ends[0] else "goal" if ends[1] else None

    def side(self, tree: Tree) -> int:
        """0 for the start tree, 1 for the goal tree (the sides of :attr:`RRTResult.events`)."""
        return 0 if tree is self.start_tree else 1

    def extend(self, tree: Tree, q: NDArray[np.float64], known: _Known | None = None) -> tuple[str, int]:
        """EXTEND: one edge from the node nearest ``q`` towards it, if free (``known``: worked out ahead)."""
        side = self.side(tree)
        self.events.append(("extend", side))
        if known is None:
            return self.grow(tree, q, 1)
        near, node, hit, poses = known
        self.checks.count += poses
        if hit:
            return TRAPPED, -1
        j = tree.add(node, near)
        if self.look is not None:
            self.look.grown(side, j)
        return ADVANCED, j

    def connect(self, tree: Tree, q: NDArray[np.float64], first: _First | None = None,
                ) -> tuple[str, int]:
        """CONNECT: edges from the node nearest ``q`` towards it, until it is reached or one collides.

        ``first``: its nearest node, whether its first edge collides and the poses checked
        there, worked out ahead.
        """
        self.events.append(("connect", self.side(tree)))
        return self.grow(tree, q, 0, first)

    def grow(self, tree: Tree, q: NDArray[np.float64], max_edges: int,
             first: _First | None = None) -> tuple[str, int]:
        """Add the free edges of the stretch towards ``q``: the status and the last node's index.

        The whole stretch is checked in one go, edge by edge, stopping at the first pose in
        collision; every edge before it gets a node (EXTEND, ``max_edges`` 1, has one edge).
        """
        if first is not None:  # a CONNECT whose first edge was worked out ahead
            i, collides, poses = first
            self.checks.count += poses
            if collides:
                return TRAPPED, -1
            s = self.extend_fn(tree.q[i], q, 0)
            rest = self.checks.edges(s.poses[s.per:], s.per)
            hit = rest + 1 if rest >= 0 else -1
        elif max_edges == 0 and self.probe:
            i = tree.nearest(q, distance_fn=self.distance_fn)
            # CONNECT is mostly trapped at its first edge: that edge (EXTEND's) is checked
            # alone first, the rest of the stretch only if it is free (the same answer).
            s = self.extend_fn(tree.q[i], q, 1)
            hit = self.checks.edges(s.poses, s.per)
            if hit < 0 and not s.reaches:
                s = self.extend_fn(tree.q[i], q, 0)
                rest = self.checks.edges(s.poses[s.per:], s.per)
                hit = rest + 1 if rest >= 0 else -1
        else:
            i = tree.nearest(q, distance_fn=self.distance_fn)
            s = self.extend_fn(tree.q[i], q, max_edges)
            hit = self.checks.edges(s.poses, s.per)
        free = len(s.nodes) if hit < 0 else min(hit, len(s.nodes) - 1)
        j = tree.add_chain(s.nodes[:free], i) if free else i
        if free and self.look is not None:
            self.look.grown(self.side(tree), tree.n - free)
        if free == 0:
            return TRAPPED, -1
        if free == len(s.nodes) and s.reaches:
            return REACHED, j
        return (ADVANCED if max_edges else TRAPPED), j

    def joined(self, ta: Tree, j: int, tb: Tree, k: int) -> NDArray[np.float64]:
        """The path from the start tree's root to the goal tree's, through ``ta[j]`` = ``tb[k]``."""
        a_side, b_side = ta.q[ta.path_to(j)], tb.q[tb.path_to(k)]
        start_side, goal_side = (a_side, b_side) if ta is self.start_tree else (b_side, a_side)
        return np.concatenate([start_side, goal_side[::-1][1:]])

    def result(self, iterations: int, reason: str, poses: NDArray[np.float64] | None = None,
               meet: NDArray[np.float64] | None = None) -> RRTResult:
        """The run's :class:`RRTResult`: a success when ``meet`` is given."""
        path = () if poses is None else tuple(Pose(*p) for p in poses.tolist())
        where = None if meet is None else (float(meet[0]), float(meet[1]), float(meet[2]))
        return RRTResult(meet is not None, reason, path, self.start_tree, self.goal_tree, where, iterations,
                         self.checks.count, time.perf_counter() - self.t0, self.events)


#: An EXTEND worked out ahead: the nearest node, the new node, whether the edge collides,
#: and the number of poses checked.
_Known = tuple[int, NDArray[np.float64], bool, int]
#: A CONNECT's first edge worked out ahead: the nearest node, whether the edge collides, and
#: the number of poses checked.
_First = tuple[int, bool, int]


class _Edges(NamedTuple):
    """Edges of a :class:`_Steps`' rows waiting for their check: the rows and their poses."""

    steps: _Steps
    rows: NDArray[np.intp]
    poses: NDArray[np.float64]


class _Steps:
    """One-step edges from a tree's node nearest each target towards it, and their checks.

    Row ``k`` is a target (a sample, or a new node) and the tree it is stepped from; every
    number is computed as :meth:`Tree.nearest` and the default ``extend_fn`` compute it.
    """

    def __init__(self, look: _Lookahead, targets: NDArray[np.float64], sides: NDArray[np.intp]) -> None:
        n = len(targets)
        self.look, self.targets, self.sides = look, targets, sides
        self.near, self.best = np.zeros(n, dtype=np.intp), np.zeros(n)
        self.near_q = np.zeros((n, 3))  # the nearest node's pose
        self.ok = np.zeros(n, dtype=bool)  # worked out (unless stale)
        self.stale = np.zeros(n, dtype=bool)  # a node added since is nearer: to work out again
        self.known = np.zeros(n, dtype=bool)  # the nearest node (and its distance) is up to date
        self.node, self.hit = np.zeros((n, 3)), np.zeros(n, dtype=bool)

    def redo(self, rows: NDArray[np.intp]) -> _Edges:
        """Work ``rows`` out afresh: the nearest node among all (where not known) and the edge;
        the edges' poses are returned, to be checked (:meth:`_Lookahead.check`)."""
        if not rows.size:
            return _Edges(self, rows, np.zeros((0, 3)))
        lost = rows[~self.known[rows]]
        if lost.size:
            trees = self.look.trees
            sides = self.sides[lost]
            if trees[0].n + trees[1].n <= _BOTH_TREES and 0 < int(sides.sum()) < len(lost):
                self._nearest_both(lost, sides)
            else:
                for side in (0, 1):
                    self._nearest(side, lost[sides == side])
        self.stale[rows] = False
        return self.edges(rows)

    def outdate(self, side: int, rows: NDArray[np.intp], near: NDArray[np.intp], best: NDArray[np.float64],
                ) -> None:
        """Of the ``rows`` (stepping from tree ``side``, their nearest known), mark those to
        which a new node, ``near`` at ``best``, is strictly nearer than their nearest: that
        node is their nearest now, and their edge is worked out again."""
        nearer = best < self.best[rows]  # an older node wins a tie
        rows, j = rows[nearer], near[nearer]
        self.near[rows], self.best[rows] = j, best[nearer]
        self.near_q[rows] = self.look.trees[side].q[j]
        self.stale[rows] = True

    def _nearest_both(self, rows: NDArray[np.intp], sides: NDArray[np.intp]) -> None:
        """:meth:`_nearest` of rows stepping from either tree, small trees both: one pass over
        both trees' nodes, each row's distances to the other tree's set aside."""
        t0, t1 = self.look.trees
        nodes = np.concatenate([t0.q[: t0.n], t1.q[: t1.n]])
        d2 = se2.squared_distances(nodes, self.targets[rows][:, None, :], self.look.weight)
        in_tree0 = np.arange(len(nodes))[None, :] < t0.n
        d2[in_tree0 == sides.astype(bool)[:, None]] = np.inf  # the other tree's columns
        j = d2.argmin(axis=1)
        self.best[rows] = d2[np.arange(len(rows)), j]
        self.near_q[rows] = nodes[j]
        self.near[rows] = j - sides * t0.n
        self.known[rows] = True

    def _nearest(self, side: int, rows: NDArray[np.intp]) -> None:
        if rows.size:
            j, best = self.look.nearest(side, self.targets[rows], 0)  # as Tree.nearest
            self.near[rows], self.best[rows] = j, best
            self.near_q[rows] = self.look.trees[side].q[j]
            self.known[rows] = True

    def edges(self, rows: NDArray[np.intp]) -> _Edges:
        """The one-step edges of ``rows`` from their nearest nodes: the rows that have one
        (not reaching their target) and its poses to check, ``per`` a row."""
        look = self.look
        near_q = self.near_q[rows]
        d = se2.differences(near_q, self.targets[rows])  # as the default extend_fn's one full step
        dist = se2.norms(d, look.weight)
        ok = dist > look.step + 1e-9  # an edge reaching its target is the loop's
        self.ok[rows] = ok
        rows, near_q, d, dist = rows[ok], near_q[ok], d[ok], dist[ok]
        if rows.size:
            node = near_q + (look.step / dist)[:, None] * d
            node[:, 2] = se2.wrap(node[:, 2])
            self.node[rows] = node
            poses = near_q[:, None, :] + (look.local[None, :] / dist[:, None])[:, :, None] * d[:, None, :]
            return _Edges(self, rows, poses.reshape(-1, 3))
        return _Edges(self, rows, np.zeros((0, 3)))


#: Trees this small (nodes of both together) are searched for nearest nodes in one pass.
_BOTH_TREES = 64


class _Lookahead:
    """EXTENDs and CONNECTs worked out ahead, a batch of iterations in one numpy pass (the same search).

    In a cluttered room most EXTENDs are trapped and leave both trees as they were, and a
    CONNECT mostly stops at its first edge. So for the next iterations at once (4 in the
    first batch, twice as many in each next one, up to ``size``), from samples already
    drawn, the node nearest each sample, the one-step edge towards it and that edge's check
    are computed; where that EXTEND would be free, the CONNECT's first
    edge too (from the other tree's node nearest the new node; ``window`` rows ahead, as
    these go stale fast). An iteration takes its entries only while they still hold:
    whenever a tree gains nodes, the later entries stepping from that tree are compared with
    the new nodes, and one a new node is strictly nearer is marked stale, to be worked out
    again (with the others stale then) when its iteration comes. Every number is computed
    as the loop computes it, so the trees, the path, the events and the counts are those of
    one iteration at a time. Only the default SE(2) ``sample_fn``, ``distance_fn`` and
    ``extend_fn`` are looked ahead; an edge reaching its target (at most ``step`` away) is
    left to the loop.
    """

    def __init__(self, trees: tuple[Tree, Tree], sample_fn: UniformSampleFn, any_fn: AnyFn,
                 weight: float, step: float, resolution: float, size: int = 64) -> None:
        self.trees, self.sample_fn, self.any_fn = trees, sample_fn, any_fn
        self.weight, self.step, self.size = weight, step, size
        self.batch = min(4, size)  # the first batch is small (an easy query needs a few
        # iterations), and each next one twice as large, up to ``size``
        self.per = max(1, math.ceil(step / resolution - 1e-9))
        self.local = _local_steps(step, self.per)
        self.first, self.at = 0, 0
        self.window = 16  # CONNECT entries are worked out this many rows ahead: they go stale fast
        self.ext = self.con = _Steps(self, np.zeros((0, 3)), np.zeros(0, dtype=np.intp))
        self.grew: dict[int, int] = {}  # tree side → its first node not yet compared with the entries

    def extension(self, it: int) -> _Known | None:
        """Iteration ``it``'s EXTEND if it was worked out ahead, else None."""
        k = it - self.first
        if not 0 <= k < len(self.ext.ok):
            self.grew.clear()  # the new batch is worked out against the trees as they are
            self._fill(it)
            k = 0
        for side, first_new in sorted(self.grew.items()):
            self._outdate(side, first_new)
        self.grew.clear()
        self.at = k
        e = self.ext
        if k >= len(e.ok) or not e.ok[k]:
            return None
        if e.stale[k] or self.con.stale[k]:
            self._refresh(k)
            if not e.ok[k]:
                return None
        return int(e.near[k]), e.node[k], bool(e.hit[k]), self.per

    def connection(self) -> _First | None:
        """The CONNECT's first edge of the iteration whose EXTEND was just taken, if worked out."""
        k, c = self.at, self.con
        if k < len(c.ok) and c.ok[k] and not c.stale[k]:
            return int(c.near[k]), bool(c.hit[k]), self.per
        return None

    def grown(self, side: int, first_new: int) -> None:
        """Tree ``side`` gained nodes from index ``first_new``.

        The later entries are compared with the new nodes when the next iteration asks for
        its EXTEND (:meth:`_outdate`), with all the nodes gained by then at once: the same
        entries go stale, and the iteration that finds the path compares nothing.
        """
        self.grew[side] = min(first_new, self.grew.get(side, first_new))

    def _outdate(self, side: int, first_new: int) -> None:
        """Tree ``side`` gained nodes from index ``first_new``: outdate the entries after
        the current row (EXTEND and CONNECT, in one pass) they are nearer."""
        k = self.at + 1
        parts = []
        for steps in (self.ext, self.con):
            rows = k + np.flatnonzero(steps.ok[k:] & steps.known[k:] & (steps.sides[k:] == side))
            if rows.size:
                parts.append((steps, rows))
        if not parts:
            return
        targets = [steps.targets[rows] for steps, rows in parts]
        j, best = self.nearest(side, targets[0] if len(parts) == 1 else np.concatenate(targets), first_new)
        at = 0
        for steps, rows in parts:
            steps.outdate(side, rows, j[at: at + len(rows)], best[at: at + len(rows)])
            at += len(rows)

    def nearest(self, side: int, targets: NDArray[np.float64], first: int,
                ) -> tuple[NDArray[np.intp], NDArray[np.float64]]:
        """The node of tree ``side`` from index ``first`` on nearest each target (the first
        of equals), and its squared distance: each number as :meth:`Tree.nearest` computes it."""
        tree = self.trees[side]
        d2 = se2.squared_distances(tree.q[first: tree.n], targets[:, None, :], self.weight)
        j = d2.argmin(axis=1)
        return first + j, d2[np.arange(len(targets)), j]

    def check(self, *parts: _Edges, ends: NDArray[np.float64] | None = None) -> NDArray[np.bool_] | None:
        """The checks of the edges of ``parts``, all in one call; with ``ends``, single poses
        checked in the same call first, and whether each collides is returned."""
        parts = tuple(p for p in parts if p.rows.size)
        n = sum(len(p.rows) for p in parts)
        poses = [p.poses for p in parts]
        starts = self.per * np.arange(n)
        if ends is not None:
            poses.insert(0, ends)
            starts = np.concatenate([np.arange(len(ends)), len(ends) + starts])
        if not poses:
            return None
        hit = self.any_fn(poses[0] if len(poses) == 1 else np.concatenate(poses), starts)
        at = 0 if ends is None else len(ends)
        for p in parts:
            p.steps.hit[p.rows] = hit[at: at + len(p.rows)]
            at += len(p.rows)
        return None if ends is None else hit[: len(ends)]

    def start(self, ends: NDArray[np.float64]) -> NDArray[np.bool_]:
        """Iteration 1's batch, with the start and goal poses (``ends``) checked in the same
        call: whether each collides. If one does, no iteration follows: the caller undoes
        the samples' draw (:meth:`UniformSampleFn.unpeek`)."""
        hit = self._fill(1, ends)
        assert hit is not None
        return hit

    def _refresh(self, k: int) -> None:
        """Work out again the stale EXTEND entries from row ``k`` on, and the stale CONNECT
        entries of the next ``window`` rows (:meth:`_work_out`)."""
        self._work_out(k + np.flatnonzero(self.ext.stale[k:]), k)

    def _fill(self, it: int, ends: NDArray[np.float64] | None = None) -> NDArray[np.bool_] | None:
        """A new batch from iteration ``it`` on: every EXTEND entry, and the CONNECT entries
        of the first ``window`` rows (``ends``: see :meth:`start`)."""
        self.first = it
        q = self.sample_fn.peek(self.batch)
        sides = (np.arange(it, it + len(q)) - 1) % 2
        self.ext, self.con = _Steps(self, q, sides), _Steps(self, np.zeros((len(q), 3)), 1 - sides)
        if len(q):
            self.batch = min(2 * self.batch, self.size)
        return self._work_out(np.arange(len(q)), 0, ends)

    def _work_out(self, rows: NDArray[np.intp], k: int, ends: NDArray[np.float64] | None = None,
                  ) -> NDArray[np.bool_] | None:
        """Work out the EXTEND entries of ``rows`` and the stale CONNECT entries of rows
        ``k`` to ``k + window``, all checked in one call.

        A CONNECT entry follows a free EXTEND, known only after the check: so a CONNECT
        entry is made for the new node of every EXTEND entry worked out here, and dropped
        after the check where the EXTEND is trapped.
        """
        e, c = self.ext, self.con
        ext = e.redo(rows)
        self._connections(rows, ext.rows)
        con = c.redo(k + np.flatnonzero(c.stale[k: k + self.window]))
        hit = self.check(ext, con, ends=ends)
        trapped = ext.rows[e.hit[ext.rows]]
        c.ok[trapped] = c.stale[trapped] = False  # a trapped EXTEND has no CONNECT
        return hit

    def _connections(self, rows: NDArray[np.intp], free: NDArray[np.intp]) -> None:
        """The CONNECT entries of ``rows``: towards the new node of each of ``free``, set
        stale, to be worked out ``window`` rows at a time as their iterations come."""
        e, c = self.ext, self.con
        c.ok[rows] = c.stale[rows] = c.known[rows] = False
        c.targets[free] = e.node[free]
        c.ok[free] = c.stale[free] = True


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
    local = _local_steps(step, per)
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


def _local_steps(step: float, per: int) -> NDArray[np.float64]:
    """How far along one edge of ``step`` its ``per`` checked poses lie (cached)."""
    local = _LOCAL.get((step, per))
    if local is None:
        local = _LOCAL.setdefault((step, per), step * np.arange(1, per + 1) / per)
    return local


def _any_of(collision_fn: CollisionFn) -> AnyFn:
    """The default ``any_fn``: ``collision_fn`` of every pose, any per run."""

    def any_fn(poses: NDArray[np.float64], starts: NDArray[np.intp]) -> NDArray[np.bool_]:
        return np.asarray(np.logical_or.reduceat(collision_fn(poses), starts))

    return any_fn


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
    poses: NDArray[np.float64], checks: _Checks, rng: np.random.Generator, w: float,
    resolution: float, attempts: int,
) -> NDArray[np.float64]:
    """Random shortcuts: two poses drawn, joined by a straight SE(2) edge if it is free.

    Most tries collide, so they are drawn a batch at a time and every 8th pose of each
    try is checked first, all in one call; only a try that passes is checked pose by pose.
    When one succeeds, the generator is wound back to just after its draw and the path is
    cut there — the same draws, tries and path as one try at a time.
    """
    done, batch = 0, 4
    while done < attempts and len(poses) >= 3:
        n, state = len(poses), rng.bit_generator.state
        lo, hi = _pairs(rng, n, min(batch, attempts - done))
        pairs = enumerate(zip(lo.tolist(), hi.tolist(), strict=True))
        tries = [(a, i, j) for a, (i, j) in pairs if j - i >= 2]  # (try number in the batch, i, j)
        first, checked = _first_free(checks, poses, tries, w, resolution)
        checks.count += checked
        if first == len(tries):
            done, batch = done + min(batch, attempts - done), min(2 * batch, 64)
            continue
        a, i, j = tries[first]
        rng.bit_generator.state = state  # wind back: draw the batch up to the shortcut again
        _pairs(rng, n, a + 1)
        poses = np.concatenate([poses[: i + 1], poses[j:]])
        done, batch = done + a + 1, 4
    return poses


def _pairs(rng: np.random.Generator, n: int, k: int) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """``k`` pairs of distinct indices of ``range(n)``, each sorted: the draws of ``k`` calls of
    ``sorted(rng.choice(n, size=2, replace=False))``, in one call of the generator.

    For two of ``n`` without replacement, ``Generator.choice`` runs Floyd's algorithm: one
    index uniform in [0, n − 2], one in [0, n − 1] (taken as n − 1 if it equals the first),
    then one draw to shuffle the pair, which sorting undoes. The same three bounded draws,
    made for every pair at once, leave the generator where the calls would
    (``tests/test_rrt.py`` checks both, bit for bit), at a fraction of the cost.
    """
    v = rng.integers(0, np.tile(np.array([n - 2, n - 1, 1]), k), endpoint=True).reshape(k, 3)
    a, b = v[:, 0], v[:, 1]
    b = np.where(b == a, n - 1, b)
    return np.minimum(a, b), np.maximum(a, b)


def _first_free(
    checks: _Checks, poses: NDArray[np.float64], tries: list[tuple[int, int, int]], w: float,
    resolution: float, stride: int = 8,
) -> tuple[int, int]:
    """The first try whose straight edge is free (``len(tries)`` if none), and the poses it
    and the tries before it have, as checked one at a time.

    Every ``stride``-th pose of each try's edge is checked first, all tries in one call;
    the edges that pass are then made and checked whole, in order, until one is free.
    """
    if not tries:
        return 0, 0
    a, b = poses[[i for _, i, _ in tries]], poses[[j for _, _, j in tries]]
    probes, starts, steps = se2.interpolate_many(a, b, w, resolution, stride)
    counts = steps + 1  # the poses of each whole edge
    for k in np.flatnonzero(~checks.any_fn(probes, starts)):
        edge = se2.interpolate(a[k], b[k], w, resolution)
        if checks.edge_fn(edge, len(edge)) < 0:
            return int(k), int(counts[: k + 1].sum())
    return len(tries), int(counts.sum())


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
    edge_fn_for: Callable[[float], EdgeFn] | None = None, any_fn_for: Callable[[float], AnyFn] | None = None,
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
    edge_fn_for, any_fn_for
        ``scale -> edge_fn`` and ``scale -> any_fn`` (see :func:`plan_path`), or None for
        the defaults.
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
                        edge_fn=edge_fn_for(s) if edge_fn_for else None,
                        any_fn=any_fn_for(s) if any_fn_for else None, **kw)  # type: ignore[arg-type]
        attempts.append(ShrinkAttempt(s, s * s, res))
        if res.success:
            return ShrinkResult(True, f"path found at {s * s:.0%} of the body's area", res.path, s, attempts)
    return ShrinkResult(False, "no path even for a point robot", (), 0.0, attempts)
