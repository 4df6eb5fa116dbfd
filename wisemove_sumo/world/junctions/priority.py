"""`priority`: the major road (`M`) goes; a minor link (`m`) does not stop but yields to its
`response` links, and goes when no vehicle on them can reach their conflict area within the
critical gap (`gaps`). All of it is `rules.YieldingRule`."""

from __future__ import annotations

from wisemove_sumo.world.junctions.rules import YieldingRule


class PriorityRule(YieldingRule):
    """SUMO's `priority` junction."""

    junction_type = "priority"
