"""The process's one libsumo simulation, shared by the worlds of the process one at a time.

libsumo runs a single simulation per process (a second `start` silently replaces the first), so
`SumoSession` owns it. Several `World`s may live in one process (a training env and an evaluation
env, say): the session lends the simulation to one world at a time, and a world that hands it
over is parked as a snapshot and restored when it acts again (about 2 ms per switch; run worlds
that step in lockstep in separate processes instead, e.g. SB3's SubprocVecEnv).

Worlds of different set-ups (another network, say the two-way stop, or another dt) each have a
session of their own; one of them is live at a time. Acting in a world whose session is not live
parks the live session's world, closes SUMO and starts it with the other command line (a switch
between networks costs a SUMO start-up, about 40 ms measured with libsumo 1.28 against ~1 ms for a
reset; see `SumoSession.go_live`), so a training that mixes both junctions can run in one process.

A reset reloads the state saved right after start-up (about a millisecond) instead of
restarting SUMO (about 4 ms). Saved states carry SUMO's random number generator in full
(`world.sumo_rng`), so a reset starts every episode from the same SUMO state, generator included,
whatever ran before it in the process, and a restore puts the generator back too.
"""

from __future__ import annotations

import atexit
import contextlib
import json
import os
import shutil
import tempfile
from pathlib import Path
from typing import Protocol

import libsumo

from wisemove_sumo.resources import sumo_binary
from wisemove_sumo.world import sumo_rng
from wisemove_sumo.world.config import WorldConfig

SUMO_SEED = 0
"""SUMO's own seed (`--seed`), which also seeds its lane generator."""
SUMO_ERRORS = (libsumo.TraCIException, libsumo.FatalTraCIError)
# SUMO's loadState keeps about 0.4-0.5 KB a load in the process (measured with libsumo 1.28: +2.5 MB
# over 6,000 bare loads; reported upstream as eclipse/sumo issue 14659). Restarting the simulation
# does not give it back (measured: the same growth with a restart every 500 loads), so no restart
# policy is applied; a process is the unit that frees it (long MCTS evaluations run in worker
# processes). tests/world/test_snapshot.py bounds the rate.


class Tenant(Protocol):
    """What the session asks of a world when it takes the simulation away from it."""

    def park(self) -> None:
        """Save everything needed to continue later; the simulation is about to change hands."""


def state_directory() -> Path:
    """A fresh per-process folder for state files, on tmpfs where the machine has one."""
    base = "/dev/shm" if os.path.isdir("/dev/shm") and os.access("/dev/shm", os.W_OK) else None
    return Path(tempfile.mkdtemp(prefix=f"wisemove_sumo-{os.getpid()}-", dir=base))


QUIET_FLAGS = ("--no-step-log", "true", "--no-warnings", "true", "--duration-log.disable", "true")
"""SUMO flags of every run of the package (the world's, the replay's): no step log, warnings or run statistics."""


def base_command(binary: str, net_file: Path, route_file: Path, dt: float) -> list[str]:
    """The start of every SUMO command line of the package: executable, network, routes, step length [s]."""
    return [
        sumo_binary(binary),
        "--net-file",
        str(net_file),
        "--route-files",
        str(route_file),
        "--step-length",
        repr(dt),
    ]


WORLD_OPTIONS = (
    "--begin",
    "0",
    "--seed",
    str(SUMO_SEED),
    "--route-steps",
    "0",
    "--collision.action",
    "warn",
    "--collision.check-junctions",
    "true",
    "--collision.mingap-factor",
    "0",
    "--time-to-teleport",
    "-1",
    "--save-state.precision",
    "17",
    *sumo_rng.FLAGS,
    *QUIET_FLAGS,
)
"""The world's SUMO options after the network, routes and step length (see `sumo_command`)."""


def sumo_command(config: WorldConfig, binary: str = "sumo") -> list[str]:
    """The SUMO command line of the world: deterministic (fixed seed, no route look-ahead), collisions
    reported but left in place, no teleports, and state files at full precision (`--save-state.precision`
    defaults to 2 decimals, too coarse for a reload to continue bit for bit; 17 keeps every double)."""
    return [*base_command(binary, config.net_file, config.route_file, config.dt), *WORLD_OPTIONS]


class WarmUp(Protocol):
    """What brings a freshly started simulation to the state its resets go back to (a whole
    network's traffic run up to its begin time, say); its `repr` tells set-ups apart."""

    def __call__(self) -> None: ...


class SumoSession:
    """The simulation of one set-up (see module docstring). Get it with `SumoSession.join`."""

    _sessions: dict[tuple[str, ...], SumoSession] = {}  # noqa: RUF012  (the process's registry, by set-up)
    live: SumoSession | None = None
    """The session whose simulation libsumo runs now (None: none)."""

    @classmethod
    def join(cls, config: WorldConfig, extra_routes: dict[str, tuple[str, ...]]) -> SumoSession:
        """The process's session for this set-up (command line and extra routes), started on first use."""
        return cls.join_command(sumo_command(config), extra_routes)

    @classmethod
    def join_command(
        cls, command: list[str], extra_routes: dict[str, tuple[str, ...]], warm_up: WarmUp | None = None
    ) -> SumoSession:
        """The process's session for this command line, extra routes and warm-up, started on first use."""
        key = (*command, json.dumps(extra_routes, sort_keys=True), repr(warm_up))
        session = cls._sessions.get(key)
        if session is None or session.closed:
            session = cls._sessions[key] = cls(command, extra_routes, warm_up)
        session.members += 1
        return session

    def __init__(self, command: list[str], extra_routes: dict[str, tuple[str, ...]], warm_up: WarmUp | None = None):
        self.command = command
        self.extra_routes = extra_routes
        self.warm_up = warm_up
        """Run after start-up and the extra routes, before the state every reset goes back to is saved."""
        self.directory = state_directory()
        self.baseline = self.directory / "baseline.xml"
        self.starts = 0
        self.loads = 0
        """State loads since the last (re)start."""
        self.members = 0
        self.owner: Tenant | None = None
        self.closed = False
        atexit.register(self.close)
        try:
            self.go_live()
        except BaseException:
            self.close()
            raise

    def go_live(self) -> bool:
        """Makes this session's simulation the one libsumo runs; True if that took a (re)start.

        The live session's world, if any, is parked first (its snapshot lives in that session's
        folder), and that session waits, closed in SUMO, until one of its worlds acts again."""
        live = SumoSession.live
        if live is self:
            return False
        if live is not None:
            live.suspend()
        self._start()
        SumoSession.live = self
        return True

    def suspend(self) -> None:
        """Parks the owner and closes SUMO; `go_live` brings the simulation back."""
        if self.owner is not None:
            self.owner.park()
            self.owner = None
        with contextlib.suppress(*SUMO_ERRORS):
            libsumo.close()
        if SumoSession.live is self:
            SumoSession.live = None

    def _start(self) -> None:
        libsumo.start(self.command)
        for route_id, edges in self.extra_routes.items():
            libsumo.route.add(route_id, list(edges))
        if self.warm_up is not None:
            self.warm_up()
        libsumo.simulation.saveState(str(self.baseline))
        sumo_rng.write_full_lane_state(self.baseline, SUMO_SEED)
        libsumo.simulation.loadState(str(self.baseline))
        self.starts += 1
        self.loads = 0

    def acquire(self, tenant: Tenant) -> bool:
        """Makes `tenant` the user of the simulation; True if it was someone else's (or no one's),
        or it had to be started again for this session."""
        self.go_live()
        if self.owner is tenant:
            return False
        if self.owner is not None:
            self.owner.park()
        self.owner = tenant
        return True

    def load(self, path: Path) -> None:
        """Loads a saved state; restarts SUMO first if the simulation has failed."""
        try:
            sumo_rng.empty_network()
            libsumo.simulation.loadState(str(path))
        except SUMO_ERRORS:
            self.restart()
            libsumo.simulation.loadState(str(path))
        self.loads += 1

    def reset(self) -> None:
        """Back to the empty network at time 0."""
        self.load(self.baseline)

    def restart(self) -> None:
        """Closes and starts SUMO again (after an error), live."""
        if not self.go_live():
            with contextlib.suppress(*SUMO_ERRORS):
                libsumo.close()
            self._start()

    def leave(self, tenant: Tenant) -> None:
        """A world is done with the session; the last one to leave closes it."""
        if self.owner is tenant:
            self.owner = None
        self.members -= 1
        if self.members <= 0:
            self.close()

    def close(self) -> None:
        """Ends the simulation and removes its state files; safe to call twice."""
        if self.closed:
            return
        self.closed = True
        if SumoSession.live is self:
            SumoSession.live = None
            with contextlib.suppress(*SUMO_ERRORS):
                libsumo.close()
        shutil.rmtree(self.directory, ignore_errors=True)
        atexit.unregister(self.close)
