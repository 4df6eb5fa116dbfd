"""`wisemove-sumo evaluate`: run controllers on test episodes and count how the episodes end.

    wisemove-sumo evaluate option --option Stop --model PATH --episodes 100
    wisemove-sumo evaluate full --mode rl|manual|mcts [--episodes 100] [--trials 10] [--workers 2]
    wisemove-sumo evaluate full ... --workers 4 --ray auto|local|HOST:PORT   (episodes as Ray tasks)
    wisemove-sumo evaluate full --scenario dense          (any command: a scenario's name or file)

Prints the success / violation / collision / off-road / timeout counts with their Wilson 95 %
intervals and writes them as JSON and markdown (with the command and commit) to `--out` (default
runs/evaluations/), named for what ran and when it started,
`full-<scenario>-<graph>-<mode>[-shield|-rss]-<time>` or
`option-<option>-<scenario>-<model or programmed>[-shield|-rss]-<time>` (an existing file is kept
unless `--force`), with per episode its metrics (time to the goal, minimum time to collision,
largest deceleration and |jerk|, option switches, who was at fault in a collision; see
`wisemove_sumo.metrics`), summarised over the episodes. Every argument and output path is checked
before the first episode runs (a `--ray HOST:PORT` must answer within `--ray-timeout`). `--json` also
prints the summary as one JSON object on the last line; `--record DIR` records every episode
(FCD + sidecar; replay with `wisemove-sumo replay`). A progress bar on stderr shows the episodes
done and their outcomes so far (`--no-progress` hides it); stdout carries only the results.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections import Counter
from collections.abc import Iterable
from datetime import datetime
from pathlib import Path
from typing import Any

from wisemove_sumo.cli.arguments import SCENARIO_HELP, positive_int, seed_number
from wisemove_sumo.cli.outcomes import outcome_line
from wisemove_sumo.cli.outputs import check_folder, check_new_files
from wisemove_sumo.execution import add_executor_arguments
from wisemove_sumo.hierarchy.modes import MODES
from wisemove_sumo.options import OPTIONS
from wisemove_sumo.provenance import made_by, stamp, write_atomic, write_json
from wisemove_sumo.resources import DEFAULT_GRAPH_NAME, GRAPHS
from wisemove_sumo.shield.factory import OURS, SHIELD_KINDS, check_available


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
    source.add_argument(
        "--model",
        metavar="NAME|PATH",
        help="an SB3 model: a packaged one (options/Stop.zip, suite/options/Stop.zip; "
        "`wisemove-sumo graphs --models` lists them) or a .zip file",
    )
    source.add_argument("--programmed", action="store_true", help="the option's hand-written rule instead")
    opt.add_argument("--episodes", type=positive_int, default=100)
    opt.add_argument("--seed", type=seed_number, default=1_000_000, help="seed of the first test episode")
    opt.add_argument(
        "--no-additional-ltl",
        dest="additional_ltl",
        action="store_false",
        help="end episodes only on the option's precondition, goal and the traffic rules",
    )
    full = jobs.add_parser("full", help="the whole task, options chosen by the high-level mode")
    full.add_argument("--mode", choices=tuple(MODES), help="default: the graph's own mode")
    full.add_argument(
        "--graph",
        metavar="NAME|PATH",
        default=DEFAULT_GRAPH_NAME,
        help=f"options graph: a packaged one ({', '.join(GRAPHS.names())}; `wisemove-sumo graphs`) or a JSON file "
        f"(default {DEFAULT_GRAPH_NAME})",
    )
    full.add_argument("--episodes", type=positive_int, default=100, help="episodes per trial")
    full.add_argument("--trials", type=positive_int, default=1)
    full.add_argument(
        "--workers",
        type=positive_int,
        default=1,
        help="worker processes: trials run at once, and a trial's episodes split over them when fewer trials",
    )
    add_executor_arguments(full)
    full.add_argument("--seed", type=seed_number, default=2_000_000, help="seed of the first episode")
    full.add_argument("--simulations", type=positive_int, help="MCTS simulations per decision (mode mcts)")
    for job in (opt, full):
        job.add_argument(
            "--scenario",
            metavar="NAME|PATH",
            help=SCENARIO_HELP,
        )
        job.add_argument("--json", action="store_true", help="print the summary as one JSON object on the last line")
        job.add_argument("--record", type=Path, metavar="DIR", help="record every episode into DIR")
        job.add_argument(
            "--shield",
            nargs="?",
            const=OURS,
            choices=SHIELD_KINDS,
            metavar="KIND",
            help="run every world step through a runtime safety shield and count its interventions: "
            f"{OURS} (the default kind, docs/shield.md) or rss (Intel's RSS, docs/rss.md)",
        )
        job.add_argument("--out", type=Path, default=Path("runs/evaluations"), help="folder for the JSON + markdown")
        job.add_argument("--force", action="store_true", help="overwrite a result file of the same name in --out")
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


def report_paths(args: argparse.Namespace, recordings: Iterable[Path], *words: str) -> tuple[Path, Path]:
    """The JSON and markdown files of this evaluation, `<words>-<start time>.{json,md}` in `--out`,
    checked before any episode runs: the folders can be written, no earlier result, nor an earlier
    recording of the same episodes in `--record` (`recordings`: their stems), is overwritten unless `--force`."""
    from wisemove_sumo.recording.format import FCD_SUFFIX, SIDECAR_SUFFIX, with_suffix

    check_folder(args.out, "--out")
    check_folder(args.record, "--record")
    name = "-".join([*words, datetime.now().strftime("%Y%m%d-%H%M%S")])
    paths = (args.out / f"{name}.json", args.out / f"{name}.md")
    check_new_files(paths, args.force, "choose another --out")
    if args.record is not None:
        files = (with_suffix(stem, suffix) for stem in recordings for suffix in (SIDECAR_SUFFIX, FCD_SUFFIX))
        check_new_files(files, args.force, "choose another --record")
    return paths


def shield_words(kind: str | None) -> list[str]:
    """The result file name's word for the shield of `kind`: `shield` for ours, else the kind's name;
    none unshielded. Fails here, before any episode, if the kind's extra is missing."""
    check_available(kind)
    return [] if kind is None else ["shield" if kind == OURS else kind]


def _interval(r: dict[str, Any]) -> str:
    return f"{r['rate']:.1f} [{r['low']:.1f}, {r['high']:.1f}]"


def _number(value: float | None, digits: int = 2) -> str:
    return "-" if value is None else f"{value:.{digits}f}"


def metrics_markdown(m: dict[str, Any]) -> str:
    """The episodes' metrics summary (`metrics.summarize`) as a short markdown table."""
    ttc, goal, collisions = m["min_ttc"], m["time_to_goal"], m["collisions"]
    rows = [
        f"| time to the goal [s] | {_number(goal['mean'])} | p50 {_number(goal['p50'])}, p90 {_number(goal['p90'])} "
        f"(of {goal['n']} successes) |",
        f"| minimum time to collision [s] | {_number(ttc['mean'])} | p5 {_number(ttc['p5'])}, min "
        f"{_number(ttc['min'])}; below 1 s: {ttc['below_1s']}, below 2 s: {ttc['below_2s']}, never on a "
        f"collision course: {ttc['none']} |",
    ]
    for key, name in (
        ("max_decel", "largest deceleration [m/s^2]"),
        ("max_abs_jerk", "largest abs(jerk) [m/s^3]"),
        ("option_switches", "option switches"),
    ):
        v = m[key]
        rows.append(
            f"| {name} | {_number(v['mean'])} | p50 {_number(v['p50'])}, p95 {_number(v['p95'])}, max "
            f"{_number(v['max'])} |"
        )
    reasons = ", ".join(f"{k} {v}" for k, v in collisions["by_reason"].items()) or "none"
    rows.append(
        f"| collisions by fault (% of episodes) | {collisions['total']} | ego {_interval(collisions['ego_at_fault'])}, "
        f"other {_interval(collisions['other_at_fault'])}; {reasons} |"
    )
    violations = m.get("violations")
    if violations is not None:  # the ego's broke a rule by its own move, the other's is phi2's others' part
        causes = ", ".join(f"{k} {v}" for k, v in violations["by_reason"].items()) or "none"
        rows.append(
            f"| violations by who broke the rule (% of episodes) | {violations['total']} | ego "
            f"{_interval(violations['ego_at_fault'])}, other {_interval(violations['other_at_fault'])}; {causes} |"
        )
    return "| metric | mean | distribution |\n|---|---|---|\n" + "\n".join(rows) + "\n"


def full_markdown(summary: dict[str, Any]) -> str:
    """The full-task report: outcome percentages over trials (and pooled with Wilson 95 % intervals),
    failures by rule and option, the episodes' metrics."""
    intervals = summary.get("intervals", {})
    rows = "\n".join(
        f"| {k} | {v['mean']:.1f} ({v['std']:.1f}) | {_interval(intervals[k]) if k in intervals else '-'} |"
        for k, v in summary["result"].items()
    )
    causes: Counter[str] = Counter()
    for trial in summary["trials"]:
        causes.update(trial["causes"])
    failures = "\n".join(f"- {k}: {v}" for k, v in causes.most_common()) or "- none"
    p = summary["provenance"]
    return (
        f"# Full task, mode {summary['mode']}: {summary['trials_count']} trial(s) x {summary['episodes']} episodes\n\n"
        f"Graph: `{summary['graph']}`; scenario: {summary.get('scenario') or 'paper'}\n\n"
        "| outcome | % mean (std) over trials | % of all episodes [Wilson 95 %] |\n|---|---|---|\n"
        f"{rows}\n\nFailures (outcome:rule@option running):\n{failures}\n\n"
        + (
            f"Episode metrics (see `wisemove_sumo.metrics`):\n\n{metrics_markdown(summary['metrics'])}\n"
            if "metrics" in summary
            else ""
        )
        + f"Made by {made_by(p)}.\n"
    )


def run_full(args: argparse.Namespace) -> int:
    """`evaluate full`: trials of the whole task in worker processes."""
    from wisemove_sumo.cli.progress import OutcomeBar
    from wisemove_sumo.evaluation import (
        aggregate_trials,
        full_recording,
        shield_totals,
        summarize_episodes,
        summarize_trial,
    )
    from wisemove_sumo.execution import evaluate_full, make_executor
    from wisemove_sumo.hierarchy import load_graph
    from wisemove_sumo.world.scenarios import load_scenario

    graph = load_graph(args.graph)  # fail fast, before any worker starts
    scenario = load_scenario(args.scenario).name if args.scenario else None
    mode = args.mode or graph.mode
    mcts = graph.mcts_settings(args.simulations) or None
    seeds = [[args.seed + t * args.episodes + i for i in range(args.episodes)] for t in range(args.trials)]
    kind = args.shield or graph.shield_kind
    recordings = [full_recording(args.record, s) for trial in seeds for s in trial] if args.record else []
    json_file, md_file = report_paths(
        args, recordings, "full", scenario or "paper", Path(args.graph).stem, mode, *shield_words(kind)
    )
    executor = make_executor(args.workers, args.ray, connect_timeout=args.ray_timeout)
    with OutcomeBar(f"full {mode}", args.trials * args.episodes, enabled=args.progress) as bar:
        trials = evaluate_full(
            str(args.graph),
            mode,
            seeds,
            executor,
            mcts,
            str(args.record) if args.record else None,
            lambda done: bar.write(f"trial {done}/{args.trials} done", file=sys.stderr),
            lambda _trial, outcome: bar.add(outcome),
            args.scenario,
            shield=args.shield,
        )
    execution = {"executor": executor.describe(), **executor.stats.as_dict()}
    retried = f", {len(execution['retried'])} retried" if execution["retried"] else ""
    print(
        f"{execution['executor']}: {execution['calls']} chunk(s) on {execution['worker_processes']} process(es), "
        f"peak RSS per worker max {execution['peak_rss_mb_max']} MB{retried}",
        file=sys.stderr,
    )
    summaries = [summarize_trial(t) for t in trials]
    every = [e for t in trials for e in t]
    summary = {
        "mode": mode,
        "graph": str(args.graph),
        "shield": kind or False,
        **shield_totals(every),
        "scenario": scenario,
        "episodes": args.episodes,
        "trials_count": args.trials,
        "result": aggregate_trials(summaries),
        **summarize_episodes(every),
        "trials": summaries,
        "episodes_detail": every,
        "execution": execution,
        "provenance": stamp(),
    }
    write_json(json_file, summary)
    write_atomic(md_file, full_markdown(summary))
    std = {k: v["std"] for k, v in summary["result"].items()} if args.trials > 1 else None
    over = f", {args.trials} trials x {args.episodes} episodes (std over the trials)" if args.trials > 1 else ""
    print(f"full task, mode {mode}{over}: {outcome_line(summary['intervals'], std)}  ({json_file})")
    if args.json:
        shield_keys = {k: v for k, v in summary.items() if k.startswith("shield") and kind}
        line = {"mode": mode, **summary["result"], "intervals": summary["intervals"], **shield_keys}
        print(json.dumps(line, sort_keys=True))
    return 0


def option_markdown(summary: dict[str, Any]) -> str:
    """The option report: outcome counts and failures by cause."""
    e = summary["evaluation"]
    intervals = e.get("intervals", {})
    rows = "\n".join(
        f"| {k} | {e[k]} | {_interval(intervals[k]) if k in intervals else '-'} |"
        for k in ("success", "violation", "collision", "off_road", "timeout")
    )
    causes = "\n".join(f"- {k}: {v}" for k, v in e["causes"].items()) or "- none"
    p = summary["provenance"]
    return (
        f"# {e['option']} on {e['episodes']} test episodes (seeds {e['seed']}...)\n\n"
        f"Controller: `{summary['controller']}`; scenario: {summary.get('scenario') or 'paper'}\n\n"
        f"| outcome | episodes | % [Wilson 95 %] |\n|---|---|---|\n{rows}\n\n"
        f"Failures by cause:\n{causes}\n\n"
        + (
            f"Episode metrics (see `wisemove_sumo.metrics`):\n\n{metrics_markdown(e['metrics'])}\n"
            if e.get("metrics")
            else ""
        )
        + f"Made by {made_by(p)}.\n"
    )


def run_option(args: argparse.Namespace) -> int:
    """`evaluate option`: one option's controller on its own initial states."""
    from wisemove_sumo.backends import PROGRAMMED_POLICY, controller_for
    from wisemove_sumo.cli.progress import OutcomeBar
    from wisemove_sumo.evaluation import evaluate_option, option_recording
    from wisemove_sumo.options.option_env import OptionEnv
    from wisemove_sumo.world.scenarios import load_scenario

    controller = controller_for(args.option, PROGRAMMED_POLICY if args.programmed else args.model)
    scenario = load_scenario(args.scenario) if args.scenario else None
    seeds = range(args.seed, args.seed + args.episodes)
    recordings = [option_recording(args.record, args.option, s) for s in seeds] if args.record else []
    json_file, md_file = report_paths(
        args,
        recordings,
        "option",
        args.option,
        scenario.name if scenario else "paper",
        "programmed" if args.programmed else Path(args.model).stem,
        *shield_words(args.shield),
    )
    env = OptionEnv(
        option=args.option, additional_ltl=args.additional_ltl, config=scenario.config if scenario else None
    )
    try:
        with OutcomeBar(args.option, args.episodes, enabled=args.progress) as bar:
            result = evaluate_option(
                env, controller, args.episodes, args.seed, args.record, on_episode=bar.add, shield=args.shield or False
            )
    finally:
        env.close()
    summary = {
        "evaluation": result.as_dict(),
        "controller": "programmed" if args.programmed else str(args.model),
        "scenario": scenario.name if scenario else None,
        "provenance": stamp(),
    }
    write_json(json_file, summary)
    write_atomic(md_file, option_markdown(summary))
    print(f"{result.option}: {outcome_line(result.intervals)}  ({json_file})")
    if args.json:
        print(json.dumps(result.as_dict(), sort_keys=True))
    return 0
