"""Pictures of a search step: pure functions of a trace and a cursor (design §3.2).

Each ``*_figure`` function draws one step of a recorded search on a fresh Agg figure (no
pyplot, no global state) and never simulates or plans: everything comes from the
:class:`~namo_edu.trace.SearchTrace` (its scene, states, regions, nodes, events and RRT
attempts). The explorers in :mod:`namo_edu.widgets` show these figures as PNGs; the same
figures are what :meth:`namo_edu.widgets.Explorer.save_gif` and ``save_pngs`` export.
One module per explorer:

* :mod:`namo_edu.views.search` — :func:`search_figure`: the world (footprint shaded, the
  push as arrow + trail + ghost, the blocking object outlined) beside the search tree
  (layered by level, the IDBFS depth limit drawn as a band, outcomes as marker + colour +
  legend text, the current node ringed); paper Sec. IV-B, IV-C, Figs. 3–4.
* :mod:`namo_edu.views.rrt` — :func:`rrt_figure`: the shrink ladder and one RRT-Connect
  attempt's two trees, or the hand-off: the full-size body swept along the path, its
  objects numbered (Sec. IV-A).
* :mod:`namo_edu.views.placement` — :func:`placement_figure`: occupancy grid ⊛ path
  mask = overlap map, with the sampled placements (Sec. IV-A, Fig. 2).
* :mod:`namo_edu.views.idbfs` — :func:`idbfs_figure`: one small forest per IDBFS depth
  limit, side by side (Sec. IV-C).

What they share (the figure and its PNG, the scene of a trace, the start and goal a step
shows, regions and push outcomes of nodes) is in ``namo_edu.views._common``; every name is
re-exported here. matplotlib is imported inside the functions, as in :mod:`namo_edu.viz`.
"""

from ._common import (
    TraceViewError,
    attempt_ends,
    figure_png,
    node_outcome,
    region_geometry,
    scene_of,
    step_ends,
)
from ._common import _figure as _figure  # the benchmarks time a bare figure
from .idbfs import idbfs_figure, idbfs_rounds
from .placement import placement_figure
from .rrt import HANDOFF_STEP, rrt_figure, shrink_step
from .search import (
    OUTCOME_STYLE,
    draw_search_tree,
    draw_step_world,
    row_labels,
    search_figure,
    step_state,
    tree_layout,
    tree_nodes,
)

__all__ = [
    "HANDOFF_STEP",
    "OUTCOME_STYLE",
    "TraceViewError",
    "attempt_ends",
    "draw_search_tree",
    "draw_step_world",
    "figure_png",
    "idbfs_figure",
    "idbfs_rounds",
    "node_outcome",
    "placement_figure",
    "region_geometry",
    "row_labels",
    "rrt_figure",
    "scene_of",
    "search_figure",
    "shrink_step",
    "step_ends",
    "step_state",
    "tree_layout",
    "tree_nodes",
]
