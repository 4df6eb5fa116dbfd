"""The procedural training source: a seeded pool of generated junctions, on real SUMO and netconvert."""

from __future__ import annotations

import dataclasses
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from wisemove_sumo.cli.train import training_worlds
from wisemove_sumo.errors import ConfigError
from wisemove_sumo.hierarchy import HighLevelEnv
from wisemove_sumo.training import HighLevelHyperparameters, HighLevelRun, train_high_level
from wisemove_sumo.world.junction_pool import junction_pool, parse_pool

SEEDS = range(100_000, 100_003)
GENERAL_TRAINING_GRAPH = {"extends": "general-manual", "mode": "rl", "observation": "general"}
DRAW = """
import hashlib, json, sys
from pathlib import Path
from wisemove_sumo.world.junction_pool import junction_pool
mix = junction_pool(range(100_000, 100_003))
digest = lambda w: hashlib.sha256(Path(w.net_file).read_bytes()).hexdigest()
json.dump([[w.name, w.ego_route, digest(w)] for w in mix.worlds], sys.stdout)
"""


def drawn(mix):
    import hashlib

    return [[w.name, list(w.ego_route), hashlib.sha256(Path(w.net_file).read_bytes()).hexdigest()] for w in mix.worlds]


def test_the_pool_draws_the_same_junctions_for_the_same_seeds_in_a_fresh_process():
    here = drawn(junction_pool(SEEDS))
    assert [name.split("-")[1] for name, _, _ in here] == ["100000", "100001", "100002"]
    assert len({digest for _, _, digest in here}) == 3  # three different junctions
    env = {**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parents[2])}
    fresh = subprocess.run([sys.executable, "-c", DRAW], capture_output=True, text=True, check=True, env=env)
    assert json.loads(fresh.stdout) == here


@pytest.mark.parametrize(
    ("seeds", "message"),
    [
        (range(100, 130), "Suite seeds 100-119 are the general rules' development seeds"),
        (range(1990, 2001), "Suite seeds 2000-2000 are the general rules' held out seeds"),
        (range(100_000, 100_001), "at least two seeds"),
    ],
)
def test_reserved_seeds_and_a_pool_of_one_are_refused(seeds, message):
    with pytest.raises(ConfigError, match=message):
        junction_pool(seeds)


def test_a_pool_is_named_by_its_first_and_last_seed():
    assert parse_pool("junction-suite:100000-100199") == range(100_000, 100_200)
    assert parse_pool("paper") is None
    with pytest.raises(ConfigError, match="junction-suite:<first>-<last>"):
        parse_pool("junction-suite:100000")
    with pytest.raises(ConfigError, match="below the first"):
        parse_pool("junction-suite:5-4")
    with pytest.raises(ConfigError, match="the only --scenario"):
        training_worlds(["paper", "junction-suite:100000-100002"])
    assert training_worlds(["junction-suite:100000-100002"]).name == "junction-suite:100000-100002"


def test_the_general_observation_feeds_the_dqn_at_every_drawn_junction(tmp_path):
    graph = tmp_path / "general-train.json"
    graph.write_text(json.dumps(GENERAL_TRAINING_GRAPH))
    env = HighLevelEnv(graph, config=junction_pool(SEEDS))
    try:
        assert env.observation_space.shape == (164 + 2 * 5,)
        seen = set()
        obs, info = env.reset(seed=3)
        for _ in range(40):
            assert obs.shape == env.observation_space.shape and env.observation_space.contains(obs)
            assert np.array_equal(obs[-5:], info["action_mask"].astype(np.float32))  # the mask stays last
            seen.add(env.world.config.name)
            obs, _, terminated, truncated, info = env.step(int(np.flatnonzero(info["action_mask"])[0]))
            if terminated or truncated:
                obs, info = env.reset()
        assert len(seen) >= 2  # episodes in more than one junction
    finally:
        env.close()


def test_a_training_on_the_pool_records_its_seeds_and_its_model_reads_the_general_observation(tmp_path):
    from wisemove_sumo.backends.masked_dqn import MaskedDQN

    graph = tmp_path / "general-train.json"
    graph.write_text(json.dumps(GENERAL_TRAINING_GRAPH))
    run = HighLevelRun(steps=60, graph=str(graph), checkpoint_every=30, eval_episodes=2, eval_seed=7)
    hp = HighLevelHyperparameters(learning_starts=20, batch_size=8, target_update_interval=20)
    summary = train_high_level(run, tmp_path / "run", progress_bar=False, hp=hp, world=junction_pool(SEEDS))
    config = json.loads((tmp_path / "run" / "config.json").read_text())
    assert config["world"]["label"] == "junction-suite:100000-100002"
    assert [w["name"].split("-")[1] for w in config["world"]["mix"]] == ["100000", "100001", "100002"]
    assert summary["evaluation"]["episodes"] == 2
    model = MaskedDQN.load(tmp_path / "run" / "model.zip", device="cpu")
    assert model.observation_space.shape == (174,)


def test_a_resume_with_nothing_left_to_learn_keeps_the_finished_model(tmp_path):
    """The last checkpoint precedes its step's gradient update: re-saving it would replace the
    finished model by another (what happened when the general set's test episodes were added)."""
    graph = tmp_path / "general-train.json"
    graph.write_text(json.dumps(GENERAL_TRAINING_GRAPH))
    run = HighLevelRun(steps=60, graph=str(graph), checkpoint_every=30, eval_episodes=0)
    hp = HighLevelHyperparameters(learning_starts=20, batch_size=8, target_update_interval=20)
    world = junction_pool(SEEDS)
    train_high_level(run, tmp_path / "run", progress_bar=False, hp=hp, world=world)
    finished = (tmp_path / "run" / "model.zip").read_bytes()
    again = dataclasses.replace(run, eval_episodes=1)
    summary = train_high_level(again, tmp_path / "run", resume=True, progress_bar=False, hp=hp, world=world)
    assert summary["resumed_from"] == 60 and summary["evaluation"]["episodes"] == 1
    assert (tmp_path / "run" / "model.zip").read_bytes() == finished
