"""Responsibility-Sensitive Safety (RSS) behind the shield interface: Intel's `ad-rss` library
decides, from the world's geometry and right of way, how hard the ego may accelerate (docs/rss.md).

Each `decide` builds RSS's structured world model of this step and runs `RssCheck` on it:

* **road areas**: each route (`world.intersection.routes`) is one road of its lanes (RSS orders a
  road's lanes left to right, in the direction of travel); a road crossing the other has three
  segments, its incoming edge, the junction (RSS's `Intersection` segment, all of it the
  intersecting area: the junction is the square where the two roads overlap) and its outgoing
  edge. A vehicle occupies the lane intervals its footprint covers (`VehicleView.corners`,
  projected into the route frame).
* **constellations**, one per NPC: an NPC of the ego's road (either lane) is `SameDirection`;
  one of the crossing road is an intersection, while neither has left the junction with its rear:
  `IntersectionObjectHasPriority` for a priority road's NPC (a two-way stop's major road), else
  `IntersectionEgoHasPriority` while the ego has the way (`World.highest_priority`, or it is in the
  junction: the world then holds the NPCs that keep the rule, world/right_of_way.py) and
  `IntersectionObjectHasPriority` while it has not.
* **dynamics** from our bounds: the ego responds within one world step (response time `dt`),
  accelerates and brakes at most `a_max` (its brake_max, brake_min and brake_min_correct are all
  -a_max: the bicycle model has one limit); an NPC responds after `ShieldConfig.npc_reaction`,
  accelerates at most `npc_accel`, brakes at most `npc_decel` and at least `NPC_BRAKE_MIN`; every
  vehicle's speed while accelerating stays below `npc_max_speed`; the smallest longitudinal gap is
  `gap_margin`, the lateral fluctuation margin `side_margin`. The lateral accelerations
  (`LATERAL_ACCEL_MAX`, `LATERAL_BRAKE_MIN`) are RSS's customary values, not bounds of ours.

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
from typing import Any

from wisemove_sumo.errors import MissingExtraError
from wisemove_sumo.shield.core import Shield, ShieldConfig, ShieldDecision
from wisemove_sumo.world import World
from wisemove_sumo.world.intersection import RouteFrame
from wisemove_sumo.world.lane_keeping import steering_rate
from wisemove_sumo.world.observation import heading_error
from wisemove_sumo.world.vehicles import VehicleView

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
SEGMENT = 10
"""Lane-segment ids: route index * SEGMENT * SEGMENT + segment index * SEGMENT + RSS lane index."""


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
        super().__init__(world, config)
        self._ad = import_ad_rss()
        self._roads: dict[tuple[str, bool], Any] = {}
        self._ids: dict[str, int] = {}
        self._time = 0
        self._rss_check = self._ad.rss.core.RssCheck()
        self._ego_dynamics = self._dynamics(
            world.config.dt, world.config.ego.a_max, world.config.ego.a_max, world.config.ego.a_max
        )
        self._npc_dynamics = self._dynamics(
            self.config.npc_reaction, self.config.npc_accel, self.config.npc_decel, NPC_BRAKE_MIN
        )
        self.last_response: Any = None
        """RSS's last `ProperResponse` (None before the first decision of the episode)."""

    def reset(self, world: World | None = None) -> None:
        """`Shield.reset`, and RSS forgets every constellation's history."""
        super().reset(world)
        self._roads.clear()
        self._ids.clear()
        self._rss_check = self._ad.rss.core.RssCheck()
        self.last_response = None

    def decide(self, action: tuple[float, float]) -> ShieldDecision:
        """`action` = (a, rho) [m/s^2, rad/s] within RSS's proper response for the current state."""
        a, rho = action
        response = self.proper_response()
        limits = response.acceleration_restrictions.longitudinal_range
        a_max = self.world.config.ego.a_max
        low = max(-a_max, limits.minimum.mAcceleration)
        high = min(a_max, limits.maximum.mAcceleration)
        reasons = []
        if not low <= a <= high:
            a = min(max(a, low), high)
            reasons.append(LONGITUDINAL)
        away = self._away(response)
        if away is not None:
            rho = steering_rate(self.world, away)
            reasons.append(LATERAL)
        self.steps += 1
        self.episode_steps += 1
        if reasons:
            self.interventions += 1
            self.episode_interventions += 1
            decision = ShieldDecision((a, rho), True, tuple(reasons))
        else:
            decision = ShieldDecision(action, False)
        self.last = decision
        return decision

    def proper_response(self) -> Any:
        """RSS's `ProperResponse` to the world's current state (advances RSS's clock by one step).

        Raises:
            RuntimeError: RSS rejected the world model (a bug of this module, not of the input).
        """
        ad = self._ad
        world_model = ad.rss.world.WorldModel()
        self._time += 1
        world_model.time_index = self._time
        world_model.default_ego_vehicle_rss_dynamics = self._ego_dynamics
        ego_view = self.world.ego_view
        egos: dict[bool, Any] = {}
        for npc in self.world.npc_views:
            constellation = self._constellation(ego_view, egos, npc)
            if constellation is not None:
                world_model.constellations.append(constellation)
        response = ad.rss.state.ProperResponse()
        if not self._rss_check.calculateProperResponse(world_model, response):
            raise RuntimeError(f"RSS rejected the world model of step {self.world.step_count}.")
        self.last_response = response
        return response

    # -- the world model -----------------------------------------------------------------------
    def _constellation(self, ego_view: VehicleView, egos: dict[bool, Any], npc: VehicleView) -> Any:
        """The RSS constellation of the ego and `npc`, or None when they cannot meet (different
        roads and one of them has left the junction). `egos`: the ego's RSS objects of this step by
        road kind (crossing or not), filled as needed."""
        ad = self._ad
        kinds = ad.rss.world.ConstellationType
        ego_route, npc_route = ego_view.route, npc.route
        constellation = ad.rss.world.Constellation()
        constellation.ego_vehicle_rss_dynamics = self._ego_dynamics
        constellation.object_rss_dynamics = self._npc_dynamics
        npc_id = self._ids.setdefault(npc.vid, len(self._ids) + 1)
        if npc_route.route_id == ego_route.route_id:
            constellation.constellation_type = kinds.SameDirection
            constellation.ego_vehicle = self._ego(ego_view, egos, crossing=False)
            constellation.object = self._object(npc, npc_id, ad.rss.world.ObjectType.OtherVehicle, crossing=False)
            constellation.ego_vehicle_road = self._road(ego_route, crossing=False)
            return constellation
        if self._left_junction(ego_view) or self._left_junction(npc):
            return None
        constellation.constellation_type = self._priority(npc_route)
        constellation.ego_vehicle = self._ego(ego_view, egos, crossing=True)
        constellation.object = self._object(npc, npc_id, ad.rss.world.ObjectType.OtherVehicle, crossing=True)
        constellation.ego_vehicle_road = self._road(ego_route, crossing=True)
        constellation.intersecting_road = self._road(npc_route, crossing=True)
        return constellation

    def _ego(self, view: VehicleView, egos: dict[bool, Any], crossing: bool) -> Any:
        """The ego's RSS object on its road of that kind, made once a step."""
        if crossing not in egos:
            egos[crossing] = self._object(view, EGO_ID, self._ad.rss.world.ObjectType.EgoVehicle, crossing)
        return egos[crossing]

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

    def _segments(self, route: RouteFrame, crossing: bool) -> list[tuple[float, float, bool]]:
        """(start s, end s, is the junction) of the route's road segments: the whole road as one, or
        (crossing) its incoming edge, the junction and its outgoing edge."""
        if not crossing:
            return [(route.s_min, route.s_max, False)]
        return [
            (route.s_min, 0.0, False),
            (0.0, route.junction_length, True),
            (route.junction_length, route.s_max, False),
        ]

    def _road(self, route: RouteFrame, crossing: bool) -> Any:
        """The route's RSS road area (cached per route and kind for the episode)."""
        key = (route.route_id, crossing)
        road = self._roads.get(key)
        if road is not None:
            return road
        ad = self._ad
        physics, rss_world = ad.physics, ad.rss.world
        road = rss_world.RoadArea()
        width = physics.Distance(route.lane_width)
        for index, (start, end, junction) in enumerate(self._segments(route, crossing)):
            segment = rss_world.RoadSegment()
            segment.type = rss_world.RoadSegmentType.Intersection if junction else rss_world.RoadSegmentType.Normal
            segment.minimum_length_before_intersecting_area = physics.Distance(0.0)
            segment.minimum_length_after_intersecting_area = physics.Distance(0.0)
            length = physics.Distance(end - start)
            for lane in range(len(route.lane_offsets)):
                lane_segment = rss_world.LaneSegment()
                lane_segment.id = self._lane_id(route, index, lane)
                lane_segment.length.minimum = length
                lane_segment.length.maximum = length
                lane_segment.width.minimum = width
                lane_segment.width.maximum = width
                lane_segment.driving_direction = rss_world.LaneDrivingDirection.Positive
                segment.lane_segments.append(lane_segment)
            road.append(segment)
        self._roads[key] = road
        return road

    def _lane_id(self, route: RouteFrame, segment: int, lane: int) -> int:
        """The id of RSS lane `lane` (0 = leftmost) of the route's segment `segment`."""
        routes = sorted(self.world.intersection.routes)
        return (routes.index(route.route_id) * SEGMENT + segment) * SEGMENT + lane

    def _object(self, view: VehicleView, object_id: int, kind: Any, crossing: bool) -> Any:
        """The RSS object of a vehicle on its own route's road area: the lane intervals its footprint
        covers, and its speed along and across the road (RSS's lateral axis points right)."""
        ad = self._ad
        physics, rss_world = ad.physics, ad.rss.world
        route = view.route
        corners = view.corners()
        along = [route.s(x, y) for x, y in corners]
        # RSS measures across the road from its left edge to the right; lanes are ordered that way.
        across = [route.half_width - route.lateral(x, y) for x, y in corners]
        s_low, s_high = min(along), max(along)
        y_low, y_high = min(across), max(across)
        lanes = len(route.lane_offsets)
        lane_width = route.lane_width
        y_low = min(max(y_low, 0.0), lanes * lane_width)
        y_high = min(max(y_high, y_low), lanes * lane_width)
        obj = rss_world.Object()
        obj.object_id = object_id
        obj.object_type = kind
        for index, (start, end, _) in enumerate(self._segments(route, crossing)):
            low, high = max(s_low, start), min(s_high, end)
            if low > high:
                continue
            for lane in range(lanes):
                lane_low, lane_high = max(y_low, lane * lane_width), min(y_high, (lane + 1) * lane_width)
                if lane_low > lane_high:
                    continue
                region = rss_world.OccupiedRegion()
                region.segment_id = self._lane_id(route, index, lane)
                region.lon_range.minimum = physics.ParametricValue((low - start) / (end - start))
                region.lon_range.maximum = physics.ParametricValue((high - start) / (end - start))
                region.lat_range.minimum = physics.ParametricValue(lane_low / lane_width - lane)
                region.lat_range.maximum = physics.ParametricValue(lane_high / lane_width - lane)
                obj.occupied_regions.append(region)
        if not len(obj.occupied_regions):
            raise RuntimeError(f"Vehicle {view.vid!r} covers no lane of route {route.route_id!r}: footprint {corners}.")
        speed = view.speed
        error = heading_error(view.heading, route)
        along_speed = physics.Speed(max(0.0, speed * math.cos(error)))
        across_speed = physics.Speed(speed * math.sin(error))  # clockwise heading error: toward the right
        obj.velocity.speed_lon_min = along_speed
        obj.velocity.speed_lon_max = along_speed
        obj.velocity.speed_lat_min = across_speed
        obj.velocity.speed_lat_max = across_speed
        state = obj.state
        state.center_point.x = physics.Distance(view.cx)
        state.center_point.y = physics.Distance(view.cy)
        state.yaw = physics.Angle(math.pi / 2 - view.heading)
        state.dimension.length = physics.Distance(view.length)
        state.dimension.width = physics.Distance(view.width)
        state.speed_range.minimum = physics.Speed(speed)
        state.speed_range.maximum = physics.Speed(speed)
        state.yaw_rate = physics.AngularVelocity(0.0)
        state.steering_angle = physics.Angle(0.0)
        return obj

    def _dynamics(self, response_time: float, accel: float, brake_max: float, brake_min: float) -> Any:
        """RSS dynamics of a vehicle that responds after `response_time` [s], meanwhile accelerating at
        most `accel`, then brakes at least `brake_min` and at most `brake_max` [m/s^2, positive]."""
        ad = self._ad
        physics = ad.physics
        dynamics = ad.rss.world.RssDynamics()
        dynamics.response_time = physics.Duration(response_time)
        dynamics.max_speed_on_acceleration = physics.Speed(self.config.npc_max_speed)
        dynamics.alpha_lon.accel_max = physics.Acceleration(accel)
        dynamics.alpha_lon.brake_max = physics.Acceleration(-brake_max)
        dynamics.alpha_lon.brake_min = physics.Acceleration(-brake_min)
        dynamics.alpha_lon.brake_min_correct = physics.Acceleration(-brake_min)
        dynamics.alpha_lat.accel_max = physics.Acceleration(LATERAL_ACCEL_MAX)
        dynamics.alpha_lat.brake_min = physics.Acceleration(-LATERAL_BRAKE_MIN)
        dynamics.lateral_fluctuation_margin = physics.Distance(self.config.side_margin)
        dynamics.min_longitudinal_safety_distance = physics.Distance(self.config.gap_margin)
        unstructured = dynamics.unstructured_settings  # unused by structured constellations, but checked
        unstructured.pedestrian_turning_radius = physics.Distance(2.0)
        unstructured.drive_away_max_angle = physics.Angle(2.4)
        unstructured.vehicle_yaw_rate_change = physics.AngularAcceleration(0.3)
        unstructured.vehicle_min_radius = physics.Distance(3.5)
        unstructured.vehicle_trajectory_calculation_step = physics.Duration(0.2)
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
        offsets = view.route.lane_offsets
        if left:
            return max((o for o in offsets if o <= view.lateral), default=min(offsets))
        return min((o for o in offsets if o >= view.lateral), default=max(offsets))
