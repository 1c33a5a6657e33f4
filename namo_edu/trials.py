"""Table I's trials: which runs, in which room, with which settings, and running one.

The paper (Sec. V, Table I) runs each planner 10 times at each of five clutter levels
(18, 37, 43, 49, 56 %) and counts the successes. Here:

* :func:`trials` lists the runs in a fixed order. A trial's seed is its index, so a
  (clutter, trial) pair is one room, ``scenarios.paper_room(clutter, seed, layout=…)``,
  the same for every planner, and the planner is seeded with the same number.
* :func:`run_trial` builds that room, plans, re-checks every success with the independent
  validator (:mod:`namo_edu.validate`) and returns one plain, JSON-able row
  (:data:`ROW_KEYS`). A success that the validator rejects is a failure.
* :data:`PRESETS` name whole tables (``quick``, ``paper``); :func:`plan_room_under` plans one
  room under several readings, as a trial would.

"Break it" ablations (:data:`ABLATIONS`) rerun a planner with one part switched off:
``no-level2`` (L_max = 1: Level 1 pushes only), ``no-shrink`` (``mincol`` without the
shrinking loop: full-size RRT-Connect only) and ``no-idbfs`` (only the deepest IDBFS
depth is tried).

Running many trials, resumably, is :mod:`namo_edu.runner`'s job; the table and its plot
are :mod:`namo_edu.tables`'. Units are cm and s.

Examples
--------
>>> [t.label for t in trials(["rrt", "mincol"], [18], 1, ablations=("none", "no-shrink"))]
['rrt', 'mincol', 'mincol (no-shrink)']
"""

from __future__ import annotations

import dataclasses
import json
import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from .model import NamoError, Pose, Scenario, WorldState
from .planners import PLANNERS, PlanResult, plan, plan_to_dict
from .polygon import polygon_centroid
from .push_search import SearchSettings
from .readings import DEFAULT, Reading
from .scenarios import PAPER_CLUTTER
from .validate import check_plan_document, validate_plan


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
