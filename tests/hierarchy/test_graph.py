"""Options graphs: the shipped ones load; every kind of invalid JSON is rejected by name."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import pytest

from wisemove_sumo.errors import ConfigError
from wisemove_sumo.hierarchy.graph import graph_from_mapping, graph_to_mapping, load_graph

ROOT = Path(__file__).resolve().parents[2]
MANUAL = json.loads((ROOT / "configs" / "manual.json").read_text())


def test_manual_graph_loads():
    graph = load_graph(ROOT / "configs" / "manual.json")
    assert graph.mode == "manual" and graph.start == "keep"
    assert graph.aliases == ("keep", "stop", "wait", "follow", "change")
    assert graph.rules["stop"][0].to == "wait"


def broken(change):
    data = copy.deepcopy(MANUAL)
    change(data)
    return data


@pytest.mark.parametrize(
    "change, message",
    [
        (
            lambda d: d["nodes"]["keep"].update(option="KeepLanes"),
            "node 'keep': unknown option 'KeepLanes'. Did you mean 'KeepLane'?",
        ),
        (lambda d: d["nodes"]["stop"].update(policy="models/nowhere.zip"), "node 'stop': policy file"),
        (lambda d: d["edges"]["keep"].append("fly"), "edge 'keep' -> 'fly' leads to nowhere"),
        (lambda d: d["edges"].update(ghost=["keep"]), "edges from 'ghost', which is not a node"),
        (
            lambda d: [d["edges"][k].remove("change") for k in d["edges"] if "change" in d["edges"][k]],
            "node 'change' cannot be reached from the start 'keep'",
        ),
        (lambda d: d.update(start="begin"), "start 'begin' is not a node"),
        (lambda d: d.update(mode="auto"), "mode must be one of ['rl', 'mcts', 'manual']"),
        (lambda d: d.update(modes="rl"), "unknown key 'modes'. Did you mean 'mode'?"),
        (lambda d: d["rules"]["stop"].append({"to": "change", "when": "true"}), "there is no edge 'stop' -> 'change'"),
        (
            lambda d: d["rules"]["keep"].append({"to": "keep", "when": "in_stop_regoin"}),
            "did you mean 'in_stop_region'",
        ),
        (lambda d: d["rules"]["keep"].append({"to": "keep", "when": "G veh_ahead"}), "must be propositional"),
        (lambda d: d["rules"]["keep"].append({"to": "keep", "when": "veh_ahead &&"}), "bad condition"),
        (lambda d: d.pop("rules"), "manual mode needs rules"),
        (lambda d: d.update(mode="rl", high_level_policy="models/missing.zip"), "high_level_policy"),
        (lambda d: d["nodes"]["stop"].update(hold="yes"), "node 'stop': hold must be true or false, got 'yes'"),
        (lambda d: d.update(description=["x"]), "description must be a string, got ['x']"),
        (
            lambda d: d.update(observation="generl"),
            "observation must be one of ['paper', 'general'], got 'generl'. Did you mean 'general'?",
        ),
        (
            lambda d: d["nodes"]["wait"].update(hold=True),
            "node 'wait': hold is true, but Wait has no programmed hold (options with one: ['Stop'])",
        ),
    ],
)
def test_invalid_graphs_are_rejected_naming_the_culprit(change, message):
    with pytest.raises(ConfigError) as err:
        graph_from_mapping(broken(change), base=ROOT / "configs")
    assert message in str(err.value)


def test_missing_and_malformed_files(tmp_path):
    with pytest.raises(ConfigError, match="does not exist"):
        load_graph(tmp_path / "none.json")
    (tmp_path / "bad.json").write_text("{")
    with pytest.raises(ConfigError, match="is not valid JSON"):
        load_graph(tmp_path / "bad.json")


def test_the_default_graph_names_the_shipped_models():
    graph = load_graph(ROOT / "configs" / "default.json")
    manifest = json.loads((ROOT / "models" / "MANIFEST.json").read_text())
    assert graph.mode == "rl" and Path(graph.high_level_policy).is_file()
    for node in graph.nodes.values():
        assert Path(node.policy).is_file() and f"options/{node.option}" in manifest
    assert "high_level" in manifest


def write(path: Path, data: dict) -> Path:
    path.write_text(json.dumps(data))
    return path


def test_a_graph_extending_another_keeps_its_edges_and_rules_and_changes_what_it_names(tmp_path):
    (tmp_path / "models").mkdir()
    (tmp_path / "models" / "Stop.zip").write_bytes(b"")
    child = write(
        tmp_path / "child.json",
        {
            "extends": str(ROOT / "configs" / "manual.json"),
            "nodes": {"stop": {"policy": "models/Stop.zip"}},
            "mcts": {"simulations": 7},
        },
    )
    graph, manual = load_graph(child), load_graph(ROOT / "configs" / "manual.json")
    assert graph.nodes["stop"].policy == str(tmp_path / "models" / "Stop.zip")  # relative to the child
    assert graph.nodes["stop"].option == "Stop" and graph.nodes["keep"] == manual.nodes["keep"]
    assert (graph.edges, graph.rules, graph.mode) == (manual.edges, manual.rules, manual.mode)
    assert graph.mcts == {"simulations": 7} and graph.source == child
    assert graph.extends == ((ROOT / "configs" / "manual.json").resolve(),)
    grandchild = write(tmp_path / "grandchild.json", {"extends": "child.json", "mode": "manual"})
    assert load_graph(grandchild).extends == (child.resolve(), (ROOT / "configs" / "manual.json").resolve())


@pytest.mark.parametrize(
    "files, message",
    [
        ({"a.json": {"extends": "b.json"}, "b.json": {"extends": "a.json"}}, "which extends it back"),
        ({"a.json": {"extends": "none.json"}}, "extends 'none.json', which is no file relative to"),
        ({"a.json": {"extends": 3}}, "extends must be the path of a graph file"),
        ({"a.json": {"extends": str(ROOT / "configs" / "manual.json"), "modes": "rl"}}, "unknown key 'modes'"),
        ({"a.json": {"extends": str(ROOT / "configs" / "manual.json"), "nodes": {"stop": 1}}}, "node 'stop'"),
    ],
)
def test_a_bad_extends_is_rejected_naming_the_file_and_the_fix(tmp_path, files, message):
    for name, data in files.items():
        write(tmp_path / name, data)
    with pytest.raises(ConfigError, match=message):
        load_graph(tmp_path / "a.json")


def test_the_suite_graph_is_the_default_graph_with_the_suite_trained_models():
    suite, default = load_graph(ROOT / "configs" / "suite.json"), load_graph(ROOT / "configs" / "default.json")
    manifest = json.loads((ROOT / "models" / "MANIFEST.json").read_text())
    for field in ("edges", "rules", "mode", "mcts", "start"):
        assert getattr(suite, field) == getattr(default, field)
    assert Path(suite.high_level_policy).resolve() == (ROOT / "models" / "suite" / "high_level.zip").resolve()
    assert "suite/high_level" in manifest and Path(suite.high_level_policy).is_file()
    for alias, node in suite.nodes.items():
        assert node.option == default.nodes[alias].option and node.policy != default.nodes[alias].policy
        assert Path(node.policy).is_file() and f"suite/options/{node.option}" in manifest
    assert [alias for alias, node in suite.nodes.items() if node.hold] == ["stop"]  # the creeping suite Stop's
    assert not any(node.hold for node in default.nodes.values())  # the paper's set runs as it did


def test_a_graph_read_back_from_its_mapping_is_the_same_graph():
    suite = load_graph(ROOT / "configs" / "suite.json")
    again = graph_from_mapping(graph_to_mapping(suite))
    assert again.nodes == suite.nodes and again.edges == suite.edges and again.rules == suite.rules


def test_every_shipped_graph_says_what_it_is_and_keeps_it_through_its_mapping():
    descriptions = {name: load_graph(name).description for name in ("default", "suite", "manual")}
    assert all(descriptions.values()) and len(set(descriptions.values())) == 3
    suite = load_graph("suite")
    assert graph_from_mapping(graph_to_mapping(suite)).description == suite.description
