"""Reading SUMO's junction logic: request bit order, internal-lane chains, conflict areas, refusals."""

from __future__ import annotations

import math

import pytest
import sumolib

from wisemove_sumo.errors import NetworkFileError, UnsupportedJunctionError
from wisemove_sumo.resources import NET_FILE, ROUTE_FILE, TWO_WAY_STOP_NET_FILE
from wisemove_sumo.world.intersection import load_intersection
from wisemove_sumo.world.junctions.acceptance import NO_INTERNAL_LANES, judge
from wisemove_sumo.world.junctions.network import read_junctions
from wisemove_sumo.world.junctions.registry import RULES, rule_for
from wisemove_sumo.world.junctions.situation import Approach, Situation

TYPES = sorted(RULES)
CENTRE = "B1"
"""The generated grids' four-arm centre junction (see conftest)."""


def test_response_bit_j_of_link_i_means_i_yields_to_j():
    """The packaged two-way stop: the stop-sign links (2, 3) yield to the priority links (0, 1)."""
    c = read_junctions(TWO_WAY_STOP_NET_FILE)["C"]
    assert [k.state for k in c.links] == ["M", "M", "s", "s"]
    assert [set(k.response) for k in c.links] == [set(), set(), {0, 1}, {0, 1}]
    assert [set(k.foes) for k in c.links] == [{2, 3}, {2, 3}, {0, 1}, {0, 1}]


@pytest.mark.parametrize("junction_type", TYPES)
def test_request_bits_agree_with_sumolib(nets, junction_type):
    net = sumolib.net.readNet(str(nets[junction_type]), withInternal=True)
    node = net.getNode(CENTRE)
    junction = read_junctions(nets[junction_type])[CENTRE]
    conns = {node.getLinkIndex(c): c for c in node.getConnections() if c.getFrom().getFunction() != "internal"}
    assert sorted(conns) == [k.index for k in junction.links]
    for i, link in enumerate(junction.links):
        assert link.from_lane == conns[i].getFromLane().getID() and link.to_lane == conns[i].getToLane().getID()
        for j in range(len(junction.links)):
            assert (j in link.response) == node.forbids(conns[j], conns[i])
            assert (j in link.foes) == node.areFoes(i, j)


@pytest.mark.parametrize("junction_type", TYPES)
def test_links_follow_their_internal_lanes_and_every_foe_has_a_conflict_area(nets, junction_type):
    net = sumolib.net.readNet(str(nets[junction_type]), withInternal=True)
    junction = read_junctions(nets[junction_type])[CENTRE]
    assert len(junction.incoming) == len(junction.outgoing) == 4
    assert sorted(round(a.angle) for a in junction.incoming) == [0, 90, 180, 270]
    for link in junction.links:
        assert link.via and all(v.startswith(f":{CENTRE}_") for v in link.via)
        assert math.dist(link.shape[0], net.getLane(link.from_lane).getShape()[-1]) < 0.5
        assert math.dist(link.shape[-1], net.getLane(link.to_lane).getShape()[0]) < 0.5
        areas = junction.conflicts[link.index]
        assert {a.foe for a in areas} == set(link.foes)
        for area in areas:
            foe = junction.links[area.foe]
            assert 0.0 <= area.s <= link.length + 0.5 and 0.0 <= area.foe_s <= foe.length + 0.5
            assert area.kind == "merging" if foe.to_lane == link.to_lane else area.kind != "merging"


def test_left_turns_waiting_inside_the_junction_have_two_internal_lanes(nets):
    junction = read_junctions(nets["priority"])[CENTRE]
    lefts = [k for k in junction.links if k.direction == "l" and k.state == "m"]
    assert lefts and any(len(k.via) == 2 for k in lefts)
    assert all(len(k.via) == 1 for k in junction.links if k.direction == "s")


def test_today_junctions_give_today_must_stop_per_approach():
    """The module's `must_stop` per route of the packaged networks equals `RouteFrame.must_stop`."""
    for net_file, expected in ((NET_FILE, {"h": True, "v": True}), (TWO_WAY_STOP_NET_FILE, {"h": True, "v": False})):
        intersection = load_intersection(net_file, ROUTE_FILE)
        junction = read_junctions(net_file)["C"]
        rule = rule_for(junction)
        for route_id, frame in intersection.routes.items():
            for lane_index in range(len(frame.lane_offsets)):
                link = junction.link_between(f"{frame.edges[0]}_{lane_index}", f"{frame.edges[1]}_{lane_index}")
                assert link is not None
                situation = Situation(Approach("ego", link.index, distance=20.0, speed=5.0))
                assert rule.must_stop(situation) is frame.must_stop is expected[route_id]


def test_an_unregulated_junction_is_refused_by_name(nets):
    centre = next(j for j in read_junctions(nets["spider"]).values() if j.type == "unregulated")
    assert "unregulated" in judge(centre).refused
    with pytest.raises(UnsupportedJunctionError, match=r"unregulated.*priority_stop"):
        rule_for(centre)


def test_a_network_without_internal_lanes_is_refused(nets):
    junction = read_junctions(nets["no-internal"])[CENTRE]
    assert not junction.internal_lanes and judge(junction).refused == NO_INTERNAL_LANES


def test_a_missing_network_is_a_named_error(tmp_path):
    with pytest.raises(NetworkFileError, match=r"missing\.net\.xml"):
        read_junctions(tmp_path / "missing.net.xml")


def test_pedestrian_crossings_are_kept_apart_from_the_links(nets):
    junction = read_junctions(nets["crossings"])[CENTRE]
    plain = read_junctions(nets["priority"])[CENTRE]
    assert [(k.from_lane.split("_")[0], k.to_lane.split("_")[0]) for k in junction.links if k.cars] == [
        (k.from_edge, k.to_edge) for k in plain.links
    ]
    assert any(k.crossings for k in junction.links)
    assert all(min(k.crossings, default=len(junction.links)) >= len(junction.links) for k in junction.links)
    assert all(j < len(junction.links) for k in junction.links for j in k.response | k.foes)
    assert not any(a.edge.startswith(":") for a in junction.arms)


def test_every_rule_answers_on_every_drivable_movement_of_a_random_network(nets):
    junctions = read_junctions(nets["random"])
    verdicts = [judge(j) for j in junctions.values()]
    assert sum(v.accepted for v in verdicts) >= 10 and all(v.refused for v in verdicts if not v.accepted)
    for verdict in (v for v in verdicts if v.accepted):
        rule = rule_for(verdict.junction)
        links = verdict.junction.links
        for link in verdict.drivable:
            others = tuple(Approach(f"foe{k.index}", k.index, 10.0, 8.0) for k in links if k is not link)
            situation = Situation(Approach("ego", link.index, 3.0, 0.0, has_stopped=True), others)
            threats = rule.threats(situation)
            assert {t.link for t in threats} <= rule.priority_links(situation) <= link.response
            assert rule.may_go(situation) is (not threats)
