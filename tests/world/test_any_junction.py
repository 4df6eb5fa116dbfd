"""The world at junctions of generated networks: cut out and cached, the ego on a route path through
the internal lanes (a curved left turn), NPCs and arrivals on every arm, start ranges checked
upstream, the same seed the same episode. A simple controller drives: it stops in its stop region,
waits for its turn and a clear junction, then follows its lane along the path (`lane_keeping`)."""

from __future__ import annotations

import dataclasses
import json
import math
import re
import subprocess
from collections import Counter

import numpy as np
import pytest
import sumolib

from wisemove_sumo.errors import StartRangeError
from wisemove_sumo.recording import load_recording, record_episode
from wisemove_sumo.resources import SCENARIOS_DIR, cache_dir, sumo_binary
from wisemove_sumo.world import Outcome, World, WorldConfig, load_scenario
from wisemove_sumo.world.intersection import load_intersection
from wisemove_sumo.world.lane_keeping import steering_rate
from wisemove_sumo.world.network_setup import world_network
from wisemove_sumo.world.plain_networks import build as build_plain_network
from wisemove_sumo.world.scenario import ScenarioBuilder

pytestmark = pytest.mark.usefixtures("own_cache")

CRUISE = 6.0
"""The controller's speed once it may go [m/s]."""
STOP_DECEL = 1.5
"""Its braking towards a stop 1.5 m before the line [m/s^2]."""


def drive(world: World) -> tuple[float, float]:
    """(a, rho): stop in the stop region, go once the ego has the way and the junction is clear."""
    view, atoms = world.ego_view, world.atoms
    if view.s < 0.0 and not atoms["has_stopped_in_stop_region"]:
        target = math.sqrt(max(0.0, 2 * STOP_DECEL * (-1.5 - view.s)))
    elif view.s < 0.0 and not (atoms["highest_priority"] and atoms["intersection_is_clear"]):
        target = 0.0
    else:
        target = CRUISE
    accel = max(-4.0, min(2.0, (target - world.ego.v) / 0.5))
    return accel, steering_rate(world, view.route.lane_offsets[view.lane])


def run(world: World, seed: int) -> tuple[Outcome, float, list[tuple[str, float, float]]]:
    """The episode's outcome, the ego's largest offset from its lane centre [m] and its trace."""
    world.reset(seed=seed)
    worst, trace = 0.0, []
    while world.outcome is Outcome.RUNNING:
        world.step(drive(world))
        view = world.ego_view
        worst = max(worst, abs(view.lateral - view.route.lane_offsets[view.lane]))
        trace.append((world.outcome.value, round(view.x, 9), round(view.y, 9)))
    return world.outcome, worst, trace


def test_the_ego_turns_left_through_the_curved_internal_lane_of_a_generated_all_way_stop(generated_nets):
    config = WorldConfig(
        net_file=generated_nets["grid-allway"], junction="B1", ego_route=("A1B1", "left"), goal_distance=40.0
    )
    with World(config) as world:
        assert world.config.net_file.parent == cache_dir() / "cutouts"  # the cut-out, not the whole grid
        path = world.intersection.routes[world.intersection.ego_route]
        assert path.edges[-2:] == ("A1B1", "B1B2") and path.view_terms is None  # curved
        assert world.intersection.route_lanes[path.route_id] == (1,)  # only the left lane turns left
        outcomes = []
        for seed in range(3):
            outcome, worst, _ = run(world, seed)
            outcomes.append(outcome)
            assert worst < 0.6
            heading_change = (world.ego_view.heading - path.heading + math.pi) % (2 * math.pi) - math.pi
            assert heading_change == pytest.approx(-math.pi / 2, abs=0.1)  # north after heading east
        assert Outcome.SUCCESS in outcomes and Outcome.SUMO_ERROR not in outcomes


def test_npcs_and_arrivals_come_from_every_arm(generated_nets):
    config = WorldConfig(
        net_file=generated_nets["grid-allway"],
        junction="B1",
        ego_route=("A1B1", "straight"),
        npc_count=(4, 6),
        arrival_rate=300.0,
        goal_distance=40.0,
    )
    with World(config) as world:
        streams = Counter(frame.incoming.edge for frame, _, _ in world._traffic.lanes)
        assert streams == {"A1B1": 4, "B0B1": 4, "B2B1": 4, "C1B1": 4}  # two lanes, two routes each
        seen: Counter[str] = Counter()
        for seed in range(2):
            world.reset(seed=seed)
            while world.outcome is Outcome.RUNNING and world.step_count < 300:
                world.step((-3.0 if world.ego.v > 0.5 else 0.0, 0.0))
                seen.update({v.route.incoming.edge for v in world.npc_views})
            assert world.arrival_count > 0
        assert set(seen) == {"A1B1", "B0B1", "B2B1", "C1B1"}


def test_a_scenario_file_with_a_network_a_junction_and_a_movement_runs_at_a_two_way_stop(tmp_path, generated_nets):
    """The paper's traffic fields and nothing route-specific: the ego on the minor road crosses the
    priority road, whose NPCs (and left turners, `m`) do not stop."""
    paper = json.loads((SCENARIOS_DIR / "paper.json").read_text())
    path = tmp_path / "minor.json"
    path.write_text(
        json.dumps(
            {
                "name": "minor",
                "network": str(generated_nets["grid-two-way-stop"]),
                "junction": "B1",
                "ego_route": ["A1B1", "straight"],
                "world": {**paper["world"], "goal_distance": 40.0},
            }
        )
    )
    with World(load_scenario(path).config) as world:
        routes = world.intersection.routes
        assert routes[world.intersection.ego_route].must_stop
        assert {r for r, f in routes.items() if not f.must_stop} == {
            "B0B1>B1A1", "B0B1>B1B2", "B0B1>B1C1", "B2B1>B1A1", "B2B1>B1B0", "B2B1>B1C1",
        }  # fmt: skip
        outcomes = [run(world, seed)[0] for seed in range(3)]
        assert Outcome.SUMO_ERROR not in outcomes and Outcome.SUCCESS in outcomes


def test_the_same_seed_gives_the_same_episode_at_a_generated_junction(generated_nets):
    config = WorldConfig(
        net_file=generated_nets["grid-allway"],
        junction="B1",
        ego_route=("C1B1", "left"),
        npc_count=(2, 4),
        arrival_rate=200.0,
        goal_distance=40.0,
    )
    with World(config) as world:
        first = run(world, 5)[2]
        run(world, 6)
        assert run(world, 5)[2] == first


def test_a_start_range_reaching_past_the_approach_names_the_longest_that_fits(generated_nets):
    config = WorldConfig(net_file=generated_nets["grid-allway"], junction="B1", ego_route=("A1B1", "left"))
    too_far = dataclasses.replace(config, ego_start_s=(-900.0, -25.0))
    with pytest.raises(StartRangeError, match=re.escape("the start range [-900.0, -25.0] does not fit; lane 1 of")):
        World(too_far)


def test_a_start_range_ending_just_inside_the_incoming_edge_reaches_upstream_for_the_car_behind(generated_nets):
    """A front bumper 1 m inside the incoming edge's start has the rest of the car on the edge
    before it: the route path must reach upstream that far, not only to the bumper."""
    config = WorldConfig(net_file=generated_nets["grid-one-lane"], junction="B1", ego_route=("A1B1", "straight"))
    edge = sumolib.net.readNet(str(World(config).config.net_file)).getEdge("A1B1").getLength()
    world = World(dataclasses.replace(config, ego_start_s=(1.0 - edge, -25.0)))
    assert world.intersection.routes[world.intersection.ego_route].lane_reach[0] < -edge - config.ego.length


def test_a_recording_names_the_cut_out_it_ran_and_the_network_it_came_from(tmp_path, generated_nets):
    source = generated_nets["grid-allway"]
    config = WorldConfig(
        net_file=source, junction="B1", ego_route=("A1B1", "left"), npc_count=(2, 3), timeout=5.0, goal_distance=40.0
    )
    with World(config) as world:
        sidecar = record_episode(world, lambda obs: (0.5, 0.0), tmp_path / "ep", seed=0)
    recording = load_recording(sidecar)
    assert recording.network_source == str(source)
    assert recording.network_files()[0] == recording.config.net_file != source  # the cut-out, on this machine
    net = sumolib.net.readNet(str(recording.config.net_file), withInternal=True)
    lanes = {lane.getID() for edge in net.getEdges() for lane in edge.getLanes()}
    assert {pose.lane for frame in recording.frames for pose in frame} <= lanes


def test_npcs_start_no_faster_than_a_slow_network_allows(generated_nets):
    """SUMO refuses a departure above its edge's limit: the drawn NPC speeds keep under 8 m/s."""
    config = WorldConfig(
        net_file=generated_nets["grid-allway-slow"], junction="B1", ego_route=("A1B1", "left"), npc_count=(6, 6)
    )
    with World(config) as world:
        assert world.intersection.speed_limit == 8.0 < config.npc_speed[1]
        builder = ScenarioBuilder(world.config, world.intersection)
        speeds = [npc.speed for seed in range(20) for npc in builder.build(None, np.random.default_rng(seed))[1]]
        assert len(speeds) > 100 and max(speeds) <= 8.0 and max(speeds) > 7.0


def test_the_ego_limit_is_its_route_s_and_the_npcs_bound_the_fastest_road_s(generated_nets, tmp_path):
    """One slow road elsewhere in the cut-out (a footway at 5 km/h, say) does not slow the ego; one
    fast road at the junction raises the NPCs' bound (the critical gap and the shield expect it);
    each NPC starts no faster than its own road allows."""
    plain = tmp_path / "plain"
    subprocess.run(
        [sumo_binary("netconvert"), "-s", str(generated_nets["grid-priority"]), "--plain-output-prefix", str(plain)],
        check=True,
        capture_output=True,
    )
    edges = (tmp_path / "plain.edg.xml").read_text()
    for edge, speed in (("B0A0", "1.5"), ("B2B1", "20.0")):  # B0A0: far from B1's routes; B2B1: into B1
        edges = re.sub(rf'(<edge id="{edge}"[^>]*?)speed="[^"]*"', rf'\g<1>speed="{speed}"', edges)
    (tmp_path / "plain.edg.xml").write_text(edges)
    net = tmp_path / "speeds.net.xml"
    subprocess.run(
        [sumo_binary("netconvert"), "-n", str(tmp_path / "plain.nod.xml"), "-e", str(tmp_path / "plain.edg.xml"),
         "-x", str(tmp_path / "plain.con.xml"), "-o", str(net)],
        check=True,
        capture_output=True,
    )  # fmt: skip
    config = WorldConfig(net_file=net, junction="B1", ego_route=("A1B1", "straight"), npc_count=(6, 6))
    with World(config) as world:
        assert world.intersection.speed_limit == 13.89
        assert world.traffic.speed_limit == 20.0
        builder = ScenarioBuilder(world.config, world.intersection)
        npcs = [npc for seed in range(20) for npc in builder.build(None, np.random.default_rng(seed))[1]]
        limits = world.intersection.edge_speeds
        assert all(n.speed <= min(limits[e] for e in world.intersection.routes[n.route].edges_from(n.s)) for n in npcs)


def test_the_road_holds_each_lane_at_its_own_width_and_the_junctions_along_the_approach(generated_nets):
    """A sidewalk (2 m) beside car lanes (3.2 m) does not narrow them, and the junction the ego's
    approach crosses before its own is road too."""
    from wisemove_sumo.world.geometry import contains_point

    world = World(WorldConfig(net_file=generated_nets["grid-sidewalks"], junction="B1", ego_route=("A1B1", "straight")))
    net = sumolib.net.readNet(str(world.config.net_file))
    road = world.intersection.road
    lanes = net.getEdge("A1B1").getLanes()
    assert {round(lane.getWidth(), 1) for lane in lanes} == {2.0, 3.2}
    (x0, y0), (x1, y1) = lanes[-1].getShape()[:2]  # the leftmost car lane, along +x
    mid_x, mid_y = (x0 + x1) / 2, (y0 + y1) / 2
    inside_edge = (mid_x, mid_y + lanes[-1].getWidth() / 2 - 0.05)
    assert any(contains_point(piece, inside_edge) for piece in road)
    assert any(contains_point(piece, net.getNode("A1").getCoord()) for piece in road)


def test_an_npc_starts_on_its_lane_no_farther_back_than_that_lane_goes(generated_nets):
    """Upstream, a lane may begin where another edge joins, short of where its route begins: the
    left lane of A1B1 continues from no lane of the edges before A1."""
    config = world_network(
        WorldConfig(net_file=generated_nets["grid-allway"], junction="B1", ego_route=("A1B1", "left"), npc_count=(6, 6))
    )
    intersection = load_intersection(config.net_file, config.route_file, config.junction, config.ego_route, reach=154.5)
    assert any(len(set(path.lane_reach)) > 1 for path in intersection.routes.values())
    builder = ScenarioBuilder(config, intersection)
    npcs = [npc for seed in range(40) for npc in builder.build(None, np.random.default_rng(seed))[1]]
    assert all(n.s >= intersection.routes[n.route].lane_reach[n.lane] + builder.length for n in npcs)


def test_an_ego_started_upstream_can_stop_before_the_junction_between_it_and_its_line(tmp_path):
    """Started on the approach's upstream edge 3 m before the right-before-left node where a side
    street joins, the ego's drawn speed lets it stop there (SUMO inserts a vehicle only so: "unpriorised
    junction too close" refused the ego of a city movement at 10.4 m/s); started on the incoming edge,
    its speed is capped by its stop line alone."""
    net = build_plain_network("side-street", tmp_path)
    config = WorldConfig(net_file=net, junction="C", ego_route=("in", "straight"), ego_start_s=(-60.0, -25.0))
    with World(config) as world:
        frame = world.intersection.routes[world.intersection.ego_route]
        before_m = frame.pieces[frame.pieces.index(frame.incoming) - 2].end  # the end of `up`, at M
        speeds = []
        for seed in range(8):
            world.reset(seed=seed, scenario={"ego": {"lane": 0, "s": before_m - 3.0}, "npcs": []})
            speeds.append(world.ego.v)
        assert max(speeds) <= math.sqrt(2 * 0.9 * world.config.ego.a_max * 3.0) + 1e-9
        on_incoming = []
        for seed in range(8):  # 20 m before its line, on the incoming edge: only the line caps it
            world.reset(seed=seed, scenario={"ego": {"lane": 0, "s": -20.0}, "npcs": []})
            on_incoming.append(world.ego.v)
        assert max(on_incoming) > 5.0


def test_an_npc_placed_inside_a_junction_upstream_starts_before_it_and_sees_the_ego(tmp_path):
    """An NPC whose front lies inside the side street's node `M`, upstream of the ego's line, starts
    at the end of the edge before `M` and has the ego as its leader, then stops behind it (it was
    put on junction C's internal lane at a negative position before, where SUMO's vehicles and it
    did not see each other: it drove into the ego's back at city junctions)."""
    import libsumo

    config = WorldConfig(
        net_file=build_plain_network("side-street", tmp_path), junction="C", ego_route=("in", "straight")
    )
    with World(config) as world:
        frame = world.intersection.routes[world.intersection.ego_route]
        m = next(p for p in frame.pieces if p.node == "M")
        npc = {"route": world.intersection.ego_route, "lane": 0, "s": (m.start + m.end) / 2, "speed": 0.0}
        world.reset(seed=0, scenario={"ego": {"lane": 0, "s": -10.0, "speed": 0.0}, "npcs": [npc]})
        assert libsumo.vehicle.getLaneID("npc0") == "up_0"
        assert libsumo.vehicle.getLeader("npc0", 100.0)[0] == "ego"
        for _ in range(150):
            world.step((0.0, 0.0))
        assert world.outcome is Outcome.RUNNING
        (view,) = world.npc_views
        assert view.speed < 0.1 and -10.0 - world.config.ego.length - 6.0 < view.s < -10.0 - world.config.ego.length


def test_an_ego_placed_across_a_kink_of_its_lane_starts_on_the_road(tmp_path):
    """Its front 0.3-1 m past the 20 deg kink of the kinked crossing's west arm, the ego starts on the
    road, heading from its rear's point on the lane to its front's (aligned with the segment after
    the kink, its rear corner stood off the road at the start, and the episode ended at t = 0)."""
    config = WorldConfig(
        net_file=build_plain_network("kinked-priority", tmp_path), junction="C", ego_route=("in", "straight")
    )
    with World(config) as world:
        frame = world.intersection.routes[world.intersection.ego_route]
        kink = next(s for s in range(-80, 0) if frame.heading_at(s) != frame.heading_at(s - 1.0))
        for past in (0.3, 0.6, 1.0):
            world.reset(seed=0, scenario={"ego": {"lane": 0, "s": kink + past, "speed": 5.0}, "npcs": []})
            assert world.outcome is Outcome.RUNNING and not world.atoms["out_of_road"], past


def test_npcs_drawn_inside_a_junction_upstream_start_clear_of_an_ego_behind_it(tmp_path):
    """With the ego's front just before the side street's node `M` (which spans s = -40 to -25.6),
    NPCs drawn inside `M` start at the end of the edge before it (`scenario.start_s`) only where
    that is clear of the ego: moved there after the clearance check, one stood in the ego at t = 0
    (an ego-caused collision by the world's rule, at a city junction)."""
    config = WorldConfig(
        net_file=build_plain_network("side-street", tmp_path),
        junction="C",
        ego_route=("in", "straight"),
        npc_count=(8, 8),
        ego_start_s=(-40.6, -40.4),
    )
    with World(config) as world:
        frame = world.intersection.routes[world.intersection.ego_route]
        m = next(p for p in frame.pieces if p.node == "M")
        assert (m.start, m.end) == pytest.approx((-40.0, -25.6), abs=0.1)
        builder = ScenarioBuilder(world.config, world.intersection)
        inside_m = 0
        for seed in range(40):
            _, npcs = builder.build(None, np.random.default_rng(seed))
            inside_m += sum(1 for p in npcs if p.route == world.intersection.ego_route and m.start < p.s < m.end)
            world.reset(seed=seed)
            assert not world.atoms["collision"], seed
        assert inside_m == 0  # a drawn NPC never starts inside `M`


def test_an_ego_started_on_a_wider_upstream_edge_stands_on_the_lane_sumo_puts_it_on(tmp_path):
    """`side-street-wide`: the upstream edge `up` has two lanes, the incoming `in` one. Placed on
    `up`, the ego's centre lies on the centre of the lane it continues from there (the one SUMO
    inserts it on), not at `in`'s lane's offset, which is between `up`'s two lanes (there the ego
    stood half in a car in the next lane at t = 0, at a city junction)."""
    import libsumo

    config = WorldConfig(
        net_file=build_plain_network("side-street-wide", tmp_path), junction="C", ego_route=("in", "straight")
    )
    with World(config) as world:
        world.reset(seed=0, scenario={"ego": {"lane": 0, "s": -80.0, "speed": 0.0}, "npcs": []})
        view = world.ego_view
        lane = libsumo.vehicle.getLaneID("ego")
        assert lane.startswith("up_")
        centres = [view.route.project(x, y)[1] for x, y in libsumo.lane.getShape(lane)]
        assert abs(view.route.project(view.cx, view.cy)[1] - sum(centres) / len(centres)) < 0.1
        assert abs(view.route.project(view.cx, view.cy)[1] - view.route.lane_offsets[0]) > 1.0


def test_a_drawn_ego_that_sumo_refuses_just_before_a_junction_upstream_starts_unchecked(tmp_path):
    """Drawn 2 cm before the side street's node `M` at the most its start cap allows, the ego is refused
    by SUMO's insertion check ("unpriorised junction too close"); it is then inserted as a user's
    placement is, unchecked (the bicycle model drives it): the episode starts, where a city
    movement's refusal ended the junction benchmark's run."""
    config = WorldConfig(
        net_file=build_plain_network("side-street", tmp_path),
        junction="C",
        ego_route=("in", "straight"),
        ego_start_s=(-40.021, -40.02),
        ego_start_speed=(11.0, 11.11),
    )
    with World(config) as world:
        world.reset(seed=0)
        assert world.outcome is Outcome.RUNNING
        assert 0.0 < world.ego.v <= math.sqrt(2 * 0.9 * world.config.ego.a_max * 0.021) + 1e-9
