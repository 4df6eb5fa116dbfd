"""The argparse type of the benchmarks' counts (steps, episodes, decisions, calls): a whole number with
a floor, so that `--decisions 0` is refused by name instead of dividing by zero after the run.

(The benchmarks layer sits below `cli`, so it cannot use `cli.arguments.positive_int`.)
"""

from __future__ import annotations

import argparse
from collections.abc import Callable


def at_least(minimum: int) -> Callable[[str], int]:
    """An argparse type accepting whole numbers >= `minimum`."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            value = minimum - 1
        if value < minimum:
            raise argparse.ArgumentTypeError(f"takes a whole number >= {minimum}, got {text!r}")
        return value

    return parse
