"""Training low-level option policies with stable-baselines3: run folders, checkpoints, resume.

A run folder holds everything needed to trust and continue a run: `config.json` (arguments,
hyper-parameters, world config, command, commit, versions), TensorBoard logs in `tb/`,
checkpoints with their replay buffers in `checkpoints/`, the final `model.zip` and
`evaluation.json`.
"""

from __future__ import annotations

import json
import re
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from wisemove_sumo.config import to_mapping
from wisemove_sumo.errors import ConfigError
from wisemove_sumo.options import option_class
from wisemove_sumo.provenance import REPOSITORY, stamp, write_json
from wisemove_sumo.world import WorldConfig

LOW_LEVEL_ALGORITHMS = ("ddpg", "td3", "sac")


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
    """What `scripts/train.py low-level` trains."""

    option: str
    steps: int = 100_000
    seed: int = 0
    additional_ltl: bool = True
    algo: str = "ddpg"
    n_envs: int = 1
    checkpoint_every: int = 10_000
    eval_episodes: int = 100
    eval_seed: int = 1_000_000
    """Seed of the first test episode: far from the training seeds, so tests are unseen states."""
    validation_every: int = 10_000
    """Steps between validations; the best validated policy becomes model.zip (0: keep the last)."""
    validation_episodes: int = 20
    validation_seed: int = 500_000
    """Seed of the first validation episode (disjoint from the training and the test seeds)."""

    def __post_init__(self) -> None:
        option_class(self.option)
        if self.algo not in LOW_LEVEL_ALGORITHMS:
            raise ConfigError(f"algo must be one of {LOW_LEVEL_ALGORITHMS}, got {self.algo!r}.")
        for name in ("steps", "n_envs", "checkpoint_every"):
            if getattr(self, name) < 1:
                raise ConfigError(f"{name} must be at least 1, got {getattr(self, name)}.")
        if self.eval_episodes < 0:
            raise ConfigError(f"eval_episodes must be >= 0, got {self.eval_episodes}.")


def default_run_dir(run: LowLevelRun, root: Path = Path("runs")) -> Path:
    """runs/low-level/<Option>/<algo>-seed<seed>[-no-ltl]."""
    suffix = "" if run.additional_ltl else "-no-ltl"
    return root / "low-level" / run.option / f"{run.algo}-seed{run.seed}{suffix}"


def make_option_env(option: str, additional_ltl: bool, seed: int, world: WorldConfig | None = None):
    """A seeded, Monitor-wrapped option env (the factory SubprocVecEnv runs in each process)."""
    from stable_baselines3.common.monitor import Monitor

    from wisemove_sumo.options.option_env import OptionEnv

    env = Monitor(OptionEnv(option=option, additional_ltl=additional_ltl, config=world),
                  info_keywords=("termination",))
    env.reset(seed=seed)
    return env


def _vec_env(run: LowLevelRun, world: WorldConfig | None):
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

    factories = [lambda i=i: make_option_env(run.option, run.additional_ltl, run.seed * 1000 + i, world)
                 for i in range(run.n_envs)]
    if run.n_envs == 1:
        return DummyVecEnv(factories)
    return SubprocVecEnv(factories, start_method="forkserver")  # one process per env: libsumo's rule


def _new_model(run: LowLevelRun, hp: LowLevelHyperparameters, env, tb_dir: Path):
    import stable_baselines3 as sb3
    from stable_baselines3.common.noise import NormalActionNoise

    kwargs: dict[str, Any] = dict(
        learning_rate=hp.learning_rate, buffer_size=hp.buffer_size, learning_starts=hp.learning_starts,
        batch_size=hp.batch_size, tau=hp.tau, gamma=hp.gamma, train_freq=hp.train_freq, gradient_steps=1,
        seed=run.seed, device="cpu", verbose=0,
        tensorboard_log=str(tb_dir), policy_kwargs={"net_arch": list(hp.net_arch)},
    )
    if run.algo in ("ddpg", "td3"):
        kwargs["action_noise"] = NormalActionNoise(np.zeros(2), hp.action_noise * np.ones(2))
    return getattr(sb3, run.algo.upper())("MlpPolicy", env, **kwargs)


def latest_checkpoint(run_dir: Path) -> tuple[Path, Path, int] | None:
    """(model, replay buffer, steps) of the newest complete checkpoint, or None."""
    found = []
    for model in (run_dir / "checkpoints").glob("model_*_steps.zip"):
        steps = int(re.search(r"model_(\d+)_steps", model.name).group(1))
        buffer = model.with_name(f"model_replay_buffer_{steps}_steps.pkl")
        if buffer.exists():
            found.append((steps, model, buffer))
    if not found:
        return None
    steps, model, buffer = max(found)
    return model, buffer, steps


def _elapsed_at(model_checkpoint: Path) -> float | None:
    """Training seconds spent up to a checkpoint (None for checkpoints older than this record)."""
    record = model_checkpoint.with_suffix(".json")
    return json.loads(record.read_text())["wall_time_s"] if record.exists() else None


def _timed_checkpoints(save_freq: int, save_path: Path, origin: float):
    """SB3's CheckpointCallback that also records the training time so far (`perf_counter() - origin`)
    next to each checkpoint, so a run interrupted and resumed still reports the whole time it took."""
    from stable_baselines3.common.callbacks import CheckpointCallback

    class TimedCheckpoints(CheckpointCallback):
        def _on_step(self) -> bool:
            if self.n_calls % self.save_freq == 0:
                write_json(self._checkpoint_path(extension="json"), {"wall_time_s": time.perf_counter() - origin})
            return super()._on_step()

    return TimedCheckpoints(save_freq=save_freq, save_path=str(save_path), name_prefix="model", save_replay_buffer=True)


RUN_BUDGET_FIELDS = ("steps", "n_envs", "checkpoint_every", "eval_episodes", "eval_seed", "validation_every",
                     "validation_episodes", "validation_seed")
"""Settings a resumed run may change: how long and how it runs, not what it learns."""


def _identity(config: dict) -> dict:
    run = {k: v for k, v in config.get("run", {}).items() if k not in RUN_BUDGET_FIELDS}
    return {"run": run, "hyperparameters": config.get("hyperparameters"), "world": config.get("world")}


def _prepare_run_dir(run_dir: Path, recorded: dict, resume: bool) -> None:
    """Checks the folder holds this run (or nothing) and writes its config with provenance.

    The provenance stays the command that started the run (the one that reproduces it from
    scratch); each resume is appended to `resumes`, with its own command and commit."""
    config_file = run_dir / "config.json"
    if config_file.exists():
        previous = json.loads(config_file.read_text())
        if _identity(previous) != _identity(json.loads(json.dumps(recorded))):
            raise ConfigError(f"{run_dir} holds a run with other settings ({config_file}); choose another --run-dir.")
        history = {"provenance": previous["provenance"], "resumes": [*previous.get("resumes", []), stamp()]}
    elif resume:
        raise ConfigError(f"Nothing to resume in {run_dir}: it has no config.json. Start the run without --resume.")
    else:
        history = {"provenance": stamp()}
    write_json(config_file, {**recorded, **history})


def _fit(run_dir: Path, env, algorithm, new_model, *, steps: int, checkpoint_every: int, n_envs: int,
         resume: bool, progress_bar: bool, callbacks: list | None = None) -> dict[str, Any]:
    """Learns to `steps` in `run_dir` (from its newest checkpoint when resuming) and saves model.zip
    (the final policy; a validation callback may then replace it with the best one it saw)."""
    checkpoint = latest_checkpoint(run_dir) if resume else None
    elapsed_before = 0.0
    if checkpoint is not None:
        elapsed_before = _elapsed_at(checkpoint[0])
        if elapsed_before is None:  # an old checkpoint: only a finished run knows its time
            finished = run_dir / "evaluation.json"
            elapsed_before = json.loads(finished.read_text())["wall_time_s"] if finished.exists() else 0.0
    origin = time.perf_counter() - elapsed_before  # the clock reads as if this run had never stopped
    try:
        if checkpoint is not None:
            model_path, buffer_path, done = checkpoint
            model = algorithm.load(model_path, env=env, device="cpu")
            model.load_replay_buffer(buffer_path)
        else:
            model, done = new_model(env), 0
        callback = _timed_checkpoints(max(1, checkpoint_every // n_envs), run_dir / "checkpoints", origin)
        if steps > done:
            model.learn(total_timesteps=steps - done, callback=[callback, *(callbacks or [])],
                        progress_bar=progress_bar, reset_num_timesteps=checkpoint is None, tb_log_name="run")
        model.save(run_dir / "model.tmp.zip")  # then renamed: a reader never sees half a model
        (run_dir / "model.tmp.zip").replace(run_dir / "model.zip")
    finally:
        env.close()
    return {"steps": steps, "wall_time_s": time.perf_counter() - origin, "resumed_from": checkpoint[2] if checkpoint else 0}


class BestPolicyKeeper:
    """Validates the policy every `every` steps on fixed episodes and keeps the best one.

    DDPG's policy can collapse late in training (measured here: Stop validated 30/30 at 3x10^4
    steps and 1/30 at 7x10^4), so the run's model is the best validated policy, as SB3's
    EvalCallback keeps; validation seeds are disjoint from the test seeds. The validation curve
    goes into evaluation.json.
    """

    def __init__(self, run: "LowLevelRun", run_dir: Path, world: WorldConfig | None):
        self.run, self.run_dir, self.world = run, run_dir, world
        self.best_path = run_dir / "best_model.zip"
        self.curve: list[tuple[int, int]] = []
        previous = run_dir / "validation.json"
        if previous.exists():  # a resumed run continues its curve and its best
            self.curve = [tuple(p) for p in json.loads(previous.read_text())["curve"]]

    @property
    def best(self) -> tuple[int, int] | None:
        """(steps, successes) of the best validation so far (later wins ties)."""
        return max(self.curve, key=lambda p: (p[1], p[0])) if self.curve else None

    def callback(self):
        from stable_baselines3.common.callbacks import BaseCallback

        keeper = self

        class Validate(BaseCallback):
            def _on_step(self) -> bool:
                if self.num_timesteps % keeper.run.validation_every < keeper.run.n_envs:
                    keeper.validate(self.model, self.num_timesteps)
                return True

        return Validate()

    def validate(self, model, steps: int) -> None:
        from wisemove_sumo.backends.learned import LearnedController
        from wisemove_sumo.evaluation import evaluate_option
        from wisemove_sumo.options.option_env import OptionEnv

        env = OptionEnv(option=self.run.option, additional_ltl=True, config=self.world)
        try:
            result = evaluate_option(env, LearnedController(model), self.run.validation_episodes,
                                     self.run.validation_seed)
        finally:
            env.close()
        improved = self.best is None or result.success >= self.best[1]
        self.curve.append((steps, result.success))
        if improved:
            model.save(self.run_dir / "best_model.tmp.zip")
            (self.run_dir / "best_model.tmp.zip").replace(self.best_path)
        write_json(self.run_dir / "validation.json", {"curve": self.curve, "episodes": self.run.validation_episodes})
        model.logger.record("validation/success", result.success)

    def install_best(self) -> None:
        """Makes the best validated policy the run's model.zip (if there was a validation)."""
        if self.best_path.exists():
            self.best_path.replace(self.run_dir / "model.zip")


def train_low_level(run: LowLevelRun, run_dir: Path, *, resume: bool = False, progress_bar: bool = True,
                    hp: LowLevelHyperparameters | None = None, world: WorldConfig | None = None) -> dict:
    """Trains (or resumes) one option policy in `run_dir`; returns the evaluation summary.

    Raises:
        ConfigError: the folder holds another run's config, or `resume` finds nothing to resume.
    """
    import stable_baselines3 as sb3
    import torch

    from wisemove_sumo.backends.learned import LearnedController
    from wisemove_sumo.evaluation import evaluate_option
    from wisemove_sumo.options.option_env import OptionEnv

    hp = hp or LowLevelHyperparameters()
    torch.set_num_threads(hp.torch_threads)
    run_dir = Path(run_dir)
    recorded = {"run": asdict(run), "hyperparameters": asdict(hp), "world": to_mapping(world or WorldConfig())}
    _prepare_run_dir(run_dir, recorded, resume)
    keeper = BestPolicyKeeper(run, run_dir, world) if run.validation_every else None
    summary = _fit(run_dir, _vec_env(run, world), getattr(sb3, run.algo.upper()),
                   lambda env: _new_model(run, hp, env, run_dir / "tb"), steps=run.steps,
                   checkpoint_every=run.checkpoint_every, n_envs=run.n_envs, resume=resume, progress_bar=progress_bar,
                   callbacks=[keeper.callback()] if keeper else None)
    if keeper is not None:
        keeper.install_best()
        summary["validation"] = {"curve": keeper.curve, "best": keeper.best, "episodes": run.validation_episodes}
    if run.eval_episodes:
        eval_env = OptionEnv(option=run.option, additional_ltl=True, config=world)
        try:
            evaluation = evaluate_option(eval_env, LearnedController(run_dir / "model.zip"), run.eval_episodes,
                                         run.eval_seed)
        finally:
            eval_env.close()
        summary["evaluation"] = evaluation.as_dict()
    write_json(run_dir / "evaluation.json", {**summary, "provenance": stamp()})
    return summary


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
    """What `scripts/train.py high-level` trains: the masked DQN over an options graph."""

    steps: int = 200_000
    """Decisions (high-level steps), as in the paper."""
    seed: int = 0
    graph: str = str(REPOSITORY / "configs" / "default.json")
    n_envs: int = 1
    checkpoint_every: int = 10_000
    eval_episodes: int = 100
    eval_seed: int = 3_000_000

    def __post_init__(self) -> None:
        for name in ("steps", "n_envs", "checkpoint_every"):
            if getattr(self, name) < 1:
                raise ConfigError(f"{name} must be at least 1, got {getattr(self, name)}.")


def default_high_level_dir(run: HighLevelRun, root: Path = Path("runs")) -> Path:
    """runs/high-level/dqn-seed<seed>."""
    return root / "high-level" / f"dqn-seed{run.seed}"


def train_high_level(run: HighLevelRun, run_dir: Path, *, resume: bool = False, progress_bar: bool = True,
                     hp: HighLevelHyperparameters | None = None) -> dict:
    """Trains (or resumes) the high-level masked DQN on the graph's low-level policies."""
    import torch
    from stable_baselines3.common.monitor import Monitor
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

    from wisemove_sumo.backends.masked_dqn import MaskedDQN
    from wisemove_sumo.evaluation import evaluate_full_trial, summarize_trial
    from wisemove_sumo.options.graph import load_graph
    from wisemove_sumo.options.high_level_env import HighLevelEnv

    hp = hp or HighLevelHyperparameters()
    torch.set_num_threads(hp.torch_threads)
    load_graph(run.graph)  # a bad graph fails here, before any process starts
    run_dir = Path(run_dir)
    _prepare_run_dir(run_dir, {"run": asdict(run), "hyperparameters": asdict(hp)}, resume)

    def factory(i: int):
        def make():
            env = Monitor(HighLevelEnv(run.graph), info_keywords=("outcome",))
            env.reset(seed=run.seed * 1000 + i)
            return env
        return make

    factories = [factory(i) for i in range(run.n_envs)]
    env = DummyVecEnv(factories) if run.n_envs == 1 else SubprocVecEnv(factories, start_method="forkserver")

    def new_model(env):
        return MaskedDQN("MlpPolicy", env, learning_rate=hp.learning_rate, buffer_size=hp.buffer_size,
                         learning_starts=hp.learning_starts, batch_size=hp.batch_size, gamma=hp.gamma,
                         target_update_interval=hp.target_update_interval,
                         exploration_fraction=hp.exploration_fraction, exploration_final_eps=hp.exploration_final_eps,
                         policy_kwargs={"net_arch": list(hp.net_arch)}, tensorboard_log=str(run_dir / "tb"),
                         seed=run.seed, device="cpu", verbose=0)

    summary = _fit(run_dir, env, MaskedDQN, new_model, steps=run.steps, checkpoint_every=run.checkpoint_every,
                   n_envs=run.n_envs, resume=resume, progress_bar=progress_bar)
    if run.eval_episodes:
        seeds = list(range(run.eval_seed, run.eval_seed + run.eval_episodes))
        episodes = evaluate_full_trial(run.graph, "rl", seeds, model=str(run_dir / "model.zip"))
        summary["evaluation"] = summarize_trial(episodes)
    write_json(run_dir / "evaluation.json", {**summary, "provenance": stamp()})
    return summary
