"""The procedural training suite on real SUMO: drawn specs cover every type and arm count, built
networks are accepted and have the arms, lanes and signals asked for, a build is byte-identical and
cached, and each drawn episode's world resets and runs with a lane-keeping controller, the same in
two fresh processes."""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import os
import subprocess
import sys
from collections import Counter
from pathlib import Path

import libsumo
import pytest
import sumolib

from wisemove_sumo.errors import ConfigError
from wisemove_sumo.resources import SCENARIOS_DIR, cache_dir
from wisemove_sumo.world import Outcome, World, WorldConfig
from wisemove_sumo.world.junction_suite import (
    ARM_COUNTS,
    JUNCTION,
    JUNCTION_TYPES,
    ArmSpec,
    JunctionSpec,
    build,
    draw_episode,
    draw_spec,
    episode_scenario,
    net_path,
)
from wisemove_sumo.world.junctions.acceptance import judge
from wisemove_sumo.world.junctions.network import read_junctions
from wisemove_sumo.world.lane_keeping import lane_centre, steering_rate
from wisemove_sumo.world.movements import TURNS, movements
from wisemove_sumo.world.path_from_net import read_net

pytestmark = pytest.mark.usefixtures("own_cache")

SEEDS = range(12)
"""The suite seeds whose episodes run here."""
FOUR_WAY = tuple(ArmSpec(angle, 2, 2) for angle in (0.0, 90.0, 180.0, 270.0))


def _one_of_each_type() -> list[JunctionSpec]:
    specs = [JunctionSpec(kind, FOUR_WAY) for kind in JUNCTION_TYPES if kind != "traffic_light"]
    lights = [("static", "opposites"), ("actuated", "incoming")]
    return specs + [JunctionSpec("traffic_light", FOUR_WAY, tls_type=t, tls_layout=lay) for t, lay in lights]


def test_every_type_builds_and_is_accepted_with_its_type():
    for spec in _one_of_each_type():
        junction = read_junctions(build(spec))[JUNCTION]
        verdict = judge(junction)
        assert verdict.accepted, (spec.type, verdict.refused)
        assert junction.type == spec.type
        assert {link.direction for link in verdict.drivable} == {"s", "l", "r"}


def test_drawn_specs_cover_every_type_arm_count_lane_count_and_one_way_arms():
    specs = [draw_spec(seed) for seed in range(60)]
    assert set(Counter(s.type for s in specs)) == set(JUNCTION_TYPES)
    assert {len(s.arms) for s in specs} == set(ARM_COUNTS)
    assert {a.lanes_in for s in specs for a in s.arms} == {0, 1, 2, 3}
    assert {a.lanes_out for s in specs for a in s.arms} == {0, 1, 2, 3}
    assert {(s.tls_type, s.tls_layout) for s in specs if s.type == "traffic_light"} == {
        ("static", "opposites"), ("static", "incoming"), ("actuated", "opposites"), ("actuated", "incoming"),
    }  # fmt: skip
    assert draw_spec(7) == draw_spec(7) != draw_spec(8)


def test_arms_lanes_and_signals_read_back_as_specified():
    for seed in range(10):
        spec = draw_spec(seed)
        net = sumolib.net.readNet(str(build(spec)), withPrograms=True)
        centre = net.getNode(JUNCTION)
        assert centre.getType() == spec.type
        assert centre.getCoord() == pytest.approx((0.0, 0.0))
        for i, arm in enumerate(spec.arms):
            x, y = net.getNode(f"A{i}").getCoord()
            assert math.degrees(math.atan2(x, y)) % 360.0 == pytest.approx(arm.angle, abs=0.01)
            assert math.hypot(x, y) == pytest.approx(spec.arm_length, abs=0.01)
            for edge, lanes in ((spec.incoming_edge(i), arm.lanes_in), (spec.outgoing_edge(i), arm.lanes_out)):
                assert net.hasEdge(edge) == (lanes > 0)
                if lanes:
                    assert net.getEdge(edge).getLaneNumber() == lanes
                    assert net.getEdge(edge).getSpeed() == pytest.approx(spec.speed)
        programs = [p for tls in net.getTrafficLights() for p in tls.getPrograms().values()]
        assert [p.getType() for p in programs] == ([spec.tls_type] if spec.type == "traffic_light" else [])


def test_the_widest_junction_leaves_room_for_the_papers_start_range_and_goal():
    """Five arms of three lanes each way, a traffic light: every approach holds the ego 60 m
    before its line, every exit the goal line 56.5 m along it, each a movement the world builds."""
    arms = tuple(ArmSpec(72.0 * i, 3, 3) for i in range(5))
    spec = JunctionSpec("traffic_light", arms, tls_type="static", tls_layout="opposites")
    paper = WorldConfig()
    net = sumolib.net.readNet(str(build(spec)))
    for i in range(5):
        assert net.getEdge(spec.incoming_edge(i)).getLength() >= -paper.ego_start_s[0] + paper.ego.length
        assert net.getEdge(spec.outgoing_edge(i)).getLength() >= paper.goal_distance
    config = dataclasses.replace(episode_scenario(0).config, net_file=build(spec))
    for out in (1, 2, 3, 4):
        with World(dataclasses.replace(config, ego_route=(spec.incoming_edge(0), spec.outgoing_edge(out)))) as world:
            world.reset(seed=out)
            assert world.ego_view.s >= paper.ego_start_s[0]


def test_a_spec_builds_the_same_bytes_in_another_cache_and_is_built_once(tmp_path, monkeypatch):
    spec = draw_spec(3)
    first = build(spec)
    assert first == net_path(spec) and first.parent == cache_dir() / "junctions"
    stamp = first.stat().st_mtime_ns
    assert build(spec) == first and first.stat().st_mtime_ns == stamp  # cached, not rebuilt
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "other"))
    second = build(spec)
    assert second != first and second.read_bytes() == first.read_bytes()
    assert json.dumps(spec.as_dict(), sort_keys=True) in first.read_text()
    assert JunctionSpec.from_dict(spec.as_dict()) == spec


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"type": "zipper"}, "the type must be one of"),
        ({"arms": FOUR_WAY[:2]}, "2 arms"),
        ({"arms": (ArmSpec(0.0, 4, 2), *FOUR_WAY[1:])}, "4 lanes one way"),
        ({"arms": FOUR_WAY[::-1]}, "list the arms by angle"),
        ({"arms": (*FOUR_WAY[:3], ArmSpec(200.0, 2, 2))}, "20.0 deg apart"),
        ({"arms": tuple(ArmSpec(a.angle, a.lanes_in, 0 if i else 1) for i, a in enumerate(FOUR_WAY))}, "two out"),
        ({"tls_type": "static"}, "for traffic lights only"),
        ({"type": "traffic_light"}, "give tls_type"),
        ({"arm_length": 50.0}, "at least 100.0 m"),
    ],
)
def test_a_bad_spec_is_refused_naming_the_problem(changes, message):
    with pytest.raises(ConfigError, match=message):
        JunctionSpec(**{"type": "priority", "arms": FOUR_WAY, **changes})


@pytest.mark.parametrize("seed", [-1, 1.5, True])
def test_a_bad_seed_is_refused(seed):
    with pytest.raises(ConfigError, match="whole number >= 0"):
        draw_spec(seed)


def test_an_episode_is_a_scenario_of_the_paper_traffic_and_the_suite_drivers_at_a_drawn_movement():
    paper = json.loads((SCENARIOS_DIR / "paper.json").read_text())["world"]
    mixed = json.loads((SCENARIOS_DIR / "mixed.json").read_text())["world"]
    turns = Counter()
    for seed in SEEDS:
        data = draw_episode(seed)
        spec = draw_spec(seed)
        assert data["world"] == {**paper, "drivers": mixed["drivers"]}
        assert data["network"] == str(net_path(spec)) and data["junction"] == JUNCTION
        turn = data["name"].split("-")[-1]
        assert data["name"] == f"junction-{seed}-{spec.type}-{len(spec.arms)}arms-{turn}"
        assert json.dumps(spec.as_dict(), sort_keys=True) in data["description"]
        found = {(m.incoming, m.outgoing): m.turn for m in movements(read_net(data["network"]), JUNCTION)}
        assert found[tuple(data["ego_route"])] == turn in TURNS
        turns[turn] += 1
        config = episode_scenario(seed).config
        assert (config.name, config.junction, config.ego_route) == (data["name"], JUNCTION, tuple(data["ego_route"]))
        assert [p.name for p in config.drivers] == ["aggressive", "cautious", "reckless"]
    assert set(turns) == set(TURNS)


def _stop_before_the_line(world: World) -> tuple[float, float]:
    """Follows the ego's lane along its path and stands 1.5 m before its stop line."""
    target = math.sqrt(max(0.0, 2 * 1.5 * (-1.5 - world.ego_view.s)))
    accel = max(-4.0, min(2.0, (min(target, 6.0) - world.ego.v) / 0.5))
    return accel, steering_rate(world, lane_centre(world))


def test_each_drawn_episode_resets_and_runs_50_steps_keeping_its_lane():
    for seed in SEEDS:
        with World(episode_scenario(seed).config) as world:
            world.reset(seed=seed)
            path = world.intersection.routes[world.intersection.ego_route]
            assert (path.incoming.edge, path.outgoing.edge) == tuple(draw_episode(seed)["ego_route"])
            for _ in range(50):
                world.step(_stop_before_the_line(world))
                view = world.ego_view
                assert abs(view.lateral - lane_centre(world)) < 0.3
                if world.outcome is not Outcome.RUNNING:
                    break
            assert world.outcome in (Outcome.RUNNING, Outcome.COLLISION), (seed, world.outcome)
            assert world.outcome is Outcome.RUNNING or world.step_count > 0


def test_an_npc_placed_past_the_junction_starts_on_the_lane_its_lane_leads_onto():
    """Three lanes in, one lane out on every other arm: lane 2's link leads onto lane 0."""
    arms = (ArmSpec(0.0, 3, 1), ArmSpec(90.0, 1, 1), ArmSpec(180.0, 1, 1), ArmSpec(270.0, 1, 1))
    spec = JunctionSpec("priority", arms)
    config = episode_scenario(0).config
    config = dataclasses.replace(config, net_file=build(spec), ego_route=("A1C", "CA3"), npc_count=(0, 0))
    with World(config) as world:
        left = next(
            r
            for r, f in world.intersection.routes.items()
            if f.incoming.edge == "A0C" and 2 in world.intersection.route_lanes[r]
        )
        world.reset(
            seed=0,
            scenario={
                "ego": {"lane": 0, "s": -40.0, "speed": 0.0},
                "npcs": [{"route": left, "lane": 2, "s": 40.0, "speed": 5.0}],
            },
        )
        assert libsumo.vehicle.getLaneID("npc0") == f"{world.intersection.routes[left].outgoing.edge}_0"


_PROBE = """
import hashlib, json, sys
from pathlib import Path
from wisemove_sumo.world import World
from wisemove_sumo.world.junction_suite import draw_episode, draw_spec, episode_scenario
seed = int(sys.argv[1])
data = draw_episode(seed)
net = Path(data.pop("network"))
trace = []
with World(episode_scenario(seed).config) as world:
    world.reset(seed=seed)
    for _ in range(30):
        world.step((0.5, 0.0))
        trace.append([world.ego_view.x, world.ego_view.y, sorted((v.x, v.y) for v in world.npc_views)])
print(json.dumps({"spec": draw_spec(seed).as_dict(), "net": hashlib.sha256(net.read_bytes()).hexdigest(),
                  "name": net.name, "scenario": data, "trace": repr(trace)}))
"""


def test_the_same_seed_gives_the_same_spec_network_and_episode_in_two_fresh_processes(tmp_path):
    outputs = []
    for run in ("a", "b"):
        env = dict(os.environ, XDG_CACHE_HOME=str(tmp_path / run))
        result = subprocess.run(
            [sys.executable, "-c", _PROBE, "4"], env=env, capture_output=True, text=True, timeout=300, check=True
        )
        outputs.append(json.loads(result.stdout.splitlines()[-1]))
        assert (tmp_path / run / "wisemove_sumo" / "junctions" / outputs[-1]["name"]).is_file()  # built afresh
    assert outputs[0] == outputs[1]
    assert outputs[0]["net"] == hashlib.sha256(build(draw_spec(4)).read_bytes()).hexdigest()
    assert Path(outputs[0]["name"]).stem.startswith(draw_spec(4).digest)
