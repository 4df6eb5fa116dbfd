"""RSS's structured world model at any junction but the packaged crossing (docs/rss.md "At any
junction"): from the junction's rule module, its conflict areas and the ego's curved `RoutePath`,
one constellation per relevant NPC each step.

* **same direction**: an NPC that drives along the ego's path (`route_geometry.path_views`: on its
  route, or in its lane before turning off, on its outgoing edge after turning in) is
  `SameDirection` on the ego's road, one segment from the path's start to its end, positions the
  path's s;
* **intersection**: an NPC on a link that has a conflict area with the ego's link
  (`junctions.conflicts`), while both are still in or before the junction (the arbiter's
  `Situation`), is an intersection constellation: each road runs along its vehicle's own path, and
  its `Intersection` segment is that path's stretch of the conflict area (`conflict_areas.stretches`,
  the footprints' reach either side of the crossing point), so RSS's distances to enter and leave
  the intersection are the distances to that area along each path. Who has priority is the rule's
  (`rule.priority_links` of the ego's link, and of the NPC's link with the NPC in the ego's place):
  only the NPC's -> `IntersectionObjectHasPriority`, only the ego's -> `IntersectionEgoHasPriority`,
  both or neither -> `IntersectionSamePriority`;
* **opposite direction**: an NPC heading against the path on one of its edges (a two-way road),
  left of the ego's lanes, is `OppositeDirection`: the ego's road gets a lane running the other way
  on its left, as wide as reaches to the NPC's far side.

An NPC none of these fit (it drives away on another edge, or crosses where the ego's link has no
conflict area) is in no constellation. The lanes of the ego's road are one band as wide as the widest
of its edges' car lanes (`route_geometry.road_band`); RSS reads positions across it from its left edge.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

from wisemove_sumo.shield.conflict_areas import AreaStretch, stretches
from wisemove_sumo.shield.route_geometry import ALIGNED_HEADING, path_views, road_band, wrap
from wisemove_sumo.world import World
from wisemove_sumo.world.junctions.conflicts import polyline_length
from wisemove_sumo.world.junctions.situation import Approach, Situation
from wisemove_sumo.world.route_path import RoutePath
from wisemove_sumo.world.vehicles import DiscreteState, VehicleView

EGO_ROAD, FOE_ROAD = 1, 2
"""Lane-segment ids: road (ego's or the foe's) * 100 + road segment * 10 + lane across."""
ONCOMING_LANE_MIN = 3.0
"""The least width of the lane RSS is given for an oncoming NPC [m] (else up to its far side,
rounded up to half a metre)."""
Span = tuple[float, float, bool]
"""(start s, end s, is the intersecting area) of one road segment along a path."""
Lane = tuple[float, float, bool]
"""(left lateral, right lateral, runs along the path) of one lane across a road [m]."""


def scratch_region(ad: Any) -> tuple[Any, Any, Any]:
    """An RSS `OccupiedRegion` with its longitudinal and lateral ranges (references into it), to fill
    and append to an object's regions, which copies it: one serves every region of every object, and
    each call into the binding costs about a microsecond."""
    region = ad.rss.world.OccupiedRegion()
    return region, region.lon_range, region.lat_range


def band(route: RoutePath) -> tuple[float, float]:
    """(left, right) lateral edges of the ego's lanes: the widest of its edges' car lanes [m]."""
    edges = [road_band(route, piece.start) for piece in route.pieces if piece.edge]
    found = [b for b in edges if b is not None] or [(-route.half_width, route.half_width)]
    return max(b[1] for b in found), min(b[0] for b in found)


class JunctionModel:
    """Builds one step's constellations at a general junction (see the module docstring)."""

    def __init__(self, ad: Any, world: World, make_object: Callable[[VehicleView], Any]):
        """`make_object(view)` gives the vehicle's RSS object with its id, type and state set (the
        shield's, so ids last across steps); its regions and velocity are filled here."""
        if world.arbiter is None:
            raise ValueError(
                "JunctionModel needs a world with a junction rule (world.arbiter); the packaged crossing has none."
            )
        self._ad = ad
        self.world = world
        self.arbiter = world.arbiter
        self._make_object = make_object
        self._areas: dict[int, tuple[AreaStretch, ...]] = {}
        self._roads: dict[tuple[int, tuple[Span, ...], tuple[Lane, ...]], Any] = {}
        self._bands: dict[str, tuple[float, float]] = {}
        self._region = scratch_region(ad)
        self._ego_layout: tuple[tuple[Span, ...], tuple[Lane, ...]] | None = None
        """The layout the ego's object holds this step (None: none yet)."""

    def _band(self, route: RoutePath) -> tuple[float, float]:
        """`band(route)`, once per route for the episode."""
        found = self._bands.get(route.route_id)
        if found is None:
            found = self._bands[route.route_id] = band(route)
        return found

    def constellations(self, dynamics: Callable[[VehicleView], tuple[Any, Any]]) -> list[Any]:
        """This step's constellations; `dynamics(npc)` gives (ego's, NPC's) RSS dynamics."""
        world = self.world
        arbiter = self.arbiter
        ego = world.ego_view
        views = world.npc_views
        states = world.npc_states
        fresh = DiscreteState()
        situation = arbiter.situation(
            ego, world.ego_state, views, [states.get(v.vid, fresh) for v in views], world.config.dt
        )
        approaches = {a.vid: a for a in situation.others} if situation is not None else {}
        aligned = {view.vid: view for view in path_views(ego.route, views)}
        areas = self._stretches(situation, views)
        self._ego_layout = None
        found = []
        for npc in views:
            ego_dynamics, npc_dynamics = dynamics(npc)
            if npc.vid in aligned:
                constellation = self._same_direction(ego, aligned[npc.vid])
            elif situation is not None and npc.vid in approaches and approaches[npc.vid].link in areas:
                approach = approaches[npc.vid]
                kind = self._priority(situation, approach)
                constellation = self._intersection(ego, npc, areas[approach.link], approach.link, kind)
            else:
                constellation = self._opposite(ego, npc)
            if constellation is None:
                continue
            constellation.ego_vehicle_rss_dynamics = ego_dynamics
            constellation.object_rss_dynamics = npc_dynamics
            found.append(constellation)
        return found

    # -- the constellations ------------------------------------------------------------------------
    def _same_direction(self, ego: VehicleView, npc: VehicleView) -> Any:
        """Both on the ego's road along its path (`npc` as seen on the ego's path)."""
        route = ego.route
        left, right = self._band(route)
        spans = [(route.s_min, route.s_max, False)]
        lanes = [(left, right, True)]
        constellation = self._ad.rss.world.Constellation()
        constellation.constellation_type = self._ad.rss.world.ConstellationType.SameDirection
        constellation.ego_vehicle_road = self._road(EGO_ROAD, spans, lanes)
        constellation.ego_vehicle = self._place_ego(ego, spans, lanes)
        constellation.object = self._place(npc, route, EGO_ROAD, spans, lanes, against=False)
        return constellation

    def _opposite(self, ego: VehicleView, npc: VehicleView) -> Any:
        """`npc` heading against the ego's path on one of its edges, left of the ego's lanes, or None."""
        route = ego.route
        s, _ = route.project(npc.x, npc.y)
        if not route.s_min <= s <= route.s_max or road_band(route, s) is None:
            return None
        if abs(wrap(npc.heading - route.heading_at(s) - math.pi)) > ALIGNED_HEADING:
            return None
        left, right = self._band(route)
        points = [route.project(x, y) for x, y in npc.corners()]
        far = max(lateral for _, lateral in points)
        if far < left:
            return None  # not left of the ego's lanes: on a road beside, not the ego's two-way road
        spans = [(route.s_min, route.s_max, False)]
        width = max(math.ceil(2.0 * (far - left)) / 2.0, ONCOMING_LANE_MIN)  # in half metres: few layouts
        lanes = [(left + width, left, False), (left, right, True)]
        constellation = self._ad.rss.world.Constellation()
        constellation.constellation_type = self._ad.rss.world.ConstellationType.OppositeDirection
        constellation.ego_vehicle_road = self._road(EGO_ROAD, spans, lanes)
        constellation.ego_vehicle = self._place_ego(ego, spans, lanes)
        constellation.object = self._place(npc, route, EGO_ROAD, spans, lanes, against=True, points=points)
        return constellation

    def _intersection(self, ego: VehicleView, npc: VehicleView, area: AreaStretch, link: int, kind: Any) -> Any:
        """Ego and `npc` on their own paths, each road's intersecting area its stretch of `area`."""
        ego_route, npc_route = ego.route, npc.route
        scale = npc_route.junction_length / max(polyline_length(self.arbiter.junction.links[link].shape), 1e-9)
        ego_spans = self._crossing(ego_route, area.s, area.reach)
        npc_spans = self._crossing(npc_route, area.foe_s * scale, area.foe_reach)
        ego_lanes = [(*self._band(ego_route), True)]
        npc_lanes = [(*self._band(npc_route), True)]
        constellation = self._ad.rss.world.Constellation()
        constellation.constellation_type = kind
        constellation.ego_vehicle_road = self._road(EGO_ROAD, ego_spans, ego_lanes)
        constellation.intersecting_road = self._road(FOE_ROAD, npc_spans, npc_lanes)
        constellation.ego_vehicle = self._place_ego(ego, ego_spans, ego_lanes)
        constellation.object = self._place(npc, npc_route, FOE_ROAD, npc_spans, npc_lanes, against=False)
        return constellation

    @staticmethod
    def _crossing(route: RoutePath, s: float, reach: float) -> list[Span]:
        """The path's road segments: before the area, the area (`reach` either side of s), after it."""
        start = min(max(s - reach, route.s_min + 0.01), route.s_max - 0.02)
        end = min(max(s + reach, start + 0.01), route.s_max - 0.01)
        return [(route.s_min, start, False), (start, end, True), (end, route.s_max, False)]

    def _priority(self, situation: Situation, foe: Approach) -> Any:
        """Who has the way between the ego and `foe` by the rule: the one whose link has priority over
        the other's (`priority_links`, asked with each in the ego's place), else the same."""
        kinds = self._ad.rss.world.ConstellationType
        rule = self.arbiter.rule
        foe_first = foe.link in rule.priority_links(situation)
        others = (situation.ego, *(o for o in situation.others if o.vid != foe.vid))
        ego_first = situation.ego.link in rule.priority_links(Situation(foe, others, situation.signals))
        if foe_first and not ego_first:
            return kinds.IntersectionObjectHasPriority
        if ego_first and not foe_first:
            return kinds.IntersectionEgoHasPriority
        return kinds.IntersectionSamePriority

    def _stretches(self, situation: Situation | None, views: list[VehicleView]) -> dict[int, AreaStretch]:
        """The ego's link's conflict areas by foe link (cached per link), none once it has left the junction."""
        if situation is None:
            return {}
        arbiter = self.arbiter
        index = situation.ego.link
        if index not in self._areas:
            width = max((v.width for v in views), default=self.world.config.ego.width)
            link = arbiter.junction.links[index]
            route = self.world.ego_view.route
            self._areas[index] = stretches(
                arbiter.junction, link, route.junction_length, self.world.config.ego.width, width
            )
        return {area.foe: area for area in self._areas[index]}

    # -- roads and objects -------------------------------------------------------------------------
    def _road(self, road: int, spans: list[Span], lanes: list[Lane]) -> Any:
        """An RSS road area: per span one road segment, per lane (left to right) one lane segment;
        made once per layout for the episode (the binding's objects cost more to build than to copy)."""
        key = (road, tuple(spans), tuple(lanes))
        cached = self._roads.get(key)
        if cached is not None:
            return cached
        rss_world = self._ad.rss.world
        area = rss_world.RoadArea()
        for index, (start, end, crossing) in enumerate(spans):
            segment = rss_world.RoadSegment()
            segment.type = rss_world.RoadSegmentType.Intersection if crossing else rss_world.RoadSegmentType.Normal
            segment.minimum_length_before_intersecting_area = 0.0
            segment.minimum_length_after_intersecting_area = 0.0
            for across, (left, right, along) in enumerate(lanes):
                lane = rss_world.LaneSegment()
                lane.id = road * 100 + index * 10 + across
                lane.length.minimum = lane.length.maximum = end - start
                lane.width.minimum = lane.width.maximum = left - right
                direction = rss_world.LaneDrivingDirection
                lane.driving_direction = direction.Positive if along else direction.Negative
                segment.lane_segments.append(lane)
            area.append(segment)
        self._roads[key] = area
        return area

    def _place_ego(self, ego: VehicleView, spans: list[Span], lanes: list[Lane]) -> Any:
        """`_place` of the ego on its own road, unless its one object holds that layout from this
        step already (every same-direction constellation shares one): each constellation copies it
        on assignment, before the next layout refills it."""
        key = (tuple(spans), tuple(lanes))
        if key != self._ego_layout:
            self._place(ego, ego.route, EGO_ROAD, spans, lanes, against=False)
            self._ego_layout = key
        return self._make_object(ego)

    def _place(
        self,
        view: VehicleView,
        route: RoutePath,
        road: int,
        spans: list[Span],
        lanes: list[Lane],
        against: bool,
        points: list[tuple[float, float]] | None = None,
    ) -> Any:
        """The vehicle's RSS object on a road along `route`: the regions its footprint covers (clamped
        onto the road across it), and its speed along and across the path; `against`: it drives the
        other way, and RSS takes its speed along its own direction. A footprint beyond the road's
        ends along the path (corners projected past them on a curve, a vehicle off the modelled
        stretch) is clamped onto them too: RSS needs every object on some segment. `points`: its
        corners projected onto `route` (`route.project`), when the caller has them already."""
        if points is None:
            points = [route.project(x, y) for x, y in view.corners()]
        first, last = spans[0][0], spans[-1][1]
        s_low = min(max(min(p[0] for p in points), first), last)
        s_high = min(max(max(p[0] for p in points), s_low), last)
        outer_left, outer_right = lanes[0][0], lanes[-1][1]
        lat_high = min(max(max(p[1] for p in points), outer_right), outer_left)
        lat_low = min(max(min(p[1] for p in points), outer_right), lat_high)
        obj = self._make_object(view)
        regions = obj.occupied_regions
        del regions[:]
        region, lon, lat = self._region
        found = 0
        for index, (start, end, _) in enumerate(spans):
            low, high = max(s_low, start), min(s_high, end)
            if low > high:
                continue
            for across, (left, right, _) in enumerate(lanes):
                top, bottom = min(lat_high, left), max(lat_low, right)
                if top < bottom:
                    continue
                region.segment_id = road * 100 + index * 10 + across
                lon.minimum = (low - start) / (end - start)
                lon.maximum = (high - start) / (end - start)
                lat.minimum = (left - top) / (left - right)
                lat.maximum = (left - bottom) / (left - right)
                regions.append(region)
                found += 1
        if not found:
            raise RuntimeError(
                f"Vehicle {view.vid!r} is off route {route.route_id!r}'s road: footprint {view.corners()}."
            )
        s_front = min(max((s_low + s_high) / 2, route.s_min), route.s_max)
        error = wrap(view.heading - route.heading_at(s_front))
        velocity = obj.velocity
        along = view.speed * math.cos(error)
        velocity.speed_lon_min = velocity.speed_lon_max = max(0.0, -along if against else along)
        velocity.speed_lat_min = velocity.speed_lat_max = view.speed * math.sin(error)
        return obj
