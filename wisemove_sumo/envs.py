"""Gymnasium registration of every wisemove_sumo environment (imported by the package)."""

from __future__ import annotations

import gymnasium as gym

INTERSECTION_ID = "wisemove_sumo/Intersection-v0"
OPTION_ID = "wisemove_sumo/Option-v0"
HIGH_LEVEL_ID = "wisemove_sumo/HighLevel-v0"


def register_envs() -> None:
    """Registers the ids once; safe to call again."""
    if INTERSECTION_ID not in gym.registry:
        gym.register(id=INTERSECTION_ID, entry_point="wisemove_sumo.intersection_env:IntersectionEnv")
    if OPTION_ID not in gym.registry:
        gym.register(id=OPTION_ID, entry_point="wisemove_sumo.options.option_env:OptionEnv")
    if HIGH_LEVEL_ID not in gym.registry:
        gym.register(id=HIGH_LEVEL_ID, entry_point="wisemove_sumo.hierarchy.high_level_env:HighLevelEnv")
