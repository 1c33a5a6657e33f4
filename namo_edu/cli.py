"""The ``namo-edu`` command line (design §4.3).

Exit codes: 0 success; 1 no plan found or validation failed; 2 bad input, with one line on
stderr naming the file, the field and what is wrong — never a traceback.
"""

from __future__ import annotations

import argparse
import contextlib
import math
import sys
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, NoReturn

from . import __version__
from .files import (
    load_scenario,
    parse_json_text,
    push_outcome_to_dict,
    read_text,
    save_scenario,
    write_json_atomic,
)
from .model import NamoError, Push, PushOutcome, Scenario, WorldState

if TYPE_CHECKING:
    from .readings import Reading

#: Exit codes of design §4.3, for success, for no plan found or validation failed, and for bad input.
EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT = 0, 1, 2


class UsageError(NamoError):
    """A bad command-line option.

    Its field is the option (``--seed``, ``-o``); takes the arguments of
    :class:`~namo_edu.model.NamoError`.
    """


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:  # one line, exit 2
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message}\n")


def _check_output(path: str, suffixes: Sequence[str] | None = None, option: str = "-o") -> Path:
    out = Path(path)
    if suffixes is not None and out.suffix.lower() not in suffixes:
        raise UsageError(path, option, f"must end in {' or '.join(suffixes)}")
    parent = out.parent if str(out.parent) else Path(".")
    try:
        if not parent.is_dir():
            raise UsageError(path, option, f"folder {str(parent)!r} does not exist")
        if out.is_dir():
            raise UsageError(path, option, "is a folder, not a file")
    except OSError as exc:
        raise UsageError(path, option, f"is not a usable file name ({exc.strerror})") from None
    return out


def _check_seed(seed: int, source: str = "namo-edu") -> int:
    if seed < 0:
        raise UsageError(source, "--seed", f"must be ≥ 0, got {seed}")
    return seed


def _write_figure(fig: Any, out: Path) -> None:
    from .viz import save_figure

    try:
        save_figure(fig, out)
    except OSError as exc:
        raise UsageError(str(out), "-o", f"cannot be written ({exc.strerror})") from None


# ---------------------------------------------------------------------------- readings (design §1.1)

#: The option of each reading switch (design §1.1, §4.3) and what its values mean.
SWITCH_OPTIONS: dict[str, tuple[str, str]] = {
    "endpoints": ("--endpoints", "rrt, mincol: fixed, the scenario's start and goal; sampled, each "
                  "footprint sample draws its own in the start and goal zones"),
    "contact": ("--contact", "chain: only walls and unpushable objects stop a push; stop: it also ends "
                "when the pushed object first touches another"),
    "layout": ("--layout", "the paper room's squares: a grid, scattered at random, or a grid jittered "
               "by --jitter"),
    "jitter": ("--jitter", "the jittered grid's amplitude A, 0 (aligned) to 1 (anywhere in its cell); "
               "with --layout jittered"),
    "corridor": ("--corridor", "straight: the straight path is 1.5 cm wide (path) or as wide as the "
                 "robot (body)"),
    "start_goal": ("--start-goal", "free: the body overlaps no object where possible; room: it fits in "
                   "the room"),
    "push_cap": ("--push-cap", "a push's distance cap in cm, or none (termination rules 1 and 2 only)"),
    "footprint": ("--footprint", "mincol: the body along the densified path (swept) or at the path's "
                  "waypoints"),
}
#: The switches of ``namo-edu plan`` (all but the room's layout, which a scenario file fixes).
PLAN_SWITCHES = ("endpoints", "contact", "corridor", "start_goal", "push_cap", "footprint")
#: The switches of ``namo-edu table`` and ``namo-edu readings``: all of them.
ALL_SWITCHES = tuple(SWITCH_OPTIONS)


def add_reading_options(
    parser: argparse.ArgumentParser, switches: Sequence[str] = ALL_SWITCHES, base: Reading | None = None,
) -> None:
    """Add the options of the reading switches ``switches`` (design §1.1) to ``parser``.

    Every option defaults to None ("not given"): :func:`reading_from_args` then keeps the
    base reading's value, which the help text states.

    Parameters
    ----------
    parser
        A sub-command's parser.
    switches
        Keys of :data:`SWITCH_OPTIONS`.
    base
        The reading whose values the help text names as defaults;
        :data:`~namo_edu.readings.DEFAULT` if None.
    """
    from .readings import DEFAULT, SWITCHES

    base = DEFAULT if base is None else base
    for key in switches:
        option, text = SWITCH_OPTIONS[key]
        default = getattr(base, key)
        shown = "none" if default is None else f"{default:g}" if isinstance(default, float) else default
        if key in SWITCHES:
            parser.add_argument(option, choices=SWITCHES[key], help=f"{text} (default {shown})")
        else:
            parser.add_argument(option, metavar="A" if key == "jitter" else "CM|none",
                                help=f"{text} (default {shown})")


def reading_from_args(
    args: argparse.Namespace, base: Reading | None = None, source: str = "namo-edu", *,
    cap_alias: str | None = None,
) -> Reading:
    """The reading ``base`` with the switches given on the command line (design §1.1).

    Parameters
    ----------
    args
        Parsed options of :func:`add_reading_options` (those a command lacks are not given).
    base
        The :class:`~namo_edu.readings.Reading` whose values the options replace;
        :data:`~namo_edu.readings.DEFAULT` if None. Its name is kept.
    source
        The file or command named in an error.
    cap_alias
        Another option that sets the push cap in cm (``--distance``, ``--push-distance``);
        giving it and ``--push-cap`` is an error.

    Returns
    -------
    Reading

    Raises
    ------
    UsageError
        Naming the option: a push cap that is not a positive number of cm or ``none``, both
        spellings of the cap, a jitter amplitude outside [0, 1] or without
        ``--layout jittered``.

    Examples
    --------
    >>> args = build_parser().parse_args(["plan", "s.json", "-o", "p.json", "--corridor", "body",
    ...                                   "--push-cap", "none"])
    >>> reading_from_args(args).changes()  # the default reading's layout, and the two switches
    {'layout': 'scatter', 'corridor': 'body', 'push_cap': None}
    """
    import dataclasses

    from .readings import DEFAULT, SWITCHES, ReadingError

    base = DEFAULT if base is None else base
    changes: dict[str, Any] = {k: getattr(args, k) for k in SWITCHES if getattr(args, k, None) is not None}
    alias = getattr(args, cap_alias.lstrip("-").replace("-", "_"), None) if cap_alias else None
    text = getattr(args, "push_cap", None)
    if text is not None or alias is not None:
        changes["push_cap"] = _push_cap(source, text, alias, cap_alias)
    jitter = getattr(args, "jitter", None)
    if jitter is not None:
        layout = changes.get("layout", base.layout)
        if layout != "jittered":
            raise UsageError(source, "--jitter", f"applies to --layout jittered only, not to {layout}")
        try:
            changes["jitter"] = float(jitter)
        except ValueError:
            changes["jitter"] = math.nan
        if not 0.0 <= changes["jitter"] <= 1.0:
            raise UsageError(source, "--jitter", f"must be an amplitude in [0, 1], got {jitter!r}")
    try:
        return dataclasses.replace(base, **changes)
    except ReadingError as exc:  # a value argparse's choices let through: none today
        option = SWITCH_OPTIONS.get(exc.field, ("--" + exc.field.replace("_", "-"), ""))[0]
        raise UsageError(source, option, exc.problem) from None


def _named(reading: Reading) -> Reading:
    """The reading named by its changed switches (``default`` when none changed)."""
    import dataclasses

    from .readings import reading_text

    changes = reading.changes()
    return dataclasses.replace(reading, name=reading_text(changes) if changes else "default")


# ---------------------------------------------------------------------------- commands


def cmd_scenario(args: argparse.Namespace) -> int:
    """``namo-edu scenario``: write a paper room (Sec. V) or a teaching scene as a scenario file.

    Parameters
    ----------
    args
        The parsed options: ``clutter``, ``seed``, ``layout`` (``grid``, ``scatter`` or
        ``jittered``: reading ``layout``, design §1.1), ``jitter`` (an amplitude ``A`` or
        ``x,y`` fractions; the layout's default if not given), ``rotation``,
        ``start_goal`` (``free`` or ``room``: reading ``start / goal``), ``scene`` and
        ``output``. The file records none of the readings (it stays ``scenario@1``).

    Returns
    -------
    int
        :data:`EXIT_OK`.

    Raises
    ------
    NamoError
        For a bad option or an output file that cannot be written (:func:`main` turns it
        into exit code 2).
    """
    from . import scenarios

    out = _check_output(args.output, (".json",))
    _check_seed(args.seed)
    if args.scene:
        scene = scenarios.TEACHING_SCENES[args.scene]()
    else:
        scene = scenarios.paper_room(
            _clutter(args.clutter), args.seed, layout=args.layout,
            jitter=_jitter(args.jitter), rotation=args.rotation, start_goal=args.start_goal,
        )
    try:
        save_scenario(scene, out)
    except OSError as exc:
        raise UsageError(str(out), "-o", f"cannot be written ({exc.strerror})") from None
    print(f"wrote {out}: {scene.name}, {len(scene.obstacles)} objects, "
          f"clutter {scene.clutter:.1%}")
    return EXIT_OK


def _simulate(scene: Scenario, obj: str, angle: float, cap: float | None,
              contact: str = "chain") -> PushOutcome:
    """One push from the initial state with the cap ``cap`` (cm; None: no cap) and ``contact``."""
    from .physics import PhysicsSettings, World

    if obj not in scene.names:
        raise UsageError(
            scene.name, "--object", f"no object named {obj!r} (objects: {', '.join(scene.names)})"
        )
    if not math.isfinite(angle):
        raise UsageError(scene.name, "--angle", f"must be a finite number of radians, got {angle!r}")
    physics = PhysicsSettings(contact=contact, max_distance=cap)
    return World(scene, physics).simulate_push(scene.initial_state(), Push(obj, angle))


def _push_cap(
    source: str, text: str | None, distance: float | None, distance_option: str | None,
) -> float | None:
    """A push cap (cm; None: no cap) from ``--push-cap CM|none`` or its other spelling, one of the two."""
    if distance is not None and text is not None:
        raise UsageError(source, "--push-cap", f"give either --push-cap or {distance_option}, not both "
                         "(both set the push's cap)")
    if distance is not None:
        if not (math.isfinite(distance) and distance > 0):
            raise UsageError(source, distance_option or "--push-cap",
                             f"must be a positive number of cm, got {distance!r}")
        return distance
    assert text is not None
    if text.strip().lower() == "none":
        return None
    try:
        cap = float(text)
    except ValueError:
        cap = math.nan
    if not (math.isfinite(cap) and cap > 0):
        raise UsageError(source, "--push-cap", f"must be a positive number of cm or 'none', got {text!r}")
    return cap


def cmd_push(args: argparse.Namespace) -> int:
    """``namo-edu push``: simulate one push from the initial state and write a push file.

    Parameters
    ----------
    args
        The parsed options: ``scenario``, ``object``, ``angle`` (rad), ``contact``
        (``chain`` or ``stop``: reading ``contact rule``, design §1.1), the push's cap —
        ``push_cap`` (cm, or ``none`` for no rule (3): reading ``push cap``) or its older
        spelling ``distance`` (cm); one of the two, 10 cm if neither — and ``output``. The
        push file records both readings under ``reading``.

    Returns
    -------
    int
        :data:`EXIT_OK`, whatever the push's status (an infeasible push is data).

    Raises
    ------
    NamoError
        For a bad scenario file, object, angle or distance, or an output file that cannot
        be written.
    """
    scene = load_scenario(args.scenario)
    out = _check_output(args.output, (".json",))
    chosen = reading_from_args(args, source=scene.name, cap_alias="--distance")
    cap = chosen.push_cap
    outcome = _simulate(scene, args.object, args.angle, cap, chosen.contact)
    reading = {"contact": chosen.contact, "push_cap": cap}
    try:
        write_json_atomic(out, push_outcome_to_dict(scene, outcome, reading))
    except OSError as exc:
        raise UsageError(str(out), "-o", f"cannot be written ({exc.strerror})") from None
    blocked = f", blocking {outcome.blocking}" if outcome.blocking else ""
    print(f"wrote {out}: push {outcome.push.object} at {outcome.push.angle:.3f} rad: "
          f"{outcome.status}, {outcome.distance:.2f} cm{blocked}")
    return EXIT_OK


def cmd_plan(args: argparse.Namespace) -> int:
    """``namo-edu plan``: plan, write the plan file (and the search trace if asked).

    Parameters
    ----------
    args
        The parsed options: ``scenario``, ``planner``, ``seed``, ``output``, ``trace``, the
        search settings (``max_level``, ``samples``, ``directions`` …) and the reading
        switches of :data:`PLAN_SWITCHES` (design §1.1; the push cap as ``--push-cap`` or
        ``--push-distance``, one of the two). The plan file and the trace record the
        reading under ``reading``.

    Returns
    -------
    int
        :data:`EXIT_OK` for a plan, :data:`EXIT_FAILED` when none was found (the plan file
        then says why).

    Raises
    ------
    NamoError
        For a bad scenario file, planner or setting, or an output file that cannot be
        written.
    """
    from .planners import PLANNERS, PlanError, plan, save_plan
    from .push_search import SearchOptionError, SearchSettings
    from .readings import DEFAULT, for_plan_files

    scene = load_scenario(args.scenario)
    out = _check_output(args.output, (".json",))
    trace_out = _check_output(args.trace, (".json",), "--trace") if args.trace else None
    _check_seed(args.seed, args.scenario)
    if args.planner not in PLANNERS:
        raise PlanError(args.scenario, "--planner",
                        f"unknown planner {args.planner!r} (known: {', '.join(PLANNERS)})")
    reading = reading_from_args(args, for_plan_files(DEFAULT), source=args.scenario,
                                cap_alias="--push-distance")
    settings = reading.search(SearchSettings(
        max_level=args.max_level, samples=args.samples, directions=args.directions,
        pushes_per_object=args.pushes_per_object, time_limit=args.time_limit,
        max_pushes=args.max_pushes, rrt_iterations=args.rrt_iterations,
        rrt_attempt_time=args.rrt_attempt_time, shrink=not args.no_shrink,
    ))
    try:
        settings.check(args.scenario)
    except SearchOptionError as exc:
        raise UsageError(args.scenario, "--" + exc.field.replace("_", "-"), exc.problem) from None
    result = plan(scene, args.planner, args.seed, settings, physics=reading.physics())
    if trace_out is not None:  # the trace first: a failure then leaves no plan behind
        try:
            result.trace.save(trace_out)
        except OSError as exc:
            raise UsageError(str(trace_out), "--trace", f"cannot be written ({exc.strerror})") from None
    try:
        save_plan(result, out)
    except OSError as exc:
        raise UsageError(str(out), "-o", f"cannot be written ({exc.strerror})") from None
    st = result.stats
    summary = (f"{len(result.pushes)} pushes, {st['pushes_simulated']} simulated, "
               f"{st['nodes']} nodes, {st['time_s']:.2f} s")
    if reading.changes():
        from .readings import reading_text

        summary += f"; reading {reading_text(reading.changes())}"
    if result.success:
        print(f"wrote {out}: {args.planner} plan for {scene.name}: {summary}")
        return EXIT_OK
    print(f"wrote {out}: no plan for {scene.name}: {result.reason} ({summary})", file=sys.stderr)
    return EXIT_FAILED


def _add_run_options(parser: argparse.ArgumentParser, trials_default: str) -> None:
    """The options of a Table I run, shared by ``namo-edu table`` and ``namo-edu readings``."""
    parser.add_argument("--trials", type=int, help=f"trials per clutter level ({trials_default})")
    parser.add_argument("--clutter", help="comma-separated levels, e.g. 18,37,43,49,56")
    parser.add_argument("--planners", help="comma-separated: rrt,straight,mincol")
    parser.add_argument("--jobs", type=int, default=1, help="worker processes")
    parser.add_argument("--max-level", type=int, help="L_max (paper: 3)")
    parser.add_argument("--samples", type=int, help="footprint samples per IDBFS depth (paper: 20)")
    parser.add_argument("--directions", type=int, help="push directions (paper: 24)")
    parser.add_argument("--time-limit", type=float, help="seconds per trial")
    parser.add_argument("--rrt-time-limit", type=float,
                        help="seconds per RRT-Connect baseline trial instead of --time-limit")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")


def _run_options(args: argparse.Namespace, source: str, base: Any) -> tuple[list[str], list[float], int, Any]:
    """Planners, clutter levels, trials and search settings of a run: ``base`` (a preset) and the options."""
    import dataclasses

    planners = [p.strip() for p in args.planners.split(",")] if args.planners else list(base.planners)
    clutter = list(base.clutter)
    if args.clutter:
        try:
            clutter = [float(c) for c in args.clutter.split(",")]
        except ValueError:
            raise UsageError(source, "--clutter", "must be comma-separated levels such as 18,37 or "
                             f"0.18,0.37, got {args.clutter!r}") from None
    n_trials = args.trials if args.trials is not None else base.n_trials
    changes = {k: v for k, v in (("max_level", args.max_level), ("samples", args.samples),
                                 ("directions", args.directions), ("time_limit", args.time_limit))
               if v is not None}
    settings = dataclasses.replace(base.settings, **changes)
    try:
        settings.check(source)
    except NamoError as exc:
        raise UsageError(source, "--" + exc.field.replace("_", "-"), exc.problem) from None
    if args.jobs < 1:
        raise UsageError(source, "--jobs", f"must be ≥ 1, got {args.jobs}")
    limit = args.rrt_time_limit
    if limit is not None and not (math.isfinite(limit) and limit > 0):
        raise UsageError(source, "--rrt-time-limit", f"must be a positive number of seconds, got {limit!r}")
    return planners, clutter, n_trials, settings


@contextlib.contextmanager
def _run_errors(source: str, out: str) -> Iterator[None]:
    """An experiment's refusal of an option, as a usage error naming the option."""
    from .trials import ExperimentError

    options = {"planners": "--planners", "clutter": "--clutter", "n_trials": "--trials",
               "ablations": "--ablations", "out_dir": "-o", "jobs": "--jobs"}
    try:
        yield
    except ExperimentError as exc:
        if exc.field not in options:
            raise
        raise UsageError(out if exc.field == "out_dir" else source, options[exc.field], exc.problem) from None


def cmd_table(args: argparse.Namespace) -> int:
    """Table I (paper Sec. V): trials × clutter levels × planners, resumable.

    Parameters
    ----------
    args
        The parsed options: ``trials``, ``clutter``, ``planners``, ``ablations``, ``jobs``,
        ``quick``, the search settings, ``rrt_time_limit``, ``no_progress``, ``output`` (the
        folder) and every reading switch (:data:`ALL_SWITCHES`): the run's reading is
        :data:`~namo_edu.readings.DEFAULT` with the switches given.

    Returns
    -------
    int
        :data:`EXIT_OK` once every trial has a row and the table is written.

    Raises
    ------
    NamoError
        For a bad option or an output folder that cannot be used.
    """
    from . import experiments as ex

    source = "namo-edu table"
    base = ex.preset("quick" if args.quick else "paper")
    planners, clutter, n_trials, settings = _run_options(args, source, base)
    ablations = ["none", *args.ablations.split(",")] if args.ablations else list(base.ablations)
    reading = _named(reading_from_args(args, source=source))
    with _run_errors(source, args.output):
        trial_list = ex.trials(planners, clutter, n_trials, None, ablations, reading=reading)
        run = ex.run_table(trial_list, settings, args.output, jobs=args.jobs, progress=not args.no_progress,
                           rrt_time_limit=args.rrt_time_limit)
    written = ex.write_report(run.rows, args.output, reading.search(settings))
    ok = sum(1 for r in run.rows if r["success"])
    print(f"{len(run.rows)} trials ({run.ran} run now, {run.skipped} already done), {ok} successes, "
          f"reading {reading.name}; wrote {', '.join(str(p) for p in written.values())} and "
          f"{args.output}/results.jsonl")
    return EXIT_OK


def cmd_readings(args: argparse.Namespace) -> int:
    """Table I under each reading of the paper's open points (design §1.1), resumable.

    The readings are :func:`~namo_edu.readings.declared` of a base reading — every switch
    flipped alone, then a few combinations — or those of them named by ``--readings``; the
    base is
    :data:`~namo_edu.readings.DEFAULT` with the switches given. They run in one folder
    (:func:`~namo_edu.runner.run_readings`: a planner's trial is shared by the
    readings that agree on the switches that can change it), then
    :func:`~namo_edu.reports.write_readings_report` writes ``readings.md`` and
    ``readings.png`` there.

    Parameters
    ----------
    args
        The parsed options: ``output`` (the folder), ``readings`` (comma-separated names),
        ``trials`` (default 10), ``clutter``, ``planners``, ``jobs``, the search settings,
        ``rrt_time_limit``, ``no_progress`` and every reading switch (:data:`ALL_SWITCHES`).

    Returns
    -------
    int
        :data:`EXIT_OK` once every trial has a row and the report is written.

    Raises
    ------
    NamoError
        For a bad option, an unknown reading or an output folder that cannot be used.
    """
    from . import experiments as ex
    from . import reports
    from .readings import ORIGINAL, declared

    source = "namo-edu readings"
    planners, clutter, n_trials, settings = _run_options(args, source, ex.preset("paper"))
    chosen = declared(reading_from_args(args, ORIGINAL, source=source))
    if args.readings is not None:
        known = {r.name: r for r in chosen}
        names = [n.strip() for n in args.readings.split(",") if n.strip()]
        for n in names:
            if n not in known:
                raise UsageError(source, "--readings", f"unknown reading {n!r} (known: {', '.join(known)})")
        if not names or len(set(names)) != len(names):
            raise UsageError(source, "--readings", "must name readings, each once, e.g. default,contact=stop")
        chosen = [known[n] for n in names]
    out = Path(args.output)
    if out.exists() and not out.is_dir():
        raise UsageError(args.output, "-o", "is a file, not a folder")
    before = {ex.row_key(r) for r in ex.load_rows(out)} if out.is_dir() else set()
    with _run_errors(source, args.output):
        results = ex.run_readings(chosen, out, n_trials=n_trials, clutter_levels=clutter, planners=planners,
                                  settings=settings, jobs=args.jobs, progress=not args.no_progress,
                                  rrt_time_limit=args.rrt_time_limit)
    md = reports.write_readings_report(results, chosen, out)
    trials = {ex.row_key(r) for rows in results.values() for r in rows}
    ran = len(trials - before)
    closest = reports.closest_reading(results, chosen)
    print(f"{len(trials)} trials for {len(chosen)} readings ({ran} run now, {len(trials) - ran} already "
          f"done); closest to the paper: {closest}; wrote {md} and {out / reports.READINGS_PNG}")
    return EXIT_OK


def cmd_validate(args: argparse.Namespace) -> int:
    """``namo-edu validate``: re-check a plan file independently and print the verdict.

    Parameters
    ----------
    args
        The parsed options: ``scenario`` and ``plan``.

    Returns
    -------
    int
        :data:`EXIT_OK` for a valid plan, :data:`EXIT_FAILED` (one line per problem on
        stdout) otherwise.

    Raises
    ------
    NamoError
        For a scenario or plan file that cannot be read, or a plan for another scenario.
    """
    from .validate import load_plan, validate_plan

    scene = load_scenario(args.scenario)
    data = load_plan(args.plan, scene)
    report = validate_plan(scene, data)
    if report.ok:
        print(f"{args.plan}: valid — " + "; ".join(report.checked))
        return EXIT_OK
    for line in report.problems:
        print(f"{args.plan}: invalid: {line}")
    return EXIT_FAILED


def _read_push_file(path: str, scene: Scenario) -> tuple[str, float, float | None, str]:
    """A push file's object, angle, cap (None: no cap) and contact rule, to replay it."""
    from .physics import CONTACT_RULES, PhysicsSettings

    data = parse_json_text(read_text(path, UsageError), path, UsageError)
    if not isinstance(data, dict) or data.get("format") != "namo-edu/push@1":
        raise UsageError(path, "format", "must be 'namo-edu/push@1' (a push file)")
    for key in ("scenario", "object", "angle"):
        if key not in data:
            raise UsageError(path, key, "missing required key")
    obj, angle = data["object"], data["angle"]
    if not isinstance(obj, str) or obj not in scene.names:
        raise UsageError(path, "object", f"names no object of scenario {scene.name!r}, got {obj!r}")
    if isinstance(angle, bool) or not isinstance(angle, int | float) or not math.isfinite(angle):
        raise UsageError(path, "angle", f"must be a finite number, got {angle!r}")
    if data["scenario"] != scene.name:
        raise UsageError(path, "scenario", f"is for {data['scenario']!r}, not {scene.name!r}")
    reading = data.get("reading")
    if reading is None:  # a file from before the readings: the cap it covered, or the default
        dist = data.get("distance")
        if (data.get("status") == "done" and isinstance(dist, int | float) and not isinstance(dist, bool)
                and math.isfinite(dist) and dist > 0):
            return obj, float(angle), float(dist), "chain"
        return obj, float(angle), PhysicsSettings().max_distance, "chain"
    if not isinstance(reading, dict):
        raise UsageError(path, "reading", "must be an object {contact, push_cap}")
    for key in ("contact", "push_cap"):  # push_cap null is "no cap": it must be said
        if key not in reading:
            raise UsageError(path, f"reading.{key}", "missing required key")
    contact, cap = reading["contact"], reading["push_cap"]
    if contact not in CONTACT_RULES:
        raise UsageError(path, "reading.contact",
                         f"must be one of {', '.join(CONTACT_RULES)}, got {contact!r}")
    if cap is not None and (isinstance(cap, bool) or not isinstance(cap, int | float)
                            or not (math.isfinite(cap) and cap > 0)):
        raise UsageError(path, "reading.push_cap", f"must be a positive number of cm or null, got {cap!r}")
    return obj, float(angle), None if cap is None else float(cap), str(contact)


def cmd_show(args: argparse.Namespace) -> int:
    """``namo-edu show``: draw a scenario, a push (PNG or GIF) or a plan's final state.

    A push file is replayed by simulating its push again from the initial state.

    Parameters
    ----------
    args
        The parsed options: ``scenario``, ``push_file`` (a push or a plan file, optional)
        and ``output`` (``.png``, ``.gif``, ``.svg`` or ``.pdf``).

    Returns
    -------
    int
        :data:`EXIT_OK`.

    Raises
    ------
    NamoError
        For a bad input file, a GIF asked for without a push, or an output file that
        cannot be written.
    """
    scene = load_scenario(args.scenario)
    out = _check_output(args.output, (".png", ".gif", ".svg", ".pdf"))
    start = scene.initial_state()
    gif = out.suffix.lower() == ".gif"
    if args.push_file and _file_format(args.push_file) == "namo-edu/plan@1":
        if gif:
            raise UsageError(str(out), "-o", "a plan is shown as a picture (.png, .svg, .pdf)")
        _write_figure(_plan_figure(scene, args.push_file), out)
        print(f"wrote {out}")
        return EXIT_OK
    outcome = None
    if args.push_file:
        obj, angle, cap, contact = _read_push_file(args.push_file, scene)
        outcome = _simulate(scene, obj, angle, cap, contact)
    elif gif:
        raise UsageError(str(out), "-o", "a GIF shows a push: give a push file (namo-edu push)")
    if gif:
        assert outcome is not None
        _write_gif(scene, start, outcome, out)
    else:
        from .viz import world_figure

        fig = world_figure(scene, outcome.state if outcome else start, outcome=outcome,
                           before=start if outcome else None, title=scene.name)
        _write_figure(fig, out)
    print(f"wrote {out}")
    return EXIT_OK


def _file_format(path: str) -> Any:
    data = parse_json_text(read_text(path, UsageError), path, UsageError)
    return data.get("format") if isinstance(data, dict) else None


def _plan_figure(scene: Scenario, path: str) -> Any:
    from .files import state_from_polygons
    from .geometry import straight_path
    from .model import PathSpec
    from .validate import load_plan
    from .viz import world_figure

    data = load_plan(path, scene)
    final = state_from_polygons(scene, [o["vertices"] for o in data["final_obstacles"]])
    region = None
    if "corridor" in data:
        c = data["corridor"]
        width = c["width"]  # the plan's own corridor (as wide as the robot under corridor=body)
        region = straight_path((c["center"][0], c["center"][1]), c["angle"], PathSpec(c["length"], width))
    pushes = ", ".join(f"{p['object']} {math.degrees(p['angle']):.0f}°" for p in data["pushes"])
    verdict = "plan" if data["success"] else "no plan"
    title = f"{scene.name}: {data['planner']} {verdict}" + (f" — {pushes}" if pushes else "")
    return world_figure(scene, final, region=region, title=title)


def _write_gif(scene: Scenario, start: WorldState, outcome: PushOutcome, out: Path,
               region: Any = None) -> None:
    from .viz import save_push_gif

    try:
        save_push_gif(scene, start, outcome, out, region=region)
    except OSError as exc:
        raise UsageError(str(out), "-o", f"cannot be written ({exc.strerror})") from None


def cmd_demo(args: argparse.Namespace) -> int:
    """Paper room at 37 % clutter: clear one object off a straight path with one push.

    The room is laid out as an aligned grid (the ``grid`` layout of the package's original
    reading, design §1.1), whose rows a straight path can run along. Tries the 24 push
    directions of each object on a straight path along x through the middle row, and draws
    the first push that clears one (``demo.png``, ``demo.gif``).

    Parameters
    ----------
    args
        The parsed options: ``output`` (a folder) and ``seed``.

    Returns
    -------
    int
        :data:`EXIT_OK`, or :data:`EXIT_FAILED` if no single push clears an object.

    Raises
    ------
    NamoError
        For an output folder that does not exist or a file that cannot be written.
    """
    from . import scenarios
    from .geometry import overlapping, straight_path
    from .physics import World
    from .viz import world_figure

    folder = Path(args.output)
    if not folder.is_dir():
        raise UsageError(str(folder), "-o", "folder does not exist")
    scene = scenarios.paper_room(0.37, args.seed, layout="grid")
    start = scene.initial_state()
    x0, y0, x1, y1 = scene.room
    # A straight path along x through the middle row of squares (design §1: x is travel).
    row_y = y0 + 2.5 * (y1 - y0) / 5
    region = straight_path(((x0 + x1) / 2, row_y), 0.0, scene.path)
    on_path = overlapping(scene, start, region)
    world = World(scene)
    chosen = None
    for name in on_path:
        for k in range(24):  # the paper's 24 push directions, π/12 apart
            outcome = world.simulate_push(start, Push(name, k * math.pi / 12), region)
            if outcome.status == "cleared":
                chosen = outcome
                break
        if chosen:
            break
    if chosen is None:
        print("demo: no single push clears an object off this path", file=sys.stderr)
        return EXIT_FAILED
    png, gif = folder / "demo.png", folder / "demo.gif"
    title = (f"{scene.name}: push {chosen.push.object} at "
             f"{math.degrees(chosen.push.angle):.0f}° — {chosen.status}, {chosen.distance:.1f} cm")
    _write_figure(world_figure(scene, chosen.state, outcome=chosen, before=start,
                               region=region, title=title), png)
    _write_gif(scene, start, chosen, gif, region)
    left = overlapping(scene, chosen.state, region)
    print(f"{scene.name}: {len(on_path)} objects on the straight path ({', '.join(on_path)}); "
          f"pushing {chosen.push.object} at {math.degrees(chosen.push.angle):.0f}° cleared it "
          f"after {chosen.distance:.2f} cm; {len(left)} left on the path")
    print(f"wrote {png} and {gif}")
    return EXIT_OK


# ---------------------------------------------------------------------------- parsing


def _clutter(value: float) -> float:
    c = value / 100.0 if value > 1.0 else value
    if not 0.0 < c <= 0.6:
        raise UsageError("namo-edu scenario", "--clutter", f"must be in (0, 0.6] or (0, 60] %, got {value:g}")
    return c


def _jitter(text: str | None) -> float | tuple[float, float] | None:
    """``--jitter``: an amplitude ``A`` (the same in x and y) or ``x,y``, fractions in [0, 1]."""
    if text is None:
        return None
    try:
        vals = [float(v) for v in text.split(",")]
    except ValueError:
        vals = []
    if len(vals) not in (1, 2) or not all(0.0 <= v <= 1.0 for v in vals):
        raise UsageError("namo-edu scenario", "--jitter",
                         f"must be an amplitude A or x,y fractions, each in [0, 1], got {text!r}")
    return vals[0] if len(vals) == 1 else (vals[0], vals[1])


def _floats(text: str, option: str, n: int) -> list[float]:
    try:
        vals = [float(v) for v in text.split(",")]
    except ValueError:
        raise UsageError("namo-edu", option, f"must be {n} comma-separated numbers, got {text!r}") from None
    if len(vals) != n:
        raise UsageError("namo-edu", option, f"must be {n} comma-separated numbers, got {text!r}")
    return vals


def _parse_steps(text: str | None, n: int) -> list[int] | None:
    """``--steps`` as 0-based indices: "5", "3:9" or "1,4,7", counted from 1 like the header."""
    if text is None:
        return None
    try:
        if ":" in text:
            a, b = text.split(":", 1)
            first, last = int(a) if a else 1, int(b) if b else n
            out = list(range(first - 1, last))
        else:
            out = [int(x) - 1 for x in text.split(",") if x.strip()]
    except ValueError:
        raise UsageError("--steps", "", f"{text!r} is not a step, a list a,b,c or a range a:b") from None
    bad = [k + 1 for k in out if not 0 <= k < n]
    if bad or not out:
        raise UsageError("--steps", "", f"steps run from 1 to {n}, not {bad[0] if bad else text!r}")
    return out


def cmd_export(args: argparse.Namespace) -> int:
    """Export a saved trace's step-through: an offline HTML player, a GIF, or PNGs.

    Parameters
    ----------
    args
        The parsed options: ``trace`` (a file from ``namo-edu plan --trace``), ``explorer``
        (``search``, ``rrt``, ``placement`` or ``idbfs``; by default ``rrt`` for the rrt
        planner's traces, else ``search``), ``steps`` and ``output`` (``.html``, ``.gif``, or
        a folder for one PNG per step with ``steps.txt``, the narration of each).

    Returns
    -------
    int
        :data:`EXIT_OK`.

    Raises
    ------
    NamoError
        For an unreadable trace, an explorer that does not fit it, or bad steps.
    """
    from .trace import SearchTrace
    from .widgets import IDBFSExplorer, PlacementExplorer, RRTExplorer, SearchTreeExplorer

    trace = SearchTrace.load(args.trace)
    if trace.scene is None:
        raise UsageError(args.trace, "scene", "the trace holds no scene (saved by an older version?)")
    kind = args.explorer or ("rrt" if trace.planner == "rrt" else "search")
    makers: dict[str, Callable[[SearchTrace], Any]] = {
        "search": SearchTreeExplorer, "rrt": RRTExplorer, "placement": PlacementExplorer,
        "idbfs": IDBFSExplorer}
    try:
        explorer = makers[kind](trace)
    except ValueError as exc:
        raise UsageError(args.trace, "--explorer", f"{kind}: {exc}") from None
    steps = _parse_steps(args.steps, explorer.n_steps)
    out = Path(args.output)
    try:
        if out.suffix.lower() == ".html":
            explorer.to_html(out, steps, title=f"{trace.scenario}: {trace.planner} planner")
        elif out.suffix.lower() == ".gif":
            explorer.save_gif(out, steps)
        elif out.suffix:
            raise UsageError(str(out), "-o", "must end in .html or .gif, or be a folder for PNGs")
        else:
            explorer.save_pngs(out, steps)
    except OSError as exc:
        raise UsageError(str(out), "-o", f"cannot write ({exc.strerror or exc})") from None
    shown = len(steps) if steps is not None else explorer.n_steps
    print(f"wrote {out} ({shown} steps of the {kind} explorer)")
    return EXIT_OK


def cmd_notebooks(args: argparse.Namespace) -> int:
    """Copy the tutorial notebooks into a folder, to open in Jupyter (:func:`namo_edu.course.copy_notebooks`).

    Parameters
    ----------
    args
        The parsed options: ``folder`` and ``force`` (also overwrite copies the learner changed).

    Returns
    -------
    int
        :data:`EXIT_OK`; a changed copy without ``--force`` is bad input (exit code 2).
    """
    from .course import copy_notebooks

    print(copy_notebooks(args.folder, force=args.force).summary())
    return EXIT_OK


def build_parser() -> argparse.ArgumentParser:
    """The ``namo-edu`` argument parser, one sub-command per ``cmd_*`` function.

    Returns
    -------
    argparse.ArgumentParser
        A parser whose errors are one line and exit code 2; the parsed namespace's
        ``func`` is the command to run.

    Examples
    --------
    >>> args = build_parser().parse_args(["plan", "scene.json", "-o", "plan.json"])
    >>> args.planner, args.seed, args.max_level, args.func.__name__
    ('straight', 0, 3, 'cmd_plan')
    """
    p = _Parser(prog="namo-edu", description="Joint path and push planning among movable obstacles.")
    p.add_argument("--version", action="version", version=f"namo-edu {__version__}")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)
    _add_scenario_and_push(sub)
    _add_plan(sub)
    _add_tables(sub)
    _add_checks_and_pictures(sub)
    return p


def _add_scenario_and_push(sub: argparse._SubParsersAction[_Parser]) -> None:
    """The ``scenario`` and ``push`` sub-commands."""
    from .readings import DEFAULT

    sc = sub.add_parser("scenario", help="write a paper room (or a teaching scene) as a scenario file")
    sc.add_argument("--clutter", type=float, default=0.37, help="object area / room area (0.37 or 37)")
    sc.add_argument("--seed", type=int, default=0)
    add_reading_options(sc, ("layout", "start_goal"))
    sc.set_defaults(layout=DEFAULT.layout, start_goal=DEFAULT.start_goal)  # a file records no reading
    sc.add_argument("--jitter", help="amplitude A (x and y) or x,y, fractions of the cell slack "
                    "(default: grid 0.5,0; jittered 0.5)")
    sc.add_argument("--rotation", type=float, default=0.0, help="max random rotation (rad)")
    sc.add_argument("--scene", choices=("fig3", "fig4", "level3"), help="a teaching scene instead")
    sc.add_argument("-o", "--output", required=True)
    sc.set_defaults(func=cmd_scenario)

    pu = sub.add_parser("push", help="simulate one push and write a push file")
    pu.add_argument("scenario")
    pu.add_argument("--object", required=True)
    pu.add_argument("--angle", type=float, required=True, help="push direction φ (rad)")
    add_reading_options(pu, ("contact", "push_cap"))
    pu.add_argument("--distance", type=float, help="push distance cap (cm); same as --push-cap CM")
    pu.add_argument("-o", "--output", required=True)
    pu.set_defaults(func=cmd_push)


def _add_plan(sub: argparse._SubParsersAction[_Parser]) -> None:
    """The ``plan`` sub-command: the planner, its search settings and the reading."""
    from .readings import DEFAULT, for_plan_files

    pl = sub.add_parser("plan", help="plan a path and its pushes; write a plan file")
    pl.add_argument("scenario")
    pl.add_argument("--planner", default="straight", help="rrt, straight or mincol")
    pl.add_argument("--seed", type=int, default=0)
    pl.add_argument("-o", "--output", required=True)
    pl.add_argument("--trace", help="also write the search trace (JSON)")
    pl.add_argument("--time-limit", type=float, default=120.0, help="seconds (default 120)")
    pl.add_argument("--max-level", type=int, default=3, help="L_max, the deepest level (default 3)")
    pl.add_argument("--samples", type=int, default=20, help="footprint samples per IDBFS depth")
    pl.add_argument("--directions", type=int, default=24, help="push directions (default 24)")
    pl.add_argument("--pushes-per-object", type=int, help="k (default: objects on the path)")
    pl.add_argument("--max-pushes", type=int, default=500_000, help="budget of simulated pushes")
    pl.add_argument("--push-distance", type=float, help="cap of one push (cm); same as --push-cap CM")
    pl.add_argument("--rrt-iterations", type=int, default=1500, help="RRT-Connect iterations per attempt")
    pl.add_argument("--rrt-attempt-time", type=float, default=30.0,
                    help="seconds per shrink attempt (a safety net; attempts end by iterations)")
    pl.add_argument("--no-shrink", action="store_true", help="mincol without the shrinking loop")
    add_reading_options(pl, PLAN_SWITCHES, for_plan_files(DEFAULT))
    pl.set_defaults(func=cmd_plan)


def _add_tables(sub: argparse._SubParsersAction[_Parser]) -> None:
    """The ``table`` and ``readings`` sub-commands (Table I, Sec. V)."""
    ta = sub.add_parser("table", help="reproduce the paper's Table I (resumable)")
    _add_run_options(ta, "paper: 10")
    ta.add_argument("--ablations", help="also run: no-level2,no-shrink,no-idbfs")
    ta.add_argument("--quick", action="store_true", help="2 trials at 18 and 43 %% with small settings")
    add_reading_options(ta, ALL_SWITCHES)
    ta.add_argument("-o", "--output", default="results", help="output folder (default results/)")
    ta.set_defaults(func=cmd_table)

    rd = sub.add_parser("readings", help="Table I under each reading of the paper's open points "
                        "(design §1.1), resumable")
    rd.add_argument("-o", "--output", required=True, help="output folder")
    rd.add_argument("--readings", help="comma-separated names of the readings to run (default: the base "
                    "and every switch flipped alone: default,contact=stop,…)")
    _add_run_options(rd, "default 10")
    add_reading_options(rd, ALL_SWITCHES)
    rd.set_defaults(func=cmd_readings)


def _add_checks_and_pictures(sub: argparse._SubParsersAction[_Parser]) -> None:
    """The ``validate``, ``show``, ``export``, ``demo`` and ``notebooks`` sub-commands."""
    va = sub.add_parser("validate", help="re-check a plan file independently")
    va.add_argument("scenario")
    va.add_argument("plan")
    va.set_defaults(func=cmd_validate)

    sh = sub.add_parser("show", help="draw a scenario (PNG) or a push (PNG or GIF)")
    sh.add_argument("scenario")
    sh.add_argument("push_file", nargs="?", help="a push file (namo-edu push) or a plan file")
    sh.add_argument("-o", "--output", required=True, help="picture.png or push.gif")
    sh.set_defaults(func=cmd_show)

    ex = sub.add_parser("export", help="a saved trace as an offline HTML player, a GIF or PNGs")
    ex.add_argument("trace", help="a trace file (namo-edu plan --trace)")
    ex.add_argument("--explorer", choices=("search", "rrt", "placement", "idbfs"))
    ex.add_argument("--steps", help="which steps, counted from 1: 5, 3:9 or 1,4,7 (default all)")
    ex.add_argument("-o", "--output", required=True, help="player.html, steps.gif, or a folder")
    ex.set_defaults(func=cmd_export)

    de = sub.add_parser("demo", help="the paper room at 37 %%: one push, as demo.png and demo.gif")
    de.add_argument("-o", "--output", default=".", help="folder for demo.png and demo.gif")
    de.add_argument("--seed", type=int, default=0)
    de.set_defaults(func=cmd_demo)

    nb = sub.add_parser("notebooks", help="copy the tutorial notebooks into a folder, to open in Jupyter")
    nb.add_argument("folder", help="where to put them (created if missing)")
    nb.add_argument("--force", action="store_true", help="also overwrite copies you have changed")
    nb.set_defaults(func=cmd_notebooks)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``namo-edu`` command line (design §4.3).

    Parameters
    ----------
    argv
        The arguments after the program name; ``sys.argv[1:]`` if None.

    Returns
    -------
    int
        The exit code: 0 success; 1 no plan found or validation failed; 2 bad input, with
        one line on stderr naming the file, the field and what is wrong; 130 interrupted.

    Examples
    --------
    >>> main(["validate", "no-such-scene.json", "plan.json"])  # stderr: "... no such file"
    2
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    func: Callable[[argparse.Namespace], int] = args.func
    try:
        return func(args)
    except NamoError as exc:
        print(f"namo-edu {args.command}: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print(f"namo-edu {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    raise SystemExit(main())
