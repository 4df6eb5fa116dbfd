"""Reproduce the paper's experiments (its section 4) into results/ (JSON + markdown, with command and commit).

    python scripts/reproduce.py table2 [--trials N] [--steps 100000] [--algo ddpg|td3|sac]
    python scripts/reproduce.py table3 --no-mcts [--trials N] [--steps 200000]
    python scripts/reproduce.py table3 --mcts [--trials N] [--simulations 100]
    python scripts/reproduce.py table3 --manual [--trials N]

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
import multiprocessing
import subprocess
import sys
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor, as_completed
from pathlib import Path

from wisemove_sumo.experiments.table2 import CellRun, aggregate, cells, write_table2
from wisemove_sumo.options.high_level_env import DEFAULT_GRAPH
from wisemove_sumo.provenance import write_json
from wisemove_sumo.training import LOW_LEVEL_ALGORITHMS


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="table", required=True)
    t2 = sub.add_parser("table2", help="low-level policies with and without additional LTL (paper, Table 2)")
    t2.add_argument("--trials", type=int, default=3, help="independent trainings per cell (paper: 10)")
    t2.add_argument("--steps", type=int, default=100_000, help="training steps per trial (paper: 100000)")
    t2.add_argument("--workers", type=int, default=2, help="trainings run at once, one process each")
    t2.add_argument("--runs", type=Path, default=Path("runs"), help="where the run folders live")
    t2.add_argument("--results", type=Path, default=Path("results"), help="where table2.{json,md} go")
    t2.add_argument("--options", nargs="+", help="a subset of the options (default: all five)")
    t2.add_argument("--algo", choices=LOW_LEVEL_ALGORITHMS, default="ddpg",
                    help="training algorithm (default ddpg, the paper's); others write results/table2-<algo>.*")
    t2.add_argument("--report-only", action="store_true", help="write the table from the finished cells, train nothing")
    t3 = sub.add_parser("table3", help="the full task without and with MCTS (paper, Table 3)")
    row = t3.add_mutually_exclusive_group(required=True)
    row.add_argument("--no-mcts", dest="row", action="store_const", const="without MCTS")
    row.add_argument("--mcts", dest="row", action="store_const", const="with MCTS")
    row.add_argument("--manual", dest="row", action="store_const", const="manual")
    t3.add_argument("--trials", type=int, default=3, help="trials of 100 episodes (paper: 10)")
    t3.add_argument("--episodes", type=int, default=100, help="test episodes per trial")
    t3.add_argument("--steps", type=int, default=200_000, help="high-level decisions per retraining (--no-mcts)")
    t3.add_argument("--simulations", type=int, default=100, help="MCTS simulations per decision (--mcts)")
    t3.add_argument("--graph", default=DEFAULT_GRAPH, help="the shipped options graph")
    t3.add_argument("--workers", type=int, default=2)
    t3.add_argument("--runs", type=Path, default=Path("runs"))
    t3.add_argument("--results", type=Path, default=Path("results"))
    args = parser.parse_args(argv)
    if args.table == "table3":
        if min(args.trials, args.episodes, args.steps, args.simulations, args.workers) < 1:
            parser.error("--trials, --episodes, --steps, --simulations and --workers must be positive")
        return table3(args)
    if args.trials < 1 or args.steps < 1 or args.workers < 1:
        parser.error("--trials, --steps and --workers must be positive")
    todo = [] if args.report_only else [c for c in cells(args.trials, args.steps, args.runs, args.options, args.algo) if not c.done]
    print(f"table2: {len(todo)} trainings to run ({args.workers} at a time); finished cells are kept")

    def train(cell: CellRun) -> tuple[CellRun, int]:
        log = cell.run_dir / "train.log"
        log.parent.mkdir(parents=True, exist_ok=True)
        with open(log, "w") as out:
            code = subprocess.run([sys.executable, str(Path(__file__).with_name("train.py")), *cell.train_args()],
                                  stdout=out, stderr=subprocess.STDOUT).returncode
        return cell, code

    failed = []
    with ThreadPoolExecutor(args.workers) as pool:
        for n, future in enumerate(as_completed([pool.submit(train, c) for c in todo]), 1):
            cell, code = future.result()
            status = "ok" if code == 0 else f"FAILED (exit {code}, see {cell.run_dir / 'train.log'})"
            print(f"[{n}/{len(todo)}] {cell.label}: {status}", flush=True)
            if code != 0:
                failed.append(cell)
    table = aggregate(cells(args.trials, args.steps, args.runs, args.options, args.algo))
    json_path, md_path = write_table2(table, args.results)
    print(f"wrote {json_path} and {md_path}")
    print(json.dumps(table["cells"], indent=2))
    return 1 if failed else 0


def _table3_seeds(args, k: int) -> list[int]:
    return list(range(4_000_000 + k * args.episodes, 4_000_000 + (k + 1) * args.episodes))


def _table3_trial(args, folder: Path, k: int) -> int:
    """Runs trial k of a Table 3 row in this (worker) process and writes its JSON into `folder`."""
    from wisemove_sumo.evaluation import evaluate_full_trial, summarize_trial

    folder.mkdir(parents=True, exist_ok=True)
    if args.row == "without MCTS":  # retrain the high level with seed k (a complete, shippable run), then test it
        run_dir = folder / f"dqn-seed{k}-{args.steps}"
        with open(folder / f"dqn-seed{k}.log", "w") as out:
            code = subprocess.run([sys.executable, str(Path(__file__).with_name("train.py")), "high-level",
                                   "--steps", str(args.steps), "--seed", str(k), "--graph", args.graph,
                                   "--run-dir", str(run_dir), "--no-progress-bar"]
                                  + (["--resume"] if (run_dir / "config.json").exists() else []),
                                  stdout=out, stderr=subprocess.STDOUT).returncode
        if code != 0:
            return code
        episodes = evaluate_full_trial(args.graph, "rl", _table3_seeds(args, k), model=str(run_dir / "model.zip"))
    else:
        mode = "mcts" if args.row == "with MCTS" else "manual"
        episodes = evaluate_full_trial(args.graph, mode, _table3_seeds(args, k), {"simulations": args.simulations})
    write_json(folder / f"trial-{k}.json", {"summary": summarize_trial(episodes), "episodes": episodes})
    return 0


def table3(args) -> int:
    """One row of Table 3; trials already done (their JSON under --runs) are kept."""
    from wisemove_sumo.evaluation import aggregate_trials
    from wisemove_sumo.experiments.table3 import record_row, trials_folder
    from wisemove_sumo.options.graph import load_graph

    load_graph(args.graph)  # fail fast on a bad or unshipped graph
    folder = trials_folder(args.runs, args.row, args.graph, args.steps, args.simulations)  # once: workers share it
    todo = [k for k in range(args.trials) if not (folder / f"trial-{k}.json").exists()]
    print(f"table3 {args.row}: {len(todo)} trials to run; finished trials are kept", flush=True)
    with ProcessPoolExecutor(args.workers, mp_context=multiprocessing.get_context("forkserver")) as pool:
        for k, code in zip(todo, pool.map(_table3_trial, [args] * len(todo), [folder] * len(todo), todo)):
            print(f"trial {k}: {'ok' if code == 0 else f'FAILED (exit {code})'}", flush=True)
    done = [json.loads((folder / f"trial-{k}.json").read_text())["summary"] for k in range(args.trials)
            if (folder / f"trial-{k}.json").exists()]
    if not done:
        return 1
    setup = {"without MCTS": f"DQN retrained per trial for {args.steps} decisions",
             "with MCTS": f"shipped DQN, MCTS with {args.simulations} simulations per decision",
             "manual": "the options graph's manual rules"}[args.row]
    json_path, md_path = record_row(args.results, args.row, f"{setup}, {args.episodes} episodes per trial",
                                    done, aggregate_trials(done))
    print(f"wrote {json_path} and {md_path}")
    return 0 if len(done) == args.trials else 1


if __name__ == "__main__":
    sys.exit(main())
