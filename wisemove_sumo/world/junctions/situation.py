"""One step at a junction as the rules see it: who approaches on which link, and the signals.

Plain immutable data, so the rules are functions of it alone and need no SUMO; `observe` fills it
from libsumo.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import NamedTuple


class Approach(NamedTuple):
    """A vehicle heading for, or inside, the junction on one of its links (a named tuple: the world
    builds one for every vehicle every step, at half a frozen dataclass's cost)."""

    vid: str
    link: int
    """Index of the link it takes."""
    distance: float
    """Distance from its front bumper to the link's stop line [m]; negative past it (inside the junction)."""
    speed: float
    """[m/s]"""
    waiting: float = 0.0
    """SUMO's waiting time (`vehicle.getWaitingTime`: time below 0.1 m/s since it last moved) [s]."""
    length: float = 5.0
    """Its length [m] (its rear is `length` behind `distance`)."""
    has_stopped: bool = False
    """It has come to a stop at its line since it reached it (the world's `has_stopped_in_stop_region`)."""

    @property
    def in_junction(self) -> bool:
        """Its front is past the stop line."""
        return self.distance < 0.0


@dataclass(frozen=True)
class Situation:
    """The ego and the other vehicles at one junction at one step."""

    ego: Approach
    others: tuple[Approach, ...] = ()
    signals: Mapping[int, str] = field(default_factory=dict)
    """Live signal state by link index (traffic lights; `trafficlight.getRedYellowGreenState`).
    A link missing here has its network state."""
