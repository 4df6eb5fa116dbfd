"""Timing helpers shared by the benchmarks: medians of repeated batches, in seconds per call."""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable


def per_call(fn: Callable[[], object], *, number: int, repeat: int = 7) -> float:
    """Median over `repeat` batches of the mean time of one call of `fn`, in seconds.

    The median of batch means resists the machine's noise better than a single long run.
    """
    batches = []
    for _ in range(repeat):
        start = time.perf_counter()
        for _ in range(number):
            fn()
        batches.append((time.perf_counter() - start) / number)
    return statistics.median(batches)
