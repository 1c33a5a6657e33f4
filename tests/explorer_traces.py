"""Traces the explorer tests step through, each planned once per test session.

The traces are shared between test modules (``test_narration``, ``test_widgets``,
``test_trace_offline``): a test must never modify one.
"""

from __future__ import annotations

from functools import cache

from namo_edu.planners import plan
from namo_edu.scenarios import fig3_scene, fig4_scene
from namo_edu.trace import SearchTrace

#: The small ``mincol`` run: two RRT paths per IDBFS depth, Level 1 only (no plan).
MINCOL_OPTIONS = {"samples": 2, "max_level": 1}


@cache
def fig4_trace() -> SearchTrace:
    """Fig. 4, ``straight``, seed 0: o14 at 0° (Level 2), then o13 at 90° (Level 2 retry)."""
    return plan(fig4_scene(), "straight", seed=0).trace


@cache
def fig3_trace() -> SearchTrace:
    """Fig. 3, ``straight``, seed 0: o13 at 60°, then o11 at 240°, both Level 1."""
    return plan(fig3_scene(), "straight", seed=0).trace


@cache
def mincol_trace() -> SearchTrace:
    """Fig. 3, ``mincol``, seed 0, :data:`MINCOL_OPTIONS`: 21 RRT attempts, no plan."""
    return plan(fig3_scene(), "mincol", seed=0, **MINCOL_OPTIONS).trace
