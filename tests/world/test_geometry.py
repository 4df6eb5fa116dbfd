"""Plane geometry on exact, hand-checked shapes: boxes, SAT overlap depth, point and convexity tests."""

from __future__ import annotations

import math
import random

import pytest

from wisemove_sumo.errors import NetworkShapeError
from wisemove_sumo.world.geometry import (
    ConvexRegion,
    PolygonRegion,
    boundary_samples,
    box_corners,
    contains_point,
    convex_pieces,
    is_convex,
    junction_surface,
    overlap_depth,
    polygons_overlap,
    signed_area,
    triangulate,
)
from wisemove_sumo.world.path_from_net import read_net

SQUARE = ((0.0, 0.0), (2.0, 0.0), (2.0, 2.0), (0.0, 2.0))


def test_box_heading_east_spans_its_length_along_x():
    corners = box_corners(0.0, 0.0, math.pi / 2, 4.0, 2.0)
    xs, ys = sorted({round(x, 12) for x, _ in corners}), sorted({round(y, 12) for _, y in corners})
    assert xs == [-2.0, 2.0] and ys == [-1.0, 1.0]


def test_overlap_depth_is_the_least_penetration_and_touching_is_zero():
    shifted = tuple((x + 1.5, y) for x, y in SQUARE)  # overlaps by 0.5 along x
    assert overlap_depth(SQUARE, shifted) == pytest.approx(0.5)
    touching = tuple((x + 2.0, y) for x, y in SQUARE)
    assert overlap_depth(SQUARE, touching) == 0.0 and not polygons_overlap(SQUARE, touching)
    apart = tuple((x + 3.0, y) for x, y in SQUARE)
    assert overlap_depth(SQUARE, apart) == pytest.approx(-1.0)


def test_convex_region_box_test_matches_the_general_one():
    region = ConvexRegion(SQUARE)
    for cx, cy, heading in [(1.0, 1.0, 0.0), (2.5, 1.0, 0.3), (4.0, 4.0, 1.0), (3.0, 1.0, math.pi / 2)]:
        general = overlap_depth(box_corners(cx, cy, heading, 2.0, 1.0), SQUARE)
        fast = region.box_overlap_depth(cx, cy, heading, 2.0, 1.0)
        assert (fast > 0) == (general > 0)
        if general > 0:
            assert fast == pytest.approx(general)


@pytest.mark.parametrize(
    "point, inside",
    [((1.0, 1.0), True), ((0.0, 1.0), True), ((2.0, 2.0), True), ((2.1, 1.0), False), ((-1e-6, 1.0), False)],
)
def test_contains_point_includes_the_boundary(point, inside):
    assert contains_point(SQUARE, point) is inside
    assert contains_point(tuple(reversed(SQUARE)), point) is inside  # either orientation


def test_is_convex_either_orientation_and_allows_collinear_vertices():
    assert is_convex(SQUARE) and is_convex(tuple(reversed(SQUARE)))
    assert is_convex(((0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (2.0, 2.0), (0.0, 2.0)))
    assert not is_convex(((0.0, 0.0), (2.0, 0.0), (1.0, 0.5), (2.0, 2.0), (0.0, 2.0)))  # a dent


def test_boundary_samples_are_corners_then_edge_midpoints():
    assert boundary_samples(SQUARE) == (*SQUARE, (1.0, 0.0), (2.0, 1.0), (1.0, 2.0), (0.0, 1.0))


L_SHAPE = ((0.0, 0.0), (4.0, 0.0), (4.0, 1.0), (1.0, 1.0), (1.0, 4.0), (0.0, 4.0))
L_BY_HAND = (((0.0, 0.0), (4.0, 0.0), (4.0, 1.0), (0.0, 1.0)), ((0.0, 1.0), (1.0, 1.0), (1.0, 4.0), (0.0, 4.0)))
"""The L cut by hand along y = 1, another cut than the region's own."""


@pytest.mark.parametrize(
    "box, overlaps",
    [
        ((2.5, 2.5, 0.0, 1.0, 1.0), False),  # in the notch: inside the hull, outside the L
        ((1.5, 2.5, 0.0, 1.0, 1.0), False),  # touching the inner side x = 1
        ((1.45, 2.5, 0.0, 1.0, 1.0), True),
        ((2.5, 1.75, math.pi / 4, 1.0, 1.0), False),  # a diamond in the notch, its lowest corner above y = 1
        ((2.5, 1.6, 0.0, 1.3, 1.0), True),  # 1.3 m long northwards: reaches down to y = 0.95
        ((0.5, 0.5, 0.3, 0.4, 0.2), True),  # inside
        ((4.5, 0.5, 0.0, 1.0, 1.0), False),  # touching the arm's end x = 4 from outside
    ],
)
def test_a_box_overlaps_the_l_shape_only_where_the_l_is(box, overlaps):
    region = PolygonRegion(L_SHAPE)
    assert region.box_overlaps(*box) is overlaps
    assert any(polygons_overlap(box_corners(*box), piece, tolerance=0.0) for piece in L_BY_HAND) is overlaps


def test_the_l_shapes_region_agrees_with_a_hand_cut_on_random_boxes():
    region = PolygonRegion(L_SHAPE)
    assert len(region.pieces) == 2 and all(is_convex(p) for p in region.pieces)
    rng = random.Random(3)
    hits = 0
    for _ in range(4000):
        box = (
            rng.uniform(-1, 5),
            rng.uniform(-1, 5),
            rng.uniform(0, 2 * math.pi),
            rng.uniform(0.2, 2),
            rng.uniform(0.2, 1),
        )
        expected = any(overlap_depth(box_corners(*box), piece) > 0 for piece in L_BY_HAND)
        assert region.box_overlaps(*box) is expected, box
        assert (region.box_overlap_depth(*box) > 0) is expected, box
        hits += expected
        point = (box[0], box[1])
        assert region.contains(point) is any(contains_point(piece, point) for piece in L_BY_HAND)
    assert 1000 < hits < 3000  # both answers are exercised


def test_a_convex_polygon_is_one_piece_with_the_convex_regions_depths():
    region = PolygonRegion(SQUARE)
    assert len(region.pieces) == 1 and signed_area(region.pieces[0]) == pytest.approx(4.0)
    for box in [(1.0, 1.0, 0.0, 2.0, 1.0), (2.5, 1.0, 0.3, 2.0, 1.0), (3.0, 1.0, math.pi / 2, 2.0, 1.0)]:
        assert region.box_overlap_depth(*box) == pytest.approx(ConvexRegion(SQUARE).box_overlap_depth(*box))


@pytest.mark.parametrize("name", ["grid-tls", "spider-allway", "spider-right-before-left"])
def test_sumo_junction_shapes_are_cut_into_convex_pieces_covering_them(generated_nets, name):
    rng = random.Random(8)
    non_convex = 0
    for node in read_net(generated_nets[name]).getNodes():
        shape = tuple((float(x), float(y)) for x, y in node.getShape())
        if len(shape) < 3 or abs(signed_area(shape)) < 1e-6:
            continue
        non_convex += not is_convex(shape)
        region = PolygonRegion(shape)
        assert all(is_convex(p) for p in region.pieces)
        assert sum(signed_area(p) for p in region.pieces) == pytest.approx(abs(signed_area(shape)), rel=1e-9)
        xs, ys = [p[0] for p in shape], [p[1] for p in shape]
        for _ in range(50):
            box = (
                rng.uniform(min(xs) - 3, max(xs) + 3),
                rng.uniform(min(ys) - 3, max(ys) + 3),
                rng.uniform(0, 6.3),
                4.5,
                1.8,
            )
            expected = any(overlap_depth(box_corners(*box), t) > 0 for t in triangulate(shape))
            assert region.box_overlaps(*box) is expected
            assert (region.box_overlap_depth(*box) > 0) is expected
            for depth in (0.0, 1e-6, 0.3):  # what the world reads
                assert region.box_reaches(*box, depth) is (region.box_overlap_depth(*box) > depth)
    assert non_convex > 0  # the generated junctions include the shapes the region is for


def test_degenerate_and_self_crossing_polygons_are_refused():
    with pytest.raises(NetworkShapeError, match="has no area"):
        PolygonRegion(((0.0, 0.0), (1.0, 0.0), (2.0, 0.0)))
    with pytest.raises(NetworkShapeError, match="crosses itself"):
        convex_pieces(((0.0, 0.0), (2.0, 2.0), (2.0, 0.0), (0.0, 2.0), (-1.0, 1.0)))


def test_a_junction_outline_that_crosses_itself_becomes_its_convex_hull_and_a_simple_one_stays():
    square = ((0.0, 0.0), (4.0, 0.0), (4.0, 4.0), (0.0, 4.0))
    assert junction_surface(square) == square
    bow_tie = ((0.0, 0.0), (4.0, 4.0), (4.0, 0.0), (0.0, 4.0))  # its two triangles meet at (2, 2)
    hull = junction_surface(bow_tie)
    assert sorted(hull) == sorted(square) and signed_area(hull) == 16.0
    looped = ((0.0, 0.0), (6.0, 0.0), (6.0, 6.0), (1.0, 6.0), (3.0, 7.0), (0.0, 6.0))  # a corner loops back
    assert signed_area(junction_surface(looped)) >= signed_area(((0.0, 0.0), (6.0, 0.0), (6.0, 6.0), (0.0, 6.0)))
    PolygonRegion(junction_surface(looped))  # a region takes it
