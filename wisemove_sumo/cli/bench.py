"""`wisemove-sumo bench NAME`: the benchmarks, each figure next to a baseline measured in the same run.

The shared 2-core machines here are noisy: a ratio survives a busy neighbour, an absolute rate
does not. Each benchmark lives in `wisemove_sumo/benchmarks/<name>.py` and exposes
`run(args) -> dict` (figures by name) plus an optional `add_arguments(parser)`;
`wisemove-sumo bench NAME --help` lists them.
"""

from __future__ import annotations

import argparse
import importlib
import json

BENCHMARKS = {
    "world": "world step rate vs bare simulationStep + moveToXY + reads",
    "verifier": "monitor and bank step and copy costs, flat in trace length",
    "snapshot": "snapshot and restore vs bare saveState + loadState",
    "observation": "the junction-general observation's cost per step vs the paper's observation",
    "mcts": "MCTS decisions and simulations per second, and the share of time per part",
    "inference": "policy inference: numpy forward passes vs SB3's on the shipped models",
    "shield": "a shielded full-task world step vs an unshielded one, and the share needing the SUMO lookahead",
    "cluster": "evaluation episodes per second with 1 and 2 workers, local process pool and Ray",
}


def add_parser(commands: argparse._SubParsersAction) -> None:
    """Adds `bench NAME` (one sub-command per benchmark, each with its own options) to the CLI."""
    parser = commands.add_parser(
        "bench",
        help="benchmarks, reported as ratios to a baseline of the same run",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    names = parser.add_subparsers(dest="benchmark", required=True, metavar="{" + ",".join(sorted(BENCHMARKS)) + "}")
    for name, summary in BENCHMARKS.items():
        bench = names.add_parser(name, help=summary, description=summary)
        bench.add_argument("--json", action="store_true", help="print the figures as one JSON object")
        module = importlib.import_module(f"wisemove_sumo.benchmarks.{name}")
        if hasattr(module, "add_arguments"):
            module.add_arguments(bench)
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Runs the benchmark and prints its figures (aligned, or one JSON object with --json)."""
    figures = importlib.import_module(f"wisemove_sumo.benchmarks.{args.benchmark}").run(args)
    if args.json:
        print(json.dumps(figures, sort_keys=True))
    else:
        width = max(len(k) for k in figures)
        for key, value in figures.items():
            shown = f"{value:,.3f}" if isinstance(value, float) else str(value)
            print(f"{key:<{width}}  {shown}")
    return 0
