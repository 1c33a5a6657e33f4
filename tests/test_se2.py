"""The SE(2) helpers (``namo_edu.se2``): heading wrap, the metric, interpolation, and that the
package writes each of them once."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from namo_edu import placement, scenarios, se2, validate

PACKAGE = Path(se2.__file__).parent


def old_wrap(a: float) -> float:
    """The formula the package wrote eight times before se2 (rrt.py, validate.py, the widget)."""
    return (a + math.pi) % (2 * math.pi) - math.pi


def angle_grid() -> np.ndarray:
    """Angles from −20 to 20 rad, every multiple of π from −6π to 6π and their neighbours."""
    k = np.arange(-6, 7) * math.pi
    return np.concatenate([np.linspace(-20.0, 20.0, 4001), k, np.nextafter(k, np.inf),
                           np.nextafter(k, -np.inf)])


def test_wrap_maps_a_grid_of_angles_into_minus_pi_to_pi_as_the_old_formula_did() -> None:
    a = angle_grid()
    w = se2.wrap(a)
    assert w.shape == a.shape and w.dtype == np.float64
    # [−π, π): π itself maps to −π; the one angle just below −π rounds to π, as it always did
    assert ((w >= -math.pi) & (w <= math.pi)).all()
    assert a[w == math.pi].tolist() == [float(np.nextafter(-math.pi, -np.inf))]
    assert np.array_equal(w, [old_wrap(float(x)) for x in a])  # the very same floats
    assert [se2.wrap(float(x)) for x in a] == w.tolist()  # a number wraps as an array entry does
    assert np.allclose(np.cos(w), np.cos(a), atol=1e-12) and np.allclose(np.sin(w), np.sin(a), atol=1e-12)
    assert se2.wrap(math.pi) == -math.pi and se2.wrap(-math.pi) == -math.pi and se2.wrap(0.0) == 0.0
    assert isinstance(se2.wrap(1.0), float)


def test_wrap_of_a_long_array_of_heading_differences_is_the_old_formula_bit_for_bit() -> None:
    # Heading differences of two wrapped angles lie in (−2π, 2π): an array this long takes
    # wrap's comparison path, which must give the very floats of the % formula.
    rng = np.random.default_rng(3)
    k = np.array([-1.5, -1.0, -0.5, 0.0, 0.5, 1.0, 1.5]) * 2 * math.pi
    special = np.concatenate([k, np.nextafter(k, np.inf), np.nextafter(k, -np.inf)])
    a = np.concatenate([rng.uniform(-math.pi, math.pi, 6000) - rng.uniform(-math.pi, math.pi, 6000),
                        special[(special > -2 * math.pi) & (special < 2 * math.pi)]])
    assert len(a) >= se2._FAST_WRAP
    w = se2.wrap(a)
    assert np.array_equal(w.view(np.int64), np.array([old_wrap(float(x)) for x in a]).view(np.int64))
    assert se2.wrap(a[:6000].reshape(-1, 2)).shape == (3000, 2)


@settings(max_examples=200, deadline=None)
@given(st.lists(st.floats(-100.0, 100.0), min_size=6, max_size=6), st.floats(0.1, 5.0))
def test_the_metric_is_symmetric_and_turns_the_short_way(xs: list[float], w: float) -> None:
    a, b = np.array(xs[:3]), np.array(xs[3:])
    d = se2.distance(a, b, w)
    assert math.isclose(d, se2.distance(b, a, w), rel_tol=1e-9, abs_tol=1e-9)
    dth = abs(se2.wrap(b[2] - a[2]))
    assert dth <= math.pi
    assert math.isclose(d, math.sqrt((b[0] - a[0]) ** 2 + (b[1] - a[1]) ** 2 + (w * dth) ** 2),
                        rel_tol=1e-9, abs_tol=1e-9)
    assert math.isclose(float(se2.squared_distances(a[None, :], b, w)[0]), d * d, rel_tol=1e-9, abs_tol=1e-9)


@settings(max_examples=100, deadline=None)
@given(st.lists(st.floats(-10.0, 10.0), min_size=6, max_size=6), st.floats(0.05, 1.0))
def test_interpolate_joins_the_poses_in_steps_at_most_the_resolution(xs: list[float], res: float) -> None:
    a, b = np.array(xs[:3]), np.array(xs[3:])
    poses = se2.interpolate(a, b, 2.0, res)
    assert np.allclose(poses[0, :2], a[:2]) and np.allclose(poses[-1, :2], b[:2])
    assert math.isclose(math.cos(poses[-1, 2]), math.cos(b[2]), abs_tol=1e-9)
    steps = [se2.distance(p, q, 2.0) for p, q in zip(poses, poses[1:], strict=False)]
    assert max(steps) <= res + 1e-9
    assert math.isclose(sum(steps), se2.distance(a, b, 2.0), rel_tol=1e-6, abs_tol=1e-9)


def test_interpolate_many_is_interpolate_of_each_pair_bit_for_bit() -> None:
    """The shortcut's probes: many edges made at once, each pose as one edge at a time makes it."""
    rng = np.random.default_rng(3)
    for stride in (1, 3, 8):
        a, b = (rng.uniform([0.0, 0.0, -math.pi], [19.0, 38.0, math.pi], (40, 3)) for _ in range(2))
        b[:5] = a[:5] + rng.uniform(-0.01, 0.01, (5, 3))  # edges shorter than one step
        b[5] = a[5]  # no edge at all
        poses, starts, steps = se2.interpolate_many(a, b, 2.25, 0.1, stride)
        runs = np.split(poses, starts[1:])
        for k in range(40):
            one = se2.interpolate(a[k], b[k], 2.25, 0.1)
            assert runs[k].tobytes() == one[::stride].tobytes()
            assert steps[k] == len(one) - 1 == max(1, math.ceil(se2.distance(a[k], b[k], 2.25) / 0.1))
        assert steps[5] == 1 and len(runs[5]) == (2 if stride == 1 else 1)  # a pose to itself: one step


def test_the_zone_width_is_written_once() -> None:
    assert se2.ZONE == 2.0
    assert scenarios.ZONE is se2.ZONE and placement.ZONE is se2.ZONE and validate.ZONE is se2.ZONE


def test_no_module_but_se2_wraps_angles_itself() -> None:
    """The wrap formula and its atan2(sin, cos) cousin live in se2 only (issue #12: no code twice)."""
    written = re.compile(r"%\s*\(2 \* (math|np)\.pi\)|%\s*math\.tau|atan2\((math|np)\.sin\(")
    places = [f"{p.relative_to(PACKAGE)}:{i}" for p in sorted(PACKAGE.rglob("*.py")) if p.name != "se2.py"
              for i, line in enumerate(p.read_text(encoding="utf-8").splitlines(), 1) if written.search(line)]
    assert places == []
