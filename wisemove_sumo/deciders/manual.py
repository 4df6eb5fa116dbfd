"""Mode `manual`: the options graph's own rules choose."""

from __future__ import annotations

import numpy as np

from wisemove_sumo.hierarchy.high_level_env import HighLevelEnv
from wisemove_sumo.hierarchy.manual import ManualPolicy
from wisemove_sumo.planner import MCTSConfig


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


def make(env: HighLevelEnv, mcts: MCTSConfig | None = None) -> ManualDecider:
    return ManualDecider(env)
