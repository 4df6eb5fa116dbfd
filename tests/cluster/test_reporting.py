"""Worker events reach the parent, and a worker killed while it reports blocks no one (the
multiprocessing.Queue that `reporting_pool` used before hung there: the end of the pool waited
forever for a write lock the killed process held)."""

from __future__ import annotations

import contextlib
import os
import signal
import threading
from concurrent.futures.process import BrokenProcessPool

from wisemove_sumo.execution import reporting

PAYLOAD = "x" * 3000
"""An event about the size of a FILES event's small files: its writes keep a writer busy."""


def report_forever() -> None:
    while True:
        reporting.report_to_parent((0, "episode", PAYLOAD))


def report(count: int) -> int:
    for i in range(count):
        reporting.report_to_parent((os.getpid(), "episode", str(i)))
    return os.getpid()


def test_every_event_of_every_worker_arrives_in_its_order():
    events: list[tuple] = []
    with reporting.reporting_pool(2, events.append) as pool:
        pids = [f.result() for f in [pool.submit(report, 500) for _ in range(4)]]
    for pid in set(pids):
        mine = [int(value) for sender, _, value in events if sender == pid]
        assert mine == [i for _ in range(pids.count(pid)) for i in range(500)]
    assert len(events) == 2000


def test_a_worker_killed_while_it_reports_does_not_block_the_pool():
    events: list[tuple] = []
    enough = threading.Event()

    def on_event(event: tuple) -> None:
        events.append(event)
        if len(events) == 2000:
            enough.set()

    def run_pool() -> None:
        with reporting.reporting_pool(2, on_event) as pool:
            futures = [pool.submit(report_forever) for _ in range(2)]
            enough.wait()
            os.kill(next(iter(pool._processes)), signal.SIGKILL)  # both workers are reporting
            for future in futures:
                with contextlib.suppress(BrokenProcessPool):
                    future.result()

    thread = threading.Thread(target=run_pool, daemon=True)
    thread.start()
    thread.join(timeout=300)  # a hang detector, not a time limit: this takes about a second
    assert not thread.is_alive(), "the pool did not end after a worker was killed while reporting"
    assert len(events) >= 2000 and all(event == (0, "episode", PAYLOAD) for event in events)
