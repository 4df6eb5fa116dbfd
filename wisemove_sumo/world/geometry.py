"""Plane geometry on plain tuples, free of SUMO: oriented boxes and convex polygons.

Boxes are vehicle footprints; the separating-axis test (SAT) on them is exact for rectangles and
costs a few microseconds, so collisions are checked every step, off-road included.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator, Sequence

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


class ConvexRegion:
    """A fixed convex polygon prepared for fast overlap tests against oriented boxes.

    Its edge normals are normalised and deduplicated and its own extents along them computed
    once, so a box test projects only the polygon's vertices onto the box's two axes and the box
    onto the polygon's axes: no box corners, no repeated work (the junction is tested against
    every vehicle every step).
    """

    def __init__(self, poly: Polygon):
        self.poly = tuple(poly)
        axes: list[Point] = []
        for ax, ay in _axes(self.poly):
            norm = math.hypot(ax, ay)
            if norm == 0.0:
                continue
            ax, ay = ax / norm, ay / norm
            if not any(abs(ax * bx + ay * by) > 1 - 1e-12 for bx, by in axes):
                axes.append((ax, ay))
        self.axes = tuple(
            (ax, ay, min(px * ax + py * ay for px, py in self.poly), max(px * ax + py * ay for px, py in self.poly))
            for ax, ay in axes
        )

    def box_overlap_depth(self, cx: float, cy: float, heading: float, length: float, width: float) -> float:
        """As `overlap_depth(box_corners(...), self.poly)`, computed without building the corners.

        It runs for every vehicle near the junction every step, so the two-value `min`/`max` calls
        are written as conditionals that pick the same operand as the builtins would (NaN and -0.0
        included): measured 3.4 us -> 2.4 us a call (a box inside the junction).
        """
        ux, uy = math.sin(heading), math.cos(heading)
        hl, hw = length / 2, width / 2
        best = math.inf
        for ax, ay, lo, hi in self.axes:
            centre = cx * ax + cy * ay
            reach = hl * abs(ux * ax + uy * ay) + hw * abs(uy * ax - ux * ay)
            top, bottom = centre + reach, centre - reach
            depth = (top if top < hi else hi) - (bottom if bottom > lo else lo)  # min(hi, top) - max(lo, bottom)
            if depth <= 0.0:
                return depth
            if depth < best:  # best = min(best, depth)
                best = depth
        poly = self.poly
        for ax, ay, half in ((ux, uy, hl), (-uy, ux, hw)):
            centre = cx * ax + cy * ay
            projections = [px * ax + py * ay for px, py in poly]
            high, low = max(projections), min(projections)
            top, bottom = centre + half, centre - half
            depth = (top if top < high else high) - (bottom if bottom > low else low)
            if depth <= 0.0:
                return depth
            if depth < best:
                best = depth
        return best


def polygons_overlap(a: Polygon, b: Polygon, tolerance: float = 1e-9) -> bool:
    """True when the interiors of two convex polygons intersect (by more than `tolerance`)."""
    return overlap_depth(a, b) > tolerance


def _turn_the_same_way(crosses: Iterable[float], tolerance: float) -> bool:
    """True when every cross product beyond +-tolerance has the same sign (those within it are skipped)."""
    sign = 0.0
    for cross in crosses:
        if abs(cross) <= tolerance:
            continue
        if sign == 0.0:
            sign = cross
        elif (cross > 0) != (sign > 0):
            return False
    return True


def contains_point(poly: Polygon, p: Point, tolerance: float = 1e-9) -> bool:
    """True when p lies inside the convex polygon or on its boundary (on the same side of every edge)."""
    x, y = p
    n = len(poly)

    def crosses() -> Iterator[float]:
        for i in range(n):
            x0, y0 = poly[i]
            x1, y1 = poly[(i + 1) % n]
            yield (x1 - x0) * (y - y0) - (y1 - y0) * (x - x0)

    return _turn_the_same_way(crosses(), tolerance)


def is_convex(poly: Sequence[Point]) -> bool:
    """True when the polygon's turns all go the same way (collinear vertices are skipped)."""
    n = len(poly)

    def crosses() -> Iterator[float]:
        for i in range(n):
            x0, y0 = poly[i]
            x1, y1 = poly[(i + 1) % n]
            x2, y2 = poly[(i + 2) % n]
            yield (x1 - x0) * (y2 - y1) - (y1 - y0) * (x2 - x1)

    return _turn_the_same_way(crosses(), 0.0)


def boundary_samples(poly: Polygon) -> Polygon:
    """The corners and edge midpoints of a polygon: the points an off-road test checks."""
    n = len(poly)
    mids = tuple(((poly[i][0] + poly[(i + 1) % n][0]) / 2, (poly[i][1] + poly[(i + 1) % n][1]) / 2) for i in range(n))
    return tuple(poly) + mids
