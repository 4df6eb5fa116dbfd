"""A junction's right-of-way logic as SUMO built it: its arms, its links and their request bits.

Frozen dataclasses, filled once from the network by `network.read_junctions`; nothing here calls
SUMO. A link is one lane-to-lane connection from a normal incoming lane through the junction's
internal lane(s) to a normal outgoing lane, numbered by SUMO's link index.

**Bit order of `<request>`.** In `<request index="i" response="..." foes="...">` the string's last
character is link 0: character `n - 1 - j` of link i's `response` is 1 when link i must yield to
link j, and of its `foes` when the two links conflict at all. sumolib reads them so
(`Node.forbids(prohibitor, prohibited)` tests `response[prohibited][-(prohibitor + 1)]`,
`Node.areFoes` likewise), and the packaged two-way stop shows it: its stop-sign links 2 and 3
(state `s`) have `response="0011"`, the bits of the priority links 0 and 1 (state `M`, whose
`response` is `0000`). tests/world/junctions/test_network.py checks it on every generated type.
"""

from __future__ import annotations

from dataclasses import dataclass

Point = tuple[float, float]

RED_STATES = frozenset("ru")
"""Signal states a vehicle may not pass: red and red-yellow."""
STOP_STATES = frozenset("sw")
"""Link states whose vehicles must stop at the line before going: stop sign, all-way stop."""


@dataclass(frozen=True)
class Arm:
    """One edge at the junction, coming in or going out."""

    edge: str
    incoming: bool
    angle: float
    """Direction of travel where the edge meets the junction, degrees clockwise from north."""
    lanes: tuple[str, ...]
    """Its lane ids, by SUMO index (0 = rightmost)."""
    car_lanes: tuple[str, ...]
    """Those of its lanes a passenger car may use."""


@dataclass(frozen=True)
class Link:
    """One connection through the junction, with its request bits."""

    index: int
    """SUMO's link index at the junction (the request row)."""
    from_lane: str
    to_lane: str
    via: tuple[str, ...]
    """The internal lanes it crosses, in driving order (a turn that waits inside the junction has two)."""
    direction: str
    """`s` straight, `l`/`r` left/right, `L`/`R` partially left/right, `t` turnaround."""
    state: str
    """The link's state in the network file (at a traffic light: `O`; the live state is the signal's)."""
    tls: str
    """Id of the traffic light controlling it, or "" for none."""
    tls_index: int
    """Its index in the traffic light's state string, or -1."""
    response: frozenset[int]
    """Indices of the links this one must yield to (its `response` bits)."""
    foes: frozenset[int]
    """Indices of the links it conflicts with (its `foes` bits)."""
    crossings: frozenset[int]
    """Request indices of the pedestrian crossings it must yield to (not links; the world has no
    pedestrians yet, so no rule reads them)."""
    shape: tuple[Point, ...]
    """The centre line of its internal lanes, stop line to the outgoing lane."""
    length: float
    """Length of its internal lanes together [m]."""
    width: float
    """Width of its (first) internal lane [m]."""
    speed_limit: float
    """Speed limit of its incoming lane [m/s]."""
    cars: bool
    """A passenger car may drive it (from lane, internal lanes and to lane all allow one)."""

    @property
    def from_edge(self) -> str:
        return self.from_lane.rsplit("_", 1)[0]

    @property
    def from_index(self) -> int:
        """SUMO's index of `from_lane` on its edge (0 = rightmost)."""
        return int(self.from_lane.rsplit("_", 1)[1])

    @property
    def to_index(self) -> int:
        return int(self.to_lane.rsplit("_", 1)[1])

    @property
    def to_edge(self) -> str:
        return self.to_lane.rsplit("_", 1)[0]


@dataclass(frozen=True)
class ConflictArea:
    """Where a link's path meets a foe link's path."""

    foe: int
    """The foe link's index."""
    kind: str
    """`crossing` (the centre lines cross), `merging` (both end on one lane) or `adjacent` (SUMO calls
    them foes but the centre lines never meet: the nearest points of the two paths)."""
    s: float
    """Distance from the link's stop line along its path to the conflict point [m]."""
    foe_s: float
    """Distance from the foe's stop line along its path to the conflict point [m]."""


@dataclass(frozen=True)
class Junction:
    """One junction of the network: its type, arms, links and their conflict areas."""

    id: str
    type: str
    """SUMO's junction type (`priority`, `allway_stop`, `traffic_light`, ...)."""
    centre: Point
    shape: tuple[Point, ...]
    arms: tuple[Arm, ...]
    links: tuple[Link, ...]
    """By link index: `links[i].index == i`."""
    conflicts: tuple[tuple[ConflictArea, ...], ...]
    """Per link index, its conflict areas with each of its foes, nearest its stop line first."""
    internal_lanes: bool
    """The network has internal lanes here (built without `--no-internal-links`)."""

    @property
    def incoming(self) -> tuple[Arm, ...]:
        return tuple(arm for arm in self.arms if arm.incoming)

    @property
    def outgoing(self) -> tuple[Arm, ...]:
        return tuple(arm for arm in self.arms if not arm.incoming)

    def link_between(self, from_lane: str, to_lane: str) -> Link | None:
        """The link from `from_lane` to `to_lane`, or None."""
        return next((k for k in self.links if k.from_lane == from_lane and k.to_lane == to_lane), None)

    def link_of_lane(self, lane: str) -> Link | None:
        """The link whose internal lanes include `lane`, or None."""
        return next((k for k in self.links if lane in k.via), None)
