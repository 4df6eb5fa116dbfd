"""Building `RoutePath`s from a SUMO network read with sumolib: each edge's centre line from its
lanes' shapes, each junction's crossing from the via lanes of the connections through it, and the
edges upstream (see route_path.py for the frame's conventions).
"""

from __future__ import annotations

import bisect
import itertools
import math
from collections.abc import Sequence

import sumolib

from wisemove_sumo.errors import NetworkShapeError
from wisemove_sumo.world.geometry import Point
from wisemove_sumo.world.route_path import PathPiece, RoutePath

MIN_SEGMENT = 1e-6
"""Vertices closer than this to the one before are dropped [m] (a tiny segment has no sound direction)."""
VEHICLE_CLASS = "passenger"
"""SUMO's vehicle class whose lanes the centre lines follow (the ego's and the NPCs' vTypes' class)."""
TURNAROUND = "t"
"""SUMO's direction of a connection that turns back onto the opposite edge."""


def read_net(net_file: str) -> sumolib.net.Net:
    """The network with its internal lanes (a `.net.xml` or `.net.xml.gz`)."""
    return sumolib.net.readNet(str(net_file), withInternal=True)


def _arc(points: Sequence[Point]) -> list[float]:
    arc = [0.0]
    for (ax, ay), (bx, by) in itertools.pairwise(points):
        arc.append(arc[-1] + math.hypot(bx - ax, by - ay))
    return arc


def _at(points: Sequence[Point], arc: Sequence[float], a: float) -> Point:
    """The point at arc length a along a polyline."""
    i = min(max(bisect.bisect_right(arc, a) - 1, 0), len(points) - 2)
    span = arc[i + 1] - arc[i]
    t = (a - arc[i]) / span if span > 0 else 0.0
    (ax, ay), (bx, by) = points[i], points[i + 1]
    return ax + t * (bx - ax), ay + t * (by - ay)


def mean_line(shapes: Sequence[Sequence[Point]]) -> list[Point]:
    """The pointwise mean of polylines: vertex by vertex when they have as many (parallel lanes of an
    edge), else at the union of their vertices' shares of their lengths."""
    if len({len(shape) for shape in shapes}) == 1:
        return [(sum(p[0] for p in ps) / len(ps), sum(p[1] for p in ps) / len(ps)) for ps in zip(*shapes, strict=True)]
    arcs = [_arc(shape) for shape in shapes]
    shares = sorted({a / arc[-1] for arc in arcs for a in arc if arc[-1] > 0})
    points = [[_at(shape, arc, u * arc[-1]) for shape, arc in zip(shapes, arcs, strict=True)] for u in shares]
    return [(sum(p[0] for p in ps) / len(ps), sum(p[1] for p in ps) / len(ps)) for ps in points]


def _blend(line: list[Point], start: Point, end: Point) -> list[Point]:
    """`line` shifted by an offset going linearly, along its length, from start - line[0] to end - line[-1]."""
    arc = _arc(line)
    (sx, sy), (ex, ey) = line[0], line[-1]
    d0 = (start[0] - sx, start[1] - sy)
    d1 = (end[0] - ex, end[1] - ey)
    total = arc[-1]
    out = []
    for (x, y), a in zip(line, arc, strict=True):
        u = a / total if total > 0 else 0.0
        out.append((x + (1 - u) * d0[0] + u * d1[0], y + (1 - u) * d0[1] + u * d1[1]))
    out[0], out[-1] = start, end
    return out


def via_chain(net: sumolib.net.Net, connection: sumolib.net.connection.Connection) -> list[sumolib.net.lane.Lane]:
    """The internal lanes a connection drives through, in order (none without internal links); a
    lane met twice ends the walk, so a malformed network cannot loop it."""
    lanes: list[sumolib.net.lane.Lane] = []
    via = connection.getViaLaneID()
    target = connection.getToLane()
    while via and via not in {lane.getID() for lane in lanes}:
        lane = net.getLane(via)
        lanes.append(lane)
        via = next((c.getViaLaneID() for c in lane.getOutgoing() if c.getToLane() is target), "")
    return lanes


def connections_between(edge: sumolib.net.edge.Edge, to: sumolib.net.edge.Edge) -> list:
    """The connections between car lanes from `edge` to `to`, by from-lane then to-lane index."""
    found = [
        c
        for lane in edge.getLanes()
        for c in lane.getOutgoing()
        if c.getTo() is to and drivable(c.getFromLane()) and drivable(c.getToLane())
    ]
    return sorted(found, key=lambda c: (c.getFromLane().getIndex(), c.getToLane().getIndex()))


def drivable(lane: sumolib.net.lane.Lane) -> bool:
    """Whether a car (VEHICLE_CLASS) may use the lane: not a sidewalk, bike or rail lane."""
    return bool(lane.allows(VEHICLE_CLASS))


def _centre(edge: sumolib.net.edge.Edge) -> list[Point]:
    """The mean of the edge's drivable lanes' shapes (of all its lanes, if none is)."""
    lanes = [lane for lane in edge.getLanes() if drivable(lane)] or edge.getLanes()
    return mean_line([[(float(x), float(y)) for x, y in lane.getShape()] for lane in lanes])


def _lane_offsets(edge: sumolib.net.edge.Edge, centre: Sequence[Point]) -> tuple[float, ...]:
    """Each lane's end point's offset to the left of the centre line's end."""
    (ax, ay), (bx, by) = centre[-2], centre[-1]
    length = math.hypot(bx - ax, by - ay)
    ux, uy = (bx - ax) / length, (by - ay) / length
    return tuple((y - by) * ux - (x - bx) * uy for x, y in (lane.getShape()[-1] for lane in edge.getLanes()))


def _crossing(net: sumolib.net.Net, edge: sumolib.net.edge.Edge, to: sumolib.net.edge.Edge) -> list[Point]:
    """The junction's part of the centre line: the mean of the connections' via lanes, or nothing."""
    chains = []
    for connection in connections_between(edge, to):
        shape: list[Point] = []
        for lane in via_chain(net, connection):
            for x, y in lane.getShape():
                if not shape or shape[-1] != (x, y):
                    shape.append((float(x), float(y)))
        if len(shape) >= 2:
            chains.append(shape)
    return mean_line(chains) if chains else []


def _straight_on(a: Point, b: Point, c: Point) -> bool:
    """True when b lies on the segment from a to c, exactly."""
    ux, uy, vx, vy = b[0] - a[0], b[1] - a[1], c[0] - b[0], c[1] - b[1]
    return ux * vy - uy * vx == 0.0 and ux * vx + uy * vy > 0.0


def _rank(connection: sumolib.net.connection.Connection) -> tuple[int, str]:
    """Which predecessor to follow upstream: straight on first, then the rest, by edge id."""
    return (0 if connection.getDirection() == "s" else 1, connection.getFrom().getID())


def upstream_edges(edge: sumolib.net.edge.Edge, length: float) -> list[sumolib.net.edge.Edge]:
    """The edges before `edge` (nearest last), enough to reach `length` metres before its start if
    the network has them: the straight-on predecessor at each junction, else the first by id; joined
    by car lanes, no turnarounds, no edge twice."""
    chain: list[sumolib.net.edge.Edge] = []
    seen = {edge.getID()}
    reach, current = 0.0, edge
    while reach < length:
        options = [
            c
            for connections in current.getIncoming().values()
            for c in connections
            if c.getFrom().getFunction() != "internal"
            and c.getDirection() != TURNAROUND
            and drivable(c.getFromLane())
            and c.getFrom().getID() not in seen
        ]
        if not options:
            break
        current = min(options, key=_rank).getFrom()
        seen.add(current.getID())
        chain.insert(0, current)
        reach += current.getLanes()[0].getLength()
    return chain


def route_path(
    net: sumolib.net.Net, incoming: str, outgoing: str, *, upstream: float = 0.0, route_id: str = ""
) -> RoutePath:
    """The path from `upstream` metres before `incoming`'s end (as far as the network goes), through
    the junction at its end, to the end of `outgoing`.

    Raises:
        NetworkShapeError: an edge is unknown, or no car lane of `incoming` connects to `outgoing`.
    """
    edges = []
    for edge_id in (incoming, outgoing):
        if not net.hasEdge(edge_id) or net.getEdge(edge_id).getFunction() == "internal":
            known = sorted(e.getID() for e in net.getEdges(withInternal=False))
            raise NetworkShapeError(f"Edge {edge_id!r} is not in the network; its edges are {known}.")
        edges.append(net.getEdge(edge_id))
    into, out = edges
    if not connections_between(into, out):
        reachable = sorted({c.getTo().getID() for lane in into.getLanes() for c in lane.getOutgoing()})
        raise NetworkShapeError(
            f"No car lane of edge {incoming!r} connects to {outgoing!r}; its lanes connect to {reachable}."
        )
    chain = [*upstream_edges(into, upstream), into, out]
    # Pieces in driving order, each a polyline; then s = 0 at the incoming edge's end.
    lines: list[tuple[str, str, list[Point], float, sumolib.net.edge.Edge | None]] = []
    for i, edge in enumerate(chain):
        centre = _centre(edge)
        if i > 0:
            before = lines[-1][2][-1]
            crossing = _crossing(net, chain[i - 1], edge)
            line = _blend(crossing, before, centre[0]) if crossing else [before, centre[0]]
            lines.append(("", chain[i - 1].getToNode().getID(), line, 0.0, None))
        lines.append((edge.getID(), "", centre, edge.getLanes()[0].getLength(), edge))
    points: list[Point] = []
    arcs: list[float] = []
    bounds: list[tuple[float, float]] = []
    for _, _, line, _, _ in lines:
        start = arcs[-1] if arcs else 0.0
        for x, y in line:
            step = math.hypot(x - points[-1][0], y - points[-1][1]) if points else 0.0
            if points and step < MIN_SEGMENT:
                continue
            arcs.append(arcs[-1] + step if arcs else 0.0)
            points.append((x, y))
        bounds.append((start, arcs[-1]))
    # a vertex where the line runs exactly straight on is dropped: one segment projects faster than two
    keep = [i for i in range(1, len(points) - 1) if not _straight_on(points[i - 1], points[i], points[i + 1])]
    keep = [0, *keep, len(points) - 1]
    points, arcs = [points[i] for i in keep], [arcs[i] for i in keep]
    stop = bounds[2 * (len(chain) - 2)][1]
    pieces = []
    for (edge_id, node, line, lane_length, edge), (a, b) in zip(lines, bounds, strict=True):
        if edge is None:
            pieces.append(PathPiece("", node, a - stop, b - stop, lane_length=b - a))
        else:
            offsets = _lane_offsets(edge, line)
            widths = tuple(lane.getWidth() for lane in edge.getLanes())
            allowed = tuple(drivable(lane) for lane in edge.getLanes())
            pieces.append(PathPiece(edge_id, "", a - stop, b - stop, offsets, widths, lane_length, allowed))
    vertex_s = tuple(a - stop for a in arcs)
    reach, lane_chains = _lane_reach(chain[:-1], [p for p in pieces if p.edge][:-1])
    return RoutePath(
        route_id=route_id or f"{incoming}>{outgoing}",
        edges=tuple(e.getID() for e in chain),
        junction=into.getToNode().getID(),
        points=tuple(points),
        vertex_s=vertex_s,
        pieces=tuple(pieces),
        lane_reach=reach,
        lane_chains=lane_chains,
    )


def _lane_reach(
    chain: Sequence[sumolib.net.edge.Edge], pieces: Sequence[PathPiece]
) -> tuple[tuple[float, ...], tuple[tuple[int, ...], ...]]:
    """How far back each incoming lane goes along the upstream edges, and its lane index on each:
    the predecessor lane that connects to it, the nearest in index when several do."""
    reach, chains = [], []
    incoming = chain[-1]
    for lane in incoming.getLanes():
        current, indices, start = lane, [], pieces[-1].start
        for edge, piece in zip(reversed(chain[:-1]), reversed(pieces[:-1]), strict=True):
            feeding = [
                c.getFromLane() for lane_ in edge.getLanes() for c in lane_.getOutgoing() if c.getToLane() is current
            ]
            if not feeding:
                break
            index = current.getIndex()
            current = min(feeding, key=lambda f: (abs(f.getIndex() - index), f.getIndex()))
            indices.append(current.getIndex())
            start = piece.start
        reach.append(start)
        chains.append(tuple(indices))
    return tuple(reach), tuple(chains)
