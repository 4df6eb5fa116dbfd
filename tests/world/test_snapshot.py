"""Snapshots: exact branching, restores in hard places, bounded memory, no files left, clear errors.

Branch equality is tested as safety-gymnasium tests its deepcopy: from one snapshot, run A,
restore, run B, restore, run A again; the two A runs must agree in everything.
"""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap

import libsumo
import numpy as np
import pytest

from wisemove_sumo.world import Outcome, World
from wisemove_sumo.world.snapshot import SnapshotError

SIX_WAITING = {
    "ego": {"lane": 0, "s": -12.0, "speed": 3.0},
    "npcs": [
        {"route": "v", "lane": 0, "s": -1.0, "speed": 0.0},
        {"route": "v", "lane": 1, "s": -1.0, "speed": 0.0},
        {"route": "v", "lane": 0, "s": -9.0, "speed": 0.0},
        {"route": "v", "lane": 1, "s": -9.0, "speed": 0.0},
        {"route": "h", "lane": 1, "s": -1.0, "speed": 0.0},
        {"route": "h", "lane": 1, "s": -9.0, "speed": 0.0},
    ],
}


def trace(world: World, actions) -> list:
    """Everything observable per step: all poses and speeds (from SUMO), atoms, verdicts, outcome."""
    out = []
    for action in actions:
        if world.outcome is not Outcome.RUNNING:
            break
        obs = world.step(action)
        vehicles = tuple(
            (v, libsumo.vehicle.getPosition(v), libsumo.vehicle.getAngle(v), libsumo.vehicle.getSpeed(v))
            for v in libsumo.vehicle.getIDList()
        )
        out.append(
            (
                obs.tobytes(),
                vehicles,
                tuple(sorted(world.atoms.items())),
                world.rules.verdicts,
                world.outcome,
                world.violated_rule,
                world.ego,
            )
        )
    return out


def actions(seed: int, n: int = 60):
    rng = np.random.default_rng(seed)
    return [(float(rng.uniform(-2, 2)), float(rng.uniform(-0.05, 0.05))) for _ in range(n)]


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_branch_a_b_a_is_identical(world, seed):
    world.reset(seed=seed)
    trace(world, actions(100, 15))
    snap = world.snapshot()
    first_a = trace(world, actions(seed))
    world.restore(snap)
    branch_b = trace(world, actions(seed + 50))
    world.restore(snap)
    second_a = trace(world, actions(seed))
    assert first_a and second_a and branch_b
    assert first_a == second_a
    snap.release()


def test_restoring_a_snapshot_from_another_branch(world):
    world.reset(seed=7)
    root = world.snapshot()
    trace(world, actions(1, 20))
    deep = world.snapshot()
    world.restore(deep)
    expected = trace(world, actions(2, 30))
    world.restore(root)
    trace(world, actions(3, 25))  # wander off on branch B
    world.restore(deep)
    assert trace(world, actions(2, 30)) == expected
    for s in (root, deep):
        s.release()


def test_rewards_and_termination_agree_after_restore():
    import gymnasium as gym

    import wisemove_sumo  # noqa: F401

    env = gym.make("wisemove_sumo/Intersection-v0")
    try:
        env.reset(seed=12)
        world = env.unwrapped.world
        snap = world.snapshot()
        runs = []
        for _ in range(2):
            world.restore(snap)
            steps = []
            for action in actions(5, 80):
                obs, reward, terminated, truncated, info = env.step(np.array(action, dtype=np.float32))
                steps.append((obs.tobytes(), reward, terminated, truncated, info))
                if terminated or truncated:
                    break
            runs.append(steps)
        assert runs[0] == runs[1]
    finally:
        env.close()


@pytest.mark.parametrize(
    "name, scenario, lead_in",
    [
        (
            "ego inside the junction",
            {
                "ego": {"lane": 0, "s": -1.0, "speed": 0.0},
                "npcs": [{"route": "v", "lane": 0, "s": -20.0, "speed": 5.0}],
            },
            [(2.0, 0.0)] * 14,
        ),
        (
            "ego stopped at the line",
            {
                "ego": {"lane": 0, "s": -1.0, "speed": 0.0},
                "npcs": [{"route": "v", "lane": 1, "s": -25.0, "speed": 6.0}],
            },
            [(-2.0, 0.0)] * 30,
        ),
        ("six NPCs waiting at the all-way stop", SIX_WAITING, [(-2.0, 0.0)] * 12),
    ],
)
def test_restore_in_hard_places(world, name, scenario, lead_in):
    world.reset(seed=0, scenario=scenario)
    trace(world, lead_in)
    assert world.outcome is Outcome.RUNNING, name
    if name == "ego inside the junction":
        assert world.atoms["in_intersection"]
    snap = world.snapshot()
    runs = []
    for _ in range(3):
        world.restore(snap)
        assert world.step_count == len(lead_in)
        runs.append(trace(world, [(-2.0, 0.0)] * 20 + [(1.5, 0.0)] * 40))
    assert runs[0] == runs[1] == runs[2], name
    snap.release()


def _rss_mb() -> float:
    with open(f"/proc/{os.getpid()}/status") as status:
        for line in status:
            if line.startswith("VmRSS"):
                return int(line.split()[1]) / 1024
    raise RuntimeError("no VmRSS")


RSS_BOUND_MB = 4.0
"""Measured here: +1.2 MB over 2,000 restore+step (SUMO keeps ~0.4 KB a loadState; see session.py)."""


@pytest.mark.slow
def test_two_thousand_restores_bound_memory_and_leave_no_file(world):
    world.reset(seed=0, scenario=SIX_WAITING)
    trace(world, [(-2.0, 0.0)] * 10)
    directory = world._session.directory
    files_before = set(os.listdir(directory))
    snap = world.snapshot()
    for _ in range(200):  # warm-up: allocator pools, memo tables
        world.restore(snap)
        world.step((-2.0, 0.0))
    before = _rss_mb()
    for _ in range(2000):
        world.restore(snap)
        world.step((-2.0, 0.0))
    growth = _rss_mb() - before
    assert growth < RSS_BOUND_MB, f"resident memory grew {growth:.2f} MB over 2000 restores"
    extra = [world.snapshot() for _ in range(5)]
    for s in [*extra, snap]:
        s.release()
    assert set(os.listdir(directory)) == files_before


def test_restoring_a_released_snapshot_or_one_from_another_world_is_refused(world):
    world.reset(seed=0)
    snap = world.snapshot()
    snap.release()
    with pytest.raises(SnapshotError, match="has been released"):
        world.restore(snap)
    with World() as other:
        other.reset(seed=1)
        foreign = other.snapshot()
        with pytest.raises(SnapshotError, match="taken from another World"):
            world.restore(foreign)
        foreign.release()


def test_snapshot_files_are_removed_at_exit_even_without_release(tmp_path):
    script = textwrap.dedent("""
        from wisemove_sumo.world import World
        world = World()
        world.reset(seed=0)
        keep = [world.snapshot() for _ in range(3)]
        print(world._session.directory)
    """)
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=True)
    directory = out.stdout.strip().splitlines()[-1]
    assert directory and not os.path.exists(directory)


@pytest.mark.slow
def test_many_resets_bound_memory(world):
    for seed in range(100):  # warm-up
        world.reset(seed=seed)
    before = _rss_mb()
    for seed in range(1000):
        world.reset(seed=seed)
        world.step((0.0, 0.0))
    growth = _rss_mb() - before
    assert growth < RSS_BOUND_MB, f"resident memory grew {growth:.2f} MB over 1000 resets"


def test_a_snapshot_holds_a_private_copy_of_the_episode(world):
    world.reset(seed=0, scenario=SIX_WAITING)
    snap = world.snapshot()
    held = (snap.episode.step_count, dict(snap.episode.npc_states), snap.episode.rules.verdicts)
    trace(world, [(-2.0, 0.0)] * 15)
    assert (snap.episode.step_count, dict(snap.episode.npc_states), snap.episode.rules.verdicts) == held
    world.restore(snap)
    world.step((-2.0, 0.0))
    assert snap.episode.step_count == held[0] and world.step_count == held[0] + 1
    snap.release()
