"""ipywidgets explorers that replay search traces — never re-run the search (design §3) — and a room editor.

* :class:`SearchTreeExplorer` — Level 1 / Level 2 search trees beside the world, step by
  step (paper Sec. IV-B, IV-C, Figs. 3–4);
* :class:`RRTExplorer` — the shrink ladder of RRT-Connect and the hand-off to the push
  planner (Sec. IV-A);
* :class:`PlacementExplorer` — occupancy grid ⊛ path mask = overlap map (Sec. IV-A);
* :class:`IDBFSExplorer` — one small tree per IDBFS depth limit (Sec. IV-C);
* :class:`Compare` — the three planners on one room: a table of their results and their
  explorers stepped together (Sec. V); :class:`SideBySide` steps any explorers together, and
  :func:`exercise_explorer` a learner's run of an exercise beside the reference's.

and one widget that edits instead of replaying:

* :class:`RoomEditor` — build or change a room (add, move, rotate, resize, delete objects; set
  the start and goal; load a paper room or a teaching scene; save a scenario file), see at
  once whether it is valid (:func:`~namo_edu.widgets.editor.room_problems`), plan it and
  step through the result in the explorer it opens.

Every explorer has the controls ``|◀ first``, ``◀ Back``, ``Step ▶``, ``last ▶|``, Play with
a speed, and a slider; it starts paused; ``step()``, ``back()``, ``goto(k)`` do what the
buttons do; and ``save_pngs``, ``save_gif`` and ``to_html`` export its steps (an offline
HTML player; ``player_html`` is that player for any page).
Display one by leaving it as the last expression of a notebook cell. Executed with
``NAMO_EDU_STATIC_PLAYER=1`` (as the documentation build does), the cell's output also holds
the offline player, which a static page shows in place of the live widget.
"""

from ._base import Explorer
from .compare import Compare, SideBySide, exercise_explorer
from .editor import RoomEditor, RoomProblem
from .idbfs import IDBFSExplorer
from .placement import PlacementExplorer
from .rrt import RRTExplorer
from .search_tree import SearchTreeExplorer

__all__ = ["Compare", "Explorer", "IDBFSExplorer", "PlacementExplorer", "RRTExplorer", "RoomEditor",
           "RoomProblem", "SearchTreeExplorer", "SideBySide", "exercise_explorer"]
