"""`wisemove_sumo/Intersection-v0` as gymnasium expects (Gymnasium tests/envs/test_envs.py style)."""

from __future__ import annotations

import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import wisemove_sumo  # noqa: F401  (registers the ids)
from wisemove_sumo.envs import INTERSECTION_ID
from wisemove_sumo.errors import ConfigError

# Raw physical bounds are the paper's action space; unbounded features are the paper's observation.
KNOWN_WARNINGS = ("symmetric and normalized", "minimum value is -infinity", "maximum value is infinity")


@pytest.fixture
def env():
    e = gym.make(INTERSECTION_ID, render_mode="rgb_array")
    yield e
    e.close()


def test_passes_the_gymnasium_env_checker_with_no_unexpected_warning(env):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env.unwrapped)
    unexpected = [str(w.message) for w in caught if not any(k in str(w.message) for k in KNOWN_WARNINGS)]
    assert not unexpected


def test_two_envs_seeded_alike_step_identically():
    first, second = gym.make(INTERSECTION_ID), gym.make(INTERSECTION_ID)
    try:
        obs_a, _ = first.reset(seed=7)
        obs_b, _ = second.reset(seed=7)
        np.testing.assert_array_equal(obs_a, obs_b)
        rng = np.random.default_rng(0)
        for step in range(60):
            action = rng.uniform(first.action_space.low, first.action_space.high).astype(np.float32)
            a, b = first.step(action), second.step(action)
            np.testing.assert_array_equal(a[0], b[0], err_msg=f"observations differ at step {step}")
            assert a[1:] == b[1:], f"reward/termination/info differ at step {step}"
            if a[2] or a[3]:
                break
    finally:
        first.close()
        second.close()


def test_render_is_a_top_down_rgb_picture_with_the_ego_in_red(env):
    env.reset(seed=0, options={"scenario": {"ego": {"lane": 0, "s": -30.0, "speed": 0.0}, "npcs": []}})
    frame = env.render()
    assert frame.shape == (400, 400, 3) and frame.dtype == np.uint8
    red = (frame[..., 0] > 200) & (frame[..., 1] < 60) & (frame[..., 2] < 60)
    rows, cols = np.nonzero(red)
    assert red.sum() > 10
    # The ego's front is at x = -33.5, y = -1.75: left of the centre, just below the middle row.
    assert cols.mean() < 200 - 0.25 * 200 and abs(rows.mean() - (200 + 1.75 * 2.5)) < 3


def test_rewards_end_with_the_terminal_reward(env):
    env.reset(seed=0, options={"scenario": {"ego": {"lane": 0, "s": 63.0, "speed": 5.0}, "npcs": []}})
    _, r1, terminated, _, info = env.step(np.zeros(2, dtype=np.float32))
    assert not terminated and r1 < 0
    _, r2, terminated, _, info = env.step(np.zeros(2, dtype=np.float32))
    assert terminated and info["outcome"] == "success" and r2 > 100


def test_bad_config_is_rejected_by_name():
    with pytest.raises(ConfigError, match="unknown key 'timeot'"):
        gym.make(INTERSECTION_ID, config={"timeot": 10})


def test_a_scenario_by_name_sets_up_the_world_and_names_it():
    env = gym.make(INTERSECTION_ID, scenario="dense")
    try:
        world = env.unwrapped.world
        assert world.scenario_name == "dense" and world.config.arrivals
        env.reset(seed=2)
        assert len(world.npc_views) >= 4
        for _ in range(60):
            _, _, terminated, truncated, _ = env.step(np.zeros(2, dtype=np.float32))
            if terminated or truncated:
                break
        assert world.arrival_count > 0
    finally:
        env.close()


def test_option_env_takes_a_scenario_too():
    env = gym.make("wisemove_sumo/Option-v0", option="Stop", scenario="dense")
    try:
        env.reset(seed=0)
        assert env.unwrapped.world.scenario_name == "dense"
    finally:
        env.close()


def test_config_and_scenario_together_are_a_clear_error():
    with pytest.raises(ConfigError, match="either config or scenario"):
        gym.make(INTERSECTION_ID, config={"timeout": 10.0}, scenario="dense")
    with pytest.raises(ConfigError, match="Did you mean 'rush'"):
        gym.make(INTERSECTION_ID, scenario="rushh")
