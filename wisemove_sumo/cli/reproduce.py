"""`wisemove-sumo reproduce`: the paper's experiments (its section 4) into results/ (JSON + markdown,
with the command and commit).

    wisemove-sumo reproduce table2 [--trials N] [--steps 100000] [--algo ddpg|td3|sac]
    wisemove-sumo reproduce table3 --no-mcts [--trials N] [--steps 200000]
    wisemove-sumo reproduce table3 --mcts [--trials N] [--simulations 100]
    wisemove-sumo reproduce table3 --manual [--trials N]

Table 2 trains every option with and without its additional LTL properties, `--trials` times
(seed = trial), and counts successes in 100 test episodes. Table 3 without MCTS retrains the
high-level DQN per trial on the shipped options (then 100 test episodes); with MCTS it plans on
the shipped high-level policy; the manual row is the options graph's own rules. Every training or
trial is kept under `--runs` (default runs/), so a rerun only does what is missing and trials can
be added later up to the paper's 10.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from wisemove_sumo.cli.arguments import positive_int
from wisemove_sumo.options import OPTIONS
from wisemove_sumo.resources import DEFAULT_GRAPH
from wisemove_sumo.training import ALGO_HELP, LOW_LEVEL_ALGORITHMS


def add_parser(commands: argparse._SubParsersAction) -> None:
    """Adds `reproduce table2` and `reproduce table3` to the CLI."""
    parser = commands.add_parser(
        "reproduce",
        help="reproduce the paper's Tables 2 and 3 into results/",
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
    row = t3.add_mutually_exclusive_group(required=True)
    row.add_argument("--no-mcts", dest="row", action="store_const", const="without MCTS")
    row.add_argument("--mcts", dest="row", action="store_const", const="with MCTS")
    row.add_argument("--manual", dest="row", action="store_const", const="manual")
    t3.add_argument("--trials", type=positive_int, default=3, help="trials of 100 episodes (paper: 10)")
    t3.add_argument("--episodes", type=positive_int, default=100, help="test episodes per trial")
    t3.add_argument(
        "--steps", type=positive_int, default=200_000, help="high-level decisions per retraining (--no-mcts)"
    )
    t3.add_argument("--simulations", type=positive_int, default=100, help="MCTS simulations per decision (--mcts)")
    t3.add_argument("--graph", default=str(DEFAULT_GRAPH), help="the shipped options graph")
    t3.add_argument("--workers", type=positive_int, default=2)
    for table in (t2, t3):
        table.add_argument("--runs", type=Path, default=Path("runs"), help="where the run folders live")
        table.add_argument("--results", type=Path, default=Path("results"), help="where the tables go")
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Reproduces the table `args.table` names."""
    return table3(args) if args.table == "table3" else table2(args)


def table2(args: argparse.Namespace) -> int:
    """Trains Table 2's missing cells, then writes the table from every finished one."""
    from wisemove_sumo.experiments.table2 import aggregate, cells, train_cells, write_table2

    todo = (
        []
        if args.report_only
        else [c for c in cells(args.trials, args.steps, args.runs, args.options, args.algo) if not c.done]
    )
    print(f"table2: {len(todo)} trainings to run ({args.workers} at a time); finished cells are kept")

    def report(n: int, cell, code: int) -> None:
        status = "ok" if code == 0 else f"FAILED (exit {code}, see {cell.run_dir / 'train.log'})"
        print(f"[{n}/{len(todo)}] {cell.label}: {status}", flush=True)

    failed = train_cells(todo, args.workers, report)
    table = aggregate(cells(args.trials, args.steps, args.runs, args.options, args.algo))
    json_path, md_path = write_table2(table, args.results)
    print(f"wrote {json_path} and {md_path}")
    print(json.dumps(table["cells"], indent=2))
    return 1 if failed else 0


def table3(args: argparse.Namespace) -> int:
    """One row of Table 3; trials already done (their JSON under --runs) are kept."""
    from wisemove_sumo.experiments.table3 import RowRun, run_row

    row = RowRun(args.row, args.graph, args.trials, args.episodes, args.steps, args.simulations)

    def report(k: int, code: int) -> None:
        print(f"trial {k}: {'ok' if code == 0 else f'FAILED (exit {code})'}", flush=True)

    print(f"table3 {args.row}: trials {args.trials}; finished trials are kept", flush=True)
    done, written = run_row(row, args.runs, args.results, args.workers, report)
    if written is None:
        return 1
    print(f"wrote {written[0]} and {written[1]}")
    return 0 if done == args.trials else 1
