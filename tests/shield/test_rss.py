"""The RSS shield (Intel's ad-rss behind the shield interface) on placed scenarios in real SUMO: it
brakes for a stopped leader, leaves a free road alone, restricts an ego without the way that could
no longer stop before a junction a priority NPC is coming to, and is deterministic; without ad-rss
the factory says how to install it."""

from __future__ import annotations

import importlib.util
import sys

import pytest

from wisemove_sumo.errors import ConfigError, MissingExtraError
from wisemove_sumo.shield import SHIELD_KINDS, Shield, make_shield
from wisemove_sumo.shield.rss import LONGITUDINAL, RSS_EXTRA, RssShield
from wisemove_sumo.world import Outcome, World, load_scenario

needs_ad_rss = pytest.mark.skipif(
    importlib.util.find_spec("ad_rss") is None, reason=f"ad-rss is not installed ({RSS_EXTRA})"
)
CRUISE = 10.0


def throttle(world) -> tuple[float, float]:
    """Full throttle up to 10 m/s, wheels straight."""
    return (world.config.ego.a_max if world.ego.v < CRUISE else 0.0, 0.0)


def run(world, scenario, shielded: bool, steps: int):
    """`steps` world steps of `throttle` (fewer if the episode ends); returns the shield and its decisions."""
    world.reset(seed=0, scenario=scenario)
    shield = RssShield(world)
    decisions = []
    for _ in range(steps):
        if world.outcome is not Outcome.RUNNING:
            break
        if shielded:
            decisions.append(shield.step(throttle(world)))
        else:
            world.advance(throttle(world))
    return shield, decisions


APPROACH = {"lane": 0, "s": -40.0, "speed": 10.0}
"""The ego 40 m before its line at 10 m/s: it can stop before the junction for 14 m more."""


@needs_ad_rss
def test_a_stopped_leader_close_ahead_is_braked_for_from_the_first_step(world):
    """The leader, standing 15.5 m ahead of the ego at 10 m/s, sets off as the ego brakes (SUMO drives it)."""
    leader = {"route": "h", "lane": 0, "s": -25.0, "speed": 0.0}
    scenario = {"ego": {"lane": 0, "s": -45.0, "speed": 10.0}, "npcs": [leader]}
    run(world, scenario, shielded=False, steps=40)
    assert world.outcome is Outcome.COLLISION  # the leader is a real threat
    _, decisions = run(world, scenario, shielded=True, steps=40)
    first = decisions[0]
    assert first.intervened and first.reasons == (LONGITUDINAL,)
    assert first.action == (-world.config.ego.a_max, 0.0)
    assert len(decisions) == 40 and world.outcome is Outcome.RUNNING
    assert sum(d.intervened for d in decisions) > 1


@needs_ad_rss
def test_a_free_road_passes_unchanged(world):
    shield, decisions = run(world, {"ego": APPROACH, "npcs": []}, shielded=True, steps=30)
    assert len(decisions) == 30 and shield.interventions == 0
    assert all(not d.intervened and d.action in ((world.config.ego.a_max, 0.0), (0.0, 0.0)) for d in decisions)


@needs_ad_rss
def test_a_car_in_the_other_lane_is_no_threat(world):
    beside = {"route": "h", "lane": 1, "s": -30.0, "speed": 10.0}
    shield, decisions = run(world, {"ego": APPROACH, "npcs": [beside]}, shielded=True, steps=30)
    assert len(decisions) == 30 and shield.interventions == 0


@needs_ad_rss
@pytest.mark.parametrize("scenario", ["paper", "two-way-stop"])
def test_a_crossing_npc_with_priority_restricts_an_ego_that_could_no_longer_stop(world, scenario):
    """The ego without the way (at the all-way stop it has not stopped; at the two-way stop a
    priority-road NPC always has it) keeps coming: RSS brakes it where it could still just stop
    before the junction, for an NPC that could be there while the ego crosses, and not for one
    far away."""
    own = None if scenario == "paper" else World(load_scenario(scenario).config)
    junction_world = own or world
    try:
        near = {"route": "v", "lane": 0, "s": -20.0, "speed": 0.0}
        shield, decisions = run(junction_world, {"ego": APPROACH, "npcs": [near]}, shielded=True, steps=20)
        braked = [d for d in decisions if d.intervened]
        assert braked and all(d.reasons == (LONGITUDINAL,) for d in braked)
        assert braked[0].action[0] == -junction_world.config.ego.a_max
        assert not junction_world.highest_priority
        far = {**near, "s": -65.0}
        shield, decisions = run(junction_world, {"ego": APPROACH, "npcs": [far]}, shielded=True, steps=20)
        assert shield.interventions == 0
    finally:
        if own is not None:
            own.close()


@needs_ad_rss
def test_the_rss_shield_is_deterministic(world):
    scenario = {"ego": APPROACH, "npcs": [{"route": "v", "lane": 0, "s": -20.0, "speed": 3.0}]}
    first = run(world, scenario, shielded=True, steps=80)[1]
    again = run(world, scenario, shielded=True, steps=80)[1]
    assert first == again and any(d.intervened for d in first)


@needs_ad_rss
def test_the_factory_makes_each_kind_and_names_the_kinds_on_a_typo(world):
    assert type(make_shield("ours", world)) is Shield
    assert isinstance(make_shield("rss", world), RssShield)
    with pytest.raises(ConfigError, match=r"Unknown shield kind 'rs'.*ours, rss.*Did you mean 'rss'"):
        make_shield("rs", world)
    assert SHIELD_KINDS == ("ours", "rss")


def test_without_ad_rss_the_rss_shield_says_how_to_install_it(world, monkeypatch):
    monkeypatch.setitem(sys.modules, "ad_rss", None)  # `import ad_rss` now raises ImportError
    with pytest.raises(MissingExtraError, match=r'pip install "wisemove_sumo\[rss\]"') as caught:
        make_shield("rss", world)
    assert RSS_EXTRA in str(caught.value)
    assert type(make_shield("ours", world)) is Shield  # our shield needs no extra


@needs_ad_rss
def test_with_the_way_rss_does_not_brake_for_a_reckless_driver_running_its_line(world):
    """RSS takes the right of way as given (docs/rss.md): the reckless driver could stop when the
    ego got the way, so its not stopping is its fault, and RSS lets the ego go; our shield waits."""
    reckless = {"route": "v", "lane": 0, "s": -30.0, "speed": 10.0, "profile": "reckless"}
    scenario = {"ego": {"lane": 0, "s": -1.0, "speed": 0.0}, "npcs": [reckless]}
    shield, _ = run(world, scenario, shielded=True, steps=300)
    assert (world.outcome, world.violated_rule) == (Outcome.VIOLATION, "phi2")
    assert shield.interventions == 0
    world.reset(seed=0, scenario=scenario)
    ours = Shield(world)
    for _ in range(300):
        if world.outcome is not Outcome.RUNNING:
            break
        ours.step(throttle(world))
    assert world.outcome is Outcome.SUCCESS


def _responses(env, seed: int, imagine: bool) -> list[tuple]:
    """The RSS responses of an episode's executed steps under the manual rules, the episode saved
    and restored before every decision; with `imagine`, every option is first run in imagined
    steps from there (as MCTS does), each from the restored snapshot."""
    from wisemove_sumo.hierarchy import ManualPolicy

    responses: list[tuple] = []

    def record(alias: str, shielded: bool) -> None:
        r = env.shield.last_response
        limits = r.acceleration_restrictions.longitudinal_range
        responses.append((r.is_safe, float(limits.minimum.mAcceleration), float(limits.maximum.mAcceleration)))

    policy = ManualPolicy(env.graph)
    env.reset(seed=seed)
    done = False
    while not done:
        snap = env.snapshot()
        choice = policy.choose(env)
        if choice is None:
            break
        for other in range(env.action_space.n) if imagine else ():
            with env.imagined():
                env.step(other)
            env.restore(snap)
        env.restore(snap)
        env.on_world_step = record
        _, _, terminated, truncated, _ = env.step(choice)
        env.on_world_step = None
        done = terminated or truncated
    return responses


@needs_ad_rss
def test_imagined_steps_leave_rss_s_memory_as_it_was_at_the_snapshot():
    """RSS remembers each constellation's last safe state; steps imagined from a snapshot (MCTS's
    simulations) must not change the responses of the executed steps after the restore. On `mixed`
    seed 105 under the manual rules RSS finds dangerous steps, where the memory decides: without
    `RssShield.recall` the imagined steps changed the responses after them (in 17 of 47 episodes
    of `mixed` seeds 100-121 and `rush` 105-129), with it in none."""
    from wisemove_sumo.hierarchy import HighLevelEnv

    with HighLevelEnv("manual", scenario="mixed", shield="rss") as env:
        plain = _responses(env, 105, imagine=False)
        imagined = _responses(env, 105, imagine=True)
    assert any(not safe for safe, *_ in plain)  # the memory matters on this seed
    assert imagined == plain


@needs_ad_rss
def test_the_ego_s_object_made_once_a_step_gives_the_constellations_made_pair_by_pair():
    """`world_model` makes the ego's RSS object once a step for each kind (crossing or not) and every
    constellation copies it; on `mixed` seed 105 under the manual rules each step's constellations
    are those made for each NPC on its own, the ego's object made afresh for it."""
    from wisemove_sumo.hierarchy import HighLevelEnv, ManualPolicy

    with HighLevelEnv("manual", scenario="mixed", shield="rss") as env:
        policy = ManualPolicy(env.graph)
        env.reset(seed=105)
        steps_with_pairs = 0

        def record(alias: str, shielded: bool) -> None:
            nonlocal steps_with_pairs
            shield = env.shield
            model = [str(c) for c in shield.world_model().constellations]
            ego = shield.world.ego_view
            alone = [shield._constellation(ego, npc, {}) for npc in shield.world.npc_views]
            assert model == [str(c) for c in alone if c is not None]
            steps_with_pairs += len(model) > 1

        env.on_world_step = record
        while (choice := policy.choose(env)) is not None:
            _, _, terminated, truncated, _ = env.step(choice)
            if terminated or truncated:
                break
    assert steps_with_pairs > 0
