"""The shield of a kind: `ours` (the runtime shield of shield/core.py, the default) or `rss` (Intel's
RSS through ad-rss, shield/rss.py); every place that takes a `Shield` takes either."""

from __future__ import annotations

from wisemove_sumo.errors import ConfigError, did_you_mean
from wisemove_sumo.shield.core import Shield, ShieldConfig
from wisemove_sumo.world import World

OURS = "ours"
RSS = "rss"
SHIELD_KINDS = (OURS, RSS)


def make_shield(kind: str, world: World, config: ShieldConfig | None = None) -> Shield:
    """A shield of `kind` on `world`.

    Raises:
        ConfigError: `kind` is none of SHIELD_KINDS.
        MissingExtraError: `rss` without ad-rss installed (the message says how to install it).
    """
    if kind == OURS:
        return Shield(world, config)
    if kind == RSS:
        from wisemove_sumo.shield.rss import RssShield

        return RssShield(world, config)
    raise ConfigError(
        f"Unknown shield kind {kind!r}; the kinds are {', '.join(SHIELD_KINDS)}.{did_you_mean(kind, SHIELD_KINDS)}"
    )
