"""The SUMO junction world: network geometry, ego bicycle model, traffic, right of way, predicates."""

from wisemove_sumo.errors import EpisodeOverError, SnapshotError
from wisemove_sumo.world.bicycle import BicycleParams, BicycleState
from wisemove_sumo.world.config import ArrivalLane, DriverProfile, TurnShares, WorldConfig, WorldMix
from wisemove_sumo.world.episode import EpisodeState, Outcome
from wisemove_sumo.world.predicates import ATOMS, TRAFFIC_RULES, LeaderView
from wisemove_sumo.world.scenarios import SCENARIO_NAMES, Scenario, load_scenario, load_worlds, scenario_names
from wisemove_sumo.world.world import EGO_ID, WORLD_VERSION, Guard, World

__all__ = [
    "ATOMS",
    "EGO_ID",
    "SCENARIO_NAMES",
    "TRAFFIC_RULES",
    "WORLD_VERSION",
    "ArrivalLane",
    "BicycleParams",
    "BicycleState",
    "DriverProfile",
    "EpisodeOverError",
    "EpisodeState",
    "Guard",
    "LeaderView",
    "Outcome",
    "Scenario",
    "SnapshotError",
    "TurnShares",
    "World",
    "WorldConfig",
    "WorldMix",
    "load_scenario",
    "load_worlds",
    "scenario_names",
]
