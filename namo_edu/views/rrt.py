"""The RRT explorer's pictures: the shrink ladder and RRT-Connect's two trees (paper Sec. IV-A).

Sec. IV-A: when no collision-free path exists for the full-size robot, RRT-Connect is run
again with the body shrunk, its area × 0.9 per shrink step, down to a point. A path found
by a shrunk body is handed to the push planner: the full-size body swept along it overlaps
objects, the sub-goals. :func:`rrt_figure` draws one rung of that ladder beside the
attempt's start tree and goal tree, or the hand-off; the picture of
:class:`~namo_edu.widgets.RRTExplorer` (and the search explorer's world at a shrink step,
through :func:`_draw_rrt_attempt`).

matplotlib is imported inside the functions, as in :mod:`namo_edu.viz`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
import shapely

from ..model import Pose, Scenario, WorldState
from ..planners import FOOTPRINT_ANGLE, FOOTPRINT_STEP, path_footprint, subgoals_along
from ..trace import SearchTrace
from ..viz import OKABE_ITO, draw_footprint, draw_robot, draw_world
from ._common import _figure, _frame_room, _write_caption, attempt_ends, scene_of

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

#: How densely the hand-off picture places the body along a path: 5 × coarser than the
#: planner's footprint, plenty for a picture and the sub-goal order.
HANDOFF_STEP = (FOOTPRINT_STEP * 5, FOOTPRINT_ANGLE * 5)


def _draw_tree(ax: Axes, tree: dict[str, Any], colour: str, width: float, label: str) -> Any:
    from matplotlib.collections import LineCollection

    q = np.asarray(tree["q"], dtype=float).reshape(-1, 3)
    parent = np.asarray(tree["parent"], dtype=int)
    keep = parent >= 0
    segs = np.stack([q[keep, :2], q[parent[keep], :2]], axis=1) if keep.any() else np.zeros((0, 2, 2))
    lc = LineCollection(list(segs), colors=colour, linewidths=width, zorder=3,
                        label=f"{label} ({len(q)} nodes)")
    ax.add_collection(lc)
    return lc


def _draw_rrt_attempt(scene: Scenario, att: dict[str, Any], ax: Axes) -> list[Any]:
    """Draw one attempt of RRT-Connect: its two trees, their roots, where they met, the path."""
    # Styled apart by colour and width (dashes would double the drawing time of a step).
    out = [_draw_tree(ax, att["start_tree"], OKABE_ITO["bluish_green"], 1.0, "start tree"),
           _draw_tree(ax, att["goal_tree"], OKABE_ITO["reddish_purple"], 0.5, "goal tree")]
    for pose in attempt_ends(att):  # the trees' roots: the start and goal this attempt joined
        out += draw_robot(pose, scene.robot, ax=ax, scale=float(att["scale"]), edgecolor="#333333",
                          linewidth=1.0)
    if att.get("meet") is not None:
        m = att["meet"]
        out.append(ax.scatter([m[0]], [m[1]], marker="*", s=160, c=OKABE_ITO["orange"],
                              edgecolors="black", zorder=6, label="the trees met"))
    if att.get("path"):
        p = np.asarray(att["path"], dtype=float)
        (line,) = ax.plot(p[:, 0], p[:, 1], color="black", lw=1.8, zorder=5, label="path")
        out.append(line)
    return out


def shrink_step(area: float) -> int:
    """The shrink step of a body area ratio: ``0.9 ** k`` is step ``k`` (Sec. IV-A).

    Parameters
    ----------
    area
        The body's area as a fraction of full size (0 for the point robot).

    Returns
    -------
    int
        ``k``; the point robot is the step after the last ratio above 5 %.

    Examples
    --------
    >>> shrink_step(1.0), shrink_step(0.81), shrink_step(0.0)
    (0, 2, 29)
    """
    if area <= 0:
        return int(math.ceil(math.log(0.05) / math.log(0.9)))
    return int(round(math.log(area) / math.log(0.9)))


def _draw_ladder(trace: SearchTrace, attempt: int, ax: Axes) -> None:
    """The shrink ladder of ``attempt``'s sample and depth: one bar per rung tried (Sec. IV-A)."""
    att = trace.rrt[attempt]
    rungs = [(i, a) for i, a in enumerate(trace.rrt)
             if a["sample"] == att["sample"] and a["depth"] == att["depth"]]
    for i, a in rungs:
        ok = bool(a["success"])
        row = shrink_step(float(a["area"]))
        colour = OKABE_ITO["bluish_green"] if ok else OKABE_ITO["vermillion"]
        ax.barh(row, max(float(a["area"]), 0.01), height=0.7, color=colour,
                alpha=1.0 if i == attempt else 0.35, edgecolor="black" if i == attempt else "none",
                hatch="" if ok else "//")
        if i == attempt or ok:
            ax.text(max(float(a["area"]), 0.01) + 0.02, row,
                    f"scale {float(a['scale']):.2f} {'✓' if ok else '✗'}", va="center", fontsize=7)
    tried = sorted({shrink_step(float(a["area"])) for _, a in rungs})
    top = max([*tried, 5])
    ax.set_yticks(tried, [f"shrink step {r}" for r in tried], fontsize=6)
    ax.set_xticks([0, 0.5, 1.0])
    ax.set_ylim(top + 0.6, -0.6)
    ax.set_xlim(0, 1.45)
    ax.set_xlabel("body area (× full size)", fontsize=8)
    ax.set_title(f"shrink ladder, sample {att['sample']}", fontsize=9)
    ax.tick_params(labelsize=7)


def _draw_handoff(scene: Scenario, start: WorldState, att: dict[str, Any], ax: Axes,
                  subgoals: Sequence[str] | None) -> None:
    """The hand-off: the full-size body swept along the path, the sub-goals numbered in order."""
    path = [Pose(*p) for p in att["path"]]
    names = list(subgoals) if subgoals is not None else subgoals_along(scene, start, path, *HANDOFF_STEP)
    draw_world(scene, start, ax=ax, highlight=names, ends=attempt_ends(att))
    draw_footprint(path_footprint(scene, path, *HANDOFF_STEP)[1], ax=ax, label="full-size body swept")
    p = np.asarray(att["path"], dtype=float)
    ax.plot(p[:, 0], p[:, 1], color="black", lw=1.5, zorder=5)
    for k, nm in enumerate(names, 1):
        c = shapely.Polygon(scene.polygons(start)[scene.index(nm)]).centroid
        ax.annotate(f"{k}", (c.x, c.y), xytext=(6, 6), textcoords="offset points",
                    fontsize=10, fontweight="bold", gid=f"subgoal:{nm}",
                    bbox={"boxstyle": "circle", "fc": "white", "ec": "black"})
    ax.set_title(f"hand-off: sub-goals {', '.join(names) or 'none'}", fontsize=9)


def rrt_figure(trace: SearchTrace, attempt: int, *, handoff: bool = False, caption: str = "",
               width: float = 10.0, subgoals: Sequence[str] | None = None, legend: bool = True) -> Figure:
    """One rung of the shrink ladder and its two trees, or the hand-off to the push planner.

    Parameters
    ----------
    trace
        A trace with RRT attempts (planners ``rrt`` and ``mincol``).
    attempt
        Index into ``trace.rrt``.
    handoff
        Draw the full-size body swept along the attempt's path and number the objects it
        overlaps (the sub-goals), instead of the trees.
    caption
        Text written under the figure (exports).
    width
        Figure width in inches.
    subgoals
        The hand-off's objects in order, if already computed
        (:func:`namo_edu.planners.subgoals_along`).
    legend
        Draw the legend (the explorer shows it as text instead: text is most of the cost
        of drawing a step).

    Returns
    -------
    matplotlib.figure.Figure
    """
    scene = scene_of(trace)
    att = trace.rrt[attempt]
    height = 4.4 + (0.4 if caption else 0.0)
    fig = _figure(width, height)
    low = (0.75 if caption else 0.5) / height
    ladder_ax = fig.add_axes((0.1, low, 0.17, 0.88 - low))
    world_ax = fig.add_axes((0.31, low, 0.5, 0.88 - low))
    _draw_ladder(trace, attempt, ladder_ax)
    start = trace.states[0]
    if handoff and att.get("path"):
        _draw_handoff(scene, start, att, world_ax, subgoals)
    else:
        draw_world(scene, start, ax=world_ax, labels=False, ends=())  # the trees matter here, not names
        _draw_rrt_attempt(scene, att, world_ax)
        world_ax.set_title(f"RRT-Connect at scale {float(att['scale']):.2f}: "
                           f"{'path found' if att['success'] else att['reason']}", fontsize=9)
    x0, y0, x1, y1 = scene.room
    _frame_room(world_ax, scene, f"{x1 - x0:g} × {y1 - y0:g} cm")
    if legend:
        world_ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7, frameon=False)
    _write_caption(fig, caption)
    return fig


__all__ = ["HANDOFF_STEP", "rrt_figure", "shrink_step"]
