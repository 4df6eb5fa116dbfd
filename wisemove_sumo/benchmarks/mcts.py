"""MCTS decisions and simulations per second at 25, 100 and 400 simulations, and where the time goes."""

from __future__ import annotations

import argparse
import time
from collections import defaultdict
from pathlib import Path

import libsumo

from wisemove_sumo.deciders import make_decider
from wisemove_sumo.hierarchy import HighLevelEnv
from wisemove_sumo.planner import MCTSConfig
from wisemove_sumo.resources import DEFAULT_GRAPH, MANUAL_GRAPH
from wisemove_sumo.world.world import World

BUDGETS = (25, 100, 400)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--graph", default=DEFAULT_GRAPH, help="options graph (default: the shipped one, else configs/manual.json)"
    )
    parser.add_argument("--decisions", type=int, default=3, help="decisions timed per budget (default 3)")


class Stopwatch:
    """Accumulates the time spent inside wrapped callables, by label."""

    def __init__(self) -> None:
        self.seconds: dict[str, float] = defaultdict(float)

    def wrap(self, owner, name: str, label: str) -> None:
        inner = getattr(owner, name)

        def timed(*args, **kwargs):
            start = time.perf_counter()
            try:
                return inner(*args, **kwargs)
            finally:
                self.seconds[label] += time.perf_counter() - start

        setattr(owner, name, timed)


def run(args: argparse.Namespace) -> dict[str, float]:
    graph = args.graph if Path(args.graph).is_file() else str(MANUAL_GRAPH)
    env = HighLevelEnv(graph)
    watch = Stopwatch()
    watch.wrap(libsumo, "simulationStep", "sumo")
    watch.wrap(World, "step", "world_step")
    watch.wrap(World, "restore", "restore")
    watch.wrap(World, "snapshot", "snapshot")
    for controller in env.controllers:
        watch.wrap(controller, "act", "policy")
    figures: dict[str, float] = {"graph": graph}
    try:
        for budget in BUDGETS:
            decider = make_decider(env, "mcts", MCTSConfig(simulations=budget, rollout_depth=2, reuse_tree=False))
            if hasattr(decider, "mcts"):
                watch.wrap(decider.mcts, "prior", "policy")
            watch.seconds.clear()
            total, decisions = 0.0, 0
            seed = 0
            while decisions < args.decisions:
                obs, _ = env.reset(seed=seed)
                seed += 1
                decider.reset()
                start = time.perf_counter()
                action = decider.decide(obs)
                total += time.perf_counter() - start
                decisions += 1
                if action is not None:
                    env.step(action)
            decider.reset()
            figures[f"decision_s_at_{budget}"] = total / decisions
            figures[f"simulations_per_s_at_{budget}"] = budget * decisions / total
            s = watch.seconds
            parts = {
                "sumo": s["sumo"],
                "world_python": s["world_step"] - s["sumo"],
                "restore": s["restore"],
                "snapshot": s["snapshot"],
                "policy": s["policy"],
            }
            for label, seconds in parts.items():
                figures[f"share_{label}_at_{budget}"] = seconds / total
            figures[f"share_tree_and_rest_at_{budget}"] = max(0.0, 1 - sum(parts.values()) / total)
    finally:
        env.close()
    return figures
