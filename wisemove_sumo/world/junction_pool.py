"""The procedural training source: a pool of generated junctions, one drawn per episode.

Training on the junction suite (`junction_suite.draw_episode`) means a seeded range of suite
seeds, each a junction and an ego movement; the pool is their `WorldMix`, so an env opens a world
per junction once and draws one per episode from its seeded generator (`world.mix`). A new
junction every episode was measured against it (docs/world.md, "Training on the suite"): about
0.30 s an episode for the build, the world and its cut-out, against 0.012 s for a switch between
pooled worlds (a SUMO restart), so the pool is what training uses.

The seeds used to develop and judge the general rules are reserved and refused here: a model
trained on them would be judged on what it learned from.
"""

from __future__ import annotations

import re

from wisemove_sumo.errors import ConfigError
from wisemove_sumo.world.config import WorldMix
from wisemove_sumo.world.junction_suite import episode_scenario

RESERVED_SEEDS = {"development": range(0, 120), "held out": range(2000, 2060)}
"""Suite seeds the general rules were developed on (0-119) and judged on (2000-2059, docs/options.md)."""
TRAINING_SEEDS = range(100_000, 100_200)
"""The suite seeds the junction-general model set trains on (`models/general/`)."""
PREFIX = "junction-suite:"
"""How a pool is named where a scenario is (`junction-suite:100000-100199`, first and last seed)."""
_NAME = re.compile(r"^junction-suite:(\d+)-(\d+)$")


def pool_name(seeds: range) -> str:
    """The pool's label (its mix's name, the run folders'): `junction-suite:<first>-<last>`."""
    return f"{PREFIX}{seeds.start}-{seeds.stop - 1}"


def parse_pool(text: str) -> range | None:
    """The seeds a pool's name gives (`junction-suite:100000-100199`), None for any other name.

    Raises:
        ConfigError: the name starts like a pool's but is not `junction-suite:<first>-<last>`, or
            the range is empty.
    """
    if not text.startswith(PREFIX):
        return None
    match = _NAME.match(text)
    if match is None:
        example = pool_name(TRAINING_SEEDS)
        raise ConfigError(f"{text!r}: a junction pool is named junction-suite:<first>-<last>, e.g. {example}.")
    first, last = int(match[1]), int(match[2])
    if last < first:
        raise ConfigError(f"{text!r}: the last seed {last} is below the first {first}.")
    return range(first, last + 1)


def check_training_seeds(seeds: range) -> None:
    """Refuses seeds that overlap the reserved ranges.

    Raises:
        ConfigError: naming the overlap and the range to use instead.
    """
    for what, reserved in RESERVED_SEEDS.items():
        overlap = range(max(seeds.start, reserved.start), min(seeds.stop, reserved.stop))
        if len(overlap):
            raise ConfigError(
                f"Suite seeds {overlap.start}-{overlap.stop - 1} are the general rules' {what} seeds "
                f"({reserved.start}-{reserved.stop - 1}); train on others, e.g. {pool_name(TRAINING_SEEDS)}."
            )


def junction_pool(seeds: range = TRAINING_SEEDS) -> WorldMix:
    """The mix of the suite's junctions at `seeds` (each built once, cached), labelled by the range,
    so a run's recorded world names every seed (each world's name is its `junction-<seed>-...`).

    Raises:
        ConfigError: fewer than two seeds, or seeds of the reserved ranges.
        NetconvertError: a junction that does not build.
    """
    if len(seeds) < 2:
        raise ConfigError(f"A junction pool needs at least two seeds, got {len(seeds)}.")
    check_training_seeds(seeds)
    return WorldMix(tuple(episode_scenario(seed).config for seed in seeds), label=pool_name(seeds))
