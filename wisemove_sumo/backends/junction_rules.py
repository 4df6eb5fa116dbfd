"""Programmed rules for any junction (policy `"programmed-general"`): the options' hand-written
rules for turns, signals and yielding, where `programmed` knows the one straight crossing.

What they add to `programmed`'s rules:

* **The lane's curve.** The target is the centre of the ego's lane along its path
  (`GeneralObserver.lane_centre`: the edge's own lanes before the line, from the incoming lane to
  the outgoing one across the junction, the outgoing lane after it), and the steering law turns at
  the path's curvature as a feed-forward (`lane_keeping.steering_rate`).
* **A speed that suits the road** (`cruise_speed`): REFERENCE_SPEED where the ego's speed limit is
  the paper's (or higher), the same share of the limit on slower roads (a city's 30 km/h street
  would otherwise be driven too fast to ever succeed: the goal counts only at or below the limit).
* **A speed that suits the curve** (`curve_speed`): no faster anywhere on the path ahead than
  LATERAL_ACCEL allows at its curvature there, braking toward it at COMFORT_DECEL.
* **The junction's rule** (`junctions.registry.rule_for`, through the observer's arbiter): Stop
  brakes to its line only where the rule says the ego may not go (a sign, an all-way stop, a red or a
  yellow it can stop for, a foe with priority inside the critical gap) and else rolls on to the
  line, where the world grants the way; Wait goes when the world's `highest_priority` and
  `intersection_is_clear` hold, and stops at the line if a stop falls due there before it has the
  way (a light turning yellow).
* **A leader**: every rule keeps the Intelligent Driver Model's gap to a vehicle ahead (a queue).

On the packaged straight crossing they are not what the paper's figures were made with
(`programmed` is): they read the rule module, which the world there does not use.
"""

from __future__ import annotations

import bisect
import itertools
import math
from dataclasses import dataclass

import numpy as np

from wisemove_sumo.backends.programmed import (
    COMFORT_DECEL,
    IDM_DECEL,
    IDM_GAP,
    IDM_HEADWAY,
    speed_action,
)
from wisemove_sumo.options.keep_lane import REFERENCE_SPEED
from wisemove_sumo.options.stop import TARGET
from wisemove_sumo.options.wait import may_go
from wisemove_sumo.world import World
from wisemove_sumo.world.general_observer import SAME_LANE_HEADING, GeneralObserver
from wisemove_sumo.world.junctions.logic import Link
from wisemove_sumo.world.predicates import beside_or_behind, travel_time
from wisemove_sumo.world.route_path import RoutePath

REFERENCE_LIMIT = 11.11
"""The speed limit REFERENCE_SPEED is 90 % of (the paper's 40 km/h) [m/s]: `cruise_speed` keeps that
share on a slower road."""
LATERAL_ACCEL = 2.0
"""Largest lateral acceleration v^2 * curvature the rules drive a turn at [m/s^2]. Comfortable
urban turning is 1.5-3 m/s^2 for passenger cars; 2.0, half of SUMO's default car deceleration,
is the ego's a_max turned sideways, and it keeps the steering within what the bicycle can follow:
a 9 m right-turn radius is driven at 4.2 m/s, where the steering (0.19 rad for that radius, at
rho_max = 1 rad/s) reaches the curve's angle within 0.8 m."""
MIN_CURVE_SPEED = 2.0
"""The curve speed never asks for less than this [m/s]: the tightest turns (a radius of about
5 m) are driven at walking pace, not at a stand."""
LOOK_AHEAD_MIN = 4.0
"""Pure pursuit's shortest look-ahead from the rear axle [m]: shorter than the car oscillates."""
LOOK_AHEAD_TIME = 0.6
"""Pure pursuit's look-ahead grows with the speed by this much [s] (6 m at 10 m/s)."""
LEADER_RANGE = 50.0
"""Vehicles farther ahead than this do not bound the rules' speed [m] (IDM's term is below 0.05 a_max there)."""
LEADER_LATERAL = 0.6
"""A vehicle is in the ego's lane when its front bumper is within this many lane widths of the lane's centre."""
BEND_PREVIEW = 1.0
"""Inside the junction the braking toward a bend starts as if the ego were this much further on [s]:
the Intelligent Driver Model lags a falling desired speed, and without it the ego came into the
tightest bend of a joined junction's left turn 0.5 m/s faster than the bend's speed."""
CURVE_BASE = 2.0
"""Spacing of the three points each curvature of a link's lane is measured over [m]."""


def cruise_speed(speed_limit: float) -> float:
    """The rules' cruising speed on a road whose limit is `speed_limit` [m/s]: REFERENCE_SPEED, or
    on a road slower than REFERENCE_LIMIT the same share of its limit."""
    return REFERENCE_SPEED if speed_limit >= REFERENCE_LIMIT else REFERENCE_SPEED * speed_limit / REFERENCE_LIMIT


def lane_curvatures(points: list[tuple[float, float]]) -> list[tuple[tuple[float, float], float]]:
    """(point, curvature) along a polyline resampled every CURVE_BASE: the curvature of each three
    consecutive points (Menger curvature: 4 * triangle area / product of its sides) at the middle
    one [1/m]."""
    resampled = [points[0]]
    for (ax, ay), (bx, by) in itertools.pairwise(points):
        length = math.hypot(bx - ax, by - ay)
        n = max(1, int(length / CURVE_BASE))
        resampled += [(ax + (bx - ax) * k / n, ay + (by - ay) * k / n) for k in range(1, n + 1)]
    found = []
    for (ax, ay), (bx, by), (cx, cy) in zip(resampled, resampled[1:], resampled[2:], strict=False):
        area2 = abs((bx - ax) * (cy - ay) - (by - ay) * (cx - ax))
        sides = math.hypot(bx - ax, by - ay) * math.hypot(cx - bx, cy - by) * math.hypot(cx - ax, cy - ay)
        if sides > 1e-9:
            found.append(((bx, by), 2.0 * area2 / sides))
    return found


def turn_speed(kappa: float) -> float:
    """The speed LATERAL_ACCEL allows at curvature `kappa` (at least MIN_CURVE_SPEED) [m/s]."""
    return math.inf if kappa <= 0.0 else max(MIN_CURVE_SPEED, math.sqrt(LATERAL_ACCEL / kappa))


@dataclass(frozen=True)
class LinkLane:
    """The ego's lane across the junction on one link, in its route path's frame."""

    s: tuple[float, ...]
    """Path s of the link's shape points, increasing."""
    lateral: tuple[float, ...]
    """Their lateral offsets from the path's centre line [m]."""
    curve_speed: float
    """The speed LATERAL_ACCEL allows on the link's tightest curve [m/s]."""
    bends: tuple[tuple[float, float], ...]
    """(path s, `turn_speed`) of each point of the link's lane where that is below REFERENCE_SPEED:
    inside the junction the ego slows for the bends still ahead, not for one it has passed (a left
    turn across a joined cluster of junctions has long straight parts, and one tight point held
    it at walking pace all the way across)."""

    def lateral_at(self, s: float) -> float:
        """The lane's lateral at path s, linear between the shape's points."""
        i = bisect.bisect_right(self.s, s)
        if i == 0:
            return self.lateral[0]
        if i == len(self.s):
            return self.lateral[-1]
        s0, s1 = self.s[i - 1], self.s[i]
        t = (s - s0) / (s1 - s0) if s1 > s0 else 0.0
        return self.lateral[i - 1] + t * (self.lateral[i] - self.lateral[i - 1])


def link_lane(route: RoutePath, link: Link) -> LinkLane:
    """`LinkLane` of `link` along `route` (its shape projected, points that step back dropped)."""
    s_values: list[float] = []
    laterals: list[float] = []
    for x, y in link.shape:
        s, lateral = route.project(x, y)
        if not s_values or s > s_values[-1]:
            s_values.append(s)
            laterals.append(lateral)
    curvatures = lane_curvatures(list(link.shape)) if len(link.shape) > 2 else []
    bends = tuple(
        (route.project(x, y)[0], speed)
        for (x, y), kappa in curvatures
        if (speed := turn_speed(kappa)) < REFERENCE_SPEED
    )
    tightest = min((speed for _, speed in bends), default=REFERENCE_SPEED)
    return LinkLane(tuple(s_values), tuple(laterals), tightest, bends)


def idm_accel(world: World, desired: float, leader: tuple[float, float] | None) -> float:
    """The Intelligent Driver Model's acceleration toward `desired` behind `leader` ((gap [m],
    speed [m/s]) or None) [m/s^2]."""
    a_max, v = world.config.ego.a_max, world.ego.v
    accel = a_max * (1 - (v / max(desired, 0.1)) ** 4)
    if leader is not None:
        gap, speed = leader
        wanted = IDM_GAP + v * IDM_HEADWAY + v * (v - speed) / (2 * math.sqrt(a_max * IDM_DECEL))
        accel -= a_max * (max(wanted, 0.0) / max(gap, 0.1)) ** 2
    return accel


def stoppable(world: World) -> bool:
    """The ego can still stop before its line, braking at a_max."""
    v = world.ego.v
    return world.atoms["before_intersection"] and v * v <= 2.0 * world.config.ego.a_max * -world.ego_view.s


def entering_soon(world: World, top: float) -> bool:
    """Another vehicle will be in the junction before the ego, accelerating at a_max up to `top`,
    has left it: one that is before its own line, not beside or behind the ego on its road
    (`predicates.beside_or_behind`), and does not brake to a stop before its line at its present
    deceleration. The junction is clear now, but it would not be while the ego is in it (main's
    `intersection_is_clear` counts every vehicle in the junction)."""
    ego, v = world.ego_view, world.ego.v
    route = ego.route
    horizon = travel_time(route.junction_length + ego.length - ego.s, v, world.config.ego.a_max, top)
    for other in world.npc_views:
        if other.s >= 0.0 or beside_or_behind(other, ego):
            continue
        distance, speed = -other.s, other.speed
        if speed < 0.1 or (other.accel < 0.0 and speed * speed < 2.0 * -other.accel * distance):
            continue
        if distance / speed <= horizon:
            return True
    return False


def _wrap(angle: float) -> float:
    """`angle` in [-pi, pi)."""
    return (angle + math.pi) % (2 * math.pi) - math.pi


def stopping_accel(world: World) -> float:
    """Braking that stops the front bumper TARGET before the line, along a COMFORT_DECEL profile
    (as `programmed.StopRule`) [m/s^2]."""
    a_max, v = world.config.ego.a_max, world.ego.v
    distance = -world.ego_view.s - TARGET
    if distance <= 0.05:
        return -a_max
    required = v * v / (2 * distance)
    if required >= COMFORT_DECEL:
        return -min(required, a_max)
    top = cruise_speed(world.intersection.speed_limit)
    return speed_action(world, min(top, math.sqrt(2 * COMFORT_DECEL * distance))) * a_max


class JunctionRule:
    """The shared part of the general rules: the ego's lane along its path, the curve speed, the
    leader, and the junction's rule read through a `GeneralObserver` of the world (built once per world)."""

    def __init__(self) -> None:
        self._observer: GeneralObserver | None = None
        self._lanes: dict[int, LinkLane] = {}

    def act(self, features: np.ndarray, world: World) -> np.ndarray:
        """The action for this step (each option's rule below)."""
        raise NotImplementedError

    def observer(self, world: World) -> GeneralObserver:
        """The observer of `world`'s junction, rebuilt when the controller meets another world."""
        if self._observer is None or self._observer.world is not world:
            self._observer = GeneralObserver(world)
            self._lanes = {}
        return self._observer

    def link_lane(self, world: World) -> tuple[Link, LinkLane]:
        """The ego's link and its lane across the junction."""
        observer = self.observer(world)
        link = observer.ego_link(world.ego_view)
        lane = self._lanes.get(link.index)
        if lane is None:
            lane = self._lanes[link.index] = link_lane(observer.route, link)
        return link, lane

    def lane_lateral(self, world: World, s: float) -> float:
        """Lateral of the centre of the ego's lane at path s [m]: before the line the edge's lane
        nearest the ego's, across the junction its link's lane, after it the link's outgoing lane."""
        observer, view = self.observer(world), world.ego_view
        link, lane = self.link_lane(world)
        route = observer.route
        if s < 0.0:
            return observer.lane_centre(s, observer.reference(view, link), link)
        if s <= route.junction_length:
            return lane.lateral_at(s)
        return route.outgoing.lane_offsets[link.to_index]

    def steer(self, world: World, target_lateral: float | None) -> float:
        """Normalised steering rate by pure pursuit of the point LOOK_AHEAD ahead of the rear axle on
        the ego's lane (or at `target_lateral`, a lane change's target): the path's curve is in the
        point, so the steering turns with it."""
        cfg, ego, view = world.config, world.ego, world.ego_view
        params = cfg.ego
        look = max(LOOK_AHEAD_MIN, LOOK_AHEAD_TIME * ego.v)
        s_ahead = view.s + look - params.axle_to_front
        lateral = self.lane_lateral(world, s_ahead) if target_lateral is None else target_lateral
        px, py = view.route.point(s_ahead, lateral)
        dx, dy = px - ego.x, py - ego.y
        alpha = _wrap(math.atan2(dx, dy) - ego.theta)  # clockwise from the heading, as the headings turn
        distance = max(math.hypot(dx, dy), 1e-3)
        psi_wanted = math.atan(params.wheelbase * 2.0 * math.sin(alpha) / distance)
        psi_wanted = max(-params.psi_max, min(params.psi_max, psi_wanted))
        rho = (psi_wanted - ego.psi) / (2 * cfg.dt)
        return max(-1.0, min(1.0, rho / params.rho_max))

    def curve_speed(self, world: World) -> float:
        """The highest speed from which braking at COMFORT_DECEL reaches the curve speeds ahead, within
        `cruise_speed`: before the line, the link's tightest curve's at the stop line (the ego
        arrives slow enough for all of it); inside the junction, each bend still under the car or
        ahead of it at its own place [m/s]."""
        view = world.ego_view
        _, lane = self.link_lane(world)
        top = cruise_speed(world.intersection.speed_limit)
        if view.s - view.length > view.route.junction_length:
            return top
        if view.s < 0.0:
            return min(top, math.sqrt(lane.curve_speed**2 + 2.0 * COMFORT_DECEL * -view.s))
        rear, front = view.s - view.length, view.s + BEND_PREVIEW * world.ego.v
        return min(
            [top] + [math.sqrt(v * v + 2.0 * COMFORT_DECEL * max(0.0, s - front)) for s, v in lane.bends if s > rear]
        )

    def leader(self, world: World) -> tuple[float, float] | None:
        """(bumper gap [m], speed [m/s]) of the nearest vehicle ahead in the ego's lane on its path,
        on any route: the world's `veh_ahead` counts only the ego's own route, and at a junction of
        many arms a vehicle that turns elsewhere shares the ego's lane up to the line (a reckless
        one was hit so, behind a red light)."""
        view = world.ego_view
        route, half = view.route, LEADER_LATERAL * view.route.lane_width
        best: tuple[float, float] | None = None
        for other in world.npc_views:
            if other.route is route:
                s, lateral = other.s, other.lateral
            else:
                if abs(_wrap(other.heading - route.heading_at(view.s))) > SAME_LANE_HEADING:
                    continue
                s, lateral = route.project(other.x, other.y)
            gap = s - other.length - view.s
            if s <= view.s or gap > LEADER_RANGE or abs(lateral - self.lane_lateral(world, s)) > half:
                continue
            if best is None or gap < best[0]:
                best = (max(gap, 0.0), other.speed)
        return best

    def cruise(self, world: World) -> float:
        """Acceleration toward the cruising speed, within the curve speed and behind the leader [m/s^2]."""
        return idm_accel(world, self.curve_speed(world), self.leader(world))

    def action(self, world: World, accel: float, target_lateral: float | None = None) -> np.ndarray:
        """The normalised action: `accel` [m/s^2] and steering onto the lane (or `target_lateral`)."""
        a = max(-1.0, min(1.0, accel / world.config.ego.a_max))
        return np.array([a, self.steer(world, target_lateral)], np.float32)


class GeneralKeepLane(JunctionRule):
    """Cruise on the lane's centre along its curve, at the cruising speed or the curve's."""

    def act(self, features: np.ndarray, world: World) -> np.ndarray:
        return self.action(world, self.cruise(world))


class GeneralStop(JunctionRule):
    """Approach the line along the stopping profile and stop there, unless the world grants the
    way at the line first (which ends Stop and hands over to Wait). The profile is kept wherever the
    rule would let the ego go: a vehicle entering the junction makes it unclear at once, and from
    the profile the ego can still stop at its line then (coming at the reference speed it could
    not: 7 m/s 7 m before the line needs 3.5 m/s^2 against a_max = 2)."""

    def act(self, features: np.ndarray, world: World) -> np.ndarray:
        return self.action(world, min(self.cruise(world), stopping_accel(world)))


class GeneralWait(JunctionRule):
    """Hold at the line until the ego has the way and the junction is clear, then cross along the
    turn at its curve speed; a stop that falls due at the line before the way is the ego's is kept."""

    def act(self, features: np.ndarray, world: World) -> np.ndarray:
        atoms = world.atoms
        if atoms["in_stop_region"] and not atoms["has_stopped_in_stop_region"]:
            accel = stopping_accel(world)
        elif atoms["in_intersection"] or (may_go(world) and not self.holds_back(world)):
            accel = self.cruise(world)
        elif atoms["before_intersection"]:
            accel = stopping_accel(world)
        else:
            accel = -world.config.ego.a_max
        return self.action(world, accel)

    def holds_back(self, world: World) -> bool:
        """Moving, still able to stop before its line, the ego holds back while another vehicle
        will enter the junction before it has crossed (`entering_soon`). A standing ego that may go
        goes: Wait's `go_when_free` asks it (held there, it broke that property four times in a
        row at suite seed 24)."""
        if world.atoms["stopped_now"] or not stoppable(world):
            return False
        return entering_soon(world, self.link_lane(world)[1].curve_speed)


class GeneralFollow(JunctionRule):
    """The Intelligent Driver Model behind the leader, within the curve speed, along the lane's curve."""

    def act(self, features: np.ndarray, world: World) -> np.ndarray:
        return self.action(world, self.cruise(world))


class GeneralChangeLane(JunctionRule):
    """Steer onto the target lane's centre (ChangeLane's last feature, as `programmed.ChangeLaneRule`)
    at the cruising speed, within the curve speed and behind the leader."""

    def act(self, features: np.ndarray, world: World) -> np.ndarray:
        view = world.ego_view
        target = view.lateral - float(features[-1]) * view.route.lane_width
        return self.action(world, self.cruise(world), target)


GENERAL_CONTROLLERS: dict[str, type[JunctionRule]] = {
    "KeepLane": GeneralKeepLane,
    "Stop": GeneralStop,
    "Wait": GeneralWait,
    "Follow": GeneralFollow,
    "ChangeLane": GeneralChangeLane,
}
"""General programmed controller class per option name."""
