"""The step's fast paths give bit for bit what the plain forms they replace give.

Each faster form of the world step (batched flags, inlined views, the written-out box test, the
discrete-state shortcut, the keyed sort) is checked here against a copy of the straightforward
code on random and edge-case inputs, comparing floats by `repr` (so -0.0 and NaN count too).
"""

from __future__ import annotations

import math
import random

import numpy as np
import pytest

from wisemove_sumo.world.bicycle import BicycleState
from wisemove_sumo.world.config import WorldConfig
from wisemove_sumo.world.geometry import ConvexRegion, box_corners, overlap_depth
from wisemove_sumo.world.intersection import load_intersection
from wisemove_sumo.world.observation import MAX_VEHICLES, nearest_first, observe
from wisemove_sumo.world.predicates import ATOMS, Flags, collides, flags, flags_of
from wisemove_sumo.world.vehicles import DiscreteState, VehicleView, make_view

CONFIG = WorldConfig()
INTERSECTION = load_intersection(CONFIG.net_file, CONFIG.route_file)
ROUTES = INTERSECTION.routes
SPECIAL = (0.0, -0.0, math.nan, math.inf)


def same(a: object, b: object) -> bool:
    """Equal with floats compared by repr (0.0 is not -0.0, NaN is NaN)."""
    return repr(a) == repr(b)


def reference_box_overlap_depth(
    region: ConvexRegion, cx: float, cy: float, heading: float, length: float, width: float
) -> float:
    """`ConvexRegion.box_overlap_depth` before it was written out with conditionals."""
    ux, uy = math.sin(heading), math.cos(heading)
    hl, hw = length / 2, width / 2
    best = math.inf
    for ax, ay, lo, hi in region.axes:
        centre = cx * ax + cy * ay
        reach = hl * abs(ux * ax + uy * ay) + hw * abs(uy * ax - ux * ay)
        depth = min(hi, centre + reach) - max(lo, centre - reach)
        if depth <= 0.0:
            return depth
        best = min(best, depth)
    for ax, ay, half in ((ux, uy, hl), (-uy, ux, hw)):
        centre = cx * ax + cy * ay
        projections = [px * ax + py * ay for px, py in region.poly]
        depth = min(max(projections), centre + half) - max(min(projections), centre - half)
        if depth <= 0.0:
            return depth
        best = min(best, depth)
    return best


def reference_view(vid, route, x, y, heading, speed, accel, length, width) -> VehicleView:
    """`make_view` as first written: the route's own methods and the NamedTuple constructor."""
    half = length / 2
    lateral = route.lateral(x, y)
    return VehicleView(
        vid,
        route,
        x,
        y,
        heading,
        speed,
        accel,
        length,
        width,
        route.s(x, y),
        lateral,
        route.nearest_lane(lateral),
        x - half * math.sin(heading),
        y - half * math.cos(heading),
    )


def reference_collides(ego: VehicleView, others: list[VehicleView]) -> bool:
    ego_corners = None
    for other in others:
        reach = ((ego.length + other.length) / 2) ** 2 + ((ego.width + other.width) / 2) ** 2
        if (ego.cx - other.cx) ** 2 + (ego.cy - other.cy) ** 2 > reach:
            continue
        ego_corners = ego_corners or ego.corners()
        if overlap_depth(ego_corners, other.corners()) > 0.0:
            return True
    return False


def random_views(rng: random.Random, count: int, sizes=((4.5, 1.8),)) -> list[VehicleView]:
    """Vehicles near and in the junction on both routes: straight, skewed, and a few odd values."""
    views = []
    for i in range(count):
        route = ROUTES[rng.choice(sorted(ROUTES))]
        s = rng.uniform(-12.0, 14.0)
        lateral = rng.choice(route.lane_offsets) + rng.uniform(-2.0, 2.0)
        x, y = route.point(s, lateral)
        heading = route.heading + rng.choice((0.0, 0.0, rng.uniform(-0.8, 0.8)))
        speed = rng.choice((0.0, 0.005, 0.01, rng.uniform(0.0, 12.0)))
        if rng.random() < 0.05:
            x = rng.choice(SPECIAL)
        length, width = rng.choice(sizes)
        views.append(make_view(f"v{i}", route, x, y, heading, speed, rng.uniform(-3, 3), length, width))
    return views


def test_box_overlap_depth_is_the_builtin_min_max_form_bit_for_bit():
    rng = random.Random(0)
    region = INTERSECTION.junction_region
    for _ in range(20_000):
        cx, cy = rng.uniform(-9.0, 9.0), rng.uniform(-9.0, 9.0)
        heading = rng.choice((0.0, math.pi / 2, math.pi, 1.5 * math.pi, rng.uniform(0.0, 7.0)))
        args = (cx, cy, heading, 4.5, 1.8)
        assert same(region.box_overlap_depth(*args), reference_box_overlap_depth(region, *args))
    for special in SPECIAL:  # touching, NaN and infinite positions pick the same operand as min/max
        cases = [(special, -1.75, math.pi / 2, 4.5, 1.8), (-5.75, special, 0.0, 4.5, 1.8)]
        if not math.isinf(special):  # sin(inf) raises in both forms
            cases.append((0.0, 0.0, special, 4.5, 1.8))
        for args in cases:
            assert same(region.box_overlap_depth(*args), reference_box_overlap_depth(region, *args))
    general = overlap_depth(box_corners(-1.0, -1.75, math.pi / 2, 4.5, 1.8), INTERSECTION.junction)
    assert region.box_overlap_depth(-1.0, -1.75, math.pi / 2, 4.5, 1.8) == pytest.approx(general)


def test_make_view_equals_the_route_methods_and_the_named_tuple():
    rng = random.Random(1)
    for _ in range(5_000):
        route = ROUTES[rng.choice(sorted(ROUTES))]
        args = ("v", route, rng.uniform(-70, 70), rng.uniform(-70, 70), rng.uniform(0, 7), 3.0, -1.0, 4.5, 1.8)
        view = make_view(*args)
        assert type(view) is VehicleView and same(view, reference_view(*args))


def test_flags_of_is_flags_of_each_view():
    rng = random.Random(2)
    for _ in range(300):
        views = random_views(rng, rng.randrange(0, 30), sizes=((4.5, 1.8), (4.5, 1.8), (5.0, 2.0)))
        batch = flags_of(views, INTERSECTION)
        assert same(batch, [flags(v, INTERSECTION) for v in views])
        assert all(type(f) is Flags for f in batch)


def test_collides_keeps_the_per_npc_reach():
    rng = random.Random(3)
    hits = 0
    for _ in range(2_000):
        ego, *others = random_views(rng, rng.randrange(1, 12), sizes=((4.5, 1.8), (4.5, 1.8), (12.0, 2.5)))
        assert collides(ego, others) is reference_collides(ego, others)
        hits += collides(ego, others)
    assert hits > 100  # the random scenes do collide


def test_nearest_first_is_the_stable_sort_on_squared_distance():
    rng = random.Random(4)
    for _ in range(500):
        ego, *others = random_views(rng, rng.randrange(1, 30))
        x, y = ego.x, ego.y
        expected = sorted(range(len(others)), key=lambda i: (others[i].x - x) ** 2 + (others[i].y - y) ** 2)
        assert nearest_first(ego, others) == expected
        assert nearest_first(ego, others, MAX_VEHICLES) == expected[:MAX_VEHICLES]


def test_observation_atoms_as_bools_are_the_float_ones():
    rng = random.Random(6)
    ego_view, *others = random_views(rng, 9)
    ego = BicycleState(1.0, 2.0, 1.5, 3.0)
    atoms = {a: rng.random() < 0.5 for a in ATOMS}
    states = [DiscreteState(True, True, 4)] * len(others)
    vector = observe(ego, ego_view, DiscreteState(), atoms, others, states, 0.1)
    assert vector.dtype == np.float32
    assert vector[16 : 16 + len(ATOMS)].tolist() == [float(atoms[a]) for a in ATOMS]


def test_flags_of_an_empty_list_is_empty():
    assert flags_of([], INTERSECTION) == []
