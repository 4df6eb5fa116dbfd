"""ChangeLane: move to the centre of the next lane that continues the ego's movement."""

from __future__ import annotations

from collections.abc import Mapping
from typing import ClassVar

import numpy as np

from wisemove_sumo.options.base import Option, OptionExecution
from wisemove_sumo.options.keep_lane import REFERENCE_SPEED, crossing_traffic
from wisemove_sumo.options.stop import stoppable
from wisemove_sumo.world import World
from wisemove_sumo.world.predicates import travel_time

CLEARANCE = 25.0
"""Lane changes before the junction start at least this far before the stop line [m]."""
CHANGE_TIME = 3.0
"""A lane change from a speed of 2.5 m/s or more takes at most this long [s]: the shipped policy's
changes took 1.7 s (median), 2.4 s (90 %), 3.05 s (99 %), 3.1 s (longest) in 150 episodes of its
option env; the programmed controller's (`backends`) 2.0-3.1 s at the junction's approach."""
CHANGE_DISTANCE = 16.5
"""Slower, a change is as long as the road it needs to move over one lane at a bounded heading [m]:
the programmed controller, accelerating at a_max from 0-2 m/s, covered 15.5-16.2 m in its changes."""


def lane_change_end(speed: float, a_max: float) -> tuple[float, float]:
    """(distance [m], speed [m/s]) at the end of a lane change started at `speed`: an upper bound,
    driving that accelerates at a_max up to REFERENCE_SPEED (ChangeLane's speed cost pulls there;
    a faster speed is kept) for CHANGE_TIME, or until CHANGE_DISTANCE is covered if that is later."""
    top = max(speed, REFERENCE_SPEED)
    duration = max(CHANGE_TIME, travel_time(CHANGE_DISTANCE, speed, a_max, top))
    ramp = min(duration, (top - speed) / a_max)
    end_speed = speed + a_max * ramp
    return (speed + end_speed) / 2.0 * ramp + end_speed * (duration - ramp), end_speed


def can_stop_after_change(world: World) -> bool:
    """Past the junction, or far enough before it that the change ends inside Stop's training
    envelope (`stop.stoppable`). Without it, a change started 50 m before the line at 9.5 m/s ends
    where stopping needs 3.9 m/s^2 against a_max = 2, and Stop, next, breaks phi1."""
    view = world.ego_view
    if view.s - view.length > view.route.junction_length:
        return True
    distance, end_speed = lane_change_end(world.ego.v, world.config.ego.a_max)
    return -view.s > CLEARANCE and stoppable(-view.s - distance, end_speed)


def target_lane(world: World, start_lane: int) -> int | None:
    """The lane a change from `start_lane` goes to: the nearest other lane that continues the ego's
    movement (`Intersection.route_lanes`: the incoming lanes with a connection onto its outgoing
    edge; the lower one of two as near), or None when there is none. Never a lane that turns
    elsewhere: from it the ego could not follow its route. On the packaged two-lane roads both lanes
    go straight on, so this is the other lane."""
    lanes = world.intersection.route_lanes[world.ego_view.route.route_id]
    others = [lane for lane in lanes if lane != start_lane]
    return min(others, key=lambda lane: (abs(lane - start_lane), lane)) if others else None


def target_lateral(world: World, run: OptionExecution) -> float:
    """Centre of the lane the change goes to (`target_lane`) [m]."""
    lane = target_lane(world, run.start_lane)
    return world.ego_view.route.lane_offsets[run.start_lane if lane is None else lane]


class ChangeLane(Option):
    """Change to the other lane of the road and settle on its centre.

    * Precondition (paper, Table 1): `G(not(in_intersection or in_stop_region))`: lane changes
      happen on normal road only; state test: there is a lane to go to that continues the ego's
      movement (`target_lane`), no vehicle too close ahead, and before the junction the ego can
      still stop before the line once the change is done (`can_stop_after_change`).
    * Goal: centred (`lane_centred`) in a lane the ego did not start in.
    * Requirements: the traffic rules; additional: `G(not stopped_now)` (liveness) and
      `G(not veh_ahead_too_close)`.
    * Cost: offset from the target lane's centre, speed error, heading error, jerk, steering.
    """

    name = "ChangeLane"
    version = 2
    """The initiation test asks `can_stop_after_change` (docs/history.md: what version 1 asked)."""
    precondition = "G(not(in_intersection or in_stop_region))"
    additional_properties: ClassVar[Mapping[str, str]] = {
        "keep_moving": "G(not stopped_now)",
        "keep_distance": "G(not veh_ahead_too_close)",
    }
    features = ("v", "psi", "a_prev", "rho_prev", "heading_error", "leader_gap", "leader_speed")
    """Plus, last, the offset from the target lane's centre in lane widths (see `observe`)."""
    max_steps = 80
    weights: ClassVar[Mapping[str, float]] = {
        "target": 0.3,
        "speed": 0.05,
        "heading": 2.0,
        "jerk": 0.002,
        "steering_rate": 0.2,
        "steering": 0.5,
    }

    def initiation_test(self, world: World) -> bool:
        if target_lane(world, world.ego_view.lane) is None:
            return False
        return can_stop_after_change(world) and not world.atoms["veh_ahead_too_close"]

    def observe(self, world: World, run: OptionExecution) -> np.ndarray:
        view = world.ego_view
        offset = (view.lateral - target_lateral(world, run)) / view.route.lane_width
        return np.append(super().observe(world, run), np.float32(offset))

    @property
    def observation_size(self) -> int:
        return len(self.features) + 1

    def goal_reached(self, world: World, run: OptionExecution) -> bool:
        return world.ego_view.lane != run.start_lane and world.atoms["lane_centred"]

    def errors(self, world: World, run: OptionExecution) -> dict[str, float]:
        return {
            **self.standard_errors(world),
            "target": world.ego_view.lateral - target_lateral(world, run),
            "speed": world.ego.v - REFERENCE_SPEED,
        }

    def initial_scenario(self, rng: np.random.Generator) -> dict:
        before = rng.random() < 0.6
        s = float(rng.uniform(-62.0, -30.0) if before else rng.uniform(12.0, 45.0))
        return {
            "ego": {"s": s, "speed": float(rng.uniform(1.0, 11.0)), "offset": float(rng.uniform(-0.3, 0.3))},
            "npcs": crossing_traffic(rng, int(rng.integers(0, 4))),
        }
