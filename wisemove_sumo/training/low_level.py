"""Training one option's low-level policy with stable-baselines3 (DDPG, the paper's; TD3; SAC)."""

from __future__ import annotations

from dataclasses import asdict, dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from wisemove_sumo.errors import ConfigError
from wisemove_sumo.json_config import check_non_negative, check_positive
from wisemove_sumo.options import option_class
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
from wisemove_sumo.training.validation import BestPolicyKeeper
from wisemove_sumo.world import WorldConfig, WorldMix

if TYPE_CHECKING:
    import gymnasium as gym
    from stable_baselines3.common.base_class import BaseAlgorithm
    from stable_baselines3.common.vec_env import VecEnv

LOW_LEVEL_ALGORITHMS = ("ddpg", "td3", "sac")
ALGO_HELP = (
    "ddpg: the paper's (default); td3; sac: the most reliable here (every Table 2 trial reached "
    ">= 99 of 100 with the additional LTL, results/table2-sac.md)"
)


@dataclass(frozen=True)
class LowLevelHyperparameters:
    """Off-policy settings shared by DDPG (the paper's), TD3 and SAC."""

    learning_rate: float = 1e-3
    buffer_size: int = 200_000
    learning_starts: int = 1_000
    batch_size: int = 128
    tau: float = 0.005
    gamma: float = 0.99
    train_freq: int = 2
    """Environment steps between gradient steps: one update per 2 steps halves the cost of 10^5
    steps (~4 min) with no loss measured on KeepLane."""
    action_noise: float = 0.2
    """Std of the Gaussian exploration noise of DDPG and TD3, in normalised action units."""
    net_arch: tuple[int, ...] = (128, 128)
    """Hidden layers of actor and critic: (128, 128) trains 3x faster than SB3's (400, 300) here."""
    torch_threads: int = 1
    """Two training processes share the 2 cores; one thread each avoids oversubscription."""


@dataclass(frozen=True)
class LowLevelRun:
    """What `wisemove-sumo train low-level` trains: one option's policy."""

    option: str
    """The option to train (KeepLane, Stop, Wait, Follow, ChangeLane)."""
    steps: int = 100_000
    """Environment steps."""
    seed: int = 0
    additional_ltl: bool = True
    """Train with the option's additional LTL properties (paper, Table 2)."""
    algo: str = "ddpg"
    """Training algorithm: ddpg (the paper's), td3, or sac (the most reliable here, results/table2-sac.md)."""
    n_envs: int = 1
    """Parallel envs, one process each."""
    checkpoint_every: int = 10_000
    """Environment steps between checkpoints."""
    eval_episodes: int = 100
    """Test episodes after training (0: none)."""
    eval_seed: int = 1_000_000
    """Seed of the first test episode: far from the training seeds, so tests are unseen states."""
    validation_every: int = 10_000
    """Steps between validations; the best validated policy becomes model.zip (0: keep the last)."""
    validation_episodes: int = 20
    """Episodes of each validation."""
    validation_seed: int = 500_000
    """Seed of the first validation episode (disjoint from the training and the test seeds)."""

    def __post_init__(self) -> None:
        option_class(self.option)
        if self.algo not in LOW_LEVEL_ALGORITHMS:
            raise ConfigError(f"algo must be one of {LOW_LEVEL_ALGORITHMS}, got {self.algo!r}.")
        check_positive(self, "steps", "n_envs", "checkpoint_every")
        check_non_negative(
            self, "seed", "eval_episodes", "eval_seed", "validation_every", "validation_episodes", "validation_seed"
        )


def default_run_dir(run: LowLevelRun, root: Path = Path("runs")) -> Path:
    """runs/low-level/<Option>/<algo>-seed<seed>[-no-ltl][-v<version>][-w<world version>]: the
    option's version from 2 on (`Option.version`) and the world's (`runs.world_suffix`), so runs
    of an option or a world whose behaviour changed start in a fresh folder."""
    suffix = "" if run.additional_ltl else "-no-ltl"
    version = option_class(run.option).version
    suffix += (f"-v{version}" if version > 1 else "") + world_suffix()
    return root / "low-level" / run.option / f"{run.algo}-seed{run.seed}{suffix}"


def make_option_env(
    option: str, additional_ltl: bool, seed: int, world: WorldConfig | WorldMix | None = None
) -> gym.Env[np.ndarray, np.ndarray]:
    """A seeded, Monitor-wrapped option env (the factory SubprocVecEnv runs in each process)."""
    from stable_baselines3.common.monitor import Monitor

    from wisemove_sumo.options.option_env import OptionEnv

    env = Monitor(OptionEnv(option=option, additional_ltl=additional_ltl, config=world), info_keywords=("termination",))
    env.reset(seed=seed)
    return env


def _new_model(run: LowLevelRun, hp: LowLevelHyperparameters, env: VecEnv, tb_dir: Path) -> BaseAlgorithm:
    import stable_baselines3 as sb3
    from stable_baselines3.common.noise import NormalActionNoise

    kwargs: dict[str, Any] = dict(
        learning_rate=hp.learning_rate,
        buffer_size=hp.buffer_size,
        learning_starts=hp.learning_starts,
        batch_size=hp.batch_size,
        tau=hp.tau,
        gamma=hp.gamma,
        train_freq=hp.train_freq,
        gradient_steps=1,
        seed=run.seed,
        device="cpu",
        verbose=0,
        tensorboard_log=str(tb_dir),
        policy_kwargs={"net_arch": list(hp.net_arch)},
    )
    if run.algo in ("ddpg", "td3"):
        kwargs["action_noise"] = NormalActionNoise(np.zeros(2), hp.action_noise * np.ones(2))
    model: BaseAlgorithm = getattr(sb3, run.algo.upper())("MlpPolicy", env, **kwargs)
    return model


def evaluate_policy_file(
    run: LowLevelRun, model_file: Path, world: WorldConfig | WorldMix | None, episode_bar: EpisodeBar = no_bar
) -> dict[str, Any]:
    """The test episodes of a trained option policy (with the additional LTL: the option's full
    requirements), each outcome reported to `episode_bar` as the episode ends."""
    from wisemove_sumo.backends import LearnedController
    from wisemove_sumo.evaluation import evaluate_option
    from wisemove_sumo.options.option_env import OptionEnv

    env = OptionEnv(option=run.option, additional_ltl=True, config=world)
    try:
        controller = LearnedController(model_file)
        with episode_bar(f"{run.option} test", run.eval_episodes) as bar:
            return evaluate_option(env, controller, run.eval_episodes, run.eval_seed, on_episode=bar.add).as_dict()
    finally:
        env.close()


def train_low_level(
    run: LowLevelRun,
    run_dir: Path,
    *,
    resume: bool = False,
    progress_bar: bool = True,
    episode_bar: EpisodeBar = no_bar,
    hp: LowLevelHyperparameters | None = None,
    world: WorldConfig | WorldMix | None = None,
) -> dict[str, Any]:
    """Trains (or resumes) one option policy in `run_dir`; returns the evaluation summary.

    `progress_bar`: SB3's bar of the training steps; `episode_bar`: what the test episodes report to.

    Raises:
        ConfigError: the folder holds another run's config, or `resume` finds nothing to resume.
    """
    import stable_baselines3 as sb3
    import torch

    hp = hp or LowLevelHyperparameters()
    torch.set_num_threads(hp.torch_threads)
    run_dir = Path(run_dir)
    recorded = {"run": asdict(run), "hyperparameters": asdict(hp), "world": world_mapping(world)}
    prepare_run_dir(run_dir, recorded, resume)
    keeper = (
        BestPolicyKeeper(
            run.option, run.validation_every, run.validation_episodes, run.validation_seed, run.n_envs, run_dir, world
        )
        if run.validation_every
        else None
    )
    factories = [
        lambda i=i: make_option_env(run.option, run.additional_ltl, run.seed * 1000 + i, world)
        for i in range(run.n_envs)
    ]
    summary = fit(
        run_dir,
        vec_env(factories),
        getattr(sb3, run.algo.upper()),
        lambda env: _new_model(run, hp, env, run_dir / "tb"),
        steps=run.steps,
        checkpoint_every=run.checkpoint_every,
        n_envs=run.n_envs,
        resume=resume,
        progress_bar=progress_bar,
        callbacks=[keeper.callback()] if keeper else None,
    )
    if keeper is not None:
        keeper.install_best()
        summary["validation"] = {"curve": keeper.curve, "best": keeper.best, "episodes": run.validation_episodes}
    if run.eval_episodes:
        summary["evaluation"] = evaluate_policy_file(run, run_dir / "model.zip", world, episode_bar)
    return finish_run(run_dir, summary)
