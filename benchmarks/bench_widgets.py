"""Benchmark of stepping an explorer: milliseconds per rendered step at the 43 % paper room.

The issue's target: a step renders in under 150 ms on this machine. For each explorer,
every measured step is rendered fresh (the cache is cleared first), through the same path
a click takes (``goto`` → picture, header, narration, queue, timeline). A baseline measured
in the same run — an empty Agg figure of the same size saved as PNG — gives a ratio that
is robust to how loaded the machine is.

Run: ``python benchmarks/bench_widgets.py [--clutter 43] [--layout scatter] [--steps 60]``.
"""

from __future__ import annotations

import argparse
import statistics
import time

from namo_edu import scenarios
from namo_edu.planners import plan
from namo_edu.views import _figure, figure_png
from namo_edu.widgets import Explorer, IDBFSExplorer, PlacementExplorer, RRTExplorer, SearchTreeExplorer


def _time_steps(explorer: Explorer, steps: list[int]) -> list[float]:
    out = []
    for k in steps:
        explorer._cache.clear()
        explorer.goto(0 if k else 1)  # move away so the goto below really redraws
        explorer._cache.clear()
        t0 = time.perf_counter()
        explorer.goto(k)
        out.append(time.perf_counter() - t0)
    return out


def _baseline(n: int) -> list[float]:
    out = []
    for _ in range(n):
        t0 = time.perf_counter()
        figure_png(_figure(10.0, 4.4, layout=None))
        out.append(time.perf_counter() - t0)
    return out


def _spread(n: int, total: int) -> list[int]:
    return sorted({round(i * (total - 1) / max(1, n - 1)) for i in range(n)})


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--clutter", type=float, default=43)
    ap.add_argument("--layout", default="scatter")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--steps", type=int, default=60)
    args = ap.parse_args()
    scene = scenarios.paper_room(args.clutter / 100, args.seed, layout=args.layout)  # type: ignore[arg-type]
    straight = plan(scene, "straight", args.seed)
    mincol = plan(scene, "mincol", args.seed, samples=2, max_level=1)
    print(f"paper room {args.clutter:g} %, {args.layout}, seed {args.seed}: straight trace "
          f"{len(straight.trace)} events, {len(straight.trace.nodes)} nodes; mincol trace "
          f"{len(mincol.trace.rrt)} RRT attempts")
    explorers: list[tuple[str, Explorer]] = [
        ("SearchTreeExplorer", SearchTreeExplorer(straight.trace)),
        ("RRTExplorer", RRTExplorer(mincol.trace)),
        ("PlacementExplorer", PlacementExplorer(straight.trace)),
        ("IDBFSExplorer", IDBFSExplorer(straight.trace)),
    ]
    base = statistics.median(_baseline(10))
    print(f"baseline (empty 10 x 4.4 in figure to PNG): {1000 * base:.1f} ms")
    print(f"{'explorer':<20} {'steps':>5} {'median ms':>10} {'p90 ms':>8} {'max ms':>8} {'/ baseline':>11}")
    for name, ex in explorers:
        ts = _time_steps(ex, _spread(args.steps, ex.n_steps))
        ts.sort()
        med = statistics.median(ts)
        p90 = ts[min(len(ts) - 1, int(0.9 * len(ts)))]
        print(f"{name:<20} {len(ts):>5} {1000 * med:>10.1f} {1000 * p90:>8.1f} {1000 * ts[-1]:>8.1f} "
              f"{med / base:>11.2f}")
    ex = explorers[0][1]
    for k in range(4, 9):
        ex.goto(k)  # seen once: cached
    t0 = time.perf_counter()
    for k in [*range(8, 3, -1), *range(5, 9)]:
        ex.goto(k)
    print(f"back and forth over steps already seen: {1000 * (time.perf_counter() - t0) / 9:.1f} ms per step")


if __name__ == "__main__":
    main()
