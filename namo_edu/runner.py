"""The Table I runner: many trials on any executor, resumable, one run per folder.

:func:`run_table` runs trials (:mod:`namo_edu.trials`) on any
:class:`concurrent.futures.Executor` (a process pool, a Dask cluster's
``client.get_executor()``) and appends each row to ``results.jsonl`` as it arrives,
flushed and fsynced: an interrupted run leaves a valid file, and running the same command
again runs only the missing trials. A lock keeps two runs out of one folder, and
``run.json`` keeps rows planned with other settings out of it; a progress bar shows each
planner's successes so far. :func:`run_readings` runs Table I under several readings
(design §1.1) in one such run; :func:`load_rows` reads a results file back.
"""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import json
import os
import sys
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path
from typing import IO, Any, NamedTuple

from .files import atomic_path, write_json_atomic
from .planners import PLANNERS
from .push_search import SearchSettings
from .readings import Reading
from .scenarios import PAPER_CLUTTER
from .trials import PAPER_TRIALS, ExperimentError, Key, Trial, _check_row, _label, row_key, run_trial, trials

RESULTS_FILE = "results.jsonl"


RUN_FILE = "run.json"


RUN_FORMAT = "namo-edu/table-run@1"


# ---------------------------------------------------------------------------- results file


def _read_rows(path: Path) -> tuple[list[dict[str, Any]], int]:
    """The rows of a results file and the length in bytes of its valid part.

    The last line may be torn (a run killed while writing it): it is dropped. Any other
    line that is not a row is an error.
    """
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        return [], 0
    except OSError as exc:
        raise ExperimentError(str(path), "", f"cannot read: {exc.strerror or exc}") from None
    rows: list[dict[str, Any]] = []
    pos = valid = 0
    lines = data.split(b"\n")
    last = max((n for n, line in enumerate(lines, 1) if line.strip()), default=0)
    for n, line in enumerate(lines, 1):
        end = pos + len(line) + 1
        if line.strip():
            complete = n < len(lines)  # the piece after the last newline is not a line
            try:
                row = json.loads(line.decode("utf-8")) if complete else None
            except (UnicodeDecodeError, json.JSONDecodeError):
                row = None
            if row is None:
                if n == last:
                    break  # a torn last line
                raise ExperimentError(str(path), f"line {n}", "is not JSON (only the last line may be torn)")
            rows.append(_check_row(row, str(path), f"line {n}"))
        valid = min(end, len(data))
        pos = end
    return rows, valid


def load_rows(path: str | os.PathLike[str]) -> list[dict[str, Any]]:
    """The rows of a ``results.jsonl`` (or of the one in a folder), a torn last line dropped.

    Parameters
    ----------
    path
        The file, or the folder that holds it.

    Returns
    -------
    list of dict
        The rows in file order; none if the file does not exist.

    Raises
    ------
    ExperimentError
        If the file cannot be read, or a line other than the last is not a result row.
    """
    p = Path(path)
    if p.is_dir():
        p = p / RESULTS_FILE
    return _read_rows(p)[0]


class TableRun(NamedTuple):
    """What :func:`run_table` did.

    Parameters
    ----------
    rows
        The rows of the trials asked for, in their order.
    ran
        How many trials it ran now.
    skipped
        How many it found already done in ``results.jsonl``.
    """

    rows: list[dict[str, Any]]
    ran: int
    skipped: int


def _settings_dict(settings: SearchSettings) -> dict[str, Any]:
    return {k: getattr(settings, k) for k in settings.__dataclass_fields__}


def _prepare_folder(out: Path) -> None:
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ExperimentError(str(out), "out_dir",
                              f"cannot create the output folder: {exc.strerror or exc}") from None
    if not os.access(out, os.W_OK | os.X_OK):
        raise ExperimentError(str(out), "out_dir", "the output folder is not writable")


def _check_run_file(out: Path, settings: SearchSettings, rrt_time_limit: float | None = None) -> None:
    """``run.json`` records the settings; rows planned with other settings are not mixed."""
    path = out / RUN_FILE
    want = {"format": RUN_FORMAT, "settings": {**_settings_dict(settings), "rrt_time_limit": rrt_time_limit}}
    if path.exists():
        try:
            have = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise ExperimentError(str(path), "", f"cannot read: {exc}") from None
        if not isinstance(have, dict) or have.get("format") != RUN_FORMAT:
            raise ExperimentError(str(path), "format", f"must be {RUN_FORMAT!r}")
        old = have.get("settings")
        new = json.loads(json.dumps(want["settings"]))
        if old != new:
            prev = old if isinstance(old, dict) else {}
            diff = [f"{k} {prev.get(k)!r} ≠ {v!r}" for k, v in new.items() if prev.get(k) != v]
            raise ExperimentError(str(path), "settings", "this folder holds rows planned with other "
                                  f"settings ({', '.join(diff)}); use another folder")
        return
    try:
        write_json_atomic(path, want)
    except OSError as exc:
        raise ExperimentError(str(out), "out_dir",
                              f"cannot write {RUN_FILE}: {exc.strerror or exc}") from None


@contextlib.contextmanager
def _locked(out: Path) -> Iterator[None]:
    """One run per folder at a time (an advisory lock, where the platform has one)."""
    if sys.platform == "win32":
        yield
        return
    import fcntl

    with open(out / ".lock", "a", encoding="utf-8") as f:
        try:
            fcntl.flock(f.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            raise ExperimentError(str(out), "out_dir", "another run is writing to this folder") from None
        try:
            yield
        finally:
            fcntl.flock(f.fileno(), fcntl.LOCK_UN)


def _append(f: IO[str], row: Mapping[str, Any]) -> None:
    f.write(json.dumps(row, allow_nan=False) + "\n")
    f.flush()
    os.fsync(f.fileno())


# ---------------------------------------------------------------------------- the run


def run_table(
    trial_list: Sequence[Trial], settings: SearchSettings | None, out_dir: str | os.PathLike[str], *,
    executor: cf.Executor | None = None, jobs: int = 1, progress: bool = True,
    rrt_time_limit: float | None = None,
) -> TableRun:
    """Run trials, appending each row to ``out_dir/results.jsonl``; resume where it stopped.

    Each row is written as one line, flushed and fsynced as soon as its trial ends, so a
    run stopped at any moment (Ctrl-C, ``kill -9``) leaves a valid file; a torn last line
    is dropped when the file is read again. When every trial is done the file is rewritten
    in trial order (rows of other trials that it held kept after them), so its content does
    not depend on which worker finished first.

    Parameters
    ----------
    trial_list
        From :func:`trials`.
    settings
        The base search settings (ablations change them per trial); ``None``: the paper's.
        They are recorded in ``out_dir/run.json``; a folder with rows of other settings is
        refused.
    out_dir
        Created if missing. Trials whose row is already in ``results.jsonl`` are skipped,
        so running the same command again finishes an interrupted run.
    executor
        Any :class:`concurrent.futures.Executor`, e.g. a ``ProcessPoolExecutor`` or
        ``distributed.Client(...).get_executor()``; it is not shut down. Without one:
        a process pool of ``jobs`` workers when ``jobs > 1``, else in this process.
    jobs
        Worker processes when no ``executor`` is given (≥ 1).
    progress
        Show a tqdm bar with the ETA and each planner's successes so far.
    rrt_time_limit
        The baseline's time limit (s) instead of the settings' (see :func:`run_trial`);
        recorded in ``run.json`` too.

    Returns
    -------
    TableRun
        The rows of ``trial_list`` in its order, the number of trials run now and the
        number skipped.

    Raises
    ------
    ExperimentError
        For no trials, a trial listed twice, ``jobs`` < 1, an output folder that cannot be
        written or is in use by another run, or one that holds rows of other settings.
    """
    settings = settings or SearchSettings()
    settings.check("run_table")
    trial_list, keys = _checked_trials(trial_list, jobs)
    out = Path(out_dir)
    _prepare_folder(out)
    path = out / RESULTS_FILE
    with _locked(out):
        _check_run_file(out, settings, rrt_time_limit)
        existing, valid = _read_rows(path)
        done: dict[Key, dict[str, Any]] = {}
        for row in existing:
            done.setdefault(row_key(row), row)
        todo = [t for t in trial_list if t.key not in done]
        bar = _Progress(trial_list, done, progress)
        try:
            with open(path, "a", encoding="utf-8") as f:
                if valid < f.tell():
                    f.truncate(valid)  # drop a torn last line (it ends after a newline)
                for row in _rows_of(todo, settings, executor, jobs, rrt_time_limit):
                    _append(f, row)
                    done[row_key(row)] = row
                    bar.record(row)
        except OSError as exc:
            raise ExperimentError(str(path), "out_dir", f"cannot write: {exc.strerror or exc}") from None
        finally:
            bar.close()
        wanted = set(keys)
        ordered = [done[k] for k in keys]
        _rewrite(path, ordered + [r for r in existing if row_key(r) not in wanted])
    return TableRun(ordered, len(todo), len(trial_list) - len(todo))


def _checked_trials(trial_list: Sequence[Trial], jobs: int) -> tuple[list[Trial], list[Key]]:
    """The trials of :func:`run_table` as a list, and their keys; refuses what it cannot run."""
    trial_list = list(trial_list)
    if not trial_list:
        raise ExperimentError("run_table", "trials", "no trials to run")
    for t in trial_list:
        if not isinstance(t, Trial):
            raise ExperimentError("run_table", "trials", f"must be Trial objects, got {t!r}")
    keys = [t.key for t in trial_list]
    if len(set(keys)) != len(keys):
        raise ExperimentError("run_table", "trials", "a trial is listed twice")
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise ExperimentError("run_table", "jobs", f"must be an integer ≥ 1, got {jobs!r}")
    return trial_list, keys


class _Progress:
    """The progress bar of a run: trials done, the ETA and each planner's successes so far."""

    def __init__(
        self, trial_list: Sequence[Trial], done: Mapping[Key, Mapping[str, Any]], show: bool,
    ) -> None:
        from tqdm.auto import tqdm

        self.counts: dict[str, list[int]] = {}
        for t in trial_list:
            self.counts.setdefault(t.label, [0, 0])
            if t.key in done:
                self.counts[t.label][0] += bool(done[t.key]["success"])
                self.counts[t.label][1] += 1
        already = sum(t.key in done for t in trial_list)
        self.bar = tqdm(total=len(trial_list), initial=already, disable=not show,
                        unit="trial", desc="Table I", dynamic_ncols=True)
        self.bar.set_postfix_str(self._postfix(), refresh=False)

    def _postfix(self) -> str:
        return ", ".join(f"{label} {s}/{n}" for label, (s, n) in self.counts.items())

    def record(self, row: Mapping[str, Any]) -> None:
        """Count a row that has just been written."""
        label = _label(row["planner"], row["ablation"])
        self.counts[label][0] += bool(row["success"])
        self.counts[label][1] += 1
        self.bar.set_postfix_str(self._postfix(), refresh=False)
        self.bar.update(1)

    def close(self) -> None:
        """Close the bar."""
        self.bar.close()


def _rewrite(path: Path, rows: Sequence[Mapping[str, Any]]) -> None:
    """Replace ``path`` by ``rows``, one per line, atomically and fsynced."""
    with atomic_path(path) as tmp, open(tmp, "w", encoding="utf-8") as f:
        for row in rows:
            f.write(json.dumps(row, allow_nan=False) + "\n")
        f.flush()
        os.fsync(f.fileno())


def _rows_of(
    todo: list[Trial], settings: SearchSettings, executor: cf.Executor | None, jobs: int,
    rrt_time_limit: float | None = None,
) -> Iterator[dict[str, Any]]:
    """Rows of ``todo`` as the trials finish (in order when run in this process)."""
    if not todo:
        return
    if executor is None and jobs == 1:
        for t in todo:
            yield run_trial(t, settings, rrt_time_limit)
        return
    own = executor is None
    ex = executor if executor is not None else cf.ProcessPoolExecutor(min(jobs, len(todo)))
    futures = [ex.submit(run_trial, t, settings, rrt_time_limit) for t in todo]
    try:
        for fut in cf.as_completed(futures):
            yield fut.result()
    finally:
        for fut in futures:
            fut.cancel()
        if own:
            ex.shutdown(wait=True, cancel_futures=True)


def run_readings(
    readings: Sequence[Reading], out_dir: str | os.PathLike[str], *, n_trials: int = PAPER_TRIALS,
    clutter_levels: Sequence[float] = PAPER_CLUTTER, planners: Sequence[str] = PLANNERS,
    settings: SearchSettings | None = None, executor: cf.Executor | None = None, jobs: int = 1,
    progress: bool = True, rrt_time_limit: float | None = None,
) -> dict[str, list[dict[str, Any]]]:
    """Table I for each of ``readings`` (design §1.1), in one resumable run.

    The trials of every reading go into one ``out_dir/results.jsonl`` through
    :func:`run_table` (same seeds, resume, progress bar, executor and validation). A
    planner's trial is run once for all the readings that agree on the switches that can
    change its result (:data:`RELEVANT`): the baseline, say, is not rerun for every contact
    rule.

    Parameters
    ----------
    readings
        The readings, with distinct names.
    out_dir
        The run's folder.
    n_trials, clutter_levels, planners
        As for :func:`trials`.
    settings, executor, jobs, progress, rrt_time_limit
        As for :func:`run_table`.

    Returns
    -------
    dict
        Reading name → its rows, in trial order.

    Raises
    ------
    ExperimentError
        For no readings, two readings of one name, or what :func:`trials` and
        :func:`run_table` refuse.
    """
    if not readings:
        raise ExperimentError("run_readings", "readings", "no readings to run")
    names = [r.name for r in readings]
    if len(set(names)) != len(names):
        raise ExperimentError("run_readings", "readings", "two readings have one name")
    per_reading = {r.name: trials(planners, clutter_levels, n_trials, reading=r) for r in readings}
    unique: dict[Key, Trial] = {}
    for ts in per_reading.values():
        for t in ts:
            unique.setdefault(t.key, t)
    run = run_table(list(unique.values()), settings, out_dir, executor=executor, jobs=jobs,
                    progress=progress, rrt_time_limit=rrt_time_limit)
    by_key = {row_key(row): row for row in run.rows}
    return {name: [by_key[t.key] for t in ts] for name, ts in per_reading.items()}
