"""Vehicle views and the paper's discrete state: route coordinates from a pose, and g_d step by step."""

from __future__ import annotations

import math

import pytest

from wisemove_sumo.world.config import WorldConfig
from wisemove_sumo.world.intersection import load_intersection
from wisemove_sumo.world.vehicles import DiscreteState, make_view

ROUTES = load_intersection(WorldConfig().net_file, WorldConfig().route_file).routes


def test_a_view_places_the_front_bumper_on_its_route():
    """Route h runs east along y = 0 (two 3.5 m lanes, lane 0 on the right at y = -1.75 m); its stop line
    is 3.5 m west of the centre (a 7 m square junction)."""
    h = ROUTES["h"]
    view = make_view("npc0", h, -13.5, -1.75, math.pi / 2, 5.0, 0.5, 4.5, 1.8)
    assert view.s == pytest.approx(-10.0)  # 10 m before the stop line
    assert view.lateral == pytest.approx(-1.75) and view.lane == 0
    assert (view.cx, view.cy) == pytest.approx((-15.75, -1.75))  # the centre is half a length behind
    left = make_view("npc1", h, 20.0, 1.75, math.pi / 2, 0.0, 0.0, 4.5, 1.8)
    assert left.lane == 1 and left.s == pytest.approx(23.5)


@pytest.mark.parametrize(
    "steps, expected",
    [  # (in_stop_region, halting, stopped) per step
        ([(False, False, False)], DiscreteState(False, False, -1)),  # outside: nothing happens
        ([(True, False, False)], DiscreteState(True, False, -1)),  # entered, still rolling
        ([(True, False, False), (True, True, True)], DiscreteState(True, True, 0)),  # stops at once: waited 0
        # counts while in the region, moving or not, once stopped
        ([(True, True, True), (True, True, True), (True, False, False)], DiscreteState(True, True, 2)),
        ([(True, True, True), (False, False, False)], DiscreteState(True, True, -1)),  # left the region: -1, facts kept
        # creeping below SUMO's halting speed: SUMO's waiting clock runs, so `waited` does, before the stop
        ([(True, True, False), (True, True, False), (True, True, True)], DiscreteState(True, True, 2)),
        # speeding up again before the stop starts the clock over, as SUMO's does
        ([(True, True, False), (True, False, False)], DiscreteState(True, False, -1)),
        ([(True, True, False), (True, False, False), (True, True, False)], DiscreteState(True, False, 0)),
        ([(False, True, False)], DiscreteState(False, False, -1)),  # halting outside the region: not waiting there
    ],
)
def test_the_discrete_state_follows_the_papers_transition(steps, expected):
    state = DiscreteState()
    for in_stop_region, halting, stopped in steps:
        state = state.advance(in_stop_region, halting, stopped)
    assert state == expected
