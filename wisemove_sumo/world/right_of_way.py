"""The junction's rule for NPCs facing the ego, which SUMO cannot apply by itself.

SUMO 1.28 does not reliably register a vehicle that `moveToXY` drives as an approaching foe at the
junction (measured: an NPC stops at its line, then crosses while the ego has waited there far
longer; yet SUMO's NPCs do wait for a creeping ego whose SUMO waiting time is the longest, which
is why `DiscreteState.waited` runs on SUMO's clock). So the world applies the
rule for SUMO: while the ego holds the right of way (`highest_priority`), is first in line at the
stop or is inside the junction, NPCs of the approaches that must stop (every one at an all-way stop,
the stop road's at a two-way stop) that have not yet entered the junction are held at their stop
line. They are released once the ego has crossed. A priority road's NPCs are never held: they do not
yield to a vehicle coming from a stop sign, and the ego's gap (`predicates.priority_road_clear`) is
what keeps it clear of them.

The world is the only arbiter between the ego and those NPCs: each of them ignores the ego at the
junction (`junctionModel.ignoreIDs`), so SUMO's half view of the ego cannot stand against the
world's rule (without it, an NPC whose turn it was by both clocks can stand at its line yielding
to the ego while the ego waits for it, until the episode times out). A reckless driver and a
priority road's driver keep seeing the ego: neither is held, and they may still brake for it.

This includes NPCs of the ego's own road in the other lane: SUMO lets two lanes of one road cross
together (their links do not conflict), but the turn is the ego's alone. (phi2 does not count a
vehicle in that lane, `predicates.beside_or_behind`: it moves beside the ego, never across its
path; the holding keeps the turns in order.)
"""

from __future__ import annotations

from collections.abc import Sequence, Set

from wisemove_sumo.errors import NetworkShapeError
from wisemove_sumo.world.intersection import RouteFrame
from wisemove_sumo.world.predicates import Flags
from wisemove_sumo.world.vehicles import VehicleView


def check_ego_approach(route: RouteFrame) -> None:
    """The world models the ego on an approach that must stop (its atoms and phi1 assume a stop sign).

    Raises:
        NetworkShapeError: the ego's route is a priority road.
    """
    if not route.must_stop:
        raise NetworkShapeError(
            f"The ego's route {route.route_id!r} is the junction's priority road; the world models the ego "
            "at a stop sign: give its edges the lower priority in the network's .edg.xml and rebuild it."
        )


def npcs_to_hold(
    ego: VehicleView,
    atoms: dict[str, bool],
    others: Sequence[VehicleView],
    other_flags: Sequence[Flags],
    ego_first: bool,
    exempt: Set[str] = frozenset(),
) -> frozenset[str]:
    """Ids of the NPCs that must wait at their stop line this step; never those in `exempt` (the
    drivers who do not keep the rule: a reckless one runs its stop line whoever has the way) nor
    those of a priority road.

    `ego_first` (`predicates.first_in_line`): the ego's turn among the stop approaches. At an
    all-way stop it is the right of way itself; at a two-way stop it also holds the later
    stop-road NPCs while the ego waits for its gap (SUMO's stop-sign drivers accept far smaller
    gaps, and would otherwise go first).
    """
    ego_has_way = (atoms["highest_priority"] or atoms["in_intersection"] or ego_first) and not atoms[
        "past_intersection"
    ]
    if not ego_has_way:
        return frozenset()
    return frozenset(
        o.vid
        for o, f in zip(others, other_flags, strict=True)
        if o.s <= 0.0
        and (f.in_stop_region or f.stopped)
        and not f.in_intersection
        and o.vid not in exempt
        and o.route.must_stop
    )
