"""Exercises a learner implements and checks: one rule of the paper's algorithms each.

Each exercise names one rule the package implements — the push termination test, the
overlap map of the placement heuristic, the Level 1 and Level 2 expansions, the sub-goal
test, the shrink ladder. A learner asks for its stub, writes the function, and checks it::

    from namo_edu import exercises
    print(exercises.stub("subgoal_test"))      # the signature and docstring to fill in
    report = exercises.check("subgoal_test", my_subgoal_test)
    report.passed, report.message

:func:`check` runs the learner's function and the reference on named scenes (Fig. 3,
Fig. 4, the Level 3 scene, paper rooms) and reports the first difference in words. The
hook, :func:`runs`, plans or computes with the learner's function in place of the
package's, so that an explorer can step through the learner's own run beside the
reference's (``namo_edu.widgets.exercise_explorer``).

Examples
--------
>>> names()[:2]
['push_termination', 'overlap_map']
>>> check("shrink_ladder", lambda min_area=0.05, factor=0.9: [1.0, 0.0]).passed
False
>>> check("shrink_ladder", reference("shrink_ladder")).message
'✓ shrink_ladder: your function agrees with the reference on 6 cases'
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from functools import cache
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .model import NamoError, Pose, Push, PushOutcome, Scenario, WorldState
from .physics import push_termination
from .placement import OverlapMaps, correlate, occupancy_grid, overlap_maps, path_mask
from .planners import PlanResult, Rules, plan
from .push_search import PushView, TaskView, level1_step, level2_step, subgoal_test
from .rrt import shrink_scales
from .scenarios import fig3_scene, fig4_scene, level3_scene, paper_room

Fn = Callable[..., Any]


class ExerciseError(NamoError):
    """An unknown exercise name."""


@dataclass(frozen=True)
class Report:
    """The result of :func:`check`.

    Parameters
    ----------
    exercise
        The exercise's name.
    passed
        True when the learner's function agreed with the reference on every case.
    message
        What was checked, or the first difference in words.
    cases
        How many cases were compared (up to and including the first difference).
    """

    exercise: str
    passed: bool
    message: str
    cases: int

    def _repr_markdown_(self) -> str:
        return self.message


@dataclass(frozen=True)
class Exercise:
    """One exercise: its rule, where the paper states it, its stub, reference and checker.

    Parameters
    ----------
    name
        The exercise's name (:func:`names`).
    title
        The rule, in a few words.
    section
        The paper's section that states it.
    notebook
        The notebook that teaches it.
    stub
        The source a learner starts from: signature, docstring, ``raise NotImplementedError``.
    reference
        The package's own function.
    cases
        ``cases(fn)`` yields ``(description, yours, reference)`` triples, running ``fn``
        and the reference on the exercise's named scenes; a checker stops at the first pair
        that differ.
    same
        ``same(yours, reference)``: whether a learner's answer agrees with the reference's.
    differ
        ``differ(yours, reference)``: how the two answers differ, in words, for the message.
    """

    name: str
    title: str
    section: str
    notebook: str
    stub: str
    reference: Fn
    cases: Callable[[Fn], Iterator[tuple[str, Any, Any]]]
    same: Callable[[Any, Any], bool]
    differ: Callable[[Any, Any], str]


def _fast() -> bool:
    return os.environ.get("NAMO_EDU_FAST", "0") == "1"


def _plain(describe: Callable[[Any], str]) -> Callable[[Any, Any], str]:
    """A ``differ`` that states both answers."""
    return lambda yours, ref: f"yours gives {describe(yours)}, the reference {describe(ref)}"


# ---------------------------------------------------------------------------- scenes


@cache
def _scenes() -> tuple[tuple[str, Scenario], ...]:
    """The named scenes every checker runs on: Fig. 3, Fig. 4, the Level 3 scene, paper rooms."""
    named = [("Fig. 3", fig3_scene()), ("Fig. 4", fig4_scene()), ("the Level 3 scene", level3_scene())]
    seeds = (1,) if _fast() else (1, 2, 3)
    named += [(f"the 43 % paper room, seed {s}", paper_room(0.43, s)) for s in seeds]
    return tuple(named)


# ---------------------------------------------------------------------------- push termination

PUSH_TERMINATION_STUB = '''\
def push_termination(hit, touched, clear, at_cap):
    """Which termination rule ends the push now (paper Sec. IV-B)? None: it goes on.

    Asked after every simulation step of a push:
      hit     -- the pushed object (or the pusher) collided with a wall or an object that
                 cannot be pushed                                  -> rule (1), "blocked"
      touched -- contact rule "stop": the pushed object set another object moving
                                                                   -> "blocked" too
      clear   -- the pushed object no longer overlaps the region to clear
                                                                   -> rule (2), "cleared"
      at_cap  -- the pusher has travelled the push's distance cap  -> rule (3), "capped"
    When several hold, the first in this order wins.
    Return "blocked", "cleared", "capped" or None.
    """
    raise NotImplementedError
'''


def _push_cases(scene: Scenario) -> Iterator[tuple[str, WorldState, Push, Any]]:
    """Pushes of the first three movable objects in four directions, with two regions each:
    a 0.6 cm margin around the object (rule 2 can end it) and the whole room (it cannot)."""
    import shapely

    state = scene.initial_state()
    room = shapely.box(*scene.room)
    polygons = dict(zip((o.name for o in scene.obstacles), scene.polygons(state), strict=True))
    movable = [o.name for o in scene.obstacles if o.movable][:3]
    for name in movable:
        poly = shapely.Polygon(polygons[name])
        for deg in (0, 90, 180, 270):
            for label, region, cap in (("0.6 cm around it", poly.buffer(0.6), 10.0),
                                       ("the whole room, cap 2 cm", room, 2.0)):
                push = Push(name, math.radians(deg), cap)
                yield f"push {name} at {deg}° (region: {label})", state, push, region


_SIGNALS = ("it hit a wall or a fixed object", "it touched another object (rule stop)",
            "it left the region", "the pusher reached the cap")


def _termination_cases(fn: Fn) -> Iterator[tuple[str, Any, Any]]:
    from .physics import PhysicsSettings, World

    for bits in range(16):  # every situation first: the order of the rules decides some
        signals = tuple(bool(bits >> i & 1) for i in range(4))
        said = "; ".join(w for w, on in zip(_SIGNALS, signals, strict=True) if on) or "none of the four"
        yield f"after a step where {said}", fn(*signals), push_termination(*signals)
    for where, scene in _scenes()[:3]:
        for contact in ("chain", "stop"):
            settings = PhysicsSettings(contact=contact)
            yours, ref = World(scene, settings, termination_fn=fn), World(scene, settings)
            for what, state, push, region in _push_cases(scene):
                rule = "" if contact == "chain" else ", contact rule stop"
                yield (f"{where}, {what}{rule}", _outcome(yours.simulate_push(state, push, region)),
                       _outcome(ref.simulate_push(state, push, region)))


def _outcome(out: PushOutcome) -> tuple[str, float, str | None]:
    return out.status, round(out.distance, 9), out.blocking


def _describe_outcome(o: Any) -> str:
    if not isinstance(o, tuple):  # one step's answer
        return repr(o)
    status, distance, blocking = o
    return f"{status} after {distance:.2f} cm" + (f" (blocking object: {blocking})" if blocking else "")


# ---------------------------------------------------------------------------- overlap map

OVERLAP_MAP_STUB = '''\
def overlap_map(grid, mask):
    """The overlap map of the placement heuristic (paper Sec. IV-A): grid ⊛ mask.

    grid -- 2-D numpy array, 1 where a cell is occupied by an object, else 0
    mask -- 2-D numpy array, odd height 2h+1 and width 2w+1: 1 on the straight path's cells,
            the path centred on the middle cell (h, w)
    Return an array of grid's shape whose cell (i, j) counts the occupied cells under the
    mask centred on (i, j):  sum over u = -h..h, v = -w..w of
    grid[i + u, j + v] * mask[u + h, v + w], cells outside the grid counting 0.
    """
    raise NotImplementedError
'''


def _overlap_cases(fn: Fn) -> Iterator[tuple[str, Any, Any]]:
    for where, scene in _scenes()[:3]:
        grid = occupancy_grid(scene, scene.initial_state(), 0.5)
        for deg in (0, 30, -60):
            mask = path_mask(scene.path, math.radians(deg), 0.5)
            yield (f"{where}, the path at {deg}° (0.5 cm cells)", np.asarray(fn(grid.copy(), mask.copy())),
                   correlate(grid, mask))


def _same_map(a: NDArray[np.float64], b: NDArray[np.float64]) -> bool:
    return a.shape == b.shape and bool(np.allclose(a, b, atol=1e-6))


def _differ_map(a: NDArray[np.float64], b: NDArray[np.float64]) -> str:
    if a.shape != b.shape:
        return f"yours has shape {a.shape}, the reference {b.shape} (the grid's shape)"
    i, j = (int(v) for v in np.argwhere(~np.isclose(a, b, atol=1e-6))[0])
    return f"at cell (row {i}, column {j}) yours counts {a[i, j]:g}, the reference {b[i, j]:g}"


# ---------------------------------------------------------------------------- sub-goal test

SUBGOAL_TEST_STUB = '''\
def subgoal_test(before, after):
    """Has this push solved the sub-goal (paper Sec. IV-C)?

    before -- the names of the objects on the footprint when the sub-goal was set
    after  -- the names of the objects on the footprint after the push
    Return True when the sub-goal is met.
    """
    raise NotImplementedError
'''


def _subgoal_pairs() -> Iterator[tuple[str, tuple[str, ...], tuple[str, ...]]]:
    """(description, before, after) of every top-level push that cleared its object."""
    for where, scene in _scenes():
        trace = plan(scene, "straight", 0).trace
        roots = {n.id: n for n in trace.nodes if n.parent is None}
        for n in trace.nodes:
            if n.status == "cleared" and n.result in ("solved", "failed") and n.parent is not None:
                root = n
                while root.parent is not None:
                    root = trace.nodes[root.parent]
                before = roots[root.id].overlap_before
                deg = math.degrees(n.angle or 0.0)
                what = f"{where}, sub-goal {n.subgoal}: push {n.object} at {deg:.0f}° moved it off"
                yield what, tuple(before), tuple(n.overlap_after)


#: Situations a search meets, in words: (what happened, before, after).
_SUBGOAL_SITUATIONS: tuple[tuple[str, tuple[str, ...], tuple[str, ...]], ...] = (
    ("the push took o13 off the footprint", ("o11", "o13"), ("o11",)),
    ("the push took o13 off but pushed o12 onto the footprint", ("o11", "o13"), ("o11", "o12")),
    ("the push took the last object off", ("o13",), ()),
    ("the push took o13 off and o11 with it", ("o11", "o13"), ()),
    ("the push moved o13 along the footprint, still on it", ("o13",), ("o13",)),
    ("the push took o13 off but pushed o12 and o14 onto the footprint", ("o13",), ("o12", "o14")),
)


def _subgoal_cases(fn: Fn) -> Iterator[tuple[str, Any, Any]]:
    for what, before, after in _SUBGOAL_SITUATIONS:
        on = f"before: {', '.join(before)}; after: {', '.join(after) or 'none'}"
        yield f"{what} ({on})", bool(fn(before, after)), subgoal_test(before, after)
    for what, before, after in _subgoal_pairs():
        on = f"before: {', '.join(before) or 'none'}; after: {', '.join(after) or 'none'}"
        yield f"{what} ({on})", bool(fn(before, after)), subgoal_test(before, after)


# ---------------------------------------------------------------------------- shrink ladder

SHRINK_LADDER_STUB = '''\
def shrink_ladder(min_area=0.05, factor=0.9):
    """The side scales of the shrinking footprint (paper Sec. IV-A), largest first.

    Each shrink step multiplies the body's AREA by `factor` (A_n = 0.9 A_(n-1)); a scale
    multiplies both sides of the body. Start at the full size (area 1), go on while the area
    is at least `min_area`, and end with 0.0 (the point robot).
    Return the list of side scales.
    """
    raise NotImplementedError
'''

_LADDERS = ((0.05, 0.9), (0.7, 0.9), (0.5, 0.8), (1.0, 0.9), (0.2, 0.5), (0.9, 0.95))


def _ladder_cases(fn: Fn) -> Iterator[tuple[str, Any, Any]]:
    for min_area, factor in _LADDERS:
        yours = [float(s) for s in fn(min_area=min_area, factor=factor)]
        yield f"min_area={min_area}, factor={factor}", yours, shrink_scales(min_area=min_area, factor=factor)


def _same_ladder(a: list[float], b: list[float]) -> bool:
    return len(a) == len(b) and all(math.isclose(x, y, abs_tol=1e-9) for x, y in zip(a, b, strict=True))


def _differ_ladder(a: list[float], b: list[float]) -> str:
    for k, (x, y) in enumerate(zip(a, b, strict=False)):
        if not math.isclose(x, y, abs_tol=1e-9):
            hint = " — a shrink step scales the area by the factor, so each side by its square root" \
                if math.isclose(x, y * y, abs_tol=1e-9) else ""
            return f"rung {k}: yours {x:.4f}, the reference {y:.4f}{hint}"
    return f"yours has {len(a)} rungs, the reference {len(b)} (the last is 0.0, the point robot)"


# ---------------------------------------------------------------------------- Level 1 and Level 2

LEVEL1_STUB = '''\
def level1_expansion(push):
    """Level 1 (paper Sec. IV-B): what does one push of the sub-goal object lead to?

    push.status      -- "cleared" (it left the footprint, rule 2), "blocked" (rule 1),
                        "capped" or "infeasible"
    push.subgoal_met -- the sub-goal test on the footprint after the push
    push.blocking    -- the blocking object it met ("o14", "wall") or None
    push.pushable    -- whether push.blocking is a movable object
    push.level       -- 1 here; push.depth_limit -- the IDBFS depth (the deepest level allowed)
    Return "solved" (the sub-goal is solved by this push), ("push", name) (queue the blocking
    object `name` for Level 2: the search pushes it out of the region this push would sweep),
    or None (nothing: the search tries the next direction).
    """
    raise NotImplementedError
'''

LEVEL2_STUB = '''\
def level2_expansion(task, push, sweep):
    """Level k >= 2 (paper Sec. IV-B, means-end): what does a push of a blocking object lead to?

    task  -- the task pushed: task.object, task.region (the region it must leave), task.start
             (the state it was pushed from), task.stack (the (object, region) pairs above it in
             the chain, the one it blocked last), task.level
    push  -- the push: push.status, push.blocking, push.pushable, push.state (the state after
             it), push.level, push.depth_limit
    sweep -- sweep() gives the region task.object would sweep along this push's direction
    Return ("front", TaskView(object, region, start, stack, level)) to retry a task at the
    front of the queue, ("back", TaskView(...)) to queue one at the back, or None.
    (from namo_edu.push_search import TaskView)
    """
    raise NotImplementedError
'''


@cache
def _level_calls() -> tuple[list[tuple[str, PushView, Any]], list[tuple[str, TaskView, PushView, Any, Any]]]:
    """Every call of the Level 1 and Level 2 rules in the reference's searches of the scenes."""
    level1: list[tuple[str, PushView, Any]] = []
    level2: list[tuple[str, TaskView, PushView, Any, Any]] = []
    for where, scene in _scenes():
        def rec1(push: PushView, where: str = where) -> Any:
            level1.append((where, push, out := level1_step(push)))
            return out

        def rec2(task: TaskView, push: PushView, sweep: Any, where: str = where) -> Any:
            level2.append((where, task, push, sweep, out := level2_step(task, push, sweep)))
            return out

        plan(scene, "straight", 0, rules=Rules(level1_expansion=rec1, level2_expansion=rec2))
    return level1, level2


def _push_words(push: PushView) -> str:
    movable = "" if push.pushable else ", not movable"
    met = f" (blocking object: {push.blocking}{movable})" if push.blocking else ""
    return (f"{push.object} pushed at {math.degrees(push.angle):.0f}° ended {push.status}{met}, "
            f"Level {push.level} of IDBFS depth {push.depth_limit}")


def _level1_situations() -> Iterator[PushView]:
    """Pushes of the sub-goal o13 in every situation the rule must tell apart."""
    state = fig3_scene().initial_state()
    for status, blocking, pushable in (("cleared", None, False), ("blocked", "o14", True),
                                       ("blocked", "wall", False), ("blocked", "shelf1", False),
                                       ("capped", None, False), ("infeasible", None, False)):
        for met in (True, False):
            for level, limit in ((1, 1), (1, 3)):
                yield PushView("o13", 0.0, status, blocking, pushable, met, level, limit, state)


def _level1_cases(fn: Fn) -> Iterator[tuple[str, Any, Any]]:
    for push in _level1_situations():
        test = "holds" if push.subgoal_met else "fails"
        yield f"{_push_words(push)}, the sub-goal test {test}", fn(push), level1_step(push)
    for where, push, ref in _level_calls()[0]:
        test = "holds" if push.subgoal_met else "fails"
        yield f"{where}: {_push_words(push)}, the sub-goal test {test}", fn(push), ref


def _level1_words(answer: Any) -> str:
    if answer == "solved":
        return "'solved'"
    if isinstance(answer, tuple) and len(answer) == 2:
        return f"('push', {answer[1]!r}): {answer[1]} queued for Level 2"
    return "None (the next direction)" if answer is None else repr(answer)


#: The region id the synthetic situations' ``sweep()`` gives (no footprint has it).
_SWEEP = 99


def _level2_situations() -> Iterator[tuple[TaskView, PushView]]:
    """Pushes of the blocking object o14 (Level 2, blocking o13 on footprint 0) in every
    situation the rule must tell apart; o14's region is 1, the region o13 would sweep."""
    before = fig4_scene().initial_state()
    after = before.replace({1: Pose(12.0, 5.8)})
    task = TaskView("o14", 1, before, (("o13", 0),), 2)
    for status, blocking, pushable in (("cleared", None, False), ("blocked", "o15", True),
                                       ("blocked", "wall", False), ("capped", None, False)):
        for limit in (2, 3):
            yield task, PushView("o14", 0.0, status, blocking, pushable, False, 2, limit, after)


def _level2_cases(fn: Fn) -> Iterator[tuple[str, Any, Any]]:
    def sweep() -> int:
        return _SWEEP

    for task, push in _level2_situations():
        what = f"{_push_words(push)}, blocking o13 (o14's region: 1, its sweep along 0°: {_SWEEP})"
        yield what, (task, push, fn(task, push, sweep)), (task, push, level2_step(task, push, sweep))
    for where, task, push, sweep, ref in _level_calls()[1]:
        above = f", blocking {task.stack[-1][0]}" if task.stack else ""
        yield f"{where}: {_push_words(push)}{above}", (task, push, fn(task, push, sweep)), (task, push, ref)


def _task_words(task: TaskView, push: PushView, answer: Any) -> str:
    if answer is None:
        return "None (nothing queued)"
    if not (isinstance(answer, tuple) and len(answer) == 2 and isinstance(answer[1], TaskView)):
        return repr(answer)
    where, t = answer
    start = ("the state after the push" if t.start == push.state else
             "the state before it" if t.start == task.start else "another state")
    region = (f"{task.object}'s own region" if t.region == task.region else
              f"{task.stack[-1][0]}'s region" if task.stack and t.region == task.stack[-1][1] else
              f"region {t.region}")
    above = ", ".join(o for o, _ in t.stack) or "none"
    return (f"{t.object} at the {where} of the queue, to leave {region}, from {start}, Level {t.level} "
            f"(chain above it: {above})")


def _differ_task(yours: Any, ref: Any) -> str:
    task, push, mine = yours
    return f"yours queues {_task_words(task, push, mine)}; the reference {_task_words(task, push, ref[2])}"


# ---------------------------------------------------------------------------- the registry

EXERCISES: dict[str, Exercise] = {e.name: e for e in (
    Exercise("push_termination", "the push termination test", "Sec. IV-B", "01_world_and_push",
             PUSH_TERMINATION_STUB, push_termination, _termination_cases,
             lambda a, b: a == b, _plain(_describe_outcome)),
    Exercise("overlap_map", "the placement heuristic's overlap map", "Sec. IV-A", "02_placement",
             OVERLAP_MAP_STUB, correlate, _overlap_cases, _same_map, _differ_map),
    Exercise("level1_expansion", "the Level 1 expansion", "Sec. IV-B", "03_level1_search",
             LEVEL1_STUB, level1_step, _level1_cases, lambda a, b: a == b,
             lambda a, b: f"yours gives {_level1_words(a)}, the reference {_level1_words(b)}"),
    Exercise("level2_expansion", "the Level 2 expansion: blocker region and retry", "Sec. IV-B",
             "04_level2_search", LEVEL2_STUB, level2_step, _level2_cases, lambda a, b: a[2] == b[2],
             _differ_task),
    Exercise("subgoal_test", "the sub-goal test", "Sec. IV-C", "05_iterative_deepening",
             SUBGOAL_TEST_STUB, subgoal_test, _subgoal_cases, lambda a, b: a == b, _plain(repr)),
    Exercise("shrink_ladder", "the shrink ladder", "Sec. IV-A", "06_shrinking_rrt",
             SHRINK_LADDER_STUB, shrink_scales, _ladder_cases, _same_ladder, _differ_ladder),
)}


def _exercise(name: str) -> Exercise:
    if name not in EXERCISES:
        known = ", ".join(EXERCISES)
        raise ExerciseError("exercises", "name", f"unknown exercise {name!r} (known: {known})")
    return EXERCISES[name]


def names() -> list[str]:
    """The exercises, in the order the notebooks teach them.

    Returns
    -------
    list of str
    """
    return list(EXERCISES)


def stub(name: str) -> str:
    """The function a learner starts from: its signature, docstring and no body.

    Parameters
    ----------
    name
        An exercise (:func:`names`).

    Returns
    -------
    str
        Python source ending in ``raise NotImplementedError``.

    Raises
    ------
    ExerciseError
        For an unknown name.
    """
    return _exercise(name).stub


def reference(name: str) -> Fn:
    """The package's own implementation of an exercise's rule.

    Parameters
    ----------
    name
        An exercise (:func:`names`).

    Returns
    -------
    callable
        With the stub's signature.

    Raises
    ------
    ExerciseError
        For an unknown name.
    """
    return _exercise(name).reference


def check(name: str, fn: Fn) -> Report:
    """Run a learner's function against the reference on the exercise's scenes.

    Parameters
    ----------
    name
        An exercise (:func:`names`).
    fn
        The learner's function, with the stub's signature.

    Returns
    -------
    Report
        ``passed`` and a ``message``: how many cases agreed, or the first difference in
        words (or the exception the function raised, and on which case).

    Raises
    ------
    ExerciseError
        For an unknown name.
    """
    ex = _exercise(name)
    n = 0
    try:
        for n, (what, yours, ref) in enumerate(ex.cases(fn), start=1):
            if not ex.same(yours, ref):
                return Report(name, False, f"✗ {name}: {what}: {ex.differ(yours, ref)}", n)
    except NotImplementedError:
        return Report(name, False, f"✗ {name}: not implemented yet (the stub raises NotImplementedError)", n)
    except Exception as exc:  # the learner's code: say what it raised, never a traceback
        return Report(name, False, f"✗ {name}: your function raised {type(exc).__name__}: {exc} "
                      f"(case {n + 1})", n + 1)
    return Report(name, True, f"✓ {name}: your function agrees with the reference on {n} cases", n)


def runs(name: str, fn: Fn) -> tuple[Any, Any]:
    """The exercise's demonstration run with the learner's function and with the reference.

    ``overlap_map``: the overlap maps of Fig. 3 (:class:`~namo_edu.placement.OverlapMaps`);
    the others plan a scene (:data:`DEMOS`) with the learner's rule in the planner
    (:class:`~namo_edu.planners.Rules`): ``push_termination``, ``level1_expansion`` a
    straight-line plan of Fig. 4 (it needs Level 2); ``level2_expansion`` one of the Level 3
    scene; ``subgoal_test`` one of Fig. 3; ``shrink_ladder`` a small minimal collision plan
    of Fig. 3.

    Parameters
    ----------
    name
        An exercise (:func:`names`).
    fn
        The learner's function.

    Returns
    -------
    tuple
        (the learner's run, the reference's run).

    Raises
    ------
    ExerciseError
        For an unknown name.
    """
    _exercise(name)
    if name == "overlap_map":
        scene = fig3_scene()
        return overlap_maps(scene, convolve_fn=fn), overlap_maps(scene)
    make, planner, options = DEMOS[name]
    mine = plan(make(), planner, 0, rules=Rules(**{name: fn}), **options)
    return mine, plan(make(), planner, 0, **options)


#: The demonstration run of each planning exercise: (scene, planner, search settings).
DEMOS: dict[str, tuple[Callable[[], Scenario], str, dict[str, Any]]] = {
    "push_termination": (fig4_scene, "straight", {"time_limit": 10.0}),
    "level1_expansion": (fig4_scene, "straight", {"time_limit": 10.0}),
    "level2_expansion": (level3_scene, "straight", {"time_limit": 10.0}),
    "subgoal_test": (fig3_scene, "straight", {"time_limit": 10.0}),
    "shrink_ladder": (fig3_scene, "mincol", {"samples": 2, "max_level": 1, "time_limit": 20.0}),
}


__all__ = ["DEMOS", "EXERCISES", "Exercise", "ExerciseError", "OverlapMaps", "PlanResult", "Report", "check",
           "names", "reference", "runs", "stub"]
