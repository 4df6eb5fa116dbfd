"""World step rate against the bare libsumo loop (step + ego moveToXY + reading the same vehicles).

Target: at least 10,000 world steps/s with 7 vehicles, and a step within 4x the time of the bare loop.
"""

from __future__ import annotations

import argparse
import math
import time

import libsumo

from wisemove_sumo.world import EGO_ID, Outcome, World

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


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--steps", type=int, default=150, help="steps per episode (default 150)")
    parser.add_argument("--episodes", type=int, default=20, help="episodes per measurement (default 20)")


def _bare_loop(world: World, steps: int) -> float:
    """Seconds for `steps` of the bare loop from a reset world."""
    vehicle = libsumo.vehicle
    npcs = [v for v in vehicle.getIDList() if v != EGO_ID]
    x, y = world.ego_view.x, world.ego_view.y
    angle = math.degrees(world.ego_view.heading)
    start = time.perf_counter()
    for _ in range(steps):
        vehicle.moveToXY(EGO_ID, "", 0, x, y, angle, 2)
        libsumo.simulationStep()
        for vid in libsumo.simulation.getArrivedIDList():
            npcs.remove(vid)
        for vid in npcs:
            vehicle.getPosition(vid)
            vehicle.getAngle(vid)
            vehicle.getSpeed(vid)
            vehicle.getAcceleration(vid)
    return time.perf_counter() - start


def _world_loop(world: World, steps: int) -> float:
    start = time.perf_counter()
    for _ in range(steps):
        world.step(ACTION)
    elapsed = time.perf_counter() - start
    if world.outcome is not Outcome.RUNNING:
        raise RuntimeError(f"benchmark episode ended early ({world.outcome.value}); shorten --steps")
    return elapsed


def run(args: argparse.Namespace) -> dict[str, float]:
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
    bare_rate = args.steps / sorted(bare)[len(bare) // 2]
    world_rate = args.steps / sorted(full)[len(full) // 2]
    return {
        "world_steps_per_s": world_rate,
        "bare_steps_per_s": bare_rate,
        "world_over_bare_time": bare_rate / world_rate,
        "world_step_us": 1e6 / world_rate,
        "bare_step_us": 1e6 / bare_rate,
        "reset_ms": reset_s * 1e3,
        "vehicles": 1 + len(SCENARIO["npcs"]),
    }
