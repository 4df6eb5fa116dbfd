"""Mode `rl`: the options graph's masked DQN chooses greedily."""

from __future__ import annotations

import numpy as np

from wisemove_sumo.errors import ConfigError
from wisemove_sumo.hierarchy.high_level_env import HighLevelEnv
from wisemove_sumo.planner import MCTSConfig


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


def make(env: HighLevelEnv, mcts: MCTSConfig | None = None) -> DQNDecider:
    return DQNDecider(env)
