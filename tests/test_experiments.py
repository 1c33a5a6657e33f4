"""Tests of namo_edu.experiments: Table I trials and rows, the resumable runner (killed with
SIGKILL and run again), the same rows from a process pool and a Dask cluster, the table,
its CSV and its plot beside the paper's numbers, and bad input."""

from __future__ import annotations

import csv
import json
import math
import os
import pickle
import re
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import pytest

from namo_edu import experiments as ex
from namo_edu import trials as trials_module
from namo_edu.experiments import ROW_KEYS, ExperimentError, Summary, Trial
from namo_edu.model import NamoError, Pose
from namo_edu.planners import plan, plan_to_dict
from namo_edu.polygon import polygon_centroid
from namo_edu.push_search import SearchSettings
from namo_edu.readings import DEFAULT
from namo_edu.scenarios import paper_room
from namo_edu.validate import Validation

FAST_KW: dict[str, Any] = {"samples": 2, "max_level": 1, "time_limit": 20.0}
FAST = SearchSettings(**FAST_KW)
# rrt finds a path at once at 18 % (seed 0) and fails at the start pose at 37 %; the
# straight planner takes about 0.2 s per room.
CHEAP = ex.trials(["rrt", "straight"], [18, 37], 1, "grid")
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def without_time(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    return [{k: v for k, v in r.items() if k != "time_s"} for r in rows]


# ---------------------------------------------------------------------------- trials


def test_trials_are_listed_clutter_first_with_one_room_per_clutter_and_trial() -> None:
    ts = ex.trials(["straight", "mincol"], [0.18, 37], 2, ablations=("none", "no-shrink"))
    assert [(t.clutter, t.trial, t.seed, t.label) for t in ts] == [
        (0.18, 0, 0, "straight"), (0.18, 0, 0, "mincol"), (0.18, 0, 0, "mincol (no-shrink)"),
        (0.18, 1, 1, "straight"), (0.18, 1, 1, "mincol"), (0.18, 1, 1, "mincol (no-shrink)"),
        (0.37, 0, 0, "straight"), (0.37, 0, 0, "mincol"), (0.37, 0, 0, "mincol (no-shrink)"),
        (0.37, 1, 1, "straight"), (0.37, 1, 1, "mincol"), (0.37, 1, 1, "mincol (no-shrink)"),
    ]
    assert {t.layout for t in ts} == {DEFAULT.layout} and {t.reading for t in ts} == {DEFAULT}
    assert ts == ex.trials(["straight", "mincol"], [18, 0.37], 2, ablations=("none", "no-shrink"))
    assert pickle.loads(pickle.dumps((ts[2], FAST, ex.run_trial))) == (ts[2], FAST, ex.run_trial)


def test_ablations_change_exactly_their_setting() -> None:
    base = SearchSettings(max_level=3, samples=5)
    assert ex.ablation_settings("none", base) == base
    assert ex.ablation_settings("no-level2", base) == SearchSettings(max_level=1, samples=5)
    assert ex.ablation_settings("no-shrink", base) == SearchSettings(max_level=3, samples=5, shrink=False)
    assert ex.ablation_settings("no-idbfs", base) == SearchSettings(max_level=3, samples=5, idbfs=False)
    assert list(ex.ablation_settings("no-idbfs", base).depths()) == [3]


def test_the_quick_preset_is_two_trials_at_18_and_43_percent_with_small_settings() -> None:
    q = ex.preset("quick")
    assert [(t.planner, t.clutter, t.trial) for t in q.trials()][:3] == [
        ("rrt", 0.18, 0), ("straight", 0.18, 0), ("mincol", 0.18, 0)]
    assert sorted({t.clutter for t in q.trials()}) == [0.18, 0.43]
    assert len(q.trials()) == 12
    assert (q.settings.samples, q.settings.max_level, q.settings.time_limit) == (4, 2, 20.0)


# ---------------------------------------------------------------------------- rows


def test_rows_have_the_documented_keys_and_a_validated_success_is_a_success() -> None:
    rrt_free, straight_18, rrt_blocked, straight_37 = (ex.run_trial(t, FAST) for t in CHEAP)
    for row in (rrt_free, straight_18, rrt_blocked, straight_37):
        assert list(row) == list(ROW_KEYS)
        assert json.loads(json.dumps(row, allow_nan=False)) == row
        assert row["success"] is (row["validated"] is True)
    assert (rrt_free["planner"], rrt_free["clutter"], rrt_free["seed"], rrt_free["scenario"]) == (
        "rrt", 0.18, 0, "paper_room-grid-c18-s0")
    assert (rrt_free["success"], rrt_free["validated"], rrt_free["pushes"], rrt_free["displacement"]) == (
        True, True, 0, 0.0)
    scene = paper_room(0.18, 0, layout="grid")
    assert rrt_free["path_length"] >= math.dist((scene.start.x, scene.start.y), (scene.goal.x, scene.goal.y))
    # A planner that finds nothing: not validated at all (null), and it says why.
    assert (rrt_blocked["success"], rrt_blocked["validated"]) == (False, None)
    assert rrt_blocked["reason"] == "the start pose is in collision"
    # The straight planner's robot path is the corridor's two ends: 17.5 cm apart.
    assert straight_18["success"] and straight_18["path_length"] == pytest.approx(17.5, abs=1e-9)


def test_row_metrics_match_the_plan_file() -> None:
    trial = Trial("straight", 0.18, 2, "grid", 2, "none")
    row = ex.run_trial(trial, FAST)
    scene = paper_room(0.18, 2, layout="grid")
    doc = plan_to_dict(plan(scene, "straight", 2, FAST))
    finals = {o["name"]: polygon_centroid([tuple(v) for v in o["vertices"]]) for o in doc["final_obstacles"]}
    moved = sum(math.dist(o.centroid, finals[o.name]) for o in scene.obstacles)
    path = doc["robot_path"]
    assert row["success"] is doc["success"] is True
    assert row["pushes"] == len(doc["pushes"])
    assert row["displacement"] == pytest.approx(moved, abs=1e-9)
    assert (row["displacement"] > 0) == (row["pushes"] > 0)
    steps = zip(path, path[1:], strict=False)
    assert row["path_length"] == pytest.approx(sum(math.dist(a[:2], b[:2]) for a, b in steps))
    stats = doc["stats"]
    assert (row["pushes_simulated"], row["nodes"]) == (stats["pushes_simulated"], stats["nodes"])


def test_a_success_that_the_validator_rejects_is_a_failure(monkeypatch: pytest.MonkeyPatch) -> None:
    problem = "condition 1: o3 and o4 overlap (0.5000 cm deep)"
    monkeypatch.setattr(trials_module, "validate_plan", lambda scene, doc: Validation(False, (problem,), ()))
    row = ex.run_trial(CHEAP[1], FAST)
    assert (row["success"], row["validated"]) == (False, False)
    assert row["reason"] == f"the validator rejected the plan: {problem}"


def test_path_length_and_displacement_by_hand() -> None:
    assert ex.path_length([Pose(0, 0), Pose(3, 4, 1.0), Pose(3, 0)]) == 9.0
    assert ex.path_length([Pose(1, 1)]) == 0.0
    scene = paper_room(0.18, 0, layout="grid")
    start = scene.initial_state()
    p0, p5 = start.poses[0], start.poses[5]
    moved = start.replace({0: Pose(p0.x + 3, p0.y + 4, 0.7), 5: Pose(p5.x, p5.y, 1.2)})
    assert ex.total_displacement(scene, moved) == pytest.approx(5.0, abs=1e-9)  # turning moves no centroid


# ---------------------------------------------------------------------------- summary


def make_row(planner: str, clutter: float, trial: int, success: bool, time_s: float, pushes: int,
             ablation: str = "none") -> dict[str, Any]:
    return {"planner": planner, "ablation": ablation, "clutter": clutter, "trial": trial, "layout": "grid",
            "seed": trial, "reading": {"layout": "grid"},
            "scenario": f"paper_room-grid-c{round(clutter * 100)}-s{trial}",
            "success": success, "validated": True if success else None,
            "reason": "ok" if success else "no plan", "time_s": time_s, "pushes": pushes,
            "pushes_simulated": 10 * pushes, "nodes": 10 * pushes, "shrink_steps": 0,
            "displacement": 1.5 * pushes, "path_length": 20.0 if success else 0.0}


HAND_ROWS = [
    make_row("mincol", 0.37, 0, True, 4.0, 3, "no-level2"),
    make_row("mincol", 0.37, 0, True, 9.0, 3),
    make_row("rrt", 0.18, 1, False, 3.0, 0),
    make_row("mincol", 0.37, 1, False, 20.0, 0),
    make_row("rrt", 0.18, 0, True, 1.0, 0),
    make_row("mincol", 0.37, 2, True, 6.0, 5),
    make_row("mincol", 0.37, 1, False, 8.0, 0, "no-level2"),
    make_row("rrt", 0.18, 2, True, 2.0, 0),
    make_row("mincol", 0.18, 0, True, 0.5, 0),
]


def test_summary_counts_successes_and_medians_per_planner_and_clutter() -> None:
    assert ex.summarise(HAND_ROWS) == [
        Summary("rrt", "none", "grid", 0.18, 2, 3, 2.0, 0.0),
        Summary("mincol", "none", "grid", 0.18, 1, 1, 0.5, 0.0),
        Summary("mincol", "none", "grid", 0.37, 2, 3, 9.0, 4.0),  # pushes: median of the successes 3, 5
        Summary("mincol", "no-level2", "grid", 0.37, 1, 2, 6.0, 3.0),
    ]
    all_failed = [make_row("straight", 0.56, i, False, 1.0, 0) for i in range(2)]
    assert ex.summarise(all_failed)[0].median_pushes is None


@pytest.mark.parametrize(("k", "n", "want"), [
    (0, 10, (0.0, 0.2775)), (10, 10, (0.7225, 1.0)), (5, 10, (0.2366, 0.7634)),
])
def test_wilson_interval_known_values(k: int, n: int, want: tuple[float, float]) -> None:
    lo, hi = ex.wilson_interval(k, n)
    assert lo == pytest.approx(want[0], abs=1e-4) and hi == pytest.approx(want[1], abs=1e-4)


# ---------------------------------------------------------------------------- the table files


def test_table_md_csv_and_plot_sit_beside_the_papers_numbers(tmp_path: Path) -> None:
    settings = SearchSettings(samples=4, max_level=2, time_limit=20.0)
    paths = ex.write_report(HAND_ROWS, tmp_path / "out", settings)
    md = paths["md"].read_text(encoding="utf-8")
    assert "| RRT-Connect | paper | 10/10 | 0/10 | 0/10 | 0/10 | 0/10 |" in md
    assert "| straight-line | paper | 10/10 | 4/10 | 0/10 | 0/10 | 0/10 |" in md
    assert "| minimal collision | paper | 10/10 | 10/10 | 7/10 | 5/10 | 0/10 |" in md
    assert "| rrt | ours | 2/3 | — | — | — | — |" in md
    assert "| mincol | ours | 1/1 | 2/3 | — | — | — |" in md
    assert "| mincol (no-level2) | ours | — | 1/2 | — | — | — |" in md
    assert "Layout: `grid`" in md and "L_max = 2, 4 footprint samples per IDBFS depth" in md
    assert "time limit 20 s" in md
    assert "Trials per clutter level: 1–3 (not the same everywhere) (paper: 10)" in md
    assert "| mincol | 37 % | 2/3 | 0.67 | [0.21, 0.94] | 9.00 | 4 |" in md

    with open(paths["csv"], newline="", encoding="utf-8") as f:
        reader = csv.DictReader(f)
        assert tuple(reader.fieldnames or ()) == ex.CSV_HEADER
        got = list(reader)
    cells = [(r["label"], r["clutter_pct"], r["successes"], r["trials"], r["paper_successes"]) for r in got]
    assert cells == [
        ("rrt", "18", "2", "3", "10"), ("mincol", "18", "1", "1", "10"), ("mincol", "37", "2", "3", "10"),
        ("mincol (no-level2)", "37", "1", "2", ""),
    ]
    assert (got[2]["ci_low"], got[2]["ci_high"], got[2]["median_pushes"]) == ("0.2077", "0.9385", "4")

    png = tmp_path / "out" / "success.png"
    assert png.read_bytes()[:8] == PNG_SIGNATURE
    assert not [p.name for p in png.parent.iterdir() if p.name.startswith(".")]  # no temporary left


def test_the_plot_overlays_the_papers_points_with_intervals_on_ours(tmp_path: Path) -> None:
    fig = ex.plot_success(HAND_ROWS, tmp_path)
    ax = fig.axes[0]
    paper = {line.get_label(): (list(line.get_xdata()), list(line.get_ydata()))
             for line in ax.get_lines() if str(line.get_label()).startswith("paper")}
    x = [18.0, 37.0, 43.0, 49.0, 56.0]
    assert paper == {"paper: RRT-Connect": (x, [1.0, 0.0, 0.0, 0.0, 0.0]),
                     "paper: straight-line": (x, [1.0, 0.4, 0.0, 0.0, 0.0]),
                     "paper: minimal collision": (x, [1.0, 1.0, 0.7, 0.5, 0.0])}
    paper_markers = {line.get_marker() for line in ax.get_lines()
                     if str(line.get_label()).startswith("paper")}
    ours = list(ax.containers)
    assert [c.get_label() for c in ours] == ["rrt (ours, n = 3)", "mincol (ours, n = 1–3)",
                                             "mincol (no-level2) (ours, n = 2)"]
    our_markers = {c.lines[0].get_marker() for c in ours}
    assert paper_markers == {"D"} and not our_markers & paper_markers and len(our_markers) == 3
    rrt_line, _caps, (bars,) = ours[0].lines
    assert list(rrt_line.get_ydata()) == [pytest.approx(2 / 3)]
    (segment,) = bars.get_segments()
    lo, hi = ex.wilson_interval(2, 3)
    assert [segment[0][1], segment[1][1]] == [pytest.approx(lo), pytest.approx(hi)]
    assert {c.lines[0].get_color() for c in ours[:2]} == {"#0072B2", "#009E73"}  # Okabe–Ito


# ---------------------------------------------------------------------------- the runner


RESUME_TRIALS = ex.trials(["straight"], [18, 37], 5, "grid")
RESUME_CODE = (
    "import sys\n"
    "from namo_edu.experiments import run_table, trials\n"
    "from namo_edu.push_search import SearchSettings\n"
    f"run_table(trials(['straight'], [18, 37], 5, 'grid'), SearchSettings(**{FAST_KW!r}), sys.argv[1], "
    "jobs=1, progress=False)\n"
)


def test_a_run_killed_with_sigkill_resumes_without_redoing_rows(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "table"
    results = out / ex.RESULTS_FILE
    proc = subprocess.Popen([sys.executable, "-c", RESUME_CODE, str(out)], cwd=tmp_path)
    deadline = time.monotonic() + 60
    while proc.poll() is None and time.monotonic() < deadline:
        if results.exists() and results.read_bytes().count(b"\n") >= 2:
            break
        time.sleep(0.01)
    os.kill(proc.pid, signal.SIGKILL)
    assert proc.wait() == -signal.SIGKILL, "the run finished before it could be killed"

    data = results.read_bytes()
    complete = data.split(b"\n")[:-1]
    assert all(json.loads(line) for line in complete)  # every complete line is a row
    before = ex.load_rows(out)
    assert 2 <= len(before) == len(complete) < len(RESUME_TRIALS)
    with open(results, "ab") as f:  # what a kill in the middle of a write leaves
        f.write(b'{"planner": "straight", "ablation": "no')
    assert ex.load_rows(out) == before

    run = ex.run_table(RESUME_TRIALS, FAST, out, jobs=1, progress=True)
    assert run.ran == len(RESUME_TRIALS) - len(before) and run.skipped == len(before)
    after = ex.load_rows(out)
    assert after == run.rows
    assert [ex.row_key(r) for r in after] == [t.key for t in RESUME_TRIALS]  # each once, in trial order
    assert all(r in after for r in before)  # rows written before the kill are unchanged
    assert results.read_bytes().endswith(b"}\n")  # the torn line is gone
    bar = capsys.readouterr().err
    assert "Table I" in bar and re.search(r"straight \d+/10", bar)

    again = ex.run_table(RESUME_TRIALS, FAST, out, jobs=1, progress=False)
    assert (again.ran, again.skipped, again.rows) == (0, len(RESUME_TRIALS), after)


def test_results_files_that_are_not_ours_are_refused(tmp_path: Path) -> None:
    out = tmp_path / "t"
    ex.run_table(CHEAP[:1], FAST, out, progress=False)
    with pytest.raises(ExperimentError) as err:
        ex.run_table(CHEAP[:1], SearchSettings(samples=3), out, progress=False)
    assert err.value.field == "settings"
    good = (out / ex.RESULTS_FILE).read_text(encoding="utf-8")
    (out / ex.RESULTS_FILE).write_text("not json\n" + good, encoding="utf-8")
    with pytest.raises(ExperimentError) as err:
        ex.run_table(CHEAP[:1], FAST, out, progress=False)
    assert err.value.field == "line 1"
    (out / ex.RESULTS_FILE).write_text('{"planner": "rrt"}\n', encoding="utf-8")
    with pytest.raises(ExperimentError) as err:
        ex.load_rows(out)
    assert err.value.field == "line 1" and "missing" in err.value.problem


@pytest.fixture(scope="module")
def in_process_rows(tmp_path_factory: pytest.TempPathFactory) -> list[dict[str, Any]]:
    run = ex.run_table(CHEAP, FAST, tmp_path_factory.mktemp("jobs1"), jobs=1, progress=False)
    assert run.ran == len(CHEAP)
    return run.rows


def test_a_process_pool_gives_the_same_rows(in_process_rows: list[dict[str, Any]], tmp_path: Path) -> None:
    run = ex.run_table(CHEAP, FAST, tmp_path, jobs=2, progress=False)
    assert run.ran == len(CHEAP)
    assert without_time(run.rows) == without_time(in_process_rows)
    assert ex.load_rows(tmp_path) == run.rows  # the file is in trial order, whatever finished first


def test_a_dask_cluster_gives_the_same_rows(in_process_rows: list[dict[str, Any]], tmp_path: Path) -> None:
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, processes=True, threads_per_worker=1,
                                  dashboard_address=":0") as cluster, distributed.Client(cluster) as client:
        run = ex.run_table(CHEAP, FAST, tmp_path, executor=client.get_executor(), progress=False)
    assert run.ran == len(CHEAP)
    assert without_time(run.rows) == without_time(in_process_rows)
    assert ex.load_rows(tmp_path) == run.rows


# ---------------------------------------------------------------------------- bad input


@pytest.mark.parametrize(("call", "field"), [
    (lambda: ex.trials(["dijkstra"], [18], 1), "planners"),
    (lambda: ex.trials("rrt", [18], 1), "planners"),
    (lambda: ex.trials(["rrt", "rrt"], [18], 1), "planners"),
    (lambda: ex.trials(["rrt"], [70], 1), "clutter"),
    (lambda: ex.trials(["rrt"], [0.61], 1), "clutter"),
    (lambda: ex.trials(["rrt"], [0], 1), "clutter"),
    (lambda: ex.trials(["rrt"], [-37], 1), "clutter"),
    (lambda: ex.trials(["rrt"], [float("nan")], 1), "clutter"),
    (lambda: ex.trials(["rrt"], ["37"], 1), "clutter"),
    (lambda: ex.trials(["rrt"], [18], 0), "n_trials"),
    (lambda: ex.trials(["rrt"], [18], -3), "n_trials"),
    (lambda: ex.trials(["rrt"], [18], 2.5), "n_trials"),
    (lambda: ex.trials(["mincol"], [18], 1, ablations=("no-physics",)), "ablations"),
    (lambda: ex.trials(["rrt"], [18], 1, ablations=("no-shrink",)), "ablations"),
    (lambda: ex.trials(["rrt"], [18], 1, layout="hexagonal"), "layout"),
    (lambda: Trial("rrt", 0.18, 0, "grid", 0, "no-shrink"), "ablation"),
    (lambda: Trial("rrt", 0.18, -1, "grid", 0, "none"), "trial"),
    (lambda: ex.run_table([], FAST, "unused", progress=False), "trials"),
    (lambda: ex.run_table(CHEAP, FAST, "unused", jobs=0, progress=False), "jobs"),
    (lambda: ex.wilson_interval(1, 0), "n"),
    (lambda: ex.wilson_interval(11, 10), "k"),
    (lambda: ex.preset("huge"), "preset"),
])
def test_bad_input_names_the_field(call: Any, field: str) -> None:
    with pytest.raises(ExperimentError) as err:
        call()
    assert err.value.field == field
    assert isinstance(err.value, NamoError) and isinstance(err.value, ValueError)


def test_an_output_folder_that_cannot_be_made_is_refused(tmp_path: Path) -> None:
    a_file = tmp_path / "a_file"
    a_file.write_text("x", encoding="utf-8")
    for out in (a_file, a_file / "below"):
        with pytest.raises(ExperimentError) as err:
            ex.run_table(CHEAP, FAST, out, progress=False)
        assert err.value.field == "out_dir"
        with pytest.raises(ExperimentError) as err:
            ex.write_report(HAND_ROWS, out)
        assert err.value.field == "out_dir"
