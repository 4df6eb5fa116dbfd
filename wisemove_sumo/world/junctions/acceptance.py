"""Which junctions and movements of a network the world can drive, and why each refused one is not.

A movement is a car's way through the junction from one incoming lane to one outgoing lane (a link).
A junction is accepted when its type has a rule (`registry.RULES`), it has internal lanes, and at
least one of its movements can be driven.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass

from wisemove_sumo.world.junctions.logic import Junction, Link
from wisemove_sumo.world.junctions.registry import refusal

NO_INTERNAL_LANES = "no internal lanes (the network was built with --no-internal-links)"
NO_LINKS = "no connections through it (a dead end)"
NO_CAR_LINKS = "no movement for cars (its lanes are for pedestrians, bicycles, rail or buses only)"
TURNAROUND = "turnaround"
NOT_FOR_CARS = "not open to cars"
NO_CONNECTION = "incoming car lane with no connection through the junction"


@dataclass(frozen=True)
class Movement:
    """One movement of a junction: its link, and why the world cannot drive it ("" if it can)."""

    link: Link
    refused: str = ""


@dataclass(frozen=True)
class Verdict:
    """A junction's acceptance: why it is refused ("" when accepted), and its movements."""

    junction: Junction
    refused: str
    movements: tuple[Movement, ...]
    dead_lanes: tuple[str, ...]
    """Incoming car lanes without any connection through the junction (refused movements too)."""

    @property
    def accepted(self) -> bool:
        return not self.refused

    @property
    def drivable(self) -> tuple[Link, ...]:
        return tuple(m.link for m in self.movements if not m.refused)


def _movement(link: Link) -> Movement:
    if not link.cars:
        return Movement(link, NOT_FOR_CARS)
    if link.direction == "t":
        return Movement(link, TURNAROUND)
    return Movement(link, "")


def judge(junction: Junction) -> Verdict:
    """The junction's verdict (see the module docstring)."""
    movements = tuple(_movement(link) for link in junction.links)
    connected = {link.from_lane for link in junction.links}
    dead = tuple(lane for arm in junction.incoming for lane in arm.car_lanes if lane not in connected)
    reason = refusal(junction.type)
    if reason is None:
        if not junction.links:
            reason = NO_LINKS
        elif not junction.internal_lanes:
            reason = NO_INTERNAL_LANES
        elif not any(not m.refused for m in movements):
            reason = NO_CAR_LINKS
    return Verdict(junction, reason or "", movements, dead)


def counts(verdicts: list[Verdict]) -> dict[str, object]:
    """Accepted and refused junctions: in all, by refusal reason, and per type (accepted / total)."""
    reasons = Counter(v.refused for v in verdicts if v.refused)
    per_type: dict[str, dict[str, int]] = {}
    for v in verdicts:
        entry = per_type.setdefault(v.junction.type, {"accepted": 0, "refused": 0})
        entry["accepted" if v.accepted else "refused"] += 1
    movement_reasons = Counter(m.refused for v in verdicts if v.accepted for m in v.movements if m.refused)
    return {
        "junctions": len(verdicts),
        "accepted": sum(v.accepted for v in verdicts),
        "refused": sum(not v.accepted for v in verdicts),
        "refused_by_reason": dict(sorted(reasons.items())),
        "per_type": dict(sorted(per_type.items())),
        "movements_accepted": sum(len(v.drivable) for v in verdicts if v.accepted),
        "movements_refused_by_reason": dict(sorted(movement_reasons.items())),
        "dead_lanes": sum(len(v.dead_lanes) for v in verdicts if v.accepted),
    }
