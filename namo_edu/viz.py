"""Drawing: the world, footprints and pushes, as matplotlib artists, PNGs and GIFs.

This is the only module that imports matplotlib, and it does so inside each function, so
``import namo_edu.viz`` is cheap and importing a planner never loads matplotlib. Drawing
only replays what the physics and planners recorded (a :class:`~namo_edu.model.PushOutcome`
with its frames); nothing here simulates or plans.

Every ``draw_*`` function takes ``ax=None`` and returns the list of artists it added. With
``ax=None`` a new figure is made with the Agg canvas, not through pyplot, so nothing global
changes and it works without a display; reach that figure with ``artists[0].figure``, or pass
axes of your own (for instance from ``plt.subplots()``).

Encodings are colour-blind safe (the Okabe–Ito palette) and never colour alone: fixed
objects and walls are hatched, the footprint is hatched, start and goal are dashed and
labelled, the blocking object has a thick outline and a sentence. Units are cm, axes have
equal aspect.

Each artist carries a ``gid`` saying what it shows, for tests and widgets:
``"wall"``, ``"object:o13"``, ``"label:o13"``, ``"robot:start"``, ``"robot:goal"`` (with
``":heading"`` and ``":label"`` for its heading tick and its text), ``"footprint"``,
``"ghost:o13"``, ``"trail:o13"``, ``"push-arrow"``, ``"pusher"``, ``"blocker:o11"``,
``"blocking-text"``.

Examples
--------
>>> from namo_edu import scenarios
>>> scene = scenarios.fig3_scene()
>>> artists = draw_world(scene)
>>> sorted(a.get_text() for a in artists if (a.get_gid() or "").startswith("label:"))
['o11', 'o12', 'o13', 'o14']
"""

from __future__ import annotations

import math
import os
from collections.abc import Collection, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .files import atomic_path
from .model import Frame, Pose, PushOutcome, RobotSpec, Scenario, WorldState
from .planners import plan_footprint  # re-exported: notebooks draw plans with it
from .polygon import Point, polygon_centroid, rectangle

if TYPE_CHECKING:
    from matplotlib.artist import Artist
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from shapely.geometry.base import BaseGeometry

    from .planners import PlanResult

#: The Okabe–Ito colour-blind-safe palette (Okabe & Ito 2008).
OKABE_ITO = {
    "black": "#000000",
    "orange": "#E69F00",
    "sky_blue": "#56B4E9",
    "bluish_green": "#009E73",
    "yellow": "#F0E442",
    "blue": "#0072B2",
    "vermillion": "#D55E00",
    "reddish_purple": "#CC79A7",
}

#: What each thing is drawn in. Colour is always paired with a hatch, a line style or text.
COLOURS = {
    "movable": OKABE_ITO["sky_blue"],
    "movable_edge": OKABE_ITO["blue"],
    "fixed": "#BBBBBB",
    "fixed_edge": "#555555",
    "wall": "#555555",
    "footprint": OKABE_ITO["orange"],
    "start": OKABE_ITO["bluish_green"],
    "goal": OKABE_ITO["reddish_purple"],
    "highlight": OKABE_ITO["black"],
    "blocker": OKABE_ITO["vermillion"],
    "pusher": "#222222",
    "trail": OKABE_ITO["black"],
    "ghost": "#666666",
}

#: Seconds the settled picture is held at the end of a push GIF.
GIF_HOLD = 1.0

_HIDDEN = "_nolegend_"  # matplotlib's label for "not in the legend"


# ---------------------------------------------------------------------------- helpers


def _new_axes(scenario: Scenario | None = None) -> Axes:
    """Axes on a fresh Agg figure (no pyplot, no global state)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    size = (6.4, 4.8) if scenario is None else _figsize(scenario, legend=False)
    fig = Figure(figsize=size, layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    ax.set_aspect("equal")
    return ax


def _figsize(scenario: Scenario, *, legend: bool) -> tuple[float, float]:
    x0, y0, x1, y1 = scenario.room
    inch_per_cm = 6.0 / max(x1 - x0, y1 - y0)
    return ((x1 - x0) * inch_per_cm + (2.8 if legend else 0.6), (y1 - y0) * inch_per_cm + 0.9)


def _wall_thickness(scenario: Scenario) -> float:
    x0, y0, x1, y1 = scenario.room
    return 0.015 * max(x1 - x0, y1 - y0)


def _degrees(angle: float) -> str:
    return f"{round(math.degrees(angle), 1):g}°"


def _centroid_of(scenario: Scenario, name: str, pose: Pose) -> Point:
    return polygon_centroid(scenario.obstacle(name).placed(pose))


def _check_names(scenario: Scenario, names: Collection[str], field: str) -> None:
    unknown = sorted(set(names) - set(scenario.names))
    if unknown:
        raise ValueError(f"{field}: no object named {unknown[0]!r} in scenario {scenario.name!r}")


def _add_polygon(ax: Axes, vertices: Sequence[Point], **style: Any) -> Artist:
    from matplotlib.patches import Polygon

    return ax.add_patch(Polygon(list(vertices), closed=True, **style))


def _legend_label(seen: set[str], label: str) -> str:
    """``label`` the first time it is asked for on these axes' drawing, hidden after."""
    if label in seen:
        return _HIDDEN
    seen.add(label)
    return label


# ---------------------------------------------------------------------------- draw


def draw_robot(
    pose: Pose, robot: RobotSpec, *, ax: Axes | None = None, scale: float = 1.0, **style: Any
) -> list[Artist]:
    """Draw the robot body at ``pose``: its rectangle and a tick from centre to front.

    Parameters
    ----------
    pose
        The robot's pose (cm, rad); the body's length lies along ``pose.theta``.
    robot
        Body size; ``scale`` multiplies both sides (the shrinking footprint, paper Sec. IV-A).
    ax
        Axes to draw on; a new figure if None.
    **style
        Passed to :class:`matplotlib.patches.Polygon` for the body (``edgecolor``,
        ``linestyle``, ``label``, ``gid`` …). Default: black outline, no fill.

    Returns
    -------
    list of Artist
        The body patch, then the heading line (its gid is the body's gid + ``":heading"``).
    """
    if ax is None:
        ax = _new_axes()
    length, width = robot.length * scale, robot.width * scale
    body_style: dict[str, Any] = {"fill": False, "edgecolor": "black", "linewidth": 1.5,
                                  "zorder": 4}
    body_style.update(style)
    body = _add_polygon(ax, rectangle(pose, length, width), **body_style)
    front = (pose.x + 0.5 * length * math.cos(pose.theta),
             pose.y + 0.5 * length * math.sin(pose.theta))
    gid = body_style.get("gid")
    (heading,) = ax.plot(
        [pose.x, front[0]], [pose.y, front[1]],
        color=body_style.get("edgecolor", "black"), linewidth=body_style["linewidth"],
        solid_capstyle="butt", zorder=body_style["zorder"], label=_HIDDEN,
        gid=f"{gid}:heading" if gid else "robot:heading",
    )
    ax.autoscale_view()
    return [body, heading]


def draw_world(
    scenario: Scenario,
    state: WorldState | None = None,
    *,
    ax: Axes | None = None,
    highlight: Collection[str] = (),
    labels: bool | Collection[str] = True,
    alpha: float = 1.0,
    outline: str | None = None,
    ends: Sequence[Pose] | None = None,
) -> list[Artist]:
    """Draw the room's walls, every object at ``state``, and the start and goal bodies.

    Movable objects are filled sky blue; fixed (unpushable) objects are hatched grey. The
    walls are hatched bands just outside the room. Start and goal are the robot body,
    dashed, labelled "start" and "goal".

    Parameters
    ----------
    scenario
        The scenario (room, objects, robot, start and goal).
    state
        Object poses; the scenario's initial state if None.
    ax
        Axes to draw on; a new figure if None. The limits are set to the room and walls.
    highlight
        Names of objects to emphasise with a thick black outline.
    labels
        Write each object's name at its centroid; or only these objects' names (a
        collection of names: fewer texts draw faster and clutter less).
    alpha
        Opacity of the objects (faces and outlines), e.g. 0.3 for a faint earlier state.
    outline
        A matplotlib line style (``"--"``, ``":"`` …): draw the objects as unfilled
        outlines in that style, to lay one state over another.
    ends
        The start and goal to draw: None for the scenario's, two poses for those a planner
        chose (reading ``endpoints = sampled``, design §1.1), or none at all (``()``: the
        straight-line planner picks its corridor's ends itself).

    Returns
    -------
    list of Artist
        Wall patches, object patches, label texts, then the start and goal drawings.

    Raises
    ------
    ValueError
        If ``highlight`` names an object the scenario does not have.
    """
    _check_names(scenario, highlight, "highlight")
    if ax is None:
        ax = _new_axes(scenario)
    state = scenario.initial_state() if state is None else state
    seen: set[str] = set()  # legend entries so far: one per kind
    emphasised = set(highlight)
    artists = _draw_walls(ax, scenario, seen)
    artists += _draw_objects(ax, scenario, state, emphasised, seen, alpha=alpha, outline=outline)
    if labels:
        named = None if labels is True else set(labels)
        artists += _draw_labels(ax, scenario, state, named, emphasised, alpha)
    shown = (scenario.start, scenario.goal) if ends is None else tuple(ends)
    artists += _draw_ends(ax, scenario, shown)
    x0, y0, x1, y1 = scenario.room
    t = _wall_thickness(scenario)
    ax.set_xlim(x0 - 2 * t, x1 + 2 * t)
    ax.set_ylim(y0 - 2 * t, y1 + 2 * t)
    ax.set_aspect("equal")
    ax.set_xlabel("x (cm)")
    ax.set_ylabel("y (cm)")
    return artists


def _draw_walls(ax: Axes, scenario: Scenario, seen: set[str]) -> list[Artist]:
    """The walls: hatched bands just outside the room."""
    artists: list[Artist] = []
    x0, y0, x1, y1 = scenario.room
    t = _wall_thickness(scenario)
    walls = [
        ((x0 - t, y0 - t), (x1 + t, y0 - t), (x1 + t, y0), (x0 - t, y0)),  # bottom
        ((x0 - t, y1), (x1 + t, y1), (x1 + t, y1 + t), (x0 - t, y1 + t)),  # top
        ((x0 - t, y0), (x0, y0), (x0, y1), (x0 - t, y1)),  # left
        ((x1, y0), (x1 + t, y0), (x1 + t, y1), (x1, y1)),  # right
    ]
    for wall in walls:
        artists.append(_add_polygon(
            ax, wall, facecolor=COLOURS["wall"], edgecolor="black", hatch="////",
            linewidth=0.8, zorder=1, gid="wall", label=_legend_label(seen, "wall"),
        ))
    return artists


def _draw_objects(
    ax: Axes, scenario: Scenario, state: WorldState, emphasised: Collection[str], seen: set[str], *,
    alpha: float, outline: str | None,
) -> list[Artist]:
    """Every object at ``state``: movable ones filled, fixed ones hatched, ``emphasised`` outlined."""
    artists: list[Artist] = []
    for obstacle, verts in zip(scenario.obstacles, scenario.polygons(state), strict=True):
        if obstacle.movable:
            style: dict[str, Any] = {"facecolor": COLOURS["movable"],
                                     "edgecolor": COLOURS["movable_edge"], "linewidth": 1.2}
            kind = "movable object"
        else:
            style = {"facecolor": COLOURS["fixed"], "edgecolor": COLOURS["fixed_edge"],
                     "hatch": "xxx", "linewidth": 1.2}
            kind = "fixed object"
        if outline is not None:
            style.update(fill=False, linestyle=outline)
        if obstacle.name in emphasised:
            style.update(edgecolor=COLOURS["highlight"], linewidth=3.0)
            kind = "highlighted"
        artists.append(_add_polygon(
            ax, verts, alpha=alpha, zorder=2, gid=f"object:{obstacle.name}",
            label=_legend_label(seen, kind), **style,
        ))
    return artists


def _draw_labels(
    ax: Axes, scenario: Scenario, state: WorldState, named: Collection[str] | None,
    emphasised: Collection[str], alpha: float,
) -> list[Artist]:
    """Each object's name at its centroid (only those in ``named``, unless it is None)."""
    artists: list[Artist] = []
    for obstacle, verts in zip(scenario.obstacles, scenario.polygons(state), strict=True):
        if named is not None and obstacle.name not in named:
            continue
        cx, cy = polygon_centroid(verts)
        artists.append(ax.text(
            cx, cy, obstacle.name, ha="center", va="center", fontsize=8,
            fontweight="bold" if obstacle.name in emphasised else "normal",
            alpha=alpha, zorder=7, gid=f"label:{obstacle.name}",
            bbox={"boxstyle": "round,pad=0.1", "facecolor": "white", "edgecolor": "none",
                  "alpha": 0.6 * alpha},
        ))
    return artists


def _draw_ends(ax: Axes, scenario: Scenario, shown: Sequence[Pose]) -> list[Artist]:
    """The start and goal bodies, dashed, labelled "start" and "goal"."""
    artists: list[Artist] = []
    for which, pose in zip(("start", "goal"), shown, strict=False):
        artists += draw_robot(
            pose, scenario.robot, ax=ax, edgecolor=COLOURS[which], linestyle="--",
            linewidth=1.5, gid=f"robot:{which}", label=f"{which} pose",
        )
        # The label sits in the rear half of the body; the heading tick fills the front.
        back = 0.25 * scenario.robot.length
        artists.append(ax.text(
            pose.x - back * math.cos(pose.theta), pose.y - back * math.sin(pose.theta), which,
            ha="center", va="center", fontsize=7,
            color=COLOURS[which], fontstyle="italic", zorder=7, gid=f"robot:{which}:label",
            bbox={"boxstyle": "round,pad=0.15", "facecolor": "white", "edgecolor": "none",
                  "alpha": 0.8},
        ))
    return artists


def draw_footprint(
    region: BaseGeometry, *, ax: Axes | None = None, label: str = "footprint"
) -> list[Artist]:
    """Shade a region (a footprint, a swept region): translucent orange with hatching.

    Parameters
    ----------
    region
        A shapely ``Polygon`` or ``MultiPolygon`` (or a collection of polygons); holes are
        left unshaded. An empty region draws nothing.
    ax
        Axes to draw on; a new figure if None.
    label
        Legend label (given to the first piece only).

    Returns
    -------
    list of Artist
        One patch per polygon piece.

    Raises
    ------
    ValueError
        If the region has a part that is not a polygon.
    """
    from matplotlib.colors import to_rgba
    from matplotlib.patches import PathPatch
    from matplotlib.path import Path as MplPath
    from shapely.geometry import Polygon
    from shapely.geometry.polygon import orient

    pieces = [g for g in _polygon_parts(region) if not g.is_empty]
    if ax is None:
        ax = _new_axes()
    artists: list[Artist] = []
    for k, piece in enumerate(pieces):
        poly: Polygon = orient(piece, 1.0)  # exterior counter-clockwise, holes clockwise
        verts: list[tuple[float, float]] = []
        codes: list[int] = []
        move, line, close = int(MplPath.MOVETO), int(MplPath.LINETO), int(MplPath.CLOSEPOLY)
        for ring in (poly.exterior, *poly.interiors):
            coords = [(float(x), float(y)) for x, y in ring.coords]
            verts += coords
            codes += [move] + [line] * (len(coords) - 2) + [close]
        patch = PathPatch(
            MplPath(verts, codes), facecolor=to_rgba(COLOURS["footprint"], 0.25),
            edgecolor=COLOURS["footprint"], hatch="//", linewidth=1.2, zorder=3,
            gid="footprint", label=label if k == 0 else _HIDDEN,
        )
        artists.append(ax.add_patch(patch))
    ax.autoscale_view()
    return artists


def _polygon_parts(region: BaseGeometry) -> list[Any]:
    kind = region.geom_type
    if kind == "Polygon":
        return [region]
    if kind in ("MultiPolygon", "GeometryCollection"):
        parts: list[Any] = []
        for g in region.geoms:
            parts += _polygon_parts(g)
        return parts
    raise ValueError(f"region: must be a Polygon or MultiPolygon, got a {kind}")


def draw_push(
    scenario: Scenario, before: WorldState, outcome: PushOutcome, *, ax: Axes | None = None,
    labels: bool | Collection[str] = True, ends: Sequence[Pose] | None = None,
) -> list[Artist]:
    """Draw one simulated push: what moved, where, and what stopped it.

    Shows the world after the push (the pushed object emphasised), a dashed ghost of the
    pushed object and of every other moved object at its pose before the push, each one's
    centroid trail through the outcome's frames (no ghosts or trails for a push that never
    ran, such as an infeasible one), an arrow for the push direction from the pushed
    object's starting centroid, the pusher at its first pose (a small dark rectangle), and,
    when a movable object blocked the push, that object outlined thick with
    "o14 blocked o13" (or "wall blocked o13" when a wall or fixed object stopped it first).

    Parameters
    ----------
    scenario
        The scenario the push ran in.
    before
        The state the push started from.
    outcome
        What :meth:`namo_edu.physics.World.simulate_push` returned.
    ax
        Axes to draw on; a new figure if None.
    labels
        Which objects to name, as in :func:`draw_world`.
    ends
        The start and goal to draw, as in :func:`draw_world`.

    Returns
    -------
    list of Artist
        The world drawing's artists, then ghosts, trails, arrow, pusher, blocker outline
        and text.
    """
    from matplotlib.patches import FancyArrowPatch

    name = outcome.push.object
    _check_names(scenario, (name, *outcome.moved), "outcome")
    if ax is None:
        ax = _new_axes(scenario)
    artists = draw_world(scenario, outcome.state, ax=ax, highlight=(name,), labels=labels, ends=ends)
    artists += _draw_ghosts_and_trails(scenario, before, outcome, ax, len(outcome.frames))

    # The push direction, from the pushed object's centroid before the push.
    start = _centroid_of(scenario, name, before.poses[scenario.index(name)])
    size = math.sqrt(scenario.obstacle(name).area)
    ux, uy = math.cos(outcome.push.angle), math.sin(outcome.push.angle)
    arrow = FancyArrowPatch(
        start, (start[0] + ux * size, start[1] + uy * size), arrowstyle="-|>",
        mutation_scale=14, linewidth=2.0, color=COLOURS["trail"], zorder=6, gid="push-arrow",
        label=f"push {name} at {_degrees(outcome.push.angle)}",
    )
    artists.append(ax.add_patch(arrow))

    first = outcome.frames[0].pusher if outcome.frames else None
    if first is not None:
        artists.append(_draw_pusher(scenario, first, ax))
    artists += _draw_blocker(scenario, outcome, ax)
    return artists


def _draw_ghosts_and_trails(
    scenario: Scenario, before: WorldState, outcome: PushOutcome, ax: Axes, upto: int
) -> list[Artist]:
    """Ghosts at the start poses and centroid trails through ``outcome.frames[:upto]``."""
    name = outcome.push.object
    names = [name] + [m for m in outcome.moved if m != name]
    if not outcome.frames:  # the push never ran: nothing moved, nothing to trace
        return []
    artists: list[Artist] = []
    seen: set[str] = set()
    for m in names:
        obstacle = scenario.obstacle(m)
        pose0 = before.poses[scenario.index(m)]
        artists.append(_add_polygon(
            ax, obstacle.placed(pose0), fill=False, edgecolor=COLOURS["ghost"], linestyle="--",
            linewidth=1.2, alpha=0.8, zorder=1.5, gid=f"ghost:{m}",
            label=_legend_label(seen, "before the push"),
        ))
        path = [polygon_centroid(obstacle.placed(pose0))]
        for frame in outcome.frames[:upto]:
            for n, pose in frame.poses:
                if n == m:
                    path.append(polygon_centroid(obstacle.placed(pose)))
        (line,) = ax.plot(
            [p[0] for p in path], [p[1] for p in path], color=COLOURS["trail"],
            linestyle="-" if m == name else ":", linewidth=1.2, marker=".", markersize=3,
            zorder=5, gid=f"trail:{m}",
            label=_legend_label(seen, "trail" if m == name else "trail (pushed along)"),
        )
        artists.append(line)
    return artists


def _draw_pusher(scenario: Scenario, pose: Pose, ax: Axes) -> Artist:
    p = scenario.pusher
    return _add_polygon(
        ax, rectangle(pose, p.depth, p.width), facecolor=COLOURS["pusher"], edgecolor="black",
        linewidth=0.8, zorder=6, gid="pusher", label="pusher",
    )


def blocking_sentence(outcome: PushOutcome) -> str | None:
    """``"o14 blocked o13"`` (or ``"wall blocked o13"``) for a blocked push, else None.

    Parameters
    ----------
    outcome
        A simulated push.

    Returns
    -------
    str or None
        The sentence naming the blocking object, or None when nothing blocked the push.

    Examples
    --------
    >>> from namo_edu.model import Push, PushOutcome, WorldState
    >>> blocking_sentence(PushOutcome(Push("o13", 0.0), "blocked", 1.0, WorldState(()), "o14", ()))
    'o14 blocked o13'
    """
    if outcome.blocking is None:
        return None
    return f"{outcome.blocking} blocked {outcome.push.object}"


def _draw_blocker(scenario: Scenario, outcome: PushOutcome, ax: Axes) -> list[Artist]:
    text = blocking_sentence(outcome)
    if text is None:
        return []
    artists: list[Artist] = []
    x0, y0, x1, y1 = scenario.room
    if outcome.blocking in scenario.names:
        blocker = outcome.blocking
        verts = scenario.obstacle(blocker).placed(outcome.state.poses[scenario.index(blocker)])
        artists.append(_add_polygon(
            ax, verts, fill=False, edgecolor=COLOURS["blocker"], linewidth=3.5, zorder=5,
            gid=f"blocker:{blocker}", label="blocking object",
        ))
    else:  # a wall or a fixed object stopped the pushed object itself
        name = outcome.push.object
        verts = scenario.obstacle(name).placed(outcome.state.poses[scenario.index(name)])
    cx, _ = polygon_centroid(verts)
    top, bottom = max(y for _, y in verts), min(y for _, y in verts)
    gap = 0.04 * (y1 - y0)
    above = top + gap < y1 - gap
    width = x1 - x0
    ha = "right" if cx > x0 + 0.75 * width else "left" if cx < x0 + 0.25 * width else "center"
    artists.append(ax.text(
        cx, top + gap if above else bottom - gap, text, ha=ha, va="bottom" if above else "top",
        fontsize=9, fontweight="bold", color="black", zorder=8, gid="blocking-text",
        bbox={"boxstyle": "round,pad=0.25", "facecolor": "white",
              "edgecolor": COLOURS["blocker"], "linewidth": 1.5},
    ))
    return artists


# ---------------------------------------------------------------------------- frames


def push_frames(scenario: Scenario, before: WorldState, outcome: PushOutcome) -> list[WorldState]:
    """The full world state at each of ``outcome.frames``.

    A frame lists only the objects that have moved so far; every other object keeps its
    pose in ``before``, and an object keeps its last known pose once seen.

    Parameters
    ----------
    scenario
        The scenario the push ran in.
    before
        The state the push started from.
    outcome
        The simulated push, with its frames.

    Returns
    -------
    list of WorldState
        One state per frame, in order (empty if the push never ran).

    Raises
    ------
    ValueError
        If a frame names an object the scenario does not have.

    Examples
    --------
    >>> from namo_edu import scenarios
    >>> from namo_edu.model import Push
    >>> scene = scenarios.fig3_scene()
    >>> start = scene.initial_state()
    >>> frame = Frame(0.5, Pose(4.0, 4.0), (("o13", Pose(6.5, 4.0)),))
    >>> moved = start.replace({scene.index("o13"): Pose(6.5, 4.0)})
    >>> outcome = PushOutcome(Push("o13", 0.0), "capped", 0.5, moved, None, ("o13",), (frame,))
    >>> [q.poses[scene.index("o13")] for q in push_frames(scene, start, outcome)]
    [Pose(x=6.5, y=4.0, theta=0.0)]
    """
    states: list[WorldState] = []
    state = before
    for frame in outcome.frames:
        _check_names(scenario, [n for n, _ in frame.poses], "outcome.frames")
        state = state.replace({scenario.index(n): p for n, p in frame.poses})
        states.append(state)
    return states


def _distinct_frames(outcome: PushOutcome) -> list[int]:
    """Indices of frames that differ from the one before (a capped push can repeat one)."""
    keep: list[int] = []
    previous: Frame | None = None
    for i, frame in enumerate(outcome.frames):
        if frame != previous:
            keep.append(i)
        previous = frame
    return keep


# ---------------------------------------------------------------------------- files


def save_figure(fig: Figure, path: str | os.PathLike[str]) -> None:
    """Write ``fig`` to ``path`` atomically; the format follows the suffix (PNG if none).

    Parameters
    ----------
    fig
        A matplotlib figure, e.g. from :func:`world_figure`.
    path
        The file to write (``.png``, ``.svg``, ``.pdf`` …); no half-written file is left
        there on error.

    Raises
    ------
    ValueError
        If matplotlib cannot write the suffix's format.
    """
    fmt = Path(path).suffix.lower().lstrip(".") or "png"
    if fmt not in fig.canvas.get_supported_filetypes():
        raise ValueError(f"{path}: matplotlib cannot write {fmt!r} files")
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format=fmt)


def save_push_gif(
    scenario: Scenario,
    before: WorldState,
    outcome: PushOutcome,
    path: str | os.PathLike[str],
    *,
    region: BaseGeometry | None = None,
    fps: int = 10,
) -> None:
    """Write an animated GIF of a push (Pillow, no ffmpeg), atomically.

    One image per distinct frame of ``outcome.frames`` (the world, the pusher, the ghost
    and the trail so far), then the :func:`draw_push` picture of the settled state held for
    :data:`GIF_HOLD` seconds. The footprint ``region`` is shaded in every image.

    Parameters
    ----------
    scenario, before, outcome
        The push, as for :func:`draw_push`.
    path
        Where to write the ``.gif``; no half-written file is left on error.
    region
        The region to clear, shaded if given.
    fps
        Images per second.

    Raises
    ------
    ValueError
        If ``fps`` is not a positive integer.
    """
    from matplotlib.animation import PillowWriter
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    if isinstance(fps, bool) or not isinstance(fps, int) or fps <= 0:
        raise ValueError(f"fps: must be a positive integer, got {fps!r}")
    fig = Figure(figsize=_figsize(scenario, legend=False), dpi=100)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    name, angle = outcome.push.object, _degrees(outcome.push.angle)
    states = push_frames(scenario, before, outcome)
    writer = PillowWriter(fps=fps)
    with atomic_path(path) as tmp:
        # Not ``writer.saving``: it would write the file even when drawing failed.
        writer.setup(fig, str(tmp), dpi=100)
        for i in _distinct_frames(outcome):
            frame = outcome.frames[i]
            ax.clear()
            draw_world(scenario, states[i], ax=ax, highlight=(name,))
            if region is not None:
                draw_footprint(region, ax=ax)
            _draw_ghosts_and_trails(scenario, before, outcome, ax, i + 1)
            if frame.pusher is not None:
                _draw_pusher(scenario, frame.pusher, ax)
                phase = "pushing"
            else:
                phase = "settled"
            ax.set_title(f"push {name} at {angle} · t = {frame.t:.2f} s · {phase}", fontsize=9)
            writer.grab_frame()
        ax.clear()
        draw_push(scenario, before, outcome, ax=ax)
        if region is not None:
            draw_footprint(region, ax=ax)
        ax.set_title(_summary(outcome), fontsize=9)
        # Identical consecutive images are merged by Pillow into one longer image.
        for _ in range(max(1, round(GIF_HOLD * fps))):
            writer.grab_frame()
        writer.finish()


def _summary(outcome: PushOutcome) -> str:
    """One line: "push o13 at 0° — blocked after 9.33 cm: o11 blocked o13"."""
    text = f"push {outcome.push.object} at {_degrees(outcome.push.angle)} — "
    if outcome.status == "infeasible":
        return text + "infeasible: the pusher could not be placed"
    text += f"{outcome.status} after {outcome.distance:.2f} cm"
    sentence = blocking_sentence(outcome)
    return f"{text}: {sentence}" if sentence else text


def world_figure(
    scenario: Scenario,
    state: WorldState | None = None,
    *,
    outcome: PushOutcome | None = None,
    before: WorldState | None = None,
    region: BaseGeometry | None = None,
    title: str | None = None,
) -> Figure:
    """A ready picture: the world, the footprint if given, the push if given, a legend.

    Parameters
    ----------
    scenario
        The scenario.
    state
        The state to draw (initial if None). With ``outcome`` it must be None or
        ``outcome.state``: a push is drawn at its result.
    outcome
        A push to draw with :func:`draw_push`.
    before
        The state the push started from (``scenario.initial_state()`` if None).
    region
        A footprint to shade.
    title
        The title; by default the scenario's name, and with a push a one-line summary.

    Returns
    -------
    matplotlib.figure.Figure
        An Agg figure, not registered with pyplot; write it with :func:`save_figure`.

    Raises
    ------
    ValueError
        If ``state`` is given with an ``outcome`` and is not ``outcome.state``.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D
    from matplotlib.patches import FancyArrowPatch

    fig = Figure(figsize=_figsize(scenario, legend=True), dpi=150, layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    if outcome is None:
        draw_world(scenario, state, ax=ax)
    else:
        if state is not None and state != outcome.state:
            raise ValueError("state: with an outcome, the world is drawn at outcome.state")
        start = scenario.initial_state() if before is None else before
        draw_push(scenario, start, outcome, ax=ax)
    if region is not None:
        draw_footprint(region, ax=ax)
    handles, labels = ax.get_legend_handles_labels()
    unique: dict[str, Artist] = {}
    for handle, text in zip(handles, labels, strict=True):
        if isinstance(handle, FancyArrowPatch):  # its default legend key is a filled box
            handle = Line2D([], [], color=handle.get_edgecolor(), marker=r"$\rightarrow$",
                            markersize=14, linestyle="None")
        unique.setdefault(text, handle)
    ax.legend(unique.values(), unique.keys(), loc="upper left", bbox_to_anchor=(1.02, 1.0),
              fontsize=8, frameon=False)
    if title is None:
        title = scenario.name if outcome is None else f"{scenario.name}: {_summary(outcome)}"
    ax.set_title(title, fontsize=10)
    return fig


def draw_plan(result: PlanResult, *, ax: Axes | None = None) -> list[Artist]:
    """Draw a plan: the final state, the region it cleared, and the robot's path and ends.

    Parameters
    ----------
    result
        A planner's result (a failure draws the initial state and says why in the title).
    ax
        Axes to draw on; a new figure if None.

    Returns
    -------
    list of Artist
    """
    scene = result.scenario
    if ax is None:
        ax = _new_axes(scene)
    path = result.robot_path
    ends: Sequence[Pose] | None = (path[0], path[-1]) if path else None
    if result.planner == "straight":
        ends = ()  # the corridor is the straight-line plan's path and ends
    artists = draw_world(scene, result.final_state, ax=ax, highlight=[p.object for p in result.pushes],
                         labels=[p.object for p in result.pushes], ends=ends)
    region = plan_footprint(result)
    if region is not None:
        artists += draw_footprint(region, ax=ax, label="cleared footprint")
    if path and result.planner != "straight":
        (line,) = ax.plot([q.x for q in path], [q.y for q in path], color="black", lw=1.5, zorder=6,
                          label="robot path")
        artists.append(line)
    verdict = f"{len(result.pushes)} pushes" if result.success else "no plan"
    area = f", footprint {region.area:.0f} cm²" if region is not None else ""
    ax.set_title(f"{result.planner}: {verdict}{area}", fontsize=9)
    return artists


def compare_figure(results: Sequence[PlanResult], titles: Sequence[str] | None = None) -> Figure:
    """Plans side by side, one panel each (e.g. the three planners on one room).

    Parameters
    ----------
    results
        The plans.
    titles
        A title per panel, in place of the default one.

    Returns
    -------
    matplotlib.figure.Figure
        An Agg figure, not registered with pyplot.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    w, h = _figsize(results[0].scenario, legend=False)
    fig = Figure(figsize=(w * len(results), h), dpi=100, layout="constrained")
    FigureCanvasAgg(fig)
    for k, res in enumerate(results):
        ax = fig.add_subplot(1, len(results), k + 1)
        draw_plan(res, ax=ax)
        if titles is not None:
            ax.set_title(titles[k], fontsize=9)
    return fig


__all__ = [
    "COLOURS",
    "OKABE_ITO",
    "blocking_sentence",
    "compare_figure",
    "draw_footprint",
    "draw_plan",
    "draw_push",
    "draw_robot",
    "draw_world",
    "plan_footprint",
    "push_frames",
    "save_figure",
    "save_push_gif",
    "world_figure",
]
