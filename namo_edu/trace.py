"""Search traces: a plain-data record of every search, replayed without physics (design §3.2).

A :class:`SearchTrace` holds

* ``states`` — world states, stored once each and referred to by index;
* ``regions`` — the regions searches tried to clear (footprints, Level-2 sweeps), as
  polygons, by index;
* ``nodes`` — one :class:`TraceNode` per push tried: its tree parent, level, the push, its
  outcome, the states before and after, and the animation frames;
* ``events`` — every step in order, as the typed events of :mod:`namo_edu.events` (IDBFS
  depth raised, footprint sampled, sub-goal started, task queued, node expanded, push
  simulated, blocking object found, pruned with its rule and reason, sub-goal solved, plan
  found), each with the BFS queue after it; the trace records what the search produces.

Nothing here imports pymunk or a planner: a trace saved to JSON reloads and is stepped
through anywhere. Queries such as :meth:`SearchTrace.queue_at` are pure functions of the
trace and a cursor: they read the events' fields.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from .events import EVENT_TYPES, Event, TraceEvent, from_record, replay
from .files import (
    _join,
    _kind,
    _Reader,
    parse_json_text,
    read_text,
    scenario_from_dict,
    scenario_to_dict,
    write_json_atomic,
)
from .model import Frame, NamoError, Point, Pose, Scenario, WorldState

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
    events : list of Event
        Every step, in order (:mod:`namo_edu.events`).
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
    events: list[Event] = field(default_factory=list)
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

    def record(self, event: Event) -> None:
        """Record the next event, as the search or a planner produced it.

        Parameters
        ----------
        event
            A typed event of :mod:`namo_edu.events`.
        """
        self.events.append(event)

    def emit(self, kind: str, **data: Any) -> None:
        """Record the next event from its kind name and trace-file fields.

        Parameters
        ----------
        kind
            ``depth``, ``placement``, ``subgoal``, ``queued``, ``level``, ``expand``,
            ``push``, ``blocker``, ``pruned``, ``solved``, ``subgoal_failed``, ``shrink``
            or ``plan`` (the keys of :data:`namo_edu.events.EVENT_TYPES`); another kind is
            recorded as a :class:`TraceEvent`.
        **data
            Its plain-data fields (JSON-able); derived fields (``queue``, …) are left empty.
        """
        self.events.append(from_record(kind, data) if kind in EVENT_TYPES else TraceEvent(kind, data))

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
        drops what still waits. The event holds the queue (:attr:`namo_edu.events.Event.queue`).

        Parameters
        ----------
        step
            An event index (past the end: the last event).

        Returns
        -------
        list of (int, str, int)
            Front first (:class:`namo_edu.events.QueuedTask` tuples).
        """
        if not self.events:
            return []
        return list(self.events[min(step, len(self.events) - 1)].queue)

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
        """Read a ``namo-edu/trace@1`` document, checking every field the explorers read.

        A missing key or a value of the wrong kind is refused with one line that names the
        field, e.g. ``trace.json: nodes[3].before: must be the index of a state (0 … 41),
        got 57``: the states, regions and nodes, every event's fields by its kind (as the
        narration and the views read them), the RRT attempts and their trees.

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
            A wrong format, a missing key or a malformed field, naming it.
        namo_edu.model.ScenarioError
            An invalid embedded scene.

        Examples
        --------
        >>> doc = SearchTrace("demo", "straight").to_dict()
        >>> SearchTrace.from_dict(doc).planner
        'straight'
        >>> del doc["states"]
        >>> SearchTrace.from_dict(doc, "trace.json")
        Traceback (most recent call last):
        ...
        namo_edu.trace.TraceError: trace.json: states: missing required key
        """
        r = _TraceReader(source)
        if not isinstance(data, dict) or data.get("format") != TRACE_FORMAT:
            raise TraceError(source, "format", f"must be {TRACE_FORMAT!r}")
        r.require(data, "", ("scenario", "planner", "states", "regions", "nodes", "events"))
        scene = None
        if data.get("scene") is not None:
            scene = scenario_from_dict(data["scene"], f"{source}: scene")
        r.names = set(scene.names) if scene is not None else None
        n_objects = len(scene.obstacles) if scene is not None else None
        states = [r.state(st, f"states[{i}]") for i, st in enumerate(r.items(data["states"], "states"))]
        for i, st in enumerate(states):
            if n_objects is not None and len(st.poses) != n_objects:
                raise r.fail(f"states[{i}]", f"must hold {n_objects} poses (one per object of the scene), "
                             f"got {len(st.poses)}")
        regions = [r.region(g, f"regions[{i}]") for i, g in enumerate(r.items(data["regions"], "regions"))]
        raw_nodes = r.items(data["nodes"], "nodes")
        r.sizes = {"node": len(raw_nodes), "state": len(states), "region": len(regions)}
        trace = cls(r.value(data["scenario"], "scenario", "str"), r.value(data["planner"], "planner", "str"),
                    states, regions)
        trace.scene = scene
        trace.nodes = [r.node(n, i) for i, n in enumerate(raw_nodes)]
        rrt = data.get("rrt", [])
        trace.rrt = [r.attempt(a, f"rrt[{i}]") for i, a in enumerate(r.items(rrt, "rrt"))]
        r.sizes["attempt"] = len(trace.rrt)
        records = [r.event(e, f"events[{i}]") for i, e in enumerate(r.items(data["events"], "events"))]
        trace.events = replay(records, trace.nodes)
        reading = data.get("reading")
        if reading is not None and not isinstance(reading, dict):
            raise r.fail("reading", f"must be an object (the switches of design §1.1), got {_kind(reading)}")
        trace.reading = dict(reading or {})
        trace._state_index = {st: i for i, st in enumerate(states)}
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


#: What each kind of event must hold — the fields the queries, the narration and the views
#: read — and of what kind: ``node`` / ``attempt`` an index of a node / an RRT attempt, ``name``
#: an object of the scene, ``blocking`` one or ``"wall"``.
_EVENT_FIELDS: dict[str, dict[str, str]] = {
    "depth": {"depth": "int"},
    "placement": {"index": "int", "depth": "int"},
    "subgoal": {"node": "node", "object": "name", "overlapping": "names"},
    "queued": {"node": "node", "object": "name", "level": "int"},
    "level": {"level": "int", "object": "name"},
    "expand": {"node": "node", "object": "name", "level": "int"},
    "push": {"node": "node", "object": "name", "angle": "number", "status": "str", "cached": "bool"},
    "blocker": {"node": "node", "object": "blocking", "blocked": "name"},
    "pruned": {"reason": "str"},
    "solved": {"node": "node", "object": "name", "pushes": "int"},
    "subgoal_failed": {"object": "name", "depth_limit": "int"},
    "shrink": {"attempt": "attempt", "sample": "int", "scale": "number", "area": "number", "success": "bool",
               "reason": "str"},
    "plan": {"success": "bool", "reason": "str", "pushes": "int"},
}
_STATUSES = ("root", "cleared", "blocked", "infeasible", "capped")
_RESULTS = ("solved", "subgoal", "failed", "")


class _TraceReader(_Reader):
    """The field checks of :meth:`SearchTrace.from_dict`: each names the field at fault."""

    def __init__(self, source: str) -> None:
        super().__init__(source, TraceError)
        self.names: set[str] | None = None  # the scene's objects, when the trace holds its scene
        self.sizes: dict[str, int] = {}

    def require(self, d: Any, fld: str, keys: tuple[str, ...]) -> dict[str, Any]:
        if not isinstance(d, dict):
            raise self.fail(fld, f"must be a JSON object, got {_kind(d)}")
        for k in keys:
            if k not in d:
                raise self.fail(_join(fld, k), "missing required key")
        return d

    def items(self, v: Any, fld: str) -> list[Any]:
        if isinstance(v, tuple):  # a document made by to_dict, not read from JSON
            v = list(v)
        if not isinstance(v, list):
            raise self.fail(fld, f"must be a list, got {_kind(v)}")
        return v

    def numbers(self, value: Any, fld: str, n: int) -> list[float]:
        return super().numbers(list(value) if isinstance(value, tuple) else value, fld, n)

    def integer(self, v: Any, fld: str, low: int = 0) -> int:
        if isinstance(v, bool) or not isinstance(v, int):
            raise self.fail(fld, f"must be an integer, got {_kind(v)}")
        if v < low:
            raise self.fail(fld, f"must be ≥ {low}, got {v}")
        return v

    def index(self, v: Any, fld: str, what: str) -> int:
        """An index into the trace's nodes, states, regions or RRT attempts (``what``)."""
        n = self.sizes[what]
        if isinstance(v, bool) or not isinstance(v, int) or not 0 <= v < n:
            among = f"0 … {n - 1}" if n else "there is none"
            label = {"attempt": "an RRT attempt"}.get(what, f"a {what}")
            raise self.fail(fld, f"must be the index of {label} ({among}), got {v!r}")
        return v

    def boolean(self, v: Any, fld: str) -> bool:
        if not isinstance(v, bool):
            raise self.fail(fld, f"must be true or false, got {_kind(v)}")
        return v

    def name(self, v: Any, fld: str, wall: bool = False) -> str:
        if not isinstance(v, str):
            raise self.fail(fld, f"must be an object's name, got {_kind(v)}")
        if self.names is not None and v not in self.names and not (wall and v == "wall"):
            raise self.fail(fld, f"no object {v!r} in the trace's scene")
        return v

    def names_of(self, v: Any, fld: str) -> tuple[str, ...]:
        return tuple(self.name(x, f"{fld}[{i}]") for i, x in enumerate(self.items(v, fld)))

    def state(self, v: Any, fld: str) -> WorldState:
        return WorldState(tuple(self.pose(p, f"{fld}[{j}]") for j, p in enumerate(self.items(v, fld))))

    def pose(self, v: Any, fld: str) -> Pose:
        x, y, theta = self.numbers(v, fld, 3)
        return Pose(x, y, theta)

    def region(self, v: Any, fld: str) -> list[list[Point]]:
        return [self.points(poly, f"{fld}[{j}]") for j, poly in enumerate(self.items(v, fld))]

    def points(self, v: Any, fld: str) -> list[Point]:
        out: list[Point] = []
        for i, p in enumerate(self.items(v, fld)):
            x, y = self.numbers(p, f"{fld}[{i}]", 2)
            out.append((x, y))
        return out

    def value(self, v: Any, fld: str, kind: str) -> Any:
        if kind in ("node", "attempt"):
            return self.index(v, fld, kind)
        if kind == "int":
            return self.integer(v, fld)
        if kind == "number":
            return self.number(v, fld)
        if kind == "bool":
            return self.boolean(v, fld)
        if kind in ("name", "blocking"):
            return self.name(v, fld, wall=kind == "blocking")
        if kind == "names":
            return self.names_of(v, fld)
        if not isinstance(v, str):
            raise self.fail(fld, f"must be a string, got {_kind(v)}")
        return v

    def node(self, d: Any, i: int) -> TraceNode:
        fld = f"nodes[{i}]"
        d = self.require(d, fld, tuple(TraceNode.__dataclass_fields__))
        if d["id"] != i or isinstance(d["id"], bool):
            raise self.fail(f"{fld}.id", f"must be {i} (the node's place in the list), got {d['id']!r}")
        status, result = d["status"], d["result"]
        if status not in _STATUSES:
            raise self.fail(f"{fld}.status", f"must be one of {', '.join(_STATUSES)}, got {status!r}")
        if result not in _RESULTS:
            raise self.fail(f"{fld}.result", f"must be solved, subgoal, failed or \"\", got {result!r}")
        root = status == "root"
        frames = tuple(self.frame(f, f"{fld}.frames[{k}]")
                       for k, f in enumerate(self.items(d["frames"], f"{fld}.frames")))
        return TraceNode(
            id=i, parent=None if d["parent"] is None else self.index(d["parent"], f"{fld}.parent", "node"),
            level=self.integer(d["level"], f"{fld}.level"),
            depth_limit=self.integer(d["depth_limit"], f"{fld}.depth_limit"),
            placement=self.integer(d["placement"], f"{fld}.placement"),
            subgoal=self.name(d["subgoal"], f"{fld}.subgoal"),
            object=None if root and d["object"] is None else self.name(d["object"], f"{fld}.object"),
            angle=None if root and d["angle"] is None else self.number(d["angle"], f"{fld}.angle"),
            region=self.index(d["region"], f"{fld}.region", "region"),
            goal=self.name(d["goal"], f"{fld}.goal"), status=status, result=result,
            distance=self.number(d["distance"], f"{fld}.distance"),
            blocking=None if d["blocking"] is None else self.name(d["blocking"], f"{fld}.blocking", True),
            moved=self.names_of(d["moved"], f"{fld}.moved"),
            before=self.index(d["before"], f"{fld}.before", "state"),
            after=self.index(d["after"], f"{fld}.after", "state"),
            overlap_before=self.names_of(d["overlap_before"], f"{fld}.overlap_before"),
            overlap_after=self.names_of(d["overlap_after"], f"{fld}.overlap_after"),
            cached=self.boolean(d["cached"], f"{fld}.cached"), frames=frames,
        )

    def frame(self, f: Any, fld: str) -> Frame:
        f = self.require(f, fld, ("t", "pusher", "poses"))
        poses = []
        for k, entry in enumerate(self.items(f["poses"], f"{fld}.poses")):
            if not isinstance(entry, list | tuple) or len(entry) != 2:
                raise self.fail(f"{fld}.poses[{k}]", "must be [name, [x, y, theta]]")
            at = f"{fld}.poses[{k}]"
            poses.append((self.name(entry[0], f"{at}[0]"), self.pose(entry[1], f"{at}[1]")))
        pusher = None if f["pusher"] is None else self.pose(f["pusher"], f"{fld}.pusher")
        return Frame(self.number(f["t"], f"{fld}.t"), pusher, tuple(poses))

    def event(self, e: Any, fld: str) -> tuple[str, dict[str, Any]]:
        e = self.require(e, fld, ("kind",))
        kind = self.value(e["kind"], f"{fld}.kind", "str")
        fields = dict(_EVENT_FIELDS.get(kind, {}))
        if kind == "placement":  # a straight path's placement, or a candidate path of mincol
            fields.update({"scale": "number"} if "path" in e else {"center": "point", "angle": "number"})
            if e.get("objects"):
                fields.update({"objects": "names", "overlap": "number"})
        elif kind == "pruned" and "placement" not in e:
            fields.update({"node": "node", "object": "name"})
        if kind == "pruned" and "rule" in e:  # a file older than the field has none
            fields["rule"] = "str"
        if "node" in e:
            fields.setdefault("node", "node")
        self.require(e, fld, tuple(fields))
        for key, what in fields.items():
            if what == "point":
                self.numbers(e[key], f"{fld}.{key}", 2)
            else:
                self.value(e[key], f"{fld}.{key}", what)
        if kind == "queued" and e.get("position") is not None:
            self.integer(e["position"], f"{fld}.position")
        if kind == "placement" and "path" in e:
            self.path(e["path"], f"{fld}.path")
        return kind, {k: v for k, v in e.items() if k != "kind"}

    def path(self, v: Any, fld: str) -> int:
        """A list of poses (a path, a tree's nodes), checked at once; element by element on failure.

        Returns the number of poses.
        """
        if not self.items(v, fld):
            return 0
        try:
            a = np.asarray(v, dtype=float)
            ok = a.ndim == 2 and a.shape[1] == 3 and bool(np.isfinite(a).all())
        except (TypeError, ValueError):
            ok = False
        if not ok:
            for i, p in enumerate(v):
                self.pose(p, f"{fld}[{i}]")
            raise self.fail(fld, "must be a list of [x, y, theta]")
        return len(v)

    def attempt(self, a: Any, fld: str) -> dict[str, Any]:
        a = self.require(a, fld, ("sample", "depth", "scale", "area", "success", "reason", "start_tree",
                                  "goal_tree", "meet", "path"))
        for key, what in (("sample", "int"), ("depth", "int"), ("scale", "number"), ("area", "number"),
                          ("success", "bool"), ("reason", "str")):
            self.value(a[key], f"{fld}.{key}", what)
        for key in ("start_tree", "goal_tree"):
            tree = self.require(a[key], f"{fld}.{key}", ("q", "parent"))
            n = self.path(tree["q"], f"{fld}.{key}.q")
            if n == 0:
                raise self.fail(f"{fld}.{key}.q", "must hold the tree's root at least")
            parent = self.items(tree["parent"], f"{fld}.{key}.parent")
            if len(parent) != n:
                raise self.fail(f"{fld}.{key}.parent", f"must have one entry per node ({n}), "
                                f"got {len(parent)}")
            p = np.asarray(parent)
            if p.dtype.kind != "i" or not ((p >= -1) & (p < n)).all():
                k = next(k for k, v in enumerate(parent)
                         if isinstance(v, bool) or not isinstance(v, int) or not -1 <= v < n)
                raise self.fail(f"{fld}.{key}.parent[{k}]", f"must be a node index or -1, got {parent[k]!r}")
        if a["meet"] is not None:
            self.numbers(a["meet"], f"{fld}.meet", 3)
        self.path(a["path"], f"{fld}.path")
        return dict(a)
