"""The bicycle model against closed forms (HighwayEnv-style: 20 m/s for 2 s gives 40 m)."""

from __future__ import annotations

import math

import pytest

from wisemove_sumo.world.bicycle import BicycleParams, BicycleState, centre, from_front_bumper, front_bumper, step

P = BicycleParams()
DT = 0.1


def run(state: BicycleState, a: float, rho: float, steps: int) -> BicycleState:
    for _ in range(steps):
        state = step(state, a, rho, DT, P)
    return state


def test_constant_acceleration_east_matches_closed_form():
    s = run(BicycleState(0.0, 0.0, math.pi / 2, 3.0), 1.5, 0.0, 40)  # 4 s
    assert s.x == pytest.approx(3.0 * 4 + 0.5 * 1.5 * 16, abs=1e-9)
    assert s.y == pytest.approx(0.0, abs=1e-9)
    assert s.v == pytest.approx(3.0 + 1.5 * 4, abs=1e-12)


def test_heading_north_is_zero_and_moves_up_y():
    s = run(BicycleState(0.0, 0.0, 0.0, 10.0), 0.0, 0.0, 20)
    assert (s.x, s.y) == pytest.approx((0.0, 20.0), abs=1e-9)


def test_constant_steering_drives_a_circle_of_radius_l_over_tan_psi():
    psi = 0.3
    radius = P.wheelbase / math.tan(psi)
    v = 5.0
    start = BicycleState(0.0, 0.0, math.pi / 2, v, psi)
    steps = 100  # 10 s
    s = run(start, 0.0, 0.0, steps)
    turned = v * steps * DT / radius  # clockwise (theta grows): a right turn
    centre_x, centre_y = 0.0, -radius
    assert s.theta == pytest.approx(math.pi / 2 + turned, abs=1e-9)
    assert math.hypot(s.x - centre_x, s.y - centre_y) == pytest.approx(radius, abs=1e-6)
    expected = (centre_x + radius * math.sin(turned), centre_y + radius * math.cos(turned))
    assert (s.x, s.y) == pytest.approx(expected, abs=1e-6)


def test_braking_stops_exactly_at_the_closed_form_distance_and_never_reverses():
    s = run(BicycleState(0.0, 0.0, math.pi / 2, 1.0), -2.0, 0.0, 20)
    assert s.v == 0.0
    assert s.x == pytest.approx(1.0**2 / (2 * 2.0), abs=1e-12)


def test_inputs_are_clipped_and_steering_saturates_at_psi_max():
    s = step(BicycleState(0.0, 0.0, 0.0, 0.0), 10.0, 10.0, DT, P)
    assert (s.a_prev, s.rho_prev) == (P.a_max, P.rho_max)
    assert s.v == pytest.approx(P.a_max * DT)
    s = run(BicycleState(0.0, 0.0, 0.0, 0.0), 0.0, 1.0, 20)  # 2 s at 1 rad/s would reach 2 rad
    assert s.psi == P.psi_max
    s = run(s, 0.0, -1.0, 40)
    assert s.psi == -P.psi_max


def test_front_bumper_round_trip_and_centre():
    s = from_front_bumper(-30.0, -1.75, math.pi / 2, 4.0, P)
    assert front_bumper(s, P) == pytest.approx((-30.0, -1.75))
    assert centre(s, P) == pytest.approx((-30.0 - P.length / 2, -1.75))


@pytest.mark.parametrize("field, value", [("a_max", 0.0), ("wheelbase", -1.0), ("wheelbase", 5.0), ("psi_max", 2.0)])
def test_bad_parameters_are_rejected_by_name(field, value):
    with pytest.raises(ValueError, match=field):
        BicycleParams(**{field: value})
