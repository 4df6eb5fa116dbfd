"""scripts/ship.py: a trained run's model goes into models/ (or a second set's folder) with its provenance."""

from __future__ import annotations

import hashlib
import importlib.util
import json
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def ship_module():
    spec = importlib.util.spec_from_file_location("ship", ROOT / "scripts" / "ship.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def finished_run(folder: Path, option: str | None) -> Path:
    folder.mkdir(parents=True)
    run = {"option": option} if option else {"steps": 10}
    provenance = {"command": "train it", "commit": "c" * 40, "versions": {"torch": "2.13.0"}}
    (folder / "config.json").write_text(json.dumps({"run": run, "provenance": provenance, "hyperparameters": {}}))
    episodes = {"episodes": 1, "success": 100.0, "episodes_detail": [{"seed": 1}]}
    (folder / "evaluation.json").write_text(json.dumps({"steps": 10, "wall_time_s": 1.0, "evaluation": episodes}))
    (folder / "model.zip").write_bytes(option.encode() if option else b"dqn")
    return folder


def test_models_ship_into_their_set_with_provenance_and_the_manifest_keeps_both_sets(tmp_path):
    ship = ship_module().ship
    models = tmp_path / "models"
    ship("option", finished_run(tmp_path / "stop", "Stop"), models=models)
    ship("option", finished_run(tmp_path / "suite-stop", "Stop"), "suite", models=models)
    entry = ship("high-level", finished_run(tmp_path / "suite-dqn", None), "suite", models=models)
    manifest = json.loads((models / "MANIFEST.json").read_text())
    assert list(manifest) == ["options/Stop", "suite/high_level", "suite/options/Stop"]
    assert manifest["suite/options/Stop"]["file"] == "models/suite/options/Stop.zip"
    assert (models / "suite" / "high_level.zip").read_bytes() == b"dqn" and entry["commit"] == "c" * 40
    assert entry["sha256"] == hashlib.sha256(b"dqn").hexdigest()
    assert "episodes_detail" not in entry["evaluation"] and entry["evaluation"]["success"] == 100.0
    with pytest.raises(FileNotFoundError, match="a finished training run"):
        ship("option", tmp_path / "nowhere", models=models)


def test_a_dqn_trained_on_a_junction_pool_ships_with_the_pool_and_its_graph(tmp_path):
    ship = ship_module().ship
    run_dir = finished_run(tmp_path / "general-dqn", None)
    graph = {"extends": "general-manual", "mode": "rl", "observation": "general"}
    (tmp_path / "train.json").write_text(json.dumps(graph))
    config = json.loads((run_dir / "config.json").read_text())
    config["run"]["graph"] = str(tmp_path / "train.json")
    config["world"] = {"mix": [], "label": "junction-suite:100000-100199"}
    (run_dir / "config.json").write_text(json.dumps(config))
    entry = ship("high-level", run_dir, "general", models=tmp_path / "models")
    assert entry["world"] == "junction-suite:100000-100199" and entry["graph"] == graph
    assert "world" not in ship("option", finished_run(tmp_path / "stop", "Stop"), models=tmp_path / "models")
