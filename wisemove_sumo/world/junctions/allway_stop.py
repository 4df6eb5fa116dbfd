"""`allway_stop`: every link has state `w`: every vehicle stops at its line, and the one that has
waited longest by SUMO's waiting clock goes first (ties to the other vehicle, as
`predicates.first_in_line`). There is no gap: the turn is the right of way. While the ego has its
turn or is inside the junction, the world holds every vehicle at its line (`world.right_of_way`).
"""

from __future__ import annotations

from wisemove_sumo.world.junctions.rules import Threat, YieldingRule, at_line
from wisemove_sumo.world.junctions.situation import Situation


class AllwayStopRule(YieldingRule):
    """SUMO's `allway_stop` junction."""

    junction_type = "allway_stop"

    def priority_links(self, situation: Situation) -> frozenset[int]:
        """The foe links whose vehicle at the line has waited as long as the ego or longer (all foes
        while the ego has not stopped)."""
        ego = situation.ego
        foes = self.link(situation).foes
        if not (at_line(ego) and ego.has_stopped):
            return frozenset(foes)
        return frozenset(o.link for o in situation.others if o.link in foes and at_line(o) and o.waiting >= ego.waiting)

    def threats(self, situation: Situation) -> tuple[Threat, ...]:
        """None: the all-way stop has no gap to keep (the turn order is the rule)."""
        return ()

    def may_go(self, situation: Situation) -> bool:
        return self.first_in_line(situation)

    def has_way(self, situation: Situation) -> bool:
        return situation.ego.in_junction or self.first_in_line(situation)

    def npcs_to_hold(self, situation: Situation) -> frozenset[str]:
        if not self.has_way(situation):
            return frozenset()
        return frozenset(o.vid for o in situation.others if at_line(o))
