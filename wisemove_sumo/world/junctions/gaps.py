"""The critical gap the ego needs before a yielding move, and a foe's earliest arrival at a conflict area.

The critical gaps are the Highway Capacity Manual's base critical headways at a two-way stop across
a two-lane major street (HCM 6th ed., Exhibit 20-11): 4.1 s for a left turn from the major road
(the permissive left turn across oncoming traffic), 6.2 s for a right turn, 6.5 s for a through
movement and 7.1 s for a left turn from the minor road. The through value is the one the packaged
two-way stop has used all along (`predicates.CRITICAL_GAP`, with its adaptation in docs/junctions.md).
"""

from __future__ import annotations

import math

from wisemove_sumo.world.junctions.logic import ConflictArea, Junction, Link
from wisemove_sumo.world.junctions.situation import Approach
from wisemove_sumo.world.predicates import CRITICAL_GAP, travel_time
from wisemove_sumo.world.traffic_bounds import TrafficBounds

MAJOR_LEFT_GAP = 4.1
"""Left turn from the major road, across oncoming traffic [s] (HCM Exhibit 20-11)."""
MINOR_RIGHT_GAP = 6.2
"""Right turn from the minor road [s]."""
MINOR_THROUGH_GAP = CRITICAL_GAP
"""Through movement from the minor road [s] (6.5 s)."""
MINOR_LEFT_GAP = 7.1
"""Left turn (or turnaround) from the minor road [s]."""


def on_major_road(junction: Junction, link: Link) -> bool:
    """Some link of the link's incoming edge is a major link (`M`): the ego turns off the major road
    rather than crossing it. (A traffic light's links are all `O` in the network file; there the
    live `g` says it, see `critical_gap`.)"""
    return any(k.state == "M" for k in junction.links if k.from_edge == link.from_edge)


def critical_gap(junction: Junction, link: Link, state: str) -> float:
    """The gap [s] the ego needs on its yielding link: a left turn from the major road, or at a
    permissive green (`g`), needs 4.1 s; else by direction, 6.2 s right, 6.5 s straight, 7.1 s left."""
    if link.direction in "rR":
        return MINOR_RIGHT_GAP
    if link.direction == "s":
        return MINOR_THROUGH_GAP
    if state == "g" or on_major_road(junction, link):
        return MAJOR_LEFT_GAP
    return MINOR_LEFT_GAP


def arrival_time(foe: Approach, link: Link, area: ConflictArea, bounds: TrafficBounds) -> float:
    """When the foe can be at the conflict area at the earliest [s]: 0 while its footprint may cover
    the point (front past it, rear not), inf once its rear has passed it, else the shortest time
    to it accelerating at `bounds.accel` up to its lane's limit x `bounds.speed_factor`."""
    to_area = foe.distance + area.foe_s
    if to_area <= 0.0:
        return 0.0 if to_area + foe.length >= 0.0 else math.inf
    return travel_time(to_area, foe.speed, bounds.accel, link.speed_limit * bounds.speed_factor)
