"""Table 3: the full task without MCTS (the high-level DQN retrained per trial) and with MCTS."""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path

from wisemove_sumo.errors import ConfigError
from wisemove_sumo.evaluation import FULL_OUTCOMES, aggregate_trials, evaluate_full_trial, summarize_trial
from wisemove_sumo.execution import Executor, make_executor, pack_run, train_run, unpack_run
from wisemove_sumo.execution.reporting import ProgressEvent, report_to_parent
from wisemove_sumo.execution.tasks import RunFiles
from wisemove_sumo.experiments.fingerprint import (
    behaviour_versions,
    outdated,
    scenario_slug,
    scenario_traffic,
    setup_digest,
    versions_text,
)
from wisemove_sumo.experiments.plots import OURS, grouped_bars, new_figure, png_bytes, write_bytes_atomic
from wisemove_sumo.hierarchy.graph import load_graph
from wisemove_sumo.hierarchy.modes import MODES
from wisemove_sumo.json_config import check_positive
from wisemove_sumo.metrics import rate
from wisemove_sumo.provenance import git_commit, made_by, stamp, write_atomic, write_json
from wisemove_sumo.resources import DEFAULT_GRAPH

PAPER = {
    "without MCTS": {"success": (89.7, 2.66), "violation": (4.24, 1.88), "collision": (4.41, 1.81)},
    "with MCTS": {"success": (98.0, 1.05), "violation": (0.60, 0.51), "collision": (1.40, 0.96)},
}
"""The paper's Table 3: mean (std) % over 10 trials of 100 episodes."""
ROW_MODES = {"manual": "manual", "without MCTS": "rl", "with MCTS": "mcts"}
"""Each row of the table by its name, and the high-level mode it runs (`hierarchy.modes.MODES`)."""
ROWS = tuple(ROW_MODES)
SHIELDED = " + shield"
"""The suffix of a row run with the runtime shield on every world step."""
TABLE_ROWS = tuple(name for row in ROWS for name in (row, row + SHIELDED))
"""The table's rows in print order: each row, then the same row shielded."""


def file_stem(scenario: str | None) -> str:
    """`table3`, or `table3-<scenario>` for a scenario other than the paper's."""
    return table_stem({"scenario": scenario_slug(scenario)})


def table_stem(table: dict) -> str:
    """The file name (without suffix) of a table: `table3`, or `table3-<its scenario>`."""
    return f"table3-{table['scenario']}" if table.get("scenario") else "table3"


def trials_folder(
    runs: Path, row: str, graph: str, steps: int, simulations: int, scenario: str | None = None, shield: bool = False
) -> Path:
    """Where a row's trials live. The name holds the setup, the scenario (other than the paper's) and
    `fingerprint.setup_digest` (the models the row runs, the options' versions, the shield's rules),
    so trials of different budgets or worlds, or made before any of those changed, never mix in one row."""
    retrained = row == "without MCTS" and not shield
    setup = {"without MCTS": f"{steps}" if retrained else "shipped", "with MCTS": f"{simulations}", "manual": ""}[row]
    mode = MODES[ROW_MODES[row]]
    mcts = load_graph(graph).mcts_settings(simulations) if mode.plans else None
    # retrained trials have their own high-level policy
    digest = setup_digest(
        graph,
        high_level=mode.uses_high_level_policy and not retrained,
        shield=shield,
        mcts=mcts,
        traffic=scenario_traffic(scenario),
    )
    slug = row.replace(" ", "-").lower() + ("-shield" if shield else "")
    return runs / "table3" / "-".join(filter(None, (slug, scenario_slug(scenario), setup, digest)))


@dataclass(frozen=True)
class RowRun:
    """One row of Table 3 and its budget."""

    row: str
    """One of ROWS."""
    graph: str = str(DEFAULT_GRAPH)
    """The shipped options graph."""
    trials: int = 3
    """Trials of `episodes` test episodes (the paper: 10)."""
    episodes: int = 100
    """Test episodes per trial."""
    steps: int = 200_000
    """High-level decisions per retraining (without MCTS)."""
    simulations: int = 100
    """MCTS simulations per decision (with MCTS)."""
    scenario: str | None = None
    """The scenario (a name or file) trained and tested in; None: the paper's."""
    shield: bool = False
    """Run every world step through the runtime safety shield: the row '<row> + shield'. Without
    MCTS it tests the shipped DQN (not retrained per trial), as the MCTS row does."""

    def __post_init__(self) -> None:
        if self.row not in ROWS:
            raise ConfigError(f"Table 3 has no row {self.row!r}; choose one of {list(ROWS)}.")
        check_positive(self, "trials", "episodes", "steps", "simulations")

    @property
    def name(self) -> str:
        """The row's name in the table (one of TABLE_ROWS)."""
        return self.row + (SHIELDED if self.shield else "")

    @property
    def retrained(self) -> bool:
        """Each trial retrains the DQN (without MCTS, unshielded: the paper's protocol)."""
        return self.row == "without MCTS" and not self.shield

    @property
    def folder_args(self) -> tuple[str, str, int, int, str | None, bool]:
        """`trials_folder`'s arguments after `runs`."""
        return self.row, self.graph, self.steps, self.simulations, self.scenario, self.shield

    @property
    def setup(self) -> str:
        """What the row runs, as the table says it."""
        return (
            {
                "without MCTS": f"DQN retrained per trial for {self.steps} decisions"
                if self.retrained
                else "shipped DQN",
                "with MCTS": f"shipped DQN, MCTS with {self.simulations} simulations per decision",
                "manual": "the options graph's manual rules",
            }[self.row]
            + (", the runtime shield on every world step" if self.shield else "")
            + f", {self.episodes} episodes per trial"
            + (f", scenario {scenario_slug(self.scenario)}" if scenario_slug(self.scenario) else "")
        )

    def seeds(self, trial: int) -> list[int]:
        """The test episodes of a trial: seeds from 4,000,000, disjoint between trials."""
        return list(range(4_000_000 + trial * self.episodes, 4_000_000 + (trial + 1) * self.episodes))


def _training_args(row: RowRun, trial: int, run_dir: Path, resume: bool) -> list[str]:
    """The `wisemove-sumo train` arguments of a trial's retraining (resuming it if it was interrupted)."""
    return (
        [
            "high-level",
            "--steps",
            str(row.steps),
            "--seed",
            str(trial),
            "--graph",
            row.graph,
            "--run-dir",
            str(run_dir),
            "--no-progress-bar",
        ]
        + (["--resume"] if resume else [])
        + (["--scenario", row.scenario] if row.scenario is not None else [])
    )


def _test(row: RowRun, trial: int, model: str | None = None) -> list[dict]:
    """The trial's test episodes (the retrained `model` without MCTS), reporting each as it ends."""

    def report(episode: dict) -> None:
        report_to_parent((trial, "episode", episode["outcome"]))

    mode = ROW_MODES[row.row]
    mcts = load_graph(row.graph).mcts_settings(row.simulations) if MODES[mode].plans else None
    return evaluate_full_trial(
        row.graph,
        mode,
        row.seeds(trial),
        mcts,
        model=model,
        on_episode=report,
        scenario=row.scenario,
        shield=row.shield,
    )


def run_dir_of(folder: Path, row: RowRun, trial: int) -> Path:
    """The run folder of a trial's retraining (without MCTS)."""
    return folder / f"dqn-seed{trial}-{row.steps}"


def _trial_record(episodes: list[dict]) -> dict:
    """What a trial file holds: the trial's summary, its episodes and the commit that ran it (a row's
    trials may be run in several sessions, at several commits of the same setup)."""
    return {"summary": summarize_trial(episodes), "episodes": episodes, "commit": git_commit()}


def run_trial(row: RowRun, folder: Path, trial: int) -> int:
    """Runs one trial of a row in this (worker) process and writes `folder/trial-<k>.json`; returns
    the exit status (non-zero when the retraining failed, see its log in `folder`).

    In a worker of `reporting_pool` (or of an executor) it reports ("status", "training") while it
    retrains and ("episode", outcome) as each test episode ends."""
    folder.mkdir(parents=True, exist_ok=True)
    if row.retrained:  # retrain the high level with seed k (a complete, shippable run), then test it
        report_to_parent((trial, "status", "training"))
        run_dir = run_dir_of(folder, row, trial)
        args = _training_args(row, trial, run_dir, resume=(run_dir / "config.json").exists())
        code = train_run(args, str(folder / f"dqn-seed{trial}.log"))["code"]
        report_to_parent((trial, "status", "testing"))
        if code != 0:
            return code
        episodes = _test(row, trial, str(run_dir / "model.zip"))
    else:
        episodes = _test(row, trial)
    write_json(folder / f"trial-{trial}.json", _trial_record(episodes))
    return 0


def run_trial_remote(row: RowRun, folder: Path, trial: int, files: RunFiles) -> dict:
    """One trial on a worker without the driver's file system: the retraining (without MCTS) runs in
    a temporary folder from `files` (its run folder's files: a resume's config and checkpoint); returns
    {"code", "trial": the trial file's content or None, "files" and "log" of the retraining}."""
    if not row.retrained:
        episodes = _test(row, trial)
        return {"code": 0, "trial": _trial_record(episodes)}
    report_to_parent((trial, "status", "training"))

    def test(run_dir: Path) -> list[dict]:
        report_to_parent((trial, "status", "testing"))
        return _test(row, trial, str(run_dir / "model.zip"))

    run_dir = run_dir_of(folder, row, trial)
    args = _training_args(row, trial, run_dir, resume="config.json" in files)
    result = train_run(args, "", files, then=test)
    if result["code"] != 0:
        report_to_parent((trial, "status", "testing"))
    episodes = result.pop("then")
    result["trial"] = _trial_record(episodes) if episodes is not None else None
    return result


def missing_trials(row: RowRun, runs: Path) -> list[int]:
    """The row's trials not yet done under `runs`."""
    return _missing(trials_folder(runs, *row.folder_args), row.trials)


def _missing(folder: Path, trials: int) -> list[int]:
    return [k for k in range(trials) if not (folder / f"trial-{k}.json").exists()]


def run_row(
    row: RowRun,
    runs: Path,
    results: Path,
    workers: int,
    on_trial_done: Callable[[int, int], None],
    on_event: Callable[[ProgressEvent], None] | None = None,
    executor: Executor | None = None,
) -> tuple[int, tuple[Path, Path, Path] | None]:
    """Runs the row's missing trials on `executor` (default: the local pool of `workers` processes;
    finished trials kept under `runs`), then records the row in `results`; returns (trials done, the
    written table files or None).

    `on_trial_done(trial, exit status)` is called as trials end; `on_event` (in this process) with
    each event the trials report (see `run_trial`). On a remote executor (Ray) the trials come back
    as data and their retrainings' run folders as bytes, written here into the same folders."""
    load_graph(row.graph)  # fail fast on a bad or unshipped graph
    folder = trials_folder(runs, *row.folder_args)  # once: workers share it
    todo = _missing(folder, row.trials)
    executor = executor or make_executor(workers)
    if executor.remote:
        portable = replace(row, graph=str(Path(row.graph).resolve()))  # the worker retrains in a folder of its own
        if row.scenario is not None and Path(row.scenario).is_file():
            portable = replace(portable, scenario=str(Path(row.scenario).resolve()))
        calls = [(portable, folder, k, pack_run(run_dir_of(folder, row, k), finished=False)) for k in todo]

        def written(index: int, result: dict) -> None:
            k = todo[index]
            if "files" in result:
                unpack_run(run_dir_of(folder, row, k), result["files"])
                unpack_run(folder, {f"dqn-seed{k}.log": result["log"]})
            if result["trial"] is not None:
                write_json(folder / f"trial-{k}.json", result["trial"])
            on_trial_done(k, result["code"])

        executor.run(run_trial_remote, calls, on_event, written)
    else:
        executor.run(
            run_trial, [(row, folder, k) for k in todo], on_event, lambda i, code: on_trial_done(todo[i], code)
        )
    records = {
        k: json.loads((folder / f"trial-{k}.json").read_text())
        for k in range(row.trials)
        if (folder / f"trial-{k}.json").exists()
    }
    if not records:
        return 0, None
    done = [r["summary"] for r in records.values()]
    commits = {k: r.get("commit") for k, r in records.items()}  # None: a trial file that records no commit
    return len(done), record_row(results, row.name, row.setup, done, aggregate_trials(done), row.scenario, commits)


def pooled_intervals(trials: list[dict]) -> dict[str, dict]:
    """Per outcome: its % over the trials' episodes pooled, with the Wilson 95 % interval."""
    total = sum(t["episodes"] for t in trials)
    return {k: rate(sum(round(t[k] * t["episodes"] / 100) for t in trials), total) for k in FULL_OUTCOMES}


def load(results: Path, scenario: str | None = None) -> dict:
    """results/table3.json (table3-<scenario>.json), or an empty table."""
    path = results / f"{file_stem(scenario)}.json"
    empty: dict = {"rows": {}}
    if scenario_slug(scenario):
        empty["scenario"] = scenario_slug(scenario)
    return json.loads(path.read_text()) if path.exists() else empty


def markdown(table: dict) -> str:
    """The table as the paper prints it, our rows above the paper's, each row's setup and provenance below."""
    keys = FULL_OUTCOMES
    lines = [
        "# Table 3: high-level decision making without and with MCTS",
        "",
        "Outcome % of the full task"
        + (f" in scenario {table['scenario']}" if table.get("scenario") else "")
        + ", mean (std) over trials (episodes per trial: see each row), and in",
        "brackets the Wilson 95 % interval of the % with the trials' episodes pooled.",
        "",
        f"![Table 3: ours beside the paper's]({table_stem(table)}.png)",
        "",
        "| row | trials | " + " | ".join(keys) + " |",
        "|---|---|" + "---|" * len(keys),
    ]
    for row in TABLE_ROWS:
        data = table["rows"].get(row)
        if data:
            pooled = pooled_intervals(data["trials"])
            cells = [
                f"{data['result'][k]['mean']:.1f} ({data['result'][k]['std']:.1f}) "
                f"[{pooled[k]['low']:.1f}, {pooled[k]['high']:.1f}]"
                for k in keys
            ]
            lines.append(f"| {row} (ours) | {len(data['trials'])} | " + " | ".join(cells) + " |")
    for row, values in PAPER.items():
        cells = [f"{values[k][0]:.1f} ({values[k][1]:.1f})" if k in values else "-" for k in keys]
        lines.append(f"| {row} (paper) | 10 | " + " | ".join(cells) + " |")
    lines.append("")
    for row in TABLE_ROWS:
        data = table["rows"].get(row)
        if data:
            p = data["provenance"]
            lines.append(f"- {row}: {data['setup']}; made by {made_by(p)}")
            lines[-1] += _trials_by_commit(data.get("trial_commits"), p["commit"]) + "."
            if old := outdated(data.get("options")):
                lines[-1] += f" **Old: made with {versions_text(old)}; rerun the row for the present ones.**"
    return "\n".join(lines) + "\n"


def _trials_by_commit(commits: dict[str, str | None] | None, row_commit: str) -> str:
    """The row line's tail naming the commits its trials ran at ("" when all ran at the row's commit).

    `commits`: the row's `trial_commits` (by trial number, as JSON keeps it)."""
    if not commits or set(commits.values()) == {row_commit}:
        return ""
    by_commit: dict[str | None, list[int]] = {}
    for trial in sorted(commits, key=int):
        by_commit.setdefault(commits[trial], []).append(int(trial))
    parts = [
        (f"`{commit[:9]}`" if commit else "a commit not recorded") + f" (trials {_ranges(trials)})"
        for commit, trials in by_commit.items()
    ]
    return ", its trials run at " + ", ".join(parts)


def _ranges(numbers: list[int]) -> str:
    """[0, 1, 2, 5] -> "0-2, 5"."""
    spans: list[list[int]] = []
    for n in numbers:
        if spans and n == spans[-1][1] + 1:
            spans[-1][1] = n
        else:
            spans.append([n, n])
    return ", ".join(str(a) if a == b else f"{a}-{b}" for a, b in spans)


def plot_table3(table: dict) -> bytes:
    """Table 3 as a PNG: outcome % of the full task per row, ours (mean ± std over trials) beside the
    paper's; successes on the left, the failures (a few %) on their own scale on the right."""

    series: list[tuple[str, str, str, list[tuple[float, float] | None]]] = []
    for row in TABLE_ROWS:
        base = row.removesuffix(SHIELDED)
        data = table["rows"].get(row)
        if data:
            result = data["result"]
            label = f"{row} (ours, n={len(data['trials'])})"
            values: list[tuple[float, float] | None] = [(result[k]["mean"], result[k]["std"]) for k in FULL_OUTCOMES]
            series.append((label, OURS[base], "shield" if row != base else "ours", values))
        if row in PAPER:
            series.append((f"{row} (paper, n=10)", OURS[row], "paper", [PAPER[row].get(k) for k in FULL_OUTCOMES]))
    figure = new_figure(10, 4.6)
    left, right = figure.subplots(1, 2, width_ratios=[1, 3.2])
    grouped_bars(left, FULL_OUTCOMES[:1], [(label, c, p, values[:1]) for label, c, p, values in series])
    grouped_bars(right, FULL_OUTCOMES[1:], [(label, c, p, values[1:]) for label, c, p, values in series])
    left.set_ylim(0, 105)
    left.set_ylabel("% of episodes")
    highest = max((v[0] + v[1] for *_, values in series for v in values[1:] if v is not None), default=0.0)
    right.set_ylim(0, max(5.0, math.ceil(highest * 1.15)))
    right.set_title("failures, on their own scale (the paper has no off_road or timeout column)", fontsize=9)
    figure.suptitle("Table 3: the full task without and with MCTS, mean ± std over trials", fontsize=10)
    right.legend(loc="upper right", fontsize=8, frameon=False)
    return png_bytes(figure)


def write_report(table: dict, results: Path) -> tuple[Path, Path]:
    """Writes results/table3.{md,png} (table3-<scenario>.*) from the table, atomically (its JSON stays as it is)."""
    stem = table_stem(table)
    return write_atomic(results / f"{stem}.md", markdown(table)), write_bytes_atomic(
        results / f"{stem}.png", plot_table3(table)
    )


def record_row(
    results: Path,
    row: str,
    setup: str,
    trials: list[dict],
    result: dict,
    scenario: str | None = None,
    trial_commits: dict[int, str | None] | None = None,
) -> tuple[Path, Path, Path]:
    """Adds or replaces one row and rewrites results/table3.{json,md,png} (table3-<scenario>.*) atomically.

    `trial_commits`: the commit each trial was run at, by trial number (None where its file does not say)."""
    table = load(results, scenario)
    table["rows"][row] = {
        "setup": setup,
        "trials": trials,
        "trial_commits": {str(k): c for k, c in (trial_commits or {}).items()},  # JSON keys are strings
        "result": result,
        "wilson95": pooled_intervals(trials),
        "options": behaviour_versions(),
        "provenance": stamp(),
    }
    table["paper"] = PAPER
    return (write_json(results / f"{file_stem(scenario)}.json", table), *write_report(table, results))
