"""Properties of the means-end BFS, read off the typed events of real searches (Sec. IV-B, IV-C).

Each search below is planned live; its events say what the search did (the queue after
each step, the task each expansion took, where each task was queued). The rules a learner
could get wrong must hold in every one of them:

* each expansion takes the queue's front task (breadth first);
* no task — (state, object, region, goal stack) — is expanded twice in one sub-goal's
  search: a repeat is pruned as a duplicate, and only a repeat is;
* a retry of the object above in the means-end chain goes to the front of the queue (behind
  earlier retries of the same expansion); a blocking object's Level k + 1 task to the back,
  from the same start state;
* a sub-goal is solved only when fewer objects overlap the footprint than before it;
* no object is pushed more than k times in one footprint's plan.

A trace file replays to the same events (``events.replay``), so the explorers see what the
search saw.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator

import pytest
import shapely
from test_paper_rules import level3_scene, twice_scene, zero_push_scene

from namo_edu import readings, scenarios
from namo_edu.events import (
    FootprintSampled,
    NodeExpanded,
    Pruned,
    PushSimulated,
    SubgoalSolved,
    SubgoalStarted,
    TaskQueued,
)
from namo_edu.experiments import clutter_fraction
from namo_edu.geometry import overlapping
from namo_edu.planners import PlanResult, plan
from namo_edu.trace import SearchTrace


def _room(clutter: int, planner: str) -> PlanResult:
    r = readings.DEFAULT
    return plan(r.room(clutter_fraction(clutter, "test"), 1), planner, 1, r.search(), physics=r.physics())


#: k of the runs that set it; the others use the paper's (the objects first on the footprint).
K = {"twice, k = 1": 1, "twice, k = 2": 2}
SEARCHES = {
    "fig3": lambda: plan(scenarios.fig3_scene(), "straight", seed=0),
    "fig4": lambda: plan(scenarios.fig4_scene(), "straight", seed=0),
    "level 3": lambda: plan(level3_scene(), "straight", seed=0),
    "twice, k = 1": lambda: plan(twice_scene(), "straight", seed=0, pushes_per_object=1),
    "twice, k = 2": lambda: plan(twice_scene(), "straight", seed=0, pushes_per_object=2),
    "zero push": lambda: plan(zero_push_scene(), "straight", seed=0),
    "room 43 %": lambda: _room(43, "straight"),
    "room 56 %": lambda: _room(56, "straight"),
    "room 37 %, mincol": lambda: _room(37, "mincol"),
}


@pytest.fixture(scope="module", params=list(SEARCHES))
def case(request: pytest.FixtureRequest) -> tuple[str, PlanResult]:
    return request.param, SEARCHES[request.param]()


@pytest.fixture
def result(case: tuple[str, PlanResult]) -> PlanResult:
    return case[1]


def expansions(trace: SearchTrace) -> Iterator[tuple[int, NodeExpanded]]:
    for k, ev in enumerate(trace.events):
        if isinstance(ev, NodeExpanded):
            yield k, ev


def test_the_searches_search(result: PlanResult) -> None:
    """Every search above expands tasks (else the properties below hold vacuously)."""
    assert any(True for _ in expansions(result.trace))


def test_each_expansion_takes_the_front_task(result: PlanResult) -> None:
    events = result.trace.events
    for k, ev in expansions(result.trace):
        before = events[k - 1].queue
        assert before and before[0] == (ev.node, ev.object, ev.level), (k, before)
        assert ev.queue == before[1:], k


def test_no_task_is_expanded_twice_and_only_repeats_are_pruned(result: PlanResult) -> None:
    events = result.trace.events
    seen: set[tuple[int, str, int | None, tuple[tuple[str, int | None], ...]]] = set()
    for k, ev in enumerate(events):
        if isinstance(ev, SubgoalStarted):
            seen = set()  # each sub-goal's search starts afresh
        if not isinstance(ev, NodeExpanded):
            continue
        task = (ev.state, ev.object, ev.region, ev.stack)
        nxt = events[k + 1]
        duplicate = isinstance(nxt, Pruned) and nxt.rule == "duplicate"
        assert duplicate == (task in seen), (k, task)
        seen.add(task)


def test_a_retry_goes_to_the_front_and_a_blocking_object_to_the_back(result: PlanResult) -> None:
    current: NodeExpanded | None = None
    retries = 0
    for k, ev in enumerate(result.trace.events):
        if isinstance(ev, SubgoalStarted):
            current = None  # its first task is queued before any expansion
        if isinstance(ev, NodeExpanded):
            current, retries = ev, 0
        if not isinstance(ev, TaskQueued) or current is None:
            continue
        task = (ev.node, ev.object, ev.level)
        if ev.position is not None:  # a retry of the object above in the means-end chain
            assert ev.position == retries, k  # at the front, behind this expansion's earlier retries
            assert ev.queue[ev.position] == task, k
            assert current.stack and ev.stack == current.stack[:-1], k
            assert (ev.object, ev.region) == current.stack[-1], k
            assert ev.level == current.level, k
            retries += 1
        else:  # a blocking object's Level k + 1 task: at the back, from the same start state
            assert ev.queue[-1] == task, k
            assert ev.level == current.level + 1, k
            assert ev.state == current.state, k
            assert ev.stack == (*current.stack, (current.object, current.region)), k


def test_a_solved_subgoal_has_fewer_objects_on_the_footprint(result: PlanResult) -> None:
    trace, scene = result.trace, result.trace.scene
    assert scene is not None
    started: SubgoalStarted | None = None
    expanded: NodeExpanded | None = None
    for ev in trace.events:
        if isinstance(ev, SubgoalStarted):
            started = ev
        elif isinstance(ev, NodeExpanded):
            expanded = ev
        elif isinstance(ev, SubgoalSolved):
            assert started is not None and expanded is not None
            node = trace.nodes[ev.node]
            # the push that solved it, or (its object was already moved) the task's own state
            state = node.after if node.result == "solved" else expanded.state
            root = trace.nodes[started.node]
            footprint = shapely.union_all([shapely.Polygon(p) for p in trace.regions[root.region]])
            now = overlapping(scene, trace.states[state], footprint)
            assert len(now) < len(started.overlapping), (ev, now, started.overlapping)
            assert ev.object not in now


def test_no_object_is_pushed_more_than_k_times(case: tuple[str, PlanResult]) -> None:
    name, result = case
    trace = result.trace
    used: dict[str, int] = {}  # pushes per object of the sub-goals solved in this footprint
    k_max = 0
    for ev in trace.events:
        if isinstance(ev, FootprintSampled):
            used, k_max = {}, 0
        elif isinstance(ev, SubgoalStarted) and k_max == 0:  # Sec. III: k, or the objects first on it
            k_max = K.get(name) or max(1, len(ev.overlapping))
        elif isinstance(ev, PushSimulated):
            chain = _moves_above(trace, trace.nodes[ev.node].parent)
            assert used.get(ev.object, 0) + chain.count(ev.object) < k_max, (ev, used, chain, k_max)
        elif isinstance(ev, SubgoalSolved):
            for obj in _moves_above(trace, ev.node):
                used[obj] = used.get(obj, 0) + 1


def _moves_above(trace: SearchTrace, node_id: int | None) -> list[str]:
    """The objects of the pushes made on the way to ``node_id`` (its chain), itself included."""
    out = []
    while node_id is not None:
        n = trace.nodes[node_id]
        if n.result in ("subgoal", "solved"):
            out.append(str(n.object))
        node_id = n.parent
    return out


def test_a_trace_file_replays_to_the_events_of_the_search(result: PlanResult) -> None:
    back = SearchTrace.from_dict(result.trace.to_dict())
    assert len(back.events) == len(result.trace.events)
    for k, (live, read) in enumerate(zip(result.trace.events, back.events, strict=True)):
        if isinstance(read, TaskQueued | NodeExpanded) and read.region is None:
            # a Level k + 1 task that pushed nothing: the file cannot tell its sweep
            assert isinstance(live, TaskQueued | NodeExpanded)
            live = dataclasses.replace(live, region=None)
        assert live == read, k
