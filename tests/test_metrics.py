"""Episode metrics: the Wilson interval, time to collision, and fault attribution on placed real-SUMO scenarios."""

from __future__ import annotations

import math

import libsumo
import pytest

from wisemove_sumo.metrics import EpisodeMetrics, rate, summarize, time_to_collision, wilson_interval
from wisemove_sumo.world import Outcome

Z = 1.959963984540054


def test_wilson_interval_matches_the_formula_by_hand():
    # 0 of 10: p = 0, centre = (z^2/20) / (1 + z^2/10), half = z sqrt(z^2/400) / (1 + z^2/10) = centre.
    z2 = Z * Z
    assert wilson_interval(0, 10) == (0.0, pytest.approx(2 * (z2 / 20) / (1 + z2 / 10)))
    assert wilson_interval(0, 10)[1] == pytest.approx(0.27753, abs=1e-5)
    # 5 of 10: centre 1/2 by symmetry, half = z sqrt(0.025 + z^2/400) / (1 + z^2/10).
    half = Z * math.sqrt(0.25 / 10 + z2 / 400) / (1 + z2 / 10)
    low, high = wilson_interval(5, 10)
    assert (low, high) == (pytest.approx(0.5 - half), pytest.approx(0.5 + half))
    assert (low, high) == (pytest.approx(0.23659, abs=1e-5), pytest.approx(0.76341, abs=1e-5))
    # 10 of 10 mirrors 0 of 10.
    assert wilson_interval(10, 10) == (pytest.approx(1 - 2 * (z2 / 20) / (1 + z2 / 10)), 1.0)
    assert wilson_interval(0, 0) == (0.0, 1.0)
    with pytest.raises(ValueError):
        wilson_interval(11, 10)


def test_a_rate_is_in_percent_and_its_interval_brackets_it():
    r = rate(99, 100)
    assert r["rate"] == 99.0 and r["low"] < 99.0 < r["high"] <= 100.0 and (r["count"], r["episodes"]) == (99, 100)
    assert r["low"] == pytest.approx(100 * wilson_interval(99, 100)[0])


def test_time_to_collision_head_on_by_hand(world):
    world.reset(seed=0, scenario={"ego": {"lane": 0, "s": -40.0, "speed": 5.0}, "npcs": []})
    base = world.ego_view
    length = base.length
    a = base._replace(cx=0.0, cy=0.0, heading=0.0, speed=5.0)  # north at 5 m/s
    b = base._replace(cx=0.0, cy=30.0, heading=math.pi, speed=5.0)  # south at 5 m/s, 30 m ahead
    assert time_to_collision(a, b) == pytest.approx((30.0 - length) / 10.0)
    assert time_to_collision(a, b._replace(cx=3.0)) is None  # offset by more than a width: they pass
    assert time_to_collision(a, b._replace(heading=0.0)) is None  # same velocity: the gap stays
    assert time_to_collision(a, a._replace(cx=0.5)) == 0.0  # overlapping
    assert time_to_collision(a, b._replace(cy=200.0)) is None  # beyond the horizon


def placed(world, npc: dict, ego: dict):
    world.reset(seed=0, scenario={"ego": ego, "npcs": [npc]})
    metrics = EpisodeMetrics(world)
    metrics.start()
    return metrics


def run(world, metrics: EpisodeMetrics, steps: int = 200) -> dict:
    for _ in range(steps):
        if world.outcome is not Outcome.RUNNING:
            break
        world.step((0.0, 0.0))
        metrics.step("KeepLane")
    return metrics.result()


def test_the_ego_driving_into_a_stopped_npc_ahead_is_at_fault_and_its_ttc_is_the_gap_over_the_speed(world):
    metrics = placed(world, {"route": "h", "lane": 0, "s": -20.0, "speed": 0.0}, {"lane": 0, "s": -50.0, "speed": 10.0})
    libsumo.vehicle.setSpeed("npc0", 0.0)  # it stays where it is
    gap = -20.0 - world.ego_view.length - (-50.0)
    assert metrics.min_ttc == pytest.approx(gap / 10.0, abs=1e-6)  # same lane, aligned, closing at 10 m/s
    result = run(world, metrics)
    assert world.outcome is Outcome.COLLISION
    assert result["collision"]["with"] == "npc0"
    assert (result["collision"]["at_fault"], result["collision"]["reason"]) == ("ego", "ego_hit_vehicle_ahead")
    assert result["min_ttc"] == 0.0 and result["time_to_goal"] is None and result["option_switches"] == 0
    assert result["collision"]["time"] == pytest.approx(gap / 10.0, abs=0.11)


def test_an_npc_driving_into_the_stopped_ego_from_behind_is_at_fault(world):
    metrics = placed(world, {"route": "h", "lane": 0, "s": -45.0, "speed": 10.0}, {"lane": 0, "s": -20.0, "speed": 0.0})
    libsumo.vehicle.setSpeedMode("npc0", 0)  # no car-following: it keeps its speed into the ego
    libsumo.vehicle.setSpeed("npc0", 10.0)
    result = run(world, metrics)
    assert world.outcome is Outcome.COLLISION
    assert (result["collision"]["at_fault"], result["collision"]["reason"]) == ("other", "other_hit_ego_from_behind")
    assert result["max_decel"] == 0.0 and result["max_abs_jerk"] == 0.0  # the ego never changed its speed


def test_a_rule_the_ego_broke_in_the_last_2_s_comes_first(world):
    metrics = placed(world, {"route": "h", "lane": 0, "s": -15.0, "speed": 0.0}, {"lane": 0, "s": -60.0, "speed": 11.0})
    libsumo.vehicle.setSpeed("npc0", 0.0)
    result = run_with(world, metrics, 2.0)  # speeds up past the limit, into the NPC ahead
    assert world.outcome is Outcome.COLLISION
    assert (result["collision"]["at_fault"], result["collision"]["reason"]) == ("ego", "ego_broke_speeding")
    assert result["max_abs_jerk"] == pytest.approx(2.0 / world.config.dt)  # from 0 to 2 m/s^2 in one step


def test_phi2_is_the_ego_s_when_it_entered_an_occupied_junction(world):
    metrics = placed(world, {"route": "v", "lane": 1, "s": 1.0, "speed": 5.0}, {"lane": 0, "s": -1.0, "speed": 0.0})
    result = run_with(world, metrics, 2.0)
    assert (world.outcome, world.violated_rule) == (Outcome.VIOLATION, "phi2")
    assert result["violation"]["at_fault"] == "ego" and result["violation"]["reason"] == "ego_entered_occupied_junction"


def test_phi2_is_the_other_s_when_a_reckless_driver_entered_after_the_ego(world):
    npc = {"route": "v", "lane": 0, "s": -30.0, "speed": 10.0, "profile": "reckless"}
    metrics = placed(world, npc, {"lane": 0, "s": -0.5, "speed": 0.0})
    result = run_with(world, metrics, 0.5)  # a crawl: the reckless driver arrives while the ego is inside
    assert (world.outcome, world.violated_rule) == (Outcome.VIOLATION, "phi2")
    assert result["violation"] == {
        "rule": "phi2",
        "at_fault": "other",
        "reason": "other_entered_after_ego",
        "time": world.time,
    }
    assert result["collision"] is None


def run_with(world, metrics: EpisodeMetrics, a: float) -> dict:
    for _ in range(200):
        if world.outcome is not Outcome.RUNNING:
            break
        world.step((a, 0.0))
        metrics.step("KeepLane")
    return metrics.result()


def test_summaries_count_collisions_by_fault():
    episode = {"time_to_goal": None, "min_ttc": 0.0, "max_decel": 1.0, "max_abs_jerk": 2.0, "option_switches": 1}
    metrics = [
        {**episode, "collision": {"at_fault": "ego", "reason": "ego_hit_vehicle_ahead"}},
        {**episode, "collision": {"at_fault": "other", "reason": "other_ran_stop"}},
        {**episode, "time_to_goal": 20.0, "min_ttc": None, "collision": None},
        {**episode, "time_to_goal": 30.0, "min_ttc": 3.0, "collision": None},
    ]
    metrics[0]["violation"] = {"rule": "phi2", "at_fault": "other", "reason": "other_entered_after_ego"}
    summary = summarize(metrics)
    assert summary["violations"]["total"] == 1 and summary["violations"]["other_at_fault"]["rate"] == 25.0
    assert summary["violations"]["by_reason"] == {"other_entered_after_ego": 1}
    assert summary["collisions"]["total"] == 2 and summary["collisions"]["ego_at_fault"]["rate"] == 25.0
    assert summary["collisions"]["by_reason"] == {"ego_hit_vehicle_ahead": 1, "other_ran_stop": 1}
    assert summary["time_to_goal"]["mean"] == 25.0 and summary["time_to_goal"]["p50"] == 25.0
    assert summary["min_ttc"]["none"] == 1 and summary["min_ttc"]["n"] == 3 and summary["min_ttc"]["below_1s"] == 2


def entered_clear_attribution(recording) -> str:
    """Who broke phi2 by the rule the metrics used before the verifier split it (an oracle from the
    recorded atoms): the other's if the junction was clear at the ego's last entry, else the ego's."""
    inside = ["in_intersection" in step.atoms for step in recording.trace]
    atoms = [step.atoms for step in recording.trace]
    entries = [k for k in range(1, len(atoms)) if inside[k] and not inside[k - 1]]
    return "other" if entries and "intersection_is_clear" in atoms[entries[-1]] else "ego"


def test_the_verifiers_phi2_attribution_is_the_entered_clear_one_on_reckless_episodes_of_both_kinds(tmp_path):
    # Seeds of `evaluate full --graph manual --scenario reckless --seed 6000000` whose episodes broke
    # phi2, the ego's doing (6000020) and another's (6000021, 6000032).
    from wisemove_sumo.evaluation import evaluate_full_trial, full_recording
    from wisemove_sumo.recording import load_recording
    from wisemove_sumo.resources import MANUAL_GRAPH

    seeds = [6000020, 6000021, 6000032]
    episodes = evaluate_full_trial(str(MANUAL_GRAPH), "manual", seeds, scenario="reckless", record_dir=str(tmp_path))
    kinds = []
    for episode in episodes:
        assert (episode["outcome"], episode["violated_rule"]) == ("violation", "phi2")
        by = episode["metrics"]["violation"]["at_fault"]
        assert by == entered_clear_attribution(load_recording(full_recording(tmp_path, episode["seed"])))
        kinds.append(by)
    assert sorted(kinds) == ["ego", "other", "other"]
