"""Where two links' paths through a junction meet, from their internal lanes' centre lines.

SUMO splits an internal lane where a turn waits inside the junction (`:C_3_0` then `:C_16_0`), so a
link's path is the concatenation of its via lanes' shapes (`Link.shape`); the conflict point is the
first crossing of the two centre lines along the link's path.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence

from wisemove_sumo.world.junctions.logic import ConflictArea, Point


def polyline_length(points: Sequence[Point]) -> float:
    """Length of a polyline [m]."""
    return sum(math.dist(a, b) for a, b in itertools.pairwise(points))


def _segment_crossing(p0: Point, p1: Point, q0: Point, q1: Point) -> tuple[float, float] | None:
    """Fractions (t along p, u along q) where two segments cross, or None (parallel or apart)."""
    rx, ry = p1[0] - p0[0], p1[1] - p0[1]
    sx, sy = q1[0] - q0[0], q1[1] - q0[1]
    denom = rx * sy - ry * sx
    if abs(denom) < 1e-12:
        return None
    qpx, qpy = q0[0] - p0[0], q0[1] - p0[1]
    t = (qpx * sy - qpy * sx) / denom
    u = (qpx * ry - qpy * rx) / denom
    if 0.0 <= t <= 1.0 and 0.0 <= u <= 1.0:
        return t, u
    return None


def _cumulative(points: Sequence[Point]) -> list[float]:
    out = [0.0]
    for a, b in itertools.pairwise(points):
        out.append(out[-1] + math.dist(a, b))
    return out


def first_crossing(path: Sequence[Point], foe: Sequence[Point]) -> tuple[float, float] | None:
    """(distance along `path`, distance along `foe`) of the crossing nearest the start of `path`, or None.

    Crossings within a centimetre of both starts are ignored: two links from one lane share their
    first point and diverge, they do not cross there.
    """
    along, foe_along = _cumulative(path), _cumulative(foe)
    best: tuple[float, float] | None = None
    for i in range(len(path) - 1):
        for j in range(len(foe) - 1):
            hit = _segment_crossing(path[i], path[i + 1], foe[j], foe[j + 1])
            if hit is None:
                continue
            s = along[i] + hit[0] * (along[i + 1] - along[i])
            foe_s = foe_along[j] + hit[1] * (foe_along[j + 1] - foe_along[j])
            if s < 0.01 and foe_s < 0.01:
                continue
            if best is None or s < best[0]:
                best = (s, foe_s)
    return best


def nearest_points(path: Sequence[Point], foe: Sequence[Point]) -> tuple[float, float]:
    """(distance along `path`, along `foe`) of the pair of vertices closest to each other."""
    along, foe_along = _cumulative(path), _cumulative(foe)
    _, i, j = min((math.dist(p, q), i, j) for i, p in enumerate(path) for j, q in enumerate(foe))
    return along[i], foe_along[j]


def conflict_area(
    foe_index: int, path: Sequence[Point], to_lane: str, foe_path: Sequence[Point], foe_to_lane: str
) -> ConflictArea:
    """The conflict area of a link (its path and outgoing lane) with one foe link: their first
    crossing, else (or when that is where both end) the merge at the start of their common lane."""
    crossing = first_crossing(path, foe_path)
    merging = to_lane == foe_to_lane
    if crossing is not None and not (merging and crossing[0] >= polyline_length(path) - 0.01):
        return ConflictArea(foe_index, "crossing", *crossing)
    if merging:
        return ConflictArea(foe_index, "merging", polyline_length(path), polyline_length(foe_path))
    return ConflictArea(foe_index, "adjacent", *nearest_points(path, foe_path))
