"""The network and route file a world simulates, from the ones its configuration names.

A packaged network (`networks/`) runs as it is, and so does any network in the whole-network mode
(`WorldConfig.background_routes`, see `whole_network`). Any other is cut out around the world's junction
(`cutout.cut_out`: the junction and its approaches, cached), and the route file's routes that do
not fit the cut-out are left out of a cached copy of it (SUMO refuses a route file with a route on
an unknown edge; the world adds its own routes through the API and needs only the vTypes).
"""

from __future__ import annotations

import dataclasses
import hashlib
import xml.etree.ElementTree as ET
from pathlib import Path

import sumolib

from wisemove_sumo.errors import ScenarioError
from wisemove_sumo.provenance import write_atomic
from wisemove_sumo.resources import NETWORK_DIR, cache_dir
from wisemove_sumo.world.config import WorldConfig
from wisemove_sumo.world.cutout import cut_out
from wisemove_sumo.world.intersection import require_files
from wisemove_sumo.world.movements import only_junction
from wisemove_sumo.world.path_from_net import read_net
from wisemove_sumo.world.whole_network import check_files

ROUTE_ELEMENTS = ("route", "vehicle", "flow", "trip", "person", "personFlow", "container", "routeDistribution")
"""The elements of a route file that name edges; everything else (vTypes, their distributions) is kept."""


def is_packaged(net_file: Path) -> bool:
    """The network is one of the package's own (`networks/<name>.net.xml`)."""
    return Path(net_file).resolve().parent == NETWORK_DIR.resolve()


def world_network(config: WorldConfig) -> WorldConfig:
    """`config` with the files the world simulates: as given for a packaged network; else the
    cut-out of its junction (resolved first if the config names none) and a route file that fits it.

    Raises:
        NetworkFileError: a file is missing.
        CutoutError, NetconvertError: as `cutout.cut_out`.
        MovementError: the config names no junction and the network has not exactly one.
    """
    require_files(config.net_file, config.route_file)
    if config.background_routes:
        return whole_network(config)
    if is_packaged(config.net_file):
        return config
    junction = config.junction or only_junction(read_net(str(config.net_file)))
    net_file = cut_out(config.net_file, junction)
    route_file = fitting_routes(config.route_file, net_file)
    return dataclasses.replace(config, net_file=net_file, route_file=route_file, junction=junction)


def whole_network(config: WorldConfig) -> WorldConfig:
    """`config` in the whole-network mode: the network as it is, its background routes as its
    traffic, the world's own NPCs and arrivals off.

    Raises:
        NetworkFileError: a background route file is missing.
        ScenarioError: the config names no junction (a city has many).
    """
    check_files(*config.background_routes)
    if not config.junction:
        raise ScenarioError(
            f"The whole-network mode on {config.net_file} needs the ego's junction: give the scenario's `junction`."
        )
    return dataclasses.replace(config, npc_count=(0, 0), arrivals=(), arrival_rate=0.0)


def fitting_routes(route_file: Path, net_file: Path) -> Path:
    """`route_file` if every route in it runs on `net_file`'s edges, else a cached copy without the
    elements that name edges (`ROUTE_ELEMENTS`)."""
    edges = {e.getID() for e in sumolib.net.readNet(str(net_file)).getEdges()}
    if all(set(r.edges.split()) <= edges for r in sumolib.xml.parse(str(route_file), "route")):
        return route_file
    text = Path(route_file).read_bytes()
    output = cache_dir() / "routes" / f"{hashlib.sha256(text).hexdigest()[:32]}.rou.xml"
    if not output.is_file():
        root = ET.fromstring(text)
        for element in [e for e in root if e.tag in ROUTE_ELEMENTS]:
            root.remove(element)
        output.parent.mkdir(parents=True, exist_ok=True)
        write_atomic(output, ET.tostring(root, encoding="unicode"))
    return output
