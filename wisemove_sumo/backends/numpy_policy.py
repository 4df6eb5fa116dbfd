"""Numpy forward passes of SB3's MLP policies, for inference inside the simulation loop.

Why: a torch forward of a 9-128-128-2 MLP costs ~0.15 ms a call, nearly all of it dispatch
overhead, which is more than a world step; the same layers in numpy cost ~10 us. The low-level
policy runs every step of every option, in the high-level env, its training and MCTS, so this is
the largest single saving there (see `python scripts/bench.py inference`).

The functions copy the weights once: rebuild after the model trains further. A policy built from
anything but Flatten/Linear/ReLU/Tanh layers (a custom extractor, SAC with gSDE) raises
`UnsupportedPolicy`; callers then keep SB3's own forward pass.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # torch and SB3 are imported where used, to keep them out of a process's start
    from stable_baselines3.common.policies import BasePolicy
    from stable_baselines3.common.torch_layers import BaseFeaturesExtractor
    from torch import nn


class UnsupportedPolicy(TypeError):
    """The policy has a layer or a feature this module does not reproduce."""


class NumpyMLP:
    """A stack of affine layers with ReLU/Tanh activations, evaluated in float32 like torch."""

    def __init__(self, layers: list[tuple[np.ndarray, np.ndarray, str | None]]):
        self.layers = layers
        """(weight transposed to in x out, bias, activation after it) per affine layer."""

    @classmethod
    def from_modules(cls, *modules: nn.Module) -> NumpyMLP:
        """Reads torch modules (Sequential containers are unrolled) applied one after the other."""
        import torch.nn as nn

        layers: list[tuple[np.ndarray, np.ndarray, str | None]] = []
        flat: list[nn.Module] = []
        for module in modules:
            flat.extend(module if isinstance(module, nn.Sequential) else [module])
        for module in flat:
            if isinstance(module, nn.Linear):
                weight = module.weight.detach().cpu().numpy().astype(np.float32).T.copy()
                bias = (
                    module.bias.detach().cpu().numpy().astype(np.float32)
                    if module.bias is not None
                    else np.zeros(weight.shape[1], np.float32)
                )
                layers.append((weight, bias, None))
            elif isinstance(module, (nn.ReLU, nn.Tanh)):
                if not layers or layers[-1][2] is not None:
                    raise UnsupportedPolicy(f"{type(module).__name__} must follow a Linear layer")
                weight, bias, _ = layers[-1]
                layers[-1] = (weight, bias, "relu" if isinstance(module, nn.ReLU) else "tanh")
            elif not isinstance(module, (nn.Flatten, nn.Identity)):
                raise UnsupportedPolicy(f"layer {type(module).__name__} has no numpy version here")
        if not layers:
            raise UnsupportedPolicy("the policy has no Linear layer")
        return cls(layers)

    def __call__(self, x: np.ndarray) -> np.ndarray:
        """The output for one input vector (or a batch of rows)."""
        h = np.asarray(x, dtype=np.float32)
        for weight, bias, activation in self.layers:
            h = h @ weight
            h += bias
            if activation == "relu":
                np.maximum(h, 0.0, out=h)
            elif activation == "tanh":
                np.tanh(h, out=h)
        return h


def _flatten_extractor(extractor: BaseFeaturesExtractor) -> nn.Flatten:
    from stable_baselines3.common.torch_layers import FlattenExtractor

    if not isinstance(extractor, FlattenExtractor):
        raise UnsupportedPolicy(f"features extractor {type(extractor).__name__} (only FlattenExtractor)")
    return extractor.flatten


def deterministic_actor(policy: BasePolicy) -> NumpyMLP:
    """The deterministic action of a TD3/DDPG or SAC policy (`policy._predict(obs, True)`)."""
    import torch.nn as nn
    from stable_baselines3.sac.policies import SACPolicy
    from stable_baselines3.td3.policies import TD3Policy

    if isinstance(policy, TD3Policy):
        return NumpyMLP.from_modules(_flatten_extractor(policy.actor.features_extractor), policy.actor.mu)
    if isinstance(policy, SACPolicy):
        if policy.actor.use_sde:
            raise UnsupportedPolicy("SAC with gSDE")
        # SAC's deterministic action is the squashed mean: tanh(mu(latent_pi(x))).
        return NumpyMLP.from_modules(
            _flatten_extractor(policy.actor.features_extractor), policy.actor.latent_pi, policy.actor.mu, nn.Tanh()
        )
    raise UnsupportedPolicy(f"{type(policy).__name__} (only TD3/DDPG and SAC actors)")


def q_network(policy: BasePolicy) -> NumpyMLP:
    """The Q-values of a DQN policy (before any masking)."""
    from stable_baselines3.dqn.policies import DQNPolicy

    if not isinstance(policy, DQNPolicy):
        raise UnsupportedPolicy(f"{type(policy).__name__} (only DQN policies)")
    return NumpyMLP.from_modules(_flatten_extractor(policy.q_net.features_extractor), policy.q_net.q_net)


__all__ = ["NumpyMLP", "UnsupportedPolicy", "deterministic_actor", "q_network"]
