"""Table I beside the paper's: statistics, the Markdown and CSV tables, the plot.

:func:`summarise` counts successes per planner (with its ablation) and clutter level;
:func:`write_table_md`, :func:`write_table_csv` and :func:`plot_success` (all three:
:func:`write_report`) make the table beside the paper's Table I (:data:`PAPER_TABLE_I`,
Sec. V), with 95 % Wilson score intervals (:func:`wilson_interval`). The rows come from
:mod:`namo_edu.runner`; the rows of one table are all of one layout.

Examples
--------
>>> [round(b, 4) for b in wilson_interval(5, 10)]
[0.2366, 0.7634]
"""

from __future__ import annotations

import csv
import math
import os
import statistics
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .files import atomic_path
from .geometry import overlapping
from .planners import PLANNERS, PlanResult, plan_footprint
from .push_search import SearchSettings
from .readings import Reading, reading_text
from .runner import _prepare_folder
from .scenarios import PAPER_CLUTTER
from .trials import ABLATIONS, PAPER_TRIALS, ExperimentError, Key, _check_row, _label, row_key

if TYPE_CHECKING:
    from matplotlib.figure import Figure


#: The paper's names of our planners.
PAPER_NAMES = {"rrt": "RRT-Connect", "straight": "straight-line", "mincol": "minimal collision"}


#: The paper's Table I, successes out of :data:`PAPER_TRIALS` at
#: :data:`~namo_edu.scenarios.PAPER_CLUTTER`.
PAPER_TABLE_I: dict[str, tuple[int, ...]] = {
    "rrt": (10, 0, 0, 0, 0),
    "straight": (10, 4, 0, 0, 0),
    "mincol": (10, 10, 7, 5, 0),
}


TABLE_MD = "table.md"


TABLE_CSV = "table.csv"


SUCCESS_PNG = "success.png"


#: The columns of ``table.csv``, one row per cell of :func:`summarise`.
CSV_HEADER = (
    "label", "planner", "ablation", "layout", "clutter_pct", "successes", "trials", "success_rate",
    "ci_low", "ci_high", "median_time_s", "median_pushes", "paper_successes", "paper_trials",
)


# ---------------------------------------------------------------------------- statistics


def wilson_interval(k: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """The Wilson score interval of a success rate ``k/n`` (95 % for ``z = 1.96``).

    Parameters
    ----------
    k
        Successes, in [0, n].
    n
        Trials, ≥ 1.
    z
        The normal quantile of the confidence level.

    Returns
    -------
    tuple of (float, float)
        The interval's bounds, in [0, 1]; exactly 0 for ``k = 0`` and 1 for ``k = n``.

    Raises
    ------
    ExperimentError
        For ``n`` < 1, ``k`` outside [0, n], or ``z`` that is not positive.

    Examples
    --------
    >>> [round(b, 4) for b in wilson_interval(0, 10)]
    [0.0, 0.2775]
    """
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise ExperimentError("wilson_interval", "n", f"must be an integer ≥ 1, got {n!r}")
    if isinstance(k, bool) or not isinstance(k, int) or not 0 <= k <= n:
        raise ExperimentError("wilson_interval", "k", f"must be an integer in [0, {n}], got {k!r}")
    if not (z > 0 and math.isfinite(z)):
        raise ExperimentError("wilson_interval", "z", f"must be positive, got {z!r}")
    p = k / n
    denom = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    return (0.0 if k == 0 else max(0.0, centre - half), 1.0 if k == n else min(1.0, centre + half))


@dataclass(frozen=True, slots=True)
class Summary:
    """One cell of the table: a planner (with its ablation) at one clutter level.

    ``median_time_s`` is over every trial; ``median_pushes`` over the successes (None
    when there are none).

    Parameters
    ----------
    planner
        The planner.
    ablation
        Its ablation (``"none"``: none).
    layout
        The room layout.
    clutter
        The clutter level (a fraction).
    successes
        Trials that found a valid plan.
    trials
        Trials run.
    median_time_s
        Median planning time (s) over every trial.
    median_pushes
        Median pushes of the successful plans, or None.
    """

    planner: str
    ablation: str
    layout: str
    clutter: float
    successes: int
    trials: int
    median_time_s: float
    median_pushes: float | None

    @property
    def label(self) -> str:
        """The table's name for the planner, ``mincol`` or ``mincol (no-level2)``."""
        return _label(self.planner, self.ablation)

    @property
    def rate(self) -> float:
        """The success rate, ``successes / trials``."""
        return self.successes / self.trials

    @property
    def interval(self) -> tuple[float, float]:
        """The 95 % Wilson score interval of the success rate."""
        return wilson_interval(self.successes, self.trials)


def _order(planner: str, ablation: str) -> tuple[int, int]:
    return (PLANNERS.index(planner) if planner in PLANNERS else len(PLANNERS),
            list(ABLATIONS).index(ablation) if ablation in ABLATIONS else len(ABLATIONS))


def summarise(rows: Iterable[Mapping[str, Any]]) -> list[Summary]:
    """Successes / trials, median time and median pushes per (planner + ablation, clutter).

    Ordered by planner (:data:`~namo_edu.planners.PLANNERS`), ablation
    (:data:`ABLATIONS`), then clutter. Rows must all be of one layout.

    Parameters
    ----------
    rows
        Result rows (:data:`ROW_KEYS`).

    Returns
    -------
    list of Summary
        One per (planner, ablation, clutter level).

    Raises
    ------
    ExperimentError
        For a row that is not a result row, a trial listed twice, or rows of two layouts.

    Examples
    --------
    >>> from namo_edu.trials import ROW_KEYS
    >>> rows = [{**dict.fromkeys(ROW_KEYS), "planner": "rrt", "ablation": "none", "layout": "grid",
    ...          "clutter": 0.18, "trial": i, "seed": i, "success": i < 3, "time_s": 1.0, "pushes": 0}
    ...         for i in range(4)]
    >>> [(s.label, s.successes, s.trials, s.rate) for s in summarise(rows)]
    [('rrt', 3, 4, 0.75)]
    """
    groups: dict[tuple[str, str, float], list[Mapping[str, Any]]] = {}
    seen: set[Key] = set()
    layouts: set[str] = set()
    for i, row in enumerate(rows):
        _check_row(dict(row), "rows", f"[{i}]")
        k = row_key(row)
        if k in seen:
            raise ExperimentError("rows", f"[{i}]", "this trial is listed twice")
        seen.add(k)
        layouts.add(row["layout"])
        groups.setdefault((row["planner"], row["ablation"], k[3]), []).append(row)
    if len(layouts) > 1:
        raise ExperimentError("rows", "layout", f"mixes layouts {', '.join(sorted(layouts))}: "
                              "make one table per layout")
    out = []
    for (planner, ablation, clutter), rs in sorted(groups.items(),
                                                   key=lambda g: (*_order(g[0][0], g[0][1]), g[0][2])):
        wins = [r for r in rs if r["success"]]
        out.append(Summary(
            planner, ablation, rs[0]["layout"], clutter, len(wins), len(rs),
            float(statistics.median(float(r["time_s"]) for r in rs)),
            float(statistics.median(int(r["pushes"]) for r in wins)) if wins else None,
        ))
    return out


def _pct(c: float) -> str:
    return f"{round(c * 100, 6):g}"


def paper_cell(planner: str, ablation: str, clutter: float) -> int | None:
    """The paper's successes (out of :data:`PAPER_TRIALS`) in one cell of Table I.

    Parameters
    ----------
    planner
        A planner of :data:`PAPER_TABLE_I`.
    ablation
        ``"none"``: the paper ran no ablation.
    clutter
        The clutter level, a fraction.

    Returns
    -------
    int or None
        The successes, or None where the paper has no such cell.

    Examples
    --------
    >>> paper_cell("mincol", "none", 0.43), paper_cell("mincol", "no-shrink", 0.43)
    (7, None)
    """
    if ablation != "none" or planner not in PAPER_TABLE_I:
        return None
    for c, k in zip(PAPER_CLUTTER, PAPER_TABLE_I[planner], strict=True):
        if abs(c - clutter) < 1e-9:
            return k
    return None


# ---------------------------------------------------------------------------- the table


def _settings_line(settings: SearchSettings | None) -> str:
    if settings is None:
        return "not recorded"
    s = settings
    k = ("the number of objects initially on the footprint" if s.pushes_per_object is None
         else str(s.pushes_per_object))
    cap = "no push distance cap" if s.push_distance is None else f"push distance ≤ {s.push_distance:g} cm"
    return (f"L_max = {s.max_level}, {s.samples} footprint samples per IDBFS depth, {s.directions} push "
            f"directions, pushes per object k = {k}, {cap}, time limit "
            f"{s.time_limit:g} s and ≤ {s.max_pushes} simulated pushes per plan, RRT-Connect: "
            f"{s.rrt_iterations} iterations per attempt, step {s.rrt_step:g} cm, edge resolution "
            f"{s.rrt_resolution:g} cm, {s.shortcut} shortcut tries, shrinking {'on' if s.shrink else 'off'}")


def _rows_reading(rows: Sequence[Mapping[str, Any]]) -> str:
    """The switches the rows were planned under; a switch the rows disagree on is listed per value."""
    values: dict[str, list[Any]] = {}
    for r in rows:
        for k, v in (r["reading"] if isinstance(r["reading"], Mapping) else {}).items():
            if v not in values.setdefault(k, []):
                values[k].append(v)
    if not values:
        return "not recorded"
    order = [f for f in Reading.__dataclass_fields__ if f in values] + sorted(set(values) - set(
        Reading.__dataclass_fields__))
    return "; ".join(" or ".join(f"`{reading_text({k: v})}`" for v in values[k]) for k in order)


def _n_text(summary: Sequence[Summary]) -> str:
    ns = sorted({s.trials for s in summary})
    return str(ns[0]) if len(ns) == 1 else f"{ns[0]}–{ns[-1]}"


def _trials_line(summary: Sequence[Summary]) -> str:
    n = _n_text(summary)
    return n if "–" not in n else f"{n} (not the same everywhere)"


def _summary_and_folder(rows: Sequence[Mapping[str, Any]], out_dir: str | os.PathLike[str],
                        caller: str, empty: str) -> tuple[list[Summary], Path]:
    """The rows' :func:`summarise` (``empty`` raised for none) and the output folder, made ready."""
    summary = summarise(rows)
    if not summary:
        raise ExperimentError(caller, "rows", empty)
    out = Path(out_dir)
    _prepare_folder(out)
    return summary, out


def write_table_md(
    rows: Sequence[Mapping[str, Any]], out_dir: str | os.PathLike[str],
    settings: SearchSettings | None = None,
) -> Path:
    """Write ``out_dir/table.md``: our successes beside the paper's Table I.

    States the layout, the trials per clutter level, the seeds and the search settings;
    a second table gives the success rate's 95 % Wilson interval, the median planning time
    and the median pushes of the successful plans. Cells of clutter levels not run are "—".

    Parameters
    ----------
    rows
        Result rows, all of one layout.
    out_dir
        The folder (created if missing).
    settings
        The settings the rows were planned with, stated in the table ("not recorded" if
        None).

    Returns
    -------
    pathlib.Path
        The file written.

    Raises
    ------
    ExperimentError
        For no rows, rows :func:`summarise` refuses, or a folder that cannot be written.
    """
    summary, out = _summary_and_folder(rows, out_dir, "write_table_md", "no rows to tabulate")
    layout = summary[0].layout
    levels = sorted({s.clutter for s in summary} | set(PAPER_CLUTTER))
    cells = {(s.label, s.clutter): s for s in summary}
    labels: list[tuple[str, str]] = []
    for s in summary:
        if (s.planner, s.ablation) not in labels:
            labels.append((s.planner, s.ablation))
    seeds = sorted({int(r["seed"]) for r in rows})
    rejected = sum(1 for r in rows if r["validated"] is False)
    lines = [
        "# Table I: successes per clutter level",
        "",
        "Our runs beside Table I of Emeli & Cosgun, *Joint Path and Push Planning Among Movable "
        "Obstacles* (Sec. V).",
        "",
        f"- Layout: `{layout}` (`scenarios.paper_room(clutter, seed, layout=\"{layout}\")`; design §1).",
        f"- Reading of the paper's open points (design §1.1): {_rows_reading(rows)} (each row records "
        "the switches that can change its planner's result).",
        f"- Trials per clutter level: {_trials_line(summary)} (paper: {PAPER_TRIALS}); seeds "
        f"{_seed_range(seeds)}. Trial *i* is the same room for every planner, and the planner's seed is *i*.",
        f"- Parameters: {_settings_line(settings)}.",
        "- Every success was re-checked by the independent validator (`namo_edu.validate`); "
        f"plans it rejected count as failures ({rejected} here).",
    ]
    lines += ["", "| planner | source | " + " | ".join(f"{_pct(c)} %" for c in levels) + " |",
              "|---|---|" + "---:|" * len(levels)]
    order = sorted(set(labels) | {(p, "none") for p in PAPER_TABLE_I}, key=lambda pa: _order(*pa))
    for planner, ablation in order:
        if ablation == "none" and planner in PAPER_TABLE_I:
            paper = [paper_cell(planner, ablation, c) for c in levels]
            lines.append(f"| {PAPER_NAMES[planner]} | paper | "
                         + " | ".join("—" if k is None else f"{k}/{PAPER_TRIALS}" for k in paper) + " |")
        if (planner, ablation) not in labels:
            continue
        label = _label(planner, ablation)
        ours = [cells.get((label, c)) for c in levels]
        lines.append(f"| {label} | ours | "
                     + " | ".join("—" if s is None else f"{s.successes}/{s.trials}" for s in ours) + " |")
    lines += ["", "## Success rate, time and pushes (ours)", "",
              "| planner | clutter | successes | rate | 95 % Wilson interval | median time (s) "
              "| median pushes (successes) |",
              "|---|---:|---:|---:|---|---:|---:|"]
    for s in summary:
        lo, hi = s.interval
        pushes = "—" if s.median_pushes is None else f"{s.median_pushes:g}"
        lines.append(f"| {s.label} | {_pct(s.clutter)} % | {s.successes}/{s.trials} | {s.rate:.2f} | "
                     f"[{lo:.2f}, {hi:.2f}] | {s.median_time_s:.2f} | {pushes} |")
    path = out / TABLE_MD
    with atomic_path(path) as tmp:
        tmp.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def _seed_range(seeds: Sequence[int]) -> str:
    if not seeds:
        return "none"
    if seeds == list(range(seeds[0], seeds[-1] + 1)):
        return f"{seeds[0]}–{seeds[-1]}" if len(seeds) > 1 else str(seeds[0])
    return ", ".join(map(str, seeds))


def write_table_csv(rows: Sequence[Mapping[str, Any]], out_dir: str | os.PathLike[str]) -> Path:
    """Write ``out_dir/table.csv``: one line per cell of :func:`summarise` (:data:`CSV_HEADER`).

    ``paper_successes`` / ``paper_trials`` are filled where the paper has the cell.

    Parameters
    ----------
    rows
        Result rows, all of one layout.
    out_dir
        The folder (created if missing).

    Returns
    -------
    pathlib.Path
        The file written.

    Raises
    ------
    ExperimentError
        For rows :func:`summarise` refuses, or a folder that cannot be written.
    """
    out = Path(out_dir)
    _prepare_folder(out)
    path = out / TABLE_CSV
    with atomic_path(path) as tmp, open(tmp, "w", encoding="utf-8", newline="") as f:
        w = csv.writer(f)
        w.writerow(CSV_HEADER)
        for s in summarise(rows):
            lo, hi = s.interval
            paper = paper_cell(s.planner, s.ablation, s.clutter)
            w.writerow([s.label, s.planner, s.ablation, s.layout, _pct(s.clutter), s.successes, s.trials,
                        f"{s.rate:.4f}", f"{lo:.4f}", f"{hi:.4f}", f"{s.median_time_s:.4f}",
                        "" if s.median_pushes is None else f"{s.median_pushes:g}",
                        "" if paper is None else paper, "" if paper is None else PAPER_TRIALS])
    return path


#: Okabe–Ito colours (colour-blind safe), a marker and a line style per planner; the
#: ablations of a planner take the next entries of :data:`_ABLATION_STYLES`.
_PLANNER_STYLES: dict[str, tuple[str, str, Any]] = {
    "rrt": ("#0072B2", "o", "-"),
    "straight": ("#E69F00", "s", "-"),
    "mincol": ("#009E73", "^", "-"),
}


_ABLATION_STYLES: list[tuple[str, str, Any]] = [
    ("#D55E00", "v", "--"), ("#CC79A7", "P", "-."), ("#56B4E9", "X", ":"),
    ("#000000", "h", (0, (5, 1, 1, 1))),
]


def plot_success(rows: Sequence[Mapping[str, Any]], out_dir: str | os.PathLike[str]) -> Figure:
    """Write ``out_dir/success.png``: success rate against clutter, ours and the paper's.

    Our planners are lines with 95 % Wilson score intervals as error bars (nudged apart
    sideways so they do not hide each other); the paper's Table I points are open diamonds
    joined by dotted lines, labelled ``"paper: <planner>"``, in the colour of our planner.
    Returns the figure (Agg canvas, no pyplot).

    Parameters
    ----------
    rows
        Result rows, all of one layout.
    out_dir
        The folder (created if missing).

    Returns
    -------
    matplotlib.figure.Figure
        The figure written to ``out_dir/success.png``.

    Raises
    ------
    ExperimentError
        For no rows, rows :func:`summarise` refuses, or a folder that cannot be written.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    summary, out = _summary_and_folder(rows, out_dir, "plot_success", "no rows to plot")
    fig = Figure(figsize=(9.0, 4.4), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    series: dict[tuple[str, str], list[Summary]] = {}
    for s in summary:
        series.setdefault((s.planner, s.ablation), []).append(s)
    n = len(series)
    extra = 0
    for i, ((planner, ablation), ss) in enumerate(series.items()):
        if ablation == "none" and planner in _PLANNER_STYLES:
            colour, marker, style = _PLANNER_STYLES[planner]
        else:
            colour, marker, style = _ABLATION_STYLES[extra % len(_ABLATION_STYLES)]
            extra += 1
        dx = (i - (n - 1) / 2) * 0.6
        xs = [round(s.clutter * 100, 6) + dx for s in ss]
        ys = [s.rate for s in ss]
        err = [[s.rate - s.interval[0] for s in ss], [s.interval[1] - s.rate for s in ss]]
        ax.errorbar(xs, ys, yerr=err, color=colour, marker=marker, linestyle=style, capsize=3,
                    label=f"{_label(planner, ablation)} (ours, n = {_n_text(ss)})")
    for planner, ks in PAPER_TABLE_I.items():
        colour = _PLANNER_STYLES[planner][0]
        ax.plot([round(c * 100, 6) for c in PAPER_CLUTTER], [k / PAPER_TRIALS for k in ks], linestyle=":",
                marker="D", markersize=7, markerfacecolor="none", markeredgewidth=1.5, color=colour,
                label=f"paper: {PAPER_NAMES[planner]}", gid=f"paper:{planner}")
    ax.set_xlabel("clutter (% of the room covered by objects)")
    ax.set_ylabel("success rate")
    ax.set_ylim(-0.05, 1.05)
    ax.set_title(f"Table I: success rate vs clutter ({summary[0].layout} layout, 95 % Wilson intervals)",
                 fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)
    with atomic_path(out / SUCCESS_PNG) as tmp:
        fig.savefig(tmp, format="png", dpi=150)
    return fig


def write_report(
    rows: Sequence[Mapping[str, Any]], out_dir: str | os.PathLike[str],
    settings: SearchSettings | None = None,
) -> dict[str, Path]:
    """Write ``table.md``, ``table.csv`` and ``success.png`` into ``out_dir``.

    Parameters
    ----------
    rows
        Result rows, all of one layout.
    out_dir
        The folder (created if missing).
    settings
        The settings the rows were planned with (see :func:`write_table_md`).

    Returns
    -------
    dict
        The paths of the files written, under the keys ``"md"``, ``"csv"`` and ``"png"``.

    Raises
    ------
    ExperimentError
        As :func:`write_table_md`.
    """
    out = Path(out_dir)
    paths = {"md": write_table_md(rows, out, settings), "csv": write_table_csv(rows, out)}
    plot_success(rows, out)
    paths["png"] = out / SUCCESS_PNG
    return paths


# ---------------------------------------------------------------------------- one room, side by side


@dataclass(frozen=True)
class PlanSummary:
    """One planner's result on a room, in the numbers the comparison shows.

    Parameters
    ----------
    planner
        ``"rrt"``, ``"straight"`` or ``"mincol"``.
    success
        Whether it found a plan.
    reason
        Its reason (why it failed, or what kind of plan it is).
    pushes
        Pushes in the plan.
    simulated
        Pushes the search simulated (its ``pushes_simulated`` statistic).
    time_s
        Planner time (s).
    footprint_area
        Area (cm²) of the region the plan cleared — its corridor, or the full-size body along
        its path; None for a failure or the baseline.
    on_footprint
        Objects on that region at the start.
    """

    planner: str
    success: bool
    reason: str
    pushes: int
    simulated: int
    time_s: float
    footprint_area: float | None
    on_footprint: tuple[str, ...]

    def cells(self) -> tuple[str, ...]:
        """The row's cells under :data:`SUMMARY_HEADER`, as text.

        Returns
        -------
        tuple of str
        """
        area = "—" if self.footprint_area is None else f"{self.footprint_area:.1f}"
        return (self.planner, "yes" if self.success else f"no: {self.reason}", str(self.pushes),
                str(self.simulated), f"{self.time_s:.1f}", area, ", ".join(self.on_footprint) or "—")


#: The columns of a :class:`PlanSummary` row.
SUMMARY_HEADER = ("planner", "plan", "pushes", "pushes simulated", "time (s)", "footprint (cm²)",
                  "objects on it at the start")


def summarize(result: PlanResult) -> PlanSummary:
    """The :class:`PlanSummary` of one planner result.

    Parameters
    ----------
    result
        A planner's result.

    Returns
    -------
    PlanSummary
    """
    fp = plan_footprint(result)
    on = overlapping(result.scenario, result.scenario.initial_state(), fp) if fp is not None else ()
    return PlanSummary(result.planner, result.success, result.reason, len(result.pushes),
                       int(result.stats.get("pushes_simulated", 0)), float(result.stats.get("time_s", 0.0)),
                       None if fp is None else float(fp.area), tuple(on))


def plans_markdown(results: Mapping[str, Sequence[PlanResult]]) -> str:
    """A Markdown table of plans: reading, planner, success, pushes, footprint and its objects.

    The footprint is the region the plan cleared (its corridor, or the full-size body along
    its path); "on it at the start" counts the objects it overlapped before any push.

    Parameters
    ----------
    results
        Reading name → results, as :func:`plan_room_under` returns.

    Returns
    -------
    str
    """
    lines = ["| reading | " + " | ".join(SUMMARY_HEADER) + " |", "|---|---|---|---:|---:|---:|---:|---|"]
    for name, rs in results.items():
        lines += [f"| {name} | " + " | ".join(summarize(r).cells()) + " |" for r in rs]
    return "\n".join(lines)
