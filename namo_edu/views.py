"""Pictures of a search step: pure functions of a trace and a cursor (design §3.2).

Each ``*_figure`` function draws one step of a recorded search on a fresh Agg figure (no
pyplot, no global state) and never simulates or plans: everything comes from the
:class:`~namo_edu.trace.SearchTrace` (its scene, states, regions, nodes, events and RRT
attempts). The explorers in :mod:`namo_edu.widgets` show these figures as PNGs; the same
figures are what :meth:`namo_edu.widgets.Explorer.save_gif` and ``save_pngs`` export.

* :func:`search_figure` — the world (footprint shaded, the push as arrow + trail + ghost,
  the blocking object outlined) beside the search tree (layered by level, the IDBFS depth
  limit drawn as a band, outcomes as marker + colour + legend text, the current node
  ringed); paper Sec. IV-B, IV-C, Figs. 3–4.
* :func:`rrt_figure` — the shrink ladder and one RRT-Connect attempt's two trees, or the
  hand-off: the full-size body swept along the path, its objects numbered (Sec. IV-A).
* :func:`placement_figure` — occupancy grid ⊛ path mask = overlap map, with the sampled
  placements (Sec. IV-A, Fig. 2).
* :func:`idbfs_figure` — one small forest per IDBFS depth limit, side by side (Sec. IV-C).

matplotlib is imported inside the functions, as in :mod:`namo_edu.viz`.
"""

from __future__ import annotations

import io
import math
import textwrap
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
import shapely

from . import narration as nar
from .geometry import straight_path
from .model import NamoError, Pose, Push, PushOutcome, Scenario
from .placement import OverlapMaps
from .planners import FOOTPRINT_ANGLE, FOOTPRINT_STEP, path_footprint, subgoals_along
from .trace import SearchTrace, TraceNode
from .viz import COLOURS, OKABE_ITO, draw_footprint, draw_push, draw_robot, draw_world

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from shapely.geometry.base import BaseGeometry

#: Marker, colour and legend text of each node outcome (never colour alone).
OUTCOME_STYLE: dict[str, tuple[str, str]] = {
    "root": ("o", OKABE_ITO["black"]),
    "solved": ("*", OKABE_ITO["bluish_green"]),
    "subgoal": ("^", OKABE_ITO["blue"]),
    "blocked": ("X", OKABE_ITO["vermillion"]),
    "infeasible": ("x", "#888888"),
    "capped": ("s", OKABE_ITO["orange"]),
    "failed": ("D", OKABE_ITO["reddish_purple"]),
}


#: How densely the hand-off picture places the body along a path: 5 × coarser than the
#: planner's footprint, plenty for a picture and the sub-goal order.
HANDOFF_STEP = (FOOTPRINT_STEP * 5, FOOTPRINT_ANGLE * 5)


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


# ---------------------------------------------------------------------------- search tree


def _root_of(trace: SearchTrace, node: TraceNode) -> TraceNode:
    while node.parent is not None:
        node = trace.nodes[node.parent]
    return node


def tree_layout(trace: SearchTrace, root: int) -> dict[int, tuple[float, float]]:
    """Positions of every node under ``root``: x by a tidy leaf order, y = −(tree depth).

    A Level-2 push hangs under the Level-1 push its object blocked, and the retry of the
    Level-1 object hangs under the Level-2 push that made room: one row per tree depth.

    Parameters
    ----------
    trace
        The trace.
    root
        The id of a sub-goal root.

    Returns
    -------
    dict
        Node id → (x, y); leaves get consecutive x, a parent sits over its children's mean.

    Examples
    --------
    >>> from namo_edu.scenarios import fig4_scene
    >>> from namo_edu.planners import plan
    >>> trace = plan(fig4_scene(), "straight", seed=0).trace
    >>> pos = tree_layout(trace, 47)
    >>> pos[47][1], pos[53][1], pos[69][1], pos[98][1]  # root, o13 90°, o14 0°, retry o13 90°
    (0.0, -1.0, -2.0, -3.0)
    """
    kids: dict[int, list[int]] = {}
    for n in trace.nodes[root + 1:]:
        if n.status == "root":
            break
        if n.parent is not None:
            kids.setdefault(n.parent, []).append(n.id)
    pos: dict[int, tuple[float, float]] = {}
    leaf = [0.0]

    def place(i: int, depth: int) -> float:
        ch = kids.get(i, [])
        if not ch:
            x = leaf[0]
            leaf[0] += 1.0
        else:
            xs = [place(c, depth + 1) for c in ch]
            x = (xs[0] + xs[-1]) / 2
        pos[i] = (x, float(-depth))
        return x

    place(root, 0)
    return pos


def row_labels(trace: SearchTrace, pos: dict[int, tuple[float, float]]) -> dict[int, str]:
    """Row (tree depth) → label: ``sub-goal``, ``Level 1``, ``Level 2``, ``Level 2 retry``.

    Parameters
    ----------
    trace
        The trace.
    pos
        From :func:`tree_layout`.

    Returns
    -------
    dict
    """
    rows: dict[int, set[tuple[int, bool]]] = {}
    for i, (_, y) in pos.items():
        n = trace.nodes[i]
        rows.setdefault(int(-y), set()).add((n.level, n.object == n.goal and n.level > 1))
    out = {}
    for r, kinds in rows.items():
        if r == 0:
            out[r] = "sub-goal"
            continue
        level = max(k[0] for k in kinds)
        out[r] = f"Level {level} retry" if all(k[1] for k in kinds) else f"Level {level}"
    return out


def _nodes_so_far(trace: SearchTrace, step: int) -> int:
    """One more than the largest node id any event up to ``step`` mentions."""
    top = -1
    for ev in trace.events[: step + 1]:
        n = ev.node
        if n is not None and n > top:
            top = n
    return top + 1


def tree_nodes(trace: SearchTrace, step: int, *, whole: bool = False) -> list[TraceNode]:
    """The nodes of the sub-goal tree current at ``step``, root first, as far as it has grown.

    Parameters
    ----------
    trace
        The trace.
    step
        The cursor.
    whole
        All of the tree, also the nodes the search adds after ``step``.

    Returns
    -------
    list of TraceNode
        Empty between trees (see :func:`namo_edu.narration.current_node`).
    """
    node = nar.current_node(trace, step)
    if node is None:
        return []
    root = _root_of(trace, node)
    upto = len(trace.nodes) if whole else max(_nodes_so_far(trace, step), node.id + 1)
    out = [root]
    for n in trace.nodes[root.id + 1: upto]:
        if n.status == "root":
            break
        out.append(n)
    return out


def draw_search_tree(
    trace: SearchTrace, step: int, *, ax: Axes, current: int | None = None, legend: bool = True
) -> list[Any]:
    """Draw the sub-goal tree of the node at ``step``, as far as the search had grown it.

    Parameters
    ----------
    trace
        The trace.
    step
        The cursor (an event index).
    ax
        Axes to draw on.
    current
        The node to ring; by default the node the step concerns.
    legend
        Draw the legend of outcomes (the explorers show it as text beside the picture
        instead: a matplotlib legend costs a third of a step's drawing time).

    Returns
    -------
    list of Artist
        Edges, one scatter per outcome (labelled for the legend), the ring, labels.
    """
    from matplotlib.collections import LineCollection

    ax.set_axis_off()
    node = trace.nodes[current] if current is not None else nar.current_node(trace, step)
    if node is None:
        ax.text(0.5, 0.5, "no search yet:\nfootprint samples are drawn first", ha="center",
                va="center", transform=ax.transAxes, fontsize=9)
        return []
    root = _root_of(trace, node)
    pos = tree_layout(trace, root.id)
    upto = max(_nodes_so_far(trace, step), node.id + 1)
    shown = [i for i in pos if i < upto]
    artists: list[Any] = []
    xs = [p[0] for p in pos.values()]
    x0, x1 = min(xs) - 0.8, max(xs) + 0.8
    limit = root.depth_limit
    # The IDBFS depth limit: Level limit+1 is never searched in this round. With retries a
    # Level-L chain is 2L − 1 rows deep, so the band starts below row 2·limit − 1.
    band = 2 * limit if limit > 0 else 1
    lowest = -float(band + 1)
    ax.axhspan(lowest - 0.5, -band + 0.5, color="#DDDDDD", alpha=0.6, lw=0, zorder=0)
    ax.text(x1, -band + 0.4, f"Level {limit + 1}: beyond IDBFS depth {limit}", ha="right", va="top",
            fontsize=7, color="#444444")
    for row, text in row_labels(trace, pos).items():
        ax.text(x0 - 0.2, -row, text, ha="right", va="center", fontsize=8)
    segs = [[pos[i], pos[trace.nodes[i].parent]] for i in shown  # type: ignore[index]
            if trace.nodes[i].parent is not None and trace.nodes[i].parent in pos]
    lc = LineCollection(segs, colors="#999999", linewidths=0.6, zorder=1)
    ax.add_collection(lc)
    artists.append(lc)
    groups: dict[str, list[int]] = {}
    for i in shown:
        groups.setdefault(nar.outcome_of(trace.nodes[i]), []).append(i)
    for key, (marker, colour) in OUTCOME_STYLE.items():
        ids = groups.get(key, [])
        if not ids:
            continue
        label, icon = nar.OUTCOMES[key]
        artists.append(ax.scatter([pos[i][0] for i in ids], [pos[i][1] for i in ids], marker=marker,
                                  s=60 if key in ("root", "solved") else 28, c=colour, zorder=3,
                                  label=f"{icon} {label}", gid=f"outcome:{key}"))
    cx, cy = pos[node.id]
    artists.append(ax.scatter([cx], [cy], s=260, facecolors="none", edgecolors="black",
                              linewidths=2.0, zorder=4, gid="current"))
    artists.append(ax.annotate(nar.node_label(node), (cx, cy), xytext=(0, 12), textcoords="offset points",
                               ha="center", fontsize=8, zorder=5,
                               bbox={"boxstyle": "round", "fc": "white", "ec": "black", "lw": 0.6}))
    for i in shown:  # name the pushes that worked: they make the plan
        n = trace.nodes[i]
        if n.result in ("solved", "subgoal") and i != node.id:
            ax.annotate(f"{n.object} {nar.deg(n.angle)}", pos[i], xytext=(0, -12),
                        textcoords="offset points", ha="center", fontsize=7)
    ax.set_xlim(x0 - 2.5, x1 + 0.3)
    ax.set_ylim(lowest - 0.5, 0.9)
    if legend:
        ax.legend(loc="lower left", fontsize=7, frameon=False, ncol=2, bbox_to_anchor=(0.0, -0.02))
    return artists


def step_state(trace: SearchTrace, step: int, node: int | None = None) -> tuple[int, TraceNode | None, bool]:
    """What the world view shows at ``step``: a state, the node, and whether a push is drawn.

    At a push (and its blocking object, and a task queued because of it) the push is drawn
    from the state before it; at an expansion, the state its task starts from
    (:func:`namo_edu.narration.task_state`: for Level 2, the state before Level 1); between
    trees, the initial state.

    Parameters
    ----------
    trace
        The trace.
    step
        The cursor.
    node
        A node picked on the tree instead: its push is drawn.

    Returns
    -------
    tuple
        ``(state index, node or None, pushing)``; when ``pushing``, the state is the one
        the push started from.
    """
    ev = trace.events[step]
    n = trace.nodes[node] if node is not None else nar.current_node(trace, step)
    if n is None:
        return 0, None, False
    if n.status != "root" and (node is not None or ev.kind in ("push", "blocker", "solved")
                               or (ev.kind == "queued" and ev.node == n.id)):
        return n.before, n, True
    if node is None and ev.kind in ("expand", "level", "pruned", "queued"):
        return nar.task_state(trace, n), n, False
    return n.after, n, False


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


def draw_step_world(trace: SearchTrace, step: int, *, ax: Axes, node: int | None = None) -> list[Any]:
    """Draw the world at ``step``: the state, the footprint shaded, the push if there is one.

    Parameters
    ----------
    trace
        The trace (with its scene).
    step
        The cursor.
    ax
        Axes to draw on.
    node
        Show this node's state (and push) instead of the step's.

    Returns
    -------
    list of Artist
    """
    scene = scene_of(trace)
    ev = trace.events[step]
    artists: list[Any] = []
    ends = step_ends(trace, step)
    if node is None and ev.kind == "placement":
        d = ev.data
        artists += draw_world(scene, trace.states[0], ax=ax, highlight=d.get("objects", ()), ends=ends)
        if "path" in d:
            path = [Pose(*p) for p in d["path"]]
            (line,) = ax.plot([p.x for p in path], [p.y for p in path], color=COLOURS["footprint"],
                              lw=2, zorder=5, gid="candidate-path", label="candidate path")
            artists.append(line)
        else:
            artists += draw_footprint(straight_path(tuple(d["center"]), float(d["angle"]), scene.path),
                                      ax=ax, label="footprint sample")
        return artists
    if node is None and ev.kind == "shrink" and trace.rrt:
        att = trace.rrt[int(ev.data["attempt"])]
        artists += draw_world(scene, trace.states[0], ax=ax, ends=())
        artists += _draw_rrt_attempt(scene, att, ax)
        return artists
    state, n, pushing = step_state(trace, step, node)
    if n is None:
        return draw_world(scene, trace.states[state], ax=ax, ends=ends)
    root = _root_of(trace, n)
    # Name the objects this step is about: the sub-goal's, the push's, the queue's.
    names = {*root.overlap_before, n.subgoal, n.goal, *n.moved,
             *(x for x in (n.object, n.blocking) if x and x != "wall"),
             *(q.object for q in nar.queue_items(trace, step))}
    if pushing:
        artists += draw_push(scene, trace.states[n.before], node_outcome(trace, n), ax=ax, labels=names,
                             ends=ends)
    else:
        artists += draw_world(scene, trace.states[state], ax=ax, labels=names, ends=ends)
    artists += draw_footprint(region_geometry(trace, root.region), ax=ax)
    if n.region != root.region:  # a Level-k region: where the blocked object would go
        from matplotlib.patches import Polygon as Patch
        for poly in trace.regions[n.region]:
            patch = Patch(poly, closed=True, fill=False, edgecolor=OKABE_ITO["vermillion"],
                          linestyle=(0, (4, 2)), lw=1.2, zorder=2, gid="level-region",
                          label=f"region {n.object} must leave")
            ax.add_patch(patch)
            artists.append(patch)
    return artists


def search_figure(
    trace: SearchTrace, step: int, *, node: int | None = None, caption: bool = False,
    width: float = 10.0,
) -> Figure:
    """World beside tree at one step (the picture of :class:`~namo_edu.widgets.SearchTreeExplorer`).

    Parameters
    ----------
    trace
        A trace with its scene.
    step
        The cursor (event index).
    node
        Show this node instead of the step's (a click on the tree).
    caption
        Also write the header, the narration and the legend of outcomes on the figure (for
        exported PNGs and GIFs).
    width
        Figure width in inches.

    Returns
    -------
    matplotlib.figure.Figure
    """
    scene = scene_of(trace)
    x0, y0, x1, y1 = scene.room
    aspect = (y1 - y0) / (x1 - x0)
    # Fixed axes, no layout engine and no ticks: stepping must stay fast (< 150 ms).
    world_w = 0.46
    height = max(3.4, min(7.5, world_w * width * aspect + 0.5)) + (0.7 if caption else 0.0)
    fig = _figure(width, height, layout=None)
    bottom = (0.7 if caption else 0.05) / height
    top = 1.0 - (0.45 if caption else 0.3) / height
    world_ax = fig.add_axes((0.01, bottom, world_w, top - bottom))
    tree_ax = fig.add_axes((world_w + 0.1, bottom, 0.88 - world_w, top - bottom))
    draw_step_world(trace, step, ax=world_ax, node=node)
    world_ax.set_xlim(x0 - 0.6, x1 + 0.6)
    world_ax.set_ylim(y0 - 0.6, y1 + 0.6)
    world_ax.set_aspect("equal")
    world_ax.set_xticks([])
    world_ax.set_yticks([])
    world_ax.set_xlabel("")
    world_ax.set_ylabel("")
    world_ax.set_title(f"world ({x1 - x0:g} × {y1 - y0:g} cm)", fontsize=9)
    draw_search_tree(trace, step, ax=tree_ax, current=node, legend=caption)
    tree_ax.set_title("search tree", fontsize=9)
    if caption:
        info = nar.step_info(trace, step)
        fig.text(0.5, 1.0 - 0.08 / height, info.header, fontsize=10, ha="center", va="top")
        fig.text(0.01, 0.05 / height, "\n".join(textwrap.wrap(info.narration, 150)), fontsize=8,
                 va="bottom")
    return fig


# ---------------------------------------------------------------------------- RRT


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
    rungs = [(i, a) for i, a in enumerate(trace.rrt)
             if a["sample"] == att["sample"] and a["depth"] == att["depth"]]
    for i, a in rungs:
        ok = bool(a["success"])
        row = shrink_step(float(a["area"]))
        colour = OKABE_ITO["bluish_green"] if ok else OKABE_ITO["vermillion"]
        ladder_ax.barh(row, max(float(a["area"]), 0.01), height=0.7, color=colour,
                       alpha=1.0 if i == attempt else 0.35, edgecolor="black" if i == attempt else "none",
                       hatch="" if ok else "//")
        if i == attempt or ok:
            ladder_ax.text(max(float(a["area"]), 0.01) + 0.02, row,
                           f"scale {float(a['scale']):.2f} {'✓' if ok else '✗'}", va="center", fontsize=7)
    tried = sorted({shrink_step(float(a["area"])) for _, a in rungs})
    top = max([*tried, 5])
    ladder_ax.set_yticks(tried, [f"shrink step {r}" for r in tried], fontsize=6)
    ladder_ax.set_xticks([0, 0.5, 1.0])
    ladder_ax.set_ylim(top + 0.6, -0.6)
    ladder_ax.set_xlim(0, 1.45)
    ladder_ax.set_xlabel("body area (× full size)", fontsize=8)
    ladder_ax.set_title(f"shrink ladder, sample {att['sample']}", fontsize=9)
    ladder_ax.tick_params(labelsize=7)
    start = trace.states[0]
    if handoff and att.get("path"):
        path = [Pose(*p) for p in att["path"]]
        names = list(subgoals) if subgoals is not None else subgoals_along(scene, start, path, *HANDOFF_STEP)
        draw_world(scene, start, ax=world_ax, highlight=names, ends=attempt_ends(att))
        draw_footprint(path_footprint(scene, path, *HANDOFF_STEP)[1], ax=world_ax,
                       label="full-size body swept")
        p = np.asarray(att["path"], dtype=float)
        world_ax.plot(p[:, 0], p[:, 1], color="black", lw=1.5, zorder=5)
        for k, nm in enumerate(names, 1):
            c = shapely.Polygon(scene.polygons(start)[scene.index(nm)]).centroid
            world_ax.annotate(f"{k}", (c.x, c.y), xytext=(6, 6), textcoords="offset points",
                              fontsize=10, fontweight="bold", gid=f"subgoal:{nm}",
                              bbox={"boxstyle": "circle", "fc": "white", "ec": "black"})
        world_ax.set_title(f"hand-off: sub-goals {', '.join(names) or 'none'}", fontsize=9)
    else:
        draw_world(scene, start, ax=world_ax, labels=False, ends=())  # the trees matter here, not names
        _draw_rrt_attempt(scene, att, world_ax)
        world_ax.set_title(f"RRT-Connect at scale {float(att['scale']):.2f}: "
                           f"{'path found' if att['success'] else att['reason']}", fontsize=9)
    x0, y0, x1, y1 = scene.room
    world_ax.set_xlim(x0 - 0.6, x1 + 0.6)
    world_ax.set_ylim(y0 - 0.6, y1 + 0.6)
    world_ax.set_aspect("equal")
    world_ax.set_xticks([])  # ticks cost more to draw than the trees; the walls show the room
    world_ax.set_yticks([])
    world_ax.set_xlabel(f"{x1 - x0:g} × {y1 - y0:g} cm", fontsize=8)
    world_ax.set_ylabel("")
    if legend:
        world_ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7, frameon=False)
    if caption:
        fig.text(0.01, 0.01, "\n".join(textwrap.wrap(caption, 150)), fontsize=8, va="bottom")
    return fig


# ---------------------------------------------------------------------------- placement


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
    if caption:
        fig.text(0.01, 0.01, "\n".join(textwrap.wrap(caption, 150)), fontsize=8, va="bottom")
    return fig


# ---------------------------------------------------------------------------- IDBFS


def idbfs_rounds(trace: SearchTrace) -> list[dict[str, Any]]:
    """Per IDBFS depth limit: the nodes generated, pushes simulated and the repeated work.

    Parameters
    ----------
    trace
        The trace of a push planner (``straight`` or ``mincol``).

    Returns
    -------
    list of dict
        One dict per ``depth`` event: ``depth``, ``step`` (its event index), ``nodes`` (ids
        generated in the round), ``pushes`` (push nodes), ``repeated`` (push nodes whose
        object, angle and start state an earlier round already tried), ``levels`` (count of
        push nodes per level).
    """
    rounds: list[dict[str, Any]] = []
    for k, ev in enumerate(trace.events):
        if ev.kind == "depth":
            rounds.append({"depth": int(ev.data["depth"]), "step": k, "nodes": [], "pushes": 0,
                           "repeated": 0, "levels": {}})
        elif rounds and ev.kind in ("push", "subgoal") and ev.node is not None:
            rounds[-1]["nodes"].append(ev.node)
    seen: set[tuple[int, str | None, float | None]] = set()
    for r in rounds:
        mine = set()
        for i in r["nodes"]:
            n = trace.nodes[i]
            if n.status == "root":
                continue
            r["pushes"] += 1
            r["levels"][n.level] = r["levels"].get(n.level, 0) + 1
            key = (n.before, n.object, n.angle)
            if key in seen:
                r["repeated"] += 1
            mine.add(key)
        seen |= mine
    return rounds


def idbfs_figure(trace: SearchTrace, current: int | None = None, *, caption: str = "",
                 width: float = 10.0) -> Figure:
    """One small forest per IDBFS depth limit, side by side, the repeated work visible.

    Parameters
    ----------
    trace
        The trace of a push planner.
    current
        Index of the round to emphasise.
    caption
        Text under the figure.
    width
        Figure width in inches.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.collections import LineCollection

    rounds = idbfs_rounds(trace) or [{"depth": 0, "step": 0, "nodes": [], "pushes": 0,
                                       "repeated": 0, "levels": {}}]
    fig = _figure(width, 3.4 + (0.4 if caption else 0.0), layout="constrained")
    axes = fig.subplots(1, len(rounds), squeeze=False)[0]
    for idx, (ax, r) in enumerate(zip(axes, rounds, strict=True)):
        ax.set_axis_off()
        roots = [i for i in r["nodes"] if trace.nodes[i].status == "root"]
        offset = 0.0
        segs, pts = [], []
        for root in roots:
            pos = tree_layout(trace, root)
            span = max(p[0] for p in pos.values()) + 1.5
            for i, (x, y) in pos.items():
                pts.append((x + offset, y, nar.outcome_of(trace.nodes[i])))
                par = trace.nodes[i].parent
                if par is not None and par in pos:
                    segs.append([(x + offset, y), (pos[par][0] + offset, pos[par][1])])
            offset += span
        ax.add_collection(LineCollection(segs, colors="#AAAAAA", linewidths=0.4))
        for key, (marker, colour) in OUTCOME_STYLE.items():
            sel = [p for p in pts if p[2] == key]
            if sel:
                ax.scatter([p[0] for p in sel], [p[1] for p in sel], marker=marker, s=10, c=colour)
        ax.set_xlim(-1, max(offset, 1.0))
        ax.set_ylim(-3.5, 0.8)
        levels = ", ".join(f"L{lv}: {c}" for lv, c in sorted(r["levels"].items())) or "no push"
        ax.set_title(f"depth {r['depth']}: {r['pushes']} pushes\n({levels}; {r['repeated']} repeated)",
                     fontsize=8, fontweight="bold" if idx == current else "normal")
        if idx == current:
            ax.patch.set_visible(True)
            ax.set_facecolor("#FFF4D6")
            ax.set_axis_on()
            ax.set_xticks([])
            ax.set_yticks([])
    if caption:
        fig.text(0.01, 0.01, "\n".join(textwrap.wrap(caption, 150)), fontsize=8, va="bottom")
    return fig


__all__ = [
    "OUTCOME_STYLE",
    "TraceViewError",
    "draw_search_tree",
    "draw_step_world",
    "figure_png",
    "idbfs_figure",
    "idbfs_rounds",
    "node_outcome",
    "placement_figure",
    "region_geometry",
    "rrt_figure",
    "scene_of",
    "shrink_step",
    "step_state",
    "search_figure",
    "tree_layout",
    "tree_nodes",
]
