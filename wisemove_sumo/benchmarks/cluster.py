"""Evaluation episodes per second with 1 and 2 workers, on the local process pool and on Ray, in one run.

Each figure is the median over `--repeat` interleaved runs of `execution.evaluate_full` on one
trial of `--episodes` episodes: wall time, worker start-up included (every task gets a fresh
process, as the executors recycle them). The ratios compare figures of this run. Ray runs on a
cluster started here with 2 CPUs (`--ray local`) or on one already running (`--ray auto` or an
address). Targets: 2 workers >= 1.7x one; Ray within 10 % of the local pool.
"""

from __future__ import annotations

import argparse
import statistics
import time

from wisemove_sumo.execution import Executor, LocalExecutor, RayExecutor, evaluate_full
from wisemove_sumo.execution.executors import import_ray
from wisemove_sumo.resources import MANUAL_GRAPH


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--graph", default=str(MANUAL_GRAPH), help="options graph (default configs/manual.json)")
    parser.add_argument("--mode", default="manual", choices=("manual", "rl", "mcts"), help="decider (default manual)")
    parser.add_argument("--episodes", type=int, default=200, help="episodes per measurement (default 200)")
    parser.add_argument("--repeat", type=int, default=3, help="measurements per figure, the median kept (default 3)")
    parser.add_argument("--ray", default="local", metavar="ADDRESS", help="Ray cluster: local (default), auto, address")


def _episodes_per_second(executor: Executor, args: argparse.Namespace) -> float:
    seeds = [[2_000_000 + i for i in range(args.episodes)]]
    start = time.perf_counter()
    (episodes,) = evaluate_full(args.graph, args.mode, seeds, executor)
    elapsed = time.perf_counter() - start
    assert len(episodes) == args.episodes
    return args.episodes / elapsed


def run(args: argparse.Namespace) -> dict[str, float]:
    ray_module = import_ray()  # this benchmark needs Ray: a WiseMoveError says how to install it

    RayExecutor(2, args.ray)  # starts (or joins) the cluster before the clock runs
    rates: dict[str, list[float]] = {}
    try:
        for _ in range(args.repeat):  # interleaved, so a busy neighbour slows every figure alike
            for workers in (1, 2):
                for name, executor in (("local", LocalExecutor(workers)), ("ray", RayExecutor(workers, args.ray))):
                    key = f"{name}_{workers}_workers_episodes_per_s"
                    rates.setdefault(key, []).append(_episodes_per_second(executor, args))
    finally:
        if args.ray == "local":
            ray_module.shutdown()
    figures = {key: statistics.median(values) for key, values in sorted(rates.items())}
    figures["local_2_over_1"] = figures["local_2_workers_episodes_per_s"] / figures["local_1_workers_episodes_per_s"]
    figures["ray_2_over_1"] = figures["ray_2_workers_episodes_per_s"] / figures["ray_1_workers_episodes_per_s"]
    for workers in (1, 2):
        figures[f"ray_over_local_{workers}_workers"] = (
            figures[f"ray_{workers}_workers_episodes_per_s"] / figures[f"local_{workers}_workers_episodes_per_s"]
        )
    return figures
