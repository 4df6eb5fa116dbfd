"""Stop: come to a standstill in the stop region before the line."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import ClassVar

import numpy as np

from wisemove_sumo.options.base import Option, OptionExecution
from wisemove_sumo.options.keep_lane import crossing_traffic
from wisemove_sumo.world import World
from wisemove_sumo.world.predicates import STOP_REGION_LENGTH

APPROACH = 50.0
"""Stop is available from this far before the line [m]."""
TARGET = 1.0
"""Where the cost wants the front bumper to stop: this far before the line [m]."""
START_DECEL = 1.6
"""Stop is trained from states where braking at this rate (80 % of a_max) stops the car in the
stop region [m/s^2]; other options hand over to it inside that envelope (`stoppable`)."""
START_SLACK = 0.5
"""The envelope's stopping point is at least this far before the line [m]."""
HOLD_SPEED = 0.5
"""`Stop.hold` brakes the ego to a stand once it is slower than this in the stop region [m/s]. The
suite-trained Stop creeps there at 0.02-0.18 m/s, its speed decaying for tens of seconds before
it counts as stopped (measured: up to 36 s from 0.1 m/s), because near its target its cost
hardly asks for the last of the braking and the jerk term penalises it. From this speed braking at
a_max stops the car within 0.25 s and 6 cm."""


def stoppable(distance: float, speed: float) -> bool:
    """True if a car `distance` before the line at `speed` is inside Stop's training envelope:
    braking at START_DECEL stops it START_SLACK before the line."""
    return speed * speed <= 2.0 * START_DECEL * (distance - START_SLACK)


class Stop(Option):
    """Stop in the stop region.

    * Precondition (paper, Table 1): `G(not has_stopped_in_stop_region)`; state test: before the
      line, within APPROACH of it.
    * Goal: `has_stopped_in_stop_region or highest_priority`. The second is for a junction whose
      rule lets the ego go without a stop (a priority road, a green light): the world grants the way
      at the line and Stop ends there. On the packaged networks the way comes only after a stop in
      the stop region, so the goal is the paper's there.
    * Requirements: the traffic rules (phi1 fails if the ego leaves the region without stopping);
      additional: `(not stopped_now) U in_stop_region` (liveness: no stopping short of the region,
      so "stand still anywhere" is not learned) and `G(not in_intersection)` (no overshoot).
    * Cost: distance to TARGET while moving, lane offset, heading error, jerk, steering.
    """

    name = "Stop"
    precondition = "G(not has_stopped_in_stop_region)"
    additional_properties: ClassVar[Mapping[str, str]] = {
        "no_early_stop": "(not stopped_now) U in_stop_region",
        "no_overshoot": "G(not in_intersection)",
    }
    features = (
        "v",
        "psi",
        "a_prev",
        "rho_prev",
        "lane_offset",
        "heading_error",
        "to_stop_line",
        "leader_gap",
        "leader_speed",
    )
    max_steps = 200
    weights: ClassVar[Mapping[str, float]] = {
        "distance": 0.0005,
        "lateral": 1.0,
        "heading": 2.0,
        "jerk": 0.002,
        "steering_rate": 0.2,
        "steering": 0.5,
    }
    """The distance term is small on purpose: 40 m cost ~0.09 a step, so the whole approach costs less
    than the failure reward (a larger one taught DDPG to end episodes early off the road)."""

    def initiation_test(self, world: World) -> bool:
        return world.atoms["before_intersection"] and -world.ego_view.s <= APPROACH

    def goal_reached(self, world: World, run: OptionExecution) -> bool:
        atoms = world.atoms
        return atoms["has_stopped_in_stop_region"] or atoms["highest_priority"]

    def errors(self, world: World, run: OptionExecution) -> dict[str, float]:
        distance = -world.ego_view.s - TARGET
        return {**self.standard_errors(world), "distance": distance if world.ego.v > 0.0 else 0.0}

    def hold(self, world: World, action: np.ndarray) -> np.ndarray:
        """Below HOLD_SPEED in the stop region: brake to a stand this step (at most a_max), keeping
        the policy's steering. A standstill hold, as a car's brake hold: the policy gets the ego
        slow where it should stop, the hold finishes the stop, so the goal is not left to a creep."""
        v = world.ego.v
        if v >= HOLD_SPEED or not world.atoms["in_stop_region"]:
            return action
        cfg = world.config
        return np.array([-min(1.0, v / (cfg.dt * cfg.ego.a_max)), action[1]], dtype=np.float64)

    def initial_scenario(self, rng: np.random.Generator) -> dict:
        s = float(rng.uniform(-APPROACH + 5.0, -STOP_REGION_LENGTH - 3.0))
        # Start no faster than `stoppable` allows: this covers KeepLane's hand-over (STOP_NEAR before
        # the line at the reference speed) and ChangeLane's (its initiation test).
        v_max = min(11.0, math.sqrt(2 * START_DECEL * (-s - START_SLACK)))
        return {
            # From rest up to v_max: the full task starts Stop at any speed its start allows.
            "ego": {"s": s, "speed": float(rng.uniform(0.0, v_max)), "offset": float(rng.uniform(-0.4, 0.4))},
            "npcs": crossing_traffic(rng, int(rng.integers(0, 4))),
        }
