"""The runtime shield: checks every ego action (a, rho) before the world applies it (see docs/shield.md).

Decision rule, for the proposed action u and the state x' = bicycle.step(x, u) it leads to:
u passes unchanged if, from x', the fallback (brake at a_max to a stop, steer back to the lane
centre) can still keep every traffic rule and avoid every vehicle ahead, while the NPCs stay within
their predicted bounds (`ShieldConfig`). Otherwise the fallback action replaces u, unless only
longitudinal checks failed and the fallback would not stop the ego any sooner than u (u already
brakes at a_max): then u passes, since replacing it gains nothing.

The checks, all closed form except where noted:

* **stop line** (phi1, phi3), while the ego has no right of way: the stopping point
  s' + v'^2 / (2 a_max) (front bumper, plus the front corner's reach at the heading error) stays
  at least `stop_margin` before the stop line.
* **junction entry** (phi2), once the ego has the right of way and u commits it (it can no longer
  stop before the line): the junction is clear, and no NPC that is not held at its line can reach
  its stop line (accelerating at `npc_accel` up to `npc_max_speed`) before the ego has cleared the
  junction at full throttle. An NPC that could reach it but could also still stop (braking at
  `npc_decel`) is the one case the closed form cannot decide: a SUMO lookahead on a snapshot
  (apply u, then cross at full throttle, watch phi2 and collisions) decides it.
* **vehicles ahead** on the ego's route whose lane overlaps the ego's corridor: the ego's stopping
  point stays `gap_margin` behind where the vehicle's rear would be if it braked at `npc_decel` from now.
* **road**: the footprint after the step, plus its drift over `lateral_horizon` at its heading
  error, stays `lateral_margin` inside the road's edges (a heuristic, not a guarantee).

The decision is a pure function of the world's state and u: no randomness, no memory across steps
(only counters), so it is deterministic and survives snapshots.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from wisemove_sumo.world import World
from wisemove_sumo.world.bicycle import BicycleState, centre, front_bumper
from wisemove_sumo.world.bicycle import step as bicycle_step
from wisemove_sumo.world.episode import Outcome
from wisemove_sumo.world.lane_keeping import lane_centre, steering_rate
from wisemove_sumo.world.observation import heading_error

STOP_LINE = "stop_line"
JUNCTION = "junction"
AHEAD = "vehicle_ahead"
ROAD = "road"
REASONS = (STOP_LINE, JUNCTION, AHEAD, ROAD)
"""Why the shield intervened (a decision may have several)."""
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
    lateral_horizon: float = 0.5
    """The heading error's drift is checked over this time [s]."""
    npc_decel: float = 6.0
    """A vehicle ahead never brakes harder than this (the NPC vTypes' decel; emergencyDecel is 9) [m/s^2]."""
    npc_accel: float = 4.0
    """No NPC accelerates harder than this (the largest drawn accel) [m/s^2]."""
    npc_max_speed: float = 14.5
    """No NPC drives faster than this (speed limit 11.11 m/s x the largest speedFactor 1.3) [m/s]."""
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


class Shield:
    """Checks ego actions against `world`'s current state; `decide((a, rho))` before every `world.advance`.

    Counters: `steps`, `interventions`, `lookaheads` since construction; `episode_*` since `reset()`.
    """

    def __init__(self, world: World, config: ShieldConfig | None = None):
        self.world = world
        self.config = config or ShieldConfig()
        self.steps = 0
        self.interventions = 0
        self.lookaheads = 0
        self.episode_steps = 0
        self.episode_interventions = 0
        self.last: ShieldDecision | None = None
        """The last decision (None before the first of the episode)."""

    def reset(self) -> None:
        """Starts the per-episode counters again (call after `World.reset`)."""
        self.episode_steps = 0
        self.episode_interventions = 0
        self.last = None

    def step(self, action: tuple[float, float]) -> ShieldDecision:
        """`decide`, then `world.advance` with the decided action."""
        decision = self.decide(action)
        self.world.advance(decision.action)
        return decision

    # -- the decision ------------------------------------------------------------------------
    def decide(self, action: tuple[float, float]) -> ShieldDecision:
        """The action to apply instead of `action` = (a, rho) [m/s^2, rad/s], and why."""
        a, rho = action
        world = self.world
        cfg = world.config
        params = cfg.ego
        ego = world.ego
        proposed = bicycle_step(ego, a, rho, cfg.dt, params)
        failed, undecided = self._check(proposed)
        fallback = None
        lookahead = False
        if not failed and undecided:
            lookahead = True
            self.lookaheads += 1
            if not self._lookahead_safe(a, rho):
                failed = [JUNCTION]
        if failed:
            fallback = self.fallback_action()
            if ROAD not in failed:
                # Longitudinal checks only: the fallback helps only if it stops the ego sooner than the
                # action does (an action that already brakes at a_max passes, whatever it steers).
                after = bicycle_step(ego, fallback[0], fallback[1], cfg.dt, params)
                if self._stopping(after)[3] >= self._stopping(proposed)[3] - NO_GAIN:
                    failed = []
        self.steps += 1
        self.episode_steps += 1
        if failed and fallback is not None:
            self.interventions += 1
            self.episode_interventions += 1
            decision = ShieldDecision(fallback, True, tuple(failed), lookahead)
        else:
            decision = ShieldDecision((a, rho), False, (), lookahead)
        self.last = decision
        return decision

    def fallback_action(self) -> tuple[float, float]:
        """Brake at a_max and steer toward the centre of the nearest lane (the programmed controllers'
        lane keeping), within the bicycle limits."""
        world = self.world
        return -world.config.ego.a_max, steering_rate(world, lane_centre(world))

    # -- the checks --------------------------------------------------------------------------
    def _stopping(self, state: BicycleState) -> tuple[float, float, float, float]:
        """(front bumper s, lateral, heading error, stopping point of the front corner) of a state."""
        params = self.world.config.ego
        route = self.world.ego_view.route
        fx, fy = front_bumper(state, params)
        s = route.s(fx, fy)
        error = heading_error(state.theta, route)
        # The front corner reaches (w/2)|sin e| past the bumper; straightening the heading moves the
        # bumper forward by axle_to_front (1 - cos e); the stop comes v^2 / (2 a_max) later at most.
        reach = params.width / 2 * abs(math.sin(error)) + params.axle_to_front * (1.0 - math.cos(error))
        return s, route.lateral(fx, fy), error, s + reach + state.v * state.v / (2.0 * params.a_max)

    def _check(self, state: BicycleState) -> tuple[list[str], bool]:
        """The checks `state` (the ego one step on) fails, and whether the junction check was undecided."""
        world, cfg = self.world, self.config
        params = world.config.ego
        atoms = world.atoms
        failed: list[str] = []
        undecided = False
        s, lateral, error, stop_at = self._stopping(state)
        in_junction = atoms["in_intersection"]
        if not world.highest_priority:
            if not in_junction and stop_at > -cfg.stop_margin:
                failed.append(STOP_LINE)
        elif not in_junction and not atoms["past_intersection"] and stop_at > 0.0:
            verdict = self._entry(state, s, atoms)
            if verdict is None:
                undecided = True
            elif not verdict:
                failed.append(JUNCTION)
        if self._ahead_fails(state, s, lateral, stop_at):
            failed.append(AHEAD)
        route = world.ego_view.route
        cx, cy = centre(state, params)
        lat_c = route.lateral(cx, cy)
        reach = params.length / 2 * abs(math.sin(error)) + params.width / 2 * abs(math.cos(error))
        drift = -state.v * math.sin(error) * cfg.lateral_horizon
        limit = route.half_width - cfg.lateral_margin
        if lat_c + reach + max(0.0, drift) > limit or lat_c - reach + min(0.0, drift) < -limit:
            failed.append(ROAD)
        return failed, undecided

    def _entry(self, state: BicycleState, s: float, atoms: dict[str, bool]) -> bool | None:
        """May the ego commit to crossing now? True, False, or None when only a lookahead can tell."""
        world, cfg = self.world, self.config
        params = world.config.ego
        if not atoms["intersection_is_clear"]:
            return False
        route = world.ego_view.route
        # Time for the rear bumper to leave the junction at full throttle (up to the speed limit).
        distance = max(0.0, route.junction_length + params.length - s)
        clear_time = _travel_time(distance, state.v, params.a_max, world.intersection.speed_limit)
        held = world.held
        decided: bool | None = True
        for view, flags in zip(world.npc_views, world.npc_flags, strict=True):
            if flags.in_intersection:
                return False
            if view.s > 0.0 or (view.vid in held and flags.stopped):
                continue  # past its junction, or standing held at its line while the ego has the way
            to_line = -view.s
            if _travel_time(to_line, view.speed, cfg.npc_accel, cfg.npc_max_speed) > clear_time:
                continue
            if view.speed * view.speed / (2.0 * cfg.npc_decel) >= to_line:
                return False  # it cannot stop before its line: it enters while the ego crosses
            decided = None
        return decided

    def _ahead_fails(self, state: BicycleState, s: float, lateral: float, stop_at: float) -> bool:
        world, cfg = self.world, self.config
        ego_view = world.ego_view
        route = ego_view.route
        corridor = world.config.ego.width + 0.3
        for view in world.npc_views:
            if view.route is not route:
                continue
            rear = view.s - view.length
            if rear < ego_view.s - 0.5 or rear - s > cfg.ahead_range:
                continue  # behind the ego (or beside it), or far ahead
            if abs(view.lateral - lateral) >= corridor and abs(view.lateral - ego_view.lateral) >= corridor:
                continue  # another lane, both now and after the step
            if stop_at + cfg.gap_margin > rear + view.speed * view.speed / (2.0 * cfg.npc_decel):
                return True
        return False

    # -- the SUMO lookahead ------------------------------------------------------------------
    def _lookahead_safe(self, a: float, rho: float) -> bool:
        """Applies the action on a snapshot, then crosses at full throttle (steering back to the lane
        centre) until the ego has left the junction: safe if the junction stayed clear while the ego
        was in it and nothing collided. The world is restored exactly afterwards."""
        world = self.world
        a_max = world.config.ego.a_max
        snap = world.snapshot()
        try:
            world.advance((a, rho))
            for _ in range(self.config.lookahead_steps):
                outcome = world.outcome
                if outcome in (Outcome.VIOLATION, Outcome.COLLISION, Outcome.OFF_ROAD):
                    return False
                atoms = world.atoms
                if atoms["in_intersection"] and not atoms["intersection_is_clear"]:
                    return False
                if outcome is not Outcome.RUNNING or atoms["past_intersection"]:
                    return True
                world.advance((a_max, self.fallback_action()[1]))
            return True
        finally:
            world.restore(snap)
            snap.release()


def _travel_time(distance: float, speed: float, accel: float, top: float) -> float:
    """Shortest time to cover `distance` from `speed`, accelerating at `accel` up to `top` [s]."""
    if distance <= 0.0:
        return 0.0
    speed = max(speed, 0.0)
    if speed >= top:
        return distance / max(speed, 1e-9)
    ramp_time = (top - speed) / accel
    ramp = speed * ramp_time + 0.5 * accel * ramp_time * ramp_time
    if ramp >= distance:
        return (-speed + math.sqrt(speed * speed + 2.0 * accel * distance)) / accel
    return ramp_time + (distance - ramp) / top
