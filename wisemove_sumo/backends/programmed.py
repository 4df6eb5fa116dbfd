"""Programmed controllers: a hand-written rule per option, the baseline and sanity check.

They use the same `Controller` interface as learned policies (features ignored, the world read
directly), so the options graph, the evaluations and MCTS run with either.
"""

from __future__ import annotations

import math

import numpy as np

from wisemove_sumo.backends.base import Controller
from wisemove_sumo.options.keep_lane import REFERENCE_SPEED
from wisemove_sumo.options.stop import TARGET
from wisemove_sumo.options.wait import may_go
from wisemove_sumo.world import World
from wisemove_sumo.world.lane_keeping import lane_centre, steering_rate

SPEED_GAIN = 1.0
"""Acceleration per m/s of speed error [1/s]."""
COMFORT_DECEL = 1.5
"""Braking the stopping profile plans with [m/s^2]."""


def speed_action(world: World, target: float) -> float:
    """Normalised acceleration toward a target speed."""
    a_max = world.config.ego.a_max
    return max(-1.0, min(1.0, SPEED_GAIN * (target - world.ego.v) / a_max))


def steer_action(world: World, target_lateral: float) -> float:
    """Normalised steering rate that brings the front bumper onto `target_lateral`, smoothly."""
    return steering_rate(world, target_lateral) / world.config.ego.rho_max


class KeepLaneRule:
    """Cruise at the reference speed on the lane centre."""

    def act(self, features: np.ndarray, world: World) -> np.ndarray:
        return np.array([speed_action(world, REFERENCE_SPEED), steer_action(world, lane_centre(world))], np.float32)


class StopRule:
    """Approach along a constant-deceleration profile, then brake as hard as stopping TARGET before
    the line requires."""

    def act(self, features: np.ndarray, world: World) -> np.ndarray:
        a_max = world.config.ego.a_max
        distance = -world.ego_view.s - TARGET
        if distance <= 0.05:
            accel = -1.0
        else:
            required = world.ego.v**2 / (2 * distance)
            if required >= COMFORT_DECEL:
                accel = -min(required, a_max) / a_max
            else:
                accel = speed_action(world, min(REFERENCE_SPEED, math.sqrt(2 * COMFORT_DECEL * distance)))
        return np.array([accel, steer_action(world, lane_centre(world))], np.float32)


class WaitRule:
    """Hold until the ego has priority and the junction is clear, then cross at the reference speed."""

    def act(self, features: np.ndarray, world: World) -> np.ndarray:
        going = may_go(world) or world.atoms["in_intersection"]
        accel = speed_action(world, REFERENCE_SPEED) if going else -1.0
        return np.array([accel, steer_action(world, lane_centre(world))], np.float32)


IDM_GAP = 3.0
"""Intelligent Driver Model standstill gap [m]."""
IDM_HEADWAY = 1.2
"""IDM time headway [s]."""
IDM_DECEL = 2.0
"""IDM comfortable deceleration [m/s^2]."""


class FollowRule:
    """The Intelligent Driver Model (Treiber et al. 2000) toward the reference speed."""

    def act(self, features: np.ndarray, world: World) -> np.ndarray:
        a_max, v = world.config.ego.a_max, world.ego.v
        accel = a_max * (1 - (v / REFERENCE_SPEED) ** 4)
        leader = world.leader
        if leader is not None:
            lead, gap = leader.view, leader.gap
            wanted = IDM_GAP + v * IDM_HEADWAY + v * (v - lead.speed) / (2 * math.sqrt(a_max * IDM_DECEL))
            accel -= a_max * (max(wanted, 0.0) / max(gap, 0.1)) ** 2
        return np.array([max(-1.0, min(1.0, accel / a_max)), steer_action(world, lane_centre(world))], np.float32)


class ChangeLaneRule:
    """Steer onto the target lane's centre at the reference speed.

    The target comes from ChangeLane's last feature (offset from the target centre, in lane
    widths), so the rule needs no memory of where the change began.
    """

    def act(self, features: np.ndarray, world: World) -> np.ndarray:
        view = world.ego_view
        target = view.lateral - float(features[-1]) * view.route.lane_width
        return np.array([speed_action(world, REFERENCE_SPEED), steer_action(world, target)], np.float32)


PROGRAMMED_CONTROLLERS: dict[str, type[Controller]] = {
    "KeepLane": KeepLaneRule,
    "Stop": StopRule,
    "Wait": WaitRule,
    "Follow": FollowRule,
    "ChangeLane": ChangeLaneRule,
}
"""Programmed controller class per option name."""
