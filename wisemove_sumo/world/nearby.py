"""The vehicles near the ego, from one libsumo context subscription on the ego vehicle.

On a whole city network the world reads only the vehicles within `radius` of the ego, so its cost
per step follows the ego's neighbourhood, not the city. The ego is a SUMO vehicle moved by
`moveToXY` each step; SUMO answers the subscription during `simulationStep` with the ids of the
vehicles in range, and `Nearby.read` reads each of them with the getters into a `Neighbour`.

What libsumo 1.28's context subscription does (probed on a 12 x 12 traffic-light grid with 550-730
vehicles running, radii 30, 100 and 250 m, 40 steps each; `tests/world/test_nearby.py` checks each):

* it holds exactly the vehicles whose position (front bumper) is within the radius of the ego's,
  Euclidean distance, boundary included: no miss and no extra against a scan of
  `vehicle.getIDList()` (the nearest left out at 1.0001 R, the farthest kept at 0.9998 R);
* it includes the ego itself (at distance 0): `read` drops it;
* its vehicles come ordered by id as strings (`'124' < '20'`), the order of SUMO's `std::map`,
  so the order is deterministic;
* a `loadState` drops it: the results still readable right after the load are the old ones, and
  after the next step they are empty. So `subscribe` must be called again after every load (the
  world's restore sets the ego's speed and lane-change modes again for the same reason);
* removing the subscribed ego (`vehicle.remove`, as the session's clean-up before a load does)
  makes the next `simulationStep` fail ("Vehicle 'ego' is not known"): `unsubscribe` first;
* it is answered in the step, for the positions after it: the ego's entry is where `moveToXY`
  put it before that step.

Why the ids alone, and the values from the getters: a subscribed value costs SUMO about 1.9 k
instructions a step to fill in (`Vehicle::handleVariable`, a vehicle lookup by id each) and the
SWIG conversion of the results about 1.4 k more, against about 2.2 k for a direct getter call
(callgrind, 100 steps at 550-620 running vehicles, 35 of them within 247 m: the subscription of 9
values 0.80 M instructions a step and its conversion 0.43 M, on a bare step of 13.2 M). Length and
width come from the vehicle's vType, so they are read once per vehicle.
`bench world --network NET --routes ROU` measures the whole against the bare step of the same traffic.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import libsumo
from libsumo import constants as tc

from wisemove_sumo.errors import ConfigError
from wisemove_sumo.world.swig import swig as _swig

ID_ONLY = [tc.TRACI_ID_LIST]
"""The subscription's variables: the ids alone (an empty result per vehicle); the values come from
the getters (see the module docstring)."""


_context_results = _swig("vehicle", "getContextSubscriptionResults")
GETTERS = tuple(
    _swig("vehicle", name)
    for name in (
        "getPosition",
        "getAngle",
        "getSpeed",
        "getAcceleration",
        "getLaneID",
        "getRouteID",
        "getRouteIndex",
        "getLength",
        "getWidth",
    )
)
"""What is read of each nearby vehicle each step; its length and width only when it is first seen."""


class Neighbour(NamedTuple):
    """One vehicle near the ego at one step, as SUMO reports it."""

    vid: str
    x: float
    """Front-bumper X [m] (SUMO's reference point)."""
    y: float
    heading: float
    """Clockwise from north [rad] (SUMO's angle, in radians)."""
    speed: float
    accel: float
    """Acceleration of the last step [m/s^2]."""
    length: float
    width: float
    lane: str
    """SUMO lane id (an internal lane `:<junction>_...` inside a junction)."""
    route: str
    """SUMO route id."""
    route_index: int
    """Index of its current edge in its route (while inside a junction, the edge before it)."""


def meeting_radius(horizon: float, ego_speed: float, npc_speed: float, reach: float) -> float:
    """The radius within which a vehicle can meet the ego within `horizon` seconds [m].

    Two vehicles closing at most at `ego_speed + npc_speed` [m/s] come no nearer in `horizon` [s]
    than their distance less that closing; `reach` [m] adds what their bodies reach beyond their
    front bumpers (both lengths covers it). With the world's horizon the longest critical gap
    (`junctions.gaps.MINOR_LEFT_GAP`, 7.1 s), this holds every foe the ego's right of way can
    depend on: a foe that can reach the ego's conflict area within the gap is within
    `npc_speed * gap` of it, and the conflict area within `ego_speed * gap` of an ego at its line
    (98 m at 13.9 m/s, more than any junction measures).
    """
    for name, value in (("horizon", horizon), ("ego_speed", ego_speed), ("npc_speed", npc_speed), ("reach", reach)):
        if not (value >= 0.0 and math.isfinite(value)):
            raise ConfigError(f"meeting_radius: {name} must be a finite value >= 0, got {value}.")
    return horizon * (ego_speed + npc_speed) + reach


class Nearby:
    """The context subscription on vehicle `ego` of radius `radius` [m], and its reading."""

    def __init__(self, ego: str, radius: float):
        if not (radius > 0.0 and math.isfinite(radius)):
            raise ConfigError(f"Nearby: the radius must be a finite distance > 0 m, got {radius}.")
        self.ego = ego
        self.radius = radius
        self.subscribed = False
        self._sizes: dict[str, tuple[float, float]] = {}
        """Each vehicle's (length, width), read when it is first seen: they come from its vType."""

    def subscribe(self) -> None:
        """Subscribes on the ego (in the simulation now); again after every `loadState`, which drops it."""
        libsumo.vehicle.subscribeContext(self.ego, tc.CMD_GET_VEHICLE_VARIABLE, self.radius, ID_ONLY)
        self.subscribed = True

    def unsubscribe(self) -> None:
        """Ends the subscription, if there is one (before the ego is removed: see the module docstring)."""
        if self.subscribed and self.ego in libsumo.vehicle.getIDList():
            libsumo.vehicle.unsubscribeContext(self.ego, tc.CMD_GET_VEHICLE_VARIABLE, self.radius)
        self.subscribed = False

    def read(self) -> list[Neighbour]:
        """Every vehicle within the radius of the ego after the last step, the ego left out, by id
        as SUMO orders them (see the module docstring)."""
        ego, radians, new, sizes = self.ego, math.radians, tuple.__new__, self._sizes
        position, angle, speed, accel, lane, route, index, length, width = GETTERS
        neighbours = []
        for vid in _context_results(ego):
            if vid == ego:
                continue
            size = sizes.get(vid)
            if size is None:
                size = sizes[vid] = (length(vid), width(vid))
            neighbours.append(
                new(
                    Neighbour,
                    (
                        vid,
                        *position(vid),
                        radians(angle(vid)),
                        speed(vid),
                        accel(vid),
                        *size,
                        lane(vid),
                        route(vid),
                        index(vid),
                    ),
                )
            )
        return neighbours
