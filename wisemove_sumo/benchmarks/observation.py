"""The junction-general observation's cost per step against the paper's observation, in one run.

Each step of the world is timed, then the paper's observation of that step (`World.observation`,
built when first read) and the general one (`GeneralObserver.observe`), one after the other, so the
machine's noise hits all three alike. The scenes are `bench world`'s: the 7-vehicle scene, and with
`--vehicles` queues of that many standing NPCs on the packaged all-way stop.
"""

from __future__ import annotations

import argparse
import time

from wisemove_sumo.benchmarks.counts import at_least
from wisemove_sumo.benchmarks.world import ACTION, SCENARIO, _vehicle_counts, queued_scenario
from wisemove_sumo.world import Outcome, World
from wisemove_sumo.world.general_observer import GeneralObserver


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--steps", type=at_least(1), default=150, help="steps per episode (default 150)")
    parser.add_argument("--episodes", type=at_least(1), default=10, help="episodes per scene (default 10)")
    parser.add_argument(
        "--vehicles", type=_vehicle_counts, metavar="N,N,...", help="instead of the 7-vehicle scene, queues of N NPCs"
    )


def _times(world: World, observer: GeneralObserver, scenario: dict, steps: int) -> tuple[float, float, float]:
    """Seconds spent in (world steps, the paper's observations, the general ones) over one episode."""
    world.reset(seed=0, scenario=scenario)
    step = paper = general = 0.0
    clock = time.perf_counter
    for _ in range(steps):
        start = clock()
        world.advance(ACTION)
        after_step = clock()
        world.observation  # noqa: B018  (builds the paper's observation of this step)
        after_paper = clock()
        observer.observe()
        step += after_step - start
        paper += after_paper - after_step
        general += clock() - after_paper
    if world.outcome is not Outcome.RUNNING:
        raise RuntimeError(f"benchmark episode ended early ({world.outcome.value}); shorten --steps")
    return step, paper, general


def run(args: argparse.Namespace) -> dict[str, float]:
    """Per scene: the mean microseconds of a world step and of each observation, and their ratios."""
    scenes = {f"{n}": queued_scenario(n) for n in args.vehicles} if args.vehicles else {"7_vehicles": SCENARIO}
    figures: dict[str, float] = {}
    with World() as world:
        observer = GeneralObserver(world)
        for name, scenario in scenes.items():
            totals = [0.0, 0.0, 0.0]
            for _ in range(args.episodes):
                for i, seconds in enumerate(_times(world, observer, scenario, args.steps)):
                    totals[i] += seconds
            step_us, paper_us, general_us = (1e6 * t / (args.episodes * args.steps) for t in totals)
            suffix = f"_at_{name}" if args.vehicles else ""
            figures[f"world_step_us{suffix}"] = step_us
            figures[f"paper_observation_us{suffix}"] = paper_us
            figures[f"general_observation_us{suffix}"] = general_us
            figures[f"general_over_paper{suffix}"] = general_us / paper_us
            figures[f"general_over_world_step{suffix}"] = general_us / step_us
    return figures
