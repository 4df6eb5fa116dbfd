"""The NPC bounds the critical gap and the shield assume come from the world's own config: for the
shipped scenarios they are the constants the two used to write down, and a placement beyond them is
refused."""

from __future__ import annotations

import pytest

from wisemove_sumo.errors import ScenarioError
from wisemove_sumo.world import SCENARIO_NAMES, DriverProfile, WorldConfig, load_scenario
from wisemove_sumo.world.intersection import load_intersection
from wisemove_sumo.world.traffic_bounds import traffic_bounds

RECKLESS_SHARE = {"mixed", "reckless", "rush"}
"""The scenarios whose reckless drivers draw their speedFactor up to 1.35 (the others' largest is 1.3)."""


@pytest.mark.parametrize("name", SCENARIO_NAMES)
def test_the_shipped_scenarios_bounds(name):
    config = load_scenario(name).config
    limit = load_intersection(config.net_file, config.route_file).speed_limit
    bounds = traffic_bounds(config, limit)
    # The critical gap's and the shield's former constants: 4 m/s^2, speedFactor 1.3, 11.11 m/s.
    assert (bounds.accel, bounds.speed_limit) == (4.0, 11.11)
    assert bounds.speed_factor == (1.35 if name in RECKLESS_SHARE else 1.3)


def test_a_faster_profile_raises_the_bounds_and_every_placeable_profile_counts():
    fast = WorldConfig(drivers=(DriverProfile(name="fast", vtype="aggressive", accel=(4.5, 5.0)),))
    assert traffic_bounds(fast, 11.11).accel == 5.0
    # A gentler mix still counts the standard profiles a placement may name (aggressive: 4 m/s^2).
    gentle = WorldConfig(drivers=(DriverProfile(name="cautious", vtype="cautious", accel=(1.5, 2.2)),))
    assert traffic_bounds(gentle, 11.11).accel == 4.0


def test_a_placement_beyond_the_bounds_is_refused(world):
    npc = {"route": "v", "lane": 0, "s": -40.0, "speed": 5.0, "accel": 5.0}
    with pytest.raises(ScenarioError, match=r"npc 0: accel 5.0 is above the largest .* \(4.0\)"):
        world.reset(seed=0, scenario={"ego": {"lane": 0, "s": -30.0, "speed": 5.0}, "npcs": [npc]})
    with pytest.raises(ScenarioError, match=r"speed_factor 1\.5 is above"):
        world.reset(seed=0, scenario={"npcs": [{**npc, "accel": 3.0, "speed_factor": 1.5}]})
