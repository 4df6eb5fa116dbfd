"""Why a junction or movement is refused, on hand-made plain networks built by the wheel's netconvert."""

from __future__ import annotations

import subprocess

import pytest

from wisemove_sumo.resources import sumo_binary
from wisemove_sumo.world.junctions.acceptance import NO_CAR_LANES, ONLY_TURNAROUNDS, TURNAROUND, judge
from wisemove_sumo.world.junctions.network import read_junctions

NODES = """<nodes>
    <node id="W" x="-100" y="0"/> <node id="J" x="0" y="0" type="priority"/> <node id="E" x="100" y="0"/>
    <node id="F" x="0" y="-100" type="priority"/> <node id="G" x="-100" y="-100"/> <node id="H" x="100" y="-100"/>
</nodes>
"""
EDGES = """<edges>
    <edge id="WJ" from="W" to="J" numLanes="1" speed="13.9"/>
    <edge id="JW" from="J" to="W" numLanes="1" speed="13.9"/>
    <edge id="JE" from="J" to="E" numLanes="1" speed="2" allow="pedestrian"/>
    <edge id="EJ" from="E" to="J" numLanes="1" speed="2" allow="pedestrian"/>
    <edge id="GF" from="G" to="F" numLanes="1" speed="2" allow="pedestrian bicycle"/>
    <edge id="FH" from="F" to="H" numLanes="1" speed="2" allow="pedestrian bicycle"/>
</edges>
"""


@pytest.fixture(scope="module")
def road_ends(tmp_path_factory):
    """J: a car road (W-J) that goes on only as a footway (J-E), so cars can only turn around at J;
    F: a junction of a cycle-and-foot path alone."""
    folder = tmp_path_factory.mktemp("road-ends")
    (folder / "n.nod.xml").write_text(NODES)
    (folder / "n.edg.xml").write_text(EDGES)
    net = folder / "n.net.xml"
    command = [sumo_binary("netconvert"), "-n", "n.nod.xml", "-e", "n.edg.xml", "-o", str(net)]
    subprocess.run(command, cwd=folder, check=True, capture_output=True)
    return read_junctions(net)


def test_a_road_end_where_cars_can_only_turn_around_is_refused(road_ends):
    verdict = judge(road_ends["J"])
    assert verdict.refused == ONLY_TURNAROUNDS
    assert {m.refused for m in verdict.movements if m.link.cars} == {TURNAROUND}


def test_a_junction_without_car_lanes_is_refused(road_ends):
    assert judge(road_ends["F"]).refused == NO_CAR_LANES
