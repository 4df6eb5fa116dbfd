"""Plane geometry on exact, hand-checked shapes: boxes, SAT overlap depth, point and convexity tests."""

from __future__ import annotations

import math

import pytest

from wisemove_sumo.world.geometry import (
    ConvexRegion,
    boundary_samples,
    box_corners,
    contains_point,
    is_convex,
    overlap_depth,
    polygons_overlap,
)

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
