"""The all-way stop's rule for NPCs facing the ego, which SUMO cannot apply by itself.

SUMO 1.28 does not register a vehicle that `moveToXY` drives as an approaching foe at the
junction (measured: an NPC stops at its line, then crosses while the ego has waited there far
longer). So the world applies the rule for SUMO: while the ego holds the right of way
(`highest_priority`) or is inside the junction, NPCs that have not yet entered the junction are
held at their stop line. They are released once the ego has crossed.

This includes NPCs of the ego's own road in the other lane: SUMO lets two lanes of one road cross
together (their links do not conflict), but phi2 gives the ego the junction to itself.
"""

from __future__ import annotations

from collections.abc import Sequence, Set

from wisemove_sumo.world.predicates import Flags
from wisemove_sumo.world.vehicles import VehicleView


def npcs_to_hold(
    ego: VehicleView,
    atoms: dict[str, bool],
    others: Sequence[VehicleView],
    other_flags: Sequence[Flags],
    exempt: Set[str] = frozenset(),
) -> frozenset[str]:
    """Ids of the NPCs that must wait at their stop line this step; never those in `exempt` (the
    drivers who do not keep the rule: a reckless one runs its stop line whoever has the way)."""
    ego_has_way = (atoms["highest_priority"] or atoms["in_intersection"]) and not atoms["past_intersection"]
    if not ego_has_way:
        return frozenset()
    return frozenset(
        o.vid
        for o, f in zip(others, other_flags, strict=True)
        if o.s <= 0.0 and (f.in_stop_region or f.stopped) and not f.in_intersection and o.vid not in exempt
    )
