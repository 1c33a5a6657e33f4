"""The readings report: Table I under each reading of the paper's open points (design §1.1).

The paper's text allows several readings of its experiment (:mod:`namo_edu.readings`).
Each gives its own Table I; this module measures how far each is from the paper's, by a
distance and an ordering test declared before the sweep, and writes them side by side:

* :func:`distance_to_paper` — :data:`DISTANCE_RULE`;
* :func:`paper_ordering` — :data:`ORDERING_RULE`, the paper's conclusion;
* :func:`closest_reading` — the reading of smallest distance (the package's default is
  chosen by it);
* :func:`write_readings_report` — ``readings.md`` (a summary row per reading, then each
  reading's full table beside the paper's, with 95 % Wilson intervals) and
  ``readings.png`` (:func:`plot_readings`).

Our successes are scaled to the paper's 10 trials per cell (``10 · k / n``), so runs of
any trial count compare. The tables reuse :func:`~namo_edu.tables.summarise` and
:func:`~namo_edu.tables.wilson_interval`.

Examples
--------
>>> from namo_edu.trials import ROW_KEYS
>>> rows = [{**dict.fromkeys(ROW_KEYS), "planner": "straight", "ablation": "none", "layout": "grid",
...          "clutter": 0.37, "trial": i, "seed": i, "success": i < 2, "time_s": 1.0, "pushes": 0}
...         for i in range(10)]
>>> distance_to_paper(rows)  # ours 2/10 at 37 %, the paper's 4/10
2.0
"""

from __future__ import annotations

import os
from collections.abc import Collection, Mapping, Sequence
from fractions import Fraction
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .files import atomic_path
from .planners import PLANNERS
from .readings import Reading, reading_text
from .runner import _prepare_folder, load_rows
from .scenarios import PAPER_CLUTTER
from .tables import PAPER_NAMES, PAPER_TABLE_I, Summary, _n_text, _pct, _seed_range, paper_cell, summarise
from .trials import PAPER_TRIALS, ExperimentError

if TYPE_CHECKING:
    from matplotlib.figure import Figure

#: The distance of a reading's Table I to the paper's, declared before the sweep.
DISTANCE_RULE = ("distance = the sum over the 15 cells (3 planners × 5 clutter levels) of "
                 "|ours − paper|, ours scaled to 10 trials")
#: The paper's conclusion as a test on a table, declared before the sweep.
ORDERING_RULE = ("straight-line ≤ 2/10 at 43 % while minimal collision ≥ 5/10 at 43 % and at 49 % "
                 "(ours scaled to 10 trials)")

READINGS_MD = "readings.md"
READINGS_PNG = "readings.png"

#: The cells of the ordering test: (planner, clutter level, bound, ``"≤"`` or ``"≥"``).
_ORDERING: tuple[tuple[str, float, int, str], ...] = (
    ("straight", 0.43, 2, "≤"), ("mincol", 0.43, 5, "≥"), ("mincol", 0.49, 5, "≥"),
)
_N_CELLS = len(PAPER_TABLE_I) * len(PAPER_CLUTTER)


def _scaled(rows: Sequence[Mapping[str, Any]]) -> dict[tuple[str, float], Fraction]:
    """Our successes scaled to :data:`PAPER_TRIALS`, in each cell of the paper's the rows cover."""
    out: dict[tuple[str, float], Fraction] = {}
    for s in summarise(rows):
        for c in PAPER_CLUTTER:
            if s.ablation == "none" and s.planner in PAPER_TABLE_I and abs(s.clutter - c) < 1e-9:
                out[(s.planner, c)] = Fraction(s.successes * PAPER_TRIALS, s.trials)
    return out


def _distance(rows: Sequence[Mapping[str, Any]], source: str) -> tuple[Fraction, int]:
    """The exact distance and the number of the paper's cells it sums over."""
    cells = _scaled(rows)
    if not cells:
        raise ExperimentError(source, "rows", "cover none of the paper's cells (rrt, straight or mincol "
                              "at 18, 37, 43, 49 or 56 % clutter)")
    total = sum((abs(v - PAPER_TABLE_I[p][PAPER_CLUTTER.index(c)]) for (p, c), v in cells.items()),
                Fraction(0))
    return total, len(cells)


def distance_to_paper(rows: Sequence[Mapping[str, Any]]) -> float:
    """The distance of a table to the paper's Table I (:data:`DISTANCE_RULE`).

    The sum over the paper's cells (planner × clutter level) of ``|10·k/n − paper|``, ``k``
    our successes of ``n`` trials. Ablation rows and clutter levels the paper did not run
    are left out; a cell the rows do not cover adds nothing, so only tables of the same
    cells compare (:func:`write_readings_report` states how many).

    Parameters
    ----------
    rows
        Result rows of one reading (:data:`~namo_edu.trials.ROW_KEYS`), one layout.

    Returns
    -------
    float
        The distance, ≥ 0 (0: the paper's table exactly).

    Raises
    ------
    ExperimentError
        For rows that cover none of the paper's cells, or that
        :func:`~namo_edu.tables.summarise` refuses.
    """
    return float(_distance(rows, "distance_to_paper")[0])


def paper_ordering(rows: Sequence[Mapping[str, Any]]) -> bool:
    """Does the table reach the paper's conclusion (:data:`ORDERING_RULE`)?

    Straight-line at most 2/10 at 43 % clutter while minimal collision has at least 5/10
    at 43 % and at 49 % — ours scaled to 10 trials, compared exactly.

    Parameters
    ----------
    rows
        Result rows of one reading.

    Returns
    -------
    bool

    Raises
    ------
    ExperimentError
        For rows without one of the three cells, or that
        :func:`~namo_edu.tables.summarise` refuses.
    """
    cells = _scaled(rows)
    missing = [f"{p} at {_pct(c)} %" for p, c, _, _ in _ORDERING if (p, c) not in cells]
    if missing:
        raise ExperimentError("paper_ordering", "rows", f"have no {' and no '.join(missing)}")
    return all(cells[(p, c)] <= bound if op == "≤" else cells[(p, c)] >= bound
               for p, c, bound, op in _ORDERING)


def _ordering_or_none(rows: Sequence[Mapping[str, Any]]) -> bool | None:
    try:
        return paper_ordering(rows)
    except ExperimentError:
        return None


def _check_results(results: Mapping[str, Sequence[Mapping[str, Any]]], readings: Sequence[Reading],
                   source: str) -> None:
    if not readings:
        raise ExperimentError(source, "readings", "no readings")
    for r in readings:
        if not results.get(r.name):
            raise ExperimentError(source, "results", f"has no rows of reading {r.name!r}")


def closest_reading(
    results: Mapping[str, Sequence[Mapping[str, Any]]], readings: Sequence[Reading],
    allowed: Collection[str] | None = None,
) -> str:
    """The reading whose table is closest to the paper's (:func:`distance_to_paper`).

    Ties go to the reading that changes fewer switches (:meth:`Reading.changes`), then to
    the first name in alphabetical order.

    Parameters
    ----------
    results
        Reading name → its rows (:func:`~namo_edu.runner.run_readings`).
    readings
        The readings to choose among.
    allowed
        Only readings of these names (e.g. those the paper's text allows); all if None.

    Returns
    -------
    str
        The reading's name.

    Raises
    ------
    ExperimentError
        For no reading to choose from, a reading without rows, or rows that cover none of
        the paper's cells.
    """
    choice = [r for r in readings if allowed is None or r.name in allowed]
    if not choice:
        raise ExperimentError("closest_reading", "allowed", "leaves no reading to choose from")
    _check_results(results, choice, "closest_reading")
    best = min(choice, key=lambda r: (_distance(results[r.name], "closest_reading")[0], len(r.changes()),
                                      r.name))
    return best.name


# ---------------------------------------------------------------------------- the report


def _num(x: float | Fraction) -> str:
    return f"{float(x):.2f}".rstrip("0").rstrip(".")


def _levels(results: Mapping[str, Sequence[Mapping[str, Any]]], names: Sequence[str]) -> list[float]:
    run = {round(float(row["clutter"]), 6) for n in names for row in results[n]}
    return sorted(run | set(PAPER_CLUTTER))


def _cells(rows: Sequence[Mapping[str, Any]]) -> dict[tuple[str, float], Summary]:
    return {(s.planner, s.clutter): s for s in summarise(rows) if s.ablation == "none"}


def _compact(cells: Mapping[tuple[str, float], Summary], planner: str, levels: Sequence[float]) -> str:
    got = [cells.get((planner, c)) for c in levels]
    return "—" if not any(got) else "·".join("—" if s is None else str(s.successes) for s in got)


def _planners(results: Mapping[str, Sequence[Mapping[str, Any]]], names: Sequence[str]) -> list[str]:
    run = {row["planner"] for n in names for row in results[n]}
    return [p for p in PLANNERS if p in run]


def write_readings_report(
    results: Mapping[str, Sequence[Mapping[str, Any]]], readings: Sequence[Reading],
    out_dir: str | os.PathLike[str],
) -> Path:
    """Write ``out_dir/readings.md`` and ``out_dir/readings.png``: Table I per reading.

    ``readings.md`` states the distance (:data:`DISTANCE_RULE`) and the ordering test
    (:data:`ORDERING_RULE`) first, then a summary with one row per reading — its switches
    (:meth:`Reading.changes`), distance, ordering, successes per planner at each clutter
    level, and planner time (the sum of its rows' ``time_s``; rows shared by readings count
    in each) — and the reading :func:`closest_reading` picks; then each reading's full
    table beside the paper's, with 95 % Wilson intervals and the count of plans the
    validator rejected. ``readings.png`` is :func:`plot_readings`.

    Parameters
    ----------
    results
        Reading name → its rows (:func:`~namo_edu.runner.run_readings`).
    readings
        The readings, in the report's order.
    out_dir
        The folder (created if missing).

    Returns
    -------
    pathlib.Path
        ``readings.md``.

    Raises
    ------
    ExperimentError
        For no readings, a reading without rows, rows that cover none of the paper's cells
        or that :func:`~namo_edu.tables.summarise` refuses, or a folder that cannot be
        written.
    """
    _check_results(results, readings, "write_readings_report")
    out = Path(out_dir)
    _prepare_folder(out)
    names = [r.name for r in readings]
    levels = _levels(results, names)
    planners = _planners(results, names)
    all_rows = [row for n in names for row in results[n]]
    n_text = _n_text([s for n in names for s in summarise(results[n])])
    covered = max(_distance(results[n], "write_readings_report")[1] for n in names)
    closest = closest_reading(results, readings)
    lines = [
        "# Table I under each reading of the paper's open points",
        "",
        "Declared before the sweep (design §1.1):",
        "",
        f"- **Distance to the paper**: {DISTANCE_RULE}.",
        f"- **The paper's ordering**: {ORDERING_RULE}.",
        "",
        f"Our runs: {len(readings)} readings; planners {', '.join(planners)}; trials per clutter level "
        f"{n_text} (paper: {PAPER_TRIALS}); seeds {_seed_range(sorted({int(r['seed']) for r in all_rows}))}. "
        "Trial *i* is the same room for every planner of a reading, and the planner's seed is *i*. "
        "Every success was re-checked by the independent validator against the continuous robot "
        "motion (`namo_edu.validate`); a plan it rejected counts as a failure.",
    ]
    if covered < _N_CELLS:
        lines += ["", f"This run covers {covered} of the 15 cells: the distances below sum over those "
                  "only, and the ordering needs straight-line at 43 % and minimal collision at 43 and 49 %."]
    lines += [
        "", f"Closest to the paper: **{closest}** (ties: fewer changed switches, then the name).",
        "", "## Summary", "", summary_table(results, readings),
    ]
    for r in readings:
        lines += ["", *_reading_section(r, results[r.name], levels, planners)]
    path = out / READINGS_MD
    with atomic_path(path) as tmp:
        tmp.write_text("\n".join(lines) + "\n", encoding="utf-8")
    plot_readings(results, readings, out)
    return path


def summary_table(results: Mapping[str, Sequence[Mapping[str, Any]]], readings: Sequence[Reading]) -> str:
    """The summary of the readings report: one row per reading, then the paper's row.

    Each row: the reading's switches, its distance and ordering (:data:`DISTANCE_RULE`,
    :data:`ORDERING_RULE`), the successes per planner at each clutter level and the
    planner time (the sum of its rows' ``time_s``).

    Parameters
    ----------
    results
        Reading name → its rows.
    readings
        The readings, in the table's order.

    Returns
    -------
    str
        Markdown: a sentence, then the table.
    """
    _check_results(results, readings, "summary_table")
    names = [r.name for r in readings]
    levels = _levels(results, names)
    planners = _planners(results, names)
    n_text = _n_text([s for n in names for s in summarise(results[n])])
    level_text = " · ".join(f"{_pct(c)}" for c in levels)
    lines = [
        f"Successes of {n_text} trial{'' if n_text == '1' else 's'} at {level_text} % clutter (— : not run); "
        "planner time is the sum of the trials' planning times.", "",
        "| reading | switches | distance | paper's ordering | "
        + " | ".join(PAPER_NAMES[p] for p in planners) + " | planner time (s) |",
        "|---|---|---:|---|" + "---|" * len(planners) + "---:|",
    ]
    for r in readings:
        rows = results[r.name]
        ordering = _ordering_or_none(rows)
        cells = _cells(rows)
        lines.append(
            f"| {r.name} | {reading_text(r.changes())} | {_num(_distance(rows, 'summary_table')[0])} "
            f"| {'—' if ordering is None else 'yes' if ordering else 'no'} | "
            + " | ".join(_compact(cells, p, levels) for p in planners)
            + f" | {sum(float(row['time_s']) for row in rows):.1f} |")
    lines.append("| paper | — | 0 | yes | " + " | ".join(
        "·".join(str(k) if k is not None else "—" for k in (paper_cell(p, "none", c) for c in levels))
        for p in planners) + " | — |")
    return "\n".join(lines)


def saved_results(
    folder: str | os.PathLike[str], readings: Sequence[Reading], n_trials: int = PAPER_TRIALS,
) -> dict[str, list[dict[str, Any]]]:
    """The rows a readings run saved, by reading: what :func:`~namo_edu.runner.run_readings` returned.

    Parameters
    ----------
    folder
        The run's folder (its ``results.jsonl``).
    readings
        The readings to look up.
    n_trials
        Trials per clutter level, at the paper's five levels, for the three planners.

    Returns
    -------
    dict
        Reading name → its rows, in trial order.

    Raises
    ------
    ExperimentError
        If a trial of a reading has no row in the folder.
    """
    from .trials import row_key, trials

    saved = {row_key(r): r for r in load_rows(folder)}
    out: dict[str, list[dict[str, Any]]] = {}
    for r in readings:
        ts = trials(PLANNERS, PAPER_CLUTTER, n_trials, reading=r)
        missing = sum(t.key not in saved for t in ts)
        if missing:
            raise ExperimentError(str(folder), "results",
                                  f"{missing} trials of reading {r.name!r} have no row")
        out[r.name] = [saved[t.key] for t in ts]
    return out


#: The measured rows of the declared readings that ship with the package (docs/readings.md).
MEASURED = Path(__file__).resolve().parent / "data" / "readings.jsonl.gz"


def measured_results(path: str | os.PathLike[str] = MEASURED) -> dict[str, list[dict[str, Any]]]:
    """The Table I rows measured for the declared readings, as shipped with the package.

    ``docs/make_readings.py`` writes the file from the readings run (10 trials per level
    for every reading of :func:`~namo_edu.readings.declared`), so a notebook can read the
    measurements without rerunning them.

    Parameters
    ----------
    path
        The gzipped JSON-lines file: one ``{"reading": name, "row": row}`` per line.

    Returns
    -------
    dict
        Reading name → its rows, in the declared order.
    """
    import gzip
    import json

    out: dict[str, list[dict[str, Any]]] = {}
    with gzip.open(path, "rt", encoding="utf-8") as f:
        for line in f:
            item = json.loads(line)
            out.setdefault(item["reading"], []).append(item["row"])
    return out


def write_measured(
    results: Mapping[str, Sequence[Mapping[str, Any]]], path: str | os.PathLike[str] = MEASURED,
) -> Path:
    """Write the file :func:`measured_results` reads (gzipped, reproducible bytes).

    Parameters
    ----------
    results
        Reading name → its rows.
    path
        Where to write it.

    Returns
    -------
    pathlib.Path
    """
    import gzip
    import json

    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    text = "".join(json.dumps({"reading": n, "row": dict(r)}, sort_keys=True) + "\n"
                   for n, rows in results.items() for r in rows)
    with atomic_path(out) as tmp, open(tmp, "wb") as raw, gzip.GzipFile(fileobj=raw, mode="wb", mtime=0) as f:
        f.write(text.encode("utf-8"))
    return out


def solved(rows: Sequence[Mapping[str, Any]], planner: str, clutter: float) -> dict[int, bool]:
    """Room seed → whether ``planner`` solved it, among ``rows`` at ``clutter``.

    Parameters
    ----------
    rows
        Result rows (one reading's).
    planner
        A planner.
    clutter
        A clutter level (fraction).

    Returns
    -------
    dict

    Examples
    --------
    >>> solved([{"planner": "mincol", "clutter": 0.43, "seed": 3, "success": True}], "mincol", 0.43)
    {3: True}
    """
    return {int(r["seed"]): bool(r["success"]) for r in rows
            if r["planner"] == planner and abs(float(r["clutter"]) - clutter) < 1e-9}


def findings(results: Mapping[str, Sequence[Mapping[str, Any]]], readings: Sequence[Reading]) -> list[str]:
    """What the readings' tables show, as sentences computed from the rows.

    Parameters
    ----------
    results
        Reading name → its rows, at the paper's five clutter levels.
    readings
        The readings.

    Returns
    -------
    list of str
        Which readings give the paper's ordering, the closest reading and its distance, the
        range of each push planner's successes at 43 %, and the plans the validator
        rejected.
    """
    _check_results(results, readings, "findings")
    names = [r.name for r in readings]
    holds = [n for n in names if _ordering_or_none(results[n])]
    closest = closest_reading(results, readings)
    dist = _distance(results[closest], "findings")[0]
    out = [("No reading gives the paper's ordering (" + ORDERING_RULE + ")." if not holds else
            f"The paper's ordering ({ORDERING_RULE}) holds under {', '.join(holds)}."),
           f"Closest to the paper's Table I: {closest}, at a distance of {_num(dist)} (the paper's own "
           "table is at 0)."]
    for p in ("straight", "mincol"):
        at = {n: _cells(results[n]).get((p, 0.43)) for n in names}
        have = {n: c for n, c in at.items() if c is not None}
        if not have:
            continue
        lo = min(have, key=lambda n: (have[n].rate, n))
        hi = max(have, key=lambda n: (have[n].rate, n))
        low, high = (_num(10 * Fraction(have[n].successes, have[n].trials)) for n in (lo, hi))
        paper = f"the paper's {paper_cell(p, 'none', 0.43)}/10"
        if low == high:
            out.append(f"The {PAPER_NAMES[p]} planner at 43 %: {low}/10 under every reading; {paper}.")
        else:
            out.append(f"The {PAPER_NAMES[p]} planner at 43 %: from {low}/10 ({lo}) to {high}/10 ({hi}); "
                       f"{paper}.")
    rejected = {n: sum(1 for row in results[n] if row["validated"] is False) for n in names}
    if any(rejected.values()):
        out.append("Plans the validator rejected against the continuous motion: " + ", ".join(
            f"{k} under {n}" for n, k in rejected.items() if k) + ".")
    return out


def _reading_section(reading: Reading, rows: Sequence[Mapping[str, Any]], levels: Sequence[float],
                     planners: Sequence[str]) -> list[str]:
    """One reading's table beside the paper's, and what the validator rejected."""
    cells = _cells(rows)
    dist, _ = _distance(rows, "write_readings_report")
    ordering = _ordering_or_none(rows)
    verdict = ("cannot be tested (a cell is not run)" if ordering is None
               else "holds" if ordering else "does not hold")
    lines = [f"## Reading `{reading.name}`", "",
             f"Switches: {reading_text(reading.as_dict())} (changed: {reading_text(reading.changes())}). "
             f"Distance to the paper {_num(dist)}; the paper's ordering {verdict}.", "",
             "| planner | source | " + " | ".join(f"{_pct(c)} %" for c in levels) + " |",
             "|---|---|" + "---:|" * len(levels)]
    for p in planners:
        paper = [paper_cell(p, "none", c) for c in levels]
        lines.append(f"| {PAPER_NAMES[p]} | paper | "
                     + " | ".join("—" if k is None else f"{k}/{PAPER_TRIALS}" for k in paper) + " |")
        ours = [cells.get((p, c)) for c in levels]
        lines.append(f"| {p} | ours | " + " | ".join(
            "—" if s is None else f"{s.successes}/{s.trials} [{s.interval[0]:.2f}, {s.interval[1]:.2f}]"
            for s in ours) + " |")
    lines += ["", "Ours: successes / trials [95 % Wilson interval]."]
    rejected = {p: sum(1 for row in rows if row["planner"] == p and row["validated"] is False)
                for p in planners}
    lines += ["", "Plans the validator rejected (counted as failures): "
              + ", ".join(f"{p} {k}" for p, k in rejected.items()) + "."]
    if reading.footprint == "waypoints":
        k = rejected.get("mincol", 0)
        lines.append("")
        lines.append(
            "Under `footprint=waypoints` the minimal collision planner clears the body only at its "
            "path's own waypoints, while the validator checks the robot's continuous motion. "
            + (f"Each of the {k} rejected mincol plans is a finding: a path this reading calls clear "
               "that the robot cannot drive without touching an object." if k else
               "No mincol plan was rejected here: at these trials the waypoints left no object "
               "between them."))
    return lines


#: Okabe–Ito colours (colour-blind safe) but black, which is the paper's.
_COLOURS = ("#E69F00", "#56B4E9", "#009E73", "#0072B2", "#D55E00", "#CC79A7", "#F0E442")
_MARKERS = ("o", "s", "^", "v", "P", "X", "h", "<", ">", "*", "p", "d")
_STYLES: tuple[Any, ...] = ("-", "--", "-.", (0, (5, 1, 1, 1)))


def plot_readings(
    results: Mapping[str, Sequence[Mapping[str, Any]]], readings: Sequence[Reading],
    out_dir: str | os.PathLike[str],
) -> Figure:
    """Write ``out_dir/readings.png``: a panel per planner, success rate against clutter.

    One line per reading, each with its own colour (Okabe–Ito), marker and line style, so
    no two are told apart by colour alone; lines are nudged apart sideways so that equal
    ones stay visible. The paper's Table I is black open diamonds on a dotted line.
    Returns the figure (Agg canvas, no pyplot).

    Parameters
    ----------
    results
        Reading name → its rows.
    readings
        The readings, in the legend's order.
    out_dir
        The folder (created if missing).

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    ExperimentError
        For no readings, a reading without rows, rows
        :func:`~namo_edu.tables.summarise` refuses, or a folder that cannot be written.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    _check_results(results, readings, "plot_readings")
    out = Path(out_dir)
    _prepare_folder(out)
    names = [r.name for r in readings]
    planners = _planners(results, names)
    fig = Figure(figsize=(3.6 * len(planners) + 2.6, 3.8), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(1, len(planners), sharey=True, squeeze=False)[0]
    n = len(readings)
    for ax, planner in zip(axes, planners, strict=True):
        paper = [k / PAPER_TRIALS for k in PAPER_TABLE_I[planner]]  # under ours, larger
        ax.plot([round(c * 100, 6) for c in PAPER_CLUTTER], paper, color="black", marker="D",
                markerfacecolor="none", markersize=9, markeredgewidth=1.5, linestyle=":", zorder=1,
                label="paper", gid="paper")
        for i, r in enumerate(readings):
            cells = sorted((s for s in summarise(results[r.name]) if s.planner == planner
                            and s.ablation == "none"), key=lambda s: s.clutter)
            dx = (i - (n - 1) / 2) * 0.25
            ax.plot([round(s.clutter * 100, 6) + dx for s in cells], [s.rate for s in cells],
                    color=_COLOURS[i % len(_COLOURS)], marker=_MARKERS[i % len(_MARKERS)],
                    linestyle=_STYLES[i % len(_STYLES)], markersize=5, zorder=3, label=r.name,
                    gid=f"reading:{r.name}")
        ax.set_title(PAPER_NAMES[planner], fontsize=10)
        ax.set_xlabel("clutter (%)")
        ax.set_ylim(-0.05, 1.05)
        ax.grid(True, alpha=0.3)
    axes[0].set_ylabel("success rate")
    fig.suptitle("Table I under each reading (design §1.1); the paper's in black", fontsize=10)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, fontsize=8, loc="outside right upper")
    with atomic_path(out / READINGS_PNG) as tmp:
        fig.savefig(tmp, format="png", dpi=150)
    return fig
