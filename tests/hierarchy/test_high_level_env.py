"""The high-level env and masked DQN: unavailable options are never run nor chosen; manual mode."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from wisemove_sumo.backends.masked_dqn import MaskedDQN, mask_of
from wisemove_sumo.hierarchy.graph import graph_from_mapping, graph_to_mapping, load_graph
from wisemove_sumo.hierarchy.high_level_env import HighLevelEnv
from wisemove_sumo.hierarchy.manual import ManualPolicy

MANUAL = str(Path(__file__).resolve().parents[2] / "configs" / "manual.json")
SUITE = Path(__file__).resolve().parents[2] / "configs" / "suite.json"


@pytest.fixture
def env(world):
    e = HighLevelEnv(MANUAL, world=world)
    yield e
    e.close()


def test_passes_the_env_checker(env):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        check_env(env)


def test_the_mask_is_at_the_end_of_the_observation_and_in_info(env):
    obs, info = env.reset(seed=1, options={"scenario": {"ego": {"s": -2.0, "speed": 0.0}, "npcs": []}})
    mask = info["action_mask"]
    np.testing.assert_array_equal(mask_of(obs, 5), mask)
    assert mask.tolist() == [False, False, True, False, False]  # only Wait: stopped at the line


def test_an_unavailable_option_is_never_run(env):
    env.reset(seed=1, options={"scenario": {"ego": {"s": -2.0, "speed": 0.0}, "npcs": []}})
    steps = env.world.step_count
    for attempt in range(1, 11):
        _, reward, terminated, truncated, info = env.step(1)  # Stop, masked
        assert info["invalid_action"] and not terminated and reward < 0
        assert truncated == (attempt == 10)
    assert env.world.step_count == steps


def test_masked_dqn_never_picks_an_unavailable_option_greedy_or_exploring(env):
    model = MaskedDQN(
        "MlpPolicy",
        env,
        learning_starts=30,
        buffer_size=2000,
        exploration_initial_eps=1.0,
        exploration_final_eps=0.5,
        seed=0,
        device="cpu",
    )
    chosen = []
    step = env.step
    env.step = lambda a: (chosen.append(bool(env.action_mask()[int(a)])), step(a))[1]
    model.learn(120)
    assert chosen and all(chosen), "exploration picked a masked option"
    rng = np.random.default_rng(0)
    for _ in range(200):
        obs = rng.uniform(-1, 1, env.observation_space.shape).astype(np.float32)
        mask = rng.random(5) < 0.4
        mask[rng.integers(5)] = True
        obs[-5:] = mask
        for deterministic in (True, False):
            action, _ = model.predict(obs, deterministic=deterministic)
            assert mask[int(action)]
    batch = np.stack([obs, obs])
    assert all(mask[int(a)] for a in model.predict(batch, deterministic=False)[0])


def test_manual_mode_takes_the_expected_option_sequence(env):
    policy = ManualPolicy(env.graph)
    env.reset(seed=0, options={"scenario": {"ego": {"lane": 0, "s": -60.0, "speed": 8.0}, "npcs": []}})
    taken = []
    while True:
        action = policy.choose(env)
        _, _, terminated, truncated, info = env.step(action)
        taken.append(info["option"])
        if terminated or truncated:
            break
    assert info["outcome"] == "success"
    first = [a for i, a in enumerate(taken) if i == 0 or taken[i - 1] != a]
    assert first[:3] == ["keep", "stop", "wait"] and set(first[3:]) <= {"keep"}


def test_manual_mode_follows_a_leader_first(env):
    policy = ManualPolicy(env.graph)
    env.reset(
        seed=0,
        options={
            "scenario": {
                "ego": {"lane": 1, "s": -60.0, "speed": 6.0},
                "npcs": [{"route": "h", "lane": 1, "s": -40.0, "speed": 5.0}],
            }
        },
    )
    action = policy.choose(env)
    assert env.graph.aliases[action] == "follow"


class Coasting:
    """A Stop policy that creeps at its worst: it never brakes the last of the speed away."""

    def act(self, features, world):
        return np.zeros(2, np.float32)


@pytest.mark.parametrize("hold", [True, False])
def test_a_hold_node_finishes_its_options_stop_and_a_plain_node_leaves_the_policy_alone(world, hold):
    """The suite graph holds its Stop (configs/suite.json); the same graph without "hold" does not."""
    data = graph_to_mapping(load_graph(SUITE))
    data["nodes"]["stop"]["hold"] = hold
    env = HighLevelEnv(graph_from_mapping(data), world=world)
    stop = env.graph.aliases.index("stop")
    env.controllers[stop] = Coasting()
    env.reset(seed=1, options={"scenario": {"ego": {"s": -4.0, "speed": 0.3}, "npcs": []}})
    _, _, _, _, info = env.step(stop)
    if hold:  # braked to a stand in the region within a step or two
        assert info["termination"] == "goal" and env.world.step_count <= 2 and env.world.ego_view.s < 0.0
    else:  # coasted over the line: Stop's no-overshoot property ends it
        assert info["termination"] != "goal" and env.world.ego_view.s > 0.0
