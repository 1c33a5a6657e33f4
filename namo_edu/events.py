"""The typed events of a search: one frozen dataclass per kind (design §3.2).

The push search and the planners produce these events, in order, like networkx's
``bfs_labeled_edges`` yields labelled edges; a :class:`~namo_edu.trace.SearchTrace` is one
consumer (it records them), the narration, the views and the pseudocode read their fields.
Each event carries what a reader needs at that step: the BFS queue after it (front first,
as :class:`QueuedTask` tuples ``(node, object, level)``), and for a queued or expanded task
the state it starts from, the region its object must leave and the means-end goal stack
above it (Sec. IV-B, IV-C).

:data:`EVENT_TYPES` is the one table between the kind names of the ``namo-edu/trace@1``
JSON (``"expand"``, ``"push"``, …) and the classes. An event's :attr:`~Recorded.data` is
exactly its JSON fields; the other fields (the queue, a task's state, region and stack) are
*derived*: the search sets them as it goes, and :func:`replay` rebuilds them from a trace
file's events and nodes, so every trace@1 file reads back with the same events.

Examples
--------
>>> ev = TaskQueued(node=6, object="o14", level=2, queue=(QueuedTask(6, "o14", 2),))
>>> ev.kind, ev.data, ev.queue[0].object
('queued', {'node': 6, 'object': 'o14', 'level': 2}, 'o14')
>>> from_record("level", {"level": 2, "object": "o14"})
LevelEntered(queue=(), level=2, object='o14')
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field, fields
from typing import TYPE_CHECKING, Any, NamedTuple, Protocol, cast

if TYPE_CHECKING:  # types only: the trace imports this module, not the other way round
    from .trace import TraceNode


@dataclass(frozen=True, slots=True)
class TraceEvent:
    """An untyped event: ``kind`` and its plain-data fields.

    A trace file's event of a kind this version does not know reads back as one; a reader
    may also build one by hand. The search and the planners produce the typed events of
    :mod:`namo_edu.events`.

    Parameters
    ----------
    kind : str
        See :meth:`namo_edu.trace.SearchTrace.emit`.
    data : dict
        Its fields (JSON-able).
    """

    kind: str
    data: dict[str, Any] = field(default_factory=dict)

    @property
    def node(self) -> int | None:
        """The node the event concerns (its ``node`` field), or None."""
        n = self.data.get("node")
        return int(n) if n is not None else None

    @property
    def queue(self) -> Queue:
        """No queue is known after an untyped event: empty (:attr:`Event.queue`).

        :meta private:
        """
        return ()


class QueuedTask(NamedTuple):
    """A task waiting in the BFS queue: push ``object`` from the state after ``node``.

    Parameters
    ----------
    node : int
        The node the task hangs under.
    object : str
        The object to push.
    level : int
        The level of its pushes (Level 1, 2, …).
    """

    node: int
    object: str
    level: int


#: The BFS queue after an event, front first.
Queue = tuple[QueuedTask, ...]
#: The means-end goal stack above a task: the (object, region) pairs to retry, innermost
#: last; a region is None only where a trace file written before it was derived cannot tell.
Stack = tuple[tuple[str, "int | None"], ...]


class Event(Protocol):
    """What every event offers: its kind, its JSON fields, its node and the queue after it.

    A protocol: the typed events below and :class:`TraceEvent` have it.

    Attributes
    ----------
    kind : str
        The kind name in the trace file.
    data : dict
        The fields written to the trace file.
    node : int or None
        The search-tree node the event concerns.
    queue : tuple of QueuedTask
        The BFS queue after the event.
    """

    @property
    def kind(self) -> str:
        """The kind name in the trace file (a key of :data:`EVENT_TYPES`)."""

    @property
    def data(self) -> dict[str, Any]:
        """The fields written to the trace file (JSON-able)."""

    @property
    def node(self) -> int | None:
        """The search-tree node the event concerns, or None."""

    @property
    def queue(self) -> Queue:
        """The BFS queue after the event, front first (empty outside a sub-goal's search)."""


#: The metadata of a field the trace file does not hold: the search sets it, :func:`replay`
#: rebuilds it.
DERIVED = {"derived": True}


def _plain(v: Any) -> Any:
    return [_plain(x) for x in v] if isinstance(v, tuple) else v


@dataclass(frozen=True, slots=True)
class Recorded:
    """The base of the typed events: the queue after it, and its JSON fields as :attr:`data`.

    Parameters
    ----------
    queue : tuple of QueuedTask
        The BFS queue after the event, front first.
    """

    queue: Queue = field(default=(), kw_only=True, metadata=DERIVED)

    @property
    def data(self) -> dict[str, Any]:
        """The event's fields in the trace file, tuples as lists, None fields left out."""
        return {f.name: _plain(v) for f in fields(self)
                if f.init and not f.metadata.get("derived") and (v := getattr(self, f.name)) is not None}


@dataclass(frozen=True, slots=True)
class DepthRaised(Recorded):
    """IDBFS raised its depth limit (Sec. IV-C).

    Parameters
    ----------
    depth : int
        The new depth limit d.
    queue : tuple of QueuedTask
        The BFS queue after the event, front first.
    """

    depth: int
    kind: str = field(default="depth", init=False, repr=False, compare=False)
    node: None = field(default=None, init=False, repr=False, compare=False)


@dataclass(frozen=True, slots=True)
class FootprintSampled(Recorded):
    """A footprint sample and the objects it overlaps (Sec. IV-A).

    Parameters
    ----------
    index, depth : int
        The sample's index and the IDBFS depth.
    center, angle : tuple of float, float, optional
        A straight path placement's centre (cm) and direction (rad).
    scale : float, optional
        A candidate path's body scale (minimal collision planner).
    objects : tuple of str
        The objects the footprint overlaps.
    overlap : float
        Their overlap area (cm²).
    path, start, goal : tuple, optional
        A candidate path's poses and its two ends.
    queue : tuple of QueuedTask
        The BFS queue after the event, front first.
    """

    index: int
    depth: int
    center: tuple[float, float] | None = None
    angle: float | None = None
    scale: float | None = None
    objects: tuple[str, ...] = ()
    overlap: float = 0.0
    path: tuple[tuple[float, ...], ...] | None = None
    start: tuple[float, ...] | None = None
    goal: tuple[float, ...] | None = None
    kind: str = field(default="placement", init=False, repr=False, compare=False)
    node: None = field(default=None, init=False, repr=False, compare=False)


@dataclass(frozen=True, slots=True)
class SubgoalStarted(Recorded):
    """The search of one sub-goal starts (Sec. IV-C).

    Parameters
    ----------
    node : int
        Its root node.
    object : str
        The sub-goal object.
    overlapping : tuple of str
        The objects on the footprint before it (the sub-goal test compares with them).
    queue : tuple of QueuedTask
        The BFS queue after the event, front first.
    """

    node: int
    object: str
    overlapping: tuple[str, ...]
    kind: str = field(default="subgoal", init=False, repr=False, compare=False)


@dataclass(frozen=True, slots=True)
class TaskQueued(Recorded):
    """A task joined the BFS queue: push ``object`` out of ``region`` from ``state`` (Sec. IV-B).

    Parameters
    ----------
    node : int
        The node it hangs under.
    object : str
        The object to push.
    level : int
        The level of its pushes.
    position : int or None
        None: appended at the back (the sub-goal's first task, a blocking object's
        Level k + 1 task); else the index of a retry put at the front, behind earlier retries.
    state : int
        The state it starts from (an index of the trace's states).
    region : int or None
        The region its object must leave.
    stack : tuple of (str, int)
        The means-end goal stack above it.
    queue : tuple of QueuedTask
        The BFS queue after the event, front first.
    """

    node: int
    object: str
    level: int
    position: int | None = None
    state: int = field(default=0, kw_only=True, metadata=DERIVED)
    region: int | None = field(default=None, kw_only=True, metadata=DERIVED)
    stack: Stack = field(default=(), kw_only=True, metadata=DERIVED)
    kind: str = field(default="queued", init=False, repr=False, compare=False)


@dataclass(frozen=True, slots=True)
class LevelEntered(Recorded):
    """The search reached a level for the first time in this sub-goal (Sec. IV-B).

    Parameters
    ----------
    level : int
        Level 1, 2, ….
    object : str
        The object of the task that reached it.
    queue : tuple of QueuedTask
        The BFS queue after the event, front first.
    """

    level: int
    object: str
    kind: str = field(default="level", init=False, repr=False, compare=False)
    node: None = field(default=None, init=False, repr=False, compare=False)


@dataclass(frozen=True, slots=True)
class NodeExpanded(Recorded):
    """The front task was taken from the queue (BFS, Sec. IV-C).

    Parameters
    ----------
    node : int
        The node it hangs under.
    object : str
        The object to push.
    level : int
        The level of its pushes.
    state, region, stack
        As in :class:`TaskQueued`: where it starts, what to leave, the goal stack.
    queue : tuple of QueuedTask
        The BFS queue after the event, front first.
    """

    node: int
    object: str
    level: int
    state: int = field(default=0, kw_only=True, metadata=DERIVED)
    region: int | None = field(default=None, kw_only=True, metadata=DERIVED)
    stack: Stack = field(default=(), kw_only=True, metadata=DERIVED)
    kind: str = field(default="expand", init=False, repr=False, compare=False)


#: The rules a :class:`Pruned` event names (its ``rule``), each with the words of the reason
#: the planners write for it. The push search prunes a task (``duplicate``, ``already-out``,
#: ``k-pushes``, Sec. III–IV-C) or one push direction (``cannot-clear``); the outer loop drops
#: a footprint sample (``fixed-object``, ``path-blocked``). A trace file written before the
#: field existed reads back with the rule its reason names (:func:`from_record`).
PRUNE_RULES: dict[str, str] = {
    "duplicate": "duplicate",
    "already-out": "is already out of its region",
    "k-pushes": "has used its",
    "cannot-clear": "cannot leave its region",
    "fixed-object": "which cannot be pushed",
    "path-blocked": "still collides on the path",
}


def rule_of_reason(reason: str) -> str | None:
    """The rule of :data:`PRUNE_RULES` whose words ``reason`` contains, or None.

    Parameters
    ----------
    reason
        A ``pruned`` event's reason, as the planners write it.

    Returns
    -------
    str or None

    Examples
    --------
    >>> rule_of_reason("o3 has used its 2 pushes"), rule_of_reason("something new")
    ('k-pushes', None)
    """
    return next((rule for rule, words in PRUNE_RULES.items() if words in reason), None)


@dataclass(frozen=True, slots=True)
class Pruned(Recorded):
    """Something skipped without a simulation, the rule that skipped it, and why.

    Parameters
    ----------
    node, object : int, str, optional
        A task of the push search (the node it hangs under, its object).
    angle : float, optional
        One push direction of that task.
    placement : int, optional
        A footprint sample.
    reason : str
        Why, in words.
    rule : str, optional
        The rule, a key of :data:`PRUNE_RULES` (a file of a later version may name others).
        The planners always give it; :func:`from_record` reads a trace file's event without
        one (a file older than the field) with the rule its reason names.
    queue : tuple of QueuedTask
        The BFS queue after the event, front first.

    Examples
    --------
    >>> Pruned(3, "o14", reason="o14 has used its 1 pushes", rule="k-pushes").data
    {'node': 3, 'object': 'o14', 'reason': 'o14 has used its 1 pushes', 'rule': 'k-pushes'}
    >>> from_record("pruned", {"node": 3, "object": "o14", "reason": "o14 has used its 1 pushes"}).rule
    'k-pushes'
    """

    node: int | None = None
    object: str | None = None
    angle: float | None = None
    placement: int | None = None
    reason: str = ""
    rule: str | None = None
    kind: str = field(default="pruned", init=False, repr=False, compare=False)


@dataclass(frozen=True, slots=True)
class PushSimulated(Recorded):
    """A push was simulated, or taken from the push cache.

    Parameters
    ----------
    node : int
        Its node.
    object : str
        The object pushed.
    angle : float
        The direction (rad).
    status : str
        The outcome (``cleared``, ``blocked``, ``infeasible``, ``capped``).
    cached : bool
        Taken from the push cache.
    queue : tuple of QueuedTask
        The BFS queue after the event, front first.
    """

    node: int
    object: str
    angle: float
    status: str
    cached: bool
    kind: str = field(default="push", init=False, repr=False, compare=False)


@dataclass(frozen=True, slots=True)
class BlockerFound(Recorded):
    """A push met its blocking object (Sec. IV-B).

    Parameters
    ----------
    node : int
        The push.
    object : str
        The blocking object (``"wall"``: a wall or a fixed object).
    blocked : str
        The object pushed.
    queue : tuple of QueuedTask
        The BFS queue after the event, front first.
    """

    node: int
    object: str
    blocked: str
    kind: str = field(default="blocker", init=False, repr=False, compare=False)


@dataclass(frozen=True, slots=True)
class SubgoalSolved(Recorded):
    """A sub-goal is solved (Sec. IV-C).

    Parameters
    ----------
    node : int
        The node that solved it.
    object : str
        The sub-goal object.
    pushes : int
        The pushes of its means-end chain.
    queue : tuple of QueuedTask
        The BFS queue after the event, front first.
    """

    node: int
    object: str
    pushes: int
    kind: str = field(default="solved", init=False, repr=False, compare=False)


@dataclass(frozen=True, slots=True)
class SubgoalFailed(Recorded):
    """A sub-goal has no plan within the depth limit.

    Parameters
    ----------
    object : str
        The sub-goal object.
    depth_limit : int
        The IDBFS depth.
    placement : int or None
        The footprint sample.
    queue : tuple of QueuedTask
        The BFS queue after the event, front first.
    """

    object: str
    depth_limit: int
    placement: int | None = None
    kind: str = field(default="subgoal_failed", init=False, repr=False, compare=False)
    node: None = field(default=None, init=False, repr=False, compare=False)


@dataclass(frozen=True, slots=True)
class ShrinkStep(Recorded):
    """One RRT-Connect attempt of the shrinking loop (Sec. IV-A).

    Parameters
    ----------
    sample : int
        The candidate path's sample.
    scale, area : float
        The body's scale and area ratio.
    success : bool
        A path was found.
    reason : str
        Its outcome.
    attempt : int
        Its index in the trace's RRT attempts.
    queue : tuple of QueuedTask
        The BFS queue after the event, front first.
    """

    sample: int
    scale: float
    area: float
    success: bool
    reason: str
    attempt: int
    kind: str = field(default="shrink", init=False, repr=False, compare=False)
    node: None = field(default=None, init=False, repr=False, compare=False)


@dataclass(frozen=True, slots=True)
class PlanFinished(Recorded):
    """The planner's end.

    Parameters
    ----------
    success : bool
        A plan was found.
    reason : str
        What happened.
    pushes : int
        The plan's pushes.
    queue : tuple of QueuedTask
        The BFS queue after the event, front first.
    """

    success: bool
    reason: str
    pushes: int
    kind: str = field(default="plan", init=False, repr=False, compare=False)
    node: None = field(default=None, init=False, repr=False, compare=False)


#: Any typed event.
TypedEvent = (DepthRaised | FootprintSampled | SubgoalStarted | TaskQueued | LevelEntered | NodeExpanded
              | Pruned | PushSimulated | BlockerFound | SubgoalSolved | SubgoalFailed | ShrinkStep
              | PlanFinished)

#: Kind name in the trace file ↔ event class: the one table (``namo-edu/trace@1``).
EVENT_TYPES: dict[str, type[Recorded]] = {
    "depth": DepthRaised,
    "shrink": ShrinkStep,
    "placement": FootprintSampled,
    "pruned": Pruned,
    "subgoal": SubgoalStarted,
    "queued": TaskQueued,
    "level": LevelEntered,
    "expand": NodeExpanded,
    "push": PushSimulated,
    "blocker": BlockerFound,
    "solved": SubgoalSolved,
    "subgoal_failed": SubgoalFailed,
    "plan": PlanFinished,
}

#: Events after which no task waits: a sub-goal's search is over (or not begun).
ENDS_SEARCH = (SubgoalStarted, FootprintSampled, SubgoalFailed, SubgoalSolved, PlanFinished)


def _frozen(v: Any) -> Any:
    return tuple(_frozen(x) for x in v) if isinstance(v, list) else v


def from_record(kind: str, data: Mapping[str, Any], **derived: Any) -> TypedEvent:
    """The typed event of a trace file's record (its ``kind`` and fields).

    Parameters
    ----------
    kind
        A key of :data:`EVENT_TYPES`.
    data
        Its fields as in the file (lists become tuples; fields the class lacks are dropped).
    **derived
        The derived fields (``queue``, ``state``, …).

    Returns
    -------
    TypedEvent

    Raises
    ------
    KeyError
        For an unknown kind.
    """
    cls = EVENT_TYPES[kind]
    names = {f.name for f in fields(cls) if f.init}
    if cls is Pruned and "rule" not in data:  # a file older than the field: the reason's rule
        data = {**data, "rule": rule_of_reason(str(data.get("reason", "")))}
    return cast("TypedEvent", cls(**{k: _frozen(v) for k, v in data.items() if k in names}, **derived))


@dataclass(frozen=True, slots=True)
class _Pending:
    task: QueuedTask
    state: int
    region: int | None
    stack: Stack


def _sweep_region(nodes: Sequence[TraceNode], task: QueuedTask) -> int | None:
    """A Level k + 1 task's region (its sweep), read off the first push it made, if any."""
    return next((n.region for n in nodes if n.parent == task.node and n.object == task.object
                 and n.level == task.level), None)


def _queued(ev: TaskQueued, nodes: Sequence[TraceNode], current: _Pending | None) -> _Pending:
    """The task a trace file's ``queued`` record put in the queue (Sec. IV-B)."""
    node, task = nodes[ev.node], QueuedTask(ev.node, ev.object, ev.level)
    if current is None:  # the sub-goal's first task: push it off the footprint, from the root
        return _Pending(task, node.after, node.region, ())
    if ev.position is None:  # a blocking object's task, from the state before the blocked push
        return _Pending(task, current.state, _sweep_region(nodes, task),
                        (*current.stack, (node.object or "", node.region)))
    # A retry of the object above: after the push that moved its blocker, or (the blocker was
    # already out of its region) from the state of the task that found it so.
    state = current.state if ev.node == current.task.node else node.after
    up = current.stack[-1][1] if current.stack else None
    return _Pending(task, state, up, current.stack[:-1])


def replay(records: Iterable[tuple[str, Mapping[str, Any]]], nodes: Sequence[TraceNode]) -> list[Event]:
    """The events of a trace file, with the derived fields the search had set.

    Replays the BFS queue (Sec. IV-C): a task joins it where the record says (the back, or
    its ``position`` at the front), an expansion takes it out, and a finished sub-goal drops
    what still waits. Records of kinds this version does not know stay
    :class:`TraceEvent`.

    Parameters
    ----------
    records
        ``(kind, fields)`` per event, in order.
    nodes
        The trace's nodes (a queued task's state and goal stack follow from them).

    Returns
    -------
    list of Event
    """
    out: list[Event] = []
    queue: list[_Pending] = []
    current: _Pending | None = None
    for kind, data in records:
        if kind not in EVENT_TYPES:
            out.append(TraceEvent(kind, dict(data)))
            continue
        ev = from_record(kind, data)
        extra: dict[str, Any] = {}
        if isinstance(ev, TaskQueued):
            p = _queued(ev, nodes, current)
            queue.insert(len(queue) if ev.position is None else ev.position, p)
            extra = {"state": p.state, "region": p.region, "stack": p.stack}
        elif isinstance(ev, NodeExpanded):
            current = next((p for p in queue if p.task.node == ev.node), current)
            queue = [p for p in queue if p.task.node != ev.node]
            if current is not None:
                extra = {"state": current.state, "region": current.region, "stack": current.stack}
        elif isinstance(ev, ENDS_SEARCH):
            queue, current = [], None
        out.append(from_record(kind, data, queue=tuple(p.task for p in queue), **extra))
    return out
