"""The planners side by side (issue #13): the comparison's numbers and the Compare widget."""

from __future__ import annotations

import pytest
from explorer_traces import MINCOL_OPTIONS

from namo_edu import comparison, scenarios
from namo_edu.events import PRUNE_RULES, Pruned, TraceEvent, from_record
from namo_edu.planners import PlanResult, plan
from namo_edu.widgets import Compare, Explorer


@pytest.fixture(scope="module")
def fig3_results() -> list[PlanResult]:
    scene = scenarios.fig3_scene()
    return [plan(scene, "rrt", 0, time_limit=0.5), plan(scene, "straight", 0),
            plan(scene, "mincol", 0, **MINCOL_OPTIONS)]


def test_exhaustive_tree_is_the_papers_formula() -> None:
    assert comparison.exhaustive_nodes(10, 10) == 10**20  # Sec. III: "10^20 nodes"
    assert comparison.exhaustive_nodes(4, 24) == 96**4


def test_search_effort_counts_the_fig3_search(fig3_results: list[PlanResult]) -> None:
    straight = fig3_results[1]
    effort = comparison.search_effort(straight.trace)
    assert (effort.simulated, effort.cached, effort.expansions) == (87, 0, 6)
    assert effort.simulated == straight.stats["pushes_simulated"]
    assert effort.pruned == {"direction cannot clear": 11}
    assert effort.spared_at_most() == 11  # a direction prune spares one push


def test_every_rule_an_event_can_name_has_a_name_in_the_comparison() -> None:
    assert set(comparison.PRUNE_RULES) == set(PRUNE_RULES)
    assert comparison.prune_rule(Pruned(3, "o3", reason="o3 has used its 2 pushes", rule="k-pushes")) == \
        "k pushes per object"
    reworded = Pruned(placement=2, reason="a reason in other words", rule="fixed-object")
    assert comparison.prune_rule(reworded) == "footprint on a fixed object"
    assert comparison.prune_rule(Pruned(3, "o3", reason="something new")) == "other"
    assert comparison.prune_rule(TraceEvent("pruned", {"reason": "new", "rule": "a later rule"})) == "other"


def test_a_trace_file_without_rules_reads_back_with_the_rule_each_reason_names() -> None:
    """The reasons the planners wrote before events had a rule (namo_edu 0.x trace files)."""
    old = {"duplicate: this object was already pushed out of this region from this state": "duplicate",
           "o3 is already out of its region: no push needed": "already-out",
           "o3 has used its 2 pushes": "k-pushes",
           "cannot leave its region in this direction": "cannot-clear",
           "the path overlaps shelf1, which cannot be pushed": "fixed-object",
           "the full-size robot still collides on the path": "path-blocked"}
    for reason, rule in old.items():
        ev = from_record("pruned", {"node": 4, "object": "o3", "reason": reason})
        assert isinstance(ev, Pruned) and ev.rule == rule and ev.data["rule"] == rule, reason


def test_the_table_has_a_row_per_planner(fig3_results: list[PlanResult]) -> None:
    table = comparison.comparison_markdown(fig3_results).splitlines()
    assert len(table) == 5
    seconds = fig3_results[1].stats["time_s"]
    assert table[3] == f"| straight | yes | 2 | 87 | {seconds:.1f} | 26.2 | o11, o13 |"
    effort = comparison.effort_markdown(fig3_results).splitlines()
    assert [row.split(" | ")[0] for row in effort[2:]] == ["| straight", "| mincol"]  # no baseline row
    assert effort[2].endswith("| 11 | 8.49e+07 |")


def test_compare_steps_every_explorer_together(fig3_results: list[PlanResult]) -> None:
    w = Compare(fig3_results)
    live = [e for e in w.explorers if e is not None]
    assert len(live) == 3 and w.slider.max == max(e.n_steps for e in live) - 1
    w.step_btn.click()
    w.step_btn.click()
    w.back_btn.click()
    assert [e.cursor for e in live] == [min(1, e.n_steps - 1) for e in live]
    w.last_btn.click()
    assert [e.cursor for e in live] == [e.n_steps - 1 for e in live]  # each stops at its own last step
    w.first_btn.click()
    assert [e.cursor for e in live] == [0, 0, 0]
    assert "straight: plan, 2 pushes, 87 pushes simulated" in w.text()
    assert w.table.value.count("<tr>") == 4


def test_compare_shows_the_static_players(fig3_results: list[PlanResult],
                                          monkeypatch: pytest.MonkeyPatch) -> None:
    # The players themselves are tested in test_player.py: here, that each one is there, in order.
    monkeypatch.setenv("NAMO_EDU_STATIC_PLAYER", "1")
    def player(self: Explorer, steps: object = None, max_bytes: object = None) -> str:
        return f'<div class="namo-player">{self.n_steps}</div>'

    monkeypatch.setattr(Explorer, "player_html", player)
    data = Compare(fig3_results)._repr_mimebundle_()
    html = (data[0] if isinstance(data, tuple) else data)["text/html"]
    assert html.startswith("<table class='namo-compare'>") and html.count('class="namo-player"') == 3
    assert html.index("<h4>rrt</h4>") < html.index("<h4>straight</h4>") < html.index("<h4>mincol</h4>")


def test_compare_refuses_results_of_different_rooms(fig3_results: list[PlanResult]) -> None:
    other = plan(scenarios.fig4_scene(), "straight", 0)
    with pytest.raises(ValueError, match="different rooms"):
        Compare([fig3_results[1], other])
    with pytest.raises(ValueError, match="at least one"):
        Compare([])
