"""Training the whole hierarchy from scratch: the five options, then the high-level DQN on them."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from wisemove_sumo.errors import ConfigError
from wisemove_sumo.json_config import check_non_negative, check_positive
from wisemove_sumo.options import OPTIONS
from wisemove_sumo.provenance import write_json
from wisemove_sumo.resources import MANUAL_GRAPH
from wisemove_sumo.training.high_level import HighLevelRun, train_high_level
from wisemove_sumo.training.low_level import LOW_LEVEL_ALGORITHMS, LowLevelRun, train_low_level
from wisemove_sumo.training.runs import EpisodeBar, no_bar, world_suffix
from wisemove_sumo.world import WorldConfig, WorldMix


@dataclass(frozen=True)
class HierarchyRun:
    """What `wisemove-sumo train all` trains: every option, then the high-level policy on them."""

    algo: str = "ddpg"
    """Algorithm of the options: ddpg (the paper's), td3, or sac (the most reliable here, results/table2-sac.md)."""
    low_level_steps: int = 100_000
    """Environment steps per option."""
    high_level_steps: int = 200_000
    """Decisions of the high-level DQN."""
    seed: int = 0
    eval_episodes: int = 100
    """Test episodes after each training."""

    def __post_init__(self) -> None:
        if self.algo not in LOW_LEVEL_ALGORITHMS:
            raise ConfigError(f"algo must be one of {LOW_LEVEL_ALGORITHMS}, got {self.algo!r}.")
        check_positive(self, "low_level_steps", "high_level_steps")
        check_non_negative(self, "seed", "eval_episodes")


def default_hierarchy_dir(run: HierarchyRun, root: Path = Path("runs")) -> Path:
    """runs/all-seed<seed>[-w<world version>] (`runs.world_suffix`)."""
    return root / f"all-seed{run.seed}{world_suffix()}"


def train_hierarchy(
    run: HierarchyRun,
    out: Path,
    *,
    resume: bool = False,
    progress_bar: bool = True,
    episode_bar: EpisodeBar = no_bar,
    world: WorldConfig | WorldMix | None = None,
) -> dict[str, Any]:
    """Low-level policies for the five options, a graph that uses them (`out/graph.json`, the
    shipped graph's nodes, edges and rules), and the high-level DQN on it, all in `world` (default:
    the paper's); finished parts are kept when resuming. `progress_bar` and `episode_bar` go to
    each training (`train_low_level`)."""
    models = {}
    for option in OPTIONS:
        low = LowLevelRun(
            option=option, steps=run.low_level_steps, seed=run.seed, algo=run.algo, eval_episodes=run.eval_episodes
        )
        run_dir = out / "low-level" / option
        if not (resume and (run_dir / "evaluation.json").exists()):
            print(f"== {option}: {run.low_level_steps} steps", flush=True)
            train_low_level(
                low,
                run_dir,
                resume=resume and (run_dir / "config.json").exists(),
                progress_bar=progress_bar,
                episode_bar=episode_bar,
                world=world,
            )
        models[option] = (run_dir / "model.zip").resolve()
    template = json.loads(MANUAL_GRAPH.read_text())
    for node in template["nodes"].values():
        node["policy"] = str(models[node["option"]])
    template["mode"] = "rl"
    template.pop("high_level_policy", None)
    graph = write_json(out / "graph.json", template)
    high = HighLevelRun(steps=run.high_level_steps, seed=run.seed, graph=str(graph), eval_episodes=run.eval_episodes)
    high_dir = out / "high-level"
    print(f"== high level: {run.high_level_steps} decisions", flush=True)
    summary = train_high_level(
        high,
        high_dir,
        resume=resume and (high_dir / "config.json").exists(),
        progress_bar=progress_bar,
        episode_bar=episode_bar,
        world=world,
    )
    template["high_level_policy"] = str((high_dir / "model.zip").resolve())
    write_json(out / "graph.json", template)
    return summary
