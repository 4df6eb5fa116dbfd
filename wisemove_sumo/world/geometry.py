"""Plane geometry on plain tuples, free of SUMO: oriented boxes and convex polygons.

Boxes are vehicle footprints; the separating-axis test (SAT) on them is exact for rectangles and
costs a few microseconds, so collisions are checked every step, off-road included.
"""

from __future__ import annotations

import math
from typing import Sequence

Point = tuple[float, float]
Polygon = tuple[Point, ...]
"""Vertices of a convex polygon, in order (either orientation)."""


def box_corners(cx: float, cy: float, heading: float, length: float, width: float) -> Polygon:
    """Corners of a rectangle centred at (cx, cy), long side along `heading` (clockwise from north)."""
    ux, uy = math.sin(heading), math.cos(heading)  # forward
    hl, hw = length / 2, width / 2
    fx, fy = ux * hl, uy * hl
    lx, ly = -uy * hw, ux * hw  # to the left of forward
    return (
        (cx + fx + lx, cy + fy + ly),
        (cx + fx - lx, cy + fy - ly),
        (cx - fx - lx, cy - fy - ly),
        (cx - fx + lx, cy - fy + ly),
    )


def _axes(poly: Polygon) -> list[Point]:
    n = len(poly)
    axes = []
    for i in range(n):
        x0, y0 = poly[i]
        x1, y1 = poly[(i + 1) % n]
        axes.append((y0 - y1, x1 - x0))
    return axes


def overlap_depth(a: Polygon, b: Polygon) -> float:
    """Least penetration of two convex polygons along their edge normals (<= 0: they do not overlap).

    Axes are not normalised for speed; the sign is what callers need, and a positive value means
    the interiors intersect (touching edges give 0).
    """
    best = math.inf
    for ax, ay in _axes(a) + _axes(b):
        norm = math.hypot(ax, ay)
        if norm == 0.0:
            continue
        pa = [px * ax + py * ay for px, py in a]
        pb = [px * ax + py * ay for px, py in b]
        depth = (min(max(pa), max(pb)) - max(min(pa), min(pb))) / norm
        if depth <= 0.0:
            return depth
        best = min(best, depth)
    return best


def polygons_overlap(a: Polygon, b: Polygon, tolerance: float = 1e-9) -> bool:
    """True when the interiors of two convex polygons intersect (by more than `tolerance`)."""
    return overlap_depth(a, b) > tolerance


def contains_point(poly: Polygon, p: Point, tolerance: float = 1e-9) -> bool:
    """True when p lies inside the convex polygon or on its boundary."""
    x, y = p
    sign = 0.0
    n = len(poly)
    for i in range(n):
        x0, y0 = poly[i]
        x1, y1 = poly[(i + 1) % n]
        cross = (x1 - x0) * (y - y0) - (y1 - y0) * (x - x0)
        if abs(cross) <= tolerance:
            continue
        if sign == 0.0:
            sign = cross
        elif (cross > 0) != (sign > 0):
            return False
    return True


def is_convex(poly: Sequence[Point]) -> bool:
    """True when the polygon's turns all go the same way."""
    n = len(poly)
    sign = 0.0
    for i in range(n):
        x0, y0 = poly[i]
        x1, y1 = poly[(i + 1) % n]
        x2, y2 = poly[(i + 2) % n]
        cross = (x1 - x0) * (y2 - y1) - (y1 - y0) * (x2 - x1)
        if cross == 0.0:
            continue
        if sign == 0.0:
            sign = cross
        elif (cross > 0) != (sign > 0):
            return False
    return True


def boundary_samples(poly: Polygon) -> Polygon:
    """The corners and edge midpoints of a polygon: the points an off-road test checks."""
    n = len(poly)
    mids = tuple(((poly[i][0] + poly[(i + 1) % n][0]) / 2, (poly[i][1] + poly[(i + 1) % n][1]) / 2) for i in range(n))
    return tuple(poly) + mids
