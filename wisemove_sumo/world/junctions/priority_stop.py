"""`priority_stop`: the minor road has stop signs (`s`): the ego stops at its line, then goes when it
is first in line among the stop-sign vehicles (SUMO's waiting clock) and no vehicle of the major
road can reach their conflict area within the critical gap (`gaps`: 6.5 s for a through movement,
the packaged two-way stop's `predicates.CRITICAL_GAP`). A major-road ego (`M`) goes.

The world holds the stop-sign vehicles at their line while the ego has the way or waits first in
line for its gap (SUMO's stop-sign drivers accept far smaller gaps and would go first; see
`world.right_of_way`), and any vehicle whose link yields to the ego's.
"""

from __future__ import annotations

from wisemove_sumo.world.junctions.logic import STOP_STATES
from wisemove_sumo.world.junctions.rules import YieldingRule, at_line
from wisemove_sumo.world.junctions.situation import Situation


class PriorityStopRule(YieldingRule):
    """SUMO's `priority_stop` junction."""

    junction_type = "priority_stop"

    def may_go(self, situation: Situation) -> bool:
        if self.must_stop(situation) and not self.first_in_line(situation):
            return False
        return super().may_go(situation)

    def npcs_to_hold(self, situation: Situation) -> frozenset[str]:
        waiting_first = self.must_stop(situation) and self.first_in_line(situation)
        if not (waiting_first or self.has_way(situation)):
            return frozenset()
        ego = situation.ego.link
        return frozenset(
            o.vid
            for o in situation.others
            if at_line(o)
            and (self.state(situation, o.link) in STOP_STATES or ego in self.junction.links[o.link].response)
        )
