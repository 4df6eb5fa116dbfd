"""`bench mcts`: the shares of a decision's time are disjoint parts of it, each in [0, 1], adding up to 1."""

from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path
from types import SimpleNamespace

from wisemove_sumo.benchmarks.mcts import Stopwatch
from wisemove_sumo.hierarchy import load_graph
from wisemove_sumo.json_config import from_mapping
from wisemove_sumo.planner import MCTSConfig

ROOT = Path(__file__).resolve().parents[2]


def test_shares_are_fractions_of_the_decision_that_add_up_to_at_most_one():
    out = subprocess.run(
        [
            sys.executable,
            str(ROOT / "scripts" / "bench.py"),
            "mcts",
            "--json",
            "--decisions",
            "1",
            "--simulations",
            "3",
            "8",
            "--episodes",
            "1",
        ],
        capture_output=True,
        text=True,
        check=True,
        cwd=ROOT,
    )
    figures = json.loads(out.stdout.strip().splitlines()[-1])
    planned = from_mapping(MCTSConfig, load_graph(figures["graph"]).mcts)
    assert figures["rollout_depth"] == planned.rollout_depth  # the graph's settings, not the bench's own
    for budget in (3, 8):
        shares = {k: v for k, v in figures.items() if k.startswith("share_") and k.endswith(f"_at_{budget}")}
        assert len(shares) == 6, shares  # sumo, world_python, restore, snapshot, policy, tree_and_rest
        assert all(0.0 <= v <= 1.0 for v in shares.values()), shares
        assert sum(shares.values()) <= 1 + 1e-9, shares
        assert shares[f"share_sumo_at_{budget}"] > 0 and shares[f"share_world_python_at_{budget}"] > 0, shares
        assert figures[f"decision_s_at_{budget}"] > 0 and figures[f"episode_decision_s_at_{budget}"] > 0


def test_the_stopwatch_counts_each_label_its_own_time_and_only_while_measuring():
    watch = Stopwatch()
    owner = SimpleNamespace(inner=lambda: time.sleep(0.05), outer=lambda: [time.sleep(0.005), owner.inner()])
    watch.wrap(owner, "inner", "inner")
    watch.wrap(owner, "outer", "outer")
    owner.outer()  # not measured
    assert not watch.seconds
    with watch.measuring():
        start = time.perf_counter()
        owner.outer()
        total = time.perf_counter() - start
    assert watch.seconds["inner"] >= 0.05 and 0.005 <= watch.seconds["outer"] < 0.05  # outer less its nested inner
    assert watch.seconds["inner"] + watch.seconds["outer"] <= total


def test_world_bench_times_each_vehicle_count_and_fits_a_cost_per_npc():
    out = subprocess.run(
        [
            sys.executable,
            "-m",
            "wisemove_sumo",
            "bench",
            "world",
            "--vehicles",
            "0,4",
            "--steps",
            "5",
            "--episodes",
            "1",
            "--json",
        ],
        capture_output=True,
        text=True,
        check=True,
    )
    figures = json.loads(out.stdout)
    assert figures["mean_npcs_at_0"] == 0 and figures["mean_npcs_at_4"] == 4
    # Timings only exist and are positive: which is faster is for the bench to report, not a test to assert.
    for key in ("world_step_us_at_4", "bare_step_us_at_4", "direct_bare_step_us_at_4"):
        assert figures[key] > 0, key
    assert figures["world_over_direct_bare_at_4"] == figures["world_step_us_at_4"] / figures["direct_bare_step_us_at_4"]
    assert "python_us_per_npc" in figures
