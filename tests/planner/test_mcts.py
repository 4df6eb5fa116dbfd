"""MCTS over options: it finds the one safe option, leaves the world untouched, is deterministic,
and every edge of its tree is exactly its option run from the parent's snapshot."""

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

# Four NPCs wait at the all-way stop's lines; the ego comes at 5 m/s. SUMO's state file leaves out the
# junction's record of approaching vehicles (docs/world.md), so here a world that runs on after an
# option and the same world restored from a snapshot part ways: Follow then Stop straight on is not
# Follow, restore, Stop.
FOUR_WAITING = {
    "ego": {"lane": 0, "s": -30.0, "speed": 5.0},
    "npcs": [
        {"route": "v", "lane": 0, "s": -1.0, "speed": 0.0},
        {"route": "v", "lane": 1, "s": -1.0, "speed": 0.0},
        {"route": "h", "lane": 1, "s": -1.0, "speed": 0.0},
        {"route": "h", "lane": 0, "s": -1.0, "speed": 0.0},
    ],
}


def break_down(vid: str = "npc0", lane_position: float = 61.5) -> None:
    libsumo.vehicle.setStop(vid, "W2C", pos=lane_position, laneIndex=0, duration=1000.0)


def first_available(env: HighLevelEnv, observation: np.ndarray) -> int | None:
    """A naive greedy policy: the first available option in graph order."""
    mask = env.action_mask()
    return int(np.flatnonzero(mask)[0]) if mask.any() else None


def world_state(env: HighLevelEnv) -> tuple:
    """The ego, the step, the outcome and every NPC's pose and speed (SUMO's, at full precision)."""
    world = env.world
    return world.ego, world.step_count, world.outcome, [v[2:6] for v in world.npc_views]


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
    snap = env.snapshot()
    _, _, terminated, _, info = env.step(greedy)
    assert terminated and info["outcome"] == "collision"
    env.restore(snap)
    mcts = MCTS(env, first_available, uniform_prior, MCTSConfig(simulations=12, rollout_depth=1))
    choice = mcts.decide(obs)
    assert env.graph.aliases[choice] in ("follow", "change")
    mcts.reset()
    snap.release()


def test_imagined_steps_reach_neither_the_shields_counters_nor_the_step_hook(world):
    # The planner simulates through the shield in the same env: only the executed option's steps
    # may count (the evaluation's interventions, metrics and recordings read them).
    env = HighLevelEnv(MANUAL, world=world, shield=True)
    shield = env.shield
    assert shield is not None
    obs, _ = env.reset(seed=0, options={"scenario": BLOCKED})
    break_down()
    executed: list[bool] = []
    env.on_world_step = lambda alias, shielded: executed.append(shielded)
    mcts = MCTS(env, first_available, uniform_prior, MCTSConfig(simulations=12, rollout_depth=1))
    action = mcts.decide(obs)
    assert shield.last is not None  # the simulations went through the shield ...
    assert (shield.steps, shield.interventions, shield.lookaheads, shield.episode_steps) == (0, 0, 0, 0)
    assert executed == []  # ... and left no trace
    _, _, _, _, info = env.step(action)
    assert shield.steps == shield.episode_steps == len(executed) == info["steps"] > 0
    assert shield.episode_interventions == sum(executed) == info["shield_interventions"]
    mcts.reset()
    env.close()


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
    env.restore(child.saved_state())
    assert (env.world.ego, env.world.atoms, env.world.step_count) == state
    expected.release()
    mcts.reset()


def test_run_option_is_step_without_the_observation(env):
    # The rollouts' last decision runs through run_option: the same world, reward, flags and info.
    obs, _ = env.reset(seed=4)
    action = first_available(env, obs)
    snap = env.snapshot()
    _, reward, terminated, truncated, info = env.step(action)
    after_step = (env.world.ego, env.world.atoms, env.world.step_count, env.last)
    env.restore(snap)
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


def test_a_world_run_on_after_an_option_is_not_the_restored_one(env):
    # Why the planner never reuses its rollouts' states as tree edges (a rollout runs on, an edge
    # runs from the parent's restored snapshot), and the case the next test needs to bite.
    env.reset(seed=0, options={"scenario": FOUR_WAITING})
    follow, stop = env.graph.aliases.index("follow"), env.graph.aliases.index("stop")
    env.step(follow)
    leaf = env.snapshot()
    env.step(stop)
    run_on = world_state(env)
    env.restore(leaf)
    assert env.last == follow
    env.step(stop)
    assert world_state(env) != run_on
    leaf.release()


def test_every_edge_of_the_tree_is_its_option_run_from_the_parents_snapshot(env):
    # A cache that served an edge from a state reached any other way (say, a rollout's) fails here.
    obs, _ = env.reset(seed=0, options={"scenario": FOUR_WAITING})
    mcts = MCTS(env, first_available, uniform_prior, MCTSConfig(simulations=20, rollout_depth=2))
    mcts.decide(obs)
    edges = [(mcts.root, action, child) for action, child in mcts.root.children.items()]
    checked = 0
    while edges:
        parent, action, child = edges.pop()
        env.restore(parent.saved_state())
        _, _, terminated, truncated, info = env.step(action)
        assert (child.terminal_value is not None) == (terminated or truncated)
        if child.snapshot is not None:
            fresh = world_state(env), env.last, tuple(bool(m) for m in info["action_mask"])
            env.restore(child.snapshot)
            assert (world_state(env), env.last, child.mask) == fresh
            checked += 1
        edges.extend((child, a, grandchild) for a, grandchild in child.children.items())
    assert checked >= 5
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
