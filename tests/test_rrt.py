"""RRT-Connect in SE(2) and the shrinking loop (paper Sec. IV-A)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from numpy.typing import NDArray

from namo_edu import Obstacle, Pose, Scenario, scenarios, se2
from namo_edu.geometry import CollisionChecker
from namo_edu.polygon import rectangle
from namo_edu.rrt import (
    RRTResult,
    Stretch,
    Tree,
    interpolate,
    plan_path,
    se2_extend_fn,
    shrink_scales,
    shrinking_rrt,
    wrap,
)

RES = 0.1


def checker_fn(scene: Scenario, scale: float = 1.0, margin: float = 0.0):  # type: ignore[no-untyped-def]
    """The body scaled by ``scale``, then ``margin`` cm thinner on every side."""
    ch = CollisionChecker(scene, scene.initial_state())
    r = scene.robot
    return lambda q: ch.collides(q, r.length * scale - 2 * margin, r.width * scale - 2 * margin)


def assert_valid_path(path: tuple[Pose, ...], start: Pose, goal: Pose, collision_fn, w: float) -> None:  # type: ignore[no-untyped-def]
    assert path[0] == start and path[-1] == goal
    for a, b in zip(path, path[1:], strict=False):
        edge = interpolate(np.array(a.as_list()), np.array(b.as_list()), w, RES)
        assert not collision_fn(edge).any()


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 10_000), clutter=st.sampled_from([0.1, 0.18]), scale=st.sampled_from([0.3, 0.6]))
def test_every_rrt_path_joins_start_to_goal_with_collision_free_edges(
    seed: int, clutter: float, scale: float
) -> None:
    scene = scenarios.paper_room(clutter, seed % 50, layout="grid")
    col = checker_fn(scene, scale)
    rng = np.random.default_rng(seed)
    starts = [scene.start, scene.goal]
    if col(np.array([p.as_list() for p in starts])).any():
        return  # the start or goal collides at this scale: nothing to plan
    w = scene.robot.length / 2
    res = plan_path(scene.start, scene.goal, collision_fn=col, bounds=scene.room, rng=rng, weight=w,
                    resolution=RES, max_iterations=4000, time_limit=20, shortcut=50)
    assert res.success, res.reason
    # The planner checked each edge at poses RES apart, not these (an edge of length
    # 1.0000000000000016 gets 11 steps here, 10 there): between two free poses RES apart a body
    # point moves about RES at most, so the body, RES thinner on every side, misses everything.
    assert_valid_path(res.path, scene.start, scene.goal, checker_fn(scene, scale, margin=RES), w)


def test_a_scene_with_no_path_fails_inside_the_budget() -> None:
    wall = Obstacle("wall", rectangle(Pose(9.5, 5.0), 1.0, 10.0), movable=False)  # splits the room
    scene = Scenario("split", (0.0, 0.0, 19.0, 10.0), (wall,), Pose(2.0, 5.0, 0.0), Pose(17.0, 5.0, 0.0))
    col = checker_fn(scene, 0.2)
    res = plan_path(scene.start, scene.goal, collision_fn=col, bounds=scene.room,
                    rng=np.random.default_rng(0), weight=0.45, max_iterations=300, time_limit=5.0)
    assert not res.success and res.reason == "no path within 300 iterations"
    res = plan_path(scene.start, scene.goal, collision_fn=col, bounds=scene.room,
                    rng=np.random.default_rng(0), weight=0.45, max_iterations=10**9, time_limit=0.3)
    assert not res.success and res.reason == "time limit of 0.3 s reached"
    assert res.time_s < 0.3 + 0.5


def test_start_in_collision_is_reported() -> None:
    scene = scenarios.fig4_scene()
    col = checker_fn(scene)
    bad = Pose(9.5, 2.35, 0.0)  # inside o13
    res = plan_path(bad, scene.goal, collision_fn=col, bounds=scene.room, rng=np.random.default_rng(0))
    assert (res.success, res.reason) == (False, "the start pose is in collision")


@pytest.mark.parametrize("how", ["start", "goal", "time"])
def test_a_run_that_ends_before_its_first_sample_leaves_the_generator_untouched(how: str) -> None:
    """The ends are checked with the first batch of samples, drawn ahead: a run that stops
    before iteration 1 (an end in collision, no time) draws nothing from the caller's generator,
    so the next shrink step starts from the same numbers."""
    scene = scenarios.fig4_scene()
    bad = Pose(9.5, 2.35, 0.0)  # inside o13
    start, goal = (bad, scene.goal) if how == "start" else (scene.start, bad) if how == "goal" else (
        scene.start, scene.goal)
    rng = np.random.default_rng(5)
    res = plan_path(start, goal, collision_fn=checker_fn(scene, 0.5), bounds=scene.room, rng=rng,
                    time_limit=-1.0 if how == "time" else 10.0)
    reason = "time limit of -1 s reached" if how == "time" else f"the {how} pose is in collision"
    assert (res.success, res.reason, res.iterations, res.collision_checks) == (False, reason, 0, 2)
    assert rng.bit_generator.state == np.random.default_rng(5).bit_generator.state


def test_same_seed_same_path() -> None:
    scene = scenarios.paper_room(0.18, 3, layout="grid")
    col = checker_fn(scene, 0.7)
    kw = dict(collision_fn=col, bounds=scene.room, weight=2.25, max_iterations=3000, shortcut=30)
    a = plan_path(scene.start, scene.goal, rng=np.random.default_rng(7), **kw)  # type: ignore[arg-type]
    b = plan_path(scene.start, scene.goal, rng=np.random.default_rng(7), **kw)  # type: ignore[arg-type]
    assert a.success and a.path == b.path and a.iterations == b.iterations
    assert np.array_equal(a.start_tree.q[: a.start_tree.n], b.start_tree.q[: b.start_tree.n])


def test_the_shrink_ladder_scales_area_by_point_nine() -> None:
    scales = shrink_scales()
    areas = [s * s for s in scales[:-1]]
    assert areas[0] == 1.0 and scales[-1] == 0.0
    assert all(a2 / a1 == pytest.approx(0.9) for a1, a2 in zip(areas, areas[1:], strict=False))
    assert areas[-1] >= 0.05 > areas[-1] * 0.9


def test_shrinking_finds_a_path_for_a_smaller_body_and_records_every_rung() -> None:
    # A gap 2 cm wide: the full body (2.25 wide) cannot pass, a body at 0.81 area (2.02) neither.
    top = Obstacle("top", ((9.0, 6.0), (10.0, 6.0), (10.0, 10.0), (9.0, 10.0)), movable=False)
    bottom = Obstacle("bottom", ((9.0, 0.0), (10.0, 0.0), (10.0, 4.0), (9.0, 4.0)), movable=False)
    scene = Scenario("gap", (0.0, 0.0, 19.0, 10.0), (top, bottom), Pose(2.0, 5.0, 0.0), Pose(17.0, 5.0, 0.0))
    ch = CollisionChecker(scene, scene.initial_state())
    r = scene.robot
    res = shrinking_rrt(scene.start, scene.goal,
                        collision_fn_for=lambda s: (lambda q: ch.collides(q, r.length * s, r.width * s)),
                        bounds=scene.room, rng=np.random.default_rng(1), weight=2.25,
                        max_iterations=1500, time_limit=3.0)
    assert res.success
    assert r.width * res.scale < 2.0  # only a body narrower than the gap gets through
    assert [a.scale for a in res.attempts] == shrink_scales()[: len(res.attempts)]
    assert all(not a.result.success for a in res.attempts[:-1]) and res.attempts[-1].result.success
    assert res.attempts[0].area_ratio == 1.0


def test_tree_grows_in_blocks_and_finds_its_nearest_node() -> None:
    tree = Tree(np.zeros(3), capacity=2)
    for k in range(1, 10):
        tree.add(np.array([float(k), 0.0, 0.0]), k - 1)
    assert tree.n == 10 and tree.q.shape[0] == 16
    assert tree.nearest(np.array([6.4, 0.3, 0.0]), 1.0) == 6
    assert [q[0] for q in tree.branch(4)] == [0.0, 1.0, 2.0, 3.0, 4.0]
    assert float(wrap(3 * math.pi)) == pytest.approx(-math.pi)


# ------------------------------------------------- RRT-Connect with the caller's own fns
# A toy 2D world the planner knows only through the four callables: a 10 × 10 room split at
# x ∈ [4.5, 5.5] by a wall with one gap; poses (x, y, 0), the heading never used.


def wall_fn(gap: tuple[float, float]):  # type: ignore[no-untyped-def]
    """``collision_fn``: True inside the wall, but for the gap ``y ∈ gap``."""
    lo, hi = gap

    def collides(q: NDArray[np.float64]) -> NDArray[np.bool_]:
        x, y = q[:, 0], q[:, 1]
        return np.asarray((x >= 4.5) & (x <= 5.5) & ~((y > lo) & (y < hi)))

    return collides


class ToyFns:
    """``sample_fn``, ``distance_fn`` and ``extend_fn`` of the toy world, recording their calls."""

    def __init__(self, rng: np.random.Generator, step: float = 1.0, resolution: float = 0.1) -> None:
        self.rng, self.step, self.resolution = rng, step, resolution
        self.samples = 0
        self.roots: list[tuple[float, float]] = []  # the root of the tree each nearest search looks at

    def sample(self) -> NDArray[np.float64]:
        self.samples += 1
        return np.array([*(10.0 * self.rng.random(2)), 0.0])

    def distance(self, nodes: NDArray[np.float64], q: NDArray[np.float64]) -> NDArray[np.float64]:
        self.roots.append((float(nodes[0, 0]), float(nodes[0, 1])))
        return np.asarray(np.hypot(nodes[:, 0] - q[0], nodes[:, 1] - q[1]))

    def extend(self, near: NDArray[np.float64], q: NDArray[np.float64], max_edges: int) -> Stretch:
        """Straight 2D edges of ``step``, their poses ``resolution`` apart."""
        length = float(np.hypot(*(q - near)[:2]))
        edges = max(1, math.ceil(length / self.step))
        reaches = max_edges == 0 or edges <= max_edges
        edges = edges if reaches else max_edges
        ends = [min(1.0, (e + 1) * self.step / length) if length else 1.0 for e in range(edges)]
        per = max(1, math.ceil(self.step / self.resolution))
        t = np.concatenate([np.linspace(a, b, per + 1)[1:] for a, b in zip([0.0, *ends], ends, strict=False)])
        nodes = near + np.array(ends)[:, None] * (q - near)
        return Stretch(nodes, near + t[:, None] * (q - near), per, reaches)


START, GOAL = Pose(1.0, 5.0), Pose(9.0, 5.0)


def toy_plan(gap: tuple[float, float], seed: int, step: float = 1.0) -> tuple[RRTResult, ToyFns]:
    fns = ToyFns(np.random.default_rng(seed), step)
    res = plan_path(START, GOAL, collision_fn=wall_fn(gap), rng=np.random.default_rng(seed),
                    sample_fn=fns.sample, distance_fn=fns.distance, extend_fn=fns.extend,
                    max_iterations=5000)
    return res, fns


def test_the_planner_uses_the_callers_fns_and_every_edge_of_its_path_is_free() -> None:
    gap = (8.0, 9.5)
    res, fns = toy_plan(gap, 0)
    assert res.success, res.reason
    assert res.path[0] == START and res.path[-1] == GOAL
    assert fns.samples == res.iterations  # one sample per iteration
    assert len(fns.roots) == len([e for e in res.events if e[0] in ("extend", "connect")])
    collides = wall_fn(gap)
    for a, b in zip(res.path, res.path[1:], strict=False):
        t = np.linspace(0.0, 1.0, 201)[:, None]
        edge = np.array(a.as_list()) + t * (np.array(b.as_list()) - np.array(a.as_list()))
        assert not collides(edge).any(), (a, b)
    assert {p.theta for p in res.path} == {0.0}


@settings(max_examples=30, deadline=None)
@given(gap_lo=st.floats(7.0, 8.4), seed=st.integers(0, 2**16), step=st.floats(0.5, 1.0))
def test_rrt_connect_grows_both_trees_and_swaps_them_every_iteration(
    gap_lo: float, seed: int, step: float,
) -> None:
    """Kuffner & LaValle's loop: EXTEND tree A, CONNECT tree B, swap. No straight line from the
    goal to a node near the start passes the gap, so no first iteration can meet: both trees
    must take their turn at extending, and the trees swap after every iteration."""
    res, fns = toy_plan((gap_lo, gap_lo + 1.5), seed, step)
    assert res.success, res.reason
    assert res.iterations >= 2 and res.start_tree.n > 1 and res.goal_tree.n > 1
    start, goal = (START.x, START.y), (GOAL.x, GOAL.y)
    # The callbacks: per iteration a nearest search in the extending tree, then in the other.
    extending = [fns.roots[k] for k, e in enumerate(e for e in res.events if e[0] in ("extend", "connect"))
                 if e[0] == "extend"]
    assert extending == [start if i % 2 == 0 else goal for i in range(res.iterations)]
    swaps = sum(a != b for a, b in zip(extending, extending[1:], strict=False))
    assert swaps == res.iterations - 1  # a swap after every iteration but the one that met
    # The result: each tree got nodes from extending towards its own samples.
    sides = [side for kind, side in res.events if kind == "extend"]
    assert sides == [i % 2 for i in range(res.iterations)]


def test_the_default_fns_are_the_se2_ones() -> None:
    """Passing the SE(2) defaults explicitly gives the very same run as leaving them out."""
    scene = scenarios.paper_room(0.18, 2, layout="grid")
    col = checker_fn(scene, 0.6)
    kw = dict(collision_fn=col, bounds=scene.room, weight=1.35, step=0.8, max_iterations=2000)
    a = plan_path(scene.start, scene.goal, rng=np.random.default_rng(3), **kw)  # type: ignore[arg-type]
    b = plan_path(scene.start, scene.goal, rng=np.random.default_rng(3),
                  extend_fn=se2_extend_fn(1.35, 0.8, 0.1), **kw)  # type: ignore[arg-type]
    assert a.success and a.path == b.path and a.events == b.events
    assert np.array_equal(a.goal_tree.q[: a.goal_tree.n], b.goal_tree.q[: b.goal_tree.n])


def test_plan_path_without_bounds_or_sample_fn_is_misuse() -> None:
    with pytest.raises(ValueError, match="bounds"):
        plan_path(START, GOAL, collision_fn=wall_fn((8.0, 9.5)), rng=np.random.default_rng(0))


def test_rrt_wrap_and_interpolate_are_the_se2_ones() -> None:
    assert wrap is se2.wrap and interpolate is se2.interpolate


@pytest.mark.parametrize(("clutter", "seed", "scale", "found"), [
    (0.43, 2, 0.6, False), (0.43, 0, 0.3, True), (0.18, 1, 1.0, False),
    (0.37, 6, 0.5, True), (0.37, 8, 0.5, True),  # found in 2 and 3 iterations: the first batch
])
def test_extends_worked_out_ahead_change_nothing(
    clutter: float, seed: int, scale: float, found: bool, monkeypatch: pytest.MonkeyPatch,
) -> None:
    """EXTENDs worked out ahead and CONNECTs checked first edge first give the very run of the plain loop.

    Given an ``extend_fn`` (here the default's own), the planner cannot assume the default's
    stretches, so the second run is the plain loop: one iteration at a time, every stretch
    built and checked whole. Both trees, the events, the counts and the path agree.
    """
    from namo_edu import rrt

    scene = scenarios.paper_room(clutter, seed, layout="grid")
    ch = CollisionChecker(scene, scene.initial_state(), field_step=0.05)
    r = scene.robot
    length, width = r.length * scale, r.width * scale
    kw = dict(collision_fn=lambda q: ch.collides(q, length, width),
              edge_fn=lambda q, g: ch.first_hit(q, length, width, g), bounds=scene.room,
              weight=r.length / 2, max_iterations=1500, time_limit=1e9, shortcut=20)
    used = []
    ahead = rrt._Lookahead.extension
    monkeypatch.setattr(rrt._Lookahead, "extension",
                        lambda self, it: used.append(it) or ahead(self, it))  # type: ignore[func-returns-value]
    a = plan_path(scene.start, scene.goal, rng=np.random.default_rng(seed), **kw)  # type: ignore[arg-type]
    assert len(used) == a.iterations > 0
    b = plan_path(scene.start, scene.goal, rng=np.random.default_rng(seed),
                  extend_fn=se2_extend_fn(r.length / 2, 1.0, 0.1), **kw)  # type: ignore[arg-type]
    assert len(used) == a.iterations  # the plain loop looked nothing ahead
    assert (a.success, a.reason, a.iterations, a.collision_checks) == (b.success, b.reason, b.iterations,
                                                                        b.collision_checks)
    assert a.events == b.events and a.path == b.path and a.meet == b.meet
    assert a.success == found  # or it runs out of iterations
    for ta, tb in ((a.start_tree, b.start_tree), (a.goal_tree, b.goal_tree)):
        assert ta.n == tb.n
        assert np.array_equal(ta.q[: ta.n], tb.q[: tb.n])
        assert np.array_equal(ta.parent[: ta.n], tb.parent[: tb.n])


@pytest.mark.parametrize("n", [3, 4, 7, 100, 1000, 20_000])
def test_shortcut_pairs_are_generator_choice_draws_bit_for_bit(n: int) -> None:
    """The shortcut's pairs, drawn all at once: the pairs of ``choice(n, 2, replace=False)``, one
    call per pair, sorted, with the generator left in the same state (plans depend on both)."""
    from namo_edu.rrt import _pairs

    for seed in range(20):
        one, many = np.random.default_rng(seed), np.random.default_rng(seed)
        one.random(seed % 3)  # start anywhere in the stream (each k after an odd k starts mid-draw)
        many.random(seed % 3)
        for k in (1, 4, 64):
            expected = [sorted(one.choice(n, size=2, replace=False).tolist()) for _ in range(k)]
            lo, hi = _pairs(many, n, k)
            assert [[i, j] for i, j in zip(lo.tolist(), hi.tolist(), strict=True)] == expected
            assert many.bit_generator.state == one.bit_generator.state


def test_peeking_draws_the_next_block_early_and_the_same_numbers() -> None:
    """``peek`` at a block's start draws the block the next call would draw: the samples and the
    generator's state are those of the calls alone (the first lookahead batch peeks at iteration 1)."""
    from namo_edu.rrt import UniformSampleFn

    bounds = (0.0, 0.0, 19.0, 38.0)
    plain = UniformSampleFn(bounds, np.random.default_rng(3), block=4)
    peeked = UniformSampleFn(bounds, np.random.default_rng(3), block=4)
    for i in range(10):
        ahead = peeked.peek(3).copy()
        assert len(ahead) == min(3, 4 - i % 4)
        want = plain()
        assert np.array_equal(ahead[0], want) and np.array_equal(peeked(), want)
        assert peeked.rng.bit_generator.state == plain.rng.bit_generator.state
