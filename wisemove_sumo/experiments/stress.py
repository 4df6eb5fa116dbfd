"""The stress table: the full task per high-level decider (rows) on every scenario of the suite (columns).

Rows: the options graph's manual rules, the shipped DQN, and MCTS on it (100 simulations per
decision), each also shielded; and the same for the suite-trained model set's DQN and MCTS
(`SUITE_GRAPH`). Cells: success, the ego's violation and collision % (the collisions split by who
was at fault, see `wisemove_sumo.metrics.attribute_fault`, and beside the other-at-fault ones the
rules another vehicle broke, `world.traffic_rules`), each with its Wilson 95 % interval, over held-out
seeds from HELD_OUT_SEED, the shield rows' from SHIELD_HELD_OUT_SEED (disjoint from every other
evaluation: validation 5e5, training tests 1e6 and 3e6, the main job 2e6, Table 3 4e6).

Resumable: each cell's episodes are written in chunk files of CHUNK episodes under
`runs/stress/<row>/<scenario>/<setup digest>/seeds-<first>-<last>.json`, the digest naming the
models, the scenario's world and the MCTS budget, so a rerun runs only the seeds no chunk holds yet
and never mixes episodes of other models. The table is written as results/stress.{json,md,png}.
"""

from __future__ import annotations

import dataclasses
import json
import math
from collections import Counter
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

from wisemove_sumo.errors import DataFileError
from wisemove_sumo.evaluation import FULL_OUTCOMES, evaluate_full_trial, outcome_intervals, shield_totals
from wisemove_sumo.execution import Executor, make_executor
from wisemove_sumo.execution.reporting import ProgressEvent, report_to_parent
from wisemove_sumo.experiments.fingerprint import scenario_traffic, setup_digest
from wisemove_sumo.experiments.plots import Cell, heat_map, new_figure, png_bytes, write_bytes_atomic
from wisemove_sumo.hierarchy.graph import load_graph
from wisemove_sumo.hierarchy.modes import MODES
from wisemove_sumo.json_config import check_positive
from wisemove_sumo.metrics import rate, summarize
from wisemove_sumo.provenance import made_by, stamp, write_atomic, write_json
from wisemove_sumo.resources import DEFAULT_GRAPH, SUITE_GRAPH
from wisemove_sumo.world.scenarios import load_scenario, scenario_names

HELD_OUT_SEED = 6_000_000
"""The first seed of every cell of the rows without the shield (the same seeds in every such cell:
those rows meet the same traffic)."""
SHIELD_HELD_OUT_SEED = 12_000_000
"""The first seed of the shield rows' cells. The shield's rules were worked out from failed episodes
on seeds from HELD_OUT_SEED up to here (docs/history.md), so none of those is held out for it: its
rows are measured on seeds nobody has looked at."""
CHUNK = 25
"""Episodes per chunk file (the unit of resumption and of work for one worker)."""


class Row(NamedTuple):
    mode: str
    """The high-level mode (one of `hierarchy.modes.MODES`; its decider `deciders.make_decider`'s)."""
    label: str
    shield: bool | str = False
    """Every world step goes through a shield: True our runtime shield (`wisemove_sumo.shield`),
    "rss" Intel's RSS behind the same interface (`shield.rss`)."""
    first_seed: int = HELD_OUT_SEED
    """The first seed of the row's cells."""
    models: str = "paper"
    """Whose options graph and models: `paper` (trained on the paper's task) or `suite` (trained on
    every scenario); `StressSetup.graph_of`."""


ROWS = {
    "manual": Row("manual", "manual rules"),
    "dqn": Row("rl", "DQN"),
    "dqn-mcts": Row("mcts", "DQN with MCTS"),
    "manual-shield": Row("manual", "manual rules + shield", shield=True, first_seed=SHIELD_HELD_OUT_SEED),
    "dqn-shield": Row("rl", "DQN + shield", shield=True, first_seed=SHIELD_HELD_OUT_SEED),
    "dqn-mcts-shield": Row("mcts", "DQN with MCTS + shield", shield=True, first_seed=SHIELD_HELD_OUT_SEED),
    "suite-dqn": Row("rl", "suite-trained DQN", models="suite"),
    "suite-dqn-mcts": Row("mcts", "suite-trained DQN with MCTS", models="suite"),
    "suite-dqn-shield": Row(
        "rl", "suite-trained DQN + shield", shield=True, first_seed=SHIELD_HELD_OUT_SEED, models="suite"
    ),
    "suite-dqn-mcts-shield": Row(
        "mcts", "suite-trained DQN with MCTS + shield", shield=True, first_seed=SHIELD_HELD_OUT_SEED, models="suite"
    ),
    "dqn-rss": Row("rl", "DQN + RSS", shield="rss", first_seed=SHIELD_HELD_OUT_SEED),
    "suite-dqn-rss": Row(
        "rl", "suite-trained DQN + RSS", shield="rss", first_seed=SHIELD_HELD_OUT_SEED, models="suite"
    ),
}
"""The rows by their slug (the run folder's name)."""
RSS_ROWS = ("dqn-rss", "suite-dqn-rss")
"""The rows under Intel's RSS shield, kept in a table of their own (`RSS_TABLE_NAME`) so that the
published stress table is never rewritten by a run of them alone."""
TABLE_NAME = "stress"
RSS_TABLE_NAME = "stress-rss"
"""The files' names in results/: `stress.{json,md,png}`, and `stress-rss.*` for RSS_ROWS."""
MEASURES = {
    "success": "success",
    "violation_ego": "violation by the ego",
    "collision_ego": "collision, ego at fault",
    "collision_other": "collision, other at fault",
    "violation_other": "rule broken by another (phi2's others' part)",
}
"""The PNG's panels: a key of a cell's `rates`, and its title. A violation is the ego's when its own
move broke the rule (`world.traffic_rules`); phi2's others' part, another vehicle coming into the
junction while the ego crossed it, is shown like an other-at-fault collision."""


def suite_scenarios() -> tuple[str, ...]:
    """Every scenario file of the suite (`configs/scenarios/*.json`), `paper` first."""
    names = scenario_names()
    return ("paper", *(n for n in names if n != "paper")) if "paper" in names else names


@dataclass(frozen=True)
class StressSetup:
    """The table's budget and what it runs."""

    graph: str = str(DEFAULT_GRAPH)
    """The shipped options graph (its DQN, its rules, its options), of the rows of the paper's models."""
    suite_graph: str = str(SUITE_GRAPH)
    """The suite-trained model set's options graph, of the `suite-*` rows."""
    episodes: int = 500
    """Episodes per cell of the manual and DQN rows."""
    mcts_episodes: int = 200
    """Episodes per cell of the MCTS row."""
    simulations: int = 100
    """MCTS simulations per decision."""

    def __post_init__(self) -> None:
        check_positive(self, "episodes", "mcts_episodes", "simulations")

    def cell_episodes(self, row: str) -> int:
        return self.mcts_episodes if MODES[ROWS[row].mode].plans else self.episodes

    def graph_of(self, row: str) -> str:
        return self.suite_graph if ROWS[row].models == "suite" else self.graph

    def mcts(self, row: str) -> dict:
        return load_graph(self.graph_of(row)).mcts_settings(self.simulations)


def _portable(value: object) -> str:
    """A path by its file name (the digest must not depend on where the checkout lives)."""
    return value.name if isinstance(value, Path) else str(value)


def cell_folder(runs: Path, row: str, scenario: str, setup: StressSetup) -> Path:
    """Where a cell's chunk files live: `fingerprint.setup_digest` of the row's graph and models, the
    options' versions, the scenario's world configuration, (MCTS) the simulations and (shield rows)
    the shield's rules and margins as they hold in that world, so other setups never mix in."""
    world = load_scenario(scenario)
    extra = [json.dumps(dataclasses.asdict(world.config), sort_keys=True, default=_portable)]
    digest = setup_digest(
        setup.graph_of(row),
        high_level=MODES[ROWS[row].mode].uses_high_level_policy,
        shield=ROWS[row].shield,
        mcts=setup.mcts(row) if MODES[ROWS[row].mode].plans else None,
        traffic=scenario_traffic(scenario),
        extra=tuple(extra),
    )
    return runs / "stress" / row / world.name / digest


def finished_episodes(folder: Path) -> dict[int, dict]:
    """The episodes of every chunk file in `folder`, by seed."""
    return finished_episodes_and_commits(folder)[0]


def finished_episodes_and_commits(folder: Path) -> tuple[dict[int, dict], dict[int, str]]:
    """`finished_episodes`, and the commit that ran each of them (its chunk file's stamp), by seed:
    the chunk files read once for both."""
    episodes: dict[int, dict] = {}
    commits: dict[int, str] = {}
    for path in sorted(folder.glob("seeds-*.json")):
        chunk = json.loads(path.read_text())
        commit = chunk.get("stamp", {}).get("commit", "unknown")
        for episode in chunk["episodes"]:
            episodes[episode["seed"]] = episode
            commits[episode["seed"]] = commit
    return episodes, commits


def missing_chunks(folder: Path, episodes: int, first_seed: int = HELD_OUT_SEED) -> list[list[int]]:
    """The cell's seeds no chunk file holds yet, in runs of consecutive seeds of at most CHUNK."""
    have = finished_episodes(folder)
    chunks: list[list[int]] = []
    for seed in range(first_seed, first_seed + episodes):
        if seed in have:
            continue
        if chunks and chunks[-1][-1] == seed - 1 and len(chunks[-1]) < CHUNK:
            chunks[-1].append(seed)
        else:
            chunks.append([seed])
    return chunks


class Task(NamedTuple):
    """One chunk of one cell, run by a worker."""

    number: int
    """The chunk's place in the plan (the `trial` of its progress events)."""
    row: str
    scenario: str
    folder: Path
    seeds: list[int]


def chunk_episodes(task: Task, setup: StressSetup) -> list[dict]:
    """Runs one chunk on a worker, reporting ("episode", outcome) as each ends; returns its episodes."""
    row = ROWS[task.row]
    return evaluate_full_trial(
        setup.graph_of(task.row),
        row.mode,
        task.seeds,
        setup.mcts(task.row) if MODES[row.mode].plans else None,
        on_episode=lambda e: report_to_parent((task.number, "episode", e["outcome"])),
        scenario=task.scenario,
        shield=row.shield or None,
    )


def write_chunk(task: Task, episodes: list[dict]) -> Path:
    """Writes a chunk's file (in the driver, as the chunk's episodes come back)."""
    name = f"seeds-{task.seeds[0]}-{task.seeds[-1]}.json"
    return write_json(
        task.folder / name, {"row": task.row, "scenario": task.scenario, "episodes": episodes, "stamp": stamp()}
    )


def run_chunk(task: Task, setup: StressSetup) -> int:
    """Runs one chunk in this process and writes its chunk file; returns the episodes run."""
    episodes = chunk_episodes(task, setup)
    write_chunk(task, episodes)
    return len(episodes)


def plan(rows: Sequence[str], scenarios: Sequence[str], setup: StressSetup, runs: Path) -> list[Task]:
    """The chunks still to run, cell by cell (row-major)."""
    tasks: list[Task] = []
    for row in rows:
        for scenario in scenarios:
            folder = cell_folder(runs, row, scenario, setup)
            for seeds in missing_chunks(folder, setup.cell_episodes(row), ROWS[row].first_seed):
                tasks.append(Task(len(tasks), row, scenario, folder, seeds))
    return tasks


def cell(episodes: list[dict]) -> dict:
    """A cell from its episodes: outcome counts and % with Wilson 95 % intervals (the collisions by
    fault, and the violations by cause where every episode says it: episodes run before the metric
    existed do not), the episodes' metrics aggregated, and (shield rows) the shield's counters
    (`evaluation.shield_totals`)."""
    n = len(episodes)
    rates = {**outcome_intervals(episodes), **_by_fault(episodes, "collision")}
    if all("violation" in e["metrics"] for e in episodes):
        rates.update(_by_fault(episodes, "violation"))
    return {
        "episodes": n,
        "seeds": [episodes[0]["seed"], episodes[-1]["seed"]] if episodes else [],
        "counts": {k: sum(e["outcome"] == k for e in episodes) for k in FULL_OUTCOMES},
        "rates": rates,
        "metrics": summarize([e["metrics"] for e in episodes]),
        **({"shield": totals} if (totals := shield_totals(episodes)) else {}),
    }


def _by_fault(episodes: list[dict], outcome: str) -> dict[str, dict]:
    """`<outcome>_ego` and `<outcome>_other`: the % of episodes ending in `outcome` by who was at fault."""
    faults = Counter(
        (e["metrics"][outcome] or {}).get("at_fault", "unknown") for e in episodes if e["outcome"] == outcome
    )
    return {
        f"{outcome}_ego": rate(faults["ego"], len(episodes)),
        f"{outcome}_other": rate(faults["other"], len(episodes)),
    }


def collect(rows: Sequence[str], scenarios: Sequence[str], setup: StressSetup, runs: Path) -> dict:
    """The table from the finished chunks: a cell for every (row, scenario) with all its episodes."""
    names = [load_scenario(s).name for s in scenarios]
    table: dict = {
        "scenarios": names,
        "setup": dataclasses.asdict(setup),
        "first_seed": HELD_OUT_SEED,
        "first_seeds": {row: ROWS[row].first_seed for row in rows},
        "rows": {},
        "incomplete": [],
        "made_at": {},
        "provenance": stamp(),
    }
    for row in rows:
        cells: dict[str, dict] = {}
        made_at: Counter[str] = Counter()
        for scenario, name in zip(scenarios, names, strict=True):
            have, commits = finished_episodes_and_commits(cell_folder(runs, row, scenario, setup))
            first = ROWS[row].first_seed
            wanted = [s for s in range(first, first + setup.cell_episodes(row)) if s in have]
            if len(wanted) < setup.cell_episodes(row):
                table["incomplete"].append(f"{row}/{name}: {len(wanted)} of {setup.cell_episodes(row)}")
            if wanted:
                cells[name] = cell([have[s] for s in wanted])
                made_at.update(commits[s] for s in wanted)
        table["rows"][row] = cells
        table["made_at"][row] = dict(made_at)
    return table


def update(table: dict, stored: dict) -> dict:
    """`table` with every cell it lacks taken from `stored` (the table it replaces): a rerun of some
    cells keeps the others, whose episodes may no longer be on this machine. Each kept cell says
    what made it (`kept`: "row/scenario" -> the provenance of the run that did), and its episodes
    count under that run's commit in `made_at`.

    Raises:
        DataFileError: the two tables ran other budgets or seeds (their cells would not compare).
    """
    ours, theirs = _budget(table, stored), _budget(stored, table)
    if ours != theirs:
        raise DataFileError(
            f"the stored table ran {theirs}, this run {ours}; rerun with the same settings, or write the new "
            "cells to a table of their own (--name)."
        )
    merged = {**table, "rows": {row: dict(cells) for row, cells in table["rows"].items()}, "kept": {}}
    merged["first_seeds"] = {**stored.get("first_seeds", {}), **table["first_seeds"]}
    merged["scenarios"] = [*stored["scenarios"], *(s for s in table["scenarios"] if s not in stored["scenarios"])]
    made_at = {row: Counter(made) for row, made in table.get("made_at", {}).items()}
    for row, cells in stored["rows"].items():
        for scenario, old in cells.items():
            if scenario in merged["rows"].get(row, {}):
                continue
            source = stored.get("kept", {}).get(f"{row}/{scenario}", stored["provenance"])
            merged["rows"].setdefault(row, {})[scenario] = old
            merged["kept"][f"{row}/{scenario}"] = source
            made_at.setdefault(row, Counter())[source["commit"]] += old["episodes"]
    merged["made_at"] = {row: dict(made) for row, made in made_at.items()}
    return merged


def run_stress(
    rows: Sequence[str],
    scenarios: Sequence[str],
    setup: StressSetup,
    runs: Path,
    results: Path,
    workers: int,
    on_event: Callable[[ProgressEvent], None] | None = None,
    on_chunk_done: Callable[[Task], None] | None = None,
    executor: Executor | None = None,
    name: str = TABLE_NAME,
    keep_others: bool = False,
) -> tuple[dict, tuple[Path, Path, Path]]:
    """Runs the missing chunks on `executor` (default: the local pool of `workers` processes), each
    chunk's file written here as its episodes come back, then writes results/stress.{json,md,png}
    from every finished episode of the cells asked for (`keep_others`: and the other cells of the
    table already there, `finish_table`); returns the table and the files."""
    tasks = plan(rows, scenarios, setup, runs)
    run_chunks(chunk_episodes, [(task, setup) for task in tasks], tasks, workers, on_event, on_chunk_done, executor)
    table = finish_table(collect(rows, scenarios, setup, runs), results, name, keep_others)
    return table, write_stress(table, results, name)


def run_chunks(
    fn: Callable[..., list[dict]],
    calls: Sequence[tuple],
    tasks: Sequence[Task],
    workers: int,
    on_event: Callable[[ProgressEvent], None] | None,
    on_chunk_done: Callable[[Task], None] | None,
    executor: Executor | None,
) -> None:
    """Runs `fn(*call)` for each chunk on `executor` (default, when there is any: the local pool of
    `workers` processes), writing each chunk's file (`write_chunk` of `tasks[i]`) here as its
    episodes come back; the chunked tables (this one, the junction benchmark) share it."""
    if not tasks:
        return
    executor = executor or make_executor(workers)

    def done(index: int, episodes: list[dict]) -> None:
        write_chunk(tasks[index], episodes)
        if on_chunk_done is not None:
            on_chunk_done(tasks[index])

    executor.run(fn, calls, on_event, done)


def finish_table(table: dict, results: Path, name: str = TABLE_NAME, keep_others: bool = False) -> dict:
    """`table`, or (`keep_others`, when results/<name>.json exists) `update`d with that table's other cells."""
    if keep_others and (results / f"{name}.json").exists():
        return update(table, load(results, name))
    return table


def rate_text(r: dict) -> str:
    """A rate and its interval as the tables show them: `12.3 [10.1, 14.9]`."""
    return f"{r['rate']:.1f} [{r['low']:.1f}, {r['high']:.1f}]"


def _shield_seeds(table: dict) -> str:
    """The note on the shield rows' own seeds, if the table has any."""
    own = {seed for row, seed in table.get("first_seeds", {}).items() if seed != table["first_seed"]}
    if not own:
        return ""
    return (
        f" (the shield rows from {min(own):,}: its rules were worked out from failures on earlier seeds, "
        "so those are not held out for it)"
    )


def markdown(table: dict, name: str = TABLE_NAME) -> str:
    """The table: one block per measure, rows by scenario; the setup and provenance below (its PNG is
    `<name>.png` beside it)."""
    setup = table["setup"]
    scenarios = table["scenarios"]
    lines = [
        "# Stress table: the full task on every scenario",
        "",
        f"Outcome % of the full task and its Wilson 95 % interval [low, high], on held-out seeds from "
        f"{table['first_seed']:,}{_shield_seeds(table)}: {setup['episodes']} episodes a cell for the manual rules "
        "and the DQN, "
        f"{setup['mcts_episodes']} for MCTS ({setup['simulations']} simulations per decision). Collisions are split "
        "by who was at fault (the ego: it hit a vehicle ahead, had no right of way or broke a rule in the 2 s "
        "before; the other: it ran its stop or hit the ego from behind or the side while the ego had the way). "
        "A violation is the ego's when its own move broke the rule; phi2's others' part (another vehicle came into "
        "the junction while the ego crossed it: the verifier's `phi2_other`, docs/junctions.md) is no move of the "
        "ego's, and stands beside the collisions by the other's fault, not among the violations.",
        "",
        f"![Stress table]({name}.png)",
        "",
    ]
    sections = (("success", "Success"), ("violation", "Violation by the ego"), ("collision", "Collision"))
    for key, title in sections:
        lines += [f"## {title} %", "", "| row | " + " | ".join(scenarios) + " |", "|---|" + "---|" * len(scenarios)]
        for row, spec in ROWS.items():
            cells = table["rows"].get(row)
            if not cells:
                continue
            shown = []
            for name in scenarios:
                c = cells.get(name)
                shown.append("-" if c is None else f"{cell_text(c['rates'], key)} n={c['episodes']}")
            label = spec.label + (f" ({setup['simulations']} simulations)" if MODES[spec.mode].plans else "")
            lines.append(f"| {label} | " + " | ".join(shown) + " |")
        lines.append("")
    if table["incomplete"]:
        lines += ["Cells not finished yet: " + "; ".join(table["incomplete"]) + ".", ""]
    p = table["provenance"]
    lines.append(f"Made by {made_by(p)} on {p['created']}.")
    lines += _kept(table)
    lines += _made_at(table, p["commit"])
    return "\n".join(lines) + "\n"


def cell_text(rates: dict, key: str) -> str:
    """One cell of a section: the success %; the ego's violations (all of them, said so, in a cell
    whose episodes predate the attribution); the collisions by fault, and beside the other-at-fault
    ones the rules another broke."""
    if key == "violation":
        if "violation_ego" not in rates:
            return f"{rate_text(rates['violation'])} (all; not attributed)"
        return rate_text(rates["violation_ego"])
    text = rate_text(rates[key])
    if key == "collision":
        text += f" (ego {rate_text(rates['collision_ego'])} / other {rate_text(rates['collision_other'])}"
        if "violation_other" in rates:
            text += f"; rule broken by another {rate_text(rates['violation_other'])}"
        text += ")"
    return text


def _budget(table: dict, other: dict) -> dict:
    """What must agree for two tables' cells to stand side by side: the episodes and simulations per
    cell, the graphs (by file name: their contents are in each cell's digest) and the first seed of
    every row both have."""
    setup = {k: Path(v).name if k in ("graph", "suite_graph") else v for k, v in table["setup"].items()}
    both = table.get("first_seeds", {}).keys() & other.get("first_seeds", {}).keys()
    return {**setup, "first_seed": table["first_seed"], **{row: table["first_seeds"][row] for row in sorted(both)}}


def _kept(table: dict) -> list[str]:
    """Lines naming the cells kept from earlier runs (`update`), by the run that made them."""
    by_source: dict[str, list[str]] = {}
    for cell_name, source in table.get("kept", {}).items():
        by_source.setdefault(f"{made_by(source)} on {source['created']}", []).append(cell_name)
    lines = []
    for source, cells in by_source.items():
        lines += ["", f"Kept from the run made by {source} (not rerun by the command above): {', '.join(cells)}."]
    return lines


def _made_at(table: dict, commit: str) -> list[str]:
    """Lines naming the commits that ran each row's episodes, for the rows not all run at `commit`
    (cells are kept across runs, so a table often holds episodes of several commits of one setup)."""
    rows = {row: made for row, made in table.get("made_at", {}).items() if made and set(made) != {commit}}
    if not rows:
        return []
    lines = ["", "Episodes by the commit that ran them (the rows not all run at the commit above):", ""]
    for row, made in rows.items():
        parts = ", ".join(f"`{c[:9]}` {n}" for c, n in sorted(made.items(), key=lambda item: -item[1]))
        lines.append(f"- {ROWS[row].label}: {parts}")
    return lines


def plot_stress(table: dict) -> bytes:
    """The stress table as a PNG: per measure a heat map of rows by scenario, each cell's rate and
    Wilson 95 % interval written in, shaded by how far it falls short (100 - success, or the failure
    %) on one scale for every panel; lines part the rows of other models or of the shield."""
    scenarios = table["scenarios"]
    rows = [row for row in ROWS if table["rows"].get(row)]
    labels = [f"{ROWS[row].label}, n={_episodes(table['rows'][row])}" for row in rows]
    grids = {key: [[_cell(table["rows"][row], name, key) for name in scenarios] for row in rows] for key in MEASURES}
    shades = {
        key: [[(100.0 - c[0] if key == "success" else c[0]) if c else 0.0 for c in line] for line in grid]
        for key, grid in grids.items()
    }
    top = max([1.0, *(v for shade in shades.values() for line in shade for v in line)])
    groups = [(ROWS[row].models, ROWS[row].shield) for row in rows]
    columns, lines = 2, math.ceil(len(MEASURES) / 2)
    figure = new_figure(6.9 * columns + 2.6, (0.46 * len(rows) + 1.0) * lines + 0.4)
    panels = list(figure.subplots(lines, columns, squeeze=False).flat)
    for axes in panels[len(MEASURES) :]:
        axes.set_visible(False)
    for k, (axes, (key, title)) in enumerate(zip(panels, MEASURES.items(), strict=False)):
        heat_map(axes, labels, scenarios, grids[key], shades[key], top)
        axes.set_title(title, fontsize=10)
        axes.tick_params(axis="x", labelsize=8, rotation=20)
        axes.tick_params(axis="y", labelsize=8, labelleft=k % columns == 0)
        for i in range(1, len(rows)):
            if groups[i] != groups[i - 1]:
                axes.axhline(i - 0.5, color="#222222", linewidth=1.2)
    figure.suptitle(
        "Stress table: outcome % and Wilson 95 % interval per row and scenario (held-out seeds; MCTS "
        f"{table['setup']['simulations']} simulations per decision); darker is further from a perfect cell",
        fontsize=11,
    )
    return png_bytes(figure)


def _cell(cells: dict, scenario: str, key: str) -> Cell | None:
    """A row's rate of `key` on `scenario` and its interval, or None for a cell not in the table."""
    rates = cells[scenario]["rates"].get(key) if scenario in cells else None
    return (rates["rate"], rates["low"], rates["high"]) if rates else None


def _episodes(cells: dict) -> str:
    """The episodes of a row's cells: one number if every cell has as many."""
    return "/".join(map(str, sorted({c["episodes"] for c in cells.values()})))


def write_stress(table: dict, results: Path, name: str = TABLE_NAME) -> tuple[Path, Path, Path]:
    """Writes results/<name>.{json,md,png}, atomically."""
    return (write_json(results / f"{name}.json", table), *write_report(table, results, name))


def write_report(table: dict, results: Path, name: str = TABLE_NAME) -> tuple[Path, Path]:
    """Writes results/<name>.{md,png} from the table, atomically (its JSON stays as it is)."""
    return write_atomic(results / f"{name}.md", markdown(table, name)), write_bytes_atomic(
        results / f"{name}.png", plot_stress(table)
    )


def load(results: Path, name: str = TABLE_NAME) -> dict:
    """results/<name>.json as the stress table wrote it."""
    return json.loads((results / f"{name}.json").read_text())
