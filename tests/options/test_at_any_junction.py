"""The options with their general programmed rules (`backends.junction_rules`) at generated
junctions (`world.junction_suite`), on real SUMO: the lane's curve, a red line, a left turn behind
an oncoming foe, and lane changes that keep to the movement."""

from __future__ import annotations

import math

import libsumo
import numpy as np
import pytest

from wisemove_sumo.backends import GENERAL_POLICY, controller_for
from wisemove_sumo.backends.junction_rules import cruise_speed
from wisemove_sumo.backends.programmed import COMFORT_DECEL
from wisemove_sumo.options import ChangeLane, KeepLane, OptionExecution, Stop, Termination, Wait
from wisemove_sumo.options.change_lane import target_lane
from wisemove_sumo.world import World, WorldConfig
from wisemove_sumo.world.general_observer import GeneralObserver
from wisemove_sumo.world.geometry import distance_to_polyline
from wisemove_sumo.world.junction_suite import episode_scenario
from wisemove_sumo.world.plain_networks import build as build_plain_network

RIGHT_TURN = 34
"""Suite seed: a three-arm priority junction, the ego turning right on its one lane, with the way."""
RED_LIGHT = 29
"""Suite seed: a three-arm traffic light, the ego going straight on its one lane."""
LEFT_ACROSS = 35
"""Suite seed: a four-arm priority junction, the ego turning left (`m`) across the oncoming road."""
ONE_TURNING_LANE = 3
"""Suite seed: three incoming lanes, only the leftmost turns left, the ego's movement."""
TWO_STRAIGHT_LANES = 1
"""Suite seed: three incoming lanes, the two right ones go straight on, the ego's movement."""


def world_at(seed: int) -> World:
    return World(episode_scenario(seed).config)


def run(option, world: World, steps: int = 400) -> OptionExecution:
    controller = controller_for(option.name, GENERAL_POLICY)
    execution = OptionExecution(option, world)
    for _ in range(steps):
        if execution.act(controller.act(option.observe(world, execution), world)) is not None:
            break
    return execution


def test_keep_lane_follows_a_right_turn_on_its_lane_centre():
    """Driven through the turn, the centre of the ego's footprint stays within 0.4 m of its lane as SUMO draws
    it (incoming lane, the connection's internal lanes, outgoing lane), and it never leaves the road."""
    with world_at(RIGHT_TURN) as world:
        world.reset(seed=0, scenario={"ego": {"s": -40.0, "speed": 6.0}, "npcs": []})
        link = GeneralObserver(world).ego_link(world.ego_view)
        lane = [*libsumo.lane.getShape(link.from_lane), *link.shape, *libsumo.lane.getShape(link.to_lane)]
        controller = controller_for("KeepLane", GENERAL_POLICY)
        route = world.ego_view.route
        worst, crossed = 0.0, False
        for _ in range(150):
            world.step(world.config.ego.physical(controller.act(np.zeros(0), world)))
            view = world.ego_view
            worst = max(worst, distance_to_polyline(lane, view.cx, view.cy))
            crossed |= world.atoms["past_intersection"]
            assert not world.atoms["out_of_road"]
            if crossed and view.s > route.junction_length + 20.0:
                break
        assert crossed
        assert worst < 0.4, worst


def test_stop_halts_at_a_red_line_and_wait_holds_until_green():
    with world_at(RED_LIGHT) as world:
        world.reset(seed=0, scenario={"ego": {"s": -45.0, "speed": 9.0}, "npcs": []})
        link = GeneralObserver(world).ego_link(world.ego_view)
        state = list(libsumo.trafficlight.getRedYellowGreenState(link.tls))
        red = "".join("r" if i == link.tls_index else c for i, c in enumerate(state))
        libsumo.trafficlight.setRedYellowGreenState(link.tls, red)
        stop = run(Stop(), world)
        assert stop.termination is Termination.GOAL
        atoms = world.atoms
        assert atoms["has_stopped_in_stop_region"] and not atoms["highest_priority"]
        assert -5.0 <= world.ego_view.s < 0.0
        wait = Wait()
        assert wait.available(world)
        controller = controller_for("Wait", GENERAL_POLICY)
        execution = OptionExecution(wait, world)
        for _ in range(30):  # red: it holds
            libsumo.trafficlight.setRedYellowGreenState(link.tls, red)
            assert execution.act(controller.act(np.zeros(0), world)) is None
        assert world.atoms["stopped_now"] and world.atoms["before_intersection"]
        green = "".join("G" if i == link.tls_index else c for i, c in enumerate(red))
        for _ in range(200):
            libsumo.trafficlight.setRedYellowGreenState(link.tls, green)
            if execution.act(controller.act(np.zeros(0), world)) is not None:
                break
        assert execution.termination is Termination.GOAL
        assert world.violated_rule is None


def test_wait_turns_left_after_the_oncoming_foe_has_passed():
    with world_at(LEFT_ACROSS) as world:
        world.reset(seed=0, scenario={"ego": {"s": -1.5, "speed": 0.0}, "npcs": []})
        observer = GeneralObserver(world)
        ego = world.ego_view
        link = observer.ego_link(ego)
        areas = {area.foe: area for area in observer.junction.conflicts[link.index]}
        reverse = ego.route.heading + math.pi
        foe_route = next(
            route_id
            for route_id, path in world.intersection.routes.items()
            if abs((path.heading - reverse + math.pi) % (2 * math.pi) - math.pi) <= math.pi / 4
            and observer.arbiter.links[(route_id, world.intersection.route_lanes[route_id][0])] in link.response
            and observer.arbiter.links[(route_id, world.intersection.route_lanes[route_id][0])] in areas
        )
        foe_lane = world.intersection.route_lanes[foe_route][0]
        foe_area = areas[observer.arbiter.links[(foe_route, foe_lane)]]
        scenario = {
            "ego": {"s": -1.5, "speed": 0.0},
            "npcs": [{"route": foe_route, "lane": foe_lane, "s": -30.0, "speed": 10.0}],
        }
        world.reset(seed=0, scenario=scenario)
        world.step((-world.config.ego.a_max, 0.0))  # standing at the line: the stop is registered
        wait = Wait()
        assert wait.available(world) and not world.atoms["highest_priority"]
        controller = controller_for("Wait", GENERAL_POLICY)
        execution = OptionExecution(wait, world)
        entered_with_foe_at = None
        for _ in range(300):
            if execution.act(controller.act(np.zeros(0), world)) is not None:
                break
            if world.atoms["in_intersection"] and entered_with_foe_at is None:
                foe = next((v for v in world.npc_views if v.vid == "npc0"), None)
                entered_with_foe_at = math.inf if foe is None else foe.s
        assert execution.termination is Termination.GOAL
        assert entered_with_foe_at is not None and entered_with_foe_at > foe_area.foe_s


@pytest.mark.parametrize(
    ("seed", "lane", "expected"),
    [(ONE_TURNING_LANE, 2, None), (TWO_STRAIGHT_LANES, 0, 1), (TWO_STRAIGHT_LANES, 1, 0)],
)
def test_change_lane_goes_only_to_a_lane_that_continues_the_movement(seed, lane, expected):
    with world_at(seed) as world:
        world.reset(seed=0, scenario={"ego": {"s": -80.0, "speed": 8.0, "lane": lane}, "npcs": []})
        assert len(world.ego_view.route.lane_offsets) == 3
        assert target_lane(world, lane) == expected
        assert ChangeLane().available(world) is (expected is not None)
        assert KeepLane().available(world)


@pytest.fixture(scope="module")
def city_like(tmp_path_factory) -> dict[str, str]:
    """A bending 30 km/h crossing and a divided road's joined crossing (`world.plain_networks`)."""
    folder = tmp_path_factory.mktemp("plain")
    return {
        "bent": str(build_plain_network("bent-priority", folder)),
        "divided": str(build_plain_network("divided-priority", folder)),
    }


def test_keep_lane_keeps_to_a_slower_roads_limit(city_like, tmp_path, monkeypatch):
    """On a 30 km/h road the rules cruise at the same share of its limit as at 40 km/h, through a
    bending approach and the junction: never over the limit (the goal counts only at or below it),
    and started as fast as the scenario allows, no faster than the limit either."""
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    config = WorldConfig(net_file=city_like["bent"], junction="C", ego_route=("in0", "straight"), goal_distance=40.0)
    with World(config) as world:
        world.reset(seed=3, scenario={"ego": {"s": -60.0}, "npcs": []})
        limit = world.intersection.speed_limit
        assert limit == pytest.approx(8.33)
        controller = controller_for("KeepLane", GENERAL_POLICY)
        top = 0.0
        for _ in range(300):
            world.step(world.config.ego.physical(controller.act(np.zeros(0), world)))
            top = max(top, world.ego.v)
            assert not world.atoms["over_speed_limit"] and not world.atoms["out_of_road"]
            if world.atoms["in_goal_region"]:
                break
        assert world.atoms["in_goal_region"]
        assert top == pytest.approx(cruise_speed(limit), abs=0.3)


def test_the_curve_speed_inside_a_junction_holds_only_for_the_bends_ahead(city_like, tmp_path, monkeypatch):
    """A left turn across a divided road's joined crossing runs 35 m inside the junction, straight
    at first: the ego goes faster there than its tightest bend allows, and nowhere faster than
    braking at COMFORT_DECEL toward each bend still ahead allows."""
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    config = WorldConfig(
        net_file=city_like["divided"], junction="cluster_N_S", ego_route=("north_in", "left"), goal_distance=40.0
    )
    with World(config) as world:
        world.reset(seed=0, scenario={"ego": {"s": -3.0, "speed": 0.0}, "npcs": []})
        controller = controller_for("KeepLane", GENERAL_POLICY)
        _, lane = controller.link_lane(world)
        assert lane.bends, "the left turn bends"
        inside = []
        for _ in range(300):
            world.step(world.config.ego.physical(controller.act(np.zeros(0), world)))
            view = world.ego_view
            assert not world.atoms["out_of_road"]
            if 0.0 <= view.s <= view.route.junction_length:
                allowed = (
                    min(
                        math.sqrt(v * v + 2 * COMFORT_DECEL * max(0.0, s - view.s))
                        for s, v in lane.bends
                        if s > view.s - view.length
                    )
                    if any(s > view.s - view.length for s, _ in lane.bends)
                    else math.inf
                )
                inside.append((world.ego.v, allowed))
            if world.atoms["past_intersection"]:
                break
        assert world.atoms["past_intersection"]
        assert max(v for v, _ in inside) > lane.curve_speed + 1.0
        assert all(v <= allowed + 0.25 for v, allowed in inside), [(round(v, 2), round(a, 2)) for v, a in inside]
