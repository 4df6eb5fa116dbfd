"""The process's one SUMO session: its command line, sharing between worlds, conflicts, restarts."""

from __future__ import annotations

import dataclasses

import pytest

from wisemove_sumo.errors import SessionConflictError, WiseMoveError
from wisemove_sumo.world import World, WorldConfig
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


def test_worlds_share_the_session_and_a_different_setup_is_refused(world):
    with World() as other:
        assert other._session is world._session
    with pytest.raises(SessionConflictError, match="another set-up") as err:
        World(dataclasses.replace(WorldConfig(), dt=0.05))
    assert isinstance(err.value, RuntimeError) and isinstance(err.value, WiseMoveError)
    assert SumoSession._current is world._session and not world._session.closed


def test_restart_gives_a_working_simulation(world):
    world.reset(seed=1)
    starts = world._session.starts
    world._session.restart()
    assert world._session.starts == starts + 1 and world._session.loads == 0
    world.reset(seed=1)
    world.step((0.0, 0.0))
    assert world.step_count == 1
