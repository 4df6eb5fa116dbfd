"""What a worker process reports to its parent while its task runs: each finished episode, what the
task does now, files for the parent to write.

A task calls `report_to_parent(event)` wherever it runs; in a worker of `reporting_pool` the event
goes to the parent's `on_event` through a `channel.EventChannel`, on Ray to the executor's batching
reporter (`connect_worker`), and in any other process nowhere. Reporting never changes what runs:
the same seeds give the same episodes in the same order.
"""

from __future__ import annotations

import multiprocessing
import sys
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor
from contextlib import contextmanager
from typing import Any, Protocol

from wisemove_sumo.execution.channel import ChannelSender, EventChannel

ProgressEvent = tuple[int, str, str]
"""What a worker of `reporting_pool` reports: (trial, kind, value); kind "episode" with the episode's
outcome as value, or "status" with a word on what the trial does now (e.g. "training")."""
WorkerEvent = tuple[int, str, Any]
"""What travels from a worker to its parent: a `ProgressEvent`, or an executor's own (e.g. files to write)."""


class EventSink(Protocol):
    """Where a worker's `report_to_parent` sends: a `channel.ChannelSender`, or on Ray the executor's
    batching reporter."""

    def put(self, event: WorkerEvent) -> None: ...


_to_parent: EventSink | None = None
"""In a worker of `reporting_pool` (or a Ray task): where its events go; None elsewhere."""


def connect_worker(sink: EventSink | None) -> None:
    """Sends this process's later `report_to_parent` events to `sink` (None: nowhere)."""
    global _to_parent
    _to_parent = sink


def _connect_to_channel(address: str | None, authkey: bytes) -> None:
    """The pool's worker initializer: reports go to the parent's channel (at `address`) on a
    connection of its own; nowhere when there is no channel."""
    connect_worker(ChannelSender(address, authkey) if address is not None else None)


def report_to_parent(event: WorkerEvent) -> None:
    """Sends `event` to the parent's `on_event` when this process is a worker of `reporting_pool`
    (elsewhere it does nothing)."""
    if _to_parent is not None:
        _to_parent.put(event)


@contextmanager
def reporting_pool(
    workers: int,
    on_event: Callable[[WorkerEvent], None] | None,
    max_tasks_per_child: int | None = None,
    preload: Sequence[str] = (),
) -> Iterator[ProcessPoolExecutor]:
    """A pool of `workers` forkserver processes (libsumo runs one simulation per process) whose tasks
    can `report_to_parent`; a thread of this process hands each event to `on_event` as it arrives.
    The events come on a `channel.EventChannel`, which a worker killed mid-report cannot block.

    `max_tasks_per_child` replaces a worker by a fresh process after that many tasks (bounded memory
    on long runs; Python 3.11+, ignored on 3.10). `preload`: modules the fork server imports once
    when it starts, so each worker forked from it starts with them (torch, SB3: seconds per worker);
    it counts only for the first pool of this process."""
    context = multiprocessing.get_context("forkserver")
    context.set_forkserver_preload(list(preload))
    channel = EventChannel(on_event) if on_event is not None else None
    channel_args = (channel.address, channel.authkey) if channel is not None else (None, b"")
    try:
        recycle = {"max_tasks_per_child": max_tasks_per_child} if max_tasks_per_child else {}
        if sys.version_info < (3, 11):  # no max_tasks_per_child before 3.11: the workers live as long as the pool
            recycle = {}
        with ProcessPoolExecutor(
            workers, mp_context=context, initializer=_connect_to_channel, initargs=channel_args, **recycle
        ) as pool:
            yield pool
    finally:  # the workers have exited: the channel hands on the last of their events, then stops
        if channel is not None:
            channel.close()
