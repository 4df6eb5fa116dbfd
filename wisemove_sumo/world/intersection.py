"""The intersection as geometry: route frames, stop lines, goal lines, the junction polygon, the road
surface, and which approaches must stop (the junction's type and its links' states).

The junction and the ego's movement through it are the world's configuration (`WorldConfig.junction`,
`ego_route`), resolved from the network's connections (`movements`).

Read once from the SUMO network with sumolib. Every position is then handled in a route's own
frame: `s` is the signed distance past the route's stop line (negative before it) and `lateral`
the offset to the left of the route's centre line, so predicates need no SUMO calls at all.
"""

from __future__ import annotations

import bisect
import functools
import itertools
import math
from dataclasses import dataclass
from pathlib import Path

import sumolib

from wisemove_sumo.errors import NetworkFileError, NetworkShapeError
from wisemove_sumo.world.config import GOAL_DISTANCE
from wisemove_sumo.world.geometry import ConvexRegion, Point, Polygon, is_convex
from wisemove_sumo.world.movements import junction_node, only_junction, resolve_ego_route

ALLWAY_STOP = "allway_stop"
TWO_WAY_STOP = "priority_stop"
"""SUMO's type of a junction whose minor road has stop signs and whose major road does not stop."""
MUST_STOP: dict[str, dict[str, bool]] = {ALLWAY_STOP: {"w": True}, TWO_WAY_STOP: {"s": True, "M": False}}
"""The junction types the world models and, for each, the SUMO link states its approaches may have,
with whether that approach must stop: `w` all-way stop, `s` stop sign, `M` priority road."""


@dataclass(frozen=True)
class RouteFrame:
    """One straight route through the junction, in its own (s, lateral) coordinates."""

    route_id: str
    edges: tuple[str, str]
    """Incoming and outgoing edge ids."""
    direction: tuple[float, float]
    """Unit vector of travel."""
    heading: float
    """Direction of travel, clockwise from north [rad]."""
    stop_line: tuple[float, float]
    """Where the route's centre line crosses the stop line (end of the incoming edge)."""
    lane_offsets: tuple[float, ...]
    """Lateral offset of each lane's centre, by SUMO lane index (0 = rightmost) [m]."""
    lane_width: float
    half_width: float
    """Half the road's width: the lanes' outer edges lie at lateral +-half_width [m]."""
    incoming_length: float
    """Length of the incoming lanes, start to stop line [m]."""
    junction_length: float
    """Length of the path through the junction, stop line to exit [m]."""
    outgoing_length: float
    must_stop: bool
    """The approach has a stop sign (every one at an all-way stop); False: the priority road."""
    goal: Point
    """Where the route's goal line crosses its centre line: `WorldConfig.goal_distance` along the
    outgoing edge's centre line; the line runs across the route there."""

    def to_goal(self, x: float, y: float) -> float:
        """Signed distance of (x, y) before the goal line along the route [m] (negative: past it).
        `(goal - point) . direction`: on an axis-aligned route, exactly the coordinate difference."""
        return (self.goal[0] - x) * self.direction[0] + (self.goal[1] - y) * self.direction[1]

    def s(self, x: float, y: float) -> float:
        """Signed distance of (x, y) past the stop line along the route [m]."""
        return (x - self.stop_line[0]) * self.direction[0] + (y - self.stop_line[1]) * self.direction[1]

    def lateral(self, x: float, y: float) -> float:
        """Offset of (x, y) to the left of the route's centre line [m]."""
        return (y - self.stop_line[1]) * self.direction[0] - (x - self.stop_line[0]) * self.direction[1]

    def point(self, s: float, lateral: float) -> tuple[float, float]:
        """The world point at route coordinates (s, lateral)."""
        ux, uy = self.direction
        return self.stop_line[0] + s * ux - lateral * uy, self.stop_line[1] + s * uy + lateral * ux

    def nearest_lane(self, lateral: float) -> int:
        """SUMO index of the lane whose centre is closest to `lateral`."""
        return bisect.bisect(self.lane_splits, lateral)

    @functools.cached_property
    def lane_splits(self) -> tuple[float, ...]:
        """Midpoints between neighbouring lane centres (lanes ordered right to left, as SUMO's)."""
        return tuple((a + b) / 2 for a, b in itertools.pairwise(self.lane_offsets))

    @functools.cached_property
    def view_terms(self) -> tuple[float, float, float, float, tuple[float, ...], float]:
        """(direction x, y, stop line x, y, `lane_splits`, `half_width`): all `predicates.read_vehicles`
        reads of the frame, for every vehicle every step, as one attribute."""
        return (*self.direction, *self.stop_line, self.lane_splits, self.half_width)

    @property
    def s_min(self) -> float:
        """s at the start of the incoming edge."""
        return -self.incoming_length

    @property
    def s_max(self) -> float:
        """s at the end of the outgoing edge."""
        return self.junction_length + self.outgoing_length

    def lane_position(self, s: float) -> tuple[str, float]:
        """(edge or internal-lane prefix, position on it) for a front bumper at `s`."""
        if s <= 0.0:
            return self.edges[0], self.incoming_length + s
        if s < self.junction_length:
            return "", s
        return self.edges[1], s - self.junction_length


@dataclass(frozen=True)
class Intersection:
    """Everything geometric the world needs, read from the network once."""

    routes: dict[str, RouteFrame]
    junction: Polygon
    """The junction's surface, convex."""
    junction_centre: tuple[float, float]
    junction_radius: float
    """Distance from `junction_centre` to the farthest junction vertex [m] (for cheap rejects)."""
    junction_region: ConvexRegion
    """The junction prepared for fast box tests."""
    road: tuple[Polygon, ...]
    """Convex pieces whose union is the drivable surface (edges and junction)."""
    speed_limit: float
    internal_lanes: dict[tuple[str, int], str]
    """(route id, lane index) -> id of the internal lane crossing the junction."""
    junction_type: str
    """SUMO's type of the junction: `ALLWAY_STOP` or `TWO_WAY_STOP` (see `RouteFrame.must_stop`)."""
    junction_id: str
    """The id of the junction the world runs."""
    ego_route: str
    """The id of the ego's route (a key of `routes`)."""


def _edge_rectangle(edge: sumolib.net.edge.Edge) -> Polygon:
    """The edge's surface: its lanes' shapes widened by half a lane on each side."""
    lanes = edge.getLanes()
    (x0, y0), (x1, y1) = lanes[0].getShape()[0], lanes[0].getShape()[-1]
    length = math.hypot(x1 - x0, y1 - y0)
    ux, uy = (x1 - x0) / length, (y1 - y0) / length
    lx, ly = -uy, ux
    offsets = []
    for lane in lanes:
        (px, py) = lane.getShape()[0]
        offsets.append((px - x0) * lx + (py - y0) * ly)
    half = lanes[0].getWidth() / 2
    right, left = min(offsets) - half, max(offsets) + half
    return (
        (x0 + lx * right, y0 + ly * right),
        (x1 + lx * right, y1 + ly * right),
        (x1 + lx * left, y1 + ly * left),
        (x0 + lx * left, y0 + ly * left),
    )


def load_intersection(
    net_file: Path,
    route_file: Path,
    junction: str = "",
    ego_route: str | tuple[str, ...] = (),
    goal_distance: float = GOAL_DISTANCE,
) -> Intersection:
    """Reads the network and the route file into an `Intersection` of `junction` ("": the network's
    only one with connections), the ego on the route file's route of the movement `ego_route` (see
    `WorldConfig.ego_route`; (): the route file's first route).

    Raises:
        NetworkFileError: a file is missing.
        MovementError: no such junction or movement (the message lists those that exist).
        NetworkShapeError: (a ValueError) the network does not have the shape this package models (straight two-edge
            routes through one convex junction, an all-way or a two-way stop, the ego's movement a
            route of the route file, the goal on its outgoing edge).
    """
    for path, what in ((net_file, "network"), (route_file, "route")):
        if not Path(path).is_file():
            raise NetworkFileError(
                f"SUMO {what} file {str(path)!r} does not exist; give WorldConfig (a scenario file's `world`) "
                "an existing file, or name a packaged network as the scenario's `network`."
            )
    net = sumolib.net.readNet(str(net_file), withInternal=True)
    junction_id = junction or only_junction(net)
    node = junction_node(net, junction_id)
    ego_edges = _ego_edges(net, junction_id, ego_route, route_file)
    shape = tuple((float(x), float(y)) for x, y in node.getShape())
    if not is_convex(shape):
        raise NetworkShapeError(f"Junction {junction_id!r} in {net_file} must be convex, its shape is {shape}.")
    junction_type = node.getType()
    if junction_type not in MUST_STOP:
        raise NetworkShapeError(
            f"Junction {junction_id!r} in {net_file} is of type {junction_type!r}; the world models the types "
            f"{sorted(MUST_STOP)} (set the node's type in the network's .nod.xml and rebuild it)."
        )
    frames: dict[str, RouteFrame] = {}
    internal: dict[tuple[str, int], str] = {}
    for route in sumolib.xml.parse(str(route_file), "route"):
        edges = tuple(route.edges.split())
        if len(edges) != 2:
            raise NetworkShapeError(f"Route {route.id!r} in {route_file} must have two edges (in, out), has {edges}.")
        incoming, outgoing = net.getEdge(edges[0]), net.getEdge(edges[1])
        lane0 = incoming.getLanes()[0].getShape()
        (x0, y0), (x1, y1) = lane0[0], lane0[-1]
        length = math.hypot(x1 - x0, y1 - y0)
        ux, uy = (x1 - x0) / length, (y1 - y0) / length
        end_points = [lane.getShape()[-1] for lane in incoming.getLanes()]
        cx = sum(p[0] for p in end_points) / len(end_points)
        cy = sum(p[1] for p in end_points) / len(end_points)
        offsets = tuple((p[1] - cy) * ux - (p[0] - cx) * uy for p in end_points)
        if incoming.getToNode().getID() != junction_id:
            raise NetworkShapeError(
                f"Route {route.id!r} in {route_file} does not cross junction {junction_id!r}; every route must."
            )
        via_lengths = []
        states = set()
        for lane in incoming.getLanes():
            for conn in lane.getOutgoing():
                if conn.getTo() is outgoing:
                    via = net.getLane(conn.getViaLaneID())
                    internal[(route.id, lane.getIndex())] = via.getID()
                    via_lengths.append(via.getLength())
                    states.add(conn.getState())
        frames[route.id] = RouteFrame(
            route_id=route.id,
            edges=(edges[0], edges[1]),
            direction=(ux, uy),
            heading=math.atan2(ux, uy) % (2 * math.pi),
            stop_line=(cx, cy),
            lane_offsets=offsets,
            lane_width=incoming.getLanes()[0].getWidth(),
            half_width=(max(offsets) - min(offsets) + incoming.getLanes()[0].getWidth()) / 2,
            incoming_length=incoming.getLanes()[0].getLength(),
            junction_length=max(via_lengths),
            outgoing_length=outgoing.getLanes()[0].getLength(),
            must_stop=_must_stop(junction_type, route.id, states, net_file),
            goal=_goal(outgoing, goal_distance if edges == ego_edges else min(goal_distance, outgoing.getLength())),
        )
    ego_ids = [r for r, f in frames.items() if f.edges == ego_edges]
    if not ego_ids:
        raise NetworkShapeError(
            f"The ego's movement {list(ego_edges)} at junction {junction_id!r} is no route of {route_file}; "
            f"its routes are {sorted((r, list(f.edges)) for r, f in frames.items())}. Add a route of those two edges."
        )
    road = (*(_edge_rectangle(e) for e in net.getEdges(withInternal=False)), shape)
    speed_limit = min(e.getSpeed() for e in net.getEdges(withInternal=False))
    jx = sum(p[0] for p in shape) / len(shape)
    jy = sum(p[1] for p in shape) / len(shape)
    radius = max(math.hypot(p[0] - jx, p[1] - jy) for p in shape)
    return Intersection(
        routes=frames,
        junction=shape,
        junction_centre=(jx, jy),
        junction_radius=radius,
        junction_region=ConvexRegion(shape),
        road=road,
        speed_limit=speed_limit,
        internal_lanes=internal,
        junction_type=junction_type,
        junction_id=junction_id,
        ego_route=ego_ids[0],
    )


def _ego_edges(
    net: sumolib.net.Net, junction: str, ego_route: str | tuple[str, ...], route_file: Path
) -> tuple[str, str]:
    """The ego's (incoming, outgoing) edges: `ego_route` resolved at the junction, or the route
    file's first route's."""
    if ego_route:
        movement = resolve_ego_route(net, junction, ego_route)
        return movement.incoming, movement.outgoing
    first = next(sumolib.xml.parse(str(route_file), "route"), None)
    if first is None:
        raise NetworkShapeError(f"{route_file} has no route; give the ego's route as the scenario's `ego_route`.")
    edges = tuple(first.edges.split())
    return edges[0], edges[-1]


def _goal(outgoing: sumolib.net.edge.Edge, distance: float) -> Point:
    """The point `distance` along the outgoing edge's centre line (its lanes' start points averaged,
    in the first lane's direction); only the ego's route needs the goal to fit (an NPC route's is
    kept on its edge).

    Raises:
        NetworkShapeError: the edge is shorter.
    """
    lane0 = outgoing.getLanes()[0]
    if not distance <= lane0.getLength():
        raise NetworkShapeError(
            f"The ego's goal {distance} m along edge {outgoing.getID()!r} does not fit; "
            f"choose a goal_distance in [0, {lane0.getLength():.2f}] m."
        )
    starts = [lane.getShape()[0] for lane in outgoing.getLanes()]
    (x0, y0), (x1, y1) = lane0.getShape()[0], lane0.getShape()[1]
    length = math.hypot(x1 - x0, y1 - y0)
    cx = sum(p[0] for p in starts) / len(starts)
    cy = sum(p[1] for p in starts) / len(starts)
    return cx + distance * (x1 - x0) / length, cy + distance * (y1 - y0) / length


def _must_stop(junction_type: str, route_id: str, states: set[str], net_file: Path) -> bool:
    """Whether the route's approach must stop, from its links' states (one state for all its lanes).

    Raises:
        NetworkShapeError: its lanes' links disagree, or have a state the junction type does not model.
    """
    allowed = MUST_STOP[junction_type]
    if len(states) != 1 or not states <= allowed.keys():
        raise NetworkShapeError(
            f"Route {route_id!r} in {net_file}: its links through the {junction_type} junction have the states "
            f"{sorted(states)}; the world models one state of {sorted(allowed)} for all lanes of an approach."
        )
    return allowed[next(iter(states))]
