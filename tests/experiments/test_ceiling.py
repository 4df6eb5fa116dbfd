"""The gap rule's ceiling, on real SUMO: the probe finds a gap where there is one and none where the
priority road is never clear, and stands at its line about as early as physics allows."""

from __future__ import annotations

import json
import math

import pytest

from wisemove_sumo.errors import ScenarioError
from wisemove_sumo.experiments.ceiling import PROBE_STOP_S, fastest_to_goal, gap_ceiling, markdown, run_ceilings
from wisemove_sumo.resources import SCENARIOS_DIR
from wisemove_sumo.world import World
from wisemove_sumo.world.intersection import load_intersection
from wisemove_sumo.world.scenarios import load_scenario


def two_way_stop_file(tmp_path, name: str, priority_rate: float, npc_count: tuple[int, int]) -> str:
    """The packaged two-way stop with its world changed: the priority road's arrival rate a lane
    (road `v`) and the initial NPCs."""
    base = json.loads((SCENARIOS_DIR / "two-way-stop-dense.json").read_text())
    world = base["world"]
    world["npc_count"] = list(npc_count)
    world["arrivals"] = [a for a in world["arrivals"] if a["route"] != "v"] + [
        {"route": "v", "lane": lane, "rate": priority_rate} for lane in (0, 1)
    ]
    path = tmp_path / f"{name}.json"
    path.write_text(json.dumps({**base, "name": name}))
    return str(path)


def fastest_stand(distance: float, v0: float, a: float, top: float) -> float:
    """Seconds to cover `distance` from speed v0 and stand, at |acceleration| <= a and speed <= top."""
    peak = math.sqrt((2 * a * distance + v0 * v0) / 2)
    if peak <= top:
        return (2 * peak - v0) / a
    cruise = distance - (top * top - v0 * v0) / (2 * a) - top * top / (2 * a)
    return (top - v0) / a + top / a + cruise / top


def test_an_empty_priority_road_has_a_gap_as_soon_as_the_ego_stands(tmp_path):
    scenario = two_way_stop_file(tmp_path, "quiet", priority_rate=1.0, npc_count=(0, 0))
    cell = gap_ceiling(scenario, first_seed=0, episodes=3)
    assert cell["ceiling"]["count"] == 3 and cell["no_gap"] == [] and cell["undecided"] == []
    config = load_scenario(scenario).config
    limit = load_intersection(config.net_file, config.route_file).speed_limit
    for probe in cell["probes"]:
        assert probe["gap"] == probe["stood"]
        # The probe stands within half a second of the fastest the bicycle model allows: a_max up to at
        # most the limit, then a_max down, over the distance from its start to PROBE_STOP_S.
        s0, v0 = probe["start"]
        assert probe["stood"] <= fastest_stand(PROBE_STOP_S - s0, v0, config.ego.a_max, limit) + 0.5
    assert cell["latest_go"] == pytest.approx(config.timeout - fastest_to_goal(config), abs=1e-3)


def test_a_priority_road_never_clear_leaves_no_gap(tmp_path):
    scenario = two_way_stop_file(tmp_path, "jammed", priority_rate=2400.0, npc_count=(4, 4))
    table = run_ceilings([scenario], [0], episodes=2)
    cell = table["cells"][0]
    assert cell["ceiling"]["count"] == 0 and cell["no_gap"] == [0, 1]
    assert all(p["stood"] is not None and p["gap"] is None for p in cell["probes"])
    assert "| jammed | 0-1 |" in markdown(table) and "2: 0, 1" in markdown(table)


def test_the_fastest_run_to_the_goal_is_the_kinematics():
    """From rest at the line to the goal (front bumper past its goal line) at a_max up to just under the limit."""
    config = load_scenario("two-way-stop").config
    with World(config) as world:
        world.reset(seed=0, scenario={"ego": {"lane": 0, "s": 0.0, "speed": 0.0}, "npcs": []})
        view = world.ego_view
        distance = view.route.to_goal(view.x, view.y)  # from the front bumper
        a, top = config.ego.a_max, world.intersection.speed_limit - 0.1
    ramp = top * top / (2 * a)
    expected = top / a + (distance - ramp) / top
    assert fastest_to_goal(config) == pytest.approx(expected, abs=2 * config.dt)


def test_an_all_way_stop_has_no_ceiling():
    with pytest.raises(ScenarioError, match=r"'paper' has no priority road .* two-way stop's scenario"):
        gap_ceiling("paper", 0, 1)
