"""Where the files wisemove_sumo needs at run time live: the networks, the options graphs, the
shipped models, and the SUMO executables of the eclipse-sumo wheel.

The network, graphs and models are kept in the top-level folders `networks/`, `configs/` and
`models/` of the source tree; `pyproject.toml` maps them into the wheel as `wisemove_sumo/networks`,
`wisemove_sumo/configs` and `wisemove_sumo/models`. An installed package finds them there; an
editable install (`pip install -e .`), whose package is the source folder itself, finds them
beside it. Either way they keep their relative layout, so a graph's `../models/...` paths hold.

Graphs, scenarios and models are named by what they are inside those folders (`PackagedFiles`):
`--graph suite`, `--scenario rush`, `--model options/Stop.zip` work from any folder, in a wheel as
in a checkout; a name is looked up among the packaged files first, then read as a path.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import sumo

from wisemove_sumo.errors import (
    DataFileError,
    SumoBinaryError,
    UnknownPackagedNameError,
    UnknownScenarioError,
    did_you_mean,
)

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
DEFAULT_GRAPH_NAME = "default"
"""The packaged graph commands and envs use when none is named."""
DEFAULT_GRAPH = CONFIGS_DIR / "default.json"
"""The shipped hierarchy: learned options and the high-level DQN from `models/`."""
SUITE_GRAPH = CONFIGS_DIR / "suite.json"
"""The second model set: the same graph (it extends default.json) with options and a DQN trained on
the whole scenario suite, from `models/suite/`."""
MANUAL_GRAPH = CONFIGS_DIR / "manual.json"
"""The same options graph driven by its own rules (programmed options)."""
GENERAL_GRAPH = CONFIGS_DIR / "general.json"
"""The junction-general set: a high-level DQN on the general observation over the general rules (models/general/)."""
GENERAL_MANUAL_GRAPH = CONFIGS_DIR / "general-manual.json"
"""The manual graph for any junction: the general programmed rules (turns, signals, yielding)."""
SCENARIOS_DIR = CONFIGS_DIR / "scenarios"
"""The scenario suite: `<name>.json` files of `wisemove_sumo.world.scenarios`."""
MODELS_DIR = data_dir("models")
"""The shipped policies and `MANIFEST.json`, their provenance."""
SCENARIO_NAMES: tuple[str, ...] = ("paper", "dense", "mixed", "reckless", "rush", "two-way-stop", "two-way-stop-dense")
"""The shipped scenarios: the all-way stop's easiest first, then the two-way stop's."""


@dataclass(frozen=True)
class PackagedFiles:
    """One kind of file the package ships in a folder of its own, named by its path in that folder
    without the suffix (`suite`, `rush`, `options/Stop`).

    A name may also carry the suffix and the folder as a checkout spells it (`prefixes`): `suite`,
    `suite.json` and `configs/suite.json` are one graph. `resolve` looks a name up among the packaged
    files first, then reads it as a path (`./suite.json` is always the file in the current folder).
    """

    what: str
    """The kind, as messages call it ("graph"); its plural adds an s."""
    folder: Path
    suffix: str
    prefixes: tuple[str, ...]
    """How a checkout spells the folder before a name (`configs/`), longest first."""
    nested: bool = False
    """Names may lie in subfolders (`suite/options/Stop`)."""
    first: tuple[str, ...] = ()
    """Names listed before the others (the rest in alphabetical order)."""
    error: type[UnknownPackagedNameError] = UnknownPackagedNameError

    def names(self) -> tuple[str, ...]:
        """The packaged names, `first` ones first."""
        pattern = f"**/*{self.suffix}" if self.nested else f"*{self.suffix}"
        files = self.folder.glob(pattern)
        found = sorted(p.relative_to(self.folder).as_posix().removesuffix(self.suffix) for p in files)
        return (*(n for n in self.first if n in found), *(n for n in found if n not in self.first))

    def packaged(self, name: str | Path) -> Path | None:
        """The packaged file `name` names (with or without its suffix and folder prefix), or None."""
        bare = self._bare(str(name))
        return self.folder / f"{bare}{self.suffix}" if bare in self.names() else None

    def resolve(self, name: str | Path) -> Path:
        """The file `name` means: a packaged one, else the file at that path.

        Raises:
            UnknownPackagedNameError (the kind's `error`): neither; the message lists the packaged
                names, with the close match, and tells a folder from a missing file.
        """
        packaged = self.packaged(name)
        if packaged is not None:
            return packaged
        path = Path(name)
        if path.is_file():
            return path
        names = self.names()
        listed = (
            f"Packaged {self.what}s: {', '.join(names)}; give one of them by name, or the path of a {self.what} file."
        )
        text = str(name)
        if path.is_dir():
            raise self.error(f"{self.what.capitalize()} {text!r} is a folder, not a {self.what} file. {listed}")
        hint = did_you_mean(self._bare(text), names)
        if _looks_like_path(text, self.suffix):
            raise self.error(f"{self.what.capitalize()} file {text!r} does not exist.{hint} {listed}")
        raise self.error(
            f"Unknown {self.what} {text!r}: no packaged {self.what} and no file of that name.{hint} {listed}"
        )

    def _bare(self, text: str) -> str:
        """`text` without its folder prefix and suffix: what to compare with the names."""
        text = text.replace("\\", "/")
        prefix = next((p for p in self.prefixes if text.startswith(p)), "")
        return text.removeprefix(prefix).removesuffix(self.suffix)


def _looks_like_path(text: str, suffix: str) -> bool:
    return text.endswith(suffix) or any(sep in text for sep in ("/", "\\"))


GRAPHS = PackagedFiles("graph", CONFIGS_DIR, ".json", ("configs/",), first=("default", "suite", "manual"))
"""The shipped options graphs (`default`, `suite`, `manual`)."""
SCENARIOS = PackagedFiles(
    "scenario",
    SCENARIOS_DIR,
    ".json",
    ("configs/scenarios/", "scenarios/"),
    first=SCENARIO_NAMES,
    error=UnknownScenarioError,
)
"""The shipped scenarios (`paper`, `dense`, ...)."""
MODELS = PackagedFiles("model", MODELS_DIR, ".zip", ("models/",), nested=True)
"""The shipped policies (`options/Stop`, `high_level`, `suite/options/Stop`, ...)."""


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
