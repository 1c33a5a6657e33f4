"""Edit the world: build or change a room, see at once whether it is valid, plan it, explore it.

:class:`RoomEditor` (issue #13, item 4; teaching.md "Edit the world") adds, moves, rotates,
resizes and deletes objects, sets the start and goal poses, loads a paper room (Sec. V) or
a teaching scene and saves a ``namo-edu/scenario@1`` file (design §4.1) that
``namo-edu plan FILE`` reads. A room with problems — two objects overlapping, an object
outside the walls, a start or goal body outside the room — is drawn as such, its problems
listed in words, and cannot be planned or saved. The Plan button runs
:func:`namo_edu.planners.plan` and opens the explorer of the result under the editor.

The rules are the pure function :func:`room_problems` (no widgets), the same rules as the
scenario files', so that every room the editor calls valid saves to a file the command line
reads. Pure ipywidgets and matplotlib (a PNG in an ``ipywidgets.Image``): it runs in
JupyterLab, VS Code, Colab and Voilà, and headless, where a test sets widget values and
calls ``button.click()``.

Units: cm, and rad in the Python API; the sliders show angles in degrees.
"""

from __future__ import annotations

import base64
import html
import io
import math
import os
from collections.abc import Callable, Sequence
from contextlib import ExitStack
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any, cast

import ipywidgets as W
import numpy as np
import shapely

from .. import scenarios as sc
from ..files import load_scenario, save_scenario
from ..geometry import polygon, robot_body
from ..model import (
    NamoError,
    Obstacle,
    Point,
    Pose,
    Scenario,
    convexity_problem,
    place_points,
    polygon_centroid,
    polygons_overlap,
    rectangle,
)
from ..planners import PLANNERS, PlanResult
from ..planners import plan as run_planner
from ._base import LABEL_STYLE, control_layout, wrapping_row

if TYPE_CHECKING:
    from matplotlib.artist import Artist
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from ._base import Explorer

#: The choice of the "load" drop-down that builds a paper room (the others: teaching scenes).
PAPER_ROOM_CHOICE = "paper room"
#: Set to ``1`` for the small budgets of the test suite and the docs (as the notebooks do).
FAST_ENV = "NAMO_EDU_FAST"
#: The Plan button's search settings in fast mode: 2 footprint samples per IDBFS depth,
#: L_max = 2, 10 s (the notebooks' fast parameters).
FAST_PLAN_OPTIONS: dict[str, Any] = {"samples": 2, "max_level": 2, "time_limit": 10.0}
#: The Plan button's search settings otherwise: the paper's 20 samples and L_max = 3, 60 s.
PLAN_OPTIONS: dict[str, Any] = {"samples": 20, "max_level": 3, "time_limit": 60.0}
#: The side (cm) of an added square when the room has no object to take the size from.
DEFAULT_SIDE = 2.5
#: How far (fraction of the room's longer side) the position sliders reach past the walls,
#: so that an object can be dragged out of the room (and shown as invalid).
SLIDER_MARGIN = 0.15
#: Added to the result line once the room is edited after planning.
STALE = " (planned before your last edit)"
_EDGE = 1e-9  # cm: a robot body this close to a wall is inside the room


def default_plan_options() -> dict[str, Any]:
    """The Plan button's search settings: :data:`FAST_PLAN_OPTIONS` under ``NAMO_EDU_FAST=1``.

    Returns
    -------
    dict
        Fields of :class:`~namo_edu.push_search.SearchSettings` (a copy), else
        :data:`PLAN_OPTIONS`.
    """
    return dict(FAST_PLAN_OPTIONS if os.environ.get(FAST_ENV) == "1" else PLAN_OPTIONS)


class RoomError(NamoError):
    """A room with problems was asked to be planned or saved; the message lists them.

    Takes the arguments of :class:`~namo_edu.model.NamoError`.
    """


# ---------------------------------------------------------------------------- the rules


@dataclass(frozen=True, slots=True)
class RoomProblem:
    """One problem of a room: the objects (or ``"start"``/``"goal"``) at fault, in words.

    Parameters
    ----------
    names : tuple of str
        The objects it concerns, or ``("start",)`` / ``("goal",)``.
    text : str
        The problem in words, e.g. ``"o21 overlaps o5"``.
    """

    names: tuple[str, ...]
    text: str


def _outside(vertices: Sequence[Point], room: tuple[float, float, float, float], tol: float) -> bool:
    x0, y0, x1, y1 = room
    return any(not (x0 - tol <= x <= x1 + tol and y0 - tol <= y <= y1 + tol) for x, y in vertices)


def _boxes_meet(a: Sequence[Point], b: Sequence[Point]) -> bool:
    """Do the bounding boxes of two polygons meet? (A cheap test before the exact one.)"""
    return (min(p[0] for p in a) < max(p[0] for p in b) and min(p[0] for p in b) < max(p[0] for p in a)
            and min(p[1] for p in a) < max(p[1] for p in b) and min(p[1] for p in b) < max(p[1] for p in a))


def find_room_problems(scenario: Scenario) -> list[RoomProblem]:
    """Every reason ``scenario`` cannot be planned or saved, with the objects at fault.

    The rules of the scenario files (design §4.1), so that a room without problems is one
    ``namo-edu plan FILE`` reads: object names are unique; each object is a convex polygon
    inside the walls; no two objects overlap by more than a touch (area > 0: objects that
    share an edge or a corner are fine); and the robot body at the start and at the goal
    pose lies inside the room (paper Sec. III: a pose is "only valid if … the rigid body …
    fits within the rectangle"). Objects under the start or goal body are no problem: they
    are part of every footprint.

    Parameters
    ----------
    scenario
        The room to check.

    Returns
    -------
    list of RoomProblem
        In this order: names, shapes, walls, overlaps (in object order), start, goal; empty
        for a valid room.
    """
    found: list[RoomProblem] = []
    seen: set[str] = set()
    for o in scenario.obstacles:
        if o.name in seen:
            found.append(RoomProblem((o.name,), f"two objects are named {o.name}"))
        seen.add(o.name)
        shape = convexity_problem(o.vertices)
        if shape:
            found.append(RoomProblem((o.name,), f"{o.name}: {shape}"))
        elif _outside(o.vertices, scenario.room, 0.0):
            found.append(RoomProblem((o.name,), f"{o.name} is outside the walls"))
    obstacles = scenario.obstacles
    for i, a in enumerate(obstacles):
        for b in obstacles[i + 1:]:
            if _boxes_meet(a.vertices, b.vertices) and polygons_overlap(a.vertices, b.vertices):
                found.append(RoomProblem((a.name, b.name), f"{a.name} overlaps {b.name}"))
    for which, pose in (("start", scenario.start), ("goal", scenario.goal)):
        body = rectangle(pose, scenario.robot.length, scenario.robot.width)
        if _outside(body, scenario.room, _EDGE):
            found.append(RoomProblem((which,), f"the {which} body is outside the room"))
    return found


def room_problems(scenario: Scenario) -> list[str]:
    """Why ``scenario`` cannot be planned, in words; empty for a valid room.

    The texts of :func:`find_room_problems` (see there for the rules).

    Parameters
    ----------
    scenario
        The room to check.

    Returns
    -------
    list of str
        E.g. ``["o5 overlaps o21", "the goal body is outside the room"]``.

    Examples
    --------
    >>> from namo_edu.scenarios import fig3_scene
    >>> room_problems(fig3_scene())
    []
    >>> scene = fig3_scene()
    >>> o13 = scene.obstacle("o13")
    >>> moved = Obstacle("o13", o13.placed(Pose(11.0, 4.0)))  # onto o11
    >>> room_problems(replace(scene, obstacles=(scene.obstacles[0], moved)))
    ['o11 overlaps o13']
    """
    return [p.text for p in find_room_problems(scenario)]


def free_spot(scenario: Scenario, side: float) -> Pose:
    """Where a ``side`` × ``side`` square fits, touching nothing: the free place nearest the centre.

    The square must lie inside the walls and clear of every object and of the start and
    goal bodies; candidates are the room's centre, then a grid of quarter-side spacing,
    nearest the centre first.

    Parameters
    ----------
    scenario
        The room.
    side
        The square's side (cm).

    Returns
    -------
    Pose
        The square's centre (heading 0); the room's centre when no place is free.

    Examples
    --------
    >>> from namo_edu.scenarios import fig3_scene
    >>> free_spot(fig3_scene(), 2.0)
    Pose(x=9.5, y=4.0, theta=0.0)
    """
    x0, y0, x1, y1 = scenario.room
    centre = ((x0 + x1) / 2, (y0 + y1) / 2)
    h = side / 2 + sc.GAP
    step = side / 4
    xs = np.concatenate([[centre[0]], np.arange(x0 + h, x1 - h + 1e-9, step)])
    ys = np.concatenate([[centre[1]], np.arange(y0 + h, y1 - h + 1e-9, step)])
    gx, gy = (g.ravel() for g in np.meshgrid(xs, ys))
    order = np.argsort(np.hypot(gx - centre[0], gy - centre[1]), kind="stable")
    taken = [polygon(o.vertices) for o in scenario.obstacles]
    taken += [robot_body(p, scenario.robot) for p in (scenario.start, scenario.goal)]
    boxes = shapely.box(gx - h, gy - h, gx + h, gy + h)
    inside = (gx - h >= x0) & (gx + h <= x1) & (gy - h >= y0) & (gy + h <= y1)
    free = inside & ~shapely.intersects(boxes, shapely.union_all(taken))
    hits = [int(k) for k in order if free[k]]
    if not hits:
        return Pose(*centre)
    return Pose(float(gx[hits[0]]), float(gy[hits[0]]))


def next_name(names: Sequence[str]) -> str:
    """A fresh object name: ``o`` and one more than the largest number of an ``o<k>`` name.

    Parameters
    ----------
    names
        The names taken.

    Returns
    -------
    str

    Examples
    --------
    >>> next_name(["o11", "o12", "shelf1"]), next_name([])
    ('o13', 'o1')
    """
    numbers = [int(n[1:]) for n in names if n.startswith("o") and n[1:].isdigit()]
    k = max(numbers, default=0) + 1
    while f"o{k}" in names:
        k += 1
    return f"o{k}"


# ---------------------------------------------------------------------------- the objects


@dataclass(frozen=True, slots=True)
class _Item:
    """An object as the editor edits it: a shape in its own frame and a pose.

    The frame's origin is the centroid and its x axis the polygon's first edge (for the
    rectangles of :func:`~namo_edu.model.rectangle`, their heading). ``vertices`` are the
    world corners: those read, until the object is edited, so that a room read and saved
    again is the same file.
    """

    name: str
    local: tuple[Point, ...]
    pose: Pose
    movable: bool
    vertices: tuple[Point, ...]

    @classmethod
    def of(cls, o: Obstacle) -> _Item:
        (ax, ay), (bx, by) = o.vertices[0], o.vertices[1]
        theta = math.atan2(by - ay, bx - ax)
        local = place_points(o.local_vertices, Pose(0.0, 0.0, -theta))
        return cls(o.name, local, Pose(*o.centroid, theta), o.movable, o.vertices)

    @classmethod
    def square(cls, name: str, pose: Pose, side: float) -> _Item:
        local = rectangle(Pose(0.0, 0.0), side, side)
        return cls(name, local, pose, True, place_points(local, pose))

    @property
    def size(self) -> tuple[float, float]:
        xs, ys = [p[0] for p in self.local], [p[1] for p in self.local]
        return max(xs) - min(xs), max(ys) - min(ys)

    def at(self, pose: Pose) -> _Item:
        return replace(self, pose=pose, vertices=place_points(self.local, pose))

    def resized(self, width: float, height: float) -> _Item:
        w, h = self.size
        local = tuple((x * width / w, y * height / h) for x, y in self.local)
        return replace(self, local=local, vertices=place_points(local, self.pose))

    def obstacle(self) -> Obstacle:
        return Obstacle(self.name, self.vertices, self.movable)


# ---------------------------------------------------------------------------- the picture


def _canvas_png(fig: Figure) -> bytes:
    """The canvas as it is now (no new draw), as PNG bytes."""
    from PIL import Image

    rgba = np.asarray(fig.canvas.buffer_rgba())  # type: ignore[attr-defined]
    buf = io.BytesIO()
    Image.fromarray(rgba[..., :3]).save(buf, format="PNG", compress_level=1)
    return buf.getvalue()


class _Picture:
    """The room drawn in layers, so that dragging an object redraws only that object.

    Three layers, each kept as a saved copy of the canvas (blitting):

    1. the frame — axes, ticks and labels — drawn once per room size;
    2. the world — :func:`namo_edu.viz.draw_world`'s walls, objects, labels, start and goal,
       objects with a problem marked — redrawn over the frame when the world or its
       problems change (the selected object and its label left out);
    3. the selected object and its label, redrawn over the world at every move.

    Every artist is drawn with ``draw_artist`` (they are matplotlib's "animated" artists),
    so a drag never redraws the axes or the other objects.
    """

    dpi = 80

    def __init__(self) -> None:
        self.fig: Figure | None = None
        self.axes: Axes | None = None
        self.room: tuple[float, ...] = ()
        self.frame: Any = None
        self.world: Any = None
        self.artists: list[Artist] = []
        self.by_gid: dict[str | None, Artist] = {}
        self.live: list[Artist] = []
        self.selected: str | None = None
        self.problems: tuple[str, ...] | None = None
        self._saved: list[tuple[Artist, dict[str, Any]]] = []

    def show(self, scenario: Scenario, selected: str | None, problems: list[RoomProblem], *,
             rebuild: bool) -> bytes:
        """The picture after an edit; ``rebuild`` unless only the selected object changed."""
        if rebuild or self.fig is None or selected is None or selected != self.selected:
            self._build(scenario, selected)
        else:
            vertices = scenario.obstacle(selected).vertices
            patch, label = self.live
            patch.set_xy(list(vertices))  # type: ignore[attr-defined]
            label.set_position(polygon_centroid(vertices))  # type: ignore[attr-defined]
        texts = tuple(p.text for p in problems)
        if rebuild or texts != self.problems:
            self._restyle(problems)
            self._compose()
            self.problems = texts
        return self._blit()

    def _build(self, scenario: Scenario, selected: str | None) -> None:
        from ..viz import draw_world

        for a in self.artists:
            a.remove()
        if self.fig is None or scenario.room != self.room:
            self._new_frame(scenario)
        self.artists = draw_world(scenario, ax=cast("Axes", self.axes),
                                  highlight=(selected,) if selected else ())
        for a in self.artists:
            a.set_animated(True)
        self.by_gid = {a.get_gid(): a for a in self.artists}
        self.live = [self.by_gid[f"{kind}:{selected}"] for kind in ("object", "label")] if selected else []
        self.selected = selected
        self._saved = []
        self.problems = None

    def _new_frame(self, scenario: Scenario) -> None:
        """A figure of the room's size; its layout fixed after one draw; the frame saved."""
        from ..viz import draw_world

        artists = draw_world(scenario)  # the figure the explorers draw the room in
        fig = cast("Figure", artists[0].figure)
        self.axes = cast("Axes", artists[0].axes)
        fig.set_dpi(self.dpi)
        fig.canvas.draw()  # constrained layout, once
        fig.set_layout_engine("none")
        for a in artists:
            a.remove()
        fig.canvas.draw()
        self.fig, self.room = fig, scenario.room
        self.frame = fig.canvas.copy_from_bbox(fig.bbox)  # type: ignore[attr-defined]

    def _restyle(self, problems: list[RoomProblem]) -> None:
        """Mark the objects (and start or goal bodies) with a problem; unmark the others."""
        from matplotlib.artist import getp

        from ..viz import COLOURS

        for artist, props in reversed(self._saved):
            artist.set(**props)
        self._saved = []
        for name in dict.fromkeys(n for p in problems for n in p.names):
            for gid, props in _invalid_style(name, name == self.selected, COLOURS["blocker"]):
                artist = self.by_gid[gid]
                self._saved.append((artist, {k: getp(artist, k) for k in props}))
                artist.set(**props)

    def _compose(self) -> None:
        """Draw the world over the frame, all but the selected object; save it."""
        fig = cast("Figure", self.fig)
        fig.canvas.restore_region(self.frame)  # type: ignore[attr-defined]
        for a in sorted(self.artists, key=lambda a: a.get_zorder()):
            if a not in self.live:
                fig.draw_artist(a)
        self.world = fig.canvas.copy_from_bbox(fig.bbox)  # type: ignore[attr-defined]

    def _blit(self) -> bytes:
        fig = cast("Figure", self.fig)
        fig.canvas.restore_region(self.world)  # type: ignore[attr-defined]
        for a in self.live:
            fig.draw_artist(a)
        return _canvas_png(fig)


def _invalid_style(name: str, selected: bool, colour: str) -> list[tuple[str, dict[str, Any]]]:
    """How an object (or the start or goal body) with a problem is drawn: by artist gid.

    Dashed and hatched in ``colour``, "✗" in its label: never colour alone. A selected
    object keeps its black outline.
    """
    if name in ("start", "goal"):
        return [(f"robot:{name}", {"edgecolor": colour, "linestyle": ":"}),
                (f"robot:{name}:heading", {"color": colour}),
                (f"robot:{name}:label", {"text": f"{name} ✗", "color": colour})]
    patch: dict[str, Any] = {"facecolor": "#F6D1B8", "hatch": "\\\\\\\\", "linestyle": "--"}
    if not selected:
        patch.update(edgecolor=colour, linewidth=2.0)
    return [(f"object:{name}", patch), (f"label:{name}", {"text": f"{name} ✗", "color": colour})]


# ---------------------------------------------------------------------------- the widget


def _slider(description: str, lo: float, hi: float, step: float = 0.01) -> W.FloatSlider:
    return W.FloatSlider(min=lo, max=hi, step=step, value=lo, description=description,
                         style=LABEL_STYLE, layout=control_layout("300px"))


def _pose_row(which: str, room: tuple[float, float, float, float]) -> tuple[W.FloatSlider, ...]:
    x0, y0, x1, y1 = room
    return (_slider(f"{which} x (cm)", x0, x1), _slider(f"{which} y (cm)", y0, y1),
            _slider(f"{which} θ (°)", -180.0, 180.0, 1.0))


class RoomEditor:
    """Build or change a room, see whether it is valid, save it, plan it, step through the plan.

    The picture shows the room as the explorers draw it (:func:`namo_edu.viz.draw_world`):
    the selected object outlined in black, objects and start/goal bodies with a problem
    dashed and hatched in vermillion with "✗" in their label; the problems are listed in
    words under it (:func:`room_problems`), and while there are any the Plan button is
    disabled. Every control calls a method of the same name, so a notebook (or a test)
    can do in Python what a learner does with the mouse.

    Parameters
    ----------
    scenario
        The room to start from; Fig. 3's scene by default.
    plan_options
        Search settings the Plan button passes to :func:`namo_edu.planners.plan`; by default
        :func:`default_plan_options` (small budgets under ``NAMO_EDU_FAST=1``).

    Attributes
    ----------
    scene, clutter, room_layout, room_seed : ipywidgets widgets
        What the ``load_btn`` (Load) builds: a teaching scene or a paper room of that
        clutter, layout and seed.
    object_picker : ipywidgets.Dropdown
        The selected object (its name).
    add_btn, delete_btn : ipywidgets.Button
        Add a square / delete the selected object.
    movable : ipywidgets.Checkbox
        Whether the selected object can be pushed.
    obj_x, obj_y, obj_theta, obj_width, obj_height : ipywidgets.FloatSlider
        The selected object's centroid (cm), rotation (degrees) and size (cm) along and
        across its first edge.
    start_x, start_y, start_theta, goal_x, goal_y, goal_theta : ipywidgets.FloatSlider
        The start and goal poses (cm, degrees).
    image : ipywidgets.Image
        The picture (PNG).
    issues : ipywidgets.HTML
        The room's problems in words, or that it is valid.
    filename, save_btn, open_btn, file_status : ipywidgets widgets
        Save the room to / read it from a scenario file, and what happened.
    planner, plan_seed, plan_btn, result_line : ipywidgets widgets
        Plan with a planner and a seed; the result in one line.
    explorer_box : ipywidgets.VBox
        The explorer of the last plan (:attr:`explorer`).
    explorer : Explorer or None
        :class:`~namo_edu.widgets.SearchTreeExplorer` for ``straight`` and ``mincol``,
        :class:`~namo_edu.widgets.RRTExplorer` for ``rrt``.
    result : PlanResult or None
        The last plan.
    widget : ipywidgets.VBox
        Everything, for display (the editor displays itself as the last value of a cell).

    Examples
    --------
    >>> from namo_edu.scenarios import fig3_scene
    >>> editor = RoomEditor(fig3_scene())
    >>> editor.add()
    'o15'
    >>> editor.move("o15", x=12.0)  # onto o11
    >>> editor.problems, editor.plan_btn.disabled
    (['o11 overlaps o15'], True)
    """

    def __init__(self, scenario: Scenario | None = None, *,
                 plan_options: dict[str, Any] | None = None) -> None:
        self.plan_options = default_plan_options() if plan_options is None else dict(plan_options)
        self._picture = _Picture()
        self._syncing = False
        self._shown: dict[int, float] = {}  # id(slider) -> the value the editor last showed in it
        self._scenario: Scenario | None = None
        self._items: dict[str, _Item] = {}
        self._selected: str | None = None
        self.explorer: Explorer | None = None
        self.result: PlanResult | None = None
        self._make_controls()
        self.set_scenario(scenario or sc.fig3_scene())
        self._wire()
        self.widget = self._layout()

    # ------------------------------------------------------------------ building

    def _make_controls(self) -> None:
        scenes = [PAPER_ROOM_CHOICE, *sc.TEACHING_SCENES]
        self.scene = W.Dropdown(options=scenes, value=scenes[1] if len(scenes) > 1 else scenes[0],
                                description="load", style=LABEL_STYLE, layout=control_layout("190px"))
        self.clutter = W.Dropdown(options=[(f"{round(100 * c)} %", c) for c in sc.PAPER_CLUTTER],
                                  value=0.43, description="clutter", style=LABEL_STYLE,
                                  layout=control_layout("140px"))
        self.room_layout = W.Dropdown(options=list(sc.LAYOUTS), value="grid", description="layout",
                                 style=LABEL_STYLE, layout=control_layout("160px"))
        self.room_seed = W.BoundedIntText(value=0, min=0, max=10**6, description="seed",
                                          style=LABEL_STYLE, layout=control_layout("120px"))
        self.load_btn = W.Button(description="Load", tooltip="load this room (your edits are lost)",
                                 layout=control_layout())
        self.object_picker = W.Dropdown(description="object", style=LABEL_STYLE,
                                        layout=control_layout("170px"))
        self.add_btn = W.Button(description="Add", tooltip="add a square at a free spot",
                                layout=control_layout())
        self.delete_btn = W.Button(description="Delete", tooltip="delete the selected object",
                                   layout=control_layout())
        self.movable = W.Checkbox(value=True, description="movable", indent=False, layout=control_layout())
        room = (0.0, 0.0, 1.0, 1.0)  # set_scenario sets the ranges
        self.obj_x, self.obj_y, self.obj_theta = _pose_row("object", room)
        self.obj_width = _slider("width (cm)", 0.1, 1.0)
        self.obj_height = _slider("height (cm)", 0.1, 1.0)
        self.start_x, self.start_y, self.start_theta = _pose_row("start", room)
        self.goal_x, self.goal_y, self.goal_theta = _pose_row("goal", room)
        self.image = W.Image(format="png", layout=W.Layout(width="auto", max_width="100%"))
        self.image.add_class("namo-view")
        self.issues = W.HTML()
        self.issues.add_class("namo-issues")
        self.filename = W.Text(value="room.json", description="file", style=LABEL_STYLE,
                               layout=control_layout("260px"))
        self.save_btn = W.Button(description="Save", tooltip="write the room as a scenario file",
                                 layout=control_layout())
        self.open_btn = W.Button(description="Open", tooltip="read a scenario file", layout=control_layout())
        self.file_status = W.HTML()
        self.planner = W.Dropdown(options=list(PLANNERS), value="straight", description="planner",
                                  style=LABEL_STYLE, layout=control_layout("170px"))
        self.plan_seed = W.BoundedIntText(value=0, min=0, max=10**6, description="plan seed",
                                          style=LABEL_STYLE, layout=control_layout("150px"))
        self.plan_btn = W.Button(description="Plan", button_style="primary", tooltip="plan this room",
                                 layout=control_layout())
        self.result_line = W.HTML()
        self.result_line.add_class("namo-result")
        self.explorer_box = W.VBox()

    def _wire(self) -> None:
        """Connect every control to the method it stands for."""
        def on(widget: W.Widget, fn: Callable[[Any], None]) -> None:
            def changed(change: dict[str, Any]) -> None:
                if not (self._syncing or self._echoed(widget, change["new"])):
                    fn(change["new"])

            widget.observe(changed, names="value")

        self.load_btn.on_click(lambda _: self._guarded(self.file_status, self.load_choice))
        self.scene.observe(lambda _: self._enable_paper_controls(), names="value")
        on(self.object_picker, lambda v: None if v is None else self.select(str(v)))
        self.add_btn.on_click(lambda _: self.add())
        self.delete_btn.on_click(lambda _: self.delete())
        on(self.movable, lambda v: self._edit_selected(lambda n: self.set_movable(n, bool(v))))
        on(self.obj_x, lambda v: self._edit_selected(lambda n: self.move(n, x=float(v))))
        on(self.obj_y, lambda v: self._edit_selected(lambda n: self.move(n, y=float(v))))
        on(self.obj_theta, lambda v: self._edit_selected(lambda n: self.move(n, theta=math.radians(v))))
        on(self.obj_width, lambda v: self._edit_selected(lambda n: self.resize(n, width=float(v))))
        on(self.obj_height, lambda v: self._edit_selected(lambda n: self.resize(n, height=float(v))))
        on(self.start_x, lambda v: self.set_start(x=float(v)))
        on(self.start_y, lambda v: self.set_start(y=float(v)))
        on(self.start_theta, lambda v: self.set_start(theta=math.radians(v)))
        on(self.goal_x, lambda v: self.set_goal(x=float(v)))
        on(self.goal_y, lambda v: self.set_goal(y=float(v)))
        on(self.goal_theta, lambda v: self.set_goal(theta=math.radians(v)))
        self.save_btn.on_click(lambda _: self._on_file(self.save))
        self.open_btn.on_click(lambda _: self._on_file(self.load))
        self.plan_btn.on_click(lambda _: self._guarded(self.result_line, self.plan))
        self._enable_paper_controls()

    def _layout(self) -> W.VBox:
        load_row = wrapping_row([self.scene, self.clutter, self.room_layout, self.room_seed, self.load_btn])
        controls = W.VBox([
            wrapping_row([self.object_picker, self.add_btn, self.delete_btn, self.movable]),
            self.obj_x, self.obj_y, self.obj_theta, self.obj_width, self.obj_height,
            W.HTML("<b>start and goal</b>"),
            self.start_x, self.start_y, self.start_theta, self.goal_x, self.goal_y, self.goal_theta,
        ], layout=W.Layout(flex="0 1 auto"))
        body = W.HBox([self.image, controls], layout=W.Layout(flex_flow="row wrap", align_items="flex-start",
                                                                grid_gap="4px 16px"))
        file_row = wrapping_row([self.filename, self.save_btn, self.open_btn, self.file_status])
        plan_row = wrapping_row([self.planner, self.plan_seed, self.plan_btn, self.result_line])
        return W.VBox([load_row, body, self.issues, file_row, plan_row, self.explorer_box])

    def _enable_paper_controls(self) -> None:
        off = self.scene.value != PAPER_ROOM_CHOICE
        self.clutter.disabled = self.room_layout.disabled = self.room_seed.disabled = off

    def _echoed(self, widget: W.Widget, value: Any) -> bool:
        """Is this slider value the page sending back what the editor showed, not a learner's move?

        In a browser, a value set from Python comes back snapped to the slider's step (12.395
        returns as 12.4, 2.35 as 2.3500000000000014): taken as an edit, it would nudge the
        object, or, arriving late, move the object selected since. Within half a step of
        the value shown, it is ignored.
        """
        shown = self._shown.get(id(widget))
        step = getattr(widget, "step", None)
        return shown is not None and step is not None and abs(float(value) - shown) <= step / 2 + 1e-9

    def _show(self, slider: W.FloatSlider, value: float) -> None:
        """Show ``value`` in a slider (while syncing) and remember it (see :meth:`_echoed`)."""
        slider.value = value
        self._shown[id(slider)] = float(slider.value)

    @property
    def _sliders(self) -> tuple[W.FloatSlider, ...]:
        return (self.obj_x, self.obj_y, self.obj_theta, self.obj_width, self.obj_height,
                self.start_x, self.start_y, self.start_theta, self.goal_x, self.goal_y, self.goal_theta)

    def _guarded(self, line: W.HTML, action: Callable[[], object]) -> None:
        """Run what a button does; bad input (a :class:`NamoError`) is shown in ``line``."""
        try:
            action()
        except NamoError as exc:
            line.value = f'<span style="color:#D55E00">✗ {html.escape(str(exc), quote=False)}</span>'

    def _on_file(self, action: Callable[[str], None]) -> None:
        """The Save and Open buttons: ``action`` on the file name; errors shown beside them."""
        self._guarded(self.file_status, lambda: action(str(self.filename.value)))

    def _edit_selected(self, edit: Callable[[str], None]) -> None:
        if self._selected is not None:
            edit(self._selected)

    def _repr_mimebundle_(self, **kwargs: Any) -> Any:
        """The live widget (with the picture as PNG for pages without a kernel)."""
        bundle = self.widget._repr_mimebundle_(**kwargs)
        data = bundle[0] if isinstance(bundle, tuple) else bundle
        if isinstance(data, dict):
            data = {**data, "image/png": base64.b64encode(bytes(self.image.value)).decode("ascii"),
                    "text/plain": f"RoomEditor({self.scenario.name!r}): {self.issues_text()}"}
            return (data, bundle[1]) if isinstance(bundle, tuple) else data
        return bundle

    # ------------------------------------------------------------------ the room

    @property
    def scenario(self) -> Scenario:
        """The room as it is now (a :class:`~namo_edu.model.Scenario`, rebuilt after each edit)."""
        if self._scenario is None:
            base = self._base
            obstacles = tuple(item.obstacle() for item in self._items.values())
            self._scenario = replace(base, obstacles=obstacles, start=self._start, goal=self._goal)
        return self._scenario

    @property
    def problems(self) -> list[str]:
        """The room's problems in words (:func:`room_problems`); empty when it can be planned."""
        return room_problems(self.scenario)

    @property
    def selected(self) -> str | None:
        """The name of the selected object (None in a room without objects)."""
        return self._selected

    def pose(self, name: str) -> Pose:
        """The pose of an object: its centroid (cm) and its rotation (rad), as last set.

        Parameters
        ----------
        name
            The object's name.

        Returns
        -------
        Pose
        """
        return self._item(name).pose

    def size(self, name: str) -> tuple[float, float]:
        """An object's width along its first edge and its height across it (cm).

        Parameters
        ----------
        name
            The object's name.

        Returns
        -------
        tuple of float
        """
        return self._item(name).size

    def _item(self, name: str) -> _Item:
        if name not in self._items:
            raise RoomError("RoomEditor", "object", f"no object named {name!r} (objects: "
                            f"{', '.join(self._items) or 'none'})")
        return self._items[name]

    def set_scenario(self, scenario: Scenario) -> None:
        """Edit ``scenario`` from now on (what every way of loading ends in).

        Parameters
        ----------
        scenario
            The room; the first object is selected.
        """
        self._base = replace(scenario, obstacles=())
        self._items = {o.name: _Item.of(o) for o in scenario.obstacles}
        self._start, self._goal = scenario.start, scenario.goal
        self._selected = next(iter(self._items), None)
        with ExitStack() as stack:  # each slider's new range and value reach the page in one message
            for slider in self._sliders:
                stack.enter_context(slider.hold_sync())
            self._set_ranges(scenario)
            self._changed(full=True)

    def load_scene(self, name: str, *, clutter: float = 0.43, layout: sc.Layout = "grid",
                   seed: int = 0) -> None:
        """Load a teaching scene (``"fig3"``, ``"fig4"``, …) or a paper room (Sec. V).

        Parameters
        ----------
        name
            A key of :data:`namo_edu.scenarios.TEACHING_SCENES`, or :data:`PAPER_ROOM_CHOICE`.
        clutter, layout, seed
            The paper room's (see :func:`namo_edu.scenarios.paper_room`).

        Raises
        ------
        RoomError
            For an unknown scene.
        """
        if name == PAPER_ROOM_CHOICE:
            self.set_scenario(sc.paper_room(clutter, seed, layout=layout))
        elif name in sc.TEACHING_SCENES:
            self.set_scenario(sc.TEACHING_SCENES[name]())
        else:
            known = ", ".join([PAPER_ROOM_CHOICE, *sc.TEACHING_SCENES])
            raise RoomError("RoomEditor.load_scene", "name", f"unknown scene {name!r} (known: {known})")

    def load_choice(self) -> None:
        """Load what the ``load`` controls say (the Load button)."""
        self.load_scene(str(self.scene.value), clutter=float(self.clutter.value),
                        layout=self.room_layout.value, seed=int(self.room_seed.value))
        self.file_status.value = ""

    def load(self, path: str | os.PathLike[str]) -> None:
        """Read a ``namo-edu/scenario@1`` file (the Open button).

        Parameters
        ----------
        path
            The file.

        Raises
        ------
        ScenarioError
            If the file cannot be read or holds an invalid room (naming the field).
        """
        self.set_scenario(load_scenario(path))
        self.file_status.value = html.escape(f"read {os.fspath(path)}", quote=False)

    def save(self, path: str | os.PathLike[str]) -> None:
        """Write the room as a ``namo-edu/scenario@1`` file (the Save button), for ``namo-edu plan``.

        Parameters
        ----------
        path
            The file (written atomically).

        Raises
        ------
        RoomError
            If the room has problems (a file the command line would refuse).
        """
        self._refuse_invalid("save")
        save_scenario(self.scenario, path)
        self.file_status.value = html.escape(f"saved {os.fspath(path)}", quote=False)

    def _refuse_invalid(self, what: str) -> None:
        problems = self.problems
        if problems:
            raise RoomError(f"RoomEditor.{what}", "", f"cannot {what} a room with problems: "
                            + "; ".join(problems))

    # ------------------------------------------------------------------ edits

    def select(self, name: str) -> None:
        """Select an object: the position and size controls then edit it.

        Parameters
        ----------
        name
            The object's name.
        """
        self._item(name)
        if name != self._selected:
            self._selected = name
            self._changed(full=True)

    def add(self, side: float | None = None) -> str:
        """Add a movable square at the free place nearest the room's centre, and select it.

        Parameters
        ----------
        side
            Its side (cm); by default the mean side of the room's objects (as squares).

        Returns
        -------
        str
            The new object's name (see :func:`next_name`).
        """
        if side is None:
            areas = [o.area for o in self.scenario.obstacles]
            side = round(float(np.mean(np.sqrt(areas))), 2) if areas else DEFAULT_SIDE
        name = next_name(list(self._items))
        self._items[name] = _Item.square(name, free_spot(self.scenario, side), side)
        self._selected = name
        self._changed(full=True)
        return name

    def delete(self, name: str | None = None) -> None:
        """Delete an object (the selected one by default); the next one is selected.

        Parameters
        ----------
        name
            The object's name.
        """
        name = name or self._selected
        if name is None:
            return
        self._item(name)
        names = list(self._items)
        del self._items[name]
        rest = list(self._items)
        self._selected = rest[min(names.index(name), len(rest) - 1)] if rest else None
        self._changed(full=True)

    def move(self, name: str, *, x: float | None = None, y: float | None = None,
             theta: float | None = None) -> None:
        """Move or rotate an object (and select it); what is not given stays.

        Parameters
        ----------
        name
            The object's name.
        x, y
            Its centroid (cm).
        theta
            Its rotation (rad): the direction of its first edge.
        """
        self.select(name)
        item = self._items[name]
        self._items[name] = item.at(_pose_with(item.pose, x, y, theta))
        self._changed()

    def resize(self, name: str, width: float | None = None, height: float | None = None) -> None:
        """Stretch an object along its first edge (``width``) and across it (``height``), in cm.

        Parameters
        ----------
        name
            The object's name.
        width, height
            The new sizes (cm, positive); what is not given stays.

        Raises
        ------
        RoomError
            For a size that is not positive.
        """
        self.select(name)
        w, h = self._items[name].size
        w, h = (w if width is None else width), (h if height is None else height)
        if not (w > 0 and h > 0):
            raise RoomError("RoomEditor.resize", "width" if not w > 0 else "height", "must be positive")
        self._items[name] = self._items[name].resized(w, h)
        self._changed()

    def set_movable(self, name: str, movable: bool) -> None:
        """Make an object movable or fixed (a fixed one cannot be pushed, rule (1) of Sec. IV-B).

        Parameters
        ----------
        name
            The object's name.
        movable
            True: it can be pushed.
        """
        self._items[name] = replace(self._item(name), movable=movable)
        self._changed(full=True)

    def set_start(self, *, x: float | None = None, y: float | None = None,
                  theta: float | None = None) -> None:
        """Set the robot's start pose; what is not given stays.

        Parameters
        ----------
        x, y
            Position (cm).
        theta
            Heading (rad).
        """
        self._start = _pose_with(self._start, x, y, theta)
        self._changed(full=True)

    def set_goal(self, *, x: float | None = None, y: float | None = None,
                 theta: float | None = None) -> None:
        """Set the robot's goal pose; what is not given stays.

        Parameters
        ----------
        x, y
            Position (cm).
        theta
            Heading (rad).
        """
        self._goal = _pose_with(self._goal, x, y, theta)
        self._changed(full=True)

    def issues_text(self, found: list[RoomProblem] | None = None) -> str:
        """The issues line in words: the room's problems, or that it can be planned.

        Parameters
        ----------
        found
            The problems (:func:`find_room_problems` of :attr:`scenario` if None).

        Returns
        -------
        str
        """
        found = find_room_problems(self.scenario) if found is None else found
        if found:
            return "✗ cannot plan: " + "; ".join(p.text for p in found)
        return "✓ no problems: the room can be planned"

    # ------------------------------------------------------------------ planning

    def plan(self) -> PlanResult:
        """Plan the room with the chosen planner and seed, and open its explorer (the Plan button).

        Returns
        -------
        PlanResult
            Also kept as :attr:`result`; :attr:`result_line` says how it went and
            :attr:`explorer_box` holds its explorer.

        Raises
        ------
        RoomError
            If the room has problems (they are named).
        """
        self._refuse_invalid("plan")
        planner = str(self.planner.value)
        result = run_planner(self.scenario, planner=planner, seed=int(self.plan_seed.value),
                             **self.plan_options)
        self.result = result
        pushes = f"{len(result.pushes)} push{'es' * (len(result.pushes) != 1)}"
        verdict = "✓ success" if result.success else "✗ no plan"
        line = f"{planner}: {verdict} · {pushes} · {result.reason}"
        self.result_line.value = html.escape(line, quote=False)
        self.explorer = None
        try:
            self.explorer = _explorer_for(result)
        except ValueError as exc:  # a trace with nothing to step through
            self.explorer_box.children = [W.HTML(html.escape(f"No explorer: {exc}", quote=False))]
        else:
            self.explorer_box.children = [self.explorer.widget]
        return result

    # ------------------------------------------------------------------ showing

    def _changed(self, *, full: bool = False) -> None:
        """Redraw after an edit: only the selected object when nothing else changed."""
        self._scenario = None
        found = find_room_problems(self.scenario)
        self.image.value = self._picture.show(self.scenario, self._selected, found, rebuild=full)
        scene = self.scenario
        summary = (f"<b>{html.escape(scene.name, quote=False)}</b> · {len(scene.obstacles)} objects · "
                   f"clutter {100 * scene.clutter:.0f} % — ")
        text = html.escape(self.issues_text(found), quote=False)
        self.issues.value = summary + (f'<span style="color:#D55E00">{text}</span>' if found else text)
        if self.result is not None and STALE not in self.result_line.value:
            self.result_line.value += html.escape(STALE, quote=False)
        self.plan_btn.disabled = bool(found)
        self.save_btn.disabled = bool(found)
        self._sync_controls()

    def _set_ranges(self, scenario: Scenario) -> None:
        """The sliders' ranges for this room: a margin past the walls; sizes up to the longer side."""
        x0, y0, x1, y1 = scenario.room
        pad = SLIDER_MARGIN * max(x1 - x0, y1 - y0)
        self._syncing = True
        try:
            for s in (self.obj_x, self.start_x, self.goal_x):
                s.min, s.max = -1e9, 1e9  # never clamp a value while the range moves
                s.min, s.max = x0 - pad, x1 + pad
            for s in (self.obj_y, self.start_y, self.goal_y):
                s.min, s.max = -1e9, 1e9
                s.min, s.max = y0 - pad, y1 + pad
            for s in (self.obj_width, self.obj_height):
                s.max = max(x1 - x0, y1 - y0)
        finally:
            self._syncing = False

    def _sync_controls(self) -> None:
        """Show the selected object's and the start and goal poses in the controls."""
        self._syncing = True
        try:
            if tuple(self.object_picker.options) != tuple(self._items):
                self.object_picker.options = list(self._items)
            self.object_picker.value = self._selected
            item = self._items.get(self._selected) if self._selected else None
            for w in (self.obj_x, self.obj_y, self.obj_theta, self.obj_width, self.obj_height,
                      self.movable, self.delete_btn):
                w.disabled = item is None
            if item is not None:
                self.movable.value = item.movable
                width, height = item.size
                for slider, value in ((self.obj_x, item.pose.x), (self.obj_y, item.pose.y),
                                      (self.obj_theta, math.degrees(item.pose.theta)),
                                      (self.obj_width, width), (self.obj_height, height)):
                    self._show(slider, value)
            for pose, (sx, sy, st) in ((self._start, (self.start_x, self.start_y, self.start_theta)),
                                       (self._goal, (self.goal_x, self.goal_y, self.goal_theta))):
                for slider, value in ((sx, pose.x), (sy, pose.y), (st, math.degrees(pose.theta))):
                    self._show(slider, value)
        finally:
            self._syncing = False


def _pose_with(p: Pose, x: float | None, y: float | None, theta: float | None) -> Pose:
    """``p`` with the coordinates given replaced."""
    return Pose(p.x if x is None else x, p.y if y is None else y, p.theta if theta is None else theta)


def _explorer_for(result: PlanResult) -> Explorer:
    """The explorer of a plan: the RRT ladder for ``rrt``, the push search for the push planners."""
    from .rrt import RRTExplorer
    from .search_tree import SearchTreeExplorer

    if result.planner == "rrt":
        return RRTExplorer(result.trace)
    return SearchTreeExplorer(result.trace)
