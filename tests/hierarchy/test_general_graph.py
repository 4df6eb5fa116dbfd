"""The packaged `general-manual` graph: the manual graph's options with their rules for any junction,
on real SUMO at a generated junction."""

from __future__ import annotations

from wisemove_sumo.backends import GENERAL_POLICY
from wisemove_sumo.cli.graphs import graph_listing
from wisemove_sumo.evaluation import evaluate_full_trial
from wisemove_sumo.hierarchy.graph import load_graph
from wisemove_sumo.world.junction_suite import episode_scenario

ALLWAY_RIGHT = 19
"""Suite seed: a four-arm all-way stop, the ego turning right from the rightmost of three lanes."""


def test_the_general_graph_is_listed_and_drives_every_option_by_its_general_rule():
    assert "general-manual" in [row["name"] for row in graph_listing()]
    general, manual = load_graph("general-manual"), load_graph("manual")
    assert general.mode == "manual" and general.edges == manual.edges
    assert {node.policy for node in general.nodes.values()} == {GENERAL_POLICY}
    assert general.rules != manual.rules


def test_the_general_graph_turns_right_at_an_all_way_stop_where_the_manual_graph_leaves_the_road():
    """Both stop at the line and wait their turn; the straight-road rules then steer for the lane's
    offset at the stop line through the whole turn and leave the road, the general ones follow the turn."""
    config = episode_scenario(ALLWAY_RIGHT).config
    seeds = [2_000_000, 2_000_001]
    general = evaluate_full_trial("general-manual", "manual", seeds, scenario=config)
    manual = evaluate_full_trial("manual", "manual", seeds, scenario=config)
    assert [e["outcome"] for e in general] == ["success", "success"]
    assert [e["outcome"] for e in manual] == ["off_road", "off_road"]
    for episode in general:
        assert episode["timeline"][:2] in (["stop", "wait"], ["keep", "stop"])
        assert "wait" in episode["timeline"]


def test_the_general_rules_give_the_same_episode_again_with_the_same_controllers():
    """Their caches (the junction's observer, each link's lane) hold geometry only, no episode state:
    an episode run again by the same env and controllers, and by fresh ones, is the same."""
    config = episode_scenario(ALLWAY_RIGHT).config
    first, again = evaluate_full_trial("general-manual", "manual", [2_000_003, 2_000_003], scenario=config)
    fresh = evaluate_full_trial("general-manual", "manual", [2_000_003], scenario=config)[0]
    keys = ("outcome", "timeline", "time", "metrics")
    assert {k: first[k] for k in keys} == {k: again[k] for k in keys} == {k: fresh[k] for k in keys}
