"""The world's right of way at generated junctions comes from each junction type's rule: placed
scenes on real SUMO, one per rule (a red light and a green one, a priority-road car inside and
outside the critical gap, right before left, the all-way stop's turn order), and a signalised
junction's snapshots and seeds replaying the same, across a restore and in two fresh processes."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import libsumo
import pytest
from junction_scenes import AT_THE_LINE, WAIT, world_at

from wisemove_sumo.world import Outcome
from wisemove_sumo.world.junctions.network import read_junctions

pytestmark = pytest.mark.usefixtures("own_cache")


def test_a_red_light_makes_the_ego_stop_and_wait_and_the_green_lets_it_go(generated_nets):
    with world_at(generated_nets["grid-tls"], ("A1B1", "straight")) as world:
        link = next(
            k
            for k in read_junctions(world.config.net_file)["B1"].links
            if (k.from_lane, k.to_lane) == ("A1B1_0", "B1C1_0")
        )
        world.reset(seed=0, scenario={"ego": AT_THE_LINE, "npcs": []})
        seen = []
        while not world.highest_priority and world.outcome is Outcome.RUNNING:
            atoms = world.atoms
            seen.append(
                (
                    libsumo.trafficlight.getRedYellowGreenState(link.tls)[link.tls_index],
                    atoms["red_light"],
                    atoms["in_stop_region"],
                )
            )
            world.step(WAIT)
        signal = libsumo.trafficlight.getRedYellowGreenState(link.tls)[link.tls_index]
        assert len(seen) > 100 and set(seen) == {("r", True, False)}  # red: no way, and red's rule, not phi1's stop
        assert signal == "G" and not world.atoms["red_light"] and not world.atoms["in_stop_region"]  # green: the way


@pytest.mark.parametrize(("npc_s", "npc_speed", "has_way"), [(-30.0, 10.0, False), (-90.0, 0.0, True)])
def test_a_priority_road_car_within_the_gap_makes_the_stopped_ego_yield_and_one_beyond_it_not(
    generated_nets, npc_s, npc_speed, has_way
):
    with world_at(generated_nets["grid-two-way-stop"], ("A1B1", "straight")) as world:
        npc = {"route": "B0B1>B1B2", "lane": 0, "s": npc_s, "speed": npc_speed}
        world.reset(seed=0, scenario={"ego": AT_THE_LINE, "npcs": [npc]})
        world.step(WAIT)
        assert world.atoms["has_stopped_in_stop_region"] and world.highest_priority is has_way
        assert not world.held  # the priority road is never held


def test_right_before_left_the_ego_yields_to_the_car_at_its_right(generated_nets):
    with world_at(generated_nets["spider-right-before-left"], ("C1B1", "left")) as world:
        world.reset(seed=0, scenario={"ego": AT_THE_LINE, "npcs": []})
        world.step(WAIT)
        assert world.highest_priority  # nobody to yield to
        right = {"route": "B2B1>B1C1", "lane": 0, "s": -3.0, "speed": 0.0}
        left = {"route": "B5B1>B1C1", "lane": 0, "s": -3.0, "speed": 0.0}
        world.reset(seed=0, scenario={"ego": AT_THE_LINE, "npcs": [left]})
        world.step(WAIT)
        assert world.highest_priority  # the car at its left yields to it
        world.reset(seed=0, scenario={"ego": AT_THE_LINE, "npcs": [right]})
        world.step(WAIT)
        assert not world.highest_priority


def test_at_an_all_way_stop_the_first_to_stop_goes_first_and_the_world_holds_the_later_one(generated_nets):
    with world_at(generated_nets["grid-allway"], ("A1B1", "straight")) as world:
        later = {"route": "B0B1>B1B2", "lane": 0, "s": -40.0, "speed": 8.0}
        world.reset(seed=0, scenario={"ego": AT_THE_LINE, "npcs": [later]})
        world.step(WAIT)
        assert world.highest_priority
        for _ in range(150):
            world.step(WAIT)
        (npc,) = world.npc_views
        assert world.held == {"npc0"} and -5.0 <= npc.s <= 0.0 and npc.speed < 0.1  # held at its line
        first = {"route": "B0B1>B1B2", "lane": 0, "s": -3.0, "speed": 0.0}
        world.reset(seed=0, scenario={"ego": {**AT_THE_LINE, "speed": 3.0, "s": -8.0}, "npcs": [first]})
        world.step((-2.0, 0.0))
        assert not world.highest_priority  # the NPC stood at its line first


TRACE = """
import json, sys
import libsumo
from wisemove_sumo.world import World, WorldConfig

net, kind = sys.argv[1], sys.argv[2]
config = WorldConfig(net_file=net, junction="B1", ego_route=("A1B1", "straight"), npc_count=(3, 5), arrival_rate=300.0,
                     goal_distance=30.0)


def trace(world, steps):
    out = []
    for _ in range(steps):
        world.advance((-1.0, 0.0))
        out.append([libsumo.trafficlight.getRedYellowGreenState("B1"), world.highest_priority, sorted(world.held),
                    [(v.vid, v.s, v.speed) for v in world.npc_views]])
    return out


with World(config) as world:
    world.reset(seed=3)
    if kind == "episode":
        print(json.dumps(trace(world, 500)))
    else:  # restores of a snapshot taken 2 s before the first phase switch (45 s), the same actions after each
        trace(world, 430)
        snap = world.snapshot()
        runs = []
        for _ in range(2):
            world.restore(snap)
            runs.append(trace(world, 60))
        print(json.dumps([runs[0] == runs[1], runs[0][0][0] != runs[0][-1][0]]))
"""


def run_fresh(net, kind: str, cache) -> object:
    env = dict(os.environ, XDG_CACHE_HOME=str(cache))
    done = subprocess.run(
        [sys.executable, "-c", TRACE, str(net), kind], capture_output=True, text=True, env=env, check=True
    )
    return json.loads(done.stdout.strip().splitlines()[-1])


def test_a_signalised_junction_replays_the_same_across_a_restore_and_in_two_fresh_processes(generated_nets, tmp_path):
    net = generated_nets["grid-tls"]
    assert run_fresh(net, "restore", tmp_path / "cache") == [True, True]  # the signal switched within the runs
    first, second = (run_fresh(net, "episode", tmp_path / cache) for cache in ("one", "two"))
    assert first == second and len({step[0] for step in first}) > 1
