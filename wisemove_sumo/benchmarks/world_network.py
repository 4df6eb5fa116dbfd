"""`bench world --network NET --routes ROU`: the whole-network world step against the bare SUMO step.

Both loops run from the same warmed-up state of the same network and routes (at least `--running`
vehicles on the road), interleaved episode by episode so that machine noise hits both alike. The
bare loop is `simulationStep` alone; the world step is `World.advance` in the whole-network mode
(`WorldConfig.background_routes`): the ego's bicycle model and `moveToXY`, the step, the nearby
read (one context subscription), each nearby vehicle on a movement through the junction viewed on
its route path, the discrete states, the junction's rule (its signal read), the atoms and the
rules' monitors. The ego goes straight through the junction at constant speed; an episode that
ends (the ego runs the red light, or hits a vehicle) is reset, untimed, and the count goes on.
The bare loop then loads the warmed-up state again (untimed) before the same steps the world
loop reset at, so both loops time the same simulated seconds of the same city, step by step with
the same timer (`restarts_per_episode` counts them; `episode_ratio_least` and `_most` are the
range of the episodes' own ratios). As every episode runs the same steps, the sum of each step's
least time over the episodes (`quietest_*`) is the step with the least interference from other
jobs on a loaded machine, for both loops alike. Target (issue 32): within 1.3x the bare step at
500 running vehicles or more.

Each loop is timed by the wall clock and by the process's CPU clock (libsumo runs in the process,
on one thread): on a machine whose cores run more jobs than they have, the wall clock also counts
the time the process waited for a core, the CPU clock only the work done.

`--city DIR` makes a city first (`generate_city`): a 12 x 12 netgenerate grid of traffic lights
and routes from SUMO's randomTrips.py, written into DIR.
"""

from __future__ import annotations

import argparse
import dataclasses
import functools
import math
import os
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

import libsumo
import sumo

from wisemove_sumo.benchmarks.counts import at_least
from wisemove_sumo.errors import ConfigError
from wisemove_sumo.resources import sumo_binary
from wisemove_sumo.world.config import WorldConfig
from wisemove_sumo.world.movements import movements
from wisemove_sumo.world.path_from_net import read_net
from wisemove_sumo.world.whole_network import check_files
from wisemove_sumo.world.world import Outcome, World

CITY_GRID = ("--grid", "--grid.length", "150", "-L", "2", "--tls.guess")
"""netgenerate's options for the generated city: a grid of traffic lights, 150 m blocks, two lanes a way."""
CITY_TRIPS = ("--begin", "0", "--end", "400", "--min-distance", "300", "--fringe-factor", "1")
"""randomTrips.py's options: trips for 400 s, each at least 300 m long."""
EGO_START = -60.0
"""Where the ego starts on its path [m] (60 m before its stop line)."""
EGO_SPEED = 8.0
"""The ego's constant speed along its lane [m/s]."""
START = {"ego": {"lane": 0, "s": EGO_START, "speed": EGO_SPEED}}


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


def _config(net: Path, routes: Path, junction: str, running: int) -> WorldConfig:
    """The whole-network world of the bench: the ego straight through `junction`, from EGO_START at EGO_SPEED."""
    straight = next(m for m in movements(read_net(str(net)), junction) if m.turn == "straight")
    return WorldConfig(
        net_file=net,
        background_routes=(routes,),
        junction=junction,
        ego_route=(straight.incoming, straight.outgoing),
        warm_up_vehicles=running,
    )


@dataclasses.dataclass
class Times:
    """Each episode's seconds of each step of each loop, by the wall clock and the process's CPU clock."""

    bare: list[list[float]] = dataclasses.field(default_factory=list)
    world: list[list[float]] = dataclasses.field(default_factory=list)
    bare_cpu: list[list[float]] = dataclasses.field(default_factory=list)
    world_cpu: list[list[float]] = dataclasses.field(default_factory=list)


def _timed(step: Callable[[], object], wall: list[float], cpu: list[float]) -> None:
    """Runs one step, appending its wall and CPU seconds to `wall` and `cpu`."""
    w, c = time.perf_counter(), time.process_time()
    step()
    wall.append(time.perf_counter() - w)
    cpu.append(time.process_time() - c)


def _quietest(episodes: list[list[float]]) -> float:
    """The sum over the steps of each step's least time over the episodes: every episode runs the
    same steps of the same city, so the least is the step with the least interference from the
    machine's other jobs (a step preempted in one episode ran undisturbed in another)."""
    return sum(map(min, zip(*episodes, strict=True)))


def _world(world: World, steps: int, seed: int, times: Times) -> tuple[list[int], int, float, float]:
    """`steps` timed world steps (`World.advance`, the ego at constant speed; an episode that ends is
    reset, untimed, and the count goes on). Returns the steps before which it reset (the schedule
    the bare loop repeats), the running count at the end, the mean count of vehicles near the ego,
    and the seconds the first reset took (wall)."""
    reset = time.perf_counter()
    world.reset(seed=seed, scenario=START)
    reset = time.perf_counter() - reset
    network = world.network
    assert network is not None
    read, cruise = network.nearby.read, (0.0, 0.0)
    advance = functools.partial(world.advance, cruise)
    schedule: list[int] = []
    nearby = 0
    wall: list[float] = []
    cpu: list[float] = []
    times.world.append(wall)
    times.world_cpu.append(cpu)
    for i in range(steps):
        if world.outcome is not Outcome.RUNNING:
            world.reset(seed=seed, scenario=START)
            schedule.append(i)
        _timed(advance, wall, cpu)
        nearby += len(read())
    return schedule, libsumo.vehicle.getIDCount() - 1, nearby / steps, reset


def _bare(world: World, steps: int, schedule: list[int], times: Times) -> tuple[int, int]:
    """`steps` timed bare steps from the warmed-up state, loading it again (untimed) before the
    steps the world loop reset at: the same simulated seconds of the same city. Returns the
    vehicles running before and after."""
    network = world.network
    assert network is not None
    network.nearby.unsubscribe()  # the load removes the ego (see `nearby`)
    load, baseline = network.session.load, network.session.baseline
    load(baseline)
    before = libsumo.vehicle.getIDCount()
    again = set(schedule)
    wall: list[float] = []
    cpu: list[float] = []
    times.bare.append(wall)
    times.bare_cpu.append(cpu)
    for i in range(steps):
        if i in again:
            load(baseline)
        _timed(libsumo.simulationStep, wall, cpu)
    return before, libsumo.vehicle.getIDCount()


def _median(values: list[float]) -> float:
    return sorted(values)[len(values) // 2]


def run(args: argparse.Namespace) -> dict[str, float | str]:
    """The whole-network figures: bare and world step, their ratio, the vehicles running and nearby."""
    net, routes = _files(args)
    junction = args.junction or central_junction(net)
    start = time.perf_counter()
    world = World(_config(net, routes, junction, args.running))
    setup = time.perf_counter() - start
    network = world.network
    assert network is not None
    times = Times()
    running: list[int] = []
    nearby: list[float] = []
    resets: list[float] = []
    restarts = 0
    try:
        for episode in range(args.episodes):  # interleaved, so machine noise hits both alike
            schedule, count, near, reset = _world(world, args.steps, episode, times)
            resets.append(reset)
            running.append(count)
            nearby.append(near)
            restarts += len(schedule)
            running += _bare(world, args.steps, schedule, times)
    finally:
        world.close()
    per_step = 1e6 / args.steps
    bare, full = [sum(e) for e in times.bare], [sum(e) for e in times.world]
    bare_us, world_us = per_step * _median(bare), per_step * _median(full)
    bare_cpu_us = per_step * _median([sum(e) for e in times.bare_cpu])
    world_cpu_us = per_step * _median([sum(e) for e in times.world_cpu])
    paired = sorted(w / b for w, b in zip(full, bare, strict=True))
    quiet_bare_us, quiet_world_us = per_step * _quietest(times.bare), per_step * _quietest(times.world)
    return {
        "network": str(net),
        "junction": junction,
        "radius_m": network.radius,
        "setup_s": setup,
        "reset_ms": 1e3 * _median(resets),
        "running_least": min(running),
        "running_most": max(running),
        "nearby_vehicles": sum(nearby) / len(nearby),
        "restarts_per_episode": restarts / args.episodes,
        "bare_step_us": bare_us,
        "world_step_us": world_us,
        "world_over_bare": world_us / bare_us,
        "episode_ratio_least": paired[0],
        "episode_ratio_most": paired[-1],
        "quietest_bare_step_us": quiet_bare_us,
        "quietest_world_step_us": quiet_world_us,
        "quietest_world_over_bare": quiet_world_us / quiet_bare_us,
        "bare_step_cpu_us": bare_cpu_us,
        "world_step_cpu_us": world_cpu_us,
        "world_over_bare_cpu": world_cpu_us / bare_cpu_us,
    }
