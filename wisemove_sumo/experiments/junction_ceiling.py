"""The junction benchmark's ceiling: in how many of a movement's episodes a rule-keeping ego can go in time at all.

At a junction where the ego must wait (a red light, a stop sign, a foe with priority within the
critical gap, the all-way stop's turn) some episodes give it the way too late, or never, to reach
the goal before the timeout: there no controller that keeps the rules succeeds. The benchmark's
success is read against this ceiling, as the stress table's is at the two-way stop
(`experiments.ceiling`).

The probe drives to its stop line as fast as the bicycle model allows, keeping its lane (full
throttle, then braking at a_max to stand `ceiling.PROBE_STOP_S` before the line, or
`ceiling.PROBE_MIN_GAP` behind the vehicle ahead: `ceiling.probe_acceleration`), stands there,
and looks for the first step at which the junction's rule gives it the way (the world's
`highest_priority` atom: at any junction but the packaged ones the rule's `may_go`, gained at the
line). Its latest go is the timeout less `fastest_run`, a lower bound on the time from standing at
the line to the goal: full throttle to the speed limit along the path, no curve slowing it. The
bound is generous: it does not ask that the junction be clear of vehicles without priority, and an
episode that ended before the probe got the way (it was hit) counts as feasible ("undecided"). It
rests on the traffic with priority being the same whatever a rule-keeping ego does before it
enters (signal programs run on their own clocks; priority drivers do not wait for a yielding car).
"""

from __future__ import annotations

import math
from collections.abc import Callable

from wisemove_sumo.experiments.ceiling import probe_acceleration
from wisemove_sumo.world import Outcome, World, WorldConfig
from wisemove_sumo.world.lane_keeping import lane_centre, steering_rate
from wisemove_sumo.world.predicates import STOP_REGION_LENGTH, STOPPED_SPEED

PROBE_VERSION = 1
"""Bumped when the probe's behaviour changes, so stored probes of an older one never mix in."""


def fastest_run(distance: float, a_max: float, top: float) -> float:
    """Seconds to cover `distance` metres from standstill at `a_max` up to `top`, then at `top`."""
    to_top = top * top / (2.0 * a_max)
    if distance <= to_top:
        return math.sqrt(2.0 * distance / a_max)
    return top / a_max + (distance - to_top) / top


def latest_go(world: World) -> float:
    """The latest time the ego may leave its stop line and still reach the goal before the timeout:
    `fastest_run` over the path from the line to the goal line, up to the network's speed limit
    (above it the ego is speeding, `over_speed_limit`)."""
    cfg = world.config
    route = world.ego_view.route
    return cfg.timeout - fastest_run(route.goal_line, cfg.ego.a_max, world.intersection.speed_limit)


def probe_episode(world: World, seed: int) -> dict:
    """One episode's probe: the ego's start (s, speed), when it stood in its stop region and when the
    rule first gave it the way (None: not before `latest_go`)."""
    world.reset(seed=seed)
    start = (round(world.ego_view.s, 3), round(world.ego.v, 3))
    last = latest_go(world)
    stood = way = None
    while world.outcome is Outcome.RUNNING and world.time <= last + 1e-9:
        if stood is None and world.ego.v <= STOPPED_SPEED and world.ego_view.s >= -STOP_REGION_LENGTH:
            stood = world.time
        if world.atoms["highest_priority"]:
            way = world.time
            break
        world.step((probe_acceleration(world), steering_rate(world, lane_centre(world))))
    undecided = way is None and world.outcome is not Outcome.RUNNING
    return {
        "seed": seed,
        "start": start,
        "stood": stood,
        "way": way,
        "latest_go": round(last, 3),
        "feasible": way is not None or undecided,
        "undecided": undecided,
        "outcome": "feasible" if way is not None or undecided else "no way in time",
    }


def probe_seeds(config: WorldConfig, seeds: list[int], on_probe: Callable[[dict], None] | None = None) -> list[dict]:
    """The probe on each seed of one world, `on_probe` called with each as it ends."""
    probes = []
    with World(config) as world:
        for seed in seeds:
            probes.append(probe_episode(world, seed))
            if on_probe is not None:
                on_probe(probes[-1])
    return probes
