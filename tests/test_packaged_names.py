"""Packaged graphs, scenarios and models are found by name from any folder, as a wheel user names them.

Every test runs from an empty temporary folder (`monkeypatch.chdir`), so a path relative to the
checkout cannot stand in for the name.
"""

from __future__ import annotations

import json
from pathlib import Path

import gymnasium as gym
import pytest

from wisemove_sumo.backends import controller_for
from wisemove_sumo.backends.learned import LearnedController
from wisemove_sumo.errors import ConfigError, UnknownPackagedNameError, UnknownScenarioError
from wisemove_sumo.hierarchy import load_graph
from wisemove_sumo.resources import CONFIGS_DIR, GRAPHS, MODELS, MODELS_DIR, SCENARIOS, SCENARIOS_DIR
from wisemove_sumo.world import load_scenario


@pytest.fixture(autouse=True)
def empty_folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    return tmp_path


def test_the_packaged_names_are_the_shipped_files():
    assert GRAPHS.names() == ("default", "suite", "manual", "general", "general-manual")
    assert SCENARIOS.names()[:2] == ("paper", "dense") and "rush" in SCENARIOS.names()
    assert {"high_level", "options/Stop", "suite/high_level", "suite/options/Stop", "general/high_level"} <= set(
        MODELS.names()
    )
    assert len(MODELS.names()) == len(list(MODELS_DIR.rglob("*.zip")))


@pytest.mark.parametrize("name", ["suite", "suite.json", "configs/suite.json"])
def test_a_graph_by_any_of_its_names(name):
    assert GRAPHS.resolve(name) == CONFIGS_DIR / "suite.json"
    graph = load_graph(name)
    assert graph.source == CONFIGS_DIR / "suite.json"
    assert graph.high_level_policy is not None and "suite" in graph.high_level_policy


@pytest.mark.parametrize("name", ["rush", "rush.json", "configs/scenarios/rush.json", "scenarios/rush.json"])
def test_a_scenario_by_any_of_its_names(name):
    assert SCENARIOS.resolve(name) == SCENARIOS_DIR / "rush.json"
    assert load_scenario(name).name == "rush"


@pytest.mark.parametrize(
    "name", ["models/options/Stop.zip", "options/Stop.zip", "options/Stop", "suite/options/Stop.zip"]
)
def test_a_model_by_any_of_its_names(name):
    path = MODELS.resolve(name)
    assert path.is_file() and path.parent.name == "options" and path.name == "Stop.zip"
    assert isinstance(controller_for("Stop", name), LearnedController)


def test_a_path_is_read_when_no_packaged_name_matches(empty_folder):
    mine = empty_folder / "mine.json"
    mine.write_text(json.dumps({"name": "mine", "world": {"timeout": 20.0}}))
    assert load_scenario("mine.json").config.timeout == 20.0
    (empty_folder / "rush.json").write_text(json.dumps({"name": "mine"}))
    assert load_scenario("rush.json").name == "rush"  # the packaged name first
    assert load_scenario("./rush.json").name == "mine"  # ./ names the local file


def test_an_own_graph_extends_a_packaged_one_and_names_packaged_models(empty_folder):
    (empty_folder / "mine.json").write_text(
        json.dumps({"extends": "default", "shield": True, "nodes": {"stop": {"policy": "suite/options/Stop.zip"}}})
    )
    graph = load_graph("mine.json")
    assert graph.shield and graph.extends == (CONFIGS_DIR / "default.json",)
    assert graph.nodes["stop"].policy == str(MODELS_DIR / "suite" / "options" / "Stop.zip")
    assert Path(graph.nodes["keep"].policy).resolve() == (MODELS_DIR / "options" / "KeepLane.zip").resolve()


@pytest.mark.parametrize(
    ("kind", "name", "message"),
    [
        (
            GRAPHS,
            "suit",
            "Unknown graph 'suit': no packaged graph and no file of that name. Did you mean 'suite'? "
            "Packaged graphs: default, suite, manual, general, general-manual;",
        ),
        (GRAPHS, "mine/graph.json", "Graph file 'mine/graph.json' does not exist. Packaged graphs: default,"),
        (
            SCENARIOS,
            "rsuh",
            "Unknown scenario 'rsuh': no packaged scenario and no file of that name. Did you "
            "mean 'rush'? Packaged scenarios: paper, dense,",
        ),
        (
            MODELS,
            "options/Stp.zip",
            "Model file 'options/Stp.zip' does not exist. Did you mean 'options/Stop'? "
            "Packaged models: general/high_level, high_level, options/ChangeLane,",
        ),
    ],
)
def test_an_unknown_name_lists_the_packaged_ones(kind, name, message):
    with pytest.raises(UnknownPackagedNameError) as caught:
        kind.resolve(name)
    assert str(caught.value).startswith(message), caught.value
    assert "configs/" not in str(caught.value) and "models/" not in str(caught.value)


def test_a_folder_is_reported_as_a_folder(empty_folder):
    (empty_folder / "scenarios").mkdir()
    with pytest.raises(
        UnknownScenarioError,
        match=r"Scenario 'scenarios' is a folder, not a scenario file\. "
        r"Packaged scenarios: paper, dense",
    ):
        load_scenario("scenarios")


def test_a_graph_naming_a_missing_policy_says_how_to_get_one(empty_folder):
    (empty_folder / "mine.json").write_text(json.dumps({"extends": "default", "nodes": {"stop": {"policy": "x.zip"}}}))
    with pytest.raises(
        ConfigError,
        match=r"is no packaged model; train it \(`wisemove-sumo train low-level "
        r"--option Stop`\)",
    ) as caught:
        load_graph("mine.json")
    assert "scripts/" not in str(caught.value)


def test_high_level_env_takes_a_packaged_graph_and_a_scenario_by_name():
    env = gym.make("wisemove_sumo/HighLevel-v0", graph="manual", scenario="mixed")
    try:
        high = env.unwrapped
        assert high.graph.source == CONFIGS_DIR / "manual.json"
        assert high.world.scenario_name == "mixed" and len(high.world.config.drivers) > 1
        high.reset(seed=3)
        assert high.world.scenario_name == "mixed"
    finally:
        env.close()


def test_high_level_env_refuses_a_config_and_a_scenario_together():
    with pytest.raises(ConfigError, match="either config or scenario"):
        gym.make("wisemove_sumo/HighLevel-v0", graph="manual", config={"timeout": 10.0}, scenario="mixed")
