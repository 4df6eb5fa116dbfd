"""Table 3's trial folders keep trials of different setups and models apart."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

from wisemove_sumo.experiments import plot_table3
from wisemove_sumo.experiments.fingerprint import behaviour_versions, versions_text
from wisemove_sumo.experiments.table3 import markdown, record_row, trials_folder
from wisemove_sumo.planner import MCTSConfig
from wisemove_sumo.resources import DEFAULT_GRAPH, MODELS_DIR

ROOT = Path(__file__).resolve().parents[2]


def reproduce(*args: str, check: bool = True) -> subprocess.CompletedProcess:
    """`wisemove-sumo reproduce ARGS` in a process of its own."""
    command = [sys.executable, "-m", "wisemove_sumo", "reproduce", *args]
    return subprocess.run(command, capture_output=True, text=True, check=check, cwd=ROOT)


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
    shielded = {row: trials_folder(tmp_path, row, str(graph), 200_000, 100, shield=True).name for row in before}
    assert shielded["without MCTS"].startswith("without-mcts-shield-shipped-")  # the shipped DQN, not retrained
    assert all(shielded[row] != before[row] for row in before)
    depth = MCTSConfig().rollout_depth
    graph.write_text(json.dumps({**data, "mcts": {}}))
    defaults = folders()
    graph.write_text(json.dumps({**data, "mcts": {"rollout_depth": depth}}))
    assert folders() == defaults  # the code's default, written out, is the same setup
    graph.write_text(json.dumps({**data, "mcts": {"rollout_depth": depth + 1}}))
    planned = folders()
    assert planned["with MCTS"] != defaults["with MCTS"]  # only the MCTS row plans with it
    assert planned["without MCTS"] == before["without MCTS"] and planned["manual"] == before["manual"]
    graph.write_text(json.dumps(data))
    (models / "high_level.zip").write_bytes(b"another policy")  # only the MCTS row plans with it
    after_shield = {row: trials_folder(tmp_path, row, str(graph), 200_000, 100, shield=True).name for row in before}
    assert after_shield["without MCTS"] != shielded["without MCTS"] and after_shield["manual"] == shielded["manual"]
    after_dqn = folders()
    assert after_dqn["with MCTS"] != before["with MCTS"]
    assert after_dqn["without MCTS"] == before["without MCTS"] and after_dqn["manual"] == before["manual"]
    (models / "options" / "Stop.zip").write_bytes(b"another option")  # every row runs the options
    after_option = folders()
    assert all(after_option[row] != after_dqn[row] for row in before)


def test_report_only_rerenders_markdown_and_png_from_the_json_and_runs_nothing(tmp_path):
    committed = (ROOT / "results" / "table3.json").read_text()
    (tmp_path / "table3.json").write_text(committed)
    out = reproduce("table3", "--report-only", "--results", str(tmp_path), "--runs", str(tmp_path / "runs"))
    assert "wrote" in out.stdout and not (tmp_path / "runs").exists()
    table = json.loads(committed)
    assert (tmp_path / "table3.json").read_text() == committed
    assert (tmp_path / "table3.md").read_text() == markdown(table)
    assert "![Table 3: ours beside the paper's](table3.png)" in markdown(table)
    assert (tmp_path / "table3.png").read_bytes() == plot_table3(table)
    assert plot_table3(table).startswith(b"\x89PNG\r\n\x1a\n")


def test_a_shielded_row_sits_beside_its_row_in_the_table(tmp_path):
    args = ["table3", "--manual", "--shield", "--trials", "1", "--episodes", "2", "--workers", "1", "--no-progress"]
    out = reproduce(*args, "--runs", str(tmp_path / "runs"), "--results", str(tmp_path))
    assert "table3 manual + shield: trials 1, 1 to run" in out.stdout
    table = json.loads((tmp_path / "table3.json").read_text())
    assert list(table["rows"]) == ["manual + shield"]
    assert "runtime shield on every world step" in table["rows"]["manual + shield"]["setup"]
    assert "| manual + shield (ours) | 1 |" in (tmp_path / "table3.md").read_text()
    assert next(p.name for p in (tmp_path / "runs" / "table3").iterdir()).startswith("manual-shield-")
    trial_file = next((tmp_path / "runs" / "table3").glob("*/trial-0.json"))
    made_at = json.loads(trial_file.read_text())["commit"]  # the commit that ran the trial, kept with it
    assert (
        table["rows"]["manual + shield"]["trial_commits"]
        == {"0": made_at}
        == {"0": table["rows"]["manual + shield"]["provenance"]["commit"]}
    )


def test_a_row_flag_is_needed_unless_report_only(tmp_path):
    out = reproduce("table3", "--results", str(tmp_path), check=False)
    assert out.returncode == 2 and "needs one of --no-mcts, --mcts, --manual" in out.stderr


def test_recording_a_row_writes_json_markdown_and_png(tmp_path):
    trial = {"success": 100.0, "violation": 0.0, "collision": 0.0, "off_road": 0.0, "timeout": 0.0}
    result = {k: {"mean": v, "std": 0.0} for k, v in trial.items()}
    written = record_row(tmp_path, "manual", "rules", [{**trial, "episodes": 2, "causes": {}}], result)
    assert [p.name for p in written] == ["table3.json", "table3.md", "table3.png"]
    assert json.loads(written[0].read_text())["rows"]["manual"]["result"] == result
    assert written[2].read_bytes().startswith(b"\x89PNG")


def test_a_row_made_with_older_options_or_world_is_marked_old(tmp_path):
    trial = {"success": 99.0, "violation": 1.0, "collision": 0.0, "off_road": 0.0, "timeout": 0.0}
    result = {k: {"mean": v, "std": 0.0} for k, v in trial.items()}
    record_row(tmp_path, "manual", "rules", [{**trial, "episodes": 100, "causes": {}}], result)
    table = json.loads((tmp_path / "table3.json").read_text())
    assert "Old:" not in markdown(table)  # made now, with the present options and world
    row = table["rows"]["manual"]
    row["options"] = {**row["options"], "world": 1}  # before saved states carried SUMO's generator
    assert "**Old: made with world v1; rerun the row for the present ones.**" in markdown(table)
    del row["options"]  # as rows were written before they recorded the versions
    changed = {n: 1 for n, v in behaviour_versions().items() if v != 1}
    assert f"**Old: made with {versions_text(changed)}; rerun the row for the present ones.**" in markdown(table)


def test_a_row_whose_trials_ran_at_several_commits_names_each_trials_commit(tmp_path):
    trial = {"success": 100.0, "violation": 0.0, "collision": 0.0, "off_road": 0.0, "timeout": 0.0}
    result = {k: {"mean": v, "std": 0.0} for k, v in trial.items()}
    trials = [{**trial, "episodes": 100, "causes": {}}] * 6  # trials 0-6 but 3, which failed
    commits = {0: None, 1: None, 2: "a" * 40, 4: "a" * 40, 5: "b" * 40, 6: None}
    record_row(tmp_path, "manual", "rules", trials, result, trial_commits=commits)
    table = json.loads((tmp_path / "table3.json").read_text())
    row = table["rows"]["manual"]
    line = next(x for x in markdown(table).splitlines() if x.startswith("- manual:"))
    assert line.endswith(
        ", its trials run at a commit not recorded (trials 0-1, 6), `aaaaaaaaa` (trials 2, 4), `bbbbbbbbb` (trials 5)."
    ), line
    row["trial_commits"] = {str(k): row["provenance"]["commit"] for k in commits}  # all at the row's own commit
    line = next(x for x in markdown(table).splitlines() if x.startswith("- manual:"))
    assert line.endswith(f"at commit `{row['provenance']['commit']}`."), line
