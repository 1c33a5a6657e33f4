"""Our RRT-Connect against OMPL's RRTConnect on the same queries (paper Sec. IV-A, V).

The paper used OMPL; namo_edu writes RRT-Connect itself. Both plan the same SE(2) queries
— paper rooms, the body scaled so that its start and goal are free — with the same range
(1) and edge-checking resolution (0.1) in their metric, and the same time budget. Ours
runs as the planners run it: the clearance-field check, whole stretches at once, EXTENDs
worked out ahead in batches (design §2.2). OMPL runs twice: with
the shapely check a user would write (prepared room and obstacle union), and with our
fastest single-pose check (:meth:`CollisionChecker.collides` on one pose, clearance field
first), so the race is the planners' and not the checkers'. The figures are medians over
the queries, measured in the same run:

* time to the first solution, ours / OMPL's, on the queries both solve (target ≤ 0.15);
* successes within the budget, ours vs OMPL's (target ≥);
* collision checks per second for all three.

Half the queries take 1–20 ms, where one timing is noisy (a query of 0.8 ms took 1.0 ms in
one run of the same code). ``--repeat N`` (3 by default) runs every planner N times on a
query that each solved within :data:`QUICK` seconds, with the same seed, hence the same work,
and keeps its best time, as ``timeit`` does; the ratios are printed from the first runs
alone as well.

The metrics differ. Ours is √(dx² + dy² + (w·dθ)²) with w the robot's half-length
(2.25 cm/rad); OMPL's SE(2) space sums ‖(dx, dy)‖ + 0.5·|dθ|. So OMPL's range and
resolution allow a turn 4.5 times as large: its edges turn up to 2 rad and it checks a
turning edge at a pose every 0.2 rad, where ours checks every 0.044 rad. ``--metric ours``
adds a third OMPL race, with the shapely check and the heading weighted by w
(‖(dx, dy)‖ + w·|dθ|, the nearest OMPL's SE(2) space comes to ours), where a range of 1
and a resolution of 0.1 mean about what they mean for ours.

Needs the optional extra: ``pip install -e '.[bench]'`` (OMPL 2.0.1).
Run: ``python benchmarks/bench_rrt.py [--seeds 10] [--budget 5] [--metric ours] [--repeat 3]``.
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from functools import partial
from operator import itemgetter

import numpy as np
import shapely

from namo_edu import scenarios
from namo_edu.geometry import CollisionChecker
from namo_edu.model import Pose
from namo_edu.planners import FIELD_STEP  # the planners' clearance field
from namo_edu.polygon import rectangle
from namo_edu.rrt import plan_path

SETTINGS = [(0.18, 0.8), (0.37, 0.5), (0.43, 0.4), (0.49, 0.3)]  # (clutter, side scale)
STEP = 1.0
RESOLUTION = 0.1
NAMES = ("ours", "OMPL+shapely", "OMPL+our check", "OMPL+shapely, our metric")
#: A query every planner solved within this many seconds is timed ``--repeat`` times.
QUICK = 0.5


def ours(scene: scenarios.Scenario, scale: float, seed: int, budget: float) -> tuple[bool, float, float]:
    checker = CollisionChecker(scene, scene.initial_state(), field_step=FIELD_STEP)
    r = scene.robot
    length, width = r.length * scale, r.width * scale  # the field is built on the first check
    res = plan_path(scene.start, scene.goal,
                    collision_fn=lambda q: checker.collides(q, length, width),
                    edge_fn=lambda q, group: checker.first_hit(q, length, width, group),
                    any_fn=lambda q, starts: checker.any_hit(q, starts, length, width),
                    bounds=scene.room, rng=np.random.default_rng(seed), weight=r.length / 2,
                    step=STEP, resolution=RESOLUTION, max_iterations=10**9, time_limit=budget)
    return res.success, res.time_s, res.collision_checks / max(res.time_s, 1e-9)


def ompl(
    scene: scenarios.Scenario, scale: float, seed: int, budget: float, checker: str = "shapely",
    turn_weight: float | None = None,
) -> tuple[bool, float, float]:
    """OMPL's RRTConnect on the query; ``turn_weight``: the SO(2) part's weight (OMPL's 0.5 if None)."""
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
    if turn_weight is not None:
        space.setSubspaceWeight(1, turn_weight)  # the maximum extent, hence the resolution, follows
    setup = og.SimpleSetup(space)
    room = shapely.box(x0, y0, x1, y1)
    obstacles = shapely.union_all([shapely.Polygon(o.vertices) for o in scene.obstacles])
    shapely.prepare(room)
    shapely.prepare(obstacles)
    length, width = scene.robot.length * scale, scene.robot.width * scale
    calls = [0]

    ours_check = CollisionChecker(scene, scene.initial_state(), field_step=FIELD_STEP)

    def valid_shapely(state: object) -> bool:
        calls[0] += 1
        body = shapely.Polygon(rectangle(Pose(state.getX(), state.getY(), state.getYaw()),  # type: ignore[attr-defined]
                                         max(length, 1e-9), max(width, 1e-9)))
        return bool(room.contains(body) and not (obstacles.intersects(body)
                                                 and obstacles.intersection(body).area > 1e-9))

    def valid_ours(state: object) -> bool:
        calls[0] += 1
        q = np.array([[state.getX(), state.getY(), state.getYaw()]])  # type: ignore[attr-defined]
        return not bool(ours_check.collides(q, length, width)[0])

    valid = valid_shapely if checker == "shapely" else valid_ours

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
    ap.add_argument("--metric", choices=("ompl", "ours"), default="ompl",
                    help="'ours': also race OMPL (shapely check) with the heading weighted as in ours")
    ap.add_argument("--repeat", type=int, default=3,
                    help=f"best of this many runs on a query every planner solves within {QUICK} s")
    args = ap.parse_args()
    Run = tuple[bool, float, float]  # solved, seconds, collision checks per second
    rows: list[list[Run]] = []  # per query: ours, then each OMPL race (best of the runs)
    firsts: list[list[Run]] = []  # the same, first runs only
    for clutter, scale in SETTINGS:
        for seed in range(args.seeds):
            scene = scenarios.paper_room(clutter, seed, layout="grid")
            ch = CollisionChecker(scene, scene.initial_state())
            ends = np.array([scene.start.as_list(), scene.goal.as_list()])
            if ch.collides(ends, scene.robot.length * scale, scene.robot.width * scale).any():
                continue  # not a query: the start or goal collides at this scale
            query = (scene, scale, seed, args.budget)
            planners = [partial(ours, *query), partial(ompl, *query), partial(ompl, *query, checker="ours")]
            if args.metric == "ours":
                planners.append(partial(ompl, *query, turn_weight=scene.robot.length / 2))
            first = [run() for run in planners]
            runs = list(first)
            if all(r[0] and r[1] <= QUICK for r in first):
                for _ in range(args.repeat - 1):  # the same seed: the same work, timed again
                    again = [run() for run in planners]
                    runs = [min(best, new, key=itemgetter(1)) for best, new in zip(runs, again, strict=True)]
            rows.append(runs)
            firsts.append(first)
            said = ", ".join(f"{n} {r[0]} {r[1] * 1e3:.2f} ms" for n, r in zip(NAMES, runs, strict=False))
            print(f"  {clutter:.0%} seed {seed}: {said}", flush=True)
    print(f"queries: {len(rows)}; best of {args.repeat} runs where every planner solved within {QUICK} s")
    races = [(1, "OMPL with a shapely check"), (2, "OMPL with our single-pose check")]
    if args.metric == "ours":
        races.append((3, "OMPL with a shapely check and our metric's heading weight"))
    for k, name in races:
        both = [(r[0][1], r[k][1]) for r in rows if r[0][0] and r[k][0]]
        med = statistics.median(x / y for x, y in both) if both else math.nan
        once = [f[0][1] / f[k][1] for f in firsts if f[0][0] and f[k][0]]
        print(f"vs {name}: on the {len(both)} queries both solve, median time ratio ours/OMPL {med:.3f} "
              f"(target <= 0.15; first runs alone {statistics.median(once) if once else math.nan:.3f}); "
              f"successes within {args.budget:g} s: ours {sum(r[0][0] for r in rows)}, "
              f"OMPL {sum(r[k][0] for r in rows)} (target: ours >= OMPL)")
    print("collision checks per second (median): "
          + ", ".join(f"{n} {statistics.median(r[k][2] for r in rows):,.0f}"
                      for k, n in enumerate(NAMES[: len(rows[0]) if rows else 0])))


if __name__ == "__main__":
    main()
