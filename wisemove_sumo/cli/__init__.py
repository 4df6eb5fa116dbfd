"""The `wisemove-sumo` command (also `python -m wisemove_sumo`): train, evaluate, reproduce, replay, bench.

Each sub-command lives in a module of this package with `add_parser(commands)` and `run(args)`.
Errors the library raises on purpose (`WiseMoveError`) end the command with a one-line message on
stderr and exit status 2, as argparse does for bad arguments; nothing prints a traceback for them.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from wisemove_sumo.cli import bench, evaluate, junctions, replay, reproduce, train
from wisemove_sumo.errors import WiseMoveError

COMMANDS = (train, evaluate, reproduce, replay, bench, junctions)


def build_parser(prog: str = "wisemove-sumo") -> argparse.ArgumentParser:
    """The whole command line: one sub-command per module of COMMANDS."""
    from wisemove_sumo import __version__

    parser = argparse.ArgumentParser(
        prog=prog, description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--version", action="version", version=f"wisemove_sumo {__version__}")
    commands = parser.add_subparsers(dest="command", required=True)
    for command in COMMANDS:
        command.add_parser(commands)
    return parser


def main(argv: Sequence[str] | None = None, prog: str = "wisemove-sumo") -> int:
    """Runs one command; returns its exit status (2 for bad arguments or a WiseMoveError)."""
    args = build_parser(prog).parse_args(argv)
    try:
        return int(args.run(args))
    except WiseMoveError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interrupted; finished runs and checkpoints are kept (--resume continues)", file=sys.stderr)
        return 130


def script(command: str) -> int:
    """Entry of the `scripts/<command>.py` wrappers: `python scripts/train.py ...` = `wisemove-sumo train ...`."""
    return main([command, *sys.argv[1:]], prog="wisemove-sumo")
