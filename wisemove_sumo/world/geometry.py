"""Plane geometry on plain tuples, free of SUMO: oriented boxes, convex polygons, and simple
polygons (convex or not) cut into convex pieces.

Boxes are vehicle footprints; the separating-axis test (SAT) on them is exact for rectangles and
costs a few microseconds, so collisions are checked every step, off-road included. A junction's
surface need not be convex (SUMO's are often not): `PolygonRegion` tests a box against each of
its convex pieces, which is exact, since the box's interior meets the polygon's exactly when it
meets some piece's.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterable, Iterator, Sequence

from wisemove_sumo.errors import NetworkShapeError

Point = tuple[float, float]
Polygon = tuple[Point, ...]
"""Vertices of a polygon, in order (either orientation); convex unless a function says otherwise."""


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

    def box_overlap_depth(
        self, cx: float, cy: float, heading: float, length: float, width: float, floor: float = 0.0
    ) -> float:
        """As `overlap_depth(box_corners(...), self.poly)`, computed without building the corners; it
        stops at the first axis whose depth is <= `floor` (>= 0) and returns that depth, so `> floor`
        tells exactly whether the box reaches deeper than `floor` (`box_reaches`).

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
            if depth <= floor:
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
            if depth <= floor:
                return depth
            if depth < best:
                best = depth
        return best

    def box_reaches(self, cx: float, cy: float, heading: float, length: float, width: float, depth: float) -> bool:
        """Whether the box reaches deeper than `depth` (>= 0) into the polygon: `box_overlap_depth > depth`."""
        return self.box_overlap_depth(cx, cy, heading, length, width, depth) > depth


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


def signed_area(poly: Sequence[Point]) -> float:
    """The polygon's area, positive when its vertices run counter-clockwise."""
    n = len(poly)
    return sum(poly[i][0] * poly[(i + 1) % n][1] - poly[(i + 1) % n][0] * poly[i][1] for i in range(n)) / 2


def _cross(o: Point, a: Point, b: Point) -> float:
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def _in_triangle(p: Point, a: Point, b: Point, c: Point) -> bool:
    """p inside or on the counter-clockwise triangle abc."""
    return _cross(a, b, p) >= 0 and _cross(b, c, p) >= 0 and _cross(c, a, p) >= 0


def _simplified(poly: Sequence[Point]) -> list[Point]:
    """The polygon counter-clockwise, without repeated or collinear vertices."""
    points = [p for i, p in enumerate(poly) if p != poly[i - 1]]
    changed = True
    while changed and len(points) > 3:
        changed = False
        for i in range(len(points)):
            if _cross(points[i - 1], points[i], points[(i + 1) % len(points)]) == 0.0:
                del points[i]
                changed = True
                break
    return points[::-1] if signed_area(points) < 0 else points


def _inside(poly: Polygon, x: float, y: float) -> bool:
    """Whether (x, y), on no edge, lies inside the simple polygon (even-odd crossings of a ray to +x)."""
    inside = False
    n = len(poly)
    for i in range(n):
        (ax, ay), (bx, by) = poly[i], poly[(i + 1) % n]
        if (ay > y) != (by > y) and x < ax + (y - ay) * (bx - ax) / (by - ay):
            inside = not inside
    return inside


def _segment_distance(edge: tuple[Point, Point], x: float, y: float) -> float:
    """Distance from (x, y) to the closed segment."""
    (ax, ay), (bx, by) = edge
    dx, dy = bx - ax, by - ay
    span = dx * dx + dy * dy
    t = 0.0 if span == 0.0 else min(max(((x - ax) * dx + (y - ay) * dy) / span, 0.0), 1.0)
    return math.hypot(x - ax - t * dx, y - ay - t * dy)


def distance_to_polyline(points: Sequence[Point], x: float, y: float) -> float:
    """Distance from (x, y) to the polyline through `points` (at least two)."""
    return min(_segment_distance(edge, x, y) for edge in itertools.pairwise(points))


def _circle(poly: Sequence[Point]) -> tuple[Point, float]:
    """A circle around the polygon: its vertices' mean and the farthest vertex's distance from it."""
    cx = sum(p[0] for p in poly) / len(poly)
    cy = sum(p[1] for p in poly) / len(poly)
    return (cx, cy), max(math.hypot(p[0] - cx, p[1] - cy) for p in poly)


def _segments_meet(a: Point, b: Point, c: Point, d: Point) -> bool:
    """True when the closed segments ab and cd share a point."""
    d1, d2, d3, d4 = _cross(c, d, a), _cross(c, d, b), _cross(a, b, c), _cross(a, b, d)
    if ((d1 > 0) != (d2 > 0)) and d1 != 0 and d2 != 0 and ((d3 > 0) != (d4 > 0)) and d3 != 0 and d4 != 0:
        return True

    def on(p: Point, q: Point, r: Point) -> bool:  # r on segment pq, given collinear
        return min(p[0], q[0]) <= r[0] <= max(p[0], q[0]) and min(p[1], q[1]) <= r[1] <= max(p[1], q[1])

    return (
        (d1 == 0 and on(c, d, a)) or (d2 == 0 and on(c, d, b)) or (d3 == 0 and on(a, b, c)) or (d4 == 0 and on(a, b, d))
    )


def _is_simple(points: Sequence[Point]) -> bool:
    """True when no two edges of the polygon meet but neighbours at their shared corner."""
    n = len(points)
    for i in range(n):
        for j in range(i + 2, n):
            if i == 0 and j == n - 1:
                continue
            if _segments_meet(points[i], points[(i + 1) % n], points[j], points[(j + 1) % n]):
                return False
    return True


def convex_hull(points: Sequence[Point]) -> Polygon:
    """The smallest convex polygon holding the points, counter-clockwise (Andrew's monotone chain)."""
    ordered = sorted(set(points))
    if len(ordered) < 3:
        return tuple(ordered)

    def half(chain: Sequence[Point]) -> list[Point]:
        hull: list[Point] = []
        for p in chain:
            while len(hull) >= 2 and _cross(hull[-2], hull[-1], p) <= 0:
                hull.pop()
            hull.append(p)
        return hull[:-1]

    return (*half(ordered), *half(ordered[::-1]))


def junction_surface(shape: Sequence[Point]) -> Polygon:
    """A junction's shape as a region can hold it: the shape itself, or its convex hull where it
    crosses itself. netconvert draws some OpenStreetMap junctions (several nodes joined into one) as
    a polygon whose outline loops over itself; the hull covers all of it, so a vehicle anywhere on
    the junction counts as in it (and a little more, where the outline folds in)."""
    points = _simplified(shape)
    return tuple(shape) if len(points) < 3 or _is_simple(points) else convex_hull(shape)


def triangulate(poly: Sequence[Point]) -> list[Polygon]:
    """Counter-clockwise triangles whose union is the simple polygon (ear clipping).

    Raises:
        NetworkShapeError: the polygon is degenerate or crosses itself (no ear left to clip).
    """
    points = _simplified(poly)
    if len(points) < 3 or signed_area(points) <= 0:
        raise NetworkShapeError(f"Polygon {tuple(poly)} has no area; a region needs three or more distinct corners.")
    if not _is_simple(points):
        raise NetworkShapeError(f"Polygon {tuple(poly)} crosses itself; a region needs a simple polygon.")
    triangles: list[Polygon] = []
    while len(points) > 3:
        n = len(points)
        for i in range(n):
            a, b, c = points[i - 1], points[i], points[(i + 1) % n]
            if _cross(a, b, c) > 0 and not any(
                _in_triangle(p, a, b, c) for p in points if p is not a and p is not b and p is not c
            ):
                triangles.append((a, b, c))
                del points[i]
                break
        else:
            raise NetworkShapeError(f"Polygon {tuple(poly)} crosses itself; a region needs a simple polygon.")
    triangles.append(tuple(points))
    return triangles


def convex_pieces(poly: Sequence[Point]) -> tuple[Polygon, ...]:
    """Convex counter-clockwise polygons whose union is the simple polygon: its triangles, merged
    pairwise across shared edges for as long as a union stays convex (Hertel and Mehlhorn's
    method: at most four times the fewest pieces; one piece for a convex polygon)."""
    pieces: list[list[Point]] = [list(t) for t in triangulate(poly)]
    merged_any = True
    while merged_any:
        merged_any = False
        for i, j in itertools.combinations(range(len(pieces)), 2):
            merged = _merge(pieces[i], pieces[j])
            if merged is not None and is_convex(merged):
                pieces[i] = merged
                del pieces[j]
                merged_any = True
                break
    return tuple(tuple(piece) for piece in pieces)


def _merge(a: list[Point], b: list[Point]) -> list[Point] | None:
    """The union of two counter-clockwise polygons that share an edge (run opposite ways), or None."""
    for i in range(len(a)):
        p, q = a[i], a[(i + 1) % len(a)]
        for j in range(len(b)):
            if b[j] == q and b[(j + 1) % len(b)] == p:
                # a up to p, then b from after p round to q (exclusive), then a from q on
                rest = [b[(j + 1 + k) % len(b)] for k in range(1, len(b) - 1)]
                return a[: i + 1] + rest + a[i + 1 :]
    return None


REGION_CELL = 1.0
"""Side of the square cells `PolygonRegion` keeps its per-cell answers in [m]: a box at most 1.41 m
wide (a car's 1.8 m is wider) finds the side of its centre in its cell's answer."""
OUTSIDE, ACROSS, INSIDE = "outside", "across", "inside"
"""How a box lies against a `PolygonRegion` (`PolygonRegion._contact`)."""


class PolygonRegion:
    """A fixed simple polygon, convex or not, prepared for fast overlap tests against oriented boxes.

    `box_overlaps` is exact: the box's open interior meets the polygon's exactly when an edge of the
    polygon passes through it, or else (the interior then lies wholly on one side of the boundary)
    when the box's centre is inside. A box that meets no edge has its centre at least half its width
    from the boundary, so when that exceeds a cell's half diagonal the centre is on the side of its
    cell's centre. Per cell of the plane (and box size), the edges that can reach a box centred in
    it and the side of its centre are computed when a box first lands there, so a call tests a few
    edges and looks one answer up. `box_overlap_depth` uses the convex pieces.
    """

    def __init__(self, poly: Polygon):
        self.poly = tuple(poly)
        self.pieces = tuple(sorted(convex_pieces(self.poly), key=signed_area, reverse=True))
        self.centre, self.radius = _circle(self.poly)
        self._regions = tuple((*_circle(piece), ConvexRegion(piece)) for piece in self.pieces)
        n = len(self.poly)
        self._edges = tuple((self.poly[i], self.poly[(i + 1) % n]) for i in range(n))
        self._edge_boxes = tuple(
            (min(a[0], b[0]), min(a[1], b[1]), max(a[0], b[0]), max(a[1], b[1])) for a, b in self._edges
        )
        self._cells: dict[tuple[int, int, float, float], tuple[tuple[Point, Point], ...]] = {}
        self._sides: dict[tuple[int, int], bool | None] = {}

    def _cell_edges(self, key: tuple[int, int, float, float]) -> tuple[tuple[Point, Point], ...]:
        """The edges within reach of a box of that size centred anywhere in the cell."""
        ix, iy, length, width = key
        x, y = (ix + 0.5) * REGION_CELL, (iy + 0.5) * REGION_CELL
        bound = math.hypot(length, width) / 2 + REGION_CELL * math.sqrt(0.5) + 1e-9
        edges = tuple(e for e in self._edges_near(x, y, bound) if _segment_distance(e, x, y) <= bound)
        self._cells[key] = edges
        return edges

    def _edges_near(self, x: float, y: float, bound: float) -> Iterator[tuple[Point, Point]]:
        """The edges whose bounding boxes, grown by `bound` (and a rounding margin), hold (x, y): all
        that may lie within `bound` of it, screened without a distance each."""
        bound += 1e-9
        for edge, (x0, y0, x1, y1) in zip(self._edges, self._edge_boxes, strict=True):
            if x0 - bound <= x <= x1 + bound and y0 - bound <= y <= y1 + bound:
                yield edge

    def _side(self, ix: int, iy: int) -> bool | None:
        """Whether the cell's centre is inside (None: on an edge)."""
        x, y = (ix + 0.5) * REGION_CELL, (iy + 0.5) * REGION_CELL
        on_edge = any(_segment_distance(e, x, y) == 0.0 for e in self._edges_near(x, y, 0.0))
        side = None if on_edge else _inside(self.poly, x, y)
        self._sides[ix, iy] = side
        return side

    def box_overlaps(self, cx: float, cy: float, heading: float, length: float, width: float) -> bool:
        """True when the box's interior meets the polygon's (touching is not overlapping)."""
        return self._contact(cx, cy, heading, length, width) is not OUTSIDE

    def _contact(self, cx: float, cy: float, heading: float, length: float, width: float) -> str:
        """OUTSIDE (the interiors do not meet), ACROSS (an edge passes through the open box) or INSIDE
        (no edge does, and the box lies in the polygon)."""
        hl, hw = length / 2, width / 2
        (px, py), radius = self.centre, self.radius
        if (px - cx) ** 2 + (py - cy) ** 2 > (radius + hl + hw) ** 2:
            return OUTSIDE
        ix, iy = int(cx // REGION_CELL), int(cy // REGION_CELL)
        key = (ix, iy, length, width)
        edges = self._cells.get(key)
        if edges is None:
            edges = self._cell_edges(key)
        ux, uy = math.sin(heading), math.cos(heading)
        for (ax, ay), (bx, by) in edges:
            # the edge in the box's frame (along, left), clipped to the open box (Liang-Barsky)
            dax, day, dbx, dby = ax - cx, ay - cy, bx - cx, by - cy
            pa, qa = dax * ux + day * uy, day * ux - dax * uy
            pb, qb = dbx * ux + dby * uy, dby * ux - dbx * uy
            t0, t1 = 0.0, 1.0
            for start, delta, limit in ((pa, pb - pa, hl), (qa, qb - qa, hw)):
                if delta == 0.0:
                    if not -limit < start < limit:
                        t1 = -1.0
                        break
                    continue
                ta, tb = (-limit - start) / delta, (limit - start) / delta
                if ta > tb:
                    ta, tb = tb, ta
                if ta > t0:
                    t0 = ta
                if tb < t1:
                    t1 = tb
            if t0 < t1:
                return ACROSS
        side = self._sides[ix, iy] if (ix, iy) in self._sides else self._side(ix, iy)
        if side is None or min(hl, hw) <= REGION_CELL * math.sqrt(0.5):
            side = _inside(self.poly, cx, cy)
        return INSIDE if side else OUTSIDE

    def box_overlap_depth(self, cx: float, cy: float, heading: float, length: float, width: float) -> float:
        """The largest of the convex pieces' `ConvexRegion.box_overlap_depth`: > 0 exactly when the box's
        interior meets the polygon's, and at least how deep it reaches into any one piece; -inf for a
        box out of every piece's reach."""
        reach = math.hypot(length, width) / 2
        best = -math.inf
        for (px, py), radius, region in self._regions:
            if (px - cx) ** 2 + (py - cy) ** 2 <= (radius + reach) ** 2:
                depth = region.box_overlap_depth(cx, cy, heading, length, width)
                if depth > best:
                    best = depth
        return best

    def box_reaches(self, cx: float, cy: float, heading: float, length: float, width: float, depth: float) -> bool:
        """Whether the box reaches deeper than `depth` (>= 0) into some convex piece: `box_overlap_depth >
        depth`, at the cost of `box_overlaps` alone for most boxes (the world tests every vehicle
        against its junction every step).

        A box inside the polygon reaches at least `length * width / (n * diagonal)` into one of the n
        pieces: they cover it, so one holds a share of at least 1/n of its area, and that convex
        share, no longer than the box's diagonal, is at least area / diagonal wide along every axis,
        as are both projections holding it. Shallower depths are answered so; a box across an edge,
        or a deeper `depth`, tests the pieces (the largest first) until one reaches deep enough.
        """
        contact = self._contact(cx, cy, heading, length, width)
        if contact is OUTSIDE:
            return False
        diagonal = math.hypot(length, width)
        if contact is INSIDE and depth < length * width / (len(self._regions) * diagonal) - 1e-9:
            return True
        reach = diagonal / 2
        for (px, py), radius, region in self._regions:
            if (px - cx) ** 2 + (py - cy) ** 2 <= (radius + reach) ** 2 and region.box_overlap_depth(
                cx, cy, heading, length, width, depth
            ) > depth:
                return True
        return False

    def contains(self, p: Point, tolerance: float = 1e-9) -> bool:
        """True when p lies inside the polygon or on its boundary."""
        return any(contains_point(piece, p, tolerance) for piece in self.pieces)
