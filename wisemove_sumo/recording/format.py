"""What a recording is on disk and in memory: SUMO FCD XML plus a JSON sidecar, and their dataclasses.

A recording is two files side by side, `<name>.fcd.xml` and `<name>.json`. The FCD file is SUMO's
own floating-car-data format (`<fcd-export><timestep time><vehicle id x y angle type speed pos
lane slope/>`), so SUMO's tools read it too; its numbers are written with `repr`, so a replay puts
every vehicle back exactly where the world had it. The sidecar holds what FCD cannot: seed,
scenario and config (to reproduce the episode), each vehicle's route and size (to replay it), the
option timeline, the atoms and monitor verdicts of every step, and the outcome.

The sidecar's keys (`SIDECAR_KEYS`) and its `format` value (`FORMAT`) are the schema version: a
reader must keep loading every file written under the same `FORMAT`, so a key added later has to
be optional when read: `network_source` (the network the scenario named, of which `config.net_file`
may be the cut-out) is.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any
from xml.sax.saxutils import quoteattr

from wisemove_sumo.errors import RecordingError
from wisemove_sumo.resources import NETWORK_DIR, ROUTE_FILE
from wisemove_sumo.world.config import WorldConfig
from wisemove_sumo.world.network_setup import fitting_routes
from wisemove_sumo.world.world import Outcome

FORMAT = "wisemove_sumo.recording/1"
"""The sidecar's `format` value; bump the number when the layout changes incompatibly."""
FCD_SUFFIX = ".fcd.xml"
SIDECAR_SUFFIX = ".json"
SIDECAR_KEYS = (
    "format",
    "fcd",
    "seed",
    "scenario",
    "meta",
    "config",
    "steps",
    "vehicles",
    "atom_names",
    "rule_names",
    "timeline",
    "trace",
    "outcome",
)
"""The keys every sidecar of `FORMAT` has."""
FCD_SLOPE = "0.00"
"""The `slope` attribute of every FCD vehicle: the network is flat."""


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
    shielded: bool = False
    """The runtime shield replaced the controller's action in the step that led here (the sidecar's
    optional per-step `"shield": true`; absent in recordings from before the shield)."""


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
    """The scenario passed to `World.reset` (JSON data), if any."""
    meta: Mapping[str, Any]
    """Any JSON data the recorder was given (policy name, checkpoint...)."""
    config: WorldConfig
    vehicles: Mapping[str, VehicleInfo]
    frames: tuple[tuple[VehiclePose, ...], ...]
    """Per step, every vehicle on the network, the ego first."""
    atom_names: tuple[str, ...]
    rule_names: tuple[str, ...]
    timeline: tuple[OptionSpan, ...]
    trace: tuple[StepTrace, ...]
    outcome: EpisodeOutcome
    network_source: str | None = None
    """The network the episode's scenario named (`config.net_file` is the file SUMO ran: the same,
    or the cut-out of its junction); None in recordings made before it was recorded."""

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
        """Net and route file of the recorded config: the recorded paths, else the packaged files of
        those names (a recording from another checkout); a route file that is gone is the packaged
        one, as far as it fits the network (its vTypes).

        Raises:
            RecordingError: the network is neither there nor packaged (the message names the file the
                replay needs and, for a cut-out, how to build it again).
        """
        net, routes = self.config.net_file, self.config.route_file
        if not net.is_file():
            packaged = NETWORK_DIR / net.name
            if not packaged.is_file():
                source = self.network_source
                how = (
                    f"; it is the cut-out of junction {self.config.junction!r} of {source!r}: the world builds it "
                    f"again from that file (World with net_file={source!r}, junction={self.config.junction!r})"
                    if source is not None and Path(source) != net
                    else ""
                )
                raise RecordingError(
                    f"Recording {str(self.sidecar)!r} needs the SUMO network {str(net)!r}, which is not on this "
                    f"machine{how}. Copy the file there to replay it."
                )
            net = packaged
        if not routes.is_file():
            routes = fitting_routes(ROUTE_FILE, net)
        return net, routes


# -- paths -------------------------------------------------------------------------------------
def recording_stem(path: str | Path) -> Path:
    """`runs/ep3`, `runs/ep3.json` and `runs/ep3.fcd.xml` all name the recording `runs/ep3`."""
    path = Path(path)
    for suffix in (FCD_SUFFIX, SIDECAR_SUFFIX):
        if path.name.endswith(suffix):
            return path.with_name(path.name[: -len(suffix)])
    return path


def with_suffix(stem: Path, suffix: str) -> Path:
    """The file of the recording `stem` ending in `suffix` (`FCD_SUFFIX` or `SIDECAR_SUFFIX`)."""
    return stem.with_name(stem.name + suffix)


# -- the FCD file ------------------------------------------------------------------------------
def fcd_xml(frames: Sequence[Sequence[VehiclePose]], dt: float) -> str:
    """SUMO FCD XML of the frames (step k at time k * dt), every number at full precision."""
    lines = ['<?xml version="1.0" encoding="UTF-8"?>', "<fcd-export>"]
    for k, poses in enumerate(frames):
        lines.append(f'    <timestep time="{round(k * dt, 9)!r}">')
        for p in poses:
            lines.append(
                f'        <vehicle id={quoteattr(p.vid)} x="{p.x!r}" y="{p.y!r}" angle="{p.angle!r}" '
                f'type={quoteattr(p.type)} speed="{p.speed!r}" pos="{p.pos!r}" lane={quoteattr(p.lane)} '
                f'slope="{FCD_SLOPE}"/>'
            )
        lines.append("    </timestep>")
    lines.append("</fcd-export>")
    return "\n".join(lines) + "\n"


__all__ = [
    "FCD_SUFFIX",
    "FORMAT",
    "SIDECAR_KEYS",
    "SIDECAR_SUFFIX",
    "EpisodeOutcome",
    "OptionSpan",
    "Recording",
    "StepTrace",
    "VehicleInfo",
    "VehiclePose",
    "fcd_xml",
    "recording_stem",
    "with_suffix",
]
