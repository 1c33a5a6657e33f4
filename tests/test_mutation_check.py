"""The mutation check's own plumbing (``benchmarks/mutation_check.py``), without running mutants."""

from __future__ import annotations

from pathlib import Path
from types import ModuleType

import pytest
from file_modules import load

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def mc() -> ModuleType:
    return load("mutation_check", ROOT / "benchmarks" / "mutation_check.py")


def test_every_mutation_pattern_matches_the_code_once(mc: ModuleType) -> None:
    mc.check_patterns()  # raises PatternError naming the mutation whose line moved


def test_the_failure_report_starts_at_pytests_failures_section(mc: ModuleType) -> None:
    out = "\n".join(["tests/a.py ..F", "", "=" * 20 + " FAILURES " + "=" * 20, "____ test_x ____",
                     "E   assert 1 == 2", "FAILED tests/a.py::test_x - assert 1 == 2", "1 failed in 0.1s"])
    report = mc.failure_report(out, "")
    assert report.splitlines()[0].strip("= ") == "FAILURES"
    assert report.splitlines()[2:] == ["E   assert 1 == 2", "FAILED tests/a.py::test_x - assert 1 == 2",
                                       "1 failed in 0.1s"]


def test_a_long_failure_report_keeps_its_start_and_end(mc: ModuleType) -> None:
    lines = ["=== FAILURES ==="] + [f"line {i}" for i in range(500)]
    report = mc.failure_report("\n".join(lines), "an error on stderr").splitlines()
    assert len(report) == mc.REPORT_LINES + 1
    assert report[0] == "=== FAILURES ===" and report[-1] == "an error on stderr"
    assert report[mc.REPORT_LINES // 2] == f"... ({len(lines) + 1 - mc.REPORT_LINES} lines left out) ..."


def test_a_name_no_mutation_has_is_one_line_and_exit_2(
    mc: ModuleType, capsys: pytest.CaptureFixture[str],
) -> None:
    assert mc.main(["-k", "no such rule"]) == 2
    assert capsys.readouterr().out == "no mutation's name contains 'no such rule'; --list shows them\n"


@pytest.mark.parametrize("ci", ["", "true"])
def test_the_mutants_tests_run_the_same_in_ci_or_not(
    mc: ModuleType, monkeypatch: pytest.MonkeyPatch, ci: str,
) -> None:
    """With ``CI`` set, Hypothesis derandomizes every test and a ``--hypothesis-seed`` turns into
    a warning, an error here: the unmutated copy failed CI so. Its property tests must pass."""
    monkeypatch.setenv("CI", ci) if ci else monkeypatch.delenv("CI", raising=False)
    out = mc.run_tests(None, ("tests/test_se2.py",))
    assert not out.killed, out.report
    assert out.detail.startswith("7 passed")
