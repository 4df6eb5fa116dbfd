"""The three-valued verdict of a monitor."""

from __future__ import annotations

from enum import Enum


class Verdict(Enum):
    """What the trace so far says about a property.

    `TRUE`: every finite continuation, including ending right now, satisfies it. `FALSE`: every
    such continuation violates it. `UNDECIDED`: some do and some do not, or nothing was observed yet.
    A decided verdict never changes.
    """

    TRUE = "true"
    FALSE = "false"
    UNDECIDED = "undecided"
