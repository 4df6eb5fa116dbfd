"""Episode recordings: every vehicle's pose per step as SUMO FCD XML, plus a JSON sidecar.

A recording is two files side by side, `<name>.fcd.xml` and `<name>.json` (DESIGN 8). The FCD file
is SUMO's own floating-car-data format, so SUMO's tools read it too; its numbers are written with
`repr`, so a replay puts every vehicle back exactly where the world had it. The sidecar holds what
FCD cannot: seed, scenario and config (to reproduce the episode), each vehicle's route and size (to
replay it), the option timeline, the atoms and monitor verdicts of every step, and the outcome.

Record with `Recorder` (any loop) or `record_episode` (one episode with a controller); read back
with `load_recording`, which checks the two files against each other.
"""

from __future__ import annotations

import json
import math
import os
import xml.etree.ElementTree as ET
from dataclasses import asdict, dataclass
from pathlib import Path
from types import MappingProxyType
from typing import Any, Callable, Mapping, Sequence
from xml.sax.saxutils import quoteattr

import libsumo
import numpy as np

from wisemove_sumo.config import from_mapping, to_mapping
from wisemove_sumo.errors import ConfigError, WiseMoveError
from wisemove_sumo.networks import NET_FILE, ROUTE_FILE
from wisemove_sumo.provenance import write_atomic
from wisemove_sumo.world.config import WorldConfig
from wisemove_sumo.world.geometry import overlap_depth
from wisemove_sumo.world.vehicles import VehicleView
from wisemove_sumo.world.world import EGO_ID, EGO_TYPE, NPC_TYPE, Outcome, World

FORMAT = "wisemove_sumo.recording/1"
"""The sidecar's `format` value; bump the number when the layout changes."""
FCD_SUFFIX = ".fcd.xml"
SIDECAR_SUFFIX = ".json"
SIDECAR_KEYS = ("format", "fcd", "seed", "scenario", "meta", "config", "steps", "vehicles", "atom_names",
                "rule_names", "timeline", "trace", "outcome")
Controller = Callable[[np.ndarray], Sequence[float]]
"""Anything that maps an observation to the ego's control (a [m/s^2], rho [rad])."""


class RecordingError(WiseMoveError, ValueError):
    """Raised when a recording cannot be written or read: missing, corrupt or inconsistent files."""


# -- what a recording holds --------------------------------------------------------------------
@dataclass(frozen=True)
class VehiclePose:
    """One vehicle at one step, as in an FCD `<vehicle>` element."""

    vid: str
    x: float
    """Front-bumper X [m] (SUMO's reference point)."""
    y: float
    angle: float
    """SUMO angle: degrees clockwise from north, in [0, 360)."""
    type: str
    speed: float
    """[m/s]"""
    pos: float
    """Lane position of the front bumper on `lane` [m]."""
    lane: str
    """SUMO lane id (`W2C_1`, `:C_2_1`, ...)."""


@dataclass(frozen=True)
class VehicleInfo:
    """What a replay needs to insert a vehicle: its vType, route and footprint."""

    type: str
    route: str
    """Route id in the route file (`h` or `v`)."""
    length: float
    """[m]"""
    width: float
    """[m]"""


@dataclass(frozen=True)
class OptionSpan:
    """An option in control from state `start_step` (where it was chosen) to state `end_step`.

    Consecutive spans share their boundary step: `Stop [0, 12]` then `KeepLane [12, 40]`.
    """

    option: str
    start_step: int
    end_step: int


@dataclass(frozen=True)
class StepTrace:
    """The discrete side of one step: which atoms held and what each traffic rule's monitor said."""

    time: float
    """[s] since the episode began."""
    atoms: frozenset[str]
    """The atoms that were true."""
    verdicts: tuple[str, ...]
    """`Verdict` values, aligned with `Recording.rule_names`."""


@dataclass(frozen=True)
class EpisodeOutcome:
    """How the recorded episode ended."""

    outcome: Outcome
    rule: str | None
    """The violated traffic rule (`phi1`...), for VIOLATION."""
    vehicle: str | None
    """The NPC the ego's footprint overlapped, for COLLISION."""
    step: int
    """The last recorded step."""


@dataclass(frozen=True)
class Recording:
    """A loaded, checked recording (see `load_recording`). Step k is `frames[k]` and `trace[k]`."""

    sidecar: Path
    fcd: Path
    seed: int | None
    scenario: Mapping[str, Any] | None
    meta: Mapping[str, Any]
    config: WorldConfig
    vehicles: Mapping[str, VehicleInfo]
    frames: tuple[tuple[VehiclePose, ...], ...]
    """Per step, every vehicle on the network, the ego first."""
    atom_names: tuple[str, ...]
    rule_names: tuple[str, ...]
    timeline: tuple[OptionSpan, ...]
    trace: tuple[StepTrace, ...]
    outcome: EpisodeOutcome

    @property
    def steps(self) -> int:
        """Number of recorded steps, step 0 (right after reset) included."""
        return len(self.frames)

    def option_at(self, step: int) -> str | None:
        """The option choosing the action at `step`; else the one that ended there (the last step), else None."""
        ended = None
        for span in self.timeline:
            if span.start_step <= step < span.end_step:
                return span.option
            if span.end_step == step:
                ended = span.option
        return ended

    def network_files(self) -> tuple[Path, Path]:
        """Net and route file of the recorded config, or the packaged ones where those are gone."""
        net, routes = self.config.net_file, self.config.route_file
        return (net if net.is_file() else NET_FILE), (routes if routes.is_file() else ROUTE_FILE)


# -- paths -------------------------------------------------------------------------------------
def _stem(path: str | Path) -> Path:
    """`runs/ep3`, `runs/ep3.json` and `runs/ep3.fcd.xml` all name the recording `runs/ep3`."""
    path = Path(path)
    for suffix in (FCD_SUFFIX, SIDECAR_SUFFIX):
        if path.name.endswith(suffix):
            return path.with_name(path.name[: -len(suffix)])
    return path


def _named(stem: Path, suffix: str) -> Path:
    return stem.with_name(stem.name + suffix)


def _free_stem(directory: Path, seed: int | None) -> Path:
    """`episode-<seed>` in `directory`, or the first free `episode-<n>` for unseeded episodes."""
    if seed is not None:
        return directory / f"episode-{seed}"
    n = 0
    while _named(directory / f"episode-{n}", SIDECAR_SUFFIX).exists():
        n += 1
    return directory / f"episode-{n}"


# -- writing -----------------------------------------------------------------------------------
def _sumo_angle(heading: float) -> float:
    """SUMO's angle of a heading in radians clockwise from north: degrees in [0, 360)."""
    return math.degrees(heading) % 360.0


def _collided_with(ego: VehicleView, others: Sequence[VehicleView]) -> str | None:
    """The NPC overlapping the ego the most (the same SAT test as the `collision` atom)."""
    ego_corners = ego.corners()
    depths = [(overlap_depth(ego_corners, o.corners()), o.vid) for o in others]
    hits = [hit for hit in depths if hit[0] > 0.0]
    return max(hits)[1] if hits else None


class Recorder:
    """Captures one World episode; `finish()` writes the FCD file and the sidecar.

    >>> recorder = Recorder(world, "runs/ep3", seed=3)          # doctest: +SKIP
    >>> obs = world.reset(seed=3); recorder.start()
    >>> while world.outcome is Outcome.RUNNING:
    ...     obs = world.step(controller(obs)); recorder.record(option="KeepLane")
    >>> recorder.finish()                                       # runs/ep3.json, runs/ep3.fcd.xml

    Args:
        world: the world to record; call `start()` after its `reset`.
        path: a stem (`runs/ep3`, also `runs/ep3.json`) or a directory (existing, or ending in
            `/`), in which the recording is named `episode-<seed>` (`episode-<n>`, the first free
            n, without a seed). Missing folders are made by `finish()`.
        seed: the seed the episode was reset with, stored to reproduce it.
        scenario: the scenario passed to `reset`, if any (JSON data).
        meta: any further JSON data to keep with the recording (policy name, checkpoint...).
    """

    def __init__(self, world: World, path: str | Path, *, seed: int | None = None,
                 scenario: Mapping[str, Any] | None = None, meta: Mapping[str, Any] | None = None):
        self.world = world
        is_dir = Path(path).is_dir() or str(path).endswith(("/", os.sep))
        self.stem = _free_stem(Path(path), seed) if is_dir else _stem(path)
        self.seed = seed
        self.scenario = scenario
        self.meta = dict(meta or {})
        self._frames: list[list[VehiclePose]] = []
        self._vehicles: dict[str, VehicleInfo] = {}
        self._trace: list[dict[str, Any]] = []
        self._timeline: list[dict[str, Any]] = []

    @property
    def sidecar(self) -> Path:
        """Where `finish()` writes the sidecar."""
        return _named(self.stem, SIDECAR_SUFFIX)

    @property
    def fcd(self) -> Path:
        """Where `finish()` writes the FCD file."""
        return _named(self.stem, FCD_SUFFIX)

    def start(self) -> None:
        """Captures step 0; call it right after `world.reset()`.

        Raises:
            RecordingError: the world is not at step 0 of a running episode.
        """
        if self.world.step_count != 0 or self.world.outcome is not Outcome.RUNNING:
            raise RecordingError(f"Recorder.start(): the world is at step {self.world.step_count} "
                                 f"({self.world.outcome.value}); call start() right after world.reset().")
        self._frames, self._vehicles, self._trace, self._timeline = [], {}, [], []
        self._capture()

    def record(self, option: str | None = None) -> None:
        """Captures the step just taken; call it after every `world.step()`.

        Args:
            option: name of the option that chose this step's action (`"Stop"`...), or None.

        Raises:
            RecordingError: `start()` was not called, or a step was not recorded.
        """
        if not self._frames:
            raise RecordingError("Recorder.record() before start(): call start() right after world.reset().")
        step = self.world.step_count
        if step == len(self._frames) - 1 and self.world.outcome is Outcome.SUMO_ERROR:
            return  # SUMO failed: the world did not advance, there is no new state to capture
        if step != len(self._frames):
            raise RecordingError(f"Recorder.record(): the world is at step {step} but the recording at step "
                                 f"{len(self._frames) - 1}; call record() once after every world.step().")
        if option is not None:
            last = self._timeline[-1] if self._timeline else None
            if last is not None and last["option"] == option and last["end_step"] == step - 1:
                last["end_step"] = step
            else:
                self._timeline.append({"option": option, "start_step": step - 1, "end_step": step})
        self._capture()

    def _capture(self) -> None:
        world = self.world
        poses = []
        for view in [world.ego_view, *world.npc_views]:
            vtype = EGO_TYPE if view.vid == EGO_ID else NPC_TYPE
            self._vehicles.setdefault(view.vid, VehicleInfo(vtype, view.route.route_id, view.length, view.width))
            poses.append(VehiclePose(view.vid, view.x, view.y, _sumo_angle(view.heading), vtype, view.speed,
                                     libsumo.vehicle.getLanePosition(view.vid), libsumo.vehicle.getLaneID(view.vid)))
        self._frames.append(poses)
        atoms = world.atoms
        self._trace.append({
            "time": world.time,
            "atoms": [name for name, value in atoms.items() if value],
            "verdicts": [v.value for v in world.rules.verdicts],
        })

    def finish(self) -> Path:
        """Writes both files atomically, the FCD file first, and returns the sidecar's path.

        The sidecar is written last, so a sidecar on disk always names a complete FCD file.

        Raises:
            RecordingError: nothing was recorded (`start()` was not called).
        """
        if not self._frames:
            raise RecordingError("Recorder.finish() before start(): nothing was recorded.")
        world = self.world
        vehicle = None
        if world.outcome is Outcome.COLLISION:
            vehicle = _collided_with(world.ego_view, world.npc_views)
        sidecar = {
            "format": FORMAT,
            "fcd": self.fcd.name,
            "seed": self.seed,
            "scenario": self.scenario,
            "meta": self.meta,
            "config": to_mapping(world.config),
            "steps": len(self._frames),
            "vehicles": {vid: asdict(info) for vid, info in self._vehicles.items()},
            "atom_names": list(world.atoms),
            "rule_names": list(world.rules.names),
            "timeline": self._timeline,
            "trace": self._trace,
            "outcome": {"outcome": world.outcome.value, "rule": world.violated_rule, "vehicle": vehicle,
                        "step": len(self._frames) - 1},
        }
        try:
            text = json.dumps(sidecar, indent=1) + "\n"
        except (TypeError, ValueError) as err:
            raise RecordingError(f"Recorder.finish(): seed, scenario and meta must be JSON data ({err}).") from None
        self.stem.parent.mkdir(parents=True, exist_ok=True)
        write_atomic(self.fcd, fcd_xml(self._frames, world.config.dt))
        write_atomic(self.sidecar, text)
        return self.sidecar


def fcd_xml(frames: Sequence[Sequence[VehiclePose]], dt: float) -> str:
    """SUMO FCD XML of the frames (step k at time k * dt), every number at full precision."""
    lines = ['<?xml version="1.0" encoding="UTF-8"?>', "<fcd-export>"]
    for k, poses in enumerate(frames):
        lines.append(f'    <timestep time="{round(k * dt, 9)!r}">')
        for p in poses:
            lines.append(f'        <vehicle id={quoteattr(p.vid)} x="{p.x!r}" y="{p.y!r}" angle="{p.angle!r}" '
                         f'type={quoteattr(p.type)} speed="{p.speed!r}" pos="{p.pos!r}" lane={quoteattr(p.lane)} '
                         f'slope="0.00"/>')
        lines.append("    </timestep>")
    lines.append("</fcd-export>")
    return "\n".join(lines) + "\n"


def record_episode(world: World, controller: Controller, path: str | Path, *, seed: int | None = None,
                   scenario: Mapping[str, Any] | None = None, meta: Mapping[str, Any] | None = None) -> Path:
    """Runs one episode with `controller(obs) -> (a, rho)` and records it; returns the sidecar's path.

    The episode runs until the world's outcome is not RUNNING (at the latest `config.timeout`).
    """
    recorder = Recorder(world, path, seed=seed, scenario=scenario, meta=meta)
    obs = world.reset(seed=seed, scenario=scenario)
    recorder.start()
    while world.outcome is Outcome.RUNNING:
        obs = world.step(controller(obs))
        recorder.record()
    return recorder.finish()


# -- reading -----------------------------------------------------------------------------------
_REDO = "record the episode again"


def _read_sidecar(path: Path) -> dict[str, Any]:
    if not path.is_file():
        raise RecordingError(f"Recording sidecar {str(path)!r} does not exist; a recording is <name>.json next to "
                             f"<name>{FCD_SUFFIX}: keep the two files together, or {_REDO}.")
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (json.JSONDecodeError, UnicodeDecodeError) as err:
        where = f" at line {err.lineno}, column {err.colno}" if isinstance(err, json.JSONDecodeError) else ""
        raise RecordingError(f"Recording sidecar {str(path)!r} is not valid JSON ({err}{where}); the file is "
                             f"truncated or corrupt: {_REDO}.") from None
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        found = data.get("format") if isinstance(data, dict) else type(data).__name__
        raise RecordingError(f"Recording sidecar {str(path)!r} is not a {FORMAT} sidecar (format {found!r}); "
                             f"pass the .json file that Recorder wrote, or {_REDO}.")
    missing = [key for key in SIDECAR_KEYS if key not in data]
    if missing:
        raise RecordingError(f"Recording sidecar {str(path)!r} lacks the key(s) {', '.join(map(repr, missing))}; "
                             f"the file was edited or cut short: {_REDO}.")
    return data


def _pose(path: Path, k: int, element: ET.Element) -> VehiclePose:
    a = element.attrib
    try:
        return VehiclePose(a["id"], float(a["x"]), float(a["y"]), float(a["angle"]), a["type"], float(a["speed"]),
                           float(a["pos"]), a["lane"])
    except (KeyError, ValueError) as err:
        raise RecordingError(f"FCD file {str(path)!r}, step {k}: vehicle {a.get('id')!r} has a missing or "
                             f"non-numeric attribute ({err}); the file is corrupt: {_REDO}.") from None


def _read_fcd(path: Path, sidecar: Path) -> tuple[tuple[VehiclePose, ...], ...]:
    if not path.is_file():
        raise RecordingError(f"FCD file {str(path)!r} named by sidecar {str(sidecar)!r} does not exist; keep the "
                             f"two files of a recording together, or {_REDO}.")
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as err:
        line, column = err.position
        raise RecordingError(f"FCD file {str(path)!r} is not well-formed XML (line {line}, column {column}); "
                             f"it is truncated or corrupt: {_REDO}.") from None
    if root.tag != "fcd-export":
        raise RecordingError(f"FCD file {str(path)!r} has root <{root.tag}>, not <fcd-export>; pass the file "
                             f"Recorder wrote, or {_REDO}.")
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
        vehicles=MappingProxyType({vid: VehicleInfo(**info) for vid, info in data["vehicles"].items()}),
        frames=frames,
        atom_names=tuple(data["atom_names"]),
        rule_names=rule_names,
        timeline=tuple(OptionSpan(**span) for span in data["timeline"]),
        trace=tuple(StepTrace(float(t["time"]), frozenset(t["atoms"]), tuple(t["verdicts"])) for t in data["trace"]),
        outcome=EpisodeOutcome(Outcome(data["outcome"]["outcome"]), data["outcome"]["rule"],
                               data["outcome"]["vehicle"], int(data["outcome"]["step"])),
    )


def _check_consistent(rec: Recording, declared_steps: Any) -> None:
    counts = {"FCD timesteps": rec.steps, "sidecar 'steps'": declared_steps, "sidecar 'trace'": len(rec.trace),
              "sidecar outcome step + 1": rec.outcome.step + 1}
    if len(set(counts.values())) != 1:
        shown = ", ".join(f"{name} {n}" for name, n in counts.items())
        raise RecordingError(f"Recording {str(rec.sidecar)!r}: the step counts disagree ({shown}); one of the two "
                             f"files belongs to another episode or was cut short: {_REDO}.")
    unknown = sorted({p.vid for frame in rec.frames for p in frame} - set(rec.vehicles))
    if unknown:
        raise RecordingError(f"Recording {str(rec.sidecar)!r}: FCD vehicle(s) {', '.join(unknown)} are missing from "
                             f"the sidecar's 'vehicles'; the files do not belong together: {_REDO}.")
    late = [span for span in rec.timeline if not 0 <= span.start_step <= span.end_step < rec.steps]
    if late:
        raise RecordingError(f"Recording {str(rec.sidecar)!r}: option span {late[0]} lies outside steps 0.."
                             f"{rec.steps - 1}; the sidecar was edited: {_REDO}.")


def load_recording(path: str | Path) -> Recording:
    """Reads a recording (its stem, sidecar or FCD path) and checks the two files against each other.

    Raises:
        RecordingError: a file is missing, corrupt or truncated, a sidecar key is missing or
            malformed, or the files disagree (step counts, vehicles); the message names the file,
            the problem and the fix.
    """
    sidecar = _named(_stem(path), SIDECAR_SUFFIX)
    data = _read_sidecar(sidecar)
    if not isinstance(data["fcd"], str):
        raise RecordingError(f"Recording sidecar {str(sidecar)!r}: 'fcd' must be a file name, got {data['fcd']!r}.")
    frames = _read_fcd(sidecar.parent / data["fcd"], sidecar)
    try:
        recording = _parse(data, sidecar, frames)
    except ConfigError as err:
        raise RecordingError(f"Recording sidecar {str(sidecar)!r}: its config is invalid ({err}).") from None
    except (KeyError, TypeError, ValueError, AttributeError) as err:
        raise RecordingError(f"Recording sidecar {str(sidecar)!r} has a malformed entry ({type(err).__name__}: "
                             f"{err}); the file was edited or corrupted: {_REDO}.") from None
    _check_consistent(recording, data["steps"])
    return recording


__all__ = [
    "EpisodeOutcome",
    "OptionSpan",
    "Recorder",
    "Recording",
    "RecordingError",
    "StepTrace",
    "VehicleInfo",
    "VehiclePose",
    "fcd_xml",
    "load_recording",
    "record_episode",
]
