"""Write ``docs/results.md`` and ``docs/readings.md`` from the saved runs in ``docs/results/readings/``.

The runs (one folder, resumable; a trial shared by the readings that agree on its planner's
switches):

```bash
namo-edu readings -o docs/results/readings --jobs 2 --rrt-time-limit 10    # every reading, 10 a level
namo-edu table --trials 50 --jobs 2 --rrt-time-limit 2 -o docs/results/readings50  # the default, 50
```

This script only reads them — plus, for the evidence of ``readings.md``, it replans the ten
43 % rooms of the default reading (same seeds, same plans: it stops if a replanned outcome
differs from its saved row) — and writes both pages, the shipped measurements
(``namo_edu/data/readings.jsonl.gz``) and the tables and plots beside the rows. Run:
``python docs/make_results.py``.
"""

from __future__ import annotations

import statistics
from pathlib import Path
from typing import Any

from namo_edu import experiments as ex
from namo_edu import reports
from namo_edu.geometry import overlapping
from namo_edu.push_search import SearchSettings
from namo_edu.readings import DEFAULT, ORIGINAL, Reading, declared, reading_text
from namo_edu.scenarios import PAPER_CLUTTER
from namo_edu.viz import plan_footprint

HERE = Path(__file__).resolve().parent
RUN = HERE / "results" / "readings"
RUN50 = HERE / "results" / "readings50"
PLANNERS = ("rrt", "straight", "mincol")
RRT_LIMIT = 10.0
RRT_LIMIT_50 = 2.0


def rows_of(reading: Reading, n_trials: int, saved: dict[Any, dict[str, Any]]) -> list[dict[str, Any]]:
    """The saved rows of a reading's Table I, in trial order (those run so far)."""
    ts = ex.trials(PLANNERS, PAPER_CLUTTER, n_trials, reading=reading)
    return [saved[t.key] for t in ts if t.key in saved]


def evidence(
    reading: Reading, saved: dict[Any, dict[str, Any]], clutter: float = 0.43,
) -> list[dict[str, Any]]:
    """Replan the ten rooms at ``clutter``: the footprint each plan cleared, and what was on it."""
    out = []
    for seed in range(10):
        for r in ex.plan_room_under(clutter, seed, [reading], ("straight", "mincol"))[reading.name]:
            ts = ex.trials([r.planner], [clutter], 10, reading=reading)
            key = next(t.key for t in ts if t.seed == seed)
            row = saved[key]
            if r.success != (row["success"] or row["validated"] is False):
                raise SystemExit(f"{reading.name} {r.planner} seed {seed}: the replanned outcome differs")
            fp = plan_footprint(r)
            on = overlapping(r.scenario, r.scenario.initial_state(), fp) if fp is not None else ()
            out.append({"planner": r.planner, "seed": seed, "success": bool(row["success"]),
                        "area": fp.area if fp is not None else None, "objects": len(on),
                        "pushes": len(r.pushes), "simulated": int(r.stats.get("pushes_simulated", 0)),
                        "time": float(row["time_s"])})
    return out


def evidence_md(ev: list[dict[str, Any]]) -> str:
    lines = ["| planner | plans found | footprint area (cm²) | objects on it at the start "
             "| pushes in the plan | pushes simulated | time (s) |", "|---|---:|---:|---:|---:|---:|---:|"]
    for p in ("straight", "mincol"):
        ok = [e for e in ev if e["planner"] == p and e["success"] and e["area"] is not None]
        every = [e for e in ev if e["planner"] == p]

        def med(k: str, of: list[dict[str, Any]] = ok) -> str:
            return f"{statistics.median(e[k] for e in of):.1f}" if of else "—"

        lines.append(f"| {p} | {len(ok)}/10 | {med('area')} | {med('objects')} | {med('pushes')} "
                     f"| {med('simulated', every)} | {med('time', every)} |")
    return "\n".join(lines)


def rrt_limit_md(rows: list[dict[str, Any]]) -> str:
    """Which of the baseline's rows ran out of the lowered limit."""
    out = [r for r in rows if r["planner"] == "rrt" and "time limit" in str(r["reason"])]
    per = {c: sum(1 for r in out if r["clutter"] == c) for c in PAPER_CLUTTER}
    return ", ".join(f"{round(c * 100)} %: {k}" for c, k in per.items())


def main() -> None:
    saved = {ex.row_key(r): r for r in ex.load_rows(RUN)}
    readings = declared()
    results = {r.name: rows_of(r, 10, saved) for r in readings}
    short = [n for n, rows in results.items() if len(rows) < 150]
    if short:
        raise SystemExit(f"readings still running: {', '.join(short)}")
    reports.write_measured(results)
    md = reports.write_readings_report(results, readings, RUN)
    report = md.read_text(encoding="utf-8").replace("](readings.png)", "](results/readings/readings.png)")
    report = report.split("\n", 1)[1].lstrip()
    chosen = reports.closest_reading(results, readings)
    if chosen != DEFAULT.name:
        raise SystemExit(f"the declared rule picks {chosen}, but readings.DEFAULT is {DEFAULT.name}: set it")
    rows10 = results[DEFAULT.name]
    saved50 = {ex.row_key(r): r for r in ex.load_rows(RUN50)}
    rows50 = rows_of(DEFAULT, 50, saved50)
    slow = [r for r in rows10 if r["planner"] == "rrt" and r["success"] and r["time_s"] > RRT_LIMIT_50]
    if slow:
        raise SystemExit(f"{len(slow)} baseline successes took more than {RRT_LIMIT_50} s: the lowered limit "
                         "of the 50-per-level run would change them")
    ex.write_report(rows10, RUN / "default10", SearchSettings())
    ex.write_report(rows50, RUN / "default50", SearchSettings())
    table10 = (RUN / "default10" / ex.TABLE_MD).read_text(encoding="utf-8").split("\n", 1)[1].lstrip()
    table50 = (RUN / "default50" / ex.TABLE_MD).read_text(encoding="utf-8").split("\n", 1)[1].lstrip()
    facts = reports.findings(results, readings)
    ev = evidence(DEFAULT, saved)
    # The evidence section says the minimal collision footprint is larger and holds more objects.
    med = {p: {k: statistics.median(e[k] for e in ev if e["planner"] == p and e["area"] is not None)
               for k in ("area", "objects")} for p in ("straight", "mincol")}
    if not (med["mincol"]["area"] > 2 * med["straight"]["area"]
            and med["mincol"]["objects"] > med["straight"]["objects"]):
        raise SystemExit(f"the evidence does not bear the page's words out: {med}")
    state50 = ("" if len(rows50) == 750 else
               f"\n\n**Still running: {len(rows50)} of 750 trials so far**; the same command resumes it.")
    readings_page = READINGS.format(
        report=report, findings="\n".join(f"* {f}" for f in facts), evidence=evidence_md(ev),
        default=DEFAULT.name, switches=reading_text(DEFAULT.changes()) or "none",
    )
    (HERE / "readings.md").write_text(readings_page, encoding="utf-8")
    results_page = RESULTS.format(
        default=DEFAULT.name, switches=reading_text(DEFAULT.changes()) or "none",
        all_switches=reading_text(DEFAULT.as_dict()), table10=table10, table50=table50, state50=state50,
        n50=len(rows50), rrt_limit=RRT_LIMIT, rrt_out10=rrt_limit_md(rows10), rrt_limit50=RRT_LIMIT_50,
        rrt_out50=rrt_limit_md(rows50),
        rrt_max10=max((r["time_s"] for r in rows10 if r["planner"] == "rrt" and r["success"]), default=0.0),
        time10=sum(float(r["time_s"]) for r in rows10) / 60,
        time50=sum(float(r["time_s"]) for r in rows50) / 60,
        original=ORIGINAL.name, findings="\n".join(f"* {f}" for f in facts),
    )
    (HERE / "results.md").write_text(results_page, encoding="utf-8")
    print(f"wrote {HERE / 'readings.md'} and {HERE / 'results.md'}; default {DEFAULT.name}; "
          f"50-per-level rows {len(rows50)}")


READINGS = """\
# Does Table I hold? The paper's open points, measured

The paper's text leaves open choices that decide its Table I (design §1.1): how the 20
squares are laid out, whether a push stops at the first contact between objects, how wide
the straight path is judged, who draws the start and goal and where, whether a push has a
distance cap, and what the minimal collision planner's footprint is. Each is a switch; a
**reading** is a value for every switch. We declared a set of readings — the package's
original choices, every switch flipped alone, and two combinations the one-at-a-time runs
pointed to — and a rule to pick the default before running them, then measured Table I
under each: the same rooms, seeds, budgets and validator as `namo-edu table`.

## What the measurements show

{findings}

The default of the package is the reading the declared distance picks: **`{default}`**
(switches changed from the original choices: {switches}). It is the closest of the
readings we measured, not the paper's: the paper does not say which it used.

{report}

## Why the straight-line planner does so well here

The straight-line planner and the minimal collision planner solve different problems. The
straight-line planner chooses its own corridor: any 17.5 × 1.5 cm rectangle whose ends lie
in the start and goal zones, placed by the heuristic where it overlaps least. The minimal
collision planner must clear the full-size robot body along a path that turns from the
start pose and into the goal pose. The default reading's ten 43 % rooms, replanned (same
seeds, same plans):

{evidence}

Its footprint is several times the corridor's area and holds more objects; each is a
sub-goal the push search must clear, and more of them are boxed in by others or by a wall.
"""

RESULTS = """\
# Results: Table I reproduced

The paper's Table I counts successful plans out of 10 trials per clutter level for the
collision-free RRT-Connect baseline, the straight-line push planner and the minimal
collision push planner (Sec. V). Below are our runs with the paper's parameters (L_max 3,
20 samples per IDBFS depth, 24 push directions) under the package's default reading of the
paper's open points, **`{default}`** ({all_switches}; changed from the package's original
choices: {switches}). Why this reading, and Table I under every other one:
{{doc}}`readings`. Every success was re-checked plan by plan by the independent validator.

```bash
namo-edu readings -o docs/results/readings --jobs 2 --rrt-time-limit 10
namo-edu table --trials 50 --jobs 2 --rrt-time-limit 2 --layout scatter -o docs/results/readings50
python docs/make_results.py
```

## 10 trials per level

{table10}

![success rate, default reading, 10 trials per level](results/readings/default10/success.png)

## 50 trials per level

{n50} trials, seeds 0–49 (the first ten rooms are those above).{state50}

{table50}

![success rate, default reading, 50 trials per level](results/readings/default50/success.png)

## What the readings change

{findings}

## How these runs were made, and what differs from the paper

* **The baseline's time limit.** A failing RRT-Connect trial costs its whole limit, so the
  sweeps give the baseline {rrt_limit:g} s instead of 120 s, and the 50-per-level run of
  the default {rrt_limit50:g} s: at 10 per level the default's slowest baseline success took
  {rrt_max10:.2f} s. Rows that ran out of the limit, per clutter level: {rrt_out10} (10
  per level); {rrt_out50} (50 per level). In the other failing rows the start or goal pose
  itself is in collision, which no time limit changes. A check at 120 s of the one 18 %
  grid room of the original reading that ran out of 10 s (seed 1): RRT-Connect finds its
  path after 48 s there, so with 120 s the original reading's baseline would read 10/10 at
  18 %, not 9/10. The 50-per-level folder starts from the 10-per-level rows of the push
  planners (the baseline's limit does not touch them); its baseline rows are its own.
* **Planner time.** The 10-trials-per-level table above adds up to {time10:.1f} minutes of
  planner time, the 50-per-level one to {time50:.1f} minutes, measured while the sweep kept
  both cores busy.
* **What the minimal collision planner reuses.** RRT-Connect checks a whole stretch of an
  edge in one call against a clearance field of the room built once per state (the answers
  are those of the exact separating-axis test); the candidate paths are drawn once, at
  IDBFS depth 0, and searched again at each deeper depth, where the push outcomes the
  search cached for their footprints stay valid. The trace records every attempt, so the
  explorers step through the same search. Plans differ from those of the package before
  these changes; the earlier tables are in the repository's history. The later speed-ups
  (EXTENDs worked out ahead, shortcut tries in batches, the first batch checked with the
  start and goal in one call, the exact test's layout, the field built in batches; design
  §2.2) change no plan: the test suite replans 24 saved plans bit for bit, and this page's
  script replans the ten 43 % rooms and checks their outcomes against the rows. The times
  above were measured before them, and a row that ended by its time limit (the baseline's,
  and one minimal collision row) could end otherwise with the faster code. Run again, four
  more 18 % grid baseline rows (one with fixed, three with sampled endpoints) find their
  path within 10 s; footprint=waypoints then comes to a distance of 48, level with
  layout=scatter, and the declared tie-break (the name) would pick it. The rows here are
  the earlier ones.
* **The rooms are not the paper's rooms.** The paper gives the room (38 × 19 cm), the 20
  squares, their side per clutter level and "near evenly distributed"; the layout is a
  reading (design §1.1). In the aligned grid, the free bands between rows are 7.6 − side
  cm high, enough to turn the 4.5 × 2.25 body only at 18 %; from 37 % on no start pose in
  the first 2 cm of x leaves the full-size body free at all, so the baseline fails at once
  ("the start pose is in collision").
* **Physics.** pymunk (Chipmunk) instead of Box2D, floor friction by joints, our own
  termination rules (design §2.1). Different engines settle differently.
"""

if __name__ == "__main__":
    main()
