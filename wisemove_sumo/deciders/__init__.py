"""High-level deciders behind one interface (`Decider`), one module per mode of `hierarchy.modes.MODES`
(paper, section 3.2): `manual` (the graph's rules), `dqn` (mode `rl`, the masked DQN), `planning`
(mode `mcts`, tree search)."""

from __future__ import annotations

from collections.abc import Callable

from wisemove_sumo.deciders import dqn, manual, planning
from wisemove_sumo.deciders.base import Decider
from wisemove_sumo.deciders.dqn import DQNDecider
from wisemove_sumo.deciders.manual import ManualDecider
from wisemove_sumo.deciders.planning import MCTSDecider
from wisemove_sumo.errors import ConfigError
from wisemove_sumo.hierarchy.high_level_env import HighLevelEnv
from wisemove_sumo.hierarchy.modes import mode as mode_named
from wisemove_sumo.planner import MCTSConfig

__all__ = ["DECIDERS", "DQNDecider", "Decider", "MCTSDecider", "ManualDecider", "make_decider"]

DECIDERS: dict[str, Callable[[HighLevelEnv, MCTSConfig | None], Decider]] = {
    "rl": dqn.make,
    "mcts": planning.make,
    "manual": manual.make,
}
"""Each mode's decider factory (env, MCTS settings or None for the graph's) by the mode's name."""


def make_decider(env: HighLevelEnv, mode: str | None = None, mcts: MCTSConfig | None = None) -> Decider:
    """The decider of `mode` (default: the graph's own mode).

    Raises:
        ConfigError: an unknown mode, or a graph without what the mode needs.
    """
    name = mode or env.graph.mode
    if mode_named(name).needs_rules and not env.graph.rules:
        raise ConfigError(
            f"mode {name!r} needs rules in the options graph (as the packaged graph `manual` has: "
            "`wisemove-sumo graphs`)."
        )
    return DECIDERS[name](env, mcts)
