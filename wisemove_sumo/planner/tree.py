"""The search tree of the option planner: one node per option sequence, each with its episode's snapshot."""

from __future__ import annotations

from dataclasses import dataclass, field

from wisemove_sumo.errors import SnapshotError
from wisemove_sumo.hierarchy.high_level_env import HighLevelSnapshot


@dataclass(eq=False)
class SearchNode:
    """A state reached by a sequence of options from the root.

    The node owns the snapshot of its state (the world and the env's last option, which the edges
    depend on), so expanding one of its children restores the episode once (from here), instead of
    replaying the options from the root.
    """

    snapshot: HighLevelSnapshot | None
    mask: tuple[bool, ...]
    """Which options are available here."""
    prior: tuple[float, ...]
    """The high-level policy's prior over options (0 where masked)."""
    terminal_value: float | None = None
    """+1 success, -1 failure, when the episode ends here; None otherwise."""
    reward: float = 0.0
    """Progress value of the edge into this node (used when it is a leaf)."""
    children: dict[int, SearchNode] = field(default_factory=dict)
    visits: list[int] = field(default_factory=list)
    value_sum: list[float] = field(default_factory=list)
    total_visits: int = 0
    """sum(visits), kept up to date by `record` (PUCT reads it at every selection)."""

    def __post_init__(self) -> None:
        if not self.visits:
            self.visits = [0] * len(self.mask)
            self.value_sum = [0.0] * len(self.mask)
        self.total_visits = sum(self.visits)

    def saved_state(self) -> HighLevelSnapshot:
        """The node's snapshot, to restore the world to it.

        Raises:
            SnapshotError: the node is terminal (it keeps no snapshot) or has been released.
        """
        if self.snapshot is None:
            raise SnapshotError("This search node holds no snapshot (terminal or released); it cannot be expanded.")
        return self.snapshot

    def record(self, action: int, value: float) -> None:
        """Backs up one simulation's `value` through the edge `action`."""
        self.visits[action] += 1
        self.value_sum[action] += value
        self.total_visits += 1

    def q(self, action: int) -> float:
        """Mean value of `action` (0 before any visit)."""
        n = self.visits[action]
        return self.value_sum[action] / n if n else 0.0

    def release(self) -> None:
        """Frees this node's snapshot file and those of its whole subtree."""
        stack = [self]
        while stack:
            node = stack.pop()
            if node.snapshot is not None:
                node.snapshot.release()
                node.snapshot = None
            stack.extend(node.children.values())
