"""`bench world --network NET --routes ROU`: the whole-network world step against the bare SUMO step.

Both loops run from the same warmed-up state of the same network and routes (at least `--running`
vehicles on the road), interleaved episode by episode so that machine noise hits both alike. The
bare loop is `simulationStep` alone; the world step is `simulationStep` + the ego's `moveToXY` +
the nearby read (`nearby.Nearby`, one context subscription) + each nearby vehicle's view on the
route path of its movement through the junction (`RoutePath.project`) + the per-vehicle facts the
predicates need without the verifier: in its stop region, in the junction (its footprint on the
junction's surface), halting, stopped, near enough to the ego for the collision test, and the
ego's leader. Target (issue 32): within 1.3x the bare step at 500 running vehicles or more.

Each loop is timed by the wall clock and by the process's CPU clock (libsumo runs in the process,
on one thread): on a machine whose cores run more jobs than they have, the wall clock also counts
the time the process waited for a core, the CPU clock only the work done.

`--city DIR` makes a city first (`generate_city`): a 12 x 12 netgenerate grid of traffic lights
and routes from SUMO's randomTrips.py, written into DIR.
"""

from __future__ import annotations

import argparse
import bisect
import math
import os
import subprocess
import sys
import time
from pathlib import Path

import libsumo
import sumo

from wisemove_sumo.benchmarks.counts import at_least
from wisemove_sumo.errors import ConfigError
from wisemove_sumo.resources import sumo_binary
from wisemove_sumo.world.bicycle import BicycleParams
from wisemove_sumo.world.nearby import Neighbour
from wisemove_sumo.world.predicates import (
    HALTING_SPEED,
    INTERSECTION_DEPTH,
    STOP_REGION_LENGTH,
    STOPPED_SPEED,
    VEH_AHEAD_RANGE,
)
from wisemove_sumo.world.whole_network import NetworkWarmUp, WholeNetwork, check_files

CITY_GRID = ("--grid", "--grid.length", "150", "-L", "2", "--tls.guess")
"""netgenerate's options for the generated city: a grid of traffic lights, 150 m blocks, two lanes a way."""
CITY_TRIPS = ("--begin", "0", "--end", "400", "--min-distance", "300", "--fringe-factor", "1")
"""randomTrips.py's options: trips for 400 s, each at least 300 m long."""
EGO_START = -60.0
"""Where the ego starts on its path [m] (60 m before its stop line)."""
EGO_SPEED = 8.0
"""The ego's constant speed along its lane [m/s]."""


def generate_city(folder: Path, *, size: int = 12, period: float = 0.12, seed: int = 1) -> tuple[Path, Path]:
    """Writes a city of `size` x `size` junctions and a trip every `period` seconds into `folder`;
    returns the network's and the routes' paths. The default (144 junctions, 0.12 s) has 500
    vehicles running after about a minute."""
    folder.mkdir(parents=True, exist_ok=True)
    net, routes = folder / "city.net.xml", folder / "city.rou.xml"
    env = dict(os.environ, SUMO_HOME=sumo.SUMO_HOME)
    grid = [sumo_binary("netgenerate"), *CITY_GRID, "--grid.number", str(size), "--seed", str(seed), "-o", str(net)]
    subprocess.run(grid, env=env, check=True, capture_output=True, timeout=300)
    trips = [sys.executable, str(Path(sumo.SUMO_HOME) / "tools" / "randomTrips.py"), "-n", str(net), *CITY_TRIPS]
    trips += ["--period", repr(period), "--seed", str(seed), "-o", str(folder / "city.trips.xml"), "-r", str(routes)]
    subprocess.run(trips, env=env, check=True, capture_output=True, timeout=300, cwd=folder)
    return net, routes


def central_junction(city_net: Path) -> str:
    """The traffic-light or priority junction nearest the network's centre with a straight movement
    through it (what the bench drives when `--junction` is not given)."""
    from wisemove_sumo.world.movements import movements
    from wisemove_sumo.world.path_from_net import read_net

    net = read_net(str(city_net))
    (x0, y0), (x1, y1) = net.getBBoxXY()
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    nodes = sorted(net.getNodes(), key=lambda n: (math.dist(n.getCoord()[:2], (cx, cy)), n.getID()))
    for node in nodes:
        if node.getType() in ("traffic_light", "priority") and any(
            m.turn == "straight" for m in movements(net, node.getID())
        ):
            return node.getID()
    raise ConfigError(f"{city_net} has no traffic-light or priority junction with a straight movement; name one.")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The whole-network options of `bench world`."""
    group = parser.add_argument_group("whole network (issue 32)")
    group.add_argument("--network", type=Path, metavar="NET", help="a SUMO network: time the whole-network mode on it")
    group.add_argument("--routes", type=Path, metavar="ROU", help="the route file of its background traffic")
    group.add_argument("--city", type=Path, metavar="DIR", help="generate a city into DIR and use it as NET and ROU")
    group.add_argument("--running", type=at_least(1), default=500, help="warm up to this many vehicles (default 500)")


def wanted(args: argparse.Namespace) -> bool:
    """Whether the arguments ask for the whole-network bench."""
    return bool(args.network or args.routes or args.city)


def _files(args: argparse.Namespace) -> tuple[Path, Path]:
    if args.city:
        if args.network or args.routes:
            raise ConfigError("--city makes its own network and routes; give either --city or --network and --routes.")
        return generate_city(args.city)
    if not (args.network and args.routes):
        raise ConfigError("The whole-network bench needs both --network NET and --routes ROU (or --city DIR).")
    check_files(args.network, args.routes)
    return args.network, args.routes


class _Facts:
    """What the bench's world step computes per nearby vehicle (see the module docstring)."""

    def __init__(self, city: WholeNetwork, ego_length: float, ego_width: float):
        self.city = city
        self.ego_size = ego_length, ego_width
        jx, jy = zip(*city.region.poly, strict=True)
        self.centre = (sum(jx) / len(jx), sum(jy) / len(jy))
        radius = max(math.dist(self.centre, p) for p in city.region.poly)
        self.junction_reach = (radius + 10.0) ** 2

    def read(self, ego_s: float, ego_lane: int, ex: float, ey: float, neighbours: list[Neighbour]) -> tuple:
        city, index, box_depth = self.city, self.city.index, self.city.region.box_overlap_depth
        jx, jy = self.centre
        sin, cos = math.sin, math.cos
        length, width = self.ego_size
        ego_movement = (city.movement.incoming, city.movement.outgoing)
        views, near = [], []
        leader, leader_gap = None, math.inf
        for n in neighbours:
            half = n.length / 2
            cx, cy = n.x - half * sin(n.heading), n.y - half * cos(n.heading)
            if not (ex - cx) ** 2 + (ey - cy) ** 2 > ((length + n.length) / 2) ** 2 + ((width + n.width) / 2) ** 2:
                near.append(n)
            inside = not (cx - jx) ** 2 + (cy - jy) ** 2 > self.junction_reach and (
                box_depth(cx, cy, n.heading, n.length, n.width) > INTERSECTION_DEPTH
            )
            movement = index.movement(n.route, n.route_index)
            s = lateral = math.nan
            lane = -1
            stop_region = False
            if movement is not None:
                path = city.paths[movement]
                s, lateral = path.project(n.x, n.y)
                lane = bisect.bisect(path.lane_splits, lateral)
                stop_region = -STOP_REGION_LENGTH <= s <= INTERSECTION_DEPTH and abs(lateral) <= path.half_width
                if movement == ego_movement and lane == ego_lane and s > ego_s:
                    gap = max(0.0, s - n.length - ego_s)
                    if gap <= VEH_AHEAD_RANGE and gap < leader_gap:
                        leader, leader_gap = n, gap
            halting, stopped = n.speed < HALTING_SPEED, n.speed <= STOPPED_SPEED
            views.append((n, movement, s, lateral, lane, cx, cy, stop_region, inside, halting, stopped))
        return views, near, leader


def _bare(city: WholeNetwork, steps: int) -> tuple[float, float, int, int]:
    """Seconds (wall, CPU) for `steps` bare steps from the warmed-up state, and the vehicles running
    before and after."""
    city.load(city.session.baseline)
    step, before = libsumo.simulationStep, libsumo.vehicle.getIDCount()
    wall, cpu = time.perf_counter(), time.process_time()
    for _ in range(steps):
        step()
    return time.perf_counter() - wall, time.process_time() - cpu, before, libsumo.vehicle.getIDCount()


def _world(city: WholeNetwork, facts: _Facts, steps: int) -> tuple[float, float, int, float, float]:
    """Seconds (wall, CPU) for `steps` whole-network world steps, the running count at the end, the
    mean nearby count, and the seconds the reset took (wall)."""
    reset = time.perf_counter()
    city.reset(EGO_START, 0, EGO_SPEED)
    reset = time.perf_counter() - reset
    path = city.ego_path
    offset = path.lane_offsets[0]
    s, nearby, half = EGO_START, 0, facts.ego_size[0] / 2
    wall, cpu = time.perf_counter(), time.process_time()
    for _ in range(steps):
        s += EGO_SPEED * city.dt
        x, y = path.point(s, offset)
        heading = path.heading_at(s)
        neighbours = city.step(x, y, heading)
        facts.read(s, 0, x - half * math.sin(heading), y - half * math.cos(heading), neighbours)
        nearby += len(neighbours)
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    return wall, cpu, libsumo.vehicle.getIDCount() - 1, nearby / steps, reset


def _median(values: list[float]) -> float:
    return sorted(values)[len(values) // 2]


def run(args: argparse.Namespace) -> dict[str, float | str]:
    """The whole-network figures: bare and world step, their ratio, the vehicles running and nearby."""
    net, routes = _files(args)
    junction = args.junction or central_junction(net)
    start = time.perf_counter()
    city = WholeNetwork(net, [routes], junction, "straight", warm_up=NetworkWarmUp(vehicles=args.running))
    setup = time.perf_counter() - start
    ego = BicycleParams()
    facts = _Facts(city, ego.length, ego.width)
    bare: list[float] = []
    full: list[float] = []
    bare_cpu: list[float] = []
    full_cpu: list[float] = []
    running: list[int] = []
    nearby: list[float] = []
    resets: list[float] = []
    try:
        for _ in range(args.episodes):  # interleaved, so machine noise hits both alike
            seconds, cpu, before, after = _bare(city, args.steps)
            bare.append(seconds)
            bare_cpu.append(cpu)
            running += [before, after]
            seconds, cpu, count, near, reset = _world(city, facts, args.steps)
            resets.append(reset)
            full.append(seconds)
            full_cpu.append(cpu)
            running.append(count)
            nearby.append(near)
    finally:
        city.close()
    bare_us, world_us = 1e6 * _median(bare) / args.steps, 1e6 * _median(full) / args.steps
    bare_cpu_us, world_cpu_us = 1e6 * _median(bare_cpu) / args.steps, 1e6 * _median(full_cpu) / args.steps
    return {
        "network": str(net),
        "junction": junction,
        "radius_m": city.radius,
        "setup_s": setup,
        "reset_ms": 1e3 * _median(resets),
        "running_least": min(running),
        "running_most": max(running),
        "nearby_vehicles": sum(nearby) / len(nearby),
        "bare_step_us": bare_us,
        "world_step_us": world_us,
        "world_over_bare": world_us / bare_us,
        "bare_step_cpu_us": bare_cpu_us,
        "world_step_cpu_us": world_cpu_us,
        "world_over_bare_cpu": world_cpu_us / bare_cpu_us,
    }
