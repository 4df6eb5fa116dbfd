"""A junction's `Situation` read from the running simulation (libsumo), one step at a time.

Each vehicle is placed on the link it takes: by its lane when it is inside the junction (an
internal lane of the link), else by the first of its next links (`vehicle.getNextLinks`) whose
internal lane is one of the junction's; its distance to that link's stop line is
`vehicle.getDrivingDistance` to the end of the incoming lane. The signals are the traffic
lights' live states (`trafficlight.getRedYellowGreenState`) at the links' indices.
"""

from __future__ import annotations

import libsumo

from wisemove_sumo.errors import UnsupportedJunctionError
from wisemove_sumo.world.junctions.logic import Junction, Link
from wisemove_sumo.world.junctions.rules import at_line
from wisemove_sumo.world.junctions.situation import Approach, Situation

HORIZON = 250.0
"""Vehicles farther than this from their stop line are left out [m] (at 18 m/s, 14 s away)."""
INVALID_DISTANCE = -1e9
"""`getDrivingDistance` answers about -2^30 (libsumo's INVALID_DOUBLE_VALUE) for a point off the route."""


def signals(junction: Junction) -> dict[int, str]:
    """The live signal state of every signalised link, by link index."""
    states: dict[str, str] = {}
    out = {}
    for link in junction.links:
        if link.tls:
            if link.tls not in states:
                states[link.tls] = libsumo.trafficlight.getRedYellowGreenState(link.tls)
            out[link.index] = states[link.tls][link.tls_index]
    return out


def _inside(junction: Junction, lane: str, position: float) -> tuple[Link, float] | None:
    link = junction.link_of_lane(lane)
    if link is None:
        return None
    before = 0.0
    for via in link.via:
        if via == lane:
            break
        before += libsumo.lane.getLength(via)
    return link, -(before + position)


def _ahead(junction: Junction, vid: str) -> tuple[Link, float] | None:
    entries = {link.via[0]: link for link in junction.links if link.via}
    for entry in libsumo.vehicle.getNextLinks(vid):
        link = entries.get(entry[4])
        if link is not None:
            end = libsumo.lane.getLength(link.from_lane)
            distance = libsumo.vehicle.getDrivingDistance(
                vid, link.from_edge, end, int(link.from_lane.rsplit("_", 1)[1])
            )
            return (link, distance) if distance > INVALID_DISTANCE else None
    return None


def approach(junction: Junction, vid: str) -> Approach | None:
    """Where vehicle `vid` is with respect to the junction, or None (not heading for it, past it, too far)."""
    place = _inside(junction, libsumo.vehicle.getLaneID(vid), libsumo.vehicle.getLanePosition(vid))
    if place is None:
        place = _ahead(junction, vid)
    if place is None or place[1] > HORIZON:
        return None
    link, distance = place
    seen = Approach(
        vid=vid,
        link=link.index,
        distance=distance,
        speed=libsumo.vehicle.getSpeed(vid),
        waiting=libsumo.vehicle.getWaitingTime(vid),
        length=libsumo.vehicle.getLength(vid),
    )
    if seen.waiting > 0.0 and at_line(seen):
        seen = seen._replace(has_stopped=True)
    return seen


def observe(junction: Junction, ego: str) -> Situation:
    """The junction now, for the ego `ego` (a vehicle of the simulation heading for the junction).

    Raises:
        UnsupportedJunctionError: the ego is not on its way through the junction.
    """
    me = approach(junction, ego)
    if me is None:
        raise UnsupportedJunctionError(
            f"Vehicle {ego!r} is not on its way through junction {junction.id!r} (within {HORIZON} m); "
            "give it a route through the junction."
        )
    others = tuple(
        seen for vid in libsumo.vehicle.getIDList() if vid != ego and (seen := approach(junction, vid)) is not None
    )
    return Situation(me, others, signals(junction))
