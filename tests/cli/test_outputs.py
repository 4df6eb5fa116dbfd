"""What the commands write and print for a user: result files named for what ran, labelled figures, help."""

from __future__ import annotations

import re
import subprocess
import sys

from wisemove_sumo.cli import main
from wisemove_sumo.resources import SUITE_GRAPH

STAMP = r"\d{8}-\d{6}"


def test_a_full_evaluation_is_named_for_its_scenario_graph_mode_and_shield(capsys, tmp_path):
    argv = ["evaluate", "full", "--graph", str(SUITE_GRAPH), "--scenario", "rush", "--mode", "manual", "--shield"]
    assert main([*argv, "--episodes", "1", "--trials", "2", "--no-progress", "--out", str(tmp_path)]) == 0
    names = sorted(p.name for p in tmp_path.iterdir())
    assert len(names) == 2 and all(re.fullmatch(rf"full-rush-suite-manual-shield-{STAMP}\.(json|md)", n) for n in names)
    line = capsys.readouterr().out.strip().splitlines()[-1]
    assert line.startswith("full task, mode manual, 2 trials x 1 episodes (std over the trials): success ")
    figure = r"\d/2 \(\d+\.\d%, 95% CI \d+\.\d-\d+\.\d, std \d+\.\d\)"
    for outcome in ("success", "violation", "collision", "off_road", "timeout"):
        assert re.search(rf"\b{outcome} {figure}", line), line
    assert line.endswith(f"({tmp_path / names[0]})")


def test_an_option_evaluation_prints_counts_shares_and_wilson_intervals(capsys, tmp_path):
    argv = ["evaluate", "option", "--option", "Stop", "--programmed", "--episodes", "2", "--no-progress"]
    assert main([*argv, "--out", str(tmp_path)]) == 0
    (report,) = tmp_path.glob("*.json")
    assert re.fullmatch(rf"option-Stop-paper-programmed-{STAMP}\.json", report.name)
    none = "0/2 (0.0%, 95% CI 0.0-65.8)"  # Wilson 95 % of 0 in 2: [0, 65.8] %
    assert capsys.readouterr().out == (
        f"Stop: success 2/2 (100.0%, 95% CI 34.2-100.0), violation {none}, collision {none}, off_road {none}, "
        f"timeout {none}  ({report})\n"
    )
    assert "Made by `" in report.with_suffix(".md").read_text()


def test_the_top_level_help_is_for_users():
    shown = subprocess.run(
        [sys.executable, "-m", "wisemove_sumo", "--help"], capture_output=True, text=True, check=True
    ).stdout
    for command in ("train", "evaluate", "reproduce", "replay", "bench"):
        assert re.search(rf"^\s+{command}\s+\S", shown, re.MULTILINE), f"{command} is not listed with its summary"
    assert "wisemove-sumo evaluate full" in shown and "wisemove-sumo train" in shown  # the examples
    assert "add_parser" not in shown and "sub-command lives in a module" not in shown  # no developer notes
