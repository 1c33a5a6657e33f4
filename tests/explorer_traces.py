"""Traces the explorer tests step through: committed fixtures, loaded once per test session.

The narration, view and widget tests read traces only, so they step through saved traces
(``tests/fixtures/*.json``) rather than traces planned live: a change in a planner then
breaks the planner's tests, not those of the explorers. The straight-line fixtures are
still exactly what the planner produces (``tests/test_trace_offline.py`` checks it); the
``mincol`` one was recorded before RRT-Connect checked whole stretches in one call and
before IDBFS reused its candidate paths across depths (issue #14), and stays as it was
(only loaded and saved again once, which gave its prunes their ``rule`` field).
The traces are shared between test modules: a test must never modify one.
"""

from __future__ import annotations

from functools import cache
from pathlib import Path

from namo_edu.trace import SearchTrace

FIXTURES = Path(__file__).resolve().parent / "fixtures"

#: The small ``mincol`` run of the fixture: two RRT paths per IDBFS depth, Level 1 only (no plan).
MINCOL_OPTIONS = {"samples": 2, "max_level": 1}


@cache
def fig4_trace() -> SearchTrace:
    """Fig. 4, ``straight``, seed 0: o14 at 0° (Level 2), then o13 at 90° (Level 2 retry)."""
    return SearchTrace.load(FIXTURES / "fig4_straight_seed0.json")


@cache
def fig3_trace() -> SearchTrace:
    """Fig. 3, ``straight``, seed 0: o13 at 60°, then o11 at 240°, both Level 1."""
    return SearchTrace.load(FIXTURES / "fig3_straight_seed0.json")


@cache
def mincol_trace() -> SearchTrace:
    """Fig. 3, ``mincol``, seed 0, :data:`MINCOL_OPTIONS`: 21 RRT attempts, no plan."""
    return SearchTrace.load(FIXTURES / "fig3_mincol_seed0_samples2_level1.json")
