"""Same seed, same episode: within one process after other episodes, and after a snapshot restore.

Both fail today, a known defect (docs/world.md, "SUMO's random draws survive a load"): SUMO's own
RNGs are not in its saved state and the all-way stop draws from them, so `rush` seed 8,000,001
with the ego braking meets a tie of waiting times at t = 7.8 s that goes whichever way the draws
before it left the stream. Strict: once the fix lands these pass, and the marks must go.
"""

import pytest

from wisemove_sumo.world import Outcome, World
from wisemove_sumo.world.scenarios import load_scenario

SEED, BRAKE, STEPS = 8000001, (-4.0, 0.0), 100
DEFECT = pytest.mark.xfail(strict=True, reason="SUMO's RNGs survive loadState (docs/world.md)")


def npc_trace(world: World, steps: int) -> list:
    out = []
    for _ in range(steps):
        if world.outcome is not Outcome.RUNNING:
            break
        world.advance(BRAKE)
        out.append([(v.vid, v.s, v.speed) for v in world.npc_views])
    return out


@DEFECT
def test_a_seed_replays_the_same_after_other_episodes():
    with World(load_scenario("rush").config) as world:
        world.reset(seed=SEED)
        first = npc_trace(world, STEPS)
        world.reset(seed=SEED - 1)  # another episode in between, then the same seed again
        npc_trace(world, STEPS)
        world.reset(seed=SEED)
        assert npc_trace(world, STEPS) == first


@DEFECT
def test_a_restore_replays_the_same():
    with World(load_scenario("rush").config) as world:
        world.reset(seed=SEED)
        npc_trace(world, 60)
        snap = world.snapshot()
        runs = []
        for _ in range(3):
            world.restore(snap)
            runs.append(npc_trace(world, 40))
        snap.release()
        assert runs[1] == runs[0] and runs[2] == runs[0]
