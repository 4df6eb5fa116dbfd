"""`python -m wisemove_sumo ...`: the `wisemove-sumo` command."""

import sys

from wisemove_sumo.cli import main

if __name__ == "__main__":
    sys.exit(main())
