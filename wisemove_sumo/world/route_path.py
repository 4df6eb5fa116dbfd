"""A route through a junction as a curve read from the lane shapes, in (s, lateral) coordinates.

`RoutePath` generalises `intersection.RouteFrame` (one straight line) to any route: upstream edges,
turns, curved approaches. Its centre line runs along the route's edges from upstream, through each
junction on internal lanes, onto the outgoing edge (`path_from_net.route_path` builds it from a
network); the methods named as RouteFrame's mean the same:

* **centre line**: on an edge, the mean of its lanes' shapes (lateral 0 lies midway between the
  outer lane centres, as in RouteFrame); through a junction, the mean of the via lanes of every
  connection between the two edges (each connection's chain of internal lanes joined), shifted
  along its length so that it starts where the incoming edge's centre line ends and ends where the
  outgoing edge's begins. A junction without internal lanes is crossed on a straight segment.
* **s**: signed arc length past the stop line (the end of the incoming edge's lanes) [m], negative
  before it. Beyond the path's two ends its first and last segments continue as straight lines, so
  every point has coordinates, as on RouteFrame's infinite line.
* **lateral**: signed distance to the centre line, positive to its left [m]. A point projects on
  its nearest point of the line; outside a corner, that is the corner's vertex.
* **heading**: the direction of travel, clockwise from north [rad] (SUMO's angle, in radians);
  **curvature**: d(heading)/ds with turns to the left positive [1/m] (a left turn lowers SUMO's
  heading), constant on each segment so that it integrates to the segment's share of the turn.
* **lanes**: each edge's lanes by SUMO index (0 = rightmost), their centres' lateral offsets
  measured at the edge's end.

Projection runs for every vehicle every step, so it is plain float arithmetic on a few candidate
segments: the plane is cut into square cells, and a cell's candidates (computed when a point
first falls in it) are the segments that can hold the nearest point of any point in the cell.
On a straight route it is the same arithmetic as RouteFrame's, equal to about 1e-12 m.
"""

from __future__ import annotations

import bisect
import functools
import itertools
import math
from dataclasses import dataclass, field

from wisemove_sumo.errors import NetworkShapeError
from wisemove_sumo.world.geometry import Point

CELL = 8.0
"""Side of the projection's square cells [m]."""
_HALF_DIAGONAL = CELL * math.sqrt(0.5)

Segment = tuple[float, float, float, float, float, float, float]
"""(start x, start y, unit x, unit y, s at start, lowest and highest position along it): the first
segment reaches back to -inf, the last one ahead to +inf."""


@dataclass(frozen=True)
class PathPiece:
    """A stretch of the path: one edge, or one junction's crossing."""

    edge: str
    """The edge's id; "" in a junction."""
    node: str
    """The junction's id; "" on an edge."""
    start: float
    """s where the piece begins [m]."""
    end: float
    lane_offsets: tuple[float, ...] = ()
    """An edge's lane centres' lateral offsets by SUMO index; () in a junction."""
    lane_widths: tuple[float, ...] = ()
    lane_length: float = 0.0
    """SUMO's length of the piece's lanes [m] (its lane positions run from 0 to it)."""
    drivable: tuple[bool, ...] = ()
    """Whether cars may use each lane (False: a sidewalk, bike or rail lane)."""


@dataclass(frozen=True)
class RoutePath:
    """A route's centre line through its junction, with the edges' lanes along it."""

    route_id: str
    edges: tuple[str, ...]
    """The route's edges in driving order: upstream ones, the incoming one, the outgoing one."""
    junction: str
    """The junction whose stop line `s` counts from."""
    points: tuple[Point, ...]
    """The centre line's vertices: no two closer than `path_from_net.MIN_SEGMENT`, none where it runs
    exactly straight on."""
    vertex_s: tuple[float, ...]
    """s at each vertex [m]."""
    pieces: tuple[PathPiece, ...]
    lane_reach: tuple[float, ...]
    """For each lane of the incoming edge, the least s its lane reaches upstream (through lane-to-lane
    connections along `edges`) [m]."""
    lane_chains: tuple[tuple[int, ...], ...]
    """For each lane of the incoming edge, its lane index on each upstream edge it reaches, nearest edge first."""
    must_stop: bool = False
    """The approach has a stop sign (every one at an all-way stop); False: a priority road (the
    world sets it from the junction's links, `intersection.load_intersection`)."""
    goal_line: float = math.inf
    """s of the goal line, across the path (the world's `goal_distance` along the outgoing edge, `goal_s`)."""
    _cells: dict[tuple[int, int], tuple[Segment, ...]] = field(
        default_factory=dict, init=False, repr=False, compare=False
    )
    _last: list[float] = field(default_factory=lambda: [math.nan] * 4, init=False, repr=False, compare=False)
    """The last projected point and its (s, lateral): the world projects the ego's front bumper
    several times a step (its lane, its vehicle view, the goal, the road's edge)."""

    # -- RouteFrame's names ------------------------------------------------------------------
    @functools.cached_property
    def incoming(self) -> PathPiece:
        """The piece that ends at the stop line."""
        return next(p for p in self.pieces if p.end == 0.0 and p.edge)

    @functools.cached_property
    def crossing(self) -> PathPiece:
        """The junction's crossing, from the stop line to the exit."""
        return next(p for p in self.pieces if p.start == 0.0 and p.node)

    @property
    def outgoing(self) -> PathPiece:
        return self.pieces[-1]

    @property
    def lane_offsets(self) -> tuple[float, ...]:
        """Lateral offsets of the incoming edge's lane centres, by SUMO index (0 = rightmost) [m]."""
        return self.incoming.lane_offsets

    @property
    def lane_width(self) -> float:
        return self.incoming.lane_widths[0]

    @functools.cached_property
    def drivable_lanes(self) -> tuple[int, ...]:
        """SUMO indices of the incoming edge's lanes cars may use (all, if none may)."""
        lanes = tuple(i for i, ok in enumerate(self.incoming.drivable) if ok)
        return lanes or tuple(range(len(self.lane_offsets)))

    @functools.cached_property
    def half_width(self) -> float:
        """Half the incoming road's width, its outer drivable lane edges' offsets apart [m]."""
        piece = self.incoming
        left = max(piece.lane_offsets[i] + piece.lane_widths[i] / 2 for i in self.drivable_lanes)
        right = min(piece.lane_offsets[i] - piece.lane_widths[i] / 2 for i in self.drivable_lanes)
        return (left - right) / 2

    @functools.cached_property
    def stop_line(self) -> Point:
        """Where the centre line crosses the stop line."""
        return self.point(0.0, 0.0)

    @functools.cached_property
    def direction(self) -> Point:
        """Unit vector of travel at the stop line (the incoming edge's last direction)."""
        return self._direction(self._segment_before(0.0))

    @functools.cached_property
    def heading(self) -> float:
        """Direction of travel at the stop line, clockwise from north [rad]."""
        ux, uy = self.direction
        return math.atan2(ux, uy) % (2 * math.pi)

    @property
    def incoming_length(self) -> float:
        """Length of the path before the stop line, from its start [m]."""
        return -self.vertex_s[0]

    @functools.cached_property
    def junction_length(self) -> float:
        """Length of the crossing, stop line to exit [m] (cached: read for every vehicle every step)."""
        return self.crossing.end

    @property
    def outgoing_length(self) -> float:
        return self.outgoing.end - self.outgoing.start

    @property
    def s_min(self) -> float:
        """s at the start of the path."""
        return self.vertex_s[0]

    @property
    def s_max(self) -> float:
        """s at the end of the outgoing edge."""
        return self.vertex_s[-1]

    def s(self, x: float, y: float) -> float:
        """Signed distance of (x, y) past the stop line along the path [m]."""
        return self.project(x, y)[0]

    def lateral(self, x: float, y: float) -> float:
        """Offset of (x, y) to the left of the centre line [m]."""
        return self.project(x, y)[1]

    def nearest_lane(self, lateral: float) -> int:
        """SUMO index of the incoming edge's lane whose centre is closest to `lateral`."""
        return bisect.bisect(self.lane_splits, lateral)

    @functools.cached_property
    def lane_splits(self) -> tuple[float, ...]:
        """Midpoints between the incoming edge's neighbouring lane centres (right to left, as SUMO's)."""
        return tuple((a + b) / 2 for a, b in itertools.pairwise(self.lane_offsets))

    def lane_position(self, s: float) -> tuple[str, float]:
        """(edge, or "" in a junction; SUMO's position on its lanes) for a front bumper at `s`: the
        same share of the lanes' length as of the piece's centre line."""
        piece = self.piece_at(s)
        span = piece.end - piece.start
        return piece.edge, (s - piece.start) * (piece.lane_length / span if span > 0 else 1.0)

    def point(self, s: float, lateral: float) -> Point:
        """The world point at path coordinates (s, lateral)."""
        line = self._line
        if line is not None:
            ux, uy, sx, sy = line
            return sx + s * ux - lateral * uy, sy + s * uy + lateral * ux
        ax, ay, ux, uy, s_a, _, _ = self._segments[self._segment_at(s)]
        t = s - s_a
        return ax + t * ux - lateral * uy, ay + t * uy + lateral * ux

    # -- projection ---------------------------------------------------------------------------
    def project(self, x: float, y: float) -> tuple[float, float]:
        """(s, lateral) of the point (x, y): its nearest point on the centre line, and its side."""
        line = self._line
        if line is not None:  # a straight path: the stop line's frame
            ux, uy, sx, sy = line
            dx, dy = x - sx, y - sy
            return dx * ux + dy * uy, dy * ux - dx * uy
        last = self._last
        if x == last[0] and y == last[1] and x and y:  # a zero may be -0.0 this time
            return last[2], last[3]
        key = (int(x // CELL), int(y // CELL))
        candidates = self._cells.get(key)
        if candidates is None:
            candidates = self._cell_candidates(key)
        best = math.inf
        best_s = best_lateral = 0.0
        best_clamped = True
        for ax, ay, ux, uy, s_a, lo, hi in candidates:
            dx, dy = x - ax, y - ay
            t = dx * ux + dy * uy
            cross = ux * dy - uy * dx
            clamped = t < lo or t > hi
            if clamped:
                t = lo if t < lo else hi
                ex, ey = dx - t * ux, dy - t * uy
                d2 = ex * ex + ey * ey
            else:
                d2 = cross * cross
            if d2 < best or (d2 == best and best_clamped and not clamped):
                best, best_clamped, best_s = d2, clamped, s_a + t
                best_lateral = math.copysign(math.sqrt(d2), cross) if clamped else cross
        last[:] = x, y, best_s, best_lateral
        return best_s, best_lateral

    def _cell_candidates(self, key: tuple[int, int]) -> tuple[Segment, ...]:
        """The segments that may hold the nearest point of a point in cell `key`: all whose distance
        to the cell's centre is within the least such distance plus the cell's diagonal (a point
        moves every distance by at most half a diagonal from the centre)."""
        cx, cy = (key[0] + 0.5) * CELL, (key[1] + 0.5) * CELL
        distances = [_distance(segment, cx, cy) for segment in self._segments]
        bound = min(distances) + 2 * _HALF_DIAGONAL + 1e-9
        candidates = tuple(seg for seg, d in zip(self._segments, distances, strict=True) if d <= bound)
        self._cells[key] = candidates
        return candidates

    @functools.cached_property
    def _line(self) -> tuple[float, float, float, float] | None:
        """(unit x, y, stop line x, y) of a path that is one straight segment, else None: such a path
        projects, and places points, in the frame of its stop line, in the same arithmetic as
        `view_terms` (so the world's inlined projection and these methods agree to the bit)."""
        if len(self._segments) != 1:
            return None
        ax, ay, ux, uy, s_a, _, _ = self._segments[0]
        return ux, uy, ax - s_a * ux, ay - s_a * uy

    @functools.cached_property
    def view_terms(self) -> tuple[float, float, float, float, tuple[float, ...], float] | None:
        """(direction x, y, stop line x, y, `lane_splits`, `half_width`) of a straight path, None on a
        curved one: all `predicates.read_vehicles` reads of a straight path, for every vehicle every
        step, as one attribute (a curved one it projects with `project`)."""
        line = self._line
        return None if line is None else (*line, self.lane_splits, self.half_width)

    @functools.cached_property
    def _goal_point(self) -> Point:
        return self.point(self.goal_line, 0.0)

    def to_goal(self, x: float, y: float) -> float:
        """Signed distance of (x, y) before the goal line along the path [m] (negative: past it). On a
        straight path `(goal - point) . direction`: on an axis-aligned one exactly the coordinate
        difference (the goal line x = 60 m of the packaged networks is `x > 60` to the bit)."""
        line = self._line
        if line is None:
            return self.goal_line - self.project(x, y)[0]
        gx, gy = self._goal_point
        return (gx - x) * line[0] + (gy - y) * line[1]

    @functools.cached_property
    def _segments(self) -> tuple[Segment, ...]:
        segments = []
        last = len(self.points) - 2
        for i, ((ax, ay), (bx, by)) in enumerate(itertools.pairwise(self.points)):
            length = self.vertex_s[i + 1] - self.vertex_s[i]
            ux, uy = (bx - ax) / length, (by - ay) / length
            lo = -math.inf if i == 0 else 0.0
            hi = math.inf if i == last else length
            segments.append((ax, ay, ux, uy, self.vertex_s[i], lo, hi))
        return tuple(segments)

    # -- along the path ----------------------------------------------------------------------
    def _segment_at(self, s: float) -> int:
        """Index of the segment holding s (the first or last one beyond the ends)."""
        return min(max(bisect.bisect_right(self.vertex_s, s) - 1, 0), len(self.points) - 2)

    def _segment_before(self, s: float) -> int:
        """Index of the segment that ends at or after s, approaching it from below."""
        return min(max(bisect.bisect_left(self.vertex_s, s) - 1, 0), len(self.points) - 2)

    def _direction(self, i: int) -> Point:
        _, _, ux, uy, _, _, _ = self._segments[i]
        return ux, uy

    def heading_at(self, s: float) -> float:
        """Direction of travel at s, clockwise from north [rad]; at a vertex, the segment ahead's."""
        if self._line is not None:  # one segment: its heading, computed once
            return self.heading
        ux, uy = self._direction(self._segment_at(s))
        return math.atan2(ux, uy) % (2 * math.pi)

    @functools.cached_property
    def _curvatures(self) -> tuple[float, ...]:
        """Each segment's curvature: half the turn at each of its ends over its length [1/m]."""
        directions = [self._direction(i) for i in range(len(self.points) - 1)]
        turns = [
            0.0,
            *(
                math.atan2(ax * by - ay * bx, ax * bx + ay * by)
                for (ax, ay), (bx, by) in itertools.pairwise(directions)
            ),
            0.0,
        ]
        lengths = [b - a for a, b in itertools.pairwise(self.vertex_s)]
        return tuple((turns[i] + turns[i + 1]) / 2 / lengths[i] for i in range(len(lengths)))

    def curvature_at(self, s: float) -> float:
        """Curvature of the centre line at s, positive turning left [1/m]."""
        return self._curvatures[self._segment_at(s)]

    def curvature_ahead(self, s: float, horizon: float) -> float:
        """The curvature of largest magnitude on [s, s + horizon], with its sign [1/m]."""
        first, last = self._segment_at(s), self._segment_at(s + horizon)
        return max(self._curvatures[first : last + 1], key=abs)

    @functools.cached_property
    def _piece_ends(self) -> tuple[float, ...]:
        return tuple(p.end for p in self.pieces)

    def piece_at(self, s: float) -> PathPiece:
        """The piece holding s; a junction holds only the inside of its crossing (its stop line and
        exit belong to the edges, as in RouteFrame.lane_position)."""
        index = min(bisect.bisect_left(self._piece_ends, s), len(self.pieces) - 1)
        if self.pieces[index].node and s == self.pieces[index].end:
            index += 1
        return self.pieces[index]

    def edge_at(self, s: float) -> PathPiece:
        """The edge's piece at s; in a junction, the edge's before it."""
        index = self.pieces.index(self.piece_at(s))
        while not self.pieces[index].edge:
            index -= 1
        return self.pieces[index]

    def lane_offsets_at(self, s: float) -> tuple[float, ...]:
        """Lane centres' offsets of the edge at s; in a junction, those of the edge before it."""
        return self.edge_at(s).lane_offsets

    def distance_to_stop_line(self, s: float) -> float:
        """Distance along the path from s to the stop line (negative past it) [m]."""
        return -s

    def distance_to_exit(self, s: float) -> float:
        """Distance along the path from s to the junction's exit (negative past it) [m]."""
        return self.junction_length - s

    def goal_s(self, distance: float) -> float:
        """s of the point `distance` metres along the outgoing edge.

        Raises:
            NetworkShapeError: the outgoing edge is shorter.
        """
        if not 0.0 <= distance <= self.outgoing_length:
            raise NetworkShapeError(
                f"Route {self.route_id!r}: a goal {distance} m along edge {self.edges[-1]!r} does not fit; "
                f"choose a distance in [0, {self.outgoing_length:.2f}] m."
            )
        return self.junction_length + distance

    def edges_from(self, s: float) -> tuple[str, ...]:
        """The route's edges from the one at s on (in a junction, from the edge after it): the SUMO
        route of a vehicle that starts at s."""
        index = self.pieces.index(self.piece_at(s))
        return tuple(p.edge for p in self.pieces[index:] if p.edge)

    def lane_centre_at(self, s: float, lane: int) -> float:
        """Lateral of the centre of incoming lane `lane` where it runs at s [m]: on an edge upstream,
        of the lane it continues from there (`lane_at`: an upstream edge has lanes of its own, and
        the incoming edge's offset put a car placed there half into the next lane); elsewhere its
        offset on the incoming edge."""
        piece = self.piece_at(s)
        if s >= 0.0 or not piece.edge or piece is self.incoming:
            return self.lane_offsets[lane]
        _, index, _ = self.lane_at(s, lane)
        return piece.lane_offsets[index]

    def lane_at(self, s: float, lane: int) -> tuple[str, int, float]:
        """(edge or "", lane index, SUMO's position) where incoming lane `lane` runs at s: upstream, the
        lane it continues from (in a junction, the one after it); from the incoming edge on, `lane`.

        Raises:
            NetworkShapeError: the lane does not reach back to s.
        """
        if s < self.lane_reach[lane]:
            raise NetworkShapeError(
                f"Route {self.route_id!r}: lane {lane} of edge {self.incoming.edge!r} reaches back to "
                f"s={self.lane_reach[lane]:.2f}, not to s={s}."
            )
        edge, pos = self.lane_position(s)
        index = self.pieces.index(self.piece_at(s))
        upstream = sum(1 for p in self.pieces[index:] if p.edge) - 2  # edges between it and the incoming one
        return edge, (self.lane_chains[lane][upstream - 1] if upstream > 0 else lane), pos


def _distance(segment: Segment, x: float, y: float) -> float:
    ax, ay, ux, uy, _, lo, hi = segment
    t = min(max((x - ax) * ux + (y - ay) * uy, lo), hi)
    return math.hypot(x - ax - t * ux, y - ay - t * uy)
