"""ChangeLane: move to the centre of the other lane."""

from __future__ import annotations

from collections.abc import Mapping
from typing import ClassVar

import numpy as np

from wisemove_sumo.options.base import Option, OptionExecution
from wisemove_sumo.options.keep_lane import REFERENCE_SPEED, crossing_traffic
from wisemove_sumo.world import World


def target_lateral(world: World, run: OptionExecution) -> float:
    """Centre of the lane the change goes to: the other one than at the start [m]."""
    offsets = world.ego_view.route.lane_offsets
    return offsets[-1] if run.start_lane == 0 else offsets[0]


class ChangeLane(Option):
    """Change to the other lane of the road and settle on its centre.

    * Precondition (paper, Table 1): `G(not(in_intersection or in_stop_region))`: lane changes
      happen on normal road only.
    * Goal: centred (`lane_centred`) in the lane the ego did not start in.
    * Requirements: the traffic rules; additional: `G(not stopped_now)` (liveness) and
      `G(not veh_ahead_too_close)`.
    * Cost: offset from the target lane's centre, speed error, heading error, jerk, steering.
    """

    name = "ChangeLane"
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
        view = world.ego_view
        away_from_junction = -view.s > 25.0 or view.s - view.length > view.route.junction_length
        return away_from_junction and not world.atoms["veh_ahead_too_close"]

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
