"""Tests of namo_edu.viz: what is drawn, where, in which style, and the files written."""

from __future__ import annotations

import dataclasses
import math
import subprocess
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
import shapely  # noqa: E402
from matplotlib.colors import to_hex, to_rgba  # noqa: E402
from matplotlib.patches import FancyArrowPatch, PathPatch, Polygon  # noqa: E402
from matplotlib.text import Text  # noqa: E402
from PIL import Image  # noqa: E402

from namo_edu import viz  # noqa: E402
from namo_edu.geometry import straight_path  # noqa: E402
from namo_edu.model import Obstacle, Pose, Push, PushOutcome, Scenario  # noqa: E402
from namo_edu.physics import World  # noqa: E402
from namo_edu.polygon import rectangle  # noqa: E402

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def by_gid(artists: list, gid: str) -> list:
    return [a for a in artists if a.get_gid() == gid]


def one(artists: list, gid: str):  # noqa: ANN201
    found = by_gid(artists, gid)
    assert len(found) == 1, f"expected one artist with gid {gid!r}, got {len(found)}"
    return found[0]


def corners(patch: Polygon) -> list[tuple[float, float]]:
    """A Polygon patch's vertices without the closing repeat."""
    xy = patch.get_xy()
    return [(float(x), float(y)) for x, y in xy[:-1]]


def assert_same_points(got: list[tuple[float, float]], want) -> None:  # noqa: ANN001
    assert len(got) == len(want)
    for (gx, gy), (wx, wy) in zip(got, want, strict=True):
        assert gx == pytest.approx(wx, abs=1e-9) and gy == pytest.approx(wy, abs=1e-9)


def viz_scene() -> Scenario:
    """A fixed scene for these tests (the first version of the Fig. 3 teaching scene)."""
    def sq(name: str, x: float, y: float, side: float = 2.5) -> Obstacle:
        return Obstacle(name, rectangle(Pose(x, y), side, side))

    objects = (sq("o11", 12.5, 6.3), sq("o13", 6.0, 5.8), sq("o12", 3.0, 10.0), sq("o14", 15.5, 2.0))
    return Scenario("fig3", (0.0, 0.0, 19.0, 12.0), objects, Pose(1.5, 6.0, math.pi / 2),
                    Pose(17.5, 6.0, math.pi / 2))


@pytest.fixture(scope="module")
def scene() -> Scenario:
    return viz_scene()


@pytest.fixture(scope="module")
def push_o13_east(scene: Scenario) -> PushOutcome:
    """o13 pushed along +x in Fig. 3: it drives o11 into the right wall."""
    return World(scene).simulate_push(scene.initial_state(), Push("o13", 0.0))


@pytest.fixture(scope="module")
def path_region():  # noqa: ANN201
    return straight_path((9.5, 6.0), 0.0, viz_scene().path)


# ---------------------------------------------------------------------------- the outcomes used


def test_the_pushes_these_tests_draw(scene: Scenario, push_o13_east: PushOutcome) -> None:
    # The drawings below are checked against these simulated results.
    out = push_o13_east
    assert (out.status, out.blocking, out.moved) == ("blocked", "o11", ("o11", "o13"))
    assert out.frames[0].poses == (("o13", scene.initial_state().poses[1]),)
    assert out.frames[0].pusher is not None
    assert all(f.pusher is not None for f in out.frames[:-1])
    assert out.frames[-1].pusher is None  # the last frame is the settled state
    west = World(scene).simulate_push(scene.initial_state(), Push("o13", math.pi))
    assert (west.status, west.blocking, west.moved) == ("blocked", "wall", ("o13",))


# ---------------------------------------------------------------------------- draw_world


def test_draw_world_one_patch_per_object_plus_four_walls_and_two_robot_bodies(
    scene: Scenario,
) -> None:
    artists = viz.draw_world(scene)
    polygons = [a for a in artists if isinstance(a, Polygon)]
    assert len(polygons) == len(scene.obstacles) + 4 + 2 == 10
    assert len(by_gid(polygons, "wall")) == 4
    assert [a.get_gid() for a in polygons if a.get_gid().startswith("object:")] == [
        "object:o11", "object:o13", "object:o12", "object:o14"
    ]
    ax = artists[0].axes
    assert all(a.axes is ax for a in artists)
    assert len(ax.patches) == 10  # nothing drawn that was not returned


def test_draw_world_objects_are_where_the_state_puts_them(scene: Scenario) -> None:
    state = scene.initial_state()
    moved = state.replace({scene.index("o13"): dataclasses.replace(state.poses[1], x=9.0)})
    artists = viz.draw_world(scene, moved)
    o13_moved = scene.obstacle("o13").placed(moved.poses[1])
    assert_same_points(corners(one(artists, "object:o13")), o13_moved)
    assert_same_points(corners(one(artists, "object:o11")), scene.obstacle("o11").vertices)


def test_draw_world_names_objects_at_their_centroids(scene: Scenario) -> None:
    artists = viz.draw_world(scene)
    labels = [a for a in artists if isinstance(a, Text) and a.get_gid().startswith("label:")]
    assert [t.get_text() for t in labels] == ["o11", "o13", "o12", "o14"]
    o13 = one(artists, "label:o13")
    assert o13.get_position() == pytest.approx(scene.obstacle("o13").centroid)
    assert not [a for a in viz.draw_world(scene, labels=False)
                if (a.get_gid() or "").startswith("label:")]


def test_draw_world_walls_surround_the_room(scene: Scenario) -> None:
    artists = viz.draw_world(scene)
    x0, y0, x1, y1 = scene.room
    walls = shapely.union_all([shapely.Polygon(corners(w)) for w in by_gid(artists, "wall")])
    room = shapely.box(x0, y0, x1, y1)
    assert walls.intersection(room).area == pytest.approx(0.0)  # outside the room…
    assert walls.buffer(1e-9).contains(room.exterior)  # …and all around it
    assert all(w.get_hatch() for w in by_gid(artists, "wall"))
    ax = artists[0].axes
    assert ax.get_xlim()[0] < x0 and ax.get_xlim()[1] > x1
    assert ax.get_ylim()[0] < y0 and ax.get_ylim()[1] > y1
    assert ax.get_aspect() == 1.0


def test_fixed_objects_are_hatched_grey_movable_ones_are_not(scene: Scenario) -> None:
    fixed = dataclasses.replace(scene, obstacles=tuple(
        dataclasses.replace(o, movable=False) if o.name == "o12" else o for o in scene.obstacles
    ))
    artists = viz.draw_world(fixed)
    o12, o11 = one(artists, "object:o12"), one(artists, "object:o11")
    assert o12.get_hatch() == "xxx" and o11.get_hatch() is None
    r, g, b, _ = o12.get_facecolor()
    assert r == g == b  # grey
    assert o12.get_label() == "fixed object" and o11.get_label() == "movable object"
    # One legend entry per kind: later objects of a kind are not labelled again.
    assert one(artists, "object:o13").get_label() == "_nolegend_"


def test_highlight_thickens_only_that_outline(scene: Scenario) -> None:
    plain = viz.draw_world(scene)
    marked = viz.draw_world(scene, highlight=("o13",))
    assert one(plain, "object:o13").get_linewidth() == 1.2
    assert one(marked, "object:o13").get_linewidth() == 3.0
    assert one(marked, "object:o11").get_linewidth() == 1.2
    assert one(marked, "label:o13").get_fontweight() == "bold"
    assert one(marked, "object:o13").get_label() == "highlighted"
    assert one(marked, "object:o11").get_label() == "movable object"  # not the thick one


def test_highlight_of_an_unknown_object_is_an_error(scene: Scenario) -> None:
    with pytest.raises(ValueError, match="highlight: no object named 'o99'"):
        viz.draw_world(scene, highlight=("o99",))


def test_alpha_and_outline_restyle_the_objects(scene: Scenario) -> None:
    artists = viz.draw_world(scene, alpha=0.3, outline="--")
    o13 = one(artists, "object:o13")
    assert o13.get_alpha() == 0.3
    assert not o13.get_fill()
    assert o13.get_linestyle() == "--"
    assert one(artists, "object:o11").get_alpha() == 0.3


def test_start_and_goal_are_dashed_labelled_robot_bodies(scene: Scenario) -> None:
    artists = viz.draw_world(scene)
    for which, pose in (("start", scene.start), ("goal", scene.goal)):
        body = one(artists, f"robot:{which}")
        assert body.get_linestyle() == "--"
        assert_same_points(corners(body), rectangle(pose, scene.robot.length, scene.robot.width))
        assert one(artists, f"robot:{which}:label").get_text() == which
    assert to_hex(one(artists, "robot:start").get_edgecolor()) != to_hex(
        one(artists, "robot:goal").get_edgecolor()
    )


def test_palette_is_okabe_ito_or_grey() -> None:
    okabe_ito = {to_hex(c) for c in viz.OKABE_ITO.values()}
    assert len(okabe_ito) == 8
    for role, colour in viz.COLOURS.items():
        r, g, b, _ = to_rgba(colour)
        assert to_hex(colour) in okabe_ito or r == g == b, role


# ---------------------------------------------------------------------------- draw_robot


def test_draw_robot_body_and_heading(scene: Scenario) -> None:
    from namo_edu.model import Pose

    pose = Pose(5.0, 4.0, math.pi / 2)
    body, heading = viz.draw_robot(pose, scene.robot, scale=0.5, edgecolor="red")
    assert_same_points(corners(body), rectangle(pose, 0.5 * 4.5, 0.5 * 2.25))
    xs, ys = heading.get_data()
    assert (xs[0], ys[0]) == (5.0, 4.0)
    assert (xs[1], ys[1]) == pytest.approx((5.0, 4.0 + 0.5 * 4.5 / 2))
    assert to_hex(body.get_edgecolor()) == "#ff0000"


# ---------------------------------------------------------------------------- draw_footprint


def test_draw_footprint_one_hatched_translucent_patch_per_piece(path_region) -> None:  # noqa: ANN001
    (patch,) = viz.draw_footprint(path_region)
    assert isinstance(patch, PathPatch) and patch.get_gid() == "footprint"
    assert patch.get_hatch() == "//"
    assert 0.0 < patch.get_facecolor()[3] < 1.0
    assert patch.get_label() == "footprint"
    assert patch.get_path().contains_point((9.5, 6.0))
    assert not patch.get_path().contains_point((9.5, 7.0))

    two = shapely.MultiPolygon([shapely.box(0, 0, 1, 1), shapely.box(3, 0, 4, 1)])
    first, second = viz.draw_footprint(two, label="swept region")
    assert (first.get_label(), second.get_label()) == ("swept region", "_nolegend_")


def test_draw_footprint_leaves_holes_unshaded() -> None:
    ring = shapely.box(0, 0, 10, 10).difference(shapely.box(4, 4, 6, 6))
    (patch,) = viz.draw_footprint(ring)
    ax, fig = patch.axes, patch.figure
    ax.set_xlim(0, 10)
    ax.set_ylim(0, 10)
    ax.set_axis_off()
    fig.canvas.draw()
    pixels = np.asarray(fig.canvas.buffer_rgba())

    def pixel(x: float, y: float) -> list[int]:
        px, py = ax.transData.transform((x, y))
        return pixels[pixels.shape[0] - 1 - round(py), round(px)].tolist()

    white = [255, 255, 255, 255]
    assert pixel(5.0, 5.0) == white  # the hole: blank
    assert pixel(4.9, 5.1) == white
    assert pixel(2.1, 1.9) != white  # the ring: shaded
    assert pixel(8.0, 8.0) != white


def test_draw_footprint_empty_and_wrong_regions() -> None:
    assert viz.draw_footprint(shapely.Polygon()) == []
    with pytest.raises(ValueError, match="must be a Polygon or MultiPolygon, got a LineString"):
        viz.draw_footprint(shapely.LineString([(0, 0), (1, 1)]))


# ---------------------------------------------------------------------------- draw_push


def test_draw_push_says_which_object_blocked(scene: Scenario, push_o13_east: PushOutcome) -> None:
    artists = viz.draw_push(scene, scene.initial_state(), push_o13_east)
    assert one(artists, "blocking-text").get_text() == "o11 blocked o13"
    blocker = one(artists, "blocker:o11")
    assert blocker.get_linewidth() == 3.5 and not blocker.get_fill()
    o11_after = push_o13_east.state.poses[scene.index("o11")]
    assert_same_points(corners(blocker), scene.obstacle("o11").placed(o11_after))


def test_draw_push_draws_the_final_state_with_the_pushed_object_emphasised(
    scene: Scenario, push_o13_east: PushOutcome
) -> None:
    artists = viz.draw_push(scene, scene.initial_state(), push_o13_east)
    o13 = one(artists, "object:o13")
    assert_same_points(corners(o13), scene.obstacle("o13").placed(push_o13_east.state.poses[1]))
    assert o13.get_linewidth() == 3.0


def test_draw_push_ghosts_start_poses_of_moved_objects(
    scene: Scenario, push_o13_east: PushOutcome
) -> None:
    artists = viz.draw_push(scene, scene.initial_state(), push_o13_east)
    for name in ("o13", "o11"):
        ghost = one(artists, f"ghost:{name}")
        assert ghost.get_linestyle() == "--" and not ghost.get_fill()
        assert_same_points(corners(ghost), scene.obstacle(name).vertices)
    assert not by_gid(artists, "ghost:o12")


def test_draw_push_trail_follows_the_centroid_through_the_frames(
    scene: Scenario, push_o13_east: PushOutcome
) -> None:
    artists = viz.draw_push(scene, scene.initial_state(), push_o13_east)
    xs, ys = one(artists, "trail:o13").get_data()
    in_frames = [dict(f.poses)["o13"] for f in push_o13_east.frames]
    assert len(xs) == 1 + len(in_frames)
    assert (xs[0], ys[0]) == pytest.approx(scene.obstacle("o13").centroid)
    assert (xs[-1], ys[-1]) == pytest.approx((in_frames[-1].x, in_frames[-1].y))
    pushing = xs[: len(xs) - 1]  # up to the settled frame (the pusher withdrawn)
    assert all(b >= a for a, b in zip(pushing, pushing[1:], strict=False))  # along +x
    assert pushing[-1] - pushing[0] == pytest.approx(push_o13_east.distance, abs=0.2)
    o11_xs, _ = one(artists, "trail:o11").get_data()
    o11_seen = sum("o11" in dict(f.poses) for f in push_o13_east.frames)
    assert 0 < o11_seen < len(push_o13_east.frames)  # o11 joins the frames part-way
    assert len(o11_xs) == 1 + o11_seen


def test_draw_push_arrow_and_pusher(scene: Scenario, push_o13_east: PushOutcome) -> None:
    artists = viz.draw_push(scene, scene.initial_state(), push_o13_east)
    arrow = one(artists, "push-arrow")
    assert isinstance(arrow, FancyArrowPatch)
    (ax0, ay0), (ax1, ay1) = arrow._posA_posB
    assert (ax0, ay0) == pytest.approx(scene.obstacle("o13").centroid)
    assert ay1 == pytest.approx(ay0) and ax1 > ax0  # angle 0: along +x
    assert arrow.get_label() == "push o13 at 0°"
    pusher = one(artists, "pusher")
    first = push_o13_east.frames[0].pusher
    assert first is not None
    assert_same_points(corners(pusher), rectangle(first, scene.pusher.depth, scene.pusher.width))


def test_draw_push_stopped_by_a_wall(scene: Scenario) -> None:
    out = World(scene).simulate_push(scene.initial_state(), Push("o13", math.pi))
    artists = viz.draw_push(scene, scene.initial_state(), out)
    assert one(artists, "blocking-text").get_text() == "wall blocked o13"
    assert not [a for a in artists if (a.get_gid() or "").startswith("blocker:")]


def test_draw_push_that_cleared_names_no_blocker(scene: Scenario, path_region) -> None:  # noqa: ANN001
    out = World(scene).simulate_push(scene.initial_state(), Push("o13", math.pi / 2), path_region)
    assert (out.status, out.blocking) == ("cleared", None)
    artists = viz.draw_push(scene, scene.initial_state(), out)
    assert not by_gid(artists, "blocking-text")
    assert by_gid(artists, "push-arrow")


def test_draw_push_that_never_ran(scene: Scenario) -> None:
    # o12 pushed down: the pusher would stand on o12's far side, past the top wall.
    out = World(scene).simulate_push(scene.initial_state(), Push("o12", -math.pi / 2, 2.0))
    assert (out.status, out.frames) == ("infeasible", ())
    artists = viz.draw_push(scene, scene.initial_state(), out)
    gids = {a.get_gid() for a in artists}
    assert "push-arrow" in gids
    assert not {g for g in gids if g.startswith(("ghost:", "trail:", "blocker:"))}
    assert not gids & {"pusher", "blocking-text"}
    fig = viz.world_figure(scene, outcome=out)
    assert fig.axes[0].get_title() == (
        "fig3: push o12 at -90° — infeasible: the pusher could not be placed"
    )


# ---------------------------------------------------------------------------- push_frames


def test_push_frames_fill_in_every_object(scene: Scenario, push_o13_east: PushOutcome) -> None:
    before = scene.initial_state()
    states = viz.push_frames(scene, before, push_o13_east)
    assert len(states) == len(push_o13_east.frames)
    i11, i13 = scene.index("o11"), scene.index("o13")
    assert states[-1] == push_o13_east.state
    for name in push_o13_east.moved:
        i = scene.index(name)
        assert states[-1].poses[i] == push_o13_east.state.poses[i]
    # Objects absent from a frame keep their pose: o11 is still where it was at first.
    assert states[0].poses[i11] == before.poses[i11]
    assert states[0].poses[i13] == dict(push_o13_east.frames[0].poses)["o13"]
    for s in states:
        assert s.poses[scene.index("o12")] == before.poses[scene.index("o12")]
        assert s.poses[scene.index("o14")] == before.poses[scene.index("o14")]
        assert len(s.poses) == len(scene.obstacles)


def test_push_frames_of_a_push_that_never_ran(scene: Scenario) -> None:
    out = World(scene).simulate_push(scene.initial_state(), Push("o12", -math.pi / 2, 2.0))
    assert out.status == "infeasible" and out.frames == ()
    assert viz.push_frames(scene, scene.initial_state(), out) == []


# ---------------------------------------------------------------------------- GIF


def gif_frames(path: Path) -> tuple[int, list[int]]:
    with Image.open(path) as im:
        durations = []
        for k in range(im.n_frames):
            im.seek(k)
            durations.append(im.info["duration"])
        return im.n_frames, durations


def test_push_gif_one_image_per_frame_then_a_held_result(
    scene: Scenario, push_o13_east: PushOutcome, path_region, tmp_path: Path  # noqa: ANN001
) -> None:
    out = tmp_path / "push.gif"
    viz.save_push_gif(scene, scene.initial_state(), push_o13_east, out, region=path_region, fps=10)
    n, durations = gif_frames(out)
    assert len(set(push_o13_east.frames)) == len(push_o13_east.frames)  # no repeats here
    assert n == len(push_o13_east.frames) + 1
    assert durations[:-1] == [100] * len(push_o13_east.frames)
    assert durations[-1] == 1000  # GIF_HOLD = 1 s
    assert [p.name for p in tmp_path.iterdir()] == ["push.gif"]


def test_push_gif_drops_a_repeated_frame(
    scene: Scenario, push_o13_east: PushOutcome, tmp_path: Path
) -> None:
    # A push can record its last pushing step twice (a capped push whose step count is a
    # multiple of frame_every); the GIF shows it once.
    frames = push_o13_east.frames
    doubled = dataclasses.replace(push_o13_east, frames=frames[:3] + frames[2:])
    assert len(doubled.frames) == len(frames) + 1
    viz.save_push_gif(scene, scene.initial_state(), doubled, tmp_path / "doubled.gif", fps=5)
    n, durations = gif_frames(tmp_path / "doubled.gif")
    assert n == len(frames) + 1
    assert durations[-1] == 1000 and set(durations[:-1]) == {200}


def test_push_gif_of_an_infeasible_push_is_one_picture(scene: Scenario, tmp_path: Path) -> None:
    out = World(scene).simulate_push(scene.initial_state(), Push("o12", -math.pi / 2, 2.0))
    viz.save_push_gif(scene, scene.initial_state(), out, tmp_path / "none.gif")
    assert gif_frames(tmp_path / "none.gif")[0] == 1


def test_push_gif_leaves_nothing_behind_on_error(
    scene: Scenario, push_o13_east: PushOutcome, tmp_path: Path
) -> None:
    target = tmp_path / "push.gif"
    target.write_bytes(b"old")
    bad_region = shapely.LineString([(0, 0), (1, 1)])  # fails while the frames are drawn
    with pytest.raises(ValueError, match="region"):
        viz.save_push_gif(scene, scene.initial_state(), push_o13_east, target, region=bad_region)
    assert [p.name for p in tmp_path.iterdir()] == ["push.gif"]
    assert target.read_bytes() == b"old"
    with pytest.raises(ValueError, match="fps: must be a positive integer"):
        viz.save_push_gif(scene, scene.initial_state(), push_o13_east, target, fps=0)


# ---------------------------------------------------------------------------- figures


def test_save_figure_writes_a_png_atomically(scene: Scenario, tmp_path: Path) -> None:
    fig = viz.world_figure(scene)
    target = tmp_path / "world.png"
    target.write_bytes(b"old")
    viz.save_figure(fig, target)
    assert target.read_bytes()[:8] == PNG_SIGNATURE
    assert [p.name for p in tmp_path.iterdir()] == ["world.png"]
    viz.save_figure(fig, tmp_path / "world.svg")
    assert b"<svg" in (tmp_path / "world.svg").read_bytes()[:1000]


def test_save_figure_rejects_an_unknown_format(scene: Scenario, tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="cannot write 'xyz' files"):
        viz.save_figure(viz.world_figure(scene), tmp_path / "world.xyz")
    assert list(tmp_path.iterdir()) == []


def test_world_figure_with_a_push(
    scene: Scenario, push_o13_east: PushOutcome, path_region  # noqa: ANN001
) -> None:
    before = scene.initial_state()
    fig = viz.world_figure(scene, push_o13_east.state, outcome=push_o13_east, before=before,
                           region=path_region)
    (ax,) = fig.axes
    assert ax.get_title() == "fig3: push o13 at 0° — blocked after 9.33 cm: o11 blocked o13"
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert legend == [
        "wall", "movable object", "highlighted", "start pose", "goal pose", "before the push",
        "trail",
        "trail (pushed along)", "push o13 at 0°", "pusher", "blocking object", "footprint",
    ]
    assert "blocking-text" in {t.get_gid() for t in ax.texts}


def test_world_figure_without_a_push(scene: Scenario) -> None:
    fig = viz.world_figure(scene, title="Fig. 3")
    (ax,) = fig.axes
    assert ax.get_title() == "Fig. 3"
    assert len([p for p in ax.patches if p.get_gid().startswith("object:")]) == 4
    assert viz.world_figure(scene).axes[0].get_title() == "fig3"


def test_world_figure_rejects_a_state_that_is_not_the_push_result(
    scene: Scenario, push_o13_east: PushOutcome
) -> None:
    with pytest.raises(ValueError, match="state: with an outcome"):
        viz.world_figure(scene, scene.initial_state(), outcome=push_o13_east)


# ---------------------------------------------------------------------------- layering


def test_importing_viz_does_not_load_matplotlib() -> None:
    code = (
        "import sys, namo_edu.viz, namo_edu.physics, namo_edu.geometry; "
        "print('matplotlib' in sys.modules); "
        "from namo_edu import scenarios; namo_edu.viz.draw_world(scenarios.fig3_scene()); "
        "print('matplotlib' in sys.modules); print('matplotlib.pyplot' in sys.modules)"
    )
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert run.stdout.split() == ["False", "True", "False"]

