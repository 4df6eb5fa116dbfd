"""What every high-level decider offers (`deciders.make_decider` makes one per mode)."""

from __future__ import annotations

from typing import Protocol

import numpy as np


class Decider(Protocol):
    """Picks the next option of a `HighLevelEnv`: `reset()` at an episode's start,
    `decide(observation) -> index | None` (None: no option applies), and `executed(index)` once the
    env has run it (MCTS keeps the matching subtree)."""

    def reset(self) -> None: ...
    def decide(self, observation: np.ndarray) -> int | None: ...
    def executed(self, action: int) -> None: ...
