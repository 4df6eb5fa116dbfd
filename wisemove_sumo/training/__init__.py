"""Training runs: one option's low-level policy, the high-level DQN, or the whole hierarchy.

Every run writes a resumable folder with its provenance (see `training.runs`).
"""

from wisemove_sumo.training.high_level import (
    HighLevelHyperparameters,
    HighLevelRun,
    default_high_level_dir,
    train_high_level,
)
from wisemove_sumo.training.low_level import (
    ALGO_HELP,
    LOW_LEVEL_ALGORITHMS,
    LowLevelHyperparameters,
    LowLevelRun,
    default_run_dir,
    make_option_env,
    train_low_level,
)
from wisemove_sumo.training.runs import latest_checkpoint
from wisemove_sumo.training.whole_hierarchy import HierarchyRun, default_hierarchy_dir, train_hierarchy

__all__ = [
    "ALGO_HELP",
    "LOW_LEVEL_ALGORITHMS",
    "HierarchyRun",
    "HighLevelHyperparameters",
    "HighLevelRun",
    "LowLevelHyperparameters",
    "LowLevelRun",
    "default_hierarchy_dir",
    "default_high_level_dir",
    "default_run_dir",
    "latest_checkpoint",
    "make_option_env",
    "train_hierarchy",
    "train_high_level",
    "train_low_level",
]
