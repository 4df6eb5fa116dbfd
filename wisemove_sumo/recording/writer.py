"""Writing recordings: `Recorder` captures a World episode step by step, `record_episode` runs and records one.

The recorder reads the world only through its public state (`ego_view`, `npc_views`, `atoms`,
`rules`, `outcome`, `intersection`), never SUMO itself, so it records any World the same way.
SUMO's lane id and lane position, which the FCD format has and the views do not, are computed
from the view's route coordinates (see `sumo_lane`).
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np

from wisemove_sumo.errors import RecordingError
from wisemove_sumo.json_config import to_mapping
from wisemove_sumo.provenance import write_atomic
from wisemove_sumo.recording.format import (
    FCD_SUFFIX,
    FORMAT,
    SIDECAR_SUFFIX,
    VehicleInfo,
    VehiclePose,
    fcd_xml,
    recording_stem,
    with_suffix,
)
from wisemove_sumo.world.geometry import overlap_depth
from wisemove_sumo.world.intersection import Intersection
from wisemove_sumo.world.vehicles import EGO_TYPE, VehicleView
from wisemove_sumo.world.world import EGO_ID, Outcome, World

ObservationPolicy = Callable[[np.ndarray], Sequence[float]]
"""Anything that maps an observation to the ego's control (a [m/s^2], rho [rad])."""


def _free_stem(directory: Path, seed: int | None) -> Path:
    """`episode-<seed>` in `directory`, or the first free `episode-<n>` for unseeded episodes."""
    if seed is not None:
        return directory / f"episode-{seed}"
    n = 0
    while with_suffix(directory / f"episode-{n}", SIDECAR_SUFFIX).exists():
        n += 1
    return directory / f"episode-{n}"


# -- what the FCD needs, from the views ----------------------------------------------------------
def sumo_angle(heading: float) -> float:
    """SUMO's angle of a heading in radians clockwise from north: degrees in [0, 360)."""
    return math.degrees(heading) % 360.0


def sumo_lane(intersection: Intersection, view: VehicleView) -> tuple[str, float]:
    """SUMO's lane id and lane position of the vehicle's front bumper, from its route coordinates.

    Before the stop line the lane is `<incoming edge>_<lane>` (on an upstream edge, the lane it
    continues from: `RoutePath.lane_at`), on the junction the internal lane of that lane's link,
    past it `<outgoing edge>_<lane>`; the position is the distance along it.
    Measured against libsumo's `getLaneID` / `getLanePosition` on 53,434 vehicle-steps of 150
    episodes (random constant controls, some steering off the road): the same lane every time,
    positions within 1.5e-14 m.
    """
    route = view.route
    edge, pos = route.lane_position(view.s)
    if edge == "":
        return intersection.internal_lanes[(route.route_id, view.lane)], pos
    index = view.lane if edge in (route.incoming.edge, route.outgoing.edge) else route.lane_at(view.s, view.lane)[1]
    return f"{edge}_{index}", pos


def _collided_with(ego: VehicleView, others: Sequence[VehicleView]) -> str | None:
    """The NPC overlapping the ego the most (the same SAT test as the `collision` atom)."""
    ego_corners = ego.corners()
    depths = [(overlap_depth(ego_corners, o.corners()), o.vid) for o in others]
    hits = [hit for hit in depths if hit[0] > 0.0]
    return max(hits)[1] if hits else None


# -- writing -----------------------------------------------------------------------------------
class Recorder:
    """Captures one World episode; `finish()` writes the FCD file and the sidecar.

    >>> recorder = Recorder(world, "runs/ep3", seed=3)          # doctest: +SKIP
    >>> obs = world.reset(seed=3); recorder.start()             # doctest: +SKIP
    >>> while world.outcome is Outcome.RUNNING:                 # doctest: +SKIP
    ...     obs = world.step(controller(obs)); recorder.record(option="KeepLane")
    >>> recorder.finish()                                       # doctest: +SKIP

    Args:
        world: the world to record; call `start()` after its `reset`.
        path: a stem (`runs/ep3`, also `runs/ep3.json`) or a directory (existing, or ending in
            `/`), in which the recording is named `episode-<seed>` (`episode-<n>`, the first free
            n, without a seed). Missing folders are made by `finish()`.
        seed: the seed the episode was reset with, stored to reproduce it.
        scenario: the scenario passed to `reset`, if any (JSON data).
        meta: any further JSON data to keep with the recording (policy name, checkpoint...).
    """

    def __init__(
        self,
        world: World,
        path: str | Path,
        *,
        seed: int | None = None,
        scenario: Mapping[str, Any] | None = None,
        meta: Mapping[str, Any] | None = None,
    ) -> None:
        self.world = world
        is_dir = Path(path).is_dir() or str(path).endswith(("/", os.sep))
        self.stem = _free_stem(Path(path), seed) if is_dir else recording_stem(path)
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
        return with_suffix(self.stem, SIDECAR_SUFFIX)

    @property
    def fcd(self) -> Path:
        """Where `finish()` writes the FCD file."""
        return with_suffix(self.stem, FCD_SUFFIX)

    def start(self) -> None:
        """Captures step 0; call it right after `world.reset()`.

        Raises:
            RecordingError: the world is not at step 0 of a running episode.
        """
        if self.world.step_count != 0 or self.world.outcome is not Outcome.RUNNING:
            raise RecordingError(
                f"Recorder.start(): the world is at step {self.world.step_count} "
                f"({self.world.outcome.value}); call start() right after world.reset()."
            )
        self._frames, self._vehicles, self._trace, self._timeline = [], {}, [], []
        self._capture()

    def record(self, option: str | None = None, shielded: bool = False) -> None:
        """Captures the step just taken; call it after every `world.step()`.

        Args:
            option: name of the option that chose this step's action (`"Stop"`...), or None.
            shielded: the runtime shield applied its fallback instead of the controller's action in
                this step (stored as the step's `"shield": true` in the sidecar's trace).

        Raises:
            RecordingError: `start()` was not called, or a step was not recorded.
        """
        if not self._frames:
            raise RecordingError("Recorder.record() before start(): call start() right after world.reset().")
        step = self.world.step_count
        if step == len(self._frames) - 1 and self.world.outcome is Outcome.SUMO_ERROR:
            return  # SUMO failed: the world did not advance, there is no new state to capture
        if step != len(self._frames):
            raise RecordingError(
                f"Recorder.record(): the world is at step {step} but the recording at step "
                f"{len(self._frames) - 1}; call record() once after every world.step()."
            )
        if option is not None:
            last = self._timeline[-1] if self._timeline else None
            if last is not None and last["option"] == option and last["end_step"] == step - 1:
                last["end_step"] = step
            else:
                self._timeline.append({"option": option, "start_step": step - 1, "end_step": step})
        self._capture(shielded)

    def _capture(self, shielded: bool = False) -> None:
        world = self.world
        poses = []
        for view in [world.ego_view, *world.npc_views]:
            vtype = EGO_TYPE if view.vid == EGO_ID else world.npc_vtype(view.vid)
            self._vehicles.setdefault(view.vid, VehicleInfo(vtype, view.route.route_id, view.length, view.width))
            lane, pos = sumo_lane(world.intersection, view)
            poses.append(VehiclePose(view.vid, view.x, view.y, sumo_angle(view.heading), vtype, view.speed, pos, lane))
        self._frames.append(poses)
        atoms = world.atoms
        entry: dict[str, Any] = {
            "time": world.time,
            "atoms": [name for name, value in atoms.items() if value],
            "verdicts": [v.value for v in world.rules.verdicts],
        }
        if shielded:
            entry["shield"] = True
        self._trace.append(entry)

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
            "network_source": str(world.network_source),
            "steps": len(self._frames),
            "vehicles": {vid: asdict(info) for vid, info in self._vehicles.items()},
            "atom_names": list(world.atoms),
            "rule_names": list(world.rules.names),
            "timeline": self._timeline,
            "trace": self._trace,
            "outcome": {
                "outcome": world.outcome.value,
                "rule": world.violated_rule,
                "vehicle": vehicle,
                "step": len(self._frames) - 1,
            },
        }
        try:
            text = json.dumps(sidecar, indent=1) + "\n"
        except (TypeError, ValueError) as err:
            raise RecordingError(f"Recorder.finish(): seed, scenario and meta must be JSON data ({err}).") from None
        self.stem.parent.mkdir(parents=True, exist_ok=True)
        write_atomic(self.fcd, fcd_xml(self._frames, world.config.dt))
        write_atomic(self.sidecar, text)
        return self.sidecar


def record_episode(
    world: World,
    controller: ObservationPolicy,
    path: str | Path,
    *,
    seed: int | None = None,
    scenario: Mapping[str, Any] | None = None,
    meta: Mapping[str, Any] | None = None,
) -> Path:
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


__all__ = ["ObservationPolicy", "Recorder", "RecordingError", "record_episode", "sumo_angle", "sumo_lane"]
