"""Networks made by the wheel's netgenerate, once per test session: junctions of every shape the
general world must read (grids with traffic lights, five-arm spiders with curved turns)."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import pytest
import sumo

from wisemove_sumo.resources import sumo_binary

GENERATED = {
    "grid-tls": ["--grid", "--grid.number", "3", "--grid.length", "120", "-L", "2", "--tls.guess"],
    "grid-priority": ["--grid", "--grid.number", "3", "--grid.length", "120", "-L", "2"],
    "grid-one-lane": ["--grid", "--grid.number", "3", "--grid.length", "120", "-L", "1"],
    "grid-allway": [
        "--grid", "--grid.number", "3", "--grid.length", "120", "-L", "2", "--default-junction-type", "allway_stop",
    ],
    "grid-allway-slow": [
        "--grid", "--grid.number", "3", "--grid.length", "120", "-L", "2", "--default-junction-type", "allway_stop",
        "--default.speed", "8.0",
    ],
    "grid-two-way-stop": [
        "--grid", "--grid.number", "3", "--grid.length", "120", "-L", "2", "--default-junction-type", "priority_stop",
    ],
    "grid-sidewalks": ["--grid", "--grid.number", "3", "--grid.length", "120", "-L", "2", "--sidewalks.guess", "true"],
    "spider-allway": [
        "--spider", "--spider.arm-number", "5", "--spider.omit-center", "-L", "2",
        "--default-junction-type", "allway_stop",
    ],
    "spider-centre": ["--spider", "--spider.arm-number", "5", "-L", "2"],
    "spider-right-before-left": [
        "--spider", "--spider.arm-number", "5", "--spider.omit-center",
        "--default-junction-type", "right_before_left",
    ],
}  # fmt: skip
"""netgenerate's options for each generated network, by name."""


@pytest.fixture(scope="session")
def generated_nets(tmp_path_factory) -> dict[str, Path]:
    """name -> path of each network of GENERATED, built in a session tmp folder."""
    folder = tmp_path_factory.mktemp("generated")
    nets = {}
    for name, options in GENERATED.items():
        path = folder / f"{name}.net.xml"
        command = [sumo_binary("netgenerate"), *options, "--seed", "1", "--output-file", str(path)]
        env = dict(os.environ, SUMO_HOME=sumo.SUMO_HOME)
        subprocess.run(command, env=env, check=True, capture_output=True, timeout=120)
        nets[name] = path
    return nets


@pytest.fixture()
def own_cache(tmp_path, monkeypatch):
    """The test builds its networks and cut-outs into a cache folder of its own (modules that cut
    out or build junctions use it for every test: `pytestmark = pytest.mark.usefixtures("own_cache")`)."""
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
