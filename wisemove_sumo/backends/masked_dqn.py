"""DQN that never chooses an unavailable option, greedy or exploring (paper, section 3.3).

How: the availability mask is the last `n_actions` entries of the observation (the high-level
env puts it there). `MaskedQNetwork` sets the Q-values of masked actions to -1e9 inside the
network, so every argmax SB3 takes (greedy actions and the max over next states in the TD
target) sees only available options; `MaskedDQN` overrides the two places where SB3 explores
with a uniformly random action (`predict`'s epsilon branch and `_sample_action`'s warm-up) to
draw among the available ones. Everything else is SB3's DQN unchanged.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, ClassVar

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3 import DQN
from stable_baselines3.common.policies import BasePolicy
from stable_baselines3.dqn.policies import DQNPolicy, QNetwork

if TYPE_CHECKING:
    from stable_baselines3.common.noise import ActionNoise
    from stable_baselines3.common.type_aliases import PyTorchObs

MASKED_Q = -1e9
"""Q-value given to unavailable actions."""


def mask_of(observation: np.ndarray, n_actions: int) -> np.ndarray:
    """The availability mask at the end of an observation (or a batch of them)."""
    return np.asarray(observation)[..., -n_actions:] > 0.5


def _n_actions(space: spaces.Space) -> int:
    """The number of options of the high-level env's Discrete action space."""
    if not isinstance(space, spaces.Discrete):
        raise TypeError(f"masked DQN needs a Discrete action space, got {space}")
    return int(space.n)


def _box_observation(observation: object) -> np.ndarray:
    """The observation as the array the mask sits at the end of (the high-level env's is a Box)."""
    if not isinstance(observation, np.ndarray):
        raise TypeError(f"masked DQN needs array observations (a Box space), got {type(observation).__name__}")
    return observation


class MaskedQNetwork(QNetwork):
    """Q-network whose masked actions score MASKED_Q (all zeros where nothing is available,
    i.e. a final state, so a TD target never sees -1e9)."""

    def forward(self, obs: PyTorchObs) -> th.Tensor:
        if not isinstance(obs, th.Tensor):
            raise TypeError(f"masked DQN needs tensor observations (a Box space), got {type(obs).__name__}")
        q_values = super().forward(obs)
        mask = obs[..., -_n_actions(self.action_space) :] > 0.5
        masked = q_values.masked_fill(~mask, MASKED_Q)
        return th.where(mask.any(dim=-1, keepdim=True), masked, th.zeros_like(q_values))


class MaskedDQNPolicy(DQNPolicy):
    """DQNPolicy with `MaskedQNetwork` for both the online and the target network."""

    def make_q_net(self) -> MaskedQNetwork:
        net_args = self._update_features_extractor(self.net_args, features_extractor=None)
        return MaskedQNetwork(**net_args).to(self.device)


class MaskedDQN(DQN):
    """SB3 DQN over masked options; load and save as any SB3 model (`MaskedDQN.load`)."""

    policy_aliases: ClassVar[dict[str, type[BasePolicy]]] = {"MlpPolicy": MaskedDQNPolicy}

    def _random_available(self, observation: np.ndarray | dict[str, np.ndarray] | None) -> np.ndarray:
        mask = mask_of(_box_observation(observation), _n_actions(self.action_space))
        if mask.ndim == 1:
            return np.array(np.random.choice(np.flatnonzero(mask)) if mask.any() else 0)
        return np.array([np.random.choice(np.flatnonzero(m)) if m.any() else 0 for m in mask])

    def predict(
        self,
        observation: np.ndarray | dict[str, np.ndarray],
        state: tuple[np.ndarray, ...] | None = None,
        episode_start: np.ndarray | None = None,
        deterministic: bool = False,
    ) -> tuple[np.ndarray, tuple[np.ndarray, ...] | None]:
        if not deterministic and np.random.rand() < self.exploration_rate:
            return self._random_available(observation), state
        return self.policy.predict(observation, state, episode_start, deterministic)

    def _sample_action(
        self, learning_starts: int, action_noise: ActionNoise | None = None, n_envs: int = 1
    ) -> tuple[np.ndarray, np.ndarray]:
        if self.num_timesteps < learning_starts:
            action = self._random_available(self._last_obs)
            return action, action
        return super()._sample_action(learning_starts, action_noise, n_envs)


def q_function(policy: BasePolicy) -> Callable[[np.ndarray], np.ndarray]:
    """observation -> the (unmasked) Q-values of a DQN policy (`model.policy`, or
    `backends.learned.load_policy`), through a numpy copy of its Q-network when
    `backends.numpy_policy` can make one (every MlpPolicy), else through torch."""
    from wisemove_sumo.backends.numpy_policy import UnsupportedPolicy, q_network

    try:
        return q_network(policy)
    except UnsupportedPolicy:
        if not isinstance(policy, DQNPolicy):
            raise  # no Q-network at all, in numpy or in torch

        def torch_q(observation: np.ndarray) -> np.ndarray:
            with th.no_grad():
                return policy.q_net(th.as_tensor(observation[None], dtype=th.float32))[0].numpy()

        return torch_q
