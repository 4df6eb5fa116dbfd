"""Every atom, true and false, on vehicles placed at the real intersection (sumolib-runner style).

Geometry: the ego drives east on route h; its stop line is at x = -3.5, the junction is the square
|x|, |y| <= 3.5, lane 0 (right) is at y = -1.75 and lane 1 at y = +1.75. Route v drives south.
"""

from __future__ import annotations

import pytest

from wisemove_sumo.world import ATOMS
from wisemove_sumo.world.predicates import TOO_CLOSE_HEADWAY, TOO_CLOSE_MIN_GAP

HOLD = (-2.0, 0.0)
"""Brake (a stopped ego stays put)."""
COAST = (0.0, 0.0)


def place(world, ego, npcs=(), seed=0):
    world.reset(seed=seed, scenario={"ego": ego, "npcs": list(npcs)})
    return world.atoms


def drive(world, action, steps):
    for _ in range(steps):
        world.step(action)
    return world.atoms


def test_atoms_are_exactly_the_design_set(world):
    assert set(place(world, {"lane": 0, "s": -40.0, "speed": 0.0})) == set(ATOMS)


def test_ego_stopped_two_metres_before_the_line_is_in_the_stop_region_and_has_stopped(world):
    atoms = place(world, {"lane": 0, "s": -2.0, "speed": 0.0})
    assert atoms["in_stop_region"] and atoms["has_entered_stop_region"] and atoms["stopped_now"]
    assert atoms["has_stopped_in_stop_region"]
    assert atoms["before_intersection"] and not atoms["in_intersection"]


def test_stop_region_boundaries(world):
    assert not place(world, {"lane": 0, "s": -5.5, "speed": 0.0})["in_stop_region"]
    assert place(world, {"lane": 0, "s": -4.9, "speed": 0.0})["in_stop_region"]
    atoms = place(world, {"lane": 0, "s": 0.5, "speed": 0.0})
    assert not atoms["in_stop_region"] and atoms["in_intersection"] and not atoms["before_intersection"]


def test_rolling_through_the_stop_region_enters_it_without_stopping(world):
    place(world, {"lane": 0, "s": -7.0, "speed": 3.0})
    atoms = drive(world, COAST, 10)  # 3 m: into the region
    assert atoms["in_stop_region"] and atoms["has_entered_stop_region"]
    assert not atoms["has_stopped_in_stop_region"] and not atoms["stopped_now"]


def test_stopping_inside_the_region_sets_has_stopped_and_it_stays_set(world):
    place(world, {"lane": 0, "s": -5.0, "speed": 2.0})
    atoms = drive(world, HOLD, 12)
    assert atoms["stopped_now"] and atoms["has_stopped_in_stop_region"]
    atoms = drive(world, (2.0, 0.0), 5)
    assert not atoms["stopped_now"] and atoms["has_stopped_in_stop_region"]


def test_npc_inside_the_junction_makes_the_intersection_not_clear(world):
    atoms = place(world, {"lane": 0, "s": -30.0, "speed": 0.0}, [{"route": "v", "lane": 0, "s": 3.0, "speed": 0.0}])
    assert not atoms["intersection_is_clear"]
    atoms = place(world, {"lane": 0, "s": -30.0, "speed": 0.0}, [{"route": "v", "lane": 0, "s": -10.0, "speed": 0.0}])
    assert atoms["intersection_is_clear"]


def test_npc_waiting_as_long_keeps_priority_until_it_leaves(world):
    # Both stopped at their lines from the start: a tie, which goes to the NPC.
    place(world, {"lane": 0, "s": -1.0, "speed": 0.0}, [{"route": "v", "lane": 0, "s": -1.0, "speed": 0.0}])
    atoms = world.atoms
    assert atoms["has_stopped_in_stop_region"] and not atoms["highest_priority"]
    for _ in range(100):  # SUMO lets the NPC go; the ego gets priority once it has left its region
        atoms = drive(world, HOLD, 1)
        npc_waiting = world.npc_flags[0].in_stop_region if world.npc_flags else False
        assert atoms["highest_priority"] == (not npc_waiting)
        if atoms["highest_priority"]:
            break
    assert atoms["highest_priority"]


def test_npc_that_stopped_first_has_priority_over_an_ego_that_arrives_later(world):
    place(world, {"lane": 0, "s": -4.0, "speed": 2.0}, [{"route": "v", "lane": 0, "s": -0.5, "speed": 0.0}])
    world.step(HOLD)
    assert world.npc_flags[0].in_stop_region and world.npc_states["npc0"].waited > 0
    assert not world.atoms["highest_priority"]


def test_ego_alone_stopped_in_the_region_has_priority_and_keeps_it_while_crossing(world):
    place(world, {"lane": 0, "s": -1.0, "speed": 0.0})
    assert world.atoms["highest_priority"]
    place(world, {"lane": 0, "s": -1.0, "speed": 0.0}, [{"route": "v", "lane": 0, "s": -2.0, "speed": 0.0}])
    assert not world.atoms["highest_priority"], "a tie goes to the other vehicle"


def test_leader_ten_metres_ahead_in_the_same_lane(world):
    # NPC front bumper at s = -25.5, so its rear at -30.0: 10 m ahead of the ego's front bumper at -40.
    # The safe gap at 8 m/s is TOO_CLOSE_MIN_GAP + TOO_CLOSE_HEADWAY * 8 = 2 + 4 = 6 m < 10 m.
    atoms = place(world, {"lane": 0, "s": -40.0, "speed": 8.0}, [{"route": "h", "lane": 0, "s": -25.5, "speed": 8.0}])
    assert (TOO_CLOSE_MIN_GAP, TOO_CLOSE_HEADWAY) == (2.0, 0.5)
    assert world.leader.view.vid == "npc0" and world.leader.gap == pytest.approx(10.0, abs=1e-9)
    assert atoms["veh_ahead"] and not atoms["veh_ahead_too_close"]
    assert not atoms["veh_ahead_stopped_now"] and not atoms["veh_ahead_in_stop_region"]


def test_leader_in_the_other_lane_is_not_ahead(world):
    atoms = place(world, {"lane": 0, "s": -40.0, "speed": 8.0}, [{"route": "h", "lane": 1, "s": -25.5, "speed": 8.0}])
    assert not atoms["veh_ahead"] and not atoms["veh_ahead_too_close"]


def test_leader_too_close_stopped_and_in_its_stop_region(world):
    # NPC rear bumper at -2.0 - 4.5 = -6.5: 1.5 m ahead of the ego's front at -8.0, under the 2 m at standstill.
    atoms = place(world, {"lane": 1, "s": -8.0, "speed": 0.0}, [{"route": "h", "lane": 1, "s": -2.0, "speed": 0.0}])
    assert world.leader.gap == pytest.approx(1.5, abs=1e-9)
    assert atoms["veh_ahead"] and atoms["veh_ahead_too_close"]
    assert atoms["veh_ahead_stopped_now"] and atoms["veh_ahead_in_stop_region"]


def test_leader_beyond_range_and_behind_are_not_ahead(world):
    assert not place(
        world, {"lane": 0, "s": -60.0, "speed": 0.0}, [{"route": "h", "lane": 0, "s": -10.0, "speed": 0.0}]
    )["veh_ahead"]
    assert not place(
        world, {"lane": 0, "s": -20.0, "speed": 0.0}, [{"route": "h", "lane": 0, "s": -40.0, "speed": 0.0}]
    )["veh_ahead"]


def test_speed_limit(world):
    assert place(world, {"lane": 0, "s": -50.0, "speed": 11.5})["over_speed_limit"]
    assert not place(world, {"lane": 0, "s": -50.0, "speed": 11.0})["over_speed_limit"]


@pytest.mark.parametrize("lane, left, right", [(0, False, True), (1, True, False)])
def test_lanes(world, lane, left, right):
    atoms = place(world, {"lane": lane, "s": -40.0, "speed": 5.0})
    assert (atoms["in_left_lane"], atoms["in_right_lane"], atoms["lane_centred"]) == (left, right, True)


def test_steering_away_uncentres_the_ego(world):
    place(world, {"lane": 0, "s": -50.0, "speed": 8.0})
    atoms = drive(world, (0.0, -0.5), 6)  # steer left
    assert not atoms["lane_centred"]


def test_past_intersection_when_the_rear_leaves_the_junction(world):
    assert not place(world, {"lane": 0, "s": 11.0, "speed": 0.0})["past_intersection"]  # rear at 6.5 < 7
    atoms = place(world, {"lane": 0, "s": 12.0, "speed": 0.0})  # rear at 7.5 > 7
    assert atoms["past_intersection"] and not atoms["in_intersection"]


def test_goal_region_and_success(world):
    from wisemove_sumo.world import Outcome

    atoms = place(world, {"lane": 0, "s": 63.0, "speed": 5.0})  # x = 59.5
    assert not atoms["in_goal_region"]
    atoms = drive(world, COAST, 2)  # +1 m
    assert atoms["in_goal_region"] and world.outcome is Outcome.SUCCESS


def test_collision_with_a_stopped_leader(world):
    from wisemove_sumo.world import Outcome

    place(world, {"lane": 0, "s": -22.0, "speed": 0.0}, [{"route": "h", "lane": 0, "s": -10.0, "speed": 0.0}])
    assert not world.atoms["collision"]
    while world.outcome is Outcome.RUNNING:
        world.step((2.0, 0.0))
    assert world.atoms["collision"] and world.outcome is Outcome.COLLISION


def test_out_of_road(world):
    from wisemove_sumo.world import Outcome

    place(world, {"lane": 1, "s": -50.0, "speed": 8.0})
    assert not world.atoms["out_of_road"]
    while world.outcome is Outcome.RUNNING:
        world.step((0.0, -1.0))  # hard left
    assert world.atoms["out_of_road"] and world.outcome is Outcome.OFF_ROAD
