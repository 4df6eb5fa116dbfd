"""The runtime safety shield between any controller's action and the world (docs/shield.md), and RSS
behind the same interface (docs/rss.md)."""

from wisemove_sumo.shield.core import (
    REASONS,
    RULES_VERSION,
    Shield,
    ShieldConfig,
    ShieldDecision,
    assumed_top_speed,
    in_force,
)
from wisemove_sumo.shield.factory import SHIELD_KINDS, make_shield
from wisemove_sumo.shield.wrapper import ShieldWrapper

__all__ = [
    "REASONS",
    "RULES_VERSION",
    "SHIELD_KINDS",
    "Shield",
    "ShieldConfig",
    "ShieldDecision",
    "ShieldWrapper",
    "assumed_top_speed",
    "in_force",
    "make_shield",
]
