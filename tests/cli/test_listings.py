"""`wisemove-sumo scenarios` and `graphs` list what is packaged, from any folder; the scenario file
reference in docs/ is what `scenarios --fields` prints."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from wisemove_sumo.cli import main
from wisemove_sumo.resources import GRAPHS, MODELS, SCENARIOS
from wisemove_sumo.world.reference import REGENERATE, scenario_reference

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(autouse=True)
def empty_folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    return tmp_path


def test_scenarios_lists_every_packaged_scenario_with_its_description(capsys):
    assert main(["scenarios"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [line.split()[0] for line in lines] == list(SCENARIOS.names())
    assert lines[0].split()[1] == "intersection" and "The paper's task" in lines[0]
    assert any(line.split()[:2] == ["two-way-stop", "two-way-stop"] for line in lines)


def test_scenarios_json_is_one_array_with_the_files(capsys):
    assert main(["scenarios", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert [r["name"] for r in rows] == list(SCENARIOS.names())
    assert all(r["description"] and Path(r["file"]).is_file() for r in rows)


def test_graphs_lists_the_packaged_graphs_and_models(capsys):
    assert main(["graphs", "--json"]) == 0
    graphs = json.loads(capsys.readouterr().out)
    assert [(g["name"], g["mode"]) for g in graphs] == [
        ("default", "rl"),
        ("suite", "rl"),
        ("manual", "manual"),
        ("general", "rl"),
        ("general-manual", "manual"),
    ]
    assert all(g["description"] for g in graphs) and list(GRAPHS.names()) == [g["name"] for g in graphs]
    assert main(["graphs", "--models"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [line.split()[0] for line in lines] == list(MODELS.names())
    stop = next(line for line in lines if line.startswith("suite/options/Stop "))
    assert "Stop, SAC, 100000 steps, seed 0: 100 % success on 100 test episodes" in stop


def test_the_committed_scenario_reference_is_what_the_docstrings_say():
    committed = (ROOT / "docs" / "scenarios.md").read_text()
    assert committed == scenario_reference(), f"docs/scenarios.md is stale; regenerate it: `{REGENERATE}`"


def test_the_reference_covers_every_key_a_scenario_file_takes(capsys):
    assert main(["scenarios", "--fields"]) == 0
    text = capsys.readouterr().out
    assert text == scenario_reference()
    for key in ("`npc_gap`", "`arrivals`", "`share`", "`rate`", "`a_max`", "`network`", "`yields_to_ego`"):
        assert key in text
    assert "the shares of `WorldConfig.drivers` add up to 1" in text
    assert "| `net_file` | path | the packaged `intersection.net.xml` |" in text
    assert "Largest \\|acceleration\\| [m/s^2]." in text  # a | inside a cell is escaped


def test_every_scenario_help_points_to_the_reference_not_to_a_checkout_folder(capsys):
    for command in (["evaluate", "full"], ["evaluate", "option"], ["train", "low-level"], ["scenarios"]):
        assert main([*command, "--help"]) == 0, command
        text = " ".join(capsys.readouterr().out.split())
        assert "configs/" not in text, command
        assert "wisemove-sumo scenarios --fields" in text or "docs/scenarios.md" in text, command
