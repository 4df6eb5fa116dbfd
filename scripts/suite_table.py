"""A graph on generated junctions: suite seeds FIRST-LAST, EPISODES episodes each, by junction type and turn.

    python scripts/suite_table.py general --seeds 2000-2059            # the held-out set of docs/options.md
    python scripts/suite_table.py general-manual --seeds 2000-2059 --out /tmp/gm.json

Each suite seed's junction and ego movement (`junction_suite.episode_scenario`), the episodes seeded
2,000,000, 2,000,001, ... as `evaluate full`'s default; each cell is
success / violation / collision (ego's fault + the other's) / timeout, with off-road episodes after it.
`--out` keeps every episode (suite seed, type, turn, outcome, rule, option, collision fault).
"""

from __future__ import annotations

import argparse
import json
from collections import Counter, defaultdict
from pathlib import Path

from wisemove_sumo.evaluation import evaluate_full_trial
from wisemove_sumo.hierarchy import load_graph
from wisemove_sumo.world.junction_suite import episode_scenario

FIRST_EPISODE = 2_000_000


def episodes(graph: str, seeds: range, count: int) -> list[dict]:
    """Every episode of the graph (in its own mode) at each suite seed, with the junction's type and turn."""
    mode = load_graph(graph).mode
    rows = []
    for seed in seeds:
        scenario = episode_scenario(seed)
        _, _, kind, _, turn = scenario.config.name.split("-", 4)
        for e in evaluate_full_trial(
            graph, mode, list(range(FIRST_EPISODE, FIRST_EPISODE + count)), scenario=scenario.config
        ):
            collision = e["metrics"].get("collision") or {}
            rows.append(
                {
                    "suite_seed": seed,
                    "type": kind,
                    "turn": turn,
                    "seed": e["seed"],
                    "outcome": e["outcome"],
                    "rule": e["violated_rule"],
                    "option": e["option"],
                    "collision_fault": collision.get("at_fault"),
                }
            )
    return rows


def cell(rows: list[dict]) -> str:
    """success / violation / collision (ego + other) / timeout (+ off road)."""
    c = Counter(r["outcome"] for r in rows)
    ego = sum(r["collision_fault"] == "ego" for r in rows)
    text = f"{c['success']} / {c['violation']} / {ego}+{c['collision'] - ego} / {c['timeout']}"
    return text + (f" (+{c['off_road']} off road)" if c["off_road"] else "")


def table(rows: list[dict]) -> list[str]:
    """The markdown rows: each type by turn, then the type, then all."""
    groups: dict[tuple[str, str], list[dict]] = defaultdict(list)
    for r in rows:
        for key in ((r["type"], r["turn"]), (r["type"], "all"), ("all", "all")):
            groups[key].append(r)
    order = sorted(groups, key=lambda k: (k[0] == "all", k[0], k[1] == "all", k[1]))
    return [f"| {kind} | {turn} | {len(groups[kind, turn])} | {cell(groups[kind, turn])} |" for kind, turn in order]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("graph", help="a packaged graph's name or a graph file")
    parser.add_argument("--seeds", default="2000-2059", help="suite seeds FIRST-LAST (default 2000-2059, held out)")
    parser.add_argument("--episodes", type=int, default=5, help="episodes per suite seed (default 5)")
    parser.add_argument("--out", type=Path, help="write every episode to this JSON file")
    args = parser.parse_args(argv)
    first, last = (int(x) for x in args.seeds.split("-"))
    rows = episodes(args.graph, range(first, last + 1), args.episodes)
    if args.out:
        args.out.write_text(json.dumps(rows, indent=0))
    print("| type | turn | episodes | success / viol. / coll. (ego+other) / timeout |\n|---|---|---|---|")
    print("\n".join(table(rows)))
    failures = Counter((r["outcome"], r["rule"], r["option"]) for r in rows if r["outcome"] != "success")
    print("failures (outcome, rule, option):", dict(failures))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
