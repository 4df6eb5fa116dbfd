"""Our runtime shield beside Intel's RSS on the same episodes: the stress table's shield rows
(results/stress.json) against its RSS rows (results/stress-rss.json), scenario by scenario.

Both kinds run the same controllers on the same held-out seeds (`stress.SHIELD_HELD_OUT_SEED`), so
every cell pair compares the same traffic. No episode is run here: the comparison reads the two
tables, so it is as current as they are (each names the commit that made it). What a shielded
step costs comes from `bench shield --kind rss`, run by the caller and passed in (`step_cost`).
"""

from __future__ import annotations

from pathlib import Path

from wisemove_sumo.errors import DataFileError
from wisemove_sumo.experiments import stress
from wisemove_sumo.provenance import made_by, stamp, write_atomic, write_json

PAIRS = (("dqn-shield", "dqn-rss"), ("suite-dqn-shield", "suite-dqn-rss"))
"""(our shield's row, the RSS row) of the same controller."""
MEASURES = (
    ("success", "success"),
    ("violation_ego", "rule broken by the ego"),
    ("violation_other", "rule broken by another"),
    ("collision_ego", "collision, ego at fault"),
    ("collision_other", "collision, other at fault"),
    ("off_road", "off the road"),
    ("timeout", "timeout"),
)
"""A cell's rates shown for both kinds, and their names."""
NAME = "shields"


def load_tables(results: Path) -> tuple[dict, dict]:
    """The stress table and the RSS rows' table from `results`.

    Raises:
        DataFileError: either is missing (the message says which command makes it).
    """
    tables = []
    for name, command in (
        (stress.TABLE_NAME, "wisemove-sumo reproduce stress"),
        (stress.RSS_TABLE_NAME, f"wisemove-sumo reproduce stress --rows {' '.join(stress.RSS_ROWS)} --name stress-rss"),
    ):
        path = results / f"{name}.json"
        if not path.is_file():
            raise DataFileError(f"{path} is missing; make it with `{command} --results {results}`.")
        tables.append(stress.load(results, name))
    return tables[0], tables[1]


def compare(ours: dict, rss: dict, step_cost: dict | None = None) -> dict:
    """Per pair of rows and scenario both tables hold: each measure's rate and interval under both
    kinds, the rules broken by cause (`metrics.violations.by_reason`) and the shield's counters
    (`evaluation.shield_totals`: steps, interventions, steps with no safe action)."""
    pairs = {}
    for our_row, rss_row in PAIRS:
        ours_cells, rss_cells = ours["rows"].get(our_row, {}), rss["rows"].get(rss_row, {})
        scenarios = [s for s in rss["scenarios"] if s in ours_cells and s in rss_cells]
        pairs[rss_row] = {
            "ours": our_row,
            "scenarios": {
                s: {
                    kind: {
                        "episodes": cell["episodes"],
                        "seeds": cell["seeds"],
                        "rates": {key: cell["rates"][key] for key, _ in MEASURES if key in cell["rates"]},
                        "violations_by_reason": cell["metrics"]["violations"]["by_reason"],
                        "shield": cell.get("shield", {}),
                    }
                    for kind, cell in (("ours", ours_cells[s]), ("rss", rss_cells[s]))
                }
                for s in scenarios
            },
        }
    return {
        "pairs": pairs,
        "step_cost": step_cost,
        "sources": {"ours": ours["provenance"], "rss": rss["provenance"]},
        "provenance": stamp(),
    }


def markdown(comparison: dict) -> str:
    """One table per pair of rows: a line per scenario and kind, a column per measure."""
    lines = [
        "# Our shield beside RSS",
        "",
        "The same controllers on the same held-out seeds, under our runtime shield (docs/shield.md) and "
        "under Intel's RSS (ad-rss, docs/rss.md): % of episodes with Wilson 95 % intervals, from the "
        "stress table's shield rows and its RSS rows. RSS keeps distances; it knows no stop sign, no turn "
        "order and no road edge, which is where its episodes fail. Intervened: the share of world steps where "
        "the shield replaced the controller's action. No safe action: for ours, steps whose applied action "
        "still fails its checks as its guarantees count them (docs/shield.md); for RSS, steps in a dangerous "
        "situation (a safe distance lost along and across: its proper response always lies within the ego's "
        "limits, docs/rss.md); in brackets the episodes with any.",
        "",
    ]
    for rss_row, pair in comparison["pairs"].items():
        lines += [
            f"## {stress.ROWS[rss_row].label} against {stress.ROWS[pair['ours']].label}",
            "",
            "| scenario | shield | "
            + " | ".join(title for _, title in MEASURES)
            + " | intervened, % of steps | steps with no safe action (episodes) | rules broken by cause |",
            "|---|---|" + "---|" * (len(MEASURES) + 3),
        ]
        for scenario, kinds in pair["scenarios"].items():
            for kind, cell in kinds.items():
                causes = ", ".join(f"{k} {v}" for k, v in sorted(cell["violations_by_reason"].items())) or "-"
                rates = cell["rates"]
                shown = " | ".join(stress.rate_text(rates[key]) if key in rates else "-" for key, _ in MEASURES)
                counters = _counters(cell["shield"])
                lines.append(f"| {scenario} | {kind} (n={cell['episodes']}) | {shown} | {counters} | {causes} |")
        lines.append("")
    lines += _step_cost(comparison.get("step_cost"))
    sources = comparison["sources"]
    lines += [
        f"Our shield's rows: made by {made_by(sources['ours'])}. RSS rows: made by {made_by(sources['rss'])}.",
        f"This comparison: made by {made_by(comparison['provenance'])} on {comparison['provenance']['created']}.",
        "",
    ]
    return "\n".join(lines)


def _step_cost(cost: dict | None) -> list[str]:
    """The section on what a shielded step costs (`benchmarks.shield` figures), if measured."""
    if not cost:
        return []
    return [
        "## What a shielded step costs",
        "",
        f"`{cost['command']}` (the manual rules on `{cost['scenario']}`, {cost['episodes']} episodes per part, the "
        "parts taking turns seed by seed), in this run:",
        "",
        "| world step | us | against unshielded |",
        "|---|---|---|",
        f"| unshielded | {cost['unshielded_step_us']:.0f} | 1 |",
        f"| our shield | {cost['shielded_step_us']:.0f} | {cost['ratio']:.2f}x |",
        f"| RSS | {cost['rss_step_us']:.0f} | {cost['rss_ratio']:.2f}x |",
        "",
    ]


def _counters(totals: dict) -> str:
    """The intervention share and the steps (episodes) with no safe action, as table cells ("-" for
    cells run before the shields counted their steps)."""
    if "shield_steps" not in totals:
        return "- | -"
    return (
        f"{totals['shield_intervention_percent']:.2f} | "
        f"{totals['shield_no_safe']} ({totals['shield_episodes_no_safe']})"
    )


def write_shields(results: Path, step_cost: dict | None = None) -> tuple[Path, Path]:
    """Reads both tables from `results` and writes results/shields.{json,md} beside them, with
    `step_cost` (the figures of `bench shield --kind rss` and its command) if given."""
    comparison = compare(*load_tables(results), step_cost)
    return write_json(results / f"{NAME}.json", comparison), write_atomic(results / f"{NAME}.md", markdown(comparison))
