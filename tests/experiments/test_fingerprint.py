"""The setup digest names stored experiments: it must change with anything their results depend on."""

from __future__ import annotations

import json
from pathlib import Path

from wisemove_sumo.experiments.fingerprint import setup_digest

ROOT = Path(__file__).resolve().parents[2]


def test_the_digest_follows_the_graph_and_every_file_it_extends(tmp_path):
    base = json.loads((ROOT / "configs" / "manual.json").read_text())
    (tmp_path / "base.json").write_text(json.dumps(base))
    (tmp_path / "child.json").write_text(json.dumps({"extends": "base.json"}))
    child = str(tmp_path / "child.json")
    before = setup_digest(child, high_level=False, shield=False)
    assert setup_digest(child, high_level=False, shield=False) == before
    assert setup_digest(child, high_level=False, shield=True) != before
    base["rules"]["keep"].insert(0, {"to": "stop", "when": "veh_ahead"})
    (tmp_path / "base.json").write_text(json.dumps(base))  # the child's own file is unchanged
    assert setup_digest(child, high_level=False, shield=False) != before


def test_a_graph_by_name_has_its_file_s_digest_and_a_description_counts_for_nothing(tmp_path):
    manual = ROOT / "configs" / "manual.json"
    assert setup_digest("manual", high_level=False, shield=False) == setup_digest(
        str(manual), high_level=False, shield=False
    )
    data = json.loads(manual.read_text())
    (tmp_path / "mine.json").write_text(json.dumps({**data, "description": "another sentence"}))
    assert setup_digest(str(tmp_path / "mine.json"), high_level=False, shield=False) == setup_digest(
        str(manual), high_level=False, shield=False
    )


def test_a_shield_digest_follows_the_top_speed_the_shield_assumes_in_the_world():
    """The shields assume the NPCs' top speed is `npc_max_speed` or the world's, whichever is higher
    (`shield.assumed_top_speed`): a world whose drivers stay below it shares the digest of the
    paper's, one whose drivers may go faster has its own, for both kinds of shield."""
    from wisemove_sumo.world.traffic_bounds import TrafficBounds

    slower = TrafficBounds(accel=4.0, speed_factor=1.2, speed_limit=11.11)
    faster = TrafficBounds(accel=4.0, speed_factor=1.35, speed_limit=11.11)
    for kind in ("ours", "rss"):
        paper = setup_digest("manual", high_level=False, shield=kind)
        assert setup_digest("manual", high_level=False, shield=kind, traffic=slower) == paper
        assert setup_digest("manual", high_level=False, shield=kind, traffic=faster) != paper
    assert setup_digest("manual", high_level=False, shield=False, traffic=faster) == setup_digest(
        "manual", high_level=False, shield=False
    )


def test_the_traffic_bounds_read_from_a_scenario_s_files_are_its_world_s():
    """`scenario_traffic` reads without SUMO what `World.traffic` is, for every packaged scenario."""
    from wisemove_sumo.experiments.fingerprint import scenario_traffic
    from wisemove_sumo.world import World
    from wisemove_sumo.world.scenarios import load_scenario, scenario_names

    for name in scenario_names():
        with World(load_scenario(name).config) as world:
            assert scenario_traffic(name) == world.traffic, name
