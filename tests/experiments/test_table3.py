"""Table 3's trial folders keep trials of different setups and models apart."""

from __future__ import annotations

import json
import shutil

from wisemove_sumo.experiments.table3 import trials_folder
from wisemove_sumo.resources import DEFAULT_GRAPH, MODELS_DIR


def test_trial_folders_name_the_budget_and_the_models_they_run(tmp_path):
    graph = tmp_path / "graph.json"
    data = json.loads(DEFAULT_GRAPH.read_text())
    models = tmp_path / "models"
    shutil.copytree(MODELS_DIR, models)
    data["nodes"] = {
        alias: {**spec, "policy": str(models / "options" / f"{spec['option']}.zip")}
        for alias, spec in data["nodes"].items()
    }
    data["high_level_policy"] = str(models / "high_level.zip")
    graph.write_text(json.dumps(data))

    def folders():
        return {
            row: trials_folder(tmp_path, row, str(graph), 200_000, 100).name
            for row in ("without MCTS", "with MCTS", "manual")
        }

    before = folders()
    assert before["without MCTS"].startswith("without-mcts-200000-") and before["with MCTS"].startswith(
        "with-mcts-100-"
    )
    assert trials_folder(tmp_path, "without MCTS", str(graph), 30_000, 100).name != before["without MCTS"]
    (models / "high_level.zip").write_bytes(b"another policy")  # only the MCTS row plans with it
    after_dqn = folders()
    assert after_dqn["with MCTS"] != before["with MCTS"]
    assert after_dqn["without MCTS"] == before["without MCTS"] and after_dqn["manual"] == before["manual"]
    (models / "options" / "Stop.zip").write_bytes(b"another option")  # every row runs the options
    after_option = folders()
    assert all(after_option[row] != after_dqn[row] for row in before)
