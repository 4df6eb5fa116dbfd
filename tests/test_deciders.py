"""Who chooses the next option: the DQN's greedy masked choice, the graph's rules, or MCTS."""

from __future__ import annotations

import re

import pytest

from wisemove_sumo.backends.masked_dqn import MaskedDQN
from wisemove_sumo.deciders import DQNDecider, ManualDecider, MCTSDecider, make_decider
from wisemove_sumo.errors import ConfigError
from wisemove_sumo.hierarchy import HighLevelEnv, ManualPolicy
from wisemove_sumo.resources import DEFAULT_GRAPH, MANUAL_GRAPH


@pytest.fixture(scope="module")
def env():
    env = HighLevelEnv(DEFAULT_GRAPH)
    yield env
    env.close()


def test_the_dqn_decider_is_sb3s_greedy_masked_choice(env):
    dqn = MaskedDQN.load(env.graph.high_level_policy, device="cpu")
    decider = make_decider(env, "rl")
    assert isinstance(decider, DQNDecider)
    for seed in range(5):
        observation, info = env.reset(seed=seed)
        chosen = decider.decide(observation)
        assert info["action_mask"][chosen]
        assert chosen == int(dqn.predict(observation, deterministic=True)[0])


def test_the_manual_decider_follows_the_graphs_rules(env):
    decider = make_decider(env, "manual")
    assert isinstance(decider, ManualDecider)
    rules = ManualPolicy(env.graph)
    for seed in range(3):
        observation, _ = env.reset(seed=seed)
        assert decider.decide(observation) == rules.choose(env)


def test_the_graphs_own_mode_is_the_default_and_bad_modes_are_named():
    mcts_env = HighLevelEnv(DEFAULT_GRAPH)
    try:
        assert isinstance(make_decider(mcts_env, "mcts"), MCTSDecider)
        assert isinstance(make_decider(mcts_env), DQNDecider)  # default.json's mode is rl
        with pytest.raises(
            ConfigError, match=re.escape("Unknown high-level mode 'greedy'; choose rl, mcts or manual.")
        ):
            make_decider(mcts_env, "greedy")
    finally:
        mcts_env.close()
    manual = HighLevelEnv(MANUAL_GRAPH)
    try:
        with pytest.raises(ConfigError, match="mode 'rl' needs a high_level_policy"):
            make_decider(manual, "rl")
        assert isinstance(make_decider(manual), ManualDecider)  # manual.json's mode is manual
    finally:
        manual.close()


def test_every_mode_has_its_decider_and_the_cli_offers_every_mode(capsys):
    from wisemove_sumo.cli import build_parser
    from wisemove_sumo.deciders import DECIDERS
    from wisemove_sumo.hierarchy.modes import MODES

    assert list(DECIDERS) == list(MODES) == ["rl", "mcts", "manual"]
    assert [m.name for m in MODES.values() if m.plans] == ["mcts"]
    for command in (["evaluate", "full"], ["bench", "cluster"]):
        with pytest.raises(SystemExit):
            build_parser().parse_args([*command, "--mode", "greedy"])
        assert "invalid choice: 'greedy' (choose from 'rl', 'mcts', 'manual')" in capsys.readouterr().err
