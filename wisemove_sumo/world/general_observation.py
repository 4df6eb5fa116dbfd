"""The junction-general observation's layout: its entries, their names, scales and meanings, its
space, and the scaling of a step's values (docs/observation.md); `general_observer` fills it.

The paper's model set keeps its own observation (`observation.py`, absolute x and y); this one holds
only what any junction has: the ego in its route frame, the conflict areas of its link, the rule in
force there, and the most relevant other vehicles in the ego's frame with their relation to its path.

Every entry is a float in SI units divided by its `Entry.scale` and clipped to [-1, 1] (flags are 0
or 1); an absent vehicle or conflict area is all zeros, its `present` flag included. `FIELDS`
names the entries in order, `ENTRIES` gives each one's scale, unit and meaning (the names in
backquotes there are `general_observer`'s: `GeneralObserver.lane_centre`, `signal_times`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

if TYPE_CHECKING:
    import gymnasium


class Entry(NamedTuple):
    """One observation entry: its name, the scale its SI value is divided by, its unit and meaning."""

    name: str
    scale: float
    unit: str
    meaning: str


def _flag(name: str, meaning: str) -> Entry:
    return Entry(name, 1.0, "0/1", meaning)


DISTANCE = 100.0
"""Scale of distances along the path and between vehicles [m]."""
SPEED = 20.0
"""Scale of speeds [m/s] (72 km/h)."""
CURVATURE = 0.25
"""Scale of curvatures [1/m]: a 4 m radius, tighter than any car turn."""
CLOCK = 60.0
"""Scale of waiting and signal times [s] (the episode's timeout)."""
ARRIVAL = 10.0
"""Scale of times to a conflict area [s], and the horizon of the foes ranked by it: beyond 10 s a foe
is as good as absent."""
LANES = 3.0
"""Scale of lane counts."""

CURVATURE_AHEAD = (0.0, 10.0, 20.0, 40.0)
"""Distances ahead of the ego's front bumper at which the path's curvature is read [m]."""
MAX_AREAS = 4
"""Conflict areas of the ego's link in the observation, nearest first."""
MAX_VEHICLES = 8
"""Other vehicles in the observation, most relevant first (see the module docstring)."""


def _ego_entries(a_max: float, psi_max: float, rho_max: float) -> tuple[Entry, ...]:
    return (
        Entry("speed", SPEED, "m/s", "the ego's speed"),
        Entry("accel", a_max, "m/s^2", "its acceleration of the last step (scale: the ego's a_max)"),
        Entry("steer", psi_max, "rad", "its steering angle (scale: psi_max)"),
        Entry("steer_rate", rho_max, "rad/s", "its steering rate of the last step (scale: rho_max)"),
        Entry("lateral", 10.0, "m", "front bumper's offset left of the route path's centre line"),
        Entry("lane_offset", 2.0, "m", "front bumper's offset left of its lane's centre (`lane_centre`)"),
        Entry("heading_error", math.pi, "rad", "heading minus the path's at the front bumper, wrapped to [-pi, pi)"),
        *(
            Entry(f"curvature_{d:g}", CURVATURE, "1/m", f"the path's curvature {d:g} m ahead, positive turning left")
            for d in CURVATURE_AHEAD
        ),
        Entry("to_stop_line", DISTANCE, "m", "distance along the path to the stop line (negative past it)"),
        Entry("to_exit", DISTANCE, "m", "distance to the junction's exit (negative past it)"),
        Entry("to_goal", DISTANCE, "m", "distance to the goal line (negative past it)"),
        Entry("lanes_left", LANES, "lanes", "lanes to the left of the ego's on its edge"),
        Entry("lanes_right", LANES, "lanes", "lanes to the right of the ego's on its edge"),
        Entry(
            "lane_change",
            LANES,
            "lanes",
            "lane changes to the nearest incoming lane that continues the movement, positive to the left "
            "(0 in one, and past the stop line)",
        ),
        _flag("has_entered_stop_region", "the ego has entered its stop region this episode"),
        _flag("has_stopped_in_stop_region", "it has stopped there"),
        Entry("waited", CLOCK, "s", "time waiting in the stop region by SUMO's clock (0 when not waiting)"),
        *(
            entry
            for k in range(MAX_AREAS)
            for entry in (
                _flag(f"area{k}:present", f"conflict area {k} of the ego's link, nearest first, its rear not past it"),
                Entry(f"area{k}:distance", DISTANCE, "m", f"from the front bumper along the path to area {k}"),
                _flag(f"area{k}:priority", f"a foe link with priority over the ego's now crosses area {k}"),
            )
        ),
        _flag("must_stop", "the rule: the ego must stop at its line (stop sign, all-way stop, red, stoppable yellow)"),
        _flag("must_yield", "a foe with priority can reach a shared conflict area within the critical gap"),
        _flag("may_go", "the rule lets the ego enter now"),
        _flag("has_way", "the world's right of way, latched once gained (the `highest_priority` atom)"),
        Entry("critical_gap", ARRIVAL, "s", "the gap the ego's link needs before a yielding move"),
        _flag("signalised", "a traffic light controls the ego's link"),
        _flag("red", "its signal is red or red-yellow (r, u)"),
        _flag("yellow", "its signal is yellow (y, Y)"),
        _flag("green", "its signal is green with priority (G)"),
        _flag("green_permissive", "its signal is green without priority (g: yield to the response links)"),
        Entry("time_in_state", CLOCK, "s", "how long the ego's link has shown its letter (`signal_times`)"),
        Entry("time_to_change", CLOCK, "s", "how long until it shows another letter (`signal_times`)"),
    )


VEHICLE_ENTRIES: tuple[Entry, ...] = (
    _flag("present", "a vehicle fills this slot"),
    Entry("x", DISTANCE, "m", "its footprint centre ahead of the ego's, along the ego's heading"),
    Entry("y", DISTANCE, "m", "its footprint centre left of the ego's"),
    Entry("vx", SPEED, "m/s", "its velocity minus the ego's, along the ego's heading"),
    Entry("vy", SPEED, "m/s", "the same, to the ego's left"),
    Entry("heading", math.pi, "rad", "its heading relative to the ego's, positive to the left, in [-pi, pi)"),
    Entry("length", 20.0, "m", "its length"),
    _flag("same_lane_ahead", "in the ego's lane along its path (`lane_centre`), front ahead of the ego's"),
    _flag("same_lane_behind", "in the ego's lane, front behind the ego's"),
    _flag("oncoming", "heading for or in the junction from the arm opposite the ego's (within 45 degrees)"),
    _flag("foe_priority", "its link conflicts with the ego's and has priority over it now (the rule's)"),
    _flag("foe_no_priority", "its link conflicts with the ego's and yields to it"),
    Entry("gap", DISTANCE, "m", "in the ego's lane: bumper to bumper along the path (0 otherwise)"),
    Entry(
        "to_conflict",
        DISTANCE,
        "m",
        "a foe: from the ego's front bumper to their conflict area (inf, so 1, once its rear passed it, or for others)",
    ),
    Entry(
        "time_to_conflict",
        ARRIVAL,
        "s",
        "a foe: its earliest arrival there (`gaps.arrival_time`; inf, so 1, beyond `ARRIVAL` or for others)",
    ),
)
"""The entries of each vehicle slot (named `veh<j>:<name>`)."""


def entries(a_max: float = 2.0, psi_max: float = 0.96, rho_max: float = 1.0) -> tuple[Entry, ...]:
    """Every entry in order, for an ego of these limits (the defaults: `BicycleParams`')."""
    return (
        *_ego_entries(a_max, psi_max, rho_max),
        *(Entry(f"veh{j}:{e.name}", *e[1:]) for j in range(MAX_VEHICLES) for e in VEHICLE_ENTRIES),
    )


ENTRIES = entries()
FIELDS: tuple[str, ...] = tuple(e.name for e in ENTRIES)
"""Name of each entry, in order."""
SIZE = len(FIELDS)
FIELD_INDEX = {name: i for i, name in enumerate(FIELDS)}
_EGO_SIZE = SIZE - MAX_VEHICLES * len(VEHICLE_ENTRIES)


def entry_table() -> str:
    """The entries as the markdown table docs/observation.md holds (`python -m
    wisemove_sumo.world.general_observation` prints it)."""
    rows = ["| index | entry | scale | unit | meaning |", "|---|---|---|---|---|"]
    rows += [
        f"| {i} | `{e.name}` | {e.scale:.4g} | {e.unit} | {e.meaning} |" for i, e in enumerate(ENTRIES[:_EGO_SIZE])
    ]
    width = len(VEHICLE_ENTRIES)
    rows += [
        f"| {_EGO_SIZE} + {width} j + {i} | `veh<j>:{e.name}` | {e.scale:.4g} | {e.unit} | {e.meaning} |"
        for i, e in enumerate(VEHICLE_ENTRIES)
    ]
    return "\n".join(rows) + "\n"


def space() -> gymnasium.spaces.Box:
    """The observation's space: every entry in [-1, 1]."""
    import gymnasium

    return gymnasium.spaces.Box(-1.0, 1.0, shape=(SIZE,), dtype=np.float32)


class Reading(NamedTuple):
    """One step's observation before scaling: the SI values in `FIELDS` order, and who fills the slots."""

    values: tuple[float, ...]
    vehicles: tuple[str, ...]
    """The vehicle id in each filled slot, most relevant first."""

    def value(self, name: str) -> float:
        """The entry `name` in SI units."""
        return self.values[FIELD_INDEX[name]]


def normalise(values: Sequence[float], scales: np.ndarray) -> np.ndarray:
    """SI values divided by their scales and clipped to [-1, 1] (inf to +-1), as float32."""
    out = np.fromiter(values, np.float64, len(scales))
    out /= scales
    np.minimum(out, 1.0, out=out)
    np.maximum(out, -1.0, out=out)
    return out.astype(np.float32)


if __name__ == "__main__":
    print(entry_table(), end="")
