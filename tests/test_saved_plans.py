"""The same seed and reading give the same plan as before the redesign (issue #12).

``fixtures/plans/saved.json`` holds plans on the paper rooms (every clutter level, the
default reading for every planner and the original grid for the push planners), written by
``fixtures/save_plans.py`` (the baseline at 18, 49 and 56 % only: see there) from the code
as it was before the search, the RRT and the
physics were restructured. Each is replanned here and compared field by field: success,
every push (object, angle, distance, level), the robot path, the final obstacle poses and
the number of pushes simulated. Floats are compared to 1e-9 (a JSON round trip is exact;
the bound only absorbs a reordered floating-point sum).
"""

from __future__ import annotations

import importlib.util
import json
import math
from pathlib import Path
from typing import Any

import pytest

from namo_edu import readings

FIXTURES = Path(__file__).parent / "fixtures"
SAVED = json.loads((FIXTURES / "plans" / "saved.json").read_text())
_spec = importlib.util.spec_from_file_location("save_plans", FIXTURES / "save_plans.py")
assert _spec is not None and _spec.loader is not None
save_plans = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(save_plans)
READINGS = {r.name: r for r in (readings.DEFAULT, readings.ORIGINAL)}


def _same(a: Any, b: Any, where: str) -> str | None:
    """The first place where ``a`` and ``b`` differ, or None."""
    if isinstance(a, float) or isinstance(b, float):
        ok = isinstance(a, (int, float)) and isinstance(b, (int, float)) and math.isclose(a, b, abs_tol=1e-9)
        return None if ok else f"{where}: {a!r} != {b!r}"
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            return f"{where}: {len(a)} items != {len(b)}"
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            if (d := _same(x, y, f"{where}[{i}]")) is not None:
                return d
        return None
    if isinstance(a, dict) and isinstance(b, dict):
        if sorted(a) != sorted(b):
            return f"{where}: keys {sorted(a)} != {sorted(b)}"
        for k in a:
            if (d := _same(a[k], b[k], f"{where}.{k}")) is not None:
                return d
        return None
    return None if a == b else f"{where}: {a!r} != {b!r}"


@pytest.mark.parametrize("saved", SAVED, ids=lambda e: f"{e['reading']}-{e['planner']}-{e['clutter']}")
def test_the_plan_is_the_one_saved_before_the_redesign(saved: dict[str, Any]) -> None:
    # The same function that wrote the fixture replans the case now.
    now = save_plans.entry(READINGS[saved["reading"]], saved["planner"], saved["clutter"], saved["seed"])
    assert _same(now, saved, "plan") is None, _same(now, saved, "plan")


def test_the_saved_plans_cover_every_level_and_planner() -> None:
    levels = {e["clutter"] for e in SAVED}
    assert levels == {18, 37, 43, 49, 56}
    assert {(e["reading"], e["planner"]) for e in SAVED} == {
        (r, p) for r in READINGS for p in ("straight", "mincol")} | {(readings.DEFAULT.name, "rrt")}
    # Failures are saved too: the default room at 56 % has no mincol plan within IDBFS depth 3.
    failed = sorted((e["reading"], e["planner"], e["clutter"]) for e in SAVED if not e["success"])
    assert failed == [(readings.DEFAULT.name, "mincol", 56), (readings.DEFAULT.name, "rrt", 49),
                      (readings.DEFAULT.name, "rrt", 56)]
