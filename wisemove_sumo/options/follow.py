"""Follow: keep a safe, steady gap behind the vehicle ahead."""

from __future__ import annotations

from collections.abc import Mapping
from typing import ClassVar

import numpy as np

from wisemove_sumo.options.base import Option, OptionExecution
from wisemove_sumo.options.keep_lane import crossing_traffic
from wisemove_sumo.world import World

GAP_STANDSTILL = 3.0
"""Desired bumper gap at rest [m] (the too-close threshold is 2 m)."""
GAP_HEADWAY = 1.0
"""Desired extra gap per m/s of ego speed [s] (the too-close threshold is 0.5 s)."""
GAP_ERROR_CLIP = 20.0
"""The gap error the cost sees is clipped to +-this [m]."""
HORIZON = 100
"""Follow hands back after this many steps [steps] (10 s)."""


def desired_gap(speed: float) -> float:
    """The gap Follow aims for at `speed` [m]."""
    return GAP_STANDSTILL + GAP_HEADWAY * speed


def leader_crossed(world: World) -> bool:
    """The leader has passed the stop line while the ego has yet to stop at it: Stop's turn."""
    leader = world.leader
    atoms = world.atoms
    return (
        leader is not None
        and leader.view.s > 0.0
        and atoms["before_intersection"]
        and not atoms["has_stopped_in_stop_region"]
    )


def follow_done(world: World) -> bool:
    """The situations Follow leaves to another option."""
    atoms = world.atoms
    return not atoms["veh_ahead"] or atoms["in_stop_region"] or atoms["in_intersection"] or leader_crossed(world)


class Follow(Option):
    """Follow the vehicle ahead.

    * Precondition (paper, Table 1): `G(veh_ahead)`; state test: none of its goal events holds.
    * Goal: HORIZON steps, or an event (`follow_done`): the leader is gone (`not veh_ahead`), the
      ego is in its stop region or the junction (Stop's and Wait's turn), or the leader has
      crossed the stop line the ego has yet to stop at (following it would run the stop sign).
    * Requirements: the traffic rules; additional (paper, Table 2): `G(not veh_ahead_too_close)`
      and `G(not in_intersection)` (following a leader across the junction ignores the stop).
    * Cost: gap error against `desired_gap`, lane offset, heading error, jerk, steering.
    """

    name = "Follow"
    precondition = "G(veh_ahead)"
    additional_properties: ClassVar[Mapping[str, str]] = {
        "keep_distance": "G(not veh_ahead_too_close)",
        "no_junction": "G(not in_intersection)",
    }
    features = (
        "v",
        "psi",
        "a_prev",
        "rho_prev",
        "lane_offset",
        "heading_error",
        "leader_gap",
        "leader_speed",
        "to_stop_line",
    )
    max_steps = HORIZON
    weights: ClassVar[Mapping[str, float]] = {
        "gap": 0.002,
        "lateral": 1.0,
        "heading": 2.0,
        "jerk": 0.002,
        "steering_rate": 0.2,
        "steering": 0.5,
    }
    """Small gap weight, error clipped to GAP_ERROR_CLIP: a 20 m error costs 0.09 a step, so no
    episode's costs outweigh the failure reward (larger ones taught DDPG to leave the road)."""

    def initiation_test(self, world: World) -> bool:
        return not follow_done(world)

    def goal_reached(self, world: World, run: OptionExecution) -> bool:
        return run.steps >= HORIZON or follow_done(world)

    def errors(self, world: World, run: OptionExecution) -> dict[str, float]:
        leader = world.leader
        gap_error = 0.0 if leader is None else leader.gap - desired_gap(world.ego.v)
        gap_error = max(-GAP_ERROR_CLIP, min(GAP_ERROR_CLIP, gap_error))
        return {**self.standard_errors(world), "gap": gap_error}

    def initial_scenario(self, rng: np.random.Generator) -> dict:
        lane = int(rng.integers(2))
        s = float(rng.uniform(-65.0, -45.0))
        leader_speed = float(rng.uniform(0.0, 9.0))
        ego_speed = float(rng.uniform(max(0.0, leader_speed - 3.0), min(11.0, leader_speed + 3.0)))
        gap = float(rng.uniform(desired_gap(ego_speed), 30.0))
        return {
            "ego": {"lane": lane, "s": s, "speed": ego_speed},
            "npcs": [
                {"route": "h", "lane": lane, "s": s + 4.5 + gap, "speed": leader_speed},
                *crossing_traffic(rng, int(rng.integers(0, 3))),
            ],
        }
