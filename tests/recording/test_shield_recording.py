"""Shield interventions in a recording: the sidecar's per-step `"shield": true`, the reader's
`StepTrace.shielded`, the sumo-gui label's "SHIELD", and `evaluate full` counting them per episode."""

from __future__ import annotations

import json

from wisemove_sumo.evaluation import evaluate_full_trial
from wisemove_sumo.recording import Recorder, load_recording
from wisemove_sumo.recording.replay import _label
from wisemove_sumo.resources import MANUAL_GRAPH
from wisemove_sumo.shield import Shield
from wisemove_sumo.world import Outcome


def test_interventions_are_in_the_sidecar_the_reader_and_the_label(world, tmp_path):
    world.reset(seed=0, scenario={"ego": {"lane": 0, "s": -30.0, "speed": 10.0}, "npcs": []})
    shield = Shield(world)
    recorder = Recorder(world, tmp_path / "ep", seed=0)
    recorder.start()
    shielded = []
    while world.outcome is Outcome.RUNNING and world.step_count < 200:
        decision = shield.step((world.config.ego.a_max, 0.0))
        shielded.append(decision.intervened)
        recorder.record(option="KeepLane", shielded=decision.intervened)
    sidecar = recorder.finish()
    trace = json.loads(sidecar.read_text())["trace"]
    assert [bool(t.get("shield")) for t in trace[1:]] == shielded and any(shielded)
    assert "shield" not in trace[0]
    recording = load_recording(sidecar)
    assert [t.shielded for t in recording.trace[1:]] == shielded
    k = 1 + shielded.index(True)
    assert "SHIELD" in _label(recording, k).splitlines()[0]
    assert "SHIELD" not in _label(recording, 0)


def test_evaluate_full_counts_interventions_per_episode_only_when_shielded(tmp_path):
    shielded = evaluate_full_trial(str(MANUAL_GRAPH), "manual", [2_000_000], shield=True, scenario="mixed")
    plain = evaluate_full_trial(str(MANUAL_GRAPH), "manual", [2_000_000], scenario="mixed")
    assert isinstance(shielded[0]["shield_interventions"], int)
    assert "shield_interventions" not in plain[0]
