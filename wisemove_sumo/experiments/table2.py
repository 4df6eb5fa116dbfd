"""Table 2: successes of low-level policies trained with and without additional LTL properties.

The table also reports the wall time of one training (target: an option's 10^5 DDPG steps in at
most 10 minutes on 2 cores).
"""

from __future__ import annotations

import json
import statistics
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from wisemove_sumo.execution import Executor, make_executor, pack_run, train_run, unpack_run
from wisemove_sumo.experiments.fingerprint import behaviour_versions, outdated, scenario_slug, versions_text
from wisemove_sumo.experiments.plots import OURS, Series, grouped_bars, new_figure, png_bytes, write_bytes_atomic
from wisemove_sumo.metrics import rate
from wisemove_sumo.options import OPTIONS
from wisemove_sumo.provenance import made_by, stamp, write_atomic, write_json
from wisemove_sumo.training import LowLevelRun, default_run_dir

PAPER = {
    "unused": {
        "KeepLane": (15.8, 25.7),
        "Stop": (45.7, 30.2),
        "Wait": (0.0, 0.0),
        "Follow": (58.2, 19.6),
        "ChangeLane": (52.2, 35.7),
    },
    "used": {
        "KeepLane": (75.2, 37.9),
        "Stop": (94.0, 10.6),
        "Wait": (93.8, 6.12),
        "Follow": (78.0, 17.9),
        "ChangeLane": (93.7, 15.7),
    },
}
"""The paper's Table 2: mean (std) successes of 100, over 10 trials."""
TEST_EPISODES = 100
"""Test episodes per trial (a cell's count is of these)."""


def pooled_interval(cell: dict) -> dict:
    """The success % of a cell's trials pooled (their test episodes together) with its Wilson 95 %
    interval; tables written before cells kept their episode count have 100 per trial."""
    if "wilson95" in cell:
        return cell["wilson95"]
    return rate(sum(cell["successes"]), TEST_EPISODES * len(cell["successes"]))


@dataclass(frozen=True)
class CellRun:
    """One training of the table: an option, with or without the additional LTL, one trial."""

    run: LowLevelRun
    run_dir: Path
    scenario: str | tuple[str, ...] | None = None
    """The scenario trained and tested in (a name or file, several for a mix, `suite`; None: the paper's)."""

    @property
    def label(self) -> str:
        return f"{self.run.option} {'used' if self.run.additional_ltl else 'unused'} trial {self.run.seed}"

    @property
    def done(self) -> bool:
        return (self.run_dir / "evaluation.json").exists()

    def summary(self) -> dict | None:
        """The finished training's evaluation.json (test episodes, wall time, provenance), or None."""
        return json.loads((self.run_dir / "evaluation.json").read_text()) if self.done else None

    def train_args(self, portable: bool = False) -> list[str]:
        """The `wisemove-sumo train` arguments of this training (resuming it if it was interrupted);
        `portable`: scenario files by absolute path, for a worker that trains in a folder of its own."""
        args = [
            "low-level",
            "--option",
            self.run.option,
            "--algo",
            self.run.algo,
            "--steps",
            str(self.run.steps),
            "--seed",
            str(self.run.seed),
            "--run-dir",
            str(self.run_dir),
            "--no-progress-bar",
        ]
        if (self.run_dir / "config.json").exists():  # an interrupted training continues from its checkpoint
            args.append("--resume")
        if self.scenario is not None:
            scenarios = [self.scenario] if isinstance(self.scenario, str) else list(self.scenario)
            args += ["--scenario", *(portable_path(s) if portable else s for s in scenarios)]
        return args if self.run.additional_ltl else [*args, "--no-additional-ltl"]


def cells(
    trials: int,
    steps: int,
    runs: Path,
    options: list[str] | None = None,
    algo: str = "ddpg",
    scenario: str | tuple[str, ...] | None = None,
) -> list[CellRun]:
    """Every training of the table, trial by trial, so early trials finish first (in `scenario`'s
    world: its own run folders and table)."""
    slug = scenario_slug(scenario)
    folder = runs / (f"table2-{steps}" + (f"-{slug}" if slug else ""))
    out = []
    for trial in range(trials):
        for additional_ltl in (True, False):
            for option in options or list(OPTIONS):
                run = LowLevelRun(option=option, steps=steps, seed=trial, additional_ltl=additional_ltl, algo=algo)
                out.append(CellRun(run, default_run_dir(run, folder), scenario))
    return out


def portable_path(value: str) -> str:
    """A file argument as a worker in another folder finds it: absolute when it names a file here
    (a scenario's or graph's path), else as it is (a scenario's name)."""
    path = Path(value)
    return str(path.resolve()) if not path.is_absolute() and path.is_file() else value


def train_cells(
    todo: list[CellRun],
    workers: int,
    on_done: Callable[[int, CellRun, int], None],
    executor: Executor | None = None,
) -> list[CellRun]:
    """Trains the cells on `executor` (default: the local pool of `workers` processes), each in a
    `wisemove-sumo train` process of its own that logs to `<run_dir>/train.log`; calls `on_done(count,
    cell, exit status)` as each ends; returns the failed cells.

    On a remote executor (Ray) the run folder's files (a resume's config and newest checkpoint) go to
    the worker with the task, and its model, config, evaluation, validation and log (with the newest
    checkpoint when it failed) come back and are written here, into the same run folder."""
    executor = executor or make_executor(workers)
    calls = []
    for cell in todo:
        args = cell.train_args(portable=executor.remote)
        log = str(cell.run_dir / "train.log")
        calls.append((args, log, pack_run(cell.run_dir, finished=False) if executor.remote else None))
    failed = []
    count = 0

    def done(index: int, result: dict) -> None:
        nonlocal count
        cell, code = todo[index], result["code"]
        if executor.remote:
            unpack_run(cell.run_dir, {**result["files"], "train.log": result["log"]})
        count += 1
        on_done(count, cell, code)
        if code != 0:
            failed.append(cell)

    executor.run(train_run, calls, on_done=done)
    return failed


def aggregate(all_cells: list[CellRun]) -> dict:
    """Mean and std of successes per option and condition, over the finished trials."""
    table: dict = {"cells": {}, "paper": PAPER, "provenance": stamp(), "options": behaviour_versions()}
    finished = [(c.run, summary) for c in all_cells if (summary := c.summary()) is not None]
    for condition, flag in (("used", True), ("unused", False)):
        row = {}
        for option in OPTIONS:
            mine = [s["evaluation"] for run, s in finished if run.option == option and run.additional_ltl is flag]
            counts = [e["success"] for e in mine]
            if counts:
                episodes = sum(e.get("episodes", TEST_EPISODES) for e in mine)
                row[option] = {
                    "mean": statistics.fmean(counts),
                    "std": statistics.pstdev(counts) if len(counts) > 1 else 0.0,
                    "trials": len(counts),
                    "successes": counts,
                    "episodes": episodes,
                    "wilson95": rate(sum(counts), episodes),
                }
        table["cells"][condition] = row
    minutes = [s["wall_time_s"] / 60 for _, s in finished if "wall_time_s" in s]
    if minutes:
        table["training_minutes"] = {
            "mean": statistics.fmean(minutes),
            "min": min(minutes),
            "max": max(minutes),
            "trainings": len(minutes),
        }
    steps = {c.run.steps for c in all_cells}
    table["steps"] = steps.pop() if len(steps) == 1 else sorted(steps)
    (table["algo"],) = {c.run.algo for c in all_cells}  # `cells` makes a table of one algorithm
    scenarios = {scenario_slug(c.scenario) for c in all_cells}
    if scenarios - {None}:
        (table["scenario"],) = scenarios
    return table


def sources(table: dict) -> list[dict]:
    """Which columns which command made: `{"options", "provenance", "training_minutes"}` each (a
    table made in one go has one source, all its options)."""
    if "sources" in table:
        return table["sources"]
    made = {option for row in table["cells"].values() for option in row}
    source = {
        "options": [o for o in OPTIONS if o in made],
        "provenance": table["provenance"],
        "versions": table.get("options"),
    }
    return [{**source, "training_minutes": table["training_minutes"]} if "training_minutes" in table else source]


def columns(table: dict) -> list[str]:
    """The options the table has cells of, in Table 2's order."""
    return [o for o in OPTIONS if any(o in row for row in table["cells"].values())]


def keep_other_columns(table: dict, written: dict, options: list[str]) -> dict:
    """`table` (trained for `options` only) with `written`'s cells of every other option kept, and
    each column's source recorded: rerunning one column (after its option's semantics changed,
    say) leaves the others and says which command made which."""
    merged = {**table, "cells": {c: dict(row) for c, row in table["cells"].items()}}
    for condition, row in written["cells"].items():
        for option, cell in row.items():
            if option not in options:
                merged["cells"].setdefault(condition, {})[option] = cell
    kept = [
        {**s, "options": [o for o in s["options"] if o not in options]}
        for s in sources(written)
        if any(o not in options for o in s["options"])
    ]
    merged["sources"] = [{**sources(table)[0], "options": [o for o in OPTIONS if o in options]}, *kept]
    return merged


def algo_label(table: dict) -> str:
    """The table's training algorithm as the captions name it."""
    algo = table.get("algo", "ddpg")
    return "DDPG" if algo == "ddpg" else f"{algo.upper()}; the paper used DDPG"


def file_stem(table: dict) -> str:
    """`table2` for DDPG (the paper's algorithm), `table2-<algo>` for the others; `-<scenario>` after
    it for a scenario other than the paper's."""
    algo = table.get("algo", "ddpg")
    stem = "table2" if algo == "ddpg" else f"table2-{algo}"
    return stem + (f"-{table['scenario']}" if table.get("scenario") else "")


def markdown(table: dict) -> str:
    """The table as the paper prints it, ours above the paper's."""
    options = list(OPTIONS)
    lines = [
        "# Table 2: low-level policies with and without additional LTL properties",
        "",
        f"Successes in 100 test episodes after {table['steps']} training steps (SB3 {algo_label(table)}), "
        + (f"in scenario {table['scenario']}, " if table.get("scenario") else "")
        + "mean (std) over trials, and in brackets the Wilson 95 % interval of the success % with every trial's",
        "test episodes pooled.",
        "Test episodes check the option's full requirements (additional properties included) in both rows.",
        "",
        f"![Table 2: ours beside the paper's]({file_stem(table)}.png)",
        "",
        "| Add'l LTL | " + " | ".join(options) + " |",
        "|---|" + "---|" * len(options),
    ]
    for condition in ("unused", "used"):
        cells_ = table["cells"].get(condition, {})
        shown = [
            f"{c['mean']:.1f} ({c['std']:.1f}) n={c['trials']} [{(i := pooled_interval(c))['low']:.1f}, "
            f"{i['high']:.1f}]"
            if (c := cells_.get(o))
            else "-"
            for o in options
        ]
        lines.append(f"| {condition.capitalize()} (ours) | " + " | ".join(shown) + " |")
    for condition in ("unused", "used"):
        shown = [f"{m:.1f} ({s:.1f})" for m, s in (PAPER[condition][o] for o in options)]
        lines.append(f"| {condition.capitalize()} (paper) | " + " | ".join(shown) + " |")
    made = sources(table)
    for source in made:
        which = "Made" if len(made) == 1 else f"{', '.join(source['options'])}: made"
        p, time = source["provenance"], source.get("training_minutes")
        lines += ["", f"{which} by {made_by(p)} on {p['created']}."]
        old = {o: v for o, v in outdated(source.get("versions")).items() if o in (*source["options"], "world")}
        if old:
            lines[-1] += f" **Old: trained with {versions_text(old)}; rerun these columns.**"
        if time:
            lines[-1] += (
                f" Wall time of one training: {time['mean']:.1f} min on average ({time['min']:.1f} to "
                f"{time['max']:.1f} over {time['trainings']} trainings)."
            )
    return "\n".join(lines) + "\n"


def plot_table2(table: dict) -> bytes:
    """Table 2 as a PNG: successes of 100 per option, ours (mean ± std over trials) beside the paper's,
    without and with the additional LTL properties during training."""

    options = list(OPTIONS)
    series: list[Series] = []
    trials = sorted({c["trials"] for row in table["cells"].values() for c in row.values()})
    for condition in ("unused", "used"):
        ours = table["cells"].get(condition, {})
        name = "Add'l LTL " + condition
        series.append(
            (
                f"{name} (ours)",
                OURS[condition],
                "ours",
                [(c["mean"], c["std"]) if (c := ours.get(o)) else None for o in options],
            )
        )
        series.append((f"{name} (paper)", OURS[condition], "paper", [PAPER[condition][o] for o in options]))
    figure = new_figure(9.5, 4.6)
    axes = figure.add_subplot()
    grouped_bars(axes, options, series)
    axes.set_ylim(0, 115)
    axes.set_ylabel("successes of 100 test episodes")
    n = "/".join(map(str, trials)) or "0"
    axes.set_title(
        f"Table 2: low-level policies, {table['steps']} training steps (SB3 {algo_label(table)})\n"
        f"mean ± std over trials (ours: n={n}, paper: n=10)",
        fontsize=10,
    )
    figure.legend(loc="outside lower center", ncols=4, fontsize=8, frameon=False)
    return png_bytes(figure)


def write_table2(table: dict, results: Path) -> tuple[Path, Path, Path]:
    """Writes results/table2.{json,md,png} (DDPG, the paper's) or table2-<algo>.{json,md,png}, atomically."""
    return (write_json(results / f"{file_stem(table)}.json", table), *write_report(table, results))


def write_report(table: dict, results: Path) -> tuple[Path, Path]:
    """Writes the table's markdown and PNG (not its JSON) into `results`, atomically."""
    name = file_stem(table)
    return (
        write_atomic(results / f"{name}.md", markdown(table)),
        write_bytes_atomic(results / f"{name}.png", plot_table2(table)),
    )


def load(results: Path, algo: str = "ddpg", scenario: str | tuple[str, ...] | None = None) -> dict | None:
    """The table of `algo` (and `scenario`) written in `results` before, or None."""
    path = results / f"{file_stem({'algo': algo, 'scenario': scenario_slug(scenario)})}.json"
    return json.loads(path.read_text()) if path.exists() else None


def has_cells(table: dict) -> bool:
    """Whether the table holds at least one finished cell."""
    return any(table["cells"].get(condition) for condition in ("used", "unused"))
