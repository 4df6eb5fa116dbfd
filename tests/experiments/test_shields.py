"""Our shield beside RSS end to end on a tiny budget: the RSS rows in a table of their own, then the
comparison read from both tables."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from wisemove_sumo.cli import main
from wisemove_sumo.experiments.stress import SHIELD_HELD_OUT_SEED

ROOT = Path(__file__).resolve().parents[2]


def reproduce(*args: str) -> subprocess.CompletedProcess:
    command = [sys.executable, "-m", "wisemove_sumo", "reproduce", *args]
    return subprocess.run(command, capture_output=True, text=True, check=True, cwd=ROOT)


def test_the_rss_rows_keep_a_table_of_their_own_and_the_comparison_pairs_the_same_seeds(tmp_path):
    pytest.importorskip("ad_rss", reason="the RSS rows need the rss extra (ad-rss)")
    runs, results = str(tmp_path / "runs"), tmp_path / "results"
    tiny = ["--episodes", "2", "--scenarios", "dense", "--workers", "2", "--runs", runs, "--results", str(results)]
    reproduce("stress", "--rows", "dqn-shield", *tiny)
    reproduce("stress", "--rows", "dqn-rss", "--name", "stress-rss", *tiny)
    assert {p.name for p in results.iterdir()} == {
        f"{n}.{e}" for n in ("stress", "stress-rss") for e in ["json", "md", "png"]
    }
    assert "![Stress table](stress-rss.png)" in (results / "stress-rss.md").read_text()
    assert set(json.loads((results / "stress.json").read_text())["rows"]) == {"dqn-shield"}  # not rewritten by RSS

    out = reproduce("shields", "--results", str(results), "--bench-episodes", "1")
    assert "shields.json" in out.stdout
    comparison = json.loads((results / "shields.json").read_text())
    cells = comparison["pairs"]["dqn-rss"]["scenarios"]["dense"]
    seeds = [SHIELD_HELD_OUT_SEED, SHIELD_HELD_OUT_SEED + 1]
    assert cells["ours"]["seeds"] == cells["rss"]["seeds"] == seeds  # the same traffic under both kinds
    assert cells["ours"]["episodes"] == cells["rss"]["episodes"] == 2
    assert comparison["pairs"]["suite-dqn-rss"]["scenarios"] == {}  # neither table has those rows
    for kind in ("ours", "rss"):
        counted = cells[kind]["shield"]
        assert counted["shield_steps"] > 0 and 0 <= counted["shield_episodes_no_safe"] <= 2
        assert counted["shield_intervention_percent"] == pytest.approx(
            100.0 * counted["shield_interventions"] / counted["shield_steps"]
        )
    cost = comparison["step_cost"]
    assert cost["episodes"] == 1 and cost["rss_ratio"] > 0 and cost["ratio"] > 0
    text = (results / "shields.md").read_text()
    assert "| dense | ours (n=2) |" in text and "| dense | rss (n=2) |" in text
    assert "## What a shielded step costs" in text and "bench shield --kind rss --episodes 1" in text


def test_the_comparison_without_the_rss_table_names_the_command_that_makes_it(tmp_path, capsys):
    (tmp_path / "stress.json").write_text((ROOT / "results" / "stress.json").read_text())
    assert main(["reproduce", "shields", "--results", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"error: {tmp_path / 'stress-rss.json'} is missing; make it with `wisemove-sumo reproduce")
    assert "--rows dqn-rss suite-dqn-rss --name stress-rss" in err and not (tmp_path / "shields.md").exists()
