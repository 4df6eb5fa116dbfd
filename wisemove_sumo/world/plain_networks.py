"""Junctions that city streets have and the generated grids and the training suite do not, built by
the wheel's netconvert from plain node and edge files: arms that bend on their last 100 m of a
30 km/h road (the grids' and the suite's arms are straight, their limit the paper's 40 km/h), and
divided roads, whose carriageways cross another road at nodes a few metres apart that netconvert
joins into one junction (`--junctions.join`, as it does with OpenStreetMap's divided roads).

They are development networks: the tests drive them, and `scripts/plain_networks.py` writes the
whole set (`SET`) for `reproduce junctions --networks` (docs/junctions.md). `build(name, folder)`
writes `<name>.net.xml` there, the same bytes for the same name (netconvert's dated header is
replaced by one naming the network).
"""

from __future__ import annotations

import math
from pathlib import Path

from wisemove_sumo.errors import ConfigError
from wisemove_sumo.world.network_build import run_netconvert

BEND = 30.0
"""How far each bending arm's far end lies to the side of its straight line [m] (the offset grows
with the square of the distance from the junction)."""
SLOW = 8.33
"""Speed limit of the bending crossings' lanes [m/s]: 30 km/h, below the 11.11 m/s of the paper."""
ARM = 120.0
"""Length of a bending arm along its straight line [m]."""
FAST = 13.89
"""Speed limit of the divided roads' lanes [m/s]: 50 km/h, a city's main road."""
GAP = 7.0
"""Half the distance between a divided road's carriageways [m]: netconvert joins crossings 14 m
apart into one junction (`JOIN_DISTANCE`)."""
FAR = 150.0
"""Distance from a divided crossing's centre to its arms' far ends [m]."""
JOIN_DISTANCE = 20.0
"""netconvert's `--junctions.join-dist` for the divided crossings [m]."""
KINK = 20.0
"""The kinked arm's bend at its one vertex [deg]."""
KINK_AT = 45.0
"""How far before the kinked crossing's centre its arm bends [m]."""
BASE_OPTIONS = ("--no-turnarounds", "true", "--offset.disable-normalization", "true")

SET = {
    "bent-priority": ("bent", "priority", ()),
    "bent-right_before_left": ("bent", "right_before_left", ()),
    "bent-traffic_light": ("bent", "traffic_light", ()),
    "divided-priority": ("divided", "priority", ()),
    "divided-traffic_light": ("divided", "traffic_light", ()),
    "divided2-priority": ("divided2", "priority", ()),
    "divided2-traffic_light": ("divided2", "traffic_light", ()),
    "divided2-traffic_light-actuated": ("divided2", "traffic_light", ("--tls.default-type", "actuated")),
    "side-street": ("side_street", "priority", ()),
    "side-street-wide": ("side_street_wide", "priority", ()),
    "kinked-priority": ("kinked", "priority", ()),
}
"""Every network by name: (layout, junction type, extra netconvert options). `bent`: a four-arm
junction `C` whose one-lane arms `in<i>`/`out<i>` (i = 0..3 counter-clockwise from east) bend;
`divided`: an east-west divided road (carriageways of two lanes: `east_in`/`east_out` at
y = -GAP, `west_in`/`west_out` at y = +GAP) crossing a two-way road of one lane each way
(`north_in`, `north_out`, `south_in`, `south_out`), joined into `cluster_N_S`; `divided2`: two
divided roads crossing (two lanes each carriageway), four nodes joined into
`cluster_NE_NW_SE_SW`; `side_street`: a priority junction `C` whose west approach is two edges,
`up` (200 m) and `in` (40 m), joined at the right-before-left node `M` where a side street
(`side_in`, `side_out`) comes in (a vehicle on `up` must be able to stop before `M` for SUMO to
insert it there), its other arms `n_in`/`n_out`, `e_in`/`e_out`, `s_in`/`s_out` 150 m long;
`side_street_wide`: the same with `up` two lanes wide (its lane 0 runs on into `in`'s one lane);
`kinked`: a priority crossing `C` of one-lane arms whose west arm, one-way (`in`), bends by KINK at
one vertex KINK_AT before the junction, as OpenStreetMap's polylines do (the others `n_*`, `e_*`,
`s_*` straight, two-way)."""


def build(name: str, folder: Path) -> Path:
    """Writes the network `name` of SET (its plain files and `<name>.net.xml`) into `folder`.

    Raises:
        ConfigError: `name` is not in SET (the message lists them).
    """
    if name not in SET:
        raise ConfigError(f"No plain network {name!r}; there are {', '.join(SET)}.")
    layout, junction_type, extra = SET[name]
    layouts = {
        "bent": _bent, "divided": _divided, "divided2": _divided_twice, "side_street": _side_street, "kinked": _kinked,
        "side_street_wide": lambda kind: _side_street(kind, up_lanes=2),
    }  # fmt: skip
    nodes, edges = layouts[layout](junction_type)
    (folder / f"{name}.nod.xml").write_text("<nodes>\n" + "\n".join(nodes) + "\n</nodes>\n")
    (folder / f"{name}.edg.xml").write_text("<edges>\n" + "\n".join(edges) + "\n</edges>\n")
    options = ["-n", f"{name}.nod.xml", "-e", f"{name}.edg.xml", *BASE_OPTIONS, *extra]
    if layout.startswith("divided"):
        options += ["--junctions.join", "true", "--junctions.join-dist", str(JOIN_DISTANCE)]
    return run_netconvert(options, folder / f"{name}.net.xml", folder, f"<!-- plain network {name} -->", name)


def _node(node: str, x: float, y: float, kind: str) -> str:
    return f'<node id="{node}" x="{x}" y="{y}" type="{kind}"/>'


def _edge(edge: str, start: str, end: str, lanes: int, speed: float, shape: str = "") -> str:
    drawn = f' shape="{shape}"' if shape else ""
    return f'<edge id="{edge}" from="{start}" to="{end}" numLanes="{lanes}" speed="{speed}"{drawn}/>'


def arm_points(angle: float) -> list[tuple[float, float]]:
    """A bending arm's centre line from 6 m off the junction's centre to its far end, every 10 m."""
    dx, dy = math.cos(math.radians(angle)), math.sin(math.radians(angle))
    points = []
    for t in range(0, int(ARM) + 1, 10):
        side = BEND * (t / 100.0) ** 2
        points.append((dx * (6 + t) - dy * side, dy * (6 + t) + dx * side))
    return points


def _bent(junction_type: str) -> tuple[list[str], list[str]]:
    nodes, edges = [_node("C", 0, 0, junction_type)], []
    for i, angle in enumerate((0, 90, 180, 270)):
        points = arm_points(angle)
        far, inner = points[-1], points[1:-1]
        nodes.append(_node(f"A{i}", round(far[0], 2), round(far[1], 2), "dead_end"))
        shape_in = " ".join(f"{x:.2f},{y:.2f}" for x, y in [far, *reversed(inner), (0.0, 0.0)])
        shape_out = " ".join(f"{x:.2f},{y:.2f}" for x, y in [(0.0, 0.0), *inner, far])
        edges.append(_edge(f"in{i}", f"A{i}", "C", 1, SLOW, shape_in))
        edges.append(_edge(f"out{i}", "C", f"A{i}", 1, SLOW, shape_out))
    return nodes, edges


def _divided(junction_type: str) -> tuple[list[str], list[str]]:
    nodes = [_node("N", 0, GAP, junction_type), _node("S", 0, -GAP, junction_type)]
    ends = {"We": (-FAR, -GAP), "Ee": (FAR, -GAP), "Ew": (FAR, GAP), "Ww": (-FAR, GAP), "Sd": (0, -FAR), "Nd": (0, FAR)}
    nodes += [_node(n, x, y, "dead_end") for n, (x, y) in ends.items()]
    spans = {
        "east_in": ("We", "S", 2), "east_out": ("S", "Ee", 2), "west_in": ("Ew", "N", 2), "west_out": ("N", "Ww", 2),
        "north_in": ("Sd", "S", 1), "north_mid": ("S", "N", 1), "north_out": ("N", "Nd", 1),
        "south_in": ("Nd", "N", 1), "south_mid": ("N", "S", 1), "south_out": ("S", "Sd", 1),
    }  # fmt: skip
    return nodes, [_edge(e, a, b, k, FAST) for e, (a, b, k) in spans.items()]


def _divided_twice(junction_type: str) -> tuple[list[str], list[str]]:
    corners = {"NE": (GAP, GAP), "NW": (-GAP, GAP), "SE": (GAP, -GAP), "SW": (-GAP, -GAP)}
    nodes = [_node(n, x, y, junction_type) for n, (x, y) in corners.items()]
    ends = {
        "We": (-FAR, -GAP), "Ee": (FAR, -GAP), "Ew": (FAR, GAP), "Ww": (-FAR, GAP),
        "Sn": (GAP, -FAR), "Nn": (GAP, FAR), "Ns": (-GAP, FAR), "Ss": (-GAP, -FAR),
    }  # fmt: skip
    nodes += [_node(n, x, y, "dead_end") for n, (x, y) in ends.items()]
    spans = {
        "east_in": ("We", "SW"), "east_mid": ("SW", "SE"), "east_out": ("SE", "Ee"),
        "west_in": ("Ew", "NE"), "west_mid": ("NE", "NW"), "west_out": ("NW", "Ww"),
        "north_in": ("Sn", "SE"), "north_mid": ("SE", "NE"), "north_out": ("NE", "Nn"),
        "south_in": ("Ns", "NW"), "south_mid": ("NW", "SW"), "south_out": ("SW", "Ss"),
    }  # fmt: skip
    return nodes, [_edge(e, a, b, 2, FAST) for e, (a, b) in spans.items()]


def _side_street(junction_type: str, up_lanes: int = 1) -> tuple[list[str], list[str]]:
    nodes = [_node("C", 0, 0, junction_type), _node("M", -40, 0, "right_before_left")]
    ends = {"W": (-240, 0), "Sd": (-40, -150), "N": (0, 150), "E": (150, 0), "S": (0, -150)}
    nodes += [_node(n, x, y, "dead_end") for n, (x, y) in ends.items()]
    spans = [("up", "W", "M"), ("in", "M", "C"), ("w_out", "C", "M"), ("w_up_out", "M", "W")]
    spans += [("side_in", "Sd", "M"), ("side_out", "M", "Sd")]
    spans += [(f"{arm}_in", end, "C") for arm, end in (("n", "N"), ("e", "E"), ("s", "S"))]
    spans += [(f"{arm}_out", "C", end) for arm, end in (("n", "N"), ("e", "E"), ("s", "S"))]
    return nodes, [_edge(e, a, b, up_lanes if e == "up" else 1, FAST) for e, a, b in spans]


def _kinked(junction_type: str) -> tuple[list[str], list[str]]:
    bend = math.radians(KINK)
    vx, vy = -KINK_AT, 0.0
    far = (vx - 150.0 * math.cos(bend), vy - 150.0 * math.sin(bend))
    nodes = [_node("C", 0, 0, junction_type), _node("W", round(far[0], 2), round(far[1], 2), "dead_end")]
    ends = {"N": (0, 150), "E": (150, 0), "S": (0, -150)}
    nodes += [_node(n, x, y, "dead_end") for n, (x, y) in ends.items()]
    kink = f"{vx:.2f},{vy:.2f}"
    edges = [_edge("in", "W", "C", 1, FAST, f"{far[0]:.2f},{far[1]:.2f} {kink} 0.00,0.00")]  # one-way
    edges += [_edge(f"{arm}_in", end, "C", 1, FAST) for arm, end in (("n", "N"), ("e", "E"), ("s", "S"))]
    edges += [_edge(f"{arm}_out", "C", end, 1, FAST) for arm, end in (("n", "N"), ("e", "E"), ("s", "S"))]
    return nodes, edges
