"""Fills the junction-general observation (`general_observation`) from one world's current step.

It reads the ego's `RoutePath` (lateral offset, heading error, curvature ahead, distances to the
stop line, the conflict areas and the exit), the junction's rule module
(`junctions.registry.rule_for` through an `arbiter.Arbiter` of its own, so it works on the packaged
networks too, where the world keeps its old predicates) and the signal program SUMO runs.

**Most relevant vehicles** (`MAX_VEHICLES` of them): first the vehicle directly ahead in the ego's
lane (it bounds the ego's speed now), then the foes that can reach a conflict area they share
with the ego's link within `ARRIVAL`, earliest possible arrival there first (those a crossing must
clear, whether they yield or not), then the vehicle directly behind in the ego's lane (it bounds
how hard the ego may brake), then everyone else nearest first (the paper's order).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import libsumo
import numpy as np

from wisemove_sumo.world.arbiter import Arbiter
from wisemove_sumo.world.general_observation import (
    ARRIVAL,
    CURVATURE_AHEAD,
    MAX_AREAS,
    MAX_VEHICLES,
    SIZE,
    Reading,
    entries,
    normalise,
)
from wisemove_sumo.world.junctions.gaps import arrival_time, critical_gap
from wisemove_sumo.world.junctions.logic import RED_STATES, Link
from wisemove_sumo.world.junctions.network import read_junctions
from wisemove_sumo.world.junctions.observe import signals
from wisemove_sumo.world.junctions.situation import Approach, Situation
from wisemove_sumo.world.junctions.traffic_light import YELLOW_STATES
from wisemove_sumo.world.observation import heading_error
from wisemove_sumo.world.predicates import STOP_REGION_LENGTH
from wisemove_sumo.world.route_path import RoutePath
from wisemove_sumo.world.vehicles import VehicleView

if TYPE_CHECKING:
    from wisemove_sumo.world.world import World

AREA_MERGE = 1.0
"""Conflict points of several foes within this distance along the ego's path are one area [m]."""
SAME_LANE_HEADING = math.pi / 3
"""A vehicle in the ego's lane heads within this of the path's direction there [rad]."""
ONCOMING_HEADING = math.pi / 4
"""A route is oncoming when it enters the junction within this of the ego's reverse direction [rad]."""


Programs = dict[tuple[str, str, int], tuple[str, tuple[float, ...]]]
"""(traffic light, program id, link's index in its state) -> the link's letter in each phase, each phase's duration."""


def signal_times(tls: str, tls_index: int, programs: Programs) -> tuple[float, float]:
    """(time the link has shown its current letter, time until it shows another) [s], from SUMO's
    program: the time spent in the current phase (`getSpentDuration`) plus the durations of the
    phases before it with the same letter, and the time to the next switch (`getNextSwitch`) plus
    those after it. Exact for static programs; for actuated ones SUMO's own estimate of the next
    switch, and the programmed durations of the other phases. inf when the letter never changes.
    `programs` caches each program's letters and durations for the link."""
    program = libsumo.trafficlight.getProgram(tls)
    key = (tls, program, tls_index)
    cached = programs.get(key)
    if cached is None:
        logic = next((p for p in libsumo.trafficlight.getAllProgramLogics(tls) if p.programID == program), None)
        if logic is None:  # a light switched off ("off"): no program, no change to expect
            return math.inf, math.inf
        cached = programs[key] = (
            "".join(phase.state[tls_index] for phase in logic.phases),
            tuple(float(phase.duration) for phase in logic.phases),
        )
    letters, durations = cached
    count = len(letters)
    phase = libsumo.trafficlight.getPhase(tls)
    letter = letters[phase]
    if letters.count(letter) == count:
        return math.inf, math.inf
    spent = libsumo.trafficlight.getSpentDuration(tls)
    left = libsumo.trafficlight.getNextSwitch(tls) - libsumo.simulation.getTime()
    back = (phase - 1) % count
    while letters[back] == letter:
        spent += durations[back]
        back = (back - 1) % count
    ahead = (phase + 1) % count
    while letters[ahead] == letter:
        left += durations[ahead]
        ahead = (ahead + 1) % count
    return spent, left


def _nearest(offsets: Sequence[float], lateral: float) -> float:
    """The offset of `offsets` nearest `lateral` (the first of two as near)."""
    best, best_distance = offsets[0], abs(offsets[0] - lateral)
    for offset in offsets[1:]:
        if abs(offset - lateral) < best_distance:
            best, best_distance = offset, abs(offset - lateral)
    return best


def _wrap(angle: float) -> float:
    return (angle + math.pi) % (2 * math.pi) - math.pi


class GeneralObserver:
    """Builds the junction-general observation of one world's current step (`observe`)."""

    def __init__(self, world: World):
        """Reads the world's junction once: its rule, links and conflict areas."""
        self.world = world
        intersection = world.intersection
        self.junction = junction = read_junctions(world.config.net_file)[intersection.junction_id]
        self.arbiter = Arbiter(junction, intersection, world.traffic)
        ego = world.config.ego
        self.scales = np.array([e.scale for e in entries(ego.a_max, ego.psi_max, ego.rho_max)], dtype=np.float64)
        self.route: RoutePath = intersection.routes[intersection.ego_route]
        route = self.route
        self._movement_lanes = intersection.route_lanes[intersection.ego_route]
        reverse = route.heading + math.pi
        self._oncoming = frozenset(
            r for r, path in intersection.routes.items() if abs(_wrap(path.heading - reverse)) <= ONCOMING_HEADING
        )
        self._path_edges = frozenset(route.edges)
        self._sharing = frozenset(
            r for r, path in intersection.routes.items() if path is not route and self._path_edges & set(path.edges)
        )
        """The other routes with an edge of the ego's path: only their vehicles can be in its lane on an edge."""
        self._areas: dict[int, tuple[tuple[float, frozenset[int]], ...]] = {}
        self._gaps: dict[tuple[int, str], float] = {}
        self._reaches: dict[int, dict[int, tuple[float, float]]] = {}
        self._programs: Programs = {}
        self._centres: dict[tuple[int, float], float] = {}
        """(id of a piece of the path before the stop line, the reference lateral) -> the lane centre there."""

    # -- the ego's link ----------------------------------------------------------------------
    def ego_link(self, view: VehicleView) -> Link:
        """The link the ego's route and lane take (the arbiter's)."""
        return self.junction.links[self.arbiter.links[(self.route.route_id, view.lane)]]

    def _to_path(self, link: Link) -> float:
        """Factor from a distance along the link's own shape to one along the route path's crossing."""
        return self.route.junction_length / link.length if link.length > 0 else 1.0

    def areas(self, link: Link) -> tuple[tuple[float, frozenset[int]], ...]:
        """The link's conflict areas along the ego's path: (s, the foe links crossing there), nearest
        first, the points within `AREA_MERGE` of an area's first merged into it."""
        found = self._areas.get(link.index)
        if found is None:
            scale = self._to_path(link)
            groups: list[tuple[float, set[int]]] = []
            for area in self.junction.conflicts[link.index]:  # nearest first
                s = area.s * scale
                if groups and s - groups[-1][0] <= AREA_MERGE:
                    groups[-1][1].add(area.foe)
                else:
                    groups.append((s, {area.foe}))
            found = self._areas[link.index] = tuple((s, frozenset(foes)) for s, foes in groups)
        return found

    def reference(self, view: VehicleView, link: Link) -> float:
        """The lateral the ego's lane runs at before the stop line: its own lane's centre while it is
        before the line, else its link's incoming lane's."""
        route = self.route
        if view.s >= 0.0:
            return route.lane_offsets[link.from_index]
        return _nearest(route.lane_offsets_at(view.s), view.lateral)

    def lane_centre(self, s: float, reference: float, link: Link) -> float:
        """Lateral of the ego's lane's centre at `s` on its path: before the stop line the lane of the
        edge there nearest `reference`; across the junction from its link's incoming lane to its
        outgoing lane, in proportion to s; past the exit its link's outgoing lane."""
        route = self.route
        if s > route.junction_length:
            return route.outgoing.lane_offsets[link.to_index]
        if s >= 0.0:
            start, end = route.lane_offsets[link.from_index], route.outgoing.lane_offsets[link.to_index]
            return start + (end - start) * (s / route.junction_length if route.junction_length > 0 else 1.0)
        piece = route.piece_at(s)
        key = (id(piece), reference)
        centre = self._centres.get(key)
        if centre is None:
            centre = self._centres[key] = _nearest(route.lane_offsets_at(s), reference)
        return centre

    def situation(
        self, view: VehicleView, link: Link, others: Sequence[VehicleView]
    ) -> tuple[Situation | None, list[int]]:
        """The junction as its rule sees it (None once the ego has left it), and each other vehicle's
        link (-1 once its rear has left the junction).

        Only the vehicles a rule can read are in it: those at their line, and those on a foe link of
        the ego's that might reach their conflict area within `ARRIVAL` (covering its distance there
        at its lane's top speed or its own, if higher). Every critical gap is shorter, so the rule
        answers as from `Arbiter.situation`, which holds every vehicle
        (tests/world/test_general_observation.py), and no Approach is built for the others.
        """
        arbiter, dt = self.arbiter, self.world.config.dt
        me = arbiter.approach(view, self.world.ego_state, dt)
        reach = self._reach(link)
        links = arbiter.links
        states = self.world.npc_states
        own_links = []
        seen = []
        for other in others:
            route = other.route
            if other.s - other.length > route.junction_length:
                own_links.append(-1)
                continue
            index = links[(route.route_id, other.lane)]
            own_links.append(index)
            if me is None:
                continue
            foe = reach.get(index)
            if (
                foe is not None and foe[0] - other.s <= ARRIVAL * max(other.speed, foe[1])
            ) or -STOP_REGION_LENGTH <= other.s <= 0.0:
                approach = arbiter.approach(other, states[other.vid], dt)
                if approach is not None:
                    seen.append(approach)
        if me is None:
            return None, own_links
        return Situation(me, tuple(seen), signals(self.junction) if arbiter.signalised else {}), own_links

    def _reach(self, link: Link) -> dict[int, tuple[float, float]]:
        """Foe link -> (distance from its stop line to its conflict area with `link`, its top speed)."""
        found = self._reaches.get(link.index)
        if found is None:
            factor = self.world.traffic.speed_factor
            links = self.junction.links
            found = self._reaches[link.index] = {
                area.foe: (area.foe_s, links[area.foe].speed_limit * factor)
                for area in self.junction.conflicts[link.index]
            }
        return found

    # -- one step ----------------------------------------------------------------------------
    def read(self) -> Reading:
        """This step's entries in SI units (see `ENTRIES`)."""
        view = self.world.ego_view
        others = self.world.npc_views
        link = self.ego_link(view)
        situation, own_links = self.situation(view, link, others)
        priority = self.arbiter.rule.priority_links(situation) if situation is not None else frozenset()
        values = self._ego_values(view, link, situation, priority)
        slots = self._vehicles(view, link, others, situation, own_links, priority)
        for _, entry in slots:
            values += entry
        values += [0.0] * (SIZE - len(values))
        return Reading(tuple(values), tuple(vid for vid, _ in slots))

    def observe(self) -> np.ndarray:
        """This step's observation: `read`'s values scaled and clipped to [-1, 1], as float32."""
        return normalise(self.read().values, self.scales)

    def critical_gap(self, link: Link, letter: str) -> float:
        """`gaps.critical_gap` of the ego's link at its signal letter (its state without one), cached."""
        key = (link.index, letter)
        gap = self._gaps.get(key)
        if gap is None:
            gap = self._gaps[key] = critical_gap(self.junction, link, letter or link.state)
        return gap

    def _ego_values(
        self, view: VehicleView, link: Link, situation: Situation | None, priority: frozenset[int]
    ) -> list[float]:
        """The ego's entries in SI units."""
        route, world = self.route, self.world
        ego, ego_state, s = world.ego, world.ego_state, view.s
        offsets = route.lane_offsets_at(s)
        lane_here = min(range(len(offsets)), key=lambda i: abs(offsets[i] - view.lateral))
        change = 0
        if s < 0.0 and view.lane not in self._movement_lanes:
            change = min((lane - view.lane for lane in self._movement_lanes), key=lambda d: (abs(d), d))
        values = [
            ego.v,
            ego.a_prev,
            ego.psi,
            ego.rho_prev,
            view.lateral,
            view.lateral - self.lane_centre(s, self.reference(view, link), link),
            heading_error(view.heading, route, s),
            *(route.curvature_at(s + d) for d in CURVATURE_AHEAD),
            -s,
            route.junction_length - s,
            route.to_goal(view.x, view.y),
            float(len(offsets) - 1 - lane_here),
            float(lane_here),
            float(change),
            float(ego_state.has_entered_stop_region),
            float(ego_state.has_stopped_in_stop_region),
            max(ego_state.waited, 0) * world.config.dt,
        ]
        if situation is None:  # the ego has left the junction: no conflict area ahead, no rule in force
            values += [0.0] * (3 * MAX_AREAS + 12)
            return values
        rear = s - view.length
        shown = 0
        for area_s, foes in self.areas(link):
            if area_s >= rear:
                values += (1.0, area_s - s, float(not foes.isdisjoint(priority)))
                shown += 1
                if shown == MAX_AREAS:
                    break
        values += [0.0] * (3 * (MAX_AREAS - shown))
        rule = self.arbiter.rule
        letter = situation.signals.get(link.index, "")
        values += (
            float(rule.must_stop(situation)),
            float(bool(rule.threats(situation))),
            float(rule.may_go(situation)),
            float(world.highest_priority),
            self.critical_gap(link, letter),
            float(bool(letter)),
            float(letter in RED_STATES),
            float(letter in YELLOW_STATES),
            float(letter == "G"),
            float(letter == "g"),
        )
        values += signal_times(link.tls, link.tls_index, self._programs) if letter else (0.0, 0.0)
        return values

    def _vehicles(
        self,
        view: VehicleView,
        link: Link,
        others: Sequence[VehicleView],
        situation: Situation | None,
        own_links: Sequence[int],
        priority: frozenset[int],
    ) -> list[tuple[str, tuple[float, ...]]]:
        """The filled slots: (vid, its entries in SI units), most relevant first."""
        if not others:
            return []
        route = self.route
        approaches: dict[str, Approach] = {}
        areas = {}
        if situation is not None:
            approaches = {a.vid: a for a in situation.others}
            scale = self._to_path(link)
            areas = {area.foe: (area, area.s * scale) for area in self.junction.conflicts[link.index]}
        links = self.junction.links
        bounds = self.world.traffic
        s, ex, ey = view.s, view.cx, view.cy
        rear = s - view.length
        reference = self.reference(view, link)
        half_lane = route.lane_width / 2
        sharing, path_edges, oncoming_routes = self._sharing, self._path_edges, self._oncoming
        ahead = behind = -1
        ahead_gap = behind_gap = math.inf
        facts = []
        ranked = []
        lane_centre, heading_at, project = self.lane_centre, route.heading_at, route.project
        for i, other in enumerate(others):
            own = own_links[i]
            other_route, other_s = other.route, other.s
            # in the ego's lane: on its path, within half a lane of the ego's lane centre there, heading along it
            if other_route is route:
                candidate, other_lateral = True, other.lateral
            else:
                candidate = other_route.route_id in sharing and other_route.piece_at(other_s).edge in path_edges
                if not candidate and own >= 0 and other_s >= 0.0:  # inside the junction: from or into the ego's lane
                    candidate = links[own].from_lane == link.from_lane or links[own].to_lane == link.to_lane
                if candidate:
                    other_s, other_lateral = project(other.x, other.y)
            lane_flag, gap = 0, 0.0
            if (
                candidate
                and abs(other_lateral - lane_centre(other_s, reference, link)) <= half_lane
                and abs(_wrap(other.heading - heading_at(other_s))) <= SAME_LANE_HEADING
            ):
                if other_s > s:
                    lane_flag, gap = 1, max(0.0, other_s - other.length - s)
                    if gap < ahead_gap:
                        ahead, ahead_gap = i, gap
                else:
                    lane_flag, gap = 2, max(0.0, s - view.length - other_s)
                    if gap < behind_gap:
                        behind, behind_gap = i, gap
            foe, to_conflict, time = 0, math.inf, math.inf
            shared = areas.get(own)
            if shared is not None:
                area, area_s = shared
                foe = 1 if own in priority else 2
                approach = approaches.get(other.vid)  # None: it cannot reach the area within ARRIVAL
                if area_s >= rear:  # else the ego's rear has passed their area: nothing shared ahead
                    to_conflict = area_s - s
                    if approach is not None:
                        time = arrival_time(approach, links[own], area, bounds)
            facts.append((lane_flag, gap, own >= 0 and other_route.route_id in oncoming_routes, foe, to_conflict, time))
            if time <= ARRIVAL:
                ranked.append((1, time, i))
            else:
                ranked.append((3, (other.cx - ex) ** 2 + (other.cy - ey) ** 2, i))
        if ahead >= 0:
            ranked[ahead] = (0, ahead_gap, ahead)
        if behind >= 0 and ranked[behind][0] == 3:
            ranked[behind] = (2, behind_gap, behind)
        ranked.sort()
        theta = view.heading
        fx, fy = math.sin(theta), math.cos(theta)
        ego_vx, ego_vy = view.speed * fx, view.speed * fy
        slots: list[tuple[str, tuple[float, ...]]] = []
        for _, _, i in ranked[:MAX_VEHICLES]:
            other = others[i]
            lane_flag, gap, oncoming, foe, to_conflict, time = facts[i]
            dx, dy = other.cx - ex, other.cy - ey
            vx = other.speed * math.sin(other.heading) - ego_vx
            vy = other.speed * math.cos(other.heading) - ego_vy
            entry = (
                1.0,
                dx * fx + dy * fy,
                dy * fx - dx * fy,
                vx * fx + vy * fy,
                vy * fx - vx * fy,
                _wrap(theta - other.heading),
                other.length,
                float(lane_flag == 1),
                float(lane_flag == 2),
                float(oncoming),
                float(foe == 1),
                float(foe == 2),
                gap,
                to_conflict,
                time,
            )
            slots.append((other.vid, entry))
        return slots
