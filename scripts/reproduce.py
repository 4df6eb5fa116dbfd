"""Reproduce the paper's experiments: `python scripts/reproduce.py table2 [--trials N] [--steps 100000]`.

Table 2 trains every option with and without its additional LTL properties, `--trials` times
(seed = trial), and counts successes in 100 test episodes. Each training is a run folder under
`--runs` (default runs/); cells already trained are kept, so trials can be added later up to the
paper's 10. Results go to results/table2.json and results/table2.md with the command and commit.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor, as_completed
from pathlib import Path

from wisemove_sumo.experiments.table2 import CellRun, aggregate, cells, write_table2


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
    args = parser.parse_args(argv)
    if args.trials < 1 or args.steps < 1 or args.workers < 1:
        parser.error("--trials, --steps and --workers must be positive")
    todo = [c for c in cells(args.trials, args.steps, args.runs, args.options) if not c.done]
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
    table = aggregate(cells(args.trials, args.steps, args.runs, args.options))
    json_path, md_path = write_table2(table, args.results)
    print(f"wrote {json_path} and {md_path}")
    print(json.dumps(table["cells"], indent=2))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
