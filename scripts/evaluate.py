"""Evaluate controllers: `python scripts/evaluate.py option --option Stop --model PATH --episodes 100`.

Prints the success / violation / collision / off-road / timeout counts and writes them as JSON and
markdown (with the command and commit) to `--out` (default runs/evaluations/). `--json` also
prints the summary as one JSON object on the last line; `--record DIR` records every episode
(FCD + sidecar, replay with scripts/replay.py).
"""

from __future__ import annotations

import argparse
import json
import sys
from datetime import datetime
from pathlib import Path

from wisemove_sumo.backends.learned import LearnedController
from wisemove_sumo.backends.programmed import PROGRAMMED
from wisemove_sumo.errors import WiseMoveError
from wisemove_sumo.evaluation import evaluate_option
from wisemove_sumo.options import OPTIONS
from wisemove_sumo.options.option_env import OptionEnv
from wisemove_sumo.provenance import stamp, write_atomic, write_json


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    opt = sub.add_parser("option", help="one option's policy on its own initial states")
    opt.add_argument("--option", required=True, choices=list(OPTIONS))
    source = opt.add_mutually_exclusive_group(required=True)
    source.add_argument("--model", type=Path, help="an SB3 model .zip (e.g. models/options/Stop.zip)")
    source.add_argument("--programmed", action="store_true", help="the option's hand-written rule instead")
    opt.add_argument("--episodes", type=int, default=100)
    opt.add_argument("--seed", type=int, default=1_000_000, help="seed of the first test episode")
    opt.add_argument("--no-additional-ltl", dest="additional_ltl", action="store_false",
                     help="end episodes only on the option's precondition, goal and the traffic rules")
    opt.add_argument("--json", action="store_true", help="print the summary as one JSON object on the last line")
    opt.add_argument("--record", type=Path, metavar="DIR", help="record every episode into DIR")
    opt.add_argument("--out", type=Path, default=Path("runs/evaluations"), help="folder for the JSON + markdown")
    return parser


def markdown(summary: dict) -> str:
    e = summary["evaluation"]
    rows = "\n".join(f"| {k} | {e[k]} |" for k in ("success", "violation", "collision", "off_road", "timeout"))
    causes = "\n".join(f"- {k}: {v}" for k, v in e["causes"].items()) or "- none"
    p = summary["provenance"]
    return (f"# {e['option']} on {e['episodes']} test episodes (seeds {e['seed']}...)\n\n"
            f"Controller: `{summary['controller']}`\n\n| outcome | episodes |\n|---|---|\n{rows}\n\n"
            f"Failures by cause:\n{causes}\n\nMade by `{p['command']}` at commit `{p['commit']}`.\n")


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.episodes < 1:
        parser.error(f"--episodes must be positive, got {args.episodes}")
    try:
        controller = PROGRAMMED[args.option]() if args.programmed else LearnedController(args.model)
        env = OptionEnv(option=args.option, additional_ltl=args.additional_ltl)
        try:
            def progress(done: int) -> None:
                print(f"\r{args.option}: {done}/{args.episodes} episodes", end="", file=sys.stderr, flush=True)

            result = evaluate_option(env, controller, args.episodes, args.seed, args.record, progress)
            print(file=sys.stderr)
        finally:
            env.close()
    except WiseMoveError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    summary = {"evaluation": result.as_dict(), "controller": "programmed" if args.programmed else str(args.model),
               "provenance": stamp()}
    name = f"option-{args.option}-{datetime.now().strftime('%Y%m%d-%H%M%S')}"
    json_path = write_json(args.out / f"{name}.json", summary)
    write_atomic(args.out / f"{name}.md", markdown(summary))
    e = result
    print(f"{e.option}: success {e.success}, violation {e.violation}, collision {e.collision}, "
          f"off_road {e.off_road}, timeout {e.timeout} of {e.episodes}  ({json_path})")
    if args.json:
        print(json.dumps(result.as_dict(), sort_keys=True))
    return 0


if __name__ == "__main__":
    sys.exit(main())
