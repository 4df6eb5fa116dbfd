"""The process's SUMO sessions: the command line, sharing between worlds, switching set-ups, restarts."""

from __future__ import annotations

from wisemove_sumo.world import World, WorldConfig, load_scenario
from wisemove_sumo.world.intersection import ALLWAY_STOP, TWO_WAY_STOP
from wisemove_sumo.world.session import SumoSession, sumo_command


def _flag(command: list[str], name: str) -> str:
    return command[command.index(name) + 1]


def test_the_command_line_is_deterministic_full_precision_and_never_teleports():
    command = sumo_command(WorldConfig(dt=0.2))
    assert _flag(command, "--step-length") == "0.2"
    assert _flag(command, "--seed") == "0"
    assert _flag(command, "--save-state.precision") == "17"  # SUMO's default of 2 decimals breaks exact reloads
    assert _flag(command, "--time-to-teleport") == "-1"
    assert _flag(command, "--collision.action") == "warn"


def test_worlds_of_one_setup_share_a_session(world):
    with World() as other:
        assert other._session is world._session
    assert SumoSession.live is world._session and not world._session.closed


def _trajectory(world: World, seed: int, steps: int) -> list:
    world.reset(seed=seed)
    return [world.step((0.5, 0.0)).tolist() for _ in range(steps)]


def test_a_world_of_another_network_switches_the_simulation_and_episodes_stay_the_same(world):
    """The two-way stop's world takes the process's simulation (a SUMO restart on its network), the
    all-way stop's world takes it back, and an episode is the same before and after the switches,
    also one that was parked in the middle."""
    alone = _trajectory(world, 5, 40)
    world.reset(seed=6)
    for _ in range(10):
        world.step((1.0, 0.0))
    parked_at = world.ego
    with World(load_scenario("two-way-stop").config) as two_way:
        assert two_way._session is not world._session and SumoSession.live is two_way._session
        two_way.reset(seed=5)
        for _ in range(20):
            two_way.step((0.5, 0.0))
        assert (two_way.intersection.junction_type, world.intersection.junction_type) == (TWO_WAY_STOP, ALLWAY_STOP)
        world.step((1.0, 0.0))  # back on the all-way stop: the parked episode goes on
        assert SumoSession.live is world._session and world.step_count == 11
        assert world.ego.x > parked_at.x
        two_way.step((0.5, 0.0))  # and the two-way stop's episode goes on too
        assert two_way.step_count == 21
        assert _trajectory(world, 5, 40) == alone
    assert not world._session.closed


def test_restart_gives_a_working_simulation(world):
    world.reset(seed=1)
    starts = world._session.starts
    world._session.restart()
    assert world._session.starts == starts + 1 and world._session.loads == 0
    world.reset(seed=1)
    world.step((0.0, 0.0))
    assert world.step_count == 1
