"""Evaluate controllers.

    python scripts/evaluate.py option --option Stop --model PATH --episodes 100
    python scripts/evaluate.py full --mode rl|manual|mcts [--episodes 100] [--trials 10] [--workers 2]

Prints the success / violation / collision / off-road / timeout counts and writes them as JSON and
markdown (with the command and commit) to `--out` (default runs/evaluations/). `--json` also
prints the summary as one JSON object on the last line; `--record DIR` records every episode
(FCD + sidecar, replay with scripts/replay.py).
"""

from __future__ import annotations

import argparse
import json
import multiprocessing
import sys
from collections import Counter
from concurrent.futures import ProcessPoolExecutor, as_completed
from datetime import datetime
from pathlib import Path

from wisemove_sumo.backends.learned import LearnedController
from wisemove_sumo.backends.programmed import PROGRAMMED
from wisemove_sumo.errors import WiseMoveError
from wisemove_sumo.evaluation import evaluate_option
from wisemove_sumo.options import OPTIONS
from wisemove_sumo.options.high_level_env import DEFAULT_GRAPH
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
    full = sub.add_parser("full", help="the whole task, options chosen by the high-level mode")
    full.add_argument("--mode", choices=("rl", "manual", "mcts"), help="default: the graph's own mode")
    full.add_argument("--graph", type=Path, default=Path(DEFAULT_GRAPH), help=f"options graph (default {DEFAULT_GRAPH})")
    full.add_argument("--episodes", type=int, default=100, help="episodes per trial")
    full.add_argument("--trials", type=int, default=1)
    full.add_argument("--workers", type=int, default=1, help="trials run at once, one process each")
    full.add_argument("--seed", type=int, default=2_000_000, help="seed of the first episode")
    full.add_argument("--simulations", type=int, help="MCTS simulations per decision (mode mcts)")
    full.add_argument("--json", action="store_true", help="print the summary as one JSON object on the last line")
    full.add_argument("--record", type=Path, metavar="DIR", help="record every episode into DIR")
    full.add_argument("--out", type=Path, default=Path("runs/evaluations"), help="folder for the JSON + markdown")
    return parser


def full_markdown(summary: dict) -> str:
    rows = "\n".join(f"| {k} | {v['mean']:.1f} ({v['std']:.1f}) |" for k, v in summary["result"].items())
    causes = Counter()
    for trial in summary["trials"]:
        causes.update(trial["causes"])
    failures = "\n".join(f"- {k}: {v}" for k, v in causes.most_common()) or "- none"
    p = summary["provenance"]
    return (f"# Full task, mode {summary['mode']}: {summary['trials_count']} trial(s) x {summary['episodes']} episodes\n\n"
            f"Graph: `{summary['graph']}`\n\n| outcome | % mean (std) over trials |\n|---|---|\n{rows}\n\n"
            f"Failures (outcome:rule@option running):\n{failures}\n\nMade by `{p['command']}` at commit `{p['commit']}`.\n")


def run_full(args) -> int:
    from wisemove_sumo.evaluation import aggregate_trials, evaluate_full_trial, summarize_trial
    from wisemove_sumo.options.graph import load_graph

    graph = load_graph(args.graph)  # fail fast, before any worker starts
    mode = args.mode or graph.mode
    mcts = {**graph.mcts, **({"simulations": args.simulations} if args.simulations else {})} or None
    seeds = [[args.seed + t * args.episodes + i for i in range(args.episodes)] for t in range(args.trials)]
    record = str(args.record) if args.record else None
    trials: list[list[dict]] = [[] for _ in seeds]
    with ProcessPoolExecutor(args.workers, mp_context=multiprocessing.get_context("forkserver")) as pool:
        futures = {pool.submit(evaluate_full_trial, str(args.graph), mode, s, mcts, record): t for t, s in enumerate(seeds)}
        for done, future in enumerate(as_completed(futures), 1):
            trials[futures[future]] = future.result()
            print(f"trial {done}/{args.trials} done", file=sys.stderr, flush=True)
    summaries = [summarize_trial(t) for t in trials]
    summary = {"mode": mode, "graph": str(args.graph), "episodes": args.episodes, "trials_count": args.trials,
               "result": aggregate_trials(summaries), "trials": summaries,
               "episodes_detail": [e for t in trials for e in t], "provenance": stamp()}
    name = f"full-{mode}-{datetime.now().strftime('%Y%m%d-%H%M%S')}"
    json_path = write_json(args.out / f"{name}.json", summary)
    write_atomic(args.out / f"{name}.md", full_markdown(summary))
    shown = ", ".join(f"{k} {v['mean']:.1f}% ({v['std']:.1f})" for k, v in summary["result"].items())
    print(f"full task, mode {mode}: {shown}  ({json_path})")
    if args.json:
        print(json.dumps({"mode": mode, **summary["result"]}, sort_keys=True))
    return 0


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
    if args.command == "full":
        if args.trials < 1 or args.workers < 1 or (args.simulations is not None and args.simulations < 1):
            parser.error("--trials, --workers and --simulations must be positive")
        try:
            return run_full(args)
        except WiseMoveError as err:
            print(f"error: {err}", file=sys.stderr)
            return 2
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
