"""Headless training: `python scripts/train.py low-level --option Stop --steps 100000 --seed 0`.

Runs write a folder (default runs/low-level/<Option>/<algo>-seed<seed>[-no-ltl]) with the
config, TensorBoard logs (`tensorboard --logdir runs`), checkpoints, the model and its
evaluation; `--resume` continues the newest checkpoint of that folder.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from wisemove_sumo.errors import WiseMoveError
from wisemove_sumo.options import OPTIONS
from wisemove_sumo.training import LOW_LEVEL_ALGORITHMS, LowLevelRun, default_run_dir, train_low_level


def positive(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {text}")
    return value


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    low = sub.add_parser("low-level", help="train one option's low-level policy (SB3 DDPG by default)")
    low.add_argument("--option", required=True, choices=list(OPTIONS))
    low.add_argument("--steps", type=positive, default=100_000, help="environment steps (default 100000)")
    low.add_argument("--seed", type=int, default=0)
    low.add_argument("--no-additional-ltl", dest="additional_ltl", action="store_false",
                     help="train without the option's additional LTL properties (paper, Table 2)")
    low.add_argument("--algo", choices=LOW_LEVEL_ALGORITHMS, default="ddpg")
    low.add_argument("--n-envs", type=positive, default=1, help="parallel envs, one process each")
    low.add_argument("--checkpoint-every", type=positive, default=10_000, help="steps between checkpoints")
    low.add_argument("--eval-episodes", type=int, default=100, help="test episodes after training (0: none)")
    low.add_argument("--run-dir", type=Path, help="run folder (default runs/low-level/<Option>/<algo>-seed<seed>)")
    low.add_argument("--resume", action="store_true", help="continue the newest checkpoint in the run folder")
    low.add_argument("--no-progress-bar", dest="progress_bar", action="store_false")
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        run = LowLevelRun(option=args.option, steps=args.steps, seed=args.seed, additional_ltl=args.additional_ltl,
                          algo=args.algo, n_envs=args.n_envs, checkpoint_every=args.checkpoint_every,
                          eval_episodes=args.eval_episodes)
        run_dir = args.run_dir or default_run_dir(run)
        summary = train_low_level(run, run_dir, resume=args.resume, progress_bar=args.progress_bar)
    except WiseMoveError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    print(f"run folder: {run_dir}")
    print(json.dumps(summary, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
