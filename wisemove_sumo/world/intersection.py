"""The intersection as geometry: route paths, stop lines, goal lines, the junction's area, the road
surface, and which approaches must stop (the junction's type and its links' states).

The junction and the ego's movement through it are the world's configuration (`WorldConfig.junction`,
`ego_route`), resolved from the network's connections (`movements`). The routes are the route
file's routes through the junction (by their ids: `h` and `v` on the packaged networks) and every
other movement through it but turnarounds (`<incoming>><outgoing>`), each a `RoutePath` along the
lane shapes, through the junction's internal lanes, onto the outgoing edge.

Read once from the SUMO network with sumolib. Every position is then handled in a route's own
frame: `s` is the signed distance past the route's stop line (negative before it) and `lateral`
the offset to the left of the route's centre line, so predicates need no SUMO calls at all.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import sumolib

from wisemove_sumo.errors import NetworkFileError, NetworkShapeError
from wisemove_sumo.world.config import GOAL_DISTANCE
from wisemove_sumo.world.geometry import (
    ConvexRegion,
    Polygon,
    PolygonRegion,
    convex_hull,
    convex_pieces,
    is_convex,
    junction_surface,
    signed_area,
)
from wisemove_sumo.world.junctions.logic import STOP_STATES
from wisemove_sumo.world.movements import (
    junction_node,
    movements,
    npc_routes,
    only_junction,
    resolve_ego_route,
)
from wisemove_sumo.world.path_from_net import TURNAROUND, route_path
from wisemove_sumo.world.route_path import RoutePath

ALLWAY_STOP = "allway_stop"
TWO_WAY_STOP = "priority_stop"
"""SUMO's type of a junction whose minor road has stop signs and whose major road does not stop."""


OUTGOING_ROUTE = "{}@out"
"""SUMO route of a vehicle of route `{}` that starts on its outgoing edge: that edge alone."""
UPSTREAM_ROUTE = "{}@{}"
"""SUMO route of a vehicle of route `{}` that starts on upstream edge `{}`: the route's edges from there."""

RouteFrame = RoutePath
"""A route's frame through the junction: its `RoutePath` (the name the options and the shield use)."""


@dataclass(frozen=True)
class Intersection:
    """Everything geometric the world needs, read from the network once."""

    routes: dict[str, RoutePath]
    junction: Polygon
    """The junction's surface (SUMO's shape, convex or not)."""
    junction_centre: tuple[float, float]
    junction_radius: float
    """Distance from `junction_centre` to the farthest junction vertex [m] (for cheap rejects)."""
    junction_region: ConvexRegion | PolygonRegion
    """The junction prepared for fast box tests (a convex one as a `ConvexRegion`): its `box_reaches`
    tells whether a box (centre x, y, heading, length, width) reaches deeper than a depth into it."""
    road: tuple[Polygon, ...]
    """Convex pieces whose union is the drivable surface (edges and junction)."""
    speed_limit: float
    """The ego's speed limit: the slowest edge of its route [m/s] (`over_speed_limit`, the goal)."""
    edge_speeds: dict[str, float]
    """Edge id -> its speed limit, for every edge of every route [m/s]."""
    internal_lanes: dict[tuple[str, int], str]
    """(route id, lane index) -> id of the first internal lane its connection crosses the junction on."""
    route_lanes: dict[str, tuple[int, ...]]
    """Route id -> the incoming edge's lanes with a connection onto the route's outgoing edge."""
    junction_type: str
    """SUMO's type of the junction (`ALLWAY_STOP`, `TWO_WAY_STOP`, ...; its rule: `arbiter`)."""
    junction_id: str
    """The id of the junction the world runs."""
    ego_route: str
    """The id of the ego's route (a key of `routes`)."""
    sumo_routes: dict[str, tuple[str, ...]]
    """Route id -> its edges from the incoming one on, for each route the route file does not define
    (the world adds them to SUMO through the API)."""
    route_shares: dict[str, float]
    """Route id -> its share of its incoming edge's NPCs (`movements.npc_routes`; 0: none take it)."""


def require_files(net_file: Path, route_file: Path) -> None:
    """Raises NetworkFileError, naming the fix, if the network or the route file does not exist."""
    for file, what in ((net_file, "network"), (route_file, "route")):
        if not Path(file).is_file():
            raise NetworkFileError(
                f"SUMO {what} file {str(file)!r} does not exist; give WorldConfig (a scenario file's `world`) "
                "an existing file, or name a packaged network as the scenario's `network`."
            )


def start_route(route: RoutePath, edge: str) -> str:
    """The SUMO route of a vehicle of `route` that starts on `edge` (one of `route.edges`)."""
    if edge == route.incoming.edge:
        return route.route_id
    if edge == route.outgoing.edge:
        return OUTGOING_ROUTE.format(route.route_id)
    return UPSTREAM_ROUTE.format(route.route_id, edge)


def api_routes(intersection: Intersection) -> dict[str, tuple[str, ...]]:
    """Every SUMO route the world adds through the API: the routes the route file lacks, and each
    route's from every edge but its incoming one (`start_route`)."""
    routes = dict(intersection.sumo_routes)
    for route in intersection.routes.values():
        for i, edge in enumerate(route.edges):
            if edge != route.incoming.edge:
                routes[start_route(route, edge)] = route.edges[i:]
    return routes


def _edge_pieces(edge: sumolib.net.edge.Edge) -> list[Polygon]:
    """The edge's surface as convex pieces: per segment of its lanes' shapes, the lanes, each as
    wide as it is, side by side (one rectangle for a straight edge); and at each bend the hull of
    the two segments' ends, which fills the wedge a bend leaves open on its outer side."""
    lanes = edge.getLanes()
    shape = lanes[0].getShape()
    pieces: list[Polygon] = []
    for i in range(len(shape) - 1):
        (x0, y0), (x1, y1) = shape[i], shape[i + 1]
        length = math.hypot(x1 - x0, y1 - y0)
        if length <= 0.0:
            continue
        ux, uy = (x1 - x0) / length, (y1 - y0) / length
        lx, ly = -uy, ux
        right, left = math.inf, -math.inf
        for lane in lanes:
            px, py = lane.getShape()[min(i, len(lane.getShape()) - 1)]
            offset, half = (px - x0) * lx + (py - y0) * ly, lane.getWidth() / 2
            right, left = min(right, offset - half), max(left, offset + half)
        piece = (
            (x0 + lx * right, y0 + ly * right),
            (x1 + lx * right, y1 + ly * right),
            (x1 + lx * left, y1 + ly * left),
            (x0 + lx * left, y0 + ly * left),
        )
        if pieces:
            before = pieces[-1]
            pieces.append(convex_hull((before[1], before[2], piece[0], piece[3])))
        pieces.append(piece)
    return pieces


def _junction_pieces(net: sumolib.net.Net, junction_id: str) -> list[Polygon]:
    """The surfaces of the network's other junctions a car can cross (every type but dead ends and
    the internal junctions inside a junction): an approach of several edges has a junction between
    each two (OpenStreetMap splits a road where it bends, narrows or meets a footway)."""
    pieces: list[Polygon] = []
    for node in net.getNodes():
        if node.getID() == junction_id or node.getType() in ("dead_end", "internal") or len(node.getShape()) < 3:
            continue
        surface = junction_surface([(float(x), float(y)) for x, y in node.getShape()])
        area = signed_area(surface) if len(surface) >= 3 else 0.0
        if area != 0.0:
            surface = surface if area > 0.0 else surface[::-1]  # counter-clockwise, as pieces are
            pieces.extend((surface,) if is_convex(surface) else convex_pieces(surface))
    return pieces


def load_intersection(
    net_file: Path,
    route_file: Path,
    junction: str = "",
    ego_route: str | tuple[str, ...] = (),
    goal_distance: float = GOAL_DISTANCE,
    reach: float = 0.0,
    turn_shares: Mapping[str, float] | None = None,
) -> Intersection:
    """Reads the network and the route file into an `Intersection` of `junction` ("": the network's
    only one with connections), the ego on the movement `ego_route` (see `WorldConfig.ego_route`;
    (): the route file's first route), each route reaching `reach` metres before its stop line
    across the edges upstream where the network has them, the NPCs' routes shared among each
    incoming edge's movements by `turn_shares` (see `movements.npc_routes`; None: evenly).

    Raises:
        NetworkFileError: a file is missing.
        MovementError: no such junction or movement (the message lists those that exist).
        NetworkShapeError: (a ValueError) the ego's movement is not through the junction, or its goal
            is off its edge. (Whether the junction's type has a rule, `arbiter` says.)
    """
    require_files(net_file, route_file)
    net = sumolib.net.readNet(str(net_file), withInternal=True)
    junction_id = junction or only_junction(net)
    node = junction_node(net, junction_id)
    shape = junction_surface([(float(x), float(y)) for x, y in node.getShape()])
    junction_type = node.getType()
    through = {(m.incoming, m.outgoing): m for m in movements(net, junction_id) if m.direction != TURNAROUND}
    ego_edges = _ego_edges(net, junction_id, ego_route, route_file)
    named = {}
    for route in sumolib.xml.parse(str(route_file), "route"):
        edges = tuple(route.edges.split())
        if len(edges) == 2 and edges in through:
            named[edges] = route.id
    frames: dict[str, RoutePath] = {}
    internal: dict[tuple[str, int], str] = {}
    lanes: dict[str, tuple[int, ...]] = {}
    sumo_routes: dict[str, tuple[str, ...]] = {}
    for edges in sorted(through, key=lambda e: (e not in named, named.get(e, ""), e)):
        movement = through[edges]
        route_id = named.get(edges) or f"{edges[0]}>{edges[1]}"
        upstream = max(0.0, reach - net.getEdge(edges[0]).getLength())
        path = route_path(net, *edges, upstream=upstream, route_id=route_id)
        # only the ego's goal must fit its edge: an NPC route's is kept on its own
        goal = goal_distance if edges == ego_edges else min(goal_distance, path.outgoing_length)
        must_stop = all(link.state in STOP_STATES for link in movement.links)
        frames[route_id] = dataclasses.replace(path, must_stop=must_stop, goal_line=path.goal_s(goal))
        for link in movement.links:
            if link.via:
                internal.setdefault((route_id, link.from_index), link.via[0])
        lanes[route_id] = tuple(sorted({link.from_index for link in movement.links}))
        if edges not in named:
            sumo_routes[route_id] = edges
    shares = {(r.movement.incoming, r.movement.outgoing): r.share for r in npc_routes(net, junction_id, turn_shares)}
    ego_ids = [r for r, f in frames.items() if (f.incoming.edge, f.outgoing.edge) == ego_edges]
    if not ego_ids:
        raise NetworkShapeError(
            f"The ego's movement {list(ego_edges)} does not cross junction {junction_id!r}; its movements are "
            f"{sorted(list(e) for e in through)}."
        )
    road = (
        *(piece for e in net.getEdges(withInternal=False) for piece in _edge_pieces(e)),
        *((shape,) if is_convex(shape) else convex_pieces(shape)),
        *_junction_pieces(net, junction_id),
    )
    # per route, not the whole network's slowest edge: a city cut-out holds footways at 5 km/h
    edge_speeds = {edge: net.getEdge(edge).getSpeed() for frame in frames.values() for edge in frame.edges}
    speed_limit = min(edge_speeds[edge] for edge in frames[ego_ids[0]].edges)
    region = ConvexRegion(shape) if is_convex(shape) else PolygonRegion(shape)
    jx = sum(p[0] for p in shape) / len(shape)
    jy = sum(p[1] for p in shape) / len(shape)
    radius = max(math.hypot(p[0] - jx, p[1] - jy) for p in shape)
    return Intersection(
        routes=frames,
        junction=shape,
        junction_centre=(jx, jy),
        junction_radius=radius,
        junction_region=region,
        road=road,
        speed_limit=speed_limit,
        edge_speeds=edge_speeds,
        internal_lanes=internal,
        route_lanes=lanes,
        junction_type=junction_type,
        junction_id=junction_id,
        ego_route=ego_ids[0],
        sumo_routes=sumo_routes,
        route_shares={r: shares.get((f.incoming.edge, f.outgoing.edge), 0.0) for r, f in frames.items()},
    )


def ego_movement(
    net_file: Path, route_file: Path, junction: str = "", ego_route: str | tuple[str, ...] = ()
) -> tuple[str, str, str]:
    """(junction id, incoming edge, outgoing edge): what a configuration's `junction` and
    `ego_route` name on its network, however written ("" and () for the defaults, a turn word).

    Raises:
        MovementError, NetworkShapeError: as `load_intersection`.
    """
    net = sumolib.net.readNet(str(net_file), withInternal=True)
    junction_id = junction or only_junction(net)
    junction_node(net, junction_id)
    return (junction_id, *_ego_edges(net, junction_id, ego_route, route_file))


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
