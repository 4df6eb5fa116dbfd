"""Benchmarks: `python scripts/bench.py {world,verifier,snapshot,mcts,inference} [--json] [options]`.

Every figure is reported next to a baseline measured in the same run, because the shared 2-core
machines here are noisy: a ratio survives a busy neighbour, an absolute rate does not.
Each benchmark lives in `scripts/benchmarks/<name>.py` and exposes `run(args) -> dict`
(figures by name) plus an optional `add_arguments(parser)`; `bench.py NAME --help` lists them.
"""

from __future__ import annotations

import argparse
import importlib
import json
import sys

BENCHMARKS = {
    "world": "world step rate vs bare simulationStep + moveToXY + reads",
    "verifier": "monitor and bank step and copy costs, flat in trace length",
    "snapshot": "snapshot and restore vs bare saveState + loadState",
    "mcts": "MCTS decisions and simulations per second, and the share of time per part",
    "inference": "policy inference: numpy forward passes vs SB3's on the shipped models",
}


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    top = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter,
                                  add_help=False)
    top.add_argument("benchmark", choices=sorted(BENCHMARKS), help="; ".join(f"{k}: {v}" for k, v in BENCHMARKS.items()))
    if not argv or argv[0] in ("-h", "--help"):
        top.print_help()
        return 0 if argv else 2
    known, rest = top.parse_known_args(argv[:1])
    module = importlib.import_module(f"benchmarks.{known.benchmark}")
    parser = argparse.ArgumentParser(prog=f"bench.py {known.benchmark}", description=BENCHMARKS[known.benchmark])
    parser.add_argument("--json", action="store_true", help="print the figures as one JSON object")
    if hasattr(module, "add_arguments"):
        module.add_arguments(parser)
    args = parser.parse_args(argv[1:])
    figures = module.run(args)
    if args.json:
        print(json.dumps(figures, sort_keys=True))
    else:
        width = max(len(k) for k in figures)
        for key, value in figures.items():
            shown = f"{value:,.3f}" if isinstance(value, float) else str(value)
            print(f"{key:<{width}}  {shown}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
