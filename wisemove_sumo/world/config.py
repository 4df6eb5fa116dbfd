"""The world's configuration: one frozen dataclass, defaulting to WiseMove's values (ego dynamics,
60 s episodes, up to 6 NPCs) and to this package's traffic generator's."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from wisemove_sumo.errors import ConfigError
from wisemove_sumo.resources import NET_FILE, ROUTE_FILE
from wisemove_sumo.world.bicycle import BicycleParams


def _check_range(name: str, bounds: tuple[float, float], low: float = -float("inf")) -> None:
    if not (low <= bounds[0] <= bounds[1]):
        raise ConfigError(f"WorldConfig.{name} must be an increasing pair at or above {low}, got {list(bounds)}.")


@dataclass(frozen=True)
class WorldConfig:
    """Everything that shapes an episode; `World(None)` uses these defaults.

    Load one from JSON with `wisemove_sumo.config.load_json(WorldConfig, path)`; unknown keys are
    rejected by name.
    """

    net_file: Path = NET_FILE
    """SUMO network (default: the packaged four-way all-way stop)."""
    route_file: Path = ROUTE_FILE
    """vTypes `aggressive` and `ego` and routes `h` and `v`."""
    dt: float = 0.1
    """Simulation step [s]."""
    ego: BicycleParams = field(default_factory=BicycleParams)
    """Ego dynamics and size (paper, eq. (1))."""
    timeout: float = 60.0
    """Simulated time after which an episode is truncated [s]."""
    npc_count: tuple[int, int] = (0, 6)
    """Inclusive range of the number of NPCs, drawn uniformly."""
    ego_start_s: tuple[float, float] = (-60.0, -25.0)
    """Range of the ego's initial front-bumper distance past the stop line [m] (negative: before)."""
    ego_start_speed: tuple[float, float] = (0.0, 11.11)
    """Range of the ego's initial speed [m/s], capped so the ego can still stop before its line
    braking at 90 % of a_max (a start that forces a violation would measure nothing)."""
    npc_speed: tuple[float, float] = (0.0, 11.11)
    """Range of an NPC's initial speed [m/s], further capped so it can stop at its stop line."""
    npc_gap: float = 5.0
    """Smallest bumper-to-bumper gap between placed vehicles in one lane at standstill [m]."""
    npc_headway: float = 1.0
    """Added to `npc_gap` per m/s of the follower's initial speed [s]."""
    npc_speed_factor: tuple[float, float] = (1.05, 1.3)
    """Range of an NPC's speedFactor (desired speed / limit), drawn at insertion."""
    npc_tau: tuple[float, float] = (0.5, 1.0)
    """Range of an NPC's desired time headway [s]."""
    npc_accel: tuple[float, float] = (2.5, 4.0)
    """Range of an NPC's maximum acceleration [m/s^2]."""

    def __post_init__(self) -> None:
        if not (0.0 < self.dt <= 1.0):
            raise ConfigError(f"WorldConfig.dt must be in (0, 1] s, got {self.dt}.")
        if self.timeout <= 0:
            raise ConfigError(f"WorldConfig.timeout must be positive, got {self.timeout}.")
        if not (0 <= self.npc_count[0] <= self.npc_count[1]):
            raise ConfigError(f"WorldConfig.npc_count must be 0 <= low <= high, got {list(self.npc_count)}.")
        _check_range("ego_start_s", self.ego_start_s)
        for name in ("ego_start_speed", "npc_speed", "npc_tau"):
            _check_range(name, getattr(self, name), low=0.0)
        for name in ("npc_speed_factor", "npc_accel"):
            bounds = getattr(self, name)
            if bounds[0] <= 0:
                raise ConfigError(f"WorldConfig.{name} must be positive, got {list(bounds)}.")
            _check_range(name, bounds, low=0.0)
        if self.npc_gap < 0 or self.npc_headway < 0:
            raise ConfigError(
                f"WorldConfig.npc_gap and npc_headway must be >= 0, got {self.npc_gap}, {self.npc_headway}."
            )
