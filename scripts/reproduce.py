"""`python scripts/reproduce.py ...` is `wisemove-sumo reproduce ...` (see `wisemove_sumo/cli/reproduce.py`)."""

import sys

from wisemove_sumo.cli import script

if __name__ == "__main__":
    sys.exit(script("reproduce"))
