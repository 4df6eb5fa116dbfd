"""Shared fixtures: one real SUMO world per test session (libsumo runs one simulation per process)."""

from __future__ import annotations

import pytest

from wisemove_sumo.world import World


@pytest.fixture(scope="session")
def world():
    """The session's World; tests reset it with their own seed or scenario."""
    with World() as w:
        yield w
