"""The steering law that brings the ego's front bumper onto a lateral target: the programmed
controllers steer with it, and the runtime shield's fallback steers back to the lane centre with it."""

from __future__ import annotations

import math

from wisemove_sumo.world.bicycle import BicycleParams, BicycleState, front_bumper
from wisemove_sumo.world.intersection import RouteFrame
from wisemove_sumo.world.observation import heading_error
from wisemove_sumo.world.world import World

LATERAL_GAIN = 0.15
"""Desired heading error per metre of lateral error [rad/m]."""
MAX_WANTED_HEADING = 0.3
"""Largest heading error the law asks for [rad]."""
HEADING_TIME = 0.6
"""Time to correct a heading error [s]."""


def lane_centre(world: World) -> float:
    """The lateral offset of the centre of the ego's current lane [m]."""
    view = world.ego_view
    return view.route.lane_offsets[view.lane]


def steering_rate(world: World, target_lateral: float) -> float:
    """The steering rate rho [rad/s], within +-rho_max, that brings the ego's front bumper onto
    `target_lateral` smoothly (see `_rate`)."""
    cfg, ego, view = world.config.ego, world.ego, world.ego_view
    error = view.lateral - target_lateral
    return _rate(error, heading_error(view.heading, view.route, view.s), ego.v, ego.psi, cfg, world.config.dt)


def steering_rate_at(
    state: BicycleState, route: RouteFrame, params: BicycleParams, dt: float, target_lateral: float
) -> float:
    """`steering_rate` for any bicycle state, not only the world's ego: the shield rolls its fallback
    forward with it."""
    fx, fy = front_bumper(state, params)
    s, lateral = route.project(fx, fy)
    return _rate(lateral - target_lateral, heading_error(state.theta, route, s), state.v, state.psi, params, dt)


def _rate(error: float, heading: float, v: float, psi: float, params: BicycleParams, dt: float) -> float:
    """A heading proportional to the lateral `error` (positive: left of the target, so turn right),
    reached in HEADING_TIME, turned into the steering angle the bicycle model needs and reached in
    two steps."""
    wanted_heading = max(-MAX_WANTED_HEADING, min(MAX_WANTED_HEADING, LATERAL_GAIN * error))
    turn_rate = (wanted_heading - heading) / HEADING_TIME
    psi_wanted = math.atan(params.wheelbase * turn_rate / max(v, 1.0))
    psi_wanted = max(-params.psi_max, min(params.psi_max, psi_wanted))
    rho = (psi_wanted - psi) / (2 * dt)
    return max(-params.rho_max, min(params.rho_max, rho))
