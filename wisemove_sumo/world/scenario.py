"""Initial placements: a user's scenario dict checked and completed by the seeded generator.

A scenario is `{"ego": {"lane", "s", "speed"}, "npcs": [{"route", "lane", "s", "speed"}, ...]}`
where `s` is the front bumper's signed distance past the stop line along the vehicle's route.
Anything left out is drawn from the world's RNG, never SUMO's: `"npcs"` absent draws their number
too; an NPC entry may also fix `profile` (a driver profile's name, see `WorldConfig.profile`),
`speed_factor`, `tau` and `accel`, its driving style. Left out, the profile is drawn from
`WorldConfig.drivers` (no draw when a single profile has a positive share) and the style from the
profile's ranges.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np

from wisemove_sumo.errors import ConfigError, ScenarioError, did_you_mean
from wisemove_sumo.world.config import DriverProfile, WorldConfig
from wisemove_sumo.world.geometry import Polygon, box_corners, polygons_overlap
from wisemove_sumo.world.intersection import Intersection, RouteFrame
from wisemove_sumo.world.traffic_bounds import check_style

NPC_STOPPING_DECEL = 4.0
"""Braking assumed for a safe start [m/s^2]: an NPC placed before its stop line can stop there,
and a follower can stop behind its leader (SUMO refuses insertions that break the latter)."""
EGO_FEASIBLE_BRAKING = 0.9
"""A drawn ego speed leaves the ego able to stop before its line braking at this share of a_max."""
NPC_STANDING_ZONE = 3.0
"""Random NPCs placed this close before their stop line start at rest [m]."""
STYLE_DECIMALS = 2
"""Decimals of an NPC's drawn speedFactor, tau and accel (what SUMO's state files keep)."""
PLACEMENT_ATTEMPTS = 200
"""Random draws tried per NPC before the generator gives up on placing it."""


@dataclass(frozen=True)
class Placement:
    """One vehicle's initial state on its route."""

    name: str
    """`ego` or `npc <i>`, for messages."""
    route: str
    lane: int
    s: float
    speed: float
    speed_factor: float = 1.0
    tau: float = 1.0
    accel: float = 2.6
    profile: str = "aggressive"
    """NPCs only: the name of its driver profile (`WorldConfig.profile`)."""
    offset: float = 0.0
    """Ego only: front bumper's lateral offset from its lane centre [m] (positive: left)."""
    heading_error: float = 0.0
    """Ego only: heading minus the route's heading [rad] (positive: turned right, clockwise)."""
    fixed: bool = False
    """The scenario wrote this position down (the ego's lane and s; an NPC's route, lane and s):
    the world sets it up without SUMO's insertion checks if SUMO would refuse it."""


_EGO_KEYS = ("lane", "s", "speed", "offset", "heading_error")
MAX_EGO_OFFSET = 1.5
"""Largest |offset| a scenario may give the ego [m]: its footprint stays on its road."""
MAX_EGO_HEADING_ERROR = 0.5
"""Largest |heading_error| a scenario may give the ego [rad]."""
_NPC_KEYS = ("route", "lane", "s", "speed", "profile", "speed_factor", "tau", "accel")
_STYLE_KEYS = ("speed_factor", "tau", "accel")


class Driver(NamedTuple):
    """An NPC's drawn driver: its profile's name and its per-vehicle style (rounded, see STYLE_DECIMALS)."""

    profile: str
    speed_factor: float
    tau: float
    accel: float


def draw_profile(config: WorldConfig, rng: np.random.Generator) -> DriverProfile:
    """A profile from the mix `config.drivers`: one uniform draw, none if one profile alone has a positive share."""
    drawable = [p for p in config.drivers if p.share > 0]
    if len(drawable) == 1:
        return drawable[0]
    u = float(rng.random()) * sum(p.share for p in drawable)
    for p in drawable:
        u -= p.share
        if u < 0:
            return p
    return drawable[-1]


def draw_driver(
    config: WorldConfig, rng: np.random.Generator, entry: Mapping[str, Any] | None = None, name: str = "npc"
) -> Driver:
    """The profile (drawn unless `entry` names it) and the style (each drawn unless `entry` fixes it).

    Raises:
        ScenarioError: an unknown profile, or a style value that is not a positive number or is
            beyond the world's `TrafficBounds`.
    """
    entry = {} if entry is None else entry
    if "profile" in entry:
        try:
            profile = config.profile(str(entry["profile"]))
        except ConfigError as err:
            raise ScenarioError(f"{name}: {err}") from None
    else:
        profile = draw_profile(config, rng)
    style: dict[str, float] = {}
    for key in _STYLE_KEYS:
        own = getattr(profile, key)
        bounds = own if own is not None else getattr(config, f"npc_{key}")
        drawn = float(rng.uniform(*bounds)) if key not in entry else _number(name, key, entry[key])
        # SUMO saves vType attributes with 2 decimals: round, so a snapshot restores them exactly.
        style[key] = round(drawn, STYLE_DECIMALS)
        if style[key] <= 0:
            raise ScenarioError(f"{name}: {key} must be positive, got {style[key]}.")
        if key in entry:
            check_style(config, name, key, style[key])
    return Driver(profile.name, style["speed_factor"], style["tau"], style["accel"])


def _check_keys(name: str, entry: Any, allowed: Sequence[str]) -> None:
    if not isinstance(entry, Mapping):
        raise ScenarioError(f"{name}: expected a mapping with keys {list(allowed)}, got {entry!r}.")
    for key in entry:
        if key not in allowed:
            hint = did_you_mean(str(key), allowed)
            raise ScenarioError(f"{name}: unknown key {key!r}.{hint} Allowed keys: {list(allowed)}.")


def _number(name: str, key: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ScenarioError(f"{name}: {key} must be a finite number, got {value!r}.")
    return float(value)


class ScenarioBuilder:
    """Turns a (partial) scenario and an RNG into checked placements, reproducibly."""

    def __init__(self, config: WorldConfig, intersection: Intersection):
        self.config = config
        self.intersection = intersection
        self.length = config.ego.length
        self.width = config.ego.width
        shares = intersection.route_shares
        edges = {intersection.routes[r].incoming.edge for r, share in shares.items() if share > 0}
        self.route_weights: tuple[tuple[str, float], ...] = tuple(
            (r, shares[r] / len(edges)) for r in sorted(shares) if shares[r] > 0
        )
        """(route, probability) of a drawn NPC's route: each incoming edge with NPC routes as likely,
        its routes by their shares of it."""

    def build(self, scenario: Mapping[str, Any] | None, rng: np.random.Generator) -> tuple[Placement, list[Placement]]:
        """The ego's and the NPCs' placements; draws what `scenario` leaves out.

        Raises:
            ScenarioError: naming the vehicle and what is wrong with it.
        """
        scenario = {} if scenario is None else scenario
        _check_keys("scenario", scenario, ("ego", "npcs"))
        ego = self._ego(scenario.get("ego", {}), rng)
        placed = [ego]
        self._check_on_road(ego)
        npc_entries = scenario.get("npcs")
        if npc_entries is None:
            low, high = self.config.npc_count
            npc_entries = [{}] * int(rng.integers(low, high + 1))
        if not isinstance(npc_entries, (list, tuple)):
            raise ScenarioError(f"scenario: npcs must be a list of mappings, got {npc_entries!r}.")
        fixed = [(i, e) for i, e in enumerate(npc_entries) if {"route", "lane", "s"} <= set(e or {})]
        npcs: dict[int, Placement] = {}
        for i, entry in fixed:  # fixed positions first, so random ones avoid them
            npc = dataclasses.replace(self._npc(f"npc {i}", entry, rng), fixed=True)
            self._check_on_road(npc)
            self._check_clear(npc, placed, strict=False)
            placed.append(npc)
            npcs[i] = npc
        for i, entry in enumerate(npc_entries):
            if i in npcs:
                continue
            drawn = self._random_npc(f"npc {i}", entry, placed, rng)
            if drawn is not None:
                placed.append(drawn)
                npcs[i] = drawn
        return ego, [npcs[i] for i in sorted(npcs)]

    # -- the ego -----------------------------------------------------------------------------
    def _ego(self, entry: Any, rng: np.random.Generator) -> Placement:
        _check_keys("ego", entry, _EGO_KEYS)
        frame = self.intersection.routes[self.intersection.ego_route]
        lane = self._lane("ego", entry["lane"], frame) if "lane" in entry else self._draw_lane(frame, rng)
        s = _number("ego", "s", entry["s"]) if "s" in entry else float(rng.uniform(*self.config.ego_start_s))
        if "speed" in entry:
            speed = self._speed("ego", entry)
        else:
            low, high = self.config.ego_start_speed
            high = min(high, self.intersection.speed_limit)  # no faster than its roads allow, as the NPCs
            if s < 0:  # no violation forced at t=0: the ego can still stop before its line
                ahead = _to_next_junction(frame, s)
                high = min(high, math.sqrt(2 * EGO_FEASIBLE_BRAKING * self.config.ego.a_max * ahead))
            speed = float(rng.uniform(min(low, high), high))
        pose = {}
        for key, bound in (("offset", MAX_EGO_OFFSET), ("heading_error", MAX_EGO_HEADING_ERROR)):
            pose[key] = _number("ego", key, entry[key]) if key in entry else 0.0
            if abs(pose[key]) > bound:
                raise ScenarioError(f"ego: |{key}| must be at most {bound}, got {pose[key]}.")
        return Placement(
            "ego",
            self.intersection.ego_route,
            lane,
            s,
            speed,
            offset=pose["offset"],
            heading_error=pose["heading_error"],
            fixed="lane" in entry and "s" in entry,
        )

    # -- NPCs --------------------------------------------------------------------------------
    def _npc(self, name: str, entry: Any, rng: np.random.Generator) -> Placement:
        _check_keys(name, entry, _NPC_KEYS)
        routes = sorted(self.intersection.routes)
        if "route" in entry:
            if entry["route"] not in self.intersection.routes:
                raise ScenarioError(f"{name}: unknown route {entry['route']!r}; choose one of {routes}.")
            route = entry["route"]
        else:
            route = self._draw_route(rng)
        frame = self.intersection.routes[route]
        lane = self._lane(name, entry["lane"], frame) if "lane" in entry else self._draw_lane(frame, rng)
        s = (
            _number(name, "s", entry["s"])
            if "s" in entry
            else start_s(frame, self._draw_free_s(frame, lane, rng), lane)
        )
        if "speed" in entry:
            speed = self._speed(name, entry)
        else:
            # no faster than its route's limits from s on: SUMO refuses a departure above its edge's
            limits = self.intersection.edge_speeds
            cap = min(self.config.npc_speed[1], *(limits[edge] for edge in frame.edges_from(s)))
            if s < 0:
                # SUMO refuses a moving insertion this close to its stop line, or to a junction upstream
                # of it ("unpriorised junction too close").
                ahead = _to_next_junction(frame, s)
                cap = 0.0 if ahead < NPC_STANDING_ZONE else min(cap, math.sqrt(2 * NPC_STOPPING_DECEL * ahead))
            speed = float(rng.uniform(self.config.npc_speed[0], max(self.config.npc_speed[0], cap)))
        driver = draw_driver(self.config, rng, entry, name)
        return Placement(
            name,
            route,
            lane,
            s,
            speed,
            speed_factor=driver.speed_factor,
            tau=driver.tau,
            accel=driver.accel,
            profile=driver.profile,
        )

    def _random_npc(self, name: str, entry: Any, placed: list[Placement], rng: np.random.Generator) -> Placement | None:
        for _ in range(PLACEMENT_ATTEMPTS):
            npc = self._npc(name, entry, rng)
            try:
                self._check_on_road(npc)
                self._check_clear(npc, placed, strict=True)
            except ScenarioError:
                if all(k in entry for k in ("route", "lane", "s")):
                    raise
                continue
            return npc
        return None

    def _draw_free_s(self, frame: RouteFrame, lane: int, rng: np.random.Generator) -> float:
        """A front-bumper s on a non-junction part of the route, the whole footprint on the road:
        before the junction on `lane` as far back as that lane goes (`lane_reach`: upstream, a lane
        may begin where another edge joins, short of the route's start)."""
        before = (max(frame.s_min, frame.lane_reach[lane]) + self.length, 0.0)
        after = (frame.junction_length + self.length, frame.s_max)
        spans = [before[1] - before[0], after[1] - after[0]]
        u = float(rng.uniform(0.0, spans[0] + spans[1]))
        return before[0] + u if u < spans[0] else after[0] + (u - spans[0])

    def _draw_route(self, rng: np.random.Generator) -> str:
        """A route by `route_weights`: one uniform integer when they are all alike (as on the
        packaged networks), else one uniform number against their running sum."""
        weights = self.route_weights
        if not weights:
            raise ScenarioError("No route through the junction has NPC traffic; give some turn a share > 0.")
        if len({w for _, w in weights}) == 1:
            return weights[int(rng.integers(len(weights)))][0]
        u = float(rng.random())
        for route, weight in weights:
            u -= weight
            if u < 0:
                return route
        return weights[-1][0]

    def _draw_lane(self, frame: RouteFrame, rng: np.random.Generator) -> int:
        """One of the incoming lanes that lead onto the route's outgoing edge, uniformly."""
        lanes = self.intersection.route_lanes[frame.route_id]
        return lanes[int(rng.integers(len(lanes)))]

    # -- checks ------------------------------------------------------------------------------
    def _lane(self, name: str, value: Any, frame: RouteFrame) -> int:
        lanes = list(self.intersection.route_lanes[frame.route_id])
        if isinstance(value, bool) or not isinstance(value, int) or value not in lanes:
            raise ScenarioError(f"{name}: bad lane {value!r} for route {frame.route_id!r}; choose one of {lanes}.")
        return value

    def _speed(self, name: str, entry: Mapping[str, Any]) -> float:
        speed = _number(name, "speed", entry["speed"])
        if speed < 0:
            raise ScenarioError(f"{name}: speed must be >= 0 m/s, got {speed}.")
        return speed

    def _check_on_road(self, p: Placement) -> None:
        frame = self.intersection.routes[p.route]
        if not (frame.s_min + self.length <= p.s <= frame.s_max):
            raise ScenarioError(
                f"{p.name}: s={p.s} is off the network; route {p.route!r} has room for a front bumper "
                f"at s in [{frame.s_min + self.length}, {frame.s_max}]."
            )

    def footprint(self, p: Placement) -> Polygon:
        """The placement's footprint rectangle."""
        frame = self.intersection.routes[p.route]
        centre = p.s - self.length / 2
        x, y = frame.point(centre, frame.lane_centre_at(p.s, p.lane))
        return box_corners(x, y, frame.heading_at(centre), self.length, self.width)

    def describe_refusals(self, refused: Sequence[Placement], placed: Sequence[Placement]) -> list[str]:
        """Each refused vehicle's start and what limits it there, which SUMO does not report: the
        vehicles just ahead of and behind it in its lane, its braking distance to its stop line, or
        a vehicle refused before it in its lane (SUMO inserts no more vehicles into a lane in a step
        that refused one there; measured on libsumo 1.28)."""
        texts = []
        for i, p in enumerate(refused):
            where = "before" if p.s < 0 else "past"
            parts = [f"route {p.route} lane {p.lane}, {abs(p.s):.1f} m {where} the stop line at {p.speed:.1f} m/s"]
            lane = [o for o in placed if o is not p and (o.route, o.lane, o.s < 0) == (p.route, p.lane, p.s < 0)]
            blocked = [o.name for o in refused[:i] if o in lane]
            if blocked:
                parts.append(f"after {blocked[0]} was refused in its lane")
            ahead = [o for o in lane if o.s > p.s and o not in refused]
            if ahead:
                leader = min(ahead, key=lambda o: o.s)
                parts.append(f"{leader.s - self.length - p.s:.1f} m behind {leader.name} at {leader.speed:.1f} m/s")
            behind = [o for o in lane if o.s < p.s and o not in refused]
            if behind:
                follower = max(behind, key=lambda o: o.s)
                parts.append(
                    f"{p.s - self.length - follower.s:.1f} m ahead of {follower.name} at {follower.speed:.1f} m/s "
                    f"with a {follower.tau:.1f} s headway"
                )
            if p.s < 0:
                parts.append(f"{p.speed**2 / (2 * NPC_STOPPING_DECEL):.1f} m to stop at {NPC_STOPPING_DECEL:g} m/s^2")
            texts.append(f"{p.name} ({'; '.join(parts)})")
        return texts

    def _check_clear(self, p: Placement, placed: Sequence[Placement], strict: bool) -> None:
        """No overlap with anything placed; with `strict` (drawn placements), also a safe start: in one
        lane, a bumper-to-bumper gap of at least `npc_gap + npc_headway * follower speed` plus the
        follower's extra braking distance at NPC_STOPPING_DECEL."""
        mine = self.footprint(p)
        for other in placed:
            if polygons_overlap(mine, self.footprint(other)):
                raise ScenarioError(f"{p.name} overlaps {other.name} (s={p.s} vs s={other.s} on route {p.route!r}).")
            if strict and other.route == p.route and other.lane == p.lane:
                follower, leader = (p, other) if p.s < other.s else (other, p)
                gap = leader.s - self.length - follower.s
                braking = max(0.0, follower.speed**2 - leader.speed**2) / (2 * NPC_STOPPING_DECEL)
                if gap < self.config.npc_gap + self.config.npc_headway * follower.speed + braking:
                    raise ScenarioError(f"{p.name} is too close to {other.name} for a safe start (gap {gap:.1f} m).")


def _to_next_junction(frame: RouteFrame, s: float) -> float:
    """Distance from s (before the stop line) to the end of the edge it lies on [m]: the stop line
    on the incoming edge; on an edge upstream, the junction between it and the next one, before
    which SUMO inserts a vehicle only if it can stop ("unpriorised junction too close": a city
    approach joins two streets at a right-before-left node 35 m before the ego's line); 0 inside
    such a junction (the vehicle starts at the end of the edge before it: `start_s`)."""
    piece = frame.piece_at(s)
    return piece.end - s if piece.edge else 0.0


def start_s(frame: RouteFrame, s: float, lane: int) -> float:
    """Where a vehicle placed at front-bumper `s` on `lane` starts: `s`, or where `s` lies inside a
    junction upstream of the stop line (a city approach runs through several), the end of the edge
    before it (the start of the one after it if `lane` begins there). SUMO inserts on edges, and
    the junction's own internal lane is the one way in that `insertion.insert` knows: put onto it
    at a negative position, an NPC drove on unseen by SUMO's vehicles and blind to them, into the
    ego's back. A drawn NPC is moved so before its clearance is checked (moved after, one stood
    in the ego at t = 0)."""
    piece = frame.piece_at(s)
    if s >= 0.0 or not piece.node:
        return s
    return piece.start if piece.start >= frame.lane_reach[lane] else piece.end
