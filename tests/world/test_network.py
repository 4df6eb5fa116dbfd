"""The committed networks match their plain sources and have the modelled shape: a four-way all-way stop
at the origin, two-lane straight roads, a convex junction; the two-way stop is the same roads with stop
signs on the ego's road only."""

from __future__ import annotations

import pytest
import sumolib

from wisemove_sumo.resources import NET_FILE, NETWORK_DIR, ROUTE_FILE, TWO_WAY_STOP_NET_FILE
from wisemove_sumo.world.network_build import ALLWAY_STOP, NETWORKS, TWO_WAY_STOP, build_network


@pytest.mark.parametrize("network", NETWORKS, ids=lambda n: n.name)
def test_committed_net_is_rebuilt_identically_from_its_sources(tmp_path, network):
    rebuilt = build_network(network, tmp_path / network.net_file)
    assert rebuilt.read_text() == (NETWORK_DIR / network.net_file).read_text(), (
        f"{network.net_file} differs from what its sources build: run `python scripts/build_network.py`"
    )


def test_the_packaged_net_files_are_the_built_ones():
    assert NETWORK_DIR / ALLWAY_STOP.net_file == NET_FILE
    assert NETWORK_DIR / TWO_WAY_STOP.net_file == TWO_WAY_STOP_NET_FILE
    assert {p.name for p in NETWORK_DIR.glob("*.net.xml")} == {n.net_file for n in NETWORKS}


def test_the_two_way_stop_has_the_same_roads_and_stop_signs_on_the_egos_road_only():
    allway = sumolib.net.readNet(str(NET_FILE), withInternal=True)
    two_way = sumolib.net.readNet(str(TWO_WAY_STOP_NET_FILE), withInternal=True)
    assert two_way.getNode("C").getType() == "priority_stop"
    assert two_way.getNode("C").getShape() == allway.getNode("C").getShape()
    for edge in allway.getEdges(withInternal=True):
        twin = two_way.getEdge(edge.getID())
        assert [lane.getShape() for lane in twin.getLanes()] == [lane.getShape() for lane in edge.getLanes()]
        assert twin.getSpeed() == edge.getSpeed()
    states = {
        c.getFrom().getID(): c.getState()
        for e in two_way.getEdges(withInternal=False)
        for connections in e.getOutgoing().values()
        for c in connections
    }
    assert states == {"W2C": "s", "N2C": "M"}  # the ego's road (route h) stops, the crossing road has priority


def test_net_is_an_allway_stop_at_the_origin_with_two_lane_straight_roads():
    net = sumolib.net.readNet(str(NET_FILE), withInternal=True)
    centre = net.getNode("C")
    assert centre.getType() == "allway_stop"
    assert centre.getCoord() == (0.0, 0.0)
    for edge_id in ("W2C", "C2E", "N2C", "C2S"):
        edge = net.getEdge(edge_id)
        assert edge.getLaneNumber() == 2
        assert all(abs(lane.getWidth() - 3.5) < 1e-9 for lane in edge.getLanes())
        assert abs(edge.getSpeed() - 11.11) < 1e-9
    links = [
        (c.getFrom().getID(), c.getTo().getID(), c.getFromLane().getIndex(), c.getToLane().getIndex())
        for e in net.getEdges(withInternal=False)
        for c in e.getOutgoing().get(net.getEdge("C2E"), []) + e.getOutgoing().get(net.getEdge("C2S"), [])
    ]
    assert sorted(links) == [("N2C", "C2S", 0, 0), ("N2C", "C2S", 1, 1), ("W2C", "C2E", 0, 0), ("W2C", "C2E", 1, 1)]


def test_routes_have_deterministic_vtypes():
    vtypes = {t.id: t for t in sumolib.xml.parse(str(ROUTE_FILE), "vType")}
    assert set(vtypes) == {"aggressive", "cautious", "reckless", "ego"}
    for vtype in vtypes.values():
        assert float(vtype.sigma) == 0.0 and float(vtype.speedDev) == 0.0
        assert not any(name.startswith("jmIgnore") for name in vtype._fields)
    routes = {r.id: r.edges.split() for r in sumolib.xml.parse(str(ROUTE_FILE), "route")}
    assert routes == {"h": ["W2C", "C2E"], "v": ["N2C", "C2S"]}
    assert not list(sumolib.xml.parse(str(ROUTE_FILE), ["vehicle", "flow"]))
