"""Small generated networks (netgenerate of the eclipse-sumo wheel), built once per test session, and
a helper that places SUMO vehicles by API on one of them."""

from __future__ import annotations

import subprocess
from collections.abc import Callable
from pathlib import Path

import libsumo
import pytest

from wisemove_sumo.resources import sumo_binary
from wisemove_sumo.world.config import WorldConfig
from wisemove_sumo.world.junctions.logic import Junction, Link
from wisemove_sumo.world.junctions.network import read_junctions
from wisemove_sumo.world.junctions.registry import RULES
from wisemove_sumo.world.session import SumoSession

CENTRE = "B1"
"""The 3 x 3 grid's centre junction, the one with four arms."""
ROUTES = """<routes>
    <vType id="car" vClass="passenger" length="5" width="1.8" minGap="2.5" accel="2.6" decel="4.5"
           sigma="0" speedFactor="1" speedDev="0"/>
</routes>
"""


def netgenerate(output: Path, *options: str) -> Path:
    subprocess.run([sumo_binary("netgenerate"), *options, "-o", str(output)], check=True, capture_output=True)
    return output


@pytest.fixture(scope="session")
def nets(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """Three-by-three grids of one-lane roads (120 m), one per junction type, without turnarounds;
    a spider whose centre is `unregulated`; a grid of actuated traffic lights, one without internal
    lanes, one with sidewalks and pedestrian crossings; a random network of two-lane roads."""
    folder = tmp_path_factory.mktemp("junction-nets")
    grid = ("--grid", "--grid.number", "3", "--grid.length", "120", "--no-turnarounds")
    out = {t: netgenerate(folder / f"{t}.net.xml", *grid, "--default-junction-type", t) for t in RULES}
    out["spider"] = netgenerate(folder / "spider.net.xml", "--spider", "--spider.arm-number", "5")
    out["no-internal"] = netgenerate(folder / "no-internal.net.xml", *grid, "--no-internal-links")
    lights = ("--default-junction-type", "traffic_light", "--tls.default-type", "actuated")
    out["actuated"] = netgenerate(folder / "actuated.net.xml", *grid, *lights)
    walks = ("--sidewalks.guess", "--crossings.guess")
    out["crossings"] = netgenerate(folder / "crossings.net.xml", *grid, *walks, "--default-junction-type", "priority")
    random = ("--rand", "--rand.iterations", "40", "--seed", "7", "-L", "2")
    out["random"] = netgenerate(folder / "random.net.xml", *random)
    (folder / "cars.rou.xml").write_text(ROUTES)
    out["routes"] = folder / "cars.rou.xml"
    return out


class Placer:
    """One generated network live in SUMO, its centre junction, and vehicles placed on its links."""

    def __init__(self, net: Path, routes: Path) -> None:
        self.junction: Junction = read_junctions(net)[CENTRE]
        extra = {self.route(k): (k.from_edge, k.to_edge) for k in self.junction.links}
        self.session = SumoSession.join(WorldConfig(net_file=net, route_file=routes), extra)
        self.session.go_live()
        self.session.reset()

    @staticmethod
    def route(link: Link) -> str:
        return f"{link.from_edge}>{link.to_edge}"

    def add(self, vid: str, link: Link, distance: float, speed: float = 0.0, hold: bool = False) -> None:
        """Inserts `vid` on the link's incoming lane, `distance` before its stop line at `speed`; with
        `hold` it is kept standing (setSpeed 0), so its waiting clock runs."""
        position = libsumo.lane.getLength(link.from_lane) - distance
        lane = link.from_lane.rsplit("_", 1)[1]
        libsumo.vehicle.add(
            vid, self.route(link), typeID="car", departLane=lane, departPos=f"{position}", departSpeed=f"{speed}"
        )
        if hold:
            libsumo.vehicle.setSpeed(vid, 0.0)

    def step(self, n: int = 1) -> None:
        for _ in range(n):
            libsumo.simulationStep()

    def close(self) -> None:
        self.session.reset()
        self.session.leave(self)  # type: ignore[arg-type]


@pytest.fixture
def place(nets: dict[str, Path]) -> Callable[[str], Placer]:
    """`place(junction_type)`: that type's grid live in SUMO, empty; left empty again afterwards."""
    made: list[Placer] = []

    def start(junction_type: str) -> Placer:
        placer = Placer(nets[junction_type], nets["routes"])
        made.append(placer)
        return placer

    yield start
    for placer in made:
        placer.close()
