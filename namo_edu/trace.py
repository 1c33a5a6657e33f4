"""Search traces: a plain-data record of every search, replayed without physics (design §3.2).

A :class:`SearchTrace` holds

* ``states`` — world states, stored once each and referred to by index;
* ``regions`` — the regions searches tried to clear (footprints, Level-2 sweeps), as
  polygons, by index;
* ``nodes`` — one :class:`TraceNode` per push tried: its tree parent, level, the push, its
  outcome, the states before and after, and the animation frames;
* ``events`` — every step in order (:class:`TraceEvent`): IDBFS depth raised, placement
  sampled, sub-goal started, node queued, node expanded, push simulated, blocking object
  found, pruned (with the reason), sub-goal solved, plan found.

Nothing here imports pymunk or a planner: a trace saved to JSON reloads and is stepped
through anywhere. Queries such as :meth:`SearchTrace.queue_at` are pure functions of the
trace and a cursor.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from dataclasses import asdict, dataclass, field
from typing import Any

from .model import (
    Frame,
    NamoError,
    Point,
    Pose,
    Scenario,
    ScenarioError,
    WorldState,
    parse_json_text,
    read_text,
    scenario_from_dict,
    scenario_to_dict,
    write_json_atomic,
)

TRACE_FORMAT = "namo-edu/trace@1"


class TraceError(NamoError):
    """A trace file that cannot be read."""


@dataclass(frozen=True, slots=True)
class TraceNode:
    """One push in a search tree (paper Figs. 3 and 4).

    ``parent`` is the node this one hangs under in the tree: the root of the sub-goal,
    the Level-1 push whose blocking object a Level-2 push moves, or the Level-2 push after
    which the Level-1 object is retried. ``before`` is the state the push started from —
    for a Level-2 push that is the state *before* Level 1 (Sec. IV-B).
    ``status`` is the push outcome (``cleared``, ``blocked``, ``infeasible``, ``capped``),
    or ``root`` for the root of a sub-goal; ``result`` says what it meant for the search:
    ``solved`` (the sub-goal is solved), ``subgoal`` (the object left its region and the
    object above it in the means-end chain is retried), ``failed``, or ``""``.

    Parameters
    ----------
    id : int
        The node's index in :attr:`SearchTrace.nodes`.
    parent : int or None
        The node it hangs under (None for a sub-goal root).
    level : int
        Level 1, 2, … of the push (0 for a root), paper Sec. IV-B.
    depth_limit : int
        The IDBFS depth of the round (Sec. IV-C).
    placement : int
        The footprint sample (or candidate path) searched.
    subgoal : str
        The sub-goal object of this tree.
    object, angle : str or None, float or None
        The push: the object pushed and the direction (rad); None for a root.
    region : int
        Index in :attr:`SearchTrace.regions` of the region the object must leave.
    goal : str
        The object whose way this push clears (the sub-goal itself at Level 1).
    status, result : str
        See above.
    distance : float
        How far the push went (cm).
    blocking : str or None
        The blocking object (``"wall"`` for a wall or a fixed object), if any.
    moved : tuple of str
        The objects the push moved.
    before, after : int
        Indices in :attr:`SearchTrace.states` of the state before and after the push.
    overlap_before, overlap_after : tuple of str
        Objects on the footprint before and after.
    cached : bool
        True when the outcome came from the push cache.
    frames : tuple of Frame
        The animation frames of the push.
    """

    id: int
    parent: int | None
    level: int
    depth_limit: int
    placement: int
    subgoal: str
    object: str | None
    angle: float | None
    region: int
    goal: str
    status: str
    result: str
    distance: float
    blocking: str | None
    moved: tuple[str, ...]
    before: int
    after: int
    overlap_before: tuple[str, ...]
    overlap_after: tuple[str, ...]
    cached: bool = False
    frames: tuple[Frame, ...] = ()


@dataclass(frozen=True, slots=True)
class TraceEvent:
    """One step of a search, in order: ``kind`` and its plain-data fields.

    Parameters
    ----------
    kind : str
        See :meth:`SearchTrace.emit`.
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


@dataclass
class SearchTrace:
    """The record of one planner run; see the module docstring.

    ``scene`` is the scenario searched (saved inside the trace file, so a trace alone is
    enough to draw every step); ``scenario`` is its name.

    Parameters
    ----------
    scenario : str
        The scenario's name.
    planner : str
        ``rrt``, ``straight`` or ``mincol``.
    states : list of WorldState
        Every state, stored once.
    regions : list
        Regions (lists of polygons).
    nodes : list of TraceNode
        Every push tried, and the sub-goal roots.
    events : list of TraceEvent
        Every step, in order.
    rrt : list of dict
        Every RRT-Connect attempt: sample, depth, scale, area, success, reason,
        iterations, both trees, where they met, the path.
    scene : Scenario or None
        The scenario itself.
    reading : dict
        The reading of the paper's open points the search ran under (design §1.1).
    """

    scenario: str = ""
    planner: str = ""
    states: list[WorldState] = field(default_factory=list)
    regions: list[list[list[Point]]] = field(default_factory=list)
    nodes: list[TraceNode] = field(default_factory=list)
    events: list[TraceEvent] = field(default_factory=list)
    rrt: list[dict[str, Any]] = field(default_factory=list)
    scene: Scenario | None = None
    reading: dict[str, Any] = field(default_factory=dict)
    _state_index: dict[WorldState, int] = field(default_factory=dict, repr=False, compare=False)

    # ------------------------------------------------------------------ recording

    def state_id(self, state: WorldState) -> int:
        """The index of ``state`` in :attr:`states`, adding it the first time it is seen.

        Parameters
        ----------
        state
            A world state.

        Returns
        -------
        int
        """
        i = self._state_index.get(state)
        if i is None:
            i = len(self.states)
            self.states.append(state)
            self._state_index[state] = i
        return i

    def region_id(self, polygons: list[list[Point]]) -> int:
        """Record a region (a footprint, a Level-2 sweep) and return its index.

        Parameters
        ----------
        polygons
            The region's polygons, vertices in cm.

        Returns
        -------
        int
        """
        self.regions.append(polygons)
        return len(self.regions) - 1

    def emit(self, kind: str, **data: Any) -> None:
        """Record the next event.

        Parameters
        ----------
        kind
            ``depth``, ``placement``, ``subgoal``, ``queued``, ``level``, ``expand``,
            ``push``, ``blocker``, ``pruned``, ``solved``, ``subgoal_failed``, ``shrink``
            or ``plan``.
        **data
            Its plain-data fields (JSON-able).
        """
        self.events.append(TraceEvent(kind, data))

    def add_node(self, node: TraceNode) -> TraceNode:
        """Record a search-tree node; its ``id`` must be the next index.

        Parameters
        ----------
        node
            The node.

        Returns
        -------
        TraceNode
            The same node.
        """
        assert node.id == len(self.nodes)
        self.nodes.append(node)
        return node

    # ------------------------------------------------------------------ queries

    def __len__(self) -> int:
        """The number of events (steps)."""
        return len(self.events)

    def node_at(self, step: int) -> TraceNode | None:
        """The node the event at ``step`` concerns, or the latest one before it.

        Parameters
        ----------
        step
            An event index.

        Returns
        -------
        TraceNode or None
            None before the first node.
        """
        for k in range(min(step, len(self.events) - 1), -1, -1):
            n = self.events[k].node
            if n is not None:
                return self.nodes[n]
        return None

    def state_at(self, step: int) -> WorldState | None:
        """The world state shown at ``step``: the state after the current node's push.

        Parameters
        ----------
        step
            An event index.

        Returns
        -------
        WorldState or None
            The initial state before the first node; None for an empty trace.
        """
        node = self.node_at(step)
        return self.states[node.after] if node else (self.states[0] if self.states else None)

    def queue_at(self, step: int) -> list[int]:
        """Node ids waiting in the BFS queue after the event at ``step``, in order.

        Parameters
        ----------
        step
            An event index.

        Returns
        -------
        list of int
            Front first; :meth:`queue_tasks_at` also gives each task's object and level.
        """
        return [node for node, _, _ in self.queue_tasks_at(step)]

    def queue_tasks_at(self, step: int) -> list[tuple[int, str, int]]:
        """The BFS queue after the event at ``step``: (node, object, level) per task (Sec. IV-C).

        Each task pushes ``object`` from the state after ``node``. Retries go where the
        search put them (the front), new Level-k tasks to the back; a finished sub-goal
        drops what still waits.

        Parameters
        ----------
        step
            An event index.

        Returns
        -------
        list of (int, str, int)
            Front first.
        """
        queue: list[tuple[int, str, int]] = []
        for ev in self.events[: step + 1]:
            if ev.kind == "queued":
                pos = ev.data.get("position")
                task = (int(ev.data["node"]), str(ev.data["object"]), int(ev.data["level"]))
                queue.insert(len(queue) if pos is None else int(pos), task)
            elif ev.kind == "expand":
                queue = [t for t in queue if t[0] != int(ev.data["node"])]
            elif ev.kind in ("subgoal", "placement", "subgoal_failed", "solved", "plan"):
                queue.clear()  # the sub-goal's search is over: its waiting tasks are dropped
        return queue

    def children(self, node_id: int) -> list[TraceNode]:
        """The nodes hanging under ``node_id`` in the search tree.

        Parameters
        ----------
        node_id
            A node id.

        Returns
        -------
        list of TraceNode
        """
        return [n for n in self.nodes if n.parent == node_id]

    def steps(self, kind: str) -> Iterator[int]:
        """Indices of the events of one kind (timeline markers).

        Parameters
        ----------
        kind
            An event kind.

        Returns
        -------
        Iterator of int
        """
        return (k for k, ev in enumerate(self.events) if ev.kind == kind)

    # ------------------------------------------------------------------ JSON

    def to_dict(self) -> dict[str, Any]:
        """The trace as a ``namo-edu/trace@1`` JSON document (with its scene).

        Returns
        -------
        dict
        """
        return {
            "format": TRACE_FORMAT,
            "scenario": self.scenario,
            "planner": self.planner,
            "states": [[p.as_list() for p in s.poses] for s in self.states],
            "regions": self.regions,
            "nodes": [_node_to_dict(n) for n in self.nodes],
            "events": [{"kind": e.kind, **e.data} for e in self.events],
            "rrt": self.rrt,
            "scene": scenario_to_dict(self.scene) if self.scene is not None else None,
            **({"reading": self.reading} if self.reading else {}),
        }

    @classmethod
    def from_dict(cls, data: Any, source: str = "<trace>") -> SearchTrace:
        """Read a ``namo-edu/trace@1`` document.

        Parameters
        ----------
        data
            The parsed JSON.
        source
            Named in errors (the file).

        Returns
        -------
        SearchTrace

        Raises
        ------
        TraceError
            A wrong format or a malformed field.
        namo_edu.model.ScenarioError
            An invalid embedded scene.
        """
        if not isinstance(data, dict) or data.get("format") != TRACE_FORMAT:
            raise TraceError(source, "format", f"must be {TRACE_FORMAT!r}")
        try:
            states = [WorldState(tuple(Pose(*map(float, p)) for p in s)) for s in data["states"]]
            trace = cls(str(data["scenario"]), str(data["planner"]), states,
                        [[[(float(x), float(y)) for x, y in poly] for poly in r]
                         for r in data["regions"]])
            trace.nodes = [_node_from_dict(n) for n in data["nodes"]]
            trace.events = [TraceEvent(str(e["kind"]), {k: v for k, v in e.items() if k != "kind"})
                            for e in data["events"]]
            trace.rrt = list(data.get("rrt", []))
            trace.reading = dict(data.get("reading") or {})
            if data.get("scene") is not None:
                trace.scene = scenario_from_dict(data["scene"], f"{source}: scene")
        except ScenarioError:
            raise
        except (KeyError, TypeError, ValueError) as exc:
            raise TraceError(source, "", f"malformed trace ({exc!r})") from None
        trace._state_index = {s: i for i, s in enumerate(states)}
        return trace

    def save(self, path: str | os.PathLike[str]) -> None:
        """Write the trace as JSON, atomically.

        Parameters
        ----------
        path
            The file.
        """
        write_json_atomic(path, self.to_dict())

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> SearchTrace:
        """Read a trace file written by :meth:`save` (or ``namo-edu plan --trace``).

        Parameters
        ----------
        path
            The file.

        Returns
        -------
        SearchTrace

        Raises
        ------
        TraceError
            An unreadable, non-JSON or malformed file.
        """
        source = str(path)
        return cls.from_dict(parse_json_text(read_text(path, TraceError), source, TraceError), source)


def _node_to_dict(n: TraceNode) -> dict[str, Any]:
    d = asdict(n)
    d["moved"] = list(n.moved)
    d["overlap_before"] = list(n.overlap_before)
    d["overlap_after"] = list(n.overlap_after)
    d["frames"] = [
        {"t": f.t, "pusher": f.pusher.as_list() if f.pusher else None,
         "poses": [[name, p.as_list()] for name, p in f.poses]}
        for f in n.frames
    ]
    return d


def _node_from_dict(d: dict[str, Any]) -> TraceNode:
    frames = tuple(
        Frame(float(f["t"]), Pose(*f["pusher"]) if f["pusher"] is not None else None,
              tuple((str(name), Pose(*p)) for name, p in f["poses"]))
        for f in d["frames"]
    )
    return TraceNode(
        id=int(d["id"]), parent=None if d["parent"] is None else int(d["parent"]),
        level=int(d["level"]), depth_limit=int(d["depth_limit"]), placement=int(d["placement"]),
        subgoal=str(d["subgoal"]), object=d["object"],
        angle=None if d["angle"] is None else float(d["angle"]), region=int(d["region"]),
        goal=str(d["goal"]), status=str(d["status"]), result=str(d["result"]),
        distance=float(d["distance"]), blocking=d["blocking"], moved=tuple(d["moved"]),
        before=int(d["before"]), after=int(d["after"]),
        overlap_before=tuple(d["overlap_before"]), overlap_after=tuple(d["overlap_after"]),
        cached=bool(d["cached"]), frames=frames,
    )
