"""Benchmarks: `python scripts/bench.py {world,verifier,snapshot} [--json]`.

Every figure is reported next to a baseline measured in the same run, because the shared 2-core
machines here are noisy: a ratio survives a busy neighbour, an absolute rate does not.
Each benchmark lives in `scripts/benchmarks/<name>.py` and exposes `run(args) -> dict`
(figures by name) plus an optional `add_arguments(parser)`.
"""

from __future__ import annotations

import argparse
import importlib
import json
import sys

BENCHMARKS = ("world", "verifier", "snapshot")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="benchmark", required=True, metavar="{" + ",".join(BENCHMARKS) + "}")
    modules = {}
    for name in BENCHMARKS:
        module = importlib.import_module(f"benchmarks.{name}")
        modules[name] = module
        p = sub.add_parser(name, help=(module.__doc__ or "").strip().splitlines()[0])
        p.add_argument("--json", action="store_true", help="print the figures as one JSON object")
        if hasattr(module, "add_arguments"):
            module.add_arguments(p)
    args = parser.parse_args(argv)
    figures = modules[args.benchmark].run(args)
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
