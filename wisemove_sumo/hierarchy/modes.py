"""The high-level modes: who chooses the next option of an options graph, and what each one needs.

A graph's `"mode"`, every `--mode` and every experiment row name one of MODES. The graph checks at
load that it has what its mode needs; the executor and the experiments read whether a mode plans.
Each mode's decider is `deciders.DECIDERS[name]` (one module per mode in `deciders/`; a test keeps
the two registries naming the same modes): a new mode is its `Mode` here and its decider there.
"""

from __future__ import annotations

from dataclasses import dataclass

from wisemove_sumo.errors import ConfigError


@dataclass(frozen=True)
class Mode:
    """One way of choosing options."""

    name: str
    description: str
    plans: bool = False
    """It searches on world snapshots: its episodes cost far more, its memory grows with SUMO's
    restores (the executor gives it fresh workers), and the graph's MCTS settings count for it."""
    uses_high_level_policy: bool = False
    """It reads the graph's `high_level_policy` (which must then exist)."""
    needs_rules: bool = False
    """It reads the graph's manual rules (which must then be given)."""


MODES: dict[str, Mode] = {
    m.name: m
    for m in (
        Mode("rl", "the graph's DQN chooses greedily among the available options", uses_high_level_policy=True),
        Mode(
            "mcts",
            "tree search on world snapshots chooses, with the DQN as prior and rollout policy",
            plans=True,
            uses_high_level_policy=True,
        ),
        Mode("manual", "the graph's own propositional rules choose", needs_rules=True),
    )
}
"""Every mode by its name, in the order the CLI lists them."""


def mode(name: str) -> Mode:
    """The mode called `name`.

    Raises:
        ConfigError: no such mode (the message lists them).
    """
    if name not in MODES:
        names = list(MODES)
        raise ConfigError(f"Unknown high-level mode {name!r}; choose {', '.join(names[:-1])} or {names[-1]}.")
    return MODES[name]
