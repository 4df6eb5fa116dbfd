"""A traffic light that netconvert joined from several nodes (`--junctions.join`, as OSM's divided
roads make): its surface is concave, and a long path through it leaves the surface and comes back
in, on its internal lanes, far past the stop line. An ego that went in at green and is there when
its light turns red has not passed the line on red; one that runs the red light has
(`traffic_rules.STOP_AT_RED` judges the first entry only; docs/junctions.md, "Joined clusters")."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import libsumo
import pytest
import sumo

from wisemove_sumo.resources import sumo_binary
from wisemove_sumo.world import Outcome, World, WorldConfig
from wisemove_sumo.world.lane_keeping import steering_rate

pytestmark = pytest.mark.usefixtures("own_cache")

NODES = {  # two divided roads 32 m apart crossing at 65 degrees, a two-way road into a corner
    "NE": (25.11, 16.0), "NW": (-10.19, 16.0), "SE": (10.19, -16.0), "SW": (-25.11, -16.0), "X": (31.11, 30.0),
}  # fmt: skip
ENDS = {
    "We": (-160.0, -16.0), "Ee": (160.0, -16.0), "Ew": (160.0, 16.0), "Ww": (-160.0, 16.0), "Sn": (-53.12, -151.77),
    "Nn": (82.12, 138.25), "Ns": (53.12, 151.77), "Ss": (-82.12, -138.25), "Xd": (143.11, 142.0),
}  # fmt: skip
EDGES = {  # id: (from, to, lanes)
    "east_in": ("We", "SW", 2), "east_mid": ("SW", "SE", 2), "east_out": ("SE", "Ee", 2),
    "west_in": ("Ew", "NE", 2), "west_mid": ("NE", "NW", 2), "west_out": ("NW", "Ww", 2),
    "north_in": ("Sn", "SE", 2), "north_mid": ("SE", "NE", 2), "north_out": ("NE", "Nn", 2),
    "south_in": ("Ns", "NW", 2), "south_mid": ("NW", "SW", 2), "south_out": ("SW", "Ss", 2),
    "diag_in": ("Xd", "X", 1), "diag_out": ("X", "Xd", 1), "diag_a": ("X", "NE", 1), "diag_b": ("NE", "X", 1),
}  # fmt: skip
WAIT = (0.0, 0.0)
"""The ego's control while it waits: it stays where it is."""
CLUSTER = "cluster_NE_NW_SE_SW_#1more"
"""The one junction netconvert makes of the five traffic-light nodes."""
THROUGH = ("north_in", "diag_out")
"""A 110 m path through the cluster that leaves its surface about 81-98 m past the stop line."""


@pytest.fixture(scope="module")
def joined_cluster(tmp_path_factory) -> Path:
    """The network, built by netconvert from plain node and edge files."""
    folder = tmp_path_factory.mktemp("joined")
    nodes = [f'<node id="{n}" x="{x}" y="{y}" type="traffic_light"/>' for n, (x, y) in NODES.items()]
    nodes += [f'<node id="{n}" x="{x}" y="{y}" type="dead_end"/>' for n, (x, y) in ENDS.items()]
    edges = [f'<edge id="{e}" from="{a}" to="{b}" numLanes="{k}" speed="13.89"/>' for e, (a, b, k) in EDGES.items()]
    (folder / "j.nod.xml").write_text("<nodes>\n" + "\n".join(nodes) + "\n</nodes>\n")
    (folder / "j.edg.xml").write_text("<edges>\n" + "\n".join(edges) + "\n</edges>\n")
    net = folder / "joined.net.xml"
    command = [
        sumo_binary("netconvert"), "-n", str(folder / "j.nod.xml"), "-e", str(folder / "j.edg.xml"),
        "--junctions.join", "true", "--junctions.join-dist", "45", "--no-turnarounds", "true",
        "--offset.disable-normalization", "true", "-o", str(net),
    ]  # fmt: skip
    env = dict(os.environ, SUMO_HOME=sumo.SUMO_HOME)
    subprocess.run(command, env=env, check=True, capture_output=True, timeout=120)
    return net


def cluster_world(net: Path) -> World:
    """The world at the cluster, the ego on `THROUGH`; 120 s, as it may wait for a whole cycle."""
    return World(WorldConfig(net_file=net, junction=CLUSTER, ego_route=THROUGH, goal_distance=30.0, timeout=120.0))


def drive(world: World, until_s: float, top: float) -> list[tuple[bool, bool]]:
    """Drives the ego along its lane at up to `top` [m/s] until its front is `until_s` past its line or
    the episode ends; (red_light, in_intersection) at every step, the first included."""
    seen = []
    while world.outcome is Outcome.RUNNING and world.ego_view.s < until_s:
        seen.append((world.atoms["red_light"], world.atoms["in_intersection"]))
        view = world.ego_view
        accel = world.config.ego.a_max if view.speed < top else 0.0
        world.step((accel, steering_rate(world, view.route.lane_offsets[view.lane])))
    seen.append((world.atoms["red_light"], world.atoms["in_intersection"]))
    return seen


def test_an_ego_that_leaves_a_joined_clusters_surface_and_comes_back_in_on_red_has_not_run_the_red(joined_cluster):
    with cluster_world(joined_cluster) as world:
        world.reset(seed=0, scenario={"ego": {"lane": 0, "s": -2.0, "speed": 0.0}, "npcs": []})
        while not world.highest_priority:  # at its line until the green gives it the way
            world.step(WAIT)
        while libsumo.trafficlight.getNextSwitch(CLUSTER) - libsumo.simulation.getTime() > 1.0:
            world.step(WAIT)  # and on until the green is all but over
        assert not world.atoms["red_light"] and world.outcome is Outcome.RUNNING
        seen = drive(world, until_s=105.0, top=12.0)
        inside = [i for _, i in seen]
        entered = inside.index(True)
        left = entered + inside[entered:].index(False)
        back = left + inside[left:].index(True)
        assert not any(red for red, _ in seen[: entered + 1])  # it passed its line at green
        assert all(red for red, _ in seen[left - 1 :]) and all(inside[back:])  # out and back in, on red
        assert world.outcome is Outcome.RUNNING and world.violated_rule is None


def test_an_ego_that_runs_the_red_light_at_the_joined_cluster_breaks_stop_at_red(joined_cluster):
    with cluster_world(joined_cluster) as world:
        world.reset(seed=0, scenario={"ego": {"lane": 0, "s": -6.0, "speed": 8.0}, "npcs": []})
        seen = drive(world, until_s=20.0, top=8.0)
        assert seen[0] == (True, False)
        assert world.outcome is Outcome.VIOLATION and world.violated_rule == "stop_at_red"
