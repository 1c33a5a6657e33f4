"""The Chipmunk shim's two backends give the same pushes, bit for bit (issue #12).

:mod:`namo_edu._chipmunk` does the physics' fast work (stepping, reading and setting
poses, clearing the solver's hidden state between pushes) either through Chipmunk's C
functions (``pymunk._chipmunk``) or through pymunk's public API only. The same pushes are
run through a world on each: Level 1 pushes on Fig. 3's scene, Fig. 4's Level 2 chain (o13
blocked by o14; o14 pushed aside; then o13 clears the path), pushes on a paper room at
43 % clutter (blocked by another object, by a wall, cleared, capped) and a chain there,
under both contact rules. Their outcomes are compared with ``==``: status, blocking
object, objects moved, distance, every animation frame, the settled poses and the steps
taken — floats exactly equal, no tolerance.

Exact equality holds because both backends make the same Chipmunk calls in the same order,
with one difference: settling reads contact depths through ``cpArbiterGetDepth`` in the C
backend and through ``Arbiter.contact_point_set`` in the public one, two formulas for the
same depth that could round apart in the last bit; only a depth within that last bit of
``max_penetration`` could end a settle one step apart, and these pushes show it does not.

The backend is chosen when a world is built (:func:`namo_edu._chipmunk.use_pure_pymunk`), so
both run in this process; one test runs a subprocess to check the environment variable
``NAMO_EDU_PURE_PYMUNK=1``, which is read at import.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import pytest
from shapely.geometry.base import BaseGeometry

from namo_edu import Push, Scenario, WorldState, _chipmunk, scenarios
from namo_edu.model import PushOutcome
from namo_edu.physics import PhysicsSettings, World
from namo_edu.planners import path_footprint

ROOT = Path(__file__).resolve().parents[1]
UP, LEFT, RIGHT = math.pi / 2, math.pi, 0.0
pytestmark = pytest.mark.skipif(_chipmunk.CHIPMUNK is None, reason="no usable pymunk._chipmunk")

#: One step of a case: object, angle (rad), whether the straight path's footprint is the
#: region to clear, and whether it starts from the previous push's state (a chain) or the
#: initial state.
Step = tuple[str, float, bool, bool]
#: (scene name, steps, the (status, blocking object) each step must give under "chain").
CASES: dict[str, tuple[str, list[Step], list[tuple[str, str | None]]]] = {
    "fig3-level1": ("fig3", [
        ("o13", -UP, False, False), ("o13", math.pi / 4, True, False),
        ("o11", 5 * math.pi / 4, True, False), ("o11", 3 * math.pi / 4, True, False),
    ], [("blocked", "wall"), ("blocked", "o14"), ("blocked", "o12"), ("blocked", "o14")]),
    "fig4-level2-chain": ("fig4", [
        ("o13", UP, True, False), ("o14", LEFT, False, False), ("o13", UP, True, True),
        ("o14", RIGHT, False, False), ("o13", UP, True, True),
    ], [("blocked", "o14"), ("blocked", "wall"), ("cleared", None), ("blocked", "wall"),
        ("cleared", None)]),
    "room43": ("room43", [
        ("o5", UP, True, False), ("o7", RIGHT, True, False), ("o8", 3 * UP, True, False),
        ("o2", 3 * math.pi / 4, True, False), ("o12", LEFT, True, False),
    ], [("blocked", "o11"), ("blocked", "o12"), ("cleared", None), ("capped", "o7"),
        ("blocked", "o7")]),
    "room43-chain": ("room43", [
        ("o7", RIGHT, True, False), ("o12", -UP, False, True), ("o7", RIGHT, True, True),
        ("o7", RIGHT, True, False),  # from the start again: restored from a chained state
    ], []),
}


def scene_named(name: str) -> Scenario:
    """Fig. 3's and Fig. 4's scenes, and a paper room at 43 % clutter."""
    if name == "room43":
        return scenarios.paper_room(0.43, 1)
    return {"fig3": scenarios.fig3_scene, "fig4": scenarios.fig4_scene}[name]()


@contextmanager
def backend(pure: bool) -> Iterator[None]:
    """Worlds built inside use the public-API backend (``pure``) or the C one."""
    was = _chipmunk.backend()
    _chipmunk.use_pure_pymunk(pure)
    try:
        yield
    finally:
        _chipmunk.use_pure_pymunk(was is _chipmunk.PURE)


def run(scene: Scenario, settings: PhysicsSettings, steps: list[Step],
        pure: bool) -> list[tuple[PushOutcome, int]]:
    """Each step's outcome and steps taken, in a new world on the chosen backend."""
    with backend(pure):
        world = World(scene, settings)
    assert world._cp is (_chipmunk.PURE if pure else _chipmunk.CHIPMUNK)
    _, footprint = path_footprint(scene, [scene.start, scene.goal])
    state: WorldState = scene.initial_state()
    out = []
    for name, angle, clear, chained in steps:
        region: BaseGeometry | None = footprint if clear else None
        outcome = world.simulate_push(state if chained else scene.initial_state(), Push(name, angle), region)
        out.append((outcome, world.steps_taken))
        state = outcome.state
    return out


@pytest.mark.parametrize("contact", ["chain", "stop"])
@pytest.mark.parametrize("case", sorted(CASES))
def test_both_backends_give_identical_outcomes(case: str, contact: str) -> None:
    scene_name, steps, expected = CASES[case]
    scene, settings = scene_named(scene_name), PhysicsSettings(contact=contact)
    fast, pure = run(scene, settings, steps, pure=False), run(scene, settings, steps, pure=True)
    for k, ((a, n_a), (b, n_b)) in enumerate(zip(fast, pure, strict=True)):
        assert a == b, f"step {k}: {a.status}/{a.blocking} != {b.status}/{b.blocking}"
        assert n_a == n_b
        assert all(x == y for x, y in zip(a.state.poses, b.state.poses, strict=True))
    if contact == "chain" and expected:  # the pushes are the ones this test means
        assert [(o.status, o.blocking) for o, _ in fast] == expected
    assert any(o.moved for o, _ in fast)


def test_settle_is_identical_on_both_backends() -> None:
    scene = scenarios.fig4_scene()
    shoved = run(scene, PhysicsSettings(), [("o13", UP, True, False)], pure=False)[0][0].state
    results = []
    for pure in (False, True):
        with backend(pure):
            world = World(scene)
        results.append(world.settle(shoved, steps=30))
    assert results[0] == results[1]


def test_an_unusable_c_interface_falls_back_to_the_public_api(monkeypatch: pytest.MonkeyPatch) -> None:
    """A pymunk whose ``_chipmunk`` lacks a function the shim needs: no C backend."""
    assert _chipmunk._chipmunk_backend() is not None
    monkeypatch.setattr(_chipmunk, "_FUNCTIONS", (*_chipmunk._FUNCTIONS, "cpNoSuchFunction"))
    assert _chipmunk._chipmunk_backend() is None


def test_the_environment_variable_chooses_the_public_api() -> None:
    code = ("import json, math; from namo_edu import Push, scenarios, _chipmunk; "
            "from namo_edu.physics import World; s = scenarios.fig3_scene(); w = World(s); "
            "o = w.simulate_push(s.initial_state(), Push('o13', math.pi / 4)); "
            "print(json.dumps([_chipmunk.backend().name, w._cp.name, o.status, o.blocking, "
            "o.distance.hex(), [[p.x.hex(), p.y.hex(), p.theta.hex()] for p in o.state.poses]]))")
    env = {**os.environ, "NAMO_EDU_PURE_PYMUNK": "1", "PYTHONPATH": str(ROOT)}
    got = json.loads(subprocess.run([sys.executable, "-c", code], env=env, cwd=ROOT, check=True,
                                    capture_output=True, text=True).stdout)
    scene = scenarios.fig3_scene()
    o = World(scene).simulate_push(scene.initial_state(), Push("o13", math.pi / 4))
    assert got == ["pymunk", "pymunk", o.status, o.blocking, o.distance.hex(),
                   [[p.x.hex(), p.y.hex(), p.theta.hex()] for p in o.state.poses]]


def test_only_the_shim_imports_pymunks_c_bindings() -> None:
    users = sorted(p.name for p in (ROOT / "namo_edu").rglob("*.py") if "pymunk._chipmunk" in p.read_text()
                   and p.name != "_chipmunk.py")
    assert users == []
