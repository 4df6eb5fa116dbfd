"""Which NPCs the world holds at their line while the ego has the right of way (at the all-way stop here;
the two-way stop's holding is in test_two_way_stop)."""

from __future__ import annotations

import math

from wisemove_sumo.world.config import WorldConfig
from wisemove_sumo.world.intersection import load_intersection
from wisemove_sumo.world.predicates import Flags
from wisemove_sumo.world.right_of_way import npcs_to_hold
from wisemove_sumo.world.vehicles import VehicleView, make_view

ROUTES = load_intersection(WorldConfig().net_file, WorldConfig().route_file).routes
EGO = make_view("ego", ROUTES["h"], -4.0, -1.75, math.pi / 2, 0.0, 0.0, 4.5, 1.8)
HAS_WAY = {"highest_priority": True, "in_intersection": False, "past_intersection": False}


def npc(vid: str, s: float) -> VehicleView:
    """An NPC on the crossing road (route v runs south along x = 0), front bumper `s` past its stop line."""
    return make_view(vid, ROUTES["v"], -1.75, 3.5 - s, math.pi, 0.0, 0.0, 4.5, 1.8)


WAITING = Flags(in_stop_region=True, in_intersection=False, halting=True, stopped=True)
ROLLING_IN = Flags(in_stop_region=True, in_intersection=False, halting=False, stopped=False)
FAR = Flags(in_stop_region=False, in_intersection=False, halting=False, stopped=False)
INSIDE = Flags(in_stop_region=False, in_intersection=True, halting=False, stopped=False)


def test_while_the_ego_has_the_way_npcs_at_their_line_wait_and_the_others_drive_on():
    others = [npc("at_line", -1.0), npc("arriving", -3.0), npc("far", -30.0), npc("crossing", 2.0)]
    held = npcs_to_hold(EGO, HAS_WAY, others, [WAITING, ROLLING_IN, FAR, INSIDE], True)
    assert held == {"at_line", "arriving"}  # in the junction already: let it clear; far: not yet there


def test_nobody_is_held_without_the_egos_right_of_way_or_after_it_has_crossed():
    others, flags = [npc("at_line", -1.0)], [WAITING]
    assert npcs_to_hold(EGO, {**HAS_WAY, "highest_priority": False}, others, flags, False) == frozenset()
    assert npcs_to_hold(EGO, {**HAS_WAY, "past_intersection": True}, others, flags, True) == frozenset()
    inside = {"highest_priority": False, "in_intersection": True, "past_intersection": False}
    assert npcs_to_hold(EGO, inside, others, flags, False) == {"at_line"}  # the ego in the junction keeps the way


def test_drivers_who_break_the_rule_are_never_held():
    others = [npc("reckless", -1.0), npc("aggressive", -1.5)]
    assert npcs_to_hold(EGO, HAS_WAY, others, [WAITING, WAITING], True, exempt={"reckless"}) == {"aggressive"}
