"""Where the files wisemove_sumo needs at run time live: the networks, the options graphs, the
shipped models, and the SUMO executables of the eclipse-sumo wheel.

The network, graphs and models are kept in the top-level folders `networks/`, `configs/` and
`models/` of the source tree; `pyproject.toml` maps them into the wheel as `wisemove_sumo/networks`,
`wisemove_sumo/configs` and `wisemove_sumo/models`. An installed package finds them there; an
editable install (`pip install -e .`), whose package is the source folder itself, finds them
beside it. Either way they keep their relative layout, so a graph's `../models/...` paths hold.
"""

from __future__ import annotations

import os
from pathlib import Path

import sumo

from wisemove_sumo.errors import DataFileError, SumoBinaryError

PACKAGE_DIR = Path(__file__).resolve().parent


def data_dir(name: str) -> Path:
    """The folder `name` (networks, configs or models) of an installed or an editable package.

    Raises:
        DataFileError: neither the package data nor the source tree has it (a broken install).
    """
    for candidate in (PACKAGE_DIR / name, PACKAGE_DIR.parent / name):
        if candidate.is_dir():
            return candidate
    raise DataFileError(
        f"The package's {name}/ folder is missing (looked in {PACKAGE_DIR} and {PACKAGE_DIR.parent}); "
        "reinstall wisemove_sumo (`pip install wisemove_sumo` or `pip install -e .` in a checkout)."
    )


NETWORK_DIR = data_dir("networks")
NET_FILE = NETWORK_DIR / "intersection.net.xml"
"""The all-way-stop intersection, built from its plain sources (see `world.network_build`)."""
TWO_WAY_STOP_NET_FILE = NETWORK_DIR / "two-way-stop.net.xml"
"""The same roads as a two-way stop: stop signs on the ego's road only (see docs/junctions.md)."""
ROUTE_FILE = NETWORK_DIR / "routes.rou.xml"
"""Its vTypes (`aggressive`, `ego`) and routes (`h`, `v`)."""
CONFIGS_DIR = data_dir("configs")
DEFAULT_GRAPH = CONFIGS_DIR / "default.json"
"""The shipped hierarchy: learned options and the high-level DQN from `models/`."""
SUITE_GRAPH = CONFIGS_DIR / "suite.json"
"""The second model set: the same graph (it extends default.json) with options and a DQN trained on
the whole scenario suite, from `models/suite/`."""
MANUAL_GRAPH = CONFIGS_DIR / "manual.json"
"""The same options graph driven by its own rules (programmed options)."""
SCENARIOS_DIR = CONFIGS_DIR / "scenarios"
"""The scenario suite: `<name>.json` files of `wisemove_sumo.world.scenarios`."""
MODELS_DIR = data_dir("models")
"""The shipped policies and `MANIFEST.json`, their provenance."""


def sumo_binary(name: str) -> str:
    """Path of a SUMO executable shipped by the eclipse-sumo wheel (no system SUMO needed).

    Raises:
        SumoBinaryError: the wheel lacks it.
    """
    path = Path(sumo.SUMO_HOME) / "bin" / name
    if not path.is_file():
        raise SumoBinaryError(
            f"SUMO executable {name!r} not found at {path}; reinstall it with "
            "`pip install --force-reinstall eclipse-sumo`."
        )
    return str(path)


def cache_dir() -> Path:
    """wisemove_sumo's folder for files it builds once and reuses (network cut-outs):
    `$XDG_CACHE_HOME/wisemove_sumo`, by default `~/.cache/wisemove_sumo`."""
    root = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(root) / "wisemove_sumo"
