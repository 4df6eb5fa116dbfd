"""World snapshots: SUMO's saved state file plus the Python side, restorable any number of times.

SUMO can only save to a file, so each snapshot owns one file in the session's tmpfs folder; it is
deleted by `release()`, when the snapshot is garbage-collected, or with the session's folder.
"""

from __future__ import annotations

import itertools
import os
import weakref
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from wisemove_sumo.errors import WiseMoveError
from wisemove_sumo.verifier import MonitorBank
from wisemove_sumo.world.bicycle import BicycleState
from wisemove_sumo.world.predicates import Flags, Leader
from wisemove_sumo.world.vehicles import DiscreteState, VehicleView

_numbers = itertools.count()


class SnapshotError(WiseMoveError, ValueError):
    """Raised when restoring a snapshot that is released or belongs to another world."""


@dataclass(frozen=True)
class WorldState:
    """Everything of a world that SUMO's state file does not hold."""

    started: bool
    ego: BicycleState | None
    jerk: float
    npc_routes: tuple[tuple[str, str], ...]
    npc_states: tuple[tuple[str, DiscreteState], ...]
    ego_state: DiscreteState
    highest_priority: bool
    held: frozenset[str]
    npc_collisions: int
    step_count: int
    outcome: Any
    violated_rule: str | None
    rules: MonitorBank
    rng_state: dict
    atoms: dict[str, bool] | None
    view: VehicleView | None
    others: tuple[VehicleView, ...]
    other_flags: tuple[Flags, ...]
    leader: Leader | None
    observation: np.ndarray | None


def _remove(path: Path) -> None:
    try:
        os.unlink(path)
    except FileNotFoundError:
        pass


class Snapshot:
    """A saved world; pass it to `World.restore` (of the same world) as often as needed."""

    __slots__ = ("world_token", "path", "state", "_finalizer", "__weakref__")

    def __init__(self, world_token: int, directory: Path, state: WorldState):
        self.world_token = world_token
        self.path = directory / f"snapshot-{next(_numbers)}.xml"
        self.state = state
        self._finalizer = weakref.finalize(self, _remove, self.path)

    @property
    def released(self) -> bool:
        """True once `release()` has run (or the file is gone with its session)."""
        return not self._finalizer.alive

    def release(self) -> None:
        """Deletes the state file now; the snapshot cannot be restored afterwards."""
        self._finalizer()

    def check(self, world_token: int) -> None:
        """Raises SnapshotError unless this snapshot can be restored into the world `world_token`."""
        if self.world_token != world_token:
            raise SnapshotError("This snapshot was taken from another World; restore it into the World that made it.")
        if self.released or not self.path.exists():
            raise SnapshotError(f"This snapshot has been released ({self.path.name} is gone); take a new one.")
