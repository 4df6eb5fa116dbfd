"""Instruction counts of `bench world`'s loops under valgrind callgrind: the deterministic evidence
beside the bench's clocks, which a loaded machine moves from run to run.

Each timed loop runs inside one call of `functools.reduce` (a C function the world never calls), so
callgrind collects inside it alone and writes one file per loop, world then bare, episode by episode:

    valgrind --tool=callgrind --collect-atstart=no --toggle-collect=functools_reduce \\
        --dump-after=functools_reduce --callgrind-out-file=OUT/cg.%p \\
        $(python -c 'import sys; print(sys.executable)') -m wisemove_sumo.benchmarks.world_callgrind cutout 3
    python -m wisemove_sumo.benchmarks.world_callgrind summary OUT/cg.*.*

(the real interpreter, not a pyenv shim, which valgrind would trace instead). Add
`--cache-sim=yes --branch-sim=yes` for cache misses and mispredicted branches. `cutout SEEDS`:
the generated all-way stop of `bench world --cutout`, the bare loop with the world's direct calls;
`network NET ROU JUNCTION EPISODES`: the whole-network mode from its warmed-up state (500 running),
the bare loop `simulationStep` alone.
"""

from __future__ import annotations

import argparse
import functools
import sys
from collections.abc import Callable
from pathlib import Path

import libsumo

from wisemove_sumo.benchmarks import world, world_cutout, world_network
from wisemove_sumo.world import World

STEPS = 150
"""Steps a loop (the bench's default)."""


def _once(loop: Callable[[], object]) -> None:
    """Runs `loop` inside `functools.reduce`, where callgrind collects."""
    functools.reduce(lambda _, __: loop(), range(1), None)


def cutout(seeds: int) -> None:
    """The cut-out's world loop and bare loop (direct calls) from the same reset, seed by seed."""
    args = argparse.Namespace(cutout=world_cutout.GENERATED, junction="", ego_route="", npcs=24)
    with world_cutout.network(args) as net_file, World(world_cutout.config(net_file, args)) as w:
        for seed in range(seeds):
            w.reset(seed=seed)
            _once(functools.partial(world._world_loop, w, STEPS))
            w.reset(seed=seed)
            _once(functools.partial(world._bare_loop, w, STEPS, world.DIRECT_CALLS))


def _advance(w: World) -> None:
    """The bench's whole-network world loop: the ego at constant speed."""
    for _ in range(STEPS):
        w.advance((0.0, 0.0))


def _bare_steps() -> None:
    """The whole-network bench's bare loop: SUMO's step alone."""
    for _ in range(STEPS):
        libsumo.simulationStep()


def network(net: Path, routes: Path, junction: str, episodes: int) -> None:
    """The whole-network world loop and bare loop from the same warmed-up state, episode by episode."""
    w = World(world_network._config(net, routes, junction, 500))
    try:
        for episode in range(episodes):
            w.reset(seed=episode, scenario=world_network.START)
            _once(functools.partial(_advance, w))
            network = w.network
            assert network is not None
            network.nearby.unsubscribe()  # the load removes the ego (see `nearby`)
            network.session.load(network.session.baseline)  # outside the count, as the world's reset
            _once(_bare_steps)
    finally:
        w.close()


def summary(files: list[Path]) -> str:
    """Each event's count a step in the world loops and the bare loops, and their ratio."""
    totals: list[list[int]] = [[], []]
    names: list[str] = []
    for i, path in enumerate(sorted(files, key=lambda p: int(p.name.rsplit(".", 1)[1]))):
        lines = path.read_text().splitlines()
        names = next(line.split()[1:] for line in lines if line.startswith("events:"))
        counts = [int(v) for v in next(line.split()[1:] for line in lines if line.startswith("summary:"))]
        kind = totals[i % 2]
        totals[i % 2] = [a + b for a, b in zip(kind, counts, strict=True)] if kind else counts
    steps = STEPS * (len(files) // 2)
    rows = [f"{'event':6} {'world/step':>12} {'bare/step':>12} {'ratio':>6}"]
    for name, w, b in zip(names, *totals, strict=True):
        rows.append(f"{name:6} {w / steps:12,.0f} {b / steps:12,.0f} {w / b if b else float('nan'):6.2f}")
    return "\n".join(rows)


def main(argv: list[str]) -> None:
    if argv[:1] == ["cutout"]:
        cutout(int(argv[1]))
    elif argv[:1] == ["network"]:
        network(Path(argv[1]), Path(argv[2]), argv[3], int(argv[4]))
    elif argv[:1] == ["summary"]:
        print(summary([Path(a) for a in argv[1:]]))
    else:
        sys.exit("usage: world_callgrind cutout SEEDS | network NET ROU JUNCTION EPISODES | summary FILE...")


if __name__ == "__main__":
    main(sys.argv[1:])
