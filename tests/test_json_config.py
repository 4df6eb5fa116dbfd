"""Typed configs from JSON: every kind of field, and an error that names the key, the value and the fix."""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

import pytest

from wisemove_sumo.errors import ConfigError
from wisemove_sumo.json_config import from_mapping, load_json, read_json_object, to_mapping


@dataclass(frozen=True)
class Inner:
    gain: float = 1.0


@dataclass(frozen=True)
class Outer:
    name: str = "x"
    count: int = 1
    flag: bool = False
    pair: tuple[int, int] = (0, 1)
    many: tuple[float, ...] = ()
    path: Path = Path("a.json")
    maybe: int | None = None
    inner: Inner = field(default_factory=Inner)

    def __post_init__(self) -> None:
        if self.count < 0:
            raise ValueError(f"count must be >= 0, got {self.count}")


def test_every_field_kind_converts_and_round_trips():
    data = {
        "name": "y",
        "count": 3,
        "flag": True,
        "pair": [2, 5],
        "many": [1, 2.5],
        "path": "b/c.json",
        "maybe": 4,
        "inner": {"gain": 2},
    }
    config = from_mapping(Outer, data)
    assert config == Outer("y", 3, True, (2, 5), (1.0, 2.5), Path("b/c.json"), 4, Inner(2.0))
    assert from_mapping(Outer, to_mapping(config)) == config


@pytest.mark.parametrize(
    "data, message",
    [
        (
            {"cuont": 1},
            "Outer: unknown key 'cuont'. Did you mean 'count'? Known keys: count, flag, inner, many, "
            "maybe, name, pair, path.",
        ),
        ({"count": True}, "Outer.count must be an integer, got True."),
        ({"count": 1.5}, "Outer.count must be an integer, got 1.5."),
        ({"flag": 1}, "Outer.flag must be true or false, got 1."),
        ({"pair": [1]}, "Outer.pair must have 2 items, got 1: [1]."),
        ({"many": ["a"]}, "Outer.many[0] must be a number, got 'a'."),
        ({"inner": 3}, "Outer.inner must be an object with the fields of Inner, got 3."),
        ({"inner": {"gian": 1}}, "Outer.inner: unknown key 'gian'. Did you mean 'gain'? Known keys: gain."),
        ({"count": -1}, "Outer: count must be >= 0, got -1"),
    ],
)
def test_bad_values_are_named_with_the_fix(data, message):
    with pytest.raises(ConfigError, match=f"^{re.escape(message)}$"):
        from_mapping(Outer, data)


def test_files_missing_malformed_or_not_an_object_are_named(tmp_path):
    with pytest.raises(ConfigError, match="does not exist; pass the path of a JSON file"):
        read_json_object(tmp_path / "missing.json")
    bad = tmp_path / "bad.json"
    bad.write_text('{"count": 1,\n "flag": }')
    with pytest.raises(ConfigError, match="is not valid JSON: Expecting value at line 2, column 10"):
        load_json(Outer, bad)
    listed = tmp_path / "list.json"
    listed.write_text("[1, 2]")
    with pytest.raises(ConfigError, match="must hold a JSON object, got list"):
        load_json(Outer, listed)
    good = tmp_path / "good.json"
    good.write_text('{"inner": {"gain": 0.5}}')
    assert load_json(Outer, good) == Outer(inner=Inner(0.5))
