"""The junction `bench world --cutout [NET]` times the world at, against the bare libsumo loop of the
same cut-out and vehicles in the same run (the timing is `benchmarks.world`'s).

Target (issue 32): a world step within 2x the bare step at 24 vehicles in the cut-out mode, at a
junction that is not a straight crossing. With no NET the junction is the all-way stop `B1` of a
3x3 grid that netgenerate builds into a temporary folder (a non-convex junction of 16 convex
pieces, curved turns), the ego turning left from `A1B1`; `--junction` and `--ego-route` pick
another junction and movement of NET. The ego stands 60 m before its line and the NPCs drive
through the junction; the two loops take turns seed by seed, so a load that comes and goes on
the machine weighs on both alike.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import subprocess
import tempfile
from collections.abc import Iterator
from pathlib import Path

import sumo

from wisemove_sumo.benchmarks.counts import at_least
from wisemove_sumo.resources import sumo_binary
from wisemove_sumo.world import WorldConfig

GENERATED = "generated"
"""`--cutout` alone: the built-in generated junction."""
GRID = ["--grid", "--grid.number", "3", "--grid.length", "120", "-L", "2", "--default-junction-type", "allway_stop"]
"""netgenerate's options for the built-in junction's network."""
GRID_JUNCTION, GRID_EGO_ROUTE = "B1", "A1B1,left"
EGO_S = -60.0
"""Where the ego stands, before its stop line [m]."""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--cutout",
        nargs="?",
        const=GENERATED,
        metavar="NET",
        help="time the cut-out of a junction of NET (.net.xml); alone, of a generated grid's all-way stop",
    )
    parser.add_argument(
        "--ego-route",
        help=f"the ego's movement at it, IN,OUT or IN,straight|left|right (default: {GRID_EGO_ROUTE} on the grid)",
    )
    parser.add_argument("--npcs", type=at_least(0), default=24, help="NPCs placed at each reset (default 24)")


def wanted(args: argparse.Namespace) -> bool:
    return args.cutout is not None


@contextlib.contextmanager
def network(args: argparse.Namespace) -> Iterator[Path]:
    """The network to cut the junction out of: NET, or the grid generated into a temporary folder."""
    if args.cutout != GENERATED:
        yield Path(args.cutout)
        return
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "grid-allway.net.xml"
        command = [sumo_binary("netgenerate"), *GRID, "--seed", "1", "--output-file", str(path)]
        env = dict(os.environ, SUMO_HOME=sumo.SUMO_HOME)
        subprocess.run(command, env=env, check=True, capture_output=True, timeout=120)
        yield path


def config(net_file: Path, args: argparse.Namespace) -> WorldConfig:
    """The world of the measurement: the junction's cut-out, `--npcs` NPCs, no arrivals, the ego standing."""
    generated = args.cutout == GENERATED
    junction = args.junction or (GRID_JUNCTION if generated else "")
    ego_route = args.ego_route or (GRID_EGO_ROUTE if generated else "")
    return WorldConfig(
        net_file=net_file,
        junction=junction,
        ego_route=tuple(ego_route.split(",")) if ego_route else (),
        npc_count=(args.npcs, args.npcs),
        ego_start_s=(EGO_S, EGO_S),
        ego_start_speed=(0.0, 0.0),
    )
