"""`python scripts/replay.py ...` is `wisemove-sumo replay ...` (see `wisemove_sumo/cli/replay.py`)."""

import sys

from wisemove_sumo.cli import script

if __name__ == "__main__":
    sys.exit(script("replay"))
