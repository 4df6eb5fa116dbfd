"""Low-level training in a scenario of the suite: the run records its world and resumes only in it."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from wisemove_sumo.errors import ConfigError
from wisemove_sumo.training import LowLevelRun, train_low_level
from wisemove_sumo.training.low_level import default_run_dir
from wisemove_sumo.world import load_scenario


@pytest.mark.slow
def test_a_run_trains_in_its_scenario_and_refuses_to_resume_in_another(tmp_path):
    dense = load_scenario("dense").config
    run = LowLevelRun(option="KeepLane", steps=60, eval_episodes=1, validation_every=0, checkpoint_every=30)
    train_low_level(run, tmp_path / "run", progress_bar=False, world=dense)
    recorded = json.loads((tmp_path / "run" / "config.json").read_text())["world"]
    assert recorded["name"] == "dense" and recorded["arrivals"] and recorded["npc_count"] == list(dense.npc_count)
    with pytest.raises(ConfigError, match="holds a run with other settings"):
        train_low_level(run, tmp_path / "run", resume=True, progress_bar=False)  # the paper's world


@pytest.mark.slow
def test_the_command_puts_a_scenarios_runs_in_a_folder_of_its_own(tmp_path):
    args = ["low-level", "--option", "Stop", "--steps", "40", "--eval-episodes", "0", "--validation-every", "0"]
    subprocess.run(
        [sys.executable, "-m", "wisemove_sumo", "train", *args, "--scenario", "mixed", "--no-progress-bar"],
        cwd=tmp_path,
        check=True,
        capture_output=True,
    )
    run_dir = default_run_dir(LowLevelRun(option="Stop"), tmp_path / "runs/mixed")
    world = json.loads((run_dir / "config.json").read_text())["world"]
    assert world["name"] == "mixed"


@pytest.mark.slow
def test_a_high_level_run_tests_in_the_world_it_trained_in(tmp_path):
    from wisemove_sumo.resources import MANUAL_GRAPH
    from wisemove_sumo.training import HighLevelRun, train_high_level

    run = HighLevelRun(steps=20, graph=str(MANUAL_GRAPH), eval_episodes=2, checkpoint_every=10)
    summary = train_high_level(run, tmp_path / "high", progress_bar=False, world=load_scenario("rush").config)
    recorded = json.loads((tmp_path / "high" / "config.json").read_text())["world"]
    assert recorded["name"] == "rush"
    assert summary["evaluation"]["episodes"] == 2 and summary["evaluation"]["scenario"] == "rush"


def test_an_option_env_on_a_mix_runs_each_episode_in_one_of_its_worlds_the_same_for_a_seed():
    from wisemove_sumo.options.option_env import OptionEnv
    from wisemove_sumo.world import load_worlds

    mix = load_worlds(["paper", "two-way-stop"])
    runs = []
    for _ in range(2):
        env = OptionEnv("KeepLane", config=mix)
        env.reset(seed=3)
        episodes = []
        for _ in range(8):
            obs, _ = env.reset()
            obs, *_ = env.step(np.array([0.5, 0.0], np.float32))
            episodes.append((env.world.config.name, env.world.intersection.junction_type, obs.tolist()))
        env.close()
        runs.append(episodes)
    assert runs[0] == runs[1]  # the same seed: the same worlds, the same episodes
    assert {(name, kind) for name, kind, _ in runs[0]} == {("paper", "allway_stop"), ("two-way-stop", "priority_stop")}
    with pytest.raises(ConfigError, match="a WorldMix or a scenario, not both"):
        OptionEnv("KeepLane", config=mix, scenario="dense")
    from wisemove_sumo.hierarchy import HighLevelEnv

    with pytest.raises(ConfigError, match="a WorldMix or a world, not both"):
        HighLevelEnv(config=mix, world=env.world)


@pytest.mark.slow
def test_the_command_trains_options_and_the_dqn_on_several_scenarios(tmp_path):
    args = ["low-level", "--option", "KeepLane", "--steps", "40", "--eval-episodes", "2", "--validation-every", "0"]
    command = [sys.executable, "-m", "wisemove_sumo", "train", *args, "--scenario", "dense", "two-way-stop"]
    out = subprocess.run([*command, "--no-progress-bar"], cwd=tmp_path, check=True, capture_output=True, text=True)
    run_dir = default_run_dir(LowLevelRun(option="KeepLane"), tmp_path / "runs/dense+two-way-stop")
    lines = out.stdout.splitlines()  # a short summary; the episodes' details are in the run folder
    assert len(lines) == 4 and lines[0] == f"run folder: {run_dir.relative_to(tmp_path)}", out.stdout
    assert lines[1].startswith("trained to 40 steps in ") and lines[2].startswith("test episodes: success ")
    assert lines[3] == f"details: {(run_dir / 'evaluation.json').relative_to(tmp_path)}" and "{" not in out.stdout
    world = json.loads((run_dir / "config.json").read_text())["world"]
    assert [w["name"] for w in world["mix"]] == ["dense", "two-way-stop"]
    assert json.loads((run_dir / "evaluation.json").read_text())["evaluation"]["episodes"] == 2
    from wisemove_sumo.resources import MANUAL_GRAPH
    from wisemove_sumo.training import HighLevelRun, train_high_level
    from wisemove_sumo.world import load_worlds

    high = HighLevelRun(steps=20, graph=str(MANUAL_GRAPH), eval_episodes=8, checkpoint_every=10)
    mix = load_worlds(["paper", "two-way-stop"])
    summary = train_high_level(high, tmp_path / "high", progress_bar=False, world=mix)
    recorded = json.loads((tmp_path / "high" / "config.json").read_text())["world"]
    assert [w["name"] for w in recorded["mix"]] == ["paper", "two-way-stop"]
    assert summary["evaluation"]["episodes"] == 8 and summary["evaluation"]["scenario"] == ["paper", "two-way-stop"]
