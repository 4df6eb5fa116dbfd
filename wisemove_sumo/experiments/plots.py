"""PNG bar charts of Tables 2 and 3 (our mean ± std over trials beside the paper's) and of the stress
table (Wilson 95 % intervals), from the tables' JSON.

Drawn with matplotlib's Agg canvas (no display, no global backend switch) and written atomically
next to the markdown, which embeds them.
"""

from __future__ import annotations

import io
import math
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from wisemove_sumo.provenance import atomic_path

if TYPE_CHECKING:  # matplotlib is imported where a plot is drawn: it costs ~0.8 s of every CLI start
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure


def _figure(width: float, height: float) -> Figure:
    from matplotlib.figure import Figure

    return Figure(figsize=(width, height), layout="constrained")


OURS = {"unused": "#e07b39", "used": "#3a6ea5", "manual": "#7f7f7f", "without MCTS": "#e07b39", "with MCTS": "#3a6ea5"}
"""Bar colours: one per condition or row, the paper's bars the same colour, lighter and hatched."""
SUITE_TRAINED = {"without MCTS": "#4c9a5b", "with MCTS": "#8a5aa8"}
"""The stress table's rows of the suite-trained model set."""


def write_bytes_atomic(path: str | Path, data: bytes) -> Path:
    """Writes `data` to `path` through a temporary file in the same folder and a rename."""
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)
    return Path(path)


def _png(figure: Figure) -> bytes:
    """The figure as PNG bytes, without the matplotlib version in its metadata (same data, same file)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    FigureCanvasAgg(figure)
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=110, metadata={"Software": None})
    return buffer.getvalue()


Error = float | tuple[float, float]
"""A bar's error: symmetric (a std), or (below, above) the bar (an interval's ends)."""
STYLES = {"ours": (1.0, None), "paper": (0.45, "//"), "shield": (0.6, "..")}
"""A series' bars by kind: (opacity, hatch). The paper's are lighter and striped, a shielded row's
lighter and dotted, beside their row's solid bars in the same colour."""


def _bars(
    axes: Axes,
    groups: Sequence[str],
    series: Sequence[tuple[str, str, str, Sequence[tuple[float, Error] | None]]],
) -> None:
    """Grouped bars with error bars: per series (label, colour, its kind of STYLES, per group (value,
    error) or None)."""
    width = 0.8 / len(series)
    for k, (label, colour, kind, values) in enumerate(series):
        alpha, hatch = STYLES[kind]
        xs = [g + (k - (len(series) - 1) / 2) * width for g in range(len(groups))]
        shown = [(x, v) for x, v in zip(xs, values, strict=True) if v is not None]
        if not shown:
            continue
        errors = [v[1] for _, v in shown]
        yerr: list[float] | list[list[float]] = [e if isinstance(e, float | int) else 0.0 for e in errors]
        if any(isinstance(e, tuple) for e in errors):
            pairs = [e if isinstance(e, tuple) else (e, e) for e in errors]
            yerr = [[p[0] for p in pairs], [p[1] for p in pairs]]
        axes.bar(
            [x for x, _ in shown],
            [v[0] for _, v in shown],
            width * 0.92,
            yerr=yerr,
            capsize=3,
            label=label,
            color=colour,
            alpha=alpha,
            hatch=hatch,
            edgecolor=colour,
            linewidth=0.8,
            error_kw={"elinewidth": 0.9, "ecolor": "#222222"},
        )
    axes.set_xticks(range(len(groups)), groups)
    axes.grid(axis="y", alpha=0.3)
    axes.set_axisbelow(True)


def plot_stress(table: dict) -> bytes:
    """The stress table as a PNG: per outcome a panel of bars per scenario, one per row, with the
    Wilson 95 % intervals as error bars."""
    from wisemove_sumo.experiments.stress import MEASURES, ROWS

    scenarios = table["scenarios"]
    colours = {
        ("paper", "manual"): OURS["manual"],
        ("paper", "rl"): OURS["without MCTS"],
        ("paper", "mcts"): OURS["with MCTS"],
        ("suite", "rl"): SUITE_TRAINED["without MCTS"],
        ("suite", "mcts"): SUITE_TRAINED["with MCTS"],
    }
    figure = _figure(3.2 * len(MEASURES) + 1, 4.4)
    panels = figure.subplots(1, len(MEASURES))
    for axes, (key, title) in zip(panels, MEASURES.items(), strict=True):
        series: list[tuple[str, str, str, Sequence[tuple[float, Error] | None]]] = []
        for row, spec in ROWS.items():
            cells = table["rows"].get(row)
            if not cells:
                continue
            values: list[tuple[float, Error] | None] = []
            for name in scenarios:
                r = cells[name]["rates"][key] if name in cells else None
                values.append((r["rate"], (r["rate"] - r["low"], r["high"] - r["rate"])) if r else None)
            series.append((spec.label, colours[spec.models, spec.mode], "shield" if spec.shield else "ours", values))
        _bars(axes, scenarios, series)
        axes.set_title(title, fontsize=9)
        axes.set_ylim(0, 105 if key == "success" else None)
        axes.tick_params(axis="x", labelsize=8, rotation=30)
    panels[0].set_ylabel("% of episodes")
    figure.suptitle("Stress table: outcome % per scenario, Wilson 95 % intervals (held-out seeds)", fontsize=10)
    handles, labels = panels[0].get_legend_handles_labels()
    columns = len(handles) if len(handles) <= 6 else math.ceil(len(handles) / 2)  # ten labels need two lines
    figure.legend(handles, labels, loc="outside lower center", ncols=columns, fontsize=8, frameon=False)
    return _png(figure)


def plot_table2(table: dict) -> bytes:
    """Table 2 as a PNG: successes of 100 per option, ours (mean ± std over trials) beside the paper's,
    without and with the additional LTL properties during training."""
    from wisemove_sumo.experiments.table2 import PAPER, algo_label
    from wisemove_sumo.options import OPTIONS

    options = list(OPTIONS)
    series: list[tuple[str, str, str, Sequence[tuple[float, float] | None]]] = []
    trials = sorted({c["trials"] for row in table["cells"].values() for c in row.values()})
    for condition in ("unused", "used"):
        ours = table["cells"].get(condition, {})
        name = "Add'l LTL " + condition
        series.append(
            (
                f"{name} (ours)",
                OURS[condition],
                "ours",
                [(c["mean"], c["std"]) if (c := ours.get(o)) else None for o in options],
            )
        )
        series.append((f"{name} (paper)", OURS[condition], "paper", [PAPER[condition][o] for o in options]))
    figure = _figure(9.5, 4.6)
    axes = figure.add_subplot()
    _bars(axes, options, series)
    axes.set_ylim(0, 115)
    axes.set_ylabel("successes of 100 test episodes")
    n = "/".join(map(str, trials)) or "0"
    axes.set_title(
        f"Table 2: low-level policies, {table['steps']} training steps (SB3 {algo_label(table)})\n"
        f"mean ± std over trials (ours: n={n}, paper: n=10)",
        fontsize=10,
    )
    figure.legend(loc="outside lower center", ncols=4, fontsize=8, frameon=False)
    return _png(figure)


def plot_table3(table: dict) -> bytes:
    """Table 3 as a PNG: outcome % of the full task per row, ours (mean ± std over trials) beside the
    paper's; successes on the left, the failures (a few %) on their own scale on the right."""
    from wisemove_sumo.evaluation import FULL_OUTCOMES
    from wisemove_sumo.experiments.table3 import PAPER, SHIELDED, TABLE_ROWS

    series: list[tuple[str, str, str, list[tuple[float, float] | None]]] = []
    for row in TABLE_ROWS:
        base = row.removesuffix(SHIELDED)
        data = table["rows"].get(row)
        if data:
            result = data["result"]
            label = f"{row} (ours, n={len(data['trials'])})"
            values: list[tuple[float, float] | None] = [(result[k]["mean"], result[k]["std"]) for k in FULL_OUTCOMES]
            series.append((label, OURS[base], "shield" if row != base else "ours", values))
        if row in PAPER:
            series.append((f"{row} (paper, n=10)", OURS[row], "paper", [PAPER[row].get(k) for k in FULL_OUTCOMES]))
    figure = _figure(10, 4.6)
    left, right = figure.subplots(1, 2, width_ratios=[1, 3.2])
    _bars(left, FULL_OUTCOMES[:1], [(label, c, p, values[:1]) for label, c, p, values in series])
    _bars(right, FULL_OUTCOMES[1:], [(label, c, p, values[1:]) for label, c, p, values in series])
    left.set_ylim(0, 105)
    left.set_ylabel("% of episodes")
    highest = max((v[0] + v[1] for *_, values in series for v in values[1:] if v is not None), default=0.0)
    right.set_ylim(0, max(5.0, math.ceil(highest * 1.15)))
    right.set_title("failures, on their own scale (the paper has no off_road or timeout column)", fontsize=9)
    figure.suptitle("Table 3: the full task without and with MCTS, mean ± std over trials", fontsize=10)
    right.legend(loc="upper right", fontsize=8, frameon=False)
    return _png(figure)
