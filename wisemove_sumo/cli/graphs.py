"""`wisemove-sumo graphs`: the packaged options graphs by name, with what each is; the packaged models.

    wisemove-sumo graphs                 # name, mode and description of each graph
    wisemove-sumo graphs --models        # each packaged model: what it drives, how it was trained
    wisemove-sumo graphs --json          # either list as one JSON array, for machines

Give a graph's name, or the path of a graph file of your own, as `--graph` (`evaluate full`,
`train high-level`, `reproduce`) or `graph=` to `gym.make("wisemove_sumo/HighLevel-v0", ...)`; a
model's name as `evaluate option --model` or as a node's `policy` in a graph file. A graph file may
start from a packaged one: `{"extends": "default", "shield": true}`.
"""

from __future__ import annotations

import argparse
import json
from typing import Any

from wisemove_sumo.cli.scenarios import columns


def add_parser(commands: argparse._SubParsersAction) -> None:
    """Adds `graphs` to the CLI."""
    parser = commands.add_parser(
        "graphs",
        help="list the packaged options graphs (--models: the packaged models)",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--models", action="store_true", help="list the packaged models instead")
    parser.add_argument("--json", action="store_true", help="print the list as one JSON array")
    parser.set_defaults(run=run)


def graph_listing() -> list[dict[str, Any]]:
    """Each packaged graph: its name, mode, shield, description and file."""
    from wisemove_sumo.hierarchy import load_graph
    from wisemove_sumo.resources import GRAPHS

    rows = []
    for name in GRAPHS.names():
        graph = load_graph(name)
        rows.append(
            {
                "name": name,
                "mode": graph.mode,
                "shield": graph.shield,
                "description": graph.description,
                "file": str(graph.source),
            }
        )
    return rows


def model_description(entry: dict[str, Any]) -> str:
    """A model's manifest entry in a line: what it drives, its training and its test success."""
    run, evaluation = entry.get("run", {}), entry.get("evaluation", {})
    what = f"{run['option']}, {run.get('algo', '?').upper()}" if "option" in run else "high-level masked DQN"
    tested = (
        f": {evaluation['success']:g} % success on {evaluation['episodes']} test episodes"
        if "success" in evaluation
        else ""
    )
    return f"{what}, {entry.get('steps', '?')} steps, seed {run.get('seed', '?')}{tested}"


def model_listing() -> list[dict[str, Any]]:
    """Each packaged model: its name, description (from `MANIFEST.json`) and file."""
    from wisemove_sumo.resources import MODELS, MODELS_DIR

    manifest = json.loads((MODELS_DIR / "MANIFEST.json").read_text())
    return [
        {
            "name": name,
            "description": model_description(manifest[name]) if name in manifest else "",
            "file": str(MODELS.resolve(name)),
        }
        for name in MODELS.names()
    ]


def run(args: argparse.Namespace) -> int:
    """Prints the graphs or the models, as text or JSON."""
    rows = model_listing() if args.models else graph_listing()
    keys = ("name", "description") if args.models else ("name", "mode", "description")
    print(json.dumps(rows, indent=2) if args.json else columns(rows, keys))
    return 0
