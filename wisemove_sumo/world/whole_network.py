"""The whole-network mode: the world on a whole SUMO network, the user's route files as its traffic.

Instead of a cut-out of the junction with the world's own NPCs, SUMO runs the user's network and
routes as they are, warmed up to a begin time and a count of running vehicles, and the ego is one
more vehicle, inserted on a route through the chosen junction and moved by `moveToXY`. The world
reads only the vehicles near the ego (`nearby.Nearby`, one context subscription), so its cost per
step follows the ego's neighbourhood, not the city (`bench world --network NET --routes ROU`).

The simulation is the process's `SumoSession` like any world's: the warm-up runs once after
start-up, and every reset loads the state saved after it (SUMO's generator in full, as always), so
each episode starts from the same city. The SUMO options are the world's (`session.WORLD_OPTIONS`):
fixed seed, every route loaded at start-up, collisions reported and left in place, no teleports (a
teleported vehicle would jump through the ego's neighbourhood).
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import libsumo
import sumolib

from wisemove_sumo.errors import ConfigError, NetworkFileError, ScenarioError
from wisemove_sumo.resources import ROUTE_FILE, sumo_binary
from wisemove_sumo.world.geometry import PolygonRegion, junction_surface
from wisemove_sumo.world.junctions.gaps import MINOR_LEFT_GAP
from wisemove_sumo.world.movements import Movement, movements, resolve_route
from wisemove_sumo.world.nearby import Nearby, Neighbour, meeting_radius
from wisemove_sumo.world.path_from_net import read_net, route_path
from wisemove_sumo.world.route_path import RoutePath
from wisemove_sumo.world.session import WORLD_OPTIONS, SumoSession

EGO_ID = "ego"
EGO_TYPE = "ego"
"""The ego's vType: the packaged route file's `ego` vType, defined in the simulation at start-up."""
EGO_ROUTE = "ego@{}>{}"
"""SUMO route id of the ego's movement (incoming, outgoing edge)."""
HORIZON = MINOR_LEFT_GAP
"""How far ahead the world looks [s]: the longest critical gap (7.1 s), so the default radius holds
every foe the ego's right of way can depend on (`nearby.meeting_radius`)."""
REACH = 20.0
"""What two vehicles' bodies reach beyond their front bumpers, together [m]: two lengths up to 10 m."""
_VTYPE_SETTERS = {
    "vClass": libsumo.vehicletype.setVehicleClass,
    "length": lambda t, v: libsumo.vehicletype.setLength(t, float(v)),
    "width": lambda t, v: libsumo.vehicletype.setWidth(t, float(v)),
    "minGap": lambda t, v: libsumo.vehicletype.setMinGap(t, float(v)),
    "accel": lambda t, v: libsumo.vehicletype.setAccel(t, float(v)),
    "decel": lambda t, v: libsumo.vehicletype.setDecel(t, float(v)),
    "sigma": lambda t, v: libsumo.vehicletype.setImperfection(t, float(v)),
    "speedDev": lambda t, v: libsumo.vehicletype.setSpeedDeviation(t, float(v)),
    "speedFactor": lambda t, v: libsumo.vehicletype.setSpeedFactor(t, float(v)),
    "color": lambda t, v: libsumo.vehicletype.setColor(t, tuple(round(255 * float(c)) for c in v.split(","))),
}
"""How each attribute of the packaged `ego` vType is set on the copy made at start-up."""


def ego_vtype_attributes(route_file: Path = ROUTE_FILE) -> dict[str, str]:
    """The attributes of the `ego` vType of the packaged route file (the world's ego everywhere)."""
    for element in ET.parse(route_file).getroot().iter("vType"):
        if element.get("id") == EGO_TYPE:
            return {k: v for k, v in element.attrib.items() if k != "id"}
    raise ConfigError(f"{route_file} defines no vType {EGO_TYPE!r}; restore the packaged route file.")


def define_ego_vtype() -> None:
    """Defines the ego's vType in the running simulation, as the packaged route file has it.

    Raises:
        ScenarioError: the user's routes already define a vType of that id.
    """
    if EGO_TYPE in libsumo.vehicletype.getIDList():
        raise ScenarioError(
            f"The route files define a vType {EGO_TYPE!r}, the world's own for the ego; rename it in them."
        )
    libsumo.vehicletype.copy("DEFAULT_VEHTYPE", EGO_TYPE)
    for key, value in ego_vtype_attributes().items():
        _VTYPE_SETTERS[key](EGO_TYPE, value)


@dataclass(frozen=True)
class NetworkWarmUp:
    """Runs the user's traffic until both `begin` [s] of simulated time and `vehicles` running, then
    defines the ego's vType; the `SumoSession.warm_up` of the whole-network mode."""

    begin: float = 0.0
    vehicles: int = 0
    limit: float = 3600.0
    """Simulated time after which the warm-up gives up [s]."""

    def __post_init__(self) -> None:
        if not (0.0 <= self.begin <= self.limit and math.isfinite(self.limit)) or self.vehicles < 0:
            raise ConfigError(
                f"Warm-up: need 0 <= begin <= limit (finite) and vehicles >= 0, got begin {self.begin}, "
                f"limit {self.limit}, vehicles {self.vehicles}."
            )

    def __call__(self) -> None:
        """Steps the simulation until the warm-up is reached.

        Raises:
            ScenarioError: `limit` passed first (the message says how many vehicles ran at most).
        """
        most = 0
        count = libsumo.vehicle.getIDCount  # one call a step: it costs as much as listing the ids
        time = libsumo.simulation.getTime
        while (running := count()) < self.vehicles or time() < self.begin:
            most = max(most, running)
            if time() >= self.limit:
                raise ScenarioError(
                    f"The route files never had {self.vehicles} vehicles running within {self.limit:g} s "
                    f"(at most {most}); ask for fewer vehicles or give denser routes."
                )
            libsumo.simulationStep()
        define_ego_vtype()


def check_files(*paths: Path) -> None:
    """Raises NetworkFileError naming the first of `paths` that is not a file."""
    for path in paths:
        if not Path(path).is_file():
            raise NetworkFileError(f"{path} does not exist; give the path of an existing SUMO network or route file.")


def network_command(net_file: Path, route_files: Sequence[Path], dt: float, binary: str = "sumo") -> list[str]:
    """The SUMO command line of the whole-network mode: the user's network and routes, the world's options.

    Raises:
        NetworkFileError: a file is missing.
    """
    check_files(net_file, *route_files)
    if not route_files:
        raise ConfigError("The whole-network mode needs at least one route file (the background traffic).")
    return [
        sumo_binary(binary),
        "--net-file",
        str(net_file),
        "--route-files",
        ",".join(str(p) for p in route_files),
        "--step-length",
        repr(dt),
        *WORLD_OPTIONS,
    ]


def default_radius(
    net: sumolib.net.Net, junction: str, speed_limit: float | None = None, speed_factor: float = 1.3
) -> float:
    """What the ego can meet within HORIZON [m] (`nearby.meeting_radius`), both at the junction's
    fastest limit (`speed_limit`, default read from the junction's edges), the NPCs up to
    `speed_factor` over it."""
    node = net.getNode(junction)
    limit = speed_limit or max(e.getSpeed() for e in (*node.getIncoming(), *node.getOutgoing()))
    return meeting_radius(HORIZON, limit, limit * speed_factor, REACH)


@dataclass
class MovementIndex:
    """Which movement through the junction a vehicle is on, from its SUMO route and route index."""

    movements: frozenset[tuple[str, str]]
    """(incoming, outgoing) edge pairs of the junction's movements."""
    _routes: dict[str, tuple[int, ...]] = field(default_factory=dict, repr=False)
    """route id -> the positions in it of each movement's incoming edge (read once per route)."""
    _edges: dict[str, tuple[str, ...]] = field(default_factory=dict, repr=False)

    def movement(self, route: str, route_index: int) -> tuple[str, str] | None:
        """The movement a vehicle on `route` at `route_index` takes next or is on (it has not left
        its outgoing edge), or None: its route does not cross the junction from here."""
        starts = self._routes.get(route)
        if starts is None:
            edges = self._edges[route] = tuple(libsumo.route.getEdges(route))
            starts = self._routes[route] = tuple(
                i for i in range(len(edges) - 1) if (edges[i], edges[i + 1]) in self.movements
            )
        for i in starts:
            if i + 1 >= route_index:
                edges = self._edges[route]
                return edges[i], edges[i + 1]
        return None


class WholeNetwork:
    """The simulation of a whole network with the ego on a movement through `junction`.

    >>> city = WholeNetwork("city.net.xml", ["city.rou.xml"], "F5", "straight",  # doctest: +SKIP
    ...                     warm_up=NetworkWarmUp(vehicles=500))
    >>> city.reset(s=-60.0, lane=0, speed=8.0)                                     # doctest: +SKIP
    >>> neighbours = city.step(x, y, heading)                                      # doctest: +SKIP
    """

    def __init__(
        self,
        net_file: str | Path,
        route_files: Sequence[str | Path],
        junction: str,
        ego_route: str | Sequence[str],
        *,
        incoming: str = "",
        warm_up: NetworkWarmUp | None = None,
        dt: float = 0.1,
        radius: float | None = None,
        speed_limit: float | None = None,
        speed_factor: float = 1.3,
    ):
        """`ego_route`: a turn word from `incoming` ("": the junction's first incoming edge that has
        the turn) or an [incoming, outgoing] pair. `radius` [m] defaults to what the ego can meet
        within HORIZON, both at the junction's fastest limit (`speed_limit`, default read from the
        junction's edges), the NPCs up to `speed_factor` over it.

        Raises:
            NetworkFileError, MovementError, ScenarioError, ConfigError: bad files, junction, movement
                (none of that turn, or a turnaround) or radius; routes that never reach the warm-up.
        """
        self.dt = dt
        self.net_file = Path(net_file)
        self.route_files = tuple(Path(p) for p in route_files)
        command = network_command(self.net_file, self.route_files, dt)
        self.net = read_net(str(self.net_file))
        self.junction = junction
        found = movements(self.net, junction)
        self.movement: Movement = self._ego_movement(found, ego_route, incoming)
        if self.movement.turn == "turnaround":
            raise ScenarioError(f"The ego's movement {self.movement.describe()} is a turnaround; choose another.")
        node = self.net.getNode(junction)
        self.radius = radius if radius is not None else default_radius(self.net, junction, speed_limit, speed_factor)
        self.nearby = Nearby(EGO_ID, self.radius)
        self.index = MovementIndex(frozenset((m.incoming, m.outgoing) for m in found if m.turn != "turnaround"))
        self.region = PolygonRegion(junction_surface([(float(x), float(y)) for x, y in node.getShape()]))
        """The junction's surface."""
        self.paths: dict[tuple[str, str], RoutePath] = {
            (a, b): route_path(self.net, a, b, upstream=self.radius, route_id=f"{a}>{b}")
            for a, b in sorted(self.index.movements)
        }
        """The route path of each movement through the junction (but turnarounds), reaching the radius upstream."""
        self.ego_path = self.paths[self.movement.incoming, self.movement.outgoing]
        self.ego_route = EGO_ROUTE.format(self.movement.incoming, self.movement.outgoing)
        routes = {self.ego_route: self.ego_path.edges}
        self.session = SumoSession.join_command(command, routes, warm_up or NetworkWarmUp())

    def _ego_movement(self, found: Sequence[Movement], ego_route: str | Sequence[str], incoming: str) -> Movement:
        """The ego's movement: the pair, or the turn from `incoming`, or the first incoming edge's that has it."""
        if not isinstance(ego_route, str):
            return resolve_route(self.net, self.junction, ego_route[0], ego_route)
        if incoming:
            return resolve_route(self.net, self.junction, incoming, ego_route)
        for m in found:
            if m.turn == ego_route:
                return m
        listed = "; ".join(m.describe() for m in found) or "none"
        raise ScenarioError(f"Junction {self.junction!r} has no {ego_route!r} movement; its movements: {listed}.")

    def reset(self, s: float, lane: int, speed: float) -> None:
        """Back to the warmed-up city, the ego inserted at `s` on incoming lane `lane` of its path,
        at `speed` [m/s] (placed without SUMO's insertion checks), and the subscription made."""
        self.load(self.session.baseline)
        edge, lane_index, pos = self.ego_path.lane_at(s, lane)
        vehicle = libsumo.vehicle
        vehicle.add(EGO_ID, self.ego_route, typeID=EGO_TYPE, departSpeed=str(max(speed, 0.0)))
        vehicle.moveTo(EGO_ID, f"{edge}_{lane_index}", pos)
        self._take_ego()

    def _take_ego(self) -> None:
        """What the ego needs after its insertion and after every load (which resets the modes to
        SUMO's defaults and drops the subscription): no speed or lane-change control of SUMO's,
        and the subscription."""
        libsumo.vehicle.setSpeedMode(EGO_ID, 0)
        libsumo.vehicle.setLaneChangeMode(EGO_ID, 0)
        self.nearby.subscribe()

    def save(self, path: Path) -> None:
        """Saves the simulation's state (the session's precision and generator) to `path`."""
        libsumo.simulation.saveState(str(path))

    def load(self, path: Path) -> None:
        """Loads a state `save` wrote (or the session's baseline: the warmed-up city without the ego).

        The subscription goes first: a step after the session's clean-up removed the subscribed ego
        fails in SUMO 1.28 ("Vehicle 'ego' is not known"), and a load drops it anyway."""
        self.session.acquire(self)
        self.nearby.unsubscribe()
        self.session.load(path)
        if EGO_ID in libsumo.vehicle.getIDList():
            self._take_ego()

    def step(self, x: float, y: float, heading: float) -> list[Neighbour]:
        """Moves the ego's front bumper to (x, y) heading `heading` [rad], steps SUMO, and returns
        the vehicles near it."""
        libsumo.vehicle.moveToXY(EGO_ID, "", 0, x, y, math.degrees(heading), 2)
        libsumo.simulationStep()
        return self.nearby.read()

    def park(self) -> None:
        """Nothing is kept when another world takes the simulation: the next `reset` starts over."""

    def close(self) -> None:
        """Done with the simulation (the session's last member closes it)."""
        self.session.leave(self)
