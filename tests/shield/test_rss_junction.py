"""The RSS shield at junctions other than the packaged crossing, on real SUMO: square four-arm
junctions built by the junction suite's netconvert recipe, placed scenes. Each constellation kind
RSS is given there (same direction along a turning path, opposite direction on a two-way road, an
intersection with the foe's, the ego's or the same priority, read from the junction's rule) and what
RSS does with it."""

from __future__ import annotations

import importlib.util

import pytest

from wisemove_sumo.shield.rss import LONGITUDINAL, RSS_EXTRA, RssShield
from wisemove_sumo.world import World, WorldConfig
from wisemove_sumo.world.junction_suite import ArmSpec, JunctionSpec, build

pytestmark = pytest.mark.skipif(
    importlib.util.find_spec("ad_rss") is None, reason=f"ad-rss is not installed ({RSS_EXTRA})"
)
SQUARE = (0.0, 90.0, 180.0, 270.0)
"""Arm angles: A0 north, A1 east, A2 south, A3 west; one lane each way, so every road is two-way."""


@pytest.fixture(scope="module")
def nets(tmp_path_factory) -> dict[str, str]:
    """A square priority junction (A0-A2 the major road) and a square all-way stop."""
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("XDG_CACHE_HOME", str(tmp_path_factory.mktemp("cache")))
        arms = tuple(ArmSpec(a, 1, 1) for a in SQUARE)
        yield {kind: str(build(JunctionSpec(kind, arms))) for kind in ("priority", "allway_stop")}


def kinds(world: World) -> dict[str, str]:
    """The constellation type RSS is given for each NPC (by id) at the world's current state."""
    shield = RssShield(world)
    by_id = {
        c.object.object_id: str(c.constellation_type).rsplit(".", 1)[-1] for c in shield.world_model().constellations
    }
    return {vid: by_id[oid] for vid, oid in shield.object_ids.items() if oid in by_id}


def placed(net: str, ego_route: tuple[str, str], ego: dict, npcs: list[dict]) -> World:
    world = World(WorldConfig(net_file=net, junction="C", ego_route=ego_route, goal_distance=30.0))
    world.reset(seed=0, scenario={"ego": ego, "npcs": npcs})
    return world


def test_a_leader_on_the_ego_s_turn_is_same_direction_and_braked_for(nets):
    """The ego turns left; the leader stands inside the junction on the same turn, 12 m ahead along the
    curved path: RSS brakes the ego at once."""
    leader = {"route": "A2C>CA3", "lane": 0, "s": 6.0, "speed": 0.0}
    with placed(nets["priority"], ("A2C", "left"), {"lane": 0, "s": -6.0, "speed": 9.0}, [leader]) as world:
        assert kinds(world) == {"npc0": "SameDirection"}
        decision = RssShield(world).decide((world.config.ego.a_max, 0.0))
        assert decision.intervened and LONGITUDINAL in decision.reasons
        assert decision.action[0] < 0.0


def test_an_oncoming_car_in_its_own_lane_is_opposite_direction_and_no_threat(nets):
    oncoming = {"route": "A0C>CA2", "lane": 0, "s": -20.0, "speed": 10.0}
    with placed(nets["priority"], ("A2C", "straight"), {"lane": 0, "s": -30.0, "speed": 10.0}, [oncoming]) as world:
        assert kinds(world) == {"npc0": "OppositeDirection"}
        shield = RssShield(world)
        for _ in range(20):
            decision = shield.step((world.config.ego.a_max if world.ego.v < 10.0 else 0.0, 0.0))
            assert not decision.intervened  # the two lanes keep them apart across
        assert shield.last_response.is_safe


@pytest.mark.parametrize(
    ("ego_route", "foe_route", "expected", "restricted"),
    [
        (("A1C", "straight"), "A0C>CA2", "IntersectionObjectHasPriority", True),  # ego on the minor road
        (("A0C", "straight"), "A1C>CA3", "IntersectionEgoHasPriority", False),  # ego on the major road
    ],
)
def test_a_crossing_foe_s_priority_is_the_rule_s_and_decides_who_must_brake(
    nets, ego_route, foe_route, expected, restricted
):
    """The ego 12 m before its line at 9 m/s, a crossing car as far from its own: the one without
    priority is restricted, the one with it is not."""
    foe = {"route": foe_route, "lane": 0, "s": -12.0, "speed": 9.0}
    with placed(nets["priority"], ego_route, {"lane": 0, "s": -12.0, "speed": 9.0}, [foe]) as world:
        assert kinds(world) == {"npc0": expected}
        decision = RssShield(world).decide((world.config.ego.a_max, 0.0))
        assert decision.intervened is restricted
        assert (LONGITUDINAL in decision.reasons) is restricted


def test_at_an_all_way_stop_two_cars_that_have_not_stopped_have_the_same_priority(nets):
    foe = {"route": "A1C>CA3", "lane": 0, "s": -25.0, "speed": 8.0}
    with placed(nets["allway_stop"], ("A2C", "straight"), {"lane": 0, "s": -25.0, "speed": 8.0}, [foe]) as world:
        assert kinds(world) == {"npc0": "IntersectionSamePriority"}


def test_a_car_driving_away_on_another_edge_is_in_no_constellation(nets):
    away = {"route": "A3C>CA1", "lane": 0, "s": 40.0, "speed": 10.0}  # past the junction, on the east arm
    with placed(nets["priority"], ("A2C", "straight"), {"lane": 0, "s": -30.0, "speed": 10.0}, [away]) as world:
        assert kinds(world) == {}


def test_rss_episodes_at_a_junction_repeat_from_a_seed(nets):
    """Two shielded runs of one placed scene give the same decisions step for step."""

    def decisions() -> list[tuple[float, float]]:
        foe = {"route": "A0C>CA2", "lane": 0, "s": -30.0, "speed": 11.0}
        with placed(nets["priority"], ("A1C", "straight"), {"lane": 0, "s": -30.0, "speed": 9.0}, [foe]) as world:
            shield = RssShield(world)
            return [shield.step((world.config.ego.a_max, 0.0)).action for _ in range(30)]

    assert decisions() == decisions()


def test_imagined_steps_leave_rss_s_memory_as_it_was_at_the_snapshot_at_a_junction():
    """As on the packaged crossing (`test_rss.py`): at junction-suite seed 2000 (a priority-stop
    junction) under the general manual rules, episode 12,000,001 has dangerous steps (a car closing
    in behind the ego standing at its line), where RSS's memory decides; steps imagined from each
    decision's snapshot leave the executed steps' responses as they are without them."""
    from test_rss import _responses

    from wisemove_sumo.hierarchy import HighLevelEnv
    from wisemove_sumo.world.junction_suite import episode_scenario

    with HighLevelEnv("general-manual", world=World(episode_scenario(2000).config), shield="rss") as env:
        plain = _responses(env, 12_000_001, imagine=False)
        imagined = _responses(env, 12_000_001, imagine=True)
    assert any(not safe for safe, *_ in plain)
    assert imagined == plain


def test_the_ego_placed_again_only_for_another_layout_gives_the_world_model_of_placing_it_for_each_pair(monkeypatch):
    """`JunctionModel` places the ego again only when a constellation needs another layout of its
    road than its object holds this step; on junction-suite seed 2000, episode 12,000,001 (steps
    with an oncoming car and a follower at once: two layouts in one step), every step's world model
    is the one made by placing the ego afresh for each constellation, as before."""
    from wisemove_sumo.hierarchy import HighLevelEnv, ManualPolicy
    from wisemove_sumo.shield.rss_junction import EGO_ROAD, JunctionModel
    from wisemove_sumo.world.junction_suite import episode_scenario

    def afresh(self, ego, spans, lanes):
        return self._place(ego, ego.route, EGO_ROAD, spans, lanes, against=False)

    with HighLevelEnv("general-manual", world=World(episode_scenario(2000).config), shield="rss") as env:
        policy = ManualPolicy(env.graph)
        env.reset(seed=12_000_001)
        cached, reference, kinds_at_once = [], [], 0

        def record(alias: str, shielded: bool) -> None:
            nonlocal kinds_at_once
            model = env.shield.world_model()
            kinds_at_once += len({str(c.constellation_type) for c in model.constellations}) > 1
            cached.append(str(model))
            with monkeypatch.context() as patch:
                patch.setattr(JunctionModel, "_place_ego", afresh)
                reference.append(str(env.shield.world_model()))

        env.on_world_step = record
        while (choice := policy.choose(env)) is not None:
            _, _, terminated, truncated, _ = env.step(choice)
            if terminated or truncated:
                break
    assert kinds_at_once > 0  # the case the copy is for occurs
    assert cached == reference
