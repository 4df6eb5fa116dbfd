"""Evaluation episodes per second with 1 and 2 workers, on the local process pool and on Ray, in one run.

Each figure is the best of `--repeat` interleaved runs (a busy neighbour only ever slows a run, so
the fastest is the least disturbed: timeit's rule) of `execution.evaluate_full` on one
trial of `--episodes` episodes: wall time, with what a command pays once done before the clock (a
warm-up run of 2 episodes on 2 workers starts the local pool's fork server, which imports the
package, torch and SB3, and Ray's worker processes; its wall time is reported as `*_warmup_s`).
Worker processes started for a run are in the clock: the local pool's for every run, and for MCTS,
whose chunks each get a fresh process, Ray's too. The ratios compare figures of this run. Ray runs
on a cluster started here with 2 CPUs (`--ray local`) or on one already running (`--ray auto` or an
address). Targets: 2 workers >= 1.7x one; Ray within 10 % of the local pool.
"""

from __future__ import annotations

import argparse
import time

from wisemove_sumo.benchmarks.counts import at_least
from wisemove_sumo.execution import Executor, LocalExecutor, RayExecutor, evaluate_full
from wisemove_sumo.execution.executors import import_ray
from wisemove_sumo.hierarchy.modes import MODES
from wisemove_sumo.resources import MANUAL_GRAPH


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--graph", default=str(MANUAL_GRAPH), help="options graph: a packaged one by name or a file (default manual)"
    )
    parser.add_argument("--mode", default="manual", choices=tuple(MODES), help="decider (default manual)")
    parser.add_argument("--episodes", type=at_least(1), default=200, help="episodes per measurement (default 200)")
    parser.add_argument(
        "--repeat", type=at_least(1), default=5, help="measurements per figure, the best kept (default 5)"
    )
    parser.add_argument("--ray", default="local", metavar="ADDRESS", help="Ray cluster: local (default), auto, address")


def _seconds(executor: Executor, args: argparse.Namespace, episodes: int) -> float:
    """Wall time of one trial of `episodes` episodes on `executor`."""
    seeds = [[2_000_000 + i for i in range(episodes)]]
    start = time.perf_counter()
    (done,) = evaluate_full(args.graph, args.mode, seeds, executor)
    elapsed = time.perf_counter() - start
    assert len(done) == episodes
    return elapsed


def _episodes_per_second(executor: Executor, args: argparse.Namespace) -> float:
    return args.episodes / _seconds(executor, args, args.episodes)


def run(args: argparse.Namespace) -> dict[str, float]:
    ray_module = import_ray()  # this benchmark needs Ray: a WiseMoveError says how to install it

    executors = {  # built once, so what a command pays once (fork server, Ray's workers) is before the clock
        (name, workers): executor
        for workers in (2, 1)  # 2 first: `--ray local` starts a cluster of 2 CPUs
        for name, executor in (("local", LocalExecutor(workers)), ("ray", RayExecutor(workers, args.ray)))
    }
    rates: dict[str, list[float]] = {}
    try:
        warmup = {f"{name}_warmup_s": _seconds(executors[name, 2], args, 2) for name in ("local", "ray")}
        for name in ("local", "ray"):  # the 1-worker executors' own warm-up (Ray's event queue)
            _seconds(executors[name, 1], args, 2)
        for _ in range(args.repeat):  # interleaved, so a busy neighbour slows every figure alike
            for (name, workers), executor in executors.items():
                key = f"{name}_{workers}_workers_episodes_per_s"
                rates.setdefault(key, []).append(_episodes_per_second(executor, args))
    finally:
        if args.ray == "local":
            ray_module.shutdown()
    figures = {key: max(values) for key, values in sorted(rates.items())} | warmup
    figures["local_2_over_1"] = figures["local_2_workers_episodes_per_s"] / figures["local_1_workers_episodes_per_s"]
    figures["ray_2_over_1"] = figures["ray_2_workers_episodes_per_s"] / figures["ray_1_workers_episodes_per_s"]
    for workers in (1, 2):
        figures[f"ray_over_local_{workers}_workers"] = (
            figures[f"ray_{workers}_workers_episodes_per_s"] / figures[f"local_{workers}_workers_episodes_per_s"]
        )
    return figures
