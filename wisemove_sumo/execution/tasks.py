"""The work the executors run: chunks of full-task episodes, and trainings whose run folders travel as bytes.

An episode depends only on its seed (every reset is seeded), so a trial's seeds split into chunks
over any number of workers give the episodes one worker gives, bit for bit; `evaluate_full` puts
them back in seed order. A training (`python -m wisemove_sumo train ...`, as the tables ran it
before) runs in the worker; on an executor whose workers may lack this file system (Ray) it runs
in a temporary folder from the run folder's files sent with it (a resume's config and newest
checkpoint), each checkpoint goes to the driver as soon as it is complete (`send_files`), and its
essential files come back as bytes for the driver to write (`unpack_run`). Recordings made there
go to the driver episode by episode the same way.
"""

from __future__ import annotations

import math
import re
import signal
import subprocess
import sys
import tempfile
from collections.abc import Callable
from contextlib import nullcontext
from pathlib import Path
from typing import Any

from wisemove_sumo.errors import ConfigError
from wisemove_sumo.evaluation import evaluate_full_trial
from wisemove_sumo.execution.executors import Executor, Files, send_files, write_files
from wisemove_sumo.execution.reporting import ProgressEvent, report_to_parent
from wisemove_sumo.hierarchy.modes import mode as mode_named
from wisemove_sumo.recording.format import SIDECAR_SUFFIX

RunFiles = Files
"""A run folder's files by their path inside it (posix), e.g. "model.zip", "checkpoints/model_5_steps.zip"."""
MCTS_SIMULATIONS_PER_CHUNK = 5000
"""A chunk of MCTS episodes plans at most this many simulations per decision summed over its episodes
(50 episodes at the default 100), so its fresh process keeps SUMO's per-restore memory bounded."""
CHECKPOINT_POLL_S = 1.0
"""How often a training on a remote worker looks for a new complete checkpoint to send to the driver."""


def evaluate_chunk(
    trial: int,
    graph: str,
    mode: str,
    seeds: list[int],
    mcts: dict | None = None,
    record_dir: str | None = None,
    scenario: str | None = None,
    shield: bool | str | None = None,
    send_recordings: bool = False,
) -> list[dict]:
    """One chunk of a trial's episodes on a worker, reporting (trial, "episode", outcome) as each ends.
    `send_recordings`: record in a temporary folder and send each episode's files to the driver, which
    writes them into `record_dir` (a worker without the driver's file system)."""
    destination = record_dir if send_recordings else None
    with tempfile.TemporaryDirectory(prefix="wisemove-record-") if destination else nullcontext(record_dir) as folder:

        def ended(episode: dict) -> None:
            if destination and folder:
                send_files(destination, _take(folder))
            report_to_parent((trial, "episode", episode["outcome"]))

        return evaluate_full_trial(graph, mode, seeds, mcts, folder, on_episode=ended, scenario=scenario, shield=shield)


def _take(folder: str) -> Files:
    """The recordings' files in `folder` (sidecars last: a sidecar names a complete FCD file), removed."""
    paths = sorted(
        (p for p in Path(folder).rglob("*") if p.is_file()), key=lambda p: (p.name.endswith(SIDECAR_SUFFIX), p.name)
    )
    files = {p.relative_to(folder).as_posix(): p.read_bytes() for p in paths}
    for path in paths:
        path.unlink()
    return files


def mcts_chunk_size(mcts: dict | None) -> int:
    """The most MCTS episodes of one chunk (`MCTS_SIMULATIONS_PER_CHUNK`)."""
    from wisemove_sumo.json_config import from_mapping
    from wisemove_sumo.planner import MCTSConfig

    simulations = from_mapping(MCTSConfig, mcts or {}).simulations
    return max(1, MCTS_SIMULATIONS_PER_CHUNK // simulations)


def split_seeds(trial_seeds: list[list[int]], workers: int, most: int | None = None) -> list[tuple[int, list[int]]]:
    """(trial, seeds) chunks: each trial whole while there are at least as many trials as workers,
    else cut into ceil(workers / trials) runs of consecutive seeds of near-equal length; with `most`,
    cut further so no chunk has more than `most` seeds."""
    parts = max(1, math.ceil(workers / max(1, len(trial_seeds))))
    chunks = []
    for trial, seeds in enumerate(trial_seeds):
        n = max(min(parts, len(seeds)), math.ceil(len(seeds) / most) if most else 0) or 1
        size, extra = divmod(len(seeds), n)
        start = 0
        for k in range(n):
            end = start + size + (1 if k < extra else 0)
            chunks.append((trial, seeds[start:end]))
            start = end
    return chunks


def evaluate_full(
    graph: str,
    mode: str,
    trial_seeds: list[list[int]],
    executor: Executor,
    mcts: dict | None = None,
    record_dir: str | None = None,
    on_trial_done: Callable[[int], None] | None = None,
    on_episode: Callable[[int, str], None] | None = None,
    scenario: str | None = None,
    shield: bool | str | None = None,
) -> list[list[dict]]:
    """Trials of full-task episodes, their seeds in chunks over the executor's workers
    (`split_seeds`); returns each trial's episodes in seed order, as one worker would.
    `shield` (True, False or a shield kind's name: a plain value, so it pickles) overrides the
    graph's own field (None keeps it). A planning mode's chunks (MCTS's,
    `hierarchy.modes.Mode.plans`) are at most `mcts_chunk_size` episodes, each in a fresh process
    (its memory grows with SUMO's restores); the other modes keep their workers for the whole run.
    Recordings (`record_dir`) made on remote workers come back episode by episode and are written here.

    `on_trial_done(trials done)` is called as each trial's last chunk ends, `on_episode(trial,
    outcome)` as each episode ends (both in this process)."""
    planning = mode_named(mode).plans
    chunks = split_seeds(trial_seeds, executor.workers, mcts_chunk_size(mcts) if planning else None)
    left = [sum(1 for t, _ in chunks if t == trial) for trial in range(len(trial_seeds))]
    finished = 0

    def done(index: int, _episodes: list[dict]) -> None:
        nonlocal finished
        trial = chunks[index][0]
        left[trial] -= 1
        if left[trial] == 0:
            finished += 1
            if on_trial_done is not None:
                on_trial_done(finished)

    def forward(event: ProgressEvent) -> None:
        if on_episode is not None and event[1] == "episode":
            on_episode(event[0], event[2])

    results = executor.run(
        evaluate_chunk,
        [(trial, graph, mode, seeds, mcts, record_dir, scenario, shield, executor.remote) for trial, seeds in chunks],
        forward if on_episode is not None else None,
        done,
        grows_memory=planning,
    )
    trials: list[list[dict]] = [[] for _ in trial_seeds]
    for (trial, _), episodes in zip(chunks, results, strict=True):
        trials[trial].extend(episodes)
    return trials


def pack_run(run_dir: Path, finished: bool) -> RunFiles:
    """The essential files of a run folder as bytes: every file at its top (config.json, model.zip,
    evaluation.json, validation.json, ...; not the TensorBoard logs), and unless `finished` its
    newest complete checkpoint (model, replay buffer, time record) to resume from."""
    files: RunFiles = {}
    if not run_dir.is_dir():
        return files
    for path in sorted(run_dir.iterdir()):
        if path.is_file():
            files[path.name] = path.read_bytes()
    if not finished:
        from wisemove_sumo.training.runs import latest_checkpoint

        checkpoint = latest_checkpoint(run_dir)
        if checkpoint is not None:
            files.update(_checkpoint_files(run_dir, checkpoint[2]))
    return files


def _checkpoint_files(run_dir: Path, steps: int) -> RunFiles:
    """The files of the checkpoint at `steps` (model, replay buffer, time record) that exist."""
    folder = run_dir / "checkpoints"
    names = (f"model_{steps}_steps.zip", f"model_replay_buffer_{steps}_steps.pkl", f"model_{steps}_steps.json")
    return {f"checkpoints/{n}": (folder / n).read_bytes() for n in names if (folder / n).exists()}


def _complete_checkpoint(run_dir: Path) -> int | None:
    """The steps of the newest checkpoint surely written whole while its training runs: the one before
    the newest begun (SB3 writes a checkpoint's files one by one, the replay buffer last)."""
    steps = sorted(
        {
            int(m.group(1))
            for p in (run_dir / "checkpoints").glob("model_*")
            if (m := re.search(r"_(\d+)_steps", p.name))
        }
    )
    if len(steps) < 2 or not (run_dir / "checkpoints" / f"model_replay_buffer_{steps[-2]}_steps.pkl").exists():
        return None
    return steps[-2]


def unpack_run(run_dir: Path, files: RunFiles) -> None:
    """Writes a run folder's files (from `pack_run`) into `run_dir`, each atomically (a reader sees a
    file whole or not at all); config.json last, so a folder with a config holds what it names."""
    write_files(run_dir, {name: files[name] for name in sorted(files, key=lambda n: n == "config.json")})


def _run_dir_argument(args: list[str]) -> int:
    if "--run-dir" not in args:
        raise ConfigError("a training task needs --run-dir in its arguments")
    return args.index("--run-dir") + 1


def train_run(
    args: list[str],
    log: str,
    files: RunFiles | None = None,
    then: Callable[[Path], Any] | None = None,
) -> dict[str, Any]:
    """`python -m wisemove_sumo train *args` on this worker; returns {"code": exit status, "then": ...}.

    With `files` None the training writes its run folder (`--run-dir` of `args`) and its log `log`
    in place, as the tables always did. With `files` (the run folder's files to start from, maybe
    none) it runs in a temporary folder, the run folder at the same relative path (so its recorded
    command is the same; an absolute path is swapped for the scratch folder's and back again in the
    JSON records it sends), sends each checkpoint with the run's config.json to the driver as soon
    as it is complete (`send_files`: an interrupted table resumes from it), and also returns "files"
    (`pack_run` of the result, with the newest checkpoint when it failed) and "log" (its output) for
    the driver to write. `then(run folder)` runs after the training while the folder exists (e.g. the
    test episodes of its model)."""
    position = _run_dir_argument(args)
    command = [sys.executable, "-m", "wisemove_sumo", "train"]
    if files is None:
        run_dir = Path(args[position])
        Path(log).parent.mkdir(parents=True, exist_ok=True)
        with open(log, "w") as out:
            code = subprocess.run(
                [*command, *args], stdout=out, stderr=subprocess.STDOUT, preexec_fn=_dies_with_worker
            ).returncode
        return {"code": code, "then": then(run_dir) if then is not None and code == 0 else None}
    with tempfile.TemporaryDirectory(prefix="wisemove-train-") as scratch:
        given = Path(args[position])
        run_dir = Path(scratch) / (given if not given.is_absolute() else Path("run"))
        args = [*args[:position], str(given if not given.is_absolute() else run_dir), *args[position + 1 :]]
        unpack_run(run_dir, files)

        def as_driver_sees(packed: RunFiles) -> RunFiles:
            """The records name the run folder the driver writes, not the scratch one."""
            if not given.is_absolute():
                return packed
            return {
                n: d.replace(str(run_dir).encode(), str(given).encode()) if n.endswith(".json") else d
                for n, d in packed.items()
            }

        def send_checkpoint(steps: int) -> None:
            config = run_dir / "config.json"
            packed = {**_checkpoint_files(run_dir, steps), "config.json": config.read_bytes()}
            send_files(str(given), as_driver_sees(packed))

        output = Path(scratch) / "train.log"
        code = _train_sending_checkpoints([*command, *args], scratch, output, run_dir, send_checkpoint)
        return {
            "code": code,
            "files": as_driver_sees(pack_run(run_dir, finished=code == 0)),
            "log": output.read_bytes(),
            "then": then(run_dir) if then is not None and code == 0 else None,
        }


def _dies_with_worker() -> None:
    """In a training process before it starts: killed when its worker process dies (Linux), so the
    task's retry never races an orphaned training over the same run folder."""
    if sys.platform.startswith("linux"):
        import ctypes

        ctypes.CDLL(None).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG


def _train_sending_checkpoints(
    command: list[str], cwd: str, log: Path, run_dir: Path, send: Callable[[int], None]
) -> int:
    """Runs the training `command`, its output in `log`, calling `send(steps)` with each checkpoint
    once it is complete (`_complete_checkpoint`; not the one it resumed from); returns its exit status."""
    from wisemove_sumo.training.runs import latest_checkpoint

    resumed = latest_checkpoint(run_dir)
    sent = resumed[2] if resumed is not None else -1
    with (
        open(log, "wb") as out,
        subprocess.Popen(
            command, stdout=out, stderr=subprocess.STDOUT, cwd=cwd, preexec_fn=_dies_with_worker
        ) as process,
    ):
        while True:
            try:
                return process.wait(timeout=CHECKPOINT_POLL_S)
            except subprocess.TimeoutExpired:
                complete = _complete_checkpoint(run_dir)
                if complete is not None and complete > sent and (run_dir / "config.json").exists():
                    send(complete)
                    sent = complete
