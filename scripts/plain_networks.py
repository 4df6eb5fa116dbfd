"""Write the development networks of city features (`wisemove_sumo.world.plain_networks`) into a folder.

    python scripts/plain_networks.py /tmp/plain                      # all of them
    python scripts/plain_networks.py /tmp/plain bent-priority        # some
    python -m wisemove_sumo reproduce junctions --networks /tmp/plain/*.net.xml \\
        --rows general-manual general-manual-shield --per-cell 30 --episodes 3 \\
        --runs /tmp/plain-runs --results /tmp/plain-results          # the rules on every movement of them

Bending 30 km/h crossings, divided roads' joined crossings and an approach with a side street:
what SUMO's city networks have and the generated grids and the training suite do not, for
developing against without looking at the held-out city junctions (docs/junctions.md).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from wisemove_sumo.errors import WiseMoveError
from wisemove_sumo.world.plain_networks import SET, build


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("folder", type=Path, help="where the networks go (made if missing)")
    parser.add_argument("names", nargs="*", metavar="NAME", help=f"of {', '.join(SET)} (default: all)")
    args = parser.parse_args(argv)
    unknown = [name for name in args.names if name not in SET]
    if unknown:
        parser.error(f"no plain network {', '.join(unknown)}; there are {', '.join(SET)}")
    args.folder.mkdir(parents=True, exist_ok=True)
    try:
        for name in args.names or SET:
            print(build(name, args.folder))
    except WiseMoveError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
