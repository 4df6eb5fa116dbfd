"""World snapshots: SUMO's saved state file plus the Python side (`EpisodeState`, RNG state),
restorable any number of times.

SUMO can only save to a file, so each snapshot owns one file in the session's tmpfs folder; it is
deleted by `release()`, when the snapshot is garbage-collected, or with the session's folder.
"""

from __future__ import annotations

import contextlib
import itertools
import os
import weakref
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from wisemove_sumo.errors import SnapshotError
from wisemove_sumo.world.episode import EpisodeState

__all__ = ["Snapshot", "SnapshotError"]

_numbers = itertools.count()


def _remove(path: Path) -> None:
    with contextlib.suppress(FileNotFoundError):
        os.unlink(path)


class Snapshot:
    """A saved world; pass it to `World.restore` (of the same world) as often as needed."""

    __slots__ = ("__weakref__", "_finalizer", "episode", "path", "rng_state", "world_token")

    def __init__(self, world_token: int, directory: Path, episode: EpisodeState, rng_state: Mapping[str, Any]):
        self.world_token = world_token
        self.path = directory / f"snapshot-{next(_numbers)}.xml"
        """SUMO's saved state (`simulation.saveState`)."""
        self.episode = episode
        """The world's episode state at the snapshot, a private copy: restore copies it again."""
        self.rng_state = rng_state
        """The world's RNG state (`bit_generator.state`) at the snapshot."""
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
