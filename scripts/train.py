"""Headless training.

    python scripts/train.py low-level --option Stop --steps 100000 --seed 0
    python scripts/train.py high-level --steps 200000 --seed 0
    python scripts/train.py all          # the whole hierarchy from scratch, default settings
    python scripts/train.py all --algo sac   # the same with SAC options, the most reliable here

Runs write a folder (default runs/low-level/<Option>/<algo>-seed<seed>[-no-ltl] and
runs/high-level/dqn-seed<seed>) with the config, TensorBoard logs (`tensorboard --logdir runs`),
checkpoints, the model and its evaluation; `--resume` continues the newest checkpoint there.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from wisemove_sumo.errors import WiseMoveError
from wisemove_sumo.options import OPTIONS
from wisemove_sumo.provenance import REPOSITORY
from wisemove_sumo.training import (
    LOW_LEVEL_ALGORITHMS,
    HighLevelRun,
    LowLevelRun,
    default_high_level_dir,
    default_run_dir,
    train_high_level,
    train_low_level,
)

ALGO_HELP = ("ddpg: the paper's (default); td3; sac: the most reliable here (every Table 2 trial reached "
             ">= 99 of 100 with the additional LTL, results/table2-sac.md)")


def positive(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {text}")
    return value


def add_run_arguments(parser: argparse.ArgumentParser, unit: str, steps: int, run_dir: str) -> None:
    """The budget, seed and run-folder arguments both levels share."""
    parser.add_argument("--steps", type=positive, default=steps, help=f"{unit} (default {steps})")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--n-envs", type=positive, default=1, help="parallel envs, one process each")
    parser.add_argument("--checkpoint-every", type=positive, default=10_000, help=f"{unit} between checkpoints")
    parser.add_argument("--eval-episodes", type=int, default=100, help="test episodes after training (0: none)")
    parser.add_argument("--run-dir", type=Path, help=f"run folder (default {run_dir})")
    parser.add_argument("--resume", action="store_true", help="continue the newest checkpoint in the run folder")
    parser.add_argument("--no-progress-bar", dest="progress_bar", action="store_false")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    low = sub.add_parser("low-level", help="train one option's low-level policy (SB3 DDPG by default)")
    low.add_argument("--option", required=True, choices=list(OPTIONS))
    low.add_argument("--no-additional-ltl", dest="additional_ltl", action="store_false",
                     help="train without the option's additional LTL properties (paper, Table 2)")
    low.add_argument("--algo", choices=LOW_LEVEL_ALGORITHMS, default="ddpg", help=ALGO_HELP)
    low.add_argument("--validate-every", type=int, default=10_000,
                     help="steps between validations; the best validated policy is kept (0: keep the last)")
    add_run_arguments(low, "environment steps", 100_000, "runs/low-level/<Option>/<algo>-seed<seed>")
    high = sub.add_parser("high-level", help="train the high-level masked DQN over an options graph")
    high.add_argument("--graph", default=HighLevelRun.graph, help=f"options graph (default {HighLevelRun.graph})")
    add_run_arguments(high, "decisions", 200_000, "runs/high-level/dqn-seed<seed>")
    every = sub.add_parser("all", help="train every option, then the high-level policy on them, from scratch")
    every.add_argument("--algo", choices=LOW_LEVEL_ALGORITHMS, default="ddpg", help=ALGO_HELP)
    every.add_argument("--low-level-steps", type=positive, default=100_000)
    every.add_argument("--high-level-steps", type=positive, default=200_000)
    every.add_argument("--seed", type=int, default=0)
    every.add_argument("--eval-episodes", type=int, default=100, help="test episodes after each training")
    every.add_argument("--out", type=Path, help="folder of the whole run (default runs/all-seed<seed>)")
    every.add_argument("--resume", action="store_true", help="keep finished parts, continue the others")
    every.add_argument("--no-progress-bar", dest="progress_bar", action="store_false")
    return parser


def train_all(args) -> dict:
    """Low-level policies for the five options, a graph that uses them, the high-level DQN on it."""
    import json as json_module

    from wisemove_sumo.provenance import write_json

    out = args.out or Path(f"runs/all-seed{args.seed}")
    models = {}
    for option in OPTIONS:
        run = LowLevelRun(option=option, steps=args.low_level_steps, seed=args.seed, algo=args.algo,
                          eval_episodes=args.eval_episodes)
        run_dir = out / "low-level" / option
        if not (args.resume and (run_dir / "evaluation.json").exists()):
            print(f"== {option}: {args.low_level_steps} steps", flush=True)
            train_low_level(run, run_dir, resume=args.resume and (run_dir / "config.json").exists(),
                            progress_bar=args.progress_bar)
        models[option] = (run_dir / "model.zip").resolve()
    template = json_module.loads((REPOSITORY / "configs" / "manual.json").read_text())  # same nodes, edges, rules
    for node in template["nodes"].values():
        node["policy"] = str(models[node["option"]])
    template["mode"] = "rl"
    template.pop("high_level_policy", None)
    graph = write_json(out / "graph.json", template)
    high = HighLevelRun(steps=args.high_level_steps, seed=args.seed, graph=str(graph),
                        eval_episodes=args.eval_episodes)
    high_dir = out / "high-level"
    print(f"== high level: {args.high_level_steps} decisions", flush=True)
    summary = train_high_level(high, high_dir, resume=args.resume and (high_dir / "config.json").exists(),
                               progress_bar=args.progress_bar)
    template["high_level_policy"] = str((high_dir / "model.zip").resolve())
    write_json(out / "graph.json", template)
    return summary


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        if args.command == "low-level":
            run = LowLevelRun(option=args.option, steps=args.steps, seed=args.seed,
                              additional_ltl=args.additional_ltl, algo=args.algo, n_envs=args.n_envs,
                              checkpoint_every=args.checkpoint_every, eval_episodes=args.eval_episodes,
                              validation_every=args.validate_every)
            run_dir = args.run_dir or default_run_dir(run)
            summary = train_low_level(run, run_dir, resume=args.resume, progress_bar=args.progress_bar)
        elif args.command == "high-level":
            run = HighLevelRun(steps=args.steps, seed=args.seed, graph=args.graph, n_envs=args.n_envs,
                               checkpoint_every=args.checkpoint_every, eval_episodes=args.eval_episodes)
            run_dir = args.run_dir or default_high_level_dir(run)
            summary = train_high_level(run, run_dir, resume=args.resume, progress_bar=args.progress_bar)
        else:
            run_dir = args.out or Path(f"runs/all-seed{args.seed}")
            summary = train_all(args)
    except WiseMoveError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    print(f"run folder: {run_dir}")
    print(json.dumps(summary, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
