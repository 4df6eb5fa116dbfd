"""The progress bar of episodes and their outcomes (`cli.progress.OutcomeBar`) as a log receives it
(stderr not a terminal: a carriage return erases nothing, so a line drawn twice shows twice)."""

from __future__ import annotations

import sys

import pytest

from wisemove_sumo.cli.progress import OutcomeBar

FINAL = "full rl: 2/2 episodes [success 1, collision 1]"


@pytest.mark.parametrize("log_interval", [0.0, 3600.0])  # every update drawn / only the first and the last
def test_closing_leaves_the_last_line_once(capsys, log_interval):
    with OutcomeBar("full rl", 2, log_interval=log_interval) as bar:
        bar.add("success")
        bar.add("collision")
    err = capsys.readouterr().err
    assert err.count(FINAL) == 1 and err.endswith("00:00\n"), repr(err)


@pytest.mark.parametrize("log_interval", [0.0, 3600.0])
def test_a_line_written_above_the_bar_is_followed_by_the_last_line_once(capsys, log_interval):
    with OutcomeBar("full rl", 2, log_interval=log_interval) as bar:
        bar.add("success")
        bar.add("collision")
        bar.write("trial 1/1 done", file=sys.stderr)  # clears the bar, prints the line, redraws the bar
    err = capsys.readouterr().err
    below = err[err.index("trial 1/1 done") :]
    assert below.count(FINAL) == 1 and below.endswith("00:00\n"), repr(err)
