"""The executors: run module-level functions on worker processes, here or on a Ray cluster.

    executor = make_executor(workers=2)                      # the local process pool
    executor = make_executor(workers=2, ray="local")         # a Ray cluster started on this machine
    results = executor.run(fn, [(arg, ...), ...], on_event=..., on_done=...)

`run` calls `fn(*args)` once per tuple on a worker and returns the results in call order;
`on_done(index, result)` is called in this process as each call ends (in completion order), and
`on_event(event)` with each `ProgressEvent` a call sends through `reporting.report_to_parent`, and
the files a call sends with `send_files` are written here (atomically) as they arrive. A call whose
worker process dies is run again on a fresh one, up to `max_retries` times. Calls that grow their
process's memory (`grows_memory`, the default: SUMO keeps about 0.5 KB per `loadState`, so MCTS
grows by hours) get a fresh process after `recycle_after` of them (the local pool's
`max_tasks_per_child`, Ray's `max_calls`); the others keep their workers warm. Each call's peak RSS
is kept in `stats` (the figure of bounded memory).
"""

from __future__ import annotations

import argparse
import os
import resource
import socket
import sys
import time
from abc import ABC, abstractmethod
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from wisemove_sumo.errors import ClusterUnreachableError, ConfigError, MissingExtraError, WorkerLostError
from wisemove_sumo.execution.reporting import (
    ProgressEvent,
    WorkerEvent,
    connect_worker,
    report_to_parent,
    reporting_pool,
)
from wisemove_sumo.provenance import atomic_path

RAY_EXTRA = 'pip install "wisemove_sumo[cluster]"'
"""How to get Ray, as the error of a missing Ray says."""
RAY_CONNECT_TIMEOUT_S = 15.0
"""How long a cluster's address may take to answer (`--ray-timeout`); Ray alone retries for minutes."""
ATTEMPT = "_attempt"
"""The event kind a Ray task sends as it starts (two of one task: it was retried); never forwarded."""
FILES = "_files"
"""The event kind of `send_files`: (-1, FILES, (folder, files)), written by the driver; never forwarded."""
PRELOAD = ("wisemove_sumo.execution.tasks", "stable_baselines3")
"""What the local pool's fork server imports once, so its workers start without importing it (~2 s each)."""

Files = dict[str, bytes]
"""Files by their path inside a folder (posix), e.g. "model.zip", "checkpoints/model_5_steps.zip"."""


def send_files(folder: str, files: Files) -> None:
    """On a worker: has the driver write `files` into `folder` (a path as the driver sees it) now, not
    when the call ends (a checkpoint, a recording); does nothing outside a worker."""
    if files:
        report_to_parent((-1, FILES, (folder, files)))


def write_files(folder: Path, files: Files) -> None:
    """Writes `files` into `folder` in their order, each atomically (a reader sees a file whole or not
    at all)."""
    for name, data in files.items():
        target = folder / name
        target.parent.mkdir(parents=True, exist_ok=True)
        with atomic_path(target) as tmp:
            Path(tmp).write_bytes(data)


@dataclass
class TaskStats:
    """What the executor saw of its calls: their worker processes, peak memory and retries."""

    calls: int = 0
    peak_rss_kb: dict[int, int] = field(default_factory=dict)
    """Per worker process id: the largest peak RSS (VmHWM, kB) a call on it ended with."""
    retried: list[str] = field(default_factory=list)
    """One line per retry: which call, which attempt."""

    def as_dict(self) -> dict[str, Any]:
        peaks = sorted(self.peak_rss_kb.values())
        return {
            "calls": self.calls,
            "worker_processes": len(peaks),
            "peak_rss_mb_max": round(peaks[-1] / 1024, 1) if peaks else None,
            "peak_rss_mb_mean": round(sum(peaks) / len(peaks) / 1024, 1) if peaks else None,
            "retried": list(self.retried),
        }


def _peak_rss_kb() -> int:
    """This process's peak resident set size in kB (VmHWM; ru_maxrss where /proc is missing)."""
    try:
        with open(f"/proc/{os.getpid()}/status") as status:
            for line in status:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1])
    except OSError:
        pass
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return peak // 1024 if sys.platform == "darwin" else peak


def _call(fn: Callable[..., Any], args: tuple) -> tuple[Any, int, int]:
    """On a worker: `fn(*args)` with the worker's pid and peak RSS after it."""
    result = fn(*args)
    return result, os.getpid(), _peak_rss_kb()


class _QueueReporter:
    """A worker's `report_to_parent` target on Ray: sends its events to the driver's Ray queue in
    batches, at most one actor call every `BATCH_SECONDS` (an actor call per event cost Ray about a
    tenth of two busy cores at ~100 episodes a second), without waiting for them (calls from one
    worker arrive in order); `flush` sends the rest and waits until every event is in the queue."""

    BATCH_SECONDS = 0.25

    def __init__(self, queue: Any) -> None:
        self.queue = queue
        self.batch: list[WorkerEvent] = []
        self.last_sent = time.monotonic()
        self.sent: list[Any] = []

    def put(self, event: WorkerEvent) -> None:
        self.batch.append(event)
        if time.monotonic() - self.last_sent >= self.BATCH_SECONDS:
            self._send()

    def _send(self) -> None:
        if self.batch:
            self.sent.append(self.queue.actor.put_nowait_batch.remote(self.batch))
            self.batch = []
        self.last_sent = time.monotonic()

    def flush(self) -> None:
        import ray

        self._send()
        ray.get(self.sent)
        self.sent.clear()


def _ray_call(index: int, fn: Callable[..., Any], args: tuple, queue: Any) -> tuple[Any, int, int]:
    """On a Ray worker: reports the attempt, connects `report_to_parent` to the driver's queue, runs the
    call; its events are all in the queue before its result returns."""
    reporter = _QueueReporter(queue)
    reporter.put((index, ATTEMPT, ""))
    reporter.flush()  # in the queue before the work starts: a worker dying later still counts as an attempt
    connect_worker(reporter)
    try:
        return _call(fn, args)
    finally:
        connect_worker(None)
        reporter.flush()


class Executor(ABC):
    """Runs calls of module-level functions on worker processes (libsumo: one simulation per process)."""

    name: str
    remote: bool
    """Whether the workers may lack this machine's file system (then results must come back as data)."""

    def __init__(
        self,
        workers: int,
        recycle_after: int | None = 1,
        max_retries: int = 3,
        on_retry: Callable[[str], None] | None = None,
    ) -> None:
        self.workers = workers
        """How many calls run at once here; how many chunks a trial is split into (`tasks.split_seeds`)."""
        self.recycle_after = recycle_after
        """Calls that grow memory after which a worker process is replaced by a fresh one (None: never)."""
        self.max_retries = max_retries
        """How many times a call whose worker process died is run again."""
        self.on_retry = on_retry or (lambda line: print(line, file=sys.stderr, flush=True))
        self.stats = TaskStats()

    def _record(self, pid: int, rss_kb: int) -> None:
        self.stats.calls += 1
        self.stats.peak_rss_kb[pid] = max(rss_kb, self.stats.peak_rss_kb.get(pid, 0))

    def _lost(self, index: int, fn: Callable[..., Any]) -> WorkerLostError:
        """The error of a call whose worker process died on each of its attempts."""
        return WorkerLostError(
            f"{self.name}: call {index} of {fn.__name__} lost its worker process {self.max_retries + 1} times "
            "(killed, out of memory?); check the workers' memory and logs (docs/cluster.md), then run the "
            "command again: finished work is kept."
        )

    def _retried(self, index: int, fn: Callable[..., Any], attempt: int) -> None:
        """Reports the retry of call `index`, or raises when it has had all its attempts."""
        if attempt > self.max_retries + 1:
            raise self._lost(index, fn)
        line = f"{self.name}: call {index} of {fn.__name__} retried (attempt {attempt})"
        self.stats.retried.append(line)
        self.on_retry(line)

    def _handler(self, on_event: Callable[[ProgressEvent], None] | None) -> Callable[[WorkerEvent], None]:
        """What the driver does with a worker's event: writes sent files, forwards progress events."""

        def handle(event: WorkerEvent) -> None:
            if event[1] == FILES:
                folder, files = event[2]
                write_files(Path(folder), files)
            elif on_event is not None:
                on_event(event)

        return handle

    @abstractmethod
    def run(
        self,
        fn: Callable[..., Any],
        calls: Sequence[tuple],
        on_event: Callable[[ProgressEvent], None] | None = None,
        on_done: Callable[[int, Any], None] | None = None,
        grows_memory: bool = True,
    ) -> list[Any]:
        """`fn(*args)` for each args of `calls` on the workers; the results in call order.
        `grows_memory`: the calls grow their process's memory (MCTS), so their workers are recycled."""

    def _recycle(self, grows_memory: bool) -> int | None:
        """Calls after which a worker process is replaced in this run (None: never)."""
        return self.recycle_after if grows_memory else None

    def describe(self) -> str:
        return f"{self.name}, {self.workers} worker(s)"


class LocalExecutor(Executor):
    """A pool of `workers` forkserver processes on this machine (`reporting.reporting_pool`); a call
    whose worker process dies is run again on a fresh pool (finished calls are kept)."""

    name = "local"
    remote = False

    def run(
        self,
        fn: Callable[..., Any],
        calls: Sequence[tuple],
        on_event: Callable[[ProgressEvent], None] | None = None,
        on_done: Callable[[int, Any], None] | None = None,
        grows_memory: bool = True,
    ) -> list[Any]:
        results: list[Any] = [None] * len(calls)
        attempts = [0] * len(calls)
        todo = list(range(len(calls)))
        while todo:
            lost, left = self._run_pool(fn, calls, todo, attempts, results, on_event, on_done, grows_memory)
            for index in lost:
                self._retried(index, fn, attempts[index] + 1)
            todo = lost + left
        return results

    def _run_pool(
        self,
        fn: Callable[..., Any],
        calls: Sequence[tuple],
        todo: list[int],
        attempts: list[int],
        results: list[Any],
        on_event: Callable[[ProgressEvent], None] | None,
        on_done: Callable[[int, Any], None] | None,
        grows_memory: bool,
    ) -> tuple[list[int], list[int]]:
        """Runs the calls `todo` on one pool, at most `workers` at a time (so a call in flight has a
        worker: its attempt counts) until a worker process dies; returns the calls it lost (in call
        order) and those it never started."""
        from concurrent.futures import FIRST_COMPLETED, Future, wait
        from concurrent.futures.process import BrokenProcessPool

        waiting, lost = list(todo), list[int]()
        running: dict[Future, int] = {}
        pool_size = min(self.workers, len(todo))
        with reporting_pool(pool_size, self._handler(on_event), self._recycle(grows_memory), PRELOAD) as pool:
            while waiting or running:
                while waiting and len(running) < pool_size and not lost:
                    index = waiting.pop(0)
                    attempts[index] += 1
                    running[pool.submit(_call, fn, calls[index])] = index
                if not running:
                    break  # a worker died: start what is left on a fresh pool
                finished, _ = wait(running, return_when=FIRST_COMPLETED)
                for future in finished:
                    index = running.pop(future)
                    try:
                        result, pid, rss = future.result()
                    except BrokenProcessPool:
                        lost.append(index)
                        continue
                    self._record(pid, rss)
                    results[index] = result
                    if on_done is not None:
                        on_done(index, result)
        return sorted(lost), waiting


def import_ray() -> Any:
    """Ray, or a MissingExtraError that says how to install it."""
    try:
        import ray
    except ImportError as error:
        raise MissingExtraError(
            f"--ray needs Ray, which is not installed: {RAY_EXTRA} (or pip install 'ray[default]')."
        ) from error
    return ray


def _host_port(address: str) -> tuple[str, int]:
    """HOST and PORT of a `--ray` address `HOST:PORT` (or Ray Client's `ray://HOST:PORT`)."""
    host, _, port = address.removeprefix("ray://").rpartition(":")
    if not host or not port.isdigit() or not 0 < int(port) < 65536:
        raise ConfigError(f"--ray takes auto, local or HOST:PORT (e.g. 10.0.0.5:6379), got {address!r}.")
    return host.strip("[]"), int(port)


def check_ray_address(address: str, timeout: float = RAY_CONNECT_TIMEOUT_S) -> None:
    """Refuses a `--ray HOST:PORT` where nothing accepts a connection within `timeout` seconds, before
    `ray.init`, which would retry for minutes printing "Failed to connect to GCS"; `auto` and `local`
    are Ray's to resolve.

    Raises:
        ConfigError: the address is not HOST:PORT.
        ClusterUnreachableError: nothing answers there in time.
    """
    if address in ("auto", "local"):
        return
    host, port = _host_port(address)
    try:
        socket.create_connection((host, port), timeout=timeout).close()
    except OSError as error:
        reason = error.strerror or str(error) or type(error).__name__
        raise ClusterUnreachableError(
            f"no Ray cluster answers at --ray {address} within {timeout:g} s ({reason}); start one there "
            f"(`ray start --head --port {port}`), or use --ray local to start one on this machine."
        ) from None


class RayExecutor(Executor):
    """Each call a Ray task of `cpus_per_task` CPUs, retried up to `max_retries` times when its worker
    dies, its worker process replaced after `recycle_after` calls (Ray's `max_calls`).

    `address`: "local" starts a cluster on this machine with `workers` CPUs (`ray.init(num_cpus=...)`);
    "auto" joins the cluster running here (`ray start --head`); anything else is a cluster's address,
    which must answer within `connect_timeout` seconds (`check_ray_address`). A cluster already
    initialised in this process (e.g. by a test) is used as it is."""

    name = "ray"
    remote = True

    def __init__(
        self,
        workers: int,
        address: str = "local",
        recycle_after: int | None = 1,
        max_retries: int = 3,
        cpus_per_task: float = 1,
        on_retry: Callable[[str], None] | None = None,
        connect_timeout: float = RAY_CONNECT_TIMEOUT_S,
    ) -> None:
        super().__init__(workers, recycle_after, max_retries, on_retry)
        self.address = address
        self.cpus_per_task = cpus_per_task
        self._queue: Any = None
        self._tasks: dict[bool, Any] = {}
        self.ray = import_ray()
        if not self.ray.is_initialized():
            if address == "local":
                self.ray.init(num_cpus=workers, include_dashboard=False, log_to_driver=False)
            else:
                self._join(address, connect_timeout)

    def _join(self, address: str, connect_timeout: float) -> None:
        check_ray_address(address, connect_timeout)
        try:
            self.ray.init(address=address, log_to_driver=False)
        except ConnectionError as error:  # `auto` with no cluster running here
            raise ClusterUnreachableError(f"no Ray cluster at --ray {address}: {error}") from None

    def describe(self) -> str:
        return f"ray ({self.address}), {self.workers} worker(s)"

    def run(
        self,
        fn: Callable[..., Any],
        calls: Sequence[tuple],
        on_event: Callable[[ProgressEvent], None] | None = None,
        on_done: Callable[[int, Any], None] | None = None,
        grows_memory: bool = True,
    ) -> list[Any]:
        ray = self.ray
        from ray.exceptions import NodeDiedError, OutOfMemoryError, WorkerCrashedError

        results: list[Any] = [None] * len(calls)
        if not calls:
            return results
        queue = self._event_queue()
        task = self._task(grows_memory)
        attempts = [0] * len(calls)
        handle = self._handler(on_event)

        def drain() -> None:
            waiting = queue.qsize()
            for event in queue.get_nowait_batch(waiting) if waiting else ():
                if event[1] == ATTEMPT:
                    attempts[event[0]] += 1
                    if attempts[event[0]] > 1:
                        self._retried(event[0], fn, attempts[event[0]])
                else:
                    handle(event)

        refs = {task.remote(i, fn, args, queue): i for i, args in enumerate(calls)}
        pending = list(refs)
        try:
            while pending:
                ready, pending = ray.wait(pending, num_returns=1, timeout=0.2)
                drain()
                for ref in ready:
                    index = refs[ref]
                    try:
                        result, pid, rss = ray.get(ref)
                    except (WorkerCrashedError, NodeDiedError, OutOfMemoryError) as error:
                        raise self._lost(index, fn) from error
                    self._record(pid, rss)
                    results[index] = result
                    if on_done is not None:
                        on_done(index, result)
            drain()
        finally:
            if pending:  # stopped early: its tasks' late events must not reach the next run
                for ref in pending:
                    ray.cancel(ref, force=True)
                ray.kill(queue.actor)
                self._queue = None
        return results

    def _event_queue(self) -> Any:
        """The Ray queue the workers' events come through, kept between runs (an actor takes ~1 s to start)."""
        if self._queue is None:
            from ray.util.queue import Queue

            self._queue = Queue(actor_options={"num_cpus": 0})
        return self._queue

    def _task(self, grows_memory: bool) -> Any:
        """`_ray_call` as a Ray task, its worker process recycled when the calls grow memory."""
        if grows_memory not in self._tasks:
            self._tasks[grows_memory] = self.ray.remote(
                num_cpus=self.cpus_per_task, max_retries=self.max_retries, max_calls=self._recycle(grows_memory) or 0
            )(_ray_call)
        return self._tasks[grows_memory]


def make_executor(
    workers: int = 1,
    ray: str | None = None,
    recycle_after: int | None = 1,
    connect_timeout: float = RAY_CONNECT_TIMEOUT_S,
) -> Executor:
    """The local pool of `workers` processes, or (`ray` an address, "auto" or "local") a RayExecutor
    (a cluster's address given `connect_timeout` seconds to answer)."""
    if ray is None:
        return LocalExecutor(workers, recycle_after)
    if not ray:
        raise ConfigError("--ray needs an address: auto, local or HOST:PORT.")
    return RayExecutor(workers, ray, recycle_after, connect_timeout=connect_timeout)


def _seconds(text: str) -> float:
    """An argparse type: a duration in seconds, > 0."""
    try:
        value = float(text)
    except ValueError:
        value = 0.0
    if not value > 0:
        raise argparse.ArgumentTypeError(f"must be a number of seconds > 0, got {text!r}")
    return value


def add_executor_arguments(parser: argparse.ArgumentParser) -> None:
    """Adds `--ray ADDRESS` and `--ray-timeout S` (the executor; `--workers` is the command's own)."""
    parser.add_argument(
        "--ray",
        metavar="ADDRESS",
        help="run the work as Ray tasks: auto (a running cluster), local (start one here) or HOST:PORT "
        f"(needs {RAY_EXTRA}; see docs/cluster.md)",
    )
    parser.add_argument(
        "--ray-timeout",
        type=_seconds,
        default=RAY_CONNECT_TIMEOUT_S,
        metavar="S",
        help=f"seconds a --ray HOST:PORT may take to answer (default {RAY_CONNECT_TIMEOUT_S:g})",
    )
