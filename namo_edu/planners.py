"""The paper's planners and their plan files (design §2.5, §4.2).

* ``straight`` — the straight-line push planner: placement heuristic (Sec. IV-A) and
  Iterative-Deepening BFS push planning (Sec. IV-C) over the straight path ``O_n``.
* ``rrt`` — the baseline: RRT-Connect with the full-size body, no pushes (Sec. V).
* ``mincol`` — the minimal collision push planner: the shrinking RRT-Connect gives a path
  (Sec. IV-A), the full-size body swept along it is the footprint, and IDBFS push
  planning clears it (Sec. IV-C).

Every planner returns a :class:`PlanResult`: success or a reason, the pushes, the cleared
corridor or robot path, the final state, statistics and the search trace. A failed search
is data (``success=False``), bad options are errors (:class:`PlanError`).

>>> from namo_edu import scenarios
>>> result = plan(scenarios.paper_room(0.18, 0, layout="grid"), planner="straight", seed=0)
>>> result.success, len(result.pushes)
(True, 0)
"""

from __future__ import annotations

import dataclasses
import math
import os
import time
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, NamedTuple, cast

import numpy as np
import shapely
from numpy.typing import NDArray
from shapely.geometry.base import BaseGeometry

from .events import DepthRaised, FootprintSampled, PlanFinished, Pruned, ShrinkStep
from .files import PLAN_FORMAT, obstacles_to_list, write_json_atomic
from .geometry import CollisionChecker, overlapping, path_ends, robot_bodies, straight_path, swept_body
from .model import NamoError, PathSpec, Pose, Scenario, WorldState, rectangle
from .placement import ConvolveFn, correlate, overlap_maps, sample_placements
from .push_search import (
    Budget,
    BudgetExhausted,
    Level1Fn,
    Level2Fn,
    PlannedPush,
    PushSearch,
    SearchRules,
    SearchSettings,
    SimulateFn,
    SubgoalFn,
    level1_step,
    level2_step,
    subgoal_test,
)
from .rrt import (
    AnyFn,
    CollisionFn,
    EdgeFn,
    ShrinkAttempt,
    ShrinkResult,
    Tree,
    plan_path,
    shrink_scales,
    shrinking_rrt,
)
from .se2 import wrap
from .trace import SearchTrace

if TYPE_CHECKING:  # the planning layer loads pymunk only through the world module
    from .physics import PhysicsSettings

#: The planners :func:`plan` knows (design §2.5).
PLANNERS = ("rrt", "straight", "mincol")
FOOTPRINT_STEP = 0.1  # the swept body is the union of the body at poses this close (cm) ...
FOOTPRINT_ANGLE = math.radians(2.0)  # ... and this close in heading
FIELD_STEP = 0.1  # grid spacing (cm) of the clearance field behind RRT-Connect's collision checks


class PlanError(NamoError):
    """Bad planner input: unknown planner, impossible options, a mismatched plan file.

    Takes the arguments of :class:`~namo_edu.model.NamoError`.
    """


@dataclass(frozen=True, slots=True)
class Corridor:
    """The cleared straight path: centre, angle, length and width (cm, rad).

    Parameters
    ----------
    center
        The path's centre (cm).
    angle
        The direction of its length (rad), from the start end to the goal end.
    length
        Its length (cm).
    width
        Its width (cm).
    """

    center: tuple[float, float]
    angle: float
    length: float
    width: float


@dataclass
class PlanResult:
    """What a planner returns; :func:`plan_to_dict` writes it as a ``namo-edu/plan@1`` file.

    Parameters
    ----------
    scenario
        The scenario planned in.
    planner
        ``"rrt"``, ``"straight"`` or ``"mincol"``.
    seed
        The seed of the run.
    success
        True when a plan was found; a failed search is data, not an error.
    reason
        What happened, in a few words (why it failed, or what kind of plan it is).
    pushes
        The plan's pushes, in order.
    final_state
        The state after every push.
    corridor
        The cleared straight path (``straight``), else None.
    robot_path
        The robot's poses from start to goal (``rrt``, ``mincol``), or the corridor's two
        ends (``straight``); empty on failure.
    stats
        Time (s), pushes simulated, search nodes, shrink steps, the reason and more.
    trace
        The search trace of the run.
    reading
        The reading of the paper's open points the plan was made under (design §1.1): the
        search's ``endpoints``, ``corridor``, ``start_goal``, ``footprint`` and
        ``push_cap``, and the physics' ``contact``.
    """

    scenario: Scenario
    planner: str
    seed: int
    success: bool
    reason: str
    pushes: tuple[PlannedPush, ...]
    final_state: WorldState
    corridor: Corridor | None = None
    robot_path: tuple[Pose, ...] = ()
    stats: dict[str, Any] = field(default_factory=dict)
    trace: SearchTrace = field(default_factory=SearchTrace)
    reading: dict[str, Any] = field(default_factory=dict)


def plan(
    scenario: Scenario, planner: str = "straight", seed: int = 0,
    settings: SearchSettings | None = None, *, physics: PhysicsSettings | None = None,
    simulate_fn: SimulateFn | None = None, collision_fn: CollisionFn | None = None,
    rules: Rules | None = None, **options: Any,
) -> PlanResult:
    """Plan with one of :data:`PLANNERS` (same seed, same plan and trace).

    Parameters
    ----------
    scenario
        The scenario.
    planner
        ``"rrt"``, ``"straight"`` or ``"mincol"`` (design §2.5).
    seed
        Seeds every random choice of the run.
    settings
        Search settings; the paper's (:class:`~namo_edu.push_search.SearchSettings`
        defaults) if None.
    physics
        Simulation settings of the pushes (e.g. the ``contact`` reading, design §1.1);
        :class:`~namo_edu.physics.PhysicsSettings` defaults if None.
    simulate_fn
        ``simulate_fn(state, push, region) -> PushOutcome`` for the push planners; None:
        ``World(scenario, physics).simulate_push``. The planners know nothing else of the world.
    collision_fn
        ``collision_fn(q) -> bool`` of the full-size body in the initial state, for the
        ``rrt`` baseline; None: the scenario's collision checker (with its fast edge checks).
        The minimal collision planner shrinks the body, so it builds its own checks per scale.
    rules
        The algorithms' rules (:class:`Rules`; the package's if None): an exercise plans
        with a learner's rule in place of one of them.
    **options
        Fields of :class:`~namo_edu.push_search.SearchSettings` that replace those of
        ``settings``, e.g. ``max_level=1``.

    Returns
    -------
    PlanResult
        The plan, or ``success=False`` with a reason.

    Raises
    ------
    PlanError
        For an unknown planner.
    SearchOptionError
        For impossible settings.

    Examples
    --------
    >>> from namo_edu import scenarios
    >>> plan(scenarios.fig3_scene(), planner="astar")
    Traceback (most recent call last):
    ...
    namo_edu.planners.PlanError: plan: planner: unknown planner 'astar' (known: rrt, straight, mincol)
    """
    settings = settings or SearchSettings()
    if options:
        unknown = sorted(set(options) - set(SearchSettings.__dataclass_fields__))
        if unknown:
            raise PlanError("plan", unknown[0], "is not a search setting (see SearchSettings)")
        settings = SearchSettings(**{**_settings_dict(settings), **options})
    settings.check()
    if planner not in PLANNERS:
        raise PlanError("plan", "planner", f"unknown planner {planner!r} (known: {', '.join(PLANNERS)})")
    if planner == "rrt":
        result = plan_rrt(scenario, seed, settings, physics, collision_fn=collision_fn)
    else:
        push_planner = plan_straight if planner == "straight" else plan_mincol
        result = push_planner(scenario, seed, settings, physics, simulate_fn=simulate_fn, rules=rules)
    result.reading = reading_of(settings, physics)
    result.trace.reading = dict(result.reading)
    return result


def reading_of(settings: SearchSettings, physics: PhysicsSettings | None = None) -> dict[str, Any]:
    """The switches of design §1.1 that a planner run uses, as plain data.

    Parameters
    ----------
    settings
        The search settings.
    physics
        The simulation settings (``contact``); the defaults if None.

    Returns
    -------
    dict

    Examples
    --------
    >>> reading_of(SearchSettings(endpoints="sampled"))["endpoints"]
    'sampled'
    """
    return {"endpoints": settings.endpoints, "contact": physics.contact if physics else "chain",
            "corridor": settings.corridor, "start_goal": settings.start_goal,
            "push_cap": settings.push_distance, "footprint": settings.footprint}


def _settings_dict(s: SearchSettings) -> dict[str, Any]:
    return {k: getattr(s, k) for k in s.__dataclass_fields__}


@dataclass(frozen=True)
class Rules:
    """The rules of the paper's algorithms that an exercise may replace (:mod:`namo_edu.exercises`).

    Every field defaults to the package's own implementation; the field names are the
    exercises' names.

    Parameters
    ----------
    push_termination
        ``(hit, touched, clear, at_cap) -> status or None``, asked after every simulation
        step (Sec. IV-B); None: :func:`namo_edu.physics.push_termination`. Used when
        :func:`plan` builds its own world (no ``simulate_fn``).
    overlap_map
        ``(grid, mask) -> map``, the placement heuristic's convolution (Sec. IV-A).
    subgoal_test
        ``(before, after) -> bool`` (Sec. IV-C).
    level1_expansion
        What a push of the sub-goal object leads to (Sec. IV-B, :func:`~namo_edu.push_search.level1_step`).
    level2_expansion
        What a push of a blocking object leads to (Sec. IV-B, :func:`~namo_edu.push_search.level2_step`).
    shrink_ladder
        ``(min_area=0.05, factor=0.9) -> side scales``, the shrinking footprint (Sec. IV-A).
    """

    push_termination: Callable[[bool, bool, bool, bool], str | None] | None = None
    overlap_map: ConvolveFn = correlate
    subgoal_test: SubgoalFn = subgoal_test
    level1_expansion: Level1Fn = level1_step
    level2_expansion: Level2Fn = level2_step
    shrink_ladder: Callable[..., list[float]] = shrink_scales

    def search(self) -> SearchRules:
        """The push search's part of the rules.

        Returns
        -------
        SearchRules
        """
        return SearchRules(self.subgoal_test, self.level1_expansion, self.level2_expansion)


def _push_planning(
    scenario: Scenario, planner: str, seed: int, settings: SearchSettings, physics: PhysicsSettings | None,
    simulate_fn: SimulateFn | None = None, rules: Rules | None = None,
) -> tuple[np.random.Generator, SearchTrace, Budget, PushSearch, WorldState]:
    """What a push planner's run needs: its rng, trace, budget, search (on a live world by default)."""
    rules = rules or Rules()
    if simulate_fn is None:
        from .physics import World

        simulate_fn = World(scenario, physics, termination_fn=rules.push_termination).simulate_push  # type: ignore[arg-type]
    trace = SearchTrace(scenario.name, planner, scene=scenario)
    budget = Budget(settings.time_limit, settings.max_pushes)
    search = PushSearch(scenario, simulate_fn, settings, trace, budget, rules.search())
    start = scenario.initial_state()
    trace.state_id(start)
    return np.random.default_rng(seed), trace, budget, search, start


@dataclass(frozen=True)
class FootprintSample:
    """One footprint sample of IDBFS: a straight path placement, or a candidate robot path.

    Parameters
    ----------
    event
        Its :class:`~namo_edu.events.FootprintSampled` event (index, depth, the objects on it).
    footprint
        The region to clear.
    order
        The sub-goal order: object → its rank along the path.
    """

    event: FootprintSampled
    footprint: BaseGeometry
    order: Callable[[str], float]


@dataclass(frozen=True)
class IDBFSResult:
    """What :func:`idbfs` found: the sample that gave a plan (or None), its pushes and state.

    Parameters
    ----------
    sample
        The footprint sample of the plan; None when there is none.
    pushes
        The plan's pushes.
    state
        The state after them (the start state without a plan).
    depth
        The last IDBFS depth searched.
    stopped
        Why the budget ended the search (:class:`BudgetExhausted`'s message), or None.
    """

    sample: FootprintSample | None
    pushes: tuple[PlannedPush, ...]
    state: WorldState
    depth: int
    stopped: str | None = None


def idbfs(
    search: PushSearch, start: WorldState, footprints: Callable[[int], Iterable[FootprintSample]],
    settings: SearchSettings, accept: Callable[[FootprintSample, WorldState], bool] | None = None,
) -> IDBFSResult:
    """Iterative-deepening BFS push planning over footprint samples (Sec. IV-C, Algorithm 3).

    For IDBFS depth d = 0 … L_max: for each footprint sample of ``footprints(d)``, clear it
    sub-goal by sub-goal with Level 1 … Level d (:meth:`PushSearch.clear_footprint`); the
    first sample cleared (and accepted) gives the plan, so plans with fewer levels win.

    Parameters
    ----------
    search
        The push search of the run (its trace records every step).
    start
        The start state.
    footprints
        The footprint samples of a depth (a straight path's placements, or candidate paths).
    settings
        The depths searched (:meth:`SearchSettings.depths`).
    accept
        A last check of a cleared sample in its final state (the minimal collision planner
        re-checks the full-size robot); records why it refuses one.

    Returns
    -------
    IDBFSResult
    """
    trace, depth = search.trace, 0
    try:
        for depth in settings.depths():  # Sec. IV-C: deepen from 0 to L_max
            trace.record(DepthRaised(depth))
            for sample in footprints(depth):
                ev = sample.event
                trace.record(ev)
                if ev.objects and depth == 0:  # IDBFS depth 0 pushes nothing
                    continue
                fixed = [o for o in ev.objects if not search.scenario.obstacle(o).movable]
                if fixed:
                    trace.record(Pruned(placement=ev.index, reason=f"the path overlaps {', '.join(fixed)}, "
                                        "which cannot be pushed", rule="fixed-object"))
                    continue
                state, pushes = start, cast("tuple[PlannedPush, ...]", ())
                if ev.objects:
                    res = search.clear_footprint(start, sample.footprint, depth, ev.index, order=sample.order)
                    if not res.success:
                        continue
                    state, pushes = res.state, res.pushes
                if accept is None or accept(sample, state):
                    return IDBFSResult(sample, pushes, state, depth)
    except BudgetExhausted as exc:
        return IDBFSResult(None, (), start, depth, str(exc))
    return IDBFSResult(None, (), start, depth)


def _run_stats(trace: SearchTrace, budget: Budget, found: IDBFSResult, reason: str,
               shrink_steps: int = 0) -> dict[str, Any]:
    return {
        "time_s": budget.elapsed(), "pushes_simulated": budget.pushes, "nodes": len(trace.nodes),
        "shrink_steps": shrink_steps, "physics_time_s": budget.physics_time, "idbfs_depth": found.depth,
        "reason": reason,
    }


def _ending(found: IDBFSResult, settings: SearchSettings, per_depth: str, free: str) -> str:
    """The reason a push planner gives: the budget, no plan, or what kind of plan."""
    if found.sample is not None:
        return "footprint cleared" if found.pushes else free
    return found.stopped or (f"no plan up to IDBFS depth {settings.max_level} with {settings.samples} "
                             f"{per_depth} per depth")


def plan_straight(
    scenario: Scenario, seed: int, settings: SearchSettings, physics: PhysicsSettings | None = None,
    *, simulate_fn: SimulateFn | None = None, rules: Rules | None = None,
) -> PlanResult:
    """The straight-line push planner (Sec. IV-A, IV-C).

    IDBFS (:func:`idbfs`) over the depth 0 … L_max; at each depth, ``settings.samples``
    fresh placements of the straight path drawn by the heuristic; for each, push planning
    with that depth limit clears its objects sub-goal by sub-goal. The first plan found
    is returned, so plans with fewer levels win among the sampled placements.

    At depth 0 only a placement that overlaps no object succeeds; a placement over a fixed
    object is skipped. Sub-goals are cleared in order along the path.

    Parameters
    ----------
    scenario
        The scenario.
    seed
        Seeds the placements.
    settings
        Search settings (checked by :func:`plan`).
    physics
        Simulation settings of the default ``simulate_fn``.
    simulate_fn
        ``simulate_fn(state, push, region) -> PushOutcome``; the physics world's if None.
    rules
        The algorithms' rules (:class:`Rules`); the package's if None.

    Returns
    -------
    PlanResult
        With the cleared :class:`Corridor` and its two ends as ``robot_path`` on success.
    """
    given = scenario
    if settings.corridor == "body":  # reading ``corridor`` (design §1.1): as wide as the robot
        scenario = dataclasses.replace(scenario, path=PathSpec(scenario.path.length, scenario.robot.width))
    rules = rules or Rules()
    rng, trace, budget, search, start = _push_planning(scenario, "straight", seed, settings, physics,
                                                       simulate_fn, rules)
    maps = overlap_maps(scenario, start, convolve_fn=rules.overlap_map)
    path = scenario.path

    def footprints(depth: int) -> Iterator[FootprintSample]:
        for i, pl in enumerate(sample_placements(scenario, start, settings.samples, rng, maps=maps)):
            ux, uy, (cx, cy) = math.cos(pl.angle), math.sin(pl.angle), pl.center

            def along(name: str, ux: float = ux, uy: float = uy, cx: float = cx,
                      cy: float = cy) -> float:
                p = start.poses[scenario.index(name)]
                return (p.x - cx) * ux + (p.y - cy) * uy

            sampled = FootprintSampled(i, depth, center=(pl.center[0], pl.center[1]), angle=pl.angle,
                                       objects=tuple(pl.objects), overlap=pl.overlap)
            yield FootprintSample(sampled, straight_path(pl.center, pl.angle, path), along)

    if maps.valid.any():
        found = idbfs(search, start, footprints, settings)
        reason = _ending(found, settings, "samples", "the straight path is free: no push needed")
    else:
        found = IDBFSResult(None, (), start, 0)
        reason = "the straight path cannot join the start and goal zones in this room"
    trace.record(PlanFinished(found.sample is not None, reason, len(found.pushes)))
    corridor, robot_path = None, cast("tuple[Pose, ...]", ())
    if found.sample is not None:
        ev = found.sample.event
        assert ev.center is not None and ev.angle is not None
        corridor = Corridor(ev.center, ev.angle, path.length, path.width)
        robot_path = path_ends(corridor.center, corridor.angle, path)
    return PlanResult(given, "straight", seed, found.sample is not None, reason, found.pushes, found.state,
                      corridor, robot_path, _run_stats(trace, budget, found, reason), trace)


# ---------------------------------------------------------------------------- RRT planners


class _BodyChecks(NamedTuple):
    """``scale -> fn`` factories of one checker: RRT-Connect's three checks of the scaled body."""

    collision_for: Callable[[float], CollisionFn]
    edge_for: Callable[[float], EdgeFn]
    any_for: Callable[[float], AnyFn]


def _collision_fns_for(scenario: Scenario, state: WorldState, ignore: tuple[str, ...] = ()) -> _BodyChecks:
    """``scale -> collision_fn``, ``edge_fn`` and ``any_fn`` of the body in ``state``, one checker for all."""
    checker = CollisionChecker(scenario, state, ignore=ignore, field_step=FIELD_STEP)
    r = scenario.robot

    def collision_for(s: float) -> CollisionFn:
        return lambda q: checker.collides(q, r.length * s, r.width * s)

    def edge_for(s: float) -> EdgeFn:
        return lambda q, group: checker.first_hit(q, r.length * s, r.width * s, group)

    def any_for(s: float) -> AnyFn:
        return lambda q, starts: checker.any_hit(q, starts, r.length * s, r.width * s)

    return _BodyChecks(collision_for, edge_for, any_for)


def _rrt_kwargs(scenario: Scenario, settings: SearchSettings) -> dict[str, Any]:
    return {"bounds": scenario.room, "weight": scenario.robot.length / 2, "step": settings.rrt_step,
            "resolution": settings.rrt_resolution, "shortcut": settings.shortcut}


def _record_attempts(trace: SearchTrace, sample: int, depth: int, attempts: list[ShrinkAttempt]) -> None:
    for a in attempts:
        res = a.result
        trace.rrt.append({
            "sample": sample, "depth": depth, "scale": a.scale, "area": a.area_ratio,
            "success": res.success, "reason": res.reason, "iterations": res.iterations,
            "collision_checks": res.collision_checks,
            "start_tree": _tree_dict(res.start_tree), "goal_tree": _tree_dict(res.goal_tree),
            "meet": list(res.meet) if res.meet else None,
            "path": [p.as_list() for p in res.path],
        })
        trace.record(ShrinkStep(sample, a.scale, a.area_ratio, res.success, res.reason, len(trace.rrt) - 1))


def _tree_dict(tree: Tree, limit: int = 4000) -> dict[str, Any]:
    n = min(tree.n, limit)
    return {"q": np.round(tree.q[:n], 5).tolist(), "parent": tree.parent[:n].tolist()}


def plan_rrt(
    scenario: Scenario, seed: int, settings: SearchSettings, physics: PhysicsSettings | None = None,
    *, collision_fn: CollisionFn | None = None,
) -> PlanResult:
    """The collision-free baseline: RRT-Connect with the full-size body, no pushes (Sec. V).

    It gets the whole time limit, and a path is accepted only if the body is free along it
    at the validator's density (0.05 cm, 2°).

    Parameters
    ----------
    scenario
        The scenario.
    seed
        Seeds RRT-Connect.
    settings
        Search settings: ``time_limit`` and the ``rrt_*`` fields are used.
    physics
        Unused (the baseline pushes nothing); taken as the push planners take it.
    collision_fn
        ``collision_fn(poses) -> collides`` of the full-size body (an (n, 3) array in, n
        booleans out); None: the scenario's collision checker in the initial state, with
        its fast edge checks.

    Returns
    -------
    PlanResult
        With the collision-free ``robot_path`` on success, no pushes.
    """
    rng = np.random.default_rng(seed)
    trace = SearchTrace(scenario.name, "rrt", scene=scenario)
    start = scenario.initial_state()
    trace.state_id(start)
    t0 = time.perf_counter()
    edge_fn: EdgeFn | None = None
    any_fn: AnyFn | None = None
    if collision_fn is None:
        body = _collision_fns_for(scenario, start)
        collision_fn, edge_fn, any_fn = body.collision_for(1.0), body.edge_for(1.0), body.any_for(1.0)
        checker, r = CollisionChecker(scenario, start), scenario.robot
        dense_fn: CollisionFn = lambda q: checker.collides(q, r.length, r.width)  # noqa: E731
    else:
        dense_fn = collision_fn
    # The baseline gets the whole time limit: narrow passages (the 18 % room's bands are
    # 0.02 cm wider than the body's diagonal) take tens of thousands of iterations.
    iterations = max(settings.rrt_iterations, 1_000_000)

    def dense_free(poses: NDArray[np.float64]) -> bool:
        """The path checked as densely as the validator checks it (0.05 cm, 2°)."""
        path = densify(tuple(Pose(*map(float, q)) for q in poses), 0.05, math.radians(2.0))
        return not dense_fn(np.array([p.as_list() for p in path])).any()

    q0, q1 = endpoints(scenario, start, settings, rng)
    res = plan_path(q0, q1, collision_fn=collision_fn, rng=rng,
                    max_iterations=iterations, time_limit=settings.time_limit,
                    path_fn=dense_free, edge_fn=edge_fn, any_fn=any_fn, **_rrt_kwargs(scenario, settings))
    _record_attempts(trace, 0, 0, [ShrinkAttempt(1.0, 1.0, res)])
    reason = res.reason if not res.success else "collision-free path found"
    trace.record(PlanFinished(res.success, reason, 0))
    stats = {"time_s": time.perf_counter() - t0, "pushes_simulated": 0,
             "nodes": res.start_tree.n + res.goal_tree.n, "shrink_steps": 0,
             "iterations": res.iterations, "collision_checks": res.collision_checks, "reason": reason}
    return PlanResult(scenario, "rrt", seed, res.success, reason, (), start, None, res.path, stats, trace)


def densify(path: tuple[Pose, ...], step: float, angle_step: float) -> list[Pose]:
    """Poses along a path at most ``step`` cm and ``angle_step`` rad apart (turns the short way).

    Parameters
    ----------
    path
        The path's poses.
    step
        The largest distance (cm) between two poses.
    angle_step
        The largest heading change (rad) between two poses.

    Returns
    -------
    list of Pose
        The path's poses and evenly spaced ones between each pair; empty for an empty path.

    Examples
    --------
    >>> poses = densify((Pose(0.0, 0.0, 0.0), Pose(1.0, 0.0, math.pi / 2)), 0.5, math.radians(30))
    >>> [(round(p.x, 2), round(math.degrees(p.theta))) for p in poses]
    [(0.0, 0), (0.33, 30), (0.67, 60), (1.0, 90)]
    """
    out: list[Pose] = [path[0]] if path else []
    for a, b in zip(path, path[1:], strict=False):
        dth = wrap(b.theta - a.theta)
        n = max(1, math.ceil(max(math.hypot(b.x - a.x, b.y - a.y) / step, abs(dth) / angle_step)))
        for k in range(1, n + 1):
            t = k / n
            out.append(Pose(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.theta + t * dth))
    return out


def plan_mincol(
    scenario: Scenario, seed: int, settings: SearchSettings, physics: PhysicsSettings | None = None,
    *, simulate_fn: SimulateFn | None = None, rules: Rules | None = None,
) -> PlanResult:
    """The minimal collision push planner (Sec. IV-A, IV-C).

    IDBFS (:func:`idbfs`) over depth 0 … L_max; at each depth, ``settings.samples``
    candidate paths, each from a run of the shrinking RRT-Connect. The full-size body swept
    along a candidate's discrete poses is the footprint; push planning clears it, sub-goals
    in order along the path; the full-size robot path is then re-checked against the final
    state. The first plan found is returned.

    Candidates of one depth are tried in order of how many objects their footprint
    overlaps, then of the overlap area (the minimal collision path first). Objects under
    the full-size body at the start or the goal are ignored by the shrinking RRT: they are
    on every footprint.

    Parameters
    ----------
    scenario
        The scenario.
    seed
        Seeds the RRT-Connect runs.
    settings
        Search settings; ``shrink=False`` runs full-size RRT-Connect only.
    physics
        Simulation settings of the default ``simulate_fn``.
    simulate_fn
        ``simulate_fn(state, push, region) -> PushOutcome``; the physics world's if None.
    rules
        The algorithms' rules (:class:`Rules`); the package's if None.

    Returns
    -------
    PlanResult
        With the ``robot_path`` the shrunk body found and the pushes that clear its
        full-size footprint on success; ``stats["shrink_steps"]`` counts the shrink steps.
    """
    rules = rules or Rules()
    rng, trace, budget, search, start = _push_planning(scenario, "mincol", seed, settings, physics,
                                                       simulate_fn, rules)
    ladder = rules.shrink_ladder() if settings.shrink else [1.0]
    drawn: list[tuple[list[_Candidate], int]] = []

    def footprints(depth: int) -> Iterator[FootprintSample]:
        # The candidate paths are drawn once, at the first depth, and searched again deeper
        # at each later one: the start state is the same, so the same paths (and the push
        # outcomes the search cached for their footprints) stay valid.
        if not drawn:
            drawn.append(_mincol_candidates(scenario, start, settings, rng, search, trace, budget, depth,
                                            ladder))
        for c in drawn[0][0]:
            sampled = FootprintSampled(
                c.index, depth, scale=c.shrink.scale, objects=tuple(c.objects), overlap=c.area,
                path=tuple(tuple(p.as_list()) for p in c.shrink.path), start=tuple(c.start.as_list()),
                goal=tuple(c.goal.as_list()))
            yield FootprintSample(sampled, c.footprint, _lazy_order(scenario, start, c.poses))

    accept = _full_size_fits(scenario, settings, drawn, trace)
    found = idbfs(search, start, footprints, settings, accept)
    reason = _ending(found, settings, "paths", "the shrunk path's footprint is free: no push needed")
    trace.record(PlanFinished(found.sample is not None, reason, len(found.pushes)))
    chosen = _chosen(drawn, found)
    stats = _run_stats(trace, budget, found, reason, drawn[0][1] if drawn else 0)
    if chosen is not None:
        stats["footprint_area"] = chosen.footprint.area
    return PlanResult(scenario, "mincol", seed, found.sample is not None, reason, found.pushes, found.state,
                      None, chosen.shrink.path if chosen else (), stats, trace)


def _chosen(drawn: list[tuple[list[_Candidate], int]], found: IDBFSResult) -> _Candidate | None:
    """The candidate path of the plan, if there is one."""
    if found.sample is None or not drawn:
        return None
    return next(c for c in drawn[0][0] if c.index == found.sample.event.index)


def _full_size_fits(
    scenario: Scenario, settings: SearchSettings, drawn: list[tuple[list[_Candidate], int]],
    trace: SearchTrace,
) -> Callable[[FootprintSample, WorldState], bool]:
    """The minimal collision planner's last check: the full-size robot drives the path."""

    def accept(sample: FootprintSample, state: WorldState) -> bool:
        c = next(c for c in drawn[0][0] if c.index == sample.event.index)
        # The full-size robot drives the path: re-check it against the final state, at the
        # poses its footprint was made of.
        dense = settings.footprint != "waypoints"
        check = densify(c.shrink.path, 0.05, math.radians(2.0)) if dense else c.poses
        hits = CollisionChecker(scenario, state).collides(
            np.array([p.as_list() for p in check]), scenario.robot.length, scenario.robot.width)
        if hits.any():
            trace.record(Pruned(placement=c.index, reason="the full-size robot still collides on the path",
                                rule="path-blocked"))
            return False
        return True

    return accept


def _lazy_order(scenario: Scenario, state: WorldState, poses: list[Pose]) -> Callable[[str], float]:
    """:func:`order_along`, built the first time a sub-goal is ranked."""
    key: list[Callable[[str], float]] = []

    def order(name: str) -> float:
        if not key:
            key.append(order_along(scenario, state, poses))
        return key[0](name)

    return order


@dataclass
class _Candidate:
    """A candidate path of the minimal collision planner and its footprint."""

    index: int
    shrink: ShrinkResult
    start: Pose
    goal: Pose
    poses: list[Pose]
    footprint: BaseGeometry
    objects: tuple[str, ...]
    area: float


def endpoints(
    scenario: Scenario, state: WorldState, settings: SearchSettings, rng: np.random.Generator,
) -> tuple[Pose, Pose]:
    """The start and goal of one footprint sample (reading ``endpoints``, design §1.1).

    ``fixed``: the scenario's own. ``sampled``: drawn in the zones by the ``start_goal``
    rule — Sec. III, "The start and goal position are sampled … only valid if … the rigid
    body (for the minimal collision planner) fits within the rectangle".

    Parameters
    ----------
    scenario
        The scenario.
    state
        The state the poses are drawn in.
    settings
        The reading's ``endpoints`` and ``start_goal``.
    rng
        Advanced by a draw (not by ``fixed``).

    Returns
    -------
    tuple of Pose
        ``(start, goal)``.
    """
    if settings.endpoints == "fixed":
        return scenario.start, scenario.goal
    from .scenarios import sample_end_pose

    rule: Any = settings.start_goal
    return (sample_end_pose(scenario, state, rng, "start", rule),
            sample_end_pose(scenario, state, rng, "goal", rule))


def _mincol_candidates(
    scenario: Scenario, start: WorldState, settings: SearchSettings, rng: np.random.Generator,
    search: PushSearch, trace: SearchTrace, budget: Budget, depth: int, ladder: list[float],
) -> tuple[list[_Candidate], int]:
    """Repeated shrinking runs (Sec. IV-A), sorted by how much their footprint overlaps.

    Objects under the full-size body at the start or the goal are part of every footprint
    from them: the shrunk body's RRT-Connect does not avoid them (design §2.5). Later
    samples start the shrink ladder where the previous one found a path.
    """
    checkers: dict[tuple[str, ...], _BodyChecks] = {}
    polys = scenario.polygons(start)
    out: list[_Candidate] = []
    first_rung = shrink_steps = 0
    r = scenario.robot
    for i in range(settings.samples):
        q0, q1 = endpoints(scenario, start, settings, rng)
        ends = shapely.union_all([shapely.Polygon(rectangle(p, r.length, r.width)) for p in (q0, q1)])
        at_ends = overlapping(scenario, start, ends)
        if at_ends not in checkers:
            checkers[at_ends] = _collision_fns_for(scenario, start, at_ends)
        body = checkers[at_ends]
        sh = shrinking_rrt(
            q0, q1, collision_fn_for=body.collision_for, edge_fn_for=body.edge_for,
            any_fn_for=body.any_for, rng=rng, scales=ladder[first_rung:],
            max_iterations=settings.rrt_iterations, time_limit=settings.rrt_attempt_time,
            deadline=budget.deadline, **_rrt_kwargs(scenario, settings),
        )
        _record_attempts(trace, i, depth, sh.attempts)
        if not sh.success:
            if budget.elapsed() > settings.time_limit:
                raise BudgetExhausted(f"time limit of {settings.time_limit:g} s reached")
            continue
        first_rung = ladder.index(sh.scale)  # later candidates start where this one found a path
        shrink_steps = max(shrink_steps, first_rung)
        poses, fp = path_footprint(scenario, sh.path, waypoints=settings.footprint == "waypoints")
        on = search.overlap(start, search.region(fp))
        overlaps = shapely.intersection(fp, [shapely.Polygon(polys[scenario.index(o)]) for o in on])
        area = sum(shapely.area(overlaps).tolist())  # added in order, as one at a time
        out.append(_Candidate(i, sh, q0, q1, poses, fp, on, area))
    out.sort(key=lambda c: (len(c.objects), c.area, c.index))
    return out, shrink_steps


def path_footprint(
    scenario: Scenario, path: Sequence[Pose], step: float = FOOTPRINT_STEP,
    angle_step: float = FOOTPRINT_ANGLE, *, waypoints: bool = False,
) -> tuple[list[Pose], BaseGeometry]:
    """The full-size body along a robot path: the minimal collision planner's footprint.

    Paper Sec. IV-A: the full-size robot moved through the path's waypoints. Reading
    ``footprint`` (design §1.1): swept along the path densified to ``step`` and
    ``angle_step`` (``swept``), or placed at the path's own waypoints only (``waypoints``:
    "Samples of the discrete start to goal waypoints of the rigid body are inputted as the
    goal configuration in the push planner").

    Parameters
    ----------
    scenario
        The scenario (its robot's size).
    path
        The robot path.
    step, angle_step
        How densely the body is placed along the path (cm, rad).
    waypoints
        Place the body at the path's waypoints only.

    Returns
    -------
    tuple
        The poses the body was placed at, and their union.
    """
    poses = list(path) if waypoints else densify(tuple(path), step, angle_step)
    return poses, swept_body(poses, scenario.robot)


def plan_footprint(result: PlanResult) -> BaseGeometry | None:
    """The region a plan cleared: its corridor, or the full-size body along its path.

    Parameters
    ----------
    result
        A planner's result.

    Returns
    -------
    shapely geometry or None
        None for a plan with neither (a failure, or the baseline, which clears nothing).
    """
    if result.corridor is not None:
        c = result.corridor
        return straight_path(c.center, c.angle, PathSpec(c.length, c.width))
    if result.robot_path and result.planner == "mincol":
        waypoints = result.reading.get("footprint") == "waypoints"
        return path_footprint(result.scenario, result.robot_path, waypoints=waypoints)[1]
    return None


def subgoals_along(
    scenario: Scenario, state: WorldState, path: Sequence[Pose], step: float = FOOTPRINT_STEP,
    angle_step: float = FOOTPRINT_ANGLE,
) -> list[str]:
    """The objects the full-size body swept along ``path`` overlaps, in order along it.

    These are the push planner's sub-goals, in the order the minimal collision planner
    clears them (Sec. IV-A, IV-C).

    Parameters
    ----------
    scenario
        The scenario.
    state
        The world state.
    path
        The robot path.
    step, angle_step
        As in :func:`path_footprint`.

    Returns
    -------
    list of str
    """
    poses, fp = path_footprint(scenario, path, step, angle_step)
    return sorted(overlapping(scenario, state, fp), key=order_along(scenario, state, poses))


def order_along(scenario: Scenario, state: WorldState, poses: list[Pose]) -> Callable[[str], float]:
    """A sort key: the index of the first pose whose full-size body overlaps the object.

    Parameters
    ----------
    scenario
        The scenario.
    state
        The world state.
    poses
        The robot's poses along its path.

    Returns
    -------
    callable
        Object name → pose index (``inf`` for an object no pose overlaps).
    """
    bodies = robot_bodies(poses, scenario.robot)
    tree = shapely.STRtree(bodies)
    cache: dict[str, float] = {}

    def key(name: str) -> float:
        if name not in cache:
            poly = shapely.Polygon(scenario.obstacle(name).placed(state.poses[scenario.index(name)]))
            near = np.sort(tree.query(poly))
            hits = near[shapely.area(shapely.intersection(bodies[near], poly)) > 0]
            cache[name] = float(hits[0]) if hits.size else math.inf
        return cache[name]

    return key


# ---------------------------------------------------------------------------- plan files


def plan_to_dict(result: PlanResult) -> dict[str, Any]:
    """The ``namo-edu/plan@1`` document (design §4.2).

    Parameters
    ----------
    result
        A planner's result.

    Returns
    -------
    dict
        Plain JSON-able data: format, scenario, planner, seed, success, pushes,
        ``robot_path``, ``corridor`` (straight-line plans only), ``final_obstacles`` and
        ``stats`` (with the reason of a failure).

    Examples
    --------
    >>> from namo_edu import scenarios
    >>> scene = scenarios.fig3_scene()
    >>> failed = PlanResult(scene, "rrt", 0, False, "no path within 10 iterations", (),
    ...                     scene.initial_state())
    >>> doc = plan_to_dict(failed)
    >>> doc["success"], doc["stats"], len(doc["final_obstacles"])
    (False, {'reason': 'no path within 10 iterations'}, 4)
    """
    sc = result.scenario
    doc: dict[str, Any] = {
        "format": PLAN_FORMAT,
        "scenario": sc.name,
        "planner": result.planner,
        "seed": result.seed,
        "success": result.success,
        "pushes": [{"object": p.object, "angle": p.angle, "distance": p.distance, "level": p.level}
                   for p in result.pushes],
        "robot_path": [p.as_list() for p in result.robot_path],
        "final_obstacles": obstacles_to_list(sc, result.final_state),
        "stats": {k: v for k, v in result.stats.items()},
    }
    if result.reading:
        doc["reading"] = dict(result.reading)
    if result.corridor is not None:
        c = result.corridor
        doc["corridor"] = {"center": list(c.center), "angle": c.angle, "length": c.length,
                           "width": c.width}
    if not result.success:
        doc["stats"]["reason"] = result.reason
    return doc


def save_plan(result: PlanResult, path: str | os.PathLike[str]) -> None:
    """Write a plan file (``namo-edu/plan@1``), atomically.

    Parameters
    ----------
    result
        A planner's result.
    path
        The file to write; no half-written file is left there on error.
    """
    write_json_atomic(path, plan_to_dict(result))
