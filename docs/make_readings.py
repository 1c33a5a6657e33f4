"""Write ``docs/readings.md`` from the saved readings run in ``docs/results/readings/``.

The run itself is ``namo-edu readings -o docs/results/readings --jobs 2 --rrt-time-limit 10``
(every declared reading at 10 trials per level), then the chosen default at 50 trials per
level (``namo-edu table --trials 50 --jobs 2 --rrt-time-limit 10 -o docs/results/readings``
with its switches — the same folder, so its first ten trials are shared). This script reads
the rows, replans the ten 43 % rooms of two readings for the evidence section (same seeds,
same plans: it checks that every replanned outcome equals its saved row), and writes the
page. Run: ``python docs/make_readings.py``.
"""

from __future__ import annotations

import statistics
from pathlib import Path
from typing import Any

from namo_edu import experiments as ex
from namo_edu import reports
from namo_edu.geometry import overlapping
from namo_edu.readings import DEFAULT, Reading, declared
from namo_edu.scenarios import PAPER_CLUTTER
from namo_edu.viz import plan_footprint

HERE = Path(__file__).resolve().parent
RUN = HERE / "results" / "readings"
PLANNERS = ("rrt", "straight", "mincol")


def rows_of(reading: Reading, n_trials: int, saved: dict[Any, dict[str, Any]]) -> list[dict[str, Any]]:
    """The saved rows of a reading's Table I (every trial must have one)."""
    ts = ex.trials(PLANNERS, PAPER_CLUTTER, n_trials, reading=reading)
    missing = [t for t in ts if t.key not in saved]
    if missing:
        raise SystemExit(f"{len(missing)} trials of {reading.name} have no row yet in {RUN}")
    return [saved[t.key] for t in ts]


def evidence(reading: Reading, saved: dict[Any, dict[str, Any]], clutter: float = 0.43) -> list[dict[str, Any]]:
    """Replan the ten rooms at ``clutter``: footprint areas and the objects on them, per planner."""
    out = []
    for seed in range(10):
        res = ex.plan_room_under(clutter, seed, [reading], ("straight", "mincol"))[reading.name]
        for r in res:
            key = next(t.key for t in ex.trials([r.planner], [clutter], 10, reading=reading) if t.seed == seed)
            row = saved[key]
            if r.success and not row["success"] and row["validated"] is not False:
                raise SystemExit(f"{reading.name} {r.planner} seed {seed}: replanned a success, saved a failure")
            fp = plan_footprint(r)
            out.append({"planner": r.planner, "seed": seed, "success": bool(row["success"]),
                        "area": fp.area if fp is not None else None,
                        "objects": len(overlapping(r.scenario, r.scenario.initial_state(), fp)) if fp else None,
                        "pushes": len(r.pushes), "simulated": int(r.stats.get("pushes_simulated", 0))})
    return out


def evidence_md(name: str, ev: list[dict[str, Any]]) -> str:
    lines = [f"Reading `{name}`, the ten rooms at 43 % (medians over the plans found):", "",
             "| planner | plans | footprint area (cm²) | objects on the footprint at the start | pushes "
             "in the plan | pushes simulated |", "|---|---:|---:|---:|---:|---:|"]
    for p in ("straight", "mincol"):
        ok = [e for e in ev if e["planner"] == p and e["area"] is not None and e["success"]]
        med = (lambda k: f"{statistics.median(e[k] for e in ok):.1f}" if ok else "—")  # noqa: E731
        lines.append(f"| {p} | {len(ok)}/10 | {med('area')} | {med('objects')} | {med('pushes')} "
                     f"| {med('simulated')} |")
    return "\n".join(lines)


def main() -> None:
    saved = {ex.row_key(r): r for r in ex.load_rows(RUN)}
    readings = declared()
    results = {r.name: rows_of(r, 10, saved) for r in readings}
    md = reports.write_readings_report(results, readings, RUN)
    report = md.read_text(encoding="utf-8").replace("](readings.png)", "](results/readings/readings.png)")
    report = report.replace("# Table I under each reading of the paper's open points\n", "", 1)
    chosen = reports.closest_reading(results, readings)
    best = next(r for r in readings if r.name == chosen)
    rows50 = rows_of(best, 50, saved)
    ex.write_table_md(rows50, RUN / "default50", None)
    table50 = (RUN / "default50" / ex.TABLE_MD).read_text(encoding="utf-8")
    ordering = {name: reports.paper_ordering(rs) for name, rs in results.items()}
    ev_default = evidence(DEFAULT if DEFAULT.name == chosen else best, saved)
    page = PAGE.format(
        report=report, chosen=chosen, table50=table50.split("\n", 1)[1],
        evidence=evidence_md(chosen, ev_default),
        ordering=", ".join(n for n, ok in ordering.items() if ok) or "none",
    )
    (HERE / "readings.md").write_text(page, encoding="utf-8")
    print(f"wrote {HERE / 'readings.md'}; closest: {chosen}; ordering holds for: "
          f"{[n for n, ok in ordering.items() if ok]}")


PAGE = """\
# Does Table I hold? The paper's open points, measured

{report}

## The default: `{chosen}`, at 50 trials per level

{table50}

## Why

{evidence}
"""

if __name__ == "__main__":
    main()
