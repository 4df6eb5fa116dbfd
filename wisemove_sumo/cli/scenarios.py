"""`wisemove-sumo scenarios`: the packaged scenarios by name, with what each is; the keys of a scenario file.

    wisemove-sumo scenarios              # name, network and description of each
    wisemove-sumo scenarios --json       # the same as one JSON list, for machines
    wisemove-sumo scenarios --fields     # every key of a scenario file: type, default, meaning

Give a name, or the path of a scenario file of your own, as `--scenario` to `evaluate`, `train` and
`reproduce`, or as `scenario=` to `gym.make`. `--fields` is the reference docs/scenarios.md holds.
"""

from __future__ import annotations

import argparse
import json
from typing import Any


def add_parser(commands: argparse._SubParsersAction) -> None:
    """Adds `scenarios` to the CLI."""
    parser = commands.add_parser(
        "scenarios",
        help="list the packaged scenarios (--fields: the keys of a scenario file)",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    shown = parser.add_mutually_exclusive_group()
    shown.add_argument("--json", action="store_true", help="print the list as one JSON array")
    shown.add_argument(
        "--fields", action="store_true", help="print the scenario file reference (markdown: docs/scenarios.md)"
    )
    parser.set_defaults(run=run)


def listing() -> list[dict[str, Any]]:
    """Each packaged scenario: its name, network, description and file."""
    from wisemove_sumo.resources import SCENARIOS
    from wisemove_sumo.world.scenarios import load_scenario

    rows = []
    for name in SCENARIOS.names():
        scenario = load_scenario(name)
        network = scenario.network or scenario.config.net_file.name.removesuffix(".net.xml")
        rows.append(
            {
                "name": name,
                "network": network,
                "description": scenario.description,
                "file": str(SCENARIOS.resolve(name)),
            }
        )
    return rows


def columns(rows: list[dict[str, Any]], keys: tuple[str, ...]) -> str:
    """`rows` as aligned text, one line each, the last key unpadded."""
    widths = [max(len(str(r[k])) for r in rows) for k in keys[:-1]]
    return "\n".join(
        "  ".join([*(str(r[k]).ljust(w) for k, w in zip(keys, widths, strict=False)), str(r[keys[-1]])]) for r in rows
    )


def run(args: argparse.Namespace) -> int:
    """Prints the list, its JSON, or the reference."""
    if args.fields:
        from wisemove_sumo.world.reference import scenario_reference

        print(scenario_reference(), end="")
        return 0
    rows = listing()
    print(json.dumps(rows, indent=2) if args.json else columns(rows, ("name", "network", "description")))
    return 0
