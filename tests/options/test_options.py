"""The five options on placed scenarios: preconditions, goals, every termination cause, rewards."""

from __future__ import annotations

import re
import warnings

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from wisemove_sumo.backends import PROGRAMMED_CONTROLLERS
from wisemove_sumo.options import OPTIONS, OptionExecution, Termination, option_class
from wisemove_sumo.options.option_env import OptionEnv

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
        ("ChangeLane", {"s": -40.0, "speed": 8.0}, [], True),
        ("ChangeLane", {"s": -3.0, "speed": 2.0}, [], False),  # in the stop region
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
        ("ChangeLane", {"lane": 0, "s": -55.0, "speed": 8.0}, []),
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
