"""Reproducing the paper's Table I: trials, a resumable runner, the table and its plot.

The paper (Sec. V, Table I) runs each planner 10 times at each of five clutter levels
(18, 37, 43, 49, 56 %) and counts the successes. Here:

* :func:`trials` lists the runs in a fixed order. A trial's seed is its index, so a
  (clutter, trial) pair is one room, ``scenarios.paper_room(clutter, seed, layout=…)``,
  the same for every planner, and the planner is seeded with the same number.
* :func:`run_trial` builds that room, plans, re-checks every success with the independent
  validator (:mod:`namo_edu.validate`) and returns one plain, JSON-able row
  (:data:`ROW_KEYS`). A success that the validator rejects is a failure.
* :func:`run_table` runs many trials on any :class:`concurrent.futures.Executor` (a
  process pool, a Dask cluster's ``client.get_executor()``) and appends each row to
  ``results.jsonl`` as it arrives, flushed and fsynced: an interrupted run leaves a valid
  file, and running the same command again runs only the missing trials.
* :func:`summarise`, :func:`write_table_md`, :func:`write_table_csv` and
  :func:`plot_success` make the table beside the paper's, with 95 % Wilson score intervals
  (:func:`wilson_interval`).

"Break it" ablations (:data:`ABLATIONS`) rerun a planner with one part switched off:
``no-level2`` (L_max = 1: Level 1 pushes only), ``no-shrink`` (``mincol`` without the
shrinking loop: full-size RRT-Connect only) and ``no-idbfs`` (only the deepest IDBFS
depth is tried).

Units are cm and s. Rows are plain data; the layout used is part of every row and of the
table.

Examples
--------
>>> [t.label for t in trials(["rrt", "mincol"], [18], 1, ablations=("none", "no-shrink"))]
['rrt', 'mincol', 'mincol (no-shrink)']
>>> [round(b, 4) for b in wilson_interval(5, 10)]
[0.2366, 0.7634]
"""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import csv
import dataclasses
import json
import math
import os
import statistics
import sys
from collections.abc import Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import IO, TYPE_CHECKING, Any, NamedTuple

from .files import atomic_path, write_json_atomic
from .model import NamoError, Pose, Scenario, WorldState
from .planners import PLANNERS, PlanResult, plan, plan_to_dict
from .polygon import polygon_centroid
from .push_search import SearchSettings
from .readings import DEFAULT, Reading, reading_text
from .scenarios import PAPER_CLUTTER
from .validate import check_plan_document, validate_plan

if TYPE_CHECKING:
    from matplotlib.figure import Figure


class ExperimentError(NamoError):
    """Bad experiment input, naming the field.

    An unknown planner, clutter level, ablation or layout, a trial count below one, an
    output folder that cannot be written, a results file that is not ours. Takes the
    arguments of :class:`~namo_edu.model.NamoError`.
    """


#: The ablations, each with the planners it applies to.
ABLATIONS: dict[str, tuple[str, ...]] = {
    "none": ("rrt", "straight", "mincol"),
    "no-level2": ("straight", "mincol"),
    "no-shrink": ("mincol",),
    "no-idbfs": ("straight", "mincol"),
}

LAYOUTS = ("grid", "scatter", "jittered")

#: The reading switches (design §1.1) that can change each planner's result. A planner's
#: rows are shared by the readings that agree on these: the baseline's rows, say, do not
#: depend on the contact rule, so a sweep runs them once for all contact rules.
RELEVANT: dict[str, tuple[str, ...]] = {
    "rrt": ("layout", "jitter", "endpoints", "start_goal"),
    "straight": ("layout", "jitter", "contact", "corridor", "push_cap"),
    "mincol": ("layout", "jitter", "endpoints", "start_goal", "contact", "push_cap", "footprint"),
}

#: The paper's names of our planners.
PAPER_NAMES = {"rrt": "RRT-Connect", "straight": "straight-line", "mincol": "minimal collision"}

#: The paper's Table I, successes out of :data:`PAPER_TRIALS` at
#: :data:`~namo_edu.scenarios.PAPER_CLUTTER`.
PAPER_TABLE_I: dict[str, tuple[int, ...]] = {
    "rrt": (10, 0, 0, 0, 0),
    "straight": (10, 4, 0, 0, 0),
    "mincol": (10, 10, 7, 5, 0),
}
#: Trials per planner and clutter level in the paper (Sec. V).
PAPER_TRIALS = 10

#: The keys of a result row, in this order. ``clutter`` is a fraction (0.37); ``seed``
#: seeds both the room and the planner; ``validated`` is true when the validator accepted
#: the plan, false when it rejected a plan the planner called a success, and null when the
#: planner found none; ``pushes`` counts the plan's pushes; ``displacement`` is the sum over
#: objects of the distance (cm) between their initial and final centroids; ``path_length``
#: the xy length (cm) of the robot path (for ``straight``, its two ends: the corridor);
#: ``reading`` the switches of design §1.1 that can change the planner's result
#: (:data:`RELEVANT`), and their values.
ROW_KEYS = (
    "planner", "ablation", "clutter", "trial", "layout", "seed", "reading", "scenario",
    "success", "validated", "reason",
    "time_s", "pushes", "pushes_simulated", "nodes", "shrink_steps", "displacement", "path_length",
)

RESULTS_FILE = "results.jsonl"
RUN_FILE = "run.json"
RUN_FORMAT = "namo-edu/table-run@1"
TABLE_MD = "table.md"
TABLE_CSV = "table.csv"
SUCCESS_PNG = "success.png"

#: The columns of ``table.csv``, one row per cell of :func:`summarise`.
CSV_HEADER = (
    "label", "planner", "ablation", "layout", "clutter_pct", "successes", "trials", "success_rate",
    "ci_low", "ci_high", "median_time_s", "median_pushes", "paper_successes", "paper_trials",
)

Key = tuple[str, str, str, float, int, int, str]


# ---------------------------------------------------------------------------- trials


def clutter_fraction(value: Any, source: str = "trials", fld: str = "clutter") -> float:
    """A clutter level as a fraction in (0, 0.6]; values above 1 are read as percent.

    Parameters
    ----------
    value
        A fraction (0.37) or a percentage (37).
    source, fld
        Who asked and the field, for the error message.

    Returns
    -------
    float
        The fraction, rounded to 6 decimals.

    Raises
    ------
    ExperimentError
        If ``value`` is not a finite number, or not in (0, 0.6] once read as a fraction.

    Examples
    --------
    >>> clutter_fraction(37), clutter_fraction(0.37)
    (0.37, 0.37)
    """
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise ExperimentError(source, fld, f"must be a number such as 0.37 or 37, got {value!r}")
    c = float(value) / 100.0 if value > 1 else float(value)
    if not 0.0 < c <= 0.6:
        raise ExperimentError(source, fld, f"must be in (0, 0.6] (or (0, 60] %), got {value!r}")
    return round(c, 6)


@dataclass(frozen=True, slots=True)
class Trial:
    """One run of Table I: ``planner`` (with ``ablation``) in the paper room at ``clutter``.

    ``trial`` is the index among the trials of one clutter level; ``seed`` seeds the room
    (``paper_room(clutter, seed, layout=layout)``) and the planner. ``clutter`` may be
    given as a fraction (0.37) or in percent (37); it is stored as a fraction.

    Parameters
    ----------
    planner
        ``"rrt"``, ``"straight"`` or ``"mincol"``.
    clutter
        The clutter level, a fraction or a percentage.
    trial
        The trial's index at that clutter level, ≥ 0.
    layout
        ``"grid"`` or ``"scatter"`` (design §1).
    seed
        Seeds the room and the planner.
    ablation
        A name from :data:`ABLATIONS` that applies to ``planner`` (``"none"``: none).
    reading
        The reading of the paper's open points (design §1.1); its layout must be
        ``layout``. None: :data:`~namo_edu.readings.DEFAULT` with this layout.

    Raises
    ------
    ExperimentError
        For an unknown planner, layout or ablation, an ablation that does not apply to
        the planner, a bad clutter level, a trial index or seed that is not an integer, or a
        reading of another layout.

    Examples
    --------
    >>> t = Trial("mincol", 37, 2, "grid", 2, "no-shrink")
    >>> t.clutter, t.label
    (0.37, 'mincol (no-shrink)')
    """

    planner: str
    clutter: float
    trial: int
    layout: str
    seed: int
    ablation: str
    reading: Reading | None = None

    def __post_init__(self) -> None:
        if self.planner not in PLANNERS:
            raise ExperimentError("trial", "planner",
                                  f"unknown planner {self.planner!r} (known: {', '.join(PLANNERS)})")
        object.__setattr__(self, "clutter", clutter_fraction(self.clutter, "trial"))
        for name in ("trial", "seed"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or (name == "trial" and v < 0):
                raise ExperimentError("trial", name, f"must be an integer{' ≥ 0' * (name == 'trial')}, "
                                      f"got {v!r}")
        if self.layout not in LAYOUTS:
            raise ExperimentError("trial", "layout",
                                  f"unknown layout {self.layout!r} (known: {', '.join(LAYOUTS)})")
        if self.reading is None:
            object.__setattr__(self, "reading", dataclasses.replace(DEFAULT, layout=self.layout))
        elif not isinstance(self.reading, Reading) or self.reading.layout != self.layout:
            raise ExperimentError("trial", "reading", f"must be a Reading of layout {self.layout!r}, "
                                  f"got {self.reading!r}")
        _check_ablation(self.ablation, "trial")
        if self.planner not in ABLATIONS[self.ablation]:
            raise ExperimentError("trial", "ablation", f"{self.ablation} does not apply to {self.planner} "
                                  f"(only to {', '.join(ABLATIONS[self.ablation])})")

    @property
    def switches(self) -> dict[str, Any]:
        """The reading's switches that can change this planner's result (:data:`RELEVANT`)."""
        assert self.reading is not None
        return planner_reading(self.reading, self.planner)

    @property
    def key(self) -> Key:
        """What identifies the trial's row in ``results.jsonl``."""
        return (self.planner, self.ablation, self.layout, self.clutter, self.trial, self.seed,
                json.dumps(self.switches, sort_keys=True))

    @property
    def label(self) -> str:
        """The table's name for the planner, ``mincol`` or ``mincol (no-level2)``."""
        return _label(self.planner, self.ablation)


def planner_reading(reading: Reading, planner: str) -> dict[str, Any]:
    """The switches of ``reading`` that can change ``planner``'s result, and their values.

    Parameters
    ----------
    reading
        A reading.
    planner
        A planner of :data:`RELEVANT`.

    Returns
    -------
    dict

    Examples
    --------
    >>> planner_reading(Reading(contact="stop"), "rrt")
    {'endpoints': 'fixed', 'layout': 'grid', 'start_goal': 'free'}
    """
    return {k: v for k, v in reading.as_dict().items() if k in RELEVANT[planner]}


def _label(planner: str, ablation: str) -> str:
    return planner if ablation == "none" else f"{planner} ({ablation})"


def _check_ablation(ablation: Any, source: str) -> None:
    if ablation not in ABLATIONS:
        raise ExperimentError(source, "ablation" if source == "trial" else "ablations",
                              f"unknown ablation {ablation!r} (known: {', '.join(ABLATIONS)})")


def trial_seed(clutter: float, trial: int) -> int:
    """The seed of trial ``trial`` at ``clutter``: the trial index.

    Every clutter level's room is different (the square size changes), so the index alone
    is enough; it keeps the seed easy to pass to ``namo-edu scenario --seed``.

    Parameters
    ----------
    clutter
        The clutter level (unused: see above).
    trial
        The trial's index.

    Returns
    -------
    int
        The seed.

    Examples
    --------
    >>> trial_seed(0.37, 4)
    4
    """
    return trial


def _names(value: Any, known: Sequence[str], source: str, fld: str) -> list[str]:
    if isinstance(value, str) or not isinstance(value, Iterable):
        raise ExperimentError(source, fld, f"must be a list of names, got {value!r}")
    out: list[str] = []
    for v in value:
        if v not in known:
            raise ExperimentError(source, fld, f"unknown {fld[:-1]} {v!r} (known: {', '.join(known)})")
        if v in out:
            raise ExperimentError(source, fld, f"{v!r} is listed twice")
        out.append(v)
    if not out:
        raise ExperimentError(source, fld, "must name at least one")
    return out


def trials(
    planners: Sequence[str], clutter_levels: Sequence[float], n_trials: int, layout: str | None = None,
    ablations: Sequence[str] = ("none",), reading: Reading | None = None,
) -> list[Trial]:
    """The trials of a table, in a fixed order: clutter, trial, planner, ablation.

    Parameters
    ----------
    planners
        Names from :data:`~namo_edu.planners.PLANNERS`.
    clutter_levels
        Fractions (0.37) or percentages (37), each in (0, 60] %.
    n_trials
        Trials per clutter level (the paper: 10); trial ``i`` has seed :func:`trial_seed`.
    layout
        A layout of :data:`LAYOUTS` (design §1.1); None: the reading's.
    ablations
        Names from :data:`ABLATIONS`; each is run for the listed planners it applies to.
    reading
        The reading of the paper's open points; None: :data:`~namo_edu.readings.DEFAULT`.
        ``layout``, when given, replaces its layout.

    Returns
    -------
    list of Trial
        Ordered by clutter level, trial, planner, ablation.

    Raises
    ------
    ExperimentError
        Naming the field: ``planners``, ``clutter``, ``n_trials``, ``layout``, ``ablations``.
    """
    src = "trials"
    names = _names(planners, PLANNERS, src, "planners")
    if isinstance(clutter_levels, str) or not isinstance(clutter_levels, Iterable):
        raise ExperimentError(src, "clutter", f"must be a list of levels, got {clutter_levels!r}")
    levels: list[float] = []
    for c in clutter_levels:
        f = clutter_fraction(c, src)
        if f in levels:
            raise ExperimentError(src, "clutter", f"{c!r} is listed twice")
        levels.append(f)
    if not levels:
        raise ExperimentError(src, "clutter", "must list at least one level")
    if isinstance(n_trials, bool) or not isinstance(n_trials, int) or n_trials < 1:
        raise ExperimentError(src, "n_trials", f"must be an integer ≥ 1, got {n_trials!r}")
    reading = reading or DEFAULT
    layout = reading.layout if layout is None else layout
    if layout not in LAYOUTS:
        raise ExperimentError(src, "layout", f"unknown layout {layout!r} (known: {', '.join(LAYOUTS)})")
    if layout != reading.layout:
        reading = dataclasses.replace(reading, layout=layout)
    abl = _names(ablations, tuple(ABLATIONS), src, "ablations")
    for a in abl:
        if not set(ABLATIONS[a]) & set(names):
            raise ExperimentError(src, "ablations", f"{a} applies to none of {', '.join(names)} "
                                  f"(only to {', '.join(ABLATIONS[a])})")
    return [
        Trial(p, c, i, layout, trial_seed(c, i), a, reading)
        for c in levels for i in range(n_trials) for p in names for a in abl if p in ABLATIONS[a]
    ]


def ablation_settings(ablation: str, settings: SearchSettings) -> SearchSettings:
    """The settings an ablation runs with.

    ``no-level2``: ``max_level = min(1, max_level)``; ``no-shrink``: ``shrink = False``;
    ``no-idbfs``: ``idbfs = False`` (only depth L_max is searched).

    Parameters
    ----------
    ablation
        A name from :data:`ABLATIONS`.
    settings
        The base settings.

    Returns
    -------
    SearchSettings
        A changed copy (``settings`` itself for ``"none"``).

    Raises
    ------
    ExperimentError
        For an unknown ablation.

    Examples
    --------
    >>> ablation_settings("no-level2", SearchSettings()).max_level
    1
    """
    _check_ablation(ablation, "ablation_settings")
    if ablation == "no-level2":
        return dataclasses.replace(settings, max_level=min(1, settings.max_level))
    if ablation == "no-shrink":
        return dataclasses.replace(settings, shrink=False)
    if ablation == "no-idbfs":
        return dataclasses.replace(settings, idbfs=False)
    return settings


# ---------------------------------------------------------------------------- one trial


def path_length(path: Sequence[Pose]) -> float:
    """Sum of the xy distances (cm) between consecutive poses.

    Parameters
    ----------
    path
        The poses.

    Returns
    -------
    float
        The length (cm); 0 for fewer than two poses.

    Examples
    --------
    >>> path_length([Pose(0, 0), Pose(3, 4), Pose(3, 0)])
    9.0
    """
    return float(sum(math.hypot(b.x - a.x, b.y - a.y) for a, b in zip(path, path[1:], strict=False)))


def total_displacement(scenario: Scenario, final: WorldState) -> float:
    """Sum over objects of the distance (cm) between their initial and final centroids.

    Parameters
    ----------
    scenario
        The scenario (the initial poses).
    final
        The state after the plan.

    Returns
    -------
    float
        The total displacement (cm).

    Examples
    --------
    >>> from namo_edu import scenarios
    >>> scene = scenarios.fig3_scene()
    >>> total_displacement(scene, scene.initial_state())
    0.0
    """
    total = 0.0
    for o, poly in zip(scenario.obstacles, scenario.polygons(final), strict=True):
        (x0, y0), (x1, y1) = o.centroid, polygon_centroid(poly)
        total += math.hypot(x1 - x0, y1 - y0)
    return total


def run_trial(
    trial: Trial, settings: SearchSettings | None = None, rrt_time_limit: float | None = None,
) -> dict[str, Any]:
    """Run one trial and return its row (:data:`ROW_KEYS`), plain JSON-able data.

    Builds the room, plans with the ablation's settings (:func:`ablation_settings`) and
    re-checks a success with the independent validator; a success it rejects is returned
    as ``success: false, validated: false`` with the validator's problems in ``reason``.
    A top-level function, so that worker processes and Dask workers can run it.

    Parameters
    ----------
    trial
        The trial.
    settings
        The base search settings; the paper's if None. The trial's reading sets its
        switches.
    rrt_time_limit
        The baseline's time limit (s) instead of ``settings.time_limit``, if given: a
        failing baseline trial costs its whole limit, so sweeps may lower it.

    Returns
    -------
    dict
        The row: the keys of :data:`ROW_KEYS`, in that order.
    """
    reading = trial.reading
    assert reading is not None
    base = settings or SearchSettings()
    if trial.planner == "rrt" and rrt_time_limit is not None:
        base = dataclasses.replace(base, time_limit=rrt_time_limit)
    run_settings = reading.search(ablation_settings(trial.ablation, base))
    scene = reading.room(trial.clutter, trial.seed)
    result = plan(scene, trial.planner, trial.seed, run_settings, physics=reading.physics())
    success, reason = result.success, result.reason
    validated: bool | None = None
    if result.success:
        try:
            doc = check_plan_document(plan_to_dict(result), scene, f"{trial.label} plan")
            problems = validate_plan(scene, doc).problems
        except NamoError as exc:
            problems = (str(exc),)
        validated = not problems
        if problems:
            success, reason = False, "the validator rejected the plan: " + "; ".join(problems)
    stats = result.stats
    row: dict[str, Any] = {
        "planner": trial.planner,
        "ablation": trial.ablation,
        "clutter": trial.clutter,
        "trial": trial.trial,
        "layout": trial.layout,
        "seed": trial.seed,
        "reading": trial.switches,
        "scenario": scene.name,
        "success": success,
        "validated": validated,
        "reason": reason,
        "time_s": float(stats.get("time_s", 0.0)),
        "pushes": len(result.pushes),
        "pushes_simulated": int(stats.get("pushes_simulated", 0)),
        "nodes": int(stats.get("nodes", 0)),
        "shrink_steps": int(stats.get("shrink_steps", 0)),
        "displacement": total_displacement(scene, result.final_state),
        "path_length": path_length(result.robot_path),
    }
    return row


def row_key(row: Mapping[str, Any]) -> Key:
    """The :attr:`Trial.key` of a row.

    Parameters
    ----------
    row
        A result row.

    Returns
    -------
    tuple
        ``(planner, ablation, layout, clutter, trial, seed, switches)``, clutter rounded as
        in :func:`clutter_fraction`, the switches as sorted JSON.
    """
    return (row["planner"], row["ablation"], row["layout"], round(float(row["clutter"]), 6),
            int(row["trial"]), int(row["seed"]), json.dumps(row["reading"], sort_keys=True))


# ---------------------------------------------------------------------------- results file


def _check_row(row: Any, source: str, fld: str) -> dict[str, Any]:
    if not isinstance(row, dict):
        raise ExperimentError(source, fld, "is not a result row (a JSON object)")
    keys = set(row)
    if keys != set(ROW_KEYS):
        missing = [k for k in ROW_KEYS if k not in keys]
        extra = sorted(keys - set(ROW_KEYS))
        raise ExperimentError(source, fld, f"is not a result row (missing {missing}, unknown {extra})")
    try:
        row_key(row)
    except (TypeError, ValueError) as exc:
        raise ExperimentError(source, fld, f"has a bad trial key: {exc}") from None
    return row


def _read_rows(path: Path) -> tuple[list[dict[str, Any]], int]:
    """The rows of a results file and the length in bytes of its valid part.

    The last line may be torn (a run killed while writing it): it is dropped. Any other
    line that is not a row is an error.
    """
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        return [], 0
    except OSError as exc:
        raise ExperimentError(str(path), "", f"cannot read: {exc.strerror or exc}") from None
    rows: list[dict[str, Any]] = []
    pos = valid = 0
    lines = data.split(b"\n")
    last = max((n for n, line in enumerate(lines, 1) if line.strip()), default=0)
    for n, line in enumerate(lines, 1):
        end = pos + len(line) + 1
        if line.strip():
            complete = n < len(lines)  # the piece after the last newline is not a line
            try:
                row = json.loads(line.decode("utf-8")) if complete else None
            except (UnicodeDecodeError, json.JSONDecodeError):
                row = None
            if row is None:
                if n == last:
                    break  # a torn last line
                raise ExperimentError(str(path), f"line {n}", "is not JSON (only the last line may be torn)")
            rows.append(_check_row(row, str(path), f"line {n}"))
        valid = min(end, len(data))
        pos = end
    return rows, valid


def load_rows(path: str | os.PathLike[str]) -> list[dict[str, Any]]:
    """The rows of a ``results.jsonl`` (or of the one in a folder), a torn last line dropped.

    Parameters
    ----------
    path
        The file, or the folder that holds it.

    Returns
    -------
    list of dict
        The rows in file order; none if the file does not exist.

    Raises
    ------
    ExperimentError
        If the file cannot be read, or a line other than the last is not a result row.
    """
    p = Path(path)
    if p.is_dir():
        p = p / RESULTS_FILE
    return _read_rows(p)[0]


class TableRun(NamedTuple):
    """What :func:`run_table` did.

    Parameters
    ----------
    rows
        The rows of the trials asked for, in their order.
    ran
        How many trials it ran now.
    skipped
        How many it found already done in ``results.jsonl``.
    """

    rows: list[dict[str, Any]]
    ran: int
    skipped: int


def _settings_dict(settings: SearchSettings) -> dict[str, Any]:
    return {k: getattr(settings, k) for k in settings.__dataclass_fields__}


def _prepare_folder(out: Path) -> None:
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ExperimentError(str(out), "out_dir",
                              f"cannot create the output folder: {exc.strerror or exc}") from None
    if not os.access(out, os.W_OK | os.X_OK):
        raise ExperimentError(str(out), "out_dir", "the output folder is not writable")


def _check_run_file(out: Path, settings: SearchSettings, rrt_time_limit: float | None = None) -> None:
    """``run.json`` records the settings; rows planned with other settings are not mixed."""
    path = out / RUN_FILE
    want = {"format": RUN_FORMAT, "settings": {**_settings_dict(settings), "rrt_time_limit": rrt_time_limit}}
    if path.exists():
        try:
            have = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise ExperimentError(str(path), "", f"cannot read: {exc}") from None
        if not isinstance(have, dict) or have.get("format") != RUN_FORMAT:
            raise ExperimentError(str(path), "format", f"must be {RUN_FORMAT!r}")
        old = have.get("settings")
        new = json.loads(json.dumps(want["settings"]))
        if old != new:
            prev = old if isinstance(old, dict) else {}
            diff = [f"{k} {prev.get(k)!r} ≠ {v!r}" for k, v in new.items() if prev.get(k) != v]
            raise ExperimentError(str(path), "settings", "this folder holds rows planned with other "
                                  f"settings ({', '.join(diff)}); use another folder")
        return
    try:
        write_json_atomic(path, want)
    except OSError as exc:
        raise ExperimentError(str(out), "out_dir",
                              f"cannot write {RUN_FILE}: {exc.strerror or exc}") from None


@contextlib.contextmanager
def _locked(out: Path) -> Iterator[None]:
    """One run per folder at a time (an advisory lock, where the platform has one)."""
    if sys.platform == "win32":
        yield
        return
    import fcntl

    with open(out / ".lock", "a", encoding="utf-8") as f:
        try:
            fcntl.flock(f.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            raise ExperimentError(str(out), "out_dir", "another run is writing to this folder") from None
        try:
            yield
        finally:
            fcntl.flock(f.fileno(), fcntl.LOCK_UN)


def _append(f: IO[str], row: Mapping[str, Any]) -> None:
    f.write(json.dumps(row, allow_nan=False) + "\n")
    f.flush()
    os.fsync(f.fileno())


def run_table(
    trial_list: Sequence[Trial], settings: SearchSettings | None, out_dir: str | os.PathLike[str], *,
    executor: cf.Executor | None = None, jobs: int = 1, progress: bool = True,
    rrt_time_limit: float | None = None,
) -> TableRun:
    """Run trials, appending each row to ``out_dir/results.jsonl``; resume where it stopped.

    Each row is written as one line, flushed and fsynced as soon as its trial ends, so a
    run stopped at any moment (Ctrl-C, ``kill -9``) leaves a valid file; a torn last line
    is dropped when the file is read again. When every trial is done the file is rewritten
    in trial order (rows of other trials that it held kept after them), so its content does
    not depend on which worker finished first.

    Parameters
    ----------
    trial_list
        From :func:`trials`.
    settings
        The base search settings (ablations change them per trial); ``None``: the paper's.
        They are recorded in ``out_dir/run.json``; a folder with rows of other settings is
        refused.
    out_dir
        Created if missing. Trials whose row is already in ``results.jsonl`` are skipped,
        so running the same command again finishes an interrupted run.
    executor
        Any :class:`concurrent.futures.Executor`, e.g. a ``ProcessPoolExecutor`` or
        ``distributed.Client(...).get_executor()``; it is not shut down. Without one:
        a process pool of ``jobs`` workers when ``jobs > 1``, else in this process.
    jobs
        Worker processes when no ``executor`` is given (≥ 1).
    progress
        Show a tqdm bar with the ETA and each planner's successes so far.
    rrt_time_limit
        The baseline's time limit (s) instead of the settings' (see :func:`run_trial`);
        recorded in ``run.json`` too.

    Returns
    -------
    TableRun
        The rows of ``trial_list`` in its order, the number of trials run now and the
        number skipped.

    Raises
    ------
    ExperimentError
        For no trials, a trial listed twice, ``jobs`` < 1, an output folder that cannot be
        written or is in use by another run, or one that holds rows of other settings.
    """
    from tqdm.auto import tqdm

    settings = settings or SearchSettings()
    settings.check("run_table")
    trial_list = list(trial_list)
    if not trial_list:
        raise ExperimentError("run_table", "trials", "no trials to run")
    for t in trial_list:
        if not isinstance(t, Trial):
            raise ExperimentError("run_table", "trials", f"must be Trial objects, got {t!r}")
    keys = [t.key for t in trial_list]
    if len(set(keys)) != len(keys):
        raise ExperimentError("run_table", "trials", "a trial is listed twice")
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise ExperimentError("run_table", "jobs", f"must be an integer ≥ 1, got {jobs!r}")
    out = Path(out_dir)
    _prepare_folder(out)
    path = out / RESULTS_FILE
    with _locked(out):
        _check_run_file(out, settings, rrt_time_limit)
        existing, valid = _read_rows(path)
        done: dict[Key, dict[str, Any]] = {}
        for row in existing:
            done.setdefault(row_key(row), row)
        todo = [t for t in trial_list if t.key not in done]
        wanted = set(keys)
        counts: dict[str, list[int]] = {}
        for t in trial_list:
            counts.setdefault(t.label, [0, 0])
            if t.key in done:
                counts[t.label][0] += bool(done[t.key]["success"])
                counts[t.label][1] += 1
        bar = tqdm(total=len(trial_list), initial=len(trial_list) - len(todo), disable=not progress,
                   unit="trial", desc="Table I", dynamic_ncols=True)

        def postfix() -> str:
            return ", ".join(f"{label} {s}/{n}" for label, (s, n) in counts.items())

        bar.set_postfix_str(postfix(), refresh=False)
        try:
            with open(path, "a", encoding="utf-8") as f:
                if valid < f.tell():
                    f.truncate(valid)  # drop a torn last line (it ends after a newline)

                def record(row: dict[str, Any]) -> None:
                    _append(f, row)
                    done[row_key(row)] = row
                    label = _label(row["planner"], row["ablation"])
                    counts[label][0] += bool(row["success"])
                    counts[label][1] += 1
                    bar.set_postfix_str(postfix(), refresh=False)
                    bar.update(1)

                for row in _rows_of(todo, settings, executor, jobs, rrt_time_limit):
                    record(row)
        except OSError as exc:
            raise ExperimentError(str(path), "out_dir", f"cannot write: {exc.strerror or exc}") from None
        finally:
            bar.close()
        extra = [r for r in existing if row_key(r) not in wanted]
        ordered = [done[k] for k in keys]
        with atomic_path(path) as tmp, open(tmp, "w", encoding="utf-8") as f:
            for row in ordered + extra:
                f.write(json.dumps(row, allow_nan=False) + "\n")
            f.flush()
            os.fsync(f.fileno())
    return TableRun(ordered, len(todo), len(trial_list) - len(todo))


def _rows_of(
    todo: list[Trial], settings: SearchSettings, executor: cf.Executor | None, jobs: int,
    rrt_time_limit: float | None = None,
) -> Iterator[dict[str, Any]]:
    """Rows of ``todo`` as the trials finish (in order when run in this process)."""
    if not todo:
        return
    if executor is None and jobs == 1:
        for t in todo:
            yield run_trial(t, settings, rrt_time_limit)
        return
    own = executor is None
    ex = executor if executor is not None else cf.ProcessPoolExecutor(min(jobs, len(todo)))
    futures = [ex.submit(run_trial, t, settings, rrt_time_limit) for t in todo]
    try:
        for fut in cf.as_completed(futures):
            yield fut.result()
    finally:
        for fut in futures:
            fut.cancel()
        if own:
            ex.shutdown(wait=True, cancel_futures=True)


# ---------------------------------------------------------------------------- the table


def run_readings(
    readings: Sequence[Reading], out_dir: str | os.PathLike[str], *, n_trials: int = PAPER_TRIALS,
    clutter_levels: Sequence[float] = PAPER_CLUTTER, planners: Sequence[str] = PLANNERS,
    settings: SearchSettings | None = None, executor: cf.Executor | None = None, jobs: int = 1,
    progress: bool = True, rrt_time_limit: float | None = None,
) -> dict[str, list[dict[str, Any]]]:
    """Table I for each of ``readings`` (design §1.1), in one resumable run.

    The trials of every reading go into one ``out_dir/results.jsonl`` through
    :func:`run_table` (same seeds, resume, progress bar, executor and validation). A
    planner's trial is run once for all the readings that agree on the switches that can
    change its result (:data:`RELEVANT`): the baseline, say, is not rerun for every contact
    rule.

    Parameters
    ----------
    readings
        The readings, with distinct names.
    out_dir
        The run's folder.
    n_trials, clutter_levels, planners
        As for :func:`trials`.
    settings, executor, jobs, progress, rrt_time_limit
        As for :func:`run_table`.

    Returns
    -------
    dict
        Reading name → its rows, in trial order.

    Raises
    ------
    ExperimentError
        For no readings, two readings of one name, or what :func:`trials` and
        :func:`run_table` refuse.
    """
    if not readings:
        raise ExperimentError("run_readings", "readings", "no readings to run")
    names = [r.name for r in readings]
    if len(set(names)) != len(names):
        raise ExperimentError("run_readings", "readings", "two readings have one name")
    per_reading = {r.name: trials(planners, clutter_levels, n_trials, reading=r) for r in readings}
    unique: dict[Key, Trial] = {}
    for ts in per_reading.values():
        for t in ts:
            unique.setdefault(t.key, t)
    run = run_table(list(unique.values()), settings, out_dir, executor=executor, jobs=jobs,
                    progress=progress, rrt_time_limit=rrt_time_limit)
    by_key = {row_key(row): row for row in run.rows}
    return {name: [by_key[t.key] for t in ts] for name, ts in per_reading.items()}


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
    summary = summarise(rows)
    if not summary:
        raise ExperimentError("write_table_md", "rows", "no rows to tabulate")
    out = Path(out_dir)
    _prepare_folder(out)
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

    summary = summarise(rows)
    if not summary:
        raise ExperimentError("plot_success", "rows", "no rows to plot")
    out = Path(out_dir)
    _prepare_folder(out)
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


# ---------------------------------------------------------------------------- presets


@dataclass(frozen=True, slots=True)
class Preset:
    """A named table: planners, clutter levels, trials, layout, ablations and settings.

    Parameters
    ----------
    name
        The preset's name, a key of :data:`PRESETS`.
    planners
        The planners to run.
    clutter
        The clutter levels (fractions).
    n_trials
        Trials per clutter level.
    layout
        A layout of :data:`LAYOUTS`, or None for the default reading's
        (:data:`~namo_edu.readings.DEFAULT`, whose other switches the trials take too).
    ablations
        The ablations to run (``"none"`` for the planners as they are).
    settings
        The base search settings.
    """

    name: str
    planners: tuple[str, ...]
    clutter: tuple[float, ...]
    n_trials: int
    layout: str | None
    ablations: tuple[str, ...]
    settings: SearchSettings

    def trials(self) -> list[Trial]:
        """The preset's trials, as :func:`trials` orders them.

        Returns
        -------
        list of Trial
            Every run of the table.

        Examples
        --------
        >>> len(preset("quick").trials())  # 3 planners × 2 clutter levels × 2 trials
        12
        """
        return trials(self.planners, self.clutter, self.n_trials, self.layout, self.ablations)


#: The named tables, ``quick`` (a two-minute check) and ``paper`` (Table I, Sec. V).
PRESETS: dict[str, Preset] = {
    # Two minutes at most on two cores: 12 plans with small budgets, at 18 % and at 43 %,
    # the paper's turning point (straight-line 0/10, minimal collision 7/10 there).
    "quick": Preset("quick", PLANNERS, (0.18, 0.43), 2, None, ("none",),
                    SearchSettings(samples=4, max_level=2, time_limit=20.0)),
    # The paper's Table I (Sec. V): 10 trials at five clutter levels, the paper's settings.
    "paper": Preset("paper", PLANNERS, PAPER_CLUTTER, PAPER_TRIALS, None, ("none",), SearchSettings()),
}
QUICK = PRESETS["quick"]


def preset(name: str) -> Preset:
    """A preset of :data:`PRESETS` by name.

    Parameters
    ----------
    name
        ``"quick"`` or ``"paper"``.

    Returns
    -------
    Preset
        The preset.

    Raises
    ------
    ExperimentError
        For an unknown name.

    Examples
    --------
    >>> preset("paper").n_trials, preset("paper").clutter
    (10, (0.18, 0.37, 0.43, 0.49, 0.56))
    """
    try:
        return PRESETS[name]
    except KeyError:
        raise ExperimentError("preset", "preset",
                              f"unknown preset {name!r} (known: {', '.join(PRESETS)})") from None


# ---------------------------------------------------------------------------- one room, side by side


def plan_room_under(
    clutter: float, seed: int, readings: Sequence[Reading], planners: Sequence[str] = PLANNERS,
    settings: SearchSettings | None = None,
) -> dict[str, list[PlanResult]]:
    """One paper room planned by every planner under every reading, as a table trial would.

    Parameters
    ----------
    clutter
        The room's clutter level.
    seed
        Seeds the room (its layout is each reading's) and the planners.
    readings
        The readings (design §1.1).
    planners
        The planners, in the order of the result lists.
    settings
        The base search settings; the paper's if None.

    Returns
    -------
    dict
        Reading name → the planners' results, in ``planners`` order.
    """
    base = settings or SearchSettings()
    out: dict[str, list[PlanResult]] = {}
    for r in readings:
        scene = r.room(clutter_fraction(clutter, "plan_room_under"), seed)
        out[r.name] = [plan(scene, p, seed, r.search(base), physics=r.physics()) for p in planners]
    return out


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
    from .geometry import overlapping
    from .viz import plan_footprint

    lines = ["| reading | planner | plan | pushes | pushes simulated | time (s) | footprint (cm²) "
             "| objects on it at the start |", "|---|---|---|---:|---:|---:|---:|---|"]
    for name, rs in results.items():
        for r in rs:
            fp = plan_footprint(r)
            on = overlapping(r.scenario, r.scenario.initial_state(), fp) if fp is not None else ()
            lines.append(
                f"| {name} | {r.planner} | {'yes' if r.success else 'no: ' + r.reason} | {len(r.pushes)} "
                f"| {r.stats.get('pushes_simulated', 0)} | {r.stats.get('time_s', 0.0):.1f} "
                f"| {f'{fp.area:.1f}' if fp is not None else '—'} | {', '.join(on) or '—'} |")
    return "\n".join(lines)
