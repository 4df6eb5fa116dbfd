"""Table 3: the full task without MCTS (the high-level DQN retrained per trial) and with MCTS."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

from wisemove_sumo.options.graph import PROGRAMMED, load_graph
from wisemove_sumo.provenance import stamp, write_atomic, write_json

PAPER = {
    "without MCTS": {"success": (89.7, 2.66), "violation": (4.24, 1.88), "collision": (4.41, 1.81)},
    "with MCTS": {"success": (98.0, 1.05), "violation": (0.60, 0.51), "collision": (1.40, 0.96)},
}
"""The paper's Table 3: mean (std) % over 10 trials of 100 episodes."""
ROWS = ("manual", "without MCTS", "with MCTS")


def trials_folder(runs: Path, row: str, graph: str, steps: int, simulations: int) -> Path:
    """Where a row's trials live. The name holds the setup and a digest of the models it runs, so
    trials of different budgets, or made before a shipped model changed, never mix in one row."""
    loaded = load_graph(graph)
    files = [Path(graph)] + [Path(n.policy) for n in loaded.nodes.values() if n.policy != PROGRAMMED]
    setup = {"without MCTS": f"{steps}", "with MCTS": f"{simulations}", "manual": ""}[row]
    if row == "with MCTS" and loaded.high_level_policy:  # retrained per trial without MCTS, unused by manual
        files.append(Path(loaded.high_level_policy))
    digest = hashlib.sha256()
    for path in files:
        digest.update(path.read_bytes())
    slug = row.replace(" ", "-").lower()
    return runs / "table3" / "-".join(filter(None, (slug, setup, digest.hexdigest()[:10])))


def load(results: Path) -> dict:
    path = results / "table3.json"
    return json.loads(path.read_text()) if path.exists() else {"rows": {}}


def markdown(table: dict) -> str:
    keys = ("success", "violation", "collision", "off_road", "timeout")
    lines = ["# Table 3: high-level decision making without and with MCTS", "",
             "Outcome % of the full task, mean (std) over trials (episodes per trial: see each row).", "",
             "| row | trials | " + " | ".join(keys) + " |", "|---|---|" + "---|" * len(keys)]
    for row in ROWS:
        data = table["rows"].get(row)
        if data:
            cells = [f"{data['result'][k]['mean']:.1f} ({data['result'][k]['std']:.1f})" for k in keys]
            lines.append(f"| {row} (ours) | {len(data['trials'])} | " + " | ".join(cells) + " |")
    for row, values in PAPER.items():
        cells = [f"{values[k][0]:.1f} ({values[k][1]:.1f})" if k in values else "-" for k in keys]
        lines.append(f"| {row} (paper) | 10 | " + " | ".join(cells) + " |")
    lines.append("")
    for row in ROWS:
        data = table["rows"].get(row)
        if data:
            p = data["provenance"]
            lines.append(f"- {row}: {data['setup']}; made by `{p['command']}` at commit `{p['commit']}`.")
    return "\n".join(lines) + "\n"


def record_row(results: Path, row: str, setup: str, trials: list[dict], result: dict) -> tuple[Path, Path]:
    """Adds or replaces one row and rewrites results/table3.{json,md} atomically."""
    table = load(results)
    table["rows"][row] = {"setup": setup, "trials": trials, "result": result, "provenance": stamp()}
    table["paper"] = PAPER
    return write_json(results / "table3.json", table), write_atomic(results / "table3.md", markdown(table))
