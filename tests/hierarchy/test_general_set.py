"""The packaged `general` graph: general-manual's options chosen by the DQN trained on generated
junctions, reading the junction-general observation; on real SUMO at a generated junction and on `paper`."""

from __future__ import annotations

import pytest

from wisemove_sumo.backends import GENERAL_POLICY
from wisemove_sumo.evaluation import evaluate_full_trial
from wisemove_sumo.hierarchy.graph import load_graph
from wisemove_sumo.world.junction_suite import episode_scenario

HELD_OUT = 2003
"""A held-out suite seed (2000-2059): the set never trained there."""


def test_the_general_graph_is_the_general_manual_graph_with_a_dqn_reading_the_general_observation():
    general, manual = load_graph("general"), load_graph("general-manual")
    assert (general.mode, general.observation) == ("rl", "general")
    assert general.edges == manual.edges and general.nodes == manual.nodes
    assert {node.policy for node in general.nodes.values()} == {GENERAL_POLICY}
    assert general.high_level_policy is not None and general.high_level_policy.endswith("general/high_level.zip")
    assert load_graph("default").observation == load_graph("suite").observation == "paper"


@pytest.mark.parametrize("scenario", ["paper", "generated"])
def test_the_general_set_drives_an_episode_the_same_twice(scenario):
    config = episode_scenario(HELD_OUT).config if scenario == "generated" else "paper"
    first, again = evaluate_full_trial("general", "rl", [2_000_000, 2_000_000], scenario=config)
    keys = ("outcome", "timeline", "time", "metrics")
    assert {k: first[k] for k in keys} == {k: again[k] for k in keys}
    assert first["outcome"] in ("success", "violation", "collision", "off_road", "timeout")
    assert first["decisions"] >= 2 and first["timeline"][0] in load_graph("general").aliases
