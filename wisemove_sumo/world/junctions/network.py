"""Reads every junction of a SUMO network, once, into `logic.Junction`s (sumolib, no simulation).

The network is read with its internal lanes (`readNet(..., withInternal=True)`): the connections
from a junction's normal incoming lanes to its normal outgoing lanes are its links, numbered by
`Node.getLinkIndex` from 0; each link's via lane is followed through the connections of the
internal lanes to its outgoing lane. SUMO numbers a junction's pedestrian crossings after its
vehicle links: a link's request bits for them are kept apart (`Link.crossings`).
"""

from __future__ import annotations

import math
from pathlib import Path

import sumolib

from wisemove_sumo.errors import NetworkFileError, NetworkShapeError
from wisemove_sumo.world.junctions.conflicts import conflict_area, polyline_length
from wisemove_sumo.world.junctions.logic import Arm, ConflictArea, Junction, Link, Point
from wisemove_sumo.world.path_from_net import via_chain

CAR = "passenger"
"""The vehicle class the world drives: a lane is a car lane when it allows this class."""


def _bits(text: str) -> frozenset[int]:
    """Link indices set in a request bit string (its last character is link 0, see `logic`)."""
    return frozenset(j for j, bit in enumerate(reversed(text)) if bit == "1")


def _angle(a: Point, b: Point) -> float:
    """Direction from a to b, degrees clockwise from north."""
    return math.degrees(math.atan2(b[0] - a[0], b[1] - a[1])) % 360.0


def _arm(edge: sumolib.net.edge.Edge, incoming: bool) -> Arm:
    shape = edge.getLanes()[0].getShape()
    a, b = (shape[-2], shape[-1]) if incoming else (shape[0], shape[1])
    return Arm(
        edge=edge.getID(),
        incoming=incoming,
        angle=_angle(a, b),
        lanes=tuple(lane.getID() for lane in edge.getLanes()),
        car_lanes=tuple(lane.getID() for lane in edge.getLanes() if lane.allows(CAR)),
    )


def vehicle_connections(node: sumolib.net.node.Node) -> list[sumolib.net.connection.Connection]:
    """The node's connections from its normal incoming lanes to normal outgoing lanes: its vehicle
    links (SUMO numbers its pedestrian crossings after them)."""
    return [
        conn
        for edge in node.getIncoming()
        if edge.getFunction() == ""
        for lane in edge.getLanes()
        for conn in lane.getOutgoing()
        if conn.getToLane().getEdge().getFunction() == ""
    ]


def link_of(
    net: sumolib.net.Net, node: sumolib.net.node.Node, conn: sumolib.net.connection.Connection, vehicle_links: int
) -> Link:
    """The `Link` of one of the node's connections; `vehicle_links`: how many `vehicle_connections` it has."""
    index = node.getLinkIndex(conn)
    via = tuple(lane.getID() for lane in via_chain(net, conn))
    shape: list[Point] = []
    for lane_id in via:
        for point in net.getLane(lane_id).getShape():
            xy = (float(point[0]), float(point[1]))
            if not shape or math.dist(shape[-1], xy) > 1e-9:
                shape.append(xy)
    if not shape:
        shape = [conn.getFromLane().getShape()[-1], conn.getToLane().getShape()[0]]
    lanes = [conn.getFromLane(), *(net.getLane(v) for v in via), conn.getToLane()]
    # sumolib keeps each row's strings in Node._foes / Node._prohibits (what its areFoes and forbids
    # read); read here directly, as forbids would search the link indices again on every call.
    foes, response = node._foes.get(index, ""), node._prohibits.get(index, "")
    return Link(
        index=index,
        from_lane=conn.getFromLane().getID(),
        to_lane=conn.getToLane().getID(),
        via=via,
        direction=conn.getDirection(),
        state=conn.getState(),
        tls=conn.getTLSID() or "",
        tls_index=conn.getTLLinkIndex() if conn.getTLSID() else -1,
        response=frozenset(j for j in _bits(response) if j < vehicle_links),
        foes=frozenset(j for j in _bits(foes) if j < vehicle_links),
        crossings=frozenset(j for j in _bits(response) if j >= vehicle_links),
        shape=tuple(shape),
        length=sum(net.getLane(v).getLength() for v in via) if via else polyline_length(shape),
        width=net.getLane(via[0]).getWidth() if via else conn.getFromLane().getWidth(),
        speed_limit=conn.getFromLane().getSpeed(),
        cars=all(lane.allows(CAR) for lane in lanes),
    )


def _junction(net: sumolib.net.Net, node: sumolib.net.node.Node) -> Junction:
    incoming = [e for e in node.getIncoming() if e.getFunction() == ""]
    connections = vehicle_connections(node)
    links: dict[int, Link] = {}
    for conn in connections:
        link = link_of(net, node, conn, len(connections))
        if link.index >= 0:
            links[link.index] = link
    ordered = tuple(links[i] for i in sorted(links))
    if [k.index for k in ordered] != list(range(len(ordered))):
        raise NetworkShapeError(
            f"Junction {node.getID()!r}: its vehicle links are not numbered 0..{len(ordered) - 1} "
            f"({[k.index for k in ordered]}); rebuild the network with netconvert."
        )
    by_index = {k.index: k for k in ordered}
    conflicts: list[tuple[ConflictArea, ...]] = []
    for link in ordered:
        areas = [
            conflict_area(j, link.shape, link.to_lane, by_index[j].shape, by_index[j].to_lane)
            for j in sorted(link.foes)
            if j in by_index
        ]
        conflicts.append(tuple(sorted(areas, key=lambda a: (a.s, a.foe))))
    arms = (
        *(_arm(e, True) for e in incoming),
        *(_arm(e, False) for e in node.getOutgoing() if e.getFunction() == ""),
    )
    shape = tuple((float(x), float(y)) for x, y, *_ in node.getShape())
    return Junction(
        id=node.getID(),
        type=node.getType(),
        centre=(float(node.getCoord()[0]), float(node.getCoord()[1])),
        shape=shape,
        arms=arms,
        links=ordered,
        conflicts=tuple(conflicts),
        internal_lanes=any(node.getInternal()),
    )


def read_junctions(net_file: Path | str) -> dict[str, Junction]:
    """Every junction of the network that vehicles cross (not SUMO's internal junctions), by id.

    Raises:
        NetworkFileError: the file does not exist.
    """
    if not Path(net_file).is_file():
        raise NetworkFileError(f"SUMO network file {str(net_file)!r} does not exist; pass the path of a .net.xml.")
    net = sumolib.net.readNet(str(net_file), withInternal=True)
    return {node.getID(): _junction(net, node) for node in net.getNodes() if node.getType() != "internal"}
