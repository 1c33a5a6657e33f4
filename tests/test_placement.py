"""The straight-path placement heuristic (design §2.3): overlap maps, valid mask, angles, sampling.

Every map is checked against an independent computation: overlap areas against the exact
shapely area of the path rectangle ∩ the objects, the valid mask against the path's
corners and ends computed here from the scenario alone.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from namo_edu import scenarios
from namo_edu.geometry import overlapping, straight_path
from namo_edu.model import Pose, Scenario
from namo_edu.placement import (
    OverlapMaps,
    Placement,
    candidate_angles,
    free_share,
    overlap_maps,
    sample_placements,
)
from namo_edu.planners import plan

ZONE = 2.0  # the start and goal zones: the first and last 2 cm of x (paper Sec. III)
ROOM_W = 19.0  # the paper room is 19 cm along x (the travel axis), 38 cm along y


@pytest.fixture(scope="module")
def scatter() -> Scenario:
    """Squares shaken off the grid: the path overlaps objects almost everywhere."""
    return scenarios.paper_room(0.37, 1, layout="scatter")


@pytest.fixture(scope="module")
def rotated() -> Scenario:
    """Turned squares, so the occupancy grid's edges are not axis-aligned."""
    return scenarios.paper_room(0.43, 2, layout="scatter", rotation=0.6)


@pytest.fixture(scope="module")
def scatter_maps(scatter: Scenario) -> OverlapMaps:
    return overlap_maps(scatter)


def _objects_union(scene: Scenario) -> shapely.Geometry:
    return shapely.union_all([shapely.Polygon(v) for v in scene.polygons(scene.initial_state())])


def _cells(maps: OverlapMaps, n: int, seed: int) -> list[tuple[int, int, int]]:
    """``n`` valid cells drawn at random, plus the valid cell of largest overlap at each end angle."""
    rng = np.random.default_rng(seed)
    idx = np.flatnonzero(maps.valid.ravel())
    cells: list[tuple[int, int, int]] = []
    for k in rng.choice(idx, size=n, replace=False):
        a, i, j = np.unravel_index(int(k), maps.valid.shape)
        cells.append((int(a), int(i), int(j)))
    for end in (0, len(maps.angles) // 2, len(maps.angles) - 1):
        masked = np.where(maps.valid[end], maps.overlap[end], -1.0)
        row, col = np.unravel_index(int(np.argmax(masked)), masked.shape)
        cells.append((end, int(row), int(col)))
    return cells


# ---------------------------------------------------------------------------- overlap maps


@pytest.mark.parametrize("which", ["scatter", "rotated"])
def test_overlap_map_matches_exact_area(which: str, request: pytest.FixtureRequest) -> None:
    """map overlap ≈ area(straight_path(centre, angle) ∩ ∪ objects), within rasterisation error.

    The map counts grid points inside both the path mask and an object (× res²). A grid
    point can be misclassified only within a cell of the region's boundary, so the error is
    at most about perimeter × resolution: with the path rectangle's perimeter (38 cm) that
    is the safe bound 7.6 cm²; the tighter bound asserted too is half the perimeter of the
    intersection region itself × resolution (+ res² for corners). The errors also cancel
    on average (no bias).
    """
    scene: Scenario = request.getfixturevalue(which)
    maps = overlap_maps(scene)
    res = maps.resolution
    union = _objects_union(scene)
    path = scene.path
    safe = 2 * (path.length + path.width) * res
    errors, covered = [], 0
    for a, i, j in _cells(maps, 60, seed=3):
        center = (float(maps.xs[j]), float(maps.ys[i]))
        region = straight_path(center, float(maps.angles[a]), path).intersection(union)
        exact = region.area
        err = float(maps.overlap[a, i, j]) - exact
        tight = 0.5 * region.length * res + res**2
        assert abs(err) <= safe, (center, maps.angles[a], exact, err)
        assert abs(err) <= tight, (center, maps.angles[a], exact, err, tight)
        errors.append(err)
        covered += exact > 1.0
    assert covered >= 20, "most sampled placements should overlap some object"
    assert abs(float(np.mean(errors))) < 0.1  # rasterisation errors cancel on average


def _clear_cells(scene: Scenario, maps: OverlapMaps) -> list[tuple[int, int, int]]:
    """Valid placements more than two cells from every object."""
    union = _objects_union(scene)
    shapely.prepare(union)
    out = []
    for a, i, j in _cells(maps, 400, seed=11):
        center = (float(maps.xs[j]), float(maps.ys[i]))
        fp = straight_path(center, float(maps.angles[a]), scene.path)
        if fp.distance(union) > 2 * maps.resolution:
            out.append((a, i, j))
    return out


def test_overlap_map_is_zero_where_the_path_is_clear() -> None:
    """A placement more than two cells from every object reads 0 (to FFT round-off), and no
    map value is negative."""
    scene = scenarios.paper_room(0.37, 0, layout="grid")
    maps = overlap_maps(scene)
    clear = _clear_cells(scene, maps)
    assert len(clear) >= 5
    for cell in clear:
        assert maps.overlap[cell] < 1e-9
    assert maps.overlap.min() >= 0.0
    # The map is res² × a count of grid points (in the path mask and in an object).
    counts = maps.overlap / maps.resolution**2
    assert np.allclose(counts, np.rint(counts), rtol=0.0, atol=1e-6)


def test_overlap_map_is_exactly_zero_where_the_path_is_clear() -> None:
    """Design §2.3: "zero overlap means a path that needs no push" — a clear placement's
    count of overlapping grid points is 0, so its map value should be exactly 0.0."""
    scene = scenarios.paper_room(0.37, 0, layout="grid")
    maps = overlap_maps(scene)
    clear = _clear_cells(scene, maps)
    assert clear
    assert [float(maps.overlap[cell]) for cell in clear] == [0.0] * len(clear)


def test_occupancy_grid_area_is_object_area(scatter_maps: OverlapMaps, scatter: Scenario) -> None:
    res = scatter_maps.resolution
    exact = _objects_union(scatter).area
    assert scatter_maps.occupancy.shape == (190, 95)
    assert abs(scatter_maps.occupancy.sum() * res**2 - exact) < 0.05 * exact
    assert np.allclose(scatter_maps.xs, (np.arange(95) + 0.5) * res)
    assert np.allclose(scatter_maps.ys, (np.arange(190) + 0.5) * res)


# ---------------------------------------------------------------------------- valid mask


def _independent_valid(scene: Scenario, maps: OverlapMaps, a: int) -> tuple[np.ndarray, np.ndarray]:
    """(valid, slack) for every cell at angle index ``a``, from the rectangle's corners and ends.

    Valid: all four corners of the path rectangle in the room, and one end of its centre line
    (centre ± length/2 along the angle) with x in [x0, x0 + 2], the other in [x1 − 2, x1].
    ``slack`` is the smallest margin of all those inequalities (≥ 0 where valid).
    """
    x0, y0, x1, y1 = scene.room
    res = maps.resolution
    xs = x0 + (np.arange(maps.valid.shape[2]) + 0.5) * res
    ys = y0 + (np.arange(maps.valid.shape[1]) + 0.5) * res
    gx, gy = np.meshgrid(xs, ys)
    theta = float(maps.angles[a])
    c, s = math.cos(theta), math.sin(theta)
    hl, hw = scene.path.length / 2, scene.path.width / 2
    slack = np.full(gx.shape, np.inf)
    for u, v in ((hl, hw), (hl, -hw), (-hl, hw), (-hl, -hw)):
        px, py = gx + u * c - v * s, gy + u * s + v * c
        for margin in (px - x0, x1 - px, py - y0, y1 - py):
            slack = np.minimum(slack, margin)
    ea, eb = gx - hl * c, gx + hl * c
    lo, hi = np.minimum(ea, eb), np.maximum(ea, eb)
    for margin in (lo - x0, x0 + ZONE - lo, hi - (x1 - ZONE), x1 - hi):
        slack = np.minimum(slack, margin)
    return slack >= 0, slack


@pytest.mark.parametrize("scene_name", ["scatter", "grid"])
def test_valid_mask_matches_independent_computation(scene_name: str) -> None:
    """Every cell of every candidate angle: valid ⇔ rectangle in the room and ends in the zones."""
    scene = (scenarios.paper_room(0.37, 1, layout="scatter") if scene_name == "scatter"
             else scenarios.paper_room(0.37, 0, layout="grid"))
    assert scene.room == (0.0, 0.0, ROOM_W, 38.0)
    maps = overlap_maps(scene)
    assert maps.valid.shape == maps.overlap.shape == (len(maps.angles), 190, 95)
    for a in range(len(maps.angles)):
        want, slack = _independent_valid(scene, maps, a)
        differ = want != maps.valid[a]
        # Only a placement exactly on a boundary (to rounding) may fall either way.
        assert not (differ & (np.abs(slack) > 1e-9)).any(), (
            f"angle {math.degrees(maps.angles[a]):.1f}°: {int(differ.sum())} cells differ"
        )
        assert want.any(), f"no valid placement at {math.degrees(maps.angles[a]):.1f}°"


def test_valid_cells_on_a_few_known_placements() -> None:
    """Hand-computed at angle 0: start end x − 8.75 ∈ [0, 2] and goal end x + 8.75 ∈ [17, 19]
    give x ∈ [8.75, 10.25]; the rectangle in the room gives y ∈ [0.75, 37.25]."""
    scene = scenarios.paper_room(0.37, 0, layout="grid")
    maps = overlap_maps(scene, angles=np.array([0.0]))
    valid = maps.valid[0]
    cols = np.flatnonzero(valid.any(axis=0))
    rows = np.flatnonzero(valid.any(axis=1))
    assert maps.xs[cols].tolist() == pytest.approx([8.9, 9.1, 9.3, 9.5, 9.7, 9.9, 10.1])
    assert maps.ys[rows[0]] == pytest.approx(0.9) and maps.ys[rows[-1]] == pytest.approx(37.1)
    assert valid[np.ix_(rows, cols)].all()


# ---------------------------------------------------------------------------- angles


def test_candidate_angles_symmetric_with_zero_and_maximal() -> None:
    """Symmetric about 0, include 0, 2° apart; the extreme angle's ends still reach both zones
    (|cos θ|·L ≥ 19 − 2·2) and the next 2° step would not."""
    scene = scenarios.paper_room(0.37, 0, layout="grid")
    path = scene.path
    angles = candidate_angles(path, scene.room)
    assert angles.size > 1
    assert np.allclose(angles, -angles[::-1])
    assert 0.0 in angles
    assert np.allclose(np.diff(angles), math.radians(2.0))
    top = float(angles.max())
    need = ROOM_W - 2 * ZONE
    assert path.length * math.cos(top) >= need
    assert path.length * math.cos(top + math.radians(2.0)) < need
    maps = overlap_maps(scene)
    assert maps.valid[0].any() and maps.valid[-1].any()
    # At the extreme angle, the valid placements' ends are in the zones (checked directly).
    for a in (0, len(angles) - 1):
        i, j = np.argwhere(maps.valid[a])[0]
        cx, th = float(maps.xs[j]), float(maps.angles[a])
        ends = sorted([cx - path.length / 2 * math.cos(th), cx + path.length / 2 * math.cos(th)])
        assert 0.0 <= ends[0] <= ZONE and ROOM_W - ZONE <= ends[1] <= ROOM_W


def test_candidate_angles_empty_when_the_room_is_too_wide() -> None:
    """A 30 cm wide room: 17.5 cm cannot join x ≤ 2 to x ≥ 28 at any angle."""
    base = scenarios.paper_room(0.18, 0, layout="grid")
    wide = Scenario("wide", (0.0, 0.0, 30.0, 38.0), (), Pose(1.0, 5.0), Pose(29.0, 5.0))
    assert candidate_angles(base.path, wide.room).size == 0
    maps = overlap_maps(wide)
    assert not maps.valid.any()
    with pytest.raises(ValueError):
        maps.best()
    assert sample_placements(wide, wide.initial_state(), 5, np.random.default_rng(0), maps=maps) == []


def test_candidate_angles_in_a_room_narrower_than_the_path() -> None:
    """A 15 cm wide room: at 40° the 17.5 cm path spans 13.4 cm of x and fits (corners x-extent
    14.4 cm), so its ends can lie in [0, 2] and [13, 15]; at 0° it does not fit at all."""
    narrow = Scenario("narrow", (0.0, 0.0, 15.0, 38.0), (), Pose(1.0, 5.0), Pose(14.0, 5.0))
    tilted = overlap_maps(narrow, angles=np.array([math.radians(40.0)]))
    assert tilted.valid.any()  # the placement exists …
    assert overlap_maps(narrow).valid.any()  # … but the default angles miss it
    assert plan(narrow, "straight", 0).success


# ---------------------------------------------------------------------------- sampling


def _key(p: Placement) -> tuple[float, float, float]:
    return (p.center[0], p.center[1], p.angle)


def test_sampling_is_seeded(scatter: Scenario, scatter_maps: OverlapMaps) -> None:
    state = scatter.initial_state()
    a = sample_placements(scatter, state, 20, np.random.default_rng(7), maps=scatter_maps)
    b = sample_placements(scatter, state, 20, np.random.default_rng(7), maps=scatter_maps)
    c = sample_placements(scatter, state, 20, np.random.default_rng(8), maps=scatter_maps)
    assert len(a) == len(c) == 20
    assert a == b
    assert [_key(p) for p in a] != [_key(p) for p in c]
    # Without ``maps`` the same maps are computed: same draws.
    assert sample_placements(scatter, state, 20, np.random.default_rng(7)) == a


def test_samples_are_valid_distinct_and_exact(scatter: Scenario, scatter_maps: OverlapMaps) -> None:
    """Each sample is a valid grid placement; ``overlap`` is its map value; ``objects`` is
    exactly ``geometry.overlapping`` of its rectangle."""
    state = scatter.initial_state()
    samples = sample_placements(scatter, state, 60, np.random.default_rng(1), maps=scatter_maps)
    assert len(samples) == 60
    assert len({_key(p) for p in samples}) == 60
    xs, ys, angs = list(scatter_maps.xs), list(scatter_maps.ys), list(scatter_maps.angles)
    for p in samples:
        a, i, j = angs.index(p.angle), ys.index(p.center[1]), xs.index(p.center[0])
        assert scatter_maps.valid[a, i, j]
        assert p.overlap == scatter_maps.overlap[a, i, j]
        fp = straight_path(p.center, p.angle, scatter.path)
        assert p.objects == overlapping(scatter, state, fp)
        assert p.footprint(scatter.path).equals(fp)


def test_acceptance_favours_low_overlap(scatter: Scenario, scatter_maps: OverlapMaps) -> None:
    """Accepted with probability 1 − C/C_max: the samples' mean overlap is below the mean over
    all valid cells, and close to the acceptance-weighted mean Σ C(1 − C/C_max) / Σ (1 − C/C_max)."""
    state = scatter.initial_state()
    cost = scatter_maps.overlap[scatter_maps.valid]
    weight = 1.0 - cost / cost.max()
    expected = float((cost * weight).sum() / weight.sum())
    drawn = np.array([p.overlap for seed in range(5)
                      for p in sample_placements(scatter, state, 300, np.random.default_rng(seed),
                                                 maps=scatter_maps)])
    assert drawn.size == 1500
    assert drawn.mean() < cost.mean() - 0.5
    sd = float(np.sqrt((weight * (cost - expected) ** 2).sum() / weight.sum()))
    assert abs(drawn.mean() - expected) < 5 * sd / math.sqrt(drawn.size)


def _maps(overlap: list[list[float]], valid: list[list[bool]]) -> OverlapMaps:
    one = np.zeros((1, 1))
    return OverlapMaps(one, np.array([0.0]), [one], np.array([overlap], dtype=float), np.array([valid]),
                       np.arange(len(overlap[0]), dtype=float), np.arange(len(overlap), dtype=float), 1.0)


def test_free_share_by_hand() -> None:
    """Accept 1 − C/C_max: overlaps 0, 1, 2 are accepted with 1, 1/2, 0; a draw is free 2/3 of the time."""
    assert free_share(_maps([[0.0, 1.0, 2.0]], [[True, True, True]])) == pytest.approx(2 / 3)
    assert free_share(_maps([[0.0, 1.0, 2.0]], [[False, True, True]])) == 0.0  # the free one is invalid
    assert free_share(_maps([[0.0, 0.0]], [[True, True]])) == 1.0
    assert free_share(_maps([[0.0]], [[False]])) == 0.0


def test_free_share_is_the_share_of_free_samples() -> None:
    """In the grid room, where many placements are free, the drawn samples agree with it."""
    scene = scenarios.paper_room(0.37, 0, layout="grid")
    maps = overlap_maps(scene)
    p = free_share(maps)
    assert 0.0 < p < 1.0
    drawn = [q.overlap <= 1e-9 for seed in range(2)
             for q in sample_placements(scene, scene.initial_state(), 300, np.random.default_rng(seed),
                                        maps=maps)]
    assert abs(np.mean(drawn) - p) < 5 * math.sqrt(p * (1 - p) / len(drawn))


def test_grid_room_has_a_free_path_and_plans_without_pushing() -> None:
    """Grid layout, 37 %: a zero-overlap placement exists, so the straight planner succeeds at
    IDBFS depth 0 with no push (design §1, note on the layout)."""
    scene = scenarios.paper_room(0.37, 0, layout="grid")
    maps = overlap_maps(scene)
    x, y, angle, best = maps.best()
    assert best == 0.0
    # The map is a rasterisation: its best cell may still clip a corner by under one cell's
    # area, but some placement the map calls free is exactly free.
    exact = straight_path((x, y), angle, scene.path).intersection(_objects_union(scene)).area
    assert exact < maps.resolution**2
    free = [(float(maps.xs[j]), float(maps.ys[i]), float(maps.angles[a]))
            for a, i, j in np.argwhere(maps.valid & (maps.overlap < 1e-9))]
    assert len(free) > 100
    state = scene.initial_state()
    assert any(overlapping(scene, state, straight_path((fx, fy), fa, scene.path)) == ()
               for fx, fy, fa in free[::10])
    result = plan(scene, "straight", seed=0)
    assert result.success
    assert result.pushes == ()
    assert result.stats["idbfs_depth"] == 0
    assert result.stats["pushes_simulated"] == 0
    assert result.final_state == scene.initial_state()
    assert result.corridor is not None
    fp = straight_path(result.corridor.center, result.corridor.angle, scene.path)
    assert overlapping(scene, scene.initial_state(), fp) == ()
