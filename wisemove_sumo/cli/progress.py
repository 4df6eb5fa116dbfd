"""The progress bar every long command draws on stderr: items done of the total and how they ended.

Library functions report each finished episode or training through a callback (or, from a worker,
through `execution.reporting`); the commands turn those reports into an `OutcomeBar`. Trainings
open theirs through the factory the command hands them (`training.runs.EpisodeBar`).
"""

from __future__ import annotations

import shutil
import sys
from collections import Counter
from collections.abc import Iterable
from types import TracebackType
from typing import TextIO

from tqdm import tqdm

from wisemove_sumo.evaluation import FULL_OUTCOMES


class _FinalLineOnce(tqdm):
    """A tqdm bar whose `close` does not draw its line again when that line is already drawn (by
    the last update, or by the refresh after a `write`): in a log, where a carriage return erases
    nothing, the last line would be there twice."""

    _drawn: tuple[int, str] | None = None
    """The count and words last drawn, None once cleared."""

    def display(self, msg: str | None = None, pos: int | None = None) -> bool:
        shown = (self.n, self.desc)
        if msg is None and self.disable and self._drawn == shown:  # `close` (it disables first): drawn already
            return True
        self._drawn = shown if msg is None else None
        return bool(super().display(msg, pos))

    def clear(self, nolock: bool = False) -> None:
        self._drawn = None
        super().clear(nolock)


class OutcomeBar:
    """A progress bar on stderr: items done of the total and their outcomes so far, e.g.
    `full rl: 37/100 episodes [success 36, violation 1] 00:41<00:01`.

    On a terminal it redraws at most twice a second; in a log (stderr not a terminal) at most every
    `log_interval` seconds, so a long run leaves a few lines rather than one per episode. Disabled,
    it counts but prints nothing. Print other lines through `write`, which keeps the bar intact.
    """

    def __init__(
        self,
        desc: str,
        total: int,
        unit: str = "episodes",
        enabled: bool = True,
        order: Iterable[str] = FULL_OUTCOMES,
        log_interval: float = 10.0,
    ) -> None:
        self.desc = desc
        self.total = total
        self.unit = unit
        self.counts: Counter[str] = Counter()
        self.order = tuple(order)
        self.note = ""
        """Shown after the counts (e.g. what runs now)."""
        terminal = sys.stderr.isatty()
        size = shutil.get_terminal_size()
        self._bar = _FinalLineOnce(
            desc=self.text(),
            total=total,
            file=sys.stderr,
            disable=not enabled,
            mininterval=0.5 if terminal else log_interval,
            bar_format="{desc}  {elapsed}<{remaining}",
            # The line is cut to the terminal's width; a terminal that reports no size (0 x 0, as some
            # pseudo-terminals do) counts as 80 x 24, where tqdm alone would draw nothing.
            ncols=size.columns if terminal else None,
            nrows=size.lines if terminal else None,
        )

    def text(self) -> str:
        """The bar's words: `desc: done/total unit [outcome count, ...] note`."""
        known = [k for k in self.order if self.counts[k]] + sorted(k for k in self.counts if k not in self.order)
        counts = ", ".join(f"{k} {self.counts[k]}" for k in known)
        return f"{self.desc}: {sum(self.counts.values())}/{self.total} {self.unit} [{counts}]" + (
            f" {self.note}" if self.note else ""
        )

    def add(self, outcome: str) -> None:
        """One more item done, ending in `outcome`."""
        self.counts[outcome] += 1
        self._bar.set_description_str(self.text(), refresh=False)
        self._bar.update()

    def set_note(self, note: str) -> None:
        """Replaces the words after the counts."""
        self.note = note
        self._bar.set_description_str(self.text())

    def write(self, line: str, file: TextIO | None = None) -> None:
        """Prints `line` (default to stdout) above the bar."""
        self._bar.write(line, file=file or sys.stdout)

    def close(self) -> None:
        self._bar.close()

    def __enter__(self) -> OutcomeBar:
        return self

    def __exit__(
        self, kind: type[BaseException] | None, error: BaseException | None, traceback: TracebackType | None
    ) -> None:
        self.close()
