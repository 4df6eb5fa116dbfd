"""The worlds of a `WorldMix` inside an env: opened once, one drawn per episode.

`OptionEnv` and `HighLevelEnv` both train on mixes; this is the one place that says how: a
`World` per scenario (they share the process, `world.session`), and each episode's world drawn,
each as likely, from the env's seeded generator, so a seed gives the same worlds in the same order.
"""

from __future__ import annotations

import numpy as np

from wisemove_sumo.errors import ConfigError
from wisemove_sumo.world.config import WorldMix
from wisemove_sumo.world.world import World


def open_worlds(mix: WorldMix, **given: object) -> tuple[World, ...]:
    """A world for each scenario of the mix, in its order. `given`: the env's other ways to name its
    world (`scenario=`, `world=`), which a mix replaces: passing one as well is an error naming it."""
    for name, value in given.items():
        if value is not None:
            raise ConfigError(f"Pass a WorldMix or a {name}, not both: the mix makes its worlds from its scenarios.")
    return tuple(World(config) for config in mix.worlds)


def draw_world(worlds: tuple[World, ...], rng: np.random.Generator) -> World:
    """The next episode's world (one draw from `rng`, before the episode's own draws)."""
    return worlds[int(rng.integers(len(worlds)))]
