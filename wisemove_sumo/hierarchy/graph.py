"""The options graph (paper, section 3.2): which options exist, how each is driven, how they chain.

A JSON file names the nodes (alias -> option class, parameters, low-level policy), the edges
(which option may follow which), the starting node, the high-level mode (one of `modes.MODES`:
`rl`, a DQN chooses; `mcts`, tree search chooses; `manual`, the graph's own rules choose) and,
for manual mode, ordered rules per node: `{"to": alias, "when": condition}`, where a condition is
a propositional formula over the world's atoms in the verifier's syntax. The first rule whose
condition holds and whose option is available is taken. `description` (optional) says in a
sentence what the graph is (`wisemove-sumo graphs` lists it); nothing else reads it.

A file may lay itself over another with `"extends": "<graph file>"` (relative to itself, else a
packaged graph's name: `"extends": "default"`): its keys replace the other's, except `nodes`,
whose entries are merged alias by alias. A second model set is then a few lines, the policies, and
keeps the first's edges and rules (the packaged `suite`). A policy is a model file relative to the
graph file, else a packaged model's name (`options/Stop.zip`), so a graph of one's own can use the
shipped models from anywhere.

`load_graph` takes a packaged graph's name (`default`, `suite`, `manual`, `general`; `resources.GRAPHS`) or a path.

Everything is checked at load: unknown option or atom, missing policy file, an edge or rule to a
node that does not exist, a node the start cannot reach; the error names the culprit.

`observation` (optional) names what the high-level policy reads: `paper` (the default, the
paper's set and the suite's: `high_level_env.SITUATION`, the atoms, the nearest vehicles) or
`general` (the junction-general observation, `world.general_observation`, of the `general` set).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from wisemove_sumo.backends import PROGRAMMED_POLICIES
from wisemove_sumo.errors import ConfigError, did_you_mean
from wisemove_sumo.hierarchy.modes import MODES
from wisemove_sumo.json_config import read_json_object
from wisemove_sumo.options import OPTIONS
from wisemove_sumo.resources import GRAPHS, MODELS, PackagedFiles
from wisemove_sumo.shield.factory import SHIELD_KINDS, ShieldChoice, shield_kind
from wisemove_sumo.verifier import LTLSyntaxError, Monitor, Verdict, is_propositional, parse
from wisemove_sumo.world import ATOMS

GRAPH_KEYS = (
    "mode",
    "start",
    "nodes",
    "edges",
    "rules",
    "high_level_policy",
    "mcts",
    "shield",
    "description",
    "observation",
)
"""The keys a graph file may have (after `extends` is laid over)."""
OBSERVATIONS = ("paper", "general")
"""What a graph's high-level policy may read (`"observation"`; see the module docstring)."""


@dataclass(frozen=True)
class OptionNode:
    """One option of the graph."""

    alias: str
    option: str
    policy: str
    """A model .zip path (relative to the graph file, else a packaged model's name), "programmed" or
    "programmed-general" (the rule for any junction, `backends.junction_rules`)."""
    additional_ltl: bool = True
    hold: bool = False
    """Apply the option's programmed hold to its controller's actions (`Option.hold`: Stop's brakes
    a slow ego to a stand in the stop region)."""


@dataclass(frozen=True)
class Rule:
    """A manual-mode transition: go to `to` when `when` holds (and its option is available)."""

    to: str
    when: str


@dataclass(frozen=True)
class OptionsGraph:
    """A loaded, checked options graph; see the module docstring."""

    nodes: dict[str, OptionNode]
    edges: dict[str, tuple[str, ...]]
    start: str
    mode: str
    rules: dict[str, tuple[Rule, ...]] = field(default_factory=dict)
    high_level_policy: str | None = None
    mcts: dict[str, Any] = field(default_factory=dict)
    source: Path | None = None
    shield: ShieldChoice = False
    """Run every world step of every option through the runtime shield (`wisemove_sumo.shield`):
    as the file says it, false, true (ours) or a kind's name (`shield_kind` resolves it)."""
    extends: tuple[Path, ...] = ()
    """The graph files this one is laid over (`"extends"`), the nearest first."""
    description: str = ""
    """What the graph is, in a sentence (`"description"`)."""
    observation: str = "paper"
    """What the high-level policy reads (`OBSERVATIONS`): `HighLevelEnv` builds it."""

    @property
    def shield_kind(self) -> str | None:
        """The kind of shield the graph switches on (`shield.SHIELD_KINDS`), None for none."""
        return shield_kind(self.shield)

    def mcts_settings(self, simulations: int | None = None) -> dict[str, Any]:
        """The graph's MCTS settings (`"mcts"`), with the budget `simulations` put in when given:
        what every MCTS run of this graph plans with (the CLI's, Table 3's, the stress table's)."""
        return {**self.mcts, **({"simulations": simulations} if simulations is not None else {})}

    @property
    def aliases(self) -> tuple[str, ...]:
        """Node aliases in file order: the high-level action i is aliases[i]."""
        return tuple(self.nodes)

    def successors(self, alias: str | None) -> tuple[str, ...]:
        """Aliases that may follow `alias` (every node before the first decision)."""
        return self.aliases if alias is None else self.edges[alias]


def _fail(where: str, message: str) -> ConfigError:
    return ConfigError(f"options graph {where}: {message}")


def _check_keys(where: str, data: Mapping, allowed: tuple[str, ...], required: tuple[str, ...] = ()) -> None:
    if not isinstance(data, Mapping):
        raise _fail(where, f"must be a JSON object, got {data!r}.")
    for key in data:
        if key not in allowed:
            raise _fail(where, f"unknown key {key!r}.{did_you_mean(key, allowed)} Allowed: {list(allowed)}.")
    for key in required:
        if key not in data:
            raise _fail(where, f"missing key {key!r}.")


def check_condition(text: str, where: str) -> None:
    """A manual rule's condition must be propositional and over known atoms."""
    try:
        formula = parse(text, atoms=ATOMS)
    except LTLSyntaxError as err:
        raise _fail(where, f"bad condition: {err}") from err
    if not is_propositional(formula):
        raise _fail(where, f"condition {text!r} must be propositional (no F, G, X, U): it is read on one state.")


def load_graph(graph: str | Path) -> OptionsGraph:
    """Reads and checks an options graph: a packaged one by name (`suite`), or a JSON file.

    Raises:
        ConfigError: naming the file, the key or node, and the fix (an unknown name or a missing
            file: `UnknownPackagedNameError`, listing the packaged graphs).
    """
    return _load(GRAPHS.resolve(graph), ())


def _beside(folder: Path, name: str, packaged: PackagedFiles) -> Path:
    """The file a graph at `folder` means by `name`: relative to it if there, else the packaged one
    of that name (or the relative path, for the caller's message)."""
    relative = folder / name if not Path(name).is_absolute() else Path(name)
    if relative.is_file():
        return relative
    return packaged.packaged(name) or relative


def _load(path: Path, extending: tuple[Path, ...]) -> OptionsGraph:
    """`load_graph` of a file that the files `extending` (outermost first) are laid over."""
    data = read_json_object(path, "Options graph")
    if "extends" not in data:
        return graph_from_mapping(data, base=path.parent, source=path)
    where, parent = str(path), data["extends"]
    if not isinstance(parent, str):
        raise _fail(where, f"extends must be the path of a graph file, got {parent!r}.")
    target = _beside(path.parent, parent, GRAPHS).resolve()
    chain = (*extending, path.resolve())
    if target in chain:
        raise _fail(where, f"extends {parent!r}, which extends it back; break the cycle.")
    if not target.is_file():
        raise _fail(
            where,
            f"extends {parent!r}, which is no file relative to {path.parent} and no packaged graph "
            f"({', '.join(GRAPHS.names())}).",
        )
    base = _load(target, chain)
    graph = graph_from_mapping(_laid_over(graph_to_mapping(base), data, where), base=path.parent, source=path)
    return dataclasses.replace(graph, extends=(target, *base.extends))


def _laid_over(base: dict[str, Any], data: Mapping, where: str) -> dict[str, Any]:
    """`data`'s keys over `base`'s (the base's policy paths are absolute already), `nodes` merged
    alias by alias."""
    merged = {**base, **{k: v for k, v in data.items() if k not in ("extends", "nodes")}}
    nodes = data.get("nodes", {})
    if not isinstance(nodes, Mapping):
        raise _fail(where, "nodes must be an object alias -> the node's keys to change.")
    merged["nodes"] = {alias: dict(spec) for alias, spec in base["nodes"].items()}
    for alias, spec in nodes.items():
        if not isinstance(spec, Mapping):
            raise _fail(f"{where} node {alias!r}", f"must be a JSON object, got {spec!r}.")
        merged["nodes"][alias] = {**merged["nodes"].get(alias, {}), **spec}
    return merged


def graph_from_mapping(data: Mapping, base: Path = Path("."), source: Path | None = None) -> OptionsGraph:
    """Builds and checks a graph from already-parsed JSON (`base` resolves relative policy paths)."""
    where = str(source) if source else "<mapping>"
    _check_keys(
        where,
        data,
        GRAPH_KEYS,
        ("mode", "start", "nodes", "edges"),
    )
    if data["mode"] not in MODES:
        raise _fail(where, f"mode must be one of {list(MODES)}, got {data['mode']!r}.")
    shield = data.get("shield", False)
    if not isinstance(shield, bool) and shield not in SHIELD_KINDS:
        hint = did_you_mean(shield, SHIELD_KINDS) if isinstance(shield, str) else ""
        raise _fail(
            where, f"shield must be true or false, or a shield kind ({', '.join(SHIELD_KINDS)}), got {shield!r}.{hint}"
        )
    description = data.get("description", "")
    if not isinstance(description, str):
        raise _fail(where, f"description must be a string, got {description!r}.")
    observation = data.get("observation", "paper")
    if observation not in OBSERVATIONS:
        hint = did_you_mean(observation, OBSERVATIONS) if isinstance(observation, str) else ""
        raise _fail(where, f"observation must be one of {list(OBSERVATIONS)}, got {observation!r}.{hint}")
    nodes: dict[str, OptionNode] = {}
    raw_nodes = data["nodes"]
    if not isinstance(raw_nodes, Mapping) or not raw_nodes:
        raise _fail(where, "nodes must be a non-empty object alias -> {option, policy}.")
    for alias, spec in raw_nodes.items():
        at = f"{where} node {alias!r}"
        _check_keys(at, spec, ("option", "policy", "additional_ltl", "hold"), ("option", "policy"))
        if spec["option"] not in OPTIONS:
            raise _fail(
                at, f"unknown option {spec['option']!r}.{did_you_mean(spec['option'], OPTIONS)} Known: {list(OPTIONS)}."
            )
        hold = spec.get("hold", False)
        if not isinstance(hold, bool):
            raise _fail(at, f"hold must be true or false, got {hold!r}.")
        if hold and not OPTIONS[spec["option"]].has_hold():
            holding = [name for name, cls in OPTIONS.items() if cls.has_hold()]
            raise _fail(at, f"hold is true, but {spec['option']} has no programmed hold (options with one: {holding}).")
        policy = spec["policy"]
        if policy not in PROGRAMMED_POLICIES:
            resolved = _beside(base, policy, MODELS)
            if not resolved.is_file():
                raise _fail(
                    at,
                    f"policy file {str(resolved)!r} does not exist and {policy!r} is no packaged model; train it "
                    f"(`wisemove-sumo train low-level --option {spec['option']}`), name a packaged model "
                    f'(`wisemove-sumo graphs --models` lists them) or use "programmed" or "programmed-general".',
                )
            policy = str(resolved)
        nodes[alias] = OptionNode(alias, spec["option"], policy, bool(spec.get("additional_ltl", True)), hold)
    if data["start"] not in nodes:
        raise _fail(where, f"start {data['start']!r} is not a node.{did_you_mean(data['start'], nodes)}")
    edges: dict[str, tuple[str, ...]] = {}
    raw_edges = data["edges"]
    if not isinstance(raw_edges, Mapping):
        raise _fail(where, "edges must be an object alias -> [aliases].")
    for alias, targets in raw_edges.items():
        if alias not in nodes:
            raise _fail(where, f"edges from {alias!r}, which is not a node.{did_you_mean(alias, nodes)}")
        if not isinstance(targets, list):
            raise _fail(where, f"edges of {alias!r} must be a list of aliases, got {targets!r}.")
        for target in targets:
            if target not in nodes:
                raise _fail(
                    where,
                    f"edge {alias!r} -> {target!r} leads to nowhere: {target!r} is not a node."
                    f"{did_you_mean(str(target), nodes)}",
                )
        edges[alias] = tuple(targets)
    for alias in nodes:
        edges.setdefault(alias, ())
    reached, frontier = {data["start"]}, [data["start"]]
    while frontier:
        for target in edges[frontier.pop()]:
            if target not in reached:
                reached.add(target)
                frontier.append(target)
    unreachable = [a for a in nodes if a not in reached]
    if unreachable:
        raise _fail(
            where,
            f"node {unreachable[0]!r} cannot be reached from the start {data['start']!r}; "
            "add an edge to it or remove it.",
        )
    rules: dict[str, tuple[Rule, ...]] = {}
    raw_rules = data.get("rules", {})
    if MODES[data["mode"]].needs_rules and not raw_rules:
        raise _fail(where, f'{data["mode"]} mode needs rules: alias -> [{{"to": alias, "when": condition}}].')
    for alias, entries in raw_rules.items():
        if alias not in nodes:
            raise _fail(where, f"rules for {alias!r}, which is not a node.{did_you_mean(alias, nodes)}")
        parsed = []
        for i, entry in enumerate(entries):
            at = f"{where} rule {i} of {alias!r}"
            _check_keys(at, entry, ("to", "when"), ("to", "when"))
            if entry["to"] not in edges[alias]:
                raise _fail(at, f"goes to {entry['to']!r}, but there is no edge {alias!r} -> {entry['to']!r}.")
            check_condition(entry["when"], at)
            parsed.append(Rule(entry["to"], entry["when"]))
        rules[alias] = tuple(parsed)
    high_level = data.get("high_level_policy")
    if high_level is not None:
        resolved = _beside(base, high_level, MODELS)
        if MODES[data["mode"]].uses_high_level_policy and not resolved.is_file():
            raise _fail(
                where,
                f"high_level_policy {str(resolved)!r} does not exist and {high_level!r} is no packaged model; "
                "train it with `wisemove-sumo train high-level` or name a packaged model "
                "(`wisemove-sumo graphs --models` lists them).",
            )
        high_level = str(resolved)
    mcts = dict(data.get("mcts", {}))
    return OptionsGraph(
        nodes,
        edges,
        data["start"],
        data["mode"],
        rules,
        high_level,
        mcts,
        source,
        shield,
        description=description,
        observation=observation,
    )


def graph_to_mapping(graph: OptionsGraph) -> dict[str, Any]:
    """The graph as JSON data that `graph_from_mapping` reads back to an equal graph (policy paths
    absolute, as loading resolved them, so the file may live anywhere)."""
    data: dict[str, Any] = {
        "mode": graph.mode,
        "start": graph.start,
        "nodes": {
            a: {"option": n.option, "policy": n.policy, "additional_ltl": n.additional_ltl, "hold": n.hold}
            for a, n in graph.nodes.items()
        },
        "edges": {a: list(targets) for a, targets in graph.edges.items()},
        "rules": {a: [{"to": r.to, "when": r.when} for r in rules] for a, rules in graph.rules.items()},
        "mcts": dict(graph.mcts),
        "shield": graph.shield,
    }
    if graph.high_level_policy is not None:
        data["high_level_policy"] = graph.high_level_policy
    if graph.description:
        data["description"] = graph.description
    if graph.observation != "paper":
        data["observation"] = graph.observation
    return data


class RuleBook:
    """Evaluates manual-mode conditions on the current atoms (compiled once per condition)."""

    def __init__(self) -> None:
        self._monitors: dict[str, Monitor] = {}

    def holds(self, condition: str, atoms: Mapping[str, bool]) -> bool:
        monitor = self._monitors.get(condition)
        if monitor is None:
            monitor = self._monitors[condition] = Monitor(condition, atoms=ATOMS)
        monitor.reset()
        return monitor.step(atoms) is Verdict.TRUE
