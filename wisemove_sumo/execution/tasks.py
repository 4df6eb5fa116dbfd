"""The work the executors run: chunks of full-task episodes, and trainings whose run folders travel as bytes.

An episode depends only on its seed (every reset is seeded), so a trial's seeds split into chunks
over any number of workers give the episodes one worker gives, bit for bit; `evaluate_full` puts
them back in seed order. A training (`python -m wisemove_sumo train ...`, as the tables ran it
before) runs in the worker; on an executor whose workers may lack this file system (Ray) it runs
in a temporary folder from the run folder's files sent with it (a resume's config and newest
checkpoint), and its essential files come back as bytes for the driver to write (`unpack_run`).
"""

from __future__ import annotations

import math
import subprocess
import sys
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

from wisemove_sumo.errors import ConfigError
from wisemove_sumo.evaluation import ProgressEvent, evaluate_full_trial, report_to_parent
from wisemove_sumo.execution.executors import Executor
from wisemove_sumo.provenance import atomic_path

RunFiles = dict[str, bytes]
"""A run folder's files by their path inside it (posix), e.g. "model.zip", "checkpoints/model_5_steps.zip"."""


def evaluate_chunk(
    trial: int,
    graph: str,
    mode: str,
    seeds: list[int],
    mcts: dict | None = None,
    record_dir: str | None = None,
    scenario: str | None = None,
    shield: bool | None = None,
) -> list[dict]:
    """One chunk of a trial's episodes on a worker, reporting (trial, "episode", outcome) as each ends."""
    return evaluate_full_trial(
        graph,
        mode,
        seeds,
        mcts,
        record_dir,
        on_episode=lambda e: report_to_parent((trial, "episode", e["outcome"])),
        scenario=scenario,
        shield=shield,
    )


def split_seeds(trial_seeds: list[list[int]], workers: int) -> list[tuple[int, list[int]]]:
    """(trial, seeds) chunks: each trial whole while there are at least as many trials as workers,
    else cut into ceil(workers / trials) runs of consecutive seeds of near-equal length."""
    parts = max(1, math.ceil(workers / max(1, len(trial_seeds))))
    chunks = []
    for trial, seeds in enumerate(trial_seeds):
        n = min(parts, len(seeds)) or 1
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
    shield: bool | None = None,
) -> list[list[dict]]:
    """Trials of full-task episodes, their seeds in chunks over the executor's workers
    (`split_seeds`); returns each trial's episodes in seed order, as one worker would.
    `shield` overrides the graph's own field (None keeps it).

    `on_trial_done(trials done)` is called as each trial's last chunk ends, `on_episode(trial,
    outcome)` as each episode ends (both in this process)."""
    if record_dir is not None and executor.remote:
        raise ConfigError("--record writes on the workers' file system; record without --ray.")
    chunks = split_seeds(trial_seeds, executor.workers)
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
        [(trial, graph, mode, seeds, mcts, record_dir, scenario, shield) for trial, seeds in chunks],
        forward if on_episode is not None else None,
        done,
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
            model, buffer, _ = checkpoint
            for path in (model, buffer, model.with_suffix(".json")):
                if path.exists():
                    files[path.relative_to(run_dir).as_posix()] = path.read_bytes()
    return files


def unpack_run(run_dir: Path, files: RunFiles) -> None:
    """Writes a run folder's files (from `pack_run`) into `run_dir`, each atomically (a reader sees a
    file whole or not at all); config.json last, so a folder with a config holds what it names."""
    for name in sorted(files, key=lambda n: n == "config.json"):
        target = run_dir / name
        target.parent.mkdir(parents=True, exist_ok=True)
        with atomic_path(target) as tmp:
            Path(tmp).write_bytes(files[name])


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
    returned JSON records), and also returns "files" (`pack_run` of the result, with the newest
    checkpoint when it failed) and "log" (its output) for the driver to write. `then(run folder)`
    runs after the training while the folder exists (e.g. the test episodes of its model)."""
    position = _run_dir_argument(args)
    command = [sys.executable, "-m", "wisemove_sumo", "train"]
    if files is None:
        run_dir = Path(args[position])
        Path(log).parent.mkdir(parents=True, exist_ok=True)
        with open(log, "w") as out:
            code = subprocess.run([*command, *args], stdout=out, stderr=subprocess.STDOUT).returncode
        return {"code": code, "then": then(run_dir) if then is not None and code == 0 else None}
    with tempfile.TemporaryDirectory(prefix="wisemove-train-") as scratch:
        given = Path(args[position])
        run_dir = Path(scratch) / (given if not given.is_absolute() else Path("run"))
        args = [*args[:position], str(given if not given.is_absolute() else run_dir), *args[position + 1 :]]
        unpack_run(run_dir, files)
        done = subprocess.run([*command, *args], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, cwd=scratch)
        result = run_dir if given.is_absolute() else Path(scratch) / given
        files = pack_run(result, finished=done.returncode == 0)
        if given.is_absolute():  # the records name the run folder the driver writes, not the scratch one
            for name in [n for n in files if n.endswith(".json")]:
                files[name] = files[name].replace(str(run_dir).encode(), str(given).encode())
        return {
            "code": done.returncode,
            "files": files,
            "log": done.stdout,
            "then": then(result) if then is not None and done.returncode == 0 else None,
        }
