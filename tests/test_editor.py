"""The room editor, driven headless through its widgets (values set, buttons clicked).

ipywidgets runs without a kernel here: setting ``slider.value`` and ``button.click()`` fire
the callbacks synchronously, so each test does what a learner does with the mouse and
reads what the editor shows (picture, issues line, buttons, result line, explorer).
"""

from __future__ import annotations

import base64
import json
import math
from dataclasses import replace
from pathlib import Path

import pytest

from namo_edu import cli
from namo_edu.files import load_scenario, scenario_to_dict
from namo_edu.model import Obstacle, Pose, rectangle
from namo_edu.scenarios import TEACHING_SCENES, fig3_scene, fig4_scene, paper_room
from namo_edu.widgets import RRTExplorer, SearchTreeExplorer
from namo_edu.widgets.editor import (
    PAPER_ROOM_CHOICE,
    RoomEditor,
    RoomError,
    find_room_problems,
    free_spot,
    room_problems,
)


@pytest.fixture
def editor() -> RoomEditor:
    """Fig. 3's room with one square added at the free spot nearest the centre (o15)."""
    ed = RoomEditor(fig3_scene())
    ed.add_btn.click()
    return ed


def png(ed: RoomEditor) -> bytes:
    return bytes(ed.image.value)


# ---------------------------------------------------------------------------- the rules


def test_a_teaching_scene_and_paper_rooms_have_no_problems() -> None:
    assert room_problems(fig3_scene()) == []
    assert room_problems(fig4_scene()) == []
    assert room_problems(paper_room(0.56, 3, layout="scatter")) == []


def test_overlapping_objects_are_named_both() -> None:
    scene = fig3_scene()
    o13 = scene.obstacle("o13")
    on_o11 = Obstacle("o13", o13.placed(Pose(11.0, 4.0)))
    problems = find_room_problems(replace(scene, obstacles=(scene.obstacles[0], on_o11)))
    assert [(p.names, p.text) for p in problems] == [(("o11", "o13"), "o11 overlaps o13")]


def test_objects_that_only_touch_do_not_overlap() -> None:
    scene = fig3_scene()
    a = Obstacle("a", rectangle(Pose(5.0, 4.0), 2.0, 2.0))
    b = Obstacle("b", rectangle(Pose(7.0, 4.0), 2.0, 2.0))  # shares an edge with a
    assert room_problems(replace(scene, obstacles=(a, b))) == []


def test_walls_start_and_goal_and_names() -> None:
    scene = fig3_scene()
    out = Obstacle("o1", rectangle(Pose(18.5, 4.0), 2.0, 2.0))  # crosses the right wall
    twin = Obstacle("o1", rectangle(Pose(4.0, 1.5), 1.0, 1.0))
    bad = replace(scene, obstacles=(out, twin), start=Pose(0.5, 4.0, 0.0), goal=Pose(17.5, 7.5, 0.0))
    assert room_problems(bad) == [
        "o1 is outside the walls", "two objects are named o1",
        "the start body is outside the room", "the goal body is outside the room",
    ]


def test_a_free_spot_is_free_or_the_centre() -> None:
    scene = paper_room(0.43, 0, layout="grid")
    pose = free_spot(scene, 3.0)
    assert pose == Pose(9.5, 22.52)  # nearest the centre, between two rows
    square = Obstacle("new", rectangle(pose, 3.0, 3.0))
    assert room_problems(replace(scene, obstacles=(*scene.obstacles, square))) == []
    assert free_spot(scene, 3.94) == Pose(9.5, 19.0)  # no room for a fifth square in a row


# ---------------------------------------------------------------------------- editing


def test_add_puts_a_named_square_at_a_free_spot(editor: RoomEditor) -> None:
    names = [o.name for o in editor.scenario.obstacles]
    assert names == ["o11", "o12", "o13", "o14", "o15"]  # one more, the next name
    assert editor.selected == "o15" and editor.object_picker.value == "o15"
    assert editor.pose("o15") == Pose(9.5, 4.0, 0.0)  # the room's centre is free
    assert editor.size("o15") == pytest.approx((2.25, 2.25))  # the mean side of fig3's squares
    assert editor.problems == [] and not editor.plan_btn.disabled


def test_moving_with_the_sliders_sets_the_pose_exactly_and_redraws(editor: RoomEditor) -> None:
    before = png(editor)
    editor.obj_x.value = 9.75
    after_x = png(editor)
    editor.obj_y.value = 3.5
    editor.obj_theta.value = 30.0
    assert editor.pose("o15") == Pose(9.75, 3.5, math.radians(30.0))
    assert before != after_x != png(editor)
    o15 = editor.scenario.obstacle("o15")
    corners = rectangle(Pose(9.75, 3.5, math.radians(30.0)), 2.25, 2.25)
    assert [c for v in o15.vertices for c in v] == pytest.approx([c for v in corners for c in v])


def test_the_fast_redraw_shows_what_a_full_redraw_shows(editor: RoomEditor) -> None:
    for x in (9.0, 9.2, 9.4):
        editor.obj_x.value = x
    fast = png(editor)
    editor._changed(full=True)
    assert png(editor) == fast


def test_resize_rotate_and_delete(editor: RoomEditor) -> None:
    editor.obj_width.value = 3.0
    editor.obj_height.value = 1.0
    assert editor.size("o15") == pytest.approx((3.0, 1.0))
    assert editor.scenario.obstacle("o15").area == pytest.approx(3.0)
    editor.movable.value = False
    assert not editor.scenario.obstacle("o15").movable
    editor.object_picker.value = "o12"
    assert editor.selected == "o12" and editor.obj_x.value == pytest.approx(9.25)
    editor.delete_btn.click()
    assert editor.scenario.names == ("o11", "o13", "o14", "o15")


def test_an_overlap_is_shown_and_refused_until_it_is_fixed(editor: RoomEditor, tmp_path: Path) -> None:
    editor.obj_x.value = 12.0  # onto o11
    problems = room_problems(editor.scenario)
    assert problems == ["o11 overlaps o15"] == editor.problems
    assert "o11 overlaps o15" in editor.issues.value and "cannot plan" in editor.issues.value
    assert editor.plan_btn.disabled and editor.save_btn.disabled
    assert editor._picture.live[1].get_text() == "o15 ✗"  # the label says it, not colour alone
    with pytest.raises(RoomError, match="o11 overlaps o15") as err:
        editor.plan()
    assert isinstance(err.value, ValueError)
    with pytest.raises(RoomError, match="cannot save"):
        editor.save(tmp_path / "room.json")
    assert not (tmp_path / "room.json").exists()
    editor.obj_x.value = 9.5
    assert editor.problems == [] and not editor.plan_btn.disabled and not editor.save_btn.disabled
    assert editor.issues.value.endswith("— ✓ no problems: the room can be planned")
    assert editor._picture.live[1].get_text() == "o15"


def test_start_and_goal_outside_the_room(editor: RoomEditor) -> None:
    editor.goal_x.value = 18.5
    assert editor.problems == ["the goal body is outside the room"] and editor.plan_btn.disabled
    editor.goal_theta.value = 0.0
    assert editor.scenario.goal == Pose(18.5, 4.0, 0.0)
    assert editor.problems == ["the goal body is outside the room"]  # along x it sticks out further
    editor.goal_x.value = 16.0
    editor.start_y.value = 3.0
    assert editor.problems == [] and editor.scenario.start == Pose(1.5, 3.0, math.pi / 2)


def test_the_editor_displays_itself_with_a_picture_and_its_issues(editor: RoomEditor) -> None:
    bundle = editor._repr_mimebundle_()
    data = bundle[0] if isinstance(bundle, tuple) else bundle
    assert "application/vnd.jupyter.widget-view+json" in data
    assert base64.b64decode(data["image/png"]) == png(editor)
    assert data["text/plain"] == "RoomEditor('fig3'): ✓ no problems: the room can be planned"


# ---------------------------------------------------------------------------- files and rooms


def test_save_then_load_gives_the_same_room(editor: RoomEditor, tmp_path: Path) -> None:
    editor.obj_theta.value = 15.0
    editor.obj_width.value = 1.5
    editor.movable.value = False
    editor.start_y.value = 3.5
    path = tmp_path / "my_room.json"
    editor.filename.value = str(path)
    editor.save_btn.click()
    assert "saved" in editor.file_status.value
    assert json.loads(path.read_text())["format"] == "namo-edu/scenario@1"
    other = RoomEditor()
    other.load(path)
    assert scenario_to_dict(other.scenario) == scenario_to_dict(editor.scenario)
    assert load_scenario(path) == editor.scenario  # what `namo-edu plan FILE` reads
    again = RoomEditor(paper_room(0.18, 0))
    again.filename.value = str(path)
    again.open_btn.click()
    assert scenario_to_dict(again.scenario) == scenario_to_dict(editor.scenario)


def test_the_command_line_plans_a_saved_room(editor: RoomEditor, tmp_path: Path) -> None:
    editor.save(tmp_path / "room.json")
    code = cli.main(["plan", str(tmp_path / "room.json"), "--planner", "straight", "--samples", "2",
                     "--max-level", "1", "-o", str(tmp_path / "plan.json")])
    assert code in (0, 1)  # planned (1: no plan found), not refused as bad input (2)
    written = json.loads((tmp_path / "plan.json").read_text())
    assert written["scenario"] == "fig3" and len(written["final_obstacles"]) == 5


def test_opening_a_missing_file_says_so(editor: RoomEditor, tmp_path: Path) -> None:
    editor.filename.value = str(tmp_path / "nothing.json")
    editor.open_btn.click()
    assert "no such file" in editor.file_status.value
    assert editor.scenario.names[-1] == "o15"  # the room is unchanged


def test_loading_a_paper_room_gives_its_20_objects(editor: RoomEditor) -> None:
    editor.scene.value = PAPER_ROOM_CHOICE
    assert not editor.clutter.disabled
    editor.clutter.value = 0.43
    editor.room_layout.value = "grid"
    editor.room_seed.value = 3
    editor.load_btn.click()
    assert len(editor.scenario.obstacles) == 20
    assert scenario_to_dict(editor.scenario) == scenario_to_dict(paper_room(0.43, 3, layout="grid"))
    assert editor.obj_y.max > 38.0 and editor.selected == "o1"


@pytest.mark.parametrize("name", sorted(TEACHING_SCENES))
def test_loading_a_teaching_scene(editor: RoomEditor, name: str) -> None:
    editor.scene.value = name
    assert editor.clutter.disabled
    editor.load_btn.click()
    assert editor.scenario == TEACHING_SCENES[name]()


def test_bad_names_are_errors(editor: RoomEditor) -> None:
    with pytest.raises(RoomError, match="no object named 'o99'"):
        editor.select("o99")
    with pytest.raises(RoomError, match="unknown scene 'fig9'"):
        editor.load_scene("fig9")
    with pytest.raises(RoomError, match="width: must be positive"):
        editor.resize("o15", width=0.0)


# ---------------------------------------------------------------------------- planning


def test_plan_fig3_straight_opens_the_search_explorer() -> None:
    editor = RoomEditor(fig3_scene())
    editor.planner.value = "straight"
    editor.plan_btn.click()
    assert editor.result is not None and editor.result.success
    assert editor.result_line.value.startswith("straight: ✓ success · 2 pushes")
    assert isinstance(editor.explorer, SearchTreeExplorer)
    assert editor.explorer_box.children == (editor.explorer.widget,)
    assert editor.explorer.header.value.startswith("IDBFS depth 0 · step 1/")
    editor.obj_x.value = 6.5
    assert editor.result_line.value.endswith("(planned before your last edit)")


def test_plan_rrt_opens_the_rrt_explorer() -> None:
    editor = RoomEditor(fig4_scene(), plan_options={"time_limit": 5.0})
    editor.planner.value = "rrt"
    result = editor.plan()
    assert not result.success and editor.result_line.value.startswith("rrt: ✗ no plan · 0 pushes")
    assert isinstance(editor.explorer, RRTExplorer)
    assert editor.explorer.header.value.startswith("IDBFS depth 0 · sample 0 · shrink step 0")


def test_a_slider_value_sent_back_snapped_to_its_step_is_not_an_edit(editor: RoomEditor) -> None:
    """In a browser the page returns a value set from Python snapped to the slider's step."""
    editor.move("o15", x=9.495)
    editor.plan_options = {"samples": 1, "max_level": 1, "time_limit": 5.0}
    result = editor.plan()
    editor.obj_x.value = 9.5  # the page's echo of 9.495 (step 0.01): ignored
    editor.start_x.value = 1.4999999999999996  # the echo of 1.5
    assert editor.pose("o15").x == 9.495 and editor.scenario.start.x == 1.5
    assert editor.result is result and "planned before your last edit" not in editor.result_line.value
    editor.obj_x.value = 9.51  # a step further: the learner moved it
    assert editor.pose("o15").x == 9.51
