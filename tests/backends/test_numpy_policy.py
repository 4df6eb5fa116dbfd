"""The numpy forward passes give SB3's own deterministic actions and Q-values."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
import stable_baselines3 as sb3
import torch as th
import torch.nn as nn
from stable_baselines3 import SAC, TD3

from wisemove_sumo.backends.learned import LearnedController, load_policy
from wisemove_sumo.backends.masked_dqn import MaskedDQN, q_function
from wisemove_sumo.backends.numpy_policy import NumpyMLP, UnsupportedPolicy, deterministic_actor, q_network
from wisemove_sumo.options import OPTIONS
from wisemove_sumo.resources import MODELS_DIR

MODELS = MODELS_DIR


def inputs(size: int, n: int = 200) -> np.ndarray:
    return np.random.default_rng(0).uniform(-1.5, 1.5, (n, size)).astype(np.float32)


def sb3_actions(model, x: np.ndarray) -> np.ndarray:
    with th.no_grad():
        return model.policy._predict(th.as_tensor(x), deterministic=True).numpy()


def sb3_load(path):
    """The whole SB3 model, loaded by the algorithm that owns its policy class (DDPG's is TD3's)."""
    algorithm = LearnedController(path).policy.__class__.__module__.split(".")[1].upper()
    return getattr(sb3, algorithm).load(path, device="cpu")


@pytest.mark.parametrize("option", sorted(OPTIONS))
def test_shipped_option_policies_act_as_sb3_does(option):
    path = MODELS / "options" / f"{option}.zip"
    controller = LearnedController(path)
    assert controller._actor is not None
    x = inputs(controller.policy.observation_space.shape[0])
    ours = np.array([controller.act(row, None) for row in x])
    np.testing.assert_allclose(ours, sb3_actions(sb3_load(path), x), atol=1e-5)
    np.testing.assert_allclose(controller._actor(x), ours, atol=1e-5)  # a batch gives the same rows


def test_sac_actor_is_the_squashed_mean():
    model = SAC("MlpPolicy", gym.make("Pendulum-v1"), policy_kwargs={"net_arch": [32, 32]}, seed=0)
    x = inputs(3)
    np.testing.assert_allclose(deterministic_actor(model.policy)(x), sb3_actions(model, x), atol=1e-5)


def test_unsupported_policies_fall_back_to_sb3():
    model = SAC("MlpPolicy", gym.make("Pendulum-v1"), use_sde=True, seed=0)
    with pytest.raises(UnsupportedPolicy, match="gSDE"):
        deterministic_actor(model.policy)
    controller = LearnedController(model)
    assert controller._actor is None
    x = inputs(3, 5)
    np.testing.assert_allclose(np.array([controller.act(row, None) for row in x]), sb3_actions(model, x), atol=1e-6)


def test_layers_without_a_numpy_version_are_refused():
    with pytest.raises(UnsupportedPolicy, match="LayerNorm"):
        NumpyMLP.from_modules(nn.Sequential(nn.Linear(3, 4), nn.LayerNorm(4)))
    with pytest.raises(UnsupportedPolicy, match="follow a Linear"):
        NumpyMLP.from_modules(nn.ReLU())
    with pytest.raises(UnsupportedPolicy, match="only DQN"):
        q_network(TD3("MlpPolicy", gym.make("Pendulum-v1")).policy)


def test_high_level_q_values_and_greedy_choice_match_the_masked_dqn():
    model = MaskedDQN.load(MODELS / "high_level.zip", device="cpu")
    n = int(model.action_space.n)
    x = inputs(model.observation_space.shape[0], 300)
    x[:, -n:] = np.random.default_rng(1).random((len(x), n)) < 0.6  # random availability masks
    x = x[x[:, -n:].any(axis=1)]
    with th.no_grad():
        unmasked = model.q_net.q_net(model.q_net.extract_features(th.as_tensor(x), model.q_net.features_extractor))
    q = q_function(model.policy)
    np.testing.assert_allclose(q(x), unmasked.numpy(), rtol=1e-5, atol=1e-4)
    np.testing.assert_array_equal(q_function(load_policy(MODELS / "high_level.zip"))(x), q(x))  # policy only
    greedy = [int(np.argmax(np.where(row[-n:] > 0.5, q(row), -np.inf))) for row in x]
    assert greedy == [int(model.predict(row, deterministic=True)[0]) for row in x]
