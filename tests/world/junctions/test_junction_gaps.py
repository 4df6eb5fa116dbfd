"""The critical gaps by movement and a foe's earliest arrival at a conflict area."""

from __future__ import annotations

import math

from wisemove_sumo.world.junctions.gaps import arrival_time, critical_gap
from wisemove_sumo.world.junctions.network import read_junctions
from wisemove_sumo.world.junctions.rules import DEFAULT_BOUNDS
from wisemove_sumo.world.junctions.situation import Approach
from wisemove_sumo.world.predicates import travel_time


def test_gaps_follow_the_movement_and_the_road(nets):
    junction = read_junctions(nets["priority"])["B1"]
    gaps = {(k.direction, k.state, k.from_edge): critical_gap(junction, k, k.state) for k in junction.links}
    major_edges = {k.from_edge for k in junction.links if k.state == "M"}
    for (direction, _, edge), gap in gaps.items():
        expected = {"r": 6.2, "s": 6.5, "l": 4.1 if edge in major_edges else 7.1}[direction]
        assert gap == expected
    assert {4.1, 7.1} <= set(gaps.values())
    left = next(k for k in junction.links if k.direction == "l" and k.from_edge not in major_edges)
    assert critical_gap(junction, left, "g") == 4.1


def test_arrival_is_zero_while_the_foe_covers_the_point_and_inf_once_past(nets):
    junction = read_junctions(nets["priority"])["B1"]
    link = next(k for k in junction.links if k.state == "m" and k.direction == "s")
    area = junction.conflicts[link.index][0]
    foe = junction.links[area.foe]
    bounds = DEFAULT_BOUNDS
    ahead = Approach("f", foe.index, distance=30.0, speed=5.0)
    top = foe.speed_limit * bounds.speed_factor
    assert arrival_time(ahead, foe, area, bounds) == travel_time(30.0 + area.foe_s, 5.0, bounds.accel, top)
    covering = Approach("f", foe.index, distance=-area.foe_s - 2.0, speed=5.0, length=5.0)
    assert arrival_time(covering, foe, area, bounds) == 0.0
    past = Approach("f", foe.index, distance=-area.foe_s - 6.0, speed=5.0, length=5.0)
    assert arrival_time(past, foe, area, bounds) == math.inf
