"""The five manoeuvres of the paper (Table 1) as options, and their training envs."""

from wisemove_sumo.errors import UnknownOptionError, did_you_mean
from wisemove_sumo.options.base import Option, OptionExecution, Termination
from wisemove_sumo.options.change_lane import ChangeLane
from wisemove_sumo.options.follow import Follow
from wisemove_sumo.options.keep_lane import KeepLane
from wisemove_sumo.options.stop import Stop
from wisemove_sumo.options.wait import Wait

OPTIONS: dict[str, type[Option]] = {cls.name: cls for cls in (KeepLane, Stop, Wait, Follow, ChangeLane)}
"""Option classes by name, in the paper's order."""


def semantics() -> dict[str, int]:
    """Every option's `version`: what a stored run or result of the whole hierarchy depends on."""
    return {name: cls.version for name, cls in OPTIONS.items()}


def option_class(name: str) -> type[Option]:
    """The option class called `name`.

    Raises:
        UnknownOptionError: (a ConfigError, so a ValueError) naming the close match and the known options.
    """
    if name not in OPTIONS:
        raise UnknownOptionError(
            f"Unknown option {name!r}.{did_you_mean(name, OPTIONS)} Known options: {', '.join(OPTIONS)}."
        )
    return OPTIONS[name]


__all__ = [
    "OPTIONS",
    "ChangeLane",
    "Follow",
    "KeepLane",
    "Option",
    "OptionExecution",
    "Stop",
    "Termination",
    "Wait",
    "option_class",
    "semantics",
]
