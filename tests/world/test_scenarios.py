"""The scenario suite: every shipped file loads and runs, `paper` is the defaults, bad files are named."""

from __future__ import annotations

import dataclasses
import json

import pytest

from wisemove_sumo.errors import ConfigError, NetworkFileError, UnknownScenarioError
from wisemove_sumo.resources import NET_FILE, TWO_WAY_STOP_NET_FILE
from wisemove_sumo.world import SCENARIO_NAMES, Outcome, World, WorldConfig, load_scenario, scenario_names
from wisemove_sumo.world.scenarios import Scenario, network_names, scenario_config

ALLWAY_SCENARIOS = [n for n in SCENARIO_NAMES if load_scenario(n).config.net_file == NET_FILE]
"""The scenarios on the session world's network (test_two_way_stop runs the others in a child process)."""


def test_the_suite_ships_its_scenarios_in_order_of_difficulty():
    assert scenario_names()[: len(SCENARIO_NAMES)] == SCENARIO_NAMES
    assert SCENARIO_NAMES[0] == "paper" and len(SCENARIO_NAMES) >= 4


def test_paper_is_exactly_the_default_world():
    """The default world on its own resolves the junction and the ego's route the paper's file names."""
    scenario = load_scenario("paper")
    assert scenario.name == "paper" and scenario.description
    assert (scenario.network, scenario.junction, scenario.ego_route) == ("intersection", "C", ("W2C", "C2E"))
    assert dataclasses.replace(scenario.config, junction="", ego_route=()) == WorldConfig()
    with World(scenario.config) as named, World() as default:
        for world in (named, default):
            assert (world.intersection.junction_id, world.intersection.ego_route) == ("C", "h")
        assert named.intersection.routes == default.intersection.routes


@pytest.mark.parametrize("name", ALLWAY_SCENARIOS)
def test_every_shipped_scenario_loads_and_runs_an_episode(name):
    scenario = load_scenario(name)
    assert scenario.config.name == name
    with World(scenario.config) as world:
        assert world.scenario_name == name
        world.reset(seed=1)
        while world.outcome is Outcome.RUNNING:
            world.step((-3.0 if world.ego.v > 0.5 else 0.0, 0.0))
        assert world.outcome is not Outcome.SUMO_ERROR
        if scenario.config.arrivals:
            assert world.arrival_count > 0
        else:
            assert world.arrival_count == 0


def test_a_scenario_loads_from_a_path_and_as_given(tmp_path):
    path = tmp_path / "mine.json"
    path.write_text(json.dumps({"name": "mine", "world": {"timeout": 20.0}}))
    scenario = load_scenario(path)
    assert scenario.name == "mine" and scenario.config.timeout == 20.0 and scenario.config.name == "mine"
    assert load_scenario(str(path)) == scenario
    assert load_scenario(scenario) is scenario


def test_a_bad_name_lists_the_known_ones_with_the_close_match():
    with pytest.raises(
        UnknownScenarioError,
        match=r"'rsuh': no packaged scenario and no file of that name\. Did you mean 'rush'\? "
        r"Packaged scenarios: paper, dense",
    ):
        load_scenario("rsuh")


@pytest.mark.parametrize(
    ("world", "message"),
    [
        ({"npc_cont": [1, 2]}, r"mine\.json\.world: unknown key 'npc_cont'\. Did you mean 'npc_count'\?"),
        (
            {"drivers": [{"name": "x", "vtyp": "aggressive"}]},
            r"mine\.json\.world\.drivers\[0\]: unknown key 'vtyp'\. Did you mean 'vtype'\?",
        ),
        (
            {"arrivals": [{"route": "h", "lane": 0, "rat": 100}]},
            r"unknown key 'rat'\. Did you mean 'rate'\?",
        ),
        (
            {"arrivals": [{"route": "h", "lane": 0, "rate": -1}]},
            r"mine\.json: ArrivalLane h/0: rate must be >= 0 veh/h",
        ),
        ({"npc_count": [3, 1]}, r"mine\.json: WorldConfig\.npc_count must be 0 <= low <= high"),
        (
            {"drivers": [{"name": "x", "share": 0.0}]},
            r"mine\.json: WorldConfig\.drivers: the shares must add up to 1, got x 0 \(sum 0\)",
        ),
        (
            {"drivers": [{"name": "a", "share": 0.6}, {"name": "b", "vtype": "cautious", "share": 0.3}]},
            r"mine\.json: WorldConfig\.drivers: the shares must add up to 1, got a 0\.6, b 0\.3 \(sum 0\.9\)",
        ),
    ],
)
def test_a_bad_scenario_file_is_named_with_the_fix(tmp_path, world, message):
    path = tmp_path / "mine.json"
    path.write_text(json.dumps({"name": "mine", "world": world}))
    with pytest.raises(ConfigError, match=message):
        load_scenario(path)


def test_a_misspelt_top_level_key_and_a_missing_file_are_named(tmp_path):
    path = tmp_path / "mine.json"
    path.write_text(json.dumps({"name": "mine", "descripton": "x"}))
    with pytest.raises(ConfigError, match=r"unknown key 'descripton'\. Did you mean 'description'\?"):
        load_scenario(path)
    with pytest.raises(ConfigError, match=r"does not exist"):
        load_scenario(tmp_path / "nope.json")


def test_the_two_way_stop_scenarios_name_their_network_and_keep_the_rest_of_their_all_way_twins():
    assert set(network_names()) == {"intersection", "two-way-stop"}
    assert set(SCENARIO_NAMES) - set(ALLWAY_SCENARIOS) == {"two-way-stop", "two-way-stop-dense"}
    for name, twin in (("two-way-stop", "paper"), ("two-way-stop-dense", "dense")):
        scenario = load_scenario(name)
        assert scenario.network == "two-way-stop" and scenario.config.net_file == TWO_WAY_STOP_NET_FILE
        assert scenario.config == dataclasses.replace(
            load_scenario(twin).config, net_file=TWO_WAY_STOP_NET_FILE, name=name
        )


@pytest.mark.parametrize(
    ("top", "error", "message"),
    [
        (
            {"network": "two-way-stp"},
            NetworkFileError,
            r"mine\.json: network file '.*two-way-stp\.net\.xml' does not exist\. Did you mean 'two-way-stop'\? "
            r"Packaged networks: intersection, two-way-stop; name one as the scenario's `network`",
        ),
        ({"netwrok": "two-way-stop"}, ConfigError, r"unknown key 'netwrok'\. Did you mean 'network'\?"),
        (
            {"network": "two-way-stop", "world": {"net_file": "x.net.xml"}},
            ConfigError,
            r"both network 'two-way-stop' and world\.net_file are given",
        ),
        ({"world": {"net_file": "gone.net.xml"}}, NetworkFileError, r"network file '.*gone\.net\.xml' does not exist"),
    ],
)
def test_a_bad_network_is_named_with_the_fix(tmp_path, top, error, message):
    path = tmp_path / "mine.json"
    path.write_text(json.dumps({"name": "mine", **top}))
    with pytest.raises(error, match=message):
        load_scenario(path)


def test_arrivals_off_the_network_and_missing_vtypes_are_refused():
    from wisemove_sumo.world import ArrivalLane, DriverProfile

    with pytest.raises(ConfigError, match=r"unknown route 'x'"):
        World(WorldConfig(arrivals=(ArrivalLane("x", 0, 100.0),)))
    with pytest.raises(ConfigError, match=r"has lanes \[0, 1\], not 2"):
        World(WorldConfig(arrivals=(ArrivalLane("h", 2, 100.0),)))
    with pytest.raises(ConfigError, match=r"vType 'nope' is not in"):
        World(WorldConfig(drivers=(DriverProfile(vtype="nope"),)))


def test_config_and_scenario_together_are_refused():
    assert scenario_config(None, None) is None
    assert scenario_config(None, "dense").name == "dense"
    assert isinstance(load_scenario("dense"), Scenario)
    with pytest.raises(ConfigError, match="either config or scenario"):
        scenario_config(WorldConfig(), "dense")


def test_a_refused_insertion_says_where_why_and_which_field_to_change(caplog):
    """Seed 14 of `rush` draws npc 8 15.4 m ahead of a cautious npc 5 (1.9 s headway), closer than
    SUMO lets it insert, and npc 9 behind it in insertion order in the same lane."""
    with World(load_scenario("rush").config) as world, caplog.at_level("WARNING", logger="wisemove_sumo"):
        world.reset(seed=14)
    (message,) = [r.getMessage() for r in caplog.records if "refused" in r.getMessage()]
    assert message.startswith(
        "SUMO refused to insert npc 8 (route v lane 0, 52.1 m past the stop line at 7.5 m/s; 15.4 m ahead of "
        "npc 5 at 7.6 m/s with a 1.9 s headway), npc 9 (route v lane 0, 75.1 m past the stop line at 7.7 m/s; "
        "after npc 8 was refused in its lane;"
    ), message
    assert "in the scenario 'rush'; the episode runs without them" in message
    assert "`npc_gap`, `npc_headway`" in message and "`npc_count`" in message
