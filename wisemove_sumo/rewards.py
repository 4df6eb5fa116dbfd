"""Rewards (paper, eq. (4)): minus a weighted Euclidean norm of errors each step, plus terminal rewards."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass


@dataclass(frozen=True)
class TerminalRewards:
    """Paid once, on the step an episode (or option) ends."""

    success: float = 200.0
    violation: float = -200.0
    collision: float = -200.0
    off_road: float = -200.0


def weighted_norm(errors: Mapping[str, float], weights: Mapping[str, float]) -> float:
    """sqrt(sum_i w_i e_i^2) over the errors that have a weight (paper: the instantaneous cost)."""
    return math.sqrt(sum(w * errors[name] ** 2 for name, w in weights.items() if w))
