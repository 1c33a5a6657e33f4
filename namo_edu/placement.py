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
from .se2 import ZONE  # start and goal zones: the first and last 2 cm of x (Sec. III)


@dataclass(frozen=True, slots=True)
class Placement:
    """A straight path placement: centre, angle, and what it overlaps.

    ``overlap`` is the grid estimate of the overlap area (cm²); ``objects`` are the names
    of the objects it overlaps, computed exactly — these become the sub-goals.

    Parameters
    ----------
    center
        The path's centre (cm).
    angle
        The direction of its length (rad).
    overlap
        The overlap area with the objects (cm²), as the grid estimates it.
    objects
        The names of the objects the path rectangle overlaps (exact), in object order.
    """

    center: tuple[float, float]
    angle: float
    overlap: float
    objects: tuple[str, ...]

    def footprint(self, path: PathSpec) -> shapely.Polygon:
        """The footprint ``O_n`` at this placement.

        Parameters
        ----------
        path
            The straight path's size (``scenario.path``).

        Returns
        -------
        shapely.Polygon
            The path rectangle.

        Examples
        --------
        >>> Placement((9.5, 4.0), 0.0, 0.0, ()).footprint(PathSpec()).bounds
        (0.75, 3.25, 18.25, 4.75)
        """
        return straight_path(self.center, self.angle, path)


@dataclass(frozen=True)
class OverlapMaps:
    """Occupancy grid, path masks and overlap maps for every candidate angle.

    ``overlap[a, i, j]`` is the overlap area (cm²) of the path at angle ``angles[a]``
    centred on cell ``(i, j)`` (row ``i`` along y, column ``j`` along x); ``valid[a, i, j]``
    says whether that placement stays in the room and has its ends in the zones.

    Parameters
    ----------
    occupancy
        The occupancy grid (:func:`occupancy_grid`), rows along y.
    angles
        The candidate angles (rad).
    masks
        The path mask at each angle (:func:`path_mask`).
    overlap
        ``(angles, rows, columns)`` overlap areas (cm²).
    valid
        ``(angles, rows, columns)``: the placement stays in the room, its ends in the zones.
    xs
        The x of each column's cell centre (cm).
    ys
        The y of each row's cell centre (cm).
    resolution
        The cell size (cm).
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
        """(x, y, angle, overlap) of the valid placement with the least overlap.

        Returns
        -------
        tuple of float
            Centre (cm), angle (rad) and overlap area (cm²); the first such placement in
            (angle, row, column) order when several tie.

        Raises
        ------
        ValueError
            If no placement is valid.

        Examples
        --------
        >>> from namo_edu import scenarios
        >>> maps = overlap_maps(scenarios.fig3_scene(), angles=np.array([0.0]))
        >>> [round(v, 2) for v in maps.best()]  # along x every placement overlaps an object
        [8.9, 2.1, 0.0, 1.2]
        """
        if not self.valid.any():
            raise ValueError("no valid placement of the straight path in this room")
        masked = np.where(self.valid, self.overlap, np.inf)
        a, i, j = np.unravel_index(int(np.argmin(masked)), masked.shape)
        return float(self.xs[j]), float(self.ys[i]), float(self.angles[a]), float(masked[a, i, j])


def occupancy_grid(scenario: Scenario, state: WorldState, resolution: float) -> NDArray[np.float64]:
    """1 where a cell's centre lies inside an object, else 0; rows along y, columns along x.

    Parameters
    ----------
    scenario
        The room and objects.
    state
        The object poses.
    resolution
        The cell size (cm); the grid covers the room, the last row and column possibly
        reaching past it.

    Returns
    -------
    numpy.ndarray
        ``(rows, columns)`` of 0.0 and 1.0.

    Examples
    --------
    >>> from namo_edu import scenarios
    >>> scene = scenarios.fig3_scene()  # a 19 × 8 cm room
    >>> occupancy_grid(scene, scene.initial_state(), 0.5).shape
    (16, 38)
    """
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
    """The path rectangle at ``angle`` rasterised on an odd-sized grid centred on it.

    Parameters
    ----------
    path
        The straight path's size.
    angle
        Its direction (rad).
    resolution
        The cell size (cm), the same as the occupancy grid's.

    Returns
    -------
    numpy.ndarray
        ``(rows, columns)``, both odd, of 0.0 and 1.0; the centre cell is the path's centre.

    Examples
    --------
    >>> path_mask(PathSpec(), 0.0, 0.5).shape, path_mask(PathSpec(), math.pi / 2, 0.5).shape
    ((5, 37), (37, 5))
    """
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
    """Angles for which the path can join the start zone to the goal zone (``|cos θ|·L`` fits).

    The path of length L at angle θ spans ``|cos θ|·L`` in x: no more than the room's
    width, and enough to reach from the first 2 cm of x to the last 2 cm (Sec. III).

    Parameters
    ----------
    path
        The straight path's size.
    room
        ``(xmin, ymin, xmax, ymax)`` (cm).
    step
        The spacing of the angles (rad); 2° by default.

    Returns
    -------
    numpy.ndarray
        Multiples of ``step``, symmetric about 0, in increasing order; empty if no angle
        fits.

    Examples
    --------
    >>> angles = candidate_angles(PathSpec(), (0.0, 0.0, 19.0, 38.0))
    >>> len(angles), [round(math.degrees(a)) for a in angles[[0, -1]]]
    (31, [-30, 30])
    """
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
    """Occupancy grid ⊛ path mask = overlap area of every placement (Sec. IV-A, Fig. 2).

    Parameters
    ----------
    scenario
        The room, the objects and the straight path's size.
    state
        The object poses; the scenario's initial state if None.
    resolution
        The grid's cell size (cm).
    angles
        The angles to try (rad); :func:`candidate_angles` if None.

    Returns
    -------
    OverlapMaps
        The grid, masks, overlap maps and valid placements at every angle.

    Examples
    --------
    >>> from namo_edu import scenarios
    >>> maps = overlap_maps(scenarios.fig3_scene(), angles=np.array([0.0]))
    >>> maps.overlap.shape, int(maps.valid.sum())
    ((1, 40, 95), 224)
    """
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

    Parameters
    ----------
    scenario
        The room, objects and straight path.
    state
        The object poses; the placements' ``objects`` are computed at this state.
    n
        How many placements to draw (the paper's 20 samples per IDBFS depth).
    rng
        The random generator: same seed, same placements.
    maps
        Precomputed :func:`overlap_maps` of ``state``; computed if None.
    max_draws
        Give up after this many candidates drawn.

    Returns
    -------
    list of Placement
        Up to ``n`` distinct placements, in the order drawn; fewer if the valid placements
        or the draws run out, none if no placement is valid.

    Examples
    --------
    >>> from namo_edu import scenarios
    >>> scene = scenarios.fig3_scene()
    >>> maps = overlap_maps(scene, angles=np.array([0.0]))
    >>> drawn = sample_placements(scene, scene.initial_state(), 3, np.random.default_rng(0), maps=maps)
    >>> [p.objects for p in drawn]
    [('o14',), ('o11', 'o13'), ('o14',)]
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


def free_share(maps: OverlapMaps) -> float:
    """The chance that one placement drawn by :func:`sample_placements` overlaps nothing.

    A valid placement is drawn uniformly and accepted with probability ``1 − C/C_max``; one
    that overlaps nothing (C = 0, on the grid) is always accepted. So an accepted draw is
    free with probability p = (free placements) / Σ (1 − C/C_max) over the valid ones, and
    S samples miss every free placement with probability at most (1 − p)^S (a little less:
    the samples are distinct).

    Parameters
    ----------
    maps
        From :func:`overlap_maps`.

    Returns
    -------
    float
        In [0, 1]; 0 when no placement is valid or none is free.

    Examples
    --------
    >>> from namo_edu import scenarios
    >>> maps = overlap_maps(scenarios.fig3_scene(), angles=np.array([0.0]))
    >>> free_share(maps)
    0.0
    """
    cost = maps.overlap[maps.valid]
    if cost.size == 0:
        return 0.0
    c_max = float(cost.max())
    accept = np.ones_like(cost) if c_max <= 0 else 1.0 - cost / c_max
    if not (accept > 0).any():
        accept = np.ones_like(cost)
    return float(accept[cost <= 1e-9].sum() / accept.sum())
