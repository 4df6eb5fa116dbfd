"""The ego's path as the shield reads it at any junction but the packaged crossing: the road's
width and the lane to keep at each point of a curved `RoutePath`, the other vehicles that drive
along it, and a lane-keeping law that follows the path's curve.

On the packaged networks the route is one straight line with the same lanes before and after the
junction, and every vehicle that shares the ego's road is on the ego's route; the shield keeps its
own reading there (`core`). Elsewhere the route turns, the outgoing edge has lanes of its own, and
vehicles of other routes share the ego's incoming lane (before they turn off) and its outgoing
edge (after they turned in): these functions give the checks the same questions on such a path.
"""

from __future__ import annotations

import bisect
import functools
import itertools
import math
from collections.abc import Iterable
from dataclasses import dataclass

from wisemove_sumo.world.bicycle import BicycleParams, BicycleState, front_bumper
from wisemove_sumo.world.geometry import Point, distance_to_polyline
from wisemove_sumo.world.intersection import Intersection
from wisemove_sumo.world.junctions.logic import Link
from wisemove_sumo.world.lane_keeping import steering_rate_at
from wisemove_sumo.world.predicates import out_of_road
from wisemove_sumo.world.route_path import PathPiece, RoutePath
from wisemove_sumo.world.vehicles import EGO_ID, VehicleView, make_view

ALIGNED_HEADING = 0.6
"""A vehicle whose heading is within this of the path's at its position drives along the path [rad]
(about 34 deg: a car turning off or in is along it until half-way through its turn; a crossing or
oncoming one is not, and is the junction checks' business)."""
HEADING_SPAN = 0.5
"""A lane line's heading is the direction between its points this far either side [m]."""
CURVE_SPAN = 3.0
"""A lane line's curvature is its turn over this far [m]."""
LATERAL_ACCEL = 3.0
"""The hurry fallback crosses a junction no faster than this lateral acceleration allows on the
ego's link [m/s^2]: at the speed limit it would not follow a tight turn (pure pursuit with
rate-limited steering then runs off the junction's surface on a right turn), and 3 m/s^2 is a
comfortable turn's (a right turn of radius 8 m: 4.9 m/s)."""
LOOKAHEAD_MIN = 3.0
"""The pure-pursuit point of `follow_rate` is at least this far ahead of the rear axle [m]..."""
LOOKAHEAD_TIME = 0.5
"""... or as far as the ego drives in this time [s]."""


def wrap(angle: float) -> float:
    """`angle` wrapped to [-pi, pi) [rad]."""
    return (angle + math.pi) % (2 * math.pi) - math.pi


def _car_lanes(piece: PathPiece) -> list[int]:
    """The indices of an edge piece's car lanes (all its lanes if none is for cars)."""
    return [i for i, ok in enumerate(piece.drivable) if ok] or list(range(len(piece.lane_offsets)))


@functools.cache
def _piece_band(piece: PathPiece) -> tuple[float, float]:
    """(right, left) lateral edges of the piece's car lanes (`_car_lanes`) [m]."""
    lanes = _car_lanes(piece)
    left = max(piece.lane_offsets[i] + piece.lane_widths[i] / 2 for i in lanes)
    right = min(piece.lane_offsets[i] - piece.lane_widths[i] / 2 for i in lanes)
    return right, left


def road_band(route: RoutePath, s: float) -> tuple[float, float] | None:
    """(right, left) lateral edges of the car lanes of the edge at s [m]; None in the junction,
    where only the world's test `off_road` tells (a turn sweeps over its surface beyond both edges'
    lanes, and a point inside a tight turn projects onto the path's coarse polyline unreliably)."""
    piece = route.piece_at(s)
    return _piece_band(piece) if piece.edge else None


def off_road(
    intersection: Intersection,
    route: RoutePath,
    cx: float,
    cy: float,
    heading: float,
    params: BicycleParams,
    margin: float,
) -> bool:
    """The world's off-road test (`predicates.out_of_road`) for the ego's footprint centred at
    (cx, cy) on `route`, grown by `margin` on every side."""
    half = params.length / 2 + margin
    fx, fy = cx + half * math.sin(heading), cy + half * math.cos(heading)
    length, width = params.length + 2 * margin, params.width + 2 * margin
    return out_of_road(make_view(EGO_ID, route, fx, fy, heading, 0.0, 0.0, length, width), intersection)


def lane_centres(route: RoutePath, s: float) -> tuple[float, ...]:
    """The centres of the car lanes (all its lanes if none is for cars) of the edge at s (in the
    junction, of the edge before it) [m]: an upstream edge and the outgoing one have lanes of their
    own, not the incoming edge's (`RoutePath.lane_offsets`)."""
    piece = route.edge_at(s)
    return tuple(piece.lane_offsets[i] for i in _car_lanes(piece))


def nearest_centre(centres: Iterable[float], lateral: float) -> float:
    """The centre of `centres` nearest `lateral` (the first of two as near) [m]."""
    return min(centres, key=lambda centre: abs(centre - lateral))


def nearest_lane(route: RoutePath, s: float, lateral: float) -> float:
    """The centre of the car lane nearest `lateral` of the edge at s (`lane_centres`) [m]."""
    return nearest_centre(lane_centres(route, s), lateral)


def line_s(route: RoutePath, x: float, y: float) -> float:
    """Signed distance of (x, y) past the stop line along the incoming edge's last direction [m]:
    the path's s before the line, without its jump where a point on a lane inside a turn comes
    nearer the junction's part of the path than the edge's."""
    (sx, sy), (ux, uy) = route.stop_line, route.direction
    return (x - sx) * ux + (y - sy) * uy


@dataclass(frozen=True)
class LaneLine:
    """The centre line of the ego's lane through the junction: its link's internal lanes
    (`Link.shape`, stop line to the outgoing lane), continued back along its incoming lane and
    ahead along its outgoing lane (on the route's path, at those lanes' offsets, so a curved
    approach is followed as it curves: continued straight back along the incoming edge's last
    direction, the line left a bending approach and pulled the braking ego off the road);
    distances count from the stop line."""

    route: RoutePath
    shape: tuple[Point, ...]
    along: tuple[float, ...]
    """Distance along `shape` at each vertex [m]."""
    exit_offset: float
    """The outgoing lane's offset on the route's path [m]."""
    entry_offset: float
    """The incoming lane's offset on the route's path [m]."""

    @classmethod
    def of(cls, link: Link, route: RoutePath) -> LaneLine:
        shape = tuple(link.shape)
        along = tuple(itertools.accumulate((math.dist(a, b) for a, b in itertools.pairwise(shape)), initial=0.0))
        exits, entries = route.outgoing.lane_offsets, route.lane_offsets
        entry = entries[min(link.from_index, len(entries) - 1)]
        return cls(route, shape, along, exits[min(link.to_index, len(exits) - 1)], entry)

    def distance(self, x: float, y: float) -> float:
        """Distance from (x, y) to the shape [m]."""
        return distance_to_polyline(self.shape, x, y)

    def progress(self, x: float, y: float) -> float:
        """How far along the line the point (x, y) is [m]: before the stop line, the path's s
        (negative; on a bending approach the straight `line_s` falls short of it, near the line
        inside a turn the path's s jumps ahead of it); past it, its nearest point on the shape, or
        beyond the shape's end along the outgoing edge."""
        route = self.route
        before = line_s(route, x, y)
        if before < 0.0:
            return min(before, route.s(x, y))
        best, best_d = math.inf, 0.0
        for i, ((ax, ay), (bx, by)) in enumerate(itertools.pairwise(self.shape)):
            t = _fraction(x, y, ax, ay, bx, by)
            distance = math.hypot(x - ax - t * (bx - ax), y - ay - t * (by - ay))
            if distance < best:
                best, best_d = distance, self.along[i] + t * (self.along[i + 1] - self.along[i])
        if best_d >= self.along[-1] - 1e-9:
            return self.along[-1] + max(0.0, route.s(x, y) - route.junction_length)
        return best_d

    def heading(self, distance: float) -> float:
        """The line's direction of travel at `distance`, clockwise from north [rad]."""
        (ax, ay), (bx, by) = self.point(distance - HEADING_SPAN), self.point(distance + HEADING_SPAN)
        return math.atan2(bx - ax, by - ay)

    @functools.cached_property
    def crossing_speed(self) -> float:
        """The speed at which the ego can follow the line's sharpest turn with LATERAL_ACCEL
        (sqrt(a / curvature), the curvature its turn over each CURVE_SPAN) [m/s]; inf if it is straight."""
        sharpest = max(
            abs(wrap(self.heading(d + CURVE_SPAN) - self.heading(d))) / CURVE_SPAN
            for d in (i * 0.5 for i in range(int(self.along[-1] / 0.5) + 1))
        )
        return math.sqrt(LATERAL_ACCEL / sharpest) if sharpest > 1e-6 else math.inf

    def point(self, distance: float) -> Point:
        """The point `distance` along the line."""
        route = self.route
        if distance <= 0.0:  # the incoming lane, moved to meet the shape where it starts
            (sx, sy), (lx, ly) = self.shape[0], route.point(0.0, self.entry_offset)
            px, py = route.point(distance, self.entry_offset)
            return sx + px - lx, sy + py - ly
        if distance >= self.along[-1]:
            return route.point(route.junction_length + distance - self.along[-1], self.exit_offset)
        i = min(max(bisect.bisect_right(self.along, distance) - 1, 0), len(self.shape) - 2)
        (ax, ay), (bx, by) = self.shape[i], self.shape[i + 1]
        t = (distance - self.along[i]) / max(self.along[i + 1] - self.along[i], 1e-9)
        return ax + t * (bx - ax), ay + t * (by - ay)


def _fraction(x: float, y: float, ax: float, ay: float, bx: float, by: float) -> float:
    """Where along the segment a-b the point nearest (x, y) lies, in [0, 1]."""
    squared = (bx - ax) ** 2 + (by - ay) ** 2
    if squared <= 0.0:
        return 0.0
    return min(max(((x - ax) * (bx - ax) + (y - ay) * (by - ay)) / squared, 0.0), 1.0)


def follow_rate(
    state: BicycleState,
    route: RoutePath,
    params: BicycleParams,
    dt: float,
    target: float | None,
    lane: LaneLine | None,
) -> float:
    """The steering rate rho [rad/s], within +-rho_max, that follows the ego's lane. Up to and
    through the junction (`lane`, the ego's link's line): pure pursuit from the rear axle of the
    point on `lane` LOOKAHEAD_TIME ahead (at least LOOKAHEAD_MIN), the steering angle reached in two
    steps as the programmed controllers' law does. Without a `lane` (the ego has left the junction,
    or a `target` to steer away to): that law (`lane_keeping.steering_rate_at`) for `target` (None:
    the nearest car lane's centre), gentle on a straight lane, where pure pursuit this close
    overshoots a lane's centre at speed (measured: off the road after a junction); in the junction
    the law steers by the heading of the path's segment under the bumper, which on a junction's
    coarse polyline jumps at each vertex and lags a turn to its inside."""
    if lane is None:
        fx, fy = front_bumper(state, params)
        s, lateral = route.project(fx, fy)
        goal = nearest_lane(route, s, lateral) if target is None else target
        return steering_rate_at(state, route, params, dt, goal)
    ahead = max(LOOKAHEAD_MIN, state.v * LOOKAHEAD_TIME)
    gx, gy = lane.point(lane.progress(state.x, state.y) + ahead)
    bearing = math.atan2(gx - state.x, gy - state.y)
    alpha = wrap(bearing - state.theta)
    distance = max(math.hypot(gx - state.x, gy - state.y), 1e-6)
    psi_wanted = math.atan(2.0 * params.wheelbase * math.sin(alpha) / distance)
    psi_wanted = max(-params.psi_max, min(params.psi_max, psi_wanted))
    return max(-params.rho_max, min(params.rho_max, (psi_wanted - state.psi) / (2 * dt)))


def path_views(route: RoutePath, views: Iterable[VehicleView]) -> list[VehicleView]:
    """The vehicles that drive along the ego's path, each as seen on it (s, lateral and lane on
    `route`): those on the ego's route as they are, and those of other routes whose front lies on
    the path, heading within ALIGNED_HEADING of it (in the ego's lane before they turn off, on the
    outgoing edge after they turned in)."""
    found = []
    for view in views:
        if view.route is route:
            found.append(view)
            continue
        s, lateral = route.project(view.x, view.y)
        if not route.s_min <= s <= route.s_max or abs(wrap(view.heading - route.heading_at(s))) > ALIGNED_HEADING:
            continue
        band = road_band(route, s)
        if band is not None and not band[0] - view.width <= lateral <= band[1] + view.width:
            continue
        found.append(
            make_view(view.vid, route, view.x, view.y, view.heading, view.speed, view.accel, view.length, view.width)
        )
    return found
