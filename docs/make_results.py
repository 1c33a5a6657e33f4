"""Write ``docs/results.md`` from the saved runs in ``docs/results/<layout>/results.jsonl``.

The runs themselves come from ``namo-edu table --trials 10 --jobs 2 -o docs/results/<layout>
[--layout scatter]``; this script only reads them, so the page always shows what was
measured. Run: ``python docs/make_results.py``.
"""

from __future__ import annotations

import json
from pathlib import Path

from namo_edu import experiments as ex
from namo_edu.push_search import SearchSettings

HERE = Path(__file__).resolve().parent
RUNS = HERE / "results"

INTRO = """\
# Results: Table I reproduced

The paper's Table I counts successful plans out of 10 trials per clutter level for the
collision-free RRT-Connect baseline, the straight-line push planner and the minimal
collision push planner (Sec. V). Below are our runs with the paper's parameters (L_max 3,
20 samples per IDBFS depth, 24 push directions) for both room layouts of design §1, each
produced by one command and re-checked plan by plan by the independent validator.

```bash
namo-edu table --trials 10 --jobs 2 -o docs/results/grid
namo-edu table --trials 10 --jobs 2 --layout scatter -o docs/results/scatter
namo-edu table --trials 50 --jobs 2 -o docs/results/grid50
python docs/make_results.py
```

The 50-trials-per-level run (`grid50`, seeds 0–49; its first ten rooms are the ten of
`grid`) adds up to 61 minutes of planner time (about 31 minutes with two workers), run in
pieces across two sessions: the same
command resumes a run without redoing rows. The scatter layout at 50 per level would take
over four hours here (its failing baseline rows run the full 120 s), so it is not run.
"""

ACCOUNT = """\
## Where and why our numbers differ from the paper's

* **The rooms are not the paper's rooms.** The paper gives the room (38 × 19 cm), the 20
  squares, their side per clutter level and "near evenly distributed"; everything else —
  where exactly the squares sit, where start and goal are — is ours (design §1). The
  `grid` layout keeps the rows aligned: its free bands between rows are 7.6 − side cm
  high, enough to turn the 4.5 × 2.25 body only at 18 %, which is what makes the RRT
  column match. From 37 % on no start pose in the first 2 cm of x leaves the full-size
  body free at all, so the baseline fails at once ("the start pose is in collision").
* **The straight-line planner needs no push in the grid layout.** A 1.5 cm corridor always
  fits in a free band between two rows, so it succeeds at every level with zero pushes —
  more than the paper's 10/4/0/0/0. The `scatter` layout shakes the grid so that no band
  stays free; there pushing is what clears the corridor, and the planner still does better
  than the paper's: with our push simulation and pruned means-end search a few pushes
  usually suffice.
* **The minimal collision planner.** Objects under the full-size body at the start and at
  the goal are part of the footprint whatever the path, so the shrinking RRT-Connect does
  not avoid them; in the grid layout its path is then usually found at full size, and the
  push planner only clears the objects at both ends — hence 10/10 up to 56 %, where the
  paper reports 0/10. In the `scatter` layout the squares close the bands, the path needs
  more shrinking and its full-size footprint overlaps more objects; the search fails more
  often as clutter grows (all failures there: no plan up to IDBFS depth 3 with 20 paths
  per depth), which is closer to the paper's trend. Failures come from objects that
  cannot be moved off the footprint: boxed in by others, or against a wall where the 4 cm
  pusher, which may not overlap a wall (design §1), cannot be placed behind them.
* **The baseline at 18 % in the 50-trial run: 42/50.** The eight failures (seeds 10, 17,
  19, 20, 22, 24, 29, 30) all ran out of the 120 s time limit: the grid's bands are only
  0.02 cm wider than the body's diagonal at 18 %, and RRT-Connect needs a lucky sample
  sequence to thread them. The paper's 10/10 at 18 % matches our first ten seeds.
* **mincol in the 50-trial run: 49/50 at 37 %, 48/50 at 56 %.** The three failures
  (seed 13 at 37 %, seeds 41 and 42 at 56 %) tried every candidate path at every IDBFS
  depth, each within 47 s: no candidate's footprint could be cleared.
* **The baseline in the scatter layout.** With the bands closed, RRT-Connect finds a
  full-size path in half the 18 % rooms within its 120 s, and none above.
* **Physics.** pymunk (Chipmunk) instead of Box2D, floor friction by joints, our own
  termination rules; a push runs 10 cm at most. Different engines settle differently.
* **Budget.** Each trial has a time limit (see the parameters in each table); a trial
  that runs out of it is a failure.
* **One code change during the runs.** The scatter run started before RRT-Connect's
  last dense path check was added (a path whose body clipped an object between two
  checked poses now sends the search on). The one row that change affects — the one whose
  plan the validator rejected — was rerun with it; every other row is what the fixed
  code gives too (it only acts when a path would be rejected).
* **One fix after the runs.** The push search used to record a 0 cm "push" when it
  retried an object that an earlier push of its means-end chain had already moved out of
  its region (Sec. III asks d > 0); it now goes straight on up the chain. Plans without
  such a push are unchanged; the saved runs were not redone for it.
"""


def main() -> None:
    parts = [INTRO]
    for layout, planned in (("grid", 150), ("scatter", 150), ("grid50", 750)):
        path = RUNS / layout / "results.jsonl"
        if not path.exists():
            parts.append(f"## Layout `{layout}`\n\n(not run yet)\n")
            continue
        rows = ex.load_rows(path)
        settings = SearchSettings(**json.loads((RUNS / layout / "run.json").read_text())["settings"])
        ex.write_report(rows, RUNS / layout, settings)  # also for a run still under way
        table = (RUNS / layout / "table.md").read_text(encoding="utf-8")
        body = table.split("\n", 1)[1].lstrip() if table.startswith("# ") else table
        state = ("" if len(rows) >= planned else
                 f" **Still running: {len(rows)} of {planned} trials so far**; the same "
                 "command resumes it.")
        title = "`grid`, 50 trials per level" if layout == "grid50" else f"`{layout}`"
        parts.append(f"## Layout {title}\n\n{len(rows)} trials.{state}\n\n{body}\n"
                     f"![success rate, layout {layout}](results/{layout}/success.png)\n")
    parts.append(ACCOUNT)
    (HERE / "results.md").write_text("\n".join(parts), encoding="utf-8")
    print(f"wrote {HERE / 'results.md'}")


if __name__ == "__main__":
    main()
