"""The `wisemove-sumo` command (also `python -m wisemove_sumo`): train, evaluate, reproduce, replay, bench,
scenarios, graphs.

Each sub-command lives in a module of this package with `add_parser(commands)` and `run(args)`.
Errors the library raises on purpose (`WiseMoveError`) end the command with a one-line message on
stderr and exit status 2, as argparse does for bad arguments; nothing prints a traceback for them.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence

from wisemove_sumo.cli import bench, evaluate, graphs, junctions, replay, reproduce, scenarios, train
from wisemove_sumo.errors import WiseMoveError

COMMANDS = (train, evaluate, reproduce, replay, bench, scenarios, graphs, junctions)

DESCRIPTION = """\
Safe hierarchical reinforcement learning for autonomous driving (the WiseMove paper) on the
Eclipse SUMO simulator: an ego car crosses a four-way stop among aggressive traffic by choosing
among five options (KeepLane, Stop, Wait, Follow, ChangeLane) with a learned high-level policy,
MCTS or hand-written rules, checked against the traffic rules in LTL and optionally by a safety
shield."""
"""What `wisemove-sumo --help` says first (the module docstring above is for developers)."""

EXAMPLES = """\
examples:
  wisemove-sumo evaluate full                       # the shipped hierarchy on 100 test episodes
  wisemove-sumo train low-level --option Stop       # train one option's policy into runs/
  wisemove-sumo COMMAND --help                      # a command's own options and examples"""
"""What `wisemove-sumo --help` says last."""


def build_parser(prog: str = "wisemove-sumo") -> argparse.ArgumentParser:
    """The whole command line: one sub-command per module of COMMANDS."""
    from wisemove_sumo import __version__

    parser = argparse.ArgumentParser(
        prog=prog, description=DESCRIPTION, epilog=EXAMPLES, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--version", action="version", version=f"wisemove_sumo {__version__}")
    commands = parser.add_subparsers(dest="command", required=True, title="commands", metavar="COMMAND")
    for command in COMMANDS:
        command.add_parser(commands)
    return parser


def main(argv: Sequence[str] | None = None, prog: str = "wisemove-sumo") -> int:
    """Runs one command; returns its exit status (2 for bad arguments or a WiseMoveError)."""
    try:
        args = build_parser(prog).parse_args(argv)
    except SystemExit as stop:  # argparse has printed the help, the version or its one-line error
        return int(stop.code or 0)
    try:
        return int(args.run(args))
    except WiseMoveError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interrupted; finished runs and checkpoints are kept (--resume continues)", file=sys.stderr)
        return 130
    except BrokenPipeError:  # the reader of a listing stopped reading (`| head`): end quietly, as shell tools do
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())  # Python's flush at exit would fail again
        return 141


def script(command: str) -> int:
    """Entry of the `scripts/<command>.py` wrappers: `python scripts/train.py ...` = `wisemove-sumo train ...`."""
    return main([command, *sys.argv[1:]], prog="wisemove-sumo")
