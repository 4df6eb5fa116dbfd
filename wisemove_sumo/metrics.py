"""Episode metrics beyond the outcome, read from the world once per world step, and their summaries.

`EpisodeMetrics` is fed once after `World.reset` (`start`) and once after every world step (`step`);
`result()` is then one episode's metrics (all SI units):

- `time_to_goal` [s]: the world's time when the episode ended in success; None otherwise.
- `min_ttc` [s]: the smallest time to collision against any NPC over the episode (see
  `time_to_collision`: constant velocities, the two oriented boxes swept exactly); 0 once the boxes
  overlap; None if no NPC was ever on a collision course within TTC_HORIZON.
- `max_decel` [m/s^2]: the largest deceleration of the ego (-a of a step, 0 if it never braked).
- `max_abs_jerk` [m/s^3]: the largest |jerk|, `World.jerk` = (a - a_prev) / dt.
- `option_switches`: how often the running option changed from one world step to the next.
- `collision`: None, or who the ego hit and who was at fault (see `attribute_fault`).
- `violation`: None, or the traffic rule the episode broke and who broke it: the verifier
  decides, by which monitored property's verdict went false (`World.violated_property`: the rule,
  or its ego's or others' part; `world.traffic_rules.attribute_violation`). phi2
  breaks whenever the junction is shared while the ego is in it; its others' part (another vehicle
  came in while the ego crossed) is no controller's of the ego to prevent, and the tables report it
  beside the other-at-fault collisions, not as the ego's violation.

`summarize` aggregates episodes' metrics (means and percentiles, collisions by fault);
`wilson_interval` is the 95 % confidence interval every table gives its rates.

Only `world` and the base are imported: the accumulator reads the world's public state and
never changes it, so an evaluation with metrics runs the same episodes as one without.
"""

from __future__ import annotations

import math
from collections import Counter, deque
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

from wisemove_sumo.world import Outcome, World
from wisemove_sumo.world.geometry import overlap_depth
from wisemove_sumo.world.traffic_rules import attribute_violation
from wisemove_sumo.world.vehicles import VehicleView

Z95 = 1.959963984540054
"""The standard normal quantile of 0.975 (two-sided 95 %)."""
TTC_HORIZON = 10.0
"""Predictions beyond this many seconds are not collision courses [s]."""
FAULT_WINDOW = 2.0
"""A traffic rule the ego broke this long before a collision (or at it) puts the fault on the ego [s]."""
AHEAD_CONE = math.pi / 4
"""A vehicle whose centre lies within this angle of the ego's heading is ahead of the ego [rad]."""


def wilson_interval(successes: int, trials: int, z: float = Z95) -> tuple[float, float]:
    """The Wilson score interval of a binomial proportion (a fraction in [0, 1]):

        centre = (p + z^2 / 2n) / (1 + z^2 / n),
        half   = z sqrt(p (1 - p) / n + z^2 / 4n^2) / (1 + z^2 / n),   p = successes / n.

    Unlike p +- z sqrt(p (1 - p) / n), it is never empty at 0 or n successes and stays inside [0, 1].
    With no trials it is (0, 1): nothing is known.

    Raises:
        ValueError: successes outside 0..trials.
    """
    if not 0 <= successes <= trials:
        raise ValueError(f"wilson_interval: successes must be in 0..{trials}, got {successes}")
    if trials == 0:
        return 0.0, 1.0
    n, p, z2 = trials, successes / trials, z * z
    denominator = 1 + z2 / n
    centre = (p + z2 / (2 * n)) / denominator
    half = z * math.sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / denominator
    low = 0.0 if successes == 0 else max(0.0, centre - half)  # exact ends, not a rounding error away
    high = 1.0 if successes == trials else min(1.0, centre + half)
    return low, high


def rate(count: int, total: int) -> dict[str, float | int]:
    """A count of `total` as a percentage with its Wilson 95 % interval, all in %:
    `{"count", "episodes", "rate", "low", "high"}`."""
    low, high = wilson_interval(count, total)
    return {
        "count": count,
        "episodes": total,
        "rate": 100.0 * count / total if total else 0.0,
        "low": 100.0 * low,
        "high": 100.0 * high,
    }


def _velocity(view: VehicleView) -> tuple[float, float]:
    return view.speed * math.sin(view.heading), view.speed * math.cos(view.heading)


def time_to_collision(a: VehicleView, b: VehicleView, horizon: float = TTC_HORIZON) -> float | None:
    """When the footprints of `a` and `b` first touch if both keep their velocity; None if not within `horizon`.

    Each vehicle moves at its speed along its heading, its heading held (no turning): the boxes
    translate, so the separating-axis test over their four edge normals (fixed under translation)
    is exact at every instant. Along each axis the projections overlap during one time interval
    (|d + v t| < r_a + r_b, the centre distance d changing at the relative speed v); the boxes
    overlap when every axis does, so contact begins at the latest entry of the four intervals if it
    comes before the earliest exit. Overlapping boxes give 0.

    Cheap enough for every NPC at every step: a bounding-circle reject (centres farther apart than
    both circumradii plus the closing distance possible in `horizon`) skips most pairs, and the
    rest costs four projections of two centres and half-extents (no corners), a few microseconds.
    """
    avx, avy = _velocity(a)
    bvx, bvy = _velocity(b)
    rvx, rvy = bvx - avx, bvy - avy
    dx, dy = b.cx - a.cx, b.cy - a.cy
    reach = 0.5 * (math.hypot(a.length, a.width) + math.hypot(b.length, b.width))
    if math.hypot(dx, dy) - reach > math.hypot(rvx, rvy) * horizon:
        return None
    sa, ca, sb, cb = math.sin(a.heading), math.cos(a.heading), math.sin(b.heading), math.cos(b.heading)
    axes = ((sa, ca), (-ca, sa), (sb, cb), (-cb, sb))  # forward and left of each box
    hla, hwa, hlb, hwb = a.length / 2, a.width / 2, b.length / 2, b.width / 2
    enter, leave = 0.0, horizon
    for wx, wy in axes:
        extent = (
            hla * abs(sa * wx + ca * wy)
            + hwa * abs(-ca * wx + sa * wy)
            + hlb * abs(sb * wx + cb * wy)
            + hwb * abs(-cb * wx + sb * wy)
        )
        d = dx * wx + dy * wy
        v = rvx * wx + rvy * wy
        if abs(v) < 1e-12:
            if abs(d) >= extent:
                return None  # separated along this axis for good
            continue
        t0, t1 = (-extent - d) / v, (extent - d) / v
        if t0 > t1:
            t0, t1 = t1, t0
        enter, leave = max(enter, t0), min(leave, t1)
        if enter >= leave:
            return None
    return enter


def _ahead(ego: VehicleView, other: VehicleView) -> tuple[float, float]:
    """The other's centre in the ego's frame: (along the ego's heading, to its left) [m]."""
    dx, dy = other.cx - ego.cx, other.cy - ego.cy
    s, c = math.sin(ego.heading), math.cos(ego.heading)
    return dx * s + dy * c, -dx * c + dy * s


def attribute_fault(
    ego: VehicleView,
    other: VehicleView,
    ego_breaches: Iterable[str],
    other_ran_stop: bool,
    ego_has_right_of_way: bool,
) -> tuple[str, str]:
    """Who was at fault for the ego's collision with `other`: ("ego" | "other", reason).

    The first rule that applies decides:

    1. `ego_broke_<rule>`: the ego broke a traffic rule in the FAULT_WINDOW before the collision or
       at it (`ego_breaches`, the earliest first): `ran_stop` (left its stop region without
       having stopped, phi1), `no_right_of_way` (in the junction without the right of way, phi3),
       `entered_occupied_junction` (entered the junction with a vehicle in it, phi2), `speeding`.
    2. `ego_hit_vehicle_ahead`: the other drives the ego's route and its centre is ahead of the
       ego's along the ego's heading (the ego ran into it, also while changing lanes).
    3. `other_ran_stop`: the other left its stop region without having stopped in it.
    4. `other_hit_ego_from_behind`: the other drives the ego's route, its centre behind the ego's.
    5. `other_without_right_of_way`: the other crosses the ego's route while the ego has the right
       of way (it cut across or hit the ego's side).
    6. `ego_hit_vehicle_ahead` if the other's centre is within AHEAD_CONE of the ego's heading,
       else `other_hit_ego_from_side`.
    """
    breaches = list(ego_breaches)
    if breaches:
        return "ego", f"ego_broke_{breaches[0]}"
    along, left = _ahead(ego, other)
    same_route = other.route is ego.route
    if same_route and along > 0:
        return "ego", "ego_hit_vehicle_ahead"
    if other_ran_stop:
        return "other", "other_ran_stop"
    if same_route:
        return "other", "other_hit_ego_from_behind"
    if ego_has_right_of_way:
        return "other", "other_without_right_of_way"
    if along > 0 and abs(left) <= along * math.tan(AHEAD_CONE):
        return "ego", "ego_hit_vehicle_ahead"
    return "other", "other_hit_ego_from_side"


class EpisodeMetrics:
    """Accumulates one episode's metrics from the world: `start()` after `World.reset`, `step(option)`
    after every world step, `result()` at the end (see the module docstring for the metrics)."""

    def __init__(self, world: World):
        self.world = world
        self.window = max(1, round(FAULT_WINDOW / world.config.dt) + 1)
        """World steps in the fault window, the collision's own included."""
        self._clear()

    def start(self) -> None:
        """Begins an episode at the world's current (just reset) state."""
        self._clear()
        self._observe()

    def _clear(self) -> None:
        self.min_ttc: float | None = None
        self.max_decel = 0.0
        self.max_abs_jerk = 0.0
        self.switches = 0
        self.option: str | None = None
        self.collision: dict[str, Any] | None = None
        self.violation: dict[str, Any] | None = None
        self._breaches: deque[tuple[str, ...]] = deque(maxlen=self.window)
        self._atoms: Mapping[str, bool] | None = None

    def step(self, option: str | None = None) -> None:
        """Reads the world after one step; `option` names what ran it (for the switch count)."""
        if option is not None:
            if self.option is not None and option != self.option:
                self.switches += 1
            self.option = option
        world = self.world
        if world.outcome is Outcome.SUMO_ERROR:
            return  # the world did not advance
        self.max_abs_jerk = max(self.max_abs_jerk, abs(world.jerk))
        self._observe()

    def _observe(self) -> None:
        world = self.world
        ego = world.ego_view
        self.max_decel = max(self.max_decel, -ego.accel)
        others = world.npc_views
        for other in others:
            ttc = time_to_collision(ego, other)
            if ttc is not None and (self.min_ttc is None or ttc < self.min_ttc):
                self.min_ttc = ttc
        atoms = world.atoms
        previous = self._atoms
        breaches = []
        if previous is not None:
            if previous["in_stop_region"] and not atoms["in_stop_region"] and not atoms["has_stopped_in_stop_region"]:
                breaches.append("ran_stop")
            if atoms["in_intersection"] and not previous["in_intersection"] and not atoms["intersection_is_clear"]:
                breaches.append("entered_occupied_junction")
        if atoms["in_intersection"] and not atoms["highest_priority"]:
            breaches.append("no_right_of_way")
        if atoms["over_speed_limit"]:
            breaches.append("speeding")
        self._breaches.append(tuple(breaches))
        self._atoms = atoms
        if world.outcome is Outcome.COLLISION and self.collision is None:
            self.collision = self._collision(ego, others)
        part = world.violated_property
        if world.outcome is Outcome.VIOLATION and part is not None and self.violation is None:
            by, reason = attribute_violation(part)
            self.violation = {"rule": world.violated_rule, "at_fault": by, "reason": reason, "time": world.time}

    def _collision(self, ego: VehicleView, others: Sequence[VehicleView]) -> dict[str, Any]:
        world = self.world
        corners = ego.corners()
        index = max(range(len(others)), key=lambda i: overlap_depth(corners, others[i].corners()))  # the deepest
        other = others[index]
        state, flags = world.npc_states[other.vid], world.npc_flags[index]
        ran_stop = state.has_entered_stop_region and not state.has_stopped_in_stop_region and not flags.in_stop_region
        breaches = list(dict.fromkeys(b for step in self._breaches for b in step))
        at_fault, reason = attribute_fault(ego, other, breaches, ran_stop, world.highest_priority)
        return {
            "with": other.vid,
            "profile": world.npc_profiles.get(other.vid),
            "same_route": other.route is ego.route,
            "at_fault": at_fault,
            "reason": reason,
            "time": world.time,
        }

    def result(self) -> dict[str, Any]:
        """The episode's metrics (see the module docstring)."""
        world = self.world
        return {
            "time_to_goal": world.time if world.outcome is Outcome.SUCCESS else None,
            "min_ttc": self.min_ttc,
            "max_decel": self.max_decel,
            "max_abs_jerk": self.max_abs_jerk,
            "option_switches": self.switches,
            "collision": self.collision,
            "violation": self.violation,
        }


def _stats(values: Sequence[float], percentiles: Sequence[int]) -> dict[str, Any]:
    """n, mean, the percentiles (linear interpolation) and the extremes of `values`; None fields if empty."""
    ordered = sorted(values)
    n = len(ordered)
    out: dict[str, Any] = {"n": n, "mean": sum(ordered) / n if n else None}

    def percentile(q: int) -> float | None:
        if not n:
            return None
        position = (n - 1) * q / 100
        low = math.floor(position)
        high = min(low + 1, n - 1)
        return ordered[low] + (ordered[high] - ordered[low]) * (position - low)

    out.update({f"p{q}": percentile(q) for q in percentiles})
    out["min"], out["max"] = (ordered[0], ordered[-1]) if n else (None, None)
    return out


def summarize(metrics: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """Aggregates episodes' `EpisodeMetrics.result()`s: statistics of each metric over the episodes
    that have it, and the collisions by fault (counts, % of all episodes with Wilson 95 % intervals,
    and by reason; the violations likewise, by who caused them)."""
    n = len(metrics)
    collisions = [m["collision"] for m in metrics if m.get("collision")]
    faults = Counter(c["at_fault"] for c in collisions)
    violations = [m["violation"] for m in metrics if m.get("violation")]
    causes = Counter(v["at_fault"] for v in violations)
    ttcs = [m["min_ttc"] for m in metrics if m["min_ttc"] is not None]
    return {
        "episodes": n,
        "time_to_goal": _stats([m["time_to_goal"] for m in metrics if m["time_to_goal"] is not None], (50, 90)),
        "min_ttc": {
            **_stats(ttcs, (5, 50)),
            "none": n - len(ttcs),
            "below_1s": sum(t < 1.0 for t in ttcs),
            "below_2s": sum(t < 2.0 for t in ttcs),
        },
        "max_decel": _stats([m["max_decel"] for m in metrics], (50, 95)),
        "max_abs_jerk": _stats([m["max_abs_jerk"] for m in metrics], (50, 95)),
        "option_switches": _stats([m["option_switches"] for m in metrics], (50, 95)),
        "collisions": {
            "total": len(collisions),
            "ego_at_fault": rate(faults["ego"], n),
            "other_at_fault": rate(faults["other"], n),
            "by_reason": dict(sorted(Counter(c["reason"] for c in collisions).items())),
        },
        "violations": {
            "total": len(violations),
            "ego_at_fault": rate(causes["ego"], n),
            "other_at_fault": rate(causes["other"], n),
            "by_reason": dict(sorted(Counter(v["reason"] for v in violations).items())),
        },
    }
