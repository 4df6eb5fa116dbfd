"""Cut-outs of generated networks keep their junction's logic, shape and coordinates, load in SUMO,
and are built once: cached by content, junction, lengths and SUMO version."""

from __future__ import annotations

import gzip
import itertools
import math
import os
import shutil
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
import sumo

from wisemove_sumo.errors import CutoutError, NetworkFileError
from wisemove_sumo.resources import cache_dir, sumo_binary
from wisemove_sumo.world.cutout import cut_out, cutout_path

pytestmark = pytest.mark.usefixtures("own_cache")


def stretch(shape: str, length: float, from_end: bool) -> list[tuple[float, float]]:
    """The first (or last) `length` metres of a lane's shape."""
    points = [tuple(map(float, p.split(","))) for p in shape.split()]
    if from_end:
        points = points[::-1]
    kept, left = [points[0]], length
    for (ax, ay), (bx, by) in itertools.pairwise(points):
        step = math.hypot(bx - ax, by - ay)
        if step >= left:
            kept.append((ax + (bx - ax) * left / step, ay + (by - ay) * left / step))
            break
        kept.append((bx, by))
        left -= step
    return kept


def junction_record(net_file: Path, junction: str, upstream: float, downstream: float) -> dict:
    """What defines a junction's behaviour, read from the net file: its type, shape, lanes, request
    table, the connections through it, their internal lanes' shapes, the approaches' last `upstream`
    and the exits' first `downstream` metres, and its traffic light's program."""
    root = ET.parse(net_file).getroot()
    node = next(j for j in root.iter("junction") if j.get("id") == junction)
    incoming = {lane.rsplit("_", 1)[0] for lane in node.get("incLanes").split()}
    keys = ("from", "to", "fromLane", "toLane", "via", "dir", "state", "tl", "linkIndex")
    connections = sorted(tuple(c.get(k) for k in keys) for c in root.iter("connection") if c.get("from") in incoming)
    lights = {c[7] for c in connections if c[7]}
    lanes = {lane.get("id"): lane.get("shape") for lane in root.iter("lane")}
    return {
        "node": tuple(node.get(k) for k in ("type", "x", "y", "shape", "incLanes", "intLanes")),
        "requests": [tuple(sorted(r.attrib.items())) for r in node.iter("request")],
        "connections": connections,
        "internal": {lane: lanes[lane] for lane in node.get("intLanes").split()},
        "approaches": {lane: stretch(lanes[lane], upstream, True) for lane in node.get("incLanes").split()},
        "exits": {f"{c[1]}_{c[3]}": stretch(lanes[f"{c[1]}_{c[3]}"], downstream, False) for c in connections},
        "programs": [
            (tl.get("id"), tl.get("type"), [tuple(sorted(p.attrib.items())) for p in tl.iter("phase")])
            for tl in root.iter("tlLogic")
            if tl.get("id") in lights
        ],
    }


def assert_same_junction(cut: Path, source: Path, junction: str, upstream: float, downstream: float) -> None:
    """The same junction record, the lanes' stretches to 1 cm: a lane whose far end was redrawn at the cut
    turns by the rounding of the net file's 0.01 m coordinates (measured: 2 mm at 80 m)."""
    mine, theirs = (
        junction_record(cut, junction, upstream, downstream),
        junction_record(source, junction, upstream, downstream),
    )
    for key in ("approaches", "exits"):
        lanes = mine.pop(key)
        assert lanes.keys() == theirs[key].keys()
        for lane, points in lanes.items():
            assert len(points) == len(theirs[key][lane])
            assert max(math.dist(a, b) for a, b in zip(points, theirs[key][lane], strict=True)) < 0.01, lane
        del theirs[key]
    assert mine == theirs


def loads_in_sumo(net_file: Path) -> subprocess.CompletedProcess:
    env = dict(os.environ, SUMO_HOME=sumo.SUMO_HOME)
    command = [sumo_binary("sumo"), "-n", str(net_file), "--end", "1", "--no-step-log", "true"]
    return subprocess.run(command, env=env, capture_output=True, text=True, timeout=120)


CASES = [
    ("grid-tls", "B1"),  # traffic light, left turns through internal junctions
    ("grid-tls", "A1"),  # a traffic light at the grid's edge
    ("grid-priority", "B1"),
    ("grid-sidewalks", "B1"),  # walking areas and crossings
    ("spider-allway", "B1"),  # non-convex shape, curved turns
    ("spider-centre", "A1"),  # five arms
    ("spider-right-before-left", "C2"),
]


@pytest.mark.parametrize("name, junction", CASES)
def test_the_cutout_keeps_the_junctions_logic_and_coordinates_and_loads(generated_nets, name, junction):
    source = generated_nets[name]
    cut = cut_out(source, junction, upstream=150.0, downstream=80.0)
    assert cut.parent == cache_dir() / "cutouts" and cut == cutout_path(source, junction, 150.0, 80.0)
    assert_same_junction(cut, source, junction, 150.0, 80.0)
    if name.startswith("spider"):  # the 3 x 3 grids lie within 150 m of their junctions all but whole
        assert len(list(ET.parse(cut).getroot().iter("edge"))) < len(list(ET.parse(source).getroot().iter("edge")))
    result = loads_in_sumo(cut)
    assert result.returncode == 0, result.stderr


def test_a_cutout_is_built_once_and_keyed_by_content_junction_and_lengths(generated_nets, tmp_path):
    source = generated_nets["grid-tls"]
    first = cut_out(source, "B1", upstream=150.0)
    first.write_text(first.read_text() + "<!-- marker -->\n")  # a rebuild would drop it
    assert cut_out(source, "B1", upstream=150.0) == first and first.read_text().endswith("<!-- marker -->\n")
    assert cut_out(source, "B1", upstream=250.0) != first
    assert cutout_path(source, "C1", 150.0, 100.0) != first
    zipped = tmp_path / "grid.net.xml.gz"
    with gzip.open(zipped, "wb") as stream:
        stream.write(source.read_bytes())
    assert cutout_path(zipped, "B1", 150.0, 100.0) == first  # the same content
    copy = tmp_path / "changed.net.xml"
    shutil.copy(source, copy)
    copy.write_text(copy.read_text().replace('speed="13.89"', 'speed="13.90"', 1))
    assert cutout_path(copy, "B1", 150.0, 100.0) != first


def test_a_gzipped_network_is_cut_too(generated_nets, tmp_path):
    zipped = tmp_path / "spider.net.xml.gz"
    with gzip.open(zipped, "wb") as stream:
        stream.write(generated_nets["spider-allway"].read_bytes())
    cut = cut_out(zipped, "B2", upstream=120.0)
    assert junction_record(cut, "B2", 120.0, 100.0) == junction_record(
        generated_nets["spider-allway"], "B2", 120.0, 100.0
    )


def test_bad_inputs_are_clear_errors(generated_nets, tmp_path):
    with pytest.raises(NetworkFileError, match="does not exist"):
        cut_out(tmp_path / "none.net.xml", "B1")
    with pytest.raises(CutoutError, match=r"Junction 'B11' is not in the network. Did you mean 'B1'\?"):
        cut_out(generated_nets["grid-tls"], "B11")
    with pytest.raises(CutoutError, match=r"upstream length must be > 0 m, got -5"):
        cut_out(generated_nets["grid-tls"], "B1", upstream=-5)
