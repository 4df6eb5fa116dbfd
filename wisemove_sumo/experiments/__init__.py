"""The paper's experiments (its section 4) as resumable protocols that write results/.

- `table2`: low-level policies trained with and without their additional LTL properties; every
  training is a `wisemove-sumo train low-level` process under runs/, the table is their successes.
- `table3`: the full task per row (manual rules, the high-level DQN retrained per trial, MCTS on the
  shipped DQN); every trial is kept under runs/, the table is their outcome percentages.
- `plots`: the tables as PNG bar charts, ours beside the paper's, written next to the markdown.

Each table is written as JSON (with the command and commit that made it), markdown and PNG, atomically.
"""

from wisemove_sumo.experiments.plots import plot_table2, plot_table3, write_bytes_atomic
from wisemove_sumo.experiments.table2 import CellRun, aggregate, cells, train_cells, write_table2
from wisemove_sumo.experiments.table3 import RowRun, missing_trials, record_row, run_row, run_trial, write_report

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
