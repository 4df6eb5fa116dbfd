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

import functools
import math
from collections.abc import Iterable

from wisemove_sumo.world.bicycle import BicycleParams, BicycleState, front_bumper
from wisemove_sumo.world.geometry import Polygon, boundary_samples, box_corners, contains_point
from wisemove_sumo.world.junctions.logic import Link
from wisemove_sumo.world.route_path import PathPiece, RoutePath
from wisemove_sumo.world.vehicles import VehicleView, make_view

ALIGNED_HEADING = 0.6
"""A vehicle whose heading is within this of the path's at its position drives along the path [rad]
(about 34 deg: a car turning off or in is along it until half-way through its turn; a crossing or
oncoming one is not, and is the junction checks' business)."""
LOOKAHEAD_MIN = 4.0
"""The pure-pursuit point of `follow_rate` is at least this far ahead of the rear axle [m]..."""
LOOKAHEAD_TIME = 0.8
"""... or as far as the ego drives in this time [s]."""


def wrap(angle: float) -> float:
    """`angle` wrapped to [-pi, pi) [rad]."""
    return (angle + math.pi) % (2 * math.pi) - math.pi


@functools.cache
def _piece_band(piece: PathPiece) -> tuple[float, float]:
    """(right, left) lateral edges of the piece's car lanes (all its lanes if none is for cars) [m]."""
    lanes = [i for i, ok in enumerate(piece.drivable) if ok] or list(range(len(piece.lane_offsets)))
    left = max(piece.lane_offsets[i] + piece.lane_widths[i] / 2 for i in lanes)
    right = min(piece.lane_offsets[i] - piece.lane_widths[i] / 2 for i in lanes)
    return right, left


def _neighbours(route: RoutePath, piece: PathPiece) -> tuple[PathPiece, PathPiece]:
    """The edges before and after a junction's piece."""
    index = route.pieces.index(piece)
    return route.pieces[index - 1], route.pieces[index + 1]


def road_band(route: RoutePath, s: float) -> tuple[float, float]:
    """(right, left) lateral edges of the road at s that surely lie on it [m]: the car lanes of the
    edge there; in the junction, the band the edges before and after it share (the junction's own
    surface is wider, and the exact test `off_road` decides beyond this band)."""
    piece = route.piece_at(s)
    if piece.edge:
        return _piece_band(piece)
    before, after = (_piece_band(p) for p in _neighbours(route, piece))
    return max(before[0], after[0]), min(before[1], after[1])


def off_road(corners: Polygon, road: Iterable[Polygon]) -> bool:
    """Some corner or edge midpoint of the footprint `corners` lies on none of the road's convex
    pieces (the world's `out_of_road` test, without its straight-road shortcut)."""
    pieces = tuple(road)
    return any(not any(contains_point(piece, p) for piece in pieces) for p in boundary_samples(corners))


def footprint(cx: float, cy: float, heading: float, params: BicycleParams, margin: float) -> Polygon:
    """The ego's footprint centred at (cx, cy), grown by `margin` on every side."""
    return box_corners(cx, cy, heading, params.length + 2 * margin, params.width + 2 * margin)


def lane_target(route: RoutePath, s: float, lateral: float, link: Link | None) -> float:
    """The lateral offset of the lane the ego keeps at s [m]: on an edge, the centre of its car lane
    nearest `lateral`; in the junction, the ego's link (`link`: from its incoming lane onto its
    outgoing one) followed from the one lane's centre to the other's in proportion to s (the path's
    centre line is the mean of the connections, so a link runs across it); without a link, the
    edge before the junction's lane."""
    piece = route.piece_at(s)
    if piece.edge:
        return _nearest_lane(piece, lateral)
    before, after = _neighbours(route, piece)
    if link is None:
        return _nearest_lane(before, lateral)
    share = min(max(s / max(route.junction_length, 1e-9), 0.0), 1.0)
    start = before.lane_offsets[min(link.from_index, len(before.lane_offsets) - 1)]
    end = after.lane_offsets[min(link.to_index, len(after.lane_offsets) - 1)]
    return start + share * (end - start)


def _nearest_lane(piece: PathPiece, lateral: float) -> float:
    lanes = [i for i, ok in enumerate(piece.drivable) if ok] or list(range(len(piece.lane_offsets)))
    return min((piece.lane_offsets[i] for i in lanes), key=lambda centre: abs(centre - lateral))


def follow_rate(
    state: BicycleState, route: RoutePath, params: BicycleParams, dt: float, target: float, link: Link | None
) -> float:
    """The steering rate rho [rad/s], within +-rho_max, that follows the path at `target` offset:
    pure pursuit from the rear axle of a point LOOKAHEAD_TIME ahead (at least LOOKAHEAD_MIN), at
    `target` on an edge and along the ego's link in the junction (`lane_target`), the steering angle
    reached in two steps as the programmed controllers' law does. That law
    (`lane_keeping.steering_rate_at`) steers by the heading of the path's segment under the bumper,
    which on a junction's coarse polyline jumps at each vertex and lags a turn to its inside."""
    fx, fy = front_bumper(state, params)
    s = route.s(fx, fy)
    ahead = max(LOOKAHEAD_MIN, state.v * LOOKAHEAD_TIME)
    point_s = s - params.axle_to_front + ahead
    gx, gy = route.point(point_s, lane_target(route, point_s, target, link))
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
        right, left = road_band(route, s)
        if not right - view.width <= lateral <= left + view.width:
            continue
        found.append(
            make_view(view.vid, route, view.x, view.y, view.heading, view.speed, view.accel, view.length, view.width)
        )
    return found
