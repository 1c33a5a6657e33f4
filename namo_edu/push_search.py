"""Means-end BFS push planning: Level 1, Level 2, … (paper Sec. IV-B, IV-C).

The footprint (the region the robot needs clear) is overlapped by some objects; each is a
**sub-goal**, cleared one after the other in order along the path. A sub-goal succeeds
when fewer objects overlap the footprint than before (Sec. IV-C).

For one sub-goal object ``o``, breadth-first:

* **Level 1** — every push direction of ``o`` from the current state; a push that takes it
  off the footprint (termination rule 2) solves the sub-goal. Each failed push reports its
  **blocking object** ``b``.
* **Level 2** — back at the state before Level 1, every push of ``b`` whose goal is to
  leave the region ``o`` would have swept (``geometry.push_sweep``); from each state where
  ``b`` left it, ``o``'s pushes are retried.
* **Level k** — the same, recursively, for the objects that blocked level k − 1, up to the
  depth limit.

Pruned without simulating: directions along which the object could not leave its region
even unobstructed; pushes of an object that has used its k pushes; a (state, object,
goal) already expanded in this search; and a push already simulated from the same state
towards the same region is taken from a cache. Every push simulated is counted, and the
search ends when its budget (time, pushes) runs out.

The search only sees ``simulate_fn(state, push, region) -> PushOutcome``; it knows nothing
of pymunk. Everything it does is recorded in a :class:`~namo_edu.trace.SearchTrace`.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import time
from collections import deque
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, TypeGuard

import numpy as np
import shapely
from shapely.geometry.base import BaseGeometry

from .events import (
    BlockerFound,
    LevelEntered,
    NodeExpanded,
    Pruned,
    PushSimulated,
    Queue,
    QueuedTask,
    SubgoalFailed,
    SubgoalSolved,
    SubgoalStarted,
    TaskQueued,
    TypedEvent,
)
from .geometry import push_sweep, shares_area
from .model import AREA_EPS, NamoError, Point, Pose, Push, PushOutcome, Room, Scenario, WorldState
from .trace import SearchTrace, TraceNode

SimulateFn = Callable[[WorldState, Push, BaseGeometry | None], PushOutcome]


# ---------------------------------------------------------------------------- the means-end rules


@dataclass(frozen=True)
class PushView:
    """One simulated push, as the means-end rules see it (Sec. IV-B).

    Parameters
    ----------
    object
        The pushed object.
    angle
        The push direction (rad).
    status
        How the push ended: ``"cleared"`` (it left its region, rule 2), ``"blocked"`` (rule
        1), ``"capped"`` or ``"infeasible"``.
    blocking
        The blocking object it met (an object's name or ``"wall"``), or None.
    pushable
        Whether ``blocking`` is a movable object (one Level k + 1 may push).
    subgoal_met
        For a push of the sub-goal object: the sub-goal test on the footprint after the
        push (fewer objects on it than before the sub-goal). False for other pushes.
    level
        The level of the task the push belongs to (1 for the sub-goal object).
    depth_limit
        The IDBFS depth: the deepest level the search may queue.
    state
        The state after the push.
    """

    object: str
    angle: float
    status: str
    blocking: str | None
    pushable: bool
    subgoal_met: bool
    level: int
    depth_limit: int
    state: WorldState


@dataclass(frozen=True)
class TaskView:
    """A task of the BFS queue, as the means-end rules see and make it (Sec. IV-B).

    Parameters
    ----------
    object
        The object to push out of ``region``.
    region
        The region (an interned id, :meth:`PushSearch.region`): the footprint, or the sweep
        of the object above it in the chain.
    start
        The state to push from.
    stack
        The means-end chain above it: the (object, region) pairs to retry once ``object``
        has left its region, the last one first.
    level
        Its level: 1 for the sub-goal object, k + 1 for a blocking object met at Level k.
    """

    object: str
    region: int
    start: WorldState
    stack: tuple[tuple[str, int], ...]
    level: int


#: ``subgoal_test(before, after) -> bool`` (see :func:`subgoal_test`).
SubgoalFn = Callable[[tuple[str, ...], tuple[str, ...]], bool]
#: ``level1(push) -> "solved" | ("push", blocking object) | None`` (see :func:`level1_step`).
Level1Fn = Callable[[PushView], "str | tuple[str, str] | None"]
#: ``level2(task, push, sweep) -> ("front" | "back", TaskView) | None`` (see :func:`level2_step`).
Level2Fn = Callable[[TaskView, PushView, Callable[[], int]], "tuple[str, TaskView] | None"]


def subgoal_test(before: Sequence[str], after: Sequence[str]) -> bool:
    """The sub-goal test of Sec. IV-C: fewer objects overlap the footprint than before.

    Parameters
    ----------
    before
        The objects on the footprint when the sub-goal was set.
    after
        The objects on it after the push.

    Returns
    -------
    bool

    Examples
    --------
    >>> subgoal_test(("o11", "o13"), ("o11",)), subgoal_test(("o13",), ("o12",))
    (True, False)
    """
    return len(after) < len(before)


def level1_step(push: PushView) -> str | tuple[str, str] | None:
    """Level 1 (Sec. IV-B): what a push of the sub-goal object leads to.

    Parameters
    ----------
    push
        The push, with the sub-goal test's verdict (:attr:`PushView.subgoal_met`).

    Returns
    -------
    str, tuple or None
        ``"solved"`` when it left the footprint and the sub-goal test holds;
        ``("push", b)`` when it met a movable blocking object ``b`` and the IDBFS depth
        allows Level 2 (the search then queues ``b``, to be pushed out of the region this
        push would sweep); None otherwise.
    """
    if push.status == "cleared" and push.subgoal_met:
        return "solved"
    if push.pushable and push.blocking is not None and push.level < push.depth_limit:
        return ("push", push.blocking)
    return None


def level2_step(task: TaskView, push: PushView, sweep: Callable[[], int]) -> tuple[str, TaskView] | None:
    """Level k ≥ 2 (Sec. IV-B, means-end): what a push of a blocking object leads to.

    Parameters
    ----------
    task
        The task the push belongs to (its ``stack`` is not empty).
    push
        The push.
    sweep
        ``sweep()``: the region ``task.object`` would sweep along the push's direction (an
        interned id; call it only when it is needed).

    Returns
    -------
    tuple or None
        ``("front", retry)`` when the blocking object left its region: the object above it
        in the chain is retried from the state after the push, at the front of the queue;
        ``("back", deeper)`` when the push met a movable blocking object and the depth
        allows Level k + 1: that object, to be pushed out of ``sweep()``, from the same
        start state, with this task pushed on the chain; None otherwise.
    """
    if push.status == "cleared":
        (up, region), rest = task.stack[-1], task.stack[:-1]
        return "front", TaskView(up, region, push.state, rest, task.level)
    if push.pushable and push.blocking is not None and push.level < push.depth_limit:
        chain = (*task.stack, (task.object, task.region))
        return "back", TaskView(push.blocking, sweep(), task.start, chain, task.level + 1)
    return None


@dataclass(frozen=True)
class SearchRules:
    """The means-end rules of the push search, which an exercise may replace.

    Parameters
    ----------
    subgoal_test
        The sub-goal test (:func:`subgoal_test`).
    level1
        What a push of the sub-goal object leads to (:func:`level1_step`).
    level2
        What a push of a blocking object leads to (:func:`level2_step`).
    """

    subgoal_test: SubgoalFn = subgoal_test
    level1: Level1Fn = level1_step
    level2: Level2Fn = level2_step


class SearchOptionError(NamoError):
    """Impossible search options (negative L_max, zero directions, non-positive limits).

    Raised by :meth:`SearchSettings.check`; takes the arguments of
    :class:`~namo_edu.model.NamoError`, the field being the setting's name.
    """


#: The values of the search's reading switches (design §1.1), today's first.
READING_VALUES: dict[str, tuple[str, ...]] = {
    "endpoints": ("fixed", "sampled"),
    "corridor": ("path", "body"),
    "start_goal": ("free", "room"),
    "footprint": ("swept", "waypoints"),
}


@dataclass(frozen=True, slots=True)
class SearchSettings:
    """The search's parameters; defaults are the paper's (Sec. V).

    ``max_level`` is L_max; ``samples`` the footprint samples per IDBFS depth;
    ``directions`` the push directions (24: π/12 apart); ``pushes_per_object`` is k (None:
    the number of objects initially on the footprint, Sec. III); ``time_limit`` (s) and
    ``max_pushes`` are the budget; ``push_distance`` caps each push (rule 3). The RRT
    settings serve the ``rrt`` and ``mincol`` planners; ``shrink`` and ``idbfs`` switch the
    shrinking loop and the iterative deepening off ("break it" ablations): without IDBFS
    only the depth ``max_level`` is searched.

    Parameters
    ----------
    max_level
        L_max, the deepest level of push planning (paper: 3).
    samples
        Footprint samples (straight path placements or RRT paths) per IDBFS depth (paper: 20).
    directions
        Push directions, ``2π/directions`` apart (paper: 24, π/12 apart).
    pushes_per_object
        k, the pushes allowed per object; None: the number of objects initially on the
        footprint (paper Sec. III).
    time_limit
        Seconds for one planner run.
    max_pushes
        Simulated pushes for one planner run.
    push_distance
        The distance cap of one push (cm), termination rule (3); None: no cap, so a push
        ends by rules (1) and (2) only (the paper's text has no cap; reading ``push cap``,
        design §1.1). The search then asks the simulation for pushes with
        ``max_distance=math.inf``, and its pruning and Level-2 sweeps look as far as the
        object can go before a wall (:meth:`PushSearch.reach`).
    rrt_iterations
        RRT-Connect iterations per attempt of the shrinking loop.
    rrt_attempt_time
        Seconds per RRT-Connect attempt: a safety net, as attempts end by iterations.
    rrt_step
        The longest RRT-Connect edge (in the SE(2) metric, cm).
    rrt_resolution
        RRT-Connect's edge-checking resolution (in the metric, cm).
    shortcut
        Shortcut attempts on each RRT-Connect path (0: none).
    shrink
        Run the shrinking loop (False: full-size RRT-Connect only, ablation ``no-shrink``).
    idbfs
        Deepen from depth 0 to L_max (False: search depth L_max only, ablation ``no-idbfs``).
    endpoints
        Reading ``endpoints`` (design §1.1) for ``rrt`` and ``mincol``: ``"fixed"``, the
        scenario's start and goal; ``"sampled"``, each footprint sample draws its own start
        in the first 2 cm and goal in the last 2 cm of x, any y and θ — Sec. III: "The start
        and goal position are sampled … only valid if … the rigid body (for the minimal
        collision planner) fits within the rectangle".
    corridor
        Reading ``corridor``: ``"path"``, the straight path is the paper's 1.5 cm wide
        rectangle ("path … width of 1.5 cm", Sec. V); ``"body"``, it is as wide as the
        robot (2.25 cm), so a straight-line plan is judged as a robot that must fit.
    start_goal
        Reading ``start/goal`` for sampled endpoints: ``"room"``, any pose whose body fits
        in the room ("only valid if … the rigid body … fits within the rectangle");
        ``"free"``, a pose whose full-size body overlaps no object where one exists.
    footprint
        Reading ``mincol footprint``: ``"swept"``, the full-size body along the densified
        path; ``"waypoints"``, the body at the RRT path's own waypoints only ("Samples of
        the discrete start to goal waypoints of the rigid body are inputted as the goal
        configuration in the push planner", Sec. IV-A).
    """

    max_level: int = 3
    samples: int = 20
    directions: int = 24
    pushes_per_object: int | None = None
    time_limit: float = 120.0
    max_pushes: int = 500_000
    push_distance: float | None = 10.0
    rrt_iterations: int = 1500
    rrt_attempt_time: float = 30.0  # a safety net: attempts end by iterations, so seeds replay
    rrt_step: float = 1.0
    rrt_resolution: float = 0.1
    shortcut: int = 200
    shrink: bool = True
    idbfs: bool = True
    endpoints: str = "fixed"
    corridor: str = "path"
    start_goal: str = "free"
    footprint: str = "swept"

    def depths(self) -> range:
        """The IDBFS depth limits to search, in order (Sec. IV-C).

        Returns
        -------
        range
            0 … L_max, or only L_max when ``idbfs`` is off.

        Examples
        --------
        >>> list(SearchSettings().depths()), list(SearchSettings(idbfs=False).depths())
        ([0, 1, 2, 3], [3])
        """
        return range(self.max_level + 1) if self.idbfs else range(self.max_level, self.max_level + 1)

    def check(self, source: str = "options") -> None:
        """Refuse impossible settings, naming the first bad one.

        Parameters
        ----------
        source
            Who gave the settings, for the error message.

        Raises
        ------
        SearchOptionError
            For L_max < 0, fewer than 1 sample, direction, push per object, simulated push
            or RRT iteration, negative shortcut attempts, or a time limit, push distance,
            RRT attempt time, step or resolution that is not positive and finite.

        Examples
        --------
        >>> SearchSettings(max_level=-1).check("cli")
        Traceback (most recent call last):
        ...
        namo_edu.push_search.SearchOptionError: cli: max_level: must be ≥ 0, got -1
        """
        _check_least(self, source, (("max_level", 0), ("samples", 1), ("directions", 1),
                                    ("pushes_per_object", 1)))
        for name, allowed in READING_VALUES.items():
            if getattr(self, name) not in allowed:
                raise SearchOptionError(source, name, f"must be one of {', '.join(allowed)}, "
                                        f"got {getattr(self, name)!r}")
        for name in ("time_limit", "push_distance", "rrt_attempt_time", "rrt_step", "rrt_resolution"):
            v = getattr(self, name)
            if v is None and name == "push_distance":
                continue
            if not (v > 0 and math.isfinite(v)):
                raise SearchOptionError(source, name, f"must be positive and finite, got {v!r}")
        _check_least(self, source, (("max_pushes", 1), ("rrt_iterations", 1), ("shortcut", 0)))


def _check_least(settings: SearchSettings, source: str, least: tuple[tuple[str, int], ...]) -> None:
    """Refuse the first count setting below its least value (``pushes_per_object`` may be None)."""
    for name, low in least:
        v = getattr(settings, name)
        if v is None and name == "pushes_per_object":
            continue
        if v < low:
            raise SearchOptionError(source, name, f"must be ≥ {low}, got {v}")


@dataclass(frozen=True, slots=True)
class PlannedPush:
    """A push of a plan: object, direction, the distance simulated, and its level.

    Parameters
    ----------
    object
        The pushed object's name.
    angle
        The push direction φ (rad).
    distance
        How far the pusher travelled in the simulation (cm).
    level
        The level of push planning that made it: 1 for a push of the sub-goal object,
        2 for a push of its blocking object, and so on.
    """

    object: str
    angle: float
    distance: float
    level: int


class BudgetExhausted(Exception):
    """The search ran out of time or pushes.

    Not an error: the planners catch it and return a failed plan whose reason is its
    message.
    """


class Budget:
    """Time and push limits shared by every search of one planner run.

    The clock starts when the budget is made.

    Parameters
    ----------
    time_limit
        Seconds from now.
    max_pushes
        Pushes that may be simulated (cached pushes are free).

    Attributes
    ----------
    pushes : int
        Pushes simulated so far.
    physics_time : float
        Seconds spent in the simulation so far.

    Examples
    --------
    >>> budget = Budget(10.0, 2)
    >>> budget.spend_push(); budget.spend_push(); budget.pushes
    2
    >>> budget.spend_push()
    Traceback (most recent call last):
    ...
    namo_edu.push_search.BudgetExhausted: push budget of 2 pushes used up
    """

    def __init__(self, time_limit: float, max_pushes: int) -> None:
        self.start = time.perf_counter()
        self.deadline = self.start + time_limit
        self.time_limit = time_limit
        self.max_pushes = max_pushes
        self.pushes = 0
        self.physics_time = 0.0

    def elapsed(self) -> float:
        """Seconds since the budget was made.

        Returns
        -------
        float
            Wall-clock seconds (``time.perf_counter``).
        """
        return time.perf_counter() - self.start

    def spend_push(self) -> None:
        """Count one simulated push, if the budget allows it.

        Raises
        ------
        BudgetExhausted
            If ``max_pushes`` pushes have been simulated, or the time limit has passed.
        """
        if self.pushes >= self.max_pushes:
            raise BudgetExhausted(f"push budget of {self.max_pushes} pushes used up")
        if time.perf_counter() > self.deadline:
            raise BudgetExhausted(f"time limit of {self.time_limit:g} s reached")
        self.pushes += 1


@dataclass(frozen=True, slots=True)
class _Task:
    """A queued expansion: push ``obj`` out of ``region`` from ``start``.

    ``stack`` holds the means-end chain above it: the (object, region) pairs to retry once
    ``obj`` has left its region; ``chain`` the pushes made so far on the way.
    """

    parent: int
    obj: str
    region: int
    start: WorldState
    stack: tuple[tuple[str, int], ...]
    level: int
    chain: tuple[PlannedPush, ...]

    def retry_above(self, parent: int, start: WorldState, chain: tuple[PlannedPush, ...]) -> _Task:
        """Means-end: the object above in the chain, retried from ``start`` (Sec. IV-B)."""
        up_obj, up_region = self.stack[-1]
        return _Task(parent, up_obj, up_region, start, self.stack[:-1], self.level, chain)

    def pushes_of_obj(self) -> int:
        """How many pushes of this task's object its chain already holds."""
        return sum(1 for p in self.chain if p.object == self.obj)


class _Queue:
    """The BFS queue of one sub-goal; :meth:`view` is what the events carry (Sec. IV-C)."""

    def __init__(self) -> None:
        self._tasks: deque[_Task] = deque()
        self._view: Queue | None = ()

    def __bool__(self) -> bool:
        return bool(self._tasks)

    def popleft(self) -> _Task:
        self._view = None
        return self._tasks.popleft()

    def append(self, task: _Task) -> None:
        self._view = None
        self._tasks.append(task)

    def insert(self, position: int, task: _Task) -> None:
        self._view = None
        self._tasks.insert(position, task)

    def view(self) -> Queue:
        """The waiting tasks, front first, as (node, object, level)."""
        if self._view is None:
            self._view = tuple(QueuedTask(t.parent, t.obj, t.level) for t in self._tasks)
        return self._view


@dataclass(frozen=True, slots=True)
class _Subgoal:
    """One sub-goal's search: the object, its footprint, the depth limit and the counts."""

    target: str
    footprint: int
    depth_limit: int
    placement: int
    before: tuple[str, ...]  # the objects on the footprint before it: the sub-goal test's count
    used: Mapping[str, int]  # pushes per object made by earlier sub-goals
    k_max: int


class _SearchCache:
    """What the search remembers across footprints and depths (one planner run).

    Regions (footprints and Level k + 1 sweeps) are interned by shape, one trace entry
    each; overlaps are cached per (state, region); a push simulated once from a state
    towards a region is replayed from the push cache; a sweep is made once per (region,
    object, direction, state); whether an object could leave a region in a direction is
    decided once per (region, object, pose, direction).
    """

    def __init__(self, scenario: Scenario, trace: SearchTrace) -> None:
        self.scenario = scenario
        self.trace = trace
        self.regions: list[BaseGeometry] = []
        self._region_keys: dict[bytes, int] = {}
        self._overlaps: dict[tuple[WorldState, int], tuple[str, ...]] = {}
        self._pushes: dict[tuple[WorldState, str, int, int], PushOutcome] = {}
        self._sweeps: dict[tuple[int, str, int, int], int] = {}
        #: :meth:`PushSearch._can_leave` per (region, object, its pose, direction).
        self.leaves: dict[tuple[int, str, Pose, float], bool] = {}
        self._index = {o.name: i for i, o in enumerate(scenario.obstacles)}

    def region(self, geom: BaseGeometry) -> int:
        """The id of a region (the same for an equal shape), recorded in the trace once."""
        key = shapely.to_wkb(geom)
        rid = self._region_keys.get(key)
        if rid is None:
            shapely.prepare(geom)
            rid = len(self.regions)
            self.regions.append(geom)
            self._region_keys[key] = rid
            tid = self.trace.region_id(_polygons(geom))
            assert tid == rid
        return rid

    def pose(self, state: WorldState, name: str) -> Pose:
        """The object's pose at ``state``."""
        return state.poses[self._index[name]]

    def polygon(self, state: WorldState, name: str) -> tuple[Point, ...]:
        """The object's polygon at ``state``."""
        i = self._index[name]
        return self.scenario.obstacles[i].placed(state.poses[i])

    def overlap(self, state: WorldState, region: int, parent: WorldState | None,
                moved: Sequence[str]) -> tuple[str, ...]:
        """See :meth:`PushSearch.overlap`."""
        key = (state, region)
        cached = self._overlaps.get(key)
        if cached is not None:
            return cached
        geom = self.regions[region]
        base = self._overlaps.get((parent, region)) if parent is not None else None
        if base is None:
            names = [o.name for o in self.scenario.obstacles]
        else:
            names = sorted(set(base) | set(moved), key=self._index.__getitem__)
        out = []
        for name in names:
            if base is not None and name not in moved:
                out.append(name)
                continue
            if shares_area(geom, shapely.Polygon(self.polygon(state, name))):
                out.append(name)
        result = tuple(out)
        self._overlaps[key] = result
        return result

    def push(self, key: tuple[WorldState, str, int, int],
             simulate: Callable[[], PushOutcome]) -> tuple[PushOutcome, bool]:
        """The outcome of the push ``key`` = (state, object, direction, region), and whether cached."""
        out = self._pushes.get(key)
        if out is not None:
            return out, True
        out = self._pushes[key] = simulate()
        return out, False

    def sweep(self, key: tuple[int, str, int, int], make: Callable[[], BaseGeometry]) -> int:
        """The region id of the sweep ``key`` = (region, object, direction, state id)."""
        sweep = self._sweeps.get(key)
        if sweep is None:
            sweep = self._sweeps[key] = self.region(make())
        return sweep


@dataclass(frozen=True, slots=True)
class SubgoalSolution:
    """The plan that solved one sub-goal: its pushes and the state after them.

    Parameters
    ----------
    pushes
        The means-end chain of pushes, in the order they are made (blocking objects
        first, the sub-goal object last).
    state
        The state after the last push.
    """

    pushes: tuple[PlannedPush, ...]
    state: WorldState


@dataclass(frozen=True, slots=True)
class ClearResult:
    """The outcome of clearing one footprint at one depth limit.

    Parameters
    ----------
    success
        True when no object overlaps the footprint any more.
    reason
        Why it failed (the sub-goal without a plan, or the objects left), or
        ``"footprint cleared"``.
    pushes
        The pushes found, sub-goal after sub-goal (those of the solved sub-goals on
        failure).
    state
        The state after those pushes.
    """

    success: bool
    reason: str
    pushes: tuple[PlannedPush, ...]
    state: WorldState


class PushSearch:
    """Means-end BFS push planning for one planner run (Sec. IV-B, IV-C).

    One instance serves every footprint and depth of a run: its push cache and its budget
    are shared.

    Parameters
    ----------
    scenario
        The scenario searched.
    simulate_fn
        ``simulate_fn(state, push, region) -> PushOutcome``, e.g.
        :meth:`namo_edu.physics.World.simulate_push`; the search knows nothing else of the
        physics.
    settings
        Push directions, push distance, k and the depth settings.
    trace
        The search trace every expansion is recorded in.
    budget
        The time and push budget of the whole run.

    Examples
    --------
    Regions are interned, and overlaps with them computed, without any physics:

    >>> from namo_edu import scenarios
    >>> from namo_edu.geometry import straight_path
    >>> scene = scenarios.fig3_scene()
    >>> def no_physics(state, push, region):
    ...     raise AssertionError("no push is simulated here")
    >>> search = PushSearch(scene, no_physics, SearchSettings(), SearchTrace(), Budget(10.0, 100))
    >>> fp = search.region(straight_path((9.5, 4.0), 0.0, scene.path))
    >>> fp, search.overlap(scene.initial_state(), fp)  # the sub-goals
    (0, ('o11', 'o13'))
    >>> len(search.angles)  # 24 push directions, π/12 apart
    24
    """

    def __init__(
        self, scenario: Scenario, simulate_fn: SimulateFn, settings: SearchSettings,
        trace: SearchTrace, budget: Budget, rules: SearchRules | None = None,
    ) -> None:
        self.scenario = scenario
        self.simulate_fn = simulate_fn
        self.rules = rules or SearchRules()
        self.settings = settings
        self.trace = trace
        self.budget = budget
        self._cache = _SearchCache(scenario, trace)
        self._movable = {o.name: o.movable for o in scenario.obstacles}
        self.angles = [2 * math.pi * k / settings.directions for k in range(settings.directions)]

    # ------------------------------------------------------------------ regions

    def region(self, geom: BaseGeometry) -> int:
        """Intern a region (footprint or sweep): one id, one trace entry, per shape.

        Parameters
        ----------
        geom
            A footprint or a Level-2 sweep; it is prepared in place for fast tests.

        Returns
        -------
        int
            The region's id, the same for an equal shape; it is also its index in the
            trace's ``regions``.
        """
        return self._cache.region(geom)

    def overlap(self, state: WorldState, region: int, parent: WorldState | None = None,
                moved: Sequence[str] = ()) -> tuple[str, ...]:
        """Objects overlapping a region at a state (updated from the parent's where cheap).

        Parameters
        ----------
        state
            The object poses.
        region
            A region id from :meth:`region`.
        parent
            A state this one was pushed from, if known: only the objects in ``moved``
            are tested again.
        moved
            The objects that moved between ``parent`` and ``state``.

        Returns
        -------
        tuple of str
            The overlapping objects' names, in object order (cached per state and region).
        """
        return self._cache.overlap(state, region, parent, moved)

    # ------------------------------------------------------------------ pushes

    def _simulate(self, state: WorldState, obj: str, k: int, region: int) -> tuple[PushOutcome, bool]:
        def simulate() -> PushOutcome:
            self.budget.spend_push()
            t0 = time.perf_counter()
            cap = self.settings.push_distance
            # No cap (reading "push cap = none", design §1.1): math.inf asks the simulation
            # for no rule (3), whatever its own default.
            out = self.simulate_fn(state, Push(obj, self.angles[k], math.inf if cap is None else cap),
                                   self._cache.regions[region])
            self.budget.physics_time += time.perf_counter() - t0
            return out

        return self._cache.push((state, obj, k, region), simulate)

    def reach(self, state: WorldState, obj: str, angle: float) -> float:
        """The longest push of ``obj`` along ``angle`` the search considers (cm).

        The push cap (``settings.push_distance``, rule 3); with no cap (reading
        ``push cap = none``, design §1.1), how far the object can translate along
        ``angle`` before it meets a wall — rule (1) ends every push there at the latest.

        Parameters
        ----------
        state
            The object poses.
        obj
            The object's name.
        angle
            The push direction φ (rad).

        Returns
        -------
        float
            The distance (cm), ≥ 0.

        Examples
        --------
        >>> from namo_edu import scenarios
        >>> scene = scenarios.fig3_scene()  # o13 spans x 4.75 … 7.25 in a 19 cm wide room
        >>> def no_physics(state, push, region):
        ...     raise AssertionError("no push is simulated here")
        >>> search = PushSearch(scene, no_physics, SearchSettings(push_distance=None),
        ...                     SearchTrace(), Budget(10.0, 100))
        >>> round(search.reach(scene.initial_state(), "o13", 0.0), 6)
        11.75
        """
        cap = self.settings.push_distance
        if cap is not None:
            return cap
        return free_travel(self._cache.polygon(state, obj), angle, self.scenario.room)

    def _can_leave(self, state: WorldState, obj: str, angle: float, region: int) -> bool:
        """Could the object leave the region along ``angle`` if nothing were in its way?"""
        key = (region, obj, self._cache.pose(state, obj), angle)
        known = self._cache.leaves.get(key)
        if known is None:
            known = self._cache.leaves[key] = self._leaves(state, obj, angle, region)
        return known

    def _leaves(self, state: WorldState, obj: str, angle: float, region: int) -> bool:
        """Is the object, moved along ``angle`` by some sample of its reach, off the region?

        All the samples are tested at once; an intersection is built only for a moved
        object that crosses the region's boundary, the farthest first.
        """
        geom = self._cache.regions[region]
        verts = np.asarray(self._cache.polygon(state, obj), dtype=float)
        cap = self.reach(state, obj, angle)
        # Samples 1.25 cm apart (8 over the paper's 10 cm cap); more over a longer reach.
        steps = 8 if self.settings.push_distance is not None else max(8, math.ceil(cap / 1.25))
        ux, uy = math.cos(angle), math.sin(angle)
        shifts = np.array([(ux * (cap * j / steps), uy * (cap * j / steps)) for j in range(1, steps + 1)])
        moved = shapely.polygons(verts[None, :, :] + shifts[:, None, :])
        if not shapely.intersects(geom, moved).all():
            return True
        inside = shapely.contains(geom, moved)
        if (shapely.area(moved[inside]) <= AREA_EPS).any():
            return True
        return any(not shares_area(geom, m) for m in moved[~inside][::-1])

    # ------------------------------------------------------------------ the search

    def clear_footprint(
        self, state: WorldState, footprint: BaseGeometry, depth_limit: int, placement: int,
        order: Callable[[str], float] | None = None,
    ) -> ClearResult:
        """Clear every object off ``footprint``, sub-goal by sub-goal (Sec. IV-C).

        ``order`` ranks the sub-goals (e.g. by position along the path); the first plan for
        each sub-goal is kept. Raises :class:`BudgetExhausted` when the budget runs out.

        Each sub-goal is solved by BFS over Level 1, Level 2, … up to ``depth_limit``
        (Sec. IV-B); the next starts from the state the previous one's plan left. A
        sub-goal succeeds when fewer objects overlap the footprint than before it.

        Parameters
        ----------
        state
            The state to start from.
        footprint
            The region to clear (a straight path, or a swept robot body).
        depth_limit
            The IDBFS depth limit: blocking objects are pushed at levels up to it (Level 1
            is always searched; the planners do not call this at depth 0).
        placement
            The footprint sample's index, recorded in the trace.
        order
            Sub-goal ranking key (lower first); object order if None.

        Returns
        -------
        ClearResult
            Success, or the first sub-goal that had no plan; the pushes and final state.

        Raises
        ------
        BudgetExhausted
            When the time or push budget runs out.
        """
        fp = self.region(footprint)
        initial = self.overlap(state, fp)
        k_max = self.settings.pushes_per_object or max(1, len(initial))
        used: dict[str, int] = {}
        pushes: list[PlannedPush] = []
        while True:
            on = list(self.overlap(state, fp))
            if not on:
                break
            if order is not None:
                on.sort(key=order)
            target = on[0]
            sg = _Subgoal(target, fp, depth_limit, placement, self.overlap(state, fp), used, k_max)
            sol = self._solve_subgoal(sg, state)
            if sol is None:
                self.trace.record(SubgoalFailed(target, depth_limit, placement))
                return ClearResult(False, f"sub-goal {target} has no plan within Level "
                                   f"{depth_limit}", tuple(pushes), state)
            for p in sol.pushes:
                used[p.object] = used.get(p.object, 0) + 1
            pushes.extend(sol.pushes)
            state = sol.state
        left = self.overlap(state, fp)
        if left:
            return ClearResult(False, f"objects {', '.join(left)} stay on the footprint",
                               tuple(pushes), state)
        return ClearResult(True, "footprint cleared", tuple(pushes), state)

    def _solve_subgoal(self, sg: _Subgoal, state: WorldState) -> SubgoalSolution | None:
        """Means-end BFS for one sub-goal: Level 1, then Level k + 1 for blocking objects (Sec. IV-B)."""
        root = self._record_root(sg, state)
        queue = _Queue()
        self._queue(queue, _Task(root.id, sg.target, sg.footprint, state, (), 1, ()))
        expanded: set[tuple[WorldState, str, int, tuple[tuple[str, int], ...]]] = set()
        levels_seen = {1}
        self._say(LevelEntered(1, sg.target), queue)
        while queue:
            task = queue.popleft()  # BFS: the front task
            self._say(NodeExpanded(task.parent, task.obj, task.level, **self._task_fields(task)), queue)
            key = (task.start, task.obj, task.region, task.stack)
            if key in expanded:  # Sec. IV-C: a (state, object, region, goal) expanded before
                self._prune(task, queue, "duplicate", "duplicate: this object was already pushed out of "
                            "this region from this state")
                continue
            expanded.add(key)
            if task.level not in levels_seen:
                levels_seen.add(task.level)
                self._say(LevelEntered(task.level, task.obj), queue)
            if task.obj not in self.overlap(task.start, task.region):
                # A push further down the chain already moved this object out of its region:
                # there is nothing to push (Sec. III asks d > 0 of every push).
                self._prune(task, queue, "already-out", f"{task.obj} is already out of its region: no push "
                            "needed")
                if task.stack:  # Sec. IV-B means-end: go on up the chain, retry the object above
                    self._queue(queue, task.retry_above(task.parent, task.start, task.chain), 0)
                elif self._fewer_on_footprint(sg, task.start):  # Sec. IV-C: the sub-goal test
                    self.trace.record(SubgoalSolved(task.parent, sg.target, len(task.chain)))
                    return SubgoalSolution(task.chain, task.start)
                continue
            if sg.used.get(task.obj, 0) + task.pushes_of_obj() >= sg.k_max:  # Sec. III: k pushes per object
                self._prune(task, queue, "k-pushes", f"{task.obj} has used its {sg.k_max} pushes")
                continue
            solution = self._expand(sg, task, queue)
            if solution is not None:
                return solution
        return None

    def _expand(self, sg: _Subgoal, task: _Task, queue: _Queue) -> SubgoalSolution | None:
        """Every push direction of the task's object; queue retries and Level k + 1 tasks (Sec. IV-B)."""
        start_overlap = self.overlap(task.start, sg.footprint)
        retries = 0
        for k, angle in enumerate(self.angles):
            if not self._can_leave(task.start, task.obj, angle, task.region):
                self._say(Pruned(task.parent, task.obj, angle, reason="cannot leave its region in this "
                                 "direction", rule="cannot-clear"), queue)
                continue
            out, cached = self._simulate(task.start, task.obj, k, task.region)
            after = self.overlap(out.state, sg.footprint, task.start, out.moved)
            top = not task.stack  # the sub-goal object itself, not a blocking object
            push = PushView(task.obj, angle, out.status, out.blocking, self._pushable(out.blocking),
                            top and self._fewer(sg, after), task.level, sg.depth_limit, out.state)
            if top:  # Level 1: solved, or push the blocking object at Level 2 (Sec. IV-B, IV-C)
                step1 = self.rules.level1(push)
                solved, step = step1 == "solved", None
                if isinstance(step1, tuple):
                    step = ("back", TaskView(step1[1], self._sweep(task, k, angle), task.start,
                                             ((task.obj, task.region),), task.level + 1))
            else:  # Level k ≥ 2, means-end: retry the object above, or go one level deeper
                sweep = functools.partial(self._sweep, task, k, angle)
                solved, step = False, self.rules.level2(self._view(task), push, sweep)
            retry = step is not None and step[0] == "front"
            result = "solved" if solved else "subgoal" if retry else "failed"
            node = self._record_push(sg, task, angle, out, cached, (start_overlap, after), result, queue)
            chain = (*task.chain, PlannedPush(task.obj, angle, out.distance, task.level))
            if solved:
                self.trace.record(SubgoalSolved(node, sg.target, len(chain)))
                return SubgoalSolution(chain, out.state)
            if step is not None and retry:
                # Sec. IV-B means-end: the blocker is out of the way; retry the object above
                # it, at the FRONT of the queue (in order): a retry completes a chain.
                self._queue(queue, self._task(node, step[1], chain), retries)
                retries += 1
            elif step is not None:
                # Sec. IV-B Level k+1: from the same start state, push the blocking object
                # out of the region this object would sweep along this direction.
                self._queue(queue, self._task(node, step[1], task.chain))
        return None

    @staticmethod
    def _view(task: _Task) -> TaskView:
        return TaskView(task.obj, task.region, task.start, task.stack, task.level)

    @staticmethod
    def _task(parent: int, view: TaskView, chain: tuple[PlannedPush, ...]) -> _Task:
        return _Task(parent, view.object, view.region, view.start, view.stack, view.level, chain)

    def _fewer(self, sg: _Subgoal, after: tuple[str, ...]) -> bool:
        """Sec. IV-C, the sub-goal test (:attr:`SearchRules.subgoal_test`)."""
        return self.rules.subgoal_test(sg.before, after)

    def _fewer_on_footprint(self, sg: _Subgoal, state: WorldState) -> bool:
        return self._fewer(sg, self.overlap(state, sg.footprint))

    def _pushable(self, blocker: str | None) -> TypeGuard[str]:
        """A blocking object that Level k + 1 may push: a movable object, not a wall."""
        return blocker is not None and blocker != "wall" and self._movable[blocker]

    def _sweep(self, task: _Task, k: int, angle: float) -> int:
        """The region ``task.obj`` would sweep along direction ``k`` (``geometry.push_sweep``)."""
        def make() -> BaseGeometry:
            return push_sweep(self._cache.polygon(task.start, task.obj), angle,
                              self._cache.regions[task.region], self.reach(task.start, task.obj, angle))

        return self._cache.sweep((task.region, task.obj, k, self.trace.state_id(task.start)), make)

    # ------------------------------------------------------------------ what the trace records

    def _say(self, event: TypedEvent, queue: _Queue) -> None:
        """Record an event of the search with the queue after it."""
        self.trace.record(dataclasses.replace(event, queue=queue.view()))

    def _task_fields(self, task: _Task) -> dict[str, Any]:
        return {"state": self.trace.state_id(task.start), "region": task.region, "stack": task.stack}

    def _queue(self, queue: _Queue, task: _Task, position: int | None = None) -> None:
        """Put ``task`` in the queue: at the back, or at ``position`` (a retry, at the front)."""
        if position is None:
            queue.append(task)
        else:
            queue.insert(position, task)
        self._say(TaskQueued(task.parent, task.obj, task.level, position, **self._task_fields(task)), queue)

    def _prune(self, task: _Task, queue: _Queue, rule: str, reason: str) -> None:
        """Record that ``rule`` (a key of ``events.PRUNE_RULES``) pruned the task, and why."""
        self._say(Pruned(task.parent, task.obj, reason=reason, rule=rule), queue)

    def _record_root(self, sg: _Subgoal, state: WorldState) -> TraceNode:
        """The root node of a sub-goal's tree, and its SubgoalStarted event."""
        sid = self.trace.state_id(state)
        root = self.trace.add_node(TraceNode(
            id=len(self.trace.nodes), parent=None, level=0, depth_limit=sg.depth_limit,
            placement=sg.placement, subgoal=sg.target, object=None, angle=None, region=sg.footprint,
            goal=sg.target, status="root", result="", distance=0.0, blocking=None, moved=(),
            before=sid, after=sid, overlap_before=sg.before, overlap_after=sg.before,
        ))
        self.trace.record(SubgoalStarted(root.id, sg.target, sg.before))
        return root

    def _record_push(self, sg: _Subgoal, task: _Task, angle: float, out: PushOutcome, cached: bool,
                     overlaps: tuple[tuple[str, ...], tuple[str, ...]], result: str, queue: _Queue) -> int:
        """A push's node, its PushSimulated event and, if it met one, its BlockerFound event."""
        node = self.trace.add_node(TraceNode(
            id=len(self.trace.nodes), parent=task.parent, level=task.level,
            depth_limit=sg.depth_limit, placement=sg.placement, subgoal=sg.target,
            object=task.obj, angle=angle, region=task.region,
            goal=task.stack[-1][0] if task.stack else sg.target, status=out.status,
            result=result, distance=out.distance, blocking=out.blocking,
            moved=out.moved, before=self.trace.state_id(task.start), after=self.trace.state_id(out.state),
            overlap_before=overlaps[0], overlap_after=overlaps[1], cached=cached, frames=out.frames,
        ))
        self._say(PushSimulated(node.id, task.obj, angle, out.status, cached), queue)
        if out.blocking is not None:
            self._say(BlockerFound(node.id, out.blocking, task.obj), queue)
        return node.id


def free_travel(vertices: Sequence[Point], angle: float, room: Room) -> float:
    """How far a polygon can translate along ``angle`` before it meets a wall of ``room``.

    The longest push along ``angle`` when the push has no distance cap: termination rule
    (1) ends it at the wall at the latest (Sec. IV-B; reading ``push cap = none``, design
    §1.1).

    Parameters
    ----------
    vertices
        The polygon (cm), inside the room.
    angle
        The direction (rad).
    room
        ``(xmin, ymin, xmax, ymax)`` (cm).

    Returns
    -------
    float
        The distance (cm), ≥ 0.

    Examples
    --------
    >>> square, room = [(1.0, 1.0), (3.0, 1.0), (3.0, 3.0), (1.0, 3.0)], (0.0, 0.0, 10.0, 5.0)
    >>> free_travel(square, 0.0, room), free_travel(square, math.pi / 2, room)
    (7.0, 2.0)
    """
    x0, y0, x1, y1 = room
    ux, uy = math.cos(angle), math.sin(angle)
    best = math.inf
    for x, y in vertices:
        if ux > 1e-12:
            best = min(best, (x1 - x) / ux)
        elif ux < -1e-12:
            best = min(best, (x0 - x) / ux)
        if uy > 1e-12:
            best = min(best, (y1 - y) / uy)
        elif uy < -1e-12:
            best = min(best, (y0 - y) / uy)
    return max(0.0, best)


def _polygons(geom: BaseGeometry) -> list[list[Point]]:
    parts = getattr(geom, "geoms", [geom])
    return [[(float(x), float(y)) for x, y in list(p.exterior.coords)[:-1]]
            for p in parts if not p.is_empty and p.geom_type == "Polygon"]
