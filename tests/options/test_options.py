"""The five options on placed scenarios: preconditions, goals, every termination cause, rewards."""

from __future__ import annotations

import re
import warnings

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from wisemove_sumo.backends import PROGRAMMED_CONTROLLERS
from wisemove_sumo.options import OPTIONS, OptionExecution, Termination, option_class
from wisemove_sumo.options.keep_lane import REFERENCE_SPEED
from wisemove_sumo.options.option_env import OptionEnv
from wisemove_sumo.options.stop import stoppable

FULL_BRAKE = np.array([-1.0, 0.0], np.float32)
FULL_THROTTLE = np.array([1.0, 0.0], np.float32)


def place(world, ego, npcs=()):
    world.reset(seed=0, scenario={"ego": ego, "npcs": list(npcs)})


def run(world, option, controller=None, action=None, limit=2000):
    """Runs the option from the world's current state with a controller or a constant action."""
    execution = OptionExecution(option, world)
    rewards = []
    for _ in range(limit):
        a = controller.act(option.observe(world, execution), world) if controller else action
        termination = execution.act(a)
        rewards.append(option.reward(world, execution))
        if termination is not None:
            return execution, rewards
    raise AssertionError("the option never terminated")


@pytest.mark.parametrize(
    "name, ego, npcs, available",
    [
        ("KeepLane", {"s": -50.0, "speed": 8.0}, [], True),
        ("KeepLane", {"s": -10.0, "speed": 8.0}, [], False),  # stop line near: Stop's turn
        ("Stop", {"s": -30.0, "speed": 8.0}, [], True),
        ("Stop", {"s": -2.0, "speed": 0.0}, [], False),  # has already stopped in the region
        ("Wait", {"s": -2.0, "speed": 0.0}, [], True),
        ("Wait", {"s": -30.0, "speed": 8.0}, [], False),
        ("Follow", {"lane": 0, "s": -50.0, "speed": 5.0}, [{"route": "h", "lane": 0, "s": -30.0, "speed": 5.0}], True),
        ("Follow", {"lane": 0, "s": -50.0, "speed": 5.0}, [{"route": "h", "lane": 1, "s": -30.0, "speed": 5.0}], False),
        ("ChangeLane", {"s": -40.0, "speed": 2.0}, [], True),
        ("ChangeLane", {"s": -3.0, "speed": 2.0}, [], False),  # in the stop region
        # The main job's phi1 of before: started here, the change ended too close to stop at the line.
        ("ChangeLane", {"s": -50.0, "speed": 9.5}, [], False),
        ("ChangeLane", {"s": 30.0, "speed": 10.0}, [], True),  # past the junction: no line ahead
    ],
)
def test_preconditions_on_placed_scenarios(world, name, ego, npcs, available):
    place(world, ego, npcs)
    assert option_class(name)().available(world) is available


@pytest.mark.parametrize(
    "name, ego, npcs",
    [
        ("KeepLane", {"s": -60.0, "speed": 6.0, "offset": 0.5}, []),
        ("Stop", {"s": -35.0, "speed": 8.0}, []),
        ("Wait", {"s": -1.0, "speed": 0.0}, [{"route": "v", "lane": 0, "s": -25.0, "speed": 6.0}]),
        ("Follow", {"lane": 1, "s": -60.0, "speed": 6.0}, [{"route": "h", "lane": 1, "s": -40.0, "speed": 5.0}]),
        ("ChangeLane", {"lane": 0, "s": -55.0, "speed": 4.0}, []),
    ],
)
def test_programmed_controllers_reach_each_goal(world, name, ego, npcs):
    place(world, ego, npcs)
    option = option_class(name)()
    assert option.available(world)
    execution, rewards = run(world, option, PROGRAMMED_CONTROLLERS[name]())
    assert execution.termination is Termination.GOAL, (execution.termination, execution.violated)
    assert rewards[-1] > 0 > min(rewards[:-1] or [-1.0])


def test_goal_detection(world):
    place(world, {"s": -2.0, "speed": 0.0})
    assert option_class("Stop")().goal_reached(world, OptionExecution(option_class("Stop")(), world))
    place(world, {"lane": 0, "s": 13.0, "speed": 5.0})
    wait = option_class("Wait")()
    assert wait.goal_reached(world, OptionExecution(wait, world))


def test_additional_property_violation_ends_the_option(world):
    place(world, {"s": -60.0, "speed": 1.0})
    execution, rewards = run(world, option_class("KeepLane")(), action=FULL_BRAKE)
    assert (execution.termination, execution.violated) == (Termination.VIOLATION, "keep_moving")
    assert rewards[-1] < -5


def test_without_additional_ltl_the_same_run_is_no_violation(world):
    place(world, {"s": -60.0, "speed": 1.0})
    execution, _ = run(world, option_class("KeepLane")(additional_ltl=False), action=FULL_BRAKE)
    assert execution.termination is Termination.GOAL  # the horizon


def test_traffic_violation_entering_without_priority(world):
    place(world, {"s": -1.0, "speed": 0.0}, [{"route": "v", "lane": 0, "s": -1.0, "speed": 0.0}])
    execution, _ = run(world, option_class("Wait")(), action=FULL_THROTTLE)
    assert (execution.termination, execution.violated) == (Termination.TRAFFIC_VIOLATION, "phi3")


def test_collision(world):
    place(world, {"lane": 0, "s": -40.0, "speed": 6.0}, [{"route": "h", "lane": 0, "s": -20.0, "speed": 0.0}])
    execution, rewards = run(world, option_class("Follow")(additional_ltl=False), action=FULL_THROTTLE)
    assert execution.termination is Termination.COLLISION and rewards[-1] < -5


def test_timeout(world):
    place(world, {"s": -1.0, "speed": 0.0})
    option = option_class("Wait")(additional_ltl=False)
    execution, rewards = run(world, option, action=FULL_BRAKE)
    assert execution.termination is Termination.TIMEOUT and execution.steps == option.max_steps
    assert -5 < rewards[-1] <= 0


@pytest.mark.parametrize("speed", [0.0, 2.0, 4.0, 6.0, 8.0, 10.0])
def test_a_lane_change_started_just_in_time_hands_stop_a_state_it_can_stop_from(world, speed):
    """ChangeLane's initiation bound, against the dynamics: started where it is available for the
    last time at this speed, the programmed change at full throttle up to the reference speed (the
    bound's assumption) ends inside Stop's envelope."""
    option = option_class("ChangeLane")()

    def available_at(s: float) -> bool:
        place(world, {"lane": 0, "s": s, "speed": speed})
        return option.available(world)

    latest = max(s for s in np.arange(-67.0, -20.0, 0.5).tolist() if available_at(s))
    assert latest < -25.0 and not available_at(latest + 0.5)
    available_at(latest)
    controller = PROGRAMMED_CONTROLLERS["ChangeLane"]()
    execution = OptionExecution(option, world)
    while execution.termination is None:
        action = controller.act(option.observe(world, execution), world)
        execution.act(np.array([1.0 if world.ego.v < REFERENCE_SPEED else 0.0, action[1]], np.float32))
    assert execution.termination is Termination.GOAL, execution.termination
    assert stoppable(-world.ego_view.s, world.ego.v), (world.ego_view.s, world.ego.v)


def test_lost_precondition(world):
    place(world, {"lane": 0, "s": -27.0, "speed": 10.0})
    execution, _ = run(world, option_class("ChangeLane")(), action=np.array([0.5, 0.0], np.float32))
    assert (execution.termination, execution.violated) == (Termination.PRECONDITION, "precondition")


def test_off_road(world):
    place(world, {"lane": 1, "s": -55.0, "speed": 8.0})
    execution, _ = run(world, option_class("ChangeLane")(), action=np.array([0.0, -1.0], np.float32))
    assert execution.termination is Termination.OFF_ROAD


@pytest.mark.parametrize("name", list(OPTIONS))
def test_option_envs_pass_the_env_checker(name):
    env = OptionEnv(option=name)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)  # the checker's advice on unbounded boxes
            check_env(env)
        obs, _ = env.reset(seed=3)
        assert env.observation_space.contains(obs) and env.option.available(env.world)
    finally:
        env.close()


def test_unknown_option_suggests_the_close_name():
    with pytest.raises(ValueError, match=re.escape("Unknown option 'Stp'. Did you mean 'Stop'?")):
        option_class("Stp")


COASTING = np.array([0.0, 0.0], np.float32)
"""A creeping policy's action, at its worst: it never brakes the last of the speed away."""


def creep(world, speed, s=-2.0):
    place(world, {"s": s, "speed": speed})
    stop = option_class("Stop")()
    return stop, OptionExecution(stop, world)


@pytest.mark.parametrize("speed, steps", [(0.05, 1), (0.18, 1), (0.45, 3)])
def test_stops_hold_finishes_a_creep_in_the_stop_region_braking_at_most_at_a_max(world, speed, steps):
    stop, execution = creep(world, speed)
    assert execution.act(COASTING) is None  # unheld, the creep goes on
    for _ in range(steps):
        action = stop.hold(world, COASTING)
        assert -1.0 <= action[0] < 0.0 and action[1] == COASTING[1]  # brakes, keeps the policy's steering
        termination = execution.act(action)
    assert termination is Termination.GOAL and world.ego.v == 0.0 and world.ego_view.s < 0.0


@pytest.mark.parametrize("ego", [{"s": -2.0, "speed": 0.6}, {"s": -8.0, "speed": 0.2}])
def test_stops_hold_leaves_the_policy_alone_faster_or_before_the_stop_region(world, ego):
    place(world, ego)
    assert np.array_equal(option_class("Stop")().hold(world, COASTING), COASTING)


def test_only_stop_has_a_hold():
    assert [name for name, cls in OPTIONS.items() if cls.has_hold()] == ["Stop"]
