"""MCTS over options: it finds the one safe option, leaves the world untouched, and is deterministic."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import libsumo
import numpy as np
import pytest

from wisemove_sumo.hierarchy.high_level_env import HighLevelEnv
from wisemove_sumo.planner import MCTS, MCTSConfig, uniform_prior

ROOT = Path(__file__).resolve().parents[2]
MANUAL = str(ROOT / "configs" / "manual.json")
# A broken-down car (a SUMO stop, which snapshots keep) stands in the ego's lane 30 m ahead; the
# ego comes at 3 m/s, far enough back to change lanes. Stop (it ignores leaders) crashes into it; Follow
# and ChangeLane are safe.
BLOCKED = {"ego": {"lane": 0, "s": -50.0, "speed": 3.0}, "npcs": [{"route": "h", "lane": 0, "s": -10.0, "speed": 0.0}]}


def break_down(vid: str = "npc0", lane_position: float = 61.5) -> None:
    libsumo.vehicle.setStop(vid, "W2C", pos=lane_position, laneIndex=0, duration=1000.0)


def first_available(env: HighLevelEnv, observation: np.ndarray) -> int | None:
    """A naive greedy policy: the first available option in graph order."""
    mask = env.action_mask()
    return int(np.flatnonzero(mask)[0]) if mask.any() else None


@pytest.fixture
def env(world):
    e = HighLevelEnv(MANUAL, world=world)
    yield e
    e.close()


def test_mcts_picks_the_safe_option_where_the_greedy_policy_crashes(env):
    obs, _ = env.reset(seed=0, options={"scenario": BLOCKED})
    break_down()
    greedy = first_available(env, obs)
    assert env.graph.aliases[greedy] == "stop"
    snap = env.world.snapshot()
    _, _, terminated, _, info = env.step(greedy)
    assert terminated and info["outcome"] == "collision"
    env.world.restore(snap)
    env.last = None
    mcts = MCTS(env, first_available, uniform_prior, MCTSConfig(simulations=12, rollout_depth=1))
    choice = mcts.decide(obs)
    assert env.graph.aliases[choice] in ("follow", "change")
    mcts.reset()
    snap.release()


def test_planning_leaves_the_world_exactly_as_it_was_and_no_snapshot_files(env):
    obs, _ = env.reset(seed=3)
    directory = env.world._session.directory
    files = set(os.listdir(directory))
    before = (
        env.world.atoms,
        env.world.ego,
        [v[2:6] for v in env.world.npc_views],
        env.world.rules.verdicts,
        env.world.step_count,
    )
    mcts = MCTS(env, first_available, uniform_prior, MCTSConfig(simulations=10, rollout_depth=1))
    mcts.decide(obs)
    after = (
        env.world.atoms,
        env.world.ego,
        [v[2:6] for v in env.world.npc_views],
        env.world.rules.verdicts,
        env.world.step_count,
    )
    assert before == after
    mcts.reset()
    assert set(os.listdir(directory)) == files


def test_the_chosen_option_then_does_what_the_planner_simulated(env):
    obs, _ = env.reset(seed=5)
    mcts = MCTS(env, first_available, uniform_prior, MCTSConfig(simulations=8, rollout_depth=0))
    action = mcts.decide(obs)
    child = mcts.root.children[action]
    env.step(action)
    expected = env.world.snapshot()
    mcts.advance(action)
    assert mcts.root is child  # the tree is reused
    # The executed world equals the simulated child: restoring the child's snapshot changes nothing.
    state = (env.world.ego, env.world.atoms, env.world.step_count)
    env.world.restore(child.snapshot)
    assert (env.world.ego, env.world.atoms, env.world.step_count) == state
    expected.release()
    mcts.reset()


def test_run_option_is_step_without_the_observation(env):
    # The rollouts' last decision runs through run_option: the same world, reward, flags and info.
    obs, _ = env.reset(seed=4)
    action = first_available(env, obs)
    snap = env.world.snapshot()
    _, reward, terminated, truncated, info = env.step(action)
    after_step = (env.world.ego, env.world.atoms, env.world.step_count, env.last)
    env.world.restore(snap)
    env.last = None
    ran = env.run_option(action)
    assert (env.world.ego, env.world.atoms, env.world.step_count, env.last) == after_step
    assert ran[:3] == (reward, terminated, truncated)
    assert ran[3].keys() == info.keys() and np.array_equal(ran[3].pop("action_mask"), info.pop("action_mask"))
    assert ran[3] == info
    snap.release()


def test_the_tree_keeps_its_visit_totals(env):
    obs, _ = env.reset(seed=6)
    mcts = MCTS(env, first_available, uniform_prior, MCTSConfig(simulations=10, rollout_depth=1))
    mcts.decide(obs)
    stack = [mcts.root]
    while stack:
        node = stack.pop()
        assert node.total_visits == sum(node.visits)
        stack.extend(node.children.values())
    assert mcts.root.total_visits == 10
    mcts.reset()


DETERMINISM = textwrap.dedent(f"""
    from wisemove_sumo.hierarchy.high_level_env import HighLevelEnv
    from wisemove_sumo.deciders import make_decider
    from wisemove_sumo.planner import MCTSConfig
    env = HighLevelEnv({MANUAL!r})
    decider = make_decider(env, "mcts", MCTSConfig(simulations=6, rollout_depth=1))
    decisions = []
    for seed in (1, 2):
        obs, _ = env.reset(seed=seed)
        decider.reset()
        while True:
            action = decider.decide(obs)
            if action is None:
                break
            decisions.append(action)
            obs, _, terminated, truncated, _ = env.step(action)
            decider.executed(action)
            if terminated or truncated:
                break
    print(decisions)
""")


def test_same_seed_and_budget_give_the_same_decisions_in_two_fresh_processes():
    runs = [
        subprocess.run([sys.executable, "-c", DETERMINISM], capture_output=True, text=True, check=True).stdout
        for _ in range(2)
    ]
    assert runs[0].strip().startswith("[") and runs[0] == runs[1]
