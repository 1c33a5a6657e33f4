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

import math
import time
from collections import deque
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import shapely
from shapely.geometry.base import BaseGeometry

from .geometry import push_sweep
from .model import AREA_EPS, NamoError, Point, Push, PushOutcome, Room, Scenario, WorldState
from .trace import SearchTrace, TraceNode

SimulateFn = Callable[[WorldState, Push, BaseGeometry | None], PushOutcome]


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
        if self.max_level < 0:
            raise SearchOptionError(source, "max_level", f"must be ≥ 0, got {self.max_level}")
        if self.samples < 1:
            raise SearchOptionError(source, "samples", f"must be ≥ 1, got {self.samples}")
        if self.directions < 1:
            raise SearchOptionError(source, "directions", f"must be ≥ 1, got {self.directions}")
        if self.pushes_per_object is not None and self.pushes_per_object < 1:
            raise SearchOptionError(source, "pushes_per_object",
                                    f"must be ≥ 1, got {self.pushes_per_object}")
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
        if self.max_pushes < 1:
            raise SearchOptionError(source, "max_pushes", f"must be ≥ 1, got {self.max_pushes}")
        if self.rrt_iterations < 1:
            raise SearchOptionError(source, "rrt_iterations", f"must be ≥ 1, got {self.rrt_iterations}")
        if self.shortcut < 0:
            raise SearchOptionError(source, "shortcut", f"must be ≥ 0, got {self.shortcut}")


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
        trace: SearchTrace, budget: Budget,
    ) -> None:
        self.scenario = scenario
        self.simulate_fn = simulate_fn
        self.settings = settings
        self.trace = trace
        self.budget = budget
        self._cache: dict[tuple[WorldState, str, int, int], PushOutcome] = {}
        self._regions: list[BaseGeometry] = []
        self._region_keys: dict[bytes, int] = {}
        self._sweeps: dict[tuple[int, str, int, int], int] = {}
        self._overlaps: dict[tuple[WorldState, int], tuple[str, ...]] = {}
        self._movable = {o.name: o.movable for o in scenario.obstacles}
        self._index = {o.name: i for i, o in enumerate(scenario.obstacles)}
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
        key = shapely.to_wkb(geom)
        rid = self._region_keys.get(key)
        if rid is None:
            shapely.prepare(geom)
            rid = len(self._regions)
            self._regions.append(geom)
            self._region_keys[key] = rid
            tid = self.trace.region_id(_polygons(geom))
            assert tid == rid
        return rid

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
        key = (state, region)
        cached = self._overlaps.get(key)
        if cached is not None:
            return cached
        geom = self._regions[region]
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
            poly = shapely.Polygon(self._polygon(state, name))
            if geom.intersects(poly) and geom.intersection(poly).area > AREA_EPS:
                out.append(name)
        result = tuple(out)
        self._overlaps[key] = result
        return result

    def _polygon(self, state: WorldState, name: str) -> tuple[Point, ...]:
        i = self._index[name]
        return self.scenario.obstacles[i].placed(state.poses[i])

    # ------------------------------------------------------------------ pushes

    def _simulate(self, state: WorldState, obj: str, k: int, region: int) -> tuple[PushOutcome, bool]:
        key = (state, obj, k, region)
        out = self._cache.get(key)
        if out is not None:
            return out, True
        self.budget.spend_push()
        t0 = time.perf_counter()
        cap = self.settings.push_distance
        # No cap (reading "push cap = none", design §1.1): math.inf asks the simulation
        # for no rule (3), whatever its own default.
        out = self.simulate_fn(state, Push(obj, self.angles[k], math.inf if cap is None else cap),
                               self._regions[region])
        self.budget.physics_time += time.perf_counter() - t0
        self._cache[key] = out
        return out, False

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
        return free_travel(self._polygon(state, obj), angle, self.scenario.room)

    def _can_leave(self, state: WorldState, obj: str, angle: float, region: int) -> bool:
        """Could the object leave the region along ``angle`` if nothing were in its way?"""
        geom = self._regions[region]
        poly = shapely.Polygon(self._polygon(state, obj))
        cap = self.reach(state, obj, angle)
        # Samples 1.25 cm apart (8 over the paper's 10 cm cap); more over a longer reach.
        steps = 8 if self.settings.push_distance is not None else max(8, math.ceil(cap / 1.25))
        ux, uy = math.cos(angle), math.sin(angle)
        for j in range(1, steps + 1):
            t = cap * j / steps
            moved = shapely.affinity.translate(poly, ux * t, uy * t)
            if not geom.intersects(moved) or geom.intersection(moved).area <= AREA_EPS:
                return True
        return False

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
            sol = self._solve_subgoal(target, state, fp, depth_limit, placement, used, k_max)
            if sol is None:
                self.trace.emit("subgoal_failed", object=target, depth_limit=depth_limit,
                                placement=placement)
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

    def _solve_subgoal(
        self, target: str, state: WorldState, fp: int, depth_limit: int, placement: int,
        used: dict[str, int], k_max: int,
    ) -> SubgoalSolution | None:
        trace = self.trace
        before = self.overlap(state, fp)
        sid = trace.state_id(state)
        root = trace.add_node(TraceNode(
            id=len(trace.nodes), parent=None, level=0, depth_limit=depth_limit,
            placement=placement, subgoal=target, object=None, angle=None, region=fp,
            goal=target, status="root", result="", distance=0.0, blocking=None, moved=(),
            before=sid, after=sid, overlap_before=before, overlap_after=before,
        ))
        trace.emit("subgoal", node=root.id, object=target, overlapping=list(before))
        queue: deque[_Task] = deque([_Task(root.id, target, fp, state, (), 1, ())])
        trace.emit("queued", node=root.id, object=target, level=1)
        expanded: set[tuple[WorldState, str, int, tuple[tuple[str, int], ...]]] = set()
        levels_seen = {1}
        trace.emit("level", level=1, object=target)
        while queue:
            task = queue.popleft()
            trace.emit("expand", node=task.parent, object=task.obj, level=task.level)
            key = (task.start, task.obj, task.region, task.stack)
            if key in expanded:
                trace.emit("pruned", node=task.parent, object=task.obj, reason="duplicate: "
                           "this object was already pushed out of this region from this state")
                continue
            expanded.add(key)
            if task.level not in levels_seen:
                levels_seen.add(task.level)
                trace.emit("level", level=task.level, object=task.obj)
            region_now = self.overlap(task.start, task.region)
            if task.obj not in region_now:
                # A push further down the chain already moved this object out of its region:
                # there is nothing to push (Sec. III asks d > 0 of every push).
                trace.emit("pruned", node=task.parent, object=task.obj,
                           reason=f"{task.obj} is already out of its region: no push needed")
                if task.stack:  # means-end: go on up the chain, retry the object above
                    up_obj, up_region = task.stack[-1]
                    queue.appendleft(_Task(task.parent, up_obj, up_region, task.start, task.stack[:-1],
                                           task.level, task.chain))
                    trace.emit("queued", node=task.parent, object=up_obj, level=task.level, position=0)
                elif len(self.overlap(task.start, fp)) < len(before):  # Sec. IV-C: the sub-goal test
                    trace.emit("solved", node=task.parent, object=target, pushes=len(task.chain))
                    return SubgoalSolution(task.chain, task.start)
                continue
            in_chain = sum(1 for p in task.chain if p.object == task.obj)
            if used.get(task.obj, 0) + in_chain >= k_max:
                trace.emit("pruned", node=task.parent, object=task.obj,
                           reason=f"{task.obj} has used its {k_max} pushes")
                continue
            start_id = trace.state_id(task.start)
            start_overlap = self.overlap(task.start, fp)
            retries: list[int] = []
            for k, angle in enumerate(self.angles):
                if not self._can_leave(task.start, task.obj, angle, task.region):
                    trace.emit("pruned", node=task.parent, object=task.obj, angle=angle,
                               reason="cannot leave its region in this direction")
                    continue
                out, cached = self._simulate(task.start, task.obj, k, task.region)
                after = self.overlap(out.state, fp, task.start, out.moved)
                cleared = out.status == "cleared"
                top = not task.stack
                if top and cleared:
                    cleared = len(after) < len(before)  # Sec. IV-C: the sub-goal test
                push = PlannedPush(task.obj, angle, out.distance, task.level)
                result = ("solved" if top else "subgoal") if cleared else "failed"
                node = trace.add_node(TraceNode(
                    id=len(trace.nodes), parent=task.parent, level=task.level,
                    depth_limit=depth_limit, placement=placement, subgoal=target,
                    object=task.obj, angle=angle, region=task.region,
                    goal=task.stack[-1][0] if task.stack else target, status=out.status,
                    result=result, distance=out.distance, blocking=out.blocking,
                    moved=out.moved, before=start_id, after=trace.state_id(out.state),
                    overlap_before=start_overlap, overlap_after=after, cached=cached,
                    frames=out.frames,
                ))
                trace.emit("push", node=node.id, object=task.obj, angle=angle,
                           status=out.status, cached=cached)
                if out.blocking is not None:
                    trace.emit("blocker", node=node.id, object=out.blocking, blocked=task.obj)
                if cleared:
                    chain = (*task.chain, push)
                    if top:
                        trace.emit("solved", node=node.id, object=target, pushes=len(chain))
                        return SubgoalSolution(chain, out.state)
                    # Means-end: the blocker is out of the way; retry the object above it.
                    # Retries go to the front of the queue (in order): they complete a chain.
                    up_obj, up_region = task.stack[-1]
                    queue.insert(len(retries), _Task(node.id, up_obj, up_region, out.state,
                                                     task.stack[:-1], task.level, chain))
                    trace.emit("queued", node=node.id, object=up_obj, level=task.level,
                               position=len(retries))
                    retries.append(node.id)
                    continue
                blocker = out.blocking
                if (blocker is None or blocker == "wall" or not self._movable[blocker]
                        or task.level >= depth_limit):
                    continue
                # Level k+1: move the blocker out of the region this object would sweep.
                skey = (task.region, task.obj, k, start_id)
                sweep = self._sweeps.get(skey)
                if sweep is None:
                    geom = push_sweep(self._polygon(task.start, task.obj), angle,
                                      self._regions[task.region],
                                      self.reach(task.start, task.obj, angle))
                    sweep = self.region(geom)
                    self._sweeps[skey] = sweep
                queue.append(_Task(node.id, blocker, sweep, task.start,
                                   (*task.stack, (task.obj, task.region)), task.level + 1,
                                   task.chain))
                trace.emit("queued", node=node.id, object=blocker, level=task.level + 1)
        return None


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
