"""Movements read from the connections: ego routes by pair or turn word, NPC routes with turn
shares, start ranges against the lanes upstream; on the packaged nets and generated ones."""

from __future__ import annotations

import re

import pytest

from wisemove_sumo.errors import MovementError, StartRangeError
from wisemove_sumo.resources import NET_FILE
from wisemove_sumo.world.movements import check_start_range, movements, npc_routes, resolve_route
from wisemove_sumo.world.path_from_net import read_net, route_path


def test_the_paper_junction_has_two_straight_movements_with_their_links():
    net = read_net(NET_FILE)
    found = movements(net, "C")
    assert [(m.incoming, m.outgoing, m.turn) for m in found] == [("N2C", "C2S", "straight"), ("W2C", "C2E", "straight")]
    west = found[1]
    assert [(link.from_index, link.to_index, link.via, link.state) for link in west.links] == [
        (0, 0, (":C_2_0",), "w"),
        (1, 1, (":C_2_1",), "w"),
    ]
    assert [link.index for link in west.links] == [2, 3]  # the rows of C's <request> table
    assert {(link.tls, link.tls_index) for link in west.links} == {("", -1)}
    assert resolve_route(net, "C", "W2C", "straight") == west == resolve_route(net, "C", "W2C", ["W2C", "C2E"])


def test_turn_words_resolve_from_the_connections_directions(generated_nets):
    net = read_net(generated_nets["grid-tls"])
    turns = {turn: resolve_route(net, "B1", "A1B1", turn).outgoing for turn in ("straight", "left", "right")}
    assert turns == {"straight": "B1C1", "left": "B1B2", "right": "B1B0"}
    left = resolve_route(net, "B1", "A1B1", "left")
    assert left.direction == "l" and len(left.links[0].via) == 2  # a left turn waits at an internal junction
    assert (left.links[0].tls, left.links[0].tls_index, left.links[0].state) == ("B1", 18, "o")
    assert resolve_route(net, "B1", "A1B1", "straight").links[0].tls_index == 16  # as the net's tl/linkIndex say


def test_a_missing_or_ambiguous_turn_lists_the_movements_that_exist(generated_nets):
    ring = read_net(generated_nets["spider-allway"])  # B1: a three-arm junction of the ring, no straight on
    message = (
        "Turning straight from 'C1B1' at junction 'B1' is no movement; the movements from 'C1B1' are "
        "['C1B1', 'B1B2'] (right, dir 'r'); ['C1B1', 'B1B5'] (left, dir 'l'). Give the route as "
        "[incoming edge, outgoing edge]."
    )
    with pytest.raises(MovementError, match=f"^{re.escape(message)}$"):
        resolve_route(ring, "B1", "C1B1", "straight")
    centre = read_net(generated_nets["spider-centre"])  # five arms: a right ('r') and a sharp right ('R')
    with pytest.raises(
        MovementError, match=r"Turning right from 'B1A1' at junction 'A1' is 2 movements; .*'A1B2'.*'A1B3'"
    ):
        resolve_route(centre, "A1", "B1A1", "right")
    assert resolve_route(centre, "A1", "B1A1", ["B1A1", "A1B3"]).direction == "R"
    with pytest.raises(MovementError, match=r"No connection from 'B1A1' into 'A1B1' at junction 'A1'"):
        resolve_route(centre, "A1", "B1A1", ["B1A1", "A1B1"])  # the turnaround is no route
    with pytest.raises(MovementError, match=r"Unknown turn 'lft'. Did you mean 'left'\?"):
        resolve_route(centre, "A1", "B1A1", "lft")
    with pytest.raises(MovementError, match=r"Edge 'B1A2' does not lead into junction 'A1'. Did you mean 'B1A1'\?"):
        movements(centre, "A1", "B1A2")
    with pytest.raises(MovementError, match=r"Junction 'Z9' is not in the network"):
        movements(centre, "Z9")


def test_npc_routes_share_each_incoming_edge_by_turn(generated_nets):
    net = read_net(generated_nets["grid-tls"])
    even = npc_routes(net, "B1")
    assert len(even) == 12 and all(r.movement.turn != "turnaround" for r in even)
    for edge in {r.movement.incoming for r in even}:
        assert [r.share for r in even if r.movement.incoming == edge] == pytest.approx([1 / 3] * 3)
    weighted = {
        (r.movement.incoming, r.movement.turn): r.share for r in npc_routes(net, "B1", {"straight": 2, "left": 1})
    }
    assert weighted[("A1B1", "straight")] == pytest.approx(2 / 3) and weighted[("A1B1", "left")] == pytest.approx(1 / 3)
    assert ("A1B1", "right") not in weighted
    centre = read_net(generated_nets["spider-centre"])
    rights = [r for r in npc_routes(centre, "A1", {"right": 1.0}) if r.movement.incoming == "B1A1"]
    assert sorted((r.movement.direction, r.share) for r in rights) == [("R", 0.5), ("r", 0.5)]  # split in the turn
    with pytest.raises(MovementError, match=r"Unknown turn 'strait' in the turn shares. Did you mean 'straight'\?"):
        npc_routes(net, "B1", {"strait": 1})
    with pytest.raises(MovementError, match=r"Turn share 'left' must be a number >= 0, got -1"):
        npc_routes(net, "B1", {"left": -1})


def test_a_start_range_must_fit_every_lane_upstream(generated_nets):
    net = read_net(generated_nets["spider-allway"])
    path = route_path(net, "B1B2", "B2B3", upstream=200.0)
    check_start_range(path, (-95.0, -10.0), 4.5)  # on B1B2 itself: 102.44 m long
    message = (
        f"Route 'B1B2>B2B3': the start range [-150.0, -10.0] does not fit; lane 0 of 'B1B2' goes back "
        f"102.44 m before the stop line (on B1B2), so for a 4.5 m vehicle the longest range that fits is "
        f"[-97.94, {path.s_max:.2f}]."
    )
    with pytest.raises(StartRangeError, match=f"^{re.escape(message)}$"):
        check_start_range(path, (-150.0, -10.0), 4.5)
    with pytest.raises(StartRangeError, match="is empty"):
        check_start_range(path, (-10.0, -20.0), 4.5)
    turn = route_path(read_net(generated_nets["grid-tls"]), "B1C1", "C1C2", upstream=200.0)
    assert turn.edges == ("A0A1", "A1B1", "B1C1", "C1C2")
    assert turn.lane_chains == ((0, 0), (1,))  # both lanes run on from A1B1; only lane 0 from A0A1 (a right turn)
    assert turn.lane_reach[1] == pytest.approx(-219.2)
    check_start_range(turn, (-200.0, -10.0), 4.5)
