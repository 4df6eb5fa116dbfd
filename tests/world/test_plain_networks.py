"""The development networks of city features (`world.plain_networks`), built by the wheel's netconvert:
each has its junction of the type it names, with the feature it stands for, and the same bytes again."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
import sumolib

from wisemove_sumo.errors import ConfigError
from wisemove_sumo.world.plain_networks import SET, SLOW, build

JUNCTIONS = {
    "bent": "C",
    "divided": "cluster_N_S",
    "divided2": "cluster_NE_NW_SE_SW",
    "side_street": "C",
    "side_street_wide": "C",
    "kinked": "C",
}


@pytest.fixture(scope="module")
def built(tmp_path_factory) -> dict[str, Path]:
    folder = tmp_path_factory.mktemp("plain")
    return {name: build(name, folder) for name in SET}


@pytest.mark.parametrize("name", list(SET))
def test_each_network_has_its_junction_of_its_type(built, name):
    layout, junction_type, extra = SET[name]
    net = sumolib.net.readNet(str(built[name]), withPrograms=True)
    assert net.getNode(JUNCTIONS[layout]).getType() == junction_type
    if "actuated" in extra:
        assert net.getTLS(JUNCTIONS[layout]).getPrograms()["0"].getType() == "actuated"


def test_the_bent_arms_bend_and_are_slow_the_divided_crossings_are_joined(built):
    bent = sumolib.net.readNet(str(built["bent-priority"]))
    shape = bent.getEdge("in0").getShape()
    assert len(shape) > 5 and abs(shape[0][1] - shape[-1][1]) > 20.0  # the far end lies well to the side
    assert bent.getEdge("in0").getSpeed() == pytest.approx(SLOW)
    divided = sumolib.net.readNet(str(built["divided2-priority"]))
    assert {"NE", "NW", "SE", "SW"}.isdisjoint(n.getID() for n in divided.getNodes())


def test_the_same_name_gives_the_same_bytes_and_an_unknown_one_is_an_error(built, tmp_path):
    assert build("divided-priority", tmp_path).read_bytes() == built["divided-priority"].read_bytes()
    with pytest.raises(ConfigError, match="there are bent-priority"):
        build("nope", tmp_path)


def test_the_script_writes_the_named_networks_and_refuses_an_unknown_one(tmp_path):
    script = Path(__file__).parents[2] / "scripts" / "plain_networks.py"
    done = subprocess.run([sys.executable, str(script), str(tmp_path), "side-street"], capture_output=True, text=True)
    assert done.returncode == 0 and (tmp_path / "side-street.net.xml").exists()
    refused = subprocess.run([sys.executable, str(script), str(tmp_path), "nope"], capture_output=True, text=True)
    assert refused.returncode == 2 and "no plain network nope" in refused.stderr
