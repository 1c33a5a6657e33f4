"""The pseudocode beside the explorers (``namo_edu.pseudocode``): every event has its line.

The table ``EVENT_LINES`` must give a line to every event kind the planners emit: the kinds
are read from real traces (the committed fixtures and a small ``mincol`` run planned here)
and from the planners' source (every typed event they build, and every reason a ``pruned`` event
gives). The explorers then highlight exact lines at exact steps of the fixture traces, found
by what happens there (the first Level 2 expansion, the first blocking object, …), never by
a raw index.
"""

from __future__ import annotations

import ast
import dataclasses
import re
from collections.abc import Iterator
from pathlib import Path

import pytest
from player_helpers import players

import namo_edu
from namo_edu import pseudocode as pc
from namo_edu.events import EVENT_TYPES, PRUNE_RULES, TraceEvent, rule_of_reason
from namo_edu.planners import plan
from namo_edu.scenarios import fig3_scene
from namo_edu.trace import SearchTrace
from namo_edu.widgets import Explorer, IDBFSExplorer, RRTExplorer, SearchTreeExplorer

PACKAGE = Path(namo_edu.__file__).resolve().parent
CURRENT = re.compile(r'<li class="namo-current" aria-current="step" data-line="(\d+)">'
                     r'<span class="namo-mark" aria-hidden="true">(.)</span><span class="namo-num">\d+</span>'
                     r'<span class="namo-text"[^>]*>(.*?)</span></li>')
CALLER = re.compile(r'<li class="namo-caller" data-line="(\d+)">'
                    r'<span class="namo-mark" aria-hidden="true">(.)</span><span class="namo-num">\d+</span>'
                    r'<span class="namo-text"[^>]*>(.*?)</span></li>')


@pytest.fixture(scope="module")
def live_mincol() -> SearchTrace:
    """A small ``mincol`` run planned now (Fig. 3, one RRT path per depth, Level 1): ~3 s."""
    return plan(fig3_scene(), "mincol", seed=0, samples=1, max_level=1).trace


@pytest.fixture(scope="module")
def traces(fig4: SearchTrace, fig3: SearchTrace, mincol: SearchTrace,
           live_mincol: SearchTrace) -> dict[str, SearchTrace]:
    return {"fig4 straight": fig4, "fig3 straight": fig3, "fig3 mincol (fixture)": mincol,
            "fig3 mincol (live)": live_mincol}


# ---------------------------------------------------------------------------- the table


def test_every_event_kind_the_planners_emit_has_a_line(traces: dict[str, SearchTrace]) -> None:
    seen: set[str] = set()
    for name, trace in traces.items():
        for k, ev in enumerate(trace.events):
            seen.add(ev.kind)
            lines = pc.event_lines(ev)
            assert lines, f"{name}, event {k}: {ev.kind} {ev.data} executes no pseudocode line"
            for key, line in lines.items():
                assert 1 <= line <= len(pc.LISTINGS[key]), (name, k, key, line)
    # every kind the traces hold has a row, and every row a kind that really occurs
    rows = set(pc.EVENT_LINES)
    assert seen == rows, (sorted(seen - rows), sorted(rows - seen))


def test_the_table_has_the_kinds_the_trace_documents() -> None:
    doc = SearchTrace.emit.__doc__ or ""
    kinds = set(re.findall(r"``(\w+)``", doc.split("kind", 1)[1].split("**data", 1)[0]))
    assert kinds == set(pc.EVENT_LINES)


#: Event class name → kind name (the one table of namo_edu.events).
CLASS_KINDS = {cls.__name__: kind for kind, cls in EVENT_TYPES.items()}


def _event_calls() -> Iterator[tuple[str, str, dict[str, ast.expr]]]:
    """Every typed event the package's source builds: ``NodeExpanded(…)``, ``Pruned(…)``, …

    Yields the place, the kind and the arguments by field name (positional ones named by the
    class's fields). The push search's ``self._prune(task, queue, rule, reason)`` builds a
    pruned task event (with a node): it counts as one.
    """
    for path in sorted(PACKAGE.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if not isinstance(node, ast.Call):
                continue
            name = node.func.id if isinstance(node.func, ast.Name) else (
                node.func.attr if isinstance(node.func, ast.Attribute) else "")
            where = f"{path.relative_to(PACKAGE.parent)}:{node.lineno}"
            if name in CLASS_KINDS:
                names = [f.name for f in dataclasses.fields(EVENT_TYPES[CLASS_KINDS[name]]) if f.init
                         and not f.kw_only]
                args = dict(zip(names, node.args, strict=False))
                args.update({kw.arg: kw.value for kw in node.keywords if kw.arg})
                yield where, CLASS_KINDS[name], args
            elif name == "_prune" and len(node.args) == 4:
                yield where, "pruned", {"node": node.args[0], "rule": node.args[2], "reason": node.args[3]}


def _literal_text(node: ast.expr) -> str:
    """The constant parts of a string, f-string or implicit concatenation (a pruned reason)."""
    if isinstance(node, ast.Constant):
        return str(node.value)
    if isinstance(node, ast.JoinedStr):
        return "".join(str(v.value) for v in node.values if isinstance(v, ast.Constant))
    raise AssertionError(f"not a string literal: {ast.unparse(node)}")


def test_every_event_in_the_source_has_a_line() -> None:
    """Each event the source builds has a row; each pruned event names its rule, which maps to
    the line that prunes, and its reason holds the rule's words (so that a trace file older
    than the ``rule`` field reads back with the same rule)."""
    calls = list(_event_calls())
    assert len(calls) >= 20, [where for where, _, _ in calls]  # planners.py and push_search.py
    kinds, rules = set(), set()
    for where, kind, keys in calls:
        kinds.add(kind)
        assert kind in pc.EVENT_LINES, f"{where}: builds {kind!r}, which has no row in EVENT_LINES"
        if kind != "pruned" or isinstance(keys["reason"], ast.Name):
            continue  # (a helper forwarding its rule and reason: its callers are checked)
        named = keys.get("rule")
        assert isinstance(named, ast.Constant), f"{where}: a pruned event without its rule"
        rule, reason = str(named.value), _literal_text(keys["reason"])
        assert rule in PRUNE_RULES and rule_of_reason(reason) == rule, (where, rule, reason)
        rules.add(rule)
        if "node" in keys:  # a task or direction of the push search
            data = {"node": 0, "object": "o1", "reason": reason, "rule": rule}
            if "angle" in keys:
                data["angle"] = 0.0
            line = pc.line_of(TraceEvent("pruned", data), "push_search")
            want = {"duplicate": 4, "already-out": 5, "k-pushes": 6, "cannot-clear": 8}
            assert line == want[rule], (where, rule, line)
        else:  # a footprint sample
            line = pc.line_of(TraceEvent("pruned", {"placement": 0, "reason": reason, "rule": rule}), "idbfs")
            assert line == {"fixed-object": 6, "path-blocked": 10}[rule], (where, rule, line)
    assert kinds == set(pc.EVENT_LINES) == set(EVENT_TYPES)
    assert rules == set(PRUNE_RULES)  # every rule is one the planners write


@pytest.mark.parametrize("data, line", [
    ({"node": 3, "object": "o13", "level": 1}, 1),  # the sub-goal's first task
    ({"node": 6, "object": "o14", "level": 2}, 15),  # a blocking object's task, at the back
    ({"node": 9, "object": "o13", "level": 2, "position": 0}, 11),  # a retry, at the front
    ({"node": 9, "object": "o13", "level": 2, "position": 1}, 11),  # behind an earlier retry
])
def test_where_a_task_is_queued_says_which_line_queued_it(data: dict, line: int) -> None:
    assert pc.line_of(TraceEvent("queued", data), "push_search") == line
    assert pc.line_of(TraceEvent("queued", data), "idbfs") == 8  # inside the call of line 8


def test_unknown_kinds_and_reasons_have_no_line() -> None:
    assert pc.event_lines(TraceEvent("teleport", {})) == {}
    assert pc.line_of(TraceEvent("pruned", {"node": 1, "reason": "it felt like it"}), "push_search") is None
    assert pc.line_of(TraceEvent("pruned", {"node": 1, "rule": "a later rule"}), "push_search") is None


def test_the_listings_are_short_and_in_the_papers_words() -> None:
    for listing in pc.LISTINGS.values():
        assert 8 <= len(listing) <= 16, (listing.key, len(listing))
        assert all(line == line.rstrip() and (len(line) - len(line.lstrip(" "))) % 2 == 0
                   for line in listing.lines), listing.key
    words = " ".join(" ".join(x.lines) for x in pc.LISTINGS.values())
    for term in ("footprint", "sub-goal", "Level 1", "Level k + 1", "blocking object", "shrink step",
                 "IDBFS depth", "the sub-goal test"):
        assert term in words, term


def test_every_line_of_the_search_listings_is_reached_by_some_event() -> None:
    """No dead line: each line is the line of some event, or says where the search goes on."""
    reached: dict[str, set[int]] = {k: set() for k in pc.LISTINGS}
    examples = [
        TraceEvent("depth", {"depth": 1}), TraceEvent("shrink", {"success": True}),
        TraceEvent("shrink", {"success": False}), TraceEvent("placement", {"objects": [], "depth": 1}),
        TraceEvent("placement", {"objects": ["o1"], "depth": 0}),
        TraceEvent("placement", {"objects": ["o1"], "depth": 1}),
        TraceEvent("pruned", {"placement": 0, "rule": "fixed-object"}),
        TraceEvent("pruned", {"placement": 0, "rule": "path-blocked"}),
        TraceEvent("pruned", {"node": 0, "rule": "duplicate"}),
        TraceEvent("pruned", {"node": 0, "rule": "already-out"}),
        TraceEvent("pruned", {"node": 0, "rule": "k-pushes"}),
        TraceEvent("pruned", {"node": 0, "angle": 0.0, "rule": "cannot-clear"}),
        TraceEvent("subgoal", {}), TraceEvent("queued", {"level": 1}), TraceEvent("queued", {"level": 2}),
        TraceEvent("queued", {"level": 2, "position": 0}), TraceEvent("level", {}), TraceEvent("expand", {}),
        TraceEvent("push", {}), TraceEvent("blocker", {}), TraceEvent("solved", {}),
        TraceEvent("subgoal_failed", {}), TraceEvent("plan", {"success": True}),
        TraceEvent("plan", {"success": False}),
    ]
    for ev in examples:
        for key, line in pc.event_lines(ev).items():
            reached[key].add(line)
    reached["shrinking_rrt"].add(pc.HANDOFF_LINE)  # the RRT explorer's hand-off step
    # lines no event stands on: loop heads and branches whose outcome the next event shows
    silent = {"push_search": {2, 7, 12, 14}, "idbfs": set(), "shrinking_rrt": {1, 2, 3, 4, 5, 6, 7, 10}}
    for key, listing in pc.LISTINGS.items():
        assert reached[key] | silent[key] == set(range(1, len(listing) + 1)), key
        assert not reached[key] & silent[key], key


# ---------------------------------------------------------------------------- the explorers


def first(trace: SearchTrace, kind: str, **where: object) -> int:
    """The first event of ``kind`` whose data holds ``where`` (a value or a predicate)."""
    for k, ev in enumerate(trace.events):
        if ev.kind == kind and all(w(ev.data.get(f)) if callable(w) else ev.data.get(f) == w
                                   for f, w in where.items()):
            return k
    raise AssertionError(f"no {kind} event with {where}")


def highlighted(ex: Explorer) -> tuple[int, str, str]:
    """The line the widget's pseudocode panel highlights: (number, marker, text)."""
    (m,) = CURRENT.findall(ex.code.value)
    return int(m[0]), m[1], m[2]


def callers(ex: Explorer) -> list[tuple[int, str, str]]:
    return [(int(n), mark, text) for n, mark, text in CALLER.findall(ex.code.value)]


def text_of(key: str, line: int) -> str:
    import html

    return html.escape(pc.LISTINGS[key].lines[line - 1].lstrip(" "))


@pytest.fixture(scope="module")
def tree4(fig4: SearchTrace) -> SearchTreeExplorer:
    return SearchTreeExplorer(fig4)


def at_event(ex: SearchTreeExplorer, event: int) -> None:
    ex.goto(ex.steps_.index(event))


@pytest.mark.parametrize("what, kind, where, lines", [
    ("IDBFS depth 0", "depth", {"depth": 0}, (1, None)),
    ("a sample at depth 0", "placement", {"depth": 0}, (5, None)),
    ("a sample over a fixed object", "pruned", {"reason": lambda r: "cannot be pushed" in str(r)}, (6, None)),
    ("the first sub-goal", "subgoal", {}, (7, 1)),
    ("its first task queued", "queued", {"level": 1}, (8, 1)),
    ("Level 1 begins", "level", {"level": 1}, (8, 3)),
    ("the first expansion", "expand", {}, (8, 3)),
    ("a direction the object cannot leave along", "pruned", {"angle": lambda a: a is not None}, (8, 8)),
    ("the first push", "push", {}, (8, 9)),
    ("the first blocking object", "blocker", {}, (8, 10)),
    ("the first sub-goal that fails", "subgoal_failed", {}, (9, 16)),
    ("a blocking object's Level 2 task", "queued", {"level": 2, "position": None}, (8, 15)),
    ("the first Level 2 expansion", "expand", {"level": 2}, (8, 3)),
    ("the first retry at the front", "queued", {"position": 0}, (8, 11)),
    ("the sub-goal solved", "solved", {}, (8, 13)),
    ("the plan", "plan", {"success": True}, (11, None)),
])
def test_fig4_highlights(tree4: SearchTreeExplorer, what: str, kind: str, where: dict,
                         lines: tuple[int, int | None]) -> None:
    at_event(tree4, first(tree4.trace, kind, **where))
    assert tree4.pseudocode_lines(tree4.cursor) == lines, what
    outer, inner = lines
    executed = ("push_search", inner) if inner is not None else ("idbfs", outer)
    assert tree4.pseudocode_line(tree4.cursor) == executed, what
    # the panel: the line executed ▶ (bold on yellow, aria-current), the call it runs in ▷
    assert highlighted(tree4) == (executed[1], "▶", text_of(*executed)), what
    assert callers(tree4) == ([(outer, "▷", text_of("idbfs", outer))] if inner is not None else []), what


def test_fig4_the_first_level2_expansion_reads_as_the_paper_does(tree4: SearchTreeExplorer) -> None:
    at_event(tree4, first(tree4.trace, "expand", level=2))
    assert highlighted(tree4) == (3, "▶", "pop the front task: push b out of region R from state s′, Level k")
    assert callers(tree4) == [(8, "▷", "pushes, s ← PUSH-SEARCH(o, s, F, d): Level 1 … Level d")]
    assert "Level 2" in tree4.header.value


def test_stepping_moves_the_highlight(tree4: SearchTreeExplorer) -> None:
    k = first(tree4.trace, "blocker")
    at_event(tree4, k - 1)  # the push that met the blocking object
    assert tree4.trace.events[k - 1].kind == "push" and highlighted(tree4)[0] == 9
    tree4.step_btn.click()
    assert highlighted(tree4)[0] == 10
    tree4.back_btn.click()
    assert highlighted(tree4)[0] == 9


def test_fig3_highlights(fig3: SearchTrace) -> None:
    ex = SearchTreeExplorer(fig3, events="search")
    for kind, where, executed in [("blocker", {}, ("push_search", 10)), ("solved", {}, ("push_search", 13)),
                                  ("subgoal", {"object": "o11"}, ("push_search", 1)),
                                  ("plan", {}, ("idbfs", 11))]:
        at_event(ex, first(fig3, kind, **where))
        assert ex.pseudocode_line(ex.cursor) == executed, kind
        assert highlighted(ex)[:2] == (executed[1], "▶")


def test_mincol_search_highlights(mincol: SearchTrace) -> None:
    ex = SearchTreeExplorer(mincol)
    at_event(ex, first(mincol, "shrink"))
    assert ex.pseudocode_lines(ex.cursor) == (2, None)  # Algorithm 3 draws its paths
    at_event(ex, first(mincol, "placement", depth=1))
    assert ex.pseudocode_line(ex.cursor) == ("idbfs", 3)
    at_event(ex, first(mincol, "plan"))
    assert ex.pseudocode_line(ex.cursor) == ("idbfs", 12)  # no plan up to IDBFS depth 1
    assert highlighted(ex)[2].startswith("return failure: no plan up to IDBFS depth L_max")


def test_rrt_explorer_highlights(mincol: SearchTrace) -> None:
    ex = RRTExplorer(mincol)
    assert [x.key for x in ex.pseudocode()] == ["shrinking_rrt"]
    failed = next(k for k, (i, h) in enumerate(ex.steps_) if not h and not mincol.rrt[i]["success"])
    found = next(k for k, (i, h) in enumerate(ex.steps_) if not h and mincol.rrt[i]["success"])
    handoff = next(k for k, (_, h) in enumerate(ex.steps_) if h)
    assert (failed, found, handoff) == (0, 16, 17)
    expect = {failed: (9, "shrink step: no path at area A, so try 0.9 A"),
              found: (8, "if a path was found: return it (the body at area A drives it collision-free)"),
              handoff: (11, text_of("shrinking_rrt", 11))}
    for k, (line, text) in expect.items():
        ex.goto(k)
        assert ex.pseudocode_line(k) == ("shrinking_rrt", line)
        assert highlighted(ex) == (line, "▶", text)
        assert callers(ex) == []


def test_idbfs_explorer_highlights_where_each_round_ended(fig4: SearchTrace, mincol: SearchTrace) -> None:
    ex = IDBFSExplorer(fig4)
    ends = [fig4.events[ex.last_event(k)].kind for k in range(ex.n_steps)]
    assert ends == ["placement", "pruned", "plan"]
    assert [ex.pseudocode_line(k) for k in range(ex.n_steps)] == [("idbfs", 5), ("idbfs", 6), ("idbfs", 11)]
    ex.last_btn.click()
    assert highlighted(ex) == (11, "▶", "return the plan: the path over F, and the pushes")
    mc = IDBFSExplorer(mincol)
    assert [mc.pseudocode_line(k) for k in range(mc.n_steps)] == [("idbfs", 5), ("idbfs", 12)]


def test_the_player_highlights_the_same_lines(tree4: SearchTreeExplorer) -> None:
    k = tree4.steps_.index(first(tree4.trace, "expand", level=2))
    steps = [k - 1, k, k + 1]
    (data,) = players(tree4.player_html(steps=steps))
    assert data["code"] == pc.listing_html(tree4.pseudocode())
    assert [s["lines"] for s in data["steps"]] == [list(tree4.pseudocode_lines(j)) for j in steps]
    assert data["steps"][1]["lines"] == [8, 3]


def test_the_highlight_is_not_colour_only() -> None:
    page = pc.listing_html([pc.IDBFS, pc.PUSH_SEARCH], (8, 9))
    assert '<li class="namo-current" aria-current="step" data-line="9">' in page
    assert ">▶</span>" in page and ">▷</span>" in page
    assert re.search(r"li\.namo-current \{[^}]*font-weight: 700", pc.CSS)
    assert re.search(r"li\.namo-caller \{[^}]*text-decoration: underline", pc.CSS)
    text = pc.listing_text(pc.PUSH_SEARCH, 9).splitlines()
    assert text[9].startswith("▶  9") and sum(line.startswith("▶") for line in text) == 1

