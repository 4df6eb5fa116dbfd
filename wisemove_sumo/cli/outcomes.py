"""The one line a command prints of how its test episodes ended: each outcome's count, its share and
its Wilson 95 % interval (and, over several trials, the standard deviation of the trials' shares)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any


def outcome_line(intervals: Mapping[str, Mapping[str, Any]], std: Mapping[str, float] | None = None) -> str:
    """`success 97/100 (97.0%, 95% CI 91.5-99.0), violation 1/100 (...), ...` from the `intervals` of
    an evaluation (`evaluation.outcome_intervals`); `std` by outcome (over trials) adds `std X`.

    >>> outcome_line({"success": {"count": 2, "episodes": 2, "rate": 100.0, "low": 34.24, "high": 100.0}})
    'success 2/2 (100.0%, 95% CI 34.2-100.0)'
    """
    shown = []
    for outcome, r in intervals.items():
        spread = f", std {std[outcome]:.1f}" if std is not None else ""
        shown.append(
            f"{outcome} {r['count']}/{r['episodes']} ({r['rate']:.1f}%, 95% CI {r['low']:.1f}-{r['high']:.1f}{spread})"
        )
    return ", ".join(shown)
