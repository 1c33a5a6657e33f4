"""Benchmark of the straight-line push planner on paper rooms with the paper's parameters.

For each clutter level and seed: plan, validate the plan file independently, and report
successes, the median time per plan, pushes simulated per plan and the share of time spent
in physics. Physics' share is measured inside the same runs (a ratio, robust to noise).

Run: ``python benchmarks/bench_straight.py [--clutter 37] [--layout scatter] [--seeds 10]``.
"""

from __future__ import annotations

import argparse
import statistics

from namo_edu import scenarios
from namo_edu.planners import plan, plan_to_dict
from namo_edu.push_search import SearchSettings
from namo_edu.validate import check_plan_document, validate_plan


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--clutter", default="37", help="comma-separated percentages")
    ap.add_argument("--layout", default="grid,scatter")
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--time-limit", type=float, default=120.0)
    args = ap.parse_args()
    settings = SearchSettings(time_limit=args.time_limit)
    for layout in args.layout.split(","):
        for c in args.clutter.split(","):
            clutter = float(c) / 100
            times, pushes, physics, ok, valid, reasons = [], [], [], 0, 0, []
            for seed in range(args.seeds):
                scene = scenarios.paper_room(clutter, seed, layout=layout)  # type: ignore[arg-type]
                result = plan(scene, "straight", seed, settings)
                st = result.stats
                times.append(st["time_s"])
                pushes.append(st["pushes_simulated"])
                physics.append(st["physics_time_s"] / max(st["time_s"], 1e-9))
                if result.success:
                    ok += 1
                    doc = check_plan_document(plan_to_dict(result), scene)
                    valid += validate_plan(scene, doc).ok
                else:
                    reasons.append(result.reason)
            print(f"{layout:8s} {c:>3s} %: success {ok}/{args.seeds} (validated {valid}), "
                  f"median {statistics.median(times):6.2f} s, max {max(times):6.2f} s, "
                  f"median pushes simulated {statistics.median(pushes):8.0f}, "
                  f"physics {statistics.median(physics):.0%} of the time", flush=True)
            for r in sorted(set(reasons)):
                print(f"           failed: {r} ×{reasons.count(r)}")


if __name__ == "__main__":
    main()
