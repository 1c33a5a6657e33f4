"""Numbered pseudocode of the planners, and the line each trace event executes.

Three short listings, in the paper's words (Sec. IV):

* :data:`PUSH_SEARCH` — Algorithms 1–2: the Level k means-end BFS push search of one
  sub-goal, with the sub-goal test (Sec. IV-B, IV-C; ``PushSearch._solve_subgoal``);
* :data:`IDBFS` — Algorithm 3: IDBFS over depths and footprint samples, calling the push
  search once per sub-goal (Sec. IV-C; ``plan_straight`` and ``plan_mincol``);
* :data:`SHRINKING_RRT` — RRT-Connect with the shrinking loop and the hand-off of its path
  to the push planner (Sec. IV-A; ``shrinking_rrt``).

:data:`EVENT_LINES` is the one table from every trace event kind (see
:meth:`namo_edu.trace.SearchTrace.emit`) to the line it executes in each listing it
belongs to. Most kinds always execute one line; where the line depends on the event's data
(a pruned task's reason, a retry queued at the front or a blocking object's task at the
back, a plan found or not), the table holds a function of that data, whose docstring says
how. An event inside the push search also has a line in Algorithm 3: the call it runs in.

Everything here is plain data and pure functions (strings in, strings out): the explorers
of :mod:`namo_edu.widgets` show :func:`listing_html` beside the picture, and the offline
player highlights the same lines.

Examples
--------
>>> from namo_edu.events import TraceEvent
>>> push = TraceEvent("push", {"node": 7, "object": "o13", "angle": 0.0, "status": "blocked"})
>>> event_lines(push)
{'idbfs': 8, 'push_search': 9}
>>> PUSH_SEARCH.lines[9 - 1].strip()[:52]
'simulate pushing b along θ until b leaves R (termina'
>>> print(listing_text(PUSH_SEARCH, 4).splitlines()[4])
▶  4     if this task was expanded before: skip it (a duplicate)
"""

from __future__ import annotations

import html
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from .events import Event


@dataclass(frozen=True)
class Listing:
    """One algorithm's numbered pseudocode.

    Parameters
    ----------
    key : str
        Its name in :data:`EVENT_LINES` (``"push_search"``, ``"idbfs"``, ``"shrinking_rrt"``).
    title : str
        What the paper calls it, with the section (``"Algorithm 3 · IDBFS push planner"``).
    signature : str
        The procedure and its inputs, shown above line 1.
    lines : tuple of str
        The lines, numbered from 1; two leading spaces per level of indentation.
    """

    key: str
    title: str
    signature: str
    lines: tuple[str, ...]

    def __len__(self) -> int:
        """How many lines (numbered 1 … len)."""
        return len(self.lines)


#: Algorithms 1–2: one sub-goal's means-end BFS, Level 1, Level 2, … up to the IDBFS depth.
PUSH_SEARCH = Listing(
    "push_search",
    "Algorithms 1–2 · push search of one sub-goal (Sec. IV-B, IV-C)",
    "PUSH-SEARCH(sub-goal o, state s, footprint F, IDBFS depth d)",
    (
        "before ← the objects on F in s; queue ← [push o out of F from s, Level 1]",
        "while queue is not empty:",
        "  pop the front task: push b out of region R from state s′, Level k",
        "  if this task was expanded before: skip it (a duplicate)",
        "  if b is already out of R: no push is needed, go to line 11",
        "  if b has used its pushes (k per object): skip it",
        "  for each push direction θ (24, π/12 apart):",
        "    if b cannot leave R along θ: skip θ",
        "    simulate pushing b along θ until b leaves R (termination 2) or an object hits a wall "
        "or a fixed object (termination 1)",
        "    c ← the blocking object, if the push met one",
        "    if b left R and b is a blocking object: retry the object b blocked, from the new "
        "state, at the front of queue",
        "    else if b is o, it left R and fewer objects overlap F than before (the sub-goal test):",
        "      return the chain of pushes: the sub-goal is solved",
        "    else if c is a movable object and k < d (means-end):",
        "      append to queue: push c out of the region b sweeps along θ, from s′, Level k + 1",
        "return failure: no plan for o within Level d",
    ),
)

#: Algorithm 3: the outer loop, IDBFS depth 0 … L_max over footprint samples.
IDBFS = Listing(
    "idbfs",
    "Algorithm 3 · IDBFS push planner (Sec. IV-A, IV-C)",
    "IDBFS-PUSH-PLANNER(room, L_max, n samples)",
    (
        "for IDBFS depth d = 0, 1, …, L_max:",
        "  footprints ← n samples: straight paths of the placement heuristic, or the paths of "
        "n shrinking RRT-Connect runs (minimal collision planner, drawn once)",
        "  for each footprint sample F:",
        "    if no object overlaps F: no push is needed, go to line 10",
        "    if d = 0: next sample (IDBFS depth 0 pushes nothing)",
        "    if a fixed object overlaps F: next sample (it cannot be pushed)",
        "    while an object overlaps F: sub-goal o ← the first along the path",
        "      pushes, s ← PUSH-SEARCH(o, s, F, d): Level 1 … Level d",
        "      if it returned failure: next sample",
        "    if the full-size robot still collides on the path (minimal collision): next sample",
        "    return the plan: the path over F, and the pushes",
        "return failure: no plan up to IDBFS depth L_max (or the budget ran out)",
    ),
)

#: Sec. IV-A: RRT-Connect, the body's area × 0.9 per shrink step, and the hand-off.
SHRINKING_RRT = Listing(
    "shrinking_rrt",
    "Shrinking RRT-Connect (Sec. IV-A)",
    "SHRINKING-RRT-CONNECT(start q₀, goal q₁, robot body of area T)",
    (
        "for the body's area A = T, 0.9 T, 0.81 T, … (Aₙ = 0.9 Aₙ₋₁), then a point robot:",
        "  start tree ← {q₀}; goal tree ← {q₁}; the body shrunk to area A",
        "  repeat until the iteration budget runs out:",
        "    q ← a random pose; EXTEND one tree a step towards q",
        "    CONNECT the other tree to the new node, until it reaches it or is trapped",
        "    if the two trees met: path ← start-tree branch + goal-tree branch; stop",
        "    swap the two trees",
        "  if a path was found: return it (the body at area A drives it collision-free)",
        "  shrink step: no path at area A, so try 0.9 A",
        "return failure: no path even for a point robot",
        "hand-off: footprint F ← the full-size body along the path; the objects on F, in order "
        "along it, are the sub-goals of Algorithm 3",
    ),
)

#: Every listing, by key.
LISTINGS: dict[str, Listing] = {x.key: x for x in (PUSH_SEARCH, IDBFS, SHRINKING_RRT)}

#: The :data:`SHRINKING_RRT` line of the RRT explorer's hand-off step (the full-size body swept
#: along a path it found): a step of the explorer, not a trace event.
HANDOFF_LINE = 11

#: A table entry: a line, or a function of the event's data giving the line (None: the event
#: does not execute a line of that listing).
Rule = int | Callable[[Mapping[str, Any]], "int | None"]


#: A pruned event's rule (``namo_edu.events.PRUNE_RULES``) → its line: of the push search
#: (a task or a direction), of Algorithm 3 (a footprint sample).
_SEARCH_PRUNES = {"duplicate": 4, "already-out": 5, "k-pushes": 6, "cannot-clear": 8}
_OUTER_PRUNES = {"fixed-object": 6, "path-blocked": 10}


def _pruned_in_search(data: Mapping[str, Any]) -> int | None:
    """A pruned task of the push search: its line follows from its rule.

    ``duplicate`` → 4, ``already-out`` → 5, ``k-pushes`` → 6, ``cannot-clear`` (a direction,
    with an ``angle``) → 8; a pruned footprint sample (``placement`` in the data, no ``node``)
    is no line of the push search.
    """
    if "node" not in data:
        return None
    return _SEARCH_PRUNES.get(str(data.get("rule")))


def _pruned_outer(data: Mapping[str, Any]) -> int | None:
    """A pruned event in Algorithm 3: a footprint sample skipped, or the push search's call.

    A sample (``placement`` in the data) over a fixed object (``fixed-object``) → 6; one whose
    full-size robot still collides after the pushes (``path-blocked``) → 10; a pruned task or
    direction of the push search (``node`` in the data) → 8, the call it runs in.
    """
    if "node" in data:
        return 8
    return _OUTER_PRUNES.get(str(data.get("rule")))


def _queued_in_search(data: Mapping[str, Any]) -> int:
    """A task queued by the push search: where it goes says which line queued it.

    At a ``position`` (the front, behind earlier retries): a retry of the object above in the
    means-end chain → 11 (after a push that left its region, or after line 5 found the object
    already out); at the back at Level 1: the sub-goal's first task → 1; at the back at
    Level k + 1: the blocking object's task → 15.
    """
    if data.get("position") is not None:
        return 11
    return 1 if int(data["level"]) == 1 else 15


def _placement_outer(data: Mapping[str, Any]) -> int:
    """A footprint sample of Algorithm 3: free of objects → 4; at IDBFS depth 0 → 5; else → 3."""
    if not data.get("objects"):
        return 4
    if int(data.get("depth", 1)) == 0:
        return 5
    return 3


def _shrink_line(data: Mapping[str, Any]) -> int:
    """An RRT-Connect attempt of the shrinking loop: it found a path → 8; it failed → 9 (shrink step)."""
    return 8 if data.get("success") else 9


def _plan_outer(data: Mapping[str, Any]) -> int:
    """The planner's end: a plan found → 11; none → 12."""
    return 11 if data.get("success") else 12


#: Event kind → {listing key: its line, or a function of the event's data}. An event of
#: the push search also names its call in Algorithm 3 (line 8); a ``shrink`` event is line 2
#: of Algorithm 3 (the paths are drawn) and a line of the shrinking loop.
EVENT_LINES: dict[str, dict[str, Rule]] = {
    "depth": {"idbfs": 1},
    "shrink": {"idbfs": 2, "shrinking_rrt": _shrink_line},
    "placement": {"idbfs": _placement_outer},
    "pruned": {"idbfs": _pruned_outer, "push_search": _pruned_in_search},
    "subgoal": {"idbfs": 7, "push_search": 1},
    "queued": {"idbfs": 8, "push_search": _queued_in_search},
    "level": {"idbfs": 8, "push_search": 3},
    "expand": {"idbfs": 8, "push_search": 3},
    "push": {"idbfs": 8, "push_search": 9},
    "blocker": {"idbfs": 8, "push_search": 10},
    "solved": {"idbfs": 8, "push_search": 13},
    "subgoal_failed": {"idbfs": 9, "push_search": 16},
    "plan": {"idbfs": _plan_outer},
}


def line_of(event: Event, listing: str) -> int | None:
    """The line of ``listing`` that ``event`` executes, from :data:`EVENT_LINES`.

    Parameters
    ----------
    event
        A trace event.
    listing
        A key of :data:`LISTINGS`.

    Returns
    -------
    int or None
        1-based; None when the event is no step of that listing (or its kind is unknown).

    Examples
    --------
    >>> from namo_edu.events import Pruned, TaskQueued
    >>> line_of(Pruned(placement=3, reason="the path overlaps shelf1, which cannot be pushed",
    ...                rule="fixed-object"), "idbfs")
    6
    >>> line_of(TaskQueued(node=5, object="o13", level=2, position=0), "push_search")
    11
    """
    rule = EVENT_LINES.get(event.kind, {}).get(listing)
    if rule is None:
        return None
    line = rule if isinstance(rule, int) else rule(event.data)
    if line is not None and not 1 <= line <= len(LISTINGS[listing]):
        raise ValueError(f"EVENT_LINES[{event.kind!r}][{listing!r}]: line {line} is not in the listing")
    return line


def event_lines(event: Event) -> dict[str, int]:
    """Every listing's line that ``event`` executes (only the listings it has one in).

    Parameters
    ----------
    event
        A trace event.

    Returns
    -------
    dict
        Listing key → line (1-based).
    """
    out = {}
    for key in EVENT_LINES.get(event.kind, {}):
        line = line_of(event, key)
        if line is not None:
            out[key] = line
    return out


def lines_in(listings: Sequence[Listing], event: Event) -> tuple[int | None, ...]:
    """The line ``event`` executes in each of ``listings`` (outermost first), None where it has none.

    Parameters
    ----------
    listings
        The listings shown, the caller before the callee (e.g. ``IDBFS, PUSH_SEARCH``).
    event
        A trace event.

    Returns
    -------
    tuple
        One entry per listing; the last that is not None is the line executed (see
        :func:`executed`), the ones before it the calls it runs in.
    """
    return tuple(line_of(event, x.key) for x in listings)


def executed(lines: Sequence[int | None]) -> int | None:
    """Which listing holds the line executed: the innermost (last) one with a line.

    Parameters
    ----------
    lines
        One line (or None) per listing, outermost first, as :func:`lines_in` gives.

    Returns
    -------
    int or None
        An index into ``lines``; None when no listing has a line.

    Examples
    --------
    >>> executed((8, None, 9)), executed((2, 8, None)), executed((None, None))
    (2, 1, None)
    """
    for i in range(len(lines) - 1, -1, -1):
        if lines[i] is not None:
            return i
    return None


def _indent(line: str) -> tuple[int, str]:
    text = line.lstrip(" ")
    return (len(line) - len(text)) // 2, text


#: The marker of the line executed and of a call it runs in (shown as text, not colour only).
MARK_CURRENT, MARK_CALLER = "▶", "▷"


def listing_text(listing: Listing, line: int | None = None, caller: bool = False) -> str:
    """The listing as plain text, numbered, with ``▶`` before the line executed (``▷``: a call).

    Parameters
    ----------
    listing
        A listing.
    line
        The line to mark (1-based), or None.
    caller
        Mark it as a call the executed line runs in (``▷``) rather than as executed (``▶``).

    Returns
    -------
    str
        The signature, then one line per line of pseudocode.
    """
    out = [listing.signature]
    for i, text in enumerate(listing.lines, 1):
        mark = (MARK_CALLER if caller else MARK_CURRENT) if i == line else " "
        level, body = _indent(text)
        out.append(f"{mark} {i:2d} {'  ' * (level + 1)}{body}")
    return "\n".join(out)


#: Styles of :func:`listing_html` (and of the offline player's copy of it): the executed line
#: bold on yellow with ▶, a call it runs in on pale yellow with ▷; text stays black there.
CSS = """
.namo-code { font-size: 12px; line-height: 1.35; }
.namo-code .namo-listing { margin: 0 0 6px; }
.namo-code .namo-listing-title { font-weight: 600; font-family: sans-serif; }
.namo-code .namo-signature { font-family: monospace; font-style: italic; padding-left: 3.2em; }
.namo-code ol { list-style: none; margin: 2px 0 0; padding: 0; font-family: monospace; }
.namo-code li { display: flex; margin: 0; padding: 0 4px 0 0; border-radius: 2px; }
.namo-code li .namo-mark { flex: 0 0 1.2em; text-align: center; }
.namo-code li .namo-num { flex: 0 0 1.5em; text-align: right; padding-right: 0.5em; opacity: 0.75; }
.namo-code li .namo-text { flex: 1 1 auto; white-space: pre-wrap; }
.namo-code li.namo-current { background: #F0E442; color: #000; font-weight: 700; }
.namo-code li.namo-current .namo-num { opacity: 1; }
.namo-code li.namo-caller { background: #FBF5C8; color: #000; text-decoration: underline dotted; }
"""


def listing_html(listings: Sequence[Listing], lines: Sequence[int | None] | None = None) -> str:
    """The listings as HTML, one numbered list each, the current line highlighted.

    The line executed (the innermost listing's, see :func:`executed`) gets the marker ``▶``,
    bold text on a yellow background and ``aria-current="step"``; the line of each listing
    before it (the call it runs in) gets ``▷`` on pale yellow, dotted underline. Styles:
    :data:`CSS`; classes ``namo-code``, ``namo-listing``, ``namo-current``, ``namo-caller``.

    Parameters
    ----------
    listings
        The listings, outermost first.
    lines
        One line (1-based, or None) per listing; None: nothing highlighted.

    Returns
    -------
    str
        A ``<div class="namo-code">``.

    Examples
    --------
    >>> page = listing_html([IDBFS, PUSH_SEARCH], (8, 9))
    >>> page.count('class="namo-current"'), page.count('class="namo-caller"')
    (1, 1)
    """
    marks = list(lines) if lines is not None else [None] * len(listings)
    inner = executed(marks)
    parts = ['<div class="namo-code">']
    for j, listing in enumerate(listings):
        parts.append(f'<div class="namo-listing" data-listing="{html.escape(listing.key)}">'
                     f'<div class="namo-listing-title">{html.escape(listing.title)}</div>'
                     f'<div class="namo-signature">{html.escape(listing.signature)}</div><ol>')
        for i, text in enumerate(listing.lines, 1):
            level, body = _indent(text)
            state, mark = "", " "
            if marks[j] == i:
                state, mark = (("namo-current", MARK_CURRENT) if j == inner else ("namo-caller", MARK_CALLER))
            cls = f' class="{state}"' if state else ""
            current = ' aria-current="step"' if state == "namo-current" else ""
            parts.append(f'<li{cls}{current} data-line="{i}"><span class="namo-mark" aria-hidden="true">'
                         f'{mark}</span><span class="namo-num">{i}</span><span class="namo-text" '
                         f'style="padding-left:{2 * level}ch">{html.escape(body)}</span></li>')
        parts.append("</ol></div>")
    parts.append("</div>")
    return "".join(parts)
