"""The SWIG functions under libsumo's Python wrappers, for the world's per-step reads."""

from __future__ import annotations

from typing import Any

import libsumo


def swig(domain: str, name: str) -> Any:
    """The SWIG function behind `libsumo.<domain>.<name>` (the wrapper if there is none): calling it
    directly skips a Python wrapper layer per call (measured: 3.8 us instead of 6.7 us to read 6
    vehicles, ~3 % of a step)."""
    return getattr(libsumo.libsumo._libsumo, f"{domain}_{name}", getattr(getattr(libsumo, domain), name))
