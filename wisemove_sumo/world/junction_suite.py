"""The procedural training suite: junctions drawn from a seed, built by netconvert, and episodes on them.

`draw_spec(seed)` draws a `JunctionSpec` (type, 3-5 arms at jittered angles, 1-3 lanes each way,
some arms one-way, a traffic light's program type and layout) from the ranges below; `build(spec)`
writes its plain files and lets the wheel's netconvert build the network, once: the net is cached
by the spec's digest under `resources.cache_dir()/junctions/`, written atomically (`run_netconvert`), and the same
spec gives the same bytes (netconvert's dated header is replaced by one naming the spec).
`draw_episode(seed)` draws a spec, builds it and draws the ego's movement (straight, left or right,
each turn the junction has as likely, then one of its movements), and gives a scenario mapping in
the format of a scenario file: the `paper` scenario's traffic with the `mixed` scenario's drivers,
named by the seed, with the spec in its description. `episode_scenario(seed)` is that as a
`Scenario` for `World(scenario.config)`.
"""

from __future__ import annotations

import hashlib
import importlib.metadata
import json
import math
import tempfile
import xml.etree.ElementTree as ET
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from wisemove_sumo.errors import ConfigError
from wisemove_sumo.json_config import read_json_object
from wisemove_sumo.resources import SCENARIOS, cache_dir
from wisemove_sumo.world.movements import TURNS, movements
from wisemove_sumo.world.network_build import run_netconvert
from wisemove_sumo.world.path_from_net import TURNAROUND, read_net
from wisemove_sumo.world.scenarios import Scenario, scenario_from_mapping

JUNCTION_TYPES = ("priority", "priority_stop", "allway_stop", "right_before_left", "traffic_light")
"""The junction types drawn, each as likely: every type the world has a rule for."""
ARM_COUNTS = (3, 4, 5)
"""Arms a junction has, each count as likely."""
LANE_COUNTS = (1, 2, 3)
"""Lanes of an arm in each direction it carries, each count as likely, drawn per arm and direction."""
ANGLE_JITTER = 0.2
"""Each arm's angle is the even spacing (360 / arms) turned by a uniform share of it in
[-ANGLE_JITTER, ANGLE_JITTER]: neighbouring arms stay at least 0.6 of the spacing apart (43 deg at
five arms), so no two approaches overlap, and a four-arm junction ranges from a square crossing to
a skewed one (72-108 deg between neighbours)."""
MIN_ARM_SEPARATION = 30.0
"""Smallest angle between neighbouring arms a spec may have [deg] (a drawn one has at least 43)."""
ONE_WAY_SHARE = 0.2
"""Probability that an arm is one-way (then in or out, as likely); the draw is repeated until at
least two arms lead in and two lead out, so every incoming arm has a movement that is not a turnaround."""
TLS_TYPES = ("static", "actuated")
"""A traffic light's program type (netconvert's `tlType`): fixed phases, or phases extended by the
detectors SUMO places for actuated programs."""
TLS_LAYOUTS = ("opposites", "incoming")
"""How netconvert groups a traffic light's phases (its `tlLayout`): opposite arms green together
(left turns permissive, `g`), or one arm green at a time."""
ARM_LENGTH = 120.0
"""Distance from the junction's centre to each arm's far end [m]. The shortest edge of the first 100
suite seeds' junctions is 93.3 m long (five arms of three lanes each way make the largest junctions),
enough for the paper's ego start range (60 m before the line, plus the car) and its goal 56.5 m
along the outgoing edge."""
MIN_ARM_LENGTH = 100.0
"""Shortest arm a spec may have [m], so that those ranges fit (see ARM_LENGTH)."""
SPEED = 11.11
"""Speed limit of every lane [m/s]: the paper's 40 km/h, the top of its traffic's speed range."""
JUNCTION = "C"
"""The id of the drawn junction (its arms end at dead-end nodes `A0`, `A1`, ..., by angle)."""
RECIPE = 1
"""Version of the plain files and netconvert options `build` writes: part of the cache key."""
NETCONVERT_OPTIONS = ("--offset.disable-normalization", "true", "--no-turnarounds", "true")
"""The junction stays at the origin (its coordinates are the spec's); no turnarounds (the world
drives none), netconvert's defaults for everything else: junction shapes, radii, connections,
priorities and the signal program are as netconvert builds them from the plain files."""
TRAFFIC_SCENARIO = "paper"
"""The scenario whose world fields (NPC counts, ranges, timeout) the suite's episodes take."""
DRIVERS_SCENARIO = "mixed"
"""The scenario whose driver profiles (aggressive, cautious, reckless) the suite's episodes take."""


@dataclass(frozen=True)
class ArmSpec:
    """One arm of a junction: its direction and its lanes each way (0: one-way the other way)."""

    angle: float
    """Direction from the junction's centre to the arm's far end, degrees clockwise from north."""
    lanes_in: int
    """Lanes towards the junction (0: the arm only leads out)."""
    lanes_out: int
    """Lanes away from the junction (0: the arm only leads in)."""


@dataclass(frozen=True)
class JunctionSpec:
    """Everything `build` needs to make a junction's network; checked on creation."""

    type: str
    """SUMO's junction type, one of JUNCTION_TYPES."""
    arms: tuple[ArmSpec, ...]
    """By angle, 3-5 of them."""
    tls_type: str = ""
    """A traffic light's program type (one of TLS_TYPES); "" for the other types."""
    tls_layout: str = ""
    """A traffic light's phase layout (one of TLS_LAYOUTS); "" for the other types."""
    arm_length: float = ARM_LENGTH
    speed: float = SPEED

    def __post_init__(self) -> None:
        where = f"JunctionSpec {self.type!r}"
        if self.type not in JUNCTION_TYPES:
            raise ConfigError(f"{where}: the type must be one of {list(JUNCTION_TYPES)}.")
        if len(self.arms) not in ARM_COUNTS:
            raise ConfigError(f"{where}: {len(self.arms)} arms; a junction has {ARM_COUNTS[0]}-{ARM_COUNTS[-1]}.")
        for arm in self.arms:
            if not (0.0 <= arm.angle < 360.0):
                raise ConfigError(f"{where}: arm angle {arm.angle} is not in [0, 360) deg.")
            for lanes in (arm.lanes_in, arm.lanes_out):
                if lanes != 0 and lanes not in LANE_COUNTS:
                    raise ConfigError(f"{where}: an arm has {lanes} lanes one way; give 0 or {list(LANE_COUNTS)}.")
        angles = [arm.angle for arm in self.arms]
        if angles != sorted(angles):
            raise ConfigError(f"{where}: list the arms by angle, got {angles}.")
        gaps = [(b - a) % 360.0 for a, b in zip(angles, angles[1:] + angles[:1], strict=True)]
        if min(gaps) < MIN_ARM_SEPARATION:
            raise ConfigError(f"{where}: arms {min(gaps):.1f} deg apart; keep them {MIN_ARM_SEPARATION} deg apart.")
        if sum(a.lanes_in > 0 for a in self.arms) < 2 or sum(a.lanes_out > 0 for a in self.arms) < 2:
            raise ConfigError(f"{where}: at least two arms must lead in and two out (an arm with 0 lanes is one-way).")
        signal = (self.tls_type in TLS_TYPES, self.tls_layout in TLS_LAYOUTS)
        if self.type == "traffic_light" and signal != (True, True):
            raise ConfigError(f"{where}: give tls_type in {list(TLS_TYPES)} and tls_layout in {list(TLS_LAYOUTS)}.")
        if self.type != "traffic_light" and (self.tls_type or self.tls_layout):
            raise ConfigError(f"{where}: tls_type and tls_layout are for traffic lights only; leave them empty.")
        if not (self.arm_length >= MIN_ARM_LENGTH and math.isfinite(self.arm_length)):
            raise ConfigError(f"{where}: arm_length {self.arm_length} m; give at least {MIN_ARM_LENGTH} m.")
        if not (self.speed > 0 and math.isfinite(self.speed)):
            raise ConfigError(f"{where}: speed must be > 0 m/s, got {self.speed}.")

    def as_dict(self) -> dict[str, Any]:
        """The spec as JSON-ready data (`from_dict` reads it back)."""
        data = asdict(self)
        data["arms"] = [asdict(arm) for arm in self.arms]
        return data

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> JunctionSpec:
        """The spec `as_dict` wrote."""
        return cls(**{**data, "arms": tuple(ArmSpec(**arm) for arm in data["arms"])})

    @property
    def digest(self) -> str:
        """A hash of the spec, the SUMO version and RECIPE: what the built net is cached by."""
        text = json.dumps([self.as_dict(), importlib.metadata.version("eclipse-sumo"), RECIPE], sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()[:32]

    def incoming_edge(self, arm: int) -> str:
        """The id of the edge from arm `arm` (its index in `arms`) into the junction."""
        return f"A{arm}{JUNCTION}"

    def outgoing_edge(self, arm: int) -> str:
        """The id of the edge from the junction out along arm `arm`."""
        return f"{JUNCTION}A{arm}"


def _rng(seed: int) -> np.random.Generator:
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ConfigError(f"A junction suite seed must be a whole number >= 0, got {seed!r}.")
    return np.random.default_rng(int(seed))


def _choice(rng: np.random.Generator, options: tuple[Any, ...]) -> Any:
    return options[int(rng.integers(len(options)))]


def _draw_spec(rng: np.random.Generator) -> JunctionSpec:
    kind = _choice(rng, JUNCTION_TYPES)
    count = _choice(rng, ARM_COUNTS)
    spacing = 360.0 / count
    rotation = float(rng.uniform(0.0, 360.0))
    angles = sorted(
        round((rotation + i * spacing + float(rng.uniform(-ANGLE_JITTER, ANGLE_JITTER)) * spacing) % 360.0, 1) % 360.0
        for i in range(count)
    )
    while True:
        ways = [_choice(rng, ("in", "out")) if rng.random() < ONE_WAY_SHARE else "both" for _ in range(count)]
        if sum(w != "out" for w in ways) >= 2 and sum(w != "in" for w in ways) >= 2:
            break
    arms = tuple(
        ArmSpec(
            angle=angle,
            lanes_in=_choice(rng, LANE_COUNTS) if way != "out" else 0,
            lanes_out=_choice(rng, LANE_COUNTS) if way != "in" else 0,
        )
        for angle, way in zip(angles, ways, strict=True)
    )
    if kind != "traffic_light":
        return JunctionSpec(kind, arms)
    return JunctionSpec(kind, arms, tls_type=_choice(rng, TLS_TYPES), tls_layout=_choice(rng, TLS_LAYOUTS))


def draw_spec(seed: int) -> JunctionSpec:
    """The junction of suite seed `seed` (the ranges above, from numpy's generator seeded with it).

    Raises:
        ConfigError: the seed is not a whole number >= 0.
    """
    return _draw_spec(_rng(seed))


def net_path(spec: JunctionSpec) -> Path:
    """Where `build` caches the spec's network."""
    return cache_dir() / "junctions" / f"{spec.digest}.net.xml"


def _plain_files(spec: JunctionSpec, folder: Path) -> list[str]:
    """Writes the spec's node and edge files into `folder`; netconvert's input options for them."""
    nodes = ET.Element("nodes")
    centre = {"id": JUNCTION, "x": "0.00", "y": "0.00", "type": spec.type}
    if spec.tls_type:
        centre.update(tlType=spec.tls_type, tlLayout=spec.tls_layout)
    ET.SubElement(nodes, "node", centre)
    edges = ET.Element("edges")
    for i, arm in enumerate(spec.arms):
        x = spec.arm_length * math.sin(math.radians(arm.angle))
        y = spec.arm_length * math.cos(math.radians(arm.angle))
        ET.SubElement(nodes, "node", {"id": f"A{i}", "x": f"{x:.2f}", "y": f"{y:.2f}", "type": "dead_end"})
        for edge, start, end, lanes in (
            (spec.incoming_edge(i), f"A{i}", JUNCTION, arm.lanes_in),
            (spec.outgoing_edge(i), JUNCTION, f"A{i}", arm.lanes_out),
        ):
            if lanes:
                attributes = {"from": start, "to": end, "numLanes": str(lanes), "speed": f"{spec.speed:g}"}
                ET.SubElement(edges, "edge", {"id": edge, **attributes})
    for name, root in (("junction.nod.xml", nodes), ("junction.edg.xml", edges)):
        ET.indent(root)
        (folder / name).write_text(ET.tostring(root, encoding="unicode") + "\n")
    return ["--node-files", "junction.nod.xml", "--edge-files", "junction.edg.xml"]


def build(spec: JunctionSpec) -> Path:
    """The spec's network, built by netconvert on first use and cached (`net_path`).

    Raises:
        NetconvertError: netconvert failed; its messages are in the error.
    """
    output = net_path(spec)
    if output.is_file():
        return output
    spec_text = json.dumps(spec.as_dict(), sort_keys=True)
    header = f"<!-- Generated by wisemove_sumo.world.junction_suite (recipe {RECIPE}) from {spec_text}. -->\n\n"
    with tempfile.TemporaryDirectory() as tmp:
        options = [*_plain_files(spec, Path(tmp)), *NETCONVERT_OPTIONS]
        return run_netconvert(options, output, Path(tmp), header, f"junction {spec.digest}")


def _draw_movement(net_file: Path, rng: np.random.Generator) -> tuple[str, str, str]:
    """(turn, incoming, outgoing): a turn the junction has, each as likely, then one of its movements."""
    found = [m for m in movements(read_net(str(net_file)), JUNCTION) if m.direction != TURNAROUND]
    turns = tuple(turn for turn in TURNS if any(m.turn == turn for m in found))
    turn = _choice(rng, turns)
    movement = _choice(rng, tuple(m for m in found if m.turn == turn))
    return turn, movement.incoming, movement.outgoing


def _scenario_world(name: str) -> dict[str, Any]:
    return dict(read_json_object(SCENARIOS.resolve(name), what="Scenario file").get("world", {}))


def suite_world() -> dict[str, Any]:
    """The world fields of every episode of the suite: TRAFFIC_SCENARIO's, with DRIVERS_SCENARIO's drivers."""
    return {**_scenario_world(TRAFFIC_SCENARIO), "drivers": _scenario_world(DRIVERS_SCENARIO)["drivers"]}


def draw_episode(seed: int) -> dict[str, Any]:
    """The scenario of suite seed `seed`, as a scenario file's mapping: the junction of `draw_spec(seed)`
    (built), the ego's movement drawn from the same generator after it, and `suite_world()`. Its
    name is `junction-<seed>-<type>-<arms>arms-<turn>`; its description holds the spec.

    Raises:
        ConfigError: the seed is not a whole number >= 0.
        NetconvertError: as `build`.
    """
    rng = _rng(seed)
    spec = _draw_spec(rng)
    net_file = build(spec)
    turn, incoming, outgoing = _draw_movement(net_file, rng)
    return {
        "name": f"junction-{seed}-{spec.type}-{len(spec.arms)}arms-{turn}",
        "description": (
            f"Junction suite seed {seed}: the ego turns {turn} from {incoming} into {outgoing} at "
            f"{json.dumps(spec.as_dict(), sort_keys=True)}"
        ),
        "network": str(net_file),
        "junction": JUNCTION,
        "ego_route": [incoming, outgoing],
        "world": suite_world(),
    }


def episode_scenario(seed: int) -> Scenario:
    """`draw_episode(seed)` as a checked `Scenario` (`World(episode_scenario(seed).config)`)."""
    data = draw_episode(seed)
    return scenario_from_mapping(data, Path(data["network"]).parent, where=data["name"])
