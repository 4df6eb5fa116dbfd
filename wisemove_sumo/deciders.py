"""High-level deciders behind one interface: manual rules, the masked DQN, MCTS (paper, section 3.2).

A decider picks the next option of a `HighLevelEnv`: `reset()` at an episode's start,
`decide(observation) -> index | None` (None: no option applies), and `executed(index)` once the
env has run it (MCTS keeps the matching subtree).
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

from wisemove_sumo.errors import ConfigError
from wisemove_sumo.hierarchy.high_level_env import HighLevelEnv
from wisemove_sumo.hierarchy.manual import ManualPolicy
from wisemove_sumo.json_config import from_mapping
from wisemove_sumo.planner import MCTS, MCTSConfig, q_prior, uniform_prior


class Decider(Protocol):
    def reset(self) -> None: ...
    def decide(self, observation: np.ndarray) -> int | None: ...
    def executed(self, action: int) -> None: ...


class ManualDecider:
    """The options graph's own rules."""

    def __init__(self, env: HighLevelEnv):
        self.env = env
        self.policy = ManualPolicy(env.graph)

    def reset(self) -> None:
        pass

    def decide(self, observation: np.ndarray) -> int | None:
        return self.policy.choose(self.env)

    def executed(self, action: int) -> None:
        pass


class DQNDecider:
    """The greedy masked DQN of the options graph (`graph.high_level_policy`)."""

    def __init__(self, env: HighLevelEnv):
        from wisemove_sumo.backends.learned import load_policy  # torch: only when used
        from wisemove_sumo.backends.masked_dqn import q_function

        if env.graph.high_level_policy is None:
            raise ConfigError(
                "mode 'rl' needs a high_level_policy in the options graph "
                "(train one with `wisemove-sumo train high-level`)."
            )
        self.env = env
        self.q_values = q_function(load_policy(env.graph.high_level_policy))
        """observation -> Q-values of all options (a copy of the model's weights, taken here)."""

    def reset(self) -> None:
        pass

    def decide(self, observation: np.ndarray) -> int | None:
        # The greedy masked choice, as MaskedDQN.predict(deterministic=True) makes it.
        mask = self.env.action_mask()
        if not mask.any():
            return None
        return int(np.argmax(np.where(mask, self.q_values(observation), -np.inf)))

    def executed(self, action: int) -> None:
        pass


class MCTSDecider:
    """MCTS with the DQN as prior and rollout policy when the graph has one, else the manual rules."""

    def __init__(self, env: HighLevelEnv, config: MCTSConfig | None = None):
        if config is None:
            config = from_mapping(MCTSConfig, env.graph.mcts) if env.graph.mcts else MCTSConfig()
        base: Decider
        if env.graph.high_level_policy is not None:
            dqn = base = DQNDecider(env)
            prior = q_prior(dqn.q_values, config.prior_temperature)
        else:
            base, prior = ManualDecider(env), uniform_prior
        self.mcts = MCTS(env, lambda _env, obs: base.decide(obs), prior, config)

    def reset(self) -> None:
        self.mcts.reset()

    def decide(self, observation: np.ndarray) -> int | None:
        return self.mcts.decide(observation)

    def executed(self, action: int) -> None:
        self.mcts.advance(action)


def make_decider(env: HighLevelEnv, mode: str | None = None, mcts: MCTSConfig | None = None) -> Decider:
    """The decider of `mode` (default: the graph's own mode)."""
    mode = mode or env.graph.mode
    if mode == "manual":
        if not env.graph.rules:
            raise ConfigError(
                "mode 'manual' needs rules in the options graph (as the packaged graph `manual` has: "
                "`wisemove-sumo graphs`)."
            )
        return ManualDecider(env)
    if mode == "rl":
        return DQNDecider(env)
    if mode == "mcts":
        return MCTSDecider(env, mcts)
    raise ConfigError(f"Unknown high-level mode {mode!r}; choose rl, mcts or manual.")
