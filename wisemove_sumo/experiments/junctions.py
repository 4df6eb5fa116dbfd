"""The junction benchmark (issue 33): the full task at real junctions of SUMO's OpenStreetMap cities.

**What runs.** `junction_sample.draw_sample(per_cell, sample_seed)` draws up to `per_cell`
movements of each (junction type, turn) cell from the accepted junctions of the city networks
that ship in the eclipse-sumo wheel. Each movement runs as a scenario of its own
(`movement_scenario`): the junction's cut-out (the world's default mode) with the junction suite's
traffic (`junction_suite.suite_world`: the `paper` scenario's NPC counts and ranges, the `mixed`
scenario's drivers), the ego on the sampled movement. City streets are shorter than the paper's
roads, so two of the paper's lengths are fitted to each movement by one rule, the same for every
movement (`fit_lengths`, on the cut-out the world runs): the goal line 56.5 m along the outgoing
edge, or GOAL_ROOM before its end where the edge is shorter; the ego's start range [-60, -25] m,
its far end moved up to FIT_MARGIN after where the approach lanes begin. A movement where even
that leaves no room (an outgoing edge shorter than the car, an approach shorter than
`MIN_START_SPAN` beyond the closest start) is refused with its reason and counted, not run.

**Rows** (`ROWS`): a high-level mode on a packaged options graph, with or without a shield.
**Ceiling** (`junction_ceiling`): per movement and seed, whether a rule-keeping ego gets the way
in time to reach the goal at all; each row's success is also given as a share of it.
**Cells**: per row and (type, turn) every episode of that cell's movements, `episodes` seeds each
from `HELD_OUT_SEED`: success, violation, collision (by fault), off-road and timeout % with Wilson
95 % intervals (`stress.cell`). The JSON also keeps every movement's own cell.

**Resumable**, as the stress table: each movement's episodes are chunk files under
`runs/junctions/<row>/<movement>/<setup digest>/seeds-<first>-<last>.json` (`stress.missing_chunks`,
`stress.write_chunk`), the digest naming the graph and its models, the shield's rules and the
movement's scenario, so a rerun runs only the seeds no chunk holds yet. The table is written as
results/junctions.{json,md,png}. Chunks run on any `execution.Executor`: the local pool or Ray
(a worker builds the cut-out it needs from its own wheel's city networks).
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import json
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, NamedTuple

import sumo

from wisemove_sumo.errors import MovementError
from wisemove_sumo.evaluation import evaluate_full_trial
from wisemove_sumo.execution import Executor
from wisemove_sumo.execution.reporting import ProgressEvent, report_to_parent
from wisemove_sumo.experiments.fingerprint import behaviour_versions, setup_digest
from wisemove_sumo.experiments.junction_ceiling import PROBE_VERSION, probe_seeds
from wisemove_sumo.experiments.junction_sample import CITY_NETWORKS, JunctionSample, SampledMovement, draw_sample
from wisemove_sumo.experiments.plots import Cell, heat_map, new_figure, png_bytes, write_bytes_atomic
from wisemove_sumo.experiments.stress import (
    Task,
    cell,
    cell_text,
    finished_episodes,
    missing_chunks,
    rate_text,
    run_chunks,
)
from wisemove_sumo.hierarchy.graph import load_graph
from wisemove_sumo.hierarchy.modes import MODES
from wisemove_sumo.json_config import check_positive
from wisemove_sumo.metrics import rate
from wisemove_sumo.provenance import made_by, stamp, write_atomic, write_json
from wisemove_sumo.resources import GENERAL_GRAPH, GENERAL_MANUAL_GRAPH, MANUAL_GRAPH
from wisemove_sumo.world.bicycle import BicycleParams
from wisemove_sumo.world.config import GOAL_DISTANCE
from wisemove_sumo.world.cutout import cut_out
from wisemove_sumo.world.junction_suite import suite_world
from wisemove_sumo.world.movements import TURNS, resolve_route
from wisemove_sumo.world.path_from_net import read_net, route_path
from wisemove_sumo.world.scenarios import Scenario, scenario_from_mapping

HELD_OUT_SEED = 14_000_000
"""The first seed of every movement's episodes: disjoint from every other evaluation (validation
5e5, training tests 1e6 and 3e6, the main job 2e6, Table 3 4e6, the stress table 6e6 and 12e6)."""
MIN_START_SPAN = 5.0
"""A fitted start range is at least this wide [m]; a shorter approach refuses the movement."""
FIT_MARGIN = 0.5
"""A fitted start range stays this far inside what the cut-out's lanes allow [m]."""
GOAL_ROOM = 5.0
"""A fitted goal line stays this far before the outgoing edge's end [m]: the ego's front crosses it
up to 1.4 m a step (14 m/s), and the whole car must still be on the edge when it does (past the
edge's end the road may be a junction at the cut-out's border, which is not road)."""
TABLE_NAME = "junctions"
GENERAL_VERSION = 7
"""Goes up when the behaviour at junctions other than the packaged crossings changes (the world's
rules there, the general options' rules, the shield's reading of any junction) while every packaged
episode stays the same, so `world.WORLD_VERSION`, `shield.RULES_VERSION` and the options' versions
(which would mark every published table old) stay: the benchmark's chunks of another version never
mix in. What each version changed is in docs/history.md."""
CEILING = "ceiling"
"""The probe's run folder beside the rows' (`junction_ceiling`)."""
MEASURES = {
    "success": "success",
    "violation_ego": "violation by the ego",
    "collision_ego": "collision, ego at fault",
    "timeout": "timeout",
}
"""The PNG's panels: a key of a cell's `rates`, and its title."""


class Row(NamedTuple):
    mode: str
    """The high-level mode (`hierarchy.modes.MODES`)."""
    label: str
    graph: str
    """The packaged options graph (name or path) it drives."""
    shield: bool | str = False


ROWS = {
    "manual": Row("manual", "manual rules (the paper's options)", str(MANUAL_GRAPH)),
    "general-manual": Row("manual", "general rules", str(GENERAL_MANUAL_GRAPH)),
    "general-manual-shield": Row("manual", "general rules + shield", str(GENERAL_MANUAL_GRAPH), shield=True),
    "general-dqn": Row("rl", "general DQN", str(GENERAL_GRAPH)),
    "general-dqn-shield": Row("rl", "general DQN + shield", str(GENERAL_GRAPH), shield=True),
    "general-mcts-shield": Row("mcts", "general DQN with MCTS + shield", str(GENERAL_GRAPH), shield=True),
    "general-dqn-rss": Row("rl", "general DQN + RSS", str(GENERAL_GRAPH), shield="rss"),
}
"""The rows by their slug (the run folder's name)."""


@dataclass(frozen=True)
class JunctionSetup:
    """The benchmark's budget: which movements, and how many episodes of each."""

    per_cell: int = 4
    """Movements drawn per (junction type, turn) cell."""
    sample_seed: int = 0
    """The sample's seed (`junction_sample.draw_sample`)."""
    episodes: int = 10
    """Episodes per movement (seeds from HELD_OUT_SEED)."""
    mcts_episodes: int = 4
    """Episodes per movement of the rows that plan (their first seeds of the others')."""
    comparison_episodes: int | None = None
    """Episodes per movement of the rows our shield does not guard (unshielded, RSS), their first
    seeds of the others' (None: `episodes`): the safety target counts our shield's rows, which need
    the large sample; the rows they are compared with need fewer."""
    simulations: int = 20
    """MCTS simulations per decision."""

    def __post_init__(self) -> None:
        check_positive(self, "per_cell", "episodes", "mcts_episodes", "simulations")
        if self.sample_seed < 0:
            raise ValueError(f"JunctionSetup.sample_seed must be >= 0, got {self.sample_seed}")
        if self.comparison_episodes is not None and not 0 < self.comparison_episodes <= self.episodes:
            raise ValueError(
                f"JunctionSetup.comparison_episodes must be in 1..episodes ({self.episodes}), got "
                f"{self.comparison_episodes}; leave it out to run every row `episodes` times"
            )

    def row_episodes(self, row: str) -> int:
        """Episodes per movement of `row` (the CEILING probes every episode any row runs)."""
        if row == CEILING:
            return self.episodes
        spec = ROWS[row]
        if MODES[spec.mode].plans:
            return self.mcts_episodes
        if spec.shield is not True and self.comparison_episodes is not None:
            return self.comparison_episodes
        return self.episodes

    def mcts(self, row: str) -> dict | None:
        """The MCTS settings of a row that plans (its graph's, at `simulations`), else None."""
        spec = ROWS[row]
        return load_graph(spec.graph).mcts_settings(self.simulations) if MODES[spec.mode].plans else None


def movement_name(movement: SampledMovement) -> str:
    """A movement's name: `<network file stem>:<junction>:<incoming>><outgoing>`."""
    stem = Path(movement.network).name.split(".")[0]
    return f"{stem}:{movement.junction}:{movement.ego_route[0]}>{movement.ego_route[1]}"


def movement_slug(movement: SampledMovement) -> str:
    """The movement's run folder: its name with the characters a file name cannot hold replaced,
    and a short digest of the name (OSM edge ids differ only in `#` and `-`)."""
    name = movement_name(movement)
    safe = "".join(c if c.isalnum() or c in "-_." else "_" for c in name)
    return f"{safe[:80]}-{hashlib.sha256(name.encode()).hexdigest()[:8]}"


def network_path(movement: SampledMovement) -> Path:
    """The movement's network file: relative to SUMO_HOME when it lies there."""
    path = Path(movement.network)
    return path if path.is_absolute() else Path(sumo.SUMO_HOME) / path


@functools.cache
def _net(path: str) -> Any:
    """A cut-out's sumolib network, read once a process (several movements share a junction)."""
    return read_net(path)


def fit_lengths(movement: SampledMovement, world: dict[str, Any]) -> tuple[float, tuple[float, float]] | str:
    """(goal distance, ego start range) fitted to the movement's roads (module docstring), or why
    it cannot be: the reason a refused movement gives."""
    length = BicycleParams().length
    low, high = world["ego_start_s"]
    net = _net(str(cut_out(network_path(movement), movement.junction)))
    try:  # the world's own test of a movement (the sample's pool reads the links' letters only)
        resolve_route(net, movement.junction, movement.ego_route[0], list(movement.ego_route))
    except MovementError as error:
        return f"not a movement the world drives: {error}"
    path = route_path(net, *movement.ego_route, upstream=-low + length)
    if path.outgoing_length < length + GOAL_ROOM:
        return f"outgoing edge {path.outgoing_length:.1f} m, shorter than the ego ({length} m) and {GOAL_ROOM} m"
    goal = min(GOAL_DISTANCE, math.floor((path.outgoing_length - GOAL_ROOM) * 100) / 100)
    lane = max(path.drivable_lanes, key=lambda i: path.lane_reach[i])
    low = max(low, math.ceil((path.lane_reach[lane] + length + FIT_MARGIN) * 100) / 100)
    if high - low < MIN_START_SPAN:
        return f"approach {-path.lane_reach[lane]:.1f} m, too short for a start range of {MIN_START_SPAN} m"
    return goal, (low, high)


def movement_mapping(movement: SampledMovement) -> dict[str, Any] | str:
    """The movement as a scenario file's mapping (`fit_lengths`), or the reason it is refused.
    Its network is named as the sample names it, resolved where the scenario is built."""
    world = suite_world()
    fitted = fit_lengths(movement, world)
    if isinstance(fitted, str):
        return fitted
    goal, start = fitted
    return {
        "name": movement_name(movement),
        "description": f"{movement.type} junction, the ego turns {movement.movement}",
        "network": movement.network,
        "junction": movement.junction,
        "ego_route": list(movement.ego_route),
        "world": {**world, "goal_distance": goal, "ego_start_s": list(start)},
    }


def movement_scenario(mapping: dict[str, Any]) -> Scenario:
    """The scenario of a `movement_mapping` (its network resolved against SUMO_HOME)."""
    network = Path(mapping["network"])
    if not network.is_absolute():
        network = Path(sumo.SUMO_HOME) / network
    return scenario_from_mapping({**mapping, "network": str(network)}, network.parent, mapping["name"])


class JunctionTask(NamedTuple):
    """One chunk of one movement's episodes, run by a worker."""

    task: Task
    """Its number, row, movement name (`Task.scenario`), folder and seeds."""
    mapping: dict[str, Any]
    mcts: dict | None = None
    """The row's MCTS settings (a row that plans)."""


def cell_folder(
    runs: Path, row: str, movement: SampledMovement, mapping: dict[str, Any], mcts: dict | None = None
) -> Path:
    """Where a movement's chunk files live for a row (or the CEILING probe): `fingerprint.setup_digest`
    of its graph and models, (shield rows) the shield's rules, and the movement's scenario with
    SUMO's version and GENERAL_VERSION; the probe's: its version, the world's and options' versions
    and the same scenario."""
    scenario = json.dumps({**mapping, "sumo": sumo.__version__, "general": GENERAL_VERSION}, sort_keys=True)
    if row == CEILING:
        probe = json.dumps({"probe": PROBE_VERSION, "versions": behaviour_versions()}, sort_keys=True)
        digest = hashlib.sha256((probe + scenario).encode()).hexdigest()[:16]
    else:
        spec = ROWS[row]
        digest = setup_digest(
            spec.graph,
            high_level=MODES[spec.mode].uses_high_level_policy,
            shield=spec.shield,
            mcts=mcts,
            extra=(scenario,),
        )
    return runs / TABLE_NAME / row / movement_slug(movement) / digest


def chunk_episodes(job: JunctionTask) -> list[dict]:
    """Runs one chunk on a worker, reporting ("episode", outcome) as each ends; returns its episodes
    (the CEILING's: its probes)."""
    task = job.task
    config = movement_scenario(job.mapping).config
    if task.row == CEILING:
        return probe_seeds(config, task.seeds, lambda p: report_to_parent((task.number, "episode", p["outcome"])))
    spec = ROWS[task.row]
    return evaluate_full_trial(
        spec.graph,
        spec.mode,
        task.seeds,
        job.mcts,
        on_episode=lambda e: report_to_parent((task.number, "episode", e["outcome"])),
        scenario=config,
        shield=spec.shield,
    )


class Plan(NamedTuple):
    sample: JunctionSample
    mappings: dict[str, dict[str, Any]]
    """Movement name -> its scenario mapping, for the movements that run."""
    refused: dict[str, str]
    """Movement name -> why it does not run."""
    tasks: list[JunctionTask]
    """The chunks still to run."""


def plan(rows: Sequence[str], setup: JunctionSetup, runs: Path, net_files: Sequence[Path] | None = None) -> Plan:
    """The sample (of `net_files`; default: the city networks), each movement's scenario (or why
    not) and the chunks still to run."""
    sample = draw_sample(setup.per_cell, setup.sample_seed, net_files)
    mappings: dict[str, dict[str, Any]] = {}
    refused: dict[str, str] = {}
    tasks: list[JunctionTask] = []
    settings = {row: setup.mcts(row) for row in rows}  # each graph read once, not once a movement
    for movement in sample.movements:
        name = movement_name(movement)
        mapping = movement_mapping(movement)
        if isinstance(mapping, str):
            refused[name] = mapping
            continue
        mappings[name] = mapping
        for row in (*rows, CEILING):
            mcts = settings.get(row)
            folder = cell_folder(runs, row, movement, mapping, mcts)
            for seeds in missing_chunks(folder, setup.row_episodes(row), HELD_OUT_SEED):
                tasks.append(JunctionTask(Task(len(tasks), row, name, folder, seeds), mapping, mcts))
    return Plan(sample, mappings, refused, tasks)


def collect(rows: Sequence[str], setup: JunctionSetup, runs: Path, planned: Plan) -> dict:
    """The table from the finished chunks: per row a cell per (type, turn) with all its movements'
    episodes, and each movement's own cell."""
    by_name = {movement_name(m): m for m in planned.sample.movements}
    table: dict = {
        "setup": dataclasses.asdict(setup),
        "first_seed": HELD_OUT_SEED,
        "sample": planned.sample.as_json(),
        "refused": planned.refused,
        "rows": {},
        "movements": {},
        "incomplete": [],
        "provenance": stamp(),
    }
    for row in rows:
        count, mcts = setup.row_episodes(row), setup.mcts(row)
        wanted = range(HELD_OUT_SEED, HELD_OUT_SEED + count)
        by_cell: dict[str, list[dict]] = {}
        own: dict[str, dict] = {}
        for name, mapping in planned.mappings.items():
            movement = by_name[name]
            have = finished_episodes(cell_folder(runs, row, movement, mapping, mcts))
            episodes = [have[s] for s in wanted if s in have]
            if len(episodes) < count:
                table["incomplete"].append(f"{row}/{name}: {len(episodes)} of {count}")
            if episodes:
                own[name] = cell(episodes)
                by_cell.setdefault(cell_key(movement.type, movement.movement), []).extend(episodes)
        table["rows"][row] = {key: cell(episodes) for key, episodes in by_cell.items()}
        table["movements"][row] = own
    table["ceiling"], table["ceiling_movements"] = _ceilings(setup, runs, planned, table["incomplete"])
    return table


def _ceilings(setup: JunctionSetup, runs: Path, planned: Plan, incomplete: list[str]) -> tuple[dict, dict]:
    """Per (type, turn) cell and per movement: the % of episodes a rule-keeping ego can win at all
    (Wilson interval), with the seeds where it cannot and where the probe was undecided."""
    by_name = {movement_name(m): m for m in planned.sample.movements}
    wanted = range(HELD_OUT_SEED, HELD_OUT_SEED + setup.episodes)
    by_cell: dict[str, list[dict]] = {}
    own: dict[str, dict] = {}
    for name, mapping in planned.mappings.items():
        movement = by_name[name]
        have = finished_episodes(cell_folder(runs, CEILING, movement, mapping))
        probes = [have[s] for s in wanted if s in have]
        if len(probes) < setup.episodes:
            incomplete.append(f"{CEILING}/{name}: {len(probes)} of {setup.episodes}")
        if probes:
            own[name] = _ceiling_cell(probes)
            by_cell.setdefault(cell_key(movement.type, movement.movement), []).extend(probes)
    return {key: _ceiling_cell(probes) for key, probes in by_cell.items()}, own


def _ceiling_cell(probes: list[dict]) -> dict:
    return {
        "ceiling": rate(sum(p["feasible"] for p in probes), len(probes)),
        "no_way": [p["seed"] for p in probes if not p["feasible"]],
        "undecided": [p["seed"] for p in probes if p["undecided"]],
    }


def cell_key(junction_type: str, turn: str) -> str:
    """A (type, turn) cell's key in the table: `traffic_light/left`."""
    return f"{junction_type}/{turn}"


def run_junctions(
    rows: Sequence[str],
    setup: JunctionSetup,
    runs: Path,
    results: Path,
    workers: int,
    on_event: Callable[[ProgressEvent], None] | None = None,
    on_chunk_done: Callable[[Task], None] | None = None,
    executor: Executor | None = None,
    planned: Plan | None = None,
) -> tuple[dict, tuple[Path, Path, Path]]:
    """Runs the missing chunks of `planned` (default: `plan(rows, setup, runs)`) on `executor`
    (default: the local pool of `workers` processes), each chunk's file written here as its
    episodes come back, then writes results/junctions.{json,md,png}."""
    planned = planned or plan(rows, setup, runs)
    calls = [(job,) for job in planned.tasks]
    run_chunks(chunk_episodes, calls, [job.task for job in planned.tasks], workers, on_event, on_chunk_done, executor)
    table = collect(rows, setup, runs, planned)
    return table, write_table(table, results)


def cells_in_order(table: dict) -> list[str]:
    """Every (type, turn) cell of the sample that has movements, in the sample's order."""
    available = table["sample"]["available"]
    return [cell_key(t, turn) for t, turns in available.items() for turn in TURNS if turns.get(turn)]


def markdown(table: dict) -> str:
    """The table: one block per measure, rows by (type, turn) cell; the sample, the refused
    movements, the setup and the provenance below (its PNG is `junctions.png` beside it)."""
    setup, sample = table["setup"], table["sample"]
    cells = cells_in_order(table)
    run = {c for cells_of_row in table["rows"].values() for c in cells_of_row}
    shown_cells = [c for c in cells if c in run]
    lines = [
        "# Junction benchmark: the full task at real junctions of SUMO's city networks",
        "",
        f"Outcome % of the full task and its Wilson 95 % interval [low, high], per junction type and the "
        f"ego's turn, over {setup['per_cell']} movements drawn per cell (sample seed {sample['seed']}, "
        f"SUMO {sample['sumo_version']}) {_sampled_from(sample['networks'])}, "
        f"{setup['episodes']} episodes each ({_fewer_episodes(setup)}{setup['mcts_episodes']} with MCTS, "
        f"{setup['simulations']} simulations per decision) on held-out seeds from {table['first_seed']:,}, in each "
        "junction's cut-out with the junction suite's traffic (the paper's NPC counts, the mixed "
        "scenario's drivers). A violation is the ego's when its own move broke a rule; a foe that came into a "
        "conflict area while the ego was in it (phi2's others' part) stands beside the collisions by the other's "
        "fault. Collisions are split by who was at fault.",
        "",
        "![Junction benchmark](junctions.png)",
        "",
    ]
    for key, title in (("success", "Success"), ("violation", "Violation by the ego"), ("collision", "Collision")):
        lines += [f"## {title} %", "", "| row | " + " | ".join(shown_cells) + " |", "|---|" + "---|" * len(shown_cells)]
        for row, spec in ROWS.items():
            row_cells = table["rows"].get(row)
            if not row_cells:
                continue
            shown = [
                "-" if (c := row_cells.get(name)) is None else f"{cell_text(c['rates'], key)} n={c['episodes']}"
                for name in shown_cells
            ]
            lines.append(f"| {spec.label} | " + " | ".join(shown) + " |")
        lines.append("")
    lines += _ceiling_lines(table, shown_cells)
    lines += _timeouts(table, shown_cells)
    lines += _sample_lines(table)
    if table["incomplete"]:
        lines += ["Movements not finished yet: " + "; ".join(table["incomplete"]) + ".", ""]
    p = table["provenance"]
    lines.append(f"Made by {made_by(p)} on {p['created']}.")
    return "\n".join(lines) + "\n"


def _ceiling_lines(table: dict, cells: list[str]) -> list[str]:
    """The ceiling per cell, and each row's success as a share of it (success % / ceiling %)."""
    ceiling = table.get("ceiling", {})
    if not ceiling:
        return []
    lines = [
        "## Ceiling % and success as a share of it",
        "",
        "The ceiling: the % of episodes in which a rule-keeping ego gets the way in time to reach the goal at all "
        "(`experiments/junction_ceiling.py`); below it each row's success % divided by the ceiling %.",
        "",
        "| row | " + " | ".join(cells) + " |",
        "|---|" + "---|" * len(cells),
        "| ceiling | " + " | ".join(rate_text(ceiling[c]["ceiling"]) if c in ceiling else "-" for c in cells) + " |",
    ]
    for row, spec in ROWS.items():
        row_cells = table["rows"].get(row)
        if not row_cells:
            continue
        shown = []
        for name in cells:
            c, top = row_cells.get(name), ceiling.get(name, {}).get("ceiling")
            shown.append(
                f"{100 * c['rates']['success']['rate'] / top['rate']:.1f} %" if c and top and top["rate"] else "-"
            )
        lines.append(f"| {spec.label} | " + " | ".join(shown) + " |")
    return [*lines, ""]


def _fewer_episodes(setup: dict) -> str:
    """How many episodes the rows without our shield run, when that is fewer ('' if not)."""
    fewer = setup.get("comparison_episodes")
    return f"{fewer} in the rows without our shield, " if fewer is not None and fewer < setup["episodes"] else ""


def _sampled_from(networks: Sequence[str]) -> str:
    if tuple(networks) == CITY_NETWORKS:
        return "from the OpenStreetMap city networks of the eclipse-sumo wheel"
    return "sampled from " + ", ".join(Path(n).name for n in networks)


def _timeouts(table: dict, cells: list[str]) -> list[str]:
    lines = ["## Timeout and off-road %", "", "| row | " + " | ".join(cells) + " |", "|---|" + "---|" * len(cells)]
    for row, spec in ROWS.items():
        row_cells = table["rows"].get(row)
        if not row_cells:
            continue
        shown = [
            f"{rate_text(c['rates']['timeout'])} / {rate_text(c['rates']['off_road'])}"
            if (c := row_cells.get(n))
            else "-"
            for n in cells
        ]
        lines.append(f"| {spec.label} | " + " | ".join(shown) + " |")
    return [*lines, ""]


def _timeout_text(c: dict | None) -> str:
    return f"{rate_text(c['rates']['timeout'])} / {rate_text(c['rates']['off_road'])}" if c else "-"


def _sample_lines(table: dict) -> list[str]:
    sample = table["sample"]
    lines = ["## The sample", "", "| type | turn | movements in the pool | drawn | run |", "|---|---|---|---|---|"]
    refused = table["refused"]
    for junction_type, turns in sample["available"].items():
        for turn in TURNS:
            drawn = [m for m in sample["movements"] if m["type"] == junction_type and m["movement"] == turn]
            names = [movement_name(_movement(m)) for m in drawn]
            lines.append(
                f"| {junction_type} | {turn} | {turns.get(turn, 0)} | {len(drawn)} | "
                f"{sum(n not in refused for n in names)} |"
            )
    lines.append("")
    if refused:
        lines += ["Movements drawn but not run (the paper's lengths do not fit even when fitted):", ""]
        lines += [f"- `{name}`: {reason}" for name, reason in refused.items()]
        lines.append("")
    return lines


def _movement(data: dict) -> SampledMovement:
    return SampledMovement(**{**data, "ego_route": tuple(data["ego_route"])})


def plot_junctions(table: dict) -> bytes:
    """The table as a PNG: per measure a heat map of rows by (type, turn) cell, each cell's rate and
    interval written in, shaded by how far it falls short (100 - success, or the failure %)."""
    rows = [row for row in ROWS if table["rows"].get(row)]
    run = {c for cells_of_row in table["rows"].values() for c in cells_of_row}
    cells = [c for c in cells_in_order(table) if c in run]
    labels = [ROWS[row].label for row in rows]
    grids = {
        key: [
            [
                (r["rate"], r["low"], r["high"])
                if (r := table["rows"][row].get(c, {}).get("rates", {}).get(key))
                else None
                for c in cells
            ]
            for row in rows
        ]
        for key in MEASURES
    }
    shades = {
        key: [[(100.0 - c[0] if key == "success" else c[0]) if c else 0.0 for c in line] for line in grid]
        for key, grid in grids.items()
    }
    top = max([1.0, *(v for shade in shades.values() for line in shade for v in line)])
    figure = new_figure(max(8.0, 0.9 * len(cells) + 3.0), (0.5 * max(len(rows), 1) + 1.2) * len(MEASURES) + 0.4)
    panels = figure.subplots(len(MEASURES), 1, squeeze=False).flat
    for axes, (key, title) in zip(panels, MEASURES.items(), strict=True):
        heat_map(axes, labels, cells, grids[key], shades[key], top)
        axes.set_title(title, fontsize=10)
        axes.tick_params(axis="x", labelsize=7, rotation=30)
        axes.tick_params(axis="y", labelsize=8)
    figure.suptitle("Junction benchmark: outcome % and Wilson 95 % interval per row and (type, turn)", fontsize=11)
    return png_bytes(figure)


def _rate_cell(c: dict | None, key: str) -> Cell | None:
    r = c["rates"][key] if c else None
    return (r["rate"], r["low"], r["high"]) if r else None


def write_table(table: dict, results: Path) -> tuple[Path, Path, Path]:
    """Writes results/junctions.{json,md,png}, atomically."""
    return (
        write_json(results / f"{TABLE_NAME}.json", table),
        write_atomic(results / f"{TABLE_NAME}.md", markdown(table)),
        write_bytes_atomic(results / f"{TABLE_NAME}.png", plot_junctions(table)),
    )
