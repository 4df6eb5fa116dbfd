"""The SUMO intersection world: network geometry, ego bicycle model, traffic, predicates."""

from wisemove_sumo.errors import EpisodeOverError, SnapshotError
from wisemove_sumo.world.bicycle import BicycleParams, BicycleState
from wisemove_sumo.world.config import WorldConfig
from wisemove_sumo.world.episode import EpisodeState, Outcome
from wisemove_sumo.world.predicates import ATOMS, TRAFFIC_RULES, LeaderView
from wisemove_sumo.world.world import EGO_ID, World

__all__ = [
    "ATOMS",
    "EGO_ID",
    "TRAFFIC_RULES",
    "BicycleParams",
    "BicycleState",
    "EpisodeOverError",
    "EpisodeState",
    "LeaderView",
    "Outcome",
    "SnapshotError",
    "World",
    "WorldConfig",
]
