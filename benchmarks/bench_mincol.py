"""Benchmark: the minimal collision planner against the code of a baseline commit, in one run.

Every figure is measured in this run, the baseline's too (these machines are noisy): the
baseline commit's ``namo_edu`` is unpacked into a temporary folder (``git archive``) and
both versions plan the same queries — paper rooms at 43 % clutter, paper parameters,
seeds 0 … N−1, both layouts — one query at a time, alternating, each in its own worker
process, whose clock starts once every module is imported. Reported:

1. the median time per ``mincol`` plan of each version, the ratio of the medians and the
   median of the per-query ratios (target ≤ 0.25), and the success counts of both;
2. the collision check per pose: the time spent in :class:`CollisionChecker`'s checks
   (``collides``, and where the version has them ``first_hit`` and ``any_hit``: the
   edges and the batches of edges RRT-Connect checks) divided by the poses they were
   given, for each version (target ≤ 3 µs).

Run: ``python benchmarks/bench_mincol.py [--seeds 10] [--baseline COMMIT] [--clutter 0.43]``.
The default baseline is the last commit before the collision check got its clearance field.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tarfile
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BASELINE = "12095a78724831e47d6fada739d02e421f8ac8eb"  # before the clearance field (issue #14)


def worker(clutter: float, layout: str, seed: int) -> dict[str, float | bool | int]:
    """Plan one query with whichever ``namo_edu`` is first on the path; time the edge checks."""
    # Every module a plan uses is imported before the clock starts: the planners import the
    # physics (and pymunk, about 45 ms) at their first push, once per process, and a table
    # trial, one of many in a worker, does not pay it.
    from namo_edu import geometry, physics, scenarios  # noqa: F401
    from namo_edu.planners import plan

    spent = {"t": 0.0, "poses": 0, "calls": 0}

    def timed(original: Callable[..., object]) -> Callable[..., object]:
        def check(self: object, poses: object, *args: object, **kw: object) -> object:
            t = time.perf_counter()
            out = original(self, poses, *args, **kw)
            spent["t"] += time.perf_counter() - t
            spent["poses"] += len(poses)  # type: ignore[arg-type]
            spent["calls"] += 1
            return out
        return check

    # Every collision check RRT-Connect makes: one pose array per call (none calls another).
    for name in ("collides", "first_hit", "any_hit"):
        if hasattr(geometry.CollisionChecker, name):
            setattr(geometry.CollisionChecker, name, timed(getattr(geometry.CollisionChecker, name)))
    scene = scenarios.paper_room(clutter, seed, layout=layout)  # type: ignore[arg-type]
    t0 = time.perf_counter()
    result = plan(scene, "mincol", seed)
    return {"time": time.perf_counter() - t0, "success": result.success,
            "check_s": spent["t"], "poses": spent["poses"], "calls": spent["calls"]}


def run_one(src: Path, clutter: float, layout: str, seed: int) -> dict[str, float | bool | int]:
    env = dict(os.environ, PYTHONPATH=str(src))
    cmd = [sys.executable, str(Path(__file__).resolve()), "--worker", str(clutter), layout, str(seed)]
    out = subprocess.run(cmd, env=env, cwd=src, capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])  # type: ignore[no-any-return]


def unpack(commit: str, into: Path) -> Path:
    archive = into / "baseline.tar"
    subprocess.run(["git", "-C", str(ROOT), "archive", "-o", str(archive), commit, "namo_edu"], check=True)
    with tarfile.open(archive) as tar:
        tar.extractall(into / "baseline", filter="data")
    return into / "baseline"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--clutter", type=float, default=0.43)
    ap.add_argument("--layouts", default="grid,scatter")
    ap.add_argument("--baseline", default=BASELINE)
    ap.add_argument("--worker", nargs=3, metavar=("CLUTTER", "LAYOUT", "SEED"))
    args = ap.parse_args()
    if args.worker:
        c, lay, seed = args.worker
        print(json.dumps(worker(float(c), lay, int(seed))))
        return
    with tempfile.TemporaryDirectory() as tmp:
        base_src = unpack(args.baseline, Path(tmp))
        rows = []
        for layout in args.layouts.split(","):
            for seed in range(args.seeds):
                b = run_one(base_src, args.clutter, layout, seed)
                n = run_one(ROOT, args.clutter, layout, seed)
                rows.append((layout, seed, b, n))
                ok_b, ok_n = ("ok" if r["success"] else "fail" for r in (b, n))
                print(f"{layout:8s} seed {seed}: baseline {b['time']:6.2f} s ({ok_b})"
                      f"   now {n['time']:6.2f} s ({ok_n})"
                      f"   ratio {n['time'] / b['time']:.2f}", flush=True)
    groups = [("all", rows)] + [(lay, [r for r in rows if r[0] == lay]) for lay in args.layouts.split(",")]
    for label, sel in groups:
        bt = [r[2]["time"] for r in sel]
        nt = [r[3]["time"] for r in sel]
        ratios = [n / b for n, b in zip(nt, bt, strict=True)]
        print(f"\n{label}: median per plan: baseline {statistics.median(bt):.2f} s,"
              f" now {statistics.median(nt):.2f} s;"
              f" ratio of medians {statistics.median(nt) / statistics.median(bt):.3f},"
              f" median of per-query ratios {statistics.median(ratios):.3f} (target ≤ 0.25)")
        print(f"  successes: baseline {sum(bool(r[2]['success']) for r in sel)}/{len(sel)},"
              f" now {sum(bool(r[3]['success']) for r in sel)}/{len(sel)}")
        for who, k in (("baseline", 2), ("now", 3)):
            t = sum(float(r[k]["check_s"]) for r in sel)
            poses = sum(int(r[k]["poses"]) for r in sel)
            calls = sum(int(r[k]["calls"]) for r in sel)
            print(f"  edge check, {who}: {t / poses * 1e6:.2f} µs per pose,"
                  f" {t / calls * 1e6:.1f} µs per call,"
                  f" {poses / calls:.1f} poses per call (target ≤ 3 µs per pose)")


if __name__ == "__main__":
    main()
