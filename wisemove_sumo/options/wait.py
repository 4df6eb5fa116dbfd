"""Wait: wait at the stop line for the right of way, then cross the junction."""

from __future__ import annotations

from collections.abc import Mapping
from typing import ClassVar

import numpy as np

from wisemove_sumo.options.base import Option, OptionExecution
from wisemove_sumo.options.keep_lane import REFERENCE_SPEED
from wisemove_sumo.world import World


def may_go(world: World) -> bool:
    """The ego has the right of way and nobody is in the junction."""
    atoms = world.atoms
    return atoms["highest_priority"] and atoms["intersection_is_clear"]


class Wait(Option):
    """Wait in the stop region until the ego has priority and the junction is clear, then cross.

    * Precondition (paper, Table 1, with `before_intersection` beside `in_stop_region`):
      `G((has_stopped_in_stop_region and (in_stop_region or before_intersection)) U highest_priority)`.
      At a junction whose rule asks no stop of the ego's link (a yield line, a green light) the
      world's `in_stop_region` is false (`world.md`, "Any junction"), so an ego that stopped at the
      line for a foe with priority waits before the line. On the packaged networks the two are one:
      an ego that has stopped in its stop region and is before the line is in it.
    * Goal: `past_intersection` (the rear bumper has left the junction).
    * Requirements: the traffic rules (phi2 and phi3 are what waiting is about); additional:
      `G((highest_priority and intersection_is_clear and stopped_now) => X not stopped_now)`
      (liveness: once it may go, it goes; without it waiting forever is safe and learned) and
      `G(not veh_ahead_too_close)`.
    * Cost: while it may go, the speed error; always lane offset, heading error, jerk, steering.
    """

    name = "Wait"
    precondition = "G((has_stopped_in_stop_region and (in_stop_region or before_intersection)) U highest_priority)"
    additional_properties: ClassVar[Mapping[str, str]] = {
        "go_when_free": "G((highest_priority and intersection_is_clear and stopped_now) => X not stopped_now)",
        "keep_distance": "G(not veh_ahead_too_close)",
    }
    features = (
        "v",
        "psi",
        "a_prev",
        "rho_prev",
        "lane_offset",
        "heading_error",
        "to_junction_exit",
        "highest_priority",
        "intersection_is_clear",
        "in_stop_region",
        "leader_gap",
        "leader_speed",
    )
    max_steps = 400
    weights: ClassVar[Mapping[str, float]] = {
        "speed": 0.1,
        "lateral": 1.0,
        "heading": 2.0,
        "jerk": 0.002,
        "steering_rate": 0.2,
        "steering": 0.5,
    }

    def goal_reached(self, world: World, run: OptionExecution) -> bool:
        return world.atoms["past_intersection"]

    def errors(self, world: World, run: OptionExecution) -> dict[str, float]:
        going = may_go(world) or world.atoms["in_intersection"]
        return {**self.standard_errors(world), "speed": world.ego.v - REFERENCE_SPEED if going else 0.0}

    def initial_scenario(self, rng: np.random.Generator) -> dict:
        npcs = []
        for lane in range(2):  # traffic at the other approach: waiting at its line or arriving
            if rng.random() < 0.7:
                if rng.random() < 0.5:
                    npcs.append({"route": "v", "lane": lane, "s": float(rng.uniform(-2.0, -0.3)), "speed": 0.0})
                else:
                    npcs.append(
                        {
                            "route": "v",
                            "lane": lane,
                            "s": float(rng.uniform(-30.0, -8.0)),
                            "speed": float(rng.uniform(2.0, 8.0)),
                        }
                    )
        return {"ego": {"s": float(rng.uniform(-4.5, -0.5)), "speed": 0.0}, "npcs": npcs}
