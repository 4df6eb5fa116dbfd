"""`wisemove-sumo train`: headless training of one option, the high-level DQN, or the whole hierarchy.

    wisemove-sumo train low-level --option Stop --steps 100000 --seed 0
    wisemove-sumo train high-level --steps 200000 --seed 0
    wisemove-sumo train all                  # the whole hierarchy from scratch, default settings
    wisemove-sumo train all --algo sac       # the same with SAC options, the most reliable here

Runs write a folder (default runs/low-level/<Option>/<algo>-seed<seed>[-no-ltl][-v<option
version>][-w<world version>], runs/high-level/dqn-seed<seed>[-w<world version>],
runs/all-seed<seed>[-w<world version>]) with the config, TensorBoard logs
(`tensorboard --logdir runs`), checkpoints, the model and its evaluation; `--resume` continues the
newest checkpoint there, and a folder that holds a run is otherwise refused unless `--force`
(training it again from scratch). The command prints the run folder, the steps and time, how the
test episodes ended (with Wilson 95 % intervals) and where their details are.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import Any

from wisemove_sumo.cli.arguments import add_dataclass_arguments, from_arguments
from wisemove_sumo.cli.outcomes import outcome_line
from wisemove_sumo.cli.outputs import check_folder
from wisemove_sumo.cli.progress import OutcomeBar
from wisemove_sumo.errors import ConfigError, OutputPathError
from wisemove_sumo.options import OPTIONS
from wisemove_sumo.training import (
    LOW_LEVEL_ALGORITHMS,
    HierarchyRun,
    HighLevelRun,
    LowLevelRun,
    default_hierarchy_dir,
    default_high_level_dir,
    default_run_dir,
    train_hierarchy,
    train_high_level,
    train_low_level,
)
from wisemove_sumo.world import WorldConfig, WorldMix
from wisemove_sumo.world.junction_pool import junction_pool, parse_pool
from wisemove_sumo.world.scenarios import DEFAULT_SCENARIO, SCENARIO_NAMES, load_worlds


def _add_run_folder_arguments(parser: argparse.ArgumentParser, default: str, *, name: str = "--run-dir") -> None:
    parser.add_argument(name, dest="run_dir", type=Path, help=f"run folder (default {default})")
    parser.add_argument(
        "--scenario",
        nargs="+",
        default=[DEFAULT_SCENARIO],
        metavar="NAME|PATH",
        help=f"train in this scenario: a packaged one ({', '.join(SCENARIO_NAMES)}) or a scenario file (its fields: "
        f"`wisemove-sumo scenarios --fields`; default {DEFAULT_SCENARIO}); several, or `suite` for all: each "
        "episode in one of them, drawn evenly; or a pool of generated junctions, junction-suite:FIRST-LAST "
        "(suite seeds, e.g. junction-suite:100000-100199; 0-119 and 2000-2059 are reserved)",
    )
    parser.add_argument("--resume", action="store_true", help="continue the newest checkpoint in the run folder")
    parser.add_argument(
        "--force", action="store_true", help="train from scratch in a run folder that holds a run, overwriting it"
    )
    parser.add_argument("--no-progress-bar", dest="progress_bar", action="store_false")


def add_parser(commands: argparse._SubParsersAction) -> None:
    """Adds `train` and its three jobs to the CLI."""
    parser = commands.add_parser(
        "train",
        help="train options, the high-level DQN, or the whole hierarchy",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    jobs = parser.add_subparsers(dest="job", required=True)
    low = jobs.add_parser("low-level", help="train one option's low-level policy (SB3 DDPG by default)")
    add_dataclass_arguments(
        low,
        LowLevelRun,
        choices={"option": list(OPTIONS), "algo": LOW_LEVEL_ALGORITHMS},
        aliases={"validation_every": ["--validate-every"]},
    )
    _add_run_folder_arguments(low, "runs/low-level/<Option>/<algo>-seed<seed>[-no-ltl][-v<version>][-w<version>]")
    high = jobs.add_parser("high-level", help="train the high-level masked DQN over an options graph")
    add_dataclass_arguments(high, HighLevelRun)
    _add_run_folder_arguments(high, "runs/high-level/dqn-seed<seed>[-w<version>]")
    every = jobs.add_parser("all", help="train every option, then the high-level policy on them, from scratch")
    add_dataclass_arguments(every, HierarchyRun, choices={"algo": LOW_LEVEL_ALGORITHMS})
    _add_run_folder_arguments(every, "runs/all-seed<seed>[-w<version>]", name="--out")
    parser.set_defaults(run=run)


JOBS: dict[str, tuple[type, Callable[..., Path], Callable[..., dict[str, Any]]]] = {
    "low-level": (LowLevelRun, default_run_dir, train_low_level),
    "high-level": (HighLevelRun, default_high_level_dir, train_high_level),
    "all": (HierarchyRun, default_hierarchy_dir, train_hierarchy),
}
"""Each job's run dataclass, its default run folder and its training."""


def check_run_folder(run_dir: Path, flag: str, resume: bool, force: bool) -> None:
    """Refuses, before any training, a run folder that is a file, or that holds a run (a config.json
    in it or below) which training from scratch would overwrite, unless `--resume` or `--force`.

    Raises:
        OutputPathError: naming the folder and the three ways on.
    """
    check_folder(run_dir, flag)
    if not (resume or force) and run_dir.is_dir() and next(run_dir.rglob("config.json"), None) is not None:
        raise OutputPathError(
            f"{run_dir} holds a run already: --resume continues it, --force trains it again from scratch "
            f"(overwriting its model), or choose another {flag}."
        )


def summary_lines(summary: dict[str, Any], details: Path) -> list[str]:
    """What a finished training prints: its budget and time, its test episodes' outcomes, where the details are."""
    resumed = f" (resumed from {summary['resumed_from']:,})" if summary.get("resumed_from") else ""
    seconds = summary["wall_time_s"]
    took = f"{seconds:.0f} s" if seconds < 120 else f"{seconds / 60:.1f} min"
    lines = [f"trained to {summary['steps']:,} steps in {took}{resumed}"]
    if "evaluation" in summary:
        lines.append(f"test episodes: {outcome_line(summary['evaluation']['intervals'])}")
    return [*lines, f"details: {details}"]


def training_worlds(scenarios: list[str]) -> WorldConfig | WorldMix:
    """The world `--scenario` names: a junction pool (`world.junction_pool`) alone, else `load_worlds`'s.

    Raises:
        ConfigError: a pool named beside other scenarios, or any error of the two.
    """
    seeds = [parse_pool(str(s)) for s in scenarios]
    if not any(s is not None for s in seeds):
        return load_worlds(scenarios)
    if len(seeds) > 1 or seeds[0] is None:
        raise ConfigError("A junction pool (junction-suite:FIRST-LAST) is the only --scenario of its run.")
    return junction_pool(seeds[0])


def run(args: argparse.Namespace) -> int:
    """Trains what `args.job` names and prints the run folder and a short summary of its test episodes."""
    world = training_worlds(args.scenario)
    root = Path("runs") if world.name == DEFAULT_SCENARIO else Path("runs") / world.name  # paper: as before
    kind, default_dir, train = JOBS[args.job]
    settings: Any = from_arguments(kind, args)
    run_dir = args.run_dir or default_dir(settings, root)
    check_run_folder(run_dir, "--out" if args.job == "all" else "--run-dir", args.resume, args.force)
    bar = partial(OutcomeBar, enabled=args.progress_bar)  # the test episodes' bar; disabled, it prints nothing
    summary = train(settings, run_dir, resume=args.resume, progress_bar=args.progress_bar, episode_bar=bar, world=world)
    print(f"run folder: {run_dir}")
    details = run_dir / "high-level" if args.job == "all" else run_dir
    print("\n".join(summary_lines(summary, details / "evaluation.json")))
    return 0
