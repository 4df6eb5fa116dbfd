"""The curvilinear route frame: equal to the straight RouteFrame where that one applies, and exact on
the curved turns of generated networks (against a brute-force projection)."""

from __future__ import annotations

import itertools
import math
import random
import struct

import pytest

from wisemove_sumo.errors import NetworkShapeError
from wisemove_sumo.resources import NET_FILE, ROUTE_FILE, TWO_WAY_STOP_NET_FILE
from wisemove_sumo.world.intersection import load_intersection
from wisemove_sumo.world.movements import check_start_range
from wisemove_sumo.world.path_from_net import connections_between, read_net, route_path
from wisemove_sumo.world.route_path import RoutePath


def movements(net):
    """(incoming, outgoing, direction) of every connection between two normal edges but turnarounds."""
    found = set()
    for edge in net.getEdges(withInternal=False):
        for lane in edge.getLanes():
            for c in lane.getOutgoing():
                if c.getDirection() != "t":
                    found.add((edge.getID(), c.getTo().getID(), c.getDirection()))
    return sorted(found)


def brute_force(path: RoutePath, x: float, y: float) -> float:
    """Distance from (x, y) to the centre line, its ends extended, over every segment."""
    best = math.inf
    n = len(path.points) - 1
    for i in range(n):
        (ax, ay), (bx, by) = path.points[i], path.points[i + 1]
        length = math.hypot(bx - ax, by - ay)
        ux, uy = (bx - ax) / length, (by - ay) / length
        t = (x - ax) * ux + (y - ay) * uy
        t = min(t, length) if i == 0 else max(t, 0.0) if i == n - 1 else min(max(t, 0.0), length)
        if n == 1:
            t = (x - ax) * ux + (y - ay) * uy
        best = min(best, math.hypot(x - ax - t * ux, y - ay - t * uy))
    return best


@pytest.mark.parametrize("net_file", [NET_FILE, TWO_WAY_STOP_NET_FILE], ids=["allway", "two-way"])
def test_on_straight_routes_the_path_gives_the_route_frames_coordinates(net_file):
    net = read_net(net_file)
    for route_id, frame in load_intersection(net_file, ROUTE_FILE).routes.items():
        path = route_path(net, *frame.edges, route_id=route_id)
        assert path.edges == frame.edges and path.junction == "C"
        assert path.lane_offsets == pytest.approx(frame.lane_offsets, abs=1e-12)
        assert path.half_width == pytest.approx(frame.half_width, abs=1e-12)
        assert path.heading == pytest.approx(frame.heading, abs=1e-12)
        assert path.stop_line == pytest.approx(frame.stop_line, abs=1e-12)
        for name in ("incoming_length", "junction_length", "outgoing_length", "s_min", "s_max"):
            assert getattr(path, name) == pytest.approx(getattr(frame, name), abs=1e-9), name
        rng = random.Random(5)
        for _ in range(3000):  # along and beside the route, before, in and after the junction, and beyond its ends
            s, lateral = rng.uniform(frame.s_min - 20, frame.s_max + 20), rng.uniform(-9, 9)
            x, y = frame.point(s, lateral)
            assert path.project(x, y) == pytest.approx((frame.s(x, y), frame.lateral(x, y)), abs=1e-9)
            assert path.s(x, y) == pytest.approx(s, abs=1e-9) and path.lateral(x, y) == pytest.approx(lateral, abs=1e-9)
            assert path.nearest_lane(lateral) == frame.nearest_lane(lateral)
        for s in (-71.5, -20.0, 0.0, 3.0, 7.0, 20.0, 78.5):
            assert path.lane_position(s) == pytest.approx(frame.lane_position(s)), s
            assert path.point(s, 1.75) == pytest.approx(frame.point(s, 1.75), abs=1e-12)
            assert path.curvature_at(s) == 0.0


@pytest.mark.parametrize("name", ["grid-tls", "spider-allway", "spider-right-before-left"])
def test_projection_is_the_nearest_point_and_inverts_point_on_curved_paths(generated_nets, name):
    net = read_net(generated_nets[name])
    rng = random.Random(11)
    for incoming, outgoing, _ in movements(net):
        path = route_path(net, incoming, outgoing, upstream=60.0)
        for i in range(len(path.points) - 1):  # each segment's middle, on and beside the line
            s = (path.vertex_s[i] + path.vertex_s[i + 1]) / 2
            for lateral in (-0.5, 0.0, 0.5):
                assert path.project(*path.point(s, lateral)) == pytest.approx((s, lateral), abs=1e-9)
        xs, ys = [p[0] for p in path.points], [p[1] for p in path.points]
        for _ in range(20):  # anywhere around it: the cell's candidates hold the nearest segment
            x, y = rng.uniform(min(xs) - 30, max(xs) + 30), rng.uniform(min(ys) - 30, max(ys) + 30)
            assert abs(path.lateral(x, y)) == pytest.approx(brute_force(path, x, y), abs=1e-9)


def same_bits(a: tuple[float, ...], b: tuple[float, ...]) -> bool:
    return [struct.pack("d", v) for v in a] == [struct.pack("d", v) for v in b]


def test_projecting_a_point_again_gives_its_first_answer_to_the_bit(generated_nets):
    """The path remembers its last point: repeats, points sharing one coordinate and signed zeros
    project as on a path that never saw them."""
    net = read_net(generated_nets["spider-allway"])
    incoming, outgoing, _ = next(m for m in movements(net) if route_path(net, m[0], m[1]).view_terms is None)
    seen, fresh = route_path(net, incoming, outgoing), route_path(net, incoming, outgoing)
    rng = random.Random(5)
    points = []
    for _ in range(300):
        x, y = seen.point(rng.uniform(seen.s_min, seen.s_max), rng.uniform(-5, 5))
        points += [(x, y), (x, y), (x, rng.uniform(-50, 50)), (x, y), (0.0, y), (-0.0, y), (x, -0.0), (x, 0.0)]
    for x, y in points:
        expected = fresh.project(x, y)
        fresh.project(x + 1.0, y + 1.0)  # so that `fresh` never answers from memory
        assert same_bits(seen.project(x, y), expected), (x, y)


@pytest.mark.parametrize("name", ["grid-tls", "spider-allway"])
def test_lanes_lie_at_their_offsets_and_turns_curve_their_way(generated_nets, name):
    net = read_net(generated_nets[name])
    for incoming, outgoing, direction in movements(net):
        path = route_path(net, incoming, outgoing)
        for lane in net.getEdge(incoming).getLanes():
            (ax, ay), (bx, by) = lane.getShape()[0], lane.getShape()[1]
            lateral = path.lateral((ax + bx) / 2, (ay + by) / 2)
            # net files keep coordinates to 0.01 m, so lanes are parallel to a few mm
            assert lateral == pytest.approx(path.lane_offsets[lane.getIndex()], abs=0.01)
            assert path.nearest_lane(lateral) == lane.getIndex()
        turn = (path.heading_at(path.junction_length + 0.5) - path.heading + math.pi) % (2 * math.pi) - math.pi
        total = sum(path.curvature_at(s) * (b - s) for s, b in zip(path.vertex_s, path.vertex_s[1:], strict=False))
        assert total == pytest.approx(-turn, abs=1e-9)  # curvature: left positive, SUMO's heading clockwise
        ahead = path.curvature_ahead(0.0, path.junction_length)
        if direction in "lL":
            assert ahead > 0 and turn < 0
        elif direction in "rR":
            assert ahead < 0 and turn > 0


def test_upstream_edges_follow_the_lanes_back_and_placements_name_them(generated_nets):
    net = read_net(generated_nets["spider-allway"])
    path = route_path(net, "B1B2", "B2B3", upstream=200.0)
    assert path.incoming_length >= 200.0 and path.edges[-2:] == ("B1B2", "B2B3")
    for before, after in itertools.pairwise(path.edges[:-1]):
        assert connections_between(net.getEdge(before), net.getEdge(after))
    # B1B2's lane 0 starts at B1 (the turn from B5B1 feeds its lane 1 only); lane 1 reaches back to B4B5
    assert path.lane_reach == (path.incoming.start, path.s_min) and path.lane_chains == ((), (1, 1))
    for lane in range(2):
        reach = path.lane_reach[lane]
        starts = [p for p in path.pieces if p.edge and p.start >= reach][:-1]
        edge, _, pos = path.lane_at(reach + 1.0, lane)
        assert edge == starts[0].edge and pos == pytest.approx(1.0, abs=0.05)
        chain = [path.lane_at(p.start + 1.0, lane)[1] for p in starts]
        edges = [net.getEdge(p.edge) for p in starts]
        steps = list(zip(edges, chain, strict=True))
        for (a, i), (b, j) in itertools.pairwise(steps):
            assert any(c.getToLane() is b.getLanes()[j] for c in a.getLanes()[i].getOutgoing())
        with pytest.raises(NetworkShapeError, match=f"lane {lane} of edge 'B1B2' reaches back to"):
            path.lane_at(reach - 1.0, lane)
    assert path.lane_at(-5.0, 1) == ("B1B2", 1, pytest.approx(path.incoming.lane_length - 5.0, abs=0.01))
    assert path.edges_from(path.s_min + 1.0) == path.edges and path.edges_from(-5.0) == ("B1B2", "B2B3")
    assert path.edges_from(path.pieces[1].start + 1.0) == path.edges[1:]  # inside the first junction
    assert path.lane_offsets_at(path.pieces[1].start + 1.0) == path.pieces[0].lane_offsets
    assert path.lane_offsets_at(path.junction_length + 1.0) == path.outgoing.lane_offsets
    assert path.distance_to_stop_line(-5.0) == 5.0 and path.distance_to_exit(1.0) == path.junction_length - 1.0


def test_sidewalks_are_lanes_beside_the_road_not_part_of_it(generated_nets):
    net = read_net(generated_nets["grid-sidewalks"])
    path = route_path(net, "A1B1", "B1C1")
    assert [lane.allows("passenger") for lane in net.getEdge("A1B1").getLanes()] == [False, True, True]
    assert path.drivable_lanes == (1, 2)
    assert path.lane_offsets == pytest.approx((-4.2, -1.6, 1.6), abs=1e-9)  # the centre between the car lanes
    assert path.half_width == pytest.approx(3.2, abs=1e-9)  # two 3.2 m car lanes; the 2 m sidewalk left out
    through = route_path(net, "B1C1", "C1C2", upstream=150.0)  # from A1B1 on, straight through B1
    assert through.lane_reach[0] == through.incoming.start  # no connection feeds a sidewalk
    assert max(through.lane_reach[1:]) < -200.0 - 4.5
    check_start_range(through, (-200.0, -5.0), 4.5)  # the car lanes reach back far enough


def test_goal_and_bad_edges_are_clear_errors():
    net = read_net(NET_FILE)
    path = route_path(net, "W2C", "C2E")
    assert path.goal_s(56.5) == pytest.approx(63.5)  # x = 60, today's goal line
    with pytest.raises(
        NetworkShapeError, match=r"a goal 80 m along edge 'C2E' does not fit; choose a distance in \[0, 71.50\]"
    ):
        path.goal_s(80)
    with pytest.raises(NetworkShapeError, match="Edge 'W2X' is not in the network; its edges are"):
        route_path(net, "W2X", "C2E")
    with pytest.raises(
        NetworkShapeError, match=r"No car lane of edge 'W2C' connects to 'C2S'; its lanes connect to \['C2E'\]"
    ):
        route_path(net, "W2C", "C2S")
