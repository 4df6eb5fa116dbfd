"""SUMO's random number generator in its saved states, so that a load rewinds it.

SUMO draws even here, where every vehicle is deterministic: at an all-way stop each approaching
vehicle adds a random 0 or 1 ms to its arrival time every step, and equal waiting times are
broken by it (`MSVehicle::setApproachingForAllLinks`, `MSLink::blockedByFoe`). Those draws come
from the lanes' generators, seeded once at start-up. A `loadState` does not rewind them unless the
state holds them (`--save-state.rng`), and even then SUMO 1.28 writes a generator drawn fewer than
a million times (`RandHelper::SAVE_ONLY_COUNT`) as its draw count only and loads it by discarding
that many draws from wherever the generator stands now (`RandHelper::loadState`), which is right
only in a freshly started SUMO. Without this module an episode depends on the episodes run
before it in the process (measured: 3 of 100 `rush` seeds, 1 of 1000 `paper` seeds), and three
restores of one snapshot part at a tie.

So the session runs SUMO with one lane generator (`--thread-rngs 1`, one state to carry instead
of 64) and, once after start-up, loads a state in which that generator is written in full with a
count of a million: from then on every saved state holds its full Mersenne-Twister state and
every load puts it back exactly. Restarting SUMO before each load would also rewind it, at about
4 ms against 0.8 ms a load, which MCTS's hundreds of restores a decision cannot afford.

No setting spares the draws, so the generator has to travel in every state: the all-way stop's tie
breaker draws for every approaching vehicle with no condition (`MSVehicle::setApproachingForAllLinks`),
and Krauss's dawdling draws every step before it looks at sigma (`MSCFModel_Krauss::dawdle2`), so even
sigma 0 drivers draw. Its 624 words are about 60 % of a state file's text and cost about a fifth of a
load's instructions (callgrind, 40 loads of a 2.1 s paper state: 7.6 M instructions a load, 5.9 M with
the words cut out), and a load is about a third of an MCTS decision (docs/options.md).

SUMO 1.28 also freezes a vehicle inserted after such a load on a lane that was occupied when the
state was loaded (measured: it never takes another action step); `empty_network` clears the lanes
first.
"""

from __future__ import annotations

import re
from pathlib import Path

import libsumo

FLAGS = ("--thread-rngs", "1", "--save-state.rng", "true")
"""SUMO flags: one generator for all lanes, and saved states that include it."""

FULL_STATE_COUNT = 1_000_000
"""The draw count from which SUMO saves and loads a generator's full state (`SAVE_ONLY_COUNT`)."""

_LANE_STATE = re.compile(r'(<rngLane index="0" state=")[^"]*(")')


def mersenne_twister_text(seed: int) -> str:
    """A freshly seeded `std::mt19937` as libstdc++ writes it: the 624 state words, then the position."""
    words = [seed & 0xFFFFFFFF]
    for i in range(1, 624):
        previous = words[-1]
        words.append((1812433253 * (previous ^ (previous >> 30)) + i) & 0xFFFFFFFF)
    return " ".join(map(str, words)) + " 624"


def write_full_lane_state(path: Path, seed: int) -> None:
    """Rewrites the saved state at `path` so that its lane generator is a fresh one seeded with
    `seed`, written in full (loading it makes every later save carry the full state)."""
    text = path.read_text()
    full = f"{FULL_STATE_COUNT} {mersenne_twister_text(seed)}"
    rewritten, found = _LANE_STATE.subn(lambda m: m.group(1) + full + m.group(2), text)
    if found != 1:
        raise RuntimeError(f"{path}: no lane generator state in it; is SUMO run with {' '.join(FLAGS)}?")
    path.write_text(rewritten)


def empty_network() -> None:
    """Removes every vehicle, inserted or pending, and steps once so that SUMO takes them off its
    lanes before a state is loaded (see the module docstring)."""
    for vid in (*libsumo.vehicle.getIDList(), *libsumo.simulation.getPendingVehicles()):
        libsumo.vehicle.remove(vid)
    libsumo.simulationStep()
