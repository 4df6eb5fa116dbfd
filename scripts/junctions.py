"""`python scripts/junctions.py ...` is `wisemove-sumo junctions ...` (see `wisemove_sumo/cli/junctions.py`)."""

import sys

from wisemove_sumo.cli import script

if __name__ == "__main__":
    sys.exit(script("junctions"))
