"""`right_before_left`: every link has state `=`, and its `response` bits name the links coming from
its right (and, for a left turn, the oncoming ones), which it yields to without stopping: the ego
goes when no vehicle on them can reach their conflict area within the critical gap.

SUMO breaks the deadlock of vehicles on every arm waiting for their right (its drivers go after a
wait); the rule here does not: with a vehicle waiting on each arm's right, the ego never may go.
"""

from __future__ import annotations

from wisemove_sumo.world.junctions.rules import YieldingRule


class RightBeforeLeftRule(YieldingRule):
    """SUMO's `right_before_left` junction."""

    junction_type = "right_before_left"
