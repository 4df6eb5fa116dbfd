"""Which junctions and movements of a network the world can drive, and why each refused one is not.

A movement is a car's way through the junction from one incoming lane to one outgoing lane (a link);
the world drives those open to passenger cars (the ego's vClass) that are not turnarounds. A
junction is accepted when its type has a rule (`registry.RULES`), it has internal lanes, and at
least one of its movements can be driven.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass
from typing import Any

from wisemove_sumo.world.junctions.logic import Junction, Link
from wisemove_sumo.world.junctions.registry import refusal

NO_INTERNAL_LANES = "no internal lanes (the network was built with --no-internal-links)"
NO_LINKS = "no connections through it (a dead end)"
NO_CAR_LANES = "no car lanes in or out (only lanes closed to passenger cars: footways, cycleways, tracks, rail...)"
NO_CAR_LINKS = "no connection for cars between its car lanes"
ONLY_TURNAROUNDS = "a road's end for cars: their only movements are turnarounds"
TURNAROUND = "turnaround (the world drives through a junction, not back the way it came)"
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
        elif not on_car_network(junction):
            reason = NO_CAR_LANES
        elif not any(not m.refused for m in movements):
            reason = ONLY_TURNAROUNDS if any(m.link.cars for m in movements) else NO_CAR_LINKS
    return Verdict(junction, reason or "", movements, dead)


def on_car_network(junction: Junction) -> bool:
    """Some incoming and some outgoing edge of the junction has a car lane."""
    return any(a.car_lanes for a in junction.incoming) and any(a.car_lanes for a in junction.outgoing)


def counts(verdicts: list[Verdict]) -> dict[str, Any]:
    """Accepted and refused junctions: in all, by refusal reason, per type (accepted / refused), and
    among the types with a rule: all of them, and those on the car network (`on_car_network`)."""
    reasons = Counter(v.refused for v in verdicts if v.refused)
    per_type: dict[str, dict[str, int]] = {}
    for v in verdicts:
        entry = per_type.setdefault(v.junction.type, {"accepted": 0, "refused": 0})
        entry["accepted" if v.accepted else "refused"] += 1
    modelled = [v for v in verdicts if refusal(v.junction.type) is None]
    on_cars = [v for v in modelled if on_car_network(v.junction)]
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
        "modelled_types": _share(modelled),
        "modelled_types_on_car_network": _share(on_cars),
    }


def _share(verdicts: list[Verdict]) -> dict[str, object]:
    accepted = sum(v.accepted for v in verdicts)
    return {
        "junctions": len(verdicts),
        "accepted": accepted,
        "share": round(accepted / len(verdicts), 4) if verdicts else None,
    }
