"""Training the high-level policy: SB3's DQN, masked to the available options, over an options graph."""

from __future__ import annotations

from dataclasses import asdict, dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from wisemove_sumo.json_config import check_non_negative, check_positive
from wisemove_sumo.resources import DEFAULT_GRAPH
from wisemove_sumo.training.runs import (
    EpisodeBar,
    finish_run,
    fit,
    no_bar,
    prepare_run_dir,
    vec_env,
    world_mapping,
    world_suffix,
)
from wisemove_sumo.world import WorldConfig, WorldMix

if TYPE_CHECKING:
    import gymnasium as gym
    from stable_baselines3.common.base_class import BaseAlgorithm
    from stable_baselines3.common.vec_env import VecEnv


@dataclass(frozen=True)
class HighLevelHyperparameters:
    """SB3 DQN settings of the high-level policy (one step = one option decision)."""

    learning_rate: float = 5e-4
    buffer_size: int = 100_000
    learning_starts: int = 1_000
    batch_size: int = 64
    gamma: float = 0.99
    target_update_interval: int = 1_000
    exploration_fraction: float = 0.3
    exploration_final_eps: float = 0.05
    net_arch: tuple[int, ...] = (128, 128)
    torch_threads: int = 1


@dataclass(frozen=True)
class HighLevelRun:
    """What `wisemove-sumo train high-level` trains: the masked DQN over an options graph."""

    steps: int = 200_000
    """Decisions (high-level steps), as in the paper."""
    seed: int = 0
    graph: str = str(DEFAULT_GRAPH)
    """The options graph whose low-level policies the DQN chooses among: a packaged one by name
    (`default`, `suite`; `wisemove-sumo graphs`) or a graph file."""
    n_envs: int = 1
    """Parallel envs, one process each."""
    checkpoint_every: int = 10_000
    """Decisions between checkpoints."""
    eval_episodes: int = 100
    """Test episodes of the full task after training (0: none)."""
    eval_seed: int = 3_000_000
    """Seed of the first test episode."""

    def __post_init__(self) -> None:
        check_positive(self, "steps", "n_envs", "checkpoint_every")
        check_non_negative(self, "seed", "eval_episodes", "eval_seed")


def default_high_level_dir(run: HighLevelRun, root: Path = Path("runs")) -> Path:
    """runs/high-level/dqn-seed<seed>[-w<world version>] (`runs.world_suffix`)."""
    return root / "high-level" / f"dqn-seed{run.seed}{world_suffix()}"


def _high_level_env(graph: str, seed: int, world: WorldConfig | WorldMix | None) -> gym.Env:
    from stable_baselines3.common.monitor import Monitor

    from wisemove_sumo.hierarchy import HighLevelEnv

    env = Monitor(HighLevelEnv(graph, config=world), info_keywords=("outcome",))
    env.reset(seed=seed)
    return env


def _new_model(hp: HighLevelHyperparameters, seed: int, env: VecEnv, tb_dir: Path) -> BaseAlgorithm:
    from wisemove_sumo.backends.masked_dqn import MaskedDQN

    return MaskedDQN(
        "MlpPolicy",
        env,
        learning_rate=hp.learning_rate,
        buffer_size=hp.buffer_size,
        learning_starts=hp.learning_starts,
        batch_size=hp.batch_size,
        gamma=hp.gamma,
        target_update_interval=hp.target_update_interval,
        exploration_fraction=hp.exploration_fraction,
        exploration_final_eps=hp.exploration_final_eps,
        policy_kwargs={"net_arch": list(hp.net_arch)},
        tensorboard_log=str(tb_dir),
        seed=seed,
        device="cpu",
        verbose=0,
    )


def train_high_level(
    run: HighLevelRun,
    run_dir: Path,
    *,
    resume: bool = False,
    progress_bar: bool = True,
    episode_bar: EpisodeBar = no_bar,
    hp: HighLevelHyperparameters | None = None,
    world: WorldConfig | WorldMix | None = None,
) -> dict[str, Any]:
    """Trains (or resumes) the high-level masked DQN on the graph's low-level policies.

    `progress_bar`: SB3's bar of the training steps; `episode_bar`: what the test episodes report to.

    Raises:
        ConfigError: a bad graph (before any process starts), or a run folder holding another run.
    """
    import torch

    from wisemove_sumo.backends.masked_dqn import MaskedDQN
    from wisemove_sumo.evaluation import evaluate_full_trial, summarize_trial
    from wisemove_sumo.hierarchy import load_graph

    hp = hp or HighLevelHyperparameters()
    torch.set_num_threads(hp.torch_threads)
    load_graph(run.graph)
    run_dir = Path(run_dir)
    recorded = {"run": asdict(run), "hyperparameters": asdict(hp), "world": world_mapping(world)}
    prepare_run_dir(run_dir, recorded, resume)
    factories = [lambda i=i: _high_level_env(run.graph, run.seed * 1000 + i, world) for i in range(run.n_envs)]
    summary = fit(
        run_dir,
        vec_env(factories),
        MaskedDQN,
        lambda env: _new_model(hp, run.seed, env, run_dir / "tb"),
        steps=run.steps,
        checkpoint_every=run.checkpoint_every,
        n_envs=run.n_envs,
        resume=resume,
        progress_bar=progress_bar,
    )
    if run.eval_episodes:
        seeds = list(range(run.eval_seed, run.eval_seed + run.eval_episodes))
        with episode_bar("full rl test", len(seeds)) as bar:
            episodes = evaluate_full_trial(
                run.graph,
                "rl",
                seeds,
                model=str(run_dir / "model.zip"),
                on_episode=lambda episode: bar.add(episode["outcome"]),
                scenario=world,
            )
        summary["evaluation"] = summarize_trial(episodes)
    return finish_run(run_dir, summary)
