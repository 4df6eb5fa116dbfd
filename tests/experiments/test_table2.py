"""Table 2's bookkeeping: run folders per algorithm, resumable cells, aggregation and file names."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

from wisemove_sumo.experiments import plot_table2
from wisemove_sumo.experiments.fingerprint import behaviour_versions, versions_text
from wisemove_sumo.experiments.table2 import aggregate, cells, keep_other_columns, markdown, write_table2
from wisemove_sumo.world import WORLD_VERSION

ROOT = Path(__file__).resolve().parents[2]


def reproduce(*args: str, check: bool = True) -> subprocess.CompletedProcess:
    """`wisemove-sumo reproduce ARGS` in a process of its own."""
    command = [sys.executable, "-m", "wisemove_sumo", "reproduce", *args]
    return subprocess.run(command, capture_output=True, text=True, check=check, cwd=ROOT)


def finish(cell, successes: int, minutes: float = 5.0) -> None:
    cell.run_dir.mkdir(parents=True)
    (cell.run_dir / "evaluation.json").write_text(
        json.dumps({"evaluation": {"success": successes}, "wall_time_s": 60 * minutes})
    )


def test_cells_are_per_algorithm_and_aggregate_only_finished_trials(tmp_path):
    todo = cells(2, 1000, tmp_path, ["Stop"], algo="td3")
    assert [c.label for c in todo] == [
        "Stop used trial 0",
        "Stop unused trial 0",
        "Stop used trial 1",
        "Stop unused trial 1",
    ]
    assert all(c.run_dir.name.startswith("td3-seed") and "--algo" in c.train_args() for c in todo)
    assert todo[0].train_args()[todo[0].train_args().index("--algo") + 1] == "td3"
    assert "--no-additional-ltl" in todo[1].train_args() and "--resume" not in todo[0].train_args()
    finish(todo[0], 90, minutes=4.0)
    finish(todo[2], 100, minutes=8.0)
    finish(todo[1], 40, minutes=6.0)
    table = aggregate(cells(2, 1000, tmp_path, ["Stop"], algo="td3"))
    used = table["cells"]["used"]["Stop"]
    assert {k: used[k] for k in ("mean", "std", "trials", "successes")} == {
        "mean": 95.0,
        "std": 5.0,
        "trials": 2,
        "successes": [90, 100],
    }
    assert used["episodes"] == 200 and used["wilson95"]["count"] == 190  # the trials' episodes pooled
    assert used["wilson95"]["low"] < 95.0 < used["wilson95"]["high"]
    assert table["cells"]["unused"]["Stop"]["trials"] == 1 and table["algo"] == "td3"
    assert table["training_minutes"] == {"mean": 6.0, "min": 4.0, "max": 8.0, "trainings": 3}
    assert "SB3 TD3; the paper used DDPG" in markdown(table) and "95.0 (5.0) n=2 [" in markdown(table)
    assert "6.0 min on average (4.0 to 8.0 over 3 trainings)" in markdown(table)
    json_path, md_path, png_path = write_table2(table, tmp_path / "results")
    assert json_path.name == "table2-td3.json" and md_path.name == "table2-td3.md"
    assert png_path.name == "table2-td3.png" and png_path.read_bytes().startswith(b"\x89PNG\r\n\x1a\n")
    assert "![Table 2: ours beside the paper's](table2-td3.png)" in md_path.read_text()
    assert not [p.name for p in json_path.parent.iterdir() if p.name.startswith(".")]  # no temporary file left
    assert aggregate(cells(2, 1000, tmp_path, ["Stop"]))["cells"]["used"] == {}  # DDPG cells are separate


def test_an_interrupted_cell_resumes_from_its_checkpoint(tmp_path):
    cell = cells(1, 1000, tmp_path, ["Wait"])[0]
    cell.run_dir.mkdir(parents=True)
    (cell.run_dir / "config.json").write_text("{}")
    assert not cell.done and "--resume" in cell.train_args()


def test_report_only_without_run_folders_rerenders_the_committed_table(tmp_path):
    results = tmp_path / "results"
    results.mkdir()
    committed = (ROOT / "results" / "table2.json").read_text()
    (results / "table2.json").write_text(committed)
    out = reproduce("table2", "--report-only", "--runs", str(tmp_path / "no-runs"), "--results", str(results))
    assert "rewrote" in out.stdout
    assert (results / "table2.json").read_text() == committed  # the finished table is kept, not emptied
    assert (results / "table2.md").read_text() == markdown(json.loads(committed))
    assert (results / "table2.png").read_bytes() == plot_table2(json.loads(committed))


def test_rerunning_one_column_keeps_the_others_and_says_which_command_made_which(tmp_path):
    for cell in cells(1, 1000, tmp_path / "old", ["Stop", "Wait"]):
        finish(cell, 70, minutes=4.0)
    old = aggregate(cells(1, 1000, tmp_path / "old", ["Stop", "Wait"]))
    old["provenance"] = {**old["provenance"], "command": "old command", "commit": "a" * 40}
    for cell in cells(1, 1000, tmp_path / "new", ["Wait"]):
        finish(cell, 90, minutes=6.0)
    new = keep_other_columns(aggregate(cells(1, 1000, tmp_path / "new", ["Wait"])), old, ["Wait"])
    assert new["cells"]["used"]["Stop"]["successes"] == [70] and new["cells"]["used"]["Wait"]["successes"] == [90]
    assert [s["options"] for s in new["sources"]] == [["Wait"], ["Stop"]]
    text = markdown(new)
    assert "Stop: made by `old command` at commit `" + "a" * 40 in text
    assert "Wait: made by `" in text and "6.0 min on average" in text and "4.0 min on average" in text
    again = keep_other_columns(aggregate(cells(1, 1000, tmp_path / "new", ["Wait"])), new, ["Wait"])
    assert [s["options"] for s in again["sources"]] == [["Wait"], ["Stop"]]  # no source piles up


def test_report_only_on_runs_of_some_columns_keeps_the_written_others(tmp_path):
    """A runs folder of one machine often holds only the columns trained there."""
    runs, results = tmp_path / "runs", tmp_path / "results"
    for cell in cells(1, 100000, runs, ["Wait"]):
        finish(cell, 90)
    committed = json.loads((ROOT / "results" / "table2.json").read_text())
    results.mkdir()
    (results / "table2.json").write_text(json.dumps(committed))
    reproduce("table2", "--report-only", "--trials", "1", "--runs", str(runs), "--results", str(results))
    table = json.loads((results / "table2.json").read_text())
    assert table["cells"]["used"]["Wait"]["successes"] == [90]
    for option in ("KeepLane", "Stop", "Follow", "ChangeLane"):
        assert table["cells"]["used"][option] == committed["cells"]["used"][option]
    assert table["sources"][0]["options"] == ["Wait"]


def test_columns_trained_with_an_older_option_or_world_are_marked_old(tmp_path):
    for cell in cells(1, 1000, tmp_path, ["Stop", "ChangeLane"]):
        finish(cell, 80)
    table = aggregate(cells(1, 1000, tmp_path, ["Stop", "ChangeLane"]))
    assert "Old:" not in markdown(table)
    table["options"] = {**table["options"], "world": 1}  # before saved states carried SUMO's generator
    assert "**Old: trained with world v1; rerun these columns.**" in markdown(table)
    del table["options"]  # a table written before tables recorded the versions: all at version 1
    changed = {n: 1 for n, v in behaviour_versions().items() if v != 1 and n in ("Stop", "ChangeLane", "world")}
    assert f"**Old: trained with {versions_text(changed)}; rerun these columns.**" in markdown(table)


def test_a_table_on_a_mix_of_scenarios_has_its_own_runs_and_file(tmp_path):
    (cell,) = cells(1, 1000, tmp_path, ["Stop"], scenario=("dense", "two-way-stop"))[:1]
    assert cell.run_dir.parts[-4] == "table2-1000-dense+two-way-stop"
    args = cell.train_args()
    assert args[args.index("--scenario") :][:3] == ["--scenario", "dense", "two-way-stop"]
    (suite,) = cells(1, 1000, tmp_path, ["Stop"], scenario=("suite",))[:1]
    assert suite.run_dir.parts[-4] == "table2-1000-suite"
    finish(suite, 60)
    table = aggregate(cells(1, 1000, tmp_path, ["Stop"], scenario=("suite",)))
    assert table["scenario"] == "suite" and write_table2(table, tmp_path / "r")[0].name == "table2-suite.json"


def test_a_run_trained_before_the_world_changed_is_not_counted_as_done(tmp_path):
    """World version 1's runs (folders without `-w<version>`) trained on episodes that later versions changed."""
    (cell,) = cells(1, 1000, tmp_path, ["Stop"])[:1]
    old = cell.run_dir.with_name(cell.run_dir.name.removesuffix(f"-w{WORLD_VERSION}"))
    assert old != cell.run_dir
    old.mkdir(parents=True)
    (old / "evaluation.json").write_text(json.dumps({"evaluation": {"success": 90}, "wall_time_s": 60}))
    assert not cell.done
    assert aggregate(cells(1, 1000, tmp_path, ["Stop"]))["cells"]["used"] == {}
