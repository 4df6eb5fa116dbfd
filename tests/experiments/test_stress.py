"""The stress table end to end on a tiny budget: its files, its resumption, its intervals."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

from wisemove_sumo.experiments.stress import (
    HELD_OUT_SEED,
    SHIELD_HELD_OUT_SEED,
    markdown,
    missing_chunks,
    plot_stress,
    suite_scenarios,
)

ROOT = Path(__file__).resolve().parents[2]


def reproduce(*args: str) -> subprocess.CompletedProcess:
    command = [sys.executable, "-m", "wisemove_sumo", "reproduce", *args]
    return subprocess.run(command, capture_output=True, text=True, check=True, cwd=ROOT)


def test_the_suite_lists_every_scenario_file_paper_first():
    names = suite_scenarios()
    assert names[0] == "paper"
    assert set(names) == {p.stem for p in (ROOT / "configs" / "scenarios").glob("*.json")}


def test_missing_chunks_are_runs_of_consecutive_seeds(tmp_path):
    (tmp_path / "seeds-x.json").write_text(json.dumps({"episodes": [{"seed": HELD_OUT_SEED + 1}]}))
    assert missing_chunks(tmp_path, 4) == [[HELD_OUT_SEED], [HELD_OUT_SEED + 2, HELD_OUT_SEED + 3]]
    assert len(missing_chunks(tmp_path / "none", 60)) == 3  # chunks of 25


def test_a_tiny_stress_table_writes_its_files_resumes_and_brackets_its_rates(tmp_path):
    args = [
        "stress",
        "--episodes",
        "3",
        "--scenarios",
        "paper",
        "--rows",
        "manual",
        "dqn",
        "dqn-shield",
        "--workers",
        "2",
    ]
    args += ["--runs", str(tmp_path / "runs"), "--results", str(tmp_path / "results")]
    first = reproduce(*args)
    assert "9 episodes to run" in first.stdout and "stress: 9/9 episodes" in first.stderr
    results = tmp_path / "results"
    table = json.loads((results / "stress.json").read_text())
    assert table["scenarios"] == ["paper"] and set(table["rows"]) == {"manual", "dqn", "dqn-shield"}
    assert table["provenance"]["commit"] and "reproduce stress" in table["provenance"]["command"]
    assert table["first_seed"] == HELD_OUT_SEED and not table["incomplete"]
    assert table["first_seeds"] == {"manual": HELD_OUT_SEED, "dqn": HELD_OUT_SEED, "dqn-shield": SHIELD_HELD_OUT_SEED}
    for row, first in (("manual", HELD_OUT_SEED), ("dqn", HELD_OUT_SEED), ("dqn-shield", SHIELD_HELD_OUT_SEED)):
        cell = table["rows"][row]["paper"]
        assert cell["episodes"] == 3 and cell["seeds"] == [first, first + 2]
        for r in cell["rates"].values():
            assert r["low"] <= r["rate"] <= r["high"] and r["low"] >= 0.0 and r["high"] <= 100.0
            assert r["high"] - r["low"] > 0  # 3 episodes tell little
        rates = cell["rates"]
        assert rates["collision"]["count"] == rates["collision_ego"]["count"] + rates["collision_other"]["count"]
        assert rates["violation"]["count"] == rates["violation_ego"]["count"] + rates["violation_other"]["count"]
        assert sum(cell["counts"].values()) == 3
        chunks = list((tmp_path / "runs" / "stress" / row / "paper").glob("*/seeds-*.json"))
        assert len(chunks) == 1
    md = (results / "stress.md").read_text()
    assert "| manual rules |" in md and "| DQN |" in md and "Wilson 95 %" in md and "200 for MCTS" in md
    assert f"the shield rows from {SHIELD_HELD_OUT_SEED:,}" in md
    assert (results / "stress.png").read_bytes().startswith(b"\x89PNG\r\n\x1a\n")
    chunk_times = {p: p.stat().st_mtime_ns for p in (tmp_path / "runs").rglob("seeds-*.json")}
    again = reproduce(*args)
    assert "0 episodes to run" in again.stdout and "episodes [" not in again.stderr  # nothing new ran
    assert {p: p.stat().st_mtime_ns for p in (tmp_path / "runs").rglob("seeds-*.json")} == chunk_times
    assert json.loads((results / "stress.json").read_text())["rows"] == table["rows"]
    bigger = [*args[: args.index("--episodes") + 1], "5", *args[args.index("--episodes") + 2 :]]
    report = reproduce(*bigger, "--report-only")  # asks for 5 a cell, runs none: 3 of 5 are reported
    assert "0 episodes to run" in report.stdout
    assert {p: p.stat().st_mtime_ns for p in (tmp_path / "runs").rglob("seeds-*.json")} == chunk_times
    assert "manual/paper: 3 of 5" in json.loads((results / "stress.json").read_text())["incomplete"]
    commit = table["provenance"]["commit"]
    assert table["made_at"] == {row: {commit: 3} for row in ("manual", "dqn", "dqn-shield")}
    assert "Episodes by the commit that ran them" not in md  # all run at the table's commit
    chunk = next((tmp_path / "runs" / "stress" / "dqn" / "paper").glob("*/seeds-*.json"))
    content = json.loads(chunk.read_text())
    content["stamp"]["commit"] = "0123456789abcdef"  # as if an earlier session had run this cell
    chunk.write_text(json.dumps(content))
    reproduce(*args, "--report-only")
    mixed = json.loads((results / "stress.json").read_text())
    assert mixed["made_at"]["dqn"] == {"0123456789abcdef": 3} and mixed["made_at"]["manual"] == {commit: 3}
    assert "- DQN: `012345678` 3" in (results / "stress.md").read_text()


def test_a_shield_row_runs_its_episodes_shielded_in_a_cell_of_its_own(tmp_path):
    args = ["stress", "--episodes", "2", "--scenarios", "mixed", "--rows", "manual", "manual-shield", "--workers", "2"]
    args += ["--runs", str(tmp_path / "runs"), "--results", str(tmp_path / "results")]
    reproduce(*args)
    table = json.loads((tmp_path / "results" / "stress.json").read_text())
    assert set(table["rows"]) == {"manual", "manual-shield"}
    (plain,) = (tmp_path / "runs" / "stress" / "manual" / "mixed").glob("*/seeds-*.json")
    (shielded,) = (tmp_path / "runs" / "stress" / "manual-shield" / "mixed").glob("*/seeds-*.json")
    assert all("shield_interventions" not in e for e in json.loads(plain.read_text())["episodes"])
    assert all(isinstance(e["shield_interventions"], int) for e in json.loads(shielded.read_text())["episodes"])
    assert "| manual rules + shield |" in (tmp_path / "results" / "stress.md").read_text()


def test_the_suite_trained_rows_run_the_second_model_set_in_cells_of_their_own(tmp_path):
    from wisemove_sumo.experiments.stress import StressSetup, cell_folder

    args = ["stress", "--episodes", "2", "--scenarios", "paper", "--rows", "dqn", "suite-dqn", "--workers", "2"]
    args += ["--runs", str(tmp_path / "runs"), "--results", str(tmp_path / "results")]
    reproduce(*args)
    table = json.loads((tmp_path / "results" / "stress.json").read_text())
    assert set(table["rows"]) == {"dqn", "suite-dqn"} and table["rows"]["suite-dqn"]["paper"]["episodes"] == 2
    setup = StressSetup()
    assert setup.graph_of("suite-dqn").endswith("suite.json") and setup.graph_of("dqn").endswith("default.json")
    assert cell_folder(tmp_path, "suite-dqn", "paper", setup).name != cell_folder(tmp_path, "dqn", "paper", setup).name
    assert "| suite-trained DQN |" in (tmp_path / "results" / "stress.md").read_text()


def test_report_only_without_chunks_redraws_the_committed_table_from_its_json(tmp_path):
    results = tmp_path / "results"
    results.mkdir()
    committed = (ROOT / "results" / "stress.json").read_text()
    (results / "stress.json").write_text(committed)
    out = reproduce("stress", "--report-only", "--runs", str(tmp_path / "no-runs"), "--results", str(results))
    assert "rewrote" in out.stdout and not (tmp_path / "no-runs").exists()
    assert (results / "stress.json").read_text() == committed  # the finished table is kept, not emptied
    table = json.loads(committed)
    assert (results / "stress.md").read_text() == markdown(table) == (ROOT / "results" / "stress.md").read_text()
    assert (results / "stress.png").read_bytes() == plot_stress(table) == (ROOT / "results" / "stress.png").read_bytes()


def test_update_keeps_the_cells_a_rerun_does_not_make_and_says_which_run_made_them(tmp_path):
    """A rerun of one row whose other cells' chunks are gone (another machine): with --update the
    table keeps those cells, naming the run that made them; without it, it holds the rerun only."""
    results = tmp_path / "results"
    base = ["stress", "--episodes", "2", "--scenarios", "paper", "--workers", "2", "--results", str(results)]
    reproduce(*base, "--rows", "manual", "dqn-shield", "--runs", str(tmp_path / "first"))
    first = json.loads((results / "stress.json").read_text())
    reproduce(*base, "--rows", "dqn-shield", "--runs", str(tmp_path / "second"), "--update")
    merged = json.loads((results / "stress.json").read_text())
    assert merged["rows"]["manual"] == first["rows"]["manual"]
    assert merged["kept"] == {"manual/paper": first["provenance"]}
    assert merged["made_at"]["manual"] == {first["provenance"]["commit"]: 2}
    assert merged["rows"]["dqn-shield"]["paper"]["counts"] == first["rows"]["dqn-shield"]["paper"]["counts"]
    shield = merged["rows"]["dqn-shield"]["paper"]["shield"]
    assert shield["shield_steps"] > 0 and 0.0 <= shield["shield_intervention_percent"] <= 100.0
    assert "Kept from the run made by" in (results / "stress.md").read_text()
    smaller = [*base[:2], "3", *base[3:], "--rows", "dqn-shield", "--runs", str(tmp_path / "second")]
    other = subprocess.run(
        [sys.executable, "-m", "wisemove_sumo", "reproduce", *smaller, "--report-only", "--update"],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    assert other.returncode == 2 and "the stored table ran" in other.stderr  # 3 episodes a cell against 2
    assert json.loads((results / "stress.json").read_text()) == merged  # nothing lost
    reproduce(*base, "--rows", "dqn-shield", "--runs", str(tmp_path / "second"))
    assert set(json.loads((results / "stress.json").read_text())["rows"]) == {"dqn-shield"}


def test_the_violation_section_gives_the_egos_violations_and_the_others_part_stands_beside_their_collisions():
    table = json.loads((ROOT / "results" / "stress.json").read_text())
    rates = table["rows"]["manual"]["mixed"]["rates"]
    assert rates["violation_other"]["count"] > 0  # a cell where the two differ
    text = markdown(table)
    violations = text.split("## Violation by the ego %")[1].split("## Collision %")[0]
    collisions = text.split("## Collision %")[1]
    manual = next(line for line in violations.splitlines() if line.startswith("| manual rules |"))
    mixed = manual.split(" | ")[1 + table["scenarios"].index("mixed")]
    ego = rates["violation_ego"]
    assert mixed == f"{ego['rate']:.1f} [{ego['low']:.1f}, {ego['high']:.1f}] n=500"
    other = rates["violation_other"]
    assert f"rule broken by another {other['rate']:.1f} [{other['low']:.1f}, {other['high']:.1f}]" in collisions
