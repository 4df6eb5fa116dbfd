"""The runtime shield: checks every ego action (a, rho) before the world applies it (see docs/shield.md).

Decision rule, for the proposed action u and the state x' = bicycle.step(x, u) it leads to:
u passes unchanged if, from x', the fallback can still keep every traffic rule and avoid every
vehicle, while the NPCs stay within their predicted bounds (`ShieldConfig`). The fallback is
**brake** (a_max to a stop, steering back to the lane centre) outside the junction, and **hurry**
(full throttle) inside it, where standing still would keep the junction occupied. Otherwise the
fallback action replaces u, unless it would do no better than u (u already brakes, or already
accelerates, at a_max): then u passes, since replacing it gains nothing.

The checks, all closed form except where noted:

* **stop line** (phi1, phi3), while the ego has no right of way: the stopping point
  s' + v'^2 / (2 a_max) (front bumper, plus the front corner's reach at the heading error) stays
  at least `stop_margin` before the stop line.
* **junction entry** (phi2), once the ego has the right of way and u commits it (its stopping
  point is less than `stop_margin` before the line, the stop line check's margin): the junction is
  clear, and no NPC that is not held at its line can reach its stop line (accelerating at the
  world's `TrafficBounds.accel` up to `assumed_top_speed`) before the ego has cleared the junction at
  full throttle. An NPC that could reach it but could also still stop (braking at `npc_decel`) is
  the one case the closed form cannot decide: a SUMO lookahead on a snapshot
  (apply u, then cross at full throttle, watch phi2 and collisions until `junction_margin` after the
  ego has left) decides it, unless that NPC crosses the ego's road unheld and could stop only within
  `npc_doubt` of its line (it counts as coming). Once braking could no longer stop the ego before
  its line, a failed entry check hurries it across instead, if nobody is in the junction.
* **junction exit** (phi2), while the ego is in the junction: from x', full throttle still clears
  the junction before any NPC that is not standing held at its line could reach its line (the entry
  check's bound); else hurry.
* **vehicles ahead** on the ego's route whose lateral extent comes within `side_margin` of the
  ego's (its footprint at its heading, drifting over `lateral_horizon`): the ego's stopping point
  stays `gap_margin` behind where the vehicle's rear would be if it braked at `npc_decel` from now.
* **side** (lane changes), for the vehicles on the ego's route beside or behind it that the ego
  moves toward laterally: the ego's footprint stays `side_margin` clear of one beside it, now and
  along the steer-away fallback (brake, steer for the lane on the ego's side of it) rolled forward
  `side_horizon` in the bicycle model (the wheel takes time to unwind: a drift at the heading
  error misses that at low speed); and one behind it in the lane it moves into can still stop
  behind it (reacting after `npc_reaction`, braking at `npc_decel`, while the ego brakes at
  a_max). Else steer back, away from that vehicle's lane, keeping u's acceleration where the side
  check passes one step after that, else braking too (the rollout the check verified).
* **road**: the footprint after the step, and along the brake-and-lane-keep fallback rolled
  forward `road_horizon` in the bicycle model, stays `lateral_margin` inside the road's edges (a
  heuristic beyond that horizon, not a guarantee); and an ego over the speed limit can still
  brake down to it `stop_margin` before its road's end (the goal region counts only at the limit);
  a road failure alone keeps u's acceleration with the fallback's steering where that passes.

**At any other junction** (a world with a junction rule, `World.arbiter`; docs/shield.md, "At any
junction") the same checks read the junction's rule and geometry instead of the straight crossing's
(`conflict_areas`, `route_geometry`): the stop line holds until the world gives the ego the way,
unless the rule surely lets it go until it is across (`JunctionReading.may_pass`: a green light, a
priority road, no foe within the gap); the entry and exit checks are per conflict area of the ego's
link, against the vehicles on its foe links only; the vehicles ahead and beside are every vehicle
along the ego's curved path (the outgoing edge included), the road is the edges' lanes and the
junction's surface, and the fallback steers along the ego's link by pure pursuit. The packaged
crossing keeps the checks above, decision for decision.

When the checks fail for u and also for the action that replaces it (or nothing replaces it: u
already brakes at a_max), the step had **no safe action** (`ShieldDecision.safe` False; counted):
the state is one the checks cannot keep safe any more, so the count measures how often the
controller and the traffic outran the shield. The decision is a pure function of the world's state
and u: no randomness, no memory across steps (only counters), so it is deterministic and survives
snapshots.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterator, Mapping
from dataclasses import dataclass

from wisemove_sumo.shield import route_geometry
from wisemove_sumo.shield.conflict_areas import AreaStretch, JunctionReading
from wisemove_sumo.world import World
from wisemove_sumo.world.bicycle import BicycleState, centre, front_bumper
from wisemove_sumo.world.bicycle import step as bicycle_step
from wisemove_sumo.world.episode import Outcome
from wisemove_sumo.world.intersection import RouteFrame
from wisemove_sumo.world.junctions.logic import Link
from wisemove_sumo.world.lane_keeping import lane_centre, steering_rate, steering_rate_at
from wisemove_sumo.world.observation import heading_error
from wisemove_sumo.world.predicates import junction_clear_for, travel_time
from wisemove_sumo.world.traffic_bounds import TrafficBounds
from wisemove_sumo.world.vehicles import VehicleView

RULES_VERSION = 8
"""Names the decision rule described above: bumped whenever it changes, so stored results (the
stress and Table 3 cells of shielded rows) of another rule never mix in."""
STOP_LINE = "stop_line"
JUNCTION = "junction"
EXIT = "junction_exit"
AHEAD = "vehicle_ahead"
SIDE = "side"
ROAD = "road"
REASONS = (STOP_LINE, JUNCTION, EXIT, AHEAD, SIDE, ROAD)
"""Why the shield intervened (a decision may have several)."""
BRAKING = frozenset((STOP_LINE, JUNCTION, AHEAD))
"""Failed checks that braking at a_max answers (they read the stopping point)."""
QUIET_STEERING = 0.02
QUIET_HEADING = 0.05
"""A steering angle and a heading error [rad] below which the road check needs no rollout, the
footprint being at least ROAD_BAND inside the road."""
ROAD_BAND = 0.5
"""[m]"""
LANE_CHANGE_START = 0.3
"""The ego moving more than this from its lane's centre toward another lane is changing lanes [m]."""
LINE_REACH = -10.0
"""At any junction, the front bumper's s counts along the incoming edge's last direction from this
far before the stop line [m] (`Shield._line_s`)."""
NO_GAIN = 1e-3
"""A fallback that stops the ego less than this sooner than the action does is not worth an intervention [m]."""


@dataclass(frozen=True)
class ShieldConfig:
    """The shield's margins and its assumptions about the other drivers (SI units)."""

    stop_margin: float = 0.1
    """The fallback stops the front bumper at least this far before the stop line [m]."""
    gap_margin: float = 0.5
    """The fallback stops at least this far behind a vehicle ahead [m]."""
    lateral_margin: float = 0.1
    """The footprint stays at least this far inside the road's edges [m]."""
    side_margin: float = 0.3
    """Lateral clearance between the ego's footprint and another vehicle's that counts as touching [m]."""
    lateral_horizon: float = 0.5
    """The heading error's drift is checked over this time [s]."""
    road_horizon: float = 1.5
    """The road check rolls the fallback forward this long in the bicycle model [s]."""
    side_horizon: float = 1.5
    """The side check rolls the steer-away fallback forward this long in the bicycle model [s]."""
    npc_decel: float = 6.0
    """A vehicle ahead never brakes harder than this (the NPC vTypes' decel; emergencyDecel is 9) [m/s^2]."""
    npc_max_speed: float = 14.5
    """The NPCs' top speed the shield assumes is at least this (11.11 m/s x speedFactor 1.3, rounded
    up), and the world's `TrafficBounds.top_speed` where that is higher (`assumed_top_speed`) [m/s];
    how hard they accelerate is the world's `TrafficBounds.accel`."""
    junction_margin: float = 0.3
    """An NPC that could reach its line less than this after the ego has cleared the junction counts as
    reaching it in time (steps are dt apart, and footprints touch the junction before bumpers cross) [s]."""
    npc_doubt: float = 0.5
    """A crossing NPC that the world does not hold at its line, and that could stop before the line
    only with less than this to spare, counts as not stopping: whether it goes is SUMO's junction
    logic, which a SUMO restored from a snapshot does not reproduce, so the lookahead cannot tell
    (a reckless driver creeping at 1 m/s a few decimetres before its line may stop in the lookahead
    and go in the episode) [m]."""
    npc_blind: float = 2.0
    """Longest time a vehicle behind is assumed not to see the ego that moves over into its lane [s]."""
    npc_reaction: float = 0.5
    """A vehicle behind starts braking for the ego this long after the ego moves in front of it [s]."""
    lookahead: bool = True
    """Decide the junction cases the closed form cannot decide with SUMO on a snapshot (else: refuse)."""
    lookahead_steps: int = 60
    """Longest SUMO lookahead, in world steps."""
    ahead_range: float = 80.0
    """Vehicles ahead farther than this are not checked [m]."""


@dataclass(frozen=True)
class ShieldDecision:
    """What the shield did with one action."""

    action: tuple[float, float]
    """The (a [m/s^2], rho [rad/s]) to apply: the proposed one, unchanged, unless `intervened`."""
    intervened: bool
    reasons: tuple[str, ...] = ()
    """The failed checks (of REASONS) when it intervened."""
    lookahead: bool = False
    """This decision needed the SUMO lookahead."""
    safe: bool = True
    """The applied action passes the checks (closed form); False when it fails them too: no safe action.
    RSS (`shield.rss`): its situation is safe (`ProperResponse.is_safe`), see there."""


def assumed_top_speed(config: ShieldConfig, traffic: TrafficBounds) -> float:
    """The top speed no NPC of a world with `traffic` exceeds, as the shields assume it: the world's
    (speed limit x its drivers' largest speedFactor) or `config.npc_max_speed` if that is higher.
    15.0 m/s in `mixed`, `reckless` and `rush` (reckless drivers draw up to 1.35), 14.5 elsewhere."""
    return max(config.npc_max_speed, traffic.top_speed)


def in_force(config: ShieldConfig, traffic: TrafficBounds) -> ShieldConfig:
    """`config` as the shields apply it in a world with `traffic`: `npc_max_speed` raised to
    `assumed_top_speed`. Stored results are keyed on it (`experiments.fingerprint`), so a world
    with faster drivers never shares results with one whose shield assumed slower ones."""
    return dataclasses.replace(config, npc_max_speed=assumed_top_speed(config, traffic))


class Shield:
    """Checks ego actions against `world`'s current state; `decide((a, rho))` before every `world.advance`
    (`apply` is the `options.base.Guard` that the envs put between their controller and the world).

    Counters, of executed steps only (a step inside `World.imagined()`, a planner's simulation, is
    decided the same way but not counted): `steps`, `interventions`, `lookaheads`, `no_safe` (steps
    with no safe action) since construction; `episode_*` since `reset()`.
    """

    def __init__(self, world: World, config: ShieldConfig | None = None):
        self.world = world
        self.config = config or ShieldConfig()
        self.steps = 0
        self.interventions = 0
        self.lookaheads = 0
        self.no_safe = 0
        self.episode_steps = 0
        self.episode_interventions = 0
        self.episode_no_safe = 0
        self.last: ShieldDecision | None = None
        """The last decision (None before the first of the episode)."""
        self._areas: dict[int, tuple[AreaStretch, ...]] = {}
        """Conflict areas by the ego's link, at a junction with a rule (`conflict_areas`)."""
        self._reading: JunctionReading | None = None
        """This decision's reading of the junction's rule; None on the packaged crossing."""
        self._lanes: dict[int, route_geometry.LaneLine] = {}
        """The centre line of each of the ego's links (`route_geometry.LaneLine`), by link index."""
        self._views: list[VehicleView] = []
        """This decision's vehicles along the ego's path (`route_geometry.path_views`; on the packaged
        crossing every NPC, of which the checks read those on the ego's route)."""

    def reset(self, world: World | None = None) -> None:
        """Starts the per-episode counters again (call after `World.reset`), in `world` if given
        (the episode's world of a mix)."""
        if world is not None:
            self.world = world
        self._areas = {}
        self._lanes = {}
        self.episode_steps = 0
        self.episode_interventions = 0
        self.episode_no_safe = 0
        self.last = None

    def memory(self) -> object:
        """What the decisions remember across steps, for `recall` after the world is restored (a
        planner's snapshot): nothing here, every decision reads the state alone (None)."""
        return None

    def recall(self, memory: object) -> None:
        """Puts back what `memory()` saved (nothing to do for this shield)."""

    def step(self, action: tuple[float, float]) -> ShieldDecision:
        """`decide`, then `world.advance` with the decided action."""
        decision = self.decide(action)
        self.world.advance(decision.action)
        return decision

    def apply(self, action: tuple[float, float]) -> tuple[float, float]:
        """The action to apply instead of `action` (`decide(action).action`; the decision is `last`)."""
        return self.decide(action).action

    # -- the decision ------------------------------------------------------------------------
    def decide(self, action: tuple[float, float]) -> ShieldDecision:
        """The action to apply instead of `action` = (a, rho) [m/s^2, rad/s], and why."""
        a, rho = action
        world = self.world
        cfg = world.config
        ego = world.ego
        self._read()
        proposed = bicycle_step(ego, a, rho, cfg.dt, cfg.ego)
        failed, undecided, away = self._check(proposed)
        lookahead = False
        if not failed and undecided:
            lookahead = True
            if not self._lookahead_safe(a, rho):
                failed = [JUNCTION]
        hurry = bool(failed) and self._hurries(failed)
        fallback = self._fallback(failed, action, away, hurry) if failed else None
        if fallback is not None and not self._gains(failed, action, proposed, fallback, hurry):
            fallback = None
        if failed == [ROAD] and fallback is not None:
            fallback = self._steering_only(a, fallback)
        if SIDE in failed and fallback is not None:
            fallback = self._clear_beside(fallback)
        safe = not failed or self._passes(fallback if fallback is not None else (a, rho))
        if fallback is not None:
            decision = ShieldDecision(fallback, True, tuple(failed), lookahead, safe)
        else:
            decision = ShieldDecision((a, rho), False, (), lookahead, safe)
        self._count(decision)
        self.last = decision
        return decision

    @property
    def general(self) -> bool:
        """The world runs a junction other than the packaged crossing (it has a junction rule): the
        checks read the rule, the conflict areas and the curved path (`conflict_areas`,
        `route_geometry`). The packaged crossing keeps the straight-crossing checks its published
        figures were made with."""
        return self.world.arbiter is not None

    def _read(self) -> None:
        """Reads what this decision's checks share: the junction's rule and the vehicles along the path."""
        world = self.world
        if not self.general:
            self._reading = None
            self._views = world.npc_views
            return
        cfg = self.config
        accel, top = self._npc_bounds()
        self._reading = JunctionReading(
            world, self._areas, accel, top, cfg.npc_decel, cfg.npc_doubt, cfg.junction_margin, self._crossing_speed
        )
        self._views = route_geometry.path_views(world.ego_view.route, world.npc_views)

    def _passes(self, action: tuple[float, float]) -> bool:
        """`action` keeps the guarantees (see docs/shield.md): the closed-form checks pass for it, an
        undecided junction entry counting as passing, and a failed junction exit too when every NPC
        that could reach its line in time could still stop there (the guarantee assumes such an NPC
        stops; the exit check hurries the ego for it all the same)."""
        world = self.world
        state = bicycle_step(world.ego, *action, world.config.dt, world.config.ego)
        failed = self._check(state)[0]
        if EXIT in failed and self._exit_threat(state, self._stopping(state)[0]) is False:
            failed.remove(EXIT)
        return not failed

    def _count(self, decision: ShieldDecision) -> None:
        """Counts an executed step's decision (not one inside `World.imagined()`)."""
        if self.world.imagining:
            return
        self.steps += 1
        self.episode_steps += 1
        self.lookaheads += decision.lookahead
        self.interventions += decision.intervened
        self.episode_interventions += decision.intervened
        self.no_safe += not decision.safe
        self.episode_no_safe += not decision.safe

    def fallback_action(self) -> tuple[float, float]:
        """Brake at a_max and steer toward the centre of the nearest lane (the programmed controllers'
        lane keeping), within the bicycle limits."""
        return -self.world.config.ego.a_max, self._keep_lane()

    def _keep_lane(self) -> float:
        """The steering rate that keeps the ego in its lane: the programmed controllers' law for the
        nearest lane's centre; at any other junction, pure pursuit of the lane along the ego's link
        (`route_geometry.follow_rate`), which follows the path's curve."""
        world = self.world
        if not self.general:
            return steering_rate(world, lane_centre(world))
        return route_geometry.follow_rate(
            world.ego, world.ego_view.route, world.config.ego, world.config.dt, None, self._lane()
        )

    def _lane(self) -> route_geometry.LaneLine | None:
        """The centre line of the ego's link through the junction (None on the packaged crossing, or
        once the ego has left the junction): before its line, the link its lane takes (the rule's);
        past it, of the links between its two edges the one nearest its front bumper (the rule's link
        follows the lane whose centre is nearest on the incoming edge, which in a turn need not be
        the one the ego is on: pursuing it would pull the ego further off)."""
        reading = self._reading
        link = None if reading is None else reading.link
        if reading is None or link is None:
            return None
        world = self.world
        route = world.ego_view.route
        if world.ego_view.s > route.junction_length:
            return None  # on the outgoing edge: its nearest lane (a link's line there can be the next lane's)
        fx, fy = front_bumper(world.ego, world.config.ego)
        if route_geometry.line_s(route, fx, fy) >= 0.0:
            lanes = [self._lane_of(k) for k in reading.junction.links if k.cars and self._between(k, route)]
            return min(lanes, key=lambda lane: lane.distance(fx, fy), default=self._lane_of(link))
        return self._lane_of(link)

    @staticmethod
    def _between(link: Link, route: RouteFrame) -> bool:
        return link.from_edge == route.incoming.edge and link.to_edge == route.outgoing.edge

    def _crossing_speed(self, link: Link) -> float:
        """The fastest the ego crosses on `link` (`LaneLine.crossing_speed`)."""
        return self._lane_of(link).crossing_speed

    def _lane_of(self, link: Link) -> route_geometry.LaneLine:
        if link.index not in self._lanes:
            self._lanes[link.index] = route_geometry.LaneLine.of(link, self.world.ego_view.route)
        return self._lanes[link.index]

    def _fallback(
        self, failed: list[str], action: tuple[float, float], away: float | None, hurry: bool
    ) -> tuple[float, float]:
        """The fallback for these failed checks: brake where the stopping point matters, hurry where only
        leaving the junction does (`hurry`, from `_hurries`); steer back to the lane centre (or, for a side conflict,
        to the lane `away` from it) where the road or a vehicle beside is at stake, else keep u's steering."""
        world = self.world
        a_max = world.config.ego.a_max
        if hurry or (ROAD in failed and not BRAKING.intersection(failed) and self._keeps_crossing()):
            a = self._hurry_acceleration(world.ego.v)
        elif BRAKING.intersection(failed) or ROAD in failed:
            a = -a_max
        else:
            a = action[0]
        if away is not None:
            return a, steering_rate(world, away)
        if a == -a_max or ROAD in failed or (hurry and ROAD in self._after((a, action[1]))[0]):
            return a, self._keep_lane()
        return a, action[1]

    def _crossing(self) -> bool:
        """The ego is in a junction other than the packaged crossing's."""
        atoms = self.world.atoms
        return self.general and atoms["in_intersection"] and not atoms["past_intersection"]

    def _keeps_crossing(self) -> bool:
        """A road failure's fallback in a junction other than the packaged crossing's keeps crossing
        (full throttle, steering back to its lane) rather than braking, where that passes the road
        check one step on, or where neither does and it stays on the road: standing in the junction
        blocks it for every foe (the packaged crossing brakes)."""
        if not self._crossing():
            return False
        world = self.world
        params, dt = world.config.ego, world.config.dt
        hurried = (self._hurry_acceleration(world.ego.v), self._keep_lane())
        if ROAD not in self._after(hurried)[0]:
            return True
        if ROAD not in self._after((-params.a_max, hurried[1]))[0]:
            return False  # braking keeps the margin: brake
        # Neither keeps the margin (the ego is in it already, where the junction's surface is
        # narrow): standing there would hold it for good, so go on along the lane while on the road.
        state = bicycle_step(world.ego, *hurried, dt, params)
        cx, cy = centre(state, params)
        route = world.ego_view.route
        return not route_geometry.off_road(world.intersection, route, cx, cy, state.theta, params, 0.0)

    def _hurries(self, failed: list[str]) -> bool:
        """Whether the fallback for `failed` is hurry rather than brake: the junction exit check failed,
        or the entry check did when braking at a_max could no longer stop the ego before its line (it
        enters either way, and braking would leave it crawling in) and nobody is in the junction
        (braking gives whoever is there more time to leave); and no vehicle ahead or stop line asks
        for braking besides."""
        if self._reading is not None:
            return self._hurries_at_junction(failed, self._reading)
        if STOP_LINE in failed or AHEAD in failed:
            return False
        if EXIT in failed:
            return True
        world = self.world
        return JUNCTION in failed and self._stopping(world.ego)[3] > 0.0 and world.atoms["intersection_is_clear"]

    def _hurries_at_junction(self, failed: list[str], reading: JunctionReading) -> bool:
        """`_hurries` at any junction: the exit check failed; or, once braking at a_max could no
        longer stop the ego before its line, the stop line check did and full throttle gets it across
        while the rule still lets it go (braking would stop it on the line or past it, at red or
        without the way), or the entry check did and no foe is in the ego's conflict areas."""
        if AHEAD in failed:
            return False
        if EXIT in failed:
            return True
        world = self.world
        if self._stopping(world.ego)[3] <= -self.config.stop_margin:
            return False  # braking still stops it before its line
        if STOP_LINE in failed:
            state = bicycle_step(world.ego, world.config.ego.a_max, 0.0, world.config.dt, world.config.ego)
            return reading.may_pass(self._stopping(state)[0], state.v, world.highest_priority)
        return JUNCTION in failed and not reading.occupied(self._stopping(world.ego)[0])

    def _hurry_acceleration(self, v: float) -> float:
        """The hurry fallback's acceleration at speed `v`: full throttle, up to the speed limit (at any
        other junction, up to the ego's top speed across it, `JunctionReading.top`)."""
        world = self.world
        a_max = world.config.ego.a_max
        top = world.intersection.speed_limit if self._reading is None else self._reading.top
        return max(-a_max, min(a_max, (top - v) / world.config.dt))

    def _steering_only(self, a: float, fallback: tuple[float, float]) -> tuple[float, float]:
        """For a road failure alone: u's acceleration with the fallback's steering, if that passes every
        check (the least change: a slow ego near the edge must keep moving to turn back, and braking
        it to a stand would hold it there); else the fallback."""
        candidate = (a, fallback[1])
        failed, undecided = self._after(candidate)
        return candidate if not failed and not undecided else fallback

    def _clear_beside(self, fallback: tuple[float, float]) -> tuple[float, float]:
        """For a side failure: the steer-away `fallback` as it is if the side check passes one step
        after it (the shield can still steer clear from there); else steering away while braking at
        a_max if that passes (braking turns tightest: it is the rollout the side check verified the
        step before); else as it is (braking would not help, e.g. against a car behind)."""
        braking = (-self.world.config.ego.a_max, fallback[1])
        if fallback[0] <= braking[0] or SIDE not in self._after(fallback)[0] or SIDE in self._after(braking)[0]:
            return fallback
        return braking

    def _after(self, action: tuple[float, float]) -> tuple[list[str], bool]:
        """The checks the state one step after `action` fails, and whether the junction check was undecided."""
        world = self.world
        failed, undecided, _ = self._check(bicycle_step(world.ego, *action, world.config.dt, world.config.ego))
        return failed, undecided

    def _gains(
        self,
        failed: list[str],
        action: tuple[float, float],
        proposed: BicycleState,
        fallback: tuple[float, float],
        hurry: bool,
    ) -> bool:
        """Whether replacing `action` by `fallback` helps. Only a steering reason always does; braking
        helps only if it stops the ego sooner than u (an action already braking at a_max passes,
        whatever it steers), hurrying only if it accelerates harder than u."""
        if ROAD in failed or SIDE in failed:
            return True
        if hurry:
            return fallback[0] > action[0] + NO_GAIN
        world = self.world
        after = bicycle_step(world.ego, fallback[0], fallback[1], world.config.dt, world.config.ego)
        return self._stopping(after)[3] < self._stopping(proposed)[3] - NO_GAIN

    # -- the checks --------------------------------------------------------------------------
    def _stopping(self, state: BicycleState) -> tuple[float, float, float, float]:
        """(front bumper s, lateral, heading error, stopping point of the front corner) of a state."""
        params = self.world.config.ego
        route = self.world.ego_view.route
        fx, fy = front_bumper(state, params)
        s = route.s(fx, fy)
        if self.general:
            s = self._line_s(s, fx, fy)
        error = heading_error(state.theta, route, s if self.general else None)
        # The front corner reaches (w/2)|sin e| past the bumper; straightening the heading moves the
        # bumper forward by axle_to_front (1 - cos e); the stop comes v^2 / (2 a_max) later at most.
        reach = params.width / 2 * abs(math.sin(error)) + params.axle_to_front * (1.0 - math.cos(error))
        return s, route.lateral(fx, fy), error, s + reach + state.v * state.v / (2.0 * params.a_max)

    def _line_s(self, s: float, fx: float, fy: float) -> float:
        """The front bumper's s (at `fx`, `fy`; `s` on the path): before the stop line (and on the
        incoming edge's last stretch) along that edge's direction, since on a lane inside a turn the
        path's s jumps past the line while the bumper is still before it (`route_geometry.line_s`)."""
        straight = route_geometry.line_s(self.world.ego_view.route, fx, fy)
        return straight if LINE_REACH < straight < 0.0 else s

    def _lateral_span(self, state: BicycleState, error: float, horizon: float | None = None) -> tuple[float, float]:
        """The lateral interval the ego's footprint covers at `state` and over the next `horizon`
        (default `lateral_horizon`) as its heading error carries it sideways [m, left of the route's centre]."""
        params = self.world.config.ego
        route = self.world.ego_view.route
        cx, cy = centre(state, params)
        lat_c = route.lateral(cx, cy)
        reach = params.length / 2 * abs(math.sin(error)) + params.width / 2 * abs(math.cos(error))
        drift = -state.v * math.sin(error) * (self.config.lateral_horizon if horizon is None else horizon)
        return lat_c - reach + min(0.0, drift), lat_c + reach + max(0.0, drift)

    def _road_fails(self, state: BicycleState, error: float, span: tuple[float, float]) -> bool:
        """The footprint is within `lateral_margin` of the road's edge; or, unless the ego is straight
        and (drifting) well inside the road, the fallback (brake, steer back to the nearest lane's
        centre) rolled forward in the bicycle model over `road_horizon` would be; in the junction
        also the hurry fallback (full throttle instead of braking), which is what `junction_exit`
        applies there."""
        if self.general:
            return self._road_fails_on_path(state, error, span)
        cfg = self.config
        limit = self.world.ego_view.route.half_width - cfg.lateral_margin
        low, high = self._lateral_span(state, error, horizon=0.0)
        if high > limit or low < -limit:
            return True
        quiet = abs(state.psi) < QUIET_STEERING and abs(error) < QUIET_HEADING
        if quiet and max(span[1], -span[0]) < limit - ROAD_BAND:
            return False
        atoms = self.world.atoms
        hurries = (False, True) if atoms["in_intersection"] and not atoms["past_intersection"] else (False,)
        return any(
            high > limit or low < -limit
            for hurry in hurries
            for low, high in self._fallback_spans(state, None, cfg.road_horizon, hurry)
        )

    def _fallback_spans(
        self, state: BicycleState, target: float | None, horizon: float, hurry: bool = False
    ) -> Iterator[tuple[float, float]]:
        """The footprint's lateral spans (`_lateral_span` at no drift) along the fallback rolled forward
        `horizon` in the bicycle model from `state` (`_fallback_states`)."""
        for state_then, error in self._fallback_states(state, target, horizon, hurry):
            yield self._lateral_span(state_then, error, horizon=0.0)

    def _fallback_states(
        self, state: BicycleState, target: float | None, horizon: float, hurry: bool = False
    ) -> Iterator[tuple[BicycleState, float]]:
        """The states, with their heading errors, along the fallback rolled forward `horizon` in the
        bicycle model from `state`: brake at a_max until the ego stands (`hurry`: full throttle up to
        the speed limit, the junction-exit fallback), steering with the lane-keeping law for `target`
        (None: the nearest lane's centre, step by step; at any other junction the lane along the
        ego's link, followed by pure pursuit)."""
        world = self.world
        params, dt = world.config.ego, world.config.dt
        route = world.ego_view.route
        general = self.general
        lane = self._lane() if target is None else None
        for _ in range(round(horizon / dt)):
            if state.v <= 0.0 and not hurry:
                return  # standing: the footprint no longer moves
            goal = target
            if general:
                rho = route_geometry.follow_rate(state, route, params, dt, goal, lane)
            else:
                fx, fy = front_bumper(state, params)
                if goal is None:
                    goal = route.lane_offsets[route.nearest_lane(route.lateral(fx, fy))]
                rho = steering_rate_at(state, route, params, dt, goal)
            a = self._hurry_acceleration(state.v) if hurry else -params.a_max
            state = bicycle_step(state, a, rho, dt, params)
            if general:
                fx, fy = front_bumper(state, params)
                yield state, heading_error(state.theta, route, route.s(fx, fy))
            else:
                yield state, heading_error(state.theta, route)

    def _road_fails_on_path(self, state: BicycleState, error: float, span: tuple[float, float]) -> bool:
        """`_road_fails` at any junction: the road's edges are those at each state's place on the path
        (`route_geometry.road_band`), and where the footprint reaches past them, the world's off-road
        test (`route_geometry.off_road`, also of the footprint grown by `lateral_margin`) decides (a
        turn sweeps over the junction's surface beyond both edges' lanes). The hurry fallback is
        rolled forward too from where braking no longer stops the ego before its line, not only in
        the junction: an ego that steers into the turn's corner at the line must still be able to
        go on through it, which is what the fallback does inside."""
        cfg = self.config
        atoms = self.world.atoms
        if self._off_path(state):
            return True
        low, high = span
        band = route_geometry.road_band(self.world.ego_view.route, self._stopping(state)[0])
        quiet = abs(state.psi) < QUIET_STEERING and abs(error) < QUIET_HEADING and self._far_from_turn(state)
        inside = band is not None and band[0] + cfg.lateral_margin + ROAD_BAND < low
        if quiet and inside and band is not None and high < band[1] - cfg.lateral_margin - ROAD_BAND:
            return False
        entering = not atoms["past_intersection"] and (atoms["in_intersection"] or self._stopping(state)[3] > 0.0)
        hurries = (False, True) if entering else (False,)
        return any(
            self._off_path(rolled)
            for hurry in hurries
            for rolled, _ in self._fallback_states(state, None, cfg.road_horizon, hurry)
        )

    def _far_from_turn(self, state: BicycleState) -> bool:
        """The ego cannot reach the junction within `road_horizon` at full throttle, or has left it:
        only there does a straight, quiet ego need no rollout on a path that turns in the junction."""
        world = self.world
        if world.atoms["past_intersection"]:
            return True
        s = self._stopping(state)[0]
        reach = travel_time(-s - world.config.ego.length, state.v, world.config.ego.a_max, math.inf)
        return reach > self.config.road_horizon

    def _off_path(self, state: BicycleState) -> bool:
        """The footprint at `state` is within `lateral_margin` of the road's edge on the path: inside
        the edge's lanes by that much, the whole footprint along that edge, else by the world's
        off-road test of the footprint and of it grown by that much (the test samples corners and
        edge midpoints, so both are needed: the grown box's points can fall on another piece of road
        than the box's own). A footprint across an edge's end is the world test's: the seam between
        an edge and a junction's outline can leave a corner off both (measured: an ego leaving a
        city junction 0.2 m right of its lane's centre went off the road there, the edge's band
        having passed it)."""
        world, margin = self.world, self.config.lateral_margin
        route = world.ego_view.route
        params = world.config.ego
        cx, cy = centre(state, params)
        s_c, lateral = route.project(cx, cy)
        error = heading_error(state.theta, route, s_c)  # at the centre: the band is the edge's there
        c, s = abs(math.cos(error)), abs(math.sin(error))
        reach, along = params.length / 2 * s + params.width / 2 * c, params.length / 2 * c + params.width / 2 * s
        band = route_geometry.road_band(route, s_c)
        piece = route.piece_at(s_c)
        on_the_edge = piece.start <= s_c - along and s_c + along <= piece.end
        inside = band is not None and lateral - reach >= band[0] + margin and lateral + reach <= band[1] - margin
        if inside and on_the_edge:
            return False
        return any(  # the footprint, and it grown by `lateral_margin`
            route_geometry.off_road(world.intersection, route, cx, cy, state.theta, params, grown)
            for grown in (0.0, margin)
        )

    def _check(self, state: BicycleState) -> tuple[list[str], bool, float | None]:
        """The checks `state` (the ego one step on) fails, whether the junction check was undecided,
        and for a side conflict the lateral target away from it (else None)."""
        world, cfg = self.world, self.config
        atoms = world.atoms
        failed: list[str] = []
        undecided = False
        s, lateral, error, stop_at = self._stopping(state)
        in_junction = atoms["in_intersection"]
        if self._reading is not None:
            undecided = self._check_junction(state, s, stop_at, failed)
        elif not world.highest_priority:
            if not in_junction and stop_at > -cfg.stop_margin:
                failed.append(STOP_LINE)
        elif not in_junction and not atoms["past_intersection"] and stop_at > -cfg.stop_margin:
            verdict = self._entry(state, s, atoms)
            if verdict is None:
                undecided = True
            elif not verdict:
                failed.append(JUNCTION)
        if in_junction and not atoms["past_intersection"] and self._exit_threat(state, s) is not None:
            failed.append(EXIT)
        span = self._lateral_span(state, error)
        if self._ahead_fails(s, span, stop_at):
            failed.append(AHEAD)
        away = self._side(state, s, lateral, error, span)
        if away is not None:
            failed.append(SIDE)
        if self._road_fails(state, error, span) or self._overruns_road_end(state, s):
            failed.append(ROAD)
        return failed, undecided, away

    def _check_junction(self, state: BicycleState, s: float, stop_at: float, failed: list[str]) -> bool:
        """The stop line and entry checks at any junction (`conflict_areas`), appended to `failed`;
        whether the entry check was undecided. Before the ego holds the way (`highest_priority`,
        which the world latches from the rule at the line), its stopping point stays before the line
        unless the rule surely lets it go until it has passed the line at full throttle (a green
        light, a priority road, no foe within the gap that long); and once it commits, per conflict
        area no foe that will not stop for it can be there before it has left."""
        world, cfg, reading = self.world, self.config, self._reading
        assert reading is not None
        atoms = world.atoms
        if atoms["in_intersection"] or atoms["past_intersection"] or stop_at <= -cfg.stop_margin:
            return False  # inside, past it, or still able to stop before the line: nothing to commit to
        before = self._stopping(world.ego)[0] < 0.0
        if before and not reading.may_pass(s, state.v, world.highest_priority):
            failed.append(STOP_LINE)
            return False
        verdict = reading.entry(s, state.v)
        if verdict is False:
            failed.append(JUNCTION)
        return verdict is None

    def _exit_threat(self, state: BicycleState, s: float) -> bool | None:
        """`_threatened`, or at any junction its conflict areas' (`JunctionReading.threatened`)."""
        if self._reading is not None:
            return self._reading.threatened(s, state.v)
        return self._threatened(state, s)

    def _overruns_road_end(self, state: BicycleState, s: float) -> bool:
        """Over the speed limit, braking at a_max from `state` (front bumper at `s`) would not bring the
        ego down to the limit `stop_margin` before its road ends. The goal region counts only at the
        limit, and the network's road ends about 15 m past the goal line: an ego that speeds through
        the goal region would run off that end."""
        limit = self.world.intersection.speed_limit
        if state.v <= limit:
            return False
        slowed_at = s + (state.v * state.v - limit * limit) / (2.0 * self.world.config.ego.a_max)
        return slowed_at > self.world.ego_view.route.s_max - self.config.stop_margin

    def _threatened(self, state: BicycleState, s: float) -> bool | None:
        """Whether an NPC could reach its stop line before the ego, crossing from `state` at full
        throttle, has cleared the junction: True if one of them could not stop before its line either
        (or only with less than `npc_doubt` to spare, crossing the ego's road unheld), None if no NPC
        could reach it in time, False if every one that could can still stop. An NPC inside the
        junction, or standing held at its line, is not counted (it is not coming)."""
        world, cfg = self.world, self.config
        params = world.config.ego
        route = world.ego_view.route
        # Time for the rear bumper to leave the junction at full throttle (up to the speed limit).
        distance = max(0.0, route.junction_length + params.length - s)
        clear_time = travel_time(distance, state.v, params.a_max, world.intersection.speed_limit)
        clear_time += cfg.junction_margin
        npc_accel, npc_top = self._npc_bounds()
        held = world.held
        verdict: bool | None = None
        for view, flags in zip(world.npc_views, world.npc_flags, strict=True):
            if view.s > 0.0 or flags.in_intersection or (view.vid in held and flags.stopped):
                continue
            to_line = -view.s
            if travel_time(to_line, view.speed, npc_accel, npc_top) > clear_time:
                continue
            spare = to_line - view.speed * view.speed / (2.0 * cfg.npc_decel)
            if not view.route.must_stop or spare <= 0.0:
                return True  # a priority road's driver does not stop for the ego; this one could not
            if spare < cfg.npc_doubt and view.route is not route and view.vid not in held:
                return True  # it could stop, but whether it will is more than the lookahead can tell
            verdict = False
        return verdict

    def _entry(self, state: BicycleState, s: float, atoms: Mapping[str, bool]) -> bool | None:
        """May the ego commit to crossing now? True, False, or None when only a lookahead can tell
        (an NPC could reach its line in time but could also stop)."""
        if not atoms["intersection_is_clear"]:  # an NPC is in the junction
            return False
        threatened = self._threatened(state, s)
        return True if threatened is None else (None if threatened is False else False)

    def _ahead_fails(self, s: float, span: tuple[float, float], stop_at: float) -> bool:
        """A vehicle ahead on the ego's route, laterally within `side_margin` of the ego's span, whose
        rear would stop closer than `gap_margin` to the ego's stopping point."""
        world, cfg = self.world, self.config
        ego_view = world.ego_view
        route = ego_view.route
        for view in self._views:
            if view.route is not route:
                continue
            rear = view.s - view.length
            if rear < ego_view.s - 0.5 or rear - s > cfg.ahead_range:
                continue  # behind the ego (or beside it), or far ahead
            if not _overlaps(span, view.lateral, view.width, cfg.side_margin):
                continue  # another lane
            if stop_at + cfg.gap_margin > rear + view.speed * view.speed / (2.0 * cfg.npc_decel):
                return True
        return False

    def _side(
        self, state: BicycleState, s: float, lateral: float, error: float, span: tuple[float, float]
    ) -> float | None:
        """For a vehicle beside the ego that the step moves the ego toward (`_swerves_into`), or one
        behind it in another lane whose lane the ego reaches into or moves toward: None if it is safe,
        else the lateral target to steer back to (the centre of the ego's lane, if that is not the
        vehicle's; else of the neighbouring lane on the ego's other side)."""
        if self._crossing():
            return None  # in a junction with turns the lanes are its links: a car beside keeps its own
        world, cfg = self.world, self.config
        ego_view = world.ego_view
        route = ego_view.route
        params = world.config.ego
        moving = lateral - ego_view.lateral
        rear = s - params.length
        ego_stop = rear + state.v * state.v / (2.0 * params.a_max)
        offsets = self._lane_offsets()
        own = self._lane_centre(ego_view, offsets)
        for view in self._views:
            if view.route is not route or view.s - view.length >= ego_view.s - 0.5:
                continue  # another route, or ahead of the ego (the vehicle-ahead check's)
            toward = (view.lateral - lateral) * moving > 0.0
            if view.s > rear:  # beside
                unsafe = toward and self._swerves_into(view, state, lateral, error)
            elif self._lane_centre(view, offsets) == own:
                continue  # behind in the ego's lane (SUMO's: the follower sees the ego)
            else:  # behind, in a lane the ego reaches into or is leaving its own for
                off_centre = (lateral - own) * (view.lateral - own) > 0.0 and abs(lateral - own) > LANE_CHANGE_START
                leaving = toward and off_centre
                closing = abs(moving) / world.config.dt if toward else 0.0
                reaches = _overlaps(span, view.lateral, view.width, cfg.side_margin)
                unsafe = (reaches or leaving) and self._follower_stop(
                    view, own, lateral, closing
                ) + cfg.gap_margin > ego_stop
            if unsafe:
                return _lane_away(offsets, ego_view.lateral, view.lateral)
        return None

    def _lane_offsets(self) -> tuple[float, ...]:
        """The lane centres of the edge the ego is on: on the packaged crossing the incoming edge's
        (the same lanes all along); at any other junction the car lanes of the edge under the ego
        (`route_geometry.lane_centres`: past a junction the outgoing edge's, which steering for the
        incoming edge's lanes missed, into a car ahead in the next lane)."""
        view = self.world.ego_view
        return route_geometry.lane_centres(view.route, view.s) if self.general else view.route.lane_offsets

    def _lane_centre(self, view: VehicleView, offsets: tuple[float, ...]) -> float:
        """The centre of `view`'s lane among `offsets` (`_lane_offsets`): on the packaged crossing
        its lane index's, elsewhere the nearest its lateral."""
        if not self.general:
            return offsets[view.lane]
        return route_geometry.nearest_centre(offsets, view.lateral)

    def _swerves_into(self, view: VehicleView, state: BicycleState, lateral: float, error: float) -> bool:
        """Whether the ego's footprint at `state`, or along the steer-away fallback from it (brake,
        steer for the lane on the ego's side of `view`) rolled forward `side_horizon`, comes within
        `side_margin` of `view`, a vehicle beside that keeps its lane (assumed beside all along, so
        its speed needs no bound)."""
        margin = self.config.side_margin
        if _overlaps(self._lateral_span(state, error, horizon=0.0), view.lateral, view.width, margin):
            return True
        target = _lane_away(self._lane_offsets(), lateral, view.lateral)
        spans = self._fallback_spans(state, target, self.config.side_horizon)
        return any(_overlaps(span, view.lateral, view.width, margin) for span in spans)

    def _follower_stop(self, view: VehicleView, own: float, lateral: float, closing: float) -> float:
        """Where a vehicle behind in the neighbouring lane would stop if the ego moved in front of it:
        SUMO sees the ego in that lane only once its front bumper has crossed the lanes' boundary, so the
        follower may keep accelerating (`_npc_bounds`) until then (the ego `closing` in on it sideways
        at that speed [m/s]; at most `npc_blind`), and for `npc_reaction` after, then brakes at
        `npc_decel` [s along the route]."""
        cfg = self.config
        npc_accel, npc_top = self._npc_bounds()
        boundary = (own + view.lateral) / 2.0
        to_boundary = abs(boundary - lateral) / closing if closing > 0.0 else math.inf
        blind = min(to_boundary, cfg.npc_blind) + cfg.npc_reaction
        ramp = min(blind, max(0.0, npc_top - view.speed) / npc_accel)
        speed = view.speed + npc_accel * ramp
        covered = view.speed * ramp + 0.5 * npc_accel * ramp * ramp + speed * (blind - ramp)
        return view.s + covered + speed * speed / (2.0 * cfg.npc_decel)

    def _npc_bounds(self) -> tuple[float, float]:
        """(acceleration [m/s^2], top speed [m/s]) no NPC exceeds: the world's `TrafficBounds.accel`
        and `assumed_top_speed`."""
        traffic = self.world.traffic
        return traffic.accel, assumed_top_speed(self.config, traffic)

    # -- the SUMO lookahead ------------------------------------------------------------------
    def _lookahead_safe(self, a: float, rho: float) -> bool:
        """Applies the action on a snapshot, then crosses at full throttle (steering back to the lane
        centre) until the ego has left the junction and `junction_margin` after: safe if the junction
        stayed clear all that while and nothing collided. The world is restored exactly afterwards.

        The margin after is there because the crossings a lookahead passes can be that close (a
        reckless driver entering as the ego's rear is a few centimetres from leaving), and a restored
        SUMO does not always continue as the original would (its junction's record of approaching
        vehicles is not in its saved state): a crossing with less to spare may be refused by the
        next step's lookahead, or go wrong."""
        world = self.world
        a_max = world.config.ego.a_max
        margin_steps = math.ceil(self.config.junction_margin / world.config.dt - 1e-9)
        steps_out = -1  # steps since the ego left the junction
        snap = world.snapshot()
        try:
            with world.imagined():
                released = world.held  # who waited at their line for the ego the step before it left
                world.advance((a, rho))
                for _ in range(self.config.lookahead_steps):
                    outcome = world.outcome
                    if outcome in (Outcome.VIOLATION, Outcome.COLLISION, Outcome.OFF_ROAD):
                        return False
                    if self._reading is not None:
                        verdict = self._looked_ahead(outcome, steps_out, margin_steps)
                        if verdict is not None:
                            return verdict
                        steps_out += world.atoms["past_intersection"]
                        world.advance((self._hurry_acceleration(world.ego.v), self._keep_lane()))
                        continue
                    atoms = world.atoms
                    if atoms["in_intersection"] and not atoms["intersection_is_clear"]:
                        return False
                    if outcome is not Outcome.RUNNING or atoms["past_intersection"]:
                        # an NPC in the junction that was not waiting at its line for the ego came regardless
                        if not junction_clear_for(world.ego_view, world.npc_views, world.npc_flags, exempt=released):
                            return False
                        steps_out += 1
                        if steps_out >= margin_steps or outcome is not Outcome.RUNNING:
                            return True
                    else:
                        released = world.held
                    world.advance((a_max, self.fallback_action()[1]))
                return True
        finally:
            world.restore(snap)
            snap.release()

    def _looked_ahead(self, outcome: Outcome, steps_out: int, margin_steps: int) -> bool | None:
        """One lookahead step at any junction: False if the ego shares a conflict area with a foe,
        True once it has been out of the junction `margin_steps` (or the episode ended well), None
        to go on."""
        world, cfg = self.world, self.config
        accel, top = self._npc_bounds()
        now = JunctionReading(
            world, self._areas, accel, top, cfg.npc_decel, cfg.npc_doubt, cfg.junction_margin, self._crossing_speed
        )
        if now.shares_area(world.ego_view.s):
            return False
        if outcome is not Outcome.RUNNING or steps_out >= margin_steps:
            return True
        return None


def _overlaps(span: tuple[float, float], lateral: float, width: float, margin: float) -> bool:
    """A vehicle at `lateral` (its centre line), `width` wide, comes within `margin` of the ego's span."""
    return lateral - width / 2 - margin < span[1] and lateral + width / 2 + margin > span[0]


def _lane_away(lane_offsets: tuple[float, ...], ego_lateral: float, threat_lateral: float) -> float:
    """The centre of the lane nearest the ego that is on the ego's side of the threat (the threat's
    own lane excluded); the ego's nearest lane when there is no such lane."""
    side = 1.0 if ego_lateral >= threat_lateral else -1.0
    candidates = [c for c in lane_offsets if (c - threat_lateral) * side > 0.5]
    pool = candidates or list(lane_offsets)
    return min(pool, key=lambda c: abs(c - ego_lateral))
