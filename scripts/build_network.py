"""Rebuilds wisemove_sumo/networks/intersection.net.xml from its plain sources with netconvert."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from wisemove_sumo.resources import NET_FILE
from wisemove_sumo.world.network_build import build_network


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--output", type=Path, default=NET_FILE, help=f"where to write the net (default: {NET_FILE})")
    args = parser.parse_args(argv)
    print(f"wrote {build_network(args.output)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
