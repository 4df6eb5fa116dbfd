"""The world's whole-network mode (`WorldConfig.background_routes`): SUMO runs the user's whole
network and route files, and each step the world reads only the vehicles near the ego.

The session runs the network with the background routes (`whole_network.network_command`), warmed
up once after start-up (`whole_network.NetworkWarmUp`: the config's `warm_up_begin` and
`warm_up_vehicles`); every reset loads the state saved after it, as in every world. The ego is
inserted on its route through the junction without SUMO's insertion checks (the city's traffic
is where it is), and one context subscription on it (`nearby.Nearby`, its radius what the ego can
meet within the longest critical gap, `whole_network.default_radius`) names the vehicles the
world reads. A nearby vehicle whose route takes a movement through the junction (`MovementIndex`)
gets that movement's route path's view and flags, as the world's own NPCs do: the predicates,
the junction's rule and its discrete state read it. The others cannot meet the ego at the
junction, and count for the collision test only (viewed on the ego's path, when near enough).
The ego's leader is the nearest vehicle ahead in its lane along its path, whatever its movement.

A load (a reset, a restore) drops the subscription and the session's clean-up removes the ego
first, so the world ends the subscription before and makes it again after (`nearby`).
"""

from __future__ import annotations

import math

from wisemove_sumo.world import bicycle
from wisemove_sumo.world.config import WorldConfig
from wisemove_sumo.world.episode import EpisodeState
from wisemove_sumo.world.intersection import Intersection, api_routes
from wisemove_sumo.world.nearby import Nearby, Neighbour
from wisemove_sumo.world.path_from_net import read_net
from wisemove_sumo.world.predicates import VEH_AHEAD_RANGE, Flags, Leader, flags
from wisemove_sumo.world.route_path import RoutePath
from wisemove_sumo.world.session import SumoSession
from wisemove_sumo.world.vehicles import EGO_ID, DiscreteState, VehicleView, make_view
from wisemove_sumo.world.whole_network import MovementIndex, NetworkWarmUp, default_radius, network_command

FRESH = DiscreteState()
"""The discrete state of a vehicle the world has not seen before (it has just come near)."""
ALONG = math.cos(math.pi / 4)
"""A vehicle ahead in the ego's lane leads it if it heads within 45 degrees of the ego's path there
(not one crossing the path inside the junction)."""


def network_reach(config: WorldConfig) -> float:
    """How far upstream of its stop line each route path must reach [m]: every vehicle on a movement
    within the radius of the ego, wherever the ego is between its farthest start and its goal."""
    radius = default_radius(read_net(str(config.net_file)), config.junction)
    return radius + max(-config.ego_start_s[0], config.goal_distance)


class NetworkMode:
    """The session of the whole network, and what the world reads of it each step."""

    def __init__(self, config: WorldConfig, intersection: Intersection):
        self.config = config
        self.intersection = intersection
        self.radius = default_radius(read_net(str(config.net_file)), config.junction)
        self.nearby = Nearby(EGO_ID, self.radius)
        self.paths: dict[tuple[str, str], RoutePath] = {
            (path.incoming.edge, path.outgoing.edge): path for path in intersection.routes.values()
        }
        """The route path of each movement through the junction, by (incoming, outgoing) edge."""
        self.index = MovementIndex(frozenset(self.paths))
        self.ego_path = intersection.routes[intersection.ego_route]
        command = network_command(config.net_file, config.background_routes, config.dt)
        warm_up = NetworkWarmUp(config.warm_up_begin, config.warm_up_vehicles)
        self.session = SumoSession.join_command(command, api_routes(intersection), warm_up)

    def _view(self, n: Neighbour, path: RoutePath) -> VehicleView:
        return make_view(n.vid, path, n.x, n.y, n.heading, n.speed, n.accel, n.length, n.width)

    def read(
        self, ego_model: bicycle.BicycleState, episode: EpisodeState
    ) -> tuple[list[VehicleView], list[Flags], list[VehicleView], Leader | None]:
        """The ego's view then the nearby vehicles' on a movement through the junction, their flags,
        the vehicles the collision test looks at (those and the near ones of no movement), and the
        ego's leader: what `predicates.read_vehicles` gives in the cut-out. Sets the episode's
        `npc_routes` to the vehicles on a movement, in view order, and keeps their discrete states."""
        size, intersection = self.config.ego, self.intersection
        x, y = bicycle.front_bumper(ego_model, size)
        theta, speed, accel = ego_model.theta, ego_model.v, ego_model.a_prev
        ego = make_view(EGO_ID, self.ego_path, x, y, theta, speed, accel, size.length, size.width)
        views, all_flags, collision_only = [ego], [flags(ego, intersection)], []
        routes: dict[str, str] = {}
        for n in self.nearby.read():
            movement = self.index.movement(n.route, n.route_index)
            if movement is None:  # its footprint's centre first: a view only if it can touch the ego
                half, reach = n.length / 2, ((size.length + n.length) / 2) ** 2 + ((size.width + n.width) / 2) ** 2
                cx, cy = n.x - half * math.sin(n.heading), n.y - half * math.cos(n.heading)
                if (ego.cx - cx) ** 2 + (ego.cy - cy) ** 2 <= reach:
                    collision_only.append(self._view(n, self.ego_path))
                continue
            path = self.paths[movement]
            view = self._view(n, path)
            views.append(view)
            all_flags.append(flags(view, intersection))
            routes[n.vid] = path.route_id
        states = episode.npc_states
        episode.npc_routes = routes
        episode.npc_states = {vid: states.get(vid, FRESH) for vid in routes}
        others = views[1:]
        return views, all_flags, [*others, *collision_only], self._leader(ego, others)

    def _leader(self, ego: VehicleView, others: list[VehicleView]) -> Leader | None:
        """The nearest vehicle ahead of the ego in its lane along the ego's path, within
        VEH_AHEAD_RANGE bumper to bumper, whatever its movement: in a city the car ahead in the
        ego's lane often turns elsewhere (the cut-out's `find_leader` looks at the ego's route only)."""
        path = self.ego_path
        best, best_gap = -1, math.inf
        for i, v in enumerate(others):
            if (v.x - ego.x) ** 2 + (v.y - ego.y) ** 2 > (VEH_AHEAD_RANGE + v.length + path.half_width) ** 2:
                continue
            s, lateral = path.project(v.x, v.y)
            if not s > ego.s or abs(lateral) > path.half_width or path.nearest_lane(lateral) != ego.lane:
                continue
            heading = path.heading_at(s)
            if math.sin(v.heading) * math.sin(heading) + math.cos(v.heading) * math.cos(heading) < ALONG:
                continue
            gap = max(0.0, s - v.length - ego.s)
            if gap <= VEH_AHEAD_RANGE and gap < best_gap:
                best, best_gap = i, gap
        return Leader(best, best_gap) if best >= 0 else None
