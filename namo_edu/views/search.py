"""The search tree explorer's picture: the world beside the search tree (paper Sec. IV-B, IV-C, Figs. 3–4).

Sec. IV-B: the means-end BFS push search clears each sub-goal (an object overlapping the
footprint) with Level 1 pushes of that object; when a push is stopped by a blocking
object, Level 2 pushes that blocking object out of the way and the Level 1 object is
tried again, and so on to Level k. Sec. IV-C: an IDBFS depth limit bounds the levels.

:func:`search_figure` draws one step of such a search: the world (footprint shaded, the
push as arrow + trail + ghost, the blocking object outlined) beside the search tree
(layered by level, the IDBFS depth limit drawn as a band, outcomes as marker + colour +
legend text, the current node ringed); the picture of
:class:`~namo_edu.widgets.SearchTreeExplorer`. At a shrink step of the minimal collision
planner the world shows the RRT-Connect attempt instead (:mod:`namo_edu.views.rrt`).

matplotlib is imported inside the functions, as in :mod:`namo_edu.viz`.
"""

from __future__ import annotations

import textwrap
from typing import TYPE_CHECKING, Any

from .. import narration as nar
from ..geometry import straight_path
from ..model import Pose
from ..trace import SearchTrace, TraceNode
from ..viz import COLOURS, OKABE_ITO, draw_footprint, draw_push, draw_world
from ._common import _figure, _frame_room, node_outcome, region_geometry, scene_of, step_ends
from .rrt import _draw_rrt_attempt

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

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
    _frame_room(world_ax, scene)
    world_ax.set_title(f"world ({x1 - x0:g} × {y1 - y0:g} cm)", fontsize=9)
    draw_search_tree(trace, step, ax=tree_ax, current=node, legend=caption)
    tree_ax.set_title("search tree", fontsize=9)
    if caption:
        info = nar.step_info(trace, step)
        fig.text(0.5, 1.0 - 0.08 / height, info.header, fontsize=10, ha="center", va="top")
        fig.text(0.01, 0.05 / height, "\n".join(textwrap.wrap(info.narration, 150)), fontsize=8,
                 va="bottom")
    return fig


__all__ = [
    "OUTCOME_STYLE",
    "draw_search_tree",
    "draw_step_world",
    "row_labels",
    "search_figure",
    "step_state",
    "tree_layout",
    "tree_nodes",
]
