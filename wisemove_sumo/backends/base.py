"""One controller interface for learned and programmed low-level policies (paper, section 3.2)."""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

from wisemove_sumo.world import World


@runtime_checkable
class Controller(Protocol):
    """Anything that drives an option: features (and, for programmed rules, the world) in,
    a normalised action (a / a_max, rho / rho_max) in [-1, 1]^2 out."""

    def act(self, features: np.ndarray, world: World) -> np.ndarray:
        """The action for this step."""
        ...
