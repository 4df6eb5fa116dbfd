"""The shield of a kind: `ours` (the runtime shield of shield/core.py, the default) or `rss` (Intel's
RSS through ad-rss, shield/rss.py); every place that takes a `Shield` takes either.

Where a shield is switched on by a plain value (a graph's `"shield"` field, `--shield [KIND]`, a
worker's task, which must pickle), the value is a `ShieldChoice`: False (none), True (ours) or a kind's name."""

from __future__ import annotations

from wisemove_sumo.errors import ConfigError, did_you_mean
from wisemove_sumo.shield.core import Shield, ShieldConfig
from wisemove_sumo.world import World

OURS = "ours"
RSS = "rss"
SHIELD_KINDS = (OURS, RSS)
ShieldChoice = bool | str
"""False: no shield; True: ours; or a kind of SHIELD_KINDS by its name."""


def shield_kind(choice: ShieldChoice | None) -> str | None:
    """The kind `choice` switches on (None for False or None).

    Raises:
        ConfigError: a name that is none of SHIELD_KINDS.
    """
    if choice is None or choice is False:
        return None
    if choice is True:
        return OURS
    if choice not in SHIELD_KINDS:
        raise ConfigError(
            f"Unknown shield kind {choice!r}; the kinds are {', '.join(SHIELD_KINDS)}."
            f"{did_you_mean(str(choice), SHIELD_KINDS)}"
        )
    return choice


def check_available(kind: str | None) -> None:
    """Fails now, in this process, if `kind` needs an extra that is missing: a run checks it before
    its first episode (and before any worker starts), not in every worker.

    Raises:
        MissingExtraError: `rss` without ad-rss installed.
    """
    if kind == RSS:
        from wisemove_sumo.shield.rss import import_ad_rss

        import_ad_rss()


def make_shield(kind: str, world: World, config: ShieldConfig | None = None) -> Shield:
    """A shield of `kind` on `world`.

    Raises:
        ConfigError: `kind` is none of SHIELD_KINDS.
        MissingExtraError: `rss` without ad-rss installed (the message says how to install it).
    """
    if shield_kind(kind) == RSS:
        from wisemove_sumo.shield.rss import RssShield

        return RssShield(world, config)
    return Shield(world, config)
