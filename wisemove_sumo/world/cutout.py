"""One junction and its approaches cut out of any SUMO network, built once and cached.

The world simulates one junction; a city network would cost SUMO (and sumolib's reading) far more
than that junction needs. `cut_out` keeps every edge of the junction, and of each junction less
than `upstream` metres before it or `downstream` metres after it along the road, and of every
junction sharing its traffic light, and lets the wheel's netconvert write the rest away. Those
junctions keep their type, shape, internal lanes, request tables and traffic-light programs
(netconvert recomputes them from the same inputs), and `--offset.disable-normalization` keeps every
coordinate. Only the junctions at the cut, beyond those lengths, change: they lose edges, so their
shapes, and the ends of the kept lanes reaching them, are redrawn.

Cut-outs are cached under `resources.cache_dir()/cutouts/`, keyed by the source's content (read
through gzip for `.net.xml.gz`), the junction, the two lengths, the SUMO version and the recipe's
version; a file is written atomically, so parallel builders never see half of one.
"""

from __future__ import annotations

import gzip
import hashlib
import importlib.metadata
import os
import subprocess
import tempfile
from pathlib import Path

import sumo
import sumolib

from wisemove_sumo.errors import CutoutError, NetconvertError, NetworkFileError, did_you_mean
from wisemove_sumo.provenance import atomic_path
from wisemove_sumo.resources import cache_dir, sumo_binary

RECIPE = 1
"""Version of the cut-out's edge choice and netconvert options: part of the cache key."""
NETCONVERT_OPTIONS = ("--offset.disable-normalization", "true")


def _content_hash(net_file: Path) -> str:
    opener = gzip.open if net_file.name.endswith(".gz") else open
    digest = hashlib.sha256()
    with opener(net_file, "rb") as stream:
        for chunk in iter(lambda: stream.read(1 << 20), b""):
            digest.update(chunk)
    return digest.hexdigest()


def cutout_path(net_file: Path, junction: str, upstream: float, downstream: float) -> Path:
    """Where the cut-out of these arguments is cached."""
    key = "|".join(
        (
            _content_hash(net_file),
            junction,
            repr(float(upstream)),
            repr(float(downstream)),
            importlib.metadata.version("eclipse-sumo"),
            str(RECIPE),
        )
    )
    return cache_dir() / "cutouts" / f"{hashlib.sha256(key.encode()).hexdigest()[:32]}.net.xml"


def _normal(edges: list[sumolib.net.edge.Edge]) -> set[str]:
    return {e.getID() for e in edges if e.getFunction() != "internal"}


def _within(start: sumolib.net.node.Node, length: float, forwards: bool) -> set[str]:
    """Ids of every edge at a junction less than `length` metres along the road from `start`
    (downstream when `forwards`, else upstream; the shortest road distance). A junction keeps all its
    edges, so its shape, and with it the ends of its lanes, stays as it was."""
    best: dict[str, float] = {start.getID(): 0.0}
    frontier = [start]
    kept: set[str] = set()
    while frontier:
        node = min(frontier, key=lambda n: best[n.getID()])
        frontier.remove(node)
        kept |= _normal(node.getIncoming()) | _normal(node.getOutgoing())
        for edge in node.getOutgoing() if forwards else node.getIncoming():
            if edge.getFunction() == "internal":
                continue
            other = edge.getToNode() if forwards else edge.getFromNode()
            distance = best[node.getID()] + edge.getLength()
            if distance < length and distance < best.get(other.getID(), float("inf")):
                best[other.getID()] = distance
                frontier.append(other)
    return kept


def kept_edges(net: sumolib.net.Net, junction: str, upstream: float, downstream: float) -> list[str]:
    """The edges a cut-out keeps, sorted.

    Raises:
        CutoutError: the junction is not in the network.
    """
    if not net.hasNode(junction):
        names = sorted(n.getID() for n in net.getNodes())
        raise CutoutError(
            f"Junction {junction!r} is not in the network.{did_you_mean(junction, names)} "
            f"It has {len(names)} junctions, e.g. {names[:5]}."
        )
    node = net.getNode(junction)
    nodes = {node}
    for tls in net.getTrafficLights():
        controlled = {c[0].getEdge().getToNode() for c in tls.getConnections()}
        if node in controlled:
            nodes |= controlled
    kept: set[str] = set()
    for n in nodes:
        kept |= _within(n, upstream, forwards=False) | _within(n, downstream, forwards=True)
    return sorted(kept)


def cut_out(net_file: str | Path, junction: str, *, upstream: float = 200.0, downstream: float = 100.0) -> Path:
    """The cached cut-out of `junction` from `net_file` (`.net.xml` or `.net.xml.gz`), built on first use.

    Raises:
        NetworkFileError: the network file does not exist.
        CutoutError: the junction is unknown, or a length is not positive.
        NetconvertError: netconvert failed; its messages are in the error.
    """
    net_file = Path(net_file)
    if not net_file.is_file():
        raise NetworkFileError(f"SUMO network {str(net_file)!r} does not exist; pass a .net.xml or .net.xml.gz file.")
    for name, value in (("upstream", upstream), ("downstream", downstream)):
        if not value > 0:
            raise CutoutError(f"The cut-out's {name} length must be > 0 m, got {value!r}.")
    output = cutout_path(net_file, junction, upstream, downstream)
    if output.is_file():
        return output
    net = sumolib.net.readNet(str(net_file), withInternal=False, withPrograms=False)
    edges = kept_edges(net, junction, upstream, downstream)
    with tempfile.TemporaryDirectory() as tmp, atomic_path(output) as written:
        keep = Path(tmp) / "keep.txt"
        keep.write_text("\n".join(edges) + "\n")
        command = [
            sumo_binary("netconvert"),
            "--sumo-net-file",
            str(net_file.resolve()),
            "--keep-edges.input-file",
            str(keep),
            *NETCONVERT_OPTIONS,
            "--output-file",
            str(written),
        ]
        env = dict(os.environ, SUMO_HOME=sumo.SUMO_HOME)
        result = subprocess.run(command, cwd=tmp, env=env, capture_output=True, text=True)
        if result.returncode != 0:
            raise NetconvertError(
                f"netconvert failed cutting junction {junction!r} out of {net_file} ({result.returncode}):\n"
                f"{result.stderr}"
            )
    return output
