"""Junctions that city streets have and the generated grids and the junction suite do not, built by
the wheel's netconvert from plain files: arms that bend on their last 100 m of a 30 km/h road
(the grids' and the suite's arms are straight, their limit the paper's 40 km/h), and a divided
road's two carriageways crossing another road, joined into one junction (`--junctions.join`)."""

from __future__ import annotations

import math
from pathlib import Path

from wisemove_sumo.world.network_build import run_netconvert

BEND = 30.0
"""How far each arm's far end lies to the side of its straight line [m] (the bend grows with the
square of the distance from the junction)."""
SPEED = 8.33
"""Every lane's speed limit [m/s]: 30 km/h, below the 11.11 m/s the options' cruising speed was set for."""
ARM = 120.0
"""Length of each arm along its straight line [m]."""


def arm_points(angle: float) -> list[tuple[float, float]]:
    """The arm's centre line from 6 m off the junction's centre to its far end, every 10 m."""
    dx, dy = math.cos(math.radians(angle)), math.sin(math.radians(angle))
    points = []
    for t in range(0, int(ARM) + 1, 10):
        side = BEND * (t / 100.0) ** 2
        points.append((dx * (6 + t) - dy * side, dy * (6 + t) + dx * side))
    return points


def build_bent_crossing(folder: Path, junction_type: str) -> Path:
    """The network `bent-<type>.net.xml` in `folder`: junction `C`, arms `in<i>` / `out<i>` (i = 0..3
    counter-clockwise from east), one lane each way."""
    nodes = [f'<node id="C" x="0" y="0" type="{junction_type}"/>']
    edges = []
    for i, angle in enumerate((0, 90, 180, 270)):
        points = arm_points(angle)
        far = points[-1]
        nodes.append(f'<node id="A{i}" x="{far[0]:.2f}" y="{far[1]:.2f}" type="dead_end"/>')
        inner = points[1:-1]
        shape_in = " ".join(f"{x:.2f},{y:.2f}" for x, y in [far, *reversed(inner), (0.0, 0.0)])
        shape_out = " ".join(f"{x:.2f},{y:.2f}" for x, y in [(0.0, 0.0), *inner, far])
        edges.append(f'<edge id="in{i}" from="A{i}" to="C" numLanes="1" speed="{SPEED}" shape="{shape_in}"/>')
        edges.append(f'<edge id="out{i}" from="C" to="A{i}" numLanes="1" speed="{SPEED}" shape="{shape_out}"/>')
    name = f"bent-{junction_type}"
    (folder / f"{name}.nod.xml").write_text("<nodes>\n" + "\n".join(nodes) + "\n</nodes>\n")
    (folder / f"{name}.edg.xml").write_text("<edges>\n" + "\n".join(edges) + "\n</edges>\n")
    options = ["-n", f"{name}.nod.xml", "-e", f"{name}.edg.xml", "--no-turnarounds", "true"]
    options += ["--offset.disable-normalization", "true"]
    return run_netconvert(options, folder / f"{name}.net.xml", folder, f"<!-- {name} -->", name)


GAP = 7.0
"""Half the distance between the divided road's carriageways [m]: netconvert joins their two
crossings (14 m apart) into one junction, as OpenStreetMap's divided roads give."""


def build_divided_crossing(folder: Path, junction_type: str) -> Path:
    """The network `divided-<type>.net.xml` in `folder`: an east-west divided road (carriageways
    `east_in`/`east_out` at y = -GAP, `west_in`/`west_out` at y = +GAP, two lanes each) crossing a
    two-way north-south road of one lane each way (`north_in`, `north_out`, `south_in`,
    `south_out`); the two crossings joined into the junction `cluster_N_S`."""
    far = 150.0
    nodes = [
        f'<node id="N" x="0" y="{GAP}" type="{junction_type}"/>',
        f'<node id="S" x="0" y="{-GAP}" type="{junction_type}"/>',
    ]
    for node, x, y in (
        ("We", -far, -GAP),
        ("Ee", far, -GAP),
        ("Ew", far, GAP),
        ("Ww", -far, GAP),
        ("Sd", 0, -far),
        ("Nd", 0, far),
    ):
        nodes.append(f'<node id="{node}" x="{x}" y="{y}" type="dead_end"/>')
    edges = []
    for edge, a, b, lanes in (
        ("east_in", "We", "S", 2), ("east_out", "S", "Ee", 2), ("west_in", "Ew", "N", 2), ("west_out", "N", "Ww", 2),
        ("north_in", "Sd", "S", 1), ("north_mid", "S", "N", 1), ("north_out", "N", "Nd", 1),
        ("south_in", "Nd", "N", 1), ("south_mid", "N", "S", 1), ("south_out", "S", "Sd", 1),
    ):  # fmt: skip
        edges.append(f'<edge id="{edge}" from="{a}" to="{b}" numLanes="{lanes}" speed="13.89"/>')
    name = f"divided-{junction_type}"
    (folder / f"{name}.nod.xml").write_text("<nodes>\n" + "\n".join(nodes) + "\n</nodes>\n")
    (folder / f"{name}.edg.xml").write_text("<edges>\n" + "\n".join(edges) + "\n</edges>\n")
    options = ["-n", f"{name}.nod.xml", "-e", f"{name}.edg.xml", "--no-turnarounds", "true"]
    options += ["--offset.disable-normalization", "true", "--junctions.join", "true", "--junctions.join-dist", "20"]
    return run_netconvert(options, folder / f"{name}.net.xml", folder, f"<!-- {name} -->", name)


def build_side_street_approach(folder: Path) -> Path:
    """The network `side-street.net.xml` in `folder`: a priority junction `C` whose west approach is
    two edges, `up` (200 m) and `in` (40 m), joined at the right-before-left node `M` where a side
    street (`side_in`, `side_out`) comes in: a vehicle on `up` must be able to stop before `M` for
    SUMO to insert it there. The other arms (`n_in`/`n_out`, `e_in`/`e_out`, `s_in`/`s_out`) are 150 m long."""
    nodes = [
        '<node id="C" x="0" y="0" type="priority"/>',
        '<node id="M" x="-40" y="0" type="right_before_left"/>',
    ]
    ends = {"W": (-240, 0), "Sd": (-40, -150), "N": (0, 150), "E": (150, 0), "S": (0, -150)}
    nodes += [f'<node id="{n}" x="{x}" y="{y}" type="dead_end"/>' for n, (x, y) in ends.items()]
    edges = [("up", "W", "M"), ("in", "M", "C"), ("w_out", "C", "M"), ("w_up_out", "M", "W")]
    edges += [("side_in", "Sd", "M"), ("side_out", "M", "Sd")]
    edges += [(f"{arm}_in", end, "C") for arm, end in (("n", "N"), ("e", "E"), ("s", "S"))]
    edges += [(f"{arm}_out", "C", end) for arm, end in (("n", "N"), ("e", "E"), ("s", "S"))]
    lines = [f'<edge id="{e}" from="{a}" to="{b}" numLanes="1" speed="13.89"/>' for e, a, b in edges]
    (folder / "side.nod.xml").write_text("<nodes>\n" + "\n".join(nodes) + "\n</nodes>\n")
    (folder / "side.edg.xml").write_text("<edges>\n" + "\n".join(lines) + "\n</edges>\n")
    options = ["-n", "side.nod.xml", "-e", "side.edg.xml", "--no-turnarounds", "true"]
    options += ["--offset.disable-normalization", "true"]
    return run_netconvert(options, folder / "side-street.net.xml", folder, "<!-- side-street -->", "side-street")
