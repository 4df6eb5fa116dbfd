"""Command-line options made from the run dataclasses, so each default and its help are written once.

CleanRL's `Args` dataclass is its CLI; here `add_dataclass_arguments` adds one option per field
of a frozen dataclass (`steps` -> `--steps`, a bool -> `--x/--no-x`), with the field's default and
the docstring under the field as its help, and `from_arguments` builds the dataclass back from the
parsed namespace (its `__post_init__` checks the values and raises ConfigError).
"""

from __future__ import annotations

import argparse
import dataclasses
import types
import typing
from collections.abc import Iterable, Mapping, Sequence
from typing import TYPE_CHECKING, Any, TypeVar

from wisemove_sumo.json_config import field_docs

if TYPE_CHECKING:
    from _typeshed import DataclassInstance

T = TypeVar("T", bound="DataclassInstance")

SCENARIO_HELP = (
    "a scenario: a packaged one by name (paper, dense, rush, ...; `wisemove-sumo scenarios` lists them) or a "
    "scenario file (its fields: `wisemove-sumo scenarios --fields`, docs/scenarios.md); default: paper"
)
"""The help of every `--scenario` option."""


def _without_none(kind: Any) -> Any:
    """`X` for an optional field `X | None` (its option is simply left out for None), else `kind`."""
    arms = typing.get_args(kind) if typing.get_origin(kind) in (typing.Union, types.UnionType) else ()
    rest = [arm for arm in arms if arm is not type(None)]
    return rest[0] if len(arms) == 2 and len(rest) == 1 else kind


def _flag(name: str) -> str:
    return "--" + name.replace("_", "-")


def add_dataclass_arguments(
    parser: argparse.ArgumentParser,
    cls: type,
    *,
    skip: Iterable[str] = (),
    choices: Mapping[str, Sequence[str]] | None = None,
    aliases: Mapping[str, Sequence[str]] | None = None,
) -> None:
    """Adds an option for every init field of the dataclass `cls` but those in `skip`.

    A field without a default becomes a required option; `choices` restricts a field's values,
    `aliases` gives a field extra option names (kept for commands documented before the field was named).
    """
    hints = typing.get_type_hints(cls)
    docs = field_docs(cls)
    skipped = set(skip)
    for field in dataclasses.fields(cls):
        if not field.init or field.name in skipped:
            continue
        kind = _without_none(hints[field.name])
        has_default = field.default is not dataclasses.MISSING
        names = [_flag(field.name), *(aliases or {}).get(field.name, ())]
        help_text = docs.get(field.name, "")
        if kind is bool:
            parser.add_argument(
                *names, dest=field.name, action=argparse.BooleanOptionalAction, default=field.default, help=help_text
            )
            continue
        if kind not in (int, float, str):
            raise TypeError(f"{cls.__name__}.{field.name}: no command-line form for {kind}")
        shown = f" (default {field.default})" if has_default and field.default is not None else ""
        parser.add_argument(
            *names,
            dest=field.name,
            type=kind,
            required=not has_default,
            default=field.default if has_default else None,
            choices=(choices or {}).get(field.name),
            help=help_text + shown,
        )


def from_arguments(cls: type[T], args: argparse.Namespace, **overrides: Any) -> T:
    """The dataclass `cls` from the parsed options its fields made (and `overrides`)."""
    values = {f.name: getattr(args, f.name) for f in dataclasses.fields(cls) if f.init and hasattr(args, f.name)}
    return cls(**{**values, **overrides})


def _whole_number(text: str, minimum: int, kind: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be {kind}, got {text!r}") from None
    if value < minimum:
        raise argparse.ArgumentTypeError(f"must be {kind}, got {text}")
    return value


def positive_int(text: str) -> int:
    """An argparse type: a whole number >= 1 (a count of episodes, trials, workers)."""
    return _whole_number(text, 1, "a positive integer")


def count_or_none(text: str) -> int:
    """An argparse type: a whole number >= 0 (a count where 0 means none)."""
    return _whole_number(text, 0, "a whole number >= 0")


def seed_number(text: str) -> int:
    """An argparse type: a seed, a whole number >= 0 (gymnasium and numpy refuse negative seeds)."""
    return _whole_number(text, 0, "a whole number >= 0")
