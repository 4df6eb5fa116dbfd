"""Recorder and record_episode on real SUMO episodes: exact poses, SUMO-format FCD, sidecar, misuse."""

from __future__ import annotations

import json
import math
import re

import libsumo
import numpy as np
import pytest
import sumolib

from wisemove_sumo.recording import (
    OptionSpan,
    Recorder,
    Recording,
    RecordingError,
    VehiclePose,
    load_recording,
    record_episode,
)
from wisemove_sumo.recording.writer import sumo_angle, sumo_lane
from wisemove_sumo.resources import NET_FILE, ROUTE_FILE
from wisemove_sumo.world import EGO_ID, Outcome, World, WorldConfig
from wisemove_sumo.world.geometry import box_corners, overlap_depth

SEED = 0
"""Four NPCs, all gone before the 6 s timeout: vehicles vanish mid-recording."""
STEPS = 61
OPTIONS = ["Stop"] * 10 + ["KeepLane"] * 10 + [None] * 40
"""The option named in record() after each of the 60 steps."""


def constant(_obs) -> tuple[float, float]:
    return (1.0, 0.0)


@pytest.fixture(scope="module")
def world():
    world = World(WorldConfig(timeout=6.0))
    yield world
    world.close()


@pytest.fixture(scope="module")
def recorded(world, tmp_path_factory):
    """A recording made with Recorder, and what the world showed at every step, taken live."""
    recorder = Recorder(world, tmp_path_factory.mktemp("rec") / "ep", seed=SEED, meta={"policy": "constant"})
    world.reset(seed=SEED)
    recorder.start()
    live = [([world.ego_view, *world.npc_views], world.atoms, world.rules.verdicts)]
    for option in OPTIONS:
        world.step(constant(None))
        recorder.record(option=option)
        live.append(([world.ego_view, *world.npc_views], world.atoms, world.rules.verdicts))
    assert world.outcome is Outcome.TIMEOUT
    return load_recording(recorder.finish()), live


def test_frames_hold_every_vehicle_exactly_as_the_world_had_it(recorded):
    rec, live = recorded
    assert rec.steps == STEPS
    for k, (frame, (views, _, _)) in enumerate(zip(rec.frames, live, strict=True)):
        assert [(p.vid, p.x, p.y, p.angle, p.speed) for p in frame] == [
            (v.vid, v.x, v.y, math.degrees(v.heading) % 360.0, v.speed) for v in views
        ], f"step {k}"
    assert [len(frame) for frame in rec.frames][::20] == [5, 4, 1, 1]
    assert {vid: (info.type, info.route) for vid, info in rec.vehicles.items()} == {
        "ego": ("ego", "h"),
        "npc0": ("aggressive", "h"),
        "npc1": ("aggressive", "v"),
        "npc2": ("aggressive", "v"),
        "npc3": ("aggressive", "h"),
    }


def test_fcd_file_is_sumo_fcd_with_real_lanes(recorded):
    rec, _ = recorded
    net = sumolib.net.readNet(str(NET_FILE), withInternal=True)
    timesteps = list(sumolib.xml.parse(str(rec.fcd), "timestep"))
    assert [float(t.time) for t in timesteps] == [round(k * 0.1, 9) for k in range(STEPS)]
    first = timesteps[0].vehicle[0]
    assert first.id == EGO_ID and first.type == "ego" and first.slope == "0.00"
    for frame in rec.frames:
        for pose in frame:
            lane = net.getLane(pose.lane)
            assert 0.0 <= pose.pos <= lane.getLength() + 1e-9, (pose.vid, pose.lane, pose.pos)


def test_sidecar_keeps_seed_config_timeline_trace_and_outcome(recorded, world):
    rec, live = recorded
    assert (rec.seed, rec.scenario, dict(rec.meta)) == (SEED, None, {"policy": "constant"})
    assert rec.config == world.config
    assert rec.network_files() == (NET_FILE, ROUTE_FILE)
    assert rec.timeline == (OptionSpan("Stop", 0, 10), OptionSpan("KeepLane", 10, 20))
    assert [rec.option_at(k) for k in (0, 9, 10, 19, 20, 21, 60)] == [
        "Stop",
        "Stop",
        "KeepLane",
        "KeepLane",
        "KeepLane",
        None,
        None,
    ]
    for k, (trace, (_, atoms, verdicts)) in enumerate(zip(rec.trace, live, strict=True)):
        assert trace.atoms == {name for name, value in atoms.items() if value}, f"step {k}"
        assert trace.verdicts == tuple(v.value for v in verdicts), f"step {k}"
    assert rec.trace[-1].time == pytest.approx(6.0, abs=1e-12)
    outcome = rec.outcome
    assert (outcome.outcome, outcome.rule, outcome.vehicle, outcome.step) == (Outcome.TIMEOUT, None, None, 60)


def test_finish_leaves_exactly_the_two_files(recorded):
    rec, _ = recorded
    assert sorted(p.name for p in rec.sidecar.parent.iterdir()) == ["ep.fcd.xml", "ep.json"]
    assert json.loads(rec.sidecar.read_text())["fcd"] == "ep.fcd.xml"


def _footprint(pose: VehiclePose, rec: Recording):
    """The footprint from the recorded front-bumper pose alone."""
    info = rec.vehicles[pose.vid]
    heading = math.radians(pose.angle)
    half = info.length / 2
    return box_corners(
        pose.x - half * math.sin(heading), pose.y - half * math.cos(heading), heading, info.length, info.width
    )


def test_collision_names_the_npc_whose_recorded_footprint_overlaps_the_ego(world, tmp_path):
    rec = load_recording(record_episode(world, constant, f"{tmp_path}/new/", seed=10))
    assert rec.sidecar == tmp_path / "new" / "episode-10.json"
    assert rec.outcome.outcome is Outcome.COLLISION and rec.outcome.vehicle is not None
    assert "collision" in rec.trace[-1].atoms
    last = {pose.vid: pose for pose in rec.frames[-1]}
    assert overlap_depth(_footprint(last[EGO_ID], rec), _footprint(last[rec.outcome.vehicle], rec)) > 0.0


def test_violation_names_the_rule_and_unseeded_episodes_get_free_names(world, tmp_path):
    scenario = {"ego": {"lane": 0, "s": -40.0, "speed": 5.0}, "npcs": []}
    first = load_recording(record_episode(world, constant, tmp_path, scenario=scenario))
    second = record_episode(world, constant, tmp_path)
    assert (first.sidecar.name, second.name) == ("episode-0.json", "episode-1.json")
    assert first.scenario == scenario
    assert (first.outcome.outcome, first.outcome.rule) == (Outcome.VIOLATION, "phi1")
    assert first.trace[-1].verdicts[first.rule_names.index("phi1")] == "false"


def test_record_before_start_and_missed_steps_are_errors(world, tmp_path):
    recorder = Recorder(world, tmp_path / "ep")
    world.reset(seed=1)
    message = "Recorder.record() before start(): call start() right after world.reset()."
    with pytest.raises(RecordingError, match=f"^{re.escape(message)}$"):
        recorder.record()
    recorder.start()
    world.step((0.0, 0.0))
    world.step((0.0, 0.0))
    message = (
        "Recorder.record(): the world is at step 2 but the recording at step 0; "
        "call record() once after every world.step()."
    )
    with pytest.raises(RecordingError, match=f"^{re.escape(message)}$"):
        recorder.record()
    with pytest.raises(RecordingError, match=re.escape("Recorder.start(): the world is at step 2 (running)")):
        recorder.start()


def test_lane_and_lane_position_from_the_views_are_sumos(world):
    """The FCD's lane and pos come from the views; SUMO's own reading agrees (lane exactly, pos to 1e-12 m)."""
    rng = np.random.default_rng(1)
    checked = 0
    for seed in range(12):
        world.reset(seed=seed)
        a, rho = rng.uniform(-2.0, 2.0), (rng.uniform(-0.05, 0.05) if seed % 3 == 0 else 0.0)
        while True:
            for view in [world.ego_view, *world.npc_views]:
                lane, pos = sumo_lane(world.intersection, view)
                assert lane == libsumo.vehicle.getLaneID(view.vid), (seed, world.step_count, view.vid)
                assert pos == pytest.approx(libsumo.vehicle.getLanePosition(view.vid), abs=1e-12)
                assert sumo_angle(view.heading) == pytest.approx(libsumo.vehicle.getAngle(view.vid), abs=1e-9)
                checked += 1
            if world.outcome is not Outcome.RUNNING:
                break
            world.step((a, rho))
    assert checked > 1000


def test_each_npc_is_recorded_with_its_profiles_vtype(tmp_path):
    """Replays colour and label NPCs by the vType the recording names: a reckless driver is not 'aggressive'."""
    world = World(WorldConfig(timeout=1.0))
    try:
        recorder = Recorder(world, tmp_path / "ep", seed=1)
        scenario = {
            "ego": {"lane": 0, "s": -40.0, "speed": 0.0},
            "npcs": [
                {"route": "v", "lane": 0, "s": -30.0, "speed": 5.0, "profile": "reckless"},
                {"route": "v", "lane": 1, "s": -30.0, "speed": 5.0, "profile": "cautious"},
                {"route": "h", "lane": 1, "s": -20.0, "speed": 5.0},
            ],
        }
        world.reset(seed=1, scenario=scenario)
        recorder.start()
        world.step(constant(None))
        recorder.record(option="Stop")
        recording = load_recording(recorder.finish())
    finally:
        world.close()
    types = {vid: info.type for vid, info in recording.vehicles.items()}
    assert types == {"ego": "ego", "npc0": "reckless", "npc1": "cautious", "npc2": "aggressive"}
