"""Which rule module answers for which SUMO junction type, and why the others are refused."""

from __future__ import annotations

from wisemove_sumo.errors import UnsupportedJunctionError
from wisemove_sumo.world.junctions.allway_stop import AllwayStopRule
from wisemove_sumo.world.junctions.logic import Junction
from wisemove_sumo.world.junctions.priority import PriorityRule
from wisemove_sumo.world.junctions.priority_stop import PriorityStopRule
from wisemove_sumo.world.junctions.right_before_left import RightBeforeLeftRule
from wisemove_sumo.world.junctions.rules import JunctionRule, YieldingRule
from wisemove_sumo.world.junctions.traffic_light import TrafficLightRule
from wisemove_sumo.world.traffic_bounds import TrafficBounds

RULES: dict[str, type[YieldingRule]] = {
    rule.junction_type: rule
    for rule in (PriorityRule, PriorityStopRule, AllwayStopRule, RightBeforeLeftRule, TrafficLightRule)
}
"""The junction types the world drives, each with its rule."""

REFUSED_TYPES: dict[str, str] = {
    "unregulated": "unregulated junction (SUMO lets every link go, with no right of way to read)",
    "traffic_light_unregulated": "traffic light without junction logic (its green links may conflict)",
    "traffic_light_right_on_red": "traffic light with right turns on red (no rule for it yet)",
    "rail_crossing": "rail crossing",
    "rail_signal": "rail signal",
    "zipper": "zipper merge (its order is negotiated by SUMO, not read from the request)",
    "dead_end": "dead end",
    "district": "district (a traffic assignment zone, not a junction)",
    "left_before_right": "left before right (no rule for it yet)",
}
"""Types without a rule, and what each is."""


def refusal(junction_type: str) -> str | None:
    """Why the world refuses a junction type, or None for a type with a rule."""
    if junction_type in RULES:
        return None
    return REFUSED_TYPES.get(junction_type, f"junction type {junction_type!r} has no rule")


def rule_for(junction: Junction, bounds: TrafficBounds | None = None) -> JunctionRule:
    """The right-of-way rule of the junction's type.

    Raises:
        UnsupportedJunctionError: (a NetworkShapeError) its type has no rule.
    """
    rule = RULES.get(junction.type)
    if rule is None:
        raise UnsupportedJunctionError(
            f"Junction {junction.id!r} is a {refusal(junction.type)}; the world drives the junction types "
            f"{sorted(RULES)}: pick another junction, or change its type in the network's .nod.xml and rebuild it."
        )
    return rule(junction, bounds)
