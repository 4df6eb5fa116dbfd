"""The world's configuration: one frozen dataclass, defaulting to WiseMove's values (ego dynamics,
60 s episodes, up to 6 NPCs) and to this package's traffic generator's: the `paper` scenario.

`DriverProfile` (a driver's vType, per-vehicle ranges and rule-breaking) and `ArrivalLane` (traffic
that keeps coming into one lane) are the parts of a scenario beyond the paper's task; their
defaults (one `aggressive` profile, no arrivals) draw no extra random number, so the default
world's episodes are exactly the paper's.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

from wisemove_sumo.errors import ConfigError, did_you_mean
from wisemove_sumo.resources import NET_FILE, ROUTE_FILE
from wisemove_sumo.world.bicycle import BicycleParams
from wisemove_sumo.world.movements import TURNS

GOAL_DISTANCE = 56.5
"""Default distance of the goal line along the ego's outgoing edge [m]: on the packaged networks the
outgoing edge starts at x = 3.5 m, so the goal line is the paper's x = 60 m."""
SHARE_TOLERANCE = 1e-6
"""How far the drivers' shares may add up from 1 (0.6 + 0.3 + 0.1 is 0.9999999999999999 in floats)."""
RECKLESS_SPEED_MODE = 23
"""SUMO speed mode of a driver who runs the all-way stop: 31 (SUMO's default) without bit 3,
"regard right of way at intersections". Measured on libsumo 1.28: such a vehicle never stops in
its stop region and enters the junction while a foe has the way, but still brakes for a vehicle
already inside the junction (mode 39, bit 5 too, drove into it)."""


@dataclass(frozen=True)
class DriverProfile:
    """A kind of NPC driver: its vType (in the route file), its per-vehicle ranges and whether it
    keeps the all-way stop's rule. A range left None is the `WorldConfig.npc_*` range."""

    name: str = "aggressive"
    """How scenarios, placements and recordings call it."""
    vtype: str = "aggressive"
    """The SUMO vType (deterministic: sigma=0, speedDev=0), defined in `WorldConfig.route_file`."""
    share: float = 1.0
    """Probability that an NPC is this profile; the shares of `WorldConfig.drivers` add up to 1."""
    speed_factor: tuple[float, float] | None = None
    """Range of the speedFactor (desired speed / limit); None: `WorldConfig.npc_speed_factor`."""
    tau: tuple[float, float] | None = None
    """Range of the desired time headway [s]; None: `WorldConfig.npc_tau`."""
    accel: tuple[float, float] | None = None
    """Range of the maximum acceleration [m/s^2]; None: `WorldConfig.npc_accel`."""
    speed_mode: int | None = None
    """SUMO speed mode set on each such vehicle (re-applied after every restore: SUMO's state files
    do not keep it); None leaves SUMO's default 31. `RECKLESS_SPEED_MODE` runs the stop."""
    yields_to_ego: bool = True
    """The world holds it at its stop line while the ego has the way (`right_of_way`); a reckless
    driver does not yield."""

    def __post_init__(self) -> None:
        if not self.name or not self.vtype:
            raise ConfigError(f"DriverProfile needs a name and a vtype, got {self.name!r}, {self.vtype!r}.")
        if not (self.share >= 0 and math.isfinite(self.share)):
            raise ConfigError(f"DriverProfile {self.name!r}: share must be >= 0, got {self.share}.")
        for key in ("speed_factor", "tau", "accel"):
            bounds = getattr(self, key)
            if bounds is not None and not (0 < bounds[0] <= bounds[1]):
                raise ConfigError(
                    f"DriverProfile {self.name!r}: {key} must be an increasing positive pair, got {list(bounds)}."
                )
        if self.speed_mode is not None and not (0 <= self.speed_mode < 128):
            raise ConfigError(
                f"DriverProfile {self.name!r}: speed_mode must be a SUMO speed mode in [0, 127], got {self.speed_mode}."
            )


STANDARD_PROFILES: dict[str, DriverProfile] = {
    "aggressive": DriverProfile(),
    "cautious": DriverProfile(
        name="cautious", vtype="cautious", speed_factor=(0.85, 1.0), tau=(1.4, 2.0), accel=(1.5, 2.2)
    ),
    "reckless": DriverProfile(name="reckless", vtype="reckless", speed_mode=RECKLESS_SPEED_MODE, yields_to_ego=False),
}
"""The profiles of the packaged route file's vTypes, at their default ranges. A scenario placement
may name any of them, and any profile of `WorldConfig.drivers` (which take precedence by name)."""


@dataclass(frozen=True)
class ArrivalLane:
    """Traffic that keeps coming into one lane: a Poisson stream (exponential gaps from the world's RNG)."""

    route: str
    """Route id (`h` or `v` in the packaged networks; `<incoming edge>><outgoing edge>` at other junctions)."""
    lane: int
    """Lane index (0 = right)."""
    rate: float
    """Mean arrivals per hour [veh/h]; 0 switches the lane off."""

    def __post_init__(self) -> None:
        if not (self.rate >= 0 and math.isfinite(self.rate)):
            raise ConfigError(f"ArrivalLane {self.route}/{self.lane}: rate must be >= 0 veh/h, got {self.rate}.")
        if self.lane < 0:
            raise ConfigError(f"ArrivalLane {self.route}/{self.lane}: lane must be >= 0, got {self.lane}.")


@dataclass(frozen=True)
class TurnShares:
    """How the NPCs coming from one incoming edge split among its movements: a weight per turn,
    split evenly among the edge's movements of that turn (`movements.npc_routes`)."""

    straight: float = 1.0
    """Weight of going straight on (SUMO's direction `s`)."""
    left: float = 1.0
    """Weight of turning left (`l`, and a partial left `L`)."""
    right: float = 1.0
    """Weight of turning right (`r`, and a partial right `R`)."""

    def __post_init__(self) -> None:
        for turn, weight in self.as_mapping().items():
            if not (weight >= 0 and math.isfinite(weight)):
                raise ConfigError(f"TurnShares.{turn} must be a number >= 0, got {weight}.")

    def as_mapping(self) -> dict[str, float]:
        return {"straight": self.straight, "left": self.left, "right": self.right}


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
    junction: str = ""
    """The id of the junction the ego crosses; "": the network's only junction with connections."""
    ego_route: tuple[str, ...] | str = ()
    """The ego's movement through the junction: `[incoming edge, outgoing edge]`, `[incoming edge,
    turn]` or a turn alone (`straight`, `left`, `right`; an error when several incoming edges have
    it), resolved from the junction's connections; `[]`: the route file's first route."""
    goal_distance: float = GOAL_DISTANCE
    """Where the ego succeeds: its front bumper past the line this far along its outgoing edge [m]."""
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
    """Range of the ego's initial speed [m/s], capped at the ego's speed limit (the slowest edge of
    its route) and so the ego can still stop before its line braking at 90 % of a_max (a start
    that forces a violation, or speeding, would measure nothing)."""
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
    drivers: tuple[DriverProfile, ...] = (DriverProfile(),)
    """The driver mix NPCs (placed and arriving) draw their profile from. A mix with a single
    profile of positive share draws no random number (the paper's: all `aggressive`)."""
    arrivals: tuple[ArrivalLane, ...] = ()
    """Lanes with traffic arriving during the episode (none in the paper's task)."""
    arrival_rate: float = 0.0
    """Mean arrivals per hour into every incoming lane of the junction, split among the lane's routes
    by their NPC shares, for each (route, lane) `arrivals` does not list [veh/h]; 0: none."""
    turn_shares: TurnShares | None = None
    """How an incoming edge's NPCs (placed and arriving) split among its movements; null: evenly,
    every movement of the edge the same share. Each edge with NPC routes is as likely."""
    arrival_speed: float = 8.0
    """Speed of an arriving NPC as it enters at the start of its lane [m/s]."""
    name: str = "paper"
    """The scenario's name, for recordings and evaluations (`World.scenario_name`)."""
    background_routes: tuple[Path, ...] = ()
    """The whole-network mode: SUMO route files run as they are as the background traffic of the
    whole `net_file` (no cut-out; the world's own NPCs and arrivals are off, and it reads only the
    vehicles near the ego); (): the cut-out mode."""
    warm_up_begin: float = 0.0
    """Whole-network mode: every episode starts at this simulated time of the background traffic, or later [s]."""
    warm_up_vehicles: int = 0
    """Whole-network mode: every episode starts with at least this many background vehicles running."""

    def profile(self, name: str) -> DriverProfile:
        """The profile called `name`: one of `drivers`, else one of `STANDARD_PROFILES`.

        Raises:
            ConfigError: no such profile (the message lists the known ones).
        """
        for p in self.drivers:
            if p.name == name:
                return p
        if name in STANDARD_PROFILES:
            return STANDARD_PROFILES[name]
        known = sorted({p.name for p in self.drivers} | set(STANDARD_PROFILES))
        raise ConfigError(f"Unknown driver profile {name!r}.{did_you_mean(name, known)} Known profiles: {known}.")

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
        if not self.drivers:
            raise ConfigError("WorldConfig.drivers must name at least one driver profile.")
        names = [p.name for p in self.drivers]
        if len(set(names)) != len(names):
            raise ConfigError(f"WorldConfig.drivers: each profile needs its own name, got {names}.")
        total = sum(p.share for p in self.drivers)
        if abs(total - 1.0) > SHARE_TOLERANCE:
            shares = ", ".join(f"{p.name} {p.share:g}" for p in self.drivers)
            raise ConfigError(
                f"WorldConfig.drivers: the shares must add up to 1, got {shares} (sum {total:g}); "
                "each share is the probability of that profile."
            )
        lanes = [(a.route, a.lane) for a in self.arrivals]
        if len(set(lanes)) != len(lanes):
            raise ConfigError(f"WorldConfig.arrivals: each (route, lane) at most once, got {lanes}.")
        if not (self.arrival_rate >= 0 and math.isfinite(self.arrival_rate)):
            raise ConfigError(f"WorldConfig.arrival_rate must be >= 0 veh/h, got {self.arrival_rate}.")
        if not (self.arrival_speed >= 0 and math.isfinite(self.arrival_speed)):
            raise ConfigError(f"WorldConfig.arrival_speed must be >= 0 m/s, got {self.arrival_speed}.")
        if not self.name:
            raise ConfigError("WorldConfig.name must not be empty.")
        if isinstance(self.ego_route, str):
            if self.ego_route not in TURNS:
                raise ConfigError(
                    f"WorldConfig.ego_route: unknown turn {self.ego_route!r}.{did_you_mean(self.ego_route, TURNS)} "
                    f"Name one of {list(TURNS)}, or give [incoming edge, outgoing edge]."
                )
        elif len(self.ego_route) not in (0, 2):
            raise ConfigError(
                f"WorldConfig.ego_route must be [incoming edge, outgoing edge] or [incoming edge, turn], "
                f"got {list(self.ego_route)}."
            )
        if not (self.warm_up_begin >= 0 and math.isfinite(self.warm_up_begin)) or self.warm_up_vehicles < 0:
            raise ConfigError(
                f"WorldConfig.warm_up_begin and warm_up_vehicles must be >= 0, got {self.warm_up_begin}, "
                f"{self.warm_up_vehicles}."
            )
        if not (self.goal_distance >= 0 and math.isfinite(self.goal_distance)):
            raise ConfigError(f"WorldConfig.goal_distance must be >= 0 m, got {self.goal_distance}.")


@dataclass(frozen=True)
class WorldMix:
    """Several scenarios' worlds, for training on all of them: an env given a mix draws one of its
    worlds per episode, each as likely, from the env's seeded generator (the suite's two junctions
    share the process; `world.session`)."""

    worlds: tuple[WorldConfig, ...]
    label: str = ""
    """The mix's name (`SUITE` for the whole suite); empty: the scenarios' names joined by "+"."""

    def __post_init__(self) -> None:
        names = [w.name for w in self.worlds]
        if len(names) < 2 or len(set(names)) != len(names):
            raise ConfigError(f"WorldMix: at least two worlds, each of its own scenario name; got {names}.")

    @property
    def name(self) -> str:
        """What the run folders and tables of the mix are called."""
        return self.label or "+".join(w.name for w in self.worlds)
