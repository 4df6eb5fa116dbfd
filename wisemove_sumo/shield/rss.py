"""Responsibility-Sensitive Safety (RSS) behind the shield interface: Intel's `ad-rss` library
decides, from the world's geometry and right of way, how hard the ego may accelerate (docs/rss.md).

Each `decide` builds RSS's structured world model of this step and runs `RssCheck` on it. At any
junction but the packaged crossing the model is `rss_junction.JunctionModel`'s (from the junction's
rule and conflict areas along the ego's curved path); on the packaged crossing it is this:

* **road areas**: each route (`world.intersection.routes`) is one road, as wide as its lanes
  together, running one way; a road crossing the other has three segments, its incoming edge, the
  junction (RSS's `Intersection` segment, all of it the intersecting area: the junction is the
  square where the two roads overlap) and its outgoing edge. A vehicle occupies the intervals
  along and across the road that its footprint covers (`VehicleView.corners`, projected into the
  route frame).
* **constellations**, one per NPC: an NPC of the ego's road (either lane) is `SameDirection`;
  one of the crossing road is an intersection, while neither has left the junction with its rear:
  `IntersectionObjectHasPriority` for a priority road's NPC (a two-way stop's major road), else
  `IntersectionEgoHasPriority` while the ego has the way (`World.highest_priority`, or it is in the
  junction: the world then holds the NPCs that keep the rule, world/right_of_way.py) and
  `IntersectionObjectHasPriority` while it has not.
* **dynamics** from our bounds: the ego responds within one world step (response time `dt`),
  accelerates and brakes at most `a_max` (its brake_max, brake_min and brake_min_correct are all
  -a_max: the bicycle model has one limit); an NPC responds after `ShieldConfig.npc_reaction`,
  accelerates at most the world's `TrafficBounds.accel`, brakes at most `npc_decel` and at least `NPC_BRAKE_MIN`; every
  vehicle's speed while accelerating stays below our shield's `assumed_top_speed`; the smallest longitudinal gap is
  `gap_margin`, the lateral fluctuation margin `side_margin`. The lateral accelerations
  (`LATERAL_ACCEL_MAX`, `LATERAL_BRAKE_MIN`) are RSS's customary values, not bounds of ours. An
  NPC the world holds at its line (speed 0 until the ego has crossed, world/right_of_way.py)
  cannot accelerate and needs no margin: RSS's worst case for it, accelerating through its
  response time from 0.1 m before its line into the junction, would keep an ego that has the way
  standing at its line until the timeout (measured on `rush` under the manual graph).

The proper response becomes a bicycle action: the longitudinal restriction clips u's acceleration
(within +-a_max), and a lateral one (`BrakeMin` toward one side) steers for the centre of the
lane away from that side with the lane-keeping law. RSS knows no traffic rule: nothing here stops
the ego at its stop line or keeps it out of a junction that is not its turn (phi1, phi3), and it
does not check the road's edges. Unlike `Shield`, the decision has memory: `RssCheck` remembers
each constellation's last safe state, which decides the response once it turns unsafe (RSS's
definition of blame); `reset` forgets it.
"""

from __future__ import annotations

import math
import warnings
from typing import Any, NamedTuple, cast

from wisemove_sumo.errors import MissingExtraError
from wisemove_sumo.shield.core import Shield, ShieldConfig, ShieldDecision, assumed_top_speed
from wisemove_sumo.shield.route_geometry import follow_rate
from wisemove_sumo.shield.rss_junction import JunctionModel, scratch_region
from wisemove_sumo.world import World
from wisemove_sumo.world.intersection import RouteFrame
from wisemove_sumo.world.lane_keeping import steering_rate
from wisemove_sumo.world.observation import heading_error
from wisemove_sumo.world.vehicles import VehicleView

RSS_VERSION = 1
"""Goes up whenever the RSS shield's world model or response changes, so stored results of an older
one never mix in (`experiments.fingerprint`)."""
RSS_EXTRA = 'pip install "wisemove_sumo[rss]"'
"""How to get ad-rss, as the error of a missing ad-rss says."""
LONGITUDINAL = "rss_longitudinal"
LATERAL = "rss_lateral"
REASONS = (LONGITUDINAL, LATERAL)
"""Why the RSS shield intervened: RSS restricted the acceleration along the road, or across it."""
NPC_BRAKE_MIN = 4.5
"""Every NPC, once it responds, brakes at least this hard: the gentlest NPC vType's decel
(`cautious`, networks/routes.rou.xml; the others have 6) [m/s^2]."""
LATERAL_ACCEL_MAX = 0.2
LATERAL_BRAKE_MIN = 0.8
"""Lateral acceleration toward the other vehicle during the response time, and the least lateral
braking after it [m/s^2]: the values of ad-rss's CARLA integration."""
EGO_ID = 0
SEGMENTS = 10
"""Lane-segment ids: route index (in sorted order) * SEGMENTS + road-segment index."""


class Segment(NamedTuple):
    """One road segment of a route's road area: its stretch of the route [m], whether it is the
    junction, and its lane segment's id."""

    start: float
    end: float
    length: float
    junction: bool
    lane_id: int


def import_ad_rss() -> Any:
    """The `ad_rss` module, or a MissingExtraError that says how to install it. Its import registers
    a converter twice (a RuntimeWarning of the binding, harmless), which is kept quiet; so is its
    logger, which would print every dangerous state."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        try:
            import ad_rss
        except ImportError as error:
            raise MissingExtraError(
                f"The RSS shield needs Intel's ad-rss, which is not installed: {RSS_EXTRA} "
                "(or pip install ad-rss==5.0.0)."
            ) from error
    ad_rss.rss.core.setLogLevel("off")
    return ad_rss


class RssShield(Shield):
    """`Shield`'s interface (counters, `reset`, `decide`, `step`) with RSS's proper response as the decision."""

    def __init__(self, world: World, config: ShieldConfig | None = None):
        """
        Raises:
            MissingExtraError: ad-rss is not installed.
        """
        super().__init__(world, config)
        self._ad = import_ad_rss()
        self._roads: dict[tuple[str, bool], Any] = {}
        self._layouts: dict[tuple[str, bool], tuple[Segment, ...]] = {}
        self._objects: dict[tuple[str, bool], Any] = {}
        self._ids: dict[str, int] = {}
        self._time = 0
        self.last_response: Any = None
        """RSS's last `ProperResponse` (None before the first decision of the episode)."""
        self._start()

    def reset(self, world: World | None = None) -> None:
        """`Shield.reset`, and RSS forgets every constellation's history."""
        super().reset(world)
        self._start()

    def memory(self) -> object:
        """RSS's memory: a copy of the `RssCheck` (each constellation's last safe state, which decides
        who must respond once it turns unsafe), its clock and the objects' ids. Steps imagined from a
        snapshot would otherwise change the responses of the executed steps after it (measured:
        20 imagined steps in a dangerous stretch of `mixed` changed the next 40 responses)."""
        check = self._ad.rss.core.RssCheck()
        check.assign(self._rss_check)
        return check, self._time, dict(self._ids)

    def recall(self, memory: object) -> None:
        """Puts RSS's memory back as `memory()` saved it (the objects are made again as needed)."""
        check, time_index, ids = cast("tuple[Any, int, dict[str, int]]", memory)
        self._rss_check = self._ad.rss.core.RssCheck()
        self._rss_check.assign(check)
        self._time = time_index
        self._ids = dict(ids)
        self._objects.clear()

    def _start(self) -> None:
        """A fresh `RssCheck`, and the dynamics, roads and vehicles of the shield's (episode's) world."""
        self._roads.clear()
        self._layouts.clear()
        self._objects.clear()
        self._ids.clear()
        self._rss_check = self._ad.rss.core.RssCheck()
        self._region = scratch_region(self._ad)
        self.last_response = None
        world, cfg = self.world, self.config
        a_max = world.config.ego.a_max
        self._top_speed = assumed_top_speed(cfg, world.traffic)
        self._ego_dynamics = self._dynamics(world.config.dt, a_max, a_max, a_max)
        self._npc_dynamics = self._dynamics(cfg.npc_reaction, world.traffic.accel, cfg.npc_decel, NPC_BRAKE_MIN)
        self._held_dynamics = self._dynamics(cfg.npc_reaction, 0.0, cfg.npc_decel, NPC_BRAKE_MIN, margin=0.0)
        self._junction = None if world.arbiter is None else JunctionModel(self._ad, world, self._general_object)

    def decide(self, action: tuple[float, float]) -> ShieldDecision:
        """`action` = (a, rho) [m/s^2, rad/s] within RSS's proper response for the current state. A
        standing ego meets any braking restriction with any a <= 0 (braking cannot move it)."""
        a, rho = action
        response = self.proper_response()
        limits = response.acceleration_restrictions.longitudinal_range
        a_max = self.world.config.ego.a_max
        low = max(-a_max, limits.minimum.mAcceleration)
        high = min(a_max, limits.maximum.mAcceleration)
        reasons = []
        standing = self.world.ego.v <= 0.0 and a <= 0.0
        if not low <= a <= high and not standing:
            a = min(max(a, low), high)
            reasons.append(LONGITUDINAL)
        away = self._away(response)
        if away is not None:
            rho = self._steer_to(away)
            reasons.append(LATERAL)
        # RSS's proper response always lies within the ego's limits (its brake_min is a_max), so
        # what stands for "no safe action" is RSS's own: a dangerous situation (a safe distance lost
        # both along and across), the state its responses are meant never to reach
        safe = bool(response.is_safe)
        if reasons:
            decision = ShieldDecision((a, rho), True, tuple(reasons), safe=safe)
        else:
            decision = ShieldDecision(action, False, safe=safe)
        self._count(decision)
        self.last = decision
        return decision

    def proper_response(self) -> Any:
        """RSS's `ProperResponse` to the world's current state (advances RSS's clock by one step).

        Raises:
            RuntimeError: RSS rejected the world model (a bug of this module, not of the input).
        """
        ad = self._ad
        self._time += 1
        world_model = self.world_model()
        response = ad.rss.state.ProperResponse()
        if not self._rss_check.calculateProperResponse(world_model, response):
            raise RuntimeError(f"RSS rejected the world model of step {self.world.step_count}.")
        self.last_response = response
        return response

    @property
    def object_ids(self) -> dict[str, int]:
        """RSS's object id of each vehicle it has been given this episode, by vehicle id."""
        return dict(self._ids)

    def world_model(self) -> Any:
        """What RSS is given at the world's current state: its `WorldModel` (the clock's time index,
        the ego's dynamics, one constellation per relevant NPC; at any junction but the packaged
        crossing from `rss_junction.JunctionModel`)."""
        world_model = self._ad.rss.world.WorldModel()
        world_model.time_index = self._time
        world_model.default_ego_vehicle_rss_dynamics = self._ego_dynamics
        constellations = world_model.constellations
        if self._junction is not None:
            for constellation in self._junction.constellations(self._pair_dynamics):
                constellations.append(constellation)
        else:
            ego_view = self.world.ego_view
            ego_objects: dict[bool, Any] = {}
            for npc in self.world.npc_views:
                constellation = self._constellation(ego_view, npc, ego_objects)
                if constellation is not None:
                    constellations.append(constellation)
        return world_model

    # -- the world model -----------------------------------------------------------------------
    def _pair_dynamics(self, npc: VehicleView) -> tuple[Any, Any]:
        """(ego's, `npc`'s) RSS dynamics: an NPC the world holds at its line cannot accelerate."""
        return self._ego_dynamics, self._held_dynamics if npc.vid in self.world.held else self._npc_dynamics

    def _general_object(self, view: VehicleView) -> Any:
        """The vehicle's RSS object at a general junction (one per vehicle; `rss_junction` places it)."""
        return self._vehicle(view, crossing=False)

    def _reach(self, view: VehicleView) -> float:
        """A distance to the vehicle ahead (or, at the junction, to the junction) beyond which RSS judges
        this vehicle, following (or without the way), safe for at least the next two steps, so
        leaving its constellation out changes no response, not even through RSS's memory of the
        last safe state: the stopping distance RSS assumes for it (its response time at full
        acceleration, capped at `assumed_top_speed` unless already faster, then braking at brake_min)
        from its speed two steps of full acceleration on, plus what it covers in those two steps
        and the gap margin [m]."""
        cfg, dt = self.config, self.world.config.dt
        if view.vid == self.world.ego_view.vid:
            a_max = self.world.config.ego.a_max
            response_time, accel, brake_min = dt, a_max, a_max
        elif view.vid in self.world.held:
            response_time, accel, brake_min = cfg.npc_reaction, 0.0, NPC_BRAKE_MIN
        else:
            response_time, accel, brake_min = cfg.npc_reaction, self.world.traffic.accel, NPC_BRAKE_MIN
        soon = view.speed + 2.0 * accel * dt
        top = min(soon + accel * response_time, max(soon, self._top_speed))
        return 2.0 * dt * soon + top * response_time + top * top / (2.0 * brake_min) + cfg.gap_margin

    def _constellation(self, ego_view: VehicleView, npc: VehicleView, ego_objects: dict[bool, Any]) -> Any:
        """The RSS constellation of the ego and `npc`, or None when they cannot meet (different roads
        and one of them has left the junction) or RSS would judge them safe (`_reach`: on the ego's
        road the follower is that far behind; at the junction the one without the way is that far
        from it). `ego_objects` holds this step's ego object by kind (crossing or not), made once a
        step: each constellation gets its own copy of it (the binding copies on assignment)."""
        ego_route, npc_route = ego_view.route, npc.route
        if npc_route.route_id == ego_route.route_id:
            follower = ego_view if npc.s > ego_view.s else npc
            gap = max(npc.s - npc.length - ego_view.s, ego_view.s - ego_view.length - npc.s)
            if gap > self._reach(follower):
                return None
            kind = self._ad.rss.world.ConstellationType.SameDirection
            crossing = False
        else:
            if self._left_junction(ego_view) or self._left_junction(npc):
                return None
            kind = self._priority(npc_route)
            yielding = npc if kind == self._ad.rss.world.ConstellationType.IntersectionEgoHasPriority else ego_view
            if -yielding.s > self._reach(yielding):
                return None
            crossing = True
        # built only for the pairs kept: the binding's objects are what costs
        constellation = self._ad.rss.world.Constellation()
        constellation.constellation_type = kind
        if crossing:
            constellation.intersecting_road = self._road(npc_route, crossing=True)
        constellation.ego_vehicle_rss_dynamics = self._ego_dynamics
        constellation.object_rss_dynamics = self._held_dynamics if npc.vid in self.world.held else self._npc_dynamics
        ego = ego_objects.get(crossing)
        if ego is None:
            ego = ego_objects[crossing] = self._object(ego_view, crossing)
        constellation.ego_vehicle = ego
        constellation.object = self._object(npc, crossing)
        constellation.ego_vehicle_road = self._road(ego_route, crossing)
        return constellation

    def _priority(self, npc_route: RouteFrame) -> Any:
        """Who has the way at the junction: a priority road's NPC always; else the ego while it has
        the way or is in the junction, the NPC while the ego has not."""
        kinds = self._ad.rss.world.ConstellationType
        ego_has_way = self.world.highest_priority or self.world.atoms["in_intersection"]
        if npc_route.must_stop and ego_has_way:
            return kinds.IntersectionEgoHasPriority
        return kinds.IntersectionObjectHasPriority

    @staticmethod
    def _left_junction(view: VehicleView) -> bool:
        """The vehicle's rear is past the junction's far side on its route."""
        return view.s - view.length > view.route.junction_length

    def _segments(self, route: RouteFrame, crossing: bool) -> tuple[Segment, ...]:
        """The route's road segments: the whole road as one, or (crossing) its incoming edge, the
        junction and its outgoing edge; worked out once per route and kind for the episode, as every
        vehicle's object reads them every step."""
        key = (route.route_id, crossing)
        found = self._layouts.get(key)
        if found is None:
            junction = route.junction_length
            spans = (
                [(route.s_min, 0.0, False), (0.0, junction, True), (junction, route.s_max, False)]
                if crossing
                else [(route.s_min, route.s_max, False)]
            )
            first = sorted(self.world.intersection.routes).index(route.route_id) * SEGMENTS
            found = tuple(
                Segment(start, end, end - start, is_junction, first + index)
                for index, (start, end, is_junction) in enumerate(spans)
            )
            self._layouts[key] = found
        return found

    def _road(self, route: RouteFrame, crossing: bool) -> Any:
        """The route's RSS road area (made once per route and kind for the episode): one lane segment
        per road segment, as wide as the road. Its lanes all run one way, and RSS reads lateral
        positions in metres across the road, so splitting it into lanes would only add segments."""
        key = (route.route_id, crossing)
        road = self._roads.get(key)
        if road is not None:
            return road
        rss_world = self._ad.rss.world
        road = rss_world.RoadArea()
        for piece in self._segments(route, crossing):
            segment = rss_world.RoadSegment()
            segment.type = (
                rss_world.RoadSegmentType.Intersection if piece.junction else rss_world.RoadSegmentType.Normal
            )
            segment.minimum_length_before_intersecting_area = 0.0
            segment.minimum_length_after_intersecting_area = 0.0
            lane = rss_world.LaneSegment()
            lane.id = piece.lane_id
            lane.length.minimum = lane.length.maximum = piece.length
            lane.width.minimum = lane.width.maximum = 2.0 * route.half_width
            lane.driving_direction = rss_world.LaneDrivingDirection.Positive
            segment.lane_segments.append(lane)
            road.append(segment)
        self._roads[key] = road
        return road

    def _object(self, view: VehicleView, crossing: bool) -> Any:
        """The RSS object of a vehicle on its own route's road area (of that kind) this step: the
        intervals its footprint covers along and across the road in each road segment, and its
        speed along and across the road (RSS's lateral axis points right). Each vehicle's object is
        made once and updated."""
        route = view.route
        corners = view.corners()
        points = [route.project(x, y) for x, y in corners]
        along = [s for s, _ in points]
        # RSS measures across the road from its left edge, to the right.
        width = 2.0 * route.half_width
        across = [route.half_width - lateral for _, lateral in points]
        s_low, s_high = min(along), max(along)
        y_low = min(max(min(across) / width, 0.0), 1.0)
        y_high = min(max(max(across) / width, y_low), 1.0)
        obj = self._vehicle(view, crossing)
        regions = obj.occupied_regions
        del regions[:]
        region, lon, lat = self._region
        found = 0
        for piece in self._segments(route, crossing):
            start, end = piece.start, piece.end
            low, high = max(s_low, start), min(s_high, end)
            if low > high:
                continue
            region.segment_id = piece.lane_id
            lon.minimum = (low - start) / piece.length
            lon.maximum = (high - start) / piece.length
            lat.minimum = y_low
            lat.maximum = y_high
            regions.append(region)
            found += 1
        if not found:
            raise RuntimeError(f"Vehicle {view.vid!r} is off route {route.route_id!r}'s road: footprint {corners}.")
        error = heading_error(view.heading, route)
        velocity = obj.velocity
        velocity.speed_lon_min = velocity.speed_lon_max = max(0.0, view.speed * math.cos(error))
        # A clockwise heading error moves the vehicle toward the right: RSS's positive lateral speed.
        velocity.speed_lat_min = velocity.speed_lat_max = view.speed * math.sin(error)
        return obj

    def _vehicle(self, view: VehicleView, crossing: bool) -> Any:
        """The vehicle's RSS object, made at its first sight: its id, type and the unstructured state,
        which RSS checks for validity and structured constellations do not read (set once)."""
        key = (view.vid, crossing)
        obj = self._objects.get(key)
        if obj is not None:
            return obj
        rss_world = self._ad.rss.world
        obj = rss_world.Object()
        is_ego = view.vid == self.world.ego_view.vid
        obj.object_id = EGO_ID if is_ego else self._ids.setdefault(view.vid, len(self._ids) + 1)
        obj.object_type = rss_world.ObjectType.EgoVehicle if is_ego else rss_world.ObjectType.OtherVehicle
        state = obj.state
        state.center_point.x, state.center_point.y = view.cx, view.cy
        state.yaw = math.pi / 2 - view.heading
        state.dimension.length, state.dimension.width = view.length, view.width
        state.speed_range.minimum = state.speed_range.maximum = view.speed
        state.yaw_rate = state.steering_angle = 0.0
        self._objects[key] = obj
        return obj

    def _dynamics(
        self, response_time: float, accel: float, brake_max: float, brake_min: float, margin: float | None = None
    ) -> Any:
        """RSS dynamics of a vehicle that responds after `response_time` [s], meanwhile accelerating at
        most `accel`, then brakes at least `brake_min` and at most `brake_max` [m/s^2, positive],
        keeping `margin` (default `gap_margin`) as its smallest longitudinal gap [m]."""
        dynamics = self._ad.rss.world.RssDynamics()
        dynamics.response_time = response_time
        dynamics.max_speed_on_acceleration = self._top_speed
        dynamics.alpha_lon.accel_max = accel
        dynamics.alpha_lon.brake_max = -brake_max
        dynamics.alpha_lon.brake_min = -brake_min
        dynamics.alpha_lon.brake_min_correct = -brake_min
        dynamics.alpha_lat.accel_max = LATERAL_ACCEL_MAX
        dynamics.alpha_lat.brake_min = -LATERAL_BRAKE_MIN
        dynamics.lateral_fluctuation_margin = self.config.side_margin
        dynamics.min_longitudinal_safety_distance = self.config.gap_margin if margin is None else margin
        unstructured = dynamics.unstructured_settings  # unused by structured constellations, but checked
        unstructured.pedestrian_turning_radius = 2.0
        unstructured.drive_away_max_angle = 2.4
        unstructured.vehicle_yaw_rate_change = 0.3
        unstructured.vehicle_min_radius = 3.5
        unstructured.vehicle_trajectory_calculation_step = 0.2
        return dynamics

    # -- the response ----------------------------------------------------------------------------
    def _away(self, response: Any) -> float | None:
        """The lateral target (a lane centre, left of the route's centre line positive) that steers
        away from the side RSS restricts, or None when it restricts neither."""
        brake = self._ad.rss.state.LateralResponse.BrakeMin
        left, right = response.lateral_response_left == brake, response.lateral_response_right == brake
        if left == right:  # neither, or both: nowhere to steer away to
            return None
        view = self.world.ego_view
        offsets = view.route.lane_offsets if self._junction is None else self._lanes_here(view)
        if left:
            return max((o for o in offsets if o <= view.lateral), default=min(offsets))
        return min((o for o in offsets if o >= view.lateral), default=max(offsets))

    @staticmethod
    def _lanes_here(view: VehicleView) -> tuple[float, ...]:
        """The lane centres of the edge the ego is on (in the junction, of the edge it came from)."""
        route = view.route
        piece = route.piece_at(view.s)
        if not piece.edge:
            piece = route.pieces[route.pieces.index(piece) - 1]
        return piece.lane_offsets

    def _steer_to(self, target: float) -> float:
        """The steering rate toward the lateral `target`: the lane-keeping law on the packaged crossing,
        at any other junction its form that follows the curved path (`route_geometry.follow_rate`)."""
        world = self.world
        if self._junction is None:
            return steering_rate(world, target)
        route = world.ego_view.route
        return follow_rate(world.ego, route, world.config.ego, world.config.dt, target, None)
