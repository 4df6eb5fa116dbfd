"""Putting an episode's vehicles into SUMO: the ego and the placed NPCs at their route positions,
in one step, SUMO's insertion checks kept for drawn placements and skipped for the user's."""

from __future__ import annotations

import math

import libsumo

from wisemove_sumo.errors import ScenarioError
from wisemove_sumo.world import bicycle
from wisemove_sumo.world.config import WorldConfig
from wisemove_sumo.world.episode import EpisodeState
from wisemove_sumo.world.intersection import Intersection, RouteFrame, start_route
from wisemove_sumo.world.scenario import Driver, Placement, start_s
from wisemove_sumo.world.traffic import Traffic
from wisemove_sumo.world.vehicles import EGO_ID, EGO_TYPE


def insert(
    episode: EpisodeState,
    ego: Placement,
    npcs: list[Placement],
    force: bool,
    config: WorldConfig,
    intersection: Intersection,
    traffic: Traffic,
) -> list[str]:
    """Adds the vehicles and lets SUMO insert them in one step; returns the ids SUMO refused.

    Fills `episode.npc_routes` and `episode.ego`. With `force`, the `fixed` placements (the
    user's) skip SUMO's insertion checks: they are added after that step and put in place by
    `moveTo`, which inserts a vehicle that has not departed yet without any check (SUMO 1.28).
    NPCs placed past the stop line are then moved onto the junction's internal lane or start
    on the outgoing edge alone; the ego is handed to the bicycle model.
    """
    vehicle = libsumo.vehicle
    routes = intersection.routes
    moves = []
    forced = []
    profiles = traffic.profiles
    vehicles = [(EGO_ID, ego, EGO_TYPE), *((f"npc{i}", p, profiles[p.profile].vtype) for i, p in enumerate(npcs))]
    for vid, p, vtype in vehicles:
        frame = routes[p.route]
        speed = p.speed
        edge, lane, pos = frame.lane_at(start_s(frame, p.s, p.lane), p.lane)
        if edge == frame.outgoing.edge:
            lane = outgoing_lane(frame.incoming.edge, lane, edge)
        elif edge == "":  # inside the junction: insert at the stop line at rest, then move in
            moves.append((vid, intersection.internal_lanes[(p.route, p.lane)], p.s, p.speed))
            (edge, pos), speed = frame.lane_position(0.0), 0.0
        route_id = start_route(frame, edge)
        if vid != EGO_ID:
            episode.npc_routes[vid] = p.route
            episode.npc_profiles[vid] = p.profile
        if force and p.fixed:
            forced.append((vid, route_id, vtype, p, lane, f"{edge}_{lane}", pos, speed))
            continue
        _add(vid, route_id, vtype, p, lane, pos, speed)
    libsumo.simulationStep()
    placed = set(vehicle.getIDList())
    placed.update(f[0] for f in forced)  # inserted below, unchecked
    refused = [vid for vid in [EGO_ID, *episode.npc_routes] if vid not in placed]
    if refused:
        return refused
    for vid, route_id, vtype, p, lane, lane_id, pos, speed in forced:
        _add(vid, route_id, vtype, p, lane, pos, speed)
        vehicle.moveTo(vid, lane_id, pos)
        vehicle.setPreviousSpeed(vid, speed)
    for vid, lane_id, s, speed in moves:
        vehicle.moveTo(vid, lane_id, s)
        vehicle.setPreviousSpeed(vid, speed)
    for i, p in enumerate(npcs):
        vid = f"npc{i}"
        if vid in episode.npc_routes:
            traffic.set_driver(episode, vid, Driver(p.profile, p.speed_factor, p.tau, p.accel))
    vehicle.setSpeedMode(EGO_ID, 0)
    vehicle.setLaneChangeMode(EGO_ID, 0)
    vehicle.setLength(EGO_ID, config.ego.length)
    vehicle.setWidth(EGO_ID, config.ego.width)
    frame = routes[ego.route]
    lateral = frame.lane_centre_at(ego.s, ego.lane) + ego.offset
    fx, fy = frame.point(ego.s, lateral)
    heading = footprint_heading(frame, ego.s, lateral, config.ego.length) + ego.heading_error
    episode.ego = bicycle.from_front_bumper(fx, fy, heading, ego.speed, config.ego)
    return []


def footprint_heading(frame: RouteFrame, s: float, lateral: float, length: float) -> float:
    """The heading of a car whose front bumper is at (s, lateral) on the path, its rear `length`
    back: the path's heading there where the path is straight under the car, else the direction
    from its rear's point to its front's, so that a car placed across a bend of the lane's polyline
    stays on the lane (aligned with the segment after an OpenStreetMap edge's 20 deg kink, its rear
    corner stood off the road at the start)."""
    heading = frame.heading_at(s)
    if frame.heading_at(s - length) == heading:
        return heading
    (rx, ry), (fx, fy) = frame.point(s - length, lateral), frame.point(s, lateral)
    return math.atan2(fx - rx, fy - ry)


def outgoing_lane(incoming: str, lane: int, outgoing: str) -> int:
    """The lane of `outgoing` that lane `lane` of `incoming` leads onto (its first link there, as SUMO
    lists them), where an NPC placed past the junction starts: the outgoing edge may have fewer lanes."""
    for link in libsumo.lane.getLinks(f"{incoming}_{lane}"):
        edge, _, index = link[0].rpartition("_")
        if edge == outgoing:
            return int(index)
    return lane


def _add(vid: str, route_id: str, vtype: str, p: Placement, lane: int, pos: float, speed: float) -> None:
    try:
        libsumo.vehicle.add(
            vid, route_id, vtype, depart="now", departLane=str(lane), departPos=repr(pos), departSpeed=repr(speed)
        )
    except libsumo.TraCIException as err:
        raise ScenarioError(f"{p.name}: SUMO cannot insert it: {err}") from err
