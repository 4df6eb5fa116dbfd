"""`wisemove-sumo evaluate`: run controllers on test episodes and count how the episodes end.

    wisemove-sumo evaluate option --option Stop --model PATH --episodes 100
    wisemove-sumo evaluate full --mode rl|manual|mcts [--episodes 100] [--trials 10] [--workers 2]

Prints the success / violation / collision / off-road / timeout counts and writes them as JSON and
markdown (with the command and commit) to `--out` (default runs/evaluations/). `--json` also
prints the summary as one JSON object on the last line; `--record DIR` records every episode
(FCD + sidecar; replay with `wisemove-sumo replay`). A progress bar on stderr shows the episodes
done and their outcomes so far (`--no-progress` hides it); stdout carries only the results.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections import Counter
from datetime import datetime
from pathlib import Path
from typing import Any

from wisemove_sumo.cli.arguments import positive_int
from wisemove_sumo.options import OPTIONS
from wisemove_sumo.provenance import stamp, write_atomic, write_json
from wisemove_sumo.resources import DEFAULT_GRAPH


def add_parser(commands: argparse._SubParsersAction) -> None:
    """Adds `evaluate option` and `evaluate full` to the CLI."""
    parser = commands.add_parser(
        "evaluate",
        help="evaluate one option's policy or the whole task",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    jobs = parser.add_subparsers(dest="job", required=True)
    opt = jobs.add_parser("option", help="one option's policy on its own initial states")
    opt.add_argument("--option", required=True, choices=list(OPTIONS))
    source = opt.add_mutually_exclusive_group(required=True)
    source.add_argument("--model", type=Path, help="an SB3 model .zip (e.g. models/options/Stop.zip)")
    source.add_argument("--programmed", action="store_true", help="the option's hand-written rule instead")
    opt.add_argument("--episodes", type=positive_int, default=100)
    opt.add_argument("--seed", type=int, default=1_000_000, help="seed of the first test episode")
    opt.add_argument(
        "--no-additional-ltl",
        dest="additional_ltl",
        action="store_false",
        help="end episodes only on the option's precondition, goal and the traffic rules",
    )
    full = jobs.add_parser("full", help="the whole task, options chosen by the high-level mode")
    full.add_argument("--mode", choices=("rl", "manual", "mcts"), help="default: the graph's own mode")
    full.add_argument("--graph", type=Path, default=DEFAULT_GRAPH, help=f"options graph (default {DEFAULT_GRAPH})")
    full.add_argument("--episodes", type=positive_int, default=100, help="episodes per trial")
    full.add_argument("--trials", type=positive_int, default=1)
    full.add_argument("--workers", type=positive_int, default=1, help="trials run at once, one process each")
    full.add_argument("--seed", type=int, default=2_000_000, help="seed of the first episode")
    full.add_argument("--simulations", type=positive_int, help="MCTS simulations per decision (mode mcts)")
    for job in (opt, full):
        job.add_argument("--json", action="store_true", help="print the summary as one JSON object on the last line")
        job.add_argument("--record", type=Path, metavar="DIR", help="record every episode into DIR")
        job.add_argument("--out", type=Path, default=Path("runs/evaluations"), help="folder for the JSON + markdown")
        job.add_argument(
            "--no-progress",
            dest="progress",
            action="store_false",
            help="no progress bar on stderr (episodes done and outcomes so far)",
        )
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Runs the evaluation `args.job` names and writes its report."""
    return run_full(args) if args.job == "full" else run_option(args)


def _report_name(kind: str) -> str:
    return f"{kind}-{datetime.now().strftime('%Y%m%d-%H%M%S')}"


def full_markdown(summary: dict[str, Any]) -> str:
    """The full-task report: outcome percentages over trials, failures by rule and option."""
    rows = "\n".join(f"| {k} | {v['mean']:.1f} ({v['std']:.1f}) |" for k, v in summary["result"].items())
    causes: Counter[str] = Counter()
    for trial in summary["trials"]:
        causes.update(trial["causes"])
    failures = "\n".join(f"- {k}: {v}" for k, v in causes.most_common()) or "- none"
    p = summary["provenance"]
    return (
        f"# Full task, mode {summary['mode']}: {summary['trials_count']} trial(s) x {summary['episodes']} episodes\n\n"
        f"Graph: `{summary['graph']}`\n\n| outcome | % mean (std) over trials |\n|---|---|\n{rows}\n\n"
        f"Failures (outcome:rule@option running):\n{failures}\n\nMade by `{p['command']}` at commit `{p['commit']}`.\n"
    )


def run_full(args: argparse.Namespace) -> int:
    """`evaluate full`: trials of the whole task in worker processes."""
    from wisemove_sumo.evaluation import OutcomeBar, aggregate_trials, evaluate_full_trials, summarize_trial
    from wisemove_sumo.hierarchy import load_graph

    graph = load_graph(args.graph)  # fail fast, before any worker starts
    mode = args.mode or graph.mode
    mcts = {**graph.mcts, **({"simulations": args.simulations} if args.simulations else {})} or None
    seeds = [[args.seed + t * args.episodes + i for i in range(args.episodes)] for t in range(args.trials)]
    with OutcomeBar(f"full {mode}", args.trials * args.episodes, enabled=args.progress) as bar:
        trials = evaluate_full_trials(
            str(args.graph),
            mode,
            seeds,
            mcts,
            str(args.record) if args.record else None,
            args.workers,
            lambda done: bar.write(f"trial {done}/{args.trials} done", file=sys.stderr),
            lambda _trial, outcome: bar.add(outcome),
        )
    summaries = [summarize_trial(t) for t in trials]
    summary = {
        "mode": mode,
        "graph": str(args.graph),
        "episodes": args.episodes,
        "trials_count": args.trials,
        "result": aggregate_trials(summaries),
        "trials": summaries,
        "episodes_detail": [e for t in trials for e in t],
        "provenance": stamp(),
    }
    name = _report_name(f"full-{mode}")
    json_path = write_json(args.out / f"{name}.json", summary)
    write_atomic(args.out / f"{name}.md", full_markdown(summary))
    shown = ", ".join(f"{k} {v['mean']:.1f}% ({v['std']:.1f})" for k, v in summary["result"].items())
    print(f"full task, mode {mode}: {shown}  ({json_path})")
    if args.json:
        print(json.dumps({"mode": mode, **summary["result"]}, sort_keys=True))
    return 0


def option_markdown(summary: dict[str, Any]) -> str:
    """The option report: outcome counts and failures by cause."""
    e = summary["evaluation"]
    rows = "\n".join(f"| {k} | {e[k]} |" for k in ("success", "violation", "collision", "off_road", "timeout"))
    causes = "\n".join(f"- {k}: {v}" for k, v in e["causes"].items()) or "- none"
    p = summary["provenance"]
    return (
        f"# {e['option']} on {e['episodes']} test episodes (seeds {e['seed']}...)\n\n"
        f"Controller: `{summary['controller']}`\n\n| outcome | episodes |\n|---|---|\n{rows}\n\n"
        f"Failures by cause:\n{causes}\n\nMade by `{p['command']}` at commit `{p['commit']}`.\n"
    )


def run_option(args: argparse.Namespace) -> int:
    """`evaluate option`: one option's controller on its own initial states."""
    from wisemove_sumo.backends import PROGRAMMED_POLICY, controller_for
    from wisemove_sumo.evaluation import OutcomeBar, evaluate_option
    from wisemove_sumo.options.option_env import OptionEnv

    controller = controller_for(args.option, PROGRAMMED_POLICY if args.programmed else args.model)
    env = OptionEnv(option=args.option, additional_ltl=args.additional_ltl)
    try:
        with OutcomeBar(args.option, args.episodes, enabled=args.progress) as bar:
            result = evaluate_option(env, controller, args.episodes, args.seed, args.record, on_episode=bar.add)
    finally:
        env.close()
    summary = {
        "evaluation": result.as_dict(),
        "controller": "programmed" if args.programmed else str(args.model),
        "provenance": stamp(),
    }
    name = _report_name(f"option-{args.option}")
    json_path = write_json(args.out / f"{name}.json", summary)
    write_atomic(args.out / f"{name}.md", option_markdown(summary))
    print(
        f"{result.option}: success {result.success}, violation {result.violation}, collision {result.collision}, "
        f"off_road {result.off_road}, timeout {result.timeout} of {result.episodes}  ({json_path})"
    )
    if args.json:
        print(json.dumps(result.as_dict(), sort_keys=True))
    return 0
