"""Traffic that keeps coming: arrivals at the drawn times, as NPCs like the others, reproducibly."""

from __future__ import annotations

import json
import math
import subprocess
import sys
import textwrap

import libsumo
import numpy as np
import pytest

from wisemove_sumo.world import ArrivalLane, Outcome, World, WorldConfig, load_scenario

RATE = 1800.0
"""One arrival every 2 s on average."""
ALONE = {"ego": {"lane": 0, "s": -60.0, "speed": 0.0}, "npcs": []}
"""Fully placed: the generator draws nothing, so the first draws are the arrival's."""


@pytest.fixture(scope="module")
def one_lane():
    with World(WorldConfig(arrivals=(ArrivalLane("v", 0, RATE),), name="one-lane")) as w:
        yield w


def test_an_arrival_enters_at_the_start_of_its_lane_at_the_drawn_time(one_lane):
    world = one_lane
    seed = 11
    rng = np.random.default_rng(seed)  # the world's formula, redone independently
    first = rng.exponential(3600.0 / RATE)
    style = [round(float(rng.uniform(*r)), 2) for r in ((1.05, 1.3), (0.5, 1.0), (2.5, 4.0))]
    due_step = math.ceil(first / world.config.dt - 1e-6)  # first step starting at or after the drawn time
    world.reset(seed=seed, scenario=ALONE)
    while world.step_count <= due_step:
        assert world.arrival_count == 0 and not world.npc_views
        world.step((0.0, 0.0))
    assert world.step_count == due_step + 1 and world.arrival_count == 1
    (view,) = world.npc_views
    frame = world.intersection.routes["v"]
    assert view.vid == "arr0" and view.lane == 0 and view.route is frame
    assert view.s == pytest.approx(frame.s_min + world.config.ego.length, abs=1e-6)
    assert view.speed == pytest.approx(world.config.arrival_speed)
    assert world.npc_profiles == {"arr0": "aggressive"}
    assert world.npc_states["arr0"].waited == -1
    # The drawn style (the speedFactor draw is consumed but, as for every NPC on SUMO 1.28, the
    # vType's 1.2 stays in force: the setTau that makes the vType singular resets the chosen factor).
    assert [libsumo.vehicle.getTau("arr0"), libsumo.vehicle.getAccel("arr0")] == pytest.approx(style[1:])


def test_arrivals_keep_coming_and_take_part_in_the_rules(one_lane):
    world = one_lane
    world.reset(seed=3, scenario=ALONE)
    for _ in range(400):
        world.step((0.0, 0.0))
    assert world.outcome is Outcome.RUNNING
    assert world.arrival_count >= 8  # about 22 expected in 40 s; a queue forms at the stop line
    assert all(vid.startswith("arr") for vid in world.npc_states)
    assert any(z.has_stopped_in_stop_region for z in world.npc_states.values())


def test_default_world_draws_no_arrival(world):
    world.reset(seed=0)
    for _ in range(20):
        if world.outcome is not Outcome.RUNNING:
            break
        world.step((0.0, 0.0))
    assert world.arrival_count == 0
    assert world.scenario_name == "paper"


def braking(world: World) -> tuple[float, float]:
    """Stop before the line and wait there: long episodes full of traffic."""
    return (-3.0 if world.ego.v > 0.5 else -0.5 * world.ego.v, 0.0)


def trace(world: World, steps: int) -> list:
    out = []
    for _ in range(steps):
        if world.outcome is not Outcome.RUNNING:
            break
        world.step(braking(world))
        out.append(
            (
                world.step_count,
                world.outcome.value,
                tuple((v.vid, v.x, v.y, v.speed) for v in world.npc_views),
                tuple(sorted(world.npc_profiles.items())),
                world.arrival_count,
                world.observation.tobytes(),
            )
        )
    return out


def test_a_restore_with_arrivals_replays_trajectories_and_arrival_ids():
    with World(load_scenario("rush").config) as world:
        world.reset(seed=5)
        trace(world, 60)
        assert world.outcome is Outcome.RUNNING
        snap = world.snapshot()
        world.restore(snap)
        first = trace(world, 150)
        world.restore(snap)
        second = trace(world, 150)
        snap.release()
    assert first == second
    assert first[-1][4] > first[0][4]  # arrivals happened after the snapshot
    ids = {vid for step in first for vid, *_ in step[2]}
    assert any(vid.startswith("arr") for vid in ids)


SCRIPT = textwrap.dedent(
    """
    import hashlib, json
    from wisemove_sumo.world import World, Outcome, load_scenario
    from tests.world.test_arrivals import trace
    with World(load_scenario("rush").config) as world:
        world.reset(seed=9)
        t = trace(world, 300)
    ids = sorted({vid for step in t for vid, *_ in step[2]})
    print(json.dumps([hashlib.sha256(repr(t).encode()).hexdigest(), ids, len(t)]))
    """
)


def test_a_seed_gives_the_same_rush_episode_in_two_fresh_processes():
    runs = [
        json.loads(subprocess.run([sys.executable, "-c", SCRIPT], capture_output=True, text=True, check=True).stdout)
        for _ in range(2)
    ]
    assert runs[0] == runs[1]
    assert any(vid.startswith("arr") for vid in runs[0][1])
