"""The atomic propositions (WiseMove's atom set) and the traffic rules over them (paper, section 3.1).

Every atom is a function of the vehicles' views and discrete states at one step; each docstring
below says exactly when it holds. All thresholds are the module constants right here, in SI units.
`ATOMS` fixes the atom order (the bit order of an atom bitmask) and the observation's atom part;
`JUNCTION_ATOMS` are the atoms only a junction other than the packaged ones has, after them in
`ALL_ATOMS` (`traffic_rules.atom_names`).
"""

from __future__ import annotations

import bisect
import math
import operator
from collections.abc import Iterable, Sequence, Set
from typing import NamedTuple

from wisemove_sumo.world.geometry import boundary_samples, contains_point, overlap_depth
from wisemove_sumo.world.intersection import Intersection
from wisemove_sumo.world.traffic_bounds import TrafficBounds
from wisemove_sumo.world.vehicles import DiscreteState, Pose, VehicleView

STOP_REGION_LENGTH = 5.0
"""The stop region spans this far before the stop line [m]."""
STOPPED_SPEED = 0.01
"""At or below this speed a vehicle counts as stopped [m/s]."""
HALTING_SPEED = 0.1
"""Below this speed SUMO counts a vehicle as waiting (its `getWaitingTime` clock runs; SUMO's
halting speed, `SUMO_const_haltingSpeed`), and the all-way stop's turn goes by that clock. An ego
creeping at 0.02-0.1 m/s is waiting for SUMO long before it has `stopped` (measured: 26.9 s by
SUMO's clock against 0.5 s counted from `stopped`), and a turn counted from `stopped` leaves the
NPCs at their lines yielding to the ego and the ego to them until the episode times out."""
VEH_AHEAD_RANGE = 40.0
"""A leader farther than this bumper-to-bumper gap is not `veh_ahead` [m]."""
TOO_CLOSE_MIN_GAP = 2.0
"""Standstill part of the safe gap to the leader [m]."""
TOO_CLOSE_HEADWAY = 0.5
"""Speed-proportional part of the safe gap to the leader [s]."""
LANE_CENTRED_OFFSET = 0.25
"""Largest |lateral offset| from the lane centre for `lane_centred` [m]."""
LANE_CENTRED_HEADING = 0.1
"""Largest |heading error| for `lane_centred` [rad]."""
INTERSECTION_DEPTH = 1e-6
"""Overlap with the junction polygon deeper than this counts as inside it [m] (touching does not)."""
CRITICAL_GAP = 6.5
"""Two-way stop: the ego, stopped at its line, has the way only if no priority-road vehicle can reach
the junction within this time [s]. The HCM's base critical headway for a minor-street through
movement across a two-lane major street (Highway Capacity Manual, 6th ed., Exhibit 20-11: 6.5 s),
taken as it is: that street is about 7 m wide, as wide as this junction, and the ego's start is
no quicker than the HCM's drivers' (from standstill at a_max = 2 m/s^2 its rear clears the junction
from the back of its stop region, 5 + 7 + 4.5 m, in 4.1 s; 6.5 s leaves 2.4 s, enough even at
0.8 m/s^2). See docs/junctions.md."""

ATOMS: tuple[str, ...] = (
    "in_stop_region",
    "has_entered_stop_region",
    "has_stopped_in_stop_region",
    "stopped_now",
    "in_intersection",
    "intersection_is_clear",
    "highest_priority",
    "veh_ahead",
    "veh_ahead_too_close",
    "veh_ahead_stopped_now",
    "veh_ahead_in_stop_region",
    "over_speed_limit",
    "in_left_lane",
    "in_right_lane",
    "lane_centred",
    "before_intersection",
    "past_intersection",
    "in_goal_region",
    "collision",
    "out_of_road",
)

JUNCTION_ATOMS: tuple[str, ...] = ("red_light", "priority_foe_in_gap")
"""The atoms of the rules of a general junction (`traffic_rules`), computed by its rule module
(`arbiter.Arbiter.rule_atoms`; docs/junctions.md, "The rules at any junction"):

* red_light: the ego's link shows `r` or `u` now (a traffic light's red or red-yellow; yellow is
  not red); false at a junction without signals and once the ego has left the junction.
* priority_foe_in_gap: while the ego is not in the junction, some vehicle on a link with priority
  over the ego's can reach its conflict area with the ego's path within the critical gap (the rule
  module's `threats`, non-empty); false once the ego is in the junction or has left it.

Not in `ATOMS`: the observation (of the shipped models too) and the high-level observation are
built from `ATOMS`, whose length and order they depend on."""
ALL_ATOMS: tuple[str, ...] = ATOMS + JUNCTION_ATOMS
"""The bit order of the monitors at a junction other than the packaged ones."""

PHI1 = "G(in_stop_region => (in_stop_region U has_stopped_in_stop_region))"
"""Stop in the stop region before leaving it (paper, section 3.1)."""
PHI2 = "G(in_intersection => intersection_is_clear)"
"""Never share the intersection with another vehicle."""
PHI3 = "G(not in_intersection U highest_priority)"
"""Do not enter the intersection before having the right of way."""
TRAFFIC_RULES: dict[str, str] = {"phi1": PHI1, "phi2": PHI2, "phi3": PHI3}
"""The paper's rules. The world monitors them as `traffic_rules.monitored_properties` says (phi2 as
its ego's and others' parts, and at a general junction two rules more)."""


class Flags(NamedTuple):
    """Per-vehicle facts every vehicle needs for its discrete state and for the others' atoms."""

    in_stop_region: bool
    in_intersection: bool
    halting: bool
    """Speed below HALTING_SPEED (SUMO's waiting clock runs); implied by `stopped`."""
    stopped: bool


def _reach_squared(intersection: Intersection, length: float, width: float) -> float:
    """Squared distance from the junction's centre beyond which a footprint of that size cannot touch it."""
    reach = intersection.junction_radius + ((length / 2) ** 2 + (width / 2) ** 2) ** 0.5
    return reach * reach


def flags(view: VehicleView, intersection: Intersection) -> Flags:
    """The facts of one vehicle:

    * in its stop region: front bumper on the route's incoming lanes, 0 <= distance to the stop
      line <= 5 m; "0" has the junction's tolerance: a bumper less than INTERSECTION_DEPTH past the
      line is still in the stop region (and not yet in the intersection), so no position is in neither;
    * in the intersection: some part of the footprint strictly inside the junction polygon, with a
      cheap reject first (the footprint's circumcircle against the junction's bounding circle);
    * halting: speed < HALTING_SPEED;
    * stopped: speed <= STOPPED_SPEED.

    The world computes them with `read_vehicles`, exactly so (tests/world/test_fast_paths.py).
    """
    jx, jy = intersection.junction_centre
    far = (view.cx - jx) ** 2 + (view.cy - jy) ** 2 > _reach_squared(intersection, view.length, view.width)
    inside = not far and (  # `not >`: NaN as in_intersection
        intersection.junction_region.box_reaches(
            view.cx, view.cy, view.heading, view.length, view.width, INTERSECTION_DEPTH
        )
    )
    stop_region = -STOP_REGION_LENGTH <= view.s <= INTERSECTION_DEPTH and abs(view.lateral) <= view.route.half_width
    return Flags(stop_region, inside, view.speed < HALTING_SPEED, view.speed <= STOPPED_SPEED)


FLAG_VALUES: tuple[Flags, ...] = tuple(Flags(bool(i & 8), bool(i & 4), bool(i & 2), bool(i & 1)) for i in range(16))
"""Every possible `Flags`, at index 8 * in_stop_region + 4 * in_intersection + 2 * halting + stopped: a
vehicle's flags are one of these, shared (they are immutable), so no tuple is built per vehicle per step."""
_new_tuple = tuple.__new__


def _same_zeros(a: Pose, b: Pose) -> bool:
    """Whether two equal poses are equal to the bit: their zeros have the same signs (0.0 == -0.0)."""
    (ax, ay), (bx, by) = a[2], b[2]
    pairs = ((ax, bx), (ay, by), (a[3], b[3]), (a[4], b[4]), (a[5], b[5]))
    return all(u or math.copysign(1.0, u) == math.copysign(1.0, v) for u, v in pairs)


def read_vehicles(
    poses: Iterable[Pose],
    length: float,
    width: float,
    intersection: Intersection,
    known: dict[str, tuple[Pose, VehicleView, Flags]] | None = None,
) -> tuple[list[VehicleView], list[Flags], list[int], Leader | None]:
    """`make_view` and `flags` of vehicles of one size, in one loop: the world reads every vehicle's
    every step, and this is its hottest loop. Also the indices, among the vehicles after the first
    (the ego), of those `collides` could find touching the first: the ones its bounding-circle
    reject lets through, so the world's collision test looks at those alone; and the first's leader
    among the others (`find_leader`, from the locals the loop has anyway: 2.4 us a step at 24 NPCs
    for `find_leader`'s own loop over the views).

    Term for term the same arithmetic, written out: a straight route path's `s`, `lateral` and
    `nearest_lane` inline (a curved one's `project`), the junction's constants and the circumcircle
    reach taken once, the tuples built without the NamedTuple's Python-level `__new__` and the flags picked from
    `FLAG_VALUES`. Measured at 24 NPCs: 7 % fewer instructions per world step than a view loop and
    a flags loop; the collision reject here instead of in `collides`' own loop, 1.2 % fewer again
    (valgrind callgrind, 150 steps of `bench world`'s 24-NPC queue, mean of 3 runs).

    `known` (the world's, kept from the previous call with the same size and intersection): each
    vehicle's pose, view and flags; a vehicle whose pose is the same to the bit (a standing one) keeps its view
    and flags, which are a function of the pose alone, and skips its projection and junction test.
    The call leaves in it this call's vehicles.
    """
    jx, jy = intersection.junction_centre
    reach_squared = _reach_squared(intersection, length, width)
    collision_reach = ((length + length) / 2) ** 2 + ((width + width) / 2) ** 2  # `collides`' for one size
    reaches_into_junction = intersection.junction_region.box_reaches
    half = length / 2
    sin, cos, lane_of = math.sin, math.cos, bisect.bisect
    views: list[VehicleView] = []
    all_flags: list[Flags] = []
    near: list[int] = []
    ex = ey = ego_s = 0.0
    ego_route, ego_lane = None, -1
    best, best_gap = -1, math.inf  # the leader so far, as in `find_leader`
    memo: dict[str, tuple[Pose, VehicleView, Flags]] = {} if known is None else known
    for pose in poses:
        vid, route, (x, y), heading, speed, accel = pose
        kept = memo.get(vid)
        if kept is not None and kept[0] == pose and _same_zeros(kept[0], pose):
            _, view, vehicle_flags = kept
            s, lane, cx, cy = view[9], view[11], view[12], view[13]
        else:
            terms = route.view_terms
            if terms is not None:  # a straight path: its projection inline
                ux, uy, sx, sy, lane_splits, half_width = terms
                s = (x - sx) * ux + (y - sy) * uy
                lateral = (y - sy) * ux - (x - sx) * uy
            else:
                s, lateral = route.project(x, y)
                lane_splits, half_width = route.lane_splits, route.half_width
            cx, cy = x - half * sin(heading), y - half * cos(heading)
            lane = lane_of(lane_splits, lateral)
            view = _new_tuple(
                VehicleView, (vid, route, x, y, heading, speed, accel, length, width, s, lateral, lane, cx, cy)
            )
            inside = not (cx - jx) ** 2 + (cy - jy) ** 2 > reach_squared and (
                reaches_into_junction(cx, cy, heading, length, width, INTERSECTION_DEPTH)
            )
            stop_region = -STOP_REGION_LENGTH <= s <= INTERSECTION_DEPTH and abs(lateral) <= half_width
            vehicle_flags = FLAG_VALUES[
                8 * stop_region + 4 * inside + 2 * (speed < HALTING_SPEED) + (speed <= STOPPED_SPEED)
            ]
            memo[vid] = (pose, view, vehicle_flags)
        if not views:
            ex, ey, ego_route, ego_lane, ego_s = cx, cy, route, lane, s
        else:
            if not (ex - cx) ** 2 + (ey - cy) ** 2 > collision_reach:
                near.append(len(views) - 1)
            if route is ego_route and lane == ego_lane and not s <= ego_s:  # `not <=`: NaN as find_leader
                gap = max(0.0, s - length - ego_s)
                if gap <= VEH_AHEAD_RANGE and (best < 0 or gap < best_gap):
                    best, best_gap = len(views) - 1, gap
        views.append(view)
        all_flags.append(vehicle_flags)
    if len(memo) > len(views):  # some have left: forget them
        present = {view[0] for view in views}
        for vid in [vid for vid in memo if vid not in present]:
            del memo[vid]
    return views, all_flags, near, (Leader(best, best_gap) if best >= 0 else None)


class Leader(NamedTuple):
    """The vehicle ahead of the ego in its lane, and the gap between them."""

    other_index: int
    """Index into the `others` sequence (not `index`: that would shadow `tuple.index`)."""
    gap: float
    """Leader's rear bumper minus ego's front bumper, along the route [m] (0 if they overlap)."""


class LeaderView(NamedTuple):
    """The vehicle ahead of the ego in its lane (what `World.leader` returns)."""

    view: VehicleView
    """The leader itself."""
    gap: float
    """Leader's rear bumper minus ego's front bumper, along the route [m] (0 if they overlap)."""


def find_leader(ego: VehicleView, others: Sequence[VehicleView]) -> Leader | None:
    """Nearest vehicle on the ego's route, in the ego's lane, whose front is ahead of the ego's,
    within VEH_AHEAD_RANGE bumper to bumper. The world finds it in `read_vehicles`' loop, exactly
    so (tests/world/test_fast_paths.py)."""
    best, best_gap = -1, math.inf  # the Leader is built once, for the winner
    route, lane, s = ego.route, ego.lane, ego.s  # read once: this loop runs over every NPC every step
    for i, other in enumerate(others):
        if other.route is not route or other.lane != lane or other.s <= s:
            continue
        gap = max(0.0, other.s - other.length - s)
        if gap <= VEH_AHEAD_RANGE and (best < 0 or gap < best_gap):
            best, best_gap = i, gap
    return Leader(best, best_gap) if best >= 0 else None


def travel_time(distance: float, speed: float, accel: float, top: float) -> float:
    """Shortest time to cover `distance` from `speed`, accelerating at `accel` up to `top` [s]."""
    if distance <= 0.0:
        return 0.0
    speed = max(speed, 0.0)
    if speed >= top:
        return distance / max(speed, 1e-9)
    ramp_time = (top - speed) / accel
    ramp = speed * ramp_time + 0.5 * accel * ramp_time * ramp_time
    if ramp >= distance:
        return (-speed + math.sqrt(speed * speed + 2.0 * accel * distance)) / accel
    return ramp_time + (distance - ramp) / top


def time_to_junction(view: VehicleView, bounds: TrafficBounds) -> float:
    """When the vehicle can be in the junction at the earliest [s]: 0 while its footprint may be in
    it (front past its stop line, rear not yet past the exit), inf once it has left, else
    `travel_time` to its stop line at the world's largest NPC acceleration up to its top speed."""
    if view.s >= 0.0:
        return 0.0 if view.s - view.length <= view.route.junction_length else math.inf
    return travel_time(-view.s, view.speed, bounds.accel, bounds.top_speed)


def first_in_line(
    ego_state: DiscreteState,
    ego_flags: Flags,
    others: Sequence[VehicleView],
    other_states: Sequence[DiscreteState],
    other_flags: Sequence[Flags],
) -> bool:
    """The ego's turn among the approaches that must stop (every one at an all-way stop): it has
    stopped in its stop region and no vehicle in the stop region of such an approach has waited as
    long or longer. Ties go to the other vehicle (the cautious reading). At an all-way stop this
    alone is the right of way; at a two-way stop `priority_road_clear` must hold too."""
    if not (ego_flags.in_stop_region and ego_state.has_stopped_in_stop_region):
        return False
    for view, state, fl in zip(others, other_states, other_flags, strict=True):
        if fl.in_stop_region and state.waited >= ego_state.waited and view.route.must_stop:
            return False
    return True


def priority_road_clear(others: Sequence[VehicleView], bounds: TrafficBounds) -> bool:
    """No vehicle of a priority road (a two-way stop's; an all-way stop has none) can be in the
    junction within CRITICAL_GAP (`time_to_junction` within the world's `bounds`)."""
    return not any(not view.route.must_stop and time_to_junction(view, bounds) <= CRITICAL_GAP for view in others)


def collides(ego: VehicleView, others: Sequence[VehicleView]) -> bool:
    """The ego's footprint overlaps some other vehicle's footprint (oriented-box SAT test).

    A bounding-circle reject comes first (the SAT test costs ~20 times as much); its reach depends
    only on the two sizes, so it is computed once per NPC size, not per NPC (every NPC has the same):
    measured 7.5 us -> 4.1 us for 24 NPCs, none near.
    """
    ego_corners = None
    ex, ey, length, width = ego.cx, ego.cy, ego.length, ego.width
    other_length = other_width = math.nan  # the NPC size whose reach is in `reach` (NaN: none yet)
    reach = 0.0
    for other in others:
        if other.length != other_length or other.width != other_width:
            other_length, other_width = other.length, other.width
            reach = ((length + other_length) / 2) ** 2 + ((width + other_width) / 2) ** 2
        if (ex - other.cx) ** 2 + (ey - other.cy) ** 2 > reach:
            continue
        ego_corners = ego_corners or ego.corners()
        if overlap_depth(ego_corners, other.corners()) > 0.0:
            return True
    return False


def out_of_road(ego: VehicleView, intersection: Intersection) -> bool:
    """Some corner or edge midpoint of the ego's footprint lies off the road and junction surface."""
    route = ego.route
    # Fast path: the footprint lies inside the ego's own road strip (its edges and the junction
    # between them, the band of half_width along the path's centre line, which its lanes cover),
    # so its extents in the route frame decide.
    centre_s, centre_lateral = route.project(ego.cx, ego.cy)
    error = ego.heading - route.heading_at(centre_s)
    c, s = abs(math.cos(error)), abs(math.sin(error))
    hl, hw = ego.length / 2, ego.width / 2
    reach_s, reach_lateral = hl * c + hw * s, hl * s + hw * c
    if (
        abs(centre_lateral) + reach_lateral <= route.half_width
        and route.s_min <= centre_s - reach_s
        and centre_s + reach_s <= route.s_max
    ):
        return False
    for px, py in boundary_samples(ego.corners()):
        if not any(contains_point(piece, (px, py)) for piece in intersection.road):
            return True
    return False


def beside_or_behind(other: VehicleView, ego: VehicleView) -> bool:
    """`other` drives on the ego's own road, in the other lane or behind the ego in its lane.

    Such a vehicle does not make the junction unclear for the ego: every route goes straight
    across, so it moves beside or after the ego, never across its path, and the ego cannot keep it
    out. Counted, a reckless driver queued behind the ego at its stop line, who follows it in (or
    pulls out and passes it) as soon as it goes, would make phi2 fail whenever the ego went, and the
    shield would hold the ego at its line until the episode timed out. A vehicle ahead of the ego in
    its lane counts: the ego takes its turn after it.
    """
    return other.route is ego.route and (other.lane != ego.lane or other.s < ego.s)


_in_intersection = operator.attrgetter("in_intersection")


def junction_clear_for(
    ego: VehicleView,
    others: Sequence[VehicleView],
    other_flags: Sequence[Flags],
    exempt: Set[str] = frozenset(),
) -> bool:
    """No other vehicle is in the junction but those `beside_or_behind` the ego (and, for the
    shield's lookahead, those in `exempt`). Most steps nobody is in it at all: that test comes
    first, without a Python call per vehicle (the world's step runs it over every NPC)."""
    if not any(map(_in_intersection, other_flags)):
        return True
    return not any(
        f.in_intersection and o.vid not in exempt and not beside_or_behind(o, ego)
        for o, f in zip(others, other_flags, strict=True)
    )


def ego_atoms(
    ego: VehicleView,
    ego_state: DiscreteState,
    ego_flags: Flags,
    highest_priority: bool,
    others: Sequence[VehicleView],
    other_flags: Sequence[Flags],
    leader: Leader | None,
    intersection: Intersection,
    near: Sequence[VehicleView] | None = None,
    junction_clear: bool | None = None,
) -> dict[str, bool]:
    """Every atom of `ATOMS` for the ego.

    Args:
        near: the NPCs the collision test need look at (default `others`; the world passes those
            `read_vehicles` found near enough to touch the ego).
        junction_clear: `intersection_is_clear` as a junction's rule module says it (at a junction
            other than the packaged ones: `arbiter.Arbiter.rule_atoms`); None: `junction_clear_for`.
        highest_priority: the ego's right of way: latched by the world from `first_in_line` and
            `priority_road_clear`,
            since once the ego has taken its turn it keeps it until it has crossed (otherwise
            phi3 would fail inside the junction as soon as a newcomer started waiting).
        leader: `find_leader(ego, others)`.

    Atoms (beyond the helpers above):
        stopped_now: ego speed <= STOPPED_SPEED.
        intersection_is_clear: on the packaged networks, no other vehicle `in_intersection`, except
            one beside or behind the ego on its own road (`beside_or_behind`); at any other junction
            `junction_clear` (no foe sharing a conflict area with the ego's path, `junctions.sharing`).
        veh_ahead: a leader exists (see `find_leader`).
        veh_ahead_too_close: its gap < TOO_CLOSE_MIN_GAP + TOO_CLOSE_HEADWAY * ego speed.
        veh_ahead_stopped_now / veh_ahead_in_stop_region: the leader is stopped / in its stop region.
        over_speed_limit: ego speed > the network's speed limit.
        in_left_lane / in_right_lane: the ego's front bumper is nearest the leftmost / rightmost lane.
        lane_centred: |offset from that lane's centre| < LANE_CENTRED_OFFSET and
            |heading error| < LANE_CENTRED_HEADING.
        before_intersection: front bumper before the stop line (s < 0).
        past_intersection: rear bumper past the junction's exit.
        in_goal_region: front bumper past its route's goal line (`RouteFrame.to_goal` < 0).
    """
    route = ego.route
    lead = others[leader.other_index] if leader is not None else None
    lead_flags = other_flags[leader.other_index] if leader is not None else None
    heading_error = abs(
        (ego.heading - route.heading_at(ego.s) + 3.141592653589793) % 6.283185307179586 - 3.141592653589793
    )
    return {
        "in_stop_region": ego_flags.in_stop_region,
        "has_entered_stop_region": ego_state.has_entered_stop_region,
        "has_stopped_in_stop_region": ego_state.has_stopped_in_stop_region,
        "stopped_now": ego_flags.stopped,
        "in_intersection": ego_flags.in_intersection,
        "intersection_is_clear": junction_clear_for(ego, others, other_flags)
        if junction_clear is None
        else junction_clear,
        "highest_priority": highest_priority,
        "veh_ahead": lead is not None,
        "veh_ahead_too_close": leader is not None and leader.gap < TOO_CLOSE_MIN_GAP + TOO_CLOSE_HEADWAY * ego.speed,
        "veh_ahead_stopped_now": lead_flags is not None and lead_flags.stopped,
        "veh_ahead_in_stop_region": lead_flags is not None and lead_flags.in_stop_region,
        "over_speed_limit": ego.speed > intersection.speed_limit,
        "in_left_lane": ego.lane == len(route.lane_offsets) - 1,
        "in_right_lane": ego.lane == 0,
        "lane_centred": abs(ego.lateral - route.lane_offsets[ego.lane]) < LANE_CENTRED_OFFSET
        and heading_error < LANE_CENTRED_HEADING,
        "before_intersection": ego.s < 0.0,
        "past_intersection": ego.s - ego.length > route.junction_length,
        "in_goal_region": route.to_goal(ego.x, ego.y) < 0.0,
        "collision": collides(ego, others if near is None else near),
        "out_of_road": out_of_road(ego, intersection),
    }
