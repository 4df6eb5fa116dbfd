"""The movements a junction's connections allow, the ego's and the NPCs' routes through it, and
where on those routes a vehicle may start.

A movement is an (incoming edge, outgoing edge) pair joined by at least one lane-to-lane connection
through the junction. Its turn comes from SUMO's connection direction: `s` straight, `l`/`L` left
(`L` a partial left), `r`/`R` right, `t` turnaround (never a route here). An ego route is either the
pair itself or a turn word resolved among the movements from its incoming edge; NPC routes are every
movement from every incoming edge, each with its share of that edge's traffic.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import sumolib

from wisemove_sumo.errors import MovementError, StartRangeError, did_you_mean
from wisemove_sumo.world.junctions.logic import Link
from wisemove_sumo.world.junctions.network import link_of, vehicle_connections
from wisemove_sumo.world.path_from_net import TURNAROUND, connections_between
from wisemove_sumo.world.route_path import RoutePath

TURNS: dict[str, tuple[str, ...]] = {"straight": ("s",), "left": ("l", "L"), "right": ("r", "R")}
"""The turn words and the SUMO connection directions each stands for."""


@dataclass(frozen=True)
class Movement:
    """Traffic from one edge into another through a junction."""

    junction: str
    incoming: str
    outgoing: str
    links: tuple[Link, ...]

    @property
    def direction(self) -> str:
        """SUMO's direction of its links (the first link's, when lanes differ)."""
        return self.links[0].direction

    @property
    def turn(self) -> str:
        """`straight`, `left`, `right` or `turnaround`."""
        return next((word for word, letters in TURNS.items() if self.direction in letters), "turnaround")

    def describe(self) -> str:
        return f"[{self.incoming!r}, {self.outgoing!r}] ({self.turn}, dir {self.direction!r})"


@dataclass(frozen=True)
class NpcRoute:
    """A movement NPCs take, with its share of its incoming edge's traffic (the shares of one edge sum to 1)."""

    movement: Movement
    share: float


def movements(net: sumolib.net.Net, junction: str, incoming: str | None = None) -> tuple[Movement, ...]:
    """Every movement through `junction` (from `incoming` only, if given), turnarounds included,
    by incoming then outgoing edge id.

    Raises:
        MovementError: the junction or the incoming edge is unknown, or the edge does not end there.
    """
    node = junction_node(net, junction)
    edges = sorted((e for e in node.getIncoming() if e.getFunction() != "internal"), key=lambda e: e.getID())
    if incoming is not None:
        names = [e.getID() for e in edges]
        if incoming not in names:
            raise MovementError(
                f"Edge {incoming!r} does not lead into junction {junction!r}.{did_you_mean(incoming, names)} "
                f"Its incoming edges are {names}."
            )
        edges = [e for e in edges if e.getID() == incoming]
    found = []
    vehicle_links = len(vehicle_connections(node))
    for edge in edges:
        for out in sorted({c.getTo() for lane in edge.getLanes() for c in lane.getOutgoing()}, key=lambda e: e.getID()):
            links = tuple(link_of(net, node, c, vehicle_links) for c in connections_between(edge, out))
            if links:
                found.append(Movement(junction, edge.getID(), out.getID(), links))
    return tuple(found)


def junction_node(net: sumolib.net.Net, junction: str) -> sumolib.net.node.Node:
    """The junction's node.

    Raises:
        MovementError: no such junction (the message lists some of the network's).
    """
    if not net.hasNode(junction):
        names = sorted(n.getID() for n in net.getNodes())
        shown = ", ".join(names[:12]) + (", ..." if len(names) > 12 else "")
        raise MovementError(
            f"Junction {junction!r} is not in the network.{did_you_mean(junction, names)} Its junctions: {shown}."
        )
    return net.getNode(junction)


def _listing(found: Sequence[Movement]) -> str:
    return "; ".join(m.describe() for m in found) or "none"


def resolve_route(net: sumolib.net.Net, junction: str, incoming: str, route: str | Sequence[str]) -> Movement:
    """The movement `route` names from `incoming`: `[incoming, outgoing]`, or a turn word of TURNS.

    Raises:
        MovementError: no such movement, a turn with no movement or with two (the message lists the
            movements from `incoming`), or an unknown turn word.
    """
    allowed = [m for m in movements(net, junction, incoming) if m.direction != TURNAROUND]
    if isinstance(route, str):
        if route not in TURNS:
            raise MovementError(
                f"Unknown turn {route!r}.{did_you_mean(route, TURNS)} Name one of {list(TURNS)} or give "
                "[incoming edge, outgoing edge]."
            )
        matching = [m for m in allowed if m.turn == route]
        if len(matching) != 1:
            problem = "no movement" if not matching else f"{len(matching)} movements"
            raise MovementError(
                f"Turning {route} from {incoming!r} at junction {junction!r} is {problem}; the movements from "
                f"{incoming!r} are {_listing(allowed)}. Give the route as [incoming edge, outgoing edge]."
            )
        return matching[0]
    pair = list(route)
    if len(pair) != 2 or pair[0] != incoming:
        raise MovementError(f"A route must be [{incoming!r}, outgoing edge], got {pair!r}.")
    match = next((m for m in allowed if m.outgoing == pair[1]), None)
    if match is None:
        raise MovementError(
            f"No connection from {incoming!r} into {pair[1]!r} at junction {junction!r}; the movements from "
            f"{incoming!r} are {_listing(allowed)}."
        )
    return match


def only_junction(net: sumolib.net.Net) -> str:
    """The id of the network's one junction with connections (a scenario that names no junction).

    Raises:
        MovementError: the network has none, or several (the message lists them).
    """
    found = sorted(n.getID() for n in net.getNodes() if n.getType() != "internal" and n.getConnections())
    if len(found) != 1:
        shown = ", ".join(found[:12]) + (", ..." if len(found) > 12 else "")
        raise MovementError(
            f"The network has {len(found)} junctions with connections ({shown or 'none'}); name the one "
            "the ego crosses as the scenario's `junction`."
        )
    return found[0]


def resolve_ego_route(net: sumolib.net.Net, junction: str, route: str | Sequence[str]) -> Movement:
    """The ego's movement: `[incoming, outgoing]`, `[incoming, turn]`, or a turn alone, which the
    junction's incoming edges must have exactly once between them.

    Raises:
        MovementError: as `resolve_route`, or a turn alone that is unknown, or that no incoming edge
            has or several do.
    """
    if not isinstance(route, str):
        pair = list(route)
        if len(pair) != 2:
            raise MovementError(
                f"A route must be [incoming edge, outgoing edge] or [incoming edge, turn], got {pair!r}."
            )
        return resolve_route(net, junction, pair[0], pair[1] if pair[1] in TURNS else pair)
    if route not in TURNS:
        raise MovementError(f"Unknown turn {route!r}.{did_you_mean(route, TURNS)} Name one of {list(TURNS)}.")
    found = [m for m in movements(net, junction) if m.turn == route]
    if len(found) != 1:
        problem = "no movement" if not found else f"{len(found)} movements"
        raise MovementError(
            f"Turning {route} at junction {junction!r} is {problem} ({_listing(found)}); give the ego's route "
            f"as [incoming edge, {route!r}] or [incoming edge, outgoing edge]."
        )
    return found[0]


def npc_routes(net: sumolib.net.Net, junction: str, shares: Mapping[str, float] | None = None) -> tuple[NpcRoute, ...]:
    """The NPCs' routes: every movement but turnarounds from every incoming edge, with its share of
    the edge's traffic. `shares` maps turn words to weights, split evenly among an edge's movements
    of that turn (a turn left out gets none); None gives every movement of an edge the same share.
    An edge whose movements all get no weight has no NPC routes.

    Raises:
        MovementError: an unknown turn word, or a weight that is negative or not a number.
    """
    if shares is not None:
        for word, weight in shares.items():
            if word not in TURNS:
                raise MovementError(
                    f"Unknown turn {word!r} in the turn shares.{did_you_mean(word, TURNS)} Turns: {list(TURNS)}."
                )
            if isinstance(weight, bool) or not isinstance(weight, (int, float)) or not weight >= 0:
                raise MovementError(f"Turn share {word!r} must be a number >= 0, got {weight!r}.")
    routes: list[NpcRoute] = []
    by_edge: dict[str, list[Movement]] = {}
    for m in movements(net, junction):
        if m.direction != TURNAROUND:
            by_edge.setdefault(m.incoming, []).append(m)
    for found in by_edge.values():
        if shares is None:
            weights = [1.0] * len(found)
        else:
            counts = {word: sum(m.turn == word for m in found) for word in TURNS}
            weights = [float(shares.get(m.turn, 0.0)) / counts[m.turn] for m in found]
        total = sum(weights)
        routes.extend(NpcRoute(m, w / total) for m, w in zip(found, weights, strict=True) if total > 0 and w > 0)
    return tuple(routes)


def check_start_range(path: RoutePath, start: tuple[float, float], length: float) -> None:
    """Checks that a front bumper anywhere in `start` (s values) on any drivable lane of the path's
    incoming edge has its whole footprint (`length` metres) on that lane's stretch of the network.

    Raises:
        StartRangeError: the range reaches farther upstream than some lane goes, or past the path's
            end, naming the longest range that fits.
    """
    low, high = start
    if not low <= high:
        raise StartRangeError(f"Route {path.route_id!r}: the start range [{low}, {high}] is empty; give [low, high].")
    lane = max(path.drivable_lanes, key=lambda i: path.lane_reach[i])
    fits = path.lane_reach[lane] + length
    if low < fits or high > path.s_max:
        through = " -> ".join(p.edge for p in path.pieces if p.edge and path.lane_reach[lane] < p.end <= 0.0)
        raise StartRangeError(
            f"Route {path.route_id!r}: the start range [{low}, {high}] does not fit; lane {lane} of "
            f"{path.incoming.edge!r} goes back {-path.lane_reach[lane]:.2f} m before the stop line "
            f"(on {through}), so for a {length} m vehicle the longest range that fits is "
            f"[{fits:.2f}, {path.s_max:.2f}]."
        )
