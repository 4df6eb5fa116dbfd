"""How fast the NPCs of a world can get: the bounds the critical gap and the shield assume.

Both predict when an NPC could reach its line at the earliest: accelerating as hard as any driver
of the world may (`DriverProfile.accel`, else `WorldConfig.npc_accel`) up to the speed limit times
the largest speedFactor any may draw. The bounds come from the world's own config, so a scenario
with faster drivers makes those predictions more careful instead of wrong. Every profile a
placement may name counts (the config's drivers and the standard ones), and a placement that fixes
a driver's style beyond them is refused (`check_style`).
"""

from __future__ import annotations

from dataclasses import dataclass

from wisemove_sumo.errors import ScenarioError
from wisemove_sumo.world.config import STANDARD_PROFILES, DriverProfile, WorldConfig


@dataclass(frozen=True)
class TrafficBounds:
    """The largest acceleration and speed factor of any NPC of a world, and its speed limit."""

    accel: float
    """No NPC accelerates harder than this [m/s^2]."""
    speed_factor: float
    """No NPC wants more than the speed limit times this."""
    speed_limit: float
    """[m/s]"""

    @property
    def top_speed(self) -> float:
        """No NPC speeds up beyond this (one placed or arriving faster keeps its speed) [m/s]."""
        return self.speed_limit * self.speed_factor


def _profiles(config: WorldConfig) -> list[DriverProfile]:
    """Every profile an NPC of `config` may have: its drivers, and the standard ones a placement may name."""
    return list({**STANDARD_PROFILES, **{p.name: p for p in config.drivers}}.values())


def traffic_bounds(config: WorldConfig, speed_limit: float) -> TrafficBounds:
    """The bounds of a world of `config` on a network whose speed limit is `speed_limit` [m/s]."""
    profiles = _profiles(config)
    return TrafficBounds(
        accel=max((p.accel or config.npc_accel)[1] for p in profiles),
        speed_factor=max((p.speed_factor or config.npc_speed_factor)[1] for p in profiles),
        speed_limit=speed_limit,
    )


def check_style(config: WorldConfig, name: str, key: str, value: float) -> None:
    """A placement's fixed `speed_factor` or `accel` stays within the world's bounds.

    Raises:
        ScenarioError: it is above them (the critical gap and the shield would not expect it).
    """
    if key not in ("speed_factor", "accel"):
        return
    bounds = traffic_bounds(config, 1.0)
    largest = bounds.accel if key == "accel" else bounds.speed_factor
    if value > largest:
        raise ScenarioError(
            f"{name}: {key} {value} is above the largest of the world's driver profiles ({largest}), which "
            f"the critical gap and the shield assume; give the world a driver profile whose {key} range covers it."
        )
