"""The SUMO intersection world: network geometry, ego bicycle model, traffic, predicates."""

from wisemove_sumo.world.bicycle import BicycleParams, BicycleState
from wisemove_sumo.world.config import WorldConfig
from wisemove_sumo.world.predicates import ATOMS, TRAFFIC_RULES
from wisemove_sumo.world.world import EGO_ID, EpisodeOverError, Outcome, World

__all__ = [
    "ATOMS",
    "BicycleParams",
    "BicycleState",
    "EGO_ID",
    "EpisodeOverError",
    "Outcome",
    "TRAFFIC_RULES",
    "World",
    "WorldConfig",
]
