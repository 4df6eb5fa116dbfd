"""The executors give the same episodes wherever they run: one local process, a local pool, a Ray
cluster of 2 CPUs (started here with `ray.init(num_cpus=2)`), a Ray or local worker killed mid-run,
chunks recycled or not."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest

from wisemove_sumo.errors import MissingExtraError, WorkerLostError
from wisemove_sumo.execution import LocalExecutor, RayExecutor, evaluate_full, make_executor, split_seeds
from wisemove_sumo.execution import tasks as execution_tasks
from wisemove_sumo.resources import DEFAULT_GRAPH, MANUAL_GRAPH

ROOT = Path(__file__).resolve().parents[2]
SEEDS = [[2_000_000 + i for i in range(4)]]
"""One trial of four episodes (the manual rules are the fastest decider)."""


def episodes_json(trials: list[list[dict]]) -> str:
    return json.dumps(trials, sort_keys=True)


@pytest.fixture(scope="module")
def one_process() -> str:
    """The trial's episodes on one local worker process: the reference."""
    return episodes_json(evaluate_full(str(MANUAL_GRAPH), "manual", SEEDS, LocalExecutor(1)))


def test_seeds_split_into_consecutive_chunks_in_order():
    assert split_seeds([[1, 2, 3, 4, 5]], 2) == [(0, [1, 2, 3]), (0, [4, 5])]
    assert split_seeds([[1, 2], [3, 4]], 2) == [(0, [1, 2]), (1, [3, 4])]
    assert split_seeds([[1]], 4) == [(0, [1])]
    assert [s for _, chunk in split_seeds([list(range(10))], 3) for s in chunk] == list(range(10))
    assert split_seeds([[1, 2, 3, 4, 5]], 1, most=2) == [(0, [1, 2]), (0, [3, 4]), (0, [5])]
    assert split_seeds([[1, 2], [3]], 4, most=1) == [(0, [1]), (0, [2]), (1, [3])]


def test_an_mcts_chunk_plans_a_bounded_number_of_simulations():
    assert execution_tasks.mcts_chunk_size({"simulations": 100}) == 50
    assert execution_tasks.mcts_chunk_size({"simulations": 10_000}) == 1


def test_ray_with_two_workers_gives_the_episodes_of_one_local_process(ray_cluster, one_process):
    executor = RayExecutor(2)
    events: list[tuple[int, str]] = []
    trials = evaluate_full(str(MANUAL_GRAPH), "manual", SEEDS, executor, on_episode=lambda t, o: events.append((t, o)))
    assert episodes_json(trials) == one_process
    assert [e["seed"] for e in trials[0]] == SEEDS[0]
    assert len(events) == len(SEEDS[0])  # progress came back from the workers
    assert executor.stats.calls == 2 and executor.stats.retried == []


def test_a_killed_ray_worker_is_retried_and_every_episode_comes_once(ray_cluster, one_process, tmp_path, monkeypatch):
    marker = tmp_path / "died"
    real_chunk = execution_tasks.evaluate_chunk

    def dying_chunk(trial, graph, mode, seeds, *rest):
        """The second chunk's first attempt runs one episode, then its worker process dies."""
        if seeds[0] == SEEDS[0][2] and not marker.exists():
            real_chunk(trial, graph, mode, seeds[:1], *rest)
            marker.write_text(str(os.getpid()))
            os._exit(1)
        return real_chunk(trial, graph, mode, seeds, *rest)

    monkeypatch.setattr(execution_tasks, "evaluate_chunk", dying_chunk)
    retried: list[str] = []
    executor = RayExecutor(2, on_retry=retried.append)
    trials = evaluate_full(str(MANUAL_GRAPH), "manual", SEEDS, executor)
    assert marker.exists()  # a worker did die
    assert [e["seed"] for e in trials[0]] == SEEDS[0]  # every episode exactly once, in seed order
    assert episodes_json(trials) == one_process
    assert len(retried) == 1 and "retried (attempt 2)" in retried[0] and executor.stats.retried == retried


def pool_workers() -> list[int]:
    """The processes the fork server of this process forked: the local pool's workers."""
    children: dict[int, list[int]] = {}
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            parent = int(stat.read_text().rsplit(")", 1)[1].split()[1])  # the field after the state
        except (OSError, IndexError):
            continue
        children.setdefault(parent, []).append(int(stat.parent.name))
    servers = [p for p in children.get(os.getpid(), []) if b"forkserver" in Path(f"/proc/{p}/cmdline").read_bytes()]
    return [worker for server in servers for worker in children.get(server, [])]


LONG = [[2_000_000 + i for i in range(30)]]
"""One trial long enough (two chunks of 15 episodes) that a worker is surely killed mid-chunk."""


def test_a_killed_local_worker_is_retried_and_every_episode_comes_once():
    undisturbed = episodes_json(evaluate_full(str(MANUAL_GRAPH), "manual", LONG, LocalExecutor(2)))
    killed: list[int] = []

    def kill_one(_trial: int, _outcome: str) -> None:
        """At the first episode reported, SIGKILL a worker of the pool (both are mid-chunk)."""
        if not killed:
            killed.append(pool_workers()[0])
            os.kill(killed[0], signal.SIGKILL)

    retried: list[str] = []
    executor = LocalExecutor(2, on_retry=retried.append)
    trials = evaluate_full(str(MANUAL_GRAPH), "manual", LONG, executor, on_episode=kill_one)
    assert killed  # a worker did die
    assert [e["seed"] for e in trials[0]] == LONG[0]  # every episode exactly once, in seed order
    assert episodes_json(trials) == undisturbed
    assert retried and all("retried (attempt 2)" in line for line in retried) and executor.stats.retried == retried
    assert killed[0] not in executor.stats.peak_rss_kb  # its results were not kept


def die() -> None:
    os.kill(os.getpid(), signal.SIGKILL)


def test_a_call_whose_worker_always_dies_fails_after_its_retries():
    retried: list[str] = []
    with pytest.raises(WorkerLostError, match="lost its worker process 2 times"):
        LocalExecutor(1, max_retries=1, on_retry=retried.append).run(die, [()])
    assert retried == ["local: call 0 of die retried (attempt 2)"]


def test_workers_are_recycled_only_for_calls_that_grow_memory():
    for grows, processes in ((False, 1), (True, 3)):
        executor = LocalExecutor(1)
        pids = executor.run(os.getpid, [(), (), ()], grows_memory=grows)
        assert len(set(pids)) == processes and executor.stats.as_dict()["worker_processes"] == processes


def test_mcts_chunks_on_fresh_processes_give_the_episodes_of_one(monkeypatch):
    seeds, mcts = [[2_000_000, 2_000_001, 2_000_002]], {"simulations": 5, "rollout_depth": 1}
    whole = LocalExecutor(1)
    one_chunk = evaluate_full(str(DEFAULT_GRAPH), "mcts", seeds, whole, mcts)
    monkeypatch.setattr(execution_tasks, "MCTS_SIMULATIONS_PER_CHUNK", 10)  # chunks of 2 episodes
    cut = LocalExecutor(1)
    assert episodes_json(evaluate_full(str(DEFAULT_GRAPH), "mcts", seeds, cut, mcts)) == episodes_json(one_chunk)
    assert whole.stats.calls == 1 and cut.stats.calls == 2 and len(cut.stats.peak_rss_kb) == 2


def test_a_missing_ray_says_how_to_install_it(monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)  # `import ray` fails as if it were not installed
    with pytest.raises(MissingExtraError, match=r'pip install "wisemove_sumo\[cluster\]"'):
        make_executor(2, ray="local")
    assert isinstance(make_executor(2), LocalExecutor)  # the default needs no Ray


def test_a_command_with_ray_but_no_ray_ends_with_the_message(monkeypatch, capsys, tmp_path):
    from wisemove_sumo.cli import main

    monkeypatch.setitem(sys.modules, "ray", None)
    command = ["evaluate", "full", "--mode", "manual", "--graph", str(MANUAL_GRAPH), "--episodes", "1"]
    assert main([*command, "--ray", "local", "--out", str(tmp_path), "--no-progress"]) == 2
    assert 'pip install "wisemove_sumo[cluster]"' in capsys.readouterr().err
    assert not list(tmp_path.iterdir())  # nothing ran


def evaluate(out: Path, *args: str) -> dict:
    command = [sys.executable, "-m", "wisemove_sumo", "evaluate", "full", "--mode", "manual"]
    command += ["--graph", str(MANUAL_GRAPH), "--episodes", "4", "--no-progress", "--out", str(out), *args]
    subprocess.run(command, capture_output=True, text=True, check=True, cwd=ROOT)
    (report,) = out.glob("*.json")
    return json.loads(report.read_text())


def test_evaluate_full_with_two_local_workers_equals_one(tmp_path):
    one = evaluate(tmp_path / "one", "--workers", "1")
    two = evaluate(tmp_path / "two", "--workers", "2")
    assert json.dumps(one["episodes_detail"]) == json.dumps(two["episodes_detail"])
    assert one["result"] == two["result"] and one["trials"] == two["trials"]
    assert one["execution"]["calls"] == 1 and two["execution"]["calls"] == 2
    assert two["execution"]["peak_rss_mb_max"] > 0


def test_recordings_made_on_ray_are_the_files_of_a_local_run(tmp_path):
    evaluate(tmp_path / "here", "--record", str(tmp_path / "local"))
    report = evaluate(tmp_path / "there", "--record", str(tmp_path / "ray"), "--ray", "local", "--workers", "2")
    assert report["execution"]["executor"].startswith("ray")

    def files(folder: Path) -> dict[str, bytes]:
        return {p.name: p.read_bytes() for p in folder.iterdir()}

    local = files(tmp_path / "local")
    assert len(local) == 8 and files(tmp_path / "ray") == local  # FCD + sidecar of each of the 4 episodes


@pytest.mark.slow
def test_bench_cluster_reports_rates_and_ratios_of_one_run():
    command = [sys.executable, "-m", "wisemove_sumo", "bench", "cluster", "--episodes", "2", "--repeat", "1", "--json"]
    out = subprocess.run(command, capture_output=True, text=True, check=True, cwd=ROOT)
    figures = json.loads(out.stdout.strip().splitlines()[-1])
    for name in ("local", "ray"):
        assert figures[f"{name}_1_workers_episodes_per_s"] > 0 and figures[f"{name}_2_workers_episodes_per_s"] > 0
    assert figures["ray_over_local_2_workers"] == pytest.approx(
        figures["ray_2_workers_episodes_per_s"] / figures["local_2_workers_episodes_per_s"]
    )
