"""The benchmark's real junctions: a seeded sample of the accepted junctions' movements, per type and turn.

The pool is every drivable movement (`acceptance.judge`: an accepted junction's links for cars that
are not turnarounds, one movement per incoming and outgoing edge pair, its turn from its first
link's direction) of the networks given, by default the OpenStreetMap city networks that ship in
the eclipse-sumo wheel (`CITY_NETWORKS`, under `sumo.SUMO_HOME`). Its cells are (junction type,
turn); `draw_sample(per_cell, seed)` draws `per_cell` movements of each cell without replacement
(all of a smaller cell), each cell from its own generator seeded with the seed and the cell's name,
so a cell's draw does not depend on the other cells. Those networks are held out: the sampler only
draws, and nothing in the world or the controllers is chosen by looking at their junctions.
"""

from __future__ import annotations

import importlib.metadata
import zlib
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np
import sumo

from wisemove_sumo.errors import ConfigError, NetworkFileError
from wisemove_sumo.world.junctions.acceptance import judge
from wisemove_sumo.world.junctions.network import read_junctions
from wisemove_sumo.world.junctions.registry import RULES
from wisemove_sumo.world.movements import TURNS

CITY_NETWORKS = (
    "tools/game/fkk_in/ingolstadt.net.xml.gz",
    "tools/game/fokr_bs_demo/fokr_bs.net.xml.gz",
    "tools/game/A10KW/osm.net.xml",
    "tools/game/DRT/osm.net.xml",
    "tools/game/bs3d/bs.net.xml",
)
"""The wheel's OpenStreetMap city networks (Ingolstadt, Braunschweig and two others), relative to
SUMO_HOME; its other networks under tools/game/ are hand-made (a cross, a grid, a ramp) or not
city streets (a highway, a race track, rail)."""
CELL_TYPES = tuple(RULES)
"""The junction types of the cells: every type the world has a rule for."""


@dataclass(frozen=True)
class SampledMovement:
    """One movement of the sample: what a scenario needs to run it, and its cell."""

    network: str
    """The network file, relative to SUMO_HOME when it lies there (else as given)."""
    junction: str
    ego_route: tuple[str, str]
    """[incoming edge, outgoing edge]."""
    type: str
    movement: str
    """`straight`, `left` or `right`."""


@dataclass(frozen=True)
class JunctionSample:
    """A drawn sample, with what it was drawn from and how."""

    seed: int
    per_cell: int
    sumo_version: str
    networks: tuple[str, ...]
    available: dict[str, dict[str, int]]
    """Per type and turn, how many movements the pool has (the sample has min(that, per_cell))."""
    movements: tuple[SampledMovement, ...]
    """By cell (type, then turn, in CELL_TYPES and TURNS order), each cell's by network, junction, route."""

    def as_json(self) -> dict[str, Any]:
        """The sample as JSON-ready data."""
        data = asdict(self)
        data["movements"] = [{**asdict(m), "ego_route": list(m.ego_route)} for m in self.movements]
        data["networks"] = list(self.networks)
        return data


def _name(net_file: Path) -> str:
    home = Path(sumo.SUMO_HOME).resolve()
    resolved = net_file.resolve()
    return str(resolved.relative_to(home)) if resolved.is_relative_to(home) else str(net_file)


def city_networks() -> tuple[Path, ...]:
    """The files of CITY_NETWORKS in this SUMO installation.

    Raises:
        NetworkFileError: one is missing (an eclipse-sumo wheel without its tools).
    """
    files = tuple(Path(sumo.SUMO_HOME) / name for name in CITY_NETWORKS)
    for file in files:
        if not file.is_file():
            raise NetworkFileError(
                f"SUMO's city network {str(file)!r} is missing; reinstall the wheel with "
                "`pip install --force-reinstall eclipse-sumo`, or name the networks to sample from."
            )
    return files


def pool(net_files: Sequence[Path]) -> list[SampledMovement]:
    """Every drivable movement of the accepted junctions of the networks, sorted.

    Raises:
        NetworkFileError: a network file does not exist.
    """
    found: set[SampledMovement] = set()
    for net_file in net_files:
        name = _name(Path(net_file))
        for junction in read_junctions(net_file).values():
            verdict = judge(junction)
            if not verdict.accepted or junction.type not in CELL_TYPES:
                continue
            seen: set[tuple[str, str]] = set()
            for link in verdict.drivable:  # by link index: a pair's turn is its first link's
                pair = (link.from_edge, link.to_edge)
                turn = next((word for word, letters in TURNS.items() if link.direction in letters), None)
                if pair in seen or turn is None:
                    continue
                seen.add(pair)
                found.add(SampledMovement(name, junction.id, pair, junction.type, turn))
    return sorted(found, key=lambda m: (m.network, m.junction, m.ego_route))


def _cell_rng(seed: int, junction_type: str, turn: str) -> np.random.Generator:
    return np.random.default_rng([seed, zlib.crc32(f"{junction_type}/{turn}".encode())])


def draw_sample(per_cell: int, seed: int, net_files: Sequence[Path] | None = None) -> JunctionSample:
    """`per_cell` movements of each (type, turn) cell of the pool of `net_files` (default: the city networks).

    Raises:
        ConfigError: `per_cell` is not positive or `seed` is negative.
        NetworkFileError: a network file does not exist.
    """
    if per_cell < 1:
        raise ConfigError(f"The sample needs at least 1 movement per cell, got {per_cell}.")
    if seed < 0:
        raise ConfigError(f"The sample's seed must be a whole number >= 0, got {seed}.")
    files = tuple(Path(f) for f in net_files) if net_files is not None else city_networks()
    candidates = pool(files)
    available: dict[str, dict[str, int]] = {}
    chosen: list[SampledMovement] = []
    for junction_type in CELL_TYPES:
        for turn in TURNS:
            cell = [m for m in candidates if (m.type, m.movement) == (junction_type, turn)]
            available.setdefault(junction_type, {})[turn] = len(cell)
            if not cell:
                continue
            picked = _cell_rng(seed, junction_type, turn).choice(
                len(cell), size=min(per_cell, len(cell)), replace=False
            )
            chosen.extend(cell[i] for i in sorted(int(i) for i in picked))
    return JunctionSample(
        seed=seed,
        per_cell=per_cell,
        sumo_version=importlib.metadata.version("eclipse-sumo"),
        networks=tuple(_name(f) for f in files),
        available=available,
        movements=tuple(chosen),
    )
