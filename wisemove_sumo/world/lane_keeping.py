"""The steering law that brings the ego's front bumper onto a lateral target: the programmed
controllers steer with it, and the runtime shield's fallback steers back to the lane centre with it."""

from __future__ import annotations

import math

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
    """The steering rate rho [rad/s], within +-rho_max, that brings the front bumper onto
    `target_lateral` smoothly: a heading proportional to the lateral error, reached in HEADING_TIME,
    turned into the steering angle the bicycle model needs and reached in two steps."""
    cfg, ego, view = world.config.ego, world.ego, world.ego_view
    error = view.lateral - target_lateral  # positive: left of the target, so turn right (clockwise)
    wanted_heading = max(-MAX_WANTED_HEADING, min(MAX_WANTED_HEADING, LATERAL_GAIN * error))
    turn_rate = (wanted_heading - heading_error(view.heading, view.route)) / HEADING_TIME
    psi_wanted = math.atan(cfg.wheelbase * turn_rate / max(ego.v, 1.0))
    psi_wanted = max(-cfg.psi_max, min(cfg.psi_max, psi_wanted))
    rho = (psi_wanted - ego.psi) / (2 * world.config.dt)
    return max(-cfg.rho_max, min(cfg.rho_max, rho))
