"""Do the tests catch a wrong algorithm? Break one rule at a time and see (issue #12).

Each mutation below changes one line of the algorithms — a rule of the paper that a
learner could get wrong — by an exact source replacement that must match exactly once (the
check fails loudly when a pattern no longer matches: update it with the code). For each,
``namo_edu/`` is copied into a fresh temporary folder, the mutation applied to the copy, and
a fast subset of the tests run against it (``PYTHONPATH`` and the working folder point to
the copy; ``-x -q -p no:cacheprovider``, and Hypothesis's profile ``mutation`` of
``tests/conftest.py``, derandomized, so that a rerun gives the same table, in CI or not).
A mutation is **killed** when a test fails, and **survives** when they all pass; a
survivor is a rule that no test checks.

Run from the repository root::

    python benchmarks/mutation_check.py            # the table; exit 1 if a mutation survives
    python benchmarks/mutation_check.py --list     # the mutations, without running anything
    python benchmarks/mutation_check.py -k shrink  # only the mutations whose name has "shrink"

It first runs the same tests on an unmutated copy (they must pass: otherwise every
mutation would look killed); ``--no-baseline`` skips that. As a test module it is optional
and slow (about a minute or two): ``python -m pytest benchmarks/mutation_check.py``.
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent

#: The tests run against each mutant: the algorithm rules first (they fail fastest), then
#: the fast planner tests. No notebooks, docs or browser.
TESTS = ("tests/test_algorithm_rules.py", "tests/test_push_search.py", "tests/test_rrt.py",
         "tests/test_paper_rules.py", "tests/test_search_properties.py", "tests/test_exercises.py")
#: Slow and not about the rules (a validation sweep over 42 rooms): left out of the runs.
DESELECT = ("tests/test_push_search.py::test_no_plan_claims_a_success_the_validator_rejects",)


@dataclass(frozen=True)
class Mutation:
    """One broken rule: in ``path``, ``old`` (found exactly once) becomes ``new``."""

    name: str
    path: str
    old: str
    new: str


MUTATIONS = (
    Mutation("duplicate prune off", "namo_edu/push_search.py",
             "            expanded.add(key)\n", "            pass  # mutant: expanded.add(key)\n"),
    Mutation("retry to the back of the queue", "namo_edu/push_search.py",
             "self._queue(queue, self._task(node, step[1], chain), retries)",
             "self._queue(queue, self._task(node, step[1], chain))"),
    Mutation("sub-goal test < becomes <=", "namo_edu/push_search.py",
             "    return len(after) < len(before)\n", "    return len(after) <= len(before)\n"),
    Mutation("blocker region = the footprint, not the sweep", "namo_edu/push_search.py",
             "TaskView(step1[1], self._sweep(task, k, angle), task.start,",
             "TaskView(step1[1], task.region, task.start,"),
    Mutation("k pushes per object ignored", "namo_edu/push_search.py",
             "if sg.used.get(task.obj, 0) + task.pushes_of_obj() >= sg.k_max:", "if False:"),
    Mutation("RRT-Connect never swaps its trees", "namo_edu/rrt.py",
             "\n        ta, tb = tb, ta\n", "\n        ta, tb = ta, tb\n"),
    Mutation("shrink factor 0.9 becomes 0.8", "namo_edu/rrt.py",
             "factor: float = 0.9)", "factor: float = 0.8)"),
    Mutation("IDBFS depth order reversed", "namo_edu/push_search.py",
             "return range(self.max_level + 1) if self.idbfs",
             "return range(self.max_level, -1, -1) if self.idbfs"),
    Mutation("BFS becomes DFS (the queue's back is expanded)", "namo_edu/push_search.py",
             "        return self._tasks.popleft()\n", "        return self._tasks.pop()\n"),
    Mutation("Level 2 pushes from the state after the failed push", "namo_edu/push_search.py",
             "TaskView(step1[1], self._sweep(task, k, angle), task.start,",
             "TaskView(step1[1], self._sweep(task, k, angle), push.state,"),
    Mutation("shrink ladder tried smallest first", "namo_edu/rrt.py",
             "for s in scales if scales is not None else shrink_scales():",
             "for s in (scales if scales is not None else shrink_scales())[::-1]:"),
)


class PatternError(RuntimeError):
    """A mutation's pattern does not match its file exactly once."""


@dataclass(frozen=True)
class Outcome:
    """A mutant's test run: killed (a test failed) or not, the time, the first failure.

    ``report`` is pytest's account of the failure (its FAILURES section and summary, at
    most :data:`REPORT_LINES` lines), so that a baseline that fails in CI says why.
    """

    name: str
    killed: bool
    seconds: float
    detail: str
    report: str = ""


def check_patterns(mutations: tuple[Mutation, ...] = MUTATIONS, root: Path = ROOT) -> None:
    """Raise :class:`PatternError` unless every pattern matches its file exactly once."""
    for m in mutations:
        n = (root / m.path).read_text(encoding="utf-8").count(m.old)
        if n != 1:
            raise PatternError(f"mutation {m.name!r}: its pattern matches {m.path} {n} times, not once: "
                               f"{m.old!r} (update the pattern with the code)")


def _copy(dest: Path, mutation: Mutation | None) -> None:
    shutil.copytree(ROOT / "namo_edu", dest / "namo_edu", ignore=shutil.ignore_patterns("__pycache__"))
    if mutation is not None:
        target = dest / mutation.path
        text = target.read_text(encoding="utf-8")
        if text.count(mutation.old) != 1:
            raise PatternError(f"mutation {mutation.name!r}: its pattern is not in {mutation.path} once")
        target.write_text(text.replace(mutation.old, mutation.new), encoding="utf-8")


def _env(copy: Path) -> dict[str, str]:
    return {**os.environ, "PYTHONPATH": str(copy), "PYTHONDONTWRITEBYTECODE": "1", "MPLBACKEND": "Agg"}


def run_tests(mutation: Mutation | None, tests: tuple[str, ...] = TESTS) -> Outcome:
    """Run ``tests`` against a fresh copy of the package with ``mutation`` applied (None: none)."""
    name = mutation.name if mutation else "(no mutation)"
    with tempfile.TemporaryDirectory(prefix="namo-mutant-") as tmp:
        copy = Path(tmp)
        _copy(copy, mutation)
        env = _env(copy)
        # The copy, not the checkout, must be what the tests import: run from inside it.
        where = subprocess.run([sys.executable, "-c", "import namo_edu; print(namo_edu.__file__)"],
                               cwd=copy, env=env, capture_output=True, text=True, check=True).stdout.strip()
        if not Path(where).resolve().is_relative_to(copy.resolve()):
            raise RuntimeError(f"the tests would import {where}, not the mutated copy in {copy}")
        args = [sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider",
                "--hypothesis-profile=mutation", "--rootdir", str(ROOT), "-c", str(ROOT / "pyproject.toml"),
                *(f"--deselect={ROOT / d}" for d in DESELECT), *(str(ROOT / t) for t in tests)]
        t0 = time.perf_counter()
        run = subprocess.run(args, cwd=copy, env=env, capture_output=True, text=True)
        seconds = time.perf_counter() - t0
    failed = [ln.split(" - ")[0].replace(f"{ROOT}/", "").replace("../", "").split("tests/", 1)[-1]
              for ln in run.stdout.splitlines() if ln.startswith(("FAILED", "ERROR"))]
    last = run.stdout.strip().splitlines()[-1:] or [run.stderr.strip()]
    detail = failed[0] if failed else last[0]
    return Outcome(name, run.returncode != 0, seconds, detail, failure_report(run.stdout, run.stderr))


#: How much of pytest's failure report :func:`failure_report` keeps.
REPORT_LINES = 120


def failure_report(stdout: str, stderr: str) -> str:
    """Pytest's FAILURES/ERRORS section onwards (or the end of its output), cut to REPORT_LINES."""
    lines = stdout.splitlines()
    start = next((i for i, ln in enumerate(lines) if re.fullmatch(r"=+ (FAILURES|ERRORS) =+", ln)),
                 max(0, len(lines) - 20))
    kept = lines[start:] + stderr.splitlines()[-20:]
    if len(kept) > REPORT_LINES:
        half = REPORT_LINES // 2
        kept = [*kept[:half], f"... ({len(kept) - REPORT_LINES} lines left out) ...", *kept[-half:]]
    return "\n".join(kept)


def main(argv: list[str] | None = None) -> int:
    """Run the check and print the table; 0 when every mutation is killed, 1 otherwise."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("-k", dest="only", help="only the mutations whose name contains this text")
    p.add_argument("--list", action="store_true", help="list the mutations and check their patterns")
    p.add_argument("--no-baseline", action="store_true", help="skip the run without a mutation")
    args = p.parse_args(argv)
    chosen = tuple(m for m in MUTATIONS if not args.only or args.only in m.name)
    if not chosen:
        print(f"no mutation's name contains {args.only!r}; --list shows them")
        return 2
    check_patterns(chosen)
    if args.list:
        for m in chosen:
            print(f"{m.name}: {m.path}: {m.old.strip()!r} → {m.new.strip()!r}")
        return 0
    t0 = time.perf_counter()
    if not args.no_baseline:
        base = run_tests(None)
        verdict = "FAILED" if base.killed else "passed"
        print(f"baseline (no mutation): {verdict} in {base.seconds:.1f} s", flush=True)
        if base.killed:
            print(f"  the tests fail without a mutation: {base.detail}")
            print(base.report)
            return 2
    width = max(len(m.name) for m in chosen)
    print(f"{'mutation':<{width}}  result    time  first failure", flush=True)
    outcomes = []
    for m in chosen:
        out = run_tests(m)
        outcomes.append(out)
        verdict = "killed" if out.killed else "SURVIVED"
        print(f"{m.name:<{width}}  {verdict:<8} {out.seconds:5.1f} s  {out.detail if out.killed else ''}",
              flush=True)
    survivors = [o.name for o in outcomes if not o.killed]
    print(f"{len(outcomes) - len(survivors)} of {len(outcomes)} killed in {time.perf_counter() - t0:.0f} s"
          + (f"; survived: {', '.join(survivors)}" if survivors else ""))
    return 1 if survivors else 0


@pytest.mark.slow
def test_every_mutation_is_killed() -> None:
    """Optional in CI: every mutation of MUTATIONS makes the fast tests fail."""
    check_patterns()
    survivors = [o.name for o in map(run_tests, MUTATIONS) if not o.killed]
    assert survivors == []


def test_every_pattern_matches_once() -> None:
    check_patterns()


if __name__ == "__main__":
    raise SystemExit(main())
