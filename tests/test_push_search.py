"""Means-end push planning (paper Sec. IV-B, IV-C): the Fig. 3 and Fig. 4 plans and their
search trees, validation over many rooms, determinism, and traces replayed without physics."""

from __future__ import annotations

import json
import math
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest
from plan_helpers import timeless

from namo_edu import scenarios
from namo_edu.planners import PlanResult, plan, plan_to_dict
from namo_edu.push_search import SearchOptionError, SearchSettings
from namo_edu.trace import SearchTrace, TraceNode
from namo_edu.validate import check_plan_document, validate_plan


def deg(a: float | None) -> int | None:
    return None if a is None else round(math.degrees(a))


def winning_round(result: PlanResult) -> list[TraceNode]:
    """The nodes of the footprint attempt that produced the plan, in event order."""
    tr = result.trace
    start = max(tr.steps("placement"))
    return [tr.nodes[ev.node] for ev in tr.events[start:]
            if ev.kind in ("subgoal", "push") and ev.node is not None]


@pytest.fixture(scope="module")
def fig3() -> PlanResult:
    return plan(scenarios.fig3_scene(), "straight", seed=0)


@pytest.fixture(scope="module")
def fig4() -> PlanResult:
    return plan(scenarios.fig4_scene(), "straight", seed=0)


def test_fig3_two_objects_each_cleared_by_one_level1_push(fig3: PlanResult) -> None:
    assert fig3.success
    assert [(p.object, deg(p.angle), p.level) for p in fig3.pushes] == [("o13", 60, 1), ("o11", 240, 1)]
    nodes = winning_round(fig3)
    # Sub-goal o13 first (it comes first along the path), solved at Level 1; then o11.
    roots = [n for n in nodes if n.status == "root"]
    assert [r.subgoal for r in roots] == ["o13", "o11"]
    assert all(n.level <= 1 for n in nodes)
    o13 = [(deg(n.angle), n.status, n.result) for n in nodes if n.object == "o13"]
    assert o13 == [(30, "blocked", "failed"), (45, "blocked", "failed"), (60, "cleared", "solved")]
    solved = [n for n in nodes if n.result == "solved"]
    assert [(n.object, n.parent) for n in solved] == [("o13", roots[0].id), ("o11", roots[1].id)]
    assert solved[0].overlap_before == ("o11", "o13") and solved[0].overlap_after == ("o11",)
    assert solved[1].overlap_after == ()


def test_fig4_level2_plan_moves_the_blocker_first(fig4: PlanResult) -> None:
    assert fig4.success
    assert [(p.object, deg(p.angle), p.level) for p in fig4.pushes] == [("o14", 0, 2), ("o13", 90, 2)]
    tr = fig4.trace
    nodes = winning_round(fig4)
    root = nodes[0]
    assert (root.status, root.subgoal, root.depth_limit) == ("root", "o13", 2)
    # Level 1: every push of o13 fails; the one straight up is blocked by o14.
    level1 = [n for n in nodes if n.level == 1]
    assert all(n.object == "o13" and n.result == "failed" and n.parent == root.id for n in level1)
    up = [n for n in level1 if deg(n.angle) == 90]
    assert len(up) == 1 and (up[0].status, up[0].blocking) == ("blocked", "o14")
    assert {n.status for n in level1} == {"infeasible", "blocked"}
    # Level 2: o14 is pushed from the state before Level 1, under the node it blocked ...
    level2 = [n for n in nodes if n.level == 2]
    o14 = [n for n in level2 if n.object == "o14"]
    assert all(n.parent == up[0].id and n.before == root.before for n in o14)
    assert [deg(n.angle) for n in o14 if n.result == "subgoal"] == [0, 180]
    # ... and o13 is retried from the state where o14 left its way.
    freed = next(n for n in o14 if n.result == "subgoal")
    retry = [n for n in level2 if n.object == "o13"]
    assert all(n.parent == freed.id and n.before == freed.after for n in retry)
    assert [(deg(n.angle), n.result) for n in retry][-1] == (90, "solved")
    # The order of the tree: root, Level 1, then o14's pushes, then the retry.
    order = [(n.object, n.level) for n in nodes]
    assert order.index(("o14", 2)) > max(i for i, n in enumerate(nodes) if n.level == 1)
    assert order.index(("o13", 2)) > max(i for i, n in enumerate(nodes) if n.object == "o14")
    # The IDBFS rounds: depth 0, 1 (Level 1 only: no plan), then 2.
    assert [ev.data["depth"] for ev in tr.events if ev.kind == "depth"] == [0, 1, 2]
    blockers = [ev.data["object"] for ev in tr.events if ev.kind == "blocker"]
    assert "o14" in blockers


def test_fig4_queue_holds_the_level2_task_then_the_retry(fig4: PlanResult) -> None:
    tr = fig4.trace
    nodes = winning_round(fig4)
    up = next(n for n in nodes if n.level == 1 and deg(n.angle) == 90)
    queued = [k for k, ev in enumerate(tr.events) if ev.kind == "queued" and ev.node == up.id]
    assert len(queued) == 1
    assert up.id in tr.queue_at(queued[0])
    expand = next(k for k, ev in enumerate(tr.events) if ev.kind == "expand" and ev.node == up.id)
    assert up.id not in tr.queue_at(expand)


@pytest.mark.parametrize("layout", ["grid", "scatter"])
def test_no_plan_claims_a_success_the_validator_rejects(layout: str) -> None:
    settings = SearchSettings(samples=6, max_level=2, time_limit=20.0)
    checked = 0
    for clutter in scenarios.PAPER_CLUTTER:
        for seed in range(3):
            scene = scenarios.paper_room(clutter, seed, layout=layout)  # type: ignore[arg-type]
            result = plan(scene, "straight", seed, settings)
            if not result.success:
                continue
            report = validate_plan(scene, check_plan_document(plan_to_dict(result), scene))
            assert report.ok, (scene.name, report.problems)
            checked += 1
    assert checked >= 10


def test_same_seed_same_plan_and_same_trace() -> None:
    scene = scenarios.paper_room(0.43, 2, layout="scatter")
    a, b = plan(scene, "straight", 5), plan(scene, "straight", 5)


    assert timeless(a) == timeless(b)
    assert json.dumps(a.trace.to_dict()) == json.dumps(b.trace.to_dict())
    c = plan(scene, "straight", 6)
    assert json.dumps(c.trace.to_dict()) != json.dumps(a.trace.to_dict())


def test_the_search_prunes_and_counts(fig4: PlanResult) -> None:
    tr = fig4.trace
    reasons = {ev.data["reason"] for ev in tr.events if ev.kind == "pruned"}
    assert "cannot leave its region in this direction" in reasons
    assert any("cannot be pushed" in r for r in reasons)  # placements over the shelves
    assert {ev.data["rule"] for ev in tr.events if ev.kind == "pruned"} == {"cannot-clear", "fixed-object"}
    simulated = [n for n in tr.nodes if n.status != "root" and not n.cached]
    assert len(simulated) == fig4.stats["pushes_simulated"]
    assert fig4.stats["nodes"] == len(tr.nodes)


def test_bad_options_are_errors() -> None:
    scene = scenarios.fig3_scene()
    for bad in ({"max_level": -1}, {"directions": 0}, {"samples": 0}, {"time_limit": 0.0},
                {"time_limit": float("nan")}, {"max_pushes": 0}, {"pushes_per_object": 0}):
        with pytest.raises(SearchOptionError):
            plan(scene, "straight", 0, **bad)
    with pytest.raises(ValueError, match="unknown planner"):
        plan(scene, "teleport", 0)


def test_a_budget_that_runs_out_ends_the_search_with_a_reason() -> None:
    result = plan(scenarios.fig4_scene(), "straight", 0, max_pushes=10)
    assert not result.success
    assert result.reason == "push budget of 10 pushes used up"
    assert result.stats["pushes_simulated"] == 10
    assert result.trace.events[-1].kind == "plan"


def test_trace_round_trips_through_json(fig4: PlanResult, tmp_path: Path) -> None:
    path = tmp_path / "trace.json"
    fig4.trace.save(path)
    again = SearchTrace.load(path)
    assert again.to_dict() == fig4.trace.to_dict()
    assert again.nodes == fig4.trace.nodes
    assert again.states == fig4.trace.states


def test_a_saved_trace_replays_with_pymunk_unimportable(fig4: PlanResult, tmp_path: Path) -> None:
    path = tmp_path / "trace.json"
    fig4.trace.save(path)
    script = textwrap.dedent(f"""
        import sys
        class NoPymunk:
            def find_spec(self, name, path=None, target=None):
                if name == "pymunk" or name.startswith("pymunk."):
                    raise ImportError("pymunk is not available here")
        sys.meta_path.insert(0, NoPymunk())
        from namo_edu.trace import SearchTrace
        trace = SearchTrace.load({str(path)!r})
        shown = set()
        for k in range(len(trace)):
            node = trace.node_at(k)
            state = trace.state_at(k)
            queue = trace.queue_at(k)
            assert state is not None and all(0 <= q < len(trace.nodes) for q in queue)
            if node is not None:
                shown.add(node.id)
        for k in range(len(trace) - 1, -1, -1):  # and back again
            trace.state_at(k)
        assert "pymunk" not in sys.modules
        print(len(trace), len(shown), trace.events[-1].kind)
    """)
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=True)
    n_events, n_shown, last = out.stdout.split()
    assert int(n_events) == len(fig4.trace.events)
    assert int(n_shown) == len(fig4.trace.nodes)
    assert last == "plan"
