"""What every explorer's picture shares: the figure, its PNG, and the trace queries (design §3.2).

A figure here is a fresh Agg :class:`~matplotlib.figure.Figure` (no pyplot, no global state)
and a picture never simulates or plans: everything comes from the
:class:`~namo_edu.trace.SearchTrace`. The queries below read a trace for the pictures of
several explorers: its scene, the start and goal a step shows (Sec. III: the robot joins a
start to a goal), a region as shapely geometry, the push outcome a node recorded.

matplotlib and PIL are imported inside the functions, as in :mod:`namo_edu.viz`.
"""

from __future__ import annotations

import io
import textwrap
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
import shapely

from ..model import NamoError, Pose, Push, PushOutcome, Scenario
from ..trace import SearchTrace, TraceNode

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from shapely.geometry.base import BaseGeometry


class TraceViewError(NamoError):
    """A trace that cannot be drawn (no scene in it, a step out of range)."""


def scene_of(trace: SearchTrace) -> Scenario:
    """The scenario a trace searched.

    Parameters
    ----------
    trace
        A trace recorded by a planner (its ``scene`` is set).

    Returns
    -------
    Scenario

    Raises
    ------
    TraceViewError
        If the trace carries no scene (a hand-built trace).
    """
    if trace.scene is None:
        raise TraceViewError("trace", "scene", "it holds no scene to draw (record it with "
                             "namo_edu.planners.plan)")
    return trace.scene


def figure_png(fig: Figure, dpi: float = 72) -> bytes:
    """The figure as PNG bytes.

    Parameters
    ----------
    fig
        An Agg figure.
    dpi
        Resolution.

    Returns
    -------
    bytes
        A PNG file.
    """
    from PIL import Image

    # Draw once at the target resolution and encode RGB with light compression: savefig's
    # default (RGBA, level 6) costs more than the drawing.
    fig.set_dpi(dpi)
    fig.canvas.draw()
    rgba = np.asarray(fig.canvas.buffer_rgba())  # type: ignore[attr-defined]
    buf = io.BytesIO()
    Image.fromarray(rgba[..., :3]).save(buf, format="PNG", compress_level=1)
    return buf.getvalue()


def _figure(width: float, height: float, *, layout: Literal["constrained"] | None = None) -> Figure:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), layout=layout)
    FigureCanvasAgg(fig)
    return fig


def _write_caption(fig: Figure, caption: str) -> None:
    """Write ``caption`` (if any) under the figure, wrapped at 150 characters (exports)."""
    if caption:
        fig.text(0.01, 0.01, "\n".join(textwrap.wrap(caption, 150)), fontsize=8, va="bottom")


def _frame_room(ax: Axes, scene: Scenario, xlabel: str = "") -> None:
    """Fit ``ax`` to the room (walls and a margin), equal aspect, no ticks, no y label."""
    x0, y0, x1, y1 = scene.room
    ax.set_xlim(x0 - 0.6, x1 + 0.6)
    ax.set_ylim(y0 - 0.6, y1 + 0.6)
    ax.set_aspect("equal")
    ax.set_xticks([])  # ticks cost more to draw than the picture; the walls show the room
    ax.set_yticks([])
    ax.set_xlabel(xlabel, fontsize=8)
    ax.set_ylabel("")


def region_geometry(trace: SearchTrace, region: int) -> BaseGeometry:
    """A region of the trace (a footprint, a Level-k sweep) as one shapely geometry.

    Parameters
    ----------
    trace
        The trace.
    region
        An index into ``trace.regions`` (a node's ``region``).

    Returns
    -------
    shapely geometry
        The union of its polygons (empty for a region without any).
    """
    return shapely.union_all([shapely.Polygon(p) for p in trace.regions[region] if len(p) >= 3])


def node_outcome(trace: SearchTrace, node: TraceNode) -> PushOutcome:
    """The :class:`~namo_edu.model.PushOutcome` a push node recorded (for drawing).

    Parameters
    ----------
    trace
        The trace holding ``node``.
    node
        A push node (not a root).

    Returns
    -------
    PushOutcome
    """
    status: Any = node.status
    return PushOutcome(Push(node.object or "", node.angle or 0.0), status, node.distance,
                       trace.states[node.after], node.blocking, node.moved, node.frames)


def attempt_ends(att: dict[str, Any]) -> tuple[Pose, Pose]:
    """The start and goal an RRT-Connect attempt of a trace joined: its two trees' roots.

    Parameters
    ----------
    att
        An attempt of ``trace.rrt``.

    Returns
    -------
    tuple of Pose
    """
    a, b = att["start_tree"]["q"][0], att["goal_tree"]["q"][0]
    return Pose(*map(float, a)), Pose(*map(float, b))


def step_ends(trace: SearchTrace, step: int) -> tuple[Pose, ...] | None:
    """The start and goal the world view shows at ``step``.

    A straight-line search shows none: the planner picks its corridor, whose ends the
    footprint shows. Under ``endpoints = sampled`` (design §1.1) the minimal collision
    planner's candidate has its own, recorded in its placement event; else the scenario's
    (None).

    Parameters
    ----------
    trace
        The trace.
    step
        The cursor.

    Returns
    -------
    tuple of Pose or None
    """
    if trace.planner == "straight":
        return ()
    for k in range(min(step, len(trace.events) - 1), -1, -1):
        d = trace.events[k].data
        if trace.events[k].kind == "placement" and "start" in d and "goal" in d:
            return Pose(*map(float, d["start"])), Pose(*map(float, d["goal"]))
    return None
