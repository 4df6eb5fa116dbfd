"""The recording format without SUMO: file names, the FCD text, option spans, network fallback."""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from dataclasses import replace
from pathlib import Path

import pytest

from wisemove_sumo.errors import RecordingError
from wisemove_sumo.recording import (
    FCD_SUFFIX,
    SIDECAR_SUFFIX,
    EpisodeOutcome,
    OptionSpan,
    Recording,
    StepTrace,
    VehicleInfo,
    VehiclePose,
    fcd_xml,
)
from wisemove_sumo.recording.format import recording_stem, with_suffix
from wisemove_sumo.resources import ROUTE_FILE, TWO_WAY_STOP_NET_FILE
from wisemove_sumo.world import Outcome, WorldConfig

POSE = VehiclePose("ego", -45.80947296069344, 1.75, 90.0, "ego", 9.902159308443066, 29.190527039306556, "W2C_1")


def _recording(timeline: tuple[OptionSpan, ...], config: WorldConfig | None = None) -> Recording:
    steps = 6
    return Recording(
        sidecar=Path("ep.json"),
        fcd=Path("ep.fcd.xml"),
        seed=0,
        scenario=None,
        meta={},
        config=config or WorldConfig(),
        vehicles={"ego": VehicleInfo("ego", "h", 4.5, 1.8)},
        frames=((POSE,),) * steps,
        atom_names=(),
        rule_names=(),
        timeline=timeline,
        trace=tuple(StepTrace(k * 0.1, frozenset(), ()) for k in range(steps)),
        outcome=EpisodeOutcome(Outcome.TIMEOUT, None, None, steps - 1),
    )


def test_a_stem_sidecar_and_fcd_path_name_the_same_recording():
    for path in ("runs/ep3", "runs/ep3.json", "runs/ep3.fcd.xml", Path("runs/ep3.json")):
        assert recording_stem(path) == Path("runs/ep3")
    assert recording_stem("runs/ep.3") == Path("runs/ep.3")
    assert with_suffix(Path("runs/ep3"), FCD_SUFFIX) == Path("runs/ep3.fcd.xml")
    assert with_suffix(Path("runs/ep3"), SIDECAR_SUFFIX) == Path("runs/ep3.json")


def test_fcd_xml_is_sumo_fcd_at_full_precision():
    other = replace(POSE, vid='n"0&', type="aggressive", lane=":C_2_1")
    text = fcd_xml([[POSE, other], [POSE]], 0.1)
    assert text.splitlines()[:4] == [
        '<?xml version="1.0" encoding="UTF-8"?>',
        "<fcd-export>",
        '    <timestep time="0.0">',
        '        <vehicle id="ego" x="-45.80947296069344" y="1.75" angle="90.0" type="ego" speed="9.902159308443066" '
        'pos="29.190527039306556" lane="W2C_1" slope="0.00"/>',
    ]
    root = ET.fromstring(text)
    assert [t.get("time") for t in root.iter("timestep")] == ["0.0", "0.1"]
    assert [v.get("id") for v in root.iter("vehicle")] == ["ego", 'n"0&', "ego"]
    assert float(root.find("timestep/vehicle").get("x")) == POSE.x


def test_option_at_prefers_the_span_that_chooses_the_step():
    rec = _recording((OptionSpan("Stop", 0, 2), OptionSpan("KeepLane", 2, 5)))
    assert [rec.option_at(k) for k in range(6)] == ["Stop", "Stop", "KeepLane", "KeepLane", "KeepLane", "KeepLane"]
    assert _recording((OptionSpan("Stop", 0, 2),)).option_at(4) is None
    assert rec.steps == 6


def test_network_files_fall_back_to_the_packaged_ones_of_those_names(tmp_path):
    assert _recording(()).network_files() == (WorldConfig().net_file, WorldConfig().route_file)
    moved = WorldConfig(net_file=tmp_path / "two-way-stop.net.xml", route_file=tmp_path / "gone.rou.xml")
    assert _recording((), moved).network_files() == (TWO_WAY_STOP_NET_FILE, ROUTE_FILE)


def test_a_network_that_is_gone_names_the_file_the_replay_needs(tmp_path):
    gone = WorldConfig(net_file=tmp_path / "cut.net.xml", junction="B1")
    recording = replace(_recording((), gone), network_source="/data/city.net.xml.gz")
    with pytest.raises(
        RecordingError,
        match=re.escape(
            f"needs the SUMO network '{tmp_path / 'cut.net.xml'}', which is not on this machine; "
            "it is the cut-out of junction 'B1' of '/data/city.net.xml.gz'"
        ),
    ):
        recording.network_files()
