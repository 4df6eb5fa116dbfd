"""The shield's road test against the world's where an edge meets a junction, on real SUMO: at no
pose across the seam between a generated junction's outline and its outgoing edge does the shield
pass a footprint the world calls off the road (the edge's lane band alone passed 2 of 3000 there at
suite seed 2; a city junction's exit so let the shielded ego off the road)."""

from __future__ import annotations

import numpy as np
import pytest

from wisemove_sumo.shield import route_geometry
from wisemove_sumo.shield.core import Shield
from wisemove_sumo.world import World
from wisemove_sumo.world.bicycle import centre, from_front_bumper
from wisemove_sumo.world.junction_suite import episode_scenario

SEAM_SEED = 2
"""Suite seed whose outgoing edge's seam the band alone got wrong."""


@pytest.fixture(autouse=True)
def own_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))


def test_no_pose_across_the_exit_seam_passes_the_shield_and_fails_the_world():
    with World(episode_scenario(SEAM_SEED).config) as world:
        world.reset(seed=0, scenario={"ego": {"s": -30.0, "speed": 0.0}, "npcs": []})
        shield = Shield(world)
        shield.decide((0.0, 0.0))  # reads the junction
        route, params = world.ego_view.route, world.config.ego
        rng = np.random.default_rng(0)
        misses, off = 0, 0
        for _ in range(3000):  # the front bumper up to a car length and 1 m past the junction's end
            s_front = route.junction_length + rng.uniform(0.0, params.length + 1.0)
            x, y = route.point(s_front, rng.uniform(-4.0, 4.0))
            state = from_front_bumper(x, y, route.heading_at(s_front) + rng.uniform(-0.4, 0.4), 3.0, params)
            cx, cy = centre(state, params)
            world_off = route_geometry.off_road(world.intersection, route, cx, cy, state.theta, params, 0.0)
            off += world_off
            misses += world_off and not shield._off_path(state)
        assert off > 100  # the poses reach off the road often enough to tell
        assert misses == 0
