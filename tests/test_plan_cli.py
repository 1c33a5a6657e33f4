"""``namo-edu plan``, ``validate`` and ``show`` through the command line (design §4.2, §4.3).

Every case runs ``python -m namo_edu …`` in a subprocess, in a folder of its own that holds
only its input files, so "no output file written" is checked by listing the folder.
Independent commands run in parallel (a thread pool of subprocesses); the module's
fixtures run each phase once: scenarios, then plans, then everything that reads a plan.

Exit codes (design §4.3): 0 success; 1 no plan found / validation failed; 2 bad input, with
one line on stderr naming the file and the field or option, and no traceback.
"""

from __future__ import annotations

import copy
import json
import os
import shutil
import subprocess
import sys
import time
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from typing import Any

import pytest

from namo_edu.files import PLAN_FORMAT, load_scenario
from namo_edu.validate import check_plan_document, validate_plan

ENV = {**os.environ, "MPLBACKEND": "Agg"}

#: design §4.2, exactly (``corridor``: a straight-line plan), and the reading it was made
#: under (design §1.1).
PLAN_KEYS = {"format", "scenario", "planner", "seed", "success", "pushes", "robot_path",
             "corridor", "final_obstacles", "stats", "reading"}
PUSH_KEYS = {"object", "angle", "distance", "level"}
CORRIDOR_KEYS = {"center", "angle", "length", "width"}
STATS_KEYS = {"time_s", "pushes_simulated", "nodes", "shrink_steps"}  # at least these
WALL_CLOCK = ("time_s", "physics_time_s")  # stats that measure time, not the search

#: The paper room of the push-budget case: `namo-edu scenario --clutter 49 --layout scatter --seed 1`
#: needs 3 pushes and simulates 50, so 3 simulated pushes are not enough.
ROOM49 = ["--clutter", "49", "--layout", "scatter", "--seed", "1"]
#: The paper room of the time-limit case. ROOM49 plans in about 0.2 s, inside 0.5 s, so
#: this one is used instead: at 56 % clutter, seed 11, no plan is found within 3 s.
ROOM56 = ["--clutter", "56", "--layout", "scatter", "--seed", "11"]


@dataclass(frozen=True)
class Run:
    args: tuple[str, ...]
    cwd: Path
    returncode: int
    stdout: str
    stderr: str
    wall: float

    def __str__(self) -> str:
        return (f"namo-edu {' '.join(self.args)} (in {self.cwd.name}) → {self.returncode}\n"
                f"stdout: {self.stdout}\nstderr: {self.stderr}")


def cli(cwd: Path, *args: str) -> Run:
    t = time.perf_counter()
    r = subprocess.run([sys.executable, "-m", "namo_edu", *args], cwd=cwd, env=ENV,
                       capture_output=True, text=True, timeout=120)
    return Run(args, cwd, r.returncode, r.stdout, r.stderr, time.perf_counter() - t)


def run_all(jobs: dict[str, Callable[[], Run]]) -> dict[str, Run]:
    with ThreadPoolExecutor(max_workers=2 * (os.cpu_count() or 2)) as pool:
        futures = {key: pool.submit(job) for key, job in jobs.items()}
        return {key: f.result() for key, f in futures.items()}


def folder(base: Path, name: str, files: dict[str, Path | str | dict[str, Any]]) -> Path:
    """A fresh folder ``base/name`` holding ``files`` (copies, texts or JSON documents)."""
    d = base / name
    d.mkdir()
    for fname, src in files.items():
        if isinstance(src, Path):
            shutil.copyfile(src, d / fname)
        elif isinstance(src, str):
            (d / fname).write_text(src, encoding="utf-8")
        else:
            (d / fname).write_text(json.dumps(src, indent=1), encoding="utf-8")
    return d


def listing(d: Path) -> set[str]:
    return {str(p.relative_to(d)) for p in d.rglob("*")}


def read(path: Path) -> Any:
    return json.loads(path.read_text(encoding="utf-8"))


# ---------------------------------------------------------------------------- fixtures


@pytest.fixture(scope="module")
def base(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("plan_cli")


@pytest.fixture(scope="module")
def scenes(base: Path) -> dict[str, Path]:
    """fig4, ROOM49 and ROOM56 as scenario files, written by ``namo-edu scenario``."""
    d = base / "scenes"
    d.mkdir()
    runs = run_all({
        "fig4": partial(cli, d, "scenario", "--scene", "fig4", "-o", "fig4.json"),
        "room49": partial(cli, d, "scenario", *ROOM49, "-o", "room49.json"),
        "room56": partial(cli, d, "scenario", *ROOM56, "-o", "room56.json"),
    })
    for r in runs.values():
        assert r.returncode == 0, str(r)
    return {name: d / f"{name}.json" for name in runs}


PLAN_JOBS = {
    # name: (scene, extra options)
    "fig4_a": ("fig4", ["--planner", "straight", "--seed", "0"]),
    "fig4_b": ("fig4", ["--planner", "straight", "--seed", "0"]),
    "room_a": ("room49", ["--seed", "0"]),
    "room_b": ("room49", ["--seed", "0"]),
    "pushes3": ("room49", ["--seed", "0", "--max-pushes", "3"]),
}


@pytest.fixture(scope="module")
def plans(base: Path, scenes: dict[str, Path]) -> dict[str, Run]:
    """``namo-edu plan s.json … -o p.json --trace t.json``, each in its own folder."""
    jobs: dict[str, Callable[[], Run]] = {}
    for name, (scene, extra) in PLAN_JOBS.items():
        d = folder(base, name, {"s.json": scenes[scene]})
        jobs[name] = partial(cli, d, "plan", "s.json", *extra, "-o", "p.json", "--trace", "t.json")
    return run_all(jobs)


def _translate(vertices: list[list[float]], dx: float, dy: float) -> list[list[float]]:
    return [[x + dx, y + dy] for x, y in vertices]


def _centroid(vertices: list[list[float]]) -> tuple[float, float]:
    n = len(vertices)
    return sum(v[0] for v in vertices) / n, sum(v[1] for v in vertices) / n


def _final(doc: dict[str, Any], name: str) -> dict[str, Any]:
    return next(o for o in doc["final_obstacles"] if o["name"] == name)


def _overlap_o13_on_o14(doc: dict[str, Any]) -> None:
    a, b = _final(doc, "o13"), _final(doc, "o14")
    (ax, ay), (bx, by) = _centroid(a["vertices"]), _centroid(b["vertices"])
    a["vertices"] = _translate(a["vertices"], bx - ax, by - ay)


def _o13_outside(doc: dict[str, Any]) -> None:
    o = _final(doc, "o13")
    o["vertices"] = _translate(o["vertices"], 0.0, 10.0)


def _corridor_onto_o13(doc: dict[str, Any]) -> None:
    """Up 2.5 cm, over o13 (robot_path moved with it, so only the clearance is wrong)."""
    doc["corridor"]["center"][1] += 2.5
    for q in doc["robot_path"]:
        q[1] += 2.5


def _o13_scaled(doc: dict[str, Any]) -> None:
    o = _final(doc, "o13")
    cx, cy = _centroid(o["vertices"])
    o["vertices"] = [[cx + 1.2 * (x - cx), cy + 1.2 * (y - cy)] for x, y in o["vertices"]]


def _shelf_moved(doc: dict[str, Any]) -> None:
    o = _final(doc, "shelf1")
    o["vertices"] = _translate(o["vertices"], 0.3, 0.0)


def _no_success(doc: dict[str, Any]) -> None:
    doc["success"] = False


def _o14_missing(doc: dict[str, Any]) -> None:
    doc["final_obstacles"] = [o for o in doc["final_obstacles"] if o["name"] != "o14"]


#: Tampered fig4 plans: the edit, and what the validator's stdout must say.
TAMPERING: dict[str, tuple[Callable[[dict[str, Any]], None], list[str]]] = {
    "overlapping objects": (_overlap_o13_on_o14, ["condition 1", "o13 and o14 overlap"]),
    "object outside the room": (_o13_outside, ["condition 2", "o13", "outside the room"]),
    "corridor onto an object": (_corridor_onto_o13, ["corridor is not clear", "o13 overlaps it"]),
    "object's shape changed": (_o13_scaled, ["o13 changed shape"]),
    "fixed object moved": (_shelf_moved, ["shelf1 cannot be pushed, but it moved"]),
    "success false": (_no_success, ["no success"]),
    "object missing": (_o14_missing, ["final_obstacles do not match", "o14"]),
}

PLAN_OPTION_ERRORS = {
    # name: (options, what the one stderr line must name besides the scenario file)
    "unknown planner": (["--planner", "nosuchplanner"], "--planner"),
    "max-level -1": (["--max-level", "-1"], "--max-level"),
    "directions 0": (["--directions", "0"], "--directions"),
    "samples 0": (["--samples", "0"], "--samples"),
    "time-limit 0": (["--time-limit", "0"], "--time-limit"),
    "time-limit -5": (["--time-limit", "-5"], "--time-limit"),
    "max-pushes 0": (["--max-pushes", "0"], "--max-pushes"),
}

MALFORMED_SCENARIO: dict[str, Any] = {"format": "namo-edu/scenario@1", "units": "cm", "name": "broken",
                      "room": [0, 0, 19, 8], "obstacles": [], "start": [1, 1, 0]}


#: A 250-character trace name: itself a legal file name (at most 255), but the atomic
#: writer's temporary file beside it (".NAME.XXXXXXXX.json", 15 more characters) is not.
TRACE_250 = "t" * 245 + ".json"

#: A scenario with one asymmetric object, and a plan whose final object is its mirror
#: image (reflected about x = 9.5): every pairwise vertex distance and the area are kept,
#: but no rigid motion in the plane (and so no push) turns a triangle into its mirror image.
TRIANGLE_SCENE: dict[str, Any] = {"format": "namo-edu/scenario@1", "units": "cm", "name": "triangle",
                  "room": [0, 0, 19, 8],
                  "obstacles": [{"name": "t1", "vertices": [[8, 5], [11, 5], [8, 7]]}],
                  "start": [1.5, 2, 1.5707963267948966], "goal": [17.5, 2, 1.5707963267948966]}
MIRRORED_PLAN: dict[str, Any] = {
                 "format": PLAN_FORMAT, "scenario": "triangle", "planner": "straight", "seed": 0,
                 "success": True, "pushes": [], "robot_path": [[0.75, 2, 0], [18.25, 2, 0]],
                 "corridor": {"center": [9.5, 2], "angle": 0, "length": 17.5, "width": 1.5},
                 "final_obstacles": [{"name": "t1", "vertices": [[11, 5], [8, 5], [11, 7]]}],
                 "stats": {"time_s": 0.0, "pushes_simulated": 0, "nodes": 0, "shrink_steps": 0}}


@dataclass(frozen=True)
class Case:
    run: Run
    before: set[str]  # the folder's files before the command
    names: tuple[str, ...] = ()  # what stderr (bad input) or stdout (tampering) must name


@pytest.fixture(scope="module")
def checks(base: Path, scenes: dict[str, Path], plans: dict[str, Run]) -> dict[str, Case]:
    """Validate fig4's plan and tampered copies of it, bad input, show, and edge cases."""
    assert plans["fig4_a"].returncode == 0, str(plans["fig4_a"])
    plan_path = base / "fig4_a" / "p.json"
    good = read(plan_path)
    s = scenes["fig4"]
    specs: dict[str, tuple[Path, tuple[str, ...], tuple[str, ...]]] = {}

    def add(key: str, files: dict[str, Path | str | dict[str, Any]], args: list[str],
            names: tuple[str, ...] = ()) -> None:
        d = folder(base, "case-" + str(len(specs)), files)
        specs[key] = (d, tuple(args), names)

    add("validate", {"s.json": s, "p.json": plan_path}, ["validate", "s.json", "p.json"])
    add("show", {"s.json": s, "p.json": plan_path}, ["show", "s.json", "p.json", "-o", "plan.png"])
    for name, (edit, says) in TAMPERING.items():
        doc = copy.deepcopy(good)
        edit(doc)
        add("tamper: " + name, {"s.json": s, "p.json": doc}, ["validate", "s.json", "p.json"],
            tuple(says))
    for name, (opts, option) in PLAN_OPTION_ERRORS.items():
        add("bad: " + name, {"s.json": s},
            ["plan", "s.json", *opts, "-o", "p.json", "--trace", "t.json"], ("s.json", option))
    add("bad: malformed scenario", {"broken.json": MALFORMED_SCENARIO},
        ["plan", "broken.json", "-o", "p.json", "--trace", "t.json"], ("broken.json",))
    add("bad: plan for another scenario", {"room.json": scenes["room49"], "p.json": plan_path},
        ["validate", "room.json", "p.json"], ("p.json", "scenario", "fig4"))
    add("bad: plan not JSON", {"s.json": s, "p.json": '{"format": "namo-edu/plan@1", '},
        ["validate", "s.json", "p.json"], ("p.json", "JSON"))
    add("bad: wrong format tag", {"s.json": s, "p.json": {**good, "format": "namo-edu/plan@2"}},
        ["validate", "s.json", "p.json"], ("p.json", "format"))
    add("bad: -o into a missing folder", {"s.json": s},
        ["plan", "s.json", "-o", "nowhere/p.json", "--trace", "t.json"], ("nowhere/p.json", "-o"))
    # Edge cases (their own tests below).
    long_name = "t" * 300 + ".json"
    add("edge: negative plan seed", {"s.json": s}, ["plan", "s.json", "--seed", "-1", "-o", "p.json"],
        ("s.json", "--seed"))
    add("edge: negative scenario seed", {}, ["scenario", "--seed", "-1", "-o", "room.json"],
        ("--seed",))
    add("edge: -o name too long", {"s.json": s}, ["plan", "s.json", "-o", long_name], ("-o",))
    add("edge: trace cannot be written", {"s.json": s},
        ["plan", "s.json", "-o", "p.json", "--trace", TRACE_250], (TRACE_250, "--trace"))
    dup = copy.deepcopy(good)
    o13 = load_scenario(s).obstacle("o13")
    dup["final_obstacles"].insert(0, {"name": "o13", "vertices": [list(v) for v in o13.vertices]})
    add("edge: object listed twice", {"s.json": s, "p.json": dup}, ["validate", "s.json", "p.json"],
        ("o13",))
    add("edge: mirrored object", {"s.json": TRIANGLE_SCENE, "p.json": MIRRORED_PLAN},
        ["validate", "s.json", "p.json"], ("t1",))
    befores = {key: listing(d) for key, (d, _, _) in specs.items()}
    runs = run_all({key: partial(cli, d, *a) for key, (d, a, _) in specs.items()})
    return {key: Case(runs[key], befores[key], specs[key][2]) for key in specs}


# ---------------------------------------------------------------------------- plan, validate


def test_fig4_plan_file_has_the_contract_keys(plans: dict[str, Run], scenes: dict[str, Path],
                                              base: Path) -> None:
    """fig4, straight, seed 0 → exit 0 and a plan file with exactly the keys of design §4.2;
    the Level-2 plan of Fig. 4: push o14 aside, then o13 off the path."""
    run = plans["fig4_a"]
    assert run.returncode == 0, str(run)
    assert "wrote p.json" in run.stdout
    doc = read(base / "fig4_a" / "p.json")
    assert set(doc) == PLAN_KEYS
    assert doc["format"] == PLAN_FORMAT
    assert (doc["scenario"], doc["planner"], doc["seed"], doc["success"]) == ("fig4", "straight", 0, True)
    assert [p["object"] for p in doc["pushes"]] == ["o14", "o13"]
    for p in doc["pushes"]:
        assert set(p) == PUSH_KEYS
        assert isinstance(p["angle"], float) and p["distance"] > 0
        assert isinstance(p["level"], int) and 1 <= p["level"] <= 3
    assert doc["pushes"][0]["level"] == 2  # o14 is moved by Level 2, for o13
    assert set(doc["corridor"]) == CORRIDOR_KEYS
    assert (doc["corridor"]["length"], doc["corridor"]["width"]) == (17.5, 1.5)
    assert len(doc["corridor"]["center"]) == 2
    assert len(doc["robot_path"]) == 2 and all(len(q) == 3 for q in doc["robot_path"])
    scene = load_scenario(scenes["fig4"])
    assert [o["name"] for o in doc["final_obstacles"]] == list(scene.names)
    for o in doc["final_obstacles"]:
        assert set(o) == {"name", "vertices"}
    assert set(doc["stats"]) >= STATS_KEYS
    for key in ("pushes_simulated", "nodes", "shrink_steps"):
        assert isinstance(doc["stats"][key], int) and doc["stats"][key] >= 0
    assert doc["stats"]["pushes_simulated"] >= len(doc["pushes"])
    assert doc["stats"]["time_s"] > 0
    trace = read(base / "fig4_a" / "t.json")
    assert trace["scenario"] == "fig4" and trace["planner"] == "straight"


def test_validate_accepts_the_fig4_plan(checks: dict[str, Case]) -> None:
    run = checks["validate"].run
    assert run.returncode == 0, str(run)
    assert "p.json: valid" in run.stdout
    assert "invalid" not in run.stdout
    assert run.stderr == ""
    assert listing(run.cwd) == checks["validate"].before


@pytest.mark.parametrize("name", list(TAMPERING))
def test_validate_catches_tampering(name: str, checks: dict[str, Case]) -> None:
    """An edited fig4 plan file → exit 1, and stdout names the violated condition."""
    case = checks["tamper: " + name]
    run = case.run
    assert run.returncode == 1, str(run)
    assert "p.json: invalid:" in run.stdout
    for text in case.names:
        assert text in run.stdout, str(run)
    assert "Traceback" not in run.stderr


# ---------------------------------------------------------------------------- bad input


BAD_INPUT = [*("bad: " + n for n in PLAN_OPTION_ERRORS), "bad: malformed scenario",
             "bad: plan for another scenario", "bad: plan not JSON", "bad: wrong format tag",
             "bad: -o into a missing folder"]


@pytest.mark.parametrize("key", BAD_INPUT)
def test_bad_input_exits_2_with_one_line(key: str, checks: dict[str, Case]) -> None:
    """Exit 2; exactly one stderr line, naming the file and the field/option; no traceback;
    nothing written (the folder holds only its inputs afterwards)."""
    case = checks[key]
    run = case.run
    assert _bad_input_problem(case) is None, str(run)
    assert run.stderr.startswith(f"namo-edu {run.args[0]}: error: ")
    assert run.stdout == ""


def _bad_input_problem(case: Case) -> str | None:
    run = case.run
    lines = run.stderr.strip().splitlines()
    if run.returncode != 2:
        return f"exit {run.returncode}, not 2"
    if len(lines) != 1 or "Traceback" in run.stderr:
        return f"stderr is not one line: {run.stderr!r}"
    missing = [t for t in case.names if t not in lines[0]]
    if missing:
        return f"stderr does not name {missing}: {lines[0]!r}"
    if listing(run.cwd) != case.before:
        return f"files written: {sorted(listing(run.cwd) - case.before)}"
    return None


@pytest.mark.parametrize("key", ["edge: negative plan seed", "edge: negative scenario seed"])
def test_negative_seed_is_bad_input(key: str, checks: dict[str, Case]) -> None:
    assert _bad_input_problem(checks[key]) is None


def test_too_long_output_name_is_bad_input(checks: dict[str, Case]) -> None:
    assert _bad_input_problem(checks["edge: -o name too long"]) is None


def test_trace_that_cannot_be_written_is_named(checks: dict[str, Case]) -> None:
    case = checks["edge: trace cannot be written"]
    assert case.run.returncode == 2, str(case.run)  # the trace really cannot be written …
    assert _bad_input_problem(case) is None  # … stderr names --trace, and no p.json is left


def test_validate_rejects_an_object_listed_twice(checks: dict[str, Case]) -> None:
    run = checks["edge: object listed twice"].run
    assert run.returncode in (1, 2), str(run)
    assert "o13" in run.stdout + run.stderr


def test_validate_rejects_a_mirror_image(checks: dict[str, Case]) -> None:
    """The triangle mirrored about x = 9.5 (same vertex distances, same area) is not a push."""
    run = checks["edge: mirrored object"].run
    assert run.returncode == 1, str(run)
    assert "t1" in run.stdout


def test_mirror_case_is_otherwise_valid(tmp_path: Path) -> None:
    """Control for the mirror-image case: the same plan with the triangle where it started
    (or translated) is valid, so only the reflection is wrong there."""
    path = tmp_path / "triangle.json"
    path.write_text(json.dumps(TRIANGLE_SCENE), encoding="utf-8")
    scene = load_scenario(path)
    start = TRIANGLE_SCENE["obstacles"][0]["vertices"]
    for dx in (0.0, 2.0):
        doc = copy.deepcopy(MIRRORED_PLAN)
        doc["final_obstacles"][0]["vertices"] = [[x + dx, y] for x, y in start]
        report = validate_plan(scene, check_plan_document(doc, scene))
        assert report.ok, report.problems


# ---------------------------------------------------------------------------- budgets


def test_push_budget_ends_the_search(plans: dict[str, Run], base: Path) -> None:
    """--max-pushes 3 on ROOM49 (which needs 50 simulated pushes) → exit 1, a plan file with
    success false, the budget named in stats.reason (and on stderr)."""
    run = plans["pushes3"]
    assert run.returncode == 1, str(run)
    doc = read(base / "pushes3" / "p.json")
    assert set(doc) == PLAN_KEYS - {"corridor"}
    assert doc["success"] is False
    assert doc["pushes"] == [] and doc["robot_path"] == []
    assert "push budget" in doc["stats"]["reason"]
    assert doc["stats"]["pushes_simulated"] == 3
    assert "push budget" in run.stderr
    assert "Traceback" not in run.stderr
    # The same room without the budget is solved, so the budget is what stopped it.
    assert plans["room_a"].returncode == 0, str(plans["room_a"])


def test_time_limit_ends_the_search(scenes: dict[str, Path], base: Path,
                                    plans: dict[str, Run]) -> None:
    """--time-limit 0.5 on ROOM56 → exit 1 within 0.5 s + 1 s of planning, reason names the
    time limit.

    Planning time is the subprocess's wall time minus its start-up, measured once by
    importing what ``namo-edu plan`` imports (``namo_edu.cli`` alone imports lazily, without
    numpy, shapely or pymunk, and would undercount). Both run alone, not in the pool.
    """
    d = folder(base, "timelimit", {"s.json": scenes["room56"]})
    t = time.perf_counter()
    subprocess.run([sys.executable, "-c", "import namo_edu.cli, namo_edu.planners, namo_edu.physics"],
                   check=True, env=ENV, timeout=60)
    startup = time.perf_counter() - t
    run = cli(d, "plan", "s.json", "--seed", "0", "--time-limit", "0.5", "-o", "p.json")
    assert run.returncode == 1, str(run)
    doc = read(d / "p.json")
    assert doc["success"] is False
    assert "time limit" in doc["stats"]["reason"]
    assert doc["stats"]["time_s"] < 0.5 + 0.5  # checked before each push: overshoot ≤ one push
    assert run.wall - startup < 0.5 + 1.0, (run.wall, startup)


# ---------------------------------------------------------------------------- determinism


@pytest.mark.parametrize("pair", [("fig4_a", "fig4_b"), ("room_a", "room_b")])
def test_same_seed_same_plan_and_trace(pair: tuple[str, str], plans: dict[str, Run], base: Path) -> None:
    """Two runs with the same seed write the same plan file — ignoring stats.time_s and
    stats.physics_time_s, which measure wall-clock time — and byte-identical trace files."""
    a, b = pair
    assert plans[a].returncode == plans[b].returncode == 0
    pa, pb = read(base / a / "p.json"), read(base / b / "p.json")
    for doc in (pa, pb):
        for key in WALL_CLOCK:
            doc["stats"].pop(key, None)
    assert pa == pb
    assert (base / a / "t.json").read_bytes() == (base / b / "t.json").read_bytes()


# ---------------------------------------------------------------------------- show


def test_show_draws_a_plan(checks: dict[str, Case]) -> None:
    run = checks["show"].run
    assert run.returncode == 0, str(run)
    png = run.cwd / "plan.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert png.stat().st_size > 10_000
    assert listing(run.cwd) == checks["show"].before | {"plan.png"}
