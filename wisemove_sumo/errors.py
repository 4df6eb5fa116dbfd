"""The exception hierarchy: one base, a class per failure, each named for what went wrong."""

from __future__ import annotations


class WiseMoveError(Exception):
    """Base of every error wisemove_sumo raises on purpose."""


class ConfigError(WiseMoveError, ValueError):
    """Raised when a configuration (dataclass, JSON file or CLI value) is invalid."""


class ScenarioError(WiseMoveError, ValueError):
    """Raised when a scenario cannot be placed: overlap, off the network, unknown route, bad lane."""


class NetworkFileError(WiseMoveError, FileNotFoundError):
    """Raised when the SUMO network or route file is missing."""
