"""Manual mode: the options graph's own rules pick the next option (paper, section 3.2)."""

from __future__ import annotations

from wisemove_sumo.hierarchy.graph import OptionsGraph, RuleBook
from wisemove_sumo.hierarchy.high_level_env import HighLevelEnv


class ManualPolicy:
    """Deterministic high-level choice: the first rule of the current node that holds and whose
    option is available (the start node's rules before the first decision)."""

    def __init__(self, graph: OptionsGraph):
        self.graph = graph
        self.conditions = RuleBook()
        self.index = {alias: i for i, alias in enumerate(graph.aliases)}

    def choose(self, env: HighLevelEnv) -> int | None:
        """The index of the next option, or None when no rule applies (a dead end)."""
        current = self.graph.start if env.last is None else self.graph.aliases[env.last]
        mask = env.action_mask()
        atoms = env.world.atoms
        for rule in self.graph.rules.get(current, ()):
            if mask[self.index[rule.to]] and self.conditions.holds(rule.when, atoms):
                return self.index[rule.to]
        return None
