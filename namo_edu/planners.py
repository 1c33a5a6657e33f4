"""The paper's planners and their plan files (design §2.5, §4.2).

* ``straight`` — the straight-line push planner: placement heuristic (Sec. IV-A) and
  Iterative-Deepening BFS push planning (Sec. IV-C) over the straight path ``O_n``.

Every planner returns a :class:`PlanResult`: success or a reason, the pushes, the cleared
corridor or robot path, the final state, statistics and the search trace. A failed search
is data (``success=False``), bad options are errors (:class:`PlanError`).

>>> from namo_edu import scenarios
>>> result = plan(scenarios.paper_room(0.18, 0), planner="straight", seed=0)
>>> result.success, len(result.pushes)
(True, 0)
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .geometry import path_ends, straight_path
from .model import (
    PLAN_FORMAT,
    NamoError,
    Pose,
    Scenario,
    WorldState,
    obstacles_to_list,
    write_json_atomic,
)
from .placement import overlap_maps, sample_placements
from .push_search import Budget, BudgetExhausted, PlannedPush, PushSearch, SearchSettings
from .trace import SearchTrace

PLANNERS = ("straight",)


class PlanError(NamoError):
    """Bad planner input: unknown planner, impossible options, a mismatched plan file."""


@dataclass(frozen=True, slots=True)
class Corridor:
    """The cleared straight path: centre, angle, length and width (cm, rad)."""

    center: tuple[float, float]
    angle: float
    length: float
    width: float


@dataclass
class PlanResult:
    """What a planner returns; :func:`plan_to_dict` writes it as a ``namo-edu/plan@1`` file."""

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


def plan(
    scenario: Scenario, planner: str = "straight", seed: int = 0,
    settings: SearchSettings | None = None, **options: Any,
) -> PlanResult:
    """Plan with one of :data:`PLANNERS` (same seed, same plan and trace)."""
    settings = settings or SearchSettings()
    if options:
        settings = SearchSettings(**{**_settings_dict(settings), **options})
    settings.check()
    fn: Callable[[Scenario, int, SearchSettings], PlanResult] | None = {
        "straight": plan_straight,
    }.get(planner)
    if fn is None:
        raise PlanError("plan", "planner", f"unknown planner {planner!r} (known: {', '.join(PLANNERS)})")
    return fn(scenario, seed, settings)


def _settings_dict(s: SearchSettings) -> dict[str, Any]:
    return {k: getattr(s, k) for k in s.__dataclass_fields__}


def plan_straight(scenario: Scenario, seed: int, settings: SearchSettings) -> PlanResult:
    """The straight-line push planner (Sec. IV-A, IV-C).

    An outer loop over the IDBFS depth 0 … L_max; at each depth, ``settings.samples``
    fresh placements of the straight path drawn by the heuristic; for each, push planning
    with that depth limit clears its objects sub-goal by sub-goal. The first plan found
    is returned, so plans with fewer levels win.
    """
    from .physics import World

    rng = np.random.default_rng(seed)
    trace = SearchTrace(scenario.name, "straight")
    budget = Budget(settings.time_limit, settings.max_pushes)
    world = World(scenario)
    search = PushSearch(scenario, world.simulate_push, settings, trace, budget)
    start = scenario.initial_state()
    trace.state_id(start)
    maps = overlap_maps(scenario, start)
    path = scenario.path
    reason = f"no plan up to IDBFS depth {settings.max_level} with {settings.samples} samples per depth"
    result_state, corridor, success = start, None, False
    pushes: tuple[PlannedPush, ...] = ()
    rounds = 0
    try:
        if not maps.valid.any():
            reason = "the straight path cannot join the start and goal zones in this room"
            raise _Stop
        for depth in range(settings.max_level + 1):
            rounds = depth
            trace.emit("depth", depth=depth)
            placements = sample_placements(scenario, start, settings.samples, rng, maps=maps)
            for i, pl in enumerate(placements):
                trace.emit("placement", index=i, depth=depth, center=list(pl.center),
                           angle=pl.angle, objects=list(pl.objects), overlap=pl.overlap)
                if not pl.objects:
                    corridor = Corridor(pl.center, pl.angle, path.length, path.width)
                    success = True
                    break
                if depth == 0:
                    continue
                fixed = [o for o in pl.objects if not scenario.obstacle(o).movable]
                if fixed:
                    trace.emit("pruned", placement=i, reason=f"the path overlaps {', '.join(fixed)}, "
                               "which cannot be pushed")
                    continue
                fp = straight_path(pl.center, pl.angle, path)
                ux, uy = math.cos(pl.angle), math.sin(pl.angle)
                cx, cy = pl.center

                def along(name: str, ux: float = ux, uy: float = uy, cx: float = cx,
                          cy: float = cy) -> float:
                    p = start.poses[scenario.index(name)]
                    return (p.x - cx) * ux + (p.y - cy) * uy

                res = search.clear_footprint(start, fp, depth, i, order=along)
                if res.success:
                    corridor = Corridor(pl.center, pl.angle, path.length, path.width)
                    success, pushes, result_state = True, res.pushes, res.state
                    break
            if success:
                break
    except BudgetExhausted as exc:
        reason = str(exc)
    except _Stop:
        pass
    if success:
        reason = "footprint cleared" if pushes else "the straight path is free: no push needed"
    trace.emit("plan", success=success, reason=reason, pushes=len(pushes))
    robot_path: tuple[Pose, ...] = ()
    if corridor is not None:
        robot_path = path_ends(corridor.center, corridor.angle, path)
    stats = {
        "time_s": budget.elapsed(), "pushes_simulated": budget.pushes, "nodes": len(trace.nodes),
        "shrink_steps": 0, "physics_time_s": budget.physics_time, "idbfs_depth": rounds,
        "reason": reason,
    }
    return PlanResult(scenario, "straight", seed, success, reason, tuple(pushes), result_state,
                      corridor, robot_path, stats, trace)


class _Stop(Exception):
    pass


# ---------------------------------------------------------------------------- plan files


def plan_to_dict(result: PlanResult) -> dict[str, Any]:
    """The ``namo-edu/plan@1`` document (design §4.2)."""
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
    if result.corridor is not None:
        c = result.corridor
        doc["corridor"] = {"center": list(c.center), "angle": c.angle, "length": c.length,
                           "width": c.width}
    if not result.success:
        doc["stats"]["reason"] = result.reason
    return doc


def save_plan(result: PlanResult, path: str | os.PathLike[str]) -> None:
    write_json_atomic(path, plan_to_dict(result))
