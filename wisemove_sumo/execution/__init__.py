"""Where the work runs: one executor interface for the trainings and the chunks of episodes of
`reproduce` (table2, table3, stress) and `evaluate full`.

- `LocalExecutor` (the default): a pool of forkserver processes on this machine.
- `RayExecutor` (`--ray auto|local|ADDRESS`): each call is a Ray task of one CPU; Ray is imported
  only then (`pip install "wisemove_sumo[cluster]"`).

Both retry a call whose worker process dies, and give a fresh process to each call that grows its
process's memory (MCTS: bounded memory on long runs). Results come back to the driver as data
(episodes) or as the bytes of a run folder's files (`tasks.pack_run`/`tasks.unpack_run`), and
checkpoints and recordings as they are made (`send_files`), so the workers need no shared file
system. See docs/cluster.md.
"""

from wisemove_sumo.execution.executors import (
    RAY_EXTRA,
    Executor,
    LocalExecutor,
    RayExecutor,
    TaskStats,
    add_executor_arguments,
    make_executor,
    send_files,
)
from wisemove_sumo.execution.tasks import (
    evaluate_chunk,
    evaluate_full,
    pack_run,
    split_seeds,
    train_run,
    unpack_run,
)

__all__ = [
    "RAY_EXTRA",
    "Executor",
    "LocalExecutor",
    "RayExecutor",
    "TaskStats",
    "add_executor_arguments",
    "evaluate_chunk",
    "evaluate_full",
    "make_executor",
    "pack_run",
    "send_files",
    "split_seeds",
    "train_run",
    "unpack_run",
]
