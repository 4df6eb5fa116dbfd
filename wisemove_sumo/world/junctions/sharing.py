"""Who shares a conflict area with the ego's path: phi2's "never share the intersection" at any junction.

At the packaged straight crossing every path crosses the ego's, so any vehicle in the junction
shares it. At a general junction several paths cross it at once without meeting (the opposite
right turn, the parallel straight on), and phi2 becomes "never share a conflict area with a foe's
path": a vehicle shares one with the ego when

1. its link is a foe of the ego's link (SUMO's `foes` bits, `logic.Link.foes`),
2. some part of its footprint is in the junction (the world's `in_intersection` flag), and
3. it has not cleared its conflict area with the ego's path (`logic.ConflictArea`, `conflicts`):
   its rear is not more than CLEAR_MARGIN past the conflict point along its own path, and
4. it is not standing short of it: a vehicle stopped (speed <= STOPPED_SPEED) with its front
   before the conflict point (a left turner waiting inside the junction for the ego's stream, at
   SUMO's internal stop line) is not in the area, and its waiting is what lets the ego cross.

A vehicle on the ego's own link ahead of it is its leader (`veh_ahead`), not a conflict.
"""

from __future__ import annotations

from collections.abc import Set

from wisemove_sumo.world.junctions.logic import ConflictArea, Junction
from wisemove_sumo.world.junctions.situation import Approach, Situation
from wisemove_sumo.world.predicates import STOPPED_SPEED


def clear_margin(junction: Junction, ego_link: int) -> float:
    """How far past the conflict point a foe's rear must be to have cleared the area [m]: the width
    of the ego's lane through the junction. At a right angle the ego's lane spans half of it either
    side of the point; the whole width still covers a crossing as flat as 30 degrees."""
    return junction.links[ego_link].width


def in_conflict_area(foe: Approach, area: ConflictArea, margin: float) -> bool:
    """Conditions 3 and 4 of the module docstring for one foe and its conflict area."""
    front = -foe.distance
    if front - foe.length > area.foe_s + margin:
        return False  # cleared
    return not (foe.speed <= STOPPED_SPEED and front < area.foe_s)


def sharing_foes(junction: Junction, situation: Situation, inside: Set[str]) -> tuple[str, ...]:
    """Ids of the vehicles that share a conflict area with the ego's path (the module docstring);
    `inside`: the ids of the vehicles with some part in the junction (most steps none: then no
    conflict area is looked up)."""
    if not inside:
        return ()
    ego = junction.links[situation.ego.link]
    areas = {area.foe: area for area in junction.conflicts[ego.index]}
    margin = clear_margin(junction, ego.index)
    return tuple(
        other.vid
        for other in situation.others
        if other.link in ego.foes
        and other.vid in inside
        and (other.link not in areas or in_conflict_area(other, areas[other.link], margin))
    )
