"""`wisemove-sumo reproduce`: the paper's experiments (its section 4) into results/ (JSON + markdown
with the command and commit, and a PNG chart of ours beside the paper's).

    wisemove-sumo reproduce table2 [--trials N] [--steps 100000] [--algo ddpg|td3|sac]
    wisemove-sumo reproduce table3 --no-mcts [--trials N] [--steps 200000]
    wisemove-sumo reproduce table3 --mcts [--trials N] [--simulations 100]
    wisemove-sumo reproduce table3 --manual [--trials N]
    wisemove-sumo reproduce table3 --manual|--no-mcts|--mcts --shield   (the row '<row> + shield')
    wisemove-sumo reproduce table2|table3 --report-only
    wisemove-sumo reproduce table2|table3 ... --scenario NAME|PATH   (train and test in a scenario's world)
    wisemove-sumo reproduce stress [--scenarios paper dense ...] [--rows manual dqn dqn-mcts dqn-shield ...]
                                   [--episodes 500] [--mcts-episodes 200] [--workers 2]
    wisemove-sumo reproduce table2|table3|stress ... --ray auto|local|HOST:PORT   (on a Ray cluster)
    wisemove-sumo reproduce ceiling [--scenarios two-way-stop-dense] [--seeds 6000000 12000000]
    wisemove-sumo reproduce stress --rows dqn-shield --update   (rerun one row, keep the table's other cells)
    wisemove-sumo reproduce stress --rows dqn-rss suite-dqn-rss --name stress-rss   (RSS in a table of its own)
    wisemove-sumo reproduce shields   (results/shields.{json,md}: stress's shield rows against stress-rss)
    wisemove-sumo reproduce junctions [--rows manual general-manual general-dqn-shield ...]
                                      [--per-cell 4] [--episodes 10] [--sample-seed 0] [--workers 2]   (city junctions)

Table 2 trains every option with and without its additional LTL properties, `--trials` times
(seed = trial), and counts successes in 100 test episodes. Table 3 without MCTS retrains the
high-level DQN per trial on the shipped options (then 100 test episodes); with MCTS it plans on
the shipped high-level policy; the manual row is the options graph's own rules. Every training or
trial is kept under `--runs` (default runs/), so a rerun only does what is missing and trials can
be added later up to the paper's 10. `--report-only` rewrites a table from what is finished and runs
nothing; with no finished run under `--runs` (a fresh clone), it rewrites the markdown and PNG from
the table's JSON in `--results`. The stress table runs the manual rules, the DQN and MCTS on it
(100 simulations) on every scenario of the suite, on held-out seeds from 6,000,000, and writes
results/stress.{json,md,png} (rates with Wilson 95 % intervals, collisions by fault); its episodes
are kept in chunks under runs/stress/<row>/<scenario>/, so a rerun only runs what is missing, and
`--report-only` with none of them redraws the markdown and PNG from results/stress.json.
`ceiling` measures, per two-way stop scenario and seed range, the episodes in which a gap on the
priority road comes in time at all (results/ceiling.{json,md}): a ceiling for every controller
that keeps the gap rule. A progress bar on stderr shows the trainings or test episodes done and
how they ended (`--no-progress` hides it). `junctions` runs the rows on a seeded sample of
movements of real junctions of SUMO's OpenStreetMap city networks, per junction type and turn
(results/junctions.{json,md,png}; chunks under runs/junctions/, resumable like the stress table).
`--ray` sends each training, trial or chunk to a Ray cluster as a task of one CPU (retried when
its worker dies); results and run folders come back to this machine, into the same folders (docs/cluster.md).
"""

from __future__ import annotations

import argparse
import contextlib
import json
import sys
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import TYPE_CHECKING

from wisemove_sumo.cli.arguments import (
    add_dataclass_arguments,
    count_or_none,
    from_arguments,
    positive_int,
    seed_number,
)
from wisemove_sumo.cli.outputs import check_folder
from wisemove_sumo.errors import ConfigError
from wisemove_sumo.execution import add_executor_arguments, make_executor
from wisemove_sumo.experiments.junctions import ROWS as JUNCTION_ROWS
from wisemove_sumo.experiments.junctions import JunctionSetup
from wisemove_sumo.experiments.stress import ROWS as STRESS_ROWS
from wisemove_sumo.experiments.stress import StressSetup
from wisemove_sumo.experiments.table3 import RowRun
from wisemove_sumo.options import OPTIONS
from wisemove_sumo.training import ALGO_HELP, LOW_LEVEL_ALGORITHMS

if TYPE_CHECKING:
    from wisemove_sumo.execution.reporting import ProgressEvent
    from wisemove_sumo.experiments.stress import Task


def add_parser(commands: argparse._SubParsersAction) -> None:
    """Adds `reproduce table2|table3|stress|ceiling|shields|junctions` to the CLI."""
    parser = commands.add_parser(
        "reproduce",
        help="reproduce the paper's Tables 2 and 3 (and the stress table) into results/",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    tables = parser.add_subparsers(dest="table", required=True)
    t2 = tables.add_parser("table2", help="low-level policies with and without additional LTL (paper, Table 2)")
    t2.add_argument("--trials", type=positive_int, default=3, help="independent trainings per cell (paper: 10)")
    t2.add_argument("--steps", type=positive_int, default=100_000, help="training steps per trial (paper: 100000)")
    t2.add_argument("--workers", type=positive_int, default=2, help="trainings run at once, one process each")
    t2.add_argument("--options", nargs="+", choices=list(OPTIONS), help="a subset of the options (default: all five)")
    t2.add_argument(
        "--algo",
        choices=LOW_LEVEL_ALGORITHMS,
        default="ddpg",
        help=ALGO_HELP + "; other than ddpg writes results/table2-<algo>.*",
    )
    t2.add_argument("--report-only", action="store_true", help="write the table from the finished cells, train nothing")
    t3 = tables.add_parser("table3", help="the full task without and with MCTS (paper, Table 3)")
    row = t3.add_mutually_exclusive_group()
    row.add_argument("--no-mcts", dest="row", action="store_const", const="without MCTS")
    row.add_argument("--mcts", dest="row", action="store_const", const="with MCTS")
    row.add_argument("--manual", dest="row", action="store_const", const="manual")
    add_dataclass_arguments(t3, RowRun, skip=("row",))
    t3.add_argument("--workers", type=positive_int, default=2, help="trials run at once, one process each")
    t3.add_argument(
        "--report-only",
        action="store_true",
        help="rewrite results/table3.{md,png} from results/table3.json, run nothing (no row flag needed)",
    )
    t2.add_argument(
        "--scenario",
        nargs="+",
        metavar="NAME|PATH",
        help="train and test in this scenario's world (default: paper), or in a mix of several (`suite`: all); "
        "its runs and table are kept apart; a packaged name (`wisemove-sumo scenarios`) or a scenario file "
        "(its fields: `wisemove-sumo scenarios --fields`)",
    )
    st = tables.add_parser("stress", help="manual rules, DQN and MCTS on every scenario of the suite")
    st.add_argument("--scenarios", nargs="+", metavar="NAME|PATH", help="the columns (default: every scenario file)")
    st.add_argument(
        "--rows", nargs="+", choices=list(STRESS_ROWS), help="default: all (each without and with the shield)"
    )
    add_dataclass_arguments(st, StressSetup)
    st.add_argument("--workers", type=positive_int, default=2, help="chunks run at once, one process each")
    st.add_argument(
        "--name",
        default="stress",
        help="the table's files in --results, <name>.{json,md,png} (default stress; the RSS rows' table is "
        "stress-rss, which `reproduce shields` compares with the shield rows of stress)",
    )
    st.add_argument(
        "--report-only",
        action="store_true",
        help="write the table from the finished chunks, run nothing (cells short of episodes are listed as "
        "incomplete); with no finished chunk, rewrite results/stress.{md,png} from results/stress.json",
    )
    st.add_argument(
        "--update",
        action="store_true",
        help="keep the cells of results/<name>.json that this run does not make (each says which run made "
        "it); without it the table holds only the rows and scenarios asked for",
    )
    ce = tables.add_parser(
        "ceiling", help="the gap rule's ceiling at the two-way stop: in how many episodes a gap comes in time at all"
    )
    ce.add_argument(
        "--scenarios", nargs="+", metavar="NAME|PATH", help="default: every scenario file with a priority road"
    )
    ce.add_argument(
        "--seeds",
        nargs="+",
        type=seed_number,
        metavar="FIRST",
        help="the first seed of each range (default: the stress table's, its rows without and with the shield)",
    )
    ce.add_argument("--episodes", type=positive_int, default=500, help="episodes of each range")
    ju = tables.add_parser(
        "junctions", help="the full task at a seeded sample of real junctions of SUMO's city networks"
    )
    ju.add_argument("--rows", nargs="+", choices=list(JUNCTION_ROWS), help="default: all")
    ju.add_argument(
        "--networks",
        nargs="+",
        type=Path,
        metavar="NET",
        help="sample these networks' junctions instead of the city networks (e.g. generated ones)",
    )
    add_dataclass_arguments(ju, JunctionSetup)
    ju.add_argument("--workers", type=positive_int, default=2, help="chunks run at once, one process each")
    ju.add_argument(
        "--report-only",
        action="store_true",
        help="write the table from the finished chunks, run nothing (movements short of episodes are listed)",
    )
    for table in (t2, t3, st, ju):
        add_executor_arguments(table)
        table.add_argument("--runs", type=Path, default=Path("runs"), help="where the run folders live")
    sh = tables.add_parser(
        "shields",
        help="our shield beside RSS: the stress table's shield rows against its RSS rows (stress-rss), "
        "read from --results, and what a shielded step costs (timed here)",
    )
    for table in (t2, t3, st, ce, ju):
        table.add_argument("--results", type=Path, default=Path("results"), help="where the tables go")
        table.add_argument("--no-progress", dest="progress", action="store_false", help="no progress bar on stderr")
    sh.add_argument("--results", type=Path, default=Path("results"), help="where both tables are, and this goes")
    sh.add_argument(
        "--bench-episodes",
        type=count_or_none,
        default=20,
        help="episodes per part of the step-cost benchmark (bench shield --kind rss); 0: leave it out",
    )
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Reproduces the table `args.table` names (its output folders checked before anything runs)."""
    check_folder(getattr(args, "runs", None), "--runs")
    check_folder(args.results, "--results")
    jobs = {
        "table2": table2,
        "table3": table3,
        "stress": stress,
        "ceiling": ceiling,
        "shields": shields,
        "junctions": junctions,
    }
    return jobs[args.table](args)


def shields(args: argparse.Namespace) -> int:
    """Writes results/shields.{json,md} from results/stress.json and results/stress-rss.json, with
    what a shielded step costs (`bench shield --kind rss`, run here unless --bench-episodes 0)."""
    from wisemove_sumo.benchmarks import shield as bench_shield
    from wisemove_sumo.experiments.shields import load_tables, write_shields

    load_tables(args.results)  # both tables there, before the benchmark runs
    cost = None
    if args.bench_episodes:
        bench = argparse.Namespace(episodes=args.bench_episodes, scenario="mixed", seed=2_000_000, kind="rss")
        print(f"timing the shields: {bench.episodes} episodes per part ...", file=sys.stderr)
        command = f"wisemove-sumo bench shield --kind rss --episodes {bench.episodes} --scenario mixed"
        cost = {**bench_shield.run(bench), "command": command, "scenario": bench.scenario, "episodes": bench.episodes}
    print(f"wrote {', '.join(map(str, write_shields(args.results, cost)))}")
    return 0


def ceiling(args: argparse.Namespace) -> int:
    """Probes every episode of the ranges for a gap in time, then writes results/ceiling.{json,md}."""
    from wisemove_sumo.cli.progress import OutcomeBar
    from wisemove_sumo.experiments.ceiling import has_priority_road, run_ceilings, two_way_stop, write_ceilings
    from wisemove_sumo.experiments.stress import HELD_OUT_SEED, SHIELD_HELD_OUT_SEED, suite_scenarios
    from wisemove_sumo.world.scenarios import load_scenario

    if args.scenarios:
        for scenario in args.scenarios:  # every one checked before anything runs
            two_way_stop(scenario)
    scenarios = args.scenarios or [s for s in suite_scenarios() if has_priority_road(load_scenario(s).config)]
    seeds = args.seeds or [HELD_OUT_SEED, SHIELD_HELD_OUT_SEED]
    total = len(scenarios) * len(seeds) * args.episodes
    with OutcomeBar("ceiling", total, enabled=args.progress, order=("gap", "no gap")) as bar:
        table = run_ceilings(scenarios, seeds, args.episodes, lambda p: bar.add("gap" if p["feasible"] else "no gap"))
    written = write_ceilings(table, args.results)
    for cell in table["cells"]:
        r = cell["ceiling"]
        shown = f"{r['rate']:.1f} % [{r['low']:.1f}, {r['high']:.1f}]"
        print(f"{cell['scenario']}, seeds {cell['seeds'][0]:,}-{cell['seeds'][1]:,}: ceiling {shown}")
    print(f"wrote {', '.join(map(str, written))}")
    return 0


@contextlib.contextmanager
def chunk_progress(name: str, total: int, enabled: bool) -> Iterator[tuple[Callable, Callable]]:
    """A progress bar over a chunked table's episodes, and the two callbacks its run feeds it with:
    each episode's outcome (a worker's progress event) and each chunk's end (a line above the bar)."""
    from wisemove_sumo.cli.progress import OutcomeBar

    with OutcomeBar(name, total, enabled=enabled) as bar:

        def on_event(event: ProgressEvent) -> None:
            if event[1] == "episode":
                bar.add(event[2])

        def on_chunk_done(task: Task) -> None:
            bar.write(f"{task.row}/{task.scenario}: seeds {task.seeds[0]}-{task.seeds[-1]} done", sys.stderr)

        yield on_event, on_chunk_done


def junctions(args: argparse.Namespace) -> int:
    """Draws the sample, runs its movements' missing chunks, then writes results/junctions.{json,md,png}."""
    from wisemove_sumo.experiments.junctions import ROWS, collect, plan, run_junctions, write_table

    rows = args.rows or list(ROWS)
    setup = from_arguments(JunctionSetup, args)
    planned = plan(rows, setup, args.runs, args.networks)
    if args.report_only:
        written = write_table(collect(rows, setup, args.runs, planned), args.results)
        print(f"junctions: 0 episodes to run (--report-only); wrote {', '.join(map(str, written))}")
        return 0
    total = sum(len(job.task.seeds) for job in planned.tasks)
    print(
        f"junctions: {len(rows)} rows x {len(planned.mappings)} movements ({len(planned.refused)} drawn ones "
        f"refused), {total} episodes to run; finished ones are kept"
    )
    with chunk_progress("junctions", total, args.progress and bool(planned.tasks)) as (on_event, on_chunk_done):
        _, written = run_junctions(
            rows,
            setup,
            args.runs,
            args.results,
            args.workers,
            on_event,
            on_chunk_done,
            make_executor(args.workers, args.ray, connect_timeout=args.ray_timeout) if planned.tasks else None,
            planned,
        )
    print(f"wrote {', '.join(map(str, written))}")
    return 0


def stress(args: argparse.Namespace) -> int:
    """Runs the stress table's missing chunks, then writes results/stress.{json,md,png}."""
    from wisemove_sumo.experiments.stress import (
        ROWS,
        collect,
        finish_table,
        load,
        plan,
        run_stress,
        suite_scenarios,
        write_report,
        write_stress,
    )
    from wisemove_sumo.hierarchy import load_graph

    load_graph(args.graph)  # fail fast on a bad graph
    rows = args.rows or list(ROWS)
    scenarios = args.scenarios or list(suite_scenarios())
    setup = from_arguments(StressSetup, args)
    if args.report_only:
        table = collect(rows, scenarios, setup, args.runs)
        if not any(table["rows"].values()) and (args.results / f"{args.name}.json").exists():  # a fresh clone
            md_path, png_path = write_report(load(args.results, args.name), args.results, args.name)
            print(f"no finished chunk under {args.runs}; rewrote {md_path} and {png_path} from its JSON")
            return 0
        written = write_stress(finish_table(table, args.results, args.name, args.update), args.results, args.name)
        print(f"stress: 0 episodes to run (--report-only); wrote {', '.join(map(str, written))}")
        return 0
    todo = plan(rows, scenarios, setup, args.runs)
    total = sum(len(t.seeds) for t in todo)
    print(f"stress: {len(rows)} rows x {len(scenarios)} scenarios, {total} episodes to run; finished ones are kept")
    with chunk_progress("stress", total, args.progress and bool(todo)) as (on_event, on_chunk_done):
        _, written = run_stress(
            rows,
            scenarios,
            setup,
            args.runs,
            args.results,
            args.workers,
            on_event,
            on_chunk_done,
            make_executor(args.workers, args.ray, connect_timeout=args.ray_timeout) if todo else None,
            args.name,
            args.update,
        )
    print(f"wrote {', '.join(map(str, written))}")
    return 0


def table2(args: argparse.Namespace) -> int:
    """Trains Table 2's missing cells, then writes the table from every finished one."""
    from wisemove_sumo.cli.progress import OutcomeBar
    from wisemove_sumo.experiments.table2 import (
        CellRun,
        aggregate,
        cells,
        columns,
        has_cells,
        keep_other_columns,
        load,
        train_cells,
        write_report,
        write_table2,
    )

    scenario = tuple(args.scenario) if args.scenario else None  # several: a mix (`suite`: all of them)
    todo = (
        []
        if args.report_only
        else [c for c in cells(args.trials, args.steps, args.runs, args.options, args.algo, scenario) if not c.done]
    )
    where = f"on Ray ({args.ray})" if args.ray else f"{args.workers} at a time"
    print(f"table2: {len(todo)} trainings to run ({where}); finished cells are kept", flush=True)
    successes: list[int] = []
    with OutcomeBar("table2", len(todo), "trainings", args.progress and bool(todo), ("ok", "failed")) as bar:

        def report(n: int, cell: CellRun, code: int) -> None:
            summary = cell.summary() if code == 0 else None
            if summary is None:
                status = f"FAILED (exit {code}, see {cell.run_dir / 'train.log'})"
            else:
                successes.append(summary["evaluation"]["success"])
                status = f"ok, {successes[-1]}/100 successes"
            bar.write(f"[{n}/{len(todo)}] {cell.label}: {status}")
            bar.note = f"successes so far: mean {sum(successes) / len(successes):.1f}/100" if successes else ""
            bar.add("ok" if summary is not None else "failed")

        failed = train_cells(
            todo,
            args.workers,
            report,
            make_executor(args.workers, args.ray, connect_timeout=args.ray_timeout) if todo else None,
        )
    table = aggregate(cells(args.trials, args.steps, args.runs, args.options, args.algo, scenario))
    written = load(args.results, args.algo, scenario)
    if not has_cells(table) and written is not None:  # no run folders (a fresh clone): keep the finished table
        md_path, png_path = write_report(written, args.results)
        print(f"no finished training under {args.runs}; rewrote {md_path} and {png_path} from its JSON")
        return 1 if failed else 0
    made = args.options or columns(table)
    if written is not None and (args.options or set(columns(written)) - set(made)):
        table = keep_other_columns(table, written, made)  # a subset of the columns: the others stay as they were
    json_path, md_path, png_path = write_table2(table, args.results)
    print(f"wrote {json_path}, {md_path} and {png_path}")
    print(json.dumps(table["cells"], indent=2))
    return 1 if failed else 0


def table3(args: argparse.Namespace) -> int:
    """One row of Table 3; trials already done (their JSON under --runs) are kept."""
    from wisemove_sumo.cli.progress import OutcomeBar
    from wisemove_sumo.experiments.table3 import file_stem, load, missing_trials, run_row, write_report

    if args.report_only:
        table = load(args.results, args.scenario)
        if not table["rows"]:
            raise ConfigError(
                f"{args.results / (file_stem(args.scenario) + '.json')} has no rows to report; run a row first."
            )
        md_path, png_path = write_report(table, args.results)
        print(f"wrote {md_path} and {png_path}")
        return 0
    if args.row is None:
        raise ConfigError("table3 needs one of --no-mcts, --mcts, --manual (or --report-only).")
    row = from_arguments(RowRun, args)
    todo = missing_trials(row, args.runs)
    print(f"table3 {row.name}: trials {args.trials}, {len(todo)} to run; finished trials are kept", flush=True)
    training: set[int] = set()
    with OutcomeBar(f"table3 {row.name}", len(todo) * args.episodes, enabled=args.progress and bool(todo)) as bar:

        def report(k: int, code: int) -> None:
            bar.write(f"trial {k}: {'ok' if code == 0 else f'FAILED (exit {code})'}")

        def on_event(event: ProgressEvent) -> None:
            trial, kind, value = event
            if kind == "episode":
                bar.add(value)
                return
            (training.add if value == "training" else training.discard)(trial)  # events come from one thread
            shown = ", ".join(map(str, sorted(training)))
            bar.set_note(f"retraining the DQN of trial {shown}" if training else "")

        executor = make_executor(args.workers, args.ray, connect_timeout=args.ray_timeout) if todo else None
        done, written = run_row(row, args.runs, args.results, args.workers, report, on_event, executor)
    if written is None:
        print("table3: no finished trial to record", file=sys.stderr)
        return 1
    print(f"wrote {', '.join(map(str, written))}")
    return 0 if done == args.trials else 1
