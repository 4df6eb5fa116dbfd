"""Mode `mcts`: tree search over options on world snapshots chooses (`wisemove_sumo.planner`)."""

from __future__ import annotations

import numpy as np

from wisemove_sumo.deciders.base import Decider
from wisemove_sumo.deciders.dqn import DQNDecider
from wisemove_sumo.deciders.manual import ManualDecider
from wisemove_sumo.hierarchy.high_level_env import HighLevelEnv
from wisemove_sumo.json_config import from_mapping
from wisemove_sumo.planner import MCTS, MCTSConfig, q_prior, uniform_prior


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


def make(env: HighLevelEnv, mcts: MCTSConfig | None = None) -> MCTSDecider:
    return MCTSDecider(env, mcts)
