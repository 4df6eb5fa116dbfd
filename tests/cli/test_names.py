"""The commands take packaged names from any folder, and a bad name is one line, exit 2, nothing run.

Each test runs from an empty temporary folder (`monkeypatch.chdir`), as a wheel user would, so a
path relative to the checkout cannot stand in for a name.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import wisemove_sumo
from wisemove_sumo.cli import main

PACKAGE_PARENT = str(Path(wisemove_sumo.__file__).resolve().parents[1])


@pytest.fixture(autouse=True)
def empty_folder(tmp_path, monkeypatch):
    """The test's cwd; the worker processes still import this package (from a checkout, `python -m
    pytest` finds it through the cwd, which the test leaves)."""
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("PYTHONPATH", PACKAGE_PARENT)
    return tmp_path


def test_the_suite_graph_runs_a_shielded_scenario_by_name(empty_folder, capsys):
    out = empty_folder / "out"
    args = ["evaluate", "full", "--graph", "suite", "--scenario", "rush", "--shield", "--episodes", "1"]
    assert main([*args, "--out", str(out), "--no-progress", "--json"]) == 0
    line = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert line["shield"] == "ours" and sum(line[k]["mean"] for k in ("success", "violation", "collision")) <= 100
    (report,) = out.glob("*.json")
    summary = json.loads(report.read_text())
    assert summary["scenario"] == "rush" and summary["graph"] == "suite"


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (
            ["evaluate", "full", "--graph", "suit"],
            "error: Unknown graph 'suit': no packaged graph and no file of that name. Did you mean 'suite'? "
            "Packaged graphs: default, suite, manual, general, general-manual;",
        ),
        (
            ["evaluate", "full", "--scenario", "rsuh"],
            "error: Unknown scenario 'rsuh': no packaged scenario and no file of that name. Did you mean 'rush'? "
            "Packaged scenarios: paper, dense,",
        ),
        (["evaluate", "full", "--scenario", "."], "error: Scenario '.' is a folder, not a scenario file."),
        (
            ["evaluate", "option", "--option", "Stop", "--model", "options/Stp.zip"],
            "error: Model file 'options/Stp.zip' does not exist. Did you mean 'options/Stop'? Packaged models:",
        ),
    ],
)
def test_a_bad_name_is_one_line_exit_2_and_nothing_written(empty_folder, capsys, args, message):
    out = empty_folder / "out"
    assert main([*args, "--episodes", "1", "--out", str(out), "--no-progress"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and err.startswith(message), err
    assert "configs/" not in err and "models/" not in err and "scripts/" not in err
    assert not out.exists()


@pytest.mark.parametrize(
    ("world", "message"),
    [
        (
            {
                "drivers": [
                    {"name": "aggressive", "share": 0.6},
                    {"name": "cautious", "vtype": "cautious", "share": 0.3},
                ]
            },
            "error: busy.json: WorldConfig.drivers: the shares must add up to 1, got aggressive 0.6, cautious 0.3 "
            "(sum 0.9);",
        ),
        (
            {"arrivals": [{"route": "v", "lane": 0, "rate": -300.0}]},
            "error: busy.json: ArrivalLane v/0: rate must be >= 0 veh/h, got -300.0.",
        ),
    ],
)
def test_a_bad_scenario_file_is_named_in_one_line_and_nothing_runs(empty_folder, capsys, world, message):
    (empty_folder / "busy.json").write_text(json.dumps({"name": "busy", "world": world}))
    out = empty_folder / "out"
    assert main(["evaluate", "full", "--scenario", "busy.json", "--episodes", "1", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and err.startswith(message), err
    assert not out.exists()
