"""The committed network matches its plain sources and has the modelled shape: a four-way all-way stop at
the origin, two-lane straight roads, a convex junction."""

from __future__ import annotations

import sumolib

from wisemove_sumo.resources import NET_FILE, ROUTE_FILE
from wisemove_sumo.world.network_build import build_network


def test_committed_net_is_rebuilt_identically_from_its_sources(tmp_path):
    rebuilt = build_network(tmp_path / "intersection.net.xml")
    assert rebuilt.read_text() == NET_FILE.read_text(), (
        "intersection.net.xml differs from what its sources build: run `python scripts/build_network.py`"
    )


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
