"""MCTS decisions and simulations per second at 25, 100 and 400 simulations, and where the time goes.

The shares split the time of the timed decisions into disjoint parts: each part counts only its own
time inside the decisions (a timed call made inside another timed call is taken out of the outer
one), so every share is in [0, 1] and they add up to 1 with `tree_and_rest`, the search itself.

Target: a decision of 100 simulations in at most 0.1 s (issue 15). The decisions plan with the options
graph's own MCTS settings (its `"mcts"` block over `MCTSConfig`'s defaults), each on a fresh tree: an
episode's first decision, the dearest. `episode_decision_s_at_N` is what an evaluation sees instead:
the mean over every decision of `--episodes` whole episodes, the tree reused from one to the next.
"""

from __future__ import annotations

import argparse
import dataclasses
import time
from collections import defaultdict
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

import libsumo
import numpy as np

from wisemove_sumo.benchmarks.counts import at_least
from wisemove_sumo.deciders import Decider, make_decider
from wisemove_sumo.evaluation import run_full_episode
from wisemove_sumo.hierarchy import HighLevelEnv
from wisemove_sumo.json_config import from_mapping
from wisemove_sumo.planner import MCTSConfig
from wisemove_sumo.resources import DEFAULT_GRAPH, GRAPHS, MANUAL_GRAPH
from wisemove_sumo.world.world import World

BUDGETS = (25, 100, 400)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--graph",
        default=DEFAULT_GRAPH,
        help="options graph: a packaged one by name or a file (default: the packaged default; no such graph: manual)",
    )
    parser.add_argument("--decisions", type=at_least(1), default=3, help="decisions timed per budget (default 3)")
    parser.add_argument(
        "--episodes",
        type=at_least(0),
        default=2,
        help="whole episodes per budget for the in-episode decision time, tree reused (default 2; 0: none)",
    )
    parser.add_argument(
        "--simulations",
        type=at_least(1),
        nargs="+",
        default=list(BUDGETS),
        metavar="N",
        help=f"simulation budgets timed (default {' '.join(map(str, BUDGETS))})",
    )


class TimedDecider:
    """A decider that keeps how long each of its decisions took (`seconds`), for timing whole
    episodes through `evaluation.run_full_episode`, the loop every evaluation runs."""

    def __init__(self, decider: Decider) -> None:
        self.decider = decider
        self.seconds: list[float] = []

    def reset(self) -> None:
        self.decider.reset()

    def decide(self, observation: np.ndarray) -> int | None:
        start = time.perf_counter()
        try:
            return self.decider.decide(observation)
        finally:
            self.seconds.append(time.perf_counter() - start)

    def executed(self, action: int) -> None:
        self.decider.executed(action)


class Stopwatch:
    """The time spent inside wrapped callables by label, each label's own time only, and only while
    `measuring`: a wrapped call inside another wrapped call counts for its own label and is taken
    out of the outer one, so the labels' seconds never overlap and add up to at most the measured time.
    """

    def __init__(self) -> None:
        self.seconds: dict[str, float] = defaultdict(float)
        self.active = False
        self._inner: list[float] = []
        """Per open timed call, innermost last: the seconds of the timed calls made inside it so far."""

    @contextmanager
    def measuring(self) -> Iterator[None]:
        """Counts the wrapped calls made inside this block (calls outside it are not timed)."""
        self.active = True
        try:
            yield
        finally:
            self.active = False

    def wrap(self, owner: object, name: str, label: str) -> None:
        """Replaces `owner.name` (a function, method or class attribute) by a timed copy."""
        inner: Callable[..., object] = getattr(owner, name)

        def timed(*args: object, **kwargs: object) -> object:
            if not self.active:
                return inner(*args, **kwargs)
            self._inner.append(0.0)
            start = time.perf_counter()
            try:
                return inner(*args, **kwargs)
            finally:
                elapsed = time.perf_counter() - start
                nested = self._inner.pop()
                self.seconds[label] += elapsed - nested
                if self._inner:
                    self._inner[-1] += elapsed

        setattr(owner, name, timed)


def run(args: argparse.Namespace) -> dict[str, float | str]:
    graph = args.graph if GRAPHS.packaged(args.graph) or Path(args.graph).is_file() else str(MANUAL_GRAPH)
    env = HighLevelEnv(graph)
    watch = Stopwatch()
    watch.wrap(libsumo, "simulationStep", "sumo")
    # Options drive the world through World.advance (World.step is advance + the observation): both
    # are the world's Python side, less the simulationStep inside them.
    watch.wrap(World, "step", "world_python")
    watch.wrap(World, "advance", "world_python")
    watch.wrap(World, "restore", "restore")
    watch.wrap(World, "snapshot", "snapshot")
    for controller in env.controllers:
        watch.wrap(controller, "act", "policy")
    figures: dict[str, float | str] = {"graph": str(graph)}
    try:
        for budget in args.simulations:
            # The graph's own settings (what `evaluate full --mode mcts` plans with), here on a fresh tree.
            planned = from_mapping(MCTSConfig, env.graph.mcts_settings(budget))
            decider = make_decider(env, "mcts", dataclasses.replace(planned, reuse_tree=False))
            figures["rollout_depth"] = planned.rollout_depth
            if hasattr(decider, "mcts"):
                watch.wrap(decider.mcts, "prior", "policy")
            watch.seconds.clear()
            total, decisions = 0.0, 0
            seed = 0
            while decisions < args.decisions:
                obs, _ = env.reset(seed=seed)
                seed += 1
                decider.reset()
                with watch.measuring():
                    start = time.perf_counter()
                    action = decider.decide(obs)
                    total += time.perf_counter() - start
                decisions += 1
                if action is not None:
                    env.step(action)
            decider.reset()
            figures[f"decision_s_at_{budget}"] = total / decisions
            figures[f"simulations_per_s_at_{budget}"] = budget * decisions / total
            parts = {label: watch.seconds[label] for label in ("sumo", "world_python", "restore", "snapshot", "policy")}
            for label, seconds in parts.items():
                figures[f"share_{label}_at_{budget}"] = seconds / total
            figures[f"share_tree_and_rest_at_{budget}"] = max(0.0, 1 - sum(parts.values()) / total)
            if args.episodes:
                timed = TimedDecider(make_decider(env, "mcts", planned))
                for seed in range(args.episodes):
                    run_full_episode(env, timed, seed)
                timed.reset()  # releases the last tree's snapshots
                figures[f"episode_decision_s_at_{budget}"] = sum(timed.seconds) / len(timed.seconds)
    finally:
        env.close()
    return figures
