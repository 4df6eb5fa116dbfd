"""Snapshot and restore of the world against bare saveState + loadState of the same state.

Target: a snapshot plus a restore within 1.5x the time of a bare saveState plus loadState.
"""

from __future__ import annotations

import argparse

import libsumo

from wisemove_sumo.benchmarks.counts import at_least
from wisemove_sumo.benchmarks.timing import per_call
from wisemove_sumo.benchmarks.world import SCENARIO
from wisemove_sumo.world import World


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--number", type=at_least(1), default=200, help="calls per timed batch (default 200)")


def run(args: argparse.Namespace) -> dict[str, float]:
    with World() as world:
        world.reset(seed=0, scenario=SCENARIO)
        for _ in range(20):
            world.step((0.0, 0.0))
        snap = world.snapshot()
        bare_path = str(snap.path.with_name("bare.xml"))
        libsumo.simulation.saveState(bare_path)
        taken = []

        def snapshot():
            taken.append(world.snapshot())

        bare_save = per_call(lambda: libsumo.simulation.saveState(bare_path), number=args.number)
        world_save = per_call(snapshot, number=args.number)
        for s in taken:
            s.release()
        bare_load = per_call(lambda: libsumo.simulation.loadState(bare_path), number=args.number)
        world_load = per_call(lambda: world.restore(snap), number=args.number)
        snap.release()
    return {
        "snapshot_ms": world_save * 1e3,
        "restore_ms": world_load * 1e3,
        "bare_save_ms": bare_save * 1e3,
        "bare_load_ms": bare_load * 1e3,
        "snapshot_over_bare_save": world_save / bare_save,
        "restore_over_bare_load": world_load / bare_load,
        "round_trip_over_bare": (world_save + world_load) / (bare_save + bare_load),
        "restores_per_s": 1.0 / world_load,
        "vehicles": 1 + len(SCENARIO["npcs"]),
    }
