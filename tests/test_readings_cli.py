"""The readings on the command line and their report (design §1.1, §4.3).

The distance to the paper, its ordering test and the choice of the closest reading are
checked exactly on hand-made rows; the command-line switches on the parser's helpers; and
``namo-edu plan``, ``validate`` and ``readings`` end to end on small scenes with tiny budgets,
each in a subprocess in a folder of its own.
"""

from __future__ import annotations

import dataclasses
import json
import os
import subprocess
import sys
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from functools import partial
from pathlib import Path
from typing import Any

import pytest

from namo_edu import reports
from namo_edu.cli import UsageError, build_parser, main, reading_from_args
from namo_edu.experiments import PAPER_TABLE_I, ROW_KEYS, ExperimentError
from namo_edu.push_search import SearchSettings
from namo_edu.readings import DEFAULT, Reading, one_at_a_time
from namo_edu.scenarios import PAPER_CLUTTER

ENV = {**os.environ, "MPLBACKEND": "Agg"}
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


# ---------------------------------------------------------------------------- hand-made rows


def rows_of(table: dict[str, tuple[int, ...]], n: int = 10, *, rejected: int = 0,
            levels: tuple[float, ...] = PAPER_CLUTTER, ablation: str = "none") -> list[dict[str, Any]]:
    """Rows with ``table[planner][i]`` successes of ``n`` at ``levels[i]``; after the successes,
    ``rejected`` failures each that the validator rejected."""
    out = []
    for planner, wins in table.items():
        for clutter, k in zip(levels, wins, strict=True):
            for i in range(n):
                validated = True if i < k else (False if i < k + rejected else None)
                out.append({**dict.fromkeys(ROW_KEYS), "planner": planner, "ablation": ablation,
                            "layout": "grid", "clutter": clutter, "trial": i, "seed": i, "reading": {},
                            "success": i < k, "validated": validated, "time_s": 0.25, "pushes": 1})
    return out


PAPER = dict(PAPER_TABLE_I)


def test_the_papers_own_table_is_at_distance_0_and_has_its_ordering() -> None:
    rows = rows_of(PAPER)
    assert reports.distance_to_paper(rows) == 0.0
    assert reports.paper_ordering(rows) is True


def test_the_distance_sums_the_cells_differences() -> None:
    table = {**PAPER, "straight": (10, 2, 1, 0, 0), "rrt": (9, 0, 0, 0, 3)}
    assert reports.distance_to_paper(rows_of(table)) == 2 + 1 + 1 + 3  # straight 37, 43 %; rrt 18, 56 %


def test_ours_are_scaled_to_10_trials() -> None:
    # 50 trials: mincol 23/50 at 43 % is 4.6/10 (paper 7), straight 10/50 at 43 % is 2/10 (paper 0).
    table = {"rrt": (50, 0, 0, 0, 0), "straight": (50, 20, 10, 0, 0), "mincol": (50, 50, 23, 25, 0)}
    rows = rows_of(table, 50)
    assert reports.distance_to_paper(rows) == pytest.approx(2.0 + 2.4, abs=1e-12)
    assert reports.paper_ordering(rows) is False  # mincol 4.6 < 5 at 43 %
    ok = rows_of({**table, "mincol": (50, 50, 25, 25, 0)}, 50)  # exactly 5/10 and 2/10: the bounds hold
    assert reports.paper_ordering(ok) is True
    over = rows_of({**table, "straight": (50, 20, 11, 0, 0), "mincol": (50, 50, 25, 25, 0)}, 50)
    assert reports.paper_ordering(over) is False  # straight 2.2 > 2 at 43 %


@pytest.mark.parametrize(("table", "ordering"), [
    ({**PAPER, "straight": (10, 4, 3, 0, 0)}, False),  # straight 3/10 at 43 %
    ({**PAPER, "mincol": (10, 10, 7, 4, 0)}, False),  # mincol 4/10 at 49 %
    ({**PAPER, "mincol": (10, 10, 5, 5, 0), "straight": (10, 4, 2, 0, 0)}, True),
    ({**PAPER, "mincol": (0, 0, 10, 10, 0), "rrt": (0, 0, 0, 0, 0)}, True),  # far, yet ordered
])
def test_the_ordering_test_on_its_three_cells(table: dict[str, tuple[int, ...]], ordering: bool) -> None:
    assert reports.paper_ordering(rows_of(table)) is ordering


def test_ablations_and_levels_the_paper_did_not_run_are_left_out() -> None:
    rows = (rows_of(PAPER) + rows_of({"mincol": (0,) * 5}, ablation="no-shrink")
            + rows_of({"straight": (3,)}, levels=(0.30,)))
    assert reports.distance_to_paper(rows) == 0.0


def test_a_partial_table_sums_its_cells_and_cannot_test_the_ordering() -> None:
    rows = rows_of({"straight": (10, 1)}, levels=(0.18, 0.37))
    assert reports.distance_to_paper(rows) == 3.0
    with pytest.raises(ExperimentError, match="straight at 43 %"):
        reports.paper_ordering(rows)
    with pytest.raises(ExperimentError, match="none of the paper's cells"):
        reports.distance_to_paper(rows_of({"straight": (3,)}, levels=(0.30,)))


def test_the_closest_reading_breaks_ties_by_fewer_changes_then_name() -> None:
    a, b = Reading("b-stop", contact="stop"), Reading("a-body", corridor="body")
    two = Reading("two", contact="stop", corridor="body")
    default = Reading("default")
    off1 = rows_of({**PAPER, "straight": (10, 3, 0, 0, 0)})  # distance 1
    off2 = rows_of({**PAPER, "straight": (10, 2, 0, 0, 0)})  # distance 2
    results = {"default": off2, "b-stop": off1, "a-body": off1, "two": rows_of(PAPER)}
    readings = [default, a, b, two]
    assert reports.closest_reading(results, readings) == "two"
    assert reports.closest_reading(results, readings, allowed={"default", "b-stop", "a-body"}) == "a-body"
    assert reports.closest_reading(results, readings, allowed={"default", "b-stop"}) == "b-stop"
    results["default"] = off1  # a tie of three: the one that changes nothing
    assert reports.closest_reading(results, readings, allowed={"default", "b-stop", "a-body"}) == "default"
    with pytest.raises(ExperimentError):
        reports.closest_reading(results, readings, allowed=set())


def test_the_findings_are_what_the_rows_say() -> None:
    readings = [Reading("default"), Reading("b-stop", contact="stop")]
    results = {"default": rows_of({**PAPER, "straight": (10, 10, 10, 10, 10)}, rejected=0),
               "b-stop": rows_of({**PAPER, "straight": (10, 4, 1, 0, 0), "mincol": (10, 10, 7, 4, 0)},
                                 rejected=2)}
    assert reports.findings(results, readings) == [
        "No reading gives the paper's ordering (straight-line ≤ 2/10 at 43 % while minimal collision "
        "≥ 5/10 at 43 % and at 49 % (ours scaled to 10 trials)).",
        "Closest to the paper's Table I: b-stop, at a distance of 2 (the paper's own table is at 0).",
        "The straight-line planner at 43 %: from 1/10 (b-stop) to 10/10 (default); the paper's 0/10.",
        "The minimal collision planner at 43 %: 7/10 under every reading; the paper's 7/10.",
        "Plans the validator rejected against the continuous motion: 22 under b-stop.",  # 2 a cell
    ]
    table = reports.summary_table(results, readings)
    assert "| b-stop | contact=stop | 2 | no | 10·0·0·0·0 | 10·4·1·0·0 | 10·10·7·4·0 | 37.5 |" in table


def test_the_report_states_the_distance_and_the_ordering_before_any_table(tmp_path: Path) -> None:
    readings = [Reading("default"), Reading("footprint=waypoints", footprint="waypoints")]
    results = {"default": rows_of(PAPER),
               "footprint=waypoints": rows_of({**PAPER, "mincol": (10, 9, 7, 5, 0)}, rejected=1)}
    md = reports.write_readings_report(results, readings, tmp_path / "out")
    assert md == tmp_path / "out" / "readings.md"
    text = md.read_text(encoding="utf-8")
    first_table = text.index("\n|")
    assert 0 <= text.index(reports.DISTANCE_RULE) < first_table
    assert 0 <= text.index(reports.ORDERING_RULE) < first_table
    assert reports.DISTANCE_RULE.startswith("distance = the sum over the 15 cells (3 planners × 5 clutter")
    assert "| default | — | 0 | yes | 10·0·0·0·0 | 10·4·0·0·0 | 10·10·7·5·0 | 37.5 |" in text
    assert ("| footprint=waypoints | footprint=waypoints | 1 | yes | 10·0·0·0·0 | 10·4·0·0·0 "
            "| 10·9·7·5·0 | 37.5 |") in text
    assert "Closest to the paper: **default**" in text
    assert "| mincol | ours | 10/10 [0.72, 1.00] | 9/10 [0.60, 0.98] |" in text
    # Each reading's rejections; for the waypoints footprint, said in words.
    assert text.count("Plans the validator rejected (counted as failures): rrt 4, straight 4, mincol 4.") == 1
    assert "Each of the 4 rejected mincol plans is a finding" in text
    assert (tmp_path / "out" / "readings.png").read_bytes()[:8] == PNG_SIGNATURE


def test_the_plot_has_a_panel_per_planner_and_tells_readings_apart_without_colour(tmp_path: Path) -> None:
    readings = one_at_a_time()
    results = {r.name: rows_of(PAPER) for r in readings}
    fig = reports.plot_readings(results, readings, tmp_path)
    axes = fig.axes
    assert [ax.get_title() for ax in axes] == ["RRT-Connect", "straight-line", "minimal collision"]
    for ax in axes:
        ours = [ln for ln in ax.get_lines() if str(ln.get_gid()).startswith("reading:")]
        assert [ln.get_gid() for ln in ours] == [f"reading:{r.name}" for r in readings]
        assert len({(ln.get_marker(), str(ln.get_linestyle())) for ln in ours}) == len(readings)
        (paper,) = [ln for ln in ax.get_lines() if ln.get_gid() == "paper"]
        assert paper.get_color() == "black"


# ---------------------------------------------------------------------------- the switches' options


def parse(*argv: str) -> Any:
    return build_parser().parse_args(list(argv))


def test_no_switch_is_the_default_reading() -> None:
    assert reading_from_args(parse("plan", "s.json", "-o", "p.json")) == DEFAULT
    assert reading_from_args(parse("table")) == DEFAULT
    assert reading_from_args(parse("readings", "-o", "d")) == DEFAULT


def test_plan_switches_become_the_reading_and_the_search_settings() -> None:
    args = parse("plan", "s.json", "-o", "p.json", "--endpoints", "sampled", "--contact", "stop",
                 "--corridor", "body", "--start-goal", "room", "--push-cap", "none",
                 "--footprint", "waypoints")
    r = reading_from_args(args)  # the default reading, with the switches given
    assert r == dataclasses.replace(DEFAULT, endpoints="sampled", contact="stop", corridor="body",
                                    start_goal="room", push_cap=None, footprint="waypoints")
    s = r.search(SearchSettings(samples=3))
    assert (s.endpoints, s.corridor, s.start_goal, s.footprint, s.push_distance, s.samples) == (
        "sampled", "body", "room", "waypoints", None, 3)
    assert (r.physics().contact, r.physics().max_distance) == ("stop", None)


@pytest.mark.parametrize("argv", [["--push-cap", "4"], ["--push-distance", "4"]])
def test_push_cap_and_push_distance_mean_the_same(argv: list[str]) -> None:
    r = reading_from_args(parse("plan", "s.json", "-o", "p.json", *argv), cap_alias="--push-distance")
    assert r.push_cap == 4.0 and r.search().push_distance == 4.0


def test_table_and_readings_take_every_switch() -> None:
    switches = ["--endpoints", "sampled", "--contact", "stop", "--layout", "jittered", "--jitter", "0.8",
                "--corridor", "body", "--start-goal", "room", "--push-cap", "6", "--footprint", "waypoints"]
    want = dataclasses.replace(DEFAULT, endpoints="sampled", contact="stop", layout="jittered", jitter=0.8,
                               corridor="body", start_goal="room", push_cap=6.0, footprint="waypoints")
    assert reading_from_args(parse("table", *switches)) == want
    assert reading_from_args(parse("readings", "-o", "d", *switches)) == want
    assert reading_from_args(parse("table", "--layout", "scatter")).layout == "scatter"


@pytest.mark.parametrize(("argv", "cap_alias", "option"), [
    (["plan", "s.json", "-o", "p.json", "--push-cap", "3", "--push-distance", "3"], "--push-distance",
     "--push-cap"),
    (["plan", "s.json", "-o", "p.json", "--push-cap", "-2"], "--push-distance", "--push-cap"),
    (["plan", "s.json", "-o", "p.json", "--push-distance", "0"], "--push-distance", "--push-distance"),
    (["table", "--jitter", "0.5"], None, "--jitter"),
    (["table", "--layout", "scatter", "--jitter", "0.5"], None, "--jitter"),
    (["readings", "-o", "d", "--layout", "jittered", "--jitter", "1.5"], None, "--jitter"),
    (["readings", "-o", "d", "--layout", "jittered", "--jitter", "much"], None, "--jitter"),
])
def test_bad_switch_values_name_the_option(argv: list[str], cap_alias: str | None, option: str) -> None:
    with pytest.raises(UsageError) as info:
        reading_from_args(parse(*argv), cap_alias=cap_alias)
    assert info.value.field == option


@pytest.mark.parametrize(("argv", "option"), [
    (["plan", "{scene}", "--corridor", "wide"], "--corridor"),
    (["plan", "{scene}", "--endpoints", "random"], "--endpoints"),
    (["plan", "{scene}", "--footprint", "dots"], "--footprint"),
    (["plan", "{scene}", "--start-goal", "wall"], "--start-goal"),
    (["plan", "{scene}", "--contact", "glue"], "--contact"),
    (["plan", "{scene}", "--push-cap", "far"], "--push-cap"),
    (["plan", "{scene}", "--push-cap", "3", "--push-distance", "3"], "--push-cap"),
    (["table", "--layout", "hex"], "--layout"),
    (["table", "--clutter", "lots"], "--clutter"),
    (["table", "--jitter", "0.3"], "--jitter"),
    (["readings", "--readings", "contact=glue"], "--readings"),
    (["readings", "--readings", "default,default"], "--readings"),
    (["readings", "--push-cap", "none", "--readings", "push_cap=none"], "--readings"),  # base: no cap
    (["readings", "--rrt-time-limit", "0"], "--rrt-time-limit"),
    (["readings", "--trials", "0"], "--trials"),
    (["readings", "--planners", "teleport"], "--planners"),
    (["readings", "--jobs", "0"], "--jobs"),
])
def test_bad_flags_are_one_line_and_exit_2(argv: list[str], option: str, tmp_path: Path,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    scene = tmp_path / "scene.json"
    assert main(["scenario", "--scene", "fig4", "-o", str(scene)]) == 0
    capsys.readouterr()
    out = tmp_path / ("out" if argv[0] != "plan" else "out.json")
    args = [a.replace("{scene}", str(scene)) for a in argv] + ["-o", str(out)]
    try:
        code = main(args)
    except SystemExit as exc:  # argparse's own errors (choices) exit from the parser
        code = exc.code  # type: ignore[assignment]
    assert code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and option in err and "Traceback" not in err, err
    assert not out.exists()


# ---------------------------------------------------------------------------- end to end

#: A 19 × 8 cm room with one small square out of the way, and a start and goal outside the
#: start and goal zones (x in the first and last 2 cm): only sampled endpoints lie in them.
EASY = {"format": "namo-edu/scenario@1", "units": "cm", "name": "easy", "room": [0, 0, 19, 8],
        "obstacles": [{"name": "o1", "vertices": [[9, 6], [10, 6], [10, 7], [9, 7]]}],
        "robot": {"length": 4.5, "width": 2.25}, "path": {"length": 17.5, "width": 1.5},
        "pusher": {"depth": 1.0, "width": 4.0}, "start": [5, 3, 1.5708], "goal": [14, 3, 1.5708]}
TINY = ["--samples", "2", "--max-level", "1", "--time-limit", "20"]


def cli(cwd: Path, *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "namo_edu", *args], cwd=cwd, env=ENV,
                          capture_output=True, text=True, timeout=300)


Runs = dict[str, subprocess.CompletedProcess[str]]


def run_all(jobs: dict[str, Callable[[], subprocess.CompletedProcess[str]]]) -> Runs:
    with ThreadPoolExecutor(max_workers=2) as pool:
        futures = {key: pool.submit(job) for key, job in jobs.items()}
        return {key: f.result() for key, f in futures.items()}


@pytest.fixture(scope="module")
def plans(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Runs]:
    d = tmp_path_factory.mktemp("readings_cli")
    assert cli(d, "scenario", "--scene", "fig4", "-o", "fig4.json").returncode == 0
    (d / "easy.json").write_text(json.dumps(EASY), encoding="utf-8")
    runs = run_all({
        "body": partial(cli, d, "plan", "fig4.json", "--corridor", "body", "-o", "body.json",
                        "--trace", "body.trace.json"),
        "rrt": partial(cli, d, "plan", "easy.json", "--planner", "rrt", "--endpoints", "sampled",
                       "--seed", "3", *TINY, "-o", "rrt.json"),
        "mincol": partial(cli, d, "plan", "easy.json", "--planner", "mincol", "--endpoints", "sampled",
                          "--seed", "3", *TINY, "-o", "mincol.json"),
    })
    return d, runs


def test_plan_corridor_body_is_as_wide_as_the_robot_and_validates(
    plans: tuple[Path, Runs],
) -> None:
    d, runs = plans
    assert runs["body"].returncode == 0, runs["body"].stderr
    doc = json.loads((d / "body.json").read_text(encoding="utf-8"))
    assert doc["corridor"]["width"] == 2.25
    assert doc["reading"]["corridor"] == "body"
    trace = json.loads((d / "body.trace.json").read_text(encoding="utf-8"))
    assert trace["reading"] == doc["reading"]  # the trace records the reading too
    check = cli(d, "validate", "fig4.json", "body.json")
    assert check.returncode == 0, check.stdout + check.stderr


@pytest.mark.parametrize("planner", ["rrt", "mincol"])
def test_plan_sampled_endpoints_start_and_end_in_the_zones_and_validate(
    plans: tuple[Path, Runs], planner: str,
) -> None:
    d, runs = plans
    assert runs[planner].returncode == 0, runs[planner].stderr
    doc = json.loads((d / f"{planner}.json").read_text(encoding="utf-8"))
    assert doc["reading"]["endpoints"] == "sampled"
    (x0, *_), (x1, *_) = doc["robot_path"][0], doc["robot_path"][-1]
    assert 0.0 <= x0 <= 2.0 and 17.0 <= x1 <= 19.0, (x0, x1)  # the scenario's own are at 5 and 14
    check = cli(d, "validate", "easy.json", f"{planner}.json")
    assert check.returncode == 0, check.stdout + check.stderr


def test_readings_writes_its_report_and_resumes(tmp_path: Path) -> None:
    args = ("readings", "-o", "out", "--trials", "1", "--clutter", "18", "--planners", "straight",
            "--readings", "original,contact=stop", "--no-progress", *TINY)
    first = cli(tmp_path, *args)
    assert first.returncode == 0, first.stderr
    assert "(2 run now, 0 already done)" in first.stdout, first.stdout
    out = tmp_path / "out"
    text = (out / "readings.md").read_text(encoding="utf-8")
    assert text.index(reports.DISTANCE_RULE) < text.index("\n|")
    assert "| original | — |" in text and "| contact=stop | contact=stop |" in text
    assert "## Reading `contact=stop`" in text
    assert (out / "readings.png").read_bytes()[:8] == PNG_SIGNATURE
    lines = (out / "results.jsonl").read_text(encoding="utf-8").splitlines()
    assert sorted(json.loads(line)["reading"]["contact"] for line in lines) == ["chain", "stop"]
    again = cli(tmp_path, *args)
    assert again.returncode == 0, again.stderr
    assert "(0 run now, 2 already done)" in again.stdout, again.stdout
    assert (out / "results.jsonl").read_text(encoding="utf-8").splitlines() == lines
