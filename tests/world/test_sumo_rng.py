"""SUMO's generator carried by saved states (`world.sumo_rng`), and the 1.28 freeze it works around."""

import itertools
import re

import numpy as np
import pytest

from wisemove_sumo.world import Outcome, World
from wisemove_sumo.world.scenarios import SCENARIO_NAMES, load_scenario
from wisemove_sumo.world.sumo_rng import FULL_STATE_COUNT, mersenne_twister_text

BRAKE = (-4.0, 0.0)


def drive(world: World, steps: int) -> list[dict[str, tuple[float, float]]]:
    """Each step's NPCs: id -> (distance along the route, speed)."""
    out = []
    for _ in range(steps):
        if world.outcome is not Outcome.RUNNING:
            break
        world.advance(BRAKE)
        out.append({v.vid: (v.s, v.speed) for v in world.npc_views})
    return out


@pytest.mark.parametrize("seed", [0, 1, 23423])
def test_the_fresh_generator_is_the_one_numpy_seeds_the_same_way(seed):
    """`std::mt19937(seed)` and numpy's legacy `RandomState(seed)` both use Matsumoto's init_genrand."""
    words = [int(w) for w in mersenne_twister_text(seed).split()]
    assert words[:-1] == np.random.RandomState(seed).get_state()[1].tolist()
    assert words[-1] == 624  # the position: the next draw twists first


def test_a_snapshot_holds_the_full_lane_generator_and_nothing_else_draws():
    """The design rests on one drawn generator; another one drawn from would again outlive a load.
    The other generators are compared at the episode's start and 120 steps on: a session that ran
    before in this process (a whole-network city parses its routes with SUMO's route-handler
    generator) may have left counts in them, which no scenario here adds to."""
    for name in SCENARIO_NAMES:
        texts = []
        with World(load_scenario(name).config) as world:
            world.reset(seed=8000001)
            for steps in (0, 120):
                drive(world, steps)
                snap = world.snapshot()
                texts.append(snap.path.read_text())
                snap.release()
        start, end = (re.findall(r"<rngState ([^>]*)>", text)[0] for text in texts)
        assert start == end, (name, start, end)
        text = texts[1]
        (lane,) = re.findall(r'<rngLane index="0" state="([^"]*)"', text)
        count, *state = lane.split()
        assert int(count) >= FULL_STATE_COUNT and len(state) == 625, name


def test_vehicles_entering_lanes_occupied_before_a_restore_move():
    """SUMO 1.28 froze them (inserted, speed kept, never moved) when a state with the generator was
    loaded over occupied lanes; `empty_network` clears the lanes first."""
    with World(load_scenario("rush").config) as world:
        world.reset(seed=8000001)
        drive(world, 20)
        snap = world.snapshot()
        drive(world, 30)  # arrivals join the lanes
        world.restore(snap)
        steps = drive(world, 80)
    assert len(steps) == 80
    arrived = {vid for step in steps for vid in step} - set(steps[0])
    assert arrived, "no vehicle arrived after the restore: the check needs one"
    for before, after in itertools.pairwise(steps):
        for vid, (s, speed) in after.items():
            if vid in before and speed > 0.1:
                assert s > before[vid][0], f"{vid} stands still at {speed} m/s"
