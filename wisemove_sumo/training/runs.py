"""Run folders shared by every training: provenance, resume, timed checkpoints, the learning loop.

A run folder holds everything needed to trust and continue a run: `config.json` (arguments,
hyper-parameters, world config, command, commit, versions), TensorBoard logs in `tb/`,
checkpoints with their replay buffers in `checkpoints/`, the final `model.zip` and
`evaluation.json`.
"""

from __future__ import annotations

import json
import re
import time
from collections.abc import Callable, Sequence
from contextlib import AbstractContextManager, nullcontext
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol

from wisemove_sumo.errors import ConfigError, WiseMoveError
from wisemove_sumo.json_config import from_mapping, to_mapping
from wisemove_sumo.provenance import atomic_path, stamp, write_json
from wisemove_sumo.resources import NETWORK_DIR
from wisemove_sumo.world import WORLD_VERSION, WorldConfig, WorldMix
from wisemove_sumo.world.intersection import ego_movement

if TYPE_CHECKING:
    import gymnasium as gym
    from stable_baselines3.common.base_class import BaseAlgorithm
    from stable_baselines3.common.callbacks import BaseCallback, CheckpointCallback
    from stable_baselines3.common.vec_env import VecEnv

RUN_BUDGET_FIELDS = (
    "steps",
    "n_envs",
    "checkpoint_every",
    "eval_episodes",
    "eval_seed",
    "validation_every",
    "validation_episodes",
    "validation_seed",
)
"""Settings a resumed run may change: how long and how it runs, not what it learns."""


class OutcomeCounter(Protocol):
    """Counts a training's test episodes as they end, by outcome (the CLI's `OutcomeBar` draws them)."""

    def add(self, outcome: str) -> None: ...


EpisodeBar = Callable[[str, int], AbstractContextManager[OutcomeCounter]]
"""Opens what a training's test episodes report to, given its words and their number (e.g. "Stop
test", 100): the `train` command hands in its progress bar, which training, below the CLI, cannot
import; the default `no_bar` counts them nowhere."""


class _Uncounted:
    def add(self, outcome: str) -> None:
        """Counts nothing."""


def no_bar(desc: str, total: int) -> AbstractContextManager[OutcomeCounter]:
    """The `EpisodeBar` of a training nobody watches: its test episodes report to nothing."""
    return nullcontext(_Uncounted())


def vec_env(factories: Sequence[Callable[[], gym.Env]]) -> VecEnv:
    """The envs of a training: in this process for one, else one process each (libsumo runs one
    simulation per process, and its calls hold the GIL, so threads would not run in parallel)."""
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

    if len(factories) == 1:
        return DummyVecEnv(list(factories))
    return SubprocVecEnv(list(factories), start_method="forkserver")


def latest_checkpoint(run_dir: Path) -> tuple[Path, Path, int] | None:
    """(model, replay buffer, steps) of the newest complete checkpoint, or None."""
    found = []
    for model in (run_dir / "checkpoints").glob("model_*_steps.zip"):
        match = re.search(r"model_(\d+)_steps", model.name)
        if match is None:
            continue
        steps = int(match.group(1))
        buffer = model.with_name(f"model_replay_buffer_{steps}_steps.pkl")
        if buffer.exists():
            found.append((steps, model, buffer))
    if not found:
        return None
    steps, model, buffer = max(found)
    return model, buffer, steps


def _elapsed_at(model_checkpoint: Path) -> float | None:
    """Training seconds spent up to a checkpoint (None for a checkpoint without its time record)."""
    record = model_checkpoint.with_suffix(".json")
    return float(json.loads(record.read_text())["wall_time_s"]) if record.exists() else None


def _timed_checkpoints(save_freq: int, save_path: Path, origin: float) -> CheckpointCallback:
    """SB3's CheckpointCallback that also records the training time so far (`perf_counter() - origin`)
    next to each checkpoint, so a run interrupted and resumed still reports the whole time it took."""
    from stable_baselines3.common.callbacks import CheckpointCallback

    class TimedCheckpoints(CheckpointCallback):
        def _on_step(self) -> bool:
            if self.n_calls % self.save_freq == 0:
                write_json(self._checkpoint_path(extension="json"), {"wall_time_s": time.perf_counter() - origin})
            return super()._on_step()

    return TimedCheckpoints(save_freq=save_freq, save_path=str(save_path), name_prefix="model", save_replay_buffer=True)


def world_suffix() -> str:
    """`-w<version>` in a run folder's name (`world.WORLD_VERSION`; none for version 1), so a run
    of another world version is neither resumed nor counted as done."""
    return f"-w{WORLD_VERSION}" if WORLD_VERSION > 1 else ""


def world_mapping(world: WorldConfig | WorldMix | None) -> dict[str, Any]:
    """What a run's config records of its world: the `WorldConfig` (default: the paper's), or for
    a `WorldMix` `{"mix": [each world's], "label": its name}` (a junction pool's names its seed
    range, `world.junction_pool`; the label is a record, not part of the run's identity)."""
    if isinstance(world, WorldMix):
        return {"mix": [to_mapping(w) for w in world.worlds], "label": world.name}
    return to_mapping(world or WorldConfig())


def _world_identity(world: dict[str, Any] | None) -> dict[str, Any] | None:
    """The world a run trains in, comparable whichever version of this package recorded it: the
    fields a config leaves out filled with their defaults, and the network and route files by file
    name (a run may record them under wisemove_sumo/networks/ or networks/, and a checkout may move).
    A high-level run that records no world trained in the default one."""
    if world is None:
        world = to_mapping(WorldConfig())
    if "mix" in world:
        return {"mix": [_world_identity(w) for w in world["mix"]]}
    try:
        normalised = to_mapping(from_mapping(WorldConfig, world))
    except ConfigError:  # a field this version no longer knows: compare as written
        normalised = dict(world)
    _resolve_movement(normalised)
    for key in ("net_file", "route_file"):
        if isinstance(normalised.get(key), str):
            normalised[key] = Path(normalised[key]).name
    return normalised


def _resolve_movement(world: dict[str, Any]) -> None:
    """Writes the junction and the ego's movement as the (junction, [incoming, outgoing]) they
    name, so a run recorded before scenarios named them ("" and [] then) matches one that names
    them; as written when the files are not there (a recorded path of another checkout is looked
    up among the packaged files by name)."""
    files = []
    for key in ("net_file", "route_file"):
        path = Path(str(world.get(key, "")))
        files.append(path if path.is_file() else NETWORK_DIR / path.name)
    if not all(f.is_file() for f in files):
        return
    route = world.get("ego_route", ())
    try:
        junction, incoming, outgoing = ego_movement(
            files[0], files[1], str(world.get("junction", "")), route if isinstance(route, str) else tuple(route)
        )
    except WiseMoveError:
        return
    world["junction"], world["ego_route"] = junction, [incoming, outgoing]


def _identity(config: dict[str, Any]) -> dict[str, Any]:
    run = {k: v for k, v in config.get("run", {}).items() if k not in RUN_BUDGET_FIELDS}
    return {"run": run, "hyperparameters": config.get("hyperparameters"), "world": _world_identity(config.get("world"))}


def prepare_run_dir(run_dir: Path, recorded: dict[str, Any], resume: bool) -> None:
    """Checks the folder holds this run (or nothing) and writes its config with provenance.

    The provenance stays the command that started the run (the one that reproduces it from
    scratch); each resume is appended to `resumes`, with its own command and commit.

    Raises:
        ConfigError: the folder holds a run with other settings, or `resume` finds nothing to resume.
    """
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


def fit(
    run_dir: Path,
    env: VecEnv,
    algorithm: type[BaseAlgorithm],
    new_model: Callable[[VecEnv], BaseAlgorithm],
    *,
    steps: int,
    checkpoint_every: int,
    n_envs: int,
    resume: bool,
    progress_bar: bool,
    callbacks: list[BaseCallback] | None = None,
) -> dict[str, Any]:
    """Learns to `steps` in `run_dir` (from its newest checkpoint when resuming) and saves model.zip
    (the final policy; a validation callback may then replace it with the best one it saw)."""
    checkpoint = latest_checkpoint(run_dir) if resume else None
    elapsed_before = 0.0
    if checkpoint is not None:
        recorded = _elapsed_at(checkpoint[0])
        if recorded is None:  # no time record: only a finished run knows its time
            finished = run_dir / "evaluation.json"
            recorded = float(json.loads(finished.read_text())["wall_time_s"]) if finished.exists() else 0.0
        elapsed_before = recorded
    origin = time.perf_counter() - elapsed_before  # the clock reads as if this run had never stopped
    try:
        if checkpoint is not None:
            model_path, buffer_path, done = checkpoint
            model = algorithm.load(model_path, env=env, device="cpu")
            model.load_replay_buffer(buffer_path)  # type: ignore[attr-defined]  # off-policy algorithms only
        else:
            model, done = new_model(env), 0
        callback = _timed_checkpoints(max(1, checkpoint_every // n_envs), run_dir / "checkpoints", origin)
        if steps > done:
            model.learn(
                total_timesteps=steps - done,
                callback=[callback, *(callbacks or [])],
                progress_bar=progress_bar,
                reset_num_timesteps=checkpoint is None,
                tb_log_name="run",
            )
        final = run_dir / "model.zip"
        if steps > done or checkpoint is None or not _saved_after(final, checkpoint[0]):
            save_model_atomic(model, final)
    finally:
        env.close()
    return {
        "steps": steps,
        "wall_time_s": time.perf_counter() - origin,
        "resumed_from": checkpoint[2] if checkpoint else 0,
    }


def _saved_after(model: Path, checkpoint: Path) -> bool:
    """Whether `model` was written after `checkpoint`: a finished run's model.zip is, and it is
    newer than its last checkpoint (SB3 checkpoints at a step before that step's gradient update),
    so a resume with nothing left to learn (to add test episodes, say) keeps it."""
    return model.is_file() and model.stat().st_mtime_ns > checkpoint.stat().st_mtime_ns


def save_model_atomic(model: BaseAlgorithm, path: Path) -> Path:
    """Saves an SB3 model through a temporary archive and a rename: a reader never sees half a model."""
    with atomic_path(path) as tmp:
        model.save(tmp)
    return path


def finish_run(run_dir: Path, summary: dict[str, Any]) -> dict[str, Any]:
    """Writes the run's evaluation.json (its summary and the provenance of this command)."""
    write_json(run_dir / "evaluation.json", {**summary, "provenance": stamp()})
    return summary
