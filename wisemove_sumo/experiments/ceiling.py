"""The gap rule's ceiling at a two-way stop: in how many episodes a gap comes in time at all.

At a two-way stop the ego may enter only when no priority-road vehicle can be in the junction
within CRITICAL_GAP (`predicates.priority_road_clear`), and the priority road does not wait for it.
In dense traffic some episodes have no such moment between the earliest the ego could stand at its
line and the latest it could go and still reach the goal before the timeout: there no controller
that keeps the rule succeeds, however good. The stress table's cells of a two-way stop are read
against this ceiling.

The probe: an ego that drives to its stop region as fast as the bicycle model allows (full
throttle, then braking at a_max to stand PROBE_STOP_S before the line, or PROBE_MIN_GAP behind the
vehicle ahead), stands there, and looks for the first step with the priority road clear. Its
latest go is the timeout less the fastest run from standing at the line to the goal. The bound
is generous on purpose: it ignores that the ego must also be first in line among the stop road's
vehicles and that the junction must be empty, and an episode that ended before the probe found a
gap (it hit a vehicle ahead that braked harder than it could) counts as feasible ("undecided").

The priority road's traffic is the same whatever a rule-keeping ego does before it enters: its
drivers do not stop for the ego's sign, and an ego standing at its line is the same to them
whenever it got there. Not quite the same: the world holds the other stop-road lane's NPCs while
the ego is first in line, and those NPCs' own crossings can slow priority drivers. The probe does
what a good controller does there (it is at its line as early as possible).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from pathlib import Path

from wisemove_sumo.errors import ScenarioError
from wisemove_sumo.metrics import rate
from wisemove_sumo.provenance import made_by, stamp, write_atomic, write_json
from wisemove_sumo.world import Outcome, World, WorldConfig
from wisemove_sumo.world.intersection import load_intersection
from wisemove_sumo.world.predicates import STOP_REGION_LENGTH, STOPPED_SPEED, priority_road_clear
from wisemove_sumo.world.scenarios import Scenario, load_scenario

PROBE_STOP_S = -1.0
"""Where the probe stands: its front bumper 1 m before the line, inside the 5 m stop region with
room for braking in steps of dt."""
PROBE_MIN_GAP = 2.0
"""The probe's gap to a vehicle ahead that it stops behind [m]."""


def fastest_to_goal(config: WorldConfig) -> float:
    """Seconds from standing with the front bumper at the stop line to the goal, at full throttle up
    to just under the speed limit (the goal counts only within the limit), with no other traffic."""
    empty = dataclasses.replace(config, arrivals=(), timeout=1e4)
    with World(empty) as world:
        world.reset(seed=0, scenario={"ego": {"lane": 0, "s": 0.0, "speed": 0.0}, "npcs": []})
        top = world.intersection.speed_limit - 0.1
        a_max = world.config.ego.a_max
        while world.outcome is Outcome.RUNNING:
            world.step((min(a_max, (top - world.ego.v) / world.config.dt), 0.0))
        if world.outcome is not Outcome.SUCCESS:
            raise ScenarioError(f"the ego cannot reach the goal from its stop line in an empty world ({world.outcome})")
        return world.time


def probe_acceleration(world: World) -> float:
    """The probe's acceleration: to its stand as fast as it can, then standing."""
    a_max, dt = world.config.ego.a_max, world.config.dt
    ego, v = world.ego_view, world.ego.v
    target = PROBE_STOP_S
    leader = world.leader
    if leader is not None:
        target = min(target, ego.s + leader.gap - PROBE_MIN_GAP)
    left = target - ego.s
    if left <= 0.05:
        return -a_max
    need = v * v / (2.0 * left)  # the constant braking that stands exactly at the target
    if need >= 0.9 * a_max:
        return -min(a_max, need)
    return min(a_max, (world.intersection.speed_limit - 0.2 - v) / dt)


def probe_episode(world: World, seed: int, latest_go: float) -> dict:
    """One episode's probe: the ego's start (s, speed), when it stood in its stop region and when the
    priority road was first clear after that (None: not before `latest_go`)."""
    world.reset(seed=seed)
    start = (round(world.ego_view.s, 3), round(world.ego.v, 3))
    stood = gap = None
    while world.outcome is Outcome.RUNNING and world.time <= latest_go + 1e-9:
        if stood is None and world.ego.v <= STOPPED_SPEED and world.ego_view.s >= -STOP_REGION_LENGTH:
            stood = world.time
        if stood is not None and priority_road_clear(world.npc_views, world.traffic):
            gap = world.time
            break
        world.step((probe_acceleration(world), 0.0))
    undecided = gap is None and world.outcome is not Outcome.RUNNING  # it ended early (a crash)
    return {
        "seed": seed,
        "start": start,
        "stood": stood,
        "gap": gap,
        "feasible": gap is not None or undecided,
        "undecided": undecided,
    }


def has_priority_road(config: WorldConfig) -> bool:
    routes = load_intersection(config.net_file, config.route_file).routes
    return any(not route.must_stop for route in routes.values())


def two_way_stop(scenario: str) -> Scenario:
    """The scenario, loaded, if its junction has a priority road.

    Raises:
        ScenarioError: it has none (an all-way stop: its ego never waits for a gap, so there is no
            ceiling to measure).
    """
    loaded = load_scenario(scenario)
    if not has_priority_road(loaded.config):
        raise ScenarioError(
            f"scenario {loaded.name!r} has no priority road (an all-way stop), so the ego never waits for a "
            "gap; give a two-way stop's scenario (e.g. two-way-stop-dense)"
        )
    return loaded


def gap_ceiling(
    scenario: str, first_seed: int, episodes: int, on_episode: Callable[[dict], None] | None = None
) -> dict:
    """The ceiling of one two-way stop scenario (`two_way_stop`) on seeds first_seed.. first_seed + episodes - 1."""
    loaded = two_way_stop(scenario)
    config = loaded.config
    latest_go = config.timeout - fastest_to_goal(config)
    probes = []
    with World(config) as world:
        for seed in range(first_seed, first_seed + episodes):
            probes.append(probe_episode(world, seed, latest_go))
            if on_episode is not None:
                on_episode(probes[-1])
    feasible = sum(p["feasible"] for p in probes)
    return {
        "scenario": loaded.name,
        "seeds": [first_seed, first_seed + episodes - 1],
        "latest_go": round(latest_go, 3),
        "ceiling": rate(feasible, episodes),
        "no_gap": [p["seed"] for p in probes if not p["feasible"]],
        "undecided": [p["seed"] for p in probes if p["undecided"]],
        "probes": probes,
    }


def run_ceilings(
    scenarios: Sequence[str],
    first_seeds: Sequence[int],
    episodes: int,
    on_episode: Callable[[dict], None] | None = None,
) -> dict:
    """Every scenario's ceiling on every seed range."""
    return {
        "cells": [gap_ceiling(s, first, episodes, on_episode) for s in scenarios for first in first_seeds],
        "provenance": stamp(),
    }


def markdown(table: dict) -> str:
    lines = [
        "# The gap rule's ceiling at the two-way stop",
        "",
        "The % of episodes in which a priority-road gap comes at all between the earliest moment the ego "
        "could stand at its line and the latest it could go and still reach the goal (the timeout less the "
        "fastest run from the line): no controller that keeps the gap rule succeeds in the others. Wilson "
        "95 % intervals. A generous bound (`wisemove_sumo.experiments.ceiling` says why).",
        "",
        "| scenario | seeds | latest go [s] | ceiling % | episodes without a gap | probe undecided |",
        "|---|---|---|---|---|---|",
    ]
    for c in table["cells"]:
        r = c["ceiling"]
        no_gap = ", ".join(f"{s:,}" for s in c["no_gap"]) or "none"
        lines.append(
            f"| {c['scenario']} | {c['seeds'][0]:,}-{c['seeds'][1]:,} | {c['latest_go']:.1f} "
            f"| {r['rate']:.1f} [{r['low']:.1f}, {r['high']:.1f}] | {len(c['no_gap'])}: {no_gap} "
            f"| {len(c['undecided'])} |"
        )
    p = table["provenance"]
    lines += ["", f"Made by {made_by(p)} on {p['created']}."]
    return "\n".join(lines) + "\n"


def write_ceilings(table: dict, results: Path) -> tuple[Path, Path]:
    """Writes results/ceiling.{json,md}, atomically."""
    return write_json(results / "ceiling.json", table), write_atomic(results / "ceiling.md", markdown(table))
