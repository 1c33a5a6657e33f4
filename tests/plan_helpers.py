"""Helpers shared by the planner tests."""

from __future__ import annotations

from typing import Any

from namo_edu.planners import PlanResult, plan_to_dict

#: Wall-clock fields of a plan file: they cannot repeat from one run to the next.
CLOCK_FIELDS = ("time_s", "physics_time_s")


def timeless(result: PlanResult) -> dict[str, Any]:
    """The plan file without its wall-clock fields, for same-seed comparisons."""
    d = plan_to_dict(result)
    d["stats"] = {k: v for k, v in d["stats"].items() if k not in CLOCK_FIELDS}
    return d
