"""The explorers of namo_edu.widgets, driven headless through their buttons and slider.

ipywidgets runs without a kernel here (recipes.md §4): ``button.click()`` and
``slider.value = k`` fire the callbacks synchronously, so every test reads what the view
shows (header, narration, queue, image) at exact steps of a known trace.
"""

from __future__ import annotations

import html
import io
import json
import math
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import shapely
from explorer_traces import MINCOL_OPTIONS
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from PIL import Image
from player_helpers import players, replay, rgb

from namo_edu.model import Push, PushOutcome
from namo_edu.planners import plan
from namo_edu.scenarios import fig3_scene, fig4_scene
from namo_edu.trace import SearchTrace
from namo_edu.views import TraceViewError, draw_step_world
from namo_edu.widgets import Explorer, IDBFSExplorer, PlacementExplorer, RRTExplorer, SearchTreeExplorer
from namo_edu.widgets._base import SPEEDS

PNG = b"\x89PNG\r\n\x1a\n"
FIG4_D2 = "IDBFS depth 2 · sample 3 · sub-goal o13"


@pytest.fixture
def tree(fig4: SearchTrace) -> SearchTreeExplorer:
    return SearchTreeExplorer(fig4)


def shown(ex: Explorer) -> tuple[str, str, str, str, bytes]:
    """What the explorer shows: header, narration, queue, timeline, picture."""
    return ex.header.value, ex.narration.value, ex.queue.value, ex.timeline.value, bytes(ex.image.value)


def esc(text: str) -> str:
    return html.escape(text, quote=False)


def without_scene(trace: SearchTrace) -> SearchTrace:
    d = trace.to_dict()
    d["scene"] = None
    return SearchTrace.from_dict(d)


# ---------------------------------------------------------------------------- the stepper


def test_starts_paused_at_the_first_step(tree: SearchTreeExplorer) -> None:
    assert (tree.cursor, tree.n_steps, tree.slider.min, tree.slider.max) == (0, 198, 0, 197)
    assert (tree.play.value, tree.play.playing, tree.play.interval) == (0, False, 1000)
    assert tree.speed.value == "1×"
    buttons = (tree.first_btn, tree.back_btn, tree.step_btn, tree.last_btn)
    assert [b.tooltip for b in buttons] == ["first step", "one step back", "one step forward", "last step"]
    assert [b.description for b in buttons[1:3]] == ["◀ Back", "Step ▶"]
    assert tree.header.value == "IDBFS depth 0 · step 1/198"
    assert tree.narration.value == ("IDBFS depth 0: look for a footprint that no object overlaps, "
                                    "with no push.")
    assert tree.queue.value == "<b>queue:</b> empty"
    assert bytes(tree.image.value).startswith(PNG)
    assert tree.node is None


def test_buttons_move_the_cursor(tree: SearchTreeExplorer) -> None:
    tree.step_btn.click()
    tree.step_btn.click()
    assert tree.cursor == 2 and tree.header.value == "IDBFS depth 0 · sample 1 · step 3/198"
    tree.back_btn.click()
    assert tree.cursor == 1 and tree.header.value == "IDBFS depth 0 · sample 0 · step 2/198"
    tree.last_btn.click()
    assert tree.cursor == 197 and tree.header.value == f"{FIG4_D2} · Level 2 · step 198/198"
    assert tree.narration.value == "Plan found with 2 push(es)."
    tree.step_btn.click()  # nothing after the last step
    assert tree.cursor == 197
    tree.first_btn.click()
    assert tree.cursor == 0 and tree.header.value == "IDBFS depth 0 · step 1/198"
    tree.back_btn.click()  # nothing before the first
    assert tree.cursor == 0


def test_the_slider_clamps(tree: SearchTreeExplorer) -> None:
    tree.slider.value = 10_000
    assert tree.cursor == 197 and tree.header.value.endswith("step 198/198")
    tree.slider.value = -5
    assert tree.cursor == 0 and tree.header.value == "IDBFS depth 0 · step 1/198"
    tree.goto(500)
    assert tree.cursor == 197
    tree.goto(-1)
    assert tree.cursor == 0


def test_the_speed_sets_the_play_interval(tree: SearchTreeExplorer) -> None:
    assert list(tree.speed.options) == ["0.5×", "1×", "2×", "4×", "8×"]
    for name, ms in [("0.5×", 2000), ("4×", 250), ("8×", 125), ("1×", 1000)]:
        tree.speed.value = name
        assert tree.play.interval == ms == SPEEDS[name]
    assert tree.cursor == 0 and not tree.play.playing  # changing the speed does not play


RULE1 = "termination rule 1: an object hit a wall or an object that cannot be pushed"
Q_L2 = '<b>queue</b> (front first): <span class="namo-chip namo-front">o14 after n53 (L2)</span>'
Q_RETRIES = ('<b>queue</b> (front first): <span class="namo-chip namo-front">o13 after n69 (L2)</span>'
             '<span class="namo-chip">o13 after n81 (L2)</span>')
Q_LAST = '<b>queue</b> (front first): <span class="namo-chip namo-front">o13 after n81 (L2)</span>'
EMPTY = "<b>queue:</b> empty"


@pytest.mark.parametrize(("step", "header", "narration", "queue", "node"), [
    (53, "IDBFS depth 1 · sample 10 · sub-goal o13 · Level 1 · step 54/198",
     f"Pushing o13 at 90° stopped after 0.5 cm ({RULE1}); the blocking object is o14, the first "
     "object o13 touched. Level 2 is beyond IDBFS depth 1.", EMPTY, 6),
    (54, "IDBFS depth 1 · sample 10 · sub-goal o13 · Level 1 · step 55/198",
     "Blocking object: o14 blocked o13 (node n6).", EMPTY, 6),
    (140, f"{FIG4_D2} · Level 1 · step 141/198",
     f"Pushing o13 at 90° stopped after 0.5 cm ({RULE1}); the blocking object is o14, the first "
     "object o13 touched. Level 2: back at the state before Level 1, move o14 out of o13's way, "
     "then retry o13.", EMPTY, 53),
    (142, f"{FIG4_D2} · Level 1 · step 143/198",
     "Queued: push o14, which blocked o13 at n53 (Level 2).", Q_L2, 53),
    (162, f"{FIG4_D2} · Level 2 · step 163/198",
     "Pushing o14 at 0° moved it out of o13's way after 2.7 cm (termination rule 2). Next: retry o13 "
     "from here. Means-end chain: goal: clear o13 off the footprint → o13 at 90° blocked by o14 → "
     "first move: o14 at 0° → retry o13.", EMPTY, 69),
    (176, f"{FIG4_D2} · Level 2 · step 177/198",
     "Queued at position 2, behind the earlier retries: retry o13 from the state after n81 (Level 2).",
     Q_RETRIES, 81),
    (195, f"{FIG4_D2} · Level 2 · step 196/198",
     "Pushing o13 at 90° cleared it off the footprint after 2.0 cm (termination rule 2): objects on the "
     "footprint 1 → 0. Sub-goal o13 solved. Means-end chain: goal: clear o13 off the footprint → o13 at "
     "90° blocked by o14 → o14 moved at 0° → retry o13 at 90°.", Q_LAST, 98),
    (196, f"{FIG4_D2} · Level 2 · step 197/198",
     "Sub-goal o13 solved with 2 push(es): o14 at 0°, then o13 at 90°.", EMPTY, 98),
])
def test_search_tree_at_exact_steps(tree: SearchTreeExplorer, step: int, header: str, narration: str,
                                    queue: str, node: int) -> None:
    tree.slider.value = step
    assert tree.header.value == esc(header)
    assert tree.narration.value == esc(narration)
    assert tree.queue.value == queue
    assert tree.node is not None and tree.node.id == node
    assert tree.event_index() == step


def test_the_blocking_object_at_a_blocked_step(tree: SearchTreeExplorer, fig4: SearchTrace) -> None:
    tree.goto(141)
    assert tree.info().blocking == "o14" and tree.info().kind == "blocker"
    fig = Figure()
    FigureCanvasAgg(fig)
    artists = draw_step_world(fig4, tree.event_index(), ax=fig.add_subplot())
    gids = {a.get_gid() for a in artists}
    assert "blocker:o14" in gids  # o14 outlined
    texts = [a.get_text() for a in artists if a.get_gid() == "blocking-text"]
    assert texts == ["o14 blocked o13"]
    tree.goto(61)
    assert tree.info().blocking == "wall"
    tree.goto(140)
    assert tree.info().blocking is None  # the push step; the blocker step follows


def test_the_timeline_markers_and_cursor(tree: SearchTreeExplorer) -> None:
    assert [(s, sym) for s, sym, _ in tree.markers] == [
        (0, "▮"), (21, "▮"), (54, "⊣"), (61, "⊣"), (98, "⊣"), (105, "⊣"), (122, "▮"), (141, "⊣"),
        (161, "▲"), (196, "✓"), (197, "★")]
    assert tree.timeline.value.count("<span") == 12
    assert tree.timeline.value.endswith(
        '<span class="namo-cursor" title="you are here" style="left:0.00%">│</span>')
    tree.last()
    assert 'title="plan found (step 198)" style="left:100.00%">★</span>' in tree.timeline.value
    assert tree.timeline.value.endswith('title="you are here" style="left:100.00%">│</span>')


def test_step_then_back_shows_exactly_the_same(tree: SearchTreeExplorer) -> None:
    tree.goto(140)
    before = shown(tree)
    tree.step_btn.click()
    after = shown(tree)
    assert after[0] != before[0] and after[1] != before[1]
    tree.back_btn.click()
    assert shown(tree) == before
    assert tree.render(140) == before[4]  # the picture is pure in the step, not just cached


def test_the_picture_changes_between_steps_with_different_views(tree: SearchTreeExplorer) -> None:
    tree.goto(46)  # expanding the root: the world before any push
    expand = bytes(tree.image.value)
    tree.goto(48)  # a push
    assert bytes(tree.image.value).startswith(PNG) and bytes(tree.image.value) != expand
    tree.goto(140)
    assert bytes(tree.image.value) not in (expand, tree.png(48))


def test_search_events_only(fig4: SearchTrace) -> None:
    ex = SearchTreeExplorer(fig4, events="search")
    assert ex.n_steps == 136  # 62 samples and prunings of unsearched footprints left out
    assert ex.steps_[:5] == [0, 21, 42, 43, 44]
    assert ex.header.value == "IDBFS depth 0 · step 1/136"
    ex.step_btn.click()
    assert ex.header.value == "IDBFS depth 1 · step 2/136" and ex.event_index() == 21
    ex.step_btn.click()
    assert ex.narration.value == esc("Footprint sample 10: the straight path at (9.9, 2.1), 4°, overlaps "
                                     "o13 (3.9 cm²).")
    ex.slider.value = 78
    assert ex.event_index() == 140 and ex.node.id == 53
    assert ex.header.value == f"{FIG4_D2} · Level 1 · step 79/136"
    assert [(s, sym) for s, sym, _ in ex.markers] == [
        (0, "▮"), (1, "▮"), (14, "⊣"), (21, "⊣"), (46, "⊣"), (53, "⊣"), (66, "▮"), (79, "⊣"),
        (99, "▲"), (134, "✓"), (135, "★")]
    kinds = [fig4.events[k].kind for k in ex.steps_]
    assert kinds.count("placement") == 3 and "pruned" in kinds  # pruned directions stay
    assert [ex.step_of(k) for k in (0, 21, 140, 196)] == [0, 1, 78, 134]
    assert all(ex.event_index(ex.step_of(k)) == k for k in ex.steps_)
    with pytest.raises(ValueError, match="event: 1 is not one of this explorer's steps"):
        ex.step_of(1)  # an unsearched footprint sample


def test_events_must_be_all_or_search(fig4: SearchTrace) -> None:
    with pytest.raises(ValueError, match="events: must be 'all' or 'search'"):
        SearchTreeExplorer(fig4, events="some")


# ---------------------------------------------------------------------------- show a node


def test_select_a_node_then_step_on(tree: SearchTreeExplorer) -> None:
    tree.goto(140)
    assert [v for _, v in tree.node_picker.options] == [-1, 47, 48, 49, 50, 51, 52, 53]
    assert tree.node_picker.options[-1][0] == "n53 · L1 · o13 90° ⊣ o14"
    header, narration, _, _, image = shown(tree)
    tree.select(47)
    assert tree.node.id == 47 and tree.selected == 47 and tree.node_picker.value == 47
    assert bytes(tree.image.value) != image and bytes(tree.image.value).startswith(PNG)
    assert tree.narration.value == esc("Showing n47 · sub-goal o13: the state its sub-goal starts from. "
                                       "Step on to return to the search.")
    assert tree.header.value == header  # still the same step
    tree.select(None)
    assert (tree.narration.value, bytes(tree.image.value), tree.node.id) == (narration, image, 53)
    tree.node_picker.value = 50  # the drop-down selects too
    assert tree.selected == 50
    assert tree.narration.value.startswith("Showing n50 · L1 · o13 45° ✗: its push (infeasible).")
    tree.step_btn.click()
    assert tree.selected is None and tree.node_picker.value == -1 and tree.node.id == 53
    assert tree.narration.value == "Blocking object: o14 blocked o13 (node n53)."
    tree.back_btn.click()
    assert (tree.narration.value, bytes(tree.image.value), tree.node.id) == (narration, image, 53)


def test_select_an_unknown_node(tree: SearchTreeExplorer) -> None:
    with pytest.raises(ValueError, match="n999 is not in this trace"):
        tree.select(999)


def test_a_button_that_does_not_move_still_clears_the_selection(tree: SearchTreeExplorer) -> None:
    tree.last()
    before = shown(tree)
    tree.select(47)
    tree.last_btn.click()
    assert tree.selected is None and tree.node.id == 98
    assert shown(tree) == before and tree.node_picker.value == -1


# ---------------------------------------------------------------------------- predict, then reveal


def test_predict_then_reveal(tree: SearchTreeExplorer) -> None:
    q = "Next blocked push: n6 pushes o13 at 90° (Level 1). Which object will block it?"
    assert tree.question() == q and tree.question_text.value == q and not tree.check_btn.disabled
    assert tree.answer("o14") is True
    assert tree.cursor == 53 and tree.node.id == 6
    assert tree.header.value == "IDBFS depth 1 · sample 10 · sub-goal o13 · Level 1 · step 54/198"
    assert tree.feedback.value == "Right. o13 at 90° was blocked by o14 (step 54)."
    assert tree.question() == ("Next blocked push: n12 pushes o13 at 180° (Level 1). "
                               "Which object will block it?")
    assert tree.answer("o13") is False
    assert tree.cursor == 60
    assert tree.feedback.value == ("Not quite: you said o13. o13 at 180° was blocked by a wall or a fixed "
                                   "object (step 61).")
    assert list(tree.guess.options) == ["o13", "o14", "wall"]
    tree.guess.value = "o14"
    tree.check_btn.click()  # the Check button answers with the drop-down's guess
    assert tree.cursor == 97 and tree.feedback.value == "Right. o13 at 90° was blocked by o14 (step 98)."


def test_no_question_after_the_last_blocked_push(tree: SearchTreeExplorer) -> None:
    tree.goto(139)
    assert tree.question() == ("Next blocked push: n53 pushes o13 at 90° (Level 1). "
                               "Which object will block it?")
    tree.goto(140)
    assert tree.question() is None
    assert tree.question_text.value == "No blocked push is left in this trace." and tree.check_btn.disabled
    assert tree.answer("o14") is False and tree.cursor == 140
    assert tree.feedback.value == "There is no blocked push left to predict."


# ---------------------------------------------------------------------------- try your own push


def test_try_push_from_the_initial_state(tree: SearchTreeExplorer) -> None:
    tree.goto(0)  # no search tree yet: no region to clear, nothing to compare with
    out = tree.try_push("o13", math.pi / 2)
    assert out is not None
    assert (out.status, out.blocking, round(out.distance, 2)) == ("blocked", "o14", 0.5)
    text = tree.try_text.value
    assert text == ("Your push o13 at 90°: blocked by o14, 0.5 cm (there is no region to clear at "
                    "this step, so the push ran until rule 1 or the distance cap).")
    assert bytes(tree.try_image.value).startswith(PNG)


def test_try_push_at_an_expansion_compares_with_the_planner(tree: SearchTreeExplorer) -> None:
    tree.goto(46)  # "Expanding n0: try every push direction of o13 (Level 1)."
    out = tree.try_push("o13", math.pi / 2)
    assert out is not None and (out.status, out.blocking) == ("blocked", "o14")
    assert tree.try_text.value == ("Your push o13 at 90°: blocked by o14, 0.5 cm. "
                                   "The planner tried the same push as n6: blocked by o14.")


def test_the_try_button_pushes_the_chosen_object_and_angle(fig4: SearchTrace) -> None:
    calls: list[tuple[Any, ...]] = []

    def fake(state: Any, push: Push, region: Any) -> PushOutcome:
        calls.append((state, push, region))
        return PushOutcome(push, "infeasible", 0.0, state, None, ())

    ex = SearchTreeExplorer(fig4, simulate_fn=fake)
    ex.goto(133)  # expanding the root n47 of the sub-goal o13 (sample 3, depth 2)
    assert ex.node.id == 47
    assert list(ex.try_object.options) == ["o13", "o14"]
    ex.try_object.value = "o13"
    ex.try_angle.value = 90
    ex.try_btn.click()
    ((state, push, region),) = calls
    assert state == fig4.states[fig4.nodes[47].after]
    assert push.object == "o13" and math.isclose(push.angle, math.pi / 2)
    footprint = shapely.union_all([shapely.Polygon(p) for p in fig4.regions[fig4.nodes[47].region]])
    assert region.equals(footprint)  # the sub-goal's footprint: termination rule 2 applies
    assert ex.try_text.value.startswith("Your push o13 at 90°: infeasible, 0.0 cm.")


def test_try_push_compares_with_the_tree_shown(fig3: SearchTrace) -> None:
    ex = SearchTreeExplorer(fig3)
    ex.goto(158)  # expanding n73, the root of sub-goal o13 in footprint sample 2
    out = ex.try_push("o13", math.radians(60))
    assert out is not None and out.status == "cleared"
    assert "The planner tried the same push as n76: cleared" in ex.try_text.value


def test_try_push_at_a_retry_matches_the_planner(tree: SearchTreeExplorer, fig4: SearchTrace) -> None:
    tree.goto(188)  # "Expanding n69: try every push direction of o13 (Level 2)."
    out = tree.try_push("o13", math.pi / 2)
    n98 = fig4.nodes[98]
    assert out is not None and (out.status, out.blocking) == (n98.status, n98.blocking) == ("cleared", None)
    assert math.isclose(out.distance, n98.distance, abs_tol=0.05)


def test_try_push_at_a_level2_expansion_starts_before_level1(tree: SearchTreeExplorer,
                                                             fig4: SearchTrace) -> None:
    tree.goto(160)  # "Expanding n53: try every push direction of o14 (Level 2)."
    out = tree.try_push("o14", 0.0)
    assert out is not None and out.status == fig4.nodes[69].status == "cleared"
    assert "n69" in tree.try_text.value


def test_try_push_without_pymunk(fig4: SearchTrace, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "namo_edu.physics", None)  # `from ..physics import …` fails
    ex = SearchTreeExplorer(fig4)
    assert ex.try_push("o13", 0.0) is None
    assert ex.try_text.value.startswith("Trying a push needs pymunk, which is not importable (")


def test_try_push_with_a_simulator_that_cannot_import(fig4: SearchTrace) -> None:
    def no_pymunk(*_: Any) -> PushOutcome:
        raise ImportError("No module named 'pymunk'")

    ex = SearchTreeExplorer(fig4, simulate_fn=no_pymunk)
    assert ex.try_push("o13", 0.0) is None
    assert "needs pymunk" in ex.try_text.value


# ---------------------------------------------------------------------------- RRT


@pytest.fixture(scope="module")
def rrt(mincol: SearchTrace) -> RRTExplorer:
    return RRTExplorer(mincol)


def test_rrt_steps(rrt: RRTExplorer) -> None:
    rrt.first()
    assert rrt.n_steps == 25  # 21 attempts + 4 hand-offs
    assert [k for k, (_, handoff) in enumerate(rrt.steps_) if handoff] == [17, 19, 22, 24]
    assert rrt.header.value == "IDBFS depth 0 · sample 0 · shrink step 0 · scale 1.00 · step 1/25"
    assert rrt.narration.value == (
        "RRT-Connect with the body at scale 1.00 (100 % of its area) failed: no path within 1500 "
        "iterations (start tree 22 nodes, goal tree 50 nodes). Shrink step: the area × 0.9, try again.")
    assert rrt.queue.value == ""
    assert [k for k, sym, _ in rrt.markers if sym == "★"] == [17, 19, 22, 24]
    assert [k for k, sym, _ in rrt.markers if sym == "▽"] == [*range(1, 17), 18, 20, 21, 23]


def test_rrt_buttons_and_the_hand_off(rrt: RRTExplorer) -> None:
    rrt.first_btn.click()
    for _ in range(3):
        rrt.step_btn.click()
    rrt.back_btn.click()
    assert rrt.header.value == "IDBFS depth 0 · sample 0 · shrink step 2 · scale 0.90 · step 3/25"
    rrt.slider.value = 16
    assert rrt.narration.value == ("RRT-Connect with the body at scale 0.43 (19 % of its area) found a path: "
                                   "the two trees met (start tree 103 nodes, goal tree 127 nodes).")
    trees = bytes(rrt.image.value)
    rrt.step_btn.click()
    assert rrt.header.value == "IDBFS depth 0 · sample 0 · hand-off · step 18/25"
    assert rrt.subgoals() == ["o13", "o14", "o12", "o11"]
    assert bytes(rrt.image.value) != trees and bytes(rrt.image.value).startswith(PNG)
    rrt.last_btn.click()
    assert rrt.header.value == "IDBFS depth 1 · sample 1 · hand-off · step 25/25"
    assert rrt.subgoals() == ["o13", "o12", "o14", "o11"]
    assert rrt.narration.value == (
        "Hand-off: the full-size body swept along the path is the footprint. It overlaps 1. o13, 2. o12, "
        "3. o14, 4. o11: these are the push planner's sub-goals, in order along the path.")
    assert rrt.attempt() is rrt.trace.rrt[20]


def test_rrt_step_then_back(rrt: RRTExplorer) -> None:
    rrt.goto(17)
    before = shown(rrt)
    rrt.step()
    assert shown(rrt)[0] == "IDBFS depth 0 · sample 1 · shrink step 16 · scale 0.43 · step 19/25"
    rrt.back()
    assert shown(rrt) == before


def test_rrt_is_deterministic(rrt: RRTExplorer, mincol: SearchTrace) -> None:
    """A reloaded trace replays to the same texts and pictures."""
    again = RRTExplorer(SearchTrace.from_dict(json.loads(json.dumps(mincol.to_dict()))))
    assert again.steps_ == rrt.steps_
    assert [again.header_text(k) for k in range(25)] == [rrt.header_text(k) for k in range(25)]
    assert again.narrations == rrt.narrations
    for k in (0, 24):
        assert again.png(k) == rrt.png(k)


@pytest.mark.slow
def test_the_mincol_trace_is_deterministic() -> None:
    first = plan(fig3_scene(), "mincol", seed=0, **MINCOL_OPTIONS).trace
    again = plan(fig3_scene(), "mincol", seed=0, **MINCOL_OPTIONS).trace
    assert again.to_dict() == first.to_dict()
    assert [e.kind for e in first.events].count("shrink") == len(first.rrt) > 0


def test_the_straight_fixtures_are_what_the_planner_plans(fig4: SearchTrace, fig3: SearchTrace) -> None:
    assert plan(fig4_scene(), "straight", seed=0).trace.to_dict() == fig4.to_dict()
    assert plan(fig3_scene(), "straight", seed=0).trace.to_dict() == fig3.to_dict()


def test_rrt_explorer_needs_rrt_attempts(fig4: SearchTrace) -> None:
    with pytest.raises(ValueError, match="holds no RRT-Connect attempts"):
        RRTExplorer(fig4)


# ---------------------------------------------------------------------------- placement


def test_placement_on_a_straight_trace(fig4: SearchTrace) -> None:
    ex = PlacementExplorer(fig4)
    assert (ex.n_steps, ex.cursor, ex.slider.description) == (31, 15, "angle")  # starts at 0°
    assert ex.header.value == "angle 0° · step 16/31"
    assert ex.narration.value == esc(
        "At 0°: 224 valid placements, 0 of them overlap nothing. The least overlap is 1.0 cm² at "
        "(8.9, 0.9). Rejection sampling accepts a placement with probability 1 − C/C_max "
        "(C_max = 14.8 cm²).")
    assert (len(ex.samples), ex.used) == (44, 43)
    assert [k for k, sym, _ in ex.markers if sym == "★"] == [13]
    ex.slider.value = ex.angle_index(math.radians(4))
    assert ex.cursor == 17 and ex.header.value == "angle 4° · step 18/31"
    assert ex.narration.value.endswith("The planner sampled 6 placement(s) at this angle.")
    ex.back_btn.click()
    ex.back_btn.click()
    ex.back_btn.click()
    ex.back_btn.click()
    assert ex.cursor == 13 and ex.header.value == "angle 356° · step 14/31"
    assert ex.narration.value.endswith("The planner sampled 2 placement(s) at this angle, "
                                       "one of them the plan's.")
    x, y, overlap = ex.best(13)
    assert (round(x, 1), round(y, 1), round(overlap, 1)) == (8.9, 1.5, 2.6)
    assert ex.free(13) == 0 and ex.free(ex.angle_index(0.0)) == 0
    ex.first_btn.click()
    assert ex.header.value == "angle 330° · step 1/31" and ex.best(0) is None
    assert ex.narration.value == ("At 330° the straight path cannot join the start and goal zones: "
                                  "no valid placement.")
    ex.last_btn.click()
    assert ex.header.value == "angle 30° · step 31/31"


def test_placement_on_a_bare_scenario() -> None:
    ex = PlacementExplorer(fig3_scene())
    assert (ex.n_steps, ex.cursor, ex.samples, ex.used, ex.markers) == (31, 15, [], None, [])
    assert ex.header.value == "angle 0° · step 16/31"
    x, y, overlap = ex.best(15)
    assert (round(x, 1), round(y, 1), round(overlap, 1)) == (8.9, 2.1, 1.2)
    assert "The least overlap is 1.2 cm² at (8.9, 2.1)" in ex.narration.value
    assert "sampled" not in ex.narration.value
    assert ex.free(15) == 0  # "0 of them overlap nothing"
    assert f"{ex.free(15)} of them overlap nothing" in ex.narration.value
    before = shown(ex)
    ex.step_btn.click()
    assert ex.header.value == "angle 2° · step 17/31" and bytes(ex.image.value) != before[4]
    ex.back_btn.click()
    assert shown(ex) == before


# ---------------------------------------------------------------------------- IDBFS


def test_idbfs_rounds(fig4: SearchTrace) -> None:
    ex = IDBFSExplorer(fig4)
    assert ex.n_steps == 3
    assert [r["depth"] for r in ex.rounds] == [0, 1, 2]
    assert [r["pushes"] for r in ex.rounds] == [0, 45, 51]
    assert [r["repeated"] for r in ex.rounds] == [0, 0, 21]
    assert [r["levels"] for r in ex.rounds] == [{}, {1: 45}, {1: 21, 2: 30}]
    assert ex.markers == [(0, "▮", "IDBFS depth 0"), (1, "▮", "IDBFS depth 1"), (2, "▮", "IDBFS depth 2")]
    assert ex.header.value == "IDBFS depth 0 · round 1/3"
    assert ex.narration.value == ("IDBFS depth 0: only footprints that no object overlaps count; "
                                  "no push is tried.")
    images = [bytes(ex.image.value)]
    for _ in range(3):
        ex.step_btn.click()
        images.append(bytes(ex.image.value))
    assert ex.cursor == 2 and ex.header.value == "IDBFS depth 2 · round 3/3"
    assert ex.narration.value == (
        "IDBFS depth 2: 51 pushes simulated (21 at Level 1, 30 at Level 2). 21 of them repeat pushes an "
        "earlier round already tried: the price of iterative deepening, paid so that plans with fewer "
        "levels are found first. This round found the plan.")
    assert len(set(images[:3])) == 3 and images[3] == images[2]
    ex.back_btn.click()
    assert ex.header.value == "IDBFS depth 1 · round 2/3"
    assert ex.narration.value == "IDBFS depth 1: 45 pushes simulated (45 at Level 1)."
    assert bytes(ex.image.value) == images[1]


def test_idbfs_of_a_failed_search(mincol: SearchTrace) -> None:
    ex = IDBFSExplorer(mincol)
    assert [r["pushes"] for r in ex.rounds] == [0, 62]
    assert ex.narrations[-1] == "IDBFS depth 1: 62 pushes simulated (62 at Level 1). No round found a plan."


def test_idbfs_needs_rounds(fig4: SearchTrace) -> None:
    d = fig4.to_dict()
    d["events"] = [e for e in d["events"] if e["kind"] != "depth"]
    with pytest.raises(ValueError, match="no IDBFS rounds"):
        IDBFSExplorer(SearchTrace.from_dict(d))


# ---------------------------------------------------------------------------- exports


@pytest.fixture(scope="module")
def rounds(fig4: SearchTrace) -> IDBFSExplorer:
    return IDBFSExplorer(fig4)


def test_save_pngs(rounds: IDBFSExplorer, tmp_path: Path) -> None:
    paths = rounds.save_pngs(tmp_path / "out")
    assert [p.name for p in paths] == ["step_0001.png", "step_0002.png", "step_0003.png"]
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == [*(p.name for p in paths), "steps.txt"]
    for k, p in enumerate(paths):  # the exported pictures carry their header and narration
        assert p.read_bytes() == rounds.render(k, caption=True) != rounds.png(k)
        assert p.read_bytes().startswith(PNG)
    lines = (tmp_path / "out" / "steps.txt").read_text(encoding="utf-8").splitlines()
    assert lines == [f"step_{k + 1:04d}.png\tIDBFS depth {k} · round {k + 1}/3\t{rounds.narrations[k]}"
                     for k in range(3)]


def test_save_pngs_of_chosen_steps(tree: SearchTreeExplorer, tmp_path: Path) -> None:
    paths = tree.save_pngs(tmp_path, steps=[53, 140])
    assert [p.name for p in paths] == ["step_0054.png", "step_0141.png"]
    lines = (tmp_path / "steps.txt").read_text(encoding="utf-8").splitlines()
    assert lines[0] == ("step_0054.png\tIDBFS depth 1 · sample 10 · sub-goal o13 · Level 1 · step 54/198\t"
                        f"Pushing o13 at 90° stopped after 0.5 cm ({RULE1}); the blocking object is "
                        "o14, the first object o13 touched. Level 2 is beyond IDBFS depth 1.")
    assert lines[1].startswith("step_0141.png\t") and "Level 2: back at the state before Level 1" in lines[1]


def test_save_gif(rounds: IDBFSExplorer, tmp_path: Path) -> None:
    path = rounds.save_gif(tmp_path / "rounds.gif", seconds_per_step=0.5)
    assert path == tmp_path / "rounds.gif"
    with Image.open(path) as gif:
        assert gif.format == "GIF" and gif.n_frames == 3
        assert gif.info["duration"] == 500 and gif.info["loop"] == 0
        assert gif.size == Image.open(io.BytesIO(rounds.render(0, caption=True))).size


def test_save_gif_has_one_frame_per_step(tree: SearchTreeExplorer, tmp_path: Path) -> None:
    """Steps 44-47 show the same picture on screen: only the caption drawn into exported frames
    tells them apart (Pillow merges identical frames into one)."""
    path = tree.save_gif(tmp_path / "start.gif", steps=[43, 44, 45, 46])
    with Image.open(path) as gif:
        assert gif.n_frames == 4


def test_to_html_is_a_self_contained_player(rounds: IDBFSExplorer, tmp_path: Path) -> None:
    page = rounds.to_html(tmp_path / "rounds.html", title="IDBFS <fig4>")
    assert (tmp_path / "rounds.html").read_text(encoding="utf-8") == page
    assert "http://" not in page and "https://" not in page
    assert "<script src" not in page and "<link" not in page and "<img src=\"" not in page
    assert "<title>IDBFS &lt;fig4&gt;</title>" in page
    (data,) = players(page)  # tests/test_player.py reads the player's pictures back
    assert [s["text"] for s in data["steps"]] == rounds.narrations
    assert [s["header"] for s in data["steps"]] == [rounds.header_text(k) for k in range(3)]
    pictures = replay(data)
    assert all(np.array_equal(pictures[s["f"]], rgb(rounds.png(k))) for k, s in enumerate(data["steps"]))
    assert 'data-autofocus="1"' in page  # the page's one player takes the keys at once


def test_to_html_of_chosen_steps(tree: SearchTreeExplorer) -> None:
    page = tree.to_html(steps=[196, 197])
    (data,) = players(page)
    assert [s["text"] for s in data["steps"]] == [
        "Sub-goal o13 solved with 2 push(es): o14 at 0°, then o13 at 90°.", "Plan found with 2 push(es)."]
    assert [m[2] for m in data["markers"]] == ["sub-goal solved (step 197)", "plan found (step 198)"]
    assert "http://" not in page and "https://" not in page


@pytest.mark.parametrize("steps", [[3], [-1], [0, 7], range(2, 5)])
def test_exports_refuse_steps_outside(rounds: IDBFSExplorer, tmp_path: Path, steps: Any) -> None:
    with pytest.raises(ValueError, match=r"steps: -?\d+ is outside 0 … 2"):
        rounds.save_pngs(tmp_path / "pngs", steps=steps)
    with pytest.raises(ValueError, match=r"steps: -?\d+ is outside 0 … 2"):
        rounds.save_gif(tmp_path / "x.gif", steps=steps)
    with pytest.raises(ValueError, match=r"steps: -?\d+ is outside 0 … 2"):
        rounds.to_html(tmp_path / "x.html", steps=steps)
    assert not (tmp_path / "x.gif").exists() and not (tmp_path / "x.html").exists()
    assert not list(tmp_path.rglob("*.png")) and not list(tmp_path.rglob("steps.txt"))


# ---------------------------------------------------------------------------- bad input


@pytest.mark.parametrize("make", [SearchTreeExplorer, RRTExplorer, PlacementExplorer, IDBFSExplorer],
                         ids=lambda c: c.__name__)
def test_an_explorer_needs_the_scene(make: Any, mincol: SearchTrace) -> None:
    bare = without_scene(mincol)
    with pytest.raises(TraceViewError, match=r"it holds no scene to draw \(record it with "
                       r"namo_edu\.planners\.plan\)") as err:
        make(bare)
    assert isinstance(err.value, ValueError) and str(err.value).startswith("trace: ")


def test_an_explorer_needs_a_step() -> None:
    with pytest.raises(ValueError, match="at least one step"):
        Explorer(0)


def test_placement_free_counts_the_placements_that_overlap_nothing() -> None:
    from namo_edu import scenarios

    ex = PlacementExplorer(scenarios.paper_room(0.37, 0, layout="grid"))  # the grid leaves free bands
    k = ex.angle_index(0.0)
    assert ex.free(k) == int(((ex.maps.overlap[k] < 1e-9) & ex.maps.valid[k]).sum()) > 0
    assert f"{ex.free(k)} of them overlap nothing" in ex.narration_text(k)
