"""A scenario names its network, junction and the ego's movement; the goal is a distance along the
ego's outgoing edge. On the packaged all-way stop, whose two routes cross at "C"."""

from __future__ import annotations

import json
import shutil

import pytest

from wisemove_sumo.errors import ConfigError, MovementError, NetworkShapeError
from wisemove_sumo.resources import NET_FILE, ROUTE_FILE
from wisemove_sumo.world import Outcome, World, WorldConfig, load_scenario

GO = (2.0, 0.0)
"""Full throttle straight on: from rest in its stop region the ego crosses the empty junction and
drives on to its goal."""
AT_THE_LINE = {"ego": {"lane": 0, "s": -2.0, "speed": 0.0}, "npcs": []}


def drive_to_the_end(world: World) -> None:
    while world.outcome is Outcome.RUNNING:
        world.step(GO if world.ego.v < 10.0 else (0.0, 0.0))


def test_the_ego_drives_the_movement_its_scenario_names(tmp_path):
    path = tmp_path / "north.json"
    path.write_text(
        json.dumps({"name": "north", "network": "intersection", "junction": "C", "ego_route": ["N2C", "straight"]})
    )
    config = load_scenario(path).config
    assert (config.junction, config.ego_route) == ("C", ("N2C", "straight"))
    with World(config) as world:
        assert world.intersection.ego_route == "v"
        world.reset(seed=0, scenario=AT_THE_LINE)
        assert world.ego_view.route.route_id == "v" and world.ego_view.y > 0  # north of the junction
        drive_to_the_end(world)
        assert world.outcome is Outcome.SUCCESS
        # the goal line of the southbound road: 56.5 m along C2S, which starts at y = -3.5
        assert world.ego_view.y < -60.0 < world.ego_view.y + world.config.dt * world.ego.v + 1e-9


@pytest.mark.parametrize("goal", [10.0, 56.5])
def test_the_goal_is_a_distance_along_the_outgoing_edge(goal):
    with World(WorldConfig(goal_distance=goal)) as world:
        world.reset(seed=0, scenario=AT_THE_LINE)
        drive_to_the_end(world)
        assert world.outcome is Outcome.SUCCESS
        line = 3.5 + goal  # C2E starts at x = 3.5
        assert world.ego_view.x > line >= world.ego_view.x - world.config.dt * world.ego.v - 1e-9


def test_a_network_file_a_scenario_names_is_relative_to_its_folder(tmp_path):
    (tmp_path / "nets").mkdir()
    shutil.copy(NET_FILE, tmp_path / "nets" / "mine.net.xml")
    shutil.copy(ROUTE_FILE, tmp_path / "nets" / "mine.rou.xml")
    path = tmp_path / "mine.json"
    path.write_text(
        json.dumps(
            {
                "name": "mine",
                "network": "nets/mine.net.xml",
                "ego_route": ["W2C", "C2E"],
                "world": {"route_file": "nets/mine.rou.xml"},
            }
        )
    )
    config = load_scenario(path).config
    assert config.net_file == tmp_path / "nets" / "mine.net.xml"
    with World(config) as world:
        assert (world.intersection.junction_id, world.intersection.ego_route) == ("C", "h")


@pytest.mark.parametrize(
    ("scenario", "error", "message"),
    [
        (
            {"ego_route": "straight"},
            MovementError,
            r"Turning straight at junction 'C' is 2 movements \(\['N2C', 'C2S'\] .*\['W2C', 'C2E'\] .*\); give the "
            r"ego's route as \[incoming edge, 'straight'\] or \[incoming edge, outgoing edge\]\.",
        ),
        ({"ego_route": ["W2C", "left"]}, MovementError, r"Turning left from 'W2C' at junction 'C' is no movement"),
        ({"ego_route": "strait"}, ConfigError, r"unknown turn 'strait'\. Did you mean 'straight'\?"),
        ({"ego_route": ["W2C"]}, ConfigError, r"ego_route must be \[incoming edge, outgoing edge\]"),
        ({"junction": "X"}, MovementError, r"Junction 'X' is not in the network\. Its junctions: C, E, N, S, W\."),
        (
            {"junction": "C", "world": {"junction": "C"}},
            ConfigError,
            r"both junction 'C' and world\.junction are given",
        ),
        (
            {"world": {"goal_distance": 80.0}},
            NetworkShapeError,
            r"a goal 80\.0 m along edge 'C2E' does not fit; choose a distance in \[0, 71\.50\] m",
        ),
    ],
)
def test_a_movement_or_junction_that_is_not_there_is_named_with_the_fix(tmp_path, scenario, error, message):
    path = tmp_path / "bad.json"
    path.write_text(json.dumps({"name": "bad", **scenario}))
    with pytest.raises(error, match=message):
        World(load_scenario(path).config).close()
