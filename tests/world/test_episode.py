"""EpisodeState: one object for the Python side of an episode; a copy is independent where a step mutates."""

from __future__ import annotations

import dataclasses

from wisemove_sumo.verifier import MonitorBank
from wisemove_sumo.world import ATOMS, TRAFFIC_RULES, EpisodeState, Outcome
from wisemove_sumo.world.vehicles import DiscreteState


def test_a_copy_does_not_share_what_a_step_changes_in_place():
    episode = EpisodeState(
        rules=MonitorBank(TRAFFIC_RULES, atoms=ATOMS),
        npc_routes={"npc0": "h"},
        npc_states={"npc0": DiscreteState()},
        step_count=3,
    )
    twin = episode.copy()
    assert [
        getattr(twin, f.name) == getattr(episode, f.name) for f in dataclasses.fields(EpisodeState) if f.name != "rules"
    ] == [True] * (len(dataclasses.fields(EpisodeState)) - 1)
    twin.npc_routes.pop("npc0")
    twin.npc_states["npc0"] = DiscreteState(True, True, 4)
    twin.rules.step(twin.rules.bits({a: a == "in_intersection" for a in ATOMS}))  # phi2 and phi3 fail
    twin.step_count += 1
    assert episode.npc_routes == {"npc0": "h"} and episode.npc_states == {"npc0": DiscreteState()}
    assert episode.rules.verdicts != twin.rules.verdicts and episode.step_count == 3


def test_a_new_episode_is_not_started_and_running():
    episode = EpisodeState(rules=MonitorBank(TRAFFIC_RULES, atoms=ATOMS))
    assert not episode.started and episode.outcome is Outcome.RUNNING and episode.ego is None
    assert episode.held == frozenset() and episode.npc_collisions == 0 and episode.observation is None
