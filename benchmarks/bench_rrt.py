"""Our RRT-Connect against OMPL's RRTConnect on the same queries (paper Sec. IV-A, V).

The paper used OMPL; namo_edu writes RRT-Connect itself. Both plan the same SE(2) queries
— paper rooms, the body scaled so that its start and goal are free — with the same range
(1 cm), the same edge-checking resolution and the same time budget. OMPL's validity
checker is the shapely check a user would write (prepared room and obstacle union). The
figures are medians over the queries, measured in the same run:

* time to the first solution, ours / OMPL's (target ≤ 0.5);
* successes within the budget, ours vs OMPL's (target ≥);
* collision checks per second for both.

Needs the optional extra: ``pip install -e '.[bench]'`` (OMPL 2.0.1).
Run: ``python benchmarks/bench_rrt.py [--seeds 10] [--budget 5]``.
"""

from __future__ import annotations

import argparse
import math
import statistics
import time

import numpy as np
import shapely

from namo_edu import scenarios
from namo_edu.geometry import CollisionChecker
from namo_edu.model import Pose, rectangle
from namo_edu.rrt import plan_path

SETTINGS = [(0.18, 0.8), (0.37, 0.5), (0.43, 0.4), (0.49, 0.3)]  # (clutter, side scale)
STEP = 1.0
RESOLUTION = 0.1


def ours(scene: scenarios.Scenario, scale: float, seed: int, budget: float) -> tuple[bool, float, float]:
    checker = CollisionChecker(scene, scene.initial_state())
    r = scene.robot
    res = plan_path(scene.start, scene.goal,
                    collision_fn=lambda q: checker.collides(q, r.length * scale, r.width * scale),
                    bounds=scene.room, rng=np.random.default_rng(seed), weight=r.length / 2,
                    step=STEP, resolution=RESOLUTION, max_iterations=10**9, time_limit=budget)
    return res.success, res.time_s, res.collision_checks / max(res.time_s, 1e-9)


def ompl(scene: scenarios.Scenario, scale: float, seed: int, budget: float) -> tuple[bool, float, float]:
    from ompl import base as ob
    from ompl import geometric as og
    from ompl import util as ou

    ou.setLogLevel(ou.LOG_NONE)
    ou.RNG.setSeed(seed + 1)
    x0, y0, x1, y1 = scene.room
    space = ob.SE2StateSpace()
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(0, x0)
    bounds.setHigh(0, x1)
    bounds.setLow(1, y0)
    bounds.setHigh(1, y1)
    space.setBounds(bounds)
    setup = og.SimpleSetup(space)
    room = shapely.box(x0, y0, x1, y1)
    obstacles = shapely.union_all([shapely.Polygon(o.vertices) for o in scene.obstacles])
    shapely.prepare(room)
    shapely.prepare(obstacles)
    length, width = scene.robot.length * scale, scene.robot.width * scale
    calls = [0]

    def valid(state: object) -> bool:
        calls[0] += 1
        body = shapely.Polygon(rectangle(Pose(state.getX(), state.getY(), state.getYaw()),  # type: ignore[attr-defined]
                                         max(length, 1e-9), max(width, 1e-9)))
        return bool(room.contains(body) and not (obstacles.intersects(body)
                                                 and obstacles.intersection(body).area > 1e-9))

    setup.setStateValidityChecker(valid)
    start, goal = space.allocState(), space.allocState()
    for st, p in ((start, scene.start), (goal, scene.goal)):
        st.setX(p.x)
        st.setY(p.y)
        st.setYaw(p.theta)
    setup.setStartAndGoalStates(start, goal)
    planner = og.RRTConnect(setup.getSpaceInformation())
    planner.setRange(STEP)
    setup.setPlanner(planner)
    extent = space.getMaximumExtent()
    setup.getSpaceInformation().setStateValidityCheckingResolution(RESOLUTION / extent)
    t0 = time.perf_counter()
    solved = bool(setup.solve(budget)) and setup.haveExactSolutionPath()
    elapsed = time.perf_counter() - t0
    return solved, elapsed, calls[0] / max(elapsed, 1e-9)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--budget", type=float, default=5.0, help="seconds per query")
    args = ap.parse_args()
    rows = []
    for clutter, scale in SETTINGS:
        for seed in range(args.seeds):
            scene = scenarios.paper_room(clutter, seed)
            ch = CollisionChecker(scene, scene.initial_state())
            ends = np.array([scene.start.as_list(), scene.goal.as_list()])
            if ch.collides(ends, scene.robot.length * scale, scene.robot.width * scale).any():
                continue  # not a query: the start or goal collides at this scale
            a, b = ours(scene, scale, seed, args.budget), ompl(scene, scale, seed, args.budget)
            rows.append((clutter, a, b))
            print(f"  {clutter:.0%} seed {seed}: ours {a[0]} {a[1]:.3f} s, OMPL {b[0]} {b[1]:.3f} s",
                  flush=True)
    t_ours = [a[1] if a[0] else args.budget for _, a, _ in rows]
    t_ompl = [b[1] if b[0] else args.budget for _, _, b in rows]
    ratios = [x / y for x, y in zip(t_ours, t_ompl, strict=True)]
    print(f"queries: {len(rows)}")
    print(f"median time to first solution: ours {statistics.median(t_ours):.3f} s, "
          f"OMPL {statistics.median(t_ompl):.3f} s; median ratio ours/OMPL "
          f"{statistics.median(ratios):.3f} (target <= 0.5)")
    print(f"successes within {args.budget:g} s: ours {sum(a[0] for _, a, _ in rows)}, "
          f"OMPL {sum(b[0] for _, _, b in rows)} (target: ours >= OMPL)")
    print(f"collision checks per second: ours {statistics.median(a[2] for _, a, _ in rows):,.0f}, "
          f"OMPL {statistics.median(b[2] for _, _, b in rows):,.0f}")
    if not math.isfinite(statistics.median(ratios)):
        raise SystemExit(1)


if __name__ == "__main__":
    main()
