"""The paper's experiments (its section 4) as resumable protocols that write results/.

- `table2`: low-level policies trained with and without their additional LTL properties; every
  training is a `wisemove-sumo train low-level` process under runs/, the table is their successes.
- `table3`: the full task per row (manual rules, the high-level DQN retrained per trial, MCTS on the
  shipped DQN); every trial is kept under runs/, the table is their outcome percentages.
- `stress`: the full task per decider on every scenario of the suite, with and without the shield.
- `plots`: the drawing the tables' PNGs share (bars, heat map, palette); each table draws its own.

Each table is written as JSON (with the command and commit that made it), markdown and PNG, atomically.
"""

from wisemove_sumo.experiments.plots import write_bytes_atomic
from wisemove_sumo.experiments.table2 import CellRun, aggregate, cells, plot_table2, train_cells, write_table2
from wisemove_sumo.experiments.table3 import (
    RowRun,
    missing_trials,
    plot_table3,
    record_row,
    run_row,
    run_trial,
    write_report,
)

__all__ = [
    "CellRun",
    "RowRun",
    "aggregate",
    "cells",
    "missing_trials",
    "plot_table2",
    "plot_table3",
    "record_row",
    "run_row",
    "run_trial",
    "train_cells",
    "write_bytes_atomic",
    "write_report",
    "write_table2",
]
