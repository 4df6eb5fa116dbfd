"""The runtime shield on placed scenarios in real SUMO: it overrides what would break a rule or hit
a leader, keeps every rule for the whole episode, leaves safe actions bit for bit alone, and is
deterministic across a restore."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from wisemove_sumo.hierarchy import HighLevelEnv, graph_from_mapping, graph_to_mapping, load_graph
from wisemove_sumo.intersection_env import IntersectionEnv
from wisemove_sumo.options.option_env import OptionEnv
from wisemove_sumo.resources import MANUAL_GRAPH
from wisemove_sumo.shield import Shield, ShieldConfig, ShieldWrapper
from wisemove_sumo.shield.core import EXIT, JUNCTION, ROAD, SIDE
from wisemove_sumo.world import Outcome
from wisemove_sumo.world.lane_keeping import steering_rate

CRUISE = 10.0


def throttle(world) -> tuple[float, float]:
    """Full throttle up to 10 m/s, wheels straight: it runs every stop line."""
    return (world.config.ego.a_max if world.ego.v < CRUISE else 0.0, 0.0)


def crawl(world) -> tuple[float, float]:
    """Full throttle up to the stop line, then a crawl through the junction (0.3 m/s^2)."""
    return (0.3, 0.0) if world.atoms["in_intersection"] else throttle(world)


def pulse(world) -> tuple[float, float]:
    """Throttle and brake on alternate steps: it creeps forward a centimetre at a time."""
    return (world.config.ego.a_max if round(world.time * 10) % 2 == 0 else -world.config.ego.a_max), 0.0


def change_left(world) -> tuple[float, float]:
    """Holds 8 m/s and steers for the left lane's centre at once, whatever is there."""
    return (0.0 if world.ego.v >= 8.0 else 1.0), steering_rate(world, world.ego_view.route.lane_offsets[1])


def steer_left(world) -> tuple[float, float]:
    """Full throttle up to 10 m/s, the wheel turned left at rho_max up to 0.4 rad and held: the
    shipped ChangeLane policy's start, whatever is in the other lane."""
    return throttle(world)[0], (-world.config.ego.rho_max if world.ego.psi > -0.4 else 0.0)


def swerve(world) -> tuple[float, float]:
    """10 m/s, the steering wheel turned hard left and held."""
    return throttle(world)[0], world.config.ego.rho_max


def run(world, scenario, shielded: bool, limit: int = 700, policy=throttle):
    """The episode under `policy`; returns (outcome, rule, interventions, applied == proposed every
    step, the set of reasons the shield gave)."""
    world.reset(seed=0, scenario=scenario)
    shield = Shield(world)
    untouched = True
    reasons: set[str] = set()
    for _ in range(limit):
        if world.outcome is not Outcome.RUNNING:
            break
        action = policy(world)
        if shielded:
            decision = shield.step(action)
            untouched &= decision.action == action and not decision.intervened
            reasons.update(decision.reasons)
        else:
            world.advance(action)
    return world.outcome, world.violated_rule, shield.interventions, untouched, reasons


EGO_AT_LINE = {"lane": 0, "s": -1.0, "speed": 0.0}
RECKLESS_FAR = {"route": "v", "lane": 0, "s": -67.0, "speed": 11.0, "profile": "reckless"}
SCENARIOS = {
    "phi1": ({"ego": {"lane": 0, "s": -30.0, "speed": 10.0}, "npcs": []}, "phi1"),
    "phi2_occupied": (
        {"ego": EGO_AT_LINE, "npcs": [{"route": "v", "lane": 1, "s": 1.0, "speed": 5.0, "profile": "aggressive"}]},
        "phi2",
    ),
    "phi2_reckless": (
        {"ego": EGO_AT_LINE, "npcs": [{"route": "v", "lane": 0, "s": -30.0, "speed": 10.0, "profile": "reckless"}]},
        "phi2",
    ),
    "phi2_cautious_late": (
        {"ego": EGO_AT_LINE, "npcs": [{"route": "v", "lane": 0, "s": -8.0, "speed": 10.0, "profile": "cautious"}]},
        "phi2",
    ),
    "leader": (
        {"ego": {"lane": 0, "s": -45.0, "speed": 10.0}, "npcs": [{"route": "h", "lane": 0, "s": -25.0, "speed": 0.0}]},
        "collision",
    ),
}


@pytest.mark.parametrize("name", sorted(SCENARIOS))
def test_the_shield_overrides_what_would_break_a_rule_and_the_episode_keeps_every_rule(world, name):
    scenario, broken = SCENARIOS[name]
    outcome, rule, *_ = run(world, scenario, shielded=False)
    assert (rule if outcome is Outcome.VIOLATION else outcome.value) == broken  # the scenario is a real threat
    outcome, rule, interventions, *_ = run(world, scenario, shielded=True)
    assert interventions > 0
    assert outcome not in (Outcome.VIOLATION, Outcome.COLLISION, Outcome.OFF_ROAD), (outcome, rule)
    assert outcome is Outcome.SUCCESS


def test_a_crawl_through_the_junction_is_hurried_out_before_a_reckless_driver_arrives(world):
    """Entry was safe at full throttle (the entry check's assumption); crawling would keep the junction
    occupied until the reckless driver, who does not stop, arrives: phi2 after entry."""
    scenario = {"ego": EGO_AT_LINE, "npcs": [RECKLESS_FAR]}
    outcome, rule, *_ = run(world, scenario, shielded=False, policy=crawl)
    assert (outcome, rule) == (Outcome.VIOLATION, "phi2")
    outcome, rule, interventions, _, reasons = run(world, scenario, shielded=True, policy=crawl)
    assert outcome is Outcome.SUCCESS, (outcome, rule)
    assert EXIT in reasons and interventions > 0


def swerve_in_the_junction(world) -> tuple[float, float]:
    """Throttle to the line; 4 m into the junction, brake at a_max and turn the wheel right up to
    0.5 rad, then hold it (the suite DQN's move in `rush` seed 8,000,374)."""
    if world.atoms["in_intersection"] and world.ego_view.s >= 4.0:
        params = world.config.ego
        return -params.a_max, params.rho_max if world.ego.psi < 0.5 else 0.0
    return throttle(world)


def test_hurrying_out_of_the_junction_does_not_keep_a_swerve_that_leaves_the_road(world):
    """The reckless driver coming makes the shield hurry the ego out (full throttle for u's brake);
    with u's wheel kept, the swerve at speed left the road (shield rules version 4)."""
    scenario = {"ego": {**EGO_AT_LINE, "lane": 1}, "npcs": [RECKLESS_FAR]}
    hurried = run(world, scenario, shielded=False, policy=lambda w: (throttle(w)[0], swerve_in_the_junction(w)[1]))
    assert hurried[0] is Outcome.OFF_ROAD  # what version 4 applied: the throttle with u's wheel
    outcome, rule, interventions, _, reasons = run(world, scenario, shielded=True, policy=swerve_in_the_junction)
    assert outcome is Outcome.SUCCESS, (outcome, rule)
    assert EXIT in reasons and interventions > 0


def floor_it(world) -> tuple[float, float]:
    """Full throttle all the way, keeping the lane: past the goal line over the speed limit."""
    return world.config.ego.a_max, steering_rate(world, world.ego_view.route.lane_offsets[0])


def test_an_ego_over_the_speed_limit_is_slowed_to_it_before_the_road_ends(world):
    """The goal region counts only at the speed limit; above it the ego ran on off the road's end
    (the DQN + shield in `reckless` seed 9,000,079, shield rules version 5)."""
    scenario = {"ego": EGO_AT_LINE, "npcs": []}
    assert run(world, scenario, shielded=False, policy=floor_it)[0] is Outcome.OFF_ROAD
    outcome, rule, interventions, _, reasons = run(world, scenario, shielded=True, policy=floor_it)
    assert outcome is Outcome.SUCCESS, (outcome, rule)
    assert reasons == {ROAD} and interventions > 0


def test_with_the_way_but_a_reckless_driver_coming_the_ego_does_not_creep_over_its_line(world):
    """Within `stop_margin` of the line, a centimetre forward already commits the ego to the junction
    (its footprint touches it as the heading wavers): the entry check applies there too."""
    world.reset(seed=0, scenario={"ego": {"lane": 0, "s": -0.05, "speed": 0.0}, "npcs": [{**RECKLESS_FAR, "s": -30.0}]})
    shield = Shield(world)
    for _ in range(5):
        if world.highest_priority:
            break
        shield.step((0.0, 0.0))
    assert world.highest_priority
    decision = shield.decide((world.config.ego.a_max, 0.0))
    assert decision.intervened and JUNCTION in decision.reasons
    for _ in range(300):
        if world.outcome is not Outcome.RUNNING:
            break
        shield.step(pulse(world))
    assert world.outcome not in (Outcome.VIOLATION, Outcome.COLLISION, Outcome.OFF_ROAD), world.violated_rule


def test_an_ego_that_can_no_longer_stop_before_its_line_is_hurried_in_not_braked(world):
    """The ego with the way has rolled so far that braking at a_max would still cross its line; a
    reckless driver then comes too close to stop. Braking would leave the ego crawling into the
    junction in the driver's path (`reckless` seed 8,000,329, rules version 6): the fallback is
    to hurry across."""
    reckless = {"route": "v", "lane": 0, "s": -26.0, "speed": 13.3, "profile": "reckless"}
    world.reset(seed=0, scenario={"ego": {"lane": 0, "s": -1.0, "speed": 0.0}, "npcs": [reckless]})
    world.step((0.0, 0.0))
    assert world.highest_priority
    a_max = world.config.ego.a_max
    shield = Shield(world)
    while world.ego_view.s + world.ego.v**2 / (2 * a_max) <= 0.0:  # unshielded, to where braking cannot stop
        world.step((a_max, 0.0))
    assert world.ego_view.s < 0.0 and not world.atoms["in_intersection"]
    decision = shield.decide((0.5, 0.0))
    assert decision.intervened and JUNCTION in decision.reasons
    assert decision.action[0] == a_max  # hurry, not -a_max


def test_an_ego_that_can_no_longer_stop_before_its_line_is_not_hurried_into_an_occupied_junction(world):
    """As above, but an NPC is still crossing the junction: braking, not hurrying, gives it the most
    time to leave before the ego's front gets there (rules version 8)."""
    crossing = {"route": "v", "lane": 1, "s": 3.0, "speed": 0.0}
    world.reset(seed=0, scenario={"ego": {"lane": 0, "s": -1.0, "speed": 0.0}, "npcs": [crossing]})
    world.step((0.0, 0.0))
    assert world.highest_priority and not world.atoms["intersection_is_clear"]
    a_max = world.config.ego.a_max
    while world.ego_view.s + world.ego.v**2 / (2 * a_max) <= 0.0:  # unshielded, to where braking cannot stop
        world.step((a_max, 0.0))
    assert not world.atoms["in_intersection"] and not world.atoms["intersection_is_clear"]
    decision = Shield(world).decide((0.5, 0.0))
    assert decision.intervened and JUNCTION in decision.reasons
    assert decision.action[0] == -a_max  # brake, not hurry


@pytest.mark.parametrize("s, speed", [(-0.16, 1.15), (-0.3, 1.5), (-0.6, 1.5)])
def test_a_reckless_driver_that_could_only_just_stop_at_its_line_is_not_left_to_the_lookahead(world, s, speed):
    """It could stop before its line, with less than `npc_doubt` to spare; whether it does is SUMO's
    junction logic, which a restored snapshot does not reproduce (in `rush` seed 10,000,226 such a
    driver stopped in the lookahead and went in the episode, rules version 7): the entry check
    refuses at once."""
    reckless = {"route": "v", "lane": 0, "s": s, "speed": speed, "profile": "reckless"}
    world.reset(seed=0, scenario={"ego": {"lane": 0, "s": -0.08, "speed": 0.0}, "npcs": [reckless]})
    assert world.highest_priority and world.npc_views[0].speed == pytest.approx(speed)
    spare = -world.npc_views[0].s - speed**2 / (2 * ShieldConfig().npc_decel)
    assert 0.0 < spare < ShieldConfig().npc_doubt
    decision = Shield(world).decide((world.config.ego.a_max, 0.0))
    assert decision.intervened and JUNCTION in decision.reasons and not decision.lookahead


def test_a_reckless_driver_with_room_to_stop_is_left_to_the_lookahead(world):
    reckless = {"route": "v", "lane": 0, "s": -2.0, "speed": 2.0, "profile": "reckless"}
    world.reset(seed=0, scenario={"ego": {"lane": 0, "s": -0.08, "speed": 0.0}, "npcs": [reckless]})
    decision = Shield(world).decide((world.config.ego.a_max, 0.0))
    assert decision.lookahead


def test_drivers_that_accelerate_harder_make_the_entry_check_more_careful(world):
    """The entry check's arrival times assume the world's largest NPC acceleration (`World.traffic`):
    a reckless driver 48 m out at 8 m/s cannot reach its line before the ego has crossed at 4 m/s^2
    (the shipped profiles'), but could at 5 m/s^2, so there the closed form no longer lets the ego go."""
    from wisemove_sumo.world import DriverProfile, World, WorldConfig

    reckless = {"route": "v", "lane": 0, "s": -48.0, "speed": 8.0, "profile": "reckless"}
    scenario = {"ego": {"lane": 0, "s": -0.08, "speed": 0.0}, "npcs": [reckless]}
    decisions = []
    with World(WorldConfig(drivers=(DriverProfile(accel=(4.5, 5.0)),))) as fast:
        for w in (world, fast):
            w.reset(seed=0, scenario=scenario)
            assert w.highest_priority
            decisions.append(Shield(w).decide((w.config.ego.a_max, 0.0)))
    assert (world.traffic.accel, fast.traffic.accel) == (4.0, 5.0)
    shipped, faster = decisions
    assert not shipped.intervened and not shipped.lookahead
    assert faster.lookahead or faster.intervened


def test_drivers_that_want_to_go_faster_make_the_entry_check_more_careful(world):
    """The NPCs' top speed is the world's (`TrafficBounds.top_speed`) where it beats `npc_max_speed`:
    reckless drivers who may draw a speedFactor of 1.35 reach 15.0 m/s, not 14.5, and a reckless
    driver 52 m out at 12 m/s could then reach its line before the ego has crossed."""
    from wisemove_sumo.world import DriverProfile, World, WorldConfig
    from wisemove_sumo.world.config import RECKLESS_SPEED_MODE

    reckless = {"route": "v", "lane": 0, "s": -52.0, "speed": 12.0, "profile": "reckless"}
    scenario = {"ego": {"lane": 0, "s": -0.08, "speed": 0.0}, "npcs": [reckless]}
    keen = DriverProfile(
        name="reckless",
        vtype="reckless",
        speed_mode=RECKLESS_SPEED_MODE,
        yields_to_ego=False,
        speed_factor=(1.1, 1.35),
        share=0.5,
    )
    decisions = []
    with World(WorldConfig(drivers=(DriverProfile(share=0.5), keen))) as fast:
        assert world.traffic.top_speed < ShieldConfig().npc_max_speed < fast.traffic.top_speed
        for w in (world, fast):
            w.reset(seed=0, scenario=scenario)
            assert w.highest_priority
            decisions.append(Shield(w).decide((w.config.ego.a_max, 0.0)))
    shipped, faster = decisions
    assert not shipped.intervened and not shipped.lookahead
    assert faster.lookahead or faster.intervened


def test_a_step_the_checks_cannot_keep_safe_is_counted_as_no_safe_action(world):
    """Without the way, 3 m before its line at 10 m/s, the ego cannot stop before the line even at
    a_max: the shield brakes (the best it has), but the braked step fails the stop-line check too,
    so the step had no safe action and is counted; a safe step is not, nor is an imagined one."""
    world.reset(seed=0, scenario={"ego": {"lane": 0, "s": -40.0, "speed": 10.0}, "npcs": []})
    shield = Shield(world)
    assert shield.decide((0.0, 0.0)).safe and shield.episode_no_safe == 0
    world.reset(seed=0, scenario={"ego": {"lane": 0, "s": -3.0, "speed": 10.0}, "npcs": []})
    shield.reset()
    assert not world.highest_priority
    with world.imagined():
        assert not shield.decide((1.0, 0.0)).safe
    assert (shield.episode_steps, shield.episode_no_safe) == (0, 0)
    decision = shield.decide((1.0, 0.0))
    assert decision.intervened and not decision.safe and decision.action[0] == -world.config.ego.a_max
    assert (shield.episode_steps, shield.episode_no_safe, shield.no_safe) == (1, 1, 1)


def test_a_crossing_with_less_than_the_junction_margin_to_spare_is_refused(world):
    """At full throttle the ego would leave the junction the very step a reckless driver enters it
    (rules version 6 let it go). The lookahead asks for `junction_margin` after the ego has left:
    the ego waits at its line, the driver crosses first, then the ego, keeping every rule."""
    reckless = {"route": "v", "lane": 0, "s": -46.0, "speed": 13.0, "profile": "reckless"}
    world.reset(seed=0, scenario={"ego": {"lane": 0, "s": -1.0, "speed": 0.0}, "npcs": [reckless]})
    world.step((0.0, 0.0))
    shield = Shield(world)
    refused, driver_in, ego_out = None, None, None
    while world.outcome is Outcome.RUNNING and ego_out is None:
        decision = shield.step((world.config.ego.a_max, 0.0))
        if decision.intervened and refused is None:
            refused = decision.reasons
        if driver_in is None and world.npc_flags and world.npc_flags[0].in_intersection:
            driver_in = world.time
        if world.atoms["past_intersection"]:
            ego_out = world.time
    assert refused is not None and JUNCTION in refused
    assert driver_in is not None and ego_out is not None and driver_in < ego_out - 1.0  # the driver went first
    assert world.violated_rule is None


def test_a_reckless_driver_queued_behind_the_ego_does_not_keep_it_at_its_line(world):
    """It could reach the line in time and could stop, so the SUMO lookahead decides; it follows the
    ego in, behind it on the ego's own road (`predicates.beside_or_behind`), which leaves the junction clear
    for the ego: the ego with the way goes at once and crosses keeping every rule (in world version
    2 the lookahead saw phi2 fail, and the shield held the ego for the whole of `rush` seed 8,000,002)."""
    behind = {"route": "h", "lane": 0, "s": -7.0, "speed": 0.0, "profile": "reckless"}
    world.reset(seed=0, scenario={"ego": {"lane": 0, "s": -1.0, "speed": 0.0}, "npcs": [behind]})
    shield = Shield(world)
    world.step((0.0, 0.0))
    assert world.highest_priority
    a_max = world.config.ego.a_max
    while world.outcome is Outcome.RUNNING and not world.atoms["past_intersection"]:
        shield.step((a_max, 0.0))
    assert world.atoms["past_intersection"] and world.violated_rule is None
    assert shield.lookaheads > 0 and shield.episode_interventions == 0


def test_a_lane_change_waits_for_the_faster_car_behind_in_the_other_lane(world):
    scenario = {
        "ego": {"lane": 0, "s": -60.0, "speed": 8.0},
        "npcs": [{"route": "h", "lane": 1, "s": -67.0, "speed": 11.0, "profile": "aggressive"}],
    }
    outcome, *_ = run(world, scenario, shielded=False, policy=change_left, limit=40)
    assert outcome is Outcome.COLLISION
    world.reset(seed=0, scenario=scenario)
    shield = Shield(world)
    reasons: set[str] = set()
    for _ in range(40):
        reasons.update(shield.step(change_left(world)).reasons)
        assert world.outcome is Outcome.RUNNING
    assert SIDE in reasons
    assert world.ego_view.lane == 1  # it changed lanes once the other car had passed


def test_a_slow_ego_steering_hard_at_a_car_beside_is_turned_back_while_it_still_can(world):
    """A car exactly beside in the other lane, accelerating, and the ego at 3.5 m/s turning the wheel
    toward it (as in stress seed 7,000,297 of `mixed`). At that speed the heading error's drift over
    `lateral_horizon` stays short of the car until the wheel, unwinding at rho_max, can no longer
    turn the ego away in time (version 3 intervened then and collided): the side check rolls the
    steer-away fallback forward instead."""
    scenario = {
        "ego": {"lane": 0, "s": -50.0, "speed": 3.5},
        "npcs": [{"route": "h", "lane": 1, "s": -50.0, "speed": 3.5, "profile": "aggressive"}],
    }
    outcome, *_ = run(world, scenario, shielded=False, policy=steer_left, limit=60)
    assert outcome is Outcome.COLLISION
    outcome, _, _, _, reasons = run(world, scenario, shielded=True, policy=steer_left, limit=60)
    assert outcome is Outcome.RUNNING and SIDE in reasons


def test_a_slow_ego_steering_for_the_edge_is_turned_back_and_keeps_moving(world):
    """Braking a slow ego at the edge would hold it there for good (it must move to turn): the shield
    keeps its acceleration and only takes the steering, where that is safe."""
    scenario = {"ego": {"lane": 1, "s": -60.0, "speed": 0.5, "offset": 0.5, "heading_error": -0.2}, "npcs": []}

    def insist(world) -> tuple[float, float]:
        return (1.0 if world.ego.v < 3.0 else 0.0), -world.config.ego.rho_max

    outcome, *_ = run(world, scenario, shielded=False, policy=insist, limit=100)
    assert outcome is Outcome.OFF_ROAD
    outcome, _, _, _, reasons = run(world, scenario, shielded=True, policy=insist, limit=100)
    assert outcome is Outcome.RUNNING and ROAD in reasons
    assert world.ego_view.s > -60.0 + 10.0  # 10 s at up to 3 m/s: it got going, not held at the edge


def test_steering_hard_for_the_edge_never_leaves_the_road(world):
    scenario = {"ego": {"lane": 1, "s": -60.0, "speed": 8.0}, "npcs": []}
    outcome, *_ = run(world, scenario, shielded=False, policy=swerve, limit=60)
    assert outcome is Outcome.OFF_ROAD
    outcome, _, _, _, reasons = run(world, scenario, shielded=True, policy=swerve, limit=60)
    assert outcome is Outcome.RUNNING and ROAD in reasons


def test_a_safe_action_passes_bit_for_bit_every_step(world):
    scenario = {
        "ego": {"lane": 0, "s": -1.0, "speed": 0.0},
        "npcs": [{"route": "v", "lane": 0, "s": -60.0, "speed": 0.0}],
    }
    outcome, _, interventions, untouched, _ = run(world, scenario, shielded=True)
    assert outcome is Outcome.SUCCESS
    assert interventions == 0 and untouched


def test_the_fallback_respects_the_bicycle_limits(world):
    world.reset(seed=0, scenario={"ego": {"lane": 0, "s": -30.0, "speed": 10.0, "offset": 0.8, "heading_error": -0.2}})
    shield = Shield(world)
    for _ in range(60):
        a, rho = shield.fallback_action()
        p = world.config.ego
        assert abs(a) <= p.a_max and abs(rho) <= p.rho_max
        if world.outcome is not Outcome.RUNNING:
            break
        shield.step((p.a_max, p.rho_max))


def test_the_shield_is_deterministic_across_a_restore(world):
    scenario = SCENARIOS["phi2_reckless"][0]
    world.reset(seed=0, scenario=scenario)
    shield = Shield(world)
    for _ in range(3):
        shield.step(throttle(world))
    snap = world.snapshot()

    def continuation():
        world.restore(snap)
        trace = []
        for _ in range(80):
            if world.outcome is not Outcome.RUNNING:
                break
            decision = shield.step(throttle(world))
            trace.append((decision.action, decision.intervened, world.ego.x, world.ego.y, world.ego.v))
        return trace, world.outcome

    first, second = continuation(), continuation()
    snap.release()
    assert first == second
    assert any(intervened for _, intervened, *_ in first[0])


def test_the_gym_wrapper_passes_check_env_and_counts_interventions():
    for env in (ShieldWrapper(IntersectionEnv()), ShieldWrapper(OptionEnv(option="Stop"))):
        try:
            check_env(env, skip_render_check=True)
            assert env.action_space == env.unwrapped.action_space
            env.reset(seed=3)
            _, _, _, _, info = env.step(env.action_space.high)
            assert {"shield_intervened", "shield_interventions", "shield_reasons", "shield_lookahead"} <= set(info)
        finally:
            env.close()


def test_the_wrapper_overrides_full_throttle_in_the_option_env():
    env = ShieldWrapper(OptionEnv(option="Stop"))
    try:
        env.reset(options={"scenario": {"ego": {"lane": 0, "s": -30.0, "speed": 10.0}, "npcs": []}})
        action = np.array([1.0, 0.0], np.float32)
        _, _, terminated, truncated, info = env.step(action)
        total = int(info["shield_intervened"])
        while not (terminated or truncated):
            _, _, terminated, truncated, info = env.step(action)
            total += int(info["shield_intervened"])
        assert info["shield_interventions"] == total > 0
        assert info["termination"] != "traffic_violation"
    finally:
        env.close()


def test_the_graph_field_and_the_high_level_env(tmp_path):
    graph = load_graph(MANUAL_GRAPH)
    assert graph.shield is False
    data = {**graph_to_mapping(graph), "shield": True}
    assert graph_from_mapping(data).shield is True
    with pytest.raises(ValueError, match="shield must be true or false"):
        graph_from_mapping({**data, "shield": "yes"})
    env = HighLevelEnv(graph_from_mapping(data))
    try:
        assert env.shield is not None
        env.reset(seed=2_000_000)
        _, _, _, _, info = env.step(int(np.flatnonzero(env.action_mask())[0]))
        assert "shield_interventions" in info
    finally:
        env.close()


def test_gym_make_then_wrap():
    env = ShieldWrapper(gym.make("wisemove_sumo/Intersection-v0"))
    try:
        env.reset(seed=1)
        env.step(np.zeros(2, np.float32))
    finally:
        env.close()


def test_on_a_mix_the_shield_guards_each_episodes_own_world():
    """A mix draws each episode's world; a shield left on the first world would check the wrong
    junction's traffic and rules."""
    from wisemove_sumo.world import load_worlds

    mix = load_worlds(["paper", "two-way-stop"])
    high = HighLevelEnv(MANUAL_GRAPH, config=mix, shield=True)
    wrapped = ShieldWrapper(OptionEnv("KeepLane", config=mix))
    guarded: dict[str, set[str]] = {"high": set(), "option": set()}
    for seed in range(6):
        high.reset(seed=seed)
        wrapped.reset(seed=seed)
        assert high.shield is not None and high.shield.world is high.world
        assert wrapped.shield.world is wrapped.unwrapped.world
        guarded["high"].add(high.shield.world.config.name)
        guarded["option"].add(wrapped.shield.world.config.name)
    high.close()
    wrapped.close()
    assert guarded == {"high": {"paper", "two-way-stop"}, "option": {"paper", "two-way-stop"}}
