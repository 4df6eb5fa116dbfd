"""What the world knows of one vehicle at one step: its pose in the route frame and its discrete state.

`DiscreteState` is the paper's z_i (its section 2); `VehicleView` is everything the predicates read,
computed once per vehicle per step from SUMO's pose (or the ego model) and the route geometry.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from wisemove_sumo.world.geometry import Polygon, box_corners
from wisemove_sumo.world.intersection import RouteFrame


class DiscreteState(NamedTuple):
    """The paper's discrete vehicle state z_i = (has_stopped, has_entered, waited)."""

    has_entered_stop_region: bool = False
    has_stopped_in_stop_region: bool = False
    waited: int = -1
    """Steps spent waiting in the stop region (SUMO's clock: from the first step below its halting speed);
    -1 when not waiting there (see `advance`)."""

    def advance(self, in_stop_region: bool, halting: bool, stopped: bool) -> DiscreteState:
        """The transition g_d for one dt.

        `waited` starts counting on the first step the vehicle is halting (below
        `predicates.HALTING_SPEED`) in the stop region and goes up by one every dt after that, as
        long as it stays in the region and either keeps halting or has stopped there; it is -1
        before that (a vehicle that speeds up again before it has stopped starts over) and again
        once it leaves. That is SUMO's waiting clock, which its all-way stop compares, so
        `highest_priority` agrees with who SUMO lets go first; counting only from `stopped` would let
        an ego that creeps to its stop lose its turn to NPCs that SUMO has yielding to it.
        """
        entered = self.has_entered_stop_region or in_stop_region
        has_stopped = self.has_stopped_in_stop_region or (in_stop_region and stopped)
        waiting = in_stop_region and (has_stopped or halting)
        waited = max(self.waited + 1, 0) if waiting else -1  # -1 -> 0, n -> n + 1
        if (
            entered == self.has_entered_stop_region
            and has_stopped == self.has_stopped_in_stop_region
            and waited == self.waited
        ):
            return self
        return DiscreteState(entered, has_stopped, waited)


EGO_ID = "ego"
"""The ego's SUMO vehicle id."""
EGO_TYPE = "ego"
"""The ego's vType (in the route file)."""


class VehicleView(NamedTuple):
    """One vehicle at one step, in world and route coordinates."""

    vid: str
    route: RouteFrame
    x: float
    """Front-bumper X [m] (SUMO's reference point)."""
    y: float
    heading: float
    """Clockwise from north [rad]."""
    speed: float
    accel: float
    """Acceleration of the last step (the paper's a_prev) [m/s^2]."""
    length: float
    width: float
    s: float
    """Front bumper's signed distance past the route's stop line [m]."""
    lateral: float
    """Front bumper's offset left of the route centre line [m]."""
    lane: int
    """Index of the nearest lane (0 = rightmost)."""
    cx: float
    """Footprint centre X [m]."""
    cy: float

    def corners(self) -> Polygon:
        """The footprint rectangle."""
        return box_corners(self.cx, self.cy, self.heading, self.length, self.width)


Pose = tuple[str, RouteFrame, tuple[float, float], float, float, float]
"""What a view is built from: (vid, route, front bumper (x, y), heading [rad], speed, accel); the
position is a pair, as SUMO's `getPosition` returns it."""


def make_view(
    vid: str,
    route: RouteFrame,
    x: float,
    y: float,
    heading: float,
    speed: float,
    accel: float,
    length: float,
    width: float,
) -> VehicleView:
    """The view of a vehicle whose front bumper is at (x, y). The world builds its views with
    `predicates.read_vehicles`, which computes exactly this (tests/world/test_fast_paths.py)."""
    half = length / 2
    s, lateral = route.project(x, y)
    return VehicleView(
        vid,
        route,
        x,
        y,
        heading,
        speed,
        accel,
        length,
        width,
        s,
        lateral,
        route.nearest_lane(lateral),
        x - half * math.sin(heading),
        y - half * math.cos(heading),
    )
