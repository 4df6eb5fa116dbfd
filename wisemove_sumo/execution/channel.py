"""Events from worker processes to their parent, on one socket connection per worker.

A `multiprocessing.Queue` does not survive a worker killed while it reports (the executors kill
nothing, but the kernel's OOM killer and users do, and a lost call is retried): the queue's writers
share one lock, taken by each process's feeder thread around every write, and a process killed while
it held the lock never releases it. Every later report then waits forever, and so does the parent's
end of the pool (measured with a worker killed while it reported in a loop: the pool's end hung in
5 of 5 runs, and with this channel in none of 8). Here each worker writes to its own connection, so
a killed worker takes only its own unfinished message with it.
"""

from __future__ import annotations

import logging
import os
import queue
import threading
from collections.abc import Callable
from multiprocessing.connection import Client, Connection, Listener
from typing import Any

__all__ = ["ChannelSender", "EventChannel"]

log = logging.getLogger(__name__)

_END = object()
"""Put by `close` after the last worker event: the dispatcher stops at it."""


class ChannelSender:
    """A worker's end: `put` sends one event (any picklable value) to the parent."""

    def __init__(self, address: str, authkey: bytes) -> None:
        self._connection = Client(address, family="AF_UNIX", authkey=authkey)

    def put(self, event: Any) -> None:
        self._connection.send(event)


class EventChannel:
    """The parent's end: accepts the workers' connections and hands every event they send to
    `on_event`, one at a time, on one thread of this process (each worker's in the order it sent them).

    Workers connect with `ChannelSender(channel.address, channel.authkey)`; the connection is made
    (authenticated) only once this end has accepted it. `close()`, called once the workers have
    exited, returns after every event they sent has been handled.
    """

    def __init__(self, on_event: Callable[[Any], None]) -> None:
        self.authkey = os.urandom(32)
        self._listener = Listener(family="AF_UNIX", authkey=self.authkey)
        self.address: str = self._listener.address
        self._on_event = on_event
        self._events: queue.SimpleQueue[Any] = queue.SimpleQueue()
        self._readers: list[threading.Thread] = []
        self._closing = False
        self._acceptor = threading.Thread(target=self._accept, name="worker-channel-accept", daemon=True)
        self._dispatcher = threading.Thread(target=self._dispatch, name="worker-channel-events", daemon=True)
        self._acceptor.start()
        self._dispatcher.start()

    def _accept(self) -> None:
        while True:
            try:
                connection = self._listener.accept()
            except Exception as error:  # any failed handshake loses one peer only; `close` needs this thread
                log.warning("worker channel: a worker's connection failed before it was made: %r", error)
                continue
            if self._closing:  # close()'s own connection: every worker has connected before it
                connection.close()
                return
            reader = threading.Thread(target=self._read, args=(connection,), name="worker-channel-read", daemon=True)
            reader.start()
            self._readers.append(reader)

    def _read(self, connection: Connection) -> None:
        with connection:
            while True:
                try:
                    event = connection.recv()
                except (EOFError, OSError):  # the worker exited, or was killed mid-message
                    return
                self._events.put(event)

    def _dispatch(self) -> None:
        while (event := self._events.get()) is not _END:
            self._on_event(event)

    def close(self) -> None:
        """Waits until the events of every worker (all exited) are handled, then stops the threads."""
        self._closing = True
        if self._acceptor.is_alive():  # it only ends at this connection, but never wait on a dead one
            Client(self.address, family="AF_UNIX", authkey=self.authkey).close()
            self._acceptor.join()
        for reader in self._readers:
            reader.join()
        self._events.put(_END)
        self._dispatcher.join()
        self._listener.close()
