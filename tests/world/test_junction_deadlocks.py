"""Deadlocks of the all-way stop on real SUMO: a reckless driver queued behind the ego, an ego that
creeps to its stop while SUMO's waiting clock already runs (world version 3), and SUMO's NPCs
yielding to an ego that waits for them (version 4)."""

from __future__ import annotations

import libsumo

from wisemove_sumo.evaluation import evaluate_full_trial
from wisemove_sumo.resources import SUITE_GRAPH
from wisemove_sumo.world import Outcome, World
from wisemove_sumo.world.scenarios import load_scenario


def test_a_reckless_driver_following_the_ego_into_the_junction_does_not_make_it_unclear(world: World):
    """The ego goes first from its line with a reckless driver 1.5 m behind it, which follows it in
    (it does not stop at the line) and pulls out to pass it. It comes after the ego on the ego's own
    road, not across its path: the junction stays clear for the ego and phi2 holds."""
    world.reset(
        seed=0,
        scenario={
            "ego": {"lane": 0, "s": -1.0, "speed": 0.0},
            "npcs": [{"route": "h", "lane": 0, "s": -7.0, "speed": 0.0, "profile": "reckless"}],
        },
    )
    a_max = world.config.ego.a_max
    follower_inside_with_ego = 0
    while world.outcome is Outcome.RUNNING and not world.atoms["past_intersection"]:
        world.step((a_max, 0.0))
        npc_inside = bool(world.npc_flags) and world.npc_flags[0].in_intersection
        if npc_inside and world.atoms["in_intersection"]:
            follower_inside_with_ego += 1
            assert world.atoms["intersection_is_clear"]
    assert follower_inside_with_ego > 0  # the placement does what it is for: both were in the junction
    assert world.outcome is Outcome.RUNNING and world.violated_rule is None


def placed_in_the_junction(world: World, route: str, lane: int) -> bool:
    """intersection_is_clear for the ego stopped at its line and one NPC 6 m into the junction."""
    world.reset(
        seed=0,
        scenario={
            "ego": {"lane": 0, "s": -1.0, "speed": 0.0},
            "npcs": [{"route": route, "lane": lane, "s": 6.0, "speed": 5.0}],
        },
    )
    assert world.npc_flags[0].in_intersection
    return world.atoms["intersection_is_clear"]


def test_who_in_the_junction_makes_it_unclear_for_the_ego(world: World):
    """The other side of `beside_or_behind`: a vehicle across the ego's path counts, and so does one
    ahead of the ego in its own lane; one in the other lane of the ego's road does not."""
    assert not placed_in_the_junction(world, "v", 0)
    assert not placed_in_the_junction(world, "h", 0)
    assert placed_in_the_junction(world, "h", 1)


def test_an_ego_that_creeps_to_its_stop_keeps_the_turn_of_sumos_waiting_clock(world: World):
    """The ego creeps in its stop region at 0.05 m/s (below SUMO's halting speed, above `stopped`)
    while a crossing NPC arrives and stops at its line; then the ego stops. By SUMO's waiting clock
    the ego has waited longer, so its turn comes first (world version 2 started the ego's clock at
    its stop and gave the NPC the turn, the ruling that left `rush` seed 8,000,024 standing still:
    SUMO's NPCs yielded to the ego and the ego to them). Then the ego crosses with the NPC held."""
    world.reset(
        seed=0,
        scenario={
            "ego": {"lane": 0, "s": -2.0, "speed": 0.05},
            "npcs": [{"route": "v", "lane": 0, "s": -15.0, "speed": 6.0, "profile": "aggressive"}],
        },
    )
    for _ in range(60):  # creeping until the NPC has come to a stop at its line
        world.step((0.0, 0.0))
        if world.npc_flags[0].stopped:
            break
    assert world.npc_flags[0].stopped and world.npc_flags[0].in_stop_region
    assert not world.ego_state.has_stopped_in_stop_region and world.ego_state.waited > 10  # SUMO's clock runs
    a_max = world.config.ego.a_max
    world.step((-a_max, 0.0))  # the ego stops
    assert world.ego_state.has_stopped_in_stop_region
    assert world.ego_state.waited > world.npc_states["npc0"].waited
    assert world.highest_priority and "npc0" in world.held
    while world.outcome is Outcome.RUNNING and not world.atoms["past_intersection"]:
        world.step((a_max, 0.0))
    assert world.violated_rule is None and world.atoms["past_intersection"]


def test_npcs_that_keep_the_rule_at_a_stop_ignore_the_ego_at_the_junction(world: World):
    """The world arbitrates between the ego and them (`world.right_of_way`); a reckless driver, which
    the world does not hold, keeps seeing the ego."""
    world.reset(
        seed=0,
        scenario={
            "ego": {"lane": 0, "s": -30.0, "speed": 0.0},
            "npcs": [
                {"route": "v", "lane": 0, "s": -20.0, "speed": 0.0},
                {"route": "v", "lane": 1, "s": -20.0, "speed": 0.0, "profile": "reckless"},
            ],
        },
    )

    def ignored() -> dict[str, str]:
        return {v.vid: libsumo.vehicle.getParameter(v.vid, "junctionModel.ignoreIDs") for v in world.npc_views}

    assert sorted(ignored().values()) == ["", "ego"]
    assert ignored()[next(vid for vid, p in world.npc_profiles.items() if p == "reckless")] == ""
    # The parameter is in SUMO's saved state (speed modes are not: the world sets those again), so
    # MCTS and the shield's lookahead see the same NPCs from a restored snapshot.
    before, snap = ignored(), world.snapshot()
    world.step((0.0, 0.0))
    world.restore(snap)
    snap.release()
    assert ignored() == before


def test_a_priority_roads_npc_keeps_seeing_the_ego():
    with World(load_scenario("two-way-stop").config) as world:
        world.reset(
            seed=0,
            scenario={
                "ego": {"lane": 0, "s": -30.0, "speed": 0.0},
                "npcs": [{"route": "v", "lane": 0, "s": -20.0, "speed": 5.0}],
            },
        )
        assert not world.npc_views[0].route.must_stop
        assert libsumo.vehicle.getParameter(world.npc_views[0].vid, "junctionModel.ignoreIDs") == ""


def test_sumos_npcs_do_not_stand_yielding_to_an_ego_that_waits_for_them():
    """`rush` seed 8,000,460 with the suite-trained set and the shield: the ego stops at its line
    at 15 s; an NPC that by both clocks waited longer stood at its line for the rest of the minute,
    its speed without TraCI 0 (SUMO yielding it to the ego), and the episode timed out (version 3)."""
    (episode,) = evaluate_full_trial(str(SUITE_GRAPH), "rl", [8_000_460], scenario="rush", shield=True)
    assert episode["outcome"] == "success", episode["outcome"]
