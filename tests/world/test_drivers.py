"""Driver profiles on real SUMO: a reckless NPC runs its stop line, a cautious one waits longer."""

from __future__ import annotations

import pytest

from wisemove_sumo.errors import ScenarioError
from wisemove_sumo.world import Outcome, World
from wisemove_sumo.world.config import RECKLESS_SPEED_MODE, WorldConfig

EGO_HAS_THE_WAY = {"ego": {"lane": 0, "s": -1.0, "speed": 0.0}}
"""The ego stopped at its line, alone: it gains the right of way on the first step."""


def crossing(profile: str, s: float = -40.0, speed: float = 8.0) -> dict:
    return {**EGO_HAS_THE_WAY, "npcs": [{"route": "v", "lane": 0, "s": s, "speed": speed, "profile": profile}]}


def run_npc(world: World, scenario: dict, steps: int = 100) -> dict:
    """Per-step facts of npc0 while it is on the network, the ego standing still."""
    world.reset(seed=0, scenario=scenario)
    facts = {"stopped_in_region": 0, "held": 0, "entered_with_ego_way": False, "entered_at": None, "profile": None}
    facts["profile"] = world.npc_profiles["npc0"]
    for _ in range(steps):
        if world.outcome is not Outcome.RUNNING:
            break
        world.step((0.0, 0.0))
        if "npc0" not in world.npc_states:
            break
        f = world.npc_flags[0]
        facts["stopped_in_region"] += f.in_stop_region and f.stopped
        facts["held"] += "npc0" in world.held
        if f.in_intersection and facts["entered_at"] is None:
            facts["entered_at"] = world.time
            facts["entered_with_ego_way"] = world.highest_priority
    return facts


def test_a_reckless_npc_runs_its_stop_line_while_the_ego_has_the_way(world):
    facts = run_npc(world, crossing("reckless"))
    assert facts["profile"] == "reckless"
    assert facts["stopped_in_region"] == 0  # never stopped in its stop region
    assert facts["held"] == 0  # the world's right-of-way holding leaves it alone
    assert facts["entered_at"] is not None and facts["entered_with_ego_way"]  # crossed out of turn


def test_an_aggressive_npc_in_the_same_placement_keeps_the_rule(world):
    facts = run_npc(world, crossing("aggressive"))
    assert facts["stopped_in_region"] > 0 and facts["held"] > 0
    assert facts["entered_at"] is None  # still waiting for the ego, which never goes


def test_the_reckless_speed_mode_is_put_back_after_a_restore(world):
    import libsumo

    world.reset(seed=0, scenario=crossing("reckless"))
    snap = world.snapshot()
    world.step((0.0, 0.0))
    world.restore(snap)
    assert libsumo.vehicle.getSpeedMode("npc0") == RECKLESS_SPEED_MODE
    snap.release()


def test_a_cautious_npc_waits_at_its_line_longer_than_an_aggressive_one(world):
    alone = {"ego": {"lane": 0, "s": -60.0, "speed": 0.0}}
    waits = {}
    for profile in ("aggressive", "cautious"):
        scenario = {**alone, "npcs": [{"route": "v", "lane": 0, "s": -30.0, "speed": 8.0, "profile": profile}]}
        facts = run_npc(world, scenario, steps=150)
        assert facts["entered_at"] is not None  # both cross in the end (no one else there)
        waits[profile] = facts["stopped_in_region"]
    # Measured on SUMO 1.28: 1 step for aggressive, 30 (its vType's jmAllwayStopWait = 3 s) for cautious.
    assert waits["cautious"] >= waits["aggressive"] + 20


def test_an_unknown_profile_in_a_placement_is_named_with_the_close_match(world):
    with pytest.raises(ScenarioError, match=r"npc 0: Unknown driver profile 'recless'\. Did you mean 'reckless'\?"):
        world.reset(seed=0, scenario=crossing("recless"))


def test_a_single_profile_mix_draws_nothing_and_a_mix_draws_every_profile():
    import dataclasses

    from wisemove_sumo.world.config import STANDARD_PROFILES

    mix = tuple(dataclasses.replace(p, share=1 / 3) for p in STANDARD_PROFILES.values())
    with World(WorldConfig(npc_count=(6, 6), drivers=mix, name="mix")) as w:
        seen = set()
        for seed in range(8):
            w.reset(seed=seed)
            seen.update(w.npc_profiles.values())
            for vid in w.npc_profiles:
                assert w.npc_vtype(vid) == w.npc_profiles[vid]
        assert seen == {"aggressive", "cautious", "reckless"}
