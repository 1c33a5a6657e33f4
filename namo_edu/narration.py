"""What each step of a search trace means, in words: headers, narration, queue, markers.

The step texts are pure functions of a :class:`~namo_edu.trace.SearchTrace` and a cursor
(an event index); nothing here imports matplotlib, ipywidgets or pymunk. The explorers
in :mod:`namo_edu.widgets` show these texts beside the pictures of :mod:`namo_edu.views`,
and the same sentences are the alt text of every exported step.

The last section holds what the notebooks' worked answers count from a run:
:func:`subgoal_searches` (each sub-goal's search in each footprint sample),
:func:`push_tally` (how a set of pushes ended), :func:`against_walls` (which objects a
push left against a wall or a fixed object: what stopped a rule (1) push need not be its
blocking object) and :func:`corridor_overlap` (what a robot-wide band along a cleared
corridor still overlaps).

The words are the paper's: footprint, sub-goal, Level 1 / Level 2, blocking object,
shrink step, IDBFS depth (Sec. IV).

Examples
--------
>>> from namo_edu.scenarios import fig4_scene
>>> from namo_edu.planners import plan
>>> trace = plan(fig4_scene(), "straight", seed=0).trace
>>> k = next(trace.steps("blocker"))
>>> narrate(trace, k)
'Blocking object: o14 blocked o13 (node n6).'
>>> step_info(trace, k).header
'IDBFS depth 1 · sample 10 · sub-goal o13 · Level 1 · step 55/198'
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

from .events import (
    BlockerFound,
    DepthRaised,
    Event,
    FootprintSampled,
    LevelEntered,
    NodeExpanded,
    PlanFinished,
    Pruned,
    PushSimulated,
    ShrinkStep,
    SubgoalFailed,
    SubgoalSolved,
    SubgoalStarted,
    TaskQueued,
)
from .model import Scenario, WorldState
from .trace import SearchTrace, TraceNode

if TYPE_CHECKING:
    from .planners import PlanResult

#: Timeline markers: event kind → (label, symbol). A ``level`` marker is only shown when
#: the search goes past Level 1; ``plan`` only when a plan was found.
MARKERS: dict[str, tuple[str, str]] = {
    "depth": ("IDBFS depth raised", "▮"),
    "blocker": ("blocking object found", "⊣"),
    "level": ("level raised", "▲"),
    "solved": ("sub-goal solved", "✓"),
    "shrink": ("shrink step", "▽"),
    "plan": ("plan found", "★"),
}

#: How a node's outcome is shown: tag text and icon (colour is added by the views).
OUTCOMES: dict[str, tuple[str, str]] = {
    "root": ("sub-goal", "◎"),
    "solved": ("sub-goal solved", "✓"),
    "subgoal": ("moved out of the way", "↷"),
    "blocked": ("blocked", "⊣"),
    "infeasible": ("infeasible", "✗"),
    "capped": ("distance cap", "⋯"),
    "failed": ("not enough", "○"),
}

#: What ended a push of each :attr:`~namo_edu.model.PushOutcome.status` (Sec. IV-B; rule 3
#: is the package's distance cap, design §1).
TERMINATION: dict[str, str] = {
    "cleared": "termination rule (2): the object left the region to clear",
    "blocked": "termination rule (1): an object hit a wall or an object that cannot be pushed",
    "capped": "rule (3): the pusher travelled the distance cap before rule (1) or (2) held",
    "infeasible": "nothing ended it: the pusher could not be placed, so the push never started",
}



def deg(angle: float | None) -> str:
    """An angle in whole degrees in [0, 360), e.g. ``deg(math.pi / 2) == '90°'``.

    Parameters
    ----------
    angle
        Radians, or None.

    Returns
    -------
    str
        ``"90°"``, or ``"?"`` for None.

    Examples
    --------
    >>> deg(-math.pi / 2)
    '270°'
    """
    if angle is None:
        return "?"
    return f"{round(math.degrees(angle)) % 360}°"


def blocker_words(blocking: str | None) -> str:
    """A blocking object in words: its name, or ``"a wall or a fixed object"`` for ``"wall"``.

    Parameters
    ----------
    blocking
        A :attr:`~namo_edu.model.PushOutcome.blocking` value.

    Returns
    -------
    str

    Examples
    --------
    >>> blocker_words("wall"), blocker_words("o14")
    ('a wall or a fixed object', 'o14')
    """
    return "a wall or a fixed object" if blocking == "wall" else str(blocking)


def outcome_of(node: TraceNode) -> str:
    """The key of :data:`OUTCOMES` a node is shown with.

    Parameters
    ----------
    node
        A trace node.

    Returns
    -------
    str
        ``root``, ``solved``, ``subgoal`` (a Level-2 push that moved its object out of the
        way), ``blocked``, ``infeasible``, ``capped`` or ``failed`` (the push ran but did
        not solve anything, e.g. it left the region without lowering the overlap count).
    """
    if node.status == "root":
        return "root"
    if node.result in ("solved", "subgoal"):
        return node.result
    if node.status in ("blocked", "infeasible", "capped"):
        return node.status
    return "failed"


def node_label(node: TraceNode) -> str:
    """A short label: ``"n6 · L1 · o13 90° ⊣ o14"``.

    Parameters
    ----------
    node
        A trace node.

    Returns
    -------
    str
        Id, level, object and angle, the outcome icon and, if any, the blocking object.
    """
    if node.status == "root":
        return f"n{node.id} · sub-goal {node.subgoal}"
    icon = OUTCOMES[outcome_of(node)][1]
    tail = ""
    if node.blocking and node.status == "blocked":
        tail = f" {node.blocking}"
    elif node.blocking:
        tail = f" (touched {node.blocking})"
    return f"n{node.id} · L{node.level} · {node.object} {deg(node.angle)} {icon}{tail}"


@dataclass(frozen=True, slots=True)
class QueueItem:
    """One entry of the BFS queue: push ``object`` from the state after ``node``.

    Parameters
    ----------
    node : int
        The node whose resulting state the task starts from.
    object : str
        The object to push.
    level : int
        The level of the pushes.
    """

    node: int
    object: str
    level: int

    def label(self) -> str:
        """The chip text, e.g. ``"o14 after n6 (L2)"``."""
        return f"{self.object} after n{self.node} (L{self.level})"


def queue_items(trace: SearchTrace, step: int) -> list[QueueItem]:
    """The BFS queue after the event at ``step``, front first (Sec. IV-C).

    Parameters
    ----------
    trace
        The trace.
    step
        An event index.

    Returns
    -------
    list of QueueItem
        Retries of a Level-1 object after its blocker moved go to the front, new Level-k
        tasks to the back, exactly as the search did.
    """
    return [QueueItem(*task) for task in trace.queue_tasks_at(step)]


def _context(trace: SearchTrace, step: int) -> dict[str, object]:
    """IDBFS depth, sample, sub-goal and level in force at ``step``."""
    ctx: dict[str, object] = {}
    for ev in trace.events[: step + 1]:
        d = ev.data
        if ev.kind == "depth":
            ctx = {"depth": d["depth"]}
        elif ev.kind == "placement":
            ctx = {"depth": ctx.get("depth"), "sample": d["index"]}
        elif ev.kind == "shrink":
            ctx["sample"] = d["sample"]
            ctx["scale"] = d["scale"]
        elif ev.kind == "subgoal":
            ctx["subgoal"] = d["object"]
            ctx.pop("level", None)
        elif ev.kind == "level":
            ctx["level"] = d["level"]
        elif ev.kind in ("expand", "push"):
            n = ev.node
            if n is not None:
                level = trace.nodes[n].level if ev.kind == "push" else d.get("level")
                if level:
                    ctx["level"] = level
        elif ev.kind == "subgoal_failed":
            ctx.pop("level", None)
    return ctx


#: Events that start something new: no search tree is current until a node appears.
_FRESH = ("placement", "depth", "shrink")


def current_node(trace: SearchTrace, step: int) -> TraceNode | None:
    """The node of the search tree current at ``step``, or None between trees.

    Like :meth:`~namo_edu.trace.SearchTrace.node_at`, but a new footprint sample, IDBFS
    depth or shrink step ends the previous tree: until the next sub-goal starts, no tree is
    current.

    Parameters
    ----------
    trace
        The trace.
    step
        An event index.

    Returns
    -------
    TraceNode or None
    """
    for k in range(min(step, len(trace.events) - 1), -1, -1):
        ev = trace.events[k]
        if ev.node is not None:
            return trace.nodes[ev.node]
        if ev.kind in _FRESH or (ev.kind == "pruned" and "placement" in ev.data):
            return None
    return None


def task_state(trace: SearchTrace, node: TraceNode) -> int:
    """The state (index) the task queued under ``node`` starts from (Sec. IV-B, IV-C).

    A sub-goal root's task and a retry (after a Level-k push moved its object out of the
    way) start from the state after the node; a Level-(k+1) task queued under a blocked
    push starts from the state *before* that push — Level 2 goes back to the state before
    Level 1.

    Parameters
    ----------
    trace
        The trace.
    node
        The node the task hangs under.

    Returns
    -------
    int
        An index into ``trace.states``: the ``state`` of the first task queued under the
        node (:class:`~namo_edu.events.TaskQueued`), or the state after it if none was.
    """
    return next((ev.state for ev in trace.events if isinstance(ev, TaskQueued) and ev.node == node.id),
                node.after)


@dataclass(frozen=True, slots=True)
class StepInfo:
    """Everything said about one step: what the explorers show as text.

    Attributes
    ----------
    step
        The event index (0-based).
    total
        The number of events in the trace.
    kind
        The event kind (``push``, ``blocker``, ``queued``, …).
    header
        ``"IDBFS depth 2 · sample 3 · sub-goal o13 · Level 2 · step 17/64"``.
    narration
        One or two sentences saying what happened and why.
    node
        The node the step concerns (or the latest one before it), or None.
    queue
        The BFS queue after the step.
    blocking
        The blocking object reported at this step, if any.
    chain
        For a Level ≥ 2 push, the means-end chain: goal → blocked by → first move → retry.
    """

    step: int
    total: int
    kind: str
    header: str
    narration: str
    node: TraceNode | None
    queue: tuple[QueueItem, ...]
    blocking: str | None
    chain: str | None


def step_info(trace: SearchTrace, step: int) -> StepInfo:
    """The texts of one step (a pure function of the trace and the cursor).

    Parameters
    ----------
    trace
        The trace.
    step
        An event index, ``0 <= step < len(trace)``.

    Returns
    -------
    StepInfo

    Raises
    ------
    IndexError
        If ``step`` is outside the trace.
    """
    if not 0 <= step < len(trace.events):
        raise IndexError(f"step {step} is outside the trace (0 … {len(trace.events) - 1})")
    ev = trace.events[step]
    ctx = _context(trace, step)
    parts = []
    if ctx.get("depth") is not None:
        parts.append(f"IDBFS depth {ctx['depth']}")
    if ctx.get("sample") is not None:
        parts.append(f"sample {ctx['sample']}")
    if ctx.get("scale") is not None and ev.kind == "shrink":
        parts.append(f"scale {float(ctx['scale']):.2f}")  # type: ignore[arg-type]
    if ctx.get("subgoal") is not None:
        parts.append(f"sub-goal {ctx['subgoal']}")
    if ctx.get("level") is not None:
        parts.append(f"Level {ctx['level']}")
    parts.append(f"step {step + 1}/{len(trace.events)}")
    node = current_node(trace, step)
    blocking = None
    if ev.kind == "blocker" and trace.nodes[int(ev.data["node"])].status == "blocked":
        blocking = str(ev.data["object"])
    chain = None
    if ev.kind == "push" and ev.node is not None and trace.nodes[ev.node].level >= 2:
        chain = means_end_chain(trace, trace.nodes[ev.node])
    return StepInfo(step, len(trace.events), ev.kind, " · ".join(parts), narrate(trace, step),
                    node, tuple(queue_items(trace, step)), blocking, chain)


def _up_to_root(trace: SearchTrace, node: TraceNode) -> list[TraceNode]:
    """``node`` and its parents up to its sub-goal root (the root left out), ``node`` first."""
    path: list[TraceNode] = []
    n: TraceNode | None = node
    while n is not None and n.status != "root":
        path.append(n)
        n = trace.nodes[n.parent] if n.parent is not None else None
    return path


def means_end_chain(trace: SearchTrace, node: TraceNode) -> str:
    """The means-end reading of a Level ≥ 2 node: goal → blocked by → first move → retry.

    Parameters
    ----------
    trace
        The trace holding ``node``.
    node
        A push node.

    Returns
    -------
    str
        E.g. ``"goal: clear o13 off the footprint → o13 at 90° blocked by o14 → first
        move: o14 at 0° → retry o13"``.
    """
    path = _up_to_root(trace, node)[::-1]
    out = [f"goal: clear {node.subgoal} off the footprint"]
    for p in path:
        if p is node:
            break
        if p.blocking and p.result == "failed":
            out.append(f"{p.object} at {deg(p.angle)} blocked by {p.blocking}")
        elif p.result == "subgoal":
            out.append(f"{p.object} moved at {deg(p.angle)}")
    out.append(f"first move: {node.object} at {deg(node.angle)}" if node.goal != node.object
               else f"retry {node.object} at {deg(node.angle)}")
    if node.goal != node.object:
        out.append(f"retry {node.goal}")
    return " → ".join(out)


def _names(names: Sequence[str]) -> str:
    return ", ".join(names) if names else "none"


def _push_sentence(trace: SearchTrace, node: TraceNode, step: int) -> str:
    what = f"Pushing {node.object} at {deg(node.angle)}"
    cached = " (replayed from the push cache)" if node.cached else ""
    if node.status == "infeasible":
        return f"{what} is infeasible: the pusher cannot be placed behind it{cached}."
    dist = f"{node.distance:.1f} cm"
    counts = f"objects on the footprint {len(node.overlap_before)} → {len(node.overlap_after)}"
    if node.result == "solved":
        return (f"{what} cleared it off the footprint after {dist} (termination rule 2): "
                f"{counts}. Sub-goal {node.subgoal} solved{cached}.")
    if node.result == "subgoal":
        return (f"{what} moved it out of {node.goal}'s way after {dist} (termination rule 2). "
                f"Next: retry {node.goal} from here{cached}.")
    if node.status == "blocked":
        # The blocking object is the first movable object the pushed one touched (design
        # §1.1); what ended the push by rule (1) may be a wall or a fixed object further along.
        if node.blocking is None:
            who = "no blocking object was reported"
        elif node.blocking == "wall":
            who = (f"{node.object} touched no other movable object first, so the blocking object "
                   f"is {blocker_words(node.blocking)}")
        else:
            who = f"the blocking object is {node.blocking}, the first object {node.object} touched"
        s = f"{what} stopped after {dist} ({_rule1_words(trace, node.object)}); {who}{cached}."
        if _queued_under(trace, node.id):
            s += (f" Level {node.level + 1}: back at the state before Level {node.level}, "
                  f"move {node.blocking} out of {node.object}'s way, then retry {node.object}.")
        elif node.blocking not in (None, "wall") and node.level >= node.depth_limit:
            s += f" Level {node.level + 1} is beyond IDBFS depth {node.depth_limit}."
        return s
    if node.status == "capped":
        return f"{what} reached the {dist} cap without leaving its region (rule 3){cached}."
    return (f"{what} left its region after {dist} but did not lower the count ({counts}): "
            f"not a solution{cached}.")


def _rule1_words(trace: SearchTrace, obj: str | None) -> str:
    """Termination rule (1) as the trace's contact reading has it (design §1.1)."""
    if trace.reading.get("contact") == "stop":
        return (f"termination rule 1, contact reading stop: an object hit a wall or an object "
                f"that cannot be pushed, or {obj} touched another object")
    return "termination rule 1: an object hit a wall or an object that cannot be pushed"


def _queued_under(trace: SearchTrace, node_id: int) -> bool:
    return any(isinstance(e, TaskQueued) and e.node == node_id and e.position is None for e in trace.events)


def narrate(trace: SearchTrace, step: int) -> str:
    """One or two sentences saying what the event at ``step`` did and why.

    Parameters
    ----------
    trace
        The trace.
    step
        An event index.

    Returns
    -------
    str
        The narration (also the step's alt text).
    """
    ev: Event = trace.events[step]
    if isinstance(ev, DepthRaised):
        if ev.depth == 0:
            return "IDBFS depth 0: look for a footprint that no object overlaps, with no push."
        return (f"IDBFS depth {ev.depth}: fresh footprint samples, each searched with "
                f"Level 1 … Level {ev.depth}.")
    if isinstance(ev, FootprintSampled):
        return _sample_sentence(ev)
    if isinstance(ev, Pruned):
        if ev.placement is not None:
            return f"Sample {ev.placement} skipped: {ev.reason}."
        if ev.angle is not None:
            return f"{ev.object} at {deg(ev.angle)} skipped: it {ev.reason}."
        return f"Task {ev.object} after n{ev.node} skipped: {ev.reason}."
    if isinstance(ev, ShrinkStep):
        rung = f"scale {ev.scale:.2f} (area {100 * ev.area:.0f} %)"
        if ev.success:
            return f"Shrink step: RRT-Connect with the body at {rung} found a path."
        return f"Shrink step: RRT-Connect with the body at {rung} failed ({ev.reason}); shrink again."
    if isinstance(ev, PlanFinished):
        return f"Plan found with {ev.pushes} push(es)." if ev.success else f"No plan: {ev.reason}."
    return _search_sentence(trace, ev, step)


def _sample_sentence(ev: FootprintSampled) -> str:
    """A footprint sample (Sec. IV-A): where it is, what it overlaps."""
    if ev.path is not None:
        where = f"Candidate path {ev.index} (found at scale {float(ev.scale or 0.0):.2f})"
    else:
        cx, cy = ev.center or (0.0, 0.0)
        where = f"Footprint sample {ev.index}: the straight path at ({cx:.1f}, {cy:.1f}), {deg(ev.angle)},"
    if not ev.objects:
        return f"{where} overlaps no object: the robot can drive it, no push needed."
    tail = " At IDBFS depth 0 no push is allowed: next sample." if ev.depth == 0 else ""
    return f"{where} overlaps {_names(ev.objects)} ({ev.overlap:.1f} cm²).{tail}"


def _search_sentence(trace: SearchTrace, ev: Event, step: int) -> str:
    """An event of one sub-goal's push search (Sec. IV-B, IV-C)."""
    if isinstance(ev, SubgoalStarted):
        return (f"Sub-goal: clear {ev.object} off the footprint "
                f"(objects on it: {_names(ev.overlapping)}).")
    if isinstance(ev, TaskQueued):
        if ev.position is not None:
            where = ("at the front" if ev.position == 0
                     else f"at position {ev.position + 1}, behind the earlier retries")
            return (f"Queued {where}: retry {ev.object} from the state after n{ev.node} "
                    f"(Level {ev.level}).")
        if ev.level == 1:
            return f"Queued: every push direction of {ev.object} (Level 1)."
        blocked = trace.nodes[ev.node].object
        return f"Queued: push {ev.object}, which blocked {blocked} at n{ev.node} (Level {ev.level})."
    if isinstance(ev, LevelEntered):
        if ev.level == 1:
            return f"Level 1: every push direction of {ev.object} from the current state."
        return (f"Level {ev.level}: the Level-{ev.level - 1} pushes failed; back at the "
                f"state before them, move each blocking object out of the way.")
    if isinstance(ev, NodeExpanded):
        return f"Expanding n{ev.node}: try every push direction of {ev.object} (Level {ev.level})."
    if isinstance(ev, PushSimulated):
        return _push_sentence(trace, trace.nodes[ev.node], step)
    if isinstance(ev, BlockerFound):
        if trace.nodes[ev.node].status != "blocked":
            return (f"On the way, {ev.blocked} touched {ev.object} (node n{ev.node}); "
                    f"the push still went on.")
        return f"Blocking object: {ev.object} blocked {ev.blocked} (node n{ev.node})."
    if isinstance(ev, SubgoalSolved):
        return f"Sub-goal {ev.object} solved with {ev.pushes} push(es): {_chain_pushes(trace, ev.node)}."
    if isinstance(ev, SubgoalFailed):
        return (f"Sub-goal {ev.object} has no plan within Level {ev.depth_limit}: "
                f"this footprint sample is given up.")
    return f"{ev.kind}: {ev.data}"


def _chain_pushes(trace: SearchTrace, node_id: int) -> str:
    """The pushes from the sub-goal root down to ``node_id``, as "o14 at 0°, then o13 at 90°"."""
    steps = [f"{n.object} at {deg(n.angle)}" for n in _up_to_root(trace, trace.nodes[node_id])
             if n.result in ("solved", "subgoal")]
    return ", then ".join(reversed(steps))


@dataclass(frozen=True, slots=True)
class Marker:
    """A timeline marker.

    Parameters
    ----------
    step : int
        The event index.
    kind : str
        The event kind (a key of :data:`MARKERS`).
    label : str
        What it marks, in words.
    symbol : str
        Its glyph.
    """

    step: int
    kind: str
    label: str
    symbol: str


def timeline(trace: SearchTrace) -> list[Marker]:
    """The timeline markers of a trace: blocker found, level raised, sub-goal solved, …

    Parameters
    ----------
    trace
        The trace.

    Returns
    -------
    list of Marker
        In event order. Level 1 and failed plans get no marker.
    """
    out = []
    for k, ev in enumerate(trace.events):
        if ev.kind not in MARKERS:
            continue
        if ev.kind == "level" and int(ev.data["level"]) < 2:
            continue
        if ev.kind == "blocker" and trace.nodes[int(ev.data["node"])].status != "blocked":
            continue  # a touch on the way: the push went on
        if ev.kind == "plan" and not ev.data.get("success"):
            continue
        label, symbol = MARKERS[ev.kind]
        if ev.kind == "level":
            label = f"Level {ev.data['level']} reached"
        elif ev.kind == "depth":
            label = f"IDBFS depth {ev.data['depth']}"
        out.append(Marker(k, ev.kind, label, symbol))
    return out


# ---------------------------------------------------------------------------- worked answers
# Small pure functions the notebooks' hidden answer cells call: what a run did, counted from
# its trace (and, for ``against_walls``, from a state), so that no notebook defines code.


@dataclass(frozen=True, slots=True)
class SubgoalSearch:
    """One sub-goal's search in one footprint sample (or candidate path) of a trace.

    Attributes
    ----------
    depth : int
        The IDBFS depth of the round (Sec. IV-C).
    sample : int
        The footprint sample (``straight``) or candidate path (``mincol``) searched.
    subgoal : str
        The sub-goal object.
    start, end : int
        Event indices: its ``subgoal`` event, and the event that ended it (``solved``,
        ``subgoal_failed``, or the last one before the search moved on).
    outcome : str
        ``"solved"``, ``"failed"`` (no plan within the depth limit), or ``"stopped"`` (the
        run ended it otherwise, e.g. at the time limit).
    nodes : tuple of TraceNode
        Its pushes (every level), in the order they were simulated.
    skipped : tuple of (str, float)
        The push directions left out without a simulation (object, angle in rad): the
        object cannot leave its region that way.
    in_plan : bool
        True when it belongs to the footprint sample whose search gave the plan.
    """

    depth: int
    sample: int
    subgoal: str
    start: int
    end: int
    outcome: str
    nodes: tuple[TraceNode, ...]
    skipped: tuple[tuple[str, float], ...]
    in_plan: bool


def subgoal_searches(trace: SearchTrace) -> list[SubgoalSearch]:
    """Every sub-goal search of a push planner's trace, in the order they ran.

    Parameters
    ----------
    trace
        A ``straight`` or ``mincol`` trace.

    Returns
    -------
    list of SubgoalSearch

    Examples
    --------
    >>> from namo_edu.scenarios import fig4_scene
    >>> from namo_edu.planners import plan
    >>> found = subgoal_searches(plan(fig4_scene(), "straight", seed=0).trace)
    >>> [(s.depth, s.sample, s.subgoal, s.outcome, s.in_plan) for s in found]
    [(1, 10, 'o13', 'failed', False), (1, 17, 'o13', 'failed', False), (2, 3, 'o13', 'solved', True)]
    """
    out: list[SubgoalSearch] = []
    depth = sample = 0
    current: tuple[str, int] | None = None  # the open search: (sub-goal, its first event)
    nodes: list[TraceNode] = []
    skipped: list[tuple[str, float]] = []
    for k, ev in enumerate(trace.events):
        d = ev.data
        moves_on = ev.kind in ("depth", "placement", "shrink", "plan", "subgoal")
        if current is not None and (moves_on or ev.kind in ("solved", "subgoal_failed")):
            outcome = "stopped" if moves_on else ("solved" if ev.kind == "solved" else "failed")
            out.append(SubgoalSearch(depth, sample, current[0], current[1], k - 1 if moves_on else k,
                                     outcome, tuple(nodes), tuple(skipped), False))
            current = None
        if ev.kind == "depth":
            depth = int(d["depth"])
        elif ev.kind == "placement":
            sample = int(d["index"])
        elif ev.kind == "plan" and d.get("success"):
            out = [dataclasses.replace(s, in_plan=True) if (s.depth, s.sample) == (depth, sample) else s
                   for s in out]
        elif ev.kind == "subgoal":
            current, nodes, skipped = (str(d["object"]), k), [], []
        elif current is not None and ev.kind == "push":
            nodes.append(trace.nodes[int(d["node"])])
        elif current is not None and ev.kind == "pruned" and "angle" in d:
            skipped.append((str(d["object"]), float(d["angle"])))
    if current is not None:
        out.append(SubgoalSearch(depth, sample, current[0], current[1], len(trace.events) - 1, "stopped",
                                 tuple(nodes), tuple(skipped), False))
    return out


#: The order :func:`push_tally` lists outcomes in.
_TALLY_ORDER = ("solved", "subgoal", "blocked", "capped", "failed", "infeasible")


def push_tally(nodes: Sequence[TraceNode], *, listed: int = 4) -> str:
    """How a set of pushes ended, counted per outcome, e.g. ``"blocked ×2: 30° (blocking object o14), …"``.

    Parameters
    ----------
    nodes
        Push nodes (roots are left out).
    listed
        An outcome with at most this many pushes lists their angles (and, for a blocked
        push, its blocking object); more are only counted.

    Returns
    -------
    str
        The groups in the order solved, moved out of the way, blocked, distance cap, not
        enough, infeasible, separated by ``"; "``; ``"no push"`` when there is none.

    Examples
    --------
    >>> from namo_edu.scenarios import fig4_scene
    >>> from namo_edu.planners import plan
    >>> first = subgoal_searches(plan(fig4_scene(), "straight", seed=0).trace)[0]
    >>> push_tally(first.nodes)
    'blocked ×2: 90° (blocking object o14), 180° (blocking object: a wall or a fixed object); infeasible ×21'
    """
    groups: dict[str, list[TraceNode]] = {}
    for n in nodes:
        if n.status != "root":
            groups.setdefault(outcome_of(n), []).append(n)
    parts = []
    for key in _TALLY_ORDER:
        ns = groups.get(key, [])
        if not ns:
            continue
        text = f"{OUTCOMES[key][0]} ×{len(ns)}"
        if len(ns) <= listed:
            text += ": " + ", ".join(_tally_item(n, key) for n in ns)
        parts.append(text)
    return "; ".join(parts) or "no push"


def _tally_item(n: TraceNode, key: str) -> str:
    item = f"{deg(n.angle)}"
    if key == "blocked" and n.blocking == "wall":
        item += f" (blocking object: {blocker_words(n.blocking)})"
    elif key == "blocked" and n.blocking:
        item += f" (blocking object {n.blocking})"
    return item


def against_walls(scenario: Scenario, state: WorldState, names: Sequence[str] | None = None, *,
                  tol: float = 0.05) -> tuple[str, ...]:
    """The movable objects that rest against a wall or a fixed object (within ``tol``).

    A push stopped by termination rule (1) leaves some object of its chain there; it need
    not be the blocking object (the first object the pushed one touched).

    Parameters
    ----------
    scenario
        The scenario.
    state
        The object poses, e.g. the state after a push.
    names
        The objects to check (e.g. a push's ``moved``); all movable objects if None.
    tol
        How close (cm) counts as touching: the physics leaves resting contacts a little
        apart or a little overlapping.

    Returns
    -------
    tuple of str
        In the scenario's order.

    Examples
    --------
    >>> from namo_edu.scenarios import fig4_scene
    >>> scene = fig4_scene()
    >>> against_walls(scene, scene.initial_state())  # o14 stands 0.1 cm below the ceiling
    ()
    >>> against_walls(scene, scene.initial_state(), tol=0.15)
    ('o14',)
    """
    import shapely

    polys = scenario.polygons(state)
    x0, y0, x1, y1 = scenario.room
    fixed = [shapely.Polygon(p) for o, p in zip(scenario.obstacles, polys, strict=True) if not o.movable]
    wanted = set(scenario.names if names is None else names)
    out = []
    for o, p in zip(scenario.obstacles, polys, strict=True):
        if not o.movable or o.name not in wanted:
            continue
        gap = min(min(x - x0, x1 - x, y - y0, y1 - y) for x, y in p)
        body = shapely.Polygon(p)
        if gap <= tol or any(body.distance(f) <= tol for f in fixed):
            out.append(o.name)
    return tuple(out)


def corridor_overlap(result: PlanResult, width: float | None = None) -> tuple[str, ...] | None:
    """The objects that a band as wide as the robot along a plan's corridor overlaps, after the plan.

    The straight-line planner clears a straight path 1.5 cm wide (Sec. V), narrower than
    the robot (2.25 cm): a cleared corridor is not a passage the robot's body fits through
    (design §1.1, reading ``corridor``).

    Parameters
    ----------
    result
        A ``straight`` plan.
    width
        The band's width (cm); the robot's width if None.

    Returns
    -------
    tuple of str or None
        The objects on the band in the plan's final state; None for a result without a
        corridor (a failed plan, or another planner).

    Examples
    --------
    >>> from namo_edu.scenarios import fig4_scene
    >>> from namo_edu.planners import plan
    >>> result = plan(fig4_scene(), "straight", seed=0)
    >>> corridor_overlap(result, width=result.corridor.width)  # the corridor itself: cleared
    ()
    """
    from .geometry import overlapping, straight_path
    from .model import PathSpec

    c = result.corridor
    if c is None:
        return None
    band = straight_path(c.center, c.angle, PathSpec(c.length, result.scenario.robot.width if width is None
                                                     else width))
    return overlapping(result.scenario, result.final_state, band)


__all__ = [
    "MARKERS",
    "SubgoalSearch",
    "TERMINATION",
    "against_walls",
    "blocker_words",
    "corridor_overlap",
    "OUTCOMES",
    "Marker",
    "QueueItem",
    "StepInfo",
    "current_node",
    "deg",
    "means_end_chain",
    "narrate",
    "node_label",
    "outcome_of",
    "push_tally",
    "queue_items",
    "step_info",
    "subgoal_searches",
    "task_state",
    "timeline",
]
