"""The questions every junction type answers for the ego, and what most types share.

`JunctionRule` is the protocol; each SUMO junction type the world drives has a module of its own
(`priority`, `priority_stop`, `allway_stop`, `right_before_left`, `traffic_light`) with a subclass
of `YieldingRule`, the shared answers: the foes with priority over the ego are its link's
`response` links (none when its state is upper case: SUMO's `MSLink::havePriority`), less those
standing at a red signal; a threat is a vehicle on such a link that can reach its conflict area
with the ego's link within the critical gap (`gaps`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

from wisemove_sumo.world.config import WorldConfig
from wisemove_sumo.world.junctions.gaps import arrival_time, critical_gap
from wisemove_sumo.world.junctions.logic import RED_STATES, STOP_STATES, ConflictArea, Junction, Link
from wisemove_sumo.world.junctions.situation import Approach, Situation
from wisemove_sumo.world.predicates import STOP_REGION_LENGTH
from wisemove_sumo.world.traffic_bounds import TrafficBounds, traffic_bounds


@dataclass(frozen=True)
class Threat:
    """A vehicle with priority over the ego that can reach their conflict area within the gap."""

    vid: str
    link: int
    area: ConflictArea
    """Its conflict area with the ego's link (`area.foe` is its link)."""
    arrival: float
    """Its earliest arrival there [s] (`gaps.arrival_time`)."""
    gap: float
    """The critical gap the ego needs [s]."""


class JunctionRule(Protocol):
    """The ego's right of way at one junction; every answer is a function of one step's `Situation`."""

    junction: Junction

    def state(self, situation: Situation, index: int) -> str:
        """The state letter of link `index` now (its signal's at a traffic light)."""
        ...

    def must_stop(self, situation: Situation) -> bool:
        """The ego must stop at its line (stop sign, all-way stop, red, a yellow it can stop for)."""
        ...

    def priority_links(self, situation: Situation) -> frozenset[int]:
        """Indices of the foe links that have priority over the ego's link now."""
        ...

    def threats(self, situation: Situation) -> tuple[Threat, ...]:
        """The vehicles that threaten the ego's conflict areas within the critical gap."""
        ...

    def may_go(self, situation: Situation) -> bool:
        """The ego may enter the junction now."""
        ...

    def npcs_to_hold(self, situation: Situation) -> frozenset[str]:
        """Ids of the vehicles the world must hold at their line, as SUMO does not see the ego."""
        ...


def at_line(vehicle: Approach) -> bool:
    """Front bumper within STOP_REGION_LENGTH before the stop line, not past it."""
    return 0.0 <= vehicle.distance <= STOP_REGION_LENGTH


DEFAULT_BOUNDS = traffic_bounds(WorldConfig(), speed_limit=math.nan)
"""The paper's traffic (`WorldConfig` defaults: 4 m/s^2, speedFactor 1.3) where a caller gives no world.
The rules take each link's own speed limit times `speed_factor`; `speed_limit` here is never read."""


class YieldingRule:
    """The answers shared by the junction types (see the module docstring); subclasses refine them."""

    def __init__(self, junction: Junction, bounds: TrafficBounds | None = None) -> None:
        self.junction = junction
        self.bounds = bounds if bounds is not None else DEFAULT_BOUNDS

    def link(self, situation: Situation) -> Link:
        return self.junction.links[situation.ego.link]

    def state(self, situation: Situation, index: int) -> str:
        """The state of link `index` now: its signal's, else its network state."""
        return situation.signals.get(index, self.junction.links[index].state)

    def must_stop(self, situation: Situation) -> bool:
        return self.state(situation, situation.ego.link) in STOP_STATES

    def priority_links(self, situation: Situation) -> frozenset[int]:
        if self.state(situation, situation.ego.link).isupper():  # SUMO's MSLink::havePriority
            return frozenset()
        return frozenset(j for j in self.link(situation).response if self.state(situation, j) not in RED_STATES)

    def threats(self, situation: Situation) -> tuple[Threat, ...]:
        ego = self.link(situation)
        gap = critical_gap(self.junction, ego, self.state(situation, ego.index))
        areas = {area.foe: area for area in self.junction.conflicts[ego.index]}
        priority = self.priority_links(situation)
        found = []
        for other in situation.others:
            if other.link not in priority or other.link not in areas:
                continue
            area = areas[other.link]
            arrival = arrival_time(other, self.junction.links[other.link], area, self.bounds)
            if arrival <= gap:
                found.append(Threat(other.vid, other.link, area, arrival, gap))
        return tuple(found)

    def stop_done(self, situation: Situation) -> bool:
        """The ego has kept its link's stop: at a stop sign or all-way stop it has stopped at the line;
        elsewhere it need not stop now (a red or a yellow it can stop for is no stop one can keep)."""
        if self.state(situation, situation.ego.link) in STOP_STATES:
            return situation.ego.has_stopped
        return not self.must_stop(situation)

    def may_go(self, situation: Situation) -> bool:
        return self.stop_done(situation) and not self.threats(situation)

    def has_way(self, situation: Situation) -> bool:
        """The ego holds the way (inside the junction, or free to go)."""
        return situation.ego.in_junction or self.may_go(situation)

    def npcs_to_hold(self, situation: Situation) -> frozenset[str]:
        """While the ego has the way: the vehicles at their line on links that must yield to the ego's."""
        if not self.has_way(situation):
            return frozenset()
        ego = situation.ego.link
        return frozenset(o.vid for o in situation.others if at_line(o) and ego in self.junction.links[o.link].response)

    def first_in_line(self, situation: Situation) -> bool:
        """The ego has stopped at its line and no vehicle at the line of a stop link (`s`, `w`) has
        waited as long or longer (SUMO's waiting clock; ties go to the other vehicle)."""
        ego = situation.ego
        if not (at_line(ego) and ego.has_stopped):
            return False
        return not any(
            at_line(o) and o.waiting >= ego.waiting and self.state(situation, o.link) in STOP_STATES
            for o in situation.others
        )
