"""The two-way stop on real SUMO: the ego at its stop sign waits for a gap on the priority road, whose
vehicles never stop for it; the scenarios and the env run on its network.

libsumo runs one network per process and the session's `world` fixture holds the all-way stop, so
the placed episodes run in one child process (as test_world's determinism check does) and come back
as JSON facts.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
import textwrap

import pytest

from wisemove_sumo.resources import NET_FILE, ROUTE_FILE, TWO_WAY_STOP_NET_FILE
from wisemove_sumo.world import DriverProfile, WorldConfig
from wisemove_sumo.world.intersection import ALLWAY_STOP, TWO_WAY_STOP, load_intersection
from wisemove_sumo.world.predicates import CRITICAL_GAP, Flags, first_in_line, priority_road_clear
from wisemove_sumo.world.right_of_way import npcs_to_hold
from wisemove_sumo.world.traffic_bounds import TrafficBounds, traffic_bounds
from wisemove_sumo.world.vehicles import DiscreteState, make_view

SCRIPT = textwrap.dedent(
    """
    import json
    import gymnasium as gym
    import wisemove_sumo  # noqa: F401 (registers the ids)
    from wisemove_sumo.world import Outcome, World, load_scenario

    AT_LINE = {"lane": 0, "s": -1.0, "speed": 0.0}  # stopped in its stop region from the first step
    PLACED = {
        "arriving": [{"route": "v", "lane": 0, "s": -40.0, "speed": 8.0}],
        "standing_near": [{"route": "v", "lane": 1, "s": -2.0, "speed": 0.0}],
        "two_in_a_row": [
            {"route": "v", "lane": 0, "s": -20.0, "speed": 8.0},
            {"route": "v", "lane": 1, "s": -60.0, "speed": 8.0},
        ],
        "leaving": [{"route": "v", "lane": 0, "s": 13.0, "speed": 8.0}],
        "stop_road_after_the_ego": [
            {"route": "h", "lane": 1, "s": -30.0, "speed": 8.0},
            {"route": "v", "lane": 0, "s": -60.0, "speed": 8.0},
        ],
    }

    def run(world, npcs, steps=120, ego=AT_LINE):
        world.reset(seed=0, scenario={"ego": ego, "npcs": npcs})
        facts = {"priority": [], "npc_min_speed": {}, "npc_entered_at": {}, "npc_left_at": {}, "held": 0, "ego_s": []}
        facts["held_ids"], facts["stopped_in_region"] = [], {}
        for _ in range(steps):
            world.step((0.0, 0.0))
            facts["priority"].append(world.highest_priority)
            facts["ego_s"].append(world.ego_view.s)
            facts["held"] += len(world.held)
            facts["held_ids"] = sorted(set(facts["held_ids"]) | world.held)
            present = {v.vid for v in world.npc_views}
            for v, f in zip(world.npc_views, world.npc_flags):
                facts["npc_min_speed"][v.vid] = min(facts["npc_min_speed"].get(v.vid, 99.0), v.speed)
                stopped = facts["stopped_in_region"].get(v.vid, 0) + (f.in_stop_region and f.stopped)
                facts["stopped_in_region"][v.vid] = stopped
                if f.in_intersection:
                    facts["npc_entered_at"].setdefault(v.vid, world.step_count)
                elif v.vid in facts["npc_entered_at"]:
                    facts["npc_left_at"].setdefault(v.vid, world.step_count)
            for vid in facts["npc_entered_at"]:
                if vid not in present:
                    facts["npc_left_at"].setdefault(vid, world.step_count)
        facts["outcome"] = world.outcome.value
        return facts

    scenario = load_scenario("two-way-stop")
    out = {"network": scenario.network, "net_file": str(scenario.config.net_file)}
    with World(scenario.config) as world:
        out["junction_type"] = world.intersection.junction_type
        out["runs"] = {name: run(world, npcs) for name, npcs in PLACED.items()}
        far = {"lane": 0, "s": -60.0, "speed": 0.0}
        out["runs"]["stop_road_alone"] = run(world, [{"route": "h", "lane": 1, "s": -30.0, "speed": 8.0}], ego=far)
    env = gym.make("wisemove_sumo/Intersection-v0", scenario="two-way-stop-dense")
    env.reset(seed=3)
    env.step(env.action_space.sample() * 0)
    world = env.unwrapped.world
    out["env"] = {"scenario": world.scenario_name, "junction_type": world.intersection.junction_type}
    env.close()
    print(json.dumps(out))
    """
)


@pytest.fixture(scope="module")
def two_way():
    """The facts of the placed two-way-stop episodes (one child process for the module)."""
    done = subprocess.run([sys.executable, "-c", SCRIPT], capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout.strip().splitlines()[-1])


def test_the_scenario_selects_the_two_way_network_and_the_env_runs_on_it(two_way):
    assert two_way["network"] == "two-way-stop" and two_way["net_file"] == str(TWO_WAY_STOP_NET_FILE)
    assert two_way["junction_type"] == TWO_WAY_STOP
    assert two_way["env"] == {"scenario": "two-way-stop-dense", "junction_type": TWO_WAY_STOP}


def test_the_ego_yields_to_a_priority_road_vehicle_arriving_within_the_gap(two_way):
    run = two_way["runs"]["arriving"]
    # No right of way while it approaches and crosses; the way comes in the step its footprint leaves
    # the junction (its time to arrival is then unbounded). priority[i] is step i + 1.
    assert run["priority"].index(True) == run["npc_left_at"]["npc0"] - 1
    assert run["outcome"] == "running"


def test_a_priority_road_vehicle_drives_through_while_the_ego_waits_at_its_line(two_way):
    for name in ("arriving", "two_in_a_row"):
        run = two_way["runs"][name]
        assert all(s == pytest.approx(run["ego_s"][0]) for s in run["ego_s"])  # the ego stood at its line
        assert run["held"] == 0  # the world never holds a priority-road NPC
        for vid, entered in run["npc_entered_at"].items():
            assert run["npc_min_speed"][vid] > 7.0, vid  # it never stopped for the ego's stop sign
            assert vid in run["npc_left_at"] and entered < run["npc_left_at"][vid]


def test_a_standing_priority_road_vehicle_near_the_junction_is_within_the_gap(two_way):
    run = two_way["runs"]["standing_near"]
    assert run["held"] == 0 and run["npc_entered_at"]["npc0"] > 0  # it starts and crosses: nobody holds it
    assert run["priority"].index(True) == run["npc_left_at"]["npc0"] - 1  # within the gap until it is through


def test_the_gap_counts_every_priority_road_vehicle_not_only_the_nearest(two_way):
    run = two_way["runs"]["two_in_a_row"]
    first_out, second_out = run["npc_left_at"]["npc0"], run["npc_left_at"]["npc1"]
    assert first_out < second_out  # the second one is within the gap when the first is through
    assert run["priority"].index(True) == second_out - 1


def test_the_ego_has_the_way_at_once_when_the_priority_road_vehicle_is_leaving(two_way):
    assert two_way["runs"]["leaving"]["priority"][0]


def test_a_stop_road_npc_coming_after_the_ego_is_held_while_the_ego_waits_for_its_gap(two_way):
    run = two_way["runs"]["stop_road_after_the_ego"]
    assert run["held_ids"] == ["npc0"]  # the stop-road NPC, never the priority-road one
    assert "npc0" not in run["npc_entered_at"]  # it does not go before the ego (which never goes here)
    assert "npc1" in run["npc_left_at"]  # the priority-road NPC drives through


def test_a_stop_road_npc_alone_keeps_sumos_stop_sign(two_way):
    run = two_way["runs"]["stop_road_alone"]
    assert run["stopped_in_region"]["npc0"] > 0 and run["held"] == 0  # SUMO stops it at its line by itself
    assert "npc0" in run["npc_entered_at"]  # then lets it cross: nobody is on the priority road


# -- the rule on synthetic views (no SUMO) ------------------------------------------------------
TWO_WAY = load_intersection(TWO_WAY_STOP_NET_FILE, ROUTE_FILE)
ALLWAY = load_intersection(NET_FILE, ROUTE_FILE)
EGO_STATE = DiscreteState(True, True, 10)
EGO_FLAGS = Flags(in_stop_region=True, in_intersection=False, halting=True, stopped=True)
FAR = Flags(in_stop_region=False, in_intersection=False, halting=False, stopped=False)
ROLLING = Flags(in_stop_region=True, in_intersection=False, halting=False, stopped=False)


def crossing(intersection, s: float, speed: float, vid: str = "npc"):
    """A vehicle on route v (south along x = -1.75), front bumper `s` past its stop line."""
    return make_view(vid, intersection.routes["v"], -1.75, 3.5 - s, math.pi, speed, 0.0, 4.5, 1.8)


def priority(intersection, others, states=None, flags=None, bounds: TrafficBounds | None = None) -> bool:
    """The right of way the world gives a stopped ego that has waited 10 steps (before its latch)."""
    states = states or [DiscreteState()] * len(others)
    flags = flags or [FAR] * len(others)
    bounds = bounds or traffic_bounds(WorldConfig(), intersection.speed_limit)
    return first_in_line(EGO_STATE, EGO_FLAGS, others, states, flags) and priority_road_clear(others, bounds)


def test_the_networks_are_read_as_all_way_and_two_way_stops():
    assert ALLWAY.junction_type == ALLWAY_STOP
    assert all(frame.must_stop for frame in ALLWAY.routes.values())
    assert TWO_WAY.junction_type == TWO_WAY_STOP
    assert TWO_WAY.routes["h"].must_stop and not TWO_WAY.routes["v"].must_stop


def test_the_gap_is_the_critical_time_to_arrival():
    fast = traffic_bounds(WorldConfig(), TWO_WAY.speed_limit).top_speed + 1.0  # faster than the top: it keeps its speed
    assert not priority(TWO_WAY, [crossing(TWO_WAY, -fast * (CRITICAL_GAP - 0.1), fast)])
    assert priority(TWO_WAY, [crossing(TWO_WAY, -fast * (CRITICAL_GAP + 0.1), fast)])


def test_the_same_vehicle_is_ordered_by_waiting_at_the_all_way_stop_and_by_its_gap_at_the_two_way_stop():
    rolling_in = [DiscreteState(True, False, -1)], [ROLLING]
    assert priority(ALLWAY, [crossing(ALLWAY, -1.0, 2.0)], *rolling_in)  # it has not waited: the ego goes first
    assert not priority(TWO_WAY, [crossing(TWO_WAY, -1.0, 2.0)], *rolling_in)  # in the junction in 0.4 s
    waited_as_long = [DiscreteState(True, True, 10)], [EGO_FLAGS]
    assert not priority(ALLWAY, [crossing(ALLWAY, -1.0, 0.0)], *waited_as_long)


def test_the_stop_road_is_first_come_at_the_two_way_stop():
    beside = make_view("beside", TWO_WAY.routes["h"], -4.5, 1.75, math.pi / 2, 0.0, 0.0, 4.5, 1.8)
    waiting = Flags(in_stop_region=True, in_intersection=False, halting=True, stopped=True)
    assert not priority(TWO_WAY, [beside], [DiscreteState(True, True, 10)], [waiting])
    assert priority(TWO_WAY, [beside], [DiscreteState(True, True, 9)], [waiting])


def test_priority_road_vehicles_are_never_held_and_stop_road_ones_are():
    ego = make_view("ego", TWO_WAY.routes["h"], -4.0, -1.75, math.pi / 2, 0.0, 0.0, 4.5, 1.8)
    beside = make_view("beside", TWO_WAY.routes["h"], -4.5, 1.75, math.pi / 2, 0.0, 0.0, 4.5, 1.8)
    waiting = Flags(in_stop_region=True, in_intersection=False, halting=True, stopped=True)
    has_way = {"highest_priority": True, "in_intersection": False, "past_intersection": False}
    others = [crossing(TWO_WAY, -1.0, 0.0, "major"), beside]
    assert npcs_to_hold(ego, has_way, others, [waiting, waiting], True) == {"beside"}
    waits_for_a_gap = {**has_way, "highest_priority": False}  # first in line, the priority road busy
    assert npcs_to_hold(ego, waits_for_a_gap, others, [waiting, waiting], True) == {"beside"}
    assert npcs_to_hold(ego, waits_for_a_gap, others, [waiting, waiting], False) == frozenset()


def test_faster_drivers_make_the_gap_more_careful():
    """The gap's arrival time assumes the world's largest NPC acceleration: where the shipped
    profiles' (4 m/s^2) just lets the ego go, a world whose drivers may accelerate at 5 m/s^2 makes
    it wait."""
    shipped = traffic_bounds(WorldConfig(), TWO_WAY.speed_limit)
    faster = traffic_bounds(WorldConfig(drivers=(DriverProfile(accel=(4.5, 5.0)),)), TWO_WAY.speed_limit)
    assert (shipped.accel, faster.accel) == (4.0, 5.0) and faster.top_speed == shipped.top_speed
    speed, s = 5.0, -120.0
    while priority(TWO_WAY, [crossing(TWO_WAY, s + 0.5, speed)], bounds=shipped):
        s += 0.5  # the nearest start (to 0.5 m) from which the shipped bounds still give the way
    assert s > -100.0 and priority(TWO_WAY, [crossing(TWO_WAY, s, speed)], bounds=shipped)
    assert not priority(TWO_WAY, [crossing(TWO_WAY, s, speed)], bounds=faster)
