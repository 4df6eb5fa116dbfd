"""The rules of a general junction, monitored as LTL, on real SUMO at generated junctions: passing the
stop line on red breaks `stop_at_red` and on yellow or green does not; entering before a priority foe
inside the critical gap breaks `yield_to_priority` and outside it does not; phi2 counts a vehicle
on a conflicting path in the junction and not one on a path that never meets the ego's; and phi2's
parts say who broke it (`world.traffic_rules`, docs/junctions.md "The rules at any junction")."""

from __future__ import annotations

import libsumo
import pytest
from junction_scenes import world_at

from wisemove_sumo.metrics import EpisodeMetrics
from wisemove_sumo.verifier import Verdict
from wisemove_sumo.world import Outcome, World
from wisemove_sumo.world.junctions.network import read_junctions
from wisemove_sumo.world.predicates import junction_clear_for

pytestmark = pytest.mark.usefixtures("own_cache")

GO = (2.0, 0.0)
"""The ego's control in these scenes: on into the junction."""
KEEP = (0.0, 0.0)


def until_inside(world: World, action=GO, steps: int = 100) -> None:
    """Steps until the ego is in the junction or the episode ends."""
    for _ in range(steps):
        if world.atoms["in_intersection"] or world.outcome is not Outcome.RUNNING:
            return
        world.step(action)
    raise AssertionError("the ego never reached the junction")


def broken(world: World) -> set[str]:
    """The monitored properties whose verdict is false."""
    rules = world.rules
    return {name for name, verdict in zip(rules.names, rules.verdicts, strict=True) if verdict is Verdict.FALSE}


@pytest.mark.parametrize(("letter", "red"), [("r", True), ("u", True), ("y", False), ("G", False)])
def test_passing_the_stop_line_on_red_or_red_yellow_breaks_the_red_rule_and_on_yellow_or_green_not(
    generated_nets, letter, red
):
    with world_at(generated_nets["grid-tls"], ("A1B1", "straight")) as world:
        link = next(
            k
            for k in read_junctions(world.config.net_file)["B1"].links
            if (k.from_lane, k.to_lane) == ("A1B1_0", "B1C1_0")
        )
        world.reset(seed=0, scenario={"ego": {"lane": 0, "s": -3.0, "speed": 8.0}, "npcs": []})
        state = libsumo.trafficlight.getRedYellowGreenState(link.tls)
        libsumo.trafficlight.setRedYellowGreenState(
            link.tls, state[: link.tls_index] + letter + state[link.tls_index + 1 :]
        )
        world.step(KEEP)
        assert world.atoms["red_light"] is red and not world.atoms["in_intersection"]
        until_inside(world, KEEP)  # 8 m/s: too fast to stop for the yellow at 3 m/s^2
        assert ("stop_at_red" in broken(world)) is red
        if not red:
            assert world.outcome is Outcome.RUNNING and world.violated_rule is None


@pytest.mark.parametrize(("npc_s", "npc_speed", "in_gap"), [(-30.0, 10.0, True), (-90.0, 0.0, False)])
def test_entering_before_a_priority_foe_within_the_gap_breaks_the_gap_rule_and_outside_it_not(
    generated_nets, npc_s, npc_speed, in_gap
):
    with world_at(generated_nets["grid-two-way-stop"], ("A1B1", "straight")) as world:
        npc = {"route": "B0B1>B1B2", "lane": 0, "s": npc_s, "speed": npc_speed}
        world.reset(seed=0, scenario={"ego": {"lane": 0, "s": -0.5, "speed": 0.0}, "npcs": [npc]})
        world.step(KEEP)
        assert world.atoms["priority_foe_in_gap"] is in_gap and world.atoms["has_stopped_in_stop_region"]
        until_inside(world)
        assert ("yield_to_priority" in broken(world)) is in_gap
        if in_gap:
            assert (world.outcome, world.violated_rule) == (Outcome.VIOLATION, "yield_to_priority")
        else:
            assert world.outcome is Outcome.RUNNING


EGO_ON_THE_MAJOR_ROAD = ("B0B1", "straight")
"""Northbound on the generated priority grid's major road (link `B0B1_0 -> B1B2_0`, state `M`)."""


@pytest.mark.parametrize(
    ("route", "shares"),
    [
        ("B2B1>B1A1", False),  # the opposite right turn: not a foe of the ego's link
        ("B2B1>B1B0", False),  # the opposite straight on: not a foe either
        ("A1B1>B1C1", True),  # the minor road's straight on: crosses the ego's path
    ],
)
def test_phi2_counts_a_vehicle_in_the_junction_on_a_conflicting_path_and_not_one_on_a_path_that_never_meets_the_egos(
    generated_nets, route, shares
):
    with world_at(generated_nets["grid-priority"], EGO_ON_THE_MAJOR_ROAD) as world:
        npc = {"route": route, "lane": 0, "s": 2.0, "speed": 4.0, "profile": "reckless"}
        world.reset(seed=0, scenario={"ego": {"lane": 0, "s": -1.0, "speed": 6.0}, "npcs": [npc]})
        assert world.npc_flags[0].in_intersection
        until_inside(world, KEEP)
        assert world.atoms["intersection_is_clear"] is not shares
        assert not junction_clear_for(world.ego_view, world.npc_views, world.npc_flags)  # the packaged meaning
        assert ("phi2_ego" in broken(world)) is shares
        if shares:
            assert (world.outcome, world.violated_rule, world.violated_property) == (
                Outcome.VIOLATION,
                "phi2",
                "phi2_ego",
            )


@pytest.mark.parametrize(("npc_s", "by", "part"), [(-12.0, "other", "phi2_other"), (3.0, "ego", "phi2_ego")])
def test_phi2s_parts_say_who_broke_it_a_foe_coming_in_after_the_ego_or_the_ego_coming_into_a_shared_junction(
    generated_nets, npc_s, by, part
):
    with world_at(generated_nets["grid-priority"], EGO_ON_THE_MAJOR_ROAD) as world:
        npc = {"route": "A1B1>B1C1", "lane": 0, "s": npc_s, "speed": 10.0, "profile": "reckless"}
        world.reset(seed=0, scenario={"ego": {"lane": 0, "s": -0.5, "speed": 6.0}, "npcs": [npc]})
        metrics = EpisodeMetrics(world)
        metrics.start()
        for _ in range(60):
            world.step(KEEP)
            metrics.step()
            if world.outcome is not Outcome.RUNNING:
                break
        assert (world.outcome, world.violated_rule, world.violated_property) == (Outcome.VIOLATION, "phi2", part)
        assert metrics.result()["violation"]["at_fault"] == by
