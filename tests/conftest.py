"""Shared fixtures: one real SUMO world per test session (libsumo runs one simulation per process),
and a local Ray cluster per test module that needs one."""

from __future__ import annotations

import pytest

from wisemove_sumo.world import World


@pytest.fixture(scope="session")
def world():
    """The session's World; tests reset it with their own seed or scenario."""
    with World() as w:
        yield w


@pytest.fixture(scope="module")
def ray_cluster():
    """A local Ray cluster of 2 CPUs (as a CI machine has), one per test module that asks for it."""
    ray = pytest.importorskip("ray")
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield ray
    ray.shutdown()
