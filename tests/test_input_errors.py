"""Misuse raises a NamoError naming the field; clockwise obstacles keep their vertex order; a
malformed trace, plan or push file is refused in one line that names the file and the field."""

from __future__ import annotations

import copy
import json
import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from namo_edu import NamoError, Obstacle, Pose, Push, Scenario
from namo_edu.cli import main
from namo_edu.files import save_scenario, state_from_polygons
from namo_edu.physics import PushError, World
from namo_edu.planners import PlanError, plan, plan_to_dict
from namo_edu.scenarios import fig3_scene
from namo_edu.trace import SearchTrace, TraceError
from namo_edu.validate import validate_plan

CW_BOX = ((8.0, 6.0), (10.0, 6.0), (10.0, 4.0), (8.0, 4.0))  # clockwise


def _clockwise_scene() -> Scenario:
    return Scenario("cw", (0.0, 0.0, 19.0, 8.0), (Obstacle("o1", CW_BOX),), Pose(1.5, 1.5), Pose(17.5, 1.5))


def test_a_clockwise_obstacle_keeps_its_vertex_order() -> None:
    scene = _clockwise_scene()
    placed = scene.polygons(scene.initial_state())[0]
    assert [c for p in placed for c in p] == pytest.approx([c for p in CW_BOX for c in p])
    moved = scene.obstacles[0].placed(Pose(5.0, 5.0, math.pi / 2))
    pose = state_from_polygons(scene, [moved]).poses[0]
    assert (pose.x, pose.y, pose.theta) == pytest.approx((5.0, 5.0, math.pi / 2))


def test_a_plan_in_a_room_with_a_clockwise_obstacle_validates() -> None:
    result = plan(_clockwise_scene(), "straight", seed=0)
    assert result.success and result.pushes == ()
    check = validate_plan(result.scenario, plan_to_dict(result))
    assert check.ok, check.problems


def test_a_push_of_a_clockwise_obstacle_moves_it_rigidly() -> None:
    scene = _clockwise_scene()
    out = World(scene).simulate_push(scene.initial_state(), Push("o1", 0.0), None)
    assert out.status in ("capped", "blocked") and out.distance > 1.0
    after = scene.polygons(out.state)[0]
    sides = [math.dist(after[i], after[i - 1]) for i in range(4)]
    assert sides == pytest.approx([math.dist(CW_BOX[i], CW_BOX[i - 1]) for i in range(4)])


def test_an_unknown_search_setting_is_a_plan_error_naming_it() -> None:
    with pytest.raises(PlanError, match=r"^plan: max_levle: is not a search setting"):
        plan(fig3_scene(), "straight", max_levle=2)


@pytest.mark.parametrize(("push", "field"), [
    (Push("zz", 0.0), "object"),
    (Push("o13", math.nan), "angle"),
    (Push("o13", 0.0, -1.0), "distance"),
])
def test_a_push_that_cannot_be_simulated_is_a_push_error(push: Push, field: str) -> None:
    scene = fig3_scene()
    with pytest.raises(PushError) as err:
        World(scene).simulate_push(scene.initial_state(), push)
    assert isinstance(err.value, NamoError) and err.value.field == field


# ---------------------------------------------------------------------------- malformed files

FIXTURES = Path(__file__).resolve().parent / "fixtures"


def _first(doc: dict[str, Any], kind: str) -> int:
    return next(i for i, e in enumerate(doc["events"]) if e["kind"] == kind)


def _set(path: str, value: Any) -> Callable[[dict[str, Any]], None]:
    """An edit of a document: the key at ``path`` (``a.b.0.c``) set to ``value``, or deleted (DROP)."""
    *where, last = path.split(".")

    def edit(doc: dict[str, Any]) -> None:
        d: Any = doc
        for k in where:
            d = d[int(k)] if isinstance(d, list) else d[k]
        key: Any = int(last) if isinstance(d, list) else last
        if value is DROP:
            del d[key]
        else:
            d[key] = value

    return edit


DROP = object()


def _run_bad(capsys: pytest.CaptureFixture[str], argv: list[str]) -> str:
    """Run the command line; it must exit 2 with one line on stderr, nothing on stdout."""
    code = main(argv)
    out = capsys.readouterr()
    assert code == 2, out
    lines = out.err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in out.err, out.err
    assert out.out == ""
    return lines[0]


#: (fixture, edit, the field named, the problem): every one a trace `namo-edu export` refuses.
BAD_TRACES = [
    ("fig4_straight_seed0", _set("states", DROP), "states", "missing required key"),
    ("fig4_straight_seed0", _set("nodes", {}), "nodes", "must be a list, got an object"),
    ("fig4_straight_seed0", _set("states.2.1", [1.0, 2.0]), "states[2][1]", "must have 3 numbers, got 2"),
    ("fig4_straight_seed0", _set("states.2", [[1.0, 2.0, 0.0]]), "states[2]",
     "must hold 4 poses (one per object of the scene), got 1"),
    ("fig4_straight_seed0", _set("nodes.3.before", DROP), "nodes[3].before", "missing required key"),
    ("fig4_straight_seed0", _set("events.23.rule", 5), "events[23].rule",
     "must be a string, got the number 5"),
    ("fig4_straight_seed0", _set("nodes.3.before", 57), "nodes[3].before",
     "must be the index of a state (0 … 5), got 57"),
    ("fig4_straight_seed0", _set("nodes.3.id", 4), "nodes[3].id",
     "must be 3 (the node's place in the list), got 4"),
    ("fig4_straight_seed0", _set("nodes.3.object", "o99"), "nodes[3].object",
     "no object 'o99' in the trace's scene"),
    ("fig4_straight_seed0", _set("nodes.3.status", "done"), "nodes[3].status",
     "must be one of root, cleared, blocked, infeasible, capped, got 'done'"),
    ("fig4_straight_seed0", _set("nodes.6.frames.0.pusher", "up"), "nodes[6].frames[0].pusher",
     "must be a list of 3 numbers, got a string"),
    ("fig4_straight_seed0", _set("regions.0.0.1", [1.0]), "regions[0][0][1]",
     "must have 2 numbers, got 1"),
    ("fig4_straight_seed0", _set("events.0.kind", DROP), "events[0].kind", "missing required key"),
    ("fig4_straight_seed0", _set("events.0.depth", "one"), "events[0].depth",
     "must be an integer, got a string"),
    ("fig4_straight_seed0", _set("reading", 5), "reading", "must be an object"),
    ("fig3_mincol_seed0_samples2_level1", _set("rrt.0.start_tree.q", DROP), "rrt[0].start_tree.q",
     "missing required key"),
    ("fig3_mincol_seed0_samples2_level1", _set("rrt.2.goal_tree.parent.1", 10**6),
     "rrt[2].goal_tree.parent[1]", "must be a node index or -1, got 1000000"),
    ("fig3_mincol_seed0_samples2_level1", _set("events.1.attempt", 99), "events[1].attempt",
     "must be the index of an RRT attempt (0 … 20), got 99"),
]


@pytest.mark.parametrize(("fixture", "edit", "field", "problem"), BAD_TRACES,
                         ids=[f"{f}:{fld}" for f, _, fld, _ in BAD_TRACES])
def test_a_malformed_trace_names_the_field(
    fixture: str, edit: Callable[[dict[str, Any]], None], field: str, problem: str,
    tmp_path: Path, capsys: pytest.CaptureFixture[str],
) -> None:
    doc = json.loads((FIXTURES / f"{fixture}.json").read_text(encoding="utf-8"))
    edit(doc)
    path = tmp_path / "trace.json"
    path.write_text(json.dumps(doc), encoding="utf-8")
    line = _run_bad(capsys, ["export", str(path), "-o", str(tmp_path / "player.html")])
    assert line.startswith(f"namo-edu export: error: {path}: {field}: "), line
    assert problem in line
    assert sorted(p.name for p in tmp_path.iterdir()) == ["trace.json"]


def test_the_events_fields_are_named_by_kind() -> None:
    doc = json.loads((FIXTURES / "fig4_straight_seed0.json").read_text(encoding="utf-8"))
    k = _first(doc, "expand")
    bad = {**doc, "events": [*doc["events"][:k], {"kind": "expand", "object": "o13", "level": 1},
                             *doc["events"][k + 1:]]}
    with pytest.raises(TraceError, match=rf"^t\.json: events\[{k}\]\.node: missing required key$"):
        SearchTrace.from_dict(bad, "t.json")
    q = _first(doc, "queued")
    doc["events"][q]["position"] = -1
    with pytest.raises(TraceError, match=rf"^t\.json: events\[{q}\]\.position: must be ≥ 0, got -1$"):
        SearchTrace.from_dict(doc, "t.json")


def test_every_committed_trace_still_reads() -> None:
    for path in sorted(FIXTURES.glob("*.json")):
        trace = SearchTrace.load(path)
        again = json.loads(json.dumps(trace.to_dict()))
        assert again == json.loads(path.read_text(encoding="utf-8")), path.name


@pytest.fixture(scope="module")
def fig3_files(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict[str, Any], dict[str, Any]]:
    """fig3 as a scenario file, its straight plan and a push of o13 as documents."""
    d = tmp_path_factory.mktemp("fig3")
    scene = fig3_scene()
    save_scenario(scene, d / "fig3.json")
    doc = plan_to_dict(plan(scene, "straight", seed=0))
    push = ["push", str(d / "fig3.json"), "--object", "o13", "--angle", "0", "-o", str(d / "push.json")]
    assert main(push) == 0
    return d / "fig3.json", doc, json.loads((d / "push.json").read_text(encoding="utf-8"))


BAD_PLANS = [
    (_set("planner", DROP), "planner", "missing required key"),
    (_set("success", DROP), "success", "missing required key"),
    (_set("pushes.0.angle", DROP), "pushes[0].angle", "missing required key"),
    (_set("pushes.0.object", 3), "pushes[0].object", "must name an object"),
    (_set("pushes.1", "o11"), "pushes[1]", "must be an object"),
    (_set("final_obstacles.1.vertices", DROP), "final_obstacles[1].vertices", "missing required key"),
    (_set("corridor.width", DROP), "corridor.width", "missing required key"),
    (_set("stats", []), "stats", "must be an object, got []"),
    (_set("stats.reason", 7), "stats.reason", "must be a string, got 7"),
]


@pytest.mark.parametrize(("edit", "field", "problem"), BAD_PLANS, ids=[f for _, f, _ in BAD_PLANS])
@pytest.mark.parametrize("command", ["validate", "show"])
def test_a_malformed_plan_names_the_field(
    command: str, edit: Callable[[dict[str, Any]], None], field: str, problem: str,
    fig3_files: tuple[Path, dict[str, Any], dict[str, Any]], tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
) -> None:
    scene, doc, _ = fig3_files
    doc = copy.deepcopy(doc)
    edit(doc)
    path = tmp_path / "plan.json"
    path.write_text(json.dumps(doc), encoding="utf-8")
    output = ["-o", str(tmp_path / "plan.png")] if command == "show" else []
    argv = [command, str(scene), str(path), *output]
    line = _run_bad(capsys, argv)
    assert line.startswith(f"namo-edu {command}: error: {path}: {field}: "), line
    assert problem in line
    assert sorted(p.name for p in tmp_path.iterdir()) == ["plan.json"]


BAD_PUSHES = [
    (_set("object", DROP), "object", "missing required key"),
    (_set("angle", DROP), "angle", "missing required key"),
    (_set("scenario", DROP), "scenario", "missing required key"),
    (_set("angle", "north"), "angle", "must be a finite number, got 'north'"),
    (_set("object", "o99"), "object", "names no object of scenario 'fig3', got 'o99'"),
    (_set("reading", {}), "reading.contact", "missing required key"),
    (_set("reading.push_cap", DROP), "reading.push_cap", "missing required key"),
]


@pytest.mark.parametrize(("edit", "field", "problem"), BAD_PUSHES, ids=[f for _, f, _ in BAD_PUSHES])
def test_a_malformed_push_file_names_the_field(
    edit: Callable[[dict[str, Any]], None], field: str, problem: str,
    fig3_files: tuple[Path, dict[str, Any], dict[str, Any]], tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
) -> None:
    scene, _, doc = fig3_files
    doc = copy.deepcopy(doc)
    edit(doc)
    path = tmp_path / "push.json"
    path.write_text(json.dumps(doc), encoding="utf-8")
    line = _run_bad(capsys, ["show", str(scene), str(path), "-o", str(tmp_path / "push.png")])
    assert line.startswith(f"namo-edu show: error: {path}: {field}: "), line
    assert problem in line
    assert sorted(p.name for p in tmp_path.iterdir()) == ["push.json"]
