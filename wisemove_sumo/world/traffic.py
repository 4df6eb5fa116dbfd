"""The NPCs' drivers and the traffic that keeps arriving: the driver profiles and their vTypes, each
inserted NPC's style, and the Poisson streams of arrivals into the junction's incoming lanes.

Every draw comes from the world's generator (the episode's `rng`); SUMO is only told the result.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence

import libsumo
import numpy as np
import sumolib

from wisemove_sumo.errors import ConfigError, did_you_mean
from wisemove_sumo.world.config import STANDARD_PROFILES, DriverProfile, WorldConfig
from wisemove_sumo.world.episode import EpisodeState
from wisemove_sumo.world.intersection import Intersection, RouteFrame, start_route
from wisemove_sumo.world.scenario import NPC_STOPPING_DECEL, Driver, draw_driver
from wisemove_sumo.world.vehicles import EGO_ID, DiscreteState

log = logging.getLogger(__name__)

SUMO_DEFAULT_TAU, SUMO_DEFAULT_DECEL, SUMO_DEFAULT_MIN_GAP = 1.0, 4.5, 2.5
"""SUMO's vType defaults for an attribute the route file leaves out [s, m/s^2, m]."""
ARRIVAL_PREFIX = "arr"
"""Arriving NPCs are `arr0`, `arr1`, ... in the order they enter (placed ones are `npc0`, ...)."""

ArrivalLane = tuple[RouteFrame, int, float]
"""(route, incoming lane, mean gap between arrivals [s]): one Poisson stream."""
Entering = tuple[str, int, Driver]
"""(vehicle id, index of its stream, its driver): an arrival added to SUMO this step."""


class Traffic:
    """The world's drivers and arrival streams, checked against its network and route file."""

    def __init__(self, config: WorldConfig, intersection: Intersection):
        """
        Raises:
            ConfigError: an arrival lane not on the network, or a profile of the mix whose vType
                the route file lacks.
        """
        self.config = config
        self.intersection = intersection
        self.profiles: dict[str, DriverProfile] = {**STANDARD_PROFILES, **{p.name: p for p in config.drivers}}
        """Every profile a placement may name, by name: the mix's over the standard ones."""
        self.vtype_gaps: dict[str, tuple[float, float, float]] = {
            v.id: (
                float(v.tau or SUMO_DEFAULT_TAU),
                float(v.decel or SUMO_DEFAULT_DECEL),
                float(v.minGap or SUMO_DEFAULT_MIN_GAP),
            )
            for v in sumolib.xml.parse(str(config.route_file), "vType", {"vType": ["id", "tau", "decel", "minGap"]})
        }
        """(tau, decel, minGap) of every vType of the route file: what SUMO's insertion check uses."""
        for p in config.drivers:
            if p.vtype not in self.vtype_gaps:
                raise ConfigError(
                    f"Driver profile {p.name!r}: vType {p.vtype!r} is not in {config.route_file}; "
                    f"it has {sorted(self.vtype_gaps)}."
                )
        self.lanes: list[ArrivalLane] = self._streams()
        """The arrival streams, in `config.arrivals` order, then those of `config.arrival_rate`."""

    def _streams(self) -> list[ArrivalLane]:
        config, routes = self.config, self.intersection.routes
        lanes = []
        for a in config.arrivals:
            if a.route not in routes:
                raise ConfigError(
                    f"WorldConfig.arrivals: unknown route {a.route!r}.{did_you_mean(a.route, routes)} "
                    f"Routes: {sorted(routes)}."
                )
            frame, allowed = routes[a.route], list(self.intersection.route_lanes[a.route])
            if a.lane not in allowed:
                raise ConfigError(f"WorldConfig.arrivals: route {a.route!r} has lanes {allowed}, not {a.lane}.")
            if a.rate > 0:
                lanes.append((frame, a.lane, 3600.0 / a.rate))
        if config.arrival_rate > 0:
            listed = {(a.route, a.lane) for a in config.arrivals}
            lanes += [
                (routes[route], lane, 3600.0 / rate)
                for route, lane, rate in self._lane_streams(config.arrival_rate)
                if (route, lane) not in listed
            ]
        return lanes

    def _lane_streams(self, rate: float) -> list[tuple[str, int, float]]:
        """(route, lane, rate) for every incoming lane of the junction at `rate`: a lane's arrivals
        split among the routes that leave it by their NPC shares (a Poisson stream split at random
        is one Poisson stream per route)."""
        intersection = self.intersection
        by_lane: dict[tuple[str, int], list[str]] = {}
        for route, share in sorted(intersection.route_shares.items()):
            if share > 0:
                for lane in intersection.route_lanes[route]:
                    by_lane.setdefault((intersection.routes[route].incoming.edge, lane), []).append(route)
        streams = []
        for key in sorted(by_lane):
            members = by_lane[key]
            total = sum(intersection.route_shares[r] for r in members)
            streams += [(r, key[1], rate * intersection.route_shares[r] / total) for r in members]
        return streams

    # -- drivers --------------------------------------------------------------------------------
    def set_driver(self, episode: EpisodeState, vid: str, driver: Driver) -> None:
        """Gives an inserted NPC its style and its profile's speed mode; notes a defiant one. One
        that keeps the rule on a road that must stop ignores the ego at the junction: the world
        arbitrates between them (`world.right_of_way`), where SUMO, half seeing the ego, deadlocked."""
        vehicle = libsumo.vehicle
        vehicle.setSpeedFactor(vid, driver.speed_factor)
        vehicle.setTau(vid, driver.tau)
        vehicle.setAccel(vid, driver.accel)
        profile = self.profiles[driver.profile]
        if profile.speed_mode is not None:
            vehicle.setSpeedMode(vid, profile.speed_mode)
        if not profile.yields_to_ego:
            episode.defiant = episode.defiant | {vid}
        elif self.intersection.routes[episode.npc_routes[vid]].must_stop:
            vehicle.setParameter(vid, "junctionModel.ignoreIDs", EGO_ID)  # the world gives way for it

    # -- arrivals ------------------------------------------------------------------------------
    def first_arrivals(self, rng: np.random.Generator) -> tuple[float, ...]:
        """The first arrival time of each stream (no draw without streams: the paper's episodes are unchanged)."""
        return tuple(float(rng.exponential(mean)) for _, _, mean in self.lanes)

    def arrive(self, episode: EpisodeState, rng: np.random.Generator) -> list[Entering]:
        """Queues the arrivals due by now (drawing their drivers and the next gaps from `rng`) and
        adds the head of each stream's queue whose entry is clear.

        An arrival due at time T enters in the first step that starts at or after T: it is at the
        start of its lane (footprint on the road) at the speed `arrival_speed` one dt later.
        """
        cfg = self.config
        now = episode.step_count * cfg.dt + 1e-9
        times = list(episode.next_arrival)
        queues = list(episode.arrival_queues)
        entering = []
        taken: set[tuple[str, int]] = set()  # lanes an arrival enters this step (streams may share a lane)
        for i, (frame, lane, mean) in enumerate(self.lanes):
            while times[i] <= now:
                queues[i] = (*queues[i], draw_driver(cfg, rng, name=f"arrival on {frame.route_id}/{lane}"))
                times[i] += float(rng.exponential(mean))
            entry = (frame.incoming.edge, lane)
            if queues[i] and entry not in taken and self._entry_clear(episode, frame, lane, queues[i][0]):
                taken.add(entry)
                driver, queues[i] = queues[i][0], queues[i][1:]
                vid = f"{ARRIVAL_PREFIX}{episode.arrival_count}"
                episode.arrival_count += 1
                edge, first_lane, _ = frame.lane_at(frame.lane_reach[lane], lane)
                libsumo.vehicle.add(
                    vid,
                    start_route(frame, edge),
                    self.profiles[driver.profile].vtype,
                    depart="now",
                    departLane=str(first_lane),
                    departPos=repr(cfg.ego.length),
                    departSpeed=repr(cfg.arrival_speed),
                )
                entering.append((vid, i, driver))
        episode.next_arrival = tuple(times)
        episode.arrival_queues = tuple(queues)
        return entering

    def _entry_clear(self, episode: EpisodeState, frame: RouteFrame, lane: int, driver: Driver) -> bool:
        """No vehicle (the ego included) in the lane within a safe gap of its start, by this step's
        views of every route from the same incoming edge: SUMO then inserts the arrival at once (a
        refused or pending insertion would leave SUMO 1.28's insertion control stuck across loadState)."""
        cfg = self.config
        speed = cfg.arrival_speed
        front = frame.lane_reach[lane] + cfg.ego.length
        # SUMO checks the insertion with the vType's own tau, decel and minGap (the drawn style is set
        # after it): take the larger of each, and the newcomer's whole braking distance (leader at rest).
        tau, decel, min_gap = self.vtype_gaps[self.profiles[driver.profile].vtype]
        headway = max(cfg.npc_headway, driver.tau, tau)
        need = max(cfg.npc_gap, min_gap) + headway * speed + speed**2 / (2 * min(decel, NPC_STOPPING_DECEL))
        offset = frame.lane_offsets[lane]
        ego = episode.view
        for view in (ego, *episode.others) if ego is not None else episode.others:
            if view.route.incoming.edge != frame.incoming.edge:
                continue
            if view is ego:
                if abs(view.lateral - offset) >= frame.lane_width:
                    continue
            elif view.lane != lane:
                continue
            if view.s - view.length - front < need:
                return False
        return True

    def entered(self, episode: EpisodeState, entering: Sequence[Entering], report_level: int) -> None:
        """Registers the arrivals SUMO has just inserted; one it did not insert (never seen: the entry
        check keeps a safe gap) is removed again, logged at `report_level`, and goes back to the
        head of its queue."""
        departed = set(libsumo.simulation.getDepartedIDList())
        for vid, i, driver in entering:
            if vid in departed:
                episode.npc_routes[vid] = self.lanes[i][0].route_id
                episode.npc_states[vid] = DiscreteState()
                episode.npc_profiles[vid] = driver.profile
                self.set_driver(episode, vid, driver)
                continue
            log.log(report_level, "SUMO did not insert arrival %s at once; it waits for its lane to clear.", vid)
            libsumo.vehicle.remove(vid)
            queues = list(episode.arrival_queues)
            queues[i] = (driver, *queues[i])
            episode.arrival_queues = tuple(queues)
