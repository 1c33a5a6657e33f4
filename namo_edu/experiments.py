"""Reproducing the paper's Table I: one name for the trials, the runner and the table.

The work is done in three modules, one concern each:

* :mod:`namo_edu.trials` — which runs (:func:`~namo_edu.trials.trials`, the
  :data:`~namo_edu.trials.PRESETS`, the ablations), and running one
  (:func:`~namo_edu.trials.run_trial`: plan, re-check with the validator, one row);
* :mod:`namo_edu.runner` — many trials on any executor, appended to ``results.jsonl`` as
  they end, resumable and locked (:func:`~namo_edu.runner.run_table`,
  :func:`~namo_edu.runner.run_readings`);
* :mod:`namo_edu.tables` — the statistics and the table beside the paper's
  (:func:`~namo_edu.tables.summarise`, :func:`~namo_edu.tables.write_report`, 95 % Wilson
  score intervals).

This module re-exports their public names, so ``from namo_edu import experiments as ex;
ex.run_table(ex.trials(...), ...)`` reads as one toolbox; each name is documented where it
is defined.

Examples
--------
>>> [t.label for t in trials(["rrt", "mincol"], [18], 1, ablations=("none", "no-shrink"))]
['rrt', 'mincol', 'mincol (no-shrink)']
>>> [round(b, 4) for b in wilson_interval(5, 10)]
[0.2366, 0.7634]
"""

from __future__ import annotations

from .runner import RESULTS_FILE, RUN_FILE, RUN_FORMAT, TableRun, load_rows, run_readings, run_table
from .tables import (
    CSV_HEADER,
    PAPER_NAMES,
    PAPER_TABLE_I,
    SUCCESS_PNG,
    TABLE_CSV,
    TABLE_MD,
    Summary,
    paper_cell,
    plans_markdown,
    plot_success,
    summarise,
    wilson_interval,
    write_report,
    write_table_csv,
    write_table_md,
)
from .trials import (
    ABLATIONS,
    LAYOUTS,
    PAPER_TRIALS,
    PRESETS,
    QUICK,
    RELEVANT,
    ROW_KEYS,
    ExperimentError,
    Key,
    Preset,
    Trial,
    ablation_settings,
    clutter_fraction,
    path_length,
    plan_room_under,
    planner_reading,
    preset,
    row_key,
    run_trial,
    total_displacement,
    trial_seed,
    trials,
)

__all__ = [
    "ABLATIONS", "CSV_HEADER", "LAYOUTS", "PAPER_NAMES", "PAPER_TABLE_I", "PAPER_TRIALS", "PRESETS", "QUICK",
    "RELEVANT", "RESULTS_FILE", "ROW_KEYS", "RUN_FILE", "RUN_FORMAT", "SUCCESS_PNG", "TABLE_CSV", "TABLE_MD",
    "ExperimentError", "Key", "Preset", "Summary", "TableRun", "Trial", "ablation_settings",
    "clutter_fraction", "load_rows", "paper_cell", "path_length", "plan_room_under", "planner_reading",
    "plans_markdown", "plot_success", "preset", "row_key", "run_readings", "run_table", "run_trial",
    "summarise", "total_displacement", "trial_seed", "trials", "wilson_interval", "write_report",
    "write_table_csv", "write_table_md",
]
