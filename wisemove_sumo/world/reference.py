"""The scenario file reference (docs/scenarios.md): every key, its type, default and meaning, made
from the config dataclasses themselves (the docstring under each field, `json_config.field_docs`),
so it cannot say what the code does not do.

`wisemove-sumo scenarios --fields` prints it; a test fails when the committed file differs.
"""

from __future__ import annotations

import dataclasses
import json
import types
import typing
from pathlib import Path
from typing import Any

from wisemove_sumo.json_config import field_docs, to_mapping
from wisemove_sumo.world.bicycle import BicycleParams
from wisemove_sumo.world.config import ArrivalLane, DriverProfile, TurnShares, WorldConfig
from wisemove_sumo.world.scenarios import Scenario

SECTIONS: tuple[tuple[str, type], ...] = (
    ("The file", Scenario),
    ("`world`: WorldConfig", WorldConfig),
    ("`world.ego`: BicycleParams", BicycleParams),
    ("`world.drivers[i]`: DriverProfile", DriverProfile),
    ("`world.arrivals[i]`: ArrivalLane", ArrivalLane),
    ("`world.turn_shares`: TurnShares", TurnShares),
)
"""Each table of the reference: the keys of one object of a scenario file, outermost first."""

REGENERATE = "python -m wisemove_sumo scenarios --fields > docs/scenarios.md"
"""The command that rewrites the committed reference."""

INTRO = f"""# Scenario files

<!-- Generated from the config dataclasses by `{REGENERATE}`: do not edit. -->

A scenario is one JSON file: a name, a sentence saying what it is, optionally a network (packaged
or a file), the junction and the ego's movement through it, and the world it runs. Pass its path
wherever a scenario is asked for (`--scenario my.json`, `gym.make(..., scenario="my.json")`); the
packaged ones go by name (`wisemove-sumo scenarios` lists them, `--json` for machines). Every key
below may be left out for its default; an unknown key is an error naming it and the close match,
and every error names the file. Paths (`network`, `net_file`, `route_file`) are relative to the
scenario file's folder. Ranges are `[low, high]` pairs, each value drawn uniformly per episode or
per vehicle.

A network that is not packaged runs as the cut-out of its junction and approaches (built once and
cached); its routes are the junction's movements, named `<incoming edge>><outgoing edge>`. The
paper's traffic fields are enough at any junction the world models:

```json
{{
  "name": "my-junction",
  "network": "nets/city.net.xml.gz",
  "junction": "J12",
  "ego_route": ["E3", "left"],
  "world": {{"npc_count": [0, 6], "arrival_rate": 200.0}}
}}
```

A minimal file, the paper's task with more traffic that keeps coming:

```json
{{
  "name": "busy",
  "description": "Up to 6 NPCs at the start and 300 veh/h into the crossing road's right lane.",
  "world": {{"arrivals": [{{"route": "v", "lane": 0, "rate": 300.0}}]}}
}}
```
"""


def type_text(kind: Any) -> str:
    """A field's type as a scenario file writes it."""
    origin, args = typing.get_origin(kind), typing.get_args(kind)
    if origin in (typing.Union, types.UnionType):
        return " or ".join("null" if arm is type(None) else type_text(arm) for arm in args)
    if origin is tuple:
        if len(args) == 2 and args[1] is Ellipsis:
            return f"list of {type_text(args[0])}"
        return "[" + ", ".join(type_text(a) for a in args) + "]"
    if isinstance(kind, type) and dataclasses.is_dataclass(kind):
        return kind.__name__
    return {float: "number", int: "integer", bool: "true/false", str: "string", Path: "path"}.get(kind, str(kind))


def default_text(field: dataclasses.Field) -> str:
    """A field's default as JSON: `{}` for an object of defaults, a packaged file by its name."""
    if field.default is not dataclasses.MISSING:
        value = field.default
    elif field.default_factory is not dataclasses.MISSING:
        value = field.default_factory()
    else:
        return "required"
    if isinstance(value, Path):
        return f"the packaged `{value.name}`"
    return f"`{json.dumps(_plain(value))}`"


def _plain(value: Any) -> Any:
    """`value` as JSON data, a dataclass equal to its defaults as `{}`."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {} if value == type(value)() else to_mapping(value)
    if isinstance(value, tuple):
        return [_plain(v) for v in value]
    return value


def section(title: str, cls: type) -> str:
    """One object's table: its keys in the dataclass's order."""
    hints = typing.get_type_hints(cls)
    docs = field_docs(cls)
    rows = [
        "| "
        + " | ".join(_cell(c) for c in (f"`{f.name}`", type_text(hints[f.name]), default_text(f), docs.get(f.name, "")))
        + " |"
        for f in dataclasses.fields(cls)
        if f.init
    ]
    summary = " ".join((cls.__doc__ or "").split("\n\n")[0].split())
    return (
        f"## {title}\n\n{summary}\n\n| key | type | default | meaning |\n|---|---|---|---|\n" + "\n".join(rows) + "\n"
    )


def _cell(text: str) -> str:
    """`text` in a markdown table cell (a `|` of its own would end the cell)."""
    return text.replace("|", "\\|")


def scenario_reference() -> str:
    """The whole reference, as docs/scenarios.md holds it."""
    return INTRO + "".join(f"\n{section(title, cls)}" for title, cls in SECTIONS)
