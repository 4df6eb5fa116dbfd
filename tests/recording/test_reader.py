"""load_recording: a recording of format 1 as written before the package move loads, and broken ones fail clearly.

`data/format-1/ep.*` was written by the first recorder (`wisemove_sumo.world.recording`, seed 0, a
constant (1, 0) control, a 6 s timeout) with the network paths of that time, which no longer exist.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from wisemove_sumo.recording import OptionSpan, RecordingError, load_recording
from wisemove_sumo.resources import NET_FILE, ROUTE_FILE
from wisemove_sumo.world import Outcome

OLD = Path(__file__).resolve().parent / "data" / "format-1" / "ep.json"


def test_a_format_1_recording_from_before_the_move_loads():
    rec = load_recording(OLD)
    assert (rec.steps, rec.seed, rec.scenario, dict(rec.meta)) == (61, 0, None, {"policy": "constant"})
    assert [len(frame) for frame in rec.frames][::20] == [5, 4, 1, 1]
    assert {vid: (info.type, info.route) for vid, info in rec.vehicles.items()} == {
        "ego": ("ego", "h"),
        "npc0": ("aggressive", "h"),
        "npc1": ("aggressive", "v"),
        "npc2": ("aggressive", "v"),
        "npc3": ("aggressive", "h"),
    }
    assert not rec.config.net_file.exists()
    assert rec.network_files() == (NET_FILE, ROUTE_FILE)
    assert rec.timeline == ()
    assert (rec.outcome.outcome, rec.outcome.step) == (Outcome.TIMEOUT, 60)
    assert load_recording(OLD.with_name("ep.fcd.xml")) == rec == load_recording(OLD.with_name("ep"))


def test_option_spans_load_as_written(tmp_path):
    copy = tmp_path / "ep.json"
    (tmp_path / "ep.fcd.xml").write_bytes(OLD.with_name("ep.fcd.xml").read_bytes())
    data = json.loads(OLD.read_text())
    data["timeline"] = [{"option": "Stop", "start_step": 0, "end_step": 10}]
    copy.write_text(json.dumps(data))
    assert load_recording(copy).timeline == (OptionSpan("Stop", 0, 10),)


# -- broken recordings -----------------------------------------------------------------------------
@pytest.fixture
def copy(tmp_path) -> Path:
    """A fresh copy of the good recording to break; returns its sidecar path."""
    for source in (OLD, OLD.with_name("ep.fcd.xml")):
        (tmp_path / source.name).write_bytes(source.read_bytes())
    return tmp_path / OLD.name


def _edit_sidecar(sidecar: Path, **changes) -> None:
    data = json.loads(sidecar.read_text())
    for key, value in changes.items():
        if value is None:
            del data[key]
        else:
            data[key] = value
    sidecar.write_text(json.dumps(data))


REDO = "record the episode again."


def test_missing_sidecar(copy):
    copy.unlink()
    message = (
        f"Recording sidecar {str(copy)!r} does not exist; a recording is <name>.json next to "
        f"<name>.fcd.xml: keep the two files together, or {REDO}"
    )
    with pytest.raises(RecordingError, match=f"^{re.escape(message)}$"):
        load_recording(copy.with_suffix(""))


def test_missing_fcd(copy):
    fcd = copy.with_name("ep.fcd.xml")
    fcd.unlink()
    message = (
        f"FCD file {str(fcd)!r} named by sidecar {str(copy)!r} does not exist; keep the two files of a "
        f"recording together, or {REDO}"
    )
    with pytest.raises(RecordingError, match=f"^{re.escape(message)}$"):
        load_recording(copy)


def test_truncated_fcd(copy):
    fcd = copy.with_name("ep.fcd.xml")
    text = fcd.read_text()
    fcd.write_text(text[: len(text) // 2])
    pattern = (
        re.escape(f"FCD file {str(fcd)!r} is not well-formed XML (line ")
        + r"\d+, column \d+"
        + re.escape(f"); it is truncated or corrupt: {REDO}")
        + "$"
    )
    with pytest.raises(RecordingError, match=pattern):
        load_recording(fcd)


def test_fcd_with_a_step_less_than_the_sidecar(copy):
    fcd = copy.with_name("ep.fcd.xml")
    text = fcd.read_text()
    last = text.rindex("    <timestep")
    fcd.write_text(text[:last] + "</fcd-export>\n")
    message = (
        f"Recording {str(copy)!r}: the step counts disagree (FCD timesteps 60, sidecar 'steps' 61, "
        f"sidecar 'trace' 61, sidecar outcome step + 1 61); one of the two files belongs to another "
        f"episode or was cut short: {REDO}"
    )
    with pytest.raises(RecordingError, match=f"^{re.escape(message)}$"):
        load_recording(copy)


def test_truncated_sidecar(copy):
    copy.write_text(copy.read_text()[:100])
    pattern = re.escape(f"Recording sidecar {str(copy)!r} is not valid JSON (") + r".* at line \d+, column \d+"
    with pytest.raises(RecordingError, match=pattern + re.escape(f"); the file is truncated or corrupt: {REDO}") + "$"):
        load_recording(copy)


def test_sidecar_missing_keys(copy):
    _edit_sidecar(copy, trace=None, outcome=None)
    message = (
        f"Recording sidecar {str(copy)!r} lacks the key(s) 'trace', 'outcome'; the file was edited or cut short: {REDO}"
    )
    with pytest.raises(RecordingError, match=f"^{re.escape(message)}$"):
        load_recording(copy)


def test_sidecar_with_a_malformed_entry(copy):
    _edit_sidecar(copy, outcome={"outcome": "crashed", "rule": None, "vehicle": None, "step": 60})
    message = (
        f"Recording sidecar {str(copy)!r} has a malformed entry (ValueError: 'crashed' is not a valid "
        f"Outcome); the file was edited or corrupted: {REDO}"
    )
    with pytest.raises(RecordingError, match=f"^{re.escape(message)}$"):
        load_recording(copy)


def test_not_a_recording_sidecar(copy):
    copy.write_text("[1, 2]")
    message = (
        f"Recording sidecar {str(copy)!r} is not a wisemove_sumo.recording/1 sidecar (format 'list'); "
        f"pass the .json file that Recorder wrote, or {REDO}"
    )
    with pytest.raises(RecordingError, match=f"^{re.escape(message)}$"):
        load_recording(copy)
