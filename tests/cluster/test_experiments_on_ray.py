"""The tables on Ray: trainings come back as run folders written by the driver (resumable whichever
executor ran the first half), trials and chunks as data, the same as on the local pool."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
import zipfile
from pathlib import Path

import pytest

from wisemove_sumo.execution import LocalExecutor, RayExecutor, pack_run, train_run, unpack_run
from wisemove_sumo.experiments.stress import StressSetup, run_stress
from wisemove_sumo.experiments.table3 import RowRun, run_row, trials_folder
from wisemove_sumo.training.runs import latest_checkpoint


def training(run_dir: Path, *more: str) -> list[str]:
    """A tiny low-level training: 200 steps, a checkpoint every 100, 2 test episodes, no validation."""
    return [
        "low-level",
        "--option",
        "Stop",
        "--steps",
        "200",
        "--checkpoint-every",
        "100",
        "--eval-episodes",
        "2",
        "--validation-every",
        "0",
        "--seed",
        "0",
        "--run-dir",
        str(run_dir),
        "--no-progress-bar",
        *more,
    ]


DRIVER = """
import json, sys
import ray
from wisemove_sumo.execution import RayExecutor, train_run
ray.init(num_cpus=1, include_dashboard=False, log_to_driver=False)
RayExecutor(1).run(train_run, [(json.loads(sys.argv[1]), "", {})])
"""
"""A driver training on Ray from scratch, as `reproduce table2 --ray local` does."""


def policy(run_dir: Path) -> bytes:
    return zipfile.ZipFile(run_dir / "model.zip").read("policy.pth")


@pytest.mark.slow
def test_a_training_half_done_locally_resumes_on_ray_as_it_resumes_locally(ray_cluster, tmp_path):
    first = tmp_path / "first"
    assert train_run(training(first), str(first / "train.log"))["code"] == 0  # the local pool's way, in place
    for name in ("model.zip", "evaluation.json"):  # interrupted after its first checkpoint
        (first / name).unlink()
    for path in (first / "checkpoints").glob("*_200_steps*"):
        path.unlink()
    assert latest_checkpoint(first)[2] == 100
    here, there = tmp_path / "here", tmp_path / "there"
    shutil.copytree(first, here)
    shutil.copytree(first, there)

    assert train_run(training(here, "--resume"), str(here / "train.log"))["code"] == 0
    sent = pack_run(there, finished=False)
    assert set(sent) >= {
        "config.json",
        "checkpoints/model_100_steps.zip",
        "checkpoints/model_replay_buffer_100_steps.pkl",
    }
    shutil.rmtree(there)  # the worker has only what was sent
    (result,) = RayExecutor(2).run(train_run, [(training(there, "--resume"), "", sent)])
    assert result["code"] == 0 and {"model.zip", "config.json", "evaluation.json"} <= set(result["files"])
    assert not any(name.startswith("checkpoints/") for name in result["files"])  # finished: no checkpoint back
    unpack_run(there, {**result["files"], "train.log": result["log"]})

    assert policy(there) == policy(here)  # the same weights, bit for bit
    mine, theirs = (json.loads((d / "evaluation.json").read_text()) for d in (here, there))
    assert theirs["resumed_from"] == mine["resumed_from"] == 100
    assert theirs["evaluation"] == mine["evaluation"]
    config = json.loads((there / "config.json").read_text())
    assert str(there) in config["resumes"][-1]["command"] and "wisemove-train-" not in config["resumes"][-1]["command"]
    assert config["provenance"] == json.loads((here / "config.json").read_text())["provenance"]


def test_a_driver_killed_mid_training_resumes_from_the_checkpoint_that_came_back(ray_cluster, tmp_path):
    run = tmp_path / "run"
    args = training(run)
    # checkpoints at 100..2000: the worker sends one once the next has begun, looking every
    # CHECKPOINT_POLL_S, so a quick machine must not finish before one came back (500 steps did)
    args[args.index("--steps") + 1] = "2000"
    driver = subprocess.Popen([sys.executable, "-c", DRIVER, json.dumps(args)], start_new_session=True)
    try:
        deadline = time.monotonic() + 240
        while latest_checkpoint(run) is None or not (run / "config.json").exists():
            assert driver.poll() is None and time.monotonic() < deadline, "no checkpoint came back to the driver"
            time.sleep(0.2)
    finally:
        os.killpg(driver.pid, signal.SIGKILL)  # the driver, its Ray cluster, the worker and its training
        driver.wait()
    steps = latest_checkpoint(run)[2]
    assert 100 <= steps < 2000 and not (run / "model.zip").exists()  # interrupted mid-training

    sent = pack_run(run, finished=False)  # the run again, as `reproduce table2` resumes a cell with a config
    (result,) = RayExecutor(2).run(train_run, [([*args, "--resume"], "", sent)])
    assert result["code"] == 0
    unpack_run(run, result["files"])
    assert json.loads((run / "evaluation.json").read_text())["resumed_from"] == steps


def test_a_table3_row_on_ray_writes_the_trials_of_the_local_pool(ray_cluster, tmp_path):
    row = RowRun("manual", trials=2, episodes=2)
    done = {}
    for name, executor in (("local", LocalExecutor(2)), ("ray", RayExecutor(2))):
        runs = tmp_path / name / "runs"
        count, written = run_row(row, runs, tmp_path / name / "results", 2, lambda k, code: None, None, executor)
        assert count == 2 and written is not None
        folder = trials_folder(runs, *row.folder_args)
        done[name] = [json.loads((folder / f"trial-{k}.json").read_text())["episodes"] for k in range(2)]
    assert json.dumps(done["ray"]) == json.dumps(done["local"])


def test_stress_chunks_on_ray_are_written_by_the_driver_as_on_the_local_pool(ray_cluster, tmp_path):
    setup = StressSetup(episodes=3)
    tables = {}
    for name, executor in (("local", LocalExecutor(2)), ("ray", RayExecutor(2))):
        table, _ = run_stress(["manual"], ["paper"], setup, tmp_path / name, tmp_path / name, 2, executor=executor)
        tables[name] = table["rows"]
        assert len(list((tmp_path / name / "stress").rglob("seeds-*.json"))) == 1
    assert tables["ray"] == tables["local"]


@pytest.mark.slow
def test_a_table2_cell_trained_on_ray_has_the_weights_of_the_local_one(ray_cluster, tmp_path, monkeypatch):
    from wisemove_sumo.experiments.table2 import cells, train_cells

    monkeypatch.chdir(tmp_path)  # a relative --runs, as by default: the recorded command is the same too
    folders = {}
    for name, executor in (("local", LocalExecutor(1)), ("ray", RayExecutor(1))):
        (cell,) = cells(1, 200, Path(name), ["Stop"])[:1]
        reports: list[int] = []
        assert train_cells([cell], 1, lambda n, c, code, seen=reports: seen.append(code), executor) == []
        assert reports == [0] and cell.done
        folders[name] = cell.run_dir
    assert policy(folders["ray"]) == policy(folders["local"])
    local, ray = (json.loads((d / "evaluation.json").read_text()) for d in folders.values())
    assert ray["evaluation"] == local["evaluation"]
    commands = [json.loads((d / "config.json").read_text())["provenance"]["command"] for d in folders.values()]
    assert commands[0].replace("local/", "ray/") == commands[1]
    assert (folders["ray"] / "train.log").read_text()


@pytest.mark.slow
def test_a_table3_retraining_on_ray_comes_back_as_its_run_folder(ray_cluster, tmp_path):
    row = RowRun("without MCTS", trials=1, episodes=2, steps=64)
    events: list = []
    ended: list[tuple[int, int]] = []
    runs = tmp_path / "runs"
    done, written = run_row(
        row, runs, tmp_path / "results", 1, lambda k, code: ended.append((k, code)), events.append, RayExecutor(1)
    )
    assert done == 1 and written is not None and ended == [(0, 0)]
    assert events[:2] == [(0, "status", "training"), (0, "status", "testing")]
    assert sum(e[1] == "episode" for e in events) == 2
    folder = trials_folder(runs, *row.folder_args)
    run_dir = folder / "dqn-seed0-64"
    assert {"config.json", "evaluation.json", "model.zip"} <= {p.name for p in run_dir.iterdir()}
    assert (folder / "dqn-seed0.log").exists() and (folder / "trial-0.json").exists()
    command = json.loads((run_dir / "config.json").read_text())["provenance"]["command"]
    assert f"--run-dir {run_dir}" in command  # the driver's folder, not the worker's scratch one
