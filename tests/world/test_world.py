"""The world end to end on real SUMO: SUMO sees the ego, determinism, errors, lifecycle."""

from __future__ import annotations

import json
import logging
import re
import subprocess
import sys
import textwrap

import libsumo
import numpy as np
import pytest

from wisemove_sumo.errors import NetworkFileError, ScenarioError
from wisemove_sumo.json_config import ConfigError, from_mapping, load_json
from wisemove_sumo.world import EpisodeOverError, Outcome, World, WorldConfig, observation
from wisemove_sumo.world.session import SumoSession

HOLD = (-2.0, 0.0)


def test_npc_behind_a_stopped_ego_stops_behind_it(world):
    world.reset(
        seed=0,
        scenario={
            "ego": {"lane": 0, "s": -30.0, "speed": 0.0},
            "npcs": [{"route": "h", "lane": 0, "s": -65.0, "speed": 8.0}],
        },
    )
    libsumo.vehicle.setLaneChangeMode("npc0", 0)  # or it overtakes in the other lane
    for _ in range(150):
        world.step(HOLD)
        assert not world.atoms["collision"]
    npc = world.npc_views[0]
    gap = world.ego_view.s - world.ego_view.length - npc.s
    assert npc.speed < 0.01 and 0.0 < gap < 3.0


def test_npc_at_the_allway_stop_yields_to_an_ego_that_arrived_first(world):
    # The ego waits at its line; the NPC arrives later on the crossing route and stops too.
    world.reset(
        seed=0,
        scenario={
            "ego": {"lane": 0, "s": -1.0, "speed": 0.0},
            "npcs": [{"route": "v", "lane": 0, "s": -25.0, "speed": 6.0}],
        },
    )
    for _ in range(40):
        world.step(HOLD)
    npc_flags = world.npc_flags[0]
    assert npc_flags.in_stop_region and npc_flags.stopped, "the NPC should wait at its stop line"
    assert world.atoms["highest_priority"]
    while world.outcome is Outcome.RUNNING and not world.atoms["past_intersection"]:
        world.step((2.0, 0.0))
        assert not world.npc_flags[0].in_intersection, "the NPC entered while the ego crossed"
    assert world.outcome in (Outcome.RUNNING, Outcome.SUCCESS)
    assert world.npc_views[0].s < 0.0


def test_sumo_errors_and_logged_npc_collisions_are_not_hidden(world, caplog):
    # NPC-NPC collision: npc1 drives at 10 m/s, blind (speed mode 0), into npc0 standing 15.5 m ahead.
    world.reset(
        seed=0,
        scenario={
            "ego": {"lane": 0, "s": -60.0, "speed": 0.0},
            "npcs": [
                {"route": "h", "lane": 1, "s": -20.0, "speed": 0.0},
                {"route": "h", "lane": 1, "s": -40.0, "speed": 10.0},
            ],
        },
    )
    before = world.snapshot()

    def blind_npc1() -> None:  # TraCI's modes and speed are not in SUMO's saved state
        libsumo.vehicle.setSpeedMode("npc1", 0)
        libsumo.vehicle.setLaneChangeMode("npc1", 0)
        libsumo.vehicle.setSpeed("npc1", 10.0)

    def crash_reports() -> list[logging.LogRecord]:
        caplog.clear()
        with caplog.at_level(logging.DEBUG, logger="wisemove_sumo.world.world"):
            for _ in range(30):  # 15.5 m at 10 m/s: contact after about 16 steps
                world.step(HOLD)
        return [r for r in caplog.records if "SUMO reports NPCs npc1 and npc0 colliding" in r.getMessage()]

    blind_npc1()
    reports = crash_reports()
    assert world.npc_collisions >= 1 and len(reports) == world.npc_collisions
    assert {r.levelno for r in reports} == {logging.WARNING}
    assert world.outcome is Outcome.RUNNING and not world.atoms["collision"]  # the ego is not involved

    # The same crash in a lookahead from a snapshot (as MCTS and the shield run) is counted as
    # before, but logged at DEBUG: it is a possible future, replayed in many simulations.
    counted = world.npc_collisions
    world.restore(before)
    blind_npc1()
    with world.imagined():
        reports = crash_reports()
    assert world.npc_collisions == counted and len(reports) == counted
    assert {r.levelno for r in reports} == {logging.DEBUG}
    before.release()

    # A SUMO error inside an episode: an NPC removed behind the world's back cannot be read.
    world.reset(
        seed=0,
        scenario={
            "ego": {"lane": 0, "s": -60.0, "speed": 0.0},
            "npcs": [{"route": "h", "lane": 1, "s": -20.0, "speed": 0.0}],
        },
    )
    assert world.npc_collisions == 0
    starts = world._session.starts
    libsumo.vehicle.remove("npc0")
    caplog.clear()
    with caplog.at_level(logging.ERROR, logger="wisemove_sumo.world.world"):
        world.step(HOLD)
    assert world.outcome is Outcome.SUMO_ERROR and world.truncated and not world.terminated
    messages = [r.getMessage() for r in caplog.records if r.levelno == logging.ERROR]
    assert any(m.startswith("SUMO failed at step 1 of the episode") and "npc0" in m for m in messages), messages
    assert world._session.starts == starts + 1  # SUMO was restarted
    with pytest.raises(EpisodeOverError):
        world.step(HOLD)
    world.reset(seed=3)  # and the next episode runs
    world.step(HOLD)
    assert world.outcome is Outcome.RUNNING and world.step_count == 1


DETERMINISM_SCRIPT = textwrap.dedent("""
    import hashlib, json, sys
    import numpy as np
    from wisemove_sumo.world import World, Outcome
    digest = hashlib.sha256()
    with World() as world:
        for seed in (5, 11):
            obs = world.reset(seed=seed)
            digest.update(obs.tobytes())
            rng = np.random.default_rng(seed)
            while world.outcome is Outcome.RUNNING and world.step_count < 300:
                obs = world.step((float(rng.uniform(-2, 2)), float(rng.uniform(-0.1, 0.1))))
                digest.update(obs.tobytes())
                for v in world.npc_views:
                    digest.update(repr((v.vid, v.x, v.y, v.heading, v.speed)).encode())
            digest.update(world.outcome.value.encode())
    print(digest.hexdigest())
""")


def test_same_seed_and_actions_give_identical_trajectories_in_two_fresh_processes():
    runs = [
        subprocess.run([sys.executable, "-c", DETERMINISM_SCRIPT], capture_output=True, text=True, check=True)
        for _ in range(2)
    ]
    assert runs[0].stdout.strip() and runs[0].stdout == runs[1].stdout


def test_same_seed_twice_in_one_process_gives_the_same_episode(world):
    def episode():
        out = [world.reset(seed=21)]
        for _ in range(80):
            if world.outcome is not Outcome.RUNNING:
                break
            out.append(world.step((0.5, 0.0)))
        return np.stack(out)

    first = episode()
    world.reset(seed=99)  # something else in between
    np.testing.assert_array_equal(first, episode())


def test_advance_builds_the_observation_only_when_read_and_it_matches_step(world):
    def observations(move, read_every):
        world.reset(seed=21, scenario={"ego": {"lane": 0, "s": -60.0, "speed": 5.0}})
        out = []
        for i in range(60):
            result = move((0.0, 0.0))
            if i % read_every == 0:
                out.append(world.observation.copy())
        return result, np.stack(out)

    stepped = observations(world.step, read_every=3)
    advanced = observations(world.advance, read_every=3)
    assert advanced[0] is None and stepped[0] is not None
    np.testing.assert_array_equal(stepped[1], advanced[1])  # lazily built from the same step's state
    snap = world.snapshot()  # taken before the observation of this step was read
    expected = world.observation.copy()
    world.advance((1.0, 0.0))
    np.testing.assert_array_equal(world.restore(snap), expected)
    snap.release()


def test_the_atoms_are_a_read_only_view_that_keeps_its_steps_values(world):
    """Options read `world.atoms` several times a step, so it is a view, not a copy; a view taken at
    one step must still say that step's values after further steps and after a restore."""
    world.reset(seed=3, scenario={"ego": {"lane": 0, "s": -20.0, "speed": 8.0}})
    snap = world.snapshot()
    before = world.atoms
    kept = dict(before)
    with pytest.raises(TypeError):
        before["collision"] = True  # type: ignore[index]
    changed = False
    for _ in range(30):  # brakes into the stop region: its atoms turn true
        world.advance((-1.0, 0.0))
        changed = changed or world.atoms != kept
    assert changed and dict(before) == kept
    during = world.atoms
    world.restore(snap)
    assert dict(before) == kept and dict(world.atoms) == kept and during != kept
    snap.release()


def test_observation_has_the_documented_layout(world):
    obs = world.reset(
        seed=0,
        scenario={
            "ego": {"lane": 1, "s": -30.0, "speed": 4.0},
            "npcs": [{"route": "v", "lane": 0, "s": -20.0, "speed": 0.0}],
        },
    )
    assert obs.shape == (observation.SIZE,) == (len(observation.FIELDS),) and obs.dtype == np.float32
    field = {name: obs[i] for i, name in enumerate(observation.FIELDS)}
    assert field["s"] == pytest.approx(-30.0) and field["v"] == pytest.approx(4.0) and field["lane"] == 1.0
    assert field["atom:in_left_lane"] == 1.0 and field["atom:in_right_lane"] == 0.0
    assert field["veh0:present"] == 1.0 and field["veh0:crossing"] == 1.0 and field["veh1:present"] == 0.0
    ego_x, ego_y = -3.5 - 30.0, 1.75
    assert (field["veh0:dx"], field["veh0:dy"]) == pytest.approx((ego_x - (-1.75), ego_y - (3.5 + 20.0)), abs=1e-4)


def test_timeout_truncates():
    with pytest.raises(ConfigError, match="timeout"):
        WorldConfig(timeout=0.0)
    config = WorldConfig(timeout=1.0)
    with World(config) as short:
        short.reset(seed=0, scenario={"ego": {"lane": 0, "s": -40.0, "speed": 0.0}, "npcs": []})
        for _ in range(10):
            short.step(HOLD)
        assert short.outcome is Outcome.TIMEOUT and short.truncated and not short.terminated


def test_step_after_the_end_raises(world):
    world.reset(seed=0, scenario={"ego": {"lane": 0, "s": 63.0, "speed": 5.0}, "npcs": []})
    world.step((0.0, 0.0))
    world.step((0.0, 0.0))
    assert world.outcome is Outcome.SUCCESS
    with pytest.raises(EpisodeOverError, match=r"call reset\(\)"):
        world.step((0.0, 0.0))


@pytest.mark.parametrize(
    "scenario, message",
    [
        ({"ego": {"lane": 2}}, "ego: bad lane 2 for route 'h'; choose one of [0, 1]."),
        ({"ego": {"speed": -1.0}}, "ego: speed must be >= 0 m/s, got -1.0."),
        ({"ego": {"s": -200.0}}, "ego: s=-200.0 is off the network"),
        ({"ego": {"sped": 3.0}}, "ego: unknown key 'sped'. Did you mean 'speed'?"),
        ({"npcs": [{"route": "x", "lane": 0, "s": -10.0}]}, "npc 0: unknown route 'x'; choose one of ['h', 'v']."),
        ({"npcs": [{"route": "v", "lane": 5, "s": -10.0}]}, "npc 0: bad lane 5 for route 'v'"),
        ({"ego": {"lane": 0, "s": -30.0}, "npcs": [{"route": "h", "lane": 0, "s": -28.0}]}, "npc 0 overlaps ego"),
        ({"npcs": [{"route": "h", "lane": 0, "s": 200.0}]}, "npc 0: s=200.0 is off the network"),
        ({"npc": []}, "scenario: unknown key 'npc'. Did you mean 'npcs'?"),
        ({"npcs": {"route": "h"}}, "scenario: npcs must be a list"),
    ],
)
def test_bad_scenarios_raise_naming_the_vehicle_and_the_reason(world, scenario, message):
    with pytest.raises(ScenarioError) as err:
        world.reset(seed=0, scenario=scenario)
    assert str(err.value).startswith(message)
    world.reset(seed=0)  # and the world still works afterwards
    assert world.outcome is Outcome.RUNNING


@pytest.mark.parametrize(
    "data, message",
    [
        ({"dtt": 0.1}, "WorldConfig: unknown key 'dtt'. Did you mean 'dt'?"),
        ({"dt": "fast"}, "WorldConfig.dt must be a number, got 'fast'."),
        ({"dt": 0.0}, "WorldConfig.dt must be in (0, 1] s, got 0.0."),
        ({"npc_count": [4, 2]}, "WorldConfig.npc_count must be 0 <= low <= high, got [4, 2]."),
        ({"ego": {"a_max": -1}}, "WorldConfig.ego: BicycleParams.a_max must be positive, got -1.0."),
        ({"ego": {"wheelbase": 1.7, "lenght": 4.5}}, "WorldConfig.ego: unknown key 'lenght'. Did you mean 'length'?"),
    ],
)
def test_bad_configs_raise_naming_the_key(data, message):
    with pytest.raises(ConfigError) as err:
        from_mapping(WorldConfig, data)
    assert str(err.value).startswith(message)


def test_config_files(tmp_path):
    path = tmp_path / "world.json"
    path.write_text(json.dumps({"timeout": 30.0, "npc_count": [2, 3]}))
    config = load_json(WorldConfig, path)
    assert config.timeout == 30.0 and config.npc_count == (2, 3)
    with pytest.raises(ConfigError, match="does not exist"):
        load_json(WorldConfig, tmp_path / "missing.json")
    path.write_text("{not json")
    with pytest.raises(ConfigError, match="is not valid JSON"):
        load_json(WorldConfig, path)


def test_missing_network_file_names_the_fix(tmp_path):
    with pytest.raises(
        NetworkFileError, match=re.escape("give WorldConfig (a scenario file's `world`) an existing file")
    ):
        World(WorldConfig(net_file=tmp_path / "nope.net.xml"))


def test_two_worlds_in_one_process_take_turns_without_disturbing_each_other(world):
    world.reset(seed=4)
    for _ in range(20):
        world.step((1.0, 0.0))
    snap = world.snapshot()
    # Compare restored continuations: the original one differs at ~1 in 4 save points (SUMO 1.28), as the
    # state file leaves out the junction's record of approaching vehicles and their waiting times.
    world.restore(snap)
    expected = [world.step((1.0, 0.0)) for _ in range(5)]
    world.restore(snap)
    snap.release()
    with World() as other:  # takes the simulation: `world` is parked meanwhile
        other.reset(seed=8)
        for _ in range(30):
            other.step((0.5, 0.0))
        for want in expected:
            np.testing.assert_array_equal(world.step((1.0, 0.0)), want)
        other.step((0.5, 0.0))  # and back again
    assert SumoSession.live is not None and not SumoSession.live.closed


def test_non_finite_actions_and_closed_worlds_are_refused(world):
    from wisemove_sumo.errors import InvalidActionError, WorldClosedError

    world.reset(seed=0)
    with pytest.raises(InvalidActionError, match="action must be finite") as err:
        world.step((float("nan"), 0.0))
    assert isinstance(err.value, ValueError) and world.step_count == 0
    closed = World()
    closed.close()
    with pytest.raises(WorldClosedError, match="closed"):
        closed.reset(seed=0)
