"""Run folders: which checkpoint a resume continues, and which folders it refuses."""

from __future__ import annotations

import json
from dataclasses import dataclass

import pytest

from wisemove_sumo.errors import ConfigError
from wisemove_sumo.json_config import check_positive
from wisemove_sumo.training.runs import latest_checkpoint, prepare_run_dir


def checkpoint(run_dir, steps, *, buffer=True):
    folder = run_dir / "checkpoints"
    folder.mkdir(parents=True, exist_ok=True)
    (folder / f"model_{steps}_steps.zip").write_bytes(b"model")
    if buffer:
        (folder / f"model_replay_buffer_{steps}_steps.pkl").write_bytes(b"buffer")


def test_the_newest_checkpoint_with_its_replay_buffer_is_resumed(tmp_path):
    assert latest_checkpoint(tmp_path) is None
    checkpoint(tmp_path, 900)
    checkpoint(tmp_path, 10_000)
    checkpoint(tmp_path, 20_000, buffer=False)  # interrupted while writing its buffer: not complete
    model, buffer, steps = latest_checkpoint(tmp_path)
    assert (model.name, buffer.name, steps) == ("model_10000_steps.zip", "model_replay_buffer_10000_steps.pkl", 10_000)


def test_a_run_folder_keeps_its_first_provenance_and_lists_resumes(tmp_path):
    recorded = {"run": {"option": "Stop", "steps": 100}, "hyperparameters": {"tau": 0.005}, "world": None}
    prepare_run_dir(tmp_path, recorded, resume=False)
    first = json.loads((tmp_path / "config.json").read_text())
    longer = {**recorded, "run": {"option": "Stop", "steps": 200}}  # a budget may grow on resume
    prepare_run_dir(tmp_path, longer, resume=True)
    second = json.loads((tmp_path / "config.json").read_text())
    assert second["provenance"] == first["provenance"] and len(second["resumes"]) == 1
    assert second["run"]["steps"] == 200


def test_a_folder_with_other_settings_or_nothing_to_resume_is_refused(tmp_path):
    prepare_run_dir(tmp_path / "a", {"run": {"option": "Stop"}, "hyperparameters": {}, "world": None}, resume=False)
    with pytest.raises(ConfigError, match="holds a run with other settings"):
        prepare_run_dir(tmp_path / "a", {"run": {"option": "Wait"}, "hyperparameters": {}, "world": None}, resume=True)
    with pytest.raises(ConfigError, match="Nothing to resume in"):
        prepare_run_dir(tmp_path / "b", {"run": {}, "hyperparameters": {}, "world": None}, resume=True)


def test_check_positive_names_the_first_bad_field():
    @dataclass
    class Budget:
        steps: int
        n_envs: int

    check_positive(Budget(1, 2), "steps", "n_envs")
    with pytest.raises(ConfigError, match=r"^n_envs must be at least 1, got 0\.$"):
        check_positive(Budget(5, 0), "steps", "n_envs")


def test_a_run_made_before_the_network_moved_still_resumes(tmp_path):
    """Runs made before networks/ moved out of the package recorded .../wisemove_sumo/networks/... paths."""
    from wisemove_sumo.json_config import to_mapping
    from wisemove_sumo.world import WorldConfig

    world = to_mapping(WorldConfig())
    old_world = {
        **world,
        "net_file": "/old/checkout/wisemove_sumo/networks/intersection.net.xml",
        "route_file": "/old/checkout/wisemove_sumo/networks/routes.rou.xml",
    }
    recorded = {"run": {"option": "Stop"}, "hyperparameters": {}, "world": world}
    prepare_run_dir(tmp_path, {**recorded, "world": old_world}, resume=False)
    prepare_run_dir(tmp_path, recorded, resume=True)  # accepted: the same network by name
    other = {**world, "timeout": 30.0}
    with pytest.raises(ConfigError, match="holds a run with other settings"):
        prepare_run_dir(tmp_path, {**recorded, "world": other}, resume=True)


def test_a_run_made_before_scenarios_named_their_junction_and_movement_still_resumes(tmp_path):
    """The paper's file now names junction "C" and ego_route [W2C, C2E]: what the defaults resolve to."""
    from wisemove_sumo.json_config import to_mapping
    from wisemove_sumo.world import load_scenario

    named = to_mapping(load_scenario("paper").config)
    old_world = {k: v for k, v in named.items() if k not in ("junction", "ego_route", "goal_distance")}
    recorded = {"run": {"option": "Stop"}, "hyperparameters": {}, "world": named}
    prepare_run_dir(tmp_path, {**recorded, "world": old_world}, resume=False)
    prepare_run_dir(tmp_path, recorded, resume=True)  # accepted: the same junction and movement
    prepare_run_dir(tmp_path, {**recorded, "world": {**named, "ego_route": ["W2C", "straight"]}}, resume=True)
    with pytest.raises(ConfigError, match="holds a run with other settings"):
        prepare_run_dir(tmp_path, {**recorded, "world": {**named, "ego_route": ["N2C", "C2S"]}}, resume=True)
