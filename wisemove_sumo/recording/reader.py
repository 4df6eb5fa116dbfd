"""Reading recordings: `load_recording` parses both files and checks them against each other.

Every problem is a `RecordingError` whose message names the file, what is wrong and the fix.
"""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from pathlib import Path
from types import MappingProxyType
from typing import Any

from wisemove_sumo.errors import ConfigError, RecordingError
from wisemove_sumo.json_config import from_mapping
from wisemove_sumo.recording.format import (
    FCD_SUFFIX,
    FORMAT,
    SIDECAR_KEYS,
    SIDECAR_SUFFIX,
    EpisodeOutcome,
    OptionSpan,
    Recording,
    StepTrace,
    VehicleInfo,
    VehiclePose,
    recording_stem,
    with_suffix,
)
from wisemove_sumo.world.config import WorldConfig
from wisemove_sumo.world.world import Outcome

_REDO = "record the episode again"


def _read_sidecar(path: Path) -> dict[str, Any]:
    if not path.is_file():
        raise RecordingError(
            f"Recording sidecar {str(path)!r} does not exist; a recording is <name>.json next to "
            f"<name>{FCD_SUFFIX}: keep the two files together, or {_REDO}."
        )
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (json.JSONDecodeError, UnicodeDecodeError) as err:
        where = f" at line {err.lineno}, column {err.colno}" if isinstance(err, json.JSONDecodeError) else ""
        raise RecordingError(
            f"Recording sidecar {str(path)!r} is not valid JSON ({err}{where}); the file is "
            f"truncated or corrupt: {_REDO}."
        ) from None
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        found = data.get("format") if isinstance(data, dict) else type(data).__name__
        raise RecordingError(
            f"Recording sidecar {str(path)!r} is not a {FORMAT} sidecar (format {found!r}); "
            f"pass the .json file that Recorder wrote, or {_REDO}."
        )
    missing = [key for key in SIDECAR_KEYS if key not in data]
    if missing:
        raise RecordingError(
            f"Recording sidecar {str(path)!r} lacks the key(s) {', '.join(map(repr, missing))}; "
            f"the file was edited or cut short: {_REDO}."
        )
    return data


def _pose(path: Path, k: int, element: ET.Element) -> VehiclePose:
    a = element.attrib
    try:
        return VehiclePose(
            a["id"],
            float(a["x"]),
            float(a["y"]),
            float(a["angle"]),
            a["type"],
            float(a["speed"]),
            float(a["pos"]),
            a["lane"],
        )
    except (KeyError, ValueError) as err:
        raise RecordingError(
            f"FCD file {str(path)!r}, step {k}: vehicle {a.get('id')!r} has a missing or "
            f"non-numeric attribute ({err}); the file is corrupt: {_REDO}."
        ) from None


def _read_fcd(path: Path, sidecar: Path) -> tuple[tuple[VehiclePose, ...], ...]:
    if not path.is_file():
        raise RecordingError(
            f"FCD file {str(path)!r} named by sidecar {str(sidecar)!r} does not exist; keep the "
            f"two files of a recording together, or {_REDO}."
        )
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as err:
        line, column = err.position
        raise RecordingError(
            f"FCD file {str(path)!r} is not well-formed XML (line {line}, column {column}); "
            f"it is truncated or corrupt: {_REDO}."
        ) from None
    if root.tag != "fcd-export":
        raise RecordingError(
            f"FCD file {str(path)!r} has root <{root.tag}>, not <fcd-export>; pass the file Recorder wrote, or {_REDO}."
        )
    return tuple(tuple(_pose(path, k, v) for v in step.iter("vehicle")) for k, step in enumerate(root.iter("timestep")))


def _parse(data: dict[str, Any], sidecar: Path, frames: tuple[tuple[VehiclePose, ...], ...]) -> Recording:
    """Builds the Recording from checked-present keys; wrong shapes surface as KeyError/TypeError/ValueError."""
    rule_names = tuple(data["rule_names"])
    return Recording(
        sidecar=sidecar,
        fcd=sidecar.parent / data["fcd"],
        seed=data["seed"],
        scenario=data["scenario"],
        meta=MappingProxyType(dict(data["meta"])),
        config=from_mapping(WorldConfig, data["config"]),
        network_source=data.get("network_source"),
        vehicles=MappingProxyType({vid: VehicleInfo(**info) for vid, info in data["vehicles"].items()}),
        frames=frames,
        atom_names=tuple(data["atom_names"]),
        rule_names=rule_names,
        timeline=tuple(OptionSpan(**span) for span in data["timeline"]),
        trace=tuple(
            StepTrace(float(t["time"]), frozenset(t["atoms"]), tuple(t["verdicts"]), bool(t.get("shield", False)))
            for t in data["trace"]
        ),
        outcome=EpisodeOutcome(
            Outcome(data["outcome"]["outcome"]),
            data["outcome"]["rule"],
            data["outcome"]["vehicle"],
            int(data["outcome"]["step"]),
        ),
    )


def _check_consistent(rec: Recording, declared_steps: Any) -> None:
    counts = {
        "FCD timesteps": rec.steps,
        "sidecar 'steps'": declared_steps,
        "sidecar 'trace'": len(rec.trace),
        "sidecar outcome step + 1": rec.outcome.step + 1,
    }
    if len(set(counts.values())) != 1:
        shown = ", ".join(f"{name} {n}" for name, n in counts.items())
        raise RecordingError(
            f"Recording {str(rec.sidecar)!r}: the step counts disagree ({shown}); one of the two "
            f"files belongs to another episode or was cut short: {_REDO}."
        )
    unknown = sorted({p.vid for frame in rec.frames for p in frame} - set(rec.vehicles))
    if unknown:
        raise RecordingError(
            f"Recording {str(rec.sidecar)!r}: FCD vehicle(s) {', '.join(unknown)} are missing from "
            f"the sidecar's 'vehicles'; the files do not belong together: {_REDO}."
        )
    late = [span for span in rec.timeline if not 0 <= span.start_step <= span.end_step < rec.steps]
    if late:
        raise RecordingError(
            f"Recording {str(rec.sidecar)!r}: option span {late[0]} lies outside steps 0.."
            f"{rec.steps - 1}; the sidecar was edited: {_REDO}."
        )


def load_recording(path: str | Path) -> Recording:
    """Reads a recording (its stem, sidecar or FCD path) and checks the two files against each other.

    Raises:
        RecordingError: a file is missing, corrupt or truncated, a sidecar key is missing or
            malformed, or the files disagree (step counts, vehicles); the message names the file,
            the problem and the fix.
    """
    sidecar = with_suffix(recording_stem(path), SIDECAR_SUFFIX)
    data = _read_sidecar(sidecar)
    if not isinstance(data["fcd"], str):
        raise RecordingError(f"Recording sidecar {str(sidecar)!r}: 'fcd' must be a file name, got {data['fcd']!r}.")
    frames = _read_fcd(sidecar.parent / data["fcd"], sidecar)
    try:
        recording = _parse(data, sidecar, frames)
    except ConfigError as err:
        raise RecordingError(f"Recording sidecar {str(sidecar)!r}: its config is invalid ({err}).") from None
    except (KeyError, TypeError, ValueError, AttributeError) as err:
        raise RecordingError(
            f"Recording sidecar {str(sidecar)!r} has a malformed entry ({type(err).__name__}: "
            f"{err}); the file was edited or corrupted: {_REDO}."
        ) from None
    _check_consistent(recording, data["steps"])
    return recording


__all__ = ["RecordingError", "load_recording"]
