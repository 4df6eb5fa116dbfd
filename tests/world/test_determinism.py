"""Same seed, same episode: within one process after other episodes, and after a snapshot restore.

SUMO's own generator decides ties at the all-way stop (`world/sumo_rng.py`): `rush` seed 8,000,001
with the ego braking meets a tie of waiting times at t = 7.8 s, which went whichever way the draws
before it had left the generator until saved states carried it in full (both checks failed then).
Each check runs in a fresh process, so that what earlier tests drew cannot decide it.
"""

import json
import subprocess
import sys

CHECK = """
import json, sys
from wisemove_sumo.world import Outcome, World
from wisemove_sumo.world.scenarios import load_scenario

SEED, BRAKE = 8000001, (-4.0, 0.0)


def npc_trace(world, steps):
    out = []
    for _ in range(steps):
        if world.outcome is not Outcome.RUNNING:
            break
        world.advance(BRAKE)
        out.append([(v.vid, v.s, v.speed) for v in world.npc_views])
    return out


with World(load_scenario("rush").config) as world:
    if sys.argv[1] == "episodes":  # the seed, another episode, the seed again
        world.reset(seed=SEED)
        first = npc_trace(world, 100)
        world.reset(seed=SEED - 1)
        npc_trace(world, 100)
        world.reset(seed=SEED)
        runs = [first, npc_trace(world, 100)]
    else:  # three restores of one snapshot, the same actions after each
        world.reset(seed=SEED)
        npc_trace(world, 60)
        snap = world.snapshot()
        runs = []
        for _ in range(3):
            world.restore(snap)
            runs.append(npc_trace(world, 40))
print(json.dumps(all(run == runs[0] for run in runs)))
"""


def same_in_a_fresh_process(kind: str) -> bool:
    done = subprocess.run([sys.executable, "-c", CHECK, kind], capture_output=True, text=True, check=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def test_a_seed_replays_the_same_after_other_episodes():
    assert same_in_a_fresh_process("episodes")


def test_a_restore_replays_the_same():
    assert same_in_a_fresh_process("restores")
