"""`bench observation`: the general observation's cost per step beside the paper's, in one run."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_the_observation_benchmark_times_both_observations_and_the_world_step_per_scene():
    command = [sys.executable, "-m", "wisemove_sumo", "bench", "observation", "--vehicles", "0,6"]
    done = subprocess.run(
        [*command, "--episodes", "1", "--steps", "5", "--json"], capture_output=True, text=True, check=True, cwd=ROOT
    )
    figures = json.loads(done.stdout)
    for n in (0, 6):
        step, paper, general = (
            figures[f"{k}_at_{n}"] for k in ("world_step_us", "paper_observation_us", "general_observation_us")
        )
        assert step > 0.0 and paper > 0.0 and general > 0.0
        assert figures[f"general_over_paper_at_{n}"] == general / paper
        assert figures[f"general_over_world_step_at_{n}"] == general / step
