"""What the shield reads of a junction's rule at any junction but the packaged crossing: when the
ego may pass its stop line, and whether a foe can be in one of the ego's conflict areas while the
ego is.

One `JunctionReading` per decision (the world's state does not change within one): the rule's
`Situation` of this step (`world.arbiter`), the ego's link and its conflict areas with each foe
link (`junctions.conflicts`), and which vehicle is on which link. Against the packaged crossing's
checks (one stop line, one junction polygon, every NPC a threat to it), at any junction:

* **the way to the line** (`may_pass`): a link that must stop (sign, all-way stop, red, a yellow
  the ego can stop for) or must yield to a foe within the critical gap gives no leave; else the ego
  may pass its line if it surely gets across at full throttle while the rule lets it go: before a
  foe with priority could come within the gap (its earliest arrival at its conflict area less the
  gap: an arrival bound falls by at most the time that passes), and before its signal's phase can
  end (SUMO's next switch) or, if a yellow follows, while that yellow still lets it go;
* **the conflict areas** (`threatened`, `occupied`, `shares_area`): around each point where the
  ego's path meets a foe link's, the stretch of either path in which the two footprints can touch
  (the other's half width over the sine of the crossing angle, the own half width over its tangent,
  the angle at least MIN_SINE's). A foe threatens while it can reach its stretch before the ego,
  at full throttle, has left its own; one on a link that yields to the ego (its `response` bits, a
  stop sign, an all-way stop) and that can still stop is left to the lookahead (or held by the
  world: then it is no threat), one at red that can still stop stops (every driver profile's
  speed mode brakes for red), one that yields and stands in the junction short of the area (SUMO's
  driver waiting there for the ego) is left to the lookahead too, and a vehicle on a link that does
  not conflict with the ego's is none.
"""

from __future__ import annotations

import bisect
import functools
import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import libsumo

from wisemove_sumo.world import World
from wisemove_sumo.world.intersection import ALLWAY_STOP
from wisemove_sumo.world.junctions.conflicts import polyline_length
from wisemove_sumo.world.junctions.gaps import arrival_time, critical_gap
from wisemove_sumo.world.junctions.logic import RED_STATES, STOP_STATES, ConflictArea, Junction, Link, Point
from wisemove_sumo.world.junctions.situation import Approach
from wisemove_sumo.world.junctions.traffic_light import YELLOW_DECEL, YELLOW_STATES
from wisemove_sumo.world.predicates import HALTING_SPEED, travel_time
from wisemove_sumo.world.vehicles import DiscreteState

MIN_SINE = 0.3
"""Crossing angles below about 17 deg (merges, shallow crossings) count as this one's sine when
sizing a conflict area (an area's stretch is then about 6 m either side of its point)."""
AREA_MARGIN = 0.3
"""Added to each end of a conflict area's stretch along a path [m]."""
LINE_PASS = 0.01
"""The front bumper has passed the stop line this far past it [m]."""
YELLOW_SPARE = 0.5
"""At a yellow, the ego counts as unable to stop at YELLOW_DECEL only with this to spare [m]."""


def hurried(v: float, duration: float, accel: float, top: float) -> tuple[float, float]:
    """(distance covered, speed reached) in `duration` from speed v at `accel` up to `top` [m, m/s]."""
    duration = max(duration, 0.0)
    ramp = min(duration, max(top - v, 0.0) / accel)
    speed = v + accel * ramp
    return v * ramp + 0.5 * accel * ramp * ramp + speed * (duration - ramp), speed


@dataclass(frozen=True)
class AreaStretch:
    """One conflict area of the ego's link, along both paths."""

    foe: int
    """The foe link's index."""
    s: float
    """The conflict point on the ego's route path, past its stop line [m]."""
    reach: float
    """Half the stretch of the ego's path around `s` in which its footprint can touch the foe's [m]."""
    foe_s: float
    """The conflict point along the foe link's path, past its stop line [m]."""
    foe_reach: float
    """Half the stretch of the foe's path around `foe_s` [m]."""


def _direction_at(shape: Sequence[Point], distance: float) -> Point:
    """Unit direction of a polyline at `distance` along it (its first or last segment beyond it)."""
    along = list(itertools.accumulate((math.dist(a, b) for a, b in itertools.pairwise(shape)), initial=0.0))
    i = min(max(bisect.bisect_right(along, distance) - 1, 0), len(shape) - 2)
    (ax, ay), (bx, by) = shape[i], shape[i + 1]
    length = math.hypot(bx - ax, by - ay) or 1.0
    return (bx - ax) / length, (by - ay) / length


def stretches(
    junction: Junction, link: Link, route_length: float, own_width: float, foe_width: float
) -> tuple[AreaStretch, ...]:
    """The conflict areas of `link` (the ego's), with the link's path scaled to the ego's route path
    through the junction (`route_length` long: the mean of the connections between its edges)."""
    scale = route_length / max(polyline_length(link.shape), 1e-9)
    found = []
    for area in junction.conflicts[link.index]:
        foe = junction.links[area.foe]
        found.append(_stretch(area, link, foe, scale, own_width, foe_width))
    return tuple(found)


def _stretch(
    area: ConflictArea, link: Link, foe: Link, scale: float, own_width: float, foe_width: float
) -> AreaStretch:
    ux, uy = _direction_at(link.shape, area.s)
    vx, vy = _direction_at(foe.shape, area.foe_s)
    sine = max(abs(ux * vy - uy * vx), MIN_SINE)
    cotangent = math.sqrt(1.0 - sine * sine) / sine
    reach = foe_width / 2 / sine + own_width / 2 * cotangent + AREA_MARGIN
    foe_reach = own_width / 2 / sine + foe_width / 2 * cotangent + AREA_MARGIN
    return AreaStretch(area.foe, area.s * scale, reach, area.foe_s, foe_reach)


class JunctionReading:
    """The junction's rule and conflict areas at one decision (see the module docstring)."""

    def __init__(
        self,
        world: World,
        areas: dict[int, tuple[AreaStretch, ...]],
        npc_accel: float,
        npc_top: float,
        npc_decel: float,
        npc_doubt: float,
        margin: float,
        crossing_speed: Callable[[Link], float],
    ):
        """`areas` caches each link's stretches across decisions (filled here on first use);
        `margin` is `ShieldConfig.junction_margin`; `crossing_speed(link)` is the fastest the ego
        crosses on `link` (`LaneLine.crossing_speed`)."""
        arbiter = world.arbiter
        if arbiter is None:
            raise ValueError(
                "JunctionReading needs a world with a junction rule (world.arbiter); the packaged crossing has none."
            )
        self.world = world
        views = world.npc_views
        self.views = {view.vid: view for view in views}
        states = world.npc_states
        fresh = DiscreteState()
        self.situation = arbiter.situation(
            world.ego_view, world.ego_state, views, [states.get(v.vid, fresh) for v in views], world.config.dt
        )
        self.junction = arbiter.junction
        self.rule = arbiter.rule
        self.npc_accel, self.npc_top, self.npc_decel, self.npc_doubt = npc_accel, npc_top, npc_decel, npc_doubt
        self.margin = margin
        self.top = world.intersection.speed_limit
        """The ego's top speed across the junction: the speed limit, or less on a tight turn."""
        situation = self.situation
        if situation is None:  # the ego has left the junction
            self.link: Link | None = None
            self.areas: tuple[AreaStretch, ...] = ()
            self.on_link: dict[int, list[Approach]] = {}
            return
        self.link = self.junction.links[situation.ego.link]
        self.top = min(self.top, crossing_speed(self.link))
        if self.link.index not in areas:
            width = max((v.width for v in views), default=world.config.ego.width)
            route = world.ego_view.route
            areas[self.link.index] = stretches(
                self.junction, self.link, route.junction_length, world.config.ego.width, width
            )
        self.areas = areas[self.link.index]
        self.on_link = {}
        for other in situation.others:
            self.on_link.setdefault(other.link, []).append(other)

    def state(self, index: int) -> str:
        """Link `index`'s state now: its signal's, else the network's."""
        assert self.situation is not None
        return self.situation.signals.get(index, self.junction.links[index].state)

    # -- the way to the stop line ---------------------------------------------------------------
    @functools.cached_property
    def gap_horizon(self) -> float:
        """How long from now no foe with priority can come within the critical gap [s]: the least of
        their earliest arrivals at their conflict areas less the gap (an arrival bound falls by at
        most the time that passes); inf with none (and at an all-way stop, whose rule has no gap)."""
        situation, link, rule = self.situation, self.link, self.rule
        if situation is None or link is None or self.junction.type == ALLWAY_STOP:
            return math.inf
        left = math.inf
        priority = rule.priority_links(situation)
        if priority:
            gap = critical_gap(self.junction, link, self.state(link.index))
            areas = {area.foe: area for area in self.junction.conflicts[link.index]}
            bounds = self.world.traffic
            for index in priority & areas.keys():
                for foe in self.on_link.get(index, ()):
                    left = min(left, arrival_time(foe, self.junction.links[index], areas[index], bounds) - gap)
        return left

    @functools.cached_property
    def free_to_go(self) -> bool:
        """The rule lets the ego go now without a stop to keep (no stop sign, all-way stop, red, or
        yellow it can stop for; `may_go`)."""
        situation, link, rule = self.situation, self.link, self.rule
        if situation is None or link is None:
            return True
        return not rule.must_stop(situation) and self.state(link.index) not in STOP_STATES and rule.may_go(situation)

    @functools.cached_property
    def signal_window(self) -> tuple[float, float]:
        """(time from now before the ego's signal can change at the earliest, how long the yellow that
        follows lasts at least) [s]: SUMO's next switch of the traffic light (actuated programs
        extend a phase only from one switch to the next), and the next phase's least duration if it
        is yellow for the ego's link. (0, 0) while the signal says stop; (inf, 0) without a signal."""
        situation, link = self.situation, self.link
        if situation is None or link is None or not link.tls:
            return math.inf, 0.0
        state = self.state(link.index)
        if state in RED_STATES or (state in YELLOW_STATES and self.rule.must_stop(situation)):
            return 0.0, 0.0
        switch = libsumo.trafficlight.getNextSwitch(link.tls) - libsumo.simulation.getTime()
        if state in YELLOW_STATES:
            return switch, 0.0
        program = libsumo.trafficlight.getProgram(link.tls)
        logic = next(
            logic for logic in libsumo.trafficlight.getAllProgramLogics(link.tls) if logic.programID == program
        )
        phases = logic.phases
        current = libsumo.trafficlight.getPhase(link.tls)
        following = list(phases[current].next) or [(current + 1) % len(phases)]
        yellows = [phases[i] for i in following]
        if any(phase.state[link.tls_index] not in YELLOW_STATES for phase in yellows):
            return switch, 0.0
        return switch, min(phase.minDur for phase in yellows)

    def may_pass(self, s: float, v: float, has_way: bool) -> bool:
        """Whether the ego (front bumper at s, speed v, one step from now), crossing its line at full
        throttle, surely has the rule's leave all the way: it `has_way` already (latched by the
        world) or is `free_to_go`; it is across before a foe with priority could come within the gap
        (the rule the verifier keeps at general junctions: do not enter before such a foe), and
        before its signal can change, or, should it turn yellow then, too close to stop at the
        yellow's `YELLOW_DECEL` (so that the yellow lets it go) and across before the yellow ends."""
        line_time = self.line_time(s, v)
        if line_time >= self.gap_horizon or not (has_way or self.free_to_go):
            return False
        switch, yellow = self.signal_window
        if line_time < switch:
            return True
        if line_time >= switch + yellow:
            return False
        world = self.world
        ahead, speed = hurried(v, switch - world.config.dt, world.config.ego.a_max, self.top)
        to_line = -(s + ahead)
        return to_line + YELLOW_SPARE < speed * speed / (2.0 * YELLOW_DECEL)

    def line_time(self, s: float, v: float) -> float:
        """Time from now for a front bumper at s, at speed v one step from now, to pass the stop line
        at full throttle (up to the speed limit), that step included [s]."""
        world = self.world
        reach = max(0.0, LINE_PASS - s)
        return travel_time(reach, v, world.config.ego.a_max, self.top) + world.config.dt

    def signal_stop(self) -> bool:
        """The ego's link has a signal that says stop now (red, red-yellow, a yellow it can stop for)."""
        situation, link = self.situation, self.link
        return situation is not None and link is not None and bool(link.tls) and self.rule.must_stop(situation)

    def gap_threat(self) -> bool:
        """A foe with priority can reach its conflict area with the ego within the critical gap
        (`rule.threats`: the rule the verifier keeps at general junctions)."""
        return self.situation is not None and bool(self.rule.threats(self.situation))

    # -- the conflict areas ---------------------------------------------------------------------
    def _windows(self, s: float, v: float) -> list[tuple[AreaStretch, float]]:
        """Each area the ego (front bumper at s, speed v, crossing at full throttle) has not left yet,
        with when it will have left it, `margin` included [s]."""
        world = self.world
        params = world.config.ego
        limit = self.top
        found = []
        for area in self.areas:
            leave = area.s + area.reach + params.length - s
            if leave < 0.0:
                continue
            found.append((area, travel_time(leave, v, params.a_max, limit) + self.margin))
        return found

    def _foe_span(self, area: AreaStretch, foe: Approach) -> tuple[float, float]:
        """(distance of the foe's front to its stretch, of its rear to the stretch's far end) [m]."""
        scale = self._foe_scale(area.foe, foe.vid)
        point = area.foe_s * scale
        return foe.distance + point - area.foe_reach, foe.distance + point + area.foe_reach + foe.length

    def _foe_scale(self, index: int, vid: str) -> float:
        """The foe's own route path through the junction against its link's shape (the `Approach`
        distance is along its route path)."""
        view = self.views.get(vid)
        if view is None:
            return 1.0
        return view.route.junction_length / max(polyline_length(self.junction.links[index].shape), 1e-9)

    def threatened(self, s: float, v: float) -> bool | None:
        """Whether a foe could be in one of the ego's conflict areas before the ego (front bumper at
        s, speed v, crossing at full throttle) has left it: True if one of them will not stop for
        the ego (it has priority, is past its line, cannot stop, or could only just), None if no foe
        can be there in time, False if every one that can could also still stop for the ego."""
        verdict: bool | None = None
        held = self.world.held
        flags = {view.vid: flag for view, flag in zip(self.world.npc_views, self.world.npc_flags, strict=True)}
        assert self.link is not None or not self.areas
        for area, leaves in self._windows(s, v):
            for foe in self.on_link.get(area.foe, ()):
                reach, gone = self._foe_span(area, foe)
                if gone < 0.0:
                    continue  # its rear has left the area
                if travel_time(max(reach, 0.0), foe.speed, self.npc_accel, self.npc_top) > leaves:
                    continue
                flag = flags.get(foe.vid)
                if foe.vid in held and flag is not None and flag.stopped:
                    continue  # the world holds it at its line
                state = self.state(area.foe)
                assert self.link is not None
                yields = self.link.index in self.junction.links[area.foe].response or state in STOP_STATES
                if foe.distance < 0.0 and yields and foe.speed < HALTING_SPEED:
                    verdict = False  # standing in the junction short of the area, waiting for the ego
                    continue
                spare = foe.distance - foe.speed * foe.speed / (2.0 * self.npc_decel)
                if foe.distance < 0.0 or spare <= 0.0:
                    return True  # in the junction, or it could not stop before its line
                if state in RED_STATES:
                    continue  # it stops at its red
                if not yields:
                    return True  # it has the way (or neither yields): it does not stop for the ego
                if spare < self.npc_doubt and foe.vid not in held:
                    return True  # whether it stops this close is more than the lookahead can tell
                verdict = False
        return verdict

    def occupied(self, s: float) -> bool:
        """A foe is in one of the conflict areas the ego (front bumper at s) has not left yet."""
        length = self.world.config.ego.length
        return any(self._foe_inside(area) for area in self.areas if s - length <= area.s + area.reach)

    def shares_area(self, s: float) -> bool:
        """The ego (front bumper at s) and a foe are in one conflict area now."""
        length = self.world.config.ego.length
        return any(
            self._foe_inside(area) for area in self.areas if area.s - area.reach <= s <= area.s + area.reach + length
        )

    def _foe_inside(self, area: AreaStretch) -> bool:
        """A vehicle on the area's foe link is inside the area now."""
        for foe in self.on_link.get(area.foe, ()):
            reach, gone = self._foe_span(area, foe)
            if reach <= 0.0 <= gone:
                return True
        return False

    def entry(self, s: float, v: float) -> bool | None:
        """May the ego (front bumper at s, speed v) commit to the junction now? False at a signal that
        says stop, with a foe with priority within the gap, or with a foe in one of its conflict
        areas; else by `threatened`: True if no foe can be there in time, None (the lookahead
        decides) if each could but could also stop, False if one will not."""
        if self.signal_stop() or self.gap_threat() or self.occupied(s):
            return False
        threatened = self.threatened(s, v)
        return True if threatened is None else (None if threatened is False else False)
