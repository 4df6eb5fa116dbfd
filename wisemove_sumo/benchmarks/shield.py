"""A shielded world step against an unshielded one, in one run: the full task with the manual graph.

Both halves run the same seeds of the same scenario with the programmed option controllers
(`configs/manual.json`); each episode is timed whole (decisions, options, controllers, world steps)
and divided by its world steps. Target: a shielded step within 3x an unshielded one. Also reported:
the share of shielded steps whose decision needed the SUMO lookahead, and the interventions.
`--kind rss` times the RSS shield (docs/rss.md) as a third part of the same run, after our shield,
and reports its ratios to both. The shields change the actions, so each part drives its own
episodes on the same seeds: the ratios are per world step. The parts take turns episode by
episode (seed by seed), so a load that comes and goes on the machine weighs on all of them alike.
"""

from __future__ import annotations

import argparse
import time

from wisemove_sumo.benchmarks.counts import at_least
from wisemove_sumo.resources import GENERAL_MANUAL_GRAPH, MANUAL_GRAPH
from wisemove_sumo.shield.factory import OURS, RSS, SHIELD_KINDS


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--episodes", type=at_least(1), default=10, help="episodes per half (default 10)")
    parser.add_argument("--scenario", default="mixed", help="scenario of the suite (default mixed)")
    parser.add_argument("--seed", type=at_least(0), default=2_000_000, help="seed of the first episode")
    parser.add_argument(
        "--junction",
        type=at_least(0),
        default=None,
        help="a generated junction's seed (junction_suite): time the general manual graph there, not --scenario",
    )
    parser.add_argument(
        "--kind", choices=SHIELD_KINDS, default=OURS, help="ours (default), or rss: also the RSS shield, after ours"
    )


def _time(env, seeds: list[int]) -> tuple[float, int]:
    """Seconds and world steps of the manual decider's episodes on `seeds`."""
    from wisemove_sumo.hierarchy import ManualPolicy

    policy = ManualPolicy(env.graph)
    elapsed, steps = 0.0, 0
    for seed in seeds:
        start = time.perf_counter()
        env.reset(seed=seed)
        done = False
        while not done:
            choice = policy.choose(env)
            if choice is None:
                break
            _, _, terminated, truncated, _ = env.step(choice)
            done = terminated or truncated
        elapsed += time.perf_counter() - start
        steps += env.world.step_count
    return elapsed, steps


def run(args: argparse.Namespace) -> dict[str, float]:
    from wisemove_sumo.hierarchy import HighLevelEnv
    from wisemove_sumo.world import World
    from wisemove_sumo.world.scenarios import load_scenario

    junction = getattr(args, "junction", None)  # `reproduce shields` passes a Namespace without it
    if junction is None:
        world, graph = World(load_scenario(args.scenario).config), MANUAL_GRAPH
    else:
        from wisemove_sumo.world.junction_suite import episode_scenario

        world, graph = World(episode_scenario(junction).config), GENERAL_MANUAL_GRAPH
    plain = HighLevelEnv(graph, world=world, shield=False)
    shielded = HighLevelEnv(graph, world=world, shield=True)
    rss = HighLevelEnv(graph, world=world, shield=RSS) if args.kind == RSS else None
    seeds = [args.seed + i for i in range(args.episodes)]
    parts = [env for env in (plain, shielded, rss) if env is not None]
    totals = [[0.0, 0] for _ in parts]
    try:
        _time(plain, seeds[:1])  # warm-up: imports, SUMO's first episode
        for seed in seeds:
            for total, env in zip(totals, parts, strict=True):
                elapsed, steps = _time(env, [seed])
                total[0] += elapsed
                total[1] += steps
    finally:
        world.close()
    (plain_s, plain_steps), (shield_s, shield_steps) = totals[0], totals[1]
    rss_s, rss_steps = totals[2] if rss is not None else (0.0, 0)
    shield = shielded.shield
    assert shield is not None
    plain_us = 1e6 * plain_s / max(plain_steps, 1)
    shield_us = 1e6 * shield_s / max(shield_steps, 1)
    figures = {
        "unshielded_step_us": plain_us,
        "shielded_step_us": shield_us,
        "ratio": shield_us / plain_us,
        "lookahead_share_percent": 100.0 * shield.lookaheads / max(shield.steps, 1),
        "interventions_percent": 100.0 * shield.interventions / max(shield.steps, 1),
        "shielded_steps": shield.steps,
        "unshielded_steps": plain_steps,
    }
    if rss is not None and rss.shield is not None:
        rss_us = 1e6 * rss_s / max(rss_steps, 1)
        figures |= {
            "rss_step_us": rss_us,
            "rss_ratio": rss_us / plain_us,
            "rss_to_ours_ratio": rss_us / shield_us,
            "rss_interventions_percent": 100.0 * rss.shield.interventions / max(rss.shield.steps, 1),
            "rss_steps": rss.shield.steps,
        }
    return figures
