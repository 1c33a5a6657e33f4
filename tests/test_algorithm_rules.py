"""Tests that catch a wrong algorithm: the rules of the means-end BFS push search, of
RRT-Connect and its shrink ladder, and of IDBFS, checked on what the searches record.

The push search is checked by :func:`audit_search`. It replays a trace's events against a
model of the BFS queue of its own and asserts, event by event, the rules of paper
Sec. IV-B and IV-C:

* every expansion takes the task at the front of the queue, and the levels expanded in one
  sub-goal's search never go down (breadth first);
* no task — (state, object, region, means-end chain) — is expanded twice: the second time
  it is pruned as a duplicate, and only then;
* a retry of the object above in the chain goes to the front of the queue (in order, ahead
  of every task that waited), a blocking object's task to the back;
* a blocking object's task starts from the state before the failed push, and its region is
  the region the blocked object would sweep (:func:`~namo_edu.geometry.push_sweep`);
* a solved sub-goal leaves fewer objects on the footprint than before it, counted with
  :func:`~namo_edu.geometry.overlapping` on the recorded states;
* no object is pushed more than k times in one footprint's plan, and a task is pruned for
  k only when its object has used them;
* a sub-goal fails only once its queue is empty.

Small hand-built rooms make each rule decide an exact outcome. Most use
:func:`kinematic`, a fake ``simulate_fn`` (the object slides, nothing else moves), so that
the outcome of every push can be worked out by hand; the paper's figures run on the
real physics.

``benchmarks/mutation_check.py`` breaks each rule in a copy of the package and runs this
file: every broken rule must make a test here fail.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pytest
import shapely
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from numpy.typing import NDArray
from shapely.geometry import MultiPolygon, Polygon
from shapely.geometry.base import BaseGeometry

from namo_edu import scenarios
from namo_edu.geometry import overlapping, push_sweep
from namo_edu.model import Obstacle, Pose, Push, PushOutcome, PushStatus, Scenario, WorldState
from namo_edu.planners import PlanResult, plan
from namo_edu.polygon import AREA_EPS
from namo_edu.push_search import Budget, ClearResult, PushSearch, SearchSettings, free_travel
from namo_edu.rrt import RRTResult, interpolate, plan_path, se2_extend_fn, shrink_scales, shrinking_rrt
from namo_edu.trace import SearchTrace, TraceNode

SimulateFn = Callable[[WorldState, Push, BaseGeometry | None], PushOutcome]


def deg(angle: float | None) -> int | None:
    return None if angle is None else round(math.degrees(angle))


def box(name: str, x0: float, y0: float, x1: float, y1: float, movable: bool = True) -> Obstacle:
    return Obstacle(name, ((x0, y0), (x1, y0), (x1, y1), (x0, y1)), movable)


def room(name: str, *obstacles: Obstacle, size: tuple[float, float] = (20.0, 10.0)) -> Scenario:
    """A hand-built room; start and goal are not used by the search tests."""
    return Scenario(name, (0.0, 0.0, *size), obstacles, Pose(1.0, 1.0), Pose(size[0] - 1.0, 1.0))


# ---------------------------------------------------------------------------- a fake physics


def kinematic(scene: Scenario, *, step: float = 0.25, rule2: bool = True) -> SimulateFn:
    """A fake ``simulate_fn``: the pushed object slides, ``step`` cm at a time; nothing else moves.

    The push ends (paper Sec. IV-B) when the object would touch another object (``blocked``
    by it; ``"wall"`` for a fixed one) or leave the room (``"wall"``), at the push's cap
    (``capped``), or — with ``rule2`` — as soon as it has left the region (``cleared``).
    Without ``rule2`` every push runs its full distance and is ``cleared`` if it ends off
    the region, so that pushes towards different regions can end in the same state.
    """
    walls = shapely.box(*scene.room)

    def simulate(state: WorldState, push: Push, region: BaseGeometry | None) -> PushOutcome:
        i = scene.index(push.object)
        polys = scene.polygons(state)
        me = Polygon(polys[i])
        others = [(o, Polygon(p)) for j, (o, p) in enumerate(zip(scene.obstacles, polys, strict=True))
                  if j != i]
        cap = push.max_distance if push.max_distance is not None else 10.0
        ux, uy = math.cos(push.angle), math.sin(push.angle)
        d, blocking = 0.0, None
        status: PushStatus = "capped"
        for k in range(1, 10_000):
            if d >= cap:
                break
            nd = min(cap, k * step)
            moved = shapely.affinity.translate(me, ux * nd, uy * nd)
            if not walls.contains(moved):
                status, blocking = "blocked", "wall"
                break
            hit = next((o for o, p in others if moved.intersection(p).area > AREA_EPS), None)
            if hit is not None:
                status, blocking = "blocked", hit.name if hit.movable else "wall"
                break
            d = nd
            if rule2 and region is not None and moved.intersection(region).area <= AREA_EPS:
                status = "cleared"
                break
        p = state.poses[i]
        after = state.replace({i: Pose(p.x + ux * d, p.y + uy * d, p.theta)})
        if not rule2 and region is not None:
            end = Polygon(scene.obstacles[i].placed(after.poses[i]))
            if end.intersection(region).area <= AREA_EPS:
                status, blocking = "cleared", None
        return PushOutcome(push, status, d, after, blocking, (push.object,) if d > 0 else ())

    return simulate


def clear(
    scene: Scenario, footprint: BaseGeometry, depth_limit: int, *, simulate_fn: SimulateFn | None = None,
    order: Sequence[str] | None = None, **options: Any,
) -> tuple[ClearResult, SearchTrace, SearchSettings]:
    """One ``clear_footprint`` call on the initial state, with the kinematic fake by default."""
    s = SearchSettings(**{"directions": 4, **options})
    trace = SearchTrace(scene.name, "test", scene=scene)
    search = PushSearch(scene, simulate_fn or kinematic(scene), s, trace, Budget(60.0, 5000))
    rank = (lambda name: float(order.index(name))) if order is not None else None
    result = search.clear_footprint(scene.initial_state(), footprint, depth_limit, 0, order=rank)
    return result, trace, s


def plan_of(pushes: Sequence[Any]) -> list[tuple[str, int | None, int]]:
    return [(p.object, deg(p.angle), p.level) for p in pushes]


# ---------------------------------------------------------------------------- the audit


@dataclass(frozen=True)
class _Task:
    node: int  # the node it hangs under: the ``node`` of its queued and expand events
    obj: str
    level: int
    start: int  # state id
    region: int  # region id
    stack: tuple[tuple[str, int], ...]  # the means-end chain above it: (object, region)
    chain: tuple[int, ...]  # the pushes made on the way (node ids)


@dataclass
class Audit:
    """What :func:`audit_search` saw, so that a test can ask that a rule was exercised."""

    expansions: int = 0
    duplicates: int = 0
    retries: list[int] = field(default_factory=list)  # the queue position of each retry
    waiting_at_retry: list[int] = field(default_factory=list)  # tasks behind a retry when queued
    blockers: int = 0
    solved: int = 0
    failed: int = 0
    k_pruned: int = 0
    solutions: list[list[tuple[str, int | None, int]]] = field(default_factory=list)


def region_geometry(trace: SearchTrace, rid: int) -> BaseGeometry:
    polys = [Polygon(p) for p in trace.regions[rid]]
    return polys[0] if len(polys) == 1 else MultiPolygon(polys)


def _region_key(geom: BaseGeometry) -> tuple[tuple[float, ...], ...]:
    parts = getattr(geom, "geoms", [geom])
    return tuple(tuple(round(c, 9) for xy in list(p.exterior.coords)[:-1] for c in xy) for p in parts)


def audit_search(trace: SearchTrace, settings: SearchSettings) -> Audit:
    """Replay the push search's events against a model of its queue; assert its rules.

    See the module docstring for the rules. ``settings`` gives k and the push cap the
    search ran with. Returns what was seen.
    """
    scene = trace.scene
    assert scene is not None
    nodes, states, events = trace.nodes, trace.states, trace.events
    geoms: dict[int, BaseGeometry] = {}
    keys: dict[tuple[tuple[float, ...], ...], int] = {}
    keyed = [0]

    def geom(rid: int) -> BaseGeometry:
        if rid not in geoms:
            geoms[rid] = region_geometry(trace, rid)
        return geoms[rid]

    def region_of(g: BaseGeometry) -> int | None:
        """The trace's region of the same shape as ``g``, or None."""
        while keyed[0] < len(trace.regions):  # key the regions recorded since the last call
            keys.setdefault(_region_key(geom(keyed[0])), keyed[0])
            keyed[0] += 1
        found = keys.get(_region_key(g))
        if found is None:  # not the same coordinates: the same shape, up to rounding?
            found = next((r for r in range(len(trace.regions))
                          if geom(r).symmetric_difference(g).area < 1e-9), None)
        return found

    def polygon(sid: int, name: str) -> tuple[tuple[float, float], ...]:
        return scene.obstacles[scene.index(name)].placed(states[sid].poses[scene.index(name)])

    def on_footprint(sid: int) -> tuple[str, ...]:
        return overlapping(scene, states[sid], geom(fp))

    seen = Audit()
    queue: list[_Task] = []
    current: _Task | None = None
    last_push: TraceNode | None = None
    root: TraceNode | None = None
    expanded: set[tuple[int, str, int, tuple[tuple[str, int], ...]]] = set()
    used: dict[str, int] = {}
    k_max: int | None = None
    fp, before, retries_now, levels_now, after_out = -1, 0, 0, 0, False
    for idx, ev in enumerate(events):
        d = ev.data
        where = f"event {idx} ({ev.kind} {d})"
        if ev.kind == "placement":  # a new footprint: a new clear_footprint call
            used, k_max, queue, current, root = {}, None, [], None, None
        elif ev.kind == "subgoal":
            root = nodes[int(d["node"])]
            assert root.status == "root" and root.subgoal == d["object"], where
            fp, queue, current, expanded, levels_now = root.region, [], None, set(), 1
            if k_max is None:  # k: the objects initially on the footprint (Sec. III)
                k_max = settings.pushes_per_object or max(1, len(root.overlap_before))
            before = len(on_footprint(root.before))
            assert on_footprint(root.before) == root.overlap_before, where
            assert root.subgoal in root.overlap_before, where
        elif ev.kind == "queued":
            assert root is not None, where
            n, pos = int(d["node"]), d.get("position")
            if current is None:  # the sub-goal's first task: its object, Level 1, the footprint
                assert n == root.id and pos is None and not queue, where
                task = _Task(n, root.subgoal, 1, root.before, fp, (), ())
                queue.append(task)
            elif after_out:  # the object was already out: go on up the chain, at the front
                up_obj, up_region = current.stack[-1]
                task = _Task(n, up_obj, current.level, current.start, up_region, current.stack[:-1],
                             current.chain)
                assert n == current.node and pos == 0, where
                queue.insert(0, task)
            else:
                assert last_push is not None and n == last_push.id, where
                if last_push.result == "subgoal":  # means-end: retry the object above
                    up_obj, up_region = current.stack[-1]
                    task = _Task(n, up_obj, current.level, last_push.after, up_region, current.stack[:-1],
                                 (*current.chain, n))
                    assert pos == retries_now, f"{where}: a retry goes to the front of the queue, in order"
                    seen.retries.append(int(pos))
                    seen.waiting_at_retry.append(len(queue) - retries_now)
                    queue.insert(int(pos), task)
                    retries_now += 1
                else:  # the push failed: its blocking object must leave what it would sweep
                    assert last_push.result == "failed" and pos is None, where
                    blocker = last_push.blocking
                    assert d["object"] == blocker and scene.obstacle(str(blocker)).movable, where
                    angle = float(last_push.angle or 0.0)
                    vertices = polygon(current.start, current.obj)
                    cap = settings.push_distance
                    reach = cap if cap is not None else free_travel(vertices, angle, scene.room)
                    sweep = region_of(push_sweep(vertices, angle, geom(current.region), reach))
                    assert sweep is not None, f"{where}: no region of the trace is the blocked object's sweep"
                    task = _Task(n, str(blocker), current.level + 1, current.start, sweep,
                                 (*current.stack, (current.obj, current.region)), current.chain)
                    seen.blockers += 1
                    queue.append(task)
            assert (d["object"], int(d["level"])) == (task.obj, task.level), where
            after_out = False
        elif ev.kind == "expand":
            assert queue, f"{where}: expanded from an empty queue"
            front = queue.pop(0)
            assert (int(d["node"]), d["object"], int(d["level"])) == (front.node, front.obj, front.level), \
                f"{where}: the expansion is not the front task {front}"
            assert front.level >= levels_now, f"{where}: Level {front.level} after Level {levels_now}"
            levels_now = front.level
            current, retries_now, last_push, after_out = front, 0, None, False
            key = (front.start, front.obj, front.region, front.stack)
            nxt = events[idx + 1] if idx + 1 < len(events) else None
            duplicate = (nxt is not None and nxt.kind == "pruned"
                         and nxt.data["rule"] == "duplicate")
            assert duplicate == (key in expanded), f"{where}: duplicate {duplicate}, seen {key in expanded}"
            expanded.add(key)
            seen.expansions += 1
            seen.duplicates += duplicate
            if duplicate:
                current = None
        elif ev.kind == "pruned" and current is not None:
            rule = d["rule"]
            assert int(d["node"]) == current.node and d["object"] == current.obj, where
            if rule == "k-pushes":
                assert k_max is not None
                pushes = used.get(current.obj, 0) + sum(nodes[i].object == current.obj for i in current.chain)
                assert pushes >= k_max, f"{where}: pruned after {pushes} of {k_max} pushes"
                seen.k_pruned += 1
                current = None
            elif rule == "already-out":
                out = overlapping(scene, states[current.start], geom(current.region))
                assert current.obj not in out, where
                after_out = True
        elif ev.kind == "push":
            assert current is not None and root is not None and k_max is not None, where
            node = nodes[int(d["node"])]
            assert (node.parent, node.object, node.level, node.before, node.region) == (
                current.node, current.obj, current.level, current.start, current.region), \
                f"{where}: node {node} is not a push of the task {current}"
            assert node.goal == (current.stack[-1][0] if current.stack else root.subgoal), where
            obj = str(node.object)
            pushes = used.get(obj, 0) + sum(nodes[i].object == obj for i in current.chain)
            assert pushes < k_max, f"{where}: push {pushes + 1} of {node.object}, k = {k_max}"
            top = not current.stack
            if node.result == "solved":  # Sec. IV-C: the sub-goal test
                assert top and node.status == "cleared", where
                assert len(on_footprint(node.after)) < before, \
                    f"{where}: solved with {on_footprint(node.after)} on the footprint, {before} before"
            elif node.status == "cleared":
                assert node.result == ("failed" if top else "subgoal"), where
                if top:
                    assert len(on_footprint(node.after)) >= before, where
            else:
                assert node.result == "failed", where
            last_push = node
        elif ev.kind == "solved":
            assert current is not None and root is not None, where
            n = int(d["node"])
            if last_push is not None and n == last_push.id:
                state, chain = last_push.after, (*current.chain, n)
            else:  # the chain's last push had already moved the sub-goal object off
                assert n == current.node and after_out, where
                state, chain = current.start, current.chain
            assert d["object"] == root.subgoal, where
            assert len(on_footprint(state)) < before, f"{where}: the sub-goal test fails"
            for i in chain:
                used[str(nodes[i].object)] = used.get(str(nodes[i].object), 0) + 1
            seen.solved += 1
            seen.solutions.append(plan_of([nodes[i] for i in chain]))
            queue, current = [], None
        elif ev.kind == "subgoal_failed":
            assert not queue, f"{where}: the sub-goal failed with {len(queue)} tasks still queued"
            seen.failed += 1
            current = None
    return seen


def expansions(trace: SearchTrace) -> list[tuple[str, int]]:
    """(object, level) of every expansion, in order."""
    return [(str(e.data["object"]), int(e.data["level"])) for e in trace.events if e.kind == "expand"]


# ---------------------------------------------------------------------------- hand-built rooms

#: The footprint of most hand-built rooms: a band across the room, 2 < y < 4.5.
BAND = shapely.box(0.0, 2.0, 20.0, 4.5)


def front_scene() -> Scenario:
    """o on the band, b1 above it and b2 below it: o can only leave the band up or down."""
    return room("front", box("o", 9.0, 2.5, 11.0, 4.0), box("b1", 9.0, 5.0, 11.0, 6.5),
                box("b2", 9.0, 0.25, 11.0, 1.75))


def test_a_retry_goes_to_the_front_of_the_queue_ahead_of_waiting_level2_tasks() -> None:
    """Level 1 queues b1's task (o's push up) then b2's (o's push down). b1 leaves o's way
    three times (right, up, left): the three retries of o go ahead of b2's waiting task, in
    order, and the first solves the sub-goal — b2 is never expanded."""
    scene = front_scene()
    result, trace, s = clear(scene, BAND, 2)
    assert result.success
    assert plan_of(result.pushes) == [("b1", 0, 2), ("o", 90, 2)]
    assert expansions(trace) == [("o", 1), ("b1", 2), ("o", 2)]
    level1 = [(deg(n.angle), n.status, n.blocking) for n in trace.nodes if n.level == 1]
    assert level1 == [(90, "blocked", "b1"), (270, "blocked", "b2")]  # sideways: cannot leave the band
    b1 = [(deg(n.angle), n.result) for n in trace.nodes if n.object == "b1"]
    assert b1 == [(0, "subgoal"), (90, "subgoal"), (180, "subgoal"), (270, "failed")]
    seen = audit_search(trace, s)
    assert seen.retries == [0, 1, 2] and seen.waiting_at_retry == [1, 1, 1]  # b2's task waited behind
    assert seen.blockers == 2 and seen.solutions == [plan_of(result.pushes)]


def test_a_blocking_objects_region_is_what_the_blocked_object_would_sweep() -> None:
    scene = front_scene()
    result, trace, s = clear(scene, BAND, 2)
    b1 = [n for n in trace.nodes if n.object == "b1"]
    assert b1 and {n.region for n in b1} == {b1[0].region}
    o_up = trace.nodes[b1[0].parent or 0]
    assert (o_up.object, deg(o_up.angle), o_up.blocking) == ("o", 90, "b1")
    expected = push_sweep(scene.obstacle("o").vertices, math.pi / 2, BAND, 10.0)
    region = region_geometry(trace, b1[0].region)
    assert region.symmetric_difference(expected).area < 1e-9
    # o must rise 2 cm to leave the band (plus the 0.1 cm margin): x 9 … 11, y 2.5 … 6.1
    assert [round(v, 6) for v in region.bounds] == [9.0, 2.5, 11.0, 6.1]
    assert region.symmetric_difference(BAND).area > 1.0
    assert all(n.before == o_up.before for n in b1)  # from the state before Level 1
    audit_search(trace, s)


def duplicate_scene() -> Scenario:
    """o on a band across the room, under the wide b, under a fixed lid: o's three upward
    pushes (45°, 90°, 135°) are blocked by b; b can only slide sideways, and o never gets
    off the band (the lid stops it), so every retry of o fails."""
    return room("duplicate", box("o", 9.0, 0.5, 11.0, 2.5), box("b", 7.0, 3.2, 13.0, 4.2),
                box("lid", 0.0, 4.9, 20.0, 10.0, movable=False))


def test_a_task_already_expanded_is_pruned_as_a_duplicate() -> None:
    """Without rule 2 b always slides the full 4 cm, so b's tasks for o's 45° and 90° pushes
    both leave the state "b 4 cm left", and those for 90° and 135° "b 4 cm right": o's retry
    from each of those states is expanded once, and its second copy pruned."""
    scene = duplicate_scene()
    band = shapely.box(0.0, 0.0, 20.0, 3.0)
    result, trace, s = clear(scene, band, 2, simulate_fn=kinematic(scene, rule2=False), directions=8,
                             push_distance=4.0)
    assert not result.success and result.reason == "sub-goal o has no plan within Level 2"
    level1 = [(deg(n.angle), n.blocking) for n in trace.nodes if n.level == 1 and n.status == "blocked"]
    assert level1 == [(45, "b"), (90, "b"), (135, "b"), (225, "wall"), (270, "wall"), (315, "wall")]
    assert expansions(trace) == [("o", 1), ("b", 2), ("o", 2), ("b", 2), ("o", 2), ("o", 2), ("b", 2),
                                 ("o", 2)]
    pruned = [e.data for e in trace.events
              if e.kind == "pruned" and e.data["rule"] == "duplicate"]
    assert [d["object"] for d in pruned] == ["o", "o"]
    seen = audit_search(trace, s)
    assert (seen.expansions, seen.duplicates, seen.failed) == (8, 2, 1)


def dragging(scene: Scenario) -> SimulateFn:
    """The kinematic fake, except that o's push up drags c onto the band."""
    base = kinematic(scene)
    c = scene.index("c")

    def simulate(state: WorldState, push: Push, region: BaseGeometry | None) -> PushOutcome:
        out = base(state, push, region)
        if push.object == "o" and deg(push.angle) == 90:
            return PushOutcome(push, out.status, out.distance, out.state.replace({c: Pose(16.0, 3.25)}),
                               out.blocking, ("o", "c"))
        return out

    return simulate


def test_a_push_that_brings_another_object_onto_the_footprint_does_not_solve_the_sub_goal() -> None:
    """o's push up takes it off the band but drags c on: as many objects on the footprint as
    before, so not a solution (Sec. IV-C); o's push down, which leaves c where it was, is."""
    scene = room("drag", box("o", 9.0, 2.5, 11.0, 4.0), box("c", 15.0, 6.0, 17.0, 8.0))
    result, trace, s = clear(scene, BAND, 1, simulate_fn=dragging(scene))
    assert result.success and plan_of(result.pushes) == [("o", 270, 1)]
    up = next(n for n in trace.nodes if deg(n.angle) == 90)
    assert (up.status, up.result, up.overlap_after) == ("cleared", "failed", ("c",))
    assert overlapping(scene, result.state, BAND) == ()
    seen = audit_search(trace, s)
    assert seen.solutions == [[("o", 270, 1)]]


def stacked_scene() -> Scenario:
    """a stands on o, both on a tall band: a leaves it by going up, and then stands in o's way."""
    return room("stacked", box("o", 9.0, 0.5, 11.0, 2.0), box("a", 9.0, 2.5, 11.0, 4.0))


TALL_BAND = shapely.box(0.0, 0.0, 20.0, 5.0)


def test_k_pushes_per_object() -> None:
    """Sub-goal a (first): a up, one push. Sub-goal o: o up is blocked by a, which must be
    pushed again (Level 2). The paper's k — 2 objects on the footprint — allows it; k = 1
    prunes a's second push, and the sub-goal fails."""
    scene = stacked_scene()
    two, trace2, s2 = clear(scene, TALL_BAND, 2, order=["a", "o"])
    assert two.success and plan_of(two.pushes) == [("a", 90, 1), ("a", 0, 2), ("o", 90, 2)]
    assert audit_search(trace2, s2).k_pruned == 0
    one, trace1, s1 = clear(scene, TALL_BAND, 2, order=["a", "o"], pushes_per_object=1)
    assert not one.success and one.reason == "sub-goal o has no plan within Level 2"
    assert plan_of(one.pushes) == [("a", 90, 1)]
    pruned = [e.data for e in trace1.events if e.kind == "pruned" and e.data["rule"] == "k-pushes"]
    assert [(d["object"], d["reason"]) for d in pruned] == [("a", "a has used its 1 pushes")]
    seen = audit_search(trace1, s1)
    assert (seen.k_pruned, seen.solved, seen.failed) == (1, 1, 1)


# ---------------------------------------------------------------------------- the paper's figures


@pytest.fixture(scope="module")
def fig3() -> PlanResult:
    return plan(scenarios.fig3_scene(), "straight", seed=0)


@pytest.fixture(scope="module")
def fig4() -> PlanResult:
    return plan(scenarios.fig4_scene(), "straight", seed=0)


def test_the_figures_searches_keep_every_rule(fig3: PlanResult, fig4: PlanResult) -> None:
    s = SearchSettings()
    seen3 = audit_search(fig3.trace, s)
    assert seen3.solutions[-2:] == [[("o13", 60, 1)], [("o11", 240, 1)]]
    seen4 = audit_search(fig4.trace, s)
    assert seen4.solutions[-1] == plan_of(fig4.pushes) == [("o14", 0, 2), ("o13", 90, 2)]
    assert seen4.blockers and seen4.retries


def test_fig4_level2_pushes_o14_out_of_o13s_sweep(fig4: PlanResult) -> None:
    tr = fig4.trace
    start = max(tr.steps("placement"))
    pushes = [tr.nodes[e.node] for e in tr.events[start:] if e.kind == "push" and e.node is not None]
    up = next(n for n in pushes if n.level == 1 and deg(n.angle) == 90)
    o14 = [n for n in pushes if n.object == "o14" and n.parent == up.id]
    scene = fig4.scenario
    o13 = scene.obstacles[scene.index("o13")].placed(tr.states[up.before].poses[scene.index("o13")])
    expected = push_sweep(o13, math.pi / 2, region_geometry(tr, up.region), 10.0)
    assert o14 and all(region_geometry(tr, n.region).symmetric_difference(expected).area < 1e-9 for n in o14)
    assert all(n.before == up.before for n in o14)


def test_a_search_with_duplicates_and_a_push_already_made_keeps_every_rule() -> None:
    """The real physics on test_paper_rules' zero-push room: 12 duplicates pruned, and the
    push of a that moved c also served as c's move (c "already out of its region")."""
    obstacles = (
        box("a", 3.45, 1.1, 5.95, 5.3), box("c", 6.8, 1.1, 8.8, 3.1),
        box("f0", 0.02, 5.8, 5.8, 10.98, movable=False), box("f1", 5.8, 6.6, 10.95, 10.98, movable=False),
        box("f2", 15.95, 5.8, 18.98, 10.98, movable=False),
    )
    scene = Scenario("zero_push", (0.0, 0.0, 19.0, 11.0), obstacles, Pose(1.0, 1.75), Pose(18.0, 1.75))
    result = plan(scene, "straight", seed=0)
    assert result.success and plan_of(result.pushes) == [("a", 0, 3), ("a", 15, 3)]
    seen = audit_search(result.trace, SearchSettings())
    assert seen.duplicates == 12
    assert seen.solutions[-1] == plan_of(result.pushes)


# ---------------------------------------------------------------------------- generated rooms


@st.composite
def small_rooms(draw: st.DrawFn) -> tuple[Scenario, BaseGeometry]:
    """3–9 boxes, 1.5–2.25 cm wide, in distinct cells of an 8 × 4 grid of 2.5 cm cells over a
    20 × 10 room (gaps of 0.25–1 cm: crowded), and a band across it. Objects on the band are
    movable (the planners never search a footprint with a fixed object on it), some others not."""
    cells = draw(st.lists(st.tuples(st.integers(0, 7), st.integers(0, 3)), min_size=3, max_size=9,
                          unique=True))
    y0 = 2.5 * draw(st.integers(0, 2)) + draw(st.sampled_from([0.5, 1.0]))
    x0, x1 = draw(st.sampled_from([(0.0, 20.0), (2.5, 17.5)]))
    band = shapely.box(x0, y0, x1, y0 + draw(st.sampled_from([2.0, 3.0])))
    obstacles = []
    for i, (cx, cy) in enumerate(cells):
        w, h = draw(st.sampled_from([1.5, 2.0, 2.25])), draw(st.sampled_from([1.5, 2.0, 2.25]))
        bx = 2.5 * cx + draw(st.sampled_from([0.0, 0.125, 0.25]))
        by = 2.5 * cy + draw(st.sampled_from([0.0, 0.25]))
        o = box(f"o{i}", bx, by, bx + w, by + h)
        on_band = Polygon(o.vertices).intersection(band).area > AREA_EPS
        obstacles.append(box(o.name, bx, by, bx + w, by + h, movable=on_band or draw(st.integers(0, 3)) > 0))
    return room("generated", *obstacles), band


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(small_rooms(), st.sampled_from([1, 2, 3, 3]), st.sampled_from([None, 1, 2]), st.sampled_from([4, 8]),
       st.booleans())
def test_every_search_in_a_generated_room_keeps_every_rule(
    scene_band: tuple[Scenario, BaseGeometry], depth: int, k: int | None, directions: int, rule2: bool,
) -> None:
    scene, band = scene_band
    on = overlapping(scene, scene.initial_state(), band)
    result, trace, s = clear(scene, band, depth, simulate_fn=kinematic(scene, rule2=rule2),
                             directions=directions, pushes_per_object=k, push_distance=6.0)
    seen = audit_search(trace, s)
    assert seen.solved + seen.failed == sum(e.kind == "subgoal" for e in trace.events)
    assert [p for sol in seen.solutions for p in sol] == plan_of(result.pushes)
    assert result.success == (overlapping(scene, result.state, band) == ())
    k_max = k or max(1, len(on))
    assert all(sum(p.object == name for p in result.pushes) <= k_max for name in scene.names)


# ---------------------------------------------------------------------------- RRT-Connect


def boxes_collision_fn(boxes: Sequence[tuple[float, float, float, float]], margin: float = 0.0) -> Any:
    """A point robot among axis-aligned boxes, each shrunk by ``margin`` on every side."""
    b = np.array(boxes, dtype=float).reshape(-1, 4) + np.array([margin, margin, -margin, -margin])

    def collides(q: NDArray[np.float64]) -> NDArray[np.bool_]:
        x, y = q[:, 0:1], q[:, 1:2]
        inside = (x > b[:, 0]) & (x < b[:, 2]) & (y > b[:, 1]) & (y < b[:, 3])
        return np.asarray(inside.any(axis=1))

    return collides


#: A 10 × 10 room split by a wall with a gap at the top: no iteration can join the trees at once.
WALL = [(4.5, 0.0, 5.5, 8.0)]
RES = 0.1


def check_rrt_run(res: RRTResult, start: Pose, goal: Pose, boxes: Sequence[tuple[float, float, float, float]],
                  weight: float = 1.0) -> None:
    """The rules of one RRT-Connect run, from what it returns."""
    assert res.start_tree.q[0].tolist() == [start.x, start.y, start.theta]  # the start tree's root
    assert res.goal_tree.q[0].tolist() == [goal.x, goal.y, goal.theta]  # the goal tree's root
    # Each iteration extends one tree and connects the other to it; then the trees swap.
    it, k, evs = 0, 0, res.events
    while k < len(evs):
        it += 1
        side = (it - 1) % 2
        assert evs[k] == ("extend", side), (k, evs[k], side)
        k += 1
        if k < len(evs) and evs[k][0] == "connect":
            assert evs[k] == ("connect", 1 - side), (k, evs[k])
            k += 1
        if k < len(evs) and evs[k][0] in ("met", "rejected"):
            assert evs[k][1] == it
            k += 1
    assert it == res.iterations
    if not res.success:
        return
    assert evs[-1] == ("met", res.iterations)
    assert res.path[0] == start and res.path[-1] == goal
    # Every edge is free at the resolution: each interpolated pose misses the boxes, shrunk by
    # half the resolution (a chord between two free poses RES apart cuts no deeper into a box).
    inner = boxes_collision_fn(boxes, RES / 2)
    for a, b in zip(res.path, res.path[1:], strict=False):
        edge = interpolate(np.array(a.as_list()), np.array(b.as_list()), weight, RES)
        assert not inner(edge).any(), (a, b)


class RecordingEdgeFn:
    """The edge check RRT-Connect makes by default, recording the poses of every call.

    Each call is one EXTEND or CONNECT: the stretch from the nearest node of the tree that
    grows, checked edge by edge (``group`` poses each); the answer is the first edge holding
    a pose in collision, or −1, as :func:`namo_edu.rrt.first_hit` would give it.
    """

    def __init__(self, collision_fn: Any) -> None:
        self.collision_fn = collision_fn
        self.calls: list[tuple[NDArray[np.float64], int, int]] = []

    def __call__(self, poses: NDArray[np.float64], group: int) -> int:
        hits = self.collision_fn(poses)
        first = int(np.argmax(hits)) // group if hits.any() else -1
        self.calls.append((poses.copy(), group, first))
        return first


def in_tree(xy: NDArray[np.float64], q: NDArray[np.float64]) -> bool:
    return bool((np.abs(q[:, :2] - xy).max(axis=1) < 1e-9).any())


@pytest.mark.parametrize("seed", range(8))
def test_rrt_connect_grows_both_trees_and_swaps_them(seed: int) -> None:
    """Iteration 1 extends the start tree, iteration 2 the goal tree, and so on: the node
    each EXTEND adds (the end of the first edge of its stretch) is in the tree its event
    names, and only there (but for the meeting point, where CONNECT brings the other)."""
    start, goal = Pose(1.0, 1.0), Pose(9.0, 1.0)
    edges = RecordingEdgeFn(boxes_collision_fn(WALL))
    # The default SE(2) fns given explicitly: the plain loop, one edge check per grow (the
    # default run works EXTENDs out ahead in batches, and is tested to be this very run).
    res = plan_path(start, goal, collision_fn=boxes_collision_fn(WALL), bounds=(0.0, 0.0, 10.0, 10.0),
                    rng=np.random.default_rng(seed), resolution=RES, max_iterations=3000, edge_fn=edges,
                    extend_fn=se2_extend_fn(1.0, 1.0, RES))
    assert res.success, res.reason
    assert res.iterations > 1 and res.start_tree.n > 1 and res.goal_tree.n > 1
    check_rrt_run(res, start, goal, WALL)
    grows = [e for e in res.events if e[0] in ("extend", "connect")]
    assert len(grows) == len(edges.calls)
    trees = (res.start_tree.q[: res.start_tree.n], res.goal_tree.q[: res.goal_tree.n])
    added = [0, 0]
    for (kind, side), (poses, group, first) in zip(grows, edges.calls, strict=True):
        if kind != "extend" or first == 0:
            continue  # a CONNECT, or an EXTEND trapped at once
        node = poses[min(group, len(poses)) - 1, :2]
        assert in_tree(node, trees[side]), (kind, side, node)
        met = res.meet is not None and np.allclose(node, res.meet[:2], rtol=0.0, atol=1e-9)
        assert met or not in_tree(node, trees[1 - side]), (kind, side, node)  # the other tree joins it there
        added[side] += 1
    assert added[0] >= 1 and added[1] >= 1  # both trees grew towards samples of their own


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(st.floats(1.0, 8.0), st.floats(0.0, 8.0), st.floats(0.5, 2.0), st.floats(0.5, 4.0)),
                max_size=4),
       st.integers(0, 2**16), st.floats(0.3, 1.5))
def test_rrt_connect_runs_in_generated_rooms_keep_the_rules(
    raw: list[tuple[float, float, float, float]], seed: int, step: float,
) -> None:
    boxes = [(x, y, x + w, y + h) for x, y, w, h in raw]
    start, goal = Pose(0.5, 5.0, 0.0), Pose(9.5, 5.0, 1.0)
    col = boxes_collision_fn(boxes)
    res = plan_path(start, goal, collision_fn=col, bounds=(0.0, 0.0, 10.0, 10.0), step=step,
                    rng=np.random.default_rng(seed), resolution=RES, max_iterations=400, shortcut=10)
    if col(np.array([start.as_list(), goal.as_list()])).any():
        assert not res.success and res.iterations == 0
        return
    check_rrt_run(res, start, goal, boxes)


def test_the_shrink_ladder_goes_down_by_0_9_of_the_area_largest_first() -> None:
    scales = shrink_scales()
    areas = [s * s for s in scales]
    assert areas[0] == 1.0 and areas[-1] == 0.0  # full size first, a point robot last
    steps = zip(areas[:-1], areas[1:-1], strict=False)
    assert all(a2 == pytest.approx(0.9 * a1, rel=1e-12) for a1, a2 in steps)
    assert len(scales) == 30  # 0.9^28 ≈ 0.052 is the last area ≥ 0.05, then the point
    assert [round(a, 4) for a in areas[:4]] == [1.0, 0.9, 0.81, 0.729]


def test_shrinking_tries_the_ladder_in_order_until_a_size_fits() -> None:
    """Sizes with an area above half the body's collide everywhere; smaller ones nowhere."""
    asked: list[float] = []

    def fn_for(s: float) -> Any:
        asked.append(s)
        return lambda q: np.full(len(q), s * s > 0.5)

    res = shrinking_rrt(Pose(1.0, 1.0), Pose(9.0, 1.0), collision_fn_for=fn_for, bounds=(0.0, 0.0, 10.0, 2.0),
                        rng=np.random.default_rng(0), weight=1.0)
    assert asked == shrink_scales()[:8]  # largest first, in order, and no further
    assert [a.scale for a in res.attempts] == asked
    assert [round(a.area_ratio, 4) for a in res.attempts] == [1.0, 0.9, 0.81, 0.729, 0.6561, 0.5905, 0.5314,
                                                              0.4783]
    assert res.success and res.reason == "path found at 48% of the body's area"
    assert [a.result.success for a in res.attempts] == [False] * 7 + [True]


# ---------------------------------------------------------------------------- IDBFS


def test_idbfs_deepens_from_depth_0_to_l_max() -> None:
    assert list(SearchSettings().depths()) == [0, 1, 2, 3]
    assert list(SearchSettings(max_level=1).depths()) == [0, 1]
    assert list(SearchSettings(idbfs=False).depths()) == [3]


def depths(result: PlanResult) -> list[int]:
    return [int(e.data["depth"]) for e in result.trace.events if e.kind == "depth"]


def test_fig3_is_planned_at_level_1_at_depth_1_before_any_deeper_search(fig3: PlanResult) -> None:
    assert fig3.success and depths(fig3) == [0, 1] and fig3.stats["idbfs_depth"] == 1
    assert {p.level for p in fig3.pushes} == {1}
    assert {n.depth_limit for n in fig3.trace.nodes} == {1}


def test_fig4_is_planned_at_depth_2_after_depths_0_and_1(fig4: PlanResult) -> None:
    assert fig4.success and depths(fig4) == [0, 1, 2] and fig4.stats["idbfs_depth"] == 2
    limits = [n.depth_limit for n in fig4.trace.nodes]
    assert limits == sorted(limits) and set(limits) == {1, 2}  # depth 1 searched, in full, first
    assert {p.level for p in fig4.pushes} == {2}


def test_without_idbfs_only_l_max_is_searched() -> None:
    result = plan(scenarios.fig3_scene(), "straight", seed=0, idbfs=False)
    assert result.success and depths(result) == [3]
    assert {n.depth_limit for n in result.trace.nodes} == {3}
