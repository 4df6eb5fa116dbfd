"""World step rate against the bare libsumo loop (step + ego moveToXY + reading the same vehicles).

Target: at least 10,000 world steps/s with 7 vehicles, and a step within 4x the time of the bare loop;
at 24 NPCs within 2x (issue 15). The bare loop calls libsumo's public functions, as a plain libsumo
script would; the world calls the SWIG functions under them (`world.swig`), which skips a Python
layer per call. `--vehicles` also times the bare loop with those direct calls
(`direct_bare_step_us_at_N`, `world_over_direct_bare_at_N`): the stricter baseline, SUMO's own work
with no Python wrapper at all.

With `--network NET --routes ROU` (or `--city DIR`) it times the whole-network mode instead
(`world_network`: within 1.3x the bare step at 500 running vehicles, issue 32), and with
`--cutout [NET]` a junction's cut-out (`world_cutout`: a generated non-convex junction with curved
turns, within 2x the bare step at 24 vehicles, issue 32).
"""

from __future__ import annotations

import argparse
import math
import time
from collections.abc import Callable

import libsumo

from wisemove_sumo.benchmarks import world_cutout, world_network
from wisemove_sumo.benchmarks.counts import at_least
from wisemove_sumo.errors import ConfigError
from wisemove_sumo.world import EGO_ID, Outcome, World
from wisemove_sumo.world.world import GETTERS, arrived_ids, move_to_xy

# Ego waiting well before its stop line, six NPCs driving: the 7 vehicles the target above is set for.
SCENARIO = {
    "ego": {"lane": 0, "s": -40.0, "speed": 0.0},
    "npcs": [
        {"route": "h", "lane": 1, "s": -30.0, "speed": 2.0},
        {"route": "h", "lane": 1, "s": -55.0, "speed": 2.0},
        {"route": "h", "lane": 0, "s": -60.0, "speed": 0.0},
        {"route": "v", "lane": 0, "s": -20.0, "speed": 2.0},
        {"route": "v", "lane": 1, "s": -35.0, "speed": 2.0},
        {"route": "v", "lane": 0, "s": -50.0, "speed": 2.0},
    ],
}
ACTION = (0.0, 0.0)
QUEUE_LANES = (("v", 0, 7), ("v", 1, 7), ("h", 1, 7), ("h", 0, 6))
"""(route, lane, room) of the queues `queued_scenario` fills: the ego waits at the back of h lane 0."""
QUEUE_SPACING = 9.5
"""Front bumper to front bumper in a queue [m]: 4.5 m cars, 5 m gaps."""


def queued_scenario(npcs: int) -> dict[str, object]:
    """The ego standing 66 m before its line and `npcs` NPCs standing in queues before theirs.

    The queues drain one vehicle at a time through the all-way stop, so the vehicle count stays
    near `npcs` for the measured steps (the figures report the mean count actually simulated).
    """
    capacity = sum(room for _, _, room in QUEUE_LANES)
    if not 0 <= npcs <= capacity:
        raise ConfigError(f"--vehicles: at most {capacity} NPCs fit the queues, got {npcs}")
    slots = [(route, lane, -8.0 - QUEUE_SPACING * k) for k in range(7) for route, lane, room in QUEUE_LANES if k < room]
    placed = [{"route": r, "lane": lane, "s": s, "speed": 0.0} for r, lane, s in slots[:npcs]]
    return {"ego": {"lane": 0, "s": -66.0, "speed": 0.0}, "npcs": placed}


def _vehicle_counts(text: str) -> list[int]:
    try:
        counts = [int(v) for v in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"--vehicles takes NPC counts like 0,6,12,24, got {text!r}") from None
    if not counts or min(counts) < 0:
        raise argparse.ArgumentTypeError(f"--vehicles takes NPC counts >= 0, got {text!r}")
    return counts


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--steps", type=at_least(1), default=150, help="steps per episode (default 150)")
    parser.add_argument("--episodes", type=at_least(1), default=20, help="episodes per measurement (default 20)")
    parser.add_argument(
        "--vehicles",
        type=_vehicle_counts,
        metavar="N,N,...",
        help="instead of the 7-vehicle scene, time queues of N NPCs each (e.g. 0,6,12,24) and fit our "
        "Python's cost per vehicle on top of SUMO's",
    )
    world_network.add_arguments(parser)
    world_cutout.add_arguments(parser)
    parser.add_argument(
        "--junction",
        default="",
        help="the ego's junction: of --network (default: its central one) or of --cutout NET (default: "
        f"{world_cutout.GRID_JUNCTION} of the generated grid)",
    )


PUBLIC_CALLS = (
    libsumo.vehicle.moveToXY,
    libsumo.simulation.getArrivedIDList,
    (libsumo.vehicle.getPosition, libsumo.vehicle.getAngle, libsumo.vehicle.getSpeed, libsumo.vehicle.getAcceleration),
)
"""The bare loop's libsumo calls through libsumo's public functions."""
DIRECT_CALLS = (move_to_xy, arrived_ids, GETTERS)
"""The same calls as the world makes them, on the SWIG functions directly."""


def _bare_loop(world: World, steps: int, calls: tuple = PUBLIC_CALLS) -> float:
    """Seconds for `steps` of the bare loop from a reset world: the ego put where it stands, with the
    lane the world gives SUMO too."""
    move, arrived, (position, angle_of, speed, acceleration) = calls
    npcs = [v for v in libsumo.vehicle.getIDList() if v != EGO_ID]
    x, y, lane = world.ego_view.x, world.ego_view.y, world.ego_view.lane
    angle = math.degrees(world.ego_view.heading)
    start = time.perf_counter()
    for _ in range(steps):
        move(EGO_ID, "", lane, x, y, angle, 2)
        libsumo.simulationStep()
        for vid in arrived():
            npcs.remove(vid)
        for vid in npcs:
            position(vid)
            angle_of(vid)
            speed(vid)
            acceleration(vid)
    return time.perf_counter() - start


def _world_loop(world: World, steps: int, counted: list[int] | None = None) -> float:
    start = time.perf_counter()
    for _ in range(steps):
        world.step(ACTION)
    elapsed = time.perf_counter() - start
    if counted is not None:
        counted.append(len(world.npc_views))
    if world.outcome is not Outcome.RUNNING:
        raise RuntimeError(f"benchmark episode ended early ({world.outcome.value}); shorten --steps")
    return elapsed


def run(args: argparse.Namespace) -> dict[str, float | str]:
    """The 7-vehicle scene's figures, or with --vehicles one set per NPC count and the fitted cost,
    with --network (or --city) the whole-network mode's (`world_network`), or with --cutout a
    junction's cut-out's (`world_cutout`)."""
    if world_network.wanted(args):
        return world_network.run(args)
    if world_cutout.wanted(args):
        return {**_cutout(args)}
    return {**(_by_vehicle_count(args) if args.vehicles else _seven_vehicles(args))}


def _median(values: list[float]) -> float:
    return sorted(values)[len(values) // 2]


def _by_vehicle_count(args: argparse.Namespace) -> dict[str, float]:
    figures: dict[str, float] = {}
    points = []
    with World() as world:
        for npcs in args.vehicles:
            scenario = queued_scenario(npcs)
            bare: list[float] = []
            direct: list[float] = []
            full: list[float] = []
            left: list[int] = []
            for _ in range(args.episodes):  # interleaved, so machine noise hits all three alike
                world.reset(seed=0, scenario=scenario)
                bare.append(_bare_loop(world, args.steps))
                world.reset(seed=0, scenario=scenario)
                direct.append(_bare_loop(world, args.steps, DIRECT_CALLS))
                world.reset(seed=0, scenario=scenario)
                full.append(_world_loop(world, args.steps, left))
            world_us, bare_us = 1e6 * _median(full) / args.steps, 1e6 * _median(bare) / args.steps
            direct_us = 1e6 * _median(direct) / args.steps
            mean_npcs = (npcs + _median([float(n) for n in left])) / 2  # the queues drain linearly
            figures[f"world_step_us_at_{npcs}"] = world_us
            figures[f"bare_step_us_at_{npcs}"] = bare_us
            figures[f"world_over_bare_at_{npcs}"] = world_us / bare_us
            figures[f"direct_bare_step_us_at_{npcs}"] = direct_us
            figures[f"world_over_direct_bare_at_{npcs}"] = world_us / direct_us
            figures[f"mean_npcs_at_{npcs}"] = mean_npcs
            points.append((mean_npcs, world_us - bare_us))
    if len(points) > 1:  # least squares: our Python's extra microseconds per simulated NPC
        mx = sum(x for x, _ in points) / len(points)
        my = sum(y for _, y in points) / len(points)
        spread = sum((x - mx) ** 2 for x, _ in points)
        if spread > 0:
            figures["python_us_per_npc"] = sum((x - mx) * (y - my) for x, y in points) / spread
            figures["python_us_fixed"] = my - figures["python_us_per_npc"] * mx
    return figures


def _seven_vehicles(args: argparse.Namespace) -> dict[str, float]:
    with World() as world:
        bare, full = [], []
        for _ in range(args.episodes):  # interleaved, so machine noise hits both alike
            world.reset(seed=0, scenario=SCENARIO)
            bare.append(_bare_loop(world, args.steps))
            world.reset(seed=0, scenario=SCENARIO)
            full.append(_world_loop(world, args.steps))
        start = time.perf_counter()
        for _ in range(args.episodes):
            world.reset(seed=0, scenario=SCENARIO)
        reset_s = (time.perf_counter() - start) / args.episodes
    bare_rate = args.steps / _median(bare)
    world_rate = args.steps / _median(full)
    return {
        "world_steps_per_s": world_rate,
        "bare_steps_per_s": bare_rate,
        "world_over_bare_time": bare_rate / world_rate,
        "world_step_us": 1e6 / world_rate,
        "bare_step_us": 1e6 / bare_rate,
        "reset_ms": reset_s * 1e3,
        "vehicles": 1 + len(SCENARIO["npcs"]),
    }


def _with_cpu(loop: Callable[..., float], *args: object) -> tuple[float, float]:
    """`loop(*args)`'s wall seconds, and the process's CPU seconds around it (libsumo runs in the
    process, on one thread: the CPU clock leaves out the time spent waiting for a core)."""
    cpu = time.process_time()
    wall = loop(*args)
    return wall, time.process_time() - cpu


def _cutout(args: argparse.Namespace) -> dict[str, float]:
    """The world at a junction's cut-out (`world_cutout`) against the bare loop, seed by seed."""
    with world_cutout.network(args) as net_file, World(world_cutout.config(net_file, args)) as world:
        bare, direct, full, npcs, placed = [], [], [], [], []
        for seed in range(args.episodes):  # interleaved, so machine noise hits all three alike
            world.reset(seed=seed)
            placed.append(float(len(world.npc_views)))
            bare.append(_with_cpu(_bare_loop, world, args.steps))
            world.reset(seed=seed)
            direct.append(_with_cpu(_bare_loop, world, args.steps, DIRECT_CALLS))
            world.reset(seed=seed)
            left: list[int] = []
            full.append(_with_cpu(_world_loop, world, args.steps, left))
            npcs.append((placed[-1] + left[0]) / 2)  # they leave about linearly
        start = time.perf_counter()
        for seed in range(args.episodes):
            world.reset(seed=seed)
        reset_s = (time.perf_counter() - start) / args.episodes
        pieces = len(getattr(world.intersection.junction_region, "pieces", (None,)))
    per_step = 1e6 / args.steps
    world_us, bare_us, direct_us = (per_step * _median([t[0] for t in ts]) for ts in (full, bare, direct))
    world_cpu_us, bare_cpu_us = (per_step * _median([t[1] for t in ts]) for ts in (full, bare))
    return {
        "world_step_us": world_us,
        "bare_step_us": bare_us,
        "world_over_bare": world_us / bare_us,
        "direct_bare_step_us": direct_us,
        "world_over_direct_bare": world_us / direct_us,
        "world_step_cpu_us": world_cpu_us,
        "bare_step_cpu_us": bare_cpu_us,
        "world_over_bare_cpu": world_cpu_us / bare_cpu_us,
        "npcs_placed": _median(placed),
        "mean_npcs": _median(npcs),
        "junction_pieces": pieces,
        "reset_ms": reset_s * 1e3,
    }
