"""The digest that names a stored experiment's folder: everything its results depend on.

Tables 3 and the stress table keep their trials and episodes in folders named by this digest, so a
rerun after a shipped model, an option's semantics, the world's or the shield's rules changed starts fresh
instead of mixing old results in (the old folders stay where they are, beside the new ones).
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import json
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from wisemove_sumo.backends import PROGRAMMED_POLICIES
from wisemove_sumo.hierarchy.graph import load_graph
from wisemove_sumo.json_config import from_mapping
from wisemove_sumo.options import semantics
from wisemove_sumo.planner import MCTSConfig
from wisemove_sumo.shield import RULES_VERSION, ShieldConfig, in_force
from wisemove_sumo.shield.factory import OURS, shield_kind
from wisemove_sumo.world import WORLD_VERSION
from wisemove_sumo.world.intersection import load_intersection
from wisemove_sumo.world.scenarios import DEFAULT_SCENARIO, load_scenario, load_worlds
from wisemove_sumo.world.traffic_bounds import TrafficBounds, traffic_bounds

DIGEST_LENGTH = 10
"""Hex digits of the digest in a folder name."""


def scenario_slug(scenario: str | Sequence[str] | None) -> str | None:
    """The name that keeps a scenario's (or a mix's: several, or `suite`) runs and tables apart; None
    for the paper's (the names of before)."""
    if scenario is None:
        return None
    name = load_worlds([scenario] if isinstance(scenario, str) else scenario).name
    return None if name == DEFAULT_SCENARIO else name


def behaviour_versions() -> dict[str, int]:
    """What a stored result's episodes depend on besides its files: every option's version
    (`options.semantics()`) and the world's (`world.WORLD_VERSION`, under "world")."""
    return {**semantics(), "world": WORLD_VERSION}


def outdated(versions: dict[str, int] | None) -> dict[str, int]:
    """The options (and "world") whose version differs from the one a result recorded in `versions`
    (`behaviour_versions()`; a name missing, or None, counts as version 1), with the version the
    result was made with."""
    recorded = versions or {}
    return {name: recorded.get(name, 1) for name, now in behaviour_versions().items() if recorded.get(name, 1) != now}


def versions_text(old: dict[str, int]) -> str:
    """`outdated`'s names as a reader sees them: "ChangeLane v1, world v1"."""
    return ", ".join(f"{name} v{version}" for name, version in old.items())


def shield_fingerprint(kind: str = OURS, traffic: TrafficBounds | None = None) -> str:
    """The shield's rules version and its margins as it applies them in a world with `traffic`
    (`shield.in_force`; default: the paper's), as text; for RSS (`kind` "rss") its own version, its
    constants and the margins it takes from ShieldConfig."""
    margins = json.dumps(dataclasses.asdict(in_force(ShieldConfig(), traffic or paper_traffic())), sort_keys=True)
    if kind == OURS:
        return f"shield {RULES_VERSION} " + margins
    from wisemove_sumo.shield import rss

    constants = (rss.RSS_VERSION, rss.NPC_BRAKE_MIN, rss.LATERAL_ACCEL_MAX, rss.LATERAL_BRAKE_MIN)
    return f"rss {constants} " + margins


def scenario_traffic(scenario: str | None = None) -> TrafficBounds:
    """The NPCs' bounds of a scenario's world (`World.traffic`, read from its files without starting
    SUMO); the paper's by default."""
    config = load_scenario(scenario or DEFAULT_SCENARIO).config
    return traffic_bounds(config, max(load_intersection(config.net_file, config.route_file).edge_speeds.values()))


@functools.cache
def paper_traffic() -> TrafficBounds:
    """`scenario_traffic()`, read once."""
    return scenario_traffic()


def setup_digest(
    graph: str,
    *,
    high_level: bool,
    shield: bool | str,
    mcts: Mapping[str, Any] | None = None,
    traffic: TrafficBounds | None = None,
    extra: tuple[str, ...] = (),
) -> str:
    """Digest of the options graph file (and the files it extends), its learned option policies,
    (with `high_level`) its high-level policy, every option's version and the world's, (with
    `shield`: True or a kind of `shield.SHIELD_KINDS`) that shield's rules in a world with
    `traffic` (`shield_fingerprint`), (with `mcts`, a row that plans) the MCTS settings it runs,
    and `extra`.

    The graph files count without their `"description"` (no episode reads it) and their `"mcts"`
    block, which only a planning row reads: that row
    passes its settings as `mcts` and they count resolved (`MCTSConfig` with the code's defaults
    filled in), so a new default changes its digest and a new budget leaves the other rows' alone.
    """
    loaded = load_graph(graph)
    policies = [Path(n.policy) for n in loaded.nodes.values() if n.policy not in PROGRAMMED_POLICIES]
    if high_level and loaded.high_level_policy:
        policies.append(Path(loaded.high_level_policy))
    digest = hashlib.sha256()
    for path in (loaded.source or Path(graph), *loaded.extends):
        digest.update(_digested_json(path))
    for path in policies:
        digest.update(path.read_bytes())
    digest.update(json.dumps(behaviour_versions(), sort_keys=True).encode())
    if mcts is not None:
        digest.update(json.dumps(dataclasses.asdict(from_mapping(MCTSConfig, mcts)), sort_keys=True).encode())
    kind = shield_kind(shield)
    for part in (*extra, shield_fingerprint(kind, traffic)) if kind else extra:
        digest.update(part.encode())
    return digest.hexdigest()[:DIGEST_LENGTH]


def _digested_json(graph_file: Path) -> bytes:
    """A graph file's JSON without its `"mcts"` block and its `"description"`, in one canonical form."""
    data = json.loads(graph_file.read_text())
    data.pop("mcts", None)
    data.pop("description", None)
    return json.dumps(data, sort_keys=True).encode()
