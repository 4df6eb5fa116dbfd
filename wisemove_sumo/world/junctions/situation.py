"""One step at a junction as the rules see it: who approaches on which link, and the signals.

Plain frozen data, so the rules are functions of it alone and need no SUMO; `observe` fills it
from libsumo.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

from wisemove_sumo.world.predicates import PRIORITY_ACCEL, PRIORITY_SPEED_FACTOR


@dataclass(frozen=True)
class Approach:
    """A vehicle heading for, or inside, the junction on one of its links."""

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
class TrafficBounds:
    """What the rules assume of the other traffic and of the ego's braking."""

    max_accel: float = PRIORITY_ACCEL
    """A foe's arrival time assumes it speeds up at this [m/s^2] (the largest drawn NPC acceleration)."""
    speed_factor: float = PRIORITY_SPEED_FACTOR
    """... up to its lane's speed limit times this (the largest drawn speedFactor); faster ones keep their speed."""
    yellow_decel: float = 3.0
    """At yellow the ego must stop if it can at this deceleration [m/s^2]: 10 ft/s^2, the braking
    the ITE's kinematic formula for the yellow change interval assumes (ITE, Traffic Engineering
    Handbook), so a driver who cannot stop with it is the one the yellow time lets through."""


@dataclass(frozen=True)
class Situation:
    """The ego and the other vehicles at one junction at one step."""

    ego: Approach
    others: tuple[Approach, ...] = ()
    signals: Mapping[int, str] = field(default_factory=dict)
    """Live signal state by link index (traffic lights; `trafficlight.getRedYellowGreenState`).
    A link missing here has its network state."""
