"""The scenario suite: named world set-ups, one JSON file each in `configs/scenarios/`.

A scenario file is `{"name": ..., "description": ..., "network": ..., "junction": ..., "ego_route": ...,
"world": {<WorldConfig fields>}}`; the world mapping is checked like every config (an unknown key is
an error that names it and the close match). `network` (optional) names a packaged network,
`networks/<network>.net.xml` (`two-way-stop`, say), or a network file (`.net.xml`, `.net.xml.gz`);
left out, the world's `net_file` is used (the all-way stop by default). `junction` and `ego_route`
(optional) are the world's fields of those names, written beside the network they belong to.
`paper` is the paper's task (the `WorldConfig` defaults, written out); the others add traffic that
keeps coming, cautious and reckless drivers, or the two-way stop, in the order of `SCENARIO_NAMES`.

>>> scenario = load_scenario("dense")  # then World(scenario.config), or gym.make(..., scenario="dense")
>>> scenario.name, scenario.config.name, len(scenario.config.arrivals) > 0
('dense', 'dense', True)
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from wisemove_sumo.errors import ConfigError, NetworkFileError, did_you_mean
from wisemove_sumo.json_config import from_mapping, read_json_object
from wisemove_sumo.resources import NETWORK_DIR, SCENARIO_NAMES, SCENARIOS, SCENARIOS_DIR
from wisemove_sumo.world.config import WorldConfig, WorldMix

__all__ = [
    "SCENARIOS_DIR",
    "SCENARIO_NAMES",
    "Scenario",
    "load_scenario",
    "load_worlds",
    "network_names",
    "scenario_config",
    "scenario_from_mapping",
    "scenario_names",
]

DEFAULT_SCENARIO = "paper"
SUITE = "suite"
"""Names the mix of every scenario of the suite, for training on all of them (`load_worlds`)."""


@dataclass(frozen=True)
class Scenario:
    """One scenario: its name, what it is, and the world it runs."""

    name: str
    """What commands, tables and recordings call it (also the world's `name`: leave `world.name` out)."""
    description: str = ""
    """What the scenario is, in a sentence (`wisemove-sumo scenarios` lists it)."""
    network: str | None = None
    """A packaged network by name (`intersection`: the all-way stop, `two-way-stop`) or the path of a
    network file (`.net.xml` or `.net.xml.gz`, relative to the scenario file's folder), made the
    world's `net_file`; null: `world.net_file` decides."""
    junction: str | None = None
    """The id of the junction the ego crosses, made the world's `junction`; null: `world.junction` decides."""
    ego_route: tuple[str, ...] | str | None = None
    """The ego's movement through the junction, made the world's `ego_route` (its forms are there);
    null: `world.ego_route` decides."""
    world: WorldConfig = field(default_factory=WorldConfig)
    """The world's configuration (its `name` is the scenario's)."""

    @property
    def config(self) -> WorldConfig:
        """`world`, the `WorldConfig` to build a `World` from."""
        return self.world


def scenario_names() -> tuple[str, ...]:
    """The suite's names: `SCENARIO_NAMES` first (by difficulty), then any other file in the folder."""
    return SCENARIOS.names()


def _resolve(path: Path, folder: Path) -> Path:
    return path if path.is_absolute() else (folder / path).resolve()


def network_names() -> tuple[str, ...]:
    """The packaged networks, by name (`networks/<name>.net.xml`)."""
    return tuple(sorted(p.name.removesuffix(".net.xml") for p in NETWORK_DIR.glob("*.net.xml")))


NETWORK_SUFFIXES = (".net.xml", ".net.xml.gz")
"""How a scenario's `network` that is a file's path ends (anything else names a packaged network)."""


def _network_file(network: str, folder: Path) -> Path:
    """The net file a scenario's `network` names: a packaged one by name, or a path (relative to `folder`)."""
    if network.endswith(NETWORK_SUFFIXES):
        return _resolve(Path(network), folder)
    return NETWORK_DIR / f"{network}.net.xml"


def _check_network(where: str, scenario: Scenario) -> None:
    """The scenario's net file exists.

    Raises:
        NetworkFileError: it does not (the message names it, the packaged networks and the fix).
    """
    net_file = scenario.world.net_file
    if net_file.is_file():
        return
    names = network_names()
    hint = did_you_mean(scenario.network, names) if scenario.network is not None else ""
    raise NetworkFileError(
        f"{where}: network file {str(net_file)!r} does not exist.{hint} Packaged networks: {', '.join(names)}; "
        "name one as the scenario's `network`, or give it (or `world.net_file`) the path of a SUMO network file."
    )


def load_scenario(scenario: str | Path | Scenario) -> Scenario:
    """A scenario by name (a file of the suite: `rush`, `rush.json`), by path (any scenario file),
    or as given; a name is looked up in the suite first (`resources.PackagedFiles`).

    Relative `net_file`, `route_file` and `background_routes` paths in a file are relative to that file's folder.

    Raises:
        UnknownScenarioError: no file of the suite and no file at that path, or a folder (the
            message lists the suite's names).
        ConfigError: a missing or malformed file, an unknown key (named, with the close match),
            a bad value, or both `network` and `world.net_file`.
        NetworkFileError: the network file is missing (named, with the packaged networks and the fix).
    """
    if isinstance(scenario, Scenario):
        return scenario
    path = SCENARIOS.resolve(scenario)
    return scenario_from_mapping(read_json_object(path, what="Scenario file"), path.resolve().parent, path.name)


def scenario_from_mapping(data: Mapping[str, Any], folder: Path, where: str) -> Scenario:
    """The scenario a scenario file's mapping describes, its relative paths relative to `folder`;
    `where` (the file's name) starts every error message.

    Raises:
        ConfigError, NetworkFileError: as `load_scenario`.
    """
    try:
        loaded = from_mapping(Scenario, data, where=where)
    except ConfigError as err:  # a value's own check (a negative arrival rate) knows its field, not the file
        if str(err).startswith(where):
            raise
        raise ConfigError(f"{where}: {err}") from err
    world_data = data.get("world", {})
    if "name" in world_data and world_data["name"] != loaded.name:
        raise ConfigError(
            f"{where}: world.name {world_data['name']!r} differs from the scenario's name {loaded.name!r}; "
            "leave world.name out (the scenario's name is used)."
        )
    world = loaded.world
    changes: dict[str, object] = {"name": loaded.name}
    for key in ("net_file", "route_file"):
        if key in world_data:
            changes[key] = _resolve(getattr(world, key), folder)
    if "background_routes" in world_data:
        changes["background_routes"] = tuple(_resolve(path, folder) for path in world.background_routes)
    for key, field_name in (("network", "net_file"), ("junction", "junction"), ("ego_route", "ego_route")):
        value = getattr(loaded, key)
        if value is None:
            continue
        if field_name in world_data:
            raise ConfigError(f"{where}: both {key} {value!r} and world.{field_name} are given; keep one of them.")
        changes[field_name] = value if key != "network" else _network_file(value, folder)
    try:
        world = dataclasses.replace(world, **changes)  # type: ignore[arg-type]
    except ConfigError as err:
        raise ConfigError(f"{where}: {err}") from err
    scenario = dataclasses.replace(loaded, world=world)
    _check_network(where, scenario)
    return scenario


def load_worlds(scenarios: Sequence[str | Path]) -> WorldConfig | WorldMix:
    """The world of one scenario, or the mix of several (`WorldMix`: one drawn per episode);
    `SUITE` alone is the mix of every scenario of the suite (`scenario_names`).

    Raises:
        ConfigError: no scenario, one named twice, or any error of `load_scenario`.
    """
    if not scenarios:
        raise ConfigError("Name at least one scenario.")
    if [str(s) for s in scenarios] == [SUITE]:
        return WorldMix(tuple(load_scenario(s).config for s in scenario_names()), label=SUITE)
    configs = tuple(load_scenario(s).config for s in scenarios)
    return configs[0] if len(configs) == 1 else WorldMix(configs)


def scenario_config(
    config: WorldConfig | None = None, scenario: str | Path | Scenario | None = None
) -> WorldConfig | None:
    """The world configuration of an env given at most one of `config` and `scenario`.

    Raises:
        ConfigError: both are given.
    """
    if scenario is None:
        return config
    if config is not None:
        raise ConfigError(
            "Pass either config or scenario, not both: a scenario is a whole WorldConfig "
            "(write a scenario file to change one of its fields)."
        )
    return load_scenario(scenario).config
