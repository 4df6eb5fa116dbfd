"""Scenarios: the builder's checks and draws (no SUMO), and explicit placements set up as written (issue 14).

Geometry: route h drives east along y = -1.75 (lane 0) and +1.75 (lane 1), its stop line at
x = -3.5; s is a front bumper's distance past that line; every car is 4.5 m long.
"""

from __future__ import annotations

import numpy as np
import pytest

from wisemove_sumo.errors import ScenarioError
from wisemove_sumo.world import Outcome, WorldConfig
from wisemove_sumo.world.intersection import load_intersection
from wisemove_sumo.world.scenario import ScenarioBuilder

CONFIG = WorldConfig()


@pytest.fixture(scope="module")
def builder() -> ScenarioBuilder:
    return ScenarioBuilder(CONFIG, load_intersection(CONFIG.net_file, CONFIG.route_file))


def test_written_positions_are_fixed_and_drawn_ones_are_not(builder):
    ego, npcs = builder.build(
        {"ego": {"lane": 1, "s": -30.0}, "npcs": [{"route": "v", "lane": 0, "s": -10.0}, {}]}, np.random.default_rng(0)
    )
    assert (ego.lane, ego.s, ego.fixed) == (1, -30.0, True)
    assert (npcs[0].route, npcs[0].lane, npcs[0].s, npcs[0].fixed) == ("v", 0, -10.0, True)
    assert not npcs[1].fixed
    ego, npcs = builder.build({"ego": {"s": -30.0}}, np.random.default_rng(0))  # lane drawn
    assert not ego.fixed and not any(p.fixed for p in npcs)
    ego, npcs = builder.build(None, np.random.default_rng(0))
    assert not ego.fixed and not any(p.fixed for p in npcs)


def test_the_same_seed_draws_the_same_placements(builder):
    first = builder.build(None, np.random.default_rng(42))
    assert builder.build(None, np.random.default_rng(42)) == first
    assert builder.build(None, np.random.default_rng(43)) != first


def test_drawn_npcs_keep_the_safe_start_gap(builder):
    for seed in range(50):
        ego, npcs = builder.build(None, np.random.default_rng(seed))
        vehicles = [ego, *npcs]
        for a in vehicles:
            for b in vehicles:
                if a is b or a.route != b.route or a.lane != b.lane or a.s >= b.s:
                    continue
                gap = b.s - 4.5 - a.s  # a follows b
                if a is not ego:
                    assert gap >= CONFIG.npc_gap + CONFIG.npc_headway * a.speed - 1e-9


def test_unknown_keys_suggest_the_closest(builder):
    with pytest.raises(ScenarioError, match=r"npc 0: unknown key 'rout'\. Did you mean 'route'\?"):
        builder.build({"npcs": [{"rout": "h"}]}, np.random.default_rng(0))
    with pytest.raises(ScenarioError, match=r"ego: unknown key 'zzz'\. Allowed keys"):
        builder.build({"ego": {"zzz": 1}}, np.random.default_rng(0))


def test_overlapping_written_placements_are_refused(builder):
    # Fronts 4 m apart: the 4.5 m cars overlap by 0.5 m.
    with pytest.raises(ScenarioError, match=r"npc 0 overlaps ego"):
        builder.build(
            {
                "ego": {"lane": 0, "s": -40.0, "speed": 8.0},
                "npcs": [{"route": "h", "lane": 0, "s": -36.0, "speed": 8.0}],
            },
            np.random.default_rng(0),
        )


def _leader_scenario(npc_s: float, speed: float = 8.0) -> dict:
    return {
        "ego": {"lane": 0, "s": -40.0, "speed": speed},
        "npcs": [{"route": "h", "lane": 0, "s": npc_s, "speed": speed}],
    }


def test_a_leader_eight_and_a_half_metres_ahead_at_the_same_speed_is_set_up(world):
    # Issue 14: SUMO refused this one (ego 8 m/s, 8.5 m behind a leader at 8 m/s).
    # The NPC's rear bumper is at -27 - 4.5 = -31.5, 8.5 m ahead of the ego's front at -40; the
    # safe gap at 8 m/s is 2 + 0.5 * 8 = 6 m (predicates.TOO_CLOSE_*): ahead, not too close.
    world.reset(seed=0, scenario=_leader_scenario(-27.0))
    npc = world.npc_views[0]
    assert (npc.s, npc.speed, npc.lane) == (pytest.approx(-27.0, abs=1e-9), pytest.approx(8.0), 0)
    assert world.leader.gap == pytest.approx(8.5, abs=1e-9)
    assert world.atoms["veh_ahead"] and not world.atoms["veh_ahead_too_close"]
    assert world.outcome is Outcome.RUNNING
    world.step((0.0, 0.0))
    assert world.npc_views[0].s > -27.0  # and SUMO drives it on


@pytest.mark.parametrize("npc_s, gap", [(-32.5, 3.0), (-35.0, 0.5)])
def test_closer_leaders_are_set_up_and_too_close(world, npc_s, gap):
    world.reset(seed=0, scenario=_leader_scenario(npc_s))
    assert world.npc_views[0].s == pytest.approx(npc_s, abs=1e-9)
    assert world.leader.gap == pytest.approx(gap, abs=1e-9)
    assert world.atoms["veh_ahead"] and world.atoms["veh_ahead_too_close"]  # gap < 6 m
    assert not world.atoms["collision"]


def test_a_fast_ego_behind_a_stopped_npc_is_set_up(world):
    # Ego at 11 m/s, 7.5 m behind a standing NPC (rear at -8 - 4.5 = -12.5, ego front at -20).
    world.reset(
        seed=0,
        scenario={
            "ego": {"lane": 0, "s": -20.0, "speed": 11.0},
            "npcs": [{"route": "h", "lane": 0, "s": -8.0, "speed": 0.0}],
        },
    )
    assert world.leader.gap == pytest.approx(7.5, abs=1e-9) and world.npc_views[0].speed == 0.0
    assert world.ego.v == 11.0 and world.atoms["veh_ahead"] and not world.atoms["collision"]


def test_a_moving_npc_right_at_its_stop_line_is_set_up(world):
    # SUMO refuses a moving insertion this close to an unprioritised junction; a written one stands.
    world.reset(
        seed=0,
        scenario={
            "ego": {"lane": 0, "s": -40.0, "speed": 0.0},
            "npcs": [{"route": "v", "lane": 0, "s": -1.0, "speed": 6.0}],
        },
    )
    npc = world.npc_views[0]
    assert npc.s == pytest.approx(-1.0, abs=1e-9) and npc.speed == pytest.approx(6.0)


def test_forced_placements_snapshot_and_restore_exactly(world):
    world.reset(seed=0, scenario=_leader_scenario(-27.0))
    snap = world.snapshot()
    runs = []
    for _ in range(2):
        world.restore(snap)
        runs.append([world.step((-1.0, 0.0)).tobytes() for _ in range(20)])
    snap.release()
    assert runs[0] == runs[1]
