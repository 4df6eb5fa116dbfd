"""The runtime safety shield between any controller's action and the world (docs/shield.md)."""

from wisemove_sumo.shield.core import REASONS, RULES_VERSION, Shield, ShieldConfig, ShieldDecision
from wisemove_sumo.shield.wrapper import ShieldWrapper

__all__ = ["REASONS", "RULES_VERSION", "Shield", "ShieldConfig", "ShieldDecision", "ShieldWrapper"]
