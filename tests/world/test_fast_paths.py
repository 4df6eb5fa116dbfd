"""The step's fast paths give bit for bit what the plain forms they replace give.

Each faster form of the world step (views and flags in one loop, the written-out box test, the
discrete-state shortcut, the keyed sort, the observation's `fromiter`) is checked here against the
straightforward code on random and edge-case inputs, comparing floats by `repr` (so -0.0 and NaN
count too).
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
from wisemove_sumo.world.predicates import (
    ATOMS,
    FLAG_VALUES,
    INTERSECTION_DEPTH,
    Flags,
    collides,
    find_leader,
    flags,
    read_vehicles,
)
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
        speed = rng.choice((0.0, 0.005, 0.01, 0.05, 0.1, rng.uniform(0.0, 12.0)))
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


def test_box_reaches_is_box_overlap_depth_above_the_depth():
    """Stopping at the first axis not deep enough gives `box_overlap_depth(...) > depth`, specials included."""
    rng = random.Random(1)
    region = INTERSECTION.junction_region
    cases = [(rng.uniform(-9.0, 9.0), rng.uniform(-9.0, 9.0), rng.uniform(0.0, 7.0), 4.5, 1.8) for _ in range(20_000)]
    for special in SPECIAL:
        cases += [(special, -1.75, math.pi / 2, 4.5, 1.8), (-5.75, special, 0.0, 4.5, 1.8)]
        if not math.isinf(special):
            cases.append((0.0, 0.0, special, 4.5, 1.8))
    for args in cases:
        for depth in (0.0, INTERSECTION_DEPTH, 0.5):
            assert region.box_reaches(*args, depth) is (region.box_overlap_depth(*args) > depth), (args, depth)


def test_read_vehicles_is_make_view_and_flags_of_each_vehicle():
    rng = random.Random(2)
    leaders = 0
    for size in ((4.5, 1.8), (5.0, 2.0)):
        for _ in range(300):
            plain = random_views(rng, rng.randrange(0, 30), sizes=(size,))
            poses = [(v.vid, v.route, (v.x, v.y), v.heading, v.speed, v.accel) for v in plain]
            views, batch, near, leader = read_vehicles(poses, *size, INTERSECTION)
            assert same(views, plain) and all(type(v) is VehicleView for v in views)
            assert same(batch, [flags(v, INTERSECTION) for v in plain])
            assert all(type(f) is Flags for f in batch)
            if plain:  # near: what collides' own reject lets through, so the test's answer is the same
                ego, others = plain[0], plain[1:]
                reach = size[0] ** 2 + size[1] ** 2
                rejected = [(ego.cx - o.cx) ** 2 + (ego.cy - o.cy) ** 2 > reach for o in others]  # NaN: not rejected
                assert near == [i for i, out in enumerate(rejected) if not out]
                assert collides(ego, [others[i] for i in near]) is collides(ego, others)
                assert same(leader, find_leader(ego, others))  # NaN positions included
                leaders += leader is not None
            else:
                assert leader is None
    assert leaders > 100  # the random scenes do have leaders


def test_read_vehicles_with_the_last_steps_vehicles_known_reads_the_same():
    """Standing vehicles (the same pose as before) keep their views and flags, moved ones (a speed of
    0.0 turned -0.0 too) are read anew, departed ones are forgotten: every call's answer is the one
    read without them, to the bit."""
    rng = random.Random(4)
    known: dict = {}
    kept_total = 0
    poses: list = []
    for _ in range(300):
        fresh = random_views(rng, rng.randrange(0, 20))
        stay = [p for p in poses[1:] if rng.random() < 0.6]  # the others keep their poses, or leave
        stay = [(*p[:4], -p[4], p[5]) if p[4] == 0.0 and rng.random() < 0.5 else p for p in stay]  # 0.0 <-> -0.0
        kept_total += len(stay)
        renamed = [(f"n{rng.randrange(10**9)}", v.route, (v.x, v.y), v.heading, v.speed, v.accel) for v in fresh]
        poses = renamed[:1] + stay + renamed[1:]
        assert same(read_vehicles(poses, 4.5, 1.8, INTERSECTION, known), read_vehicles(poses, 4.5, 1.8, INTERSECTION))
        assert set(known) == {pose[0] for pose in poses}
    assert kept_total > 1000


def test_flag_values_are_indexed_by_their_bits():
    for i, f in enumerate(FLAG_VALUES):
        assert 8 * f.in_stop_region + 4 * f.in_intersection + 2 * f.halting + f.stopped == i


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


def test_read_vehicles_of_no_vehicle_is_empty():
    assert read_vehicles([], 4.5, 1.8, INTERSECTION) == ([], [], [], None)


@pytest.mark.parametrize("entered", [False, True])
@pytest.mark.parametrize("has_stopped", [False, True])
@pytest.mark.parametrize("halting, stopped", [(False, False), (True, False), (True, True)])
def test_a_state_outside_its_stop_region_and_not_waiting_stays_itself(entered, has_stopped, halting, stopped):
    """The world skips `advance` for such a vehicle: it would return the state itself."""
    state = DiscreteState(entered, has_stopped, -1)
    assert state.advance(False, halting, stopped) is state


def test_fromiter_converts_the_observation_values_as_np_array_does():
    """`observe` builds its vector with `np.fromiter`; `np.array(values, np.float32)` was the plain form."""
    rng = random.Random(7)
    odd = (0.0, -0.0, math.nan, math.inf, -math.inf, 1e-46, 3.4e38, 3.5e38, 0.1, True, False)
    for _ in range(200):
        values = [rng.choice((rng.uniform(-1e3, 1e3), rng.random() < 0.5, rng.choice(odd))) for _ in range(84)]
        with np.errstate(over="ignore"):  # 3.5e38 is beyond float32: inf in both
            fast, plain = np.fromiter(values, np.float32, 84), np.array(values, dtype=np.float32)
        assert fast.dtype == plain.dtype and fast.tobytes() == plain.tobytes()


def test_physical_is_the_numpy_clip_bit_for_bit():
    """`BicycleParams.physical` clips with conditionals; `np.clip` on a float64 copy was the plain form."""
    ego = CONFIG.ego
    rng = random.Random(11)
    odd = (*SPECIAL, -math.inf, 1.0, -1.0, 1.0000001, -1.0000001, 5e-324)
    for _ in range(500):
        pair = [rng.choice((rng.uniform(-3.0, 3.0), rng.choice(odd))) for _ in range(2)]
        for action in (pair, tuple(pair), np.array(pair, np.float32), np.array(pair, np.float64)):
            u = np.clip(np.asarray(action, dtype=np.float64), -1.0, 1.0)
            plain = (float(u[0]) * ego.a_max, float(u[1]) * ego.rho_max)
            assert same(ego.physical(action), plain), action
