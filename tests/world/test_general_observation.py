"""The junction-general observation on real SUMO at generated junctions: a left turn across oncoming
traffic, a red light, a car ahead in the lane, a right-before-left foe, the bounds and the rule's
answers over random episodes, and the entries docs/observation.md lists are the entries produced."""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import numpy as np
import pytest
from junction_scenes import AT_THE_LINE, WAIT, world_at

from wisemove_sumo.world import Outcome, World
from wisemove_sumo.world.general_observation import FIELDS, MAX_VEHICLES, SIZE, Reading, entry_table, space
from wisemove_sumo.world.general_observer import GeneralObserver
from wisemove_sumo.world.lane_keeping import steering_rate

pytestmark = pytest.mark.usefixtures("own_cache")

DOCS = Path(__file__).resolve().parents[2] / "docs" / "observation.md"


def slot(reading: Reading, vid: str) -> dict[str, float]:
    """The entries of `vid`'s slot, by name without the `veh<j>:` prefix."""
    j = reading.vehicles.index(vid)
    prefix = f"veh{j}:"
    return {name[len(prefix) :]: reading.value(name) for name in FIELDS if name.startswith(prefix)}


def test_the_entries_docs_list_are_the_entries_produced(generated_nets):
    assert entry_table() in DOCS.read_text()
    assert len(FIELDS) == len(set(FIELDS)) == SIZE
    with world_at(generated_nets["grid-tls"], ("A1B1", "left")) as world:
        observer = GeneralObserver(world)
        world.reset(seed=0)
        reading = observer.read()
        obs = observer.observe()
        assert len(reading.values) == SIZE and obs.shape == space().shape == (SIZE,) and obs.dtype == np.float32


def test_a_left_turn_sees_the_oncoming_car_as_oncoming_with_priority_and_its_time_to_the_area_falls(generated_nets):
    """Grid B1's priority road runs north-south: the ego turns left from it (link `m`) across the
    oncoming straight traffic (`M`)."""
    with world_at(generated_nets["grid-priority"], ("B0B1", "left")) as world:
        observer = GeneralObserver(world)
        oncoming = {"route": "B2B1>B1B0", "lane": 1, "s": -70.0, "speed": 10.0}
        world.reset(seed=0, scenario={"ego": {**AT_THE_LINE, "lane": 1}, "npcs": [oncoming]})
        times = []
        while True:
            reading = observer.read()
            car = slot(reading, "npc0")
            if car["to_conflict"] == math.inf or world.npc_views[0].s > 0.0:
                break
            assert car["oncoming"] == car["foe_priority"] == 1.0 and car["foe_no_priority"] == 0.0
            assert car["x"] > 0.0 and abs(car["heading"]) == pytest.approx(math.pi, abs=0.05)  # ahead, facing the ego
            times.append(car["time_to_conflict"])
            world.step(WAIT)
        assert len(times) > 30 and all(math.isfinite(t) for t in times)
        assert all(b < a for a, b in itertools.pairwise(times))
        assert reading.value("must_stop") == 0.0 and reading.value("critical_gap") == pytest.approx(4.1)


def test_a_red_light_is_a_stop_whose_time_in_state_grows(generated_nets):
    with world_at(generated_nets["grid-tls"], ("A1B1", "straight")) as world:
        observer = GeneralObserver(world)
        world.reset(seed=0, scenario={"ego": AT_THE_LINE, "npcs": []})
        seen = []
        for _ in range(100):
            seen.append(observer.read())
            world.step(WAIT)
        for reading in seen:
            assert reading.value("signalised") == reading.value("red") == reading.value("must_stop") == 1.0
            assert reading.value("green") == reading.value("may_go") == 0.0
        in_state = [r.value("time_in_state") for r in seen]
        to_change = [r.value("time_to_change") for r in seen]
        assert np.allclose(np.diff(in_state), world.config.dt) and np.allclose(np.diff(to_change), -world.config.dt)
        assert in_state[0] + to_change[0] == pytest.approx(in_state[-1] + to_change[-1])  # one red spell
        while observer.read().value("red"):
            world.step(WAIT)
        green = observer.read()
        assert green.value("green") == 1.0 and green.value("must_stop") == 0.0
        assert green.value("time_in_state") < 0.2


def test_cars_in_the_ego_lane_ahead_whatever_their_route_and_not_the_one_beside(generated_nets):
    with world_at(generated_nets["grid-priority"], ("A1B1", "straight")) as world:
        observer = GeneralObserver(world)
        npcs = [
            {"route": "A1B1>B1C1", "lane": 0, "s": -12.0, "speed": 0.0},  # straight on, as the ego
            {"route": "A1B1>B1B0", "lane": 0, "s": -25.0, "speed": 0.0},  # turning right from the ego's lane
            {"route": "A1B1>B1C1", "lane": 1, "s": -30.0, "speed": 0.0},  # beside the ego
            {"route": "A1B1>B1C1", "lane": 0, "s": -55.0, "speed": 0.0},  # behind it
        ]
        world.reset(seed=0, scenario={"ego": {"lane": 0, "s": -40.0, "speed": 0.0}, "npcs": npcs})
        reading = observer.read()
        views = {v.vid: v for v in world.npc_views}
        ego = world.ego_view
        assert reading.vehicles[0] == "npc1"  # the vehicle directly ahead is the most relevant
        straight, right, beside, behind = (slot(reading, f"npc{i}") for i in range(4))
        assert straight["same_lane_ahead"] == right["same_lane_ahead"] == 1.0
        assert straight["gap"] == world.leader.gap and world.leader.view.vid == "npc0"
        assert right["gap"] == pytest.approx(views["npc1"].s - views["npc1"].length - ego.s, abs=1e-6)
        assert beside["same_lane_ahead"] == beside["same_lane_behind"] == 0.0 and beside["y"] > 3.0
        assert behind["same_lane_behind"] == 1.0
        assert behind["gap"] == pytest.approx(ego.s - ego.length - views["npc3"].s, abs=1e-6)
        for car in (straight, right, beside, behind):
            assert car["foe_priority"] == car["foe_no_priority"] == car["oncoming"] == 0.0


def test_right_before_left_the_car_at_the_right_is_a_foe_with_priority_and_the_one_at_the_left_not(generated_nets):
    with world_at(generated_nets["spider-right-before-left"], ("C1B1", "left")) as world:
        observer = GeneralObserver(world)
        right = {"route": "B2B1>B1C1", "lane": 0, "s": -3.0, "speed": 0.0}
        left = {"route": "B5B1>B1B2", "lane": 0, "s": -3.0, "speed": 0.0}  # turning left across the ego's path
        world.reset(seed=0, scenario={"ego": AT_THE_LINE, "npcs": [right, left]})
        reading = observer.read()
        at_right, at_left = slot(reading, "npc0"), slot(reading, "npc1")
        assert at_right["foe_priority"] == 1.0 and at_right["foe_no_priority"] == 0.0
        assert at_left["foe_priority"] == 0.0 and at_left["foe_no_priority"] == 1.0
        assert 0.0 < at_right["time_to_conflict"] < 10.0 and at_right["to_conflict"] > 0.0
        assert reading.value("must_yield") == 1.0 and reading.value("may_go") == 0.0
        assert reading.value("area0:present") == 1.0 and reading.value("area0:distance") > 0.0


@pytest.mark.parametrize(
    ("net", "ego_route"),
    [("grid-tls", ("A1B1", "left")), ("spider-allway", ("C1B1", "left")), ("grid-two-way-stop", ("B0B1", "left"))],
)
def test_over_random_episodes_the_observation_stays_in_its_bounds_and_the_rule_answers_as_the_arbiters(
    generated_nets, net, ego_route
):
    rng = np.random.default_rng(1)
    box = space()
    with world_at(generated_nets[net], ego_route, npc_count=(3, 8), arrival_rate=300.0) as world:
        observer = GeneralObserver(world)
        rule = observer.arbiter.rule
        steps = filled = 0
        for seed in range(3):
            world.reset(seed=seed)
            while world.outcome is Outcome.RUNNING and world.step_count < 300:
                obs = observer.observe()
                assert box.contains(obs) and np.isfinite(obs).all()
                reading = observer.read()
                present = [reading.value(f"veh{j}:present") for j in range(MAX_VEHICLES)]
                assert present == [1.0] * len(reading.vehicles) + [0.0] * (MAX_VEHICLES - len(reading.vehicles))
                assert len(reading.vehicles) == min(MAX_VEHICLES, len(world.npc_views))
                for j in range(len(reading.vehicles)):  # a time only to an area the ego's rear has not passed
                    if math.isfinite(reading.value(f"veh{j}:time_to_conflict")):
                        assert reading.value(f"veh{j}:to_conflict") >= -world.config.ego.length
                view, others = world.ego_view, world.npc_views
                reduced, _ = observer.situation(view, observer.ego_link(view), others)
                full = observer.arbiter.situation(
                    view, world.ego_state, others, [world.npc_states[o.vid] for o in others], world.config.dt
                )
                assert (reduced is None) is (full is None)
                if full is not None and reduced is not None:
                    for answer in (rule.must_stop, rule.may_go, rule.priority_links, rule.threats):
                        assert answer(reduced) == answer(full)
                steps += 1
                filled += len(reading.vehicles)
                view = world.ego_view
                world.step((float(rng.uniform(-2.0, 2.0)), steering_rate(world, view.route.lane_offsets[view.lane])))
        assert steps > 300 and filled > steps  # episodes with traffic, not just the ego


def test_the_same_seed_gives_the_same_observations(generated_nets):
    with world_at(generated_nets["grid-tls"], ("A1B1", "left"), npc_count=(4, 6), arrival_rate=300.0) as world:
        observer = GeneralObserver(world)
        runs = []
        for seed in (3, 4, 3):
            world.reset(seed=seed)
            run = []
            while world.outcome is Outcome.RUNNING and world.step_count < 100:
                run.append(observer.observe())
                view = world.ego_view
                world.step((0.5, steering_rate(world, view.route.lane_offsets[view.lane])))
            runs.append(np.array(run))
        assert len(runs[0]) > 50 and np.array_equal(runs[0], runs[2])
        assert runs[0].shape != runs[1].shape or not np.array_equal(runs[0], runs[1])


def test_the_observation_runs_on_the_packaged_all_way_stop():
    with World() as world:
        observer = GeneralObserver(world)
        world.reset(seed=0, scenario={"ego": AT_THE_LINE, "npcs": [{"route": "v", "lane": 0, "s": -3.0, "speed": 0.0}]})
        reading = observer.read()
        car = slot(reading, "npc0")
        assert reading.value("must_stop") == 1.0 and reading.value("signalised") == 0.0
        assert car["foe_priority"] == 1.0 and reading.value("area0:present") == 1.0
