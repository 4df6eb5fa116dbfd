"""Rebuilds the packaged nets (networks/*.net.xml) from their plain sources with netconvert."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from wisemove_sumo.resources import NETWORK_DIR
from wisemove_sumo.world.network_build import NETWORKS, build_network


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument(
        "--output-dir", type=Path, default=NETWORK_DIR, help=f"where to write the nets (default: {NETWORK_DIR})"
    )
    parser.add_argument(
        "--network", choices=[n.name for n in NETWORKS], action="append", help="build only this one (repeatable)"
    )
    args = parser.parse_args(argv)
    for network in NETWORKS:
        if args.network is None or network.name in args.network:
            print(f"wrote {build_network(network, args.output_dir / network.net_file)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
