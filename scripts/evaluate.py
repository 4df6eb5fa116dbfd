"""`python scripts/evaluate.py ...` is `wisemove-sumo evaluate ...` (see `wisemove_sumo/cli/evaluate.py`)."""

import sys

from wisemove_sumo.cli import script

if __name__ == "__main__":
    sys.exit(script("evaluate"))
