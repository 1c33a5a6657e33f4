"""The straight-path placement heuristic (paper Sec. IV-A, after the authors' table-top work).

The room is rasterised into an occupancy grid; for each candidate angle the grid is
convolved (numpy FFT) with the mask of the straight path rectangle, which gives the area
of overlap between the path and the objects for every placement of its centre. Placements
that leave the room, or whose ends miss the start and goal zones (the first and last 2 cm
of x, Sec. III), are masked out. Placements are then drawn by rejection sampling: a
uniformly drawn candidate is accepted with probability ``1 − C/C_max``, so paths with
little overlap are likely but not certain. Zero overlap means a path that needs no push.

:func:`overlap_maps` returns the maps themselves (the notebooks show them);
:func:`sample_placements` draws placements from them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely
from numpy.typing import NDArray

from .geometry import overlapping, straight_path
from .model import PathSpec, Room, Scenario, WorldState

ZONE = 2.0  # start and goal zones: the first and last 2 cm of x (Sec. III)


@dataclass(frozen=True, slots=True)
class Placement:
    """A straight path placement: centre, angle, and what it overlaps.

    ``overlap`` is the grid estimate of the overlap area (cm²); ``objects`` are the names
    of the objects it overlaps, computed exactly — these become the sub-goals.
    """

    center: tuple[float, float]
    angle: float
    overlap: float
    objects: tuple[str, ...]

    def footprint(self, path: PathSpec) -> shapely.Polygon:
        return straight_path(self.center, self.angle, path)


@dataclass(frozen=True)
class OverlapMaps:
    """Occupancy grid, path masks and overlap maps for every candidate angle.

    ``overlap[a, i, j]`` is the overlap area (cm²) of the path at angle ``angles[a]``
    centred on cell ``(i, j)`` (row ``i`` along y, column ``j`` along x); ``valid[a, i, j]``
    says whether that placement stays in the room and has its ends in the zones.
    """

    occupancy: NDArray[np.float64]
    angles: NDArray[np.float64]
    masks: list[NDArray[np.float64]]
    overlap: NDArray[np.float64]
    valid: NDArray[np.bool_]
    xs: NDArray[np.float64]
    ys: NDArray[np.float64]
    resolution: float

    def best(self) -> tuple[float, float, float, float]:
        """(x, y, angle, overlap) of the valid placement with the least overlap."""
        if not self.valid.any():
            raise ValueError("no valid placement of the straight path in this room")
        masked = np.where(self.valid, self.overlap, np.inf)
        a, i, j = np.unravel_index(int(np.argmin(masked)), masked.shape)
        return float(self.xs[j]), float(self.ys[i]), float(self.angles[a]), float(masked[a, i, j])


def occupancy_grid(scenario: Scenario, state: WorldState, resolution: float) -> NDArray[np.float64]:
    """1 where a cell's centre lies inside an object, else 0; rows along y, columns along x."""
    x0, y0, x1, y1 = scenario.room
    xs = x0 + (np.arange(math.ceil((x1 - x0) / resolution)) + 0.5) * resolution
    ys = y0 + (np.arange(math.ceil((y1 - y0) / resolution)) + 0.5) * resolution
    gx, gy = np.meshgrid(xs, ys)
    occ = np.zeros(gx.shape)
    for verts in scenario.polygons(state):
        poly = shapely.Polygon(verts)
        minx, miny, maxx, maxy = poly.bounds
        sel = (gx >= minx) & (gx <= maxx) & (gy >= miny) & (gy <= maxy)
        inside = shapely.contains_xy(poly, gx[sel], gy[sel])
        occ[sel] = np.maximum(occ[sel], inside)
    return occ


def path_mask(path: PathSpec, angle: float, resolution: float) -> NDArray[np.float64]:
    """The path rectangle at ``angle`` rasterised on an odd-sized grid centred on it."""
    c, s = abs(math.cos(angle)), abs(math.sin(angle))
    hx = 0.5 * (path.length * c + path.width * s)
    hy = 0.5 * (path.length * s + path.width * c)
    nx, ny = math.ceil(hx / resolution), math.ceil(hy / resolution)
    xs = np.arange(-nx, nx + 1) * resolution
    ys = np.arange(-ny, ny + 1) * resolution
    gx, gy = np.meshgrid(xs, ys)
    u = gx * math.cos(angle) + gy * math.sin(angle)
    v = -gx * math.sin(angle) + gy * math.cos(angle)
    inside = (np.abs(u) <= path.length / 2) & (np.abs(v) <= path.width / 2)
    return np.asarray(inside, dtype=np.float64)


def _convolve(grid: NDArray[np.float64], mask: NDArray[np.float64]) -> NDArray[np.float64]:
    """Correlation of ``grid`` with the centred ``mask``, same shape as ``grid`` (zero padded)."""
    gh, gw = grid.shape
    mh, mw = mask.shape
    sh, sw = gh + mh - 1, gw + mw - 1
    f = np.fft.rfft2(grid, (sh, sw)) * np.fft.rfft2(mask[::-1, ::-1], (sh, sw))
    full = np.fft.irfft2(f, (sh, sw))
    oy, ox = mh // 2, mw // 2
    # The map counts cells: round away the FFT's noise, so a clear placement reads exactly 0.
    return np.asarray(np.rint(full[oy:oy + gh, ox:ox + gw]), dtype=np.float64)


def candidate_angles(path: PathSpec, room: Room, step: float = math.radians(2.0)) -> NDArray[np.float64]:
    """Angles for which the path can join the start zone to the goal zone (|cos θ|·L fits)."""
    x0, _, x1, _ = room
    span_max = (x1 - x0) / path.length
    span_min = (x1 - x0 - 2 * ZONE) / path.length
    if span_min > 1.0:
        return np.zeros(0)
    lo = math.acos(min(span_max, 1.0))  # below this the path is longer than the room
    hi = math.acos(max(span_min, 0.0))  # beyond this its ends miss the zones
    k0, k1 = math.ceil(lo / step - 1e-9), int(hi / step + 1e-9)
    if k1 < k0:
        return np.zeros(0)
    ks = np.arange(k0, k1 + 1)
    angles = np.concatenate([-ks[::-1], ks]) if k0 > 0 else np.concatenate([-ks[:0:-1], ks])
    return np.asarray(angles * step, dtype=np.float64)


def overlap_maps(
    scenario: Scenario, state: WorldState | None = None, *, resolution: float = 0.2,
    angles: NDArray[np.float64] | None = None,
) -> OverlapMaps:
    """Occupancy grid ⊛ path mask = overlap area of every placement (Sec. IV-A, Fig. 2)."""
    state = state or scenario.initial_state()
    occ = occupancy_grid(scenario, state, resolution)
    x0, y0, x1, y1 = scenario.room
    xs = np.asarray(x0 + (np.arange(occ.shape[1]) + 0.5) * resolution, dtype=np.float64)
    ys = np.asarray(y0 + (np.arange(occ.shape[0]) + 0.5) * resolution, dtype=np.float64)
    gx, gy = np.meshgrid(xs, ys)
    path = scenario.path
    angs = candidate_angles(path, scenario.room) if angles is None else np.asarray(angles, float)
    masks, maps, valid = [], [], []
    half = path.length / 2
    for a in angs:
        m = path_mask(path, float(a), resolution)
        masks.append(m)
        maps.append(_convolve(occ, m) * resolution**2)
        c, s = math.cos(a), math.sin(a)
        ex = half * abs(c) + 0.5 * path.width * abs(s)
        ey = half * abs(s) + 0.5 * path.width * abs(c)
        start_x, goal_x = gx - half * c, gx + half * c
        ok = (gx - ex >= x0) & (gx + ex <= x1) & (gy - ey >= y0) & (gy + ey <= y1)
        ok &= (start_x >= x0) & (start_x <= x0 + ZONE) & (goal_x >= x1 - ZONE) & (goal_x <= x1)
        valid.append(ok)
    shape = (len(angs), *occ.shape)
    overlap = np.array(maps).reshape(shape) if maps else np.zeros(shape)
    return OverlapMaps(
        occ, angs, masks, np.clip(overlap, 0.0, None),
        np.array(valid, dtype=bool).reshape(shape), xs, ys, resolution,
    )


def sample_placements(
    scenario: Scenario, state: WorldState, n: int, rng: np.random.Generator, *,
    maps: OverlapMaps | None = None, max_draws: int = 100_000,
) -> list[Placement]:
    """Draw up to ``n`` distinct placements by rejection sampling (Sec. IV-A, IV-C).

    A candidate drawn uniformly among the valid placements is accepted with probability
    ``1 − C/C_max``, C its overlap area and C_max the largest among valid placements.
    """
    maps = maps or overlap_maps(scenario, state)
    idx = np.flatnonzero(maps.valid.ravel())
    if idx.size == 0 or n <= 0:
        return []
    cost = maps.overlap.ravel()[idx]
    c_max = float(cost.max())
    accept = np.ones_like(cost) if c_max <= 0 else 1.0 - cost / c_max
    if not (accept > 0).any():
        accept = np.ones_like(cost)
    chosen: list[int] = []
    seen: set[int] = set()
    draws = 0
    while len(chosen) < n and draws < max_draws and len(seen) < idx.size:
        draws += 1
        k = int(rng.integers(idx.size))
        if k in seen:
            continue
        if rng.random() < accept[k]:
            seen.add(k)
            chosen.append(k)
    out = []
    for k in chosen:
        a, i, j = np.unravel_index(int(idx[k]), maps.valid.shape)
        center = (float(maps.xs[j]), float(maps.ys[i]))
        angle = float(maps.angles[a])
        names = overlapping(scenario, state, straight_path(center, angle, scenario.path))
        out.append(Placement(center, angle, float(cost[k]), names))
    return out
