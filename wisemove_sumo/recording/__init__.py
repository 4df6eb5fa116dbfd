"""Episode recordings and their replay: SUMO FCD XML plus a JSON sidecar, replayed in sumo-gui.

* `format`: what a recording is (`Recording`, `VehiclePose`, ...), the file layout and its version;
* `writer`: `Recorder` and `record_episode` capture a World episode;
* `reader`: `load_recording` reads one back and checks its two files against each other;
* `replay`: `replay` plays it in sumo-gui, interactively or into screenshots and a GIF.

This package builds on `wisemove_sumo.world` and the base modules only (never on options,
backends, the hierarchy, the planner, evaluation or training), so anything may record.
"""

from wisemove_sumo.errors import RecordingError, ReplayError
from wisemove_sumo.recording.format import (
    FCD_SUFFIX,
    FORMAT,
    SIDECAR_SUFFIX,
    EpisodeOutcome,
    OptionSpan,
    Recording,
    StepTrace,
    VehicleInfo,
    VehiclePose,
    fcd_xml,
)
from wisemove_sumo.recording.reader import load_recording
from wisemove_sumo.recording.replay import ReplayResult, ReplaySettings, replay, virtual_display, write_gif
from wisemove_sumo.recording.writer import ObservationPolicy, Recorder, record_episode

__all__ = [
    "FCD_SUFFIX",
    "FORMAT",
    "SIDECAR_SUFFIX",
    "EpisodeOutcome",
    "ObservationPolicy",
    "OptionSpan",
    "Recorder",
    "Recording",
    "RecordingError",
    "ReplayError",
    "ReplayResult",
    "ReplaySettings",
    "StepTrace",
    "VehicleInfo",
    "VehiclePose",
    "fcd_xml",
    "load_recording",
    "record_episode",
    "replay",
    "virtual_display",
    "write_gif",
]
