"""The placement explorer's picture: occupancy grid ⊛ path mask = overlap map (paper Sec. IV-A, Fig. 2).

Sec. IV-A: the straight path heuristic convolves the room's occupancy grid with the mask
of the straight path at each candidate angle; the overlap map says how much of the
objects every placement of the path would cover, and placements are sampled with
probability ``1 − C/C_max``. :func:`placement_figure` draws the three side by side at one
angle, with the placements a trace sampled; the picture of
:class:`~namo_edu.widgets.PlacementExplorer`.

matplotlib is imported inside the functions, as in :mod:`namo_edu.viz`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from .. import narration as nar
from ..model import Scenario
from ..placement import OverlapMaps
from ..viz import OKABE_ITO
from ._common import _figure, _write_caption

if TYPE_CHECKING:
    from matplotlib.figure import Figure


def placement_figure(
    scene: Scenario, maps: OverlapMaps, angle_index: int, *,
    samples: Sequence[dict[str, Any]] = (), used: int | None = None, caption: str = "",
    width: float = 10.0,
) -> Figure:
    """Occupancy grid ⊛ path mask = overlap map at one candidate angle (Sec. IV-A, Fig. 2).

    Parameters
    ----------
    scene
        The scenario.
    maps
        From :func:`namo_edu.placement.overlap_maps`.
    angle_index
        Which candidate angle.
    samples
        Placement events of a trace (dicts with ``center``, ``angle``, ``objects``); those
        within half an angle step of this angle are drawn on the overlap map.
    used
        Index in ``samples`` of the placement the plan used (starred).
    caption
        Text under the figure.
    width
        Figure width in inches.

    Returns
    -------
    matplotlib.figure.Figure
    """
    a = float(maps.angles[angle_index])
    height = 3.6 + (0.4 if caption else 0.0)
    fig = _figure(width, height)
    low = (0.75 if caption else 0.35) / height
    occ_ax = fig.add_axes((0.03, low, 0.28, 0.85 - low))
    mask_ax = fig.add_axes((0.34, low, 0.18, 0.85 - low))
    map_ax = fig.add_axes((0.55, low, 0.32, 0.85 - low))
    bar_ax = fig.add_axes((0.89, low, 0.015, 0.85 - low))
    x0, y0, x1, y1 = scene.room
    ext = (x0, x1, y0, y1)
    occ_ax.imshow(maps.occupancy, origin="lower", extent=ext, cmap="Greys", interpolation="nearest")
    occ_ax.set_title("occupancy grid", fontsize=9)
    m = maps.masks[angle_index]
    r = maps.resolution
    h, w = m.shape
    mask_ax.imshow(m, origin="lower", extent=(-w * r / 2, w * r / 2, -h * r / 2, h * r / 2),
                   cmap="Oranges", interpolation="nearest")
    mask_ax.set_title(f"⊛ path mask at {nar.deg(a)}", fontsize=9)
    ov = np.where(maps.valid[angle_index], maps.overlap[angle_index], np.nan)
    im = map_ax.imshow(ov, origin="lower", extent=ext, cmap="viridis", interpolation="nearest")
    fig.colorbar(im, cax=bar_ax, label="overlap (cm²); blank: invalid")
    map_ax.set_title("= overlap map (valid placements)", fontsize=9)
    step = float(np.min(np.diff(maps.angles))) if len(maps.angles) > 1 else math.pi
    near = [(k, s) for k, s in enumerate(samples)
            if "center" in s and abs(float(s["angle"]) - a) <= step / 2 + 1e-9]
    if near:
        map_ax.scatter([s["center"][0] for _, s in near], [s["center"][1] for _, s in near],
                       marker="o", s=30, facecolors="none", edgecolors="white", linewidths=1.5,
                       label="sampled")
    if used is not None and any(k == used for k, _ in near):
        s = samples[used]
        map_ax.scatter([s["center"][0]], [s["center"][1]], marker="*", s=180, c=OKABE_ITO["orange"],
                       edgecolors="black", label="used by the plan")
    if near:
        map_ax.legend(loc="upper right", fontsize=7)
    for ax in (occ_ax, mask_ax, map_ax):
        ax.set_xticks([])  # cheaper to draw; the titles and the colour bar carry the units
        ax.set_yticks([])
    occ_ax.set_xlabel(f"{x1 - x0:g} × {y1 - y0:g} cm", fontsize=8)
    mask_ax.set_xlabel(f"{scene.path.length:g} × {scene.path.width:g} cm path", fontsize=8)
    _write_caption(fig, caption)
    return fig


__all__ = ["placement_figure"]
