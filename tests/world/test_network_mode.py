"""The world in the whole-network mode on a generated city (real SUMO): it resets and steps, reads
exactly the vehicles near the ego that take a movement through the junction, the ego's atoms and
right of way come out at the junction's traffic light, and restores and fresh processes give the
same episode."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import libsumo
import pytest

from wisemove_sumo.benchmarks.world_network import generate_city
from wisemove_sumo.errors import NetworkFileError, ScenarioError
from wisemove_sumo.world.config import WorldConfig
from wisemove_sumo.world.movements import movements
from wisemove_sumo.world.path_from_net import read_net
from wisemove_sumo.world.scenarios import load_scenario
from wisemove_sumo.world.vehicles import EGO_ID
from wisemove_sumo.world.world import Outcome, World

JUNCTION, INCOMING, OUTGOING = "C2", "B2C2", "C2D2"
"""The 5 x 5 city's central junction (a traffic light: red for the ego's link from 0 to 45 s of its
90 s cycle, then green) and the ego's straight movement through it."""
START = {"ego": {"lane": 0, "s": -50.0, "speed": 6.0}}


@pytest.fixture(scope="module")
def city_files(tmp_path_factory):
    """A 5 x 5 grid of traffic lights with a trip every 0.5 s."""
    return generate_city(tmp_path_factory.mktemp("city"), size=5, period=0.5)


def city_config(net, routes) -> WorldConfig:
    return WorldConfig(
        net_file=net,
        background_routes=(routes,),
        junction=JUNCTION,
        ego_route=(INCOMING, OUTGOING),
        warm_up_begin=20.0,
        warm_up_vehicles=40,
        timeout=120.0,
    )


@pytest.fixture(scope="module")
def world(city_files):
    with World(city_config(*city_files)) as w:
        yield w


def to_the_line(world: World) -> tuple[float, float]:
    """Drives to a stop at the line, then goes when it has the way and the junction is clear (a
    deterministic test driver)."""
    ego = world.ego_view
    go = world.highest_priority and world.atoms["intersection_is_clear"]
    room = -2.0 - ego.s if not go and ego.s < 0.0 else math.inf
    for v in world.npc_views:  # the vehicles ahead in its lane, whatever their movement
        if v.route.incoming.edge == ego.route.incoming.edge and v.lane == ego.lane and v.s > ego.s:
            room = min(room, v.s - v.length - ego.s - 4.0)
    target = min(8.0, math.sqrt(2.0 * 1.0 * max(room, 0.0)))
    return max(-2.0, min(2.0, (target - world.ego.v) / 0.5)), 0.0


def trace(world: World, steps: int) -> list:
    out = []
    for _ in range(steps):
        if world.outcome is not Outcome.RUNNING:
            break
        world.advance(to_the_line(world))
        out.append(
            (
                world.ego.x,
                world.ego.y,
                sorted(world.atoms.items()),
                [(v.vid, v.x, v.y, v.speed) for v in world.npc_views],
                sorted(world.held),
            )
        )
    return out


def scan(world: World) -> set[str]:
    """Every vehicle within the radius of the ego whose route takes a movement through the junction,
    by scanning all of SUMO's vehicles (those within a millimetre of the radius left out)."""
    network = world.network
    assert network is not None
    ego = libsumo.vehicle.getPosition(EGO_ID)
    found = set()
    for vid in libsumo.vehicle.getIDList():
        distance = math.dist(libsumo.vehicle.getPosition(vid), ego)
        if vid == EGO_ID or distance > network.radius - 1e-3:
            continue
        route, index = libsumo.vehicle.getRouteID(vid), libsumo.vehicle.getRouteIndex(vid)
        if network.index.movement(route, index) is not None:
            found.add(vid)
    return found


def test_the_world_reads_exactly_the_nearby_vehicles_on_a_movement(world):
    world.reset(seed=0, scenario=START)
    network = world.network
    assert network is not None and not world.npc_profiles
    seen, leaders = set(), set()
    for _ in range(150):
        if world.outcome is not Outcome.RUNNING:
            break
        world.advance(to_the_line(world))
        views = {v.vid for v in world.npc_views}
        boundary = {
            v
            for v in views
            if math.dist(libsumo.vehicle.getPosition(v), (world.ego_view.x, world.ego_view.y)) > network.radius - 1e-3
        }
        assert views - boundary == scan(world)
        assert set(world.npc_states) == views
        for v in world.npc_views:
            assert (v.route.incoming.edge, v.route.outgoing.edge) in network.paths
            assert v.length == libsumo.vehicle.getLength(v.vid)
        seen |= views
        if world.leader is not None:
            leaders.add(world.leader.view.route.route_id)
    assert world.step_count > 60
    # the vehicle ahead in the ego's lane leads it, though it turns elsewhere
    assert leaders - {world.ego_view.route.route_id}
    assert len(seen) >= 5


def test_the_ego_waits_on_red_and_gets_the_way_on_green(world):
    world.reset(seed=1, scenario=START)
    (movement,) = (
        m
        for m in movements(read_net(str(world.config.net_file)), JUNCTION)
        if m.incoming == INCOMING and m.outgoing == OUTGOING
    )
    link = next(k for k in movement.links if k.from_lane == f"{INCOMING}_0")
    steps = []  # (the ego's signal, its right of way) each step
    while world.outcome is Outcome.RUNNING:
        world.advance(to_the_line(world))
        steps.append((libsumo.trafficlight.getRedYellowGreenState(link.tls)[link.tls_index], world.highest_priority))
    gained = next(i for i, (_, way) in enumerate(steps) if way)
    assert {letter for letter, _ in steps[:gained]} >= {"r"}  # it came on red and waited
    assert steps[gained][0] == "G"
    assert world.outcome is Outcome.SUCCESS, (world.outcome, world.violated_rule)


def test_a_restore_replays_the_same(world):
    world.reset(seed=2, scenario=START)
    trace(world, 30)
    snap = world.snapshot()
    runs = []
    for _ in range(2):
        world.restore(snap)
        runs.append(trace(world, 60))
    snap.release()
    assert len(runs[0]) > 20 and any(step[3] for step in runs[0])
    assert runs[0] == runs[1]


FRESH = f"""
import json, sys
from pathlib import Path
sys.path.insert(0, {str(Path(__file__).parent)!r})
from test_network_mode import city_config, trace, START
from wisemove_sumo.world.world import World
with World(city_config(Path(sys.argv[1]), Path(sys.argv[2]))) as world:
    world.reset(seed=3, scenario=START)
    print(json.dumps(trace(world, 80)))
"""


def test_two_fresh_processes_give_the_same_episode(city_files):
    command = [sys.executable, "-c", FRESH, *map(str, city_files)]
    runs = [subprocess.run(command, capture_output=True, text=True, check=True, timeout=300).stdout for _ in range(2)]
    episode = json.loads(runs[0].strip().splitlines()[-1])
    assert len(episode) > 50 and any(step[3] for step in episode)
    assert runs[0] == runs[1]


def test_a_scenario_file_names_the_background_routes_relative_to_itself(city_files, tmp_path):
    net, routes = city_files
    scenario = tmp_path / "city.json"
    relative = "../" * len(tmp_path.parts) + str(routes).lstrip("/")
    data = {
        "name": "city",
        "network": str(net),
        "junction": JUNCTION,
        "ego_route": [INCOMING, OUTGOING],
        "world": {"background_routes": [relative], "warm_up_vehicles": 40},
    }
    scenario.write_text(json.dumps(data))
    config = load_scenario(scenario).config
    assert config.background_routes == (routes.resolve(),)
    assert config.warm_up_vehicles == 40


def test_bad_whole_network_configs_are_named(city_files, tmp_path):
    net, routes = city_files
    with pytest.raises(NetworkFileError, match=r"missing\.rou\.xml"):
        World(WorldConfig(net_file=net, background_routes=(tmp_path / "missing.rou.xml",), junction=JUNCTION))
    with pytest.raises(ScenarioError, match="junction"):
        World(WorldConfig(net_file=net, background_routes=(routes,)))
