"""The observation's ordering of other vehicles: nearest first, a stable sort on squared distance."""

from __future__ import annotations

import math

import pytest

from wisemove_sumo.world import WorldConfig
from wisemove_sumo.world.intersection import load_intersection
from wisemove_sumo.world.observation import FIELDS, MAX_VEHICLES, SIZE, heading_error, nearest_first
from wisemove_sumo.world.vehicles import make_view

CONFIG = WorldConfig()
ROUTES = load_intersection(CONFIG.net_file, CONFIG.route_file).routes


def view(vid: str, x: float, y: float):
    return make_view(vid, ROUTES["h"], x, y, math.pi / 2, 0.0, 0.0, 4.5, 1.8)


def test_nearest_first_orders_by_distance_and_keeps_ties_in_order():
    ego = view("ego", 0.0, 0.0)
    others = [view("far", 10.0, 0.0), view("tie_a", 0.0, 3.0), view("near", 1.0, 0.0), view("tie_b", -3.0, 0.0)]
    assert nearest_first(ego, others) == [2, 1, 3, 0]
    assert nearest_first(ego, others, 2) == [2, 1]
    assert nearest_first(ego, []) == []


def test_layout_sizes_and_heading_error_wraps():
    assert SIZE == len(FIELDS) == 36 + 8 * MAX_VEHICLES
    route = ROUTES["h"]
    assert heading_error(route.heading + 0.1, route) == pytest.approx(0.1, abs=1e-12)
    assert heading_error(route.heading + 2 * math.pi - 0.1, route) == pytest.approx(-0.1, abs=1e-12)
