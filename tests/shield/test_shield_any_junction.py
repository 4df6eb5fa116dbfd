"""The shield at junctions other than the packaged crossing, on real SUMO: square four-arm junctions
of each type built by the junction suite's netconvert recipe, placed scenes with a controller that
runs every line at full throttle. It stops at red and at a stop sign, lets the ego across a green
light without stopping, yields to a priority foe within the gap and at right before left, and a car
on a path that does not cross the ego's does not hold it. The packaged crossing's shielded episodes
keep the counters they had before the shield learnt any junction (recorded on main at 53e062f)."""

from __future__ import annotations

import libsumo
import pytest

from wisemove_sumo.evaluation import evaluate_full_trial
from wisemove_sumo.shield import Shield
from wisemove_sumo.shield.core import JUNCTION, STOP_LINE
from wisemove_sumo.world import Outcome, World, WorldConfig
from wisemove_sumo.world.junction_suite import ArmSpec, JunctionSpec, build

CRUISE = 10.0
SQUARE = (0.0, 90.0, 180.0, 270.0)
"""Arm angles: A0 north, A1 east, A2 south, A3 west (`A2C` heads north into the junction `C`)."""


@pytest.fixture(scope="module")
def nets(tmp_path_factory) -> dict[str, str]:
    """A square junction of each type, one lane each way (the priority types: two on the north-south
    road, which netconvert makes the major one)."""
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("XDG_CACHE_HOME", str(tmp_path_factory.mktemp("cache")))
        built = {}
        for kind, extra in (
            ("priority", {}),
            ("priority_stop", {}),
            ("allway_stop", {}),
            ("right_before_left", {}),
            ("traffic_light", {"tls_type": "static", "tls_layout": "opposites"}),
        ):
            major = kind.startswith("priority")
            arms = tuple(
                ArmSpec(a, 2 if major and a in (0.0, 180.0) else 1, 2 if major and a in (0.0, 180.0) else 1)
                for a in SQUARE
            )
            built[kind] = str(build(JunctionSpec(kind, arms, **extra)))
        yield built


@pytest.fixture(autouse=True)
def own_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))


def world_at(net: str, ego_route: tuple[str, str]) -> World:
    return World(WorldConfig(net_file=net, junction="C", ego_route=ego_route, goal_distance=30.0))


def throttle(world) -> tuple[float, float]:
    """Full throttle up to 10 m/s, wheels straight: it runs every stop line."""
    return (world.config.ego.a_max if world.ego.v < CRUISE else 0.0, 0.0)


def run(world, shielded: bool, limit: int = 600, watch=None):
    """The episode under `throttle`, shielded or not; `watch(world)` after every step. Returns
    (outcome, rule, the shield's reasons over the episode)."""
    shield = Shield(world) if shielded else None
    reasons: set[str] = set()
    for _ in range(limit):
        if world.outcome is not Outcome.RUNNING:
            break
        action = throttle(world)
        if shield is not None:
            decision = shield.decide(action)
            reasons.update(decision.reasons)
            action = decision.action
        world.step(action)
        if watch is not None:
            watch(world)
    return world.outcome, world.violated_rule, reasons


def set_phase(world, link_index: int, letter: str) -> None:
    """Puts the junction's static program at the start of its first phase where the ego's link shows `letter`."""
    link = world.arbiter.junction.links[link_index]
    logic = libsumo.trafficlight.getAllProgramLogics(link.tls)[0]
    phase = next(i for i, p in enumerate(logic.phases) if p.state[link.tls_index] == letter)
    libsumo.trafficlight.setPhase(link.tls, phase)


def ego_link(world) -> int:
    view = world.ego_view
    return world.arbiter.links[(view.route.route_id, view.lane)]


AT_SPEED = {"lane": 0, "s": -40.0, "speed": CRUISE}


@pytest.mark.parametrize("shielded", [True, False])
def test_at_red_the_shield_stops_a_full_throttle_ego_before_its_line_and_lets_it_go_at_green(nets, shielded):
    with world_at(nets["traffic_light"], ("A2C", "straight")) as world:
        world.reset(seed=0, scenario={"ego": AT_SPEED, "npcs": []})
        link = world.arbiter.junction.links[ego_link(world)]
        set_phase(world, link.index, "r")
        seen = []

        def watch(w):
            seen.append((libsumo.trafficlight.getRedYellowGreenState(link.tls)[link.tls_index], w.ego_view.s))

        outcome, rule, _ = run(world, shielded, watch=watch)
        if not shielded:
            assert (outcome, rule) == (Outcome.VIOLATION, "stop_at_red")  # it runs the red
            return
        assert outcome is Outcome.SUCCESS
        assert all(s < 0.0 for state, s in seen if state in "ry")  # never past its line at red or yellow
        assert any(state == "r" for state, _ in seen) and seen[-1][0] in "gG"


def test_at_green_with_nobody_about_the_ego_crosses_without_stopping(nets):
    with world_at(nets["traffic_light"], ("A2C", "straight")) as world:
        world.reset(seed=0, scenario={"ego": {**AT_SPEED, "s": -30.0}, "npcs": []})
        set_phase(world, ego_link(world), "G")
        speeds = []
        outcome, _, reasons = run(world, True, watch=lambda w: speeds.append(w.ego.v))
        assert outcome is Outcome.SUCCESS and STOP_LINE not in reasons
        assert min(speeds) > CRUISE - 0.5  # the straight-crossing shield braked it to a stop at the line
        assert world.time < 8.0


@pytest.mark.parametrize("shielded", [True, False])
def test_on_the_minor_road_the_shield_yields_to_a_priority_foe_within_the_gap(nets, shielded):
    with world_at(nets["priority"], ("A1C", "straight")) as world:
        foe = {"route": "A0C>CA2", "lane": 0, "s": -40.0, "speed": 11.0}
        world.reset(seed=0, scenario={"ego": {"lane": 0, "s": -25.0, "speed": 8.0}, "npcs": [foe]})
        assert world.arbiter.junction.links[ego_link(world)].state == "m"
        passed = []

        def watch(w):
            foes = [v for v in w.npc_views if v.vid == "npc0"]
            passed.append((w.ego_view.s, foes[0].s if foes else 99.0))

        outcome, _, reasons = run(world, shielded, watch=watch)
        if not shielded:
            assert outcome in (Outcome.COLLISION, Outcome.VIOLATION)
            return
        assert outcome is Outcome.SUCCESS and reasons & {STOP_LINE, JUNCTION}
        entered = next(foe_s for ego_s, foe_s in passed if ego_s > 0.0)
        assert entered > 10.0  # the foe was through the crossing before the ego passed its line


@pytest.mark.parametrize("shielded", [True, False])
def test_right_before_left_the_shield_yields_to_the_car_from_the_right(nets, shielded):
    with world_at(nets["right_before_left"], ("A2C", "straight")) as world:
        right = {"route": "A1C>CA3", "lane": 0, "s": -25.0, "speed": 9.0}
        world.reset(seed=0, scenario={"ego": {"lane": 0, "s": -25.0, "speed": 9.0}, "npcs": [right]})
        outcome, _, reasons = run(world, shielded)
        if not shielded:
            assert outcome in (Outcome.COLLISION, Outcome.VIOLATION)
            return
        assert outcome is Outcome.SUCCESS and reasons & {STOP_LINE, JUNCTION}


@pytest.mark.parametrize("kind", ["allway_stop", "priority_stop"])
def test_at_a_stop_sign_the_shield_stops_the_ego_in_its_stop_region_before_it_goes(nets, kind):
    route = ("A2C", "straight") if kind == "allway_stop" else ("A1C", "straight")
    with world_at(nets[kind], route) as world:
        world.reset(seed=0, scenario={"ego": {"lane": 0, "s": -30.0, "speed": CRUISE}, "npcs": []})
        stopped = []
        outcome, _, reasons = run(world, True, watch=lambda w: stopped.append(w.atoms["has_stopped_in_stop_region"]))
        assert outcome is Outcome.SUCCESS and STOP_LINE in reasons and any(stopped)
        with world_at(nets[kind], route) as other:
            other.reset(seed=0, scenario={"ego": {"lane": 0, "s": -30.0, "speed": CRUISE}, "npcs": []})
            assert run(other, False)[:2] == (Outcome.VIOLATION, "phi1")  # unshielded it runs the sign


def test_a_car_on_a_path_that_does_not_cross_the_right_turn_does_not_hold_the_ego(nets):
    """The ego turns right off the major road; a car crossing the junction straight the other way
    (its link is no foe of the ego's) does not stop it, one merging into the ego's outgoing lane does."""
    with world_at(nets["priority"], ("A2C", "right")) as world:
        ego = {"lane": 0, "s": -6.0, "speed": 4.6}  # full throttle commits it; braking still stops it
        for npc, held in (
            ({"route": "A0C>CA2", "lane": 0, "s": 6.0, "speed": 8.0}, False),
            ({"route": "A3C>CA1", "lane": 0, "s": 8.0, "speed": 3.0}, True),
        ):
            world.reset(seed=0, scenario={"ego": ego, "npcs": [npc]})
            assert world.npc_flags[0].in_intersection  # the car is in the junction
            decision = Shield(world).decide((world.config.ego.a_max, 0.0))
            assert decision.intervened is held
            assert (JUNCTION in decision.reasons) is held


@pytest.mark.parametrize(
    ("scenario", "seed", "expected"),
    [
        ("mixed", 12000001, ("success", 185, 35, 12)),
        ("two-way-stop-dense", 12000000, ("success", 203, 6, 4)),
    ],
)
def test_the_packaged_crossing_keeps_its_shielded_episodes(scenario, seed, expected):
    """The suite graph + shield on the stress table's held-out seeds: outcome, steps, interventions
    and steps with no safe action as on main before this shield (`evaluate full --graph suite
    --scenario S --shield --episodes 40 --seed 12000000` there)."""
    (episode,) = evaluate_full_trial("suite", "rl", [seed], scenario=scenario, shield=True)
    got = (episode["outcome"], episode["shield_steps"], episode["shield_interventions"], episode["shield_no_safe"])
    assert got == expected


def test_shielded_episodes_at_a_signalised_junction_repeat_from_a_seed_and_a_restore(nets):
    """The decisions read the rule, the signal and the conflict areas from the world's state alone:
    the same seed gives the same shielded episode, and two restores of one snapshot the same steps."""
    config = WorldConfig(
        net_file=nets["traffic_light"], junction="C", ego_route=("A2C", "left"), goal_distance=30.0, npc_count=(4, 6)
    )

    def trace(world, shield, steps):
        out = []
        for _ in range(steps):
            if world.outcome is not Outcome.RUNNING:
                break
            decision = shield.step(throttle(world))
            out.append((decision.action, decision.reasons, world.ego_view.s, tuple(v.s for v in world.npc_views)))
        return out

    with World(config) as world:
        world.reset(seed=5)
        first = trace(world, Shield(world), 120)
        world.reset(seed=5)
        shield = Shield(world)
        assert trace(world, shield, 120) == first
        assert any(reasons for _, reasons, _, _ in first)  # the shield had something to do
        world.reset(seed=5)
        trace(world, shield, 40)
        snap = world.snapshot()
        world.restore(snap)
        after = trace(world, shield, 60)
        world.restore(snap)
        assert trace(world, shield, 60) == after
        snap.release()
