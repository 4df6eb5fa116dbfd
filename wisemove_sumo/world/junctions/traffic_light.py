"""`traffic_light`: the ego's link's state is its signal's, read every step
(`trafficlight.getRedYellowGreenState`, static or actuated programs alike, as SUMO runs them):

* red (`r`) or red-yellow (`u`): stop;
* yellow (`y`, `Y`): stop if the ego can at `YELLOW_DECEL`, else go on;
* green with priority (`G`): go; permissive green (`g`, a left turn across oncoming traffic): yield
  to the `response` links not at red whose vehicles can reach the conflict area within the
  critical gap (4.1 s for a left turn, `gaps`);
* off (`O` go, `o` blinking: yield as a minor road) and `s` (stop, then yield) as at a junction
  without signal.
"""

from __future__ import annotations

from wisemove_sumo.world.junctions.logic import RED_STATES
from wisemove_sumo.world.junctions.rules import YieldingRule
from wisemove_sumo.world.junctions.situation import Situation

YELLOW_DECEL = 3.0
"""At yellow the ego must stop if it can at this deceleration [m/s^2]: 10 ft/s^2, the braking
the ITE's kinematic formula for the yellow change interval assumes (ITE, Traffic Engineering
Handbook), so a driver who cannot stop with it is the one the yellow time lets through."""

YELLOW_STATES = frozenset("yY")


class TrafficLightRule(YieldingRule):
    """SUMO's `traffic_light` junction."""

    junction_type = "traffic_light"

    def must_stop(self, situation: Situation) -> bool:
        state = self.state(situation, situation.ego.link)
        if state in RED_STATES:
            return True
        if state in YELLOW_STATES:
            ego = situation.ego
            return not ego.in_junction and ego.distance >= ego.speed**2 / (2.0 * YELLOW_DECEL)
        return super().must_stop(situation)
