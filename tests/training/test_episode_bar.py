"""A training's test episodes report to the bar its caller opens (`training.runs.EpisodeBar`): training
sits below the CLI and draws none itself; `wisemove-sumo train` hands in its `OutcomeBar`."""

from __future__ import annotations

import subprocess
import sys
from collections import Counter

import pytest

from wisemove_sumo.evaluation import FULL_OUTCOMES
from wisemove_sumo.resources import MODELS_DIR
from wisemove_sumo.training import LowLevelRun
from wisemove_sumo.training.low_level import evaluate_policy_file


class RecordingBar:
    """An `EpisodeBar` that keeps what it was opened with and every outcome it was given."""

    def __init__(self, desc: str, total: int) -> None:
        self.desc, self.total, self.outcomes, self.closed = desc, total, list[str](), False

    def add(self, outcome: str) -> None:
        self.outcomes.append(outcome)

    def __enter__(self) -> RecordingBar:
        return self

    def __exit__(self, *exc: object) -> None:
        self.closed = True


def test_the_test_episodes_of_an_option_report_each_outcome_to_the_bar_handed_in():
    opened: list[RecordingBar] = []

    def open_bar(desc: str, total: int) -> RecordingBar:
        opened.append(RecordingBar(desc, total))
        return opened[-1]

    run = LowLevelRun(option="Stop", eval_episodes=3)
    summary = evaluate_policy_file(run, MODELS_DIR / "options" / "Stop.zip", None, open_bar)
    [bar] = opened
    assert (bar.desc, bar.total, bar.closed) == ("Stop test", 3, True)
    assert Counter(bar.outcomes) == {k: summary[k] for k in FULL_OUTCOMES if summary[k]}
    assert [e["outcome"] for e in summary["episodes_detail"]] == bar.outcomes


@pytest.mark.slow
def test_the_train_command_shows_the_test_episodes_bar_unless_told_not_to(tmp_path):
    args = ["low-level", "--option", "Stop", "--steps", "40", "--eval-episodes", "1", "--validation-every", "0"]
    command = [sys.executable, "-m", "wisemove_sumo", "train", *args]
    shown = subprocess.run([*command, "--run-dir", "a"], cwd=tmp_path, check=True, capture_output=True, text=True)
    hidden = subprocess.run(
        [*command, "--run-dir", "b", "--no-progress-bar"], cwd=tmp_path, check=True, capture_output=True, text=True
    )
    assert "Stop test: 1/1 episodes [" in shown.stderr, shown.stderr
    assert "Stop test" not in hidden.stderr, hidden.stderr
