"""The three planners on one room, side by side, and what the push search's prunes saved.

The paper's complexity argument (Sec. III): with ``n`` objects and ``g`` push directions an
exhaustive search tree branches ``n·g`` ways at every level, so a plan of ``n`` pushes sits
among ``(ng)^n`` nodes — ``10^20`` for ``n = g = 10``. The means-end search of Sec. IV-B
expands only objects that block, and prunes the rest; :func:`search_effort` counts, from a
trace alone, how many pushes a run simulated and what each rule spared it.

Everything here is a pure function of planner results or traces: the
:class:`namo_edu.widgets.Compare` widget and notebook ``10_side_by_side`` show it.

Examples
--------
>>> exhaustive_nodes(10, 10) == 10**20
True
>>> exhaustive_nodes(3, 24)
373248
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass

from .events import Event
from .planners import PlanResult
from .tables import SUMMARY_HEADER, summarize
from .trace import SearchTrace

#: Each rule a ``pruned`` event names (:data:`namo_edu.events.PRUNE_RULES`) → its name in
#: the comparison, and what one prune spares: ``"push"`` (one direction not simulated),
#: ``"expansion"`` (a task not expanded: up to ``g`` pushes) or ``"sample"`` (a footprint
#: sample dropped before any search: not counted). An event with no rule, or one this
#: version does not know, counts as "other".
PRUNE_RULES: dict[str, tuple[str, str]] = {
    "duplicate": ("duplicate expansion", "expansion"),
    "cannot-clear": ("direction cannot clear", "push"),
    "k-pushes": ("k pushes per object", "expansion"),
    "already-out": ("already out of its region", "expansion"),
    "fixed-object": ("footprint on a fixed object", "sample"),
    "path-blocked": ("path blocked after the pushes", "sample"),
}
_SPARES = dict(PRUNE_RULES.values())


def exhaustive_nodes(n: int, g: int) -> int:
    """Nodes of the exhaustive search tree of Sec. III: ``(ng)^n``, exactly.

    Parameters
    ----------
    n
        Objects (each pushed at most once).
    g
        Push directions.

    Returns
    -------
    int
        ``(n·g)**n``.
    """
    return int((n * g) ** n)


def prune_rule(event: Event) -> str:
    """The name of the rule a ``pruned`` event names (its ``rule``; see :data:`PRUNE_RULES`).

    Parameters
    ----------
    event
        A ``pruned`` event of a trace.

    Returns
    -------
    str
        The rule's name here, or ``"other"``.

    Examples
    --------
    >>> from namo_edu.events import Pruned
    >>> prune_rule(Pruned(3, "o3", reason="o3 has used its 2 pushes", rule="k-pushes"))
    'k pushes per object'
    """
    named = PRUNE_RULES.get(str(event.data.get("rule")))
    return named[0] if named is not None else "other"


@dataclass(frozen=True)
class SearchEffort:
    """What a push search did, counted from its trace.

    Parameters
    ----------
    simulated
        Pushes simulated (cache hits not counted).
    cached
        Pushes answered from the push cache (the same push from the same state).
    expansions
        Tasks expanded (an object to push out of a region).
    pruned
        Rule → how many times it pruned (see :data:`PRUNE_RULES`).
    directions
        ``g``, the push directions per expansion.
    """

    simulated: int
    cached: int
    expansions: int
    pruned: dict[str, int]
    directions: int

    def spared_at_most(self) -> int:
        """Pushes the prunes spared, at most: one per direction prune, ``g`` per task prune.

        A dropped footprint sample is not counted: what its search would have cost is unknown.

        Returns
        -------
        int
        """
        per = {"push": 1, "expansion": self.directions}
        return sum(c * per.get(_SPARES.get(rule, ""), 0) for rule, c in self.pruned.items())


def search_effort(trace: SearchTrace, directions: int = 24) -> SearchEffort:
    """Count a search's pushes, expansions and prunes from its trace (Sec. IV-B).

    Parameters
    ----------
    trace
        A push planner's trace (``straight`` or ``mincol``); a baseline's has none of them.
    directions
        ``g``: the push directions of the run (the paper's 24).

    Returns
    -------
    SearchEffort
    """
    pushes = [e for e in trace.events if e.kind == "push"]
    cached = sum(1 for e in pushes if e.data.get("cached"))
    pruned = Counter(prune_rule(e) for e in trace.events if e.kind == "pruned")
    expansions = sum(1 for e in trace.events if e.kind == "expand")
    return SearchEffort(len(pushes) - cached, cached, expansions, dict(sorted(pruned.items())), directions)


def comparison_markdown(results: Sequence[PlanResult]) -> str:
    """A Markdown table of planners on one room: plan, pushes, pushes simulated, time, footprint.

    Parameters
    ----------
    results
        The planners' results on the same room.

    Returns
    -------
    str
    """
    lines = ["| " + " | ".join(SUMMARY_HEADER) + " |", "|---|---|---:|---:|---:|---:|---|"]
    lines += ["| " + " | ".join(summarize(r).cells()) + " |" for r in results]
    return "\n".join(lines)


def effort_markdown(results: Sequence[PlanResult], directions: int = 24) -> str:
    """A Markdown table of each push planner's search effort beside the exhaustive tree.

    The exhaustive figure is ``(ng)^n`` with ``n`` the objects in the room and ``g`` the
    push directions (Sec. III); the prunes' savings are upper bounds (see
    :meth:`SearchEffort.spared_at_most`).

    Parameters
    ----------
    results
        The planners' results on the same room (the baseline's row is left out).
    directions
        ``g``.

    Returns
    -------
    str
    """
    lines = ["| planner | pushes simulated | cached | expansions | pruned (rule: times) "
             "| pushes spared (at most) | exhaustive (ng)^n |", "|---|---:|---:|---:|---|---:|---:|"]
    for r in results:
        if r.planner == "rrt":
            continue
        e = search_effort(r.trace, directions)
        n = sum(1 for o in r.scenario.obstacles if o.movable)
        rules = "; ".join(f"{rule}: {c}" for rule, c in e.pruned.items()) or "—"
        lines.append(f"| {r.planner} | {e.simulated} | {e.cached} | {e.expansions} | {rules} "
                     f"| {e.spared_at_most()} | {exhaustive_nodes(n, directions):.2e} |")
    return "\n".join(lines)
