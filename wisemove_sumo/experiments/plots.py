"""Drawing for the tables' PNGs: grouped bars with error bars, an annotated heat map, the palette,
and the PNG bytes written atomically. Each table draws its own figure from these and knows nothing
of the others; this module knows nothing of the tables.

Drawn with matplotlib's Agg canvas (no display, no global backend switch) and written atomically
next to the markdown, which embeds them.
"""

from __future__ import annotations

import io
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from wisemove_sumo.provenance import atomic_path

if TYPE_CHECKING:  # matplotlib is imported where a plot is drawn: it costs ~0.8 s of every CLI start
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure


def new_figure(width: float, height: float) -> Figure:
    """A figure of `width` x `height` inches with matplotlib's constrained layout."""
    from matplotlib.figure import Figure

    return Figure(figsize=(width, height), layout="constrained")


OURS = {"unused": "#e07b39", "used": "#3a6ea5", "manual": "#7f7f7f", "without MCTS": "#e07b39", "with MCTS": "#3a6ea5"}
"""Bar colours: one per condition or row, the paper's bars the same colour, lighter and hatched."""


def write_bytes_atomic(path: str | Path, data: bytes) -> Path:
    """Writes `data` to `path` through a temporary file in the same folder and a rename."""
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)
    return Path(path)


def png_bytes(figure: Figure) -> bytes:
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
Series = tuple[str, str, str, Sequence[tuple[float, Error] | None]]
"""One series of `grouped_bars`: (label, colour, its kind of STYLES, per group (value, error) or None)."""


def grouped_bars(axes: Axes, groups: Sequence[str], series: Sequence[Series]) -> None:
    """Grouped bars with error bars: per group one bar of each series."""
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


Cell = tuple[float, float, float]
"""A heat map cell: a rate in % and its interval's (low, high)."""


def heat_map(
    axes: Axes,
    rows: Sequence[str],
    columns: Sequence[str],
    cells: Sequence[Sequence[Cell | None]],
    shade: Sequence[Sequence[float]],
    top: float,
) -> None:
    """Cells as a grid of shaded squares with their rate and interval written in: `shade` per cell (0
    white, `top` the darkest, on a square-root scale so that a few % still shows), None a blank cell."""
    from matplotlib import colormaps
    from matplotlib.colors import PowerNorm

    norm = PowerNorm(0.5, vmin=1e-9, vmax=top)  # a shade of 0 falls below vmin: the map's white
    axes.imshow(shade, cmap=colormaps["OrRd"].with_extremes(under="white"), norm=norm, aspect="auto")
    for i, row in enumerate(cells):
        for j, cell in enumerate(row):
            if cell is None:
                axes.text(j, i, "-", ha="center", va="center", fontsize=8, color="#555555")
                continue
            colour = "white" if norm(shade[i][j]) > 0.6 else "black"
            rate, low, high = cell
            axes.text(j, i - 0.12, f"{rate:.1f}", ha="center", va="center", fontsize=8.5, color=colour)
            axes.text(j, i + 0.22, f"[{low:.1f}, {high:.1f}]", ha="center", va="center", fontsize=6.5, color=colour)
    axes.set_xticks(range(len(columns)), columns)
    axes.set_yticks(range(len(rows)), rows)
    axes.tick_params(which="both", length=0)
    axes.set_xticks([j - 0.5 for j in range(1, len(columns))], minor=True)
    axes.set_yticks([i - 0.5 for i in range(1, len(rows))], minor=True)
    axes.grid(which="minor", color="white", linewidth=1.5)
    for spine in axes.spines.values():
        spine.set_visible(False)
