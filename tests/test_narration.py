"""What namo_edu.narration says about each step of known traces: headers, sentences, queue,
means-end chains, timeline markers, labels. Every expectation is pinned to an exact step of
``plan(fig4_scene() | fig3_scene(), "straight", seed=0)`` (and the small ``mincol`` run)."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from namo_edu import narration as nar
from namo_edu.events import replay
from namo_edu.trace import SearchTrace, TraceNode

FIG4_HEADER = "IDBFS depth 2 · sample 3 · sub-goal o13"
RULE1 = "termination rule 1: an object hit a wall or an object that cannot be pushed"


def labels(trace: SearchTrace, step: int) -> list[str]:
    return [q.label() for q in nar.queue_items(trace, step)]


# ---------------------------------------------------------------------------- the traces


def test_the_traces_are_the_known_ones(fig4: SearchTrace, fig3: SearchTrace, mincol: SearchTrace) -> None:
    assert (len(fig4), len(fig4.nodes)) == (198, 99)
    assert (len(fig3), len(fig3.nodes)) == (204, 93)
    assert (len(mincol), len(mincol.nodes), len(mincol.rrt)) == (158, 66, 21)
    n6, n53 = fig4.nodes[6], fig4.nodes[53]
    assert (n6.object, nar.deg(n6.angle), n6.status, n6.blocking, n6.depth_limit) == (
        "o13", "90°", "blocked", "o14", 1)
    assert (n53.object, nar.deg(n53.angle), n53.status, n53.blocking, n53.depth_limit) == (
        "o13", "90°", "blocked", "o14", 2)
    assert fig4.events[53].node == 6 and fig4.events[140].node == 53


# ---------------------------------------------------------------------------- headers


@pytest.mark.parametrize(("step", "header"), [
    (0, "IDBFS depth 0 · step 1/198"),
    (1, "IDBFS depth 0 · sample 0 · step 2/198"),
    (21, "IDBFS depth 1 · step 22/198"),
    (43, "IDBFS depth 1 · sample 10 · sub-goal o13 · step 44/198"),
    (45, "IDBFS depth 1 · sample 10 · sub-goal o13 · Level 1 · step 46/198"),
    (53, "IDBFS depth 1 · sample 10 · sub-goal o13 · Level 1 · step 54/198"),
    (54, "IDBFS depth 1 · sample 10 · sub-goal o13 · Level 1 · step 55/198"),
    (73, "IDBFS depth 1 · sample 10 · sub-goal o13 · step 74/198"),  # sub-goal failed: no level
    (74, "IDBFS depth 1 · sample 11 · step 75/198"),
    (122, "IDBFS depth 2 · step 123/198"),
    (130, f"{FIG4_HEADER} · step 131/198"),
    (140, f"{FIG4_HEADER} · Level 1 · step 141/198"),
    (142, f"{FIG4_HEADER} · Level 1 · step 143/198"),
    (160, f"{FIG4_HEADER} · Level 2 · step 161/198"),  # expanding the Level-2 task
    (162, f"{FIG4_HEADER} · Level 2 · step 163/198"),
    (197, f"{FIG4_HEADER} · Level 2 · step 198/198"),
])
def test_fig4_headers(fig4: SearchTrace, step: int, header: str) -> None:
    info = nar.step_info(fig4, step)
    assert info.header == header
    assert (info.step, info.total) == (step, 198)


@pytest.mark.parametrize(("step", "header"), [
    (0, "IDBFS depth 0 · step 1/204"),
    (23, "IDBFS depth 1 · sample 0 · sub-goal o13 · step 24/204"),
    (29, "IDBFS depth 1 · sample 0 · sub-goal o13 · Level 1 · step 30/204"),
    (51, "IDBFS depth 1 · sample 0 · sub-goal o14 · step 52/204"),
    (155, "IDBFS depth 1 · sample 2 · sub-goal o13 · step 156/204"),
    (168, "IDBFS depth 1 · sample 2 · sub-goal o11 · step 169/204"),
    (203, "IDBFS depth 1 · sample 2 · sub-goal o11 · Level 1 · step 204/204"),
])
def test_fig3_headers(fig3: SearchTrace, step: int, header: str) -> None:
    assert nar.step_info(fig3, step).header == header


@pytest.mark.parametrize(("step", "header"), [
    (1, "IDBFS depth 0 · sample 0 · scale 1.00 · step 2/158"),
    (2, "IDBFS depth 0 · sample 0 · scale 0.95 · step 3/158"),
    (18, "IDBFS depth 0 · sample 1 · scale 0.43 · step 19/158"),
    (19, "IDBFS depth 0 · sample 1 · step 20/158"),  # the scale is only shown on shrink steps
    (26, "IDBFS depth 1 · sample 1 · sub-goal o13 · step 27/158"),
    (157, "IDBFS depth 1 · sample 0 · sub-goal o14 · step 158/158"),
])
def test_mincol_headers(mincol: SearchTrace, step: int, header: str) -> None:
    assert nar.step_info(mincol, step).header == header


def test_step_info_outside_the_trace_is_an_index_error(fig4: SearchTrace) -> None:
    for step in (-1, 198):
        with pytest.raises(IndexError, match=r"outside the trace \(0 … 197\)"):
            nar.step_info(fig4, step)


# ---------------------------------------------------------------------------- narration


@pytest.mark.parametrize(("step", "text"), [
    (0, "IDBFS depth 0: look for a footprint that no object overlaps, with no push."),
    (1, "Footprint sample 0: the straight path at (9.9, 2.3), 4°, overlaps o13, shelf2 (3.9 cm²). "
        "At IDBFS depth 0 no push is allowed: next sample."),
    (21, "IDBFS depth 1: fresh footprint samples, each searched with Level 1 … Level 1."),
    (23, "Sample 0 skipped: the path overlaps shelf1, which cannot be pushed."),
    (42, "Footprint sample 10: the straight path at (9.9, 2.1), 4°, overlaps o13 (3.9 cm²)."),
    (43, "Sub-goal: clear o13 off the footprint (objects on it: o13)."),
    (44, "Queued: every push direction of o13 (Level 1)."),
    (45, "Level 1: every push direction of o13 from the current state."),
    (46, "Expanding n0: try every push direction of o13 (Level 1)."),
    (47, "o13 at 0° skipped: it cannot leave its region in this direction."),
    (48, "Pushing o13 at 15° is infeasible: the pusher cannot be placed behind it."),
    # The blocked push at IDBFS depth 1: Level 2 is not allowed.
    # The blocking object is the first object o13 touched; the sentence does not say it
    # caused the stop (o14 hit the ceiling, an object further along the chain could have).
    (53, f"Pushing o13 at 90° stopped after 0.5 cm ({RULE1}); the blocking object is o14, the first "
         "object o13 touched. Level 2 is beyond IDBFS depth 1."),
    (54, "Blocking object: o14 blocked o13 (node n6)."),
    (60, f"Pushing o13 at 180° stopped after 0.3 cm ({RULE1}); o13 touched no other movable object "
         "first, so the blocking object is a wall or a fixed object."),
    (61, "Blocking object: wall blocked o13 (node n12)."),
    (73, "Sub-goal o13 has no plan within Level 1: this footprint sample is given up."),
    (122, "IDBFS depth 2: fresh footprint samples, each searched with Level 1 … Level 2."),
    # The same push at IDBFS depth 2: Level 2 follows.
    (140, f"Pushing o13 at 90° stopped after 0.5 cm ({RULE1}); the blocking object is o14, the first "
          "object o13 touched. Level 2: back at the state before Level 1, move o14 out of o13's way, "
          "then retry o13."),
    (141, "Blocking object: o14 blocked o13 (node n53)."),
    (142, "Queued: push o14, which blocked o13 at n53 (Level 2)."),
    (160, "Expanding n53: try every push direction of o14 (Level 2)."),
    (161, "Level 2: the Level-1 pushes failed; back at the state before them, move each blocking "
          "object out of the way."),
    (162, "Pushing o14 at 0° moved it out of o13's way after 2.7 cm (termination rule 2). "
          "Next: retry o13 from here."),
    (163, "Queued at the front: retry o13 from the state after n69 (Level 2)."),
    (188, "Expanding n69: try every push direction of o13 (Level 2)."),
    (195, "Pushing o13 at 90° cleared it off the footprint after 2.0 cm (termination rule 2): "
          "objects on the footprint 1 → 0. Sub-goal o13 solved."),
    (196, "Sub-goal o13 solved with 2 push(es): o14 at 0°, then o13 at 90°."),
    (197, "Plan found with 2 push(es)."),
])
def test_fig4_narration(fig4: SearchTrace, step: int, text: str) -> None:
    assert nar.narrate(fig4, step) == text
    assert nar.step_info(fig4, step).narration == text


@pytest.mark.parametrize(("step", "text"), [
    (23, "Sub-goal: clear o13 off the footprint (objects on it: o11, o13, o14)."),
    (29, f"Pushing o13 at 30° stopped after 1.5 cm ({RULE1}); the blocking object is o14, the first "
         "object o13 touched. Level 2 is beyond IDBFS depth 1."),
    (50, "Sub-goal o13 solved with 1 push(es): o13 at 195°."),
    (87, "Sub-goal o14 has no plan within Level 1: this footprint sample is given up."),
    (165, "Pushing o13 at 60° cleared it off the footprint after 2.5 cm (termination rule 2): "
          "objects on the footprint 2 → 1. Sub-goal o13 solved."),
    (166, "On the way, o13 touched o14 (node n76); the push still went on."),
    (167, "Sub-goal o13 solved with 1 push(es): o13 at 60°."),
    (197, "Blocking object: o12 blocked o11 (node n90)."),
    (202, "Sub-goal o11 solved with 1 push(es): o11 at 240°."),
    (203, "Plan found with 2 push(es)."),
])
def test_fig3_narration(fig3: SearchTrace, step: int, text: str) -> None:
    assert nar.narrate(fig3, step) == text


@pytest.mark.parametrize(("step", "text"), [
    (1, "Shrink step: RRT-Connect with the body at scale 1.00 (area 100 %) failed (no path within "
        "1500 iterations); shrink again."),
    (17, "Shrink step: RRT-Connect with the body at scale 0.43 (area 19 %) found a path."),
    (19, "Candidate path 1 (found at scale 0.43) overlaps o11, o12, o13, o14 (7.0 cm²). "
         "At IDBFS depth 0 no push is allowed: next sample."),
    (25, "Candidate path 1 (found at scale 0.41) overlaps o11, o12, o13, o14 (5.2 cm²)."),
    (157, "No plan: no plan up to IDBFS depth 1 with 2 paths per depth."),
])
def test_mincol_narration(mincol: SearchTrace, step: int, text: str) -> None:
    assert nar.narrate(mincol, step) == text


def test_under_the_contact_reading_stop_rule_1_also_names_the_touch(fig4: SearchTrace) -> None:
    stop = dataclasses.replace(fig4, reading={**fig4.reading, "contact": "stop"})
    assert nar.narrate(stop, 53) == (
        "Pushing o13 at 90° stopped after 0.5 cm (termination rule 1, contact reading stop: an object "
        "hit a wall or an object that cannot be pushed, or o13 touched another object); the blocking "
        "object is o14, the first object o13 touched. Level 2 is beyond IDBFS depth 1.")


def test_a_blocked_push_with_no_blocking_object_says_so(fig4: SearchTrace) -> None:
    nodes = list(fig4.nodes)
    nodes[6] = dataclasses.replace(nodes[6], blocking=None)
    text = nar.narrate(dataclasses.replace(fig4, nodes=nodes), 53)
    assert "; no blocking object was reported." in text


# ---------------------------------------------------------------------------- step_info fields


@pytest.mark.parametrize(("step", "kind", "node", "blocking"), [
    (0, "depth", None, None),
    (43, "subgoal", 0, None),
    (53, "push", 6, None),  # the push step names no blocker: the next (blocker) step does
    (54, "blocker", 6, "o14"),
    (61, "blocker", 12, "wall"),
    (140, "push", 53, None),
    (141, "blocker", 53, "o14"),
    (142, "queued", 53, None),
    (148, "pruned", 47, None),  # a pruned direction concerns the node being expanded
    (160, "expand", 53, None),
    (196, "solved", 98, None),
])
def test_fig4_step_info_fields(fig4: SearchTrace, step: int, kind: str, node: int | None,
                               blocking: str | None) -> None:
    info = nar.step_info(fig4, step)
    assert info.kind == kind
    assert (info.node.id if info.node else None) == node
    assert info.blocking == blocking


def test_a_touch_on_the_way_is_no_blocking_object(fig3: SearchTrace) -> None:
    info = nar.step_info(fig3, 166)
    assert (info.kind, info.node.id, info.node.status, info.blocking) == ("blocker", 76, "cleared", None)


# ---------------------------------------------------------------------------- the queue


@pytest.mark.parametrize(("step", "queue"), [
    (43, []),
    (44, ["o13 after n0 (L1)"]),
    (45, ["o13 after n0 (L1)"]),
    (46, []),
    (131, ["o13 after n47 (L1)"]),
    (141, []),  # the blocker is found ...
    (142, ["o14 after n53 (L2)"]),  # ... then its Level-2 task is queued
    (159, ["o14 after n53 (L2)"]),
    (160, []),
    (163, ["o13 after n69 (L2)"]),
    (176, ["o13 after n69 (L2)", "o13 after n81 (L2)"]),  # retries in order, at the front
    (188, ["o13 after n81 (L2)"]),
    (195, ["o13 after n81 (L2)"]),
])
def test_fig4_queue(fig4: SearchTrace, step: int, queue: list[str]) -> None:
    assert labels(fig4, step) == queue
    assert [q.label() for q in nar.step_info(fig4, step).queue] == queue


def test_queue_items_carry_node_object_and_level(fig4: SearchTrace) -> None:
    assert nar.queue_items(fig4, 176) == [nar.QueueItem(69, "o13", 2), nar.QueueItem(81, "o13", 2)]
    assert nar.QueueItem(6, "o14", 2).label() == "o14 after n6 (L2)"


def test_retries_go_to_the_front_new_tasks_to_the_back() -> None:
    """A hand-made trace file: two Level-2 tasks wait when a retry is queued at position 0.

    The queue a trace file's events leave is replayed when it is read (``events.replay``):
    the same queue the search put in each event.
    """
    trace = SearchTrace("toy", "straight")
    roots = (0, 5)
    trace.nodes = [TraceNode(id=i, parent=None if i in roots else 0, level=0 if i in roots else 1,
                             depth_limit=2, placement=0, subgoal="a", object=None if i in roots else "a",
                             angle=None if i in roots else 0.0, region=0, goal="a",
                             status="root" if i in roots else "blocked",
                             result="" if i in roots else "failed", distance=0.0, blocking=None, moved=(),
                             before=0, after=0, overlap_before=(), overlap_after=()) for i in range(6)]
    records = [
        ("subgoal", {"node": 0, "object": "a", "overlapping": ["a"]}),
        ("queued", {"node": 0, "object": "a", "level": 1}),
        ("expand", {"node": 0, "object": "a", "level": 1}),
        ("queued", {"node": 1, "object": "b", "level": 2}),
        ("queued", {"node": 2, "object": "c", "level": 2}),
        ("expand", {"node": 1, "object": "b", "level": 2}),
        ("queued", {"node": 3, "object": "a", "level": 2, "position": 0}),
        ("queued", {"node": 4, "object": "a", "level": 2, "position": 1}),
        ("subgoal", {"node": 5, "object": "d", "overlapping": ["d"]}),
    ]
    trace.events = replay(records, trace.nodes)
    assert labels(trace, 4) == ["b after n1 (L2)", "c after n2 (L2)"]
    assert labels(trace, 6) == ["a after n3 (L2)", "c after n2 (L2)"]
    assert labels(trace, 7) == ["a after n3 (L2)", "a after n4 (L2)", "c after n2 (L2)"]
    assert trace.queue_at(7) == [3, 4, 2]
    assert labels(trace, 8) == []  # a new sub-goal starts with an empty queue


# ---------------------------------------------------------------------------- means-end chains


def test_means_end_chain_of_the_final_level2_retry(fig4: SearchTrace) -> None:
    chain = ("goal: clear o13 off the footprint → o13 at 90° blocked by o14 → o14 moved at 0° "
             "→ retry o13 at 90°")
    assert nar.means_end_chain(fig4, fig4.nodes[98]) == chain
    assert nar.step_info(fig4, 195).chain == chain


def test_means_end_chain_of_the_level2_first_moves(fig4: SearchTrace) -> None:
    head = "goal: clear o13 off the footprint → o13 at 90° blocked by o14 → "
    assert nar.means_end_chain(fig4, fig4.nodes[69]) == head + "first move: o14 at 0° → retry o13"
    assert nar.means_end_chain(fig4, fig4.nodes[81]) == head + "first move: o14 at 180° → retry o13"
    assert nar.step_info(fig4, 162).chain == head + "first move: o14 at 0° → retry o13"


@pytest.mark.parametrize("step", [53, 140, 141, 142, 196, 197])
def test_no_chain_outside_level2_pushes(fig4: SearchTrace, step: int) -> None:
    assert nar.step_info(fig4, step).chain is None


# ---------------------------------------------------------------------------- timeline


def test_fig4_timeline(fig4: SearchTrace) -> None:
    marks = nar.timeline(fig4)
    assert [(m.step, m.kind) for m in marks] == [
        (0, "depth"), (21, "depth"), (54, "blocker"), (61, "blocker"), (98, "blocker"),
        (105, "blocker"), (122, "depth"), (141, "blocker"), (161, "level"), (196, "solved"),
        (197, "plan")]
    assert [(m.label, m.symbol) for m in marks if m.kind != "blocker"] == [
        ("IDBFS depth 0", "▮"), ("IDBFS depth 1", "▮"), ("IDBFS depth 2", "▮"),
        ("Level 2 reached", "▲"), ("sub-goal solved", "✓"), ("plan found", "★")]
    assert {(m.label, m.symbol) for m in marks if m.kind == "blocker"} == {("blocking object found", "⊣")}


def test_fig3_timeline(fig3: SearchTrace) -> None:
    marks = nar.timeline(fig3)
    assert [m.step for m in marks if m.kind == "depth"] == [0, 21]
    assert [m.step for m in marks if m.kind == "solved"] == [50, 116, 167, 202]
    assert [m.step for m in marks if m.kind == "plan"] == [203]
    assert not [m for m in marks if m.kind == "level"]  # Level 1 gets no marker


def test_a_touch_on_the_way_gets_no_blocker_marker(fig3: SearchTrace) -> None:
    blockers = [m.step for m in nar.timeline(fig3) if m.kind == "blocker"]
    assert 166 not in blockers and 201 not in blockers


def test_failed_plans_and_level1_get_no_marker(mincol: SearchTrace) -> None:
    kinds = {m.kind for m in nar.timeline(mincol)}
    assert "plan" not in kinds and "level" not in kinds
    assert [m.step for m in nar.timeline(mincol) if m.kind == "depth"] == [0, 21]


# ---------------------------------------------------------------------------- deg, labels, outcomes


@pytest.mark.parametrize(("angle", "text"), [
    (None, "?"), (0.0, "0°"), (math.pi / 2, "90°"), (-math.pi / 2, "270°"), (2 * math.pi, "0°"),
    (math.radians(359.6), "0°"), (math.radians(15.4), "15°"), (-math.pi / 12, "345°"),
])
def test_deg(angle: float | None, text: str) -> None:
    assert nar.deg(angle) == text


@settings(database=None, deadline=None)
@given(st.integers(-1440, 1440), st.integers(-3, 3))
def test_deg_is_whole_degrees_in_0_360(d: int, turns: int) -> None:
    assert nar.deg(math.radians(d) + 2 * math.pi * turns) == f"{d % 360}°"


@pytest.mark.parametrize(("trace_name", "node", "label", "outcome"), [
    ("fig4", 0, "n0 · sub-goal o13", "root"),
    ("fig4", 6, "n6 · L1 · o13 90° ⊣ o14", "blocked"),
    ("fig4", 12, "n12 · L1 · o13 180° ⊣ wall", "blocked"),
    ("fig4", 48, "n48 · L1 · o13 15° ✗", "infeasible"),
    ("fig4", 53, "n53 · L1 · o13 90° ⊣ o14", "blocked"),
    ("fig4", 69, "n69 · L2 · o14 0° ↷", "subgoal"),
    ("fig4", 81, "n81 · L2 · o14 180° ↷", "subgoal"),
    ("fig4", 98, "n98 · L2 · o13 90° ✓", "solved"),
    ("fig3", 12, "n12 · L1 · o13 195° ✓", "solved"),
])
def test_node_label_and_outcome(fig4: SearchTrace, fig3: SearchTrace, trace_name: str, node: int,
                                label: str, outcome: str) -> None:
    n = {"fig4": fig4, "fig3": fig3}[trace_name].nodes[node]
    assert nar.node_label(n) == label
    assert nar.outcome_of(n) == outcome


def test_outcomes_not_in_the_traces(fig4: SearchTrace) -> None:
    n48: TraceNode = fig4.nodes[48]
    capped = dataclasses.replace(n48, status="capped", result="failed")
    left = dataclasses.replace(n48, status="cleared", result="failed")  # left, count not lowered
    assert (nar.outcome_of(capped), nar.outcome_of(left)) == ("capped", "failed")
    assert nar.node_label(capped) == "n48 · L1 · o13 15° ⋯"
    assert nar.node_label(left) == "n48 · L1 · o13 15° ○"
    assert set(nar.OUTCOMES) == {"root", "solved", "subgoal", "blocked", "infeasible", "capped", "failed"}


# ---------------------------------------------------------------------------- every step


@pytest.mark.parametrize("name", ["fig4", "fig3", "mincol"])
def test_every_step_is_narrated_and_the_queue_never_holds_an_expanded_node(
        name: str, fig4: SearchTrace, fig3: SearchTrace, mincol: SearchTrace) -> None:
    trace = {"fig4": fig4, "fig3": fig3, "mincol": mincol}[name]
    n = len(trace)
    expanded: set[int] = set()
    for k, ev in enumerate(trace.events):
        if ev.kind == "expand":
            expanded.add(int(ev.data["node"]))
        elif ev.kind in ("subgoal", "placement"):
            expanded.clear()
        info = nar.step_info(trace, k)
        assert info.header.endswith(f"step {k + 1}/{n}"), (k, info.header)
        assert info.narration and not info.narration.startswith(f"{ev.kind}:"), (k, info.narration)
        queued = [q.node for q in info.queue]
        assert not set(queued) & expanded, (k, queued)
        assert len(queued) == len(set(queued)), (k, queued)
        assert trace.queue_at(k) == queued, k
        if info.node is not None:
            assert info.node.id == trace.node_at(k).id


def test_a_reloaded_trace_says_the_same(fig4: SearchTrace, tmp_path: Path) -> None:
    path = tmp_path / "fig4.json"
    fig4.save(path)
    loaded = SearchTrace.load(path)
    assert loaded.to_dict() == fig4.to_dict()
    for k in range(len(fig4)):
        assert nar.step_info(loaded, k) == nar.step_info(fig4, k), k
    assert nar.timeline(loaded) == nar.timeline(fig4)


# ---------------------------------------------------------------------------- worked answers


def test_subgoal_searches_of_fig4(fig4: SearchTrace) -> None:
    found = nar.subgoal_searches(fig4)
    assert [(s.depth, s.sample, s.subgoal, s.start, s.end, s.outcome, s.in_plan) for s in found] == [
        (1, 10, "o13", 43, 73, "failed", False),
        (1, 17, "o13", 87, 117, "failed", False),
        (2, 3, "o13", 130, 196, "solved", True),
    ]
    first, last = found[0], found[-1]
    assert [n.id for n in first.nodes][:2] == [1, 2] and len(first.nodes) == 23
    assert [(o, nar.deg(a)) for o, a in first.skipped] == [("o13", "0°")]
    assert [(n.object, nar.deg(n.angle), n.result) for n in last.nodes if n.result != "failed"] == [
        ("o14", "0°", "subgoal"), ("o14", "180°", "subgoal"), ("o13", "90°", "solved")]


def test_subgoal_searches_of_fig3(fig3: SearchTrace) -> None:
    found = nar.subgoal_searches(fig3)
    assert [(s.sample, s.subgoal, s.outcome, s.in_plan) for s in found] == [
        (0, "o13", "solved", False), (0, "o14", "failed", False),
        (1, "o13", "solved", False), (1, "o14", "failed", False),
        (2, "o13", "solved", True), (2, "o11", "solved", True),
    ]
    assert found[4].end == 167 and fig3.events[167].kind == "solved"


def test_subgoal_searches_of_a_failed_mincol_run(mincol: SearchTrace) -> None:
    found = nar.subgoal_searches(mincol)
    assert found and not any(s.in_plan for s in found)
    assert {s.outcome for s in found} <= {"solved", "failed"}
    assert all(s.depth == 1 for s in found)


def test_push_tally(fig4: SearchTrace, fig3: SearchTrace) -> None:
    fig4_found, fig3_found = nar.subgoal_searches(fig4), nar.subgoal_searches(fig3)
    assert nar.push_tally(fig4_found[0].nodes) == (
        "blocked ×2: 90° (blocking object o14), 180° (blocking object: a wall or a fixed object); "
        "infeasible ×21")
    level2 = [n for n in fig4_found[-1].nodes if n.level == 2 and n.object == "o14"]
    assert nar.push_tally(level2) == "moved out of the way ×2: 0°, 180°; infeasible ×22"
    before = [n for n in fig3_found[4].nodes if n.result != "solved"]
    assert nar.push_tally(before) == "blocked ×2: 30° (blocking object o14), 45° (blocking object o14)"
    assert nar.push_tally(fig3_found[4].nodes, listed=1) == "sub-goal solved ×1: 60°; blocked ×2"
    assert nar.push_tally(()) == "no push"
    assert nar.push_tally([fig4.nodes[0]]) == "no push"  # a root is not a push


def test_against_walls_names_the_end_of_the_chain_not_the_blocking_object(fig4: SearchTrace) -> None:
    n6 = fig4.nodes[6]  # o13 at 90°: the blocking object o14 ends under the ceiling
    scene = fig4.scene
    assert scene is not None
    assert (n6.blocking, n6.moved) == ("o14", ("o13", "o14"))
    assert nar.against_walls(scene, fig4.states[n6.after], n6.moved) == ("o14",)
    assert nar.against_walls(scene, fig4.states[n6.after], ["o13"]) == ()
    assert nar.against_walls(scene, fig4.states[0], tol=0.15) == ("o14",)  # 0.1 cm below it
    assert nar.against_walls(scene, fig4.states[0], tol=0.0) == ()


def test_termination_words_cover_every_push_status() -> None:
    from typing import get_args

    from namo_edu.model import PushStatus

    assert set(nar.TERMINATION) == set(get_args(PushStatus))
    assert nar.TERMINATION["blocked"].startswith("termination rule (1)")
    assert nar.TERMINATION["cleared"].startswith("termination rule (2)")


def test_a_cleared_corridor_is_not_a_robot_wide_passage() -> None:
    from namo_edu.planners import plan
    from namo_edu.scenarios import fig4_scene

    result = plan(fig4_scene(), "straight", seed=0)
    assert result.corridor is not None and result.corridor.width == 1.5
    assert nar.corridor_overlap(result, width=1.5) == ()  # the straight path itself is clear
    assert nar.corridor_overlap(result) == ("o13", "shelf1")  # 2.25 cm wide: still blocked
    assert nar.corridor_overlap(plan(fig4_scene(), "straight", seed=0, max_level=1)) is None
