"""`wisemove-sumo train`: headless training of one option, the high-level DQN, or the whole hierarchy.

    wisemove-sumo train low-level --option Stop --steps 100000 --seed 0
    wisemove-sumo train high-level --steps 200000 --seed 0
    wisemove-sumo train all                  # the whole hierarchy from scratch, default settings
    wisemove-sumo train all --algo sac       # the same with SAC options, the most reliable here

Runs write a folder (default runs/low-level/<Option>/<algo>-seed<seed>[-no-ltl][-v<option
version>][-w<world version>], runs/high-level/dqn-seed<seed>[-w<world version>],
runs/all-seed<seed>[-w<world version>]) with the config, TensorBoard logs
(`tensorboard --logdir runs`), checkpoints, the model and its evaluation; `--resume` continues the
newest checkpoint there.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from wisemove_sumo.cli.arguments import add_dataclass_arguments, from_arguments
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
        "episode in one of them, drawn evenly",
    )
    parser.add_argument("--resume", action="store_true", help="continue the newest checkpoint in the run folder")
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


def run(args: argparse.Namespace) -> int:
    """Trains what `args.job` names and prints the run folder and its evaluation summary."""
    world = load_worlds(args.scenario)
    root = Path("runs") if world.name == DEFAULT_SCENARIO else Path("runs") / world.name  # paper: as before
    if args.job == "low-level":
        low = from_arguments(LowLevelRun, args)
        run_dir = args.run_dir or default_run_dir(low, root)
        summary = train_low_level(low, run_dir, resume=args.resume, progress_bar=args.progress_bar, world=world)
    elif args.job == "high-level":
        high = from_arguments(HighLevelRun, args)
        run_dir = args.run_dir or default_high_level_dir(high, root)
        summary = train_high_level(high, run_dir, resume=args.resume, progress_bar=args.progress_bar, world=world)
    else:
        whole = from_arguments(HierarchyRun, args)
        run_dir = args.run_dir or default_hierarchy_dir(whole, root)
        summary = train_hierarchy(whole, run_dir, resume=args.resume, progress_bar=args.progress_bar, world=world)
    print(f"run folder: {run_dir}")
    print(json.dumps(summary, indent=2))
    return 0
