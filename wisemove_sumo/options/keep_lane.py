"""KeepLane: drive at the reference speed on the lane centre."""

from __future__ import annotations

from collections.abc import Mapping
from typing import ClassVar

import numpy as np

from wisemove_sumo.options.base import Option, OptionExecution
from wisemove_sumo.world import World

REFERENCE_SPEED = 10.0
"""Cruising speed of the options [m/s]: 90 % of the 11.11 m/s limit, so cruising never speeds."""
STOP_NEAR = 40.0
"""KeepLane hands over once the stop line is this close and the ego has not stopped yet [m]: from
the reference speed, braking at 1.25 m/s^2 (well under a_max) stops the car in that distance."""
HORIZON = 50
"""KeepLane's fixed horizon [steps] (5 s)."""


def stop_line_near(world: World) -> bool:
    """Before the line, not yet stopped there, and within STOP_NEAR of it: time to Stop."""
    atoms = world.atoms
    return atoms["before_intersection"] and not atoms["has_stopped_in_stop_region"] and -world.ego_view.s <= STOP_NEAR


def keep_lane_event(world: World) -> bool:
    """The situations KeepLane leaves to another option: stop line near, a vehicle ahead.

    (The goal region is not one: there the task succeeds only at or below the limit, and KeepLane
    is what drives there.)"""
    return stop_line_near(world) or world.atoms["veh_ahead"]


class KeepLane(Option):
    """Drive at REFERENCE_SPEED on the centre of the current lane.

    * Precondition: none (paper, Table 1); state test: none of its events holds yet and the ego
      is neither in its stop region nor in the junction (there Wait is in charge).
    * Goal: HORIZON steps, or the next event (stop line within STOP_NEAR, a vehicle ahead),
      whichever comes first.
    * Requirements: the traffic rules; additional (paper, Table 2): `G(not stopped_now)` (liveness:
      a cruising car never stands still, which also drives exploration away from the trivial
      "stop and wait out the horizon"), `G(not over_speed_limit)` (the task succeeds only at or
      below the limit; without it DDPG cruised at 11.3 m/s and missed the goal) and
      `G(not veh_ahead_too_close)`.
    * Cost: speed error, lane offset, heading error, jerk, steering.
    """

    name = "KeepLane"
    additional_properties: ClassVar[Mapping[str, str]] = {
        "keep_moving": "G(not stopped_now)",
        "speed_limit": "G(not over_speed_limit)",
        "keep_distance": "G(not veh_ahead_too_close)",
    }
    features = ("v", "psi", "a_prev", "rho_prev", "lane_offset", "heading_error")
    max_steps = HORIZON
    weights: ClassVar[Mapping[str, float]] = {
        "speed": 0.1,
        "lateral": 1.0,
        "heading": 2.0,
        "jerk": 0.002,
        "steering_rate": 0.2,
        "steering": 0.5,
    }

    def initiation_test(self, world: World) -> bool:
        atoms = world.atoms
        return not (keep_lane_event(world) or atoms["in_intersection"] or atoms["in_stop_region"])

    def goal_reached(self, world: World, run: OptionExecution) -> bool:
        return run.steps >= HORIZON or keep_lane_event(world)

    def errors(self, world: World, run: OptionExecution) -> dict[str, float]:
        return {**self.standard_errors(world), "speed": world.ego.v - REFERENCE_SPEED}

    def initial_scenario(self, rng: np.random.Generator) -> dict:
        before = rng.random() < 0.6
        s = float(rng.uniform(-62.0, -25.0) if before else rng.uniform(12.0, 50.0))
        return {
            # From rest too: the full task hands KeepLane a standing ego (its start, after a lost option).
            "ego": {
                "s": s,
                "speed": float(rng.uniform(0.0, 11.0)),
                "offset": float(rng.uniform(-0.6, 0.6)),
                "heading_error": float(rng.uniform(-0.1, 0.1)),
            },
            "npcs": crossing_traffic(rng, int(rng.integers(0, 4))),
        }


def crossing_traffic(rng: np.random.Generator, count: int) -> list[dict]:
    """NPCs on the vertical route only, spread out: traffic that never blocks the ego's lane."""
    slots = rng.permutation(6)[:count]
    return [
        {"route": "v", "lane": int(slot % 2), "s": float(-12.0 - 20.0 * (slot // 2) - rng.uniform(0, 6))}
        for slot in slots
    ]
