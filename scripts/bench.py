"""`python scripts/bench.py ...` is `wisemove-sumo bench ...` (see `wisemove_sumo/cli/bench.py`)."""

import sys

from wisemove_sumo.cli import script

if __name__ == "__main__":
    sys.exit(script("bench"))
