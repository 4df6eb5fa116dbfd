"""`python scripts/train.py ...` is `wisemove-sumo train ...` (see `wisemove_sumo/cli/train.py`)."""

import sys

from wisemove_sumo.cli import script

if __name__ == "__main__":
    sys.exit(script("train"))
