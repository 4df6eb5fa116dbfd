"""The shield's lane line on an approach that bends (`world.plain_networks`), on real SUMO: the line it
steers the braking fallback along follows the incoming lane as SUMO draws it, and the fallback
brakes the ego to a stand on its lane."""

from __future__ import annotations

import libsumo
import pytest

from wisemove_sumo.shield import route_geometry
from wisemove_sumo.shield.core import Shield
from wisemove_sumo.world import World, WorldConfig
from wisemove_sumo.world.general_observer import GeneralObserver
from wisemove_sumo.world.geometry import distance_to_polyline
from wisemove_sumo.world.plain_networks import build as build_plain_network


@pytest.fixture(scope="module")
def bent_priority(tmp_path_factory) -> str:
    return str(build_plain_network("bent-priority", tmp_path_factory.mktemp("bent")))


@pytest.fixture(autouse=True)
def own_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))


def test_the_lane_line_follows_a_bending_approach(bent_priority):
    """Every point of the line from 80 m before the stop line to it lies on the incoming lane's centre
    (within 0.3 m): continued straight back from the line, it was 10 m off the lane 80 m back."""
    with World(WorldConfig(net_file=bent_priority, junction="C", ego_route=("in0", "straight"))) as world:
        world.reset(seed=0, scenario={"ego": {"s": -80.0, "speed": 0.0}, "npcs": []})
        link = GeneralObserver(world).ego_link(world.ego_view)
        line = route_geometry.LaneLine.of(link, world.ego_view.route)
        lane = libsumo.lane.getShape(link.from_lane)
        worst = max(distance_to_polyline(lane, *line.point(-d)) for d in range(0, 81, 2))
        assert worst < 0.3, worst
        x, y = line.point(-40.0)
        assert line.progress(x, y) == pytest.approx(-40.0, abs=0.3)


def test_the_braking_fallback_stops_the_ego_on_its_bending_lane(bent_priority):
    """From 60 m before the line at the speed limit, the shield's fallback (brake at a_max, keep the
    lane) brings the ego to a stand on the road, its centre within 0.4 m of its lane."""
    with World(WorldConfig(net_file=bent_priority, junction="C", ego_route=("in0", "straight"))) as world:
        world.reset(seed=0, scenario={"ego": {"s": -60.0, "speed": 8.3}, "npcs": []})
        shield = Shield(world)
        lane = libsumo.lane.getShape(GeneralObserver(world).ego_link(world.ego_view).from_lane)
        worst = 0.0
        for _ in range(100):
            shield.decide((0.0, 0.0))  # reads the junction for this step
            world.step(shield.fallback_action())
            assert not world.atoms["out_of_road"]
            view = world.ego_view
            worst = max(worst, distance_to_polyline(lane, view.cx, view.cy))
            if world.ego.v < 0.05:
                break
        assert world.ego.v < 0.05
        assert worst < 0.4, worst
