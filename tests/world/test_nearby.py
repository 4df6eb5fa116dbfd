"""The whole-network mode on a generated city (real SUMO): the context subscription returns exactly
the vehicles within the radius of the ego, as SUMO's own getters report them, follows the ego,
comes back after a restore, and the same moves give the same neighbours."""

from __future__ import annotations

import itertools
import math
import subprocess
import sys

import libsumo
import pytest

from wisemove_sumo.benchmarks.world_network import generate_city
from wisemove_sumo.errors import ConfigError, MovementError, NetworkFileError, ScenarioError
from wisemove_sumo.world.nearby import Nearby, meeting_radius
from wisemove_sumo.world.whole_network import EGO_ID, NetworkWarmUp, WholeNetwork

RADIUS = 80.0
"""Small enough that vehicles enter and leave it as the ego drives 100 m."""
SPEED = 8.0


@pytest.fixture(scope="module")
def city_files(tmp_path_factory):
    """A 5 x 5 grid of traffic lights with a trip every 0.5 s."""
    return generate_city(tmp_path_factory.mktemp("city"), size=5, period=0.5)


@pytest.fixture(scope="module")
def city(city_files):
    net, routes = city_files
    whole = WholeNetwork(net, [routes], "C2", "straight", warm_up=NetworkWarmUp(begin=60.0, vehicles=40), radius=RADIUS)
    yield whole
    whole.close()


def drive(city: WholeNetwork, steps: int, start: float = -60.0) -> list[list]:
    """The ego driven along its lane 0 at SPEED from `start` on its path; the neighbours of each step."""
    path, offset = city.ego_path, city.ego_path.lane_offsets[0]
    s, seen = start, []
    for _ in range(steps):
        s += SPEED * city.dt
        x, y = path.point(s, offset)
        seen.append(city.step(x, y, path.heading_at(s)))
    return seen


def brute_force(radius: float) -> set[str]:
    """Every vehicle but the ego whose position is within `radius` of the ego's, by scanning them all."""
    ego = libsumo.vehicle.getPosition(EGO_ID)
    return {
        v
        for v in libsumo.vehicle.getIDList()
        if v != EGO_ID and math.dist(libsumo.vehicle.getPosition(v), ego) <= radius
    }


def test_the_subscription_holds_exactly_the_vehicles_within_the_radius_and_follows_the_ego(city):
    city.reset(-60.0, 0, SPEED)
    path, offset = city.ego_path, city.ego_path.lane_offsets[0]
    s, sets, ego_positions = -60.0, [], []
    vehicle = libsumo.vehicle
    for _ in range(120):
        s += SPEED * city.dt
        x, y = path.point(s, offset)
        neighbours = city.step(x, y, path.heading_at(s))
        ids = [n.vid for n in neighbours]
        assert set(ids) == brute_force(RADIUS)
        assert ids == sorted(ids)  # SUMO's order: by id as strings
        ego_positions.append(vehicle.getPosition(EGO_ID))
        for n in neighbours:
            assert (n.x, n.y) == vehicle.getPosition(n.vid)
            assert n.heading == math.radians(vehicle.getAngle(n.vid))
            assert (n.speed, n.accel) == (vehicle.getSpeed(n.vid), vehicle.getAcceleration(n.vid))
            assert (n.length, n.width) == (vehicle.getLength(n.vid), vehicle.getWidth(n.vid))
            assert (n.lane, n.route, n.route_index) == (
                vehicle.getLaneID(n.vid),
                vehicle.getRouteID(n.vid),
                vehicle.getRouteIndex(n.vid),
            )
        sets.append(set(ids))
    assert math.dist(ego_positions[0], ego_positions[-1]) == pytest.approx(SPEED * city.dt * 119, abs=1e-6)
    assert any(sets[i] - sets[i - 1] for i in range(1, len(sets)))  # vehicles came into reach
    assert any(sets[i - 1] - sets[i] for i in range(1, len(sets)))  # and left it
    assert max(len(x) for x in sets) > 0


def test_each_neighbour_on_a_movement_through_the_junction_is_on_its_route_before_leaving_it(city):
    city.reset(-60.0, 0, SPEED)
    found = 0
    for neighbours in drive(city, 60):
        for n in neighbours:
            movement = city.index.movement(n.route, n.route_index)
            edges = libsumo.route.getEdges(n.route)
            if movement is None:
                ahead = edges[max(n.route_index - 1, 0) :]
                assert not any(pair in city.index.movements for pair in itertools.pairwise(ahead))
                continue
            found += 1
            at = edges.index(movement[0], max(n.route_index - 1, 0))
            assert edges[at + 1] == movement[1] and n.route_index <= at + 1
    assert found > 0


def test_a_restore_brings_the_subscription_back_and_two_restores_continue_alike(city, tmp_path):
    city.reset(-60.0, 0, SPEED)
    drive(city, 20)
    state = tmp_path / "state.xml"
    city.save(state)
    runs = []
    for _ in range(2):
        city.load(state)
        seen = drive(city, 30, start=-60.0 + 20 * SPEED * city.dt)
        assert set(n.vid for n in seen[-1]) == brute_force(RADIUS)
        runs.append(seen)
    assert runs[0] == runs[1]
    assert any(runs[0])


def test_the_same_moves_from_a_reset_give_the_same_neighbours(city):
    runs = []
    for _ in range(2):
        city.reset(-60.0, 0, SPEED)
        runs.append(drive(city, 50))
        city.load(city.session.baseline)  # the warmed-up city, without the ego
        assert EGO_ID not in libsumo.vehicle.getIDList()
    assert runs[0] == runs[1]
    assert sum(len(x) for x in runs[0]) > 0


FRESH = """
import sys
from wisemove_sumo.world.whole_network import NetworkWarmUp, WholeNetwork
city = WholeNetwork(sys.argv[1], [sys.argv[2]], "C2", "straight", warm_up=NetworkWarmUp(begin=60.0, vehicles=40),
                    radius=float(sys.argv[3]))
city.reset(-60.0, 0, 8.0)
path, offset, s = city.ego_path, city.ego_path.lane_offsets[0], -60.0
for _ in range(50):
    s += 0.8
    x, y = path.point(s, offset)
    print(repr(city.step(x, y, path.heading_at(s))))
"""


def test_two_fresh_processes_see_the_same_neighbours(city_files):
    net, routes = city_files
    command = [sys.executable, "-c", FRESH, str(net), str(routes), repr(RADIUS)]
    runs = [subprocess.run(command, capture_output=True, text=True, check=True).stdout for _ in range(2)]
    assert runs[0] == runs[1]
    assert runs[0].count("Neighbour(") > 50


def test_the_default_radius_is_what_the_ego_can_meet_within_the_horizon(city_files):
    assert meeting_radius(7.1, 13.89, 13.89 * 1.3, 20.0) == pytest.approx(7.1 * 13.89 * 2.3 + 20.0)
    with pytest.raises(ConfigError, match="horizon"):
        meeting_radius(-1.0, 10.0, 10.0, 0.0)
    with pytest.raises(ConfigError, match="radius"):
        Nearby(EGO_ID, 0.0)


def test_bad_input_gets_an_error_that_names_it(city_files, tmp_path):
    net, routes = city_files
    with pytest.raises(NetworkFileError, match=r"missing\.rou\.xml"):
        WholeNetwork(net, [tmp_path / "missing.rou.xml"], "C2", "straight")
    with pytest.raises(MovementError, match="Z9"):
        WholeNetwork(net, [routes], "Z9", "straight")
    with pytest.raises(ScenarioError, match="never had 100000 vehicles"):
        WholeNetwork(net, [routes], "C2", "straight", warm_up=NetworkWarmUp(vehicles=100_000, limit=30.0))
    with pytest.raises(ConfigError, match="begin"):
        NetworkWarmUp(begin=10.0, limit=5.0)
