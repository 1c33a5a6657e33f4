"""The IDBFS explorer's picture: one small forest per IDBFS depth limit (paper Sec. IV-C).

Sec. IV-C: Iterative-Deepening BFS is an outer loop around the means-end BFS push search
that raises the maximum tree depth from 0 to ``L_max``; each round searches again from
scratch, so it repeats the pushes of the rounds before it. :func:`idbfs_rounds` counts per
round the nodes generated, the pushes per level and the repeated work;
:func:`idbfs_figure` draws the rounds' search trees (laid out by
:func:`~namo_edu.views.search.tree_layout`) side by side; the picture of
:class:`~namo_edu.widgets.IDBFSExplorer`.

matplotlib is imported inside the functions, as in :mod:`namo_edu.viz`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from .. import narration as nar
from ..trace import SearchTrace
from ._common import _figure, _write_caption
from .search import OUTCOME_STYLE, tree_layout

if TYPE_CHECKING:
    from matplotlib.figure import Figure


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
    _write_caption(fig, caption)
    return fig


__all__ = ["idbfs_figure", "idbfs_rounds"]
