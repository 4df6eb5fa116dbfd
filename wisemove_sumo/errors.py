"""Every error wisemove_sumo raises on purpose: one base, a class per failure, named for what went wrong.

Each class also subclasses the built-in exception its API promises (`ValueError` for bad input,
`KeyError` for a missing atom, `FileNotFoundError` for a missing file), so a caller that catches
the built-in one catches ours too. The command-line interface turns any `WiseMoveError` into a
one-line message and exit status 2.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable, Sequence


def close_match(word: str, choices: Iterable[str]) -> str | None:
    """The choice closest to a misspelt `word` (difflib's ratio >= 0.6), or None."""
    close = difflib.get_close_matches(word, list(choices), n=1)
    return close[0] if close else None


def did_you_mean(word: str, choices: Iterable[str]) -> str:
    """`" Did you mean 'x'?"` for the closest choice, or "" when nothing is close (append it to a message)."""
    match = close_match(word, choices)
    return f" Did you mean {match!r}?" if match else ""


class WiseMoveError(Exception):
    """Base of every error wisemove_sumo raises on purpose."""


# -- configuration and input -------------------------------------------------------------------
class ConfigError(WiseMoveError, ValueError):
    """Raised when a configuration (dataclass, JSON file or CLI value) is invalid."""


class ScenarioError(WiseMoveError, ValueError):
    """Raised when a scenario cannot be placed: overlap, off the network, unknown route, bad lane."""


class UnknownOptionError(ConfigError):
    """Raised when an option name is not one of the five options."""


class NetworkFileError(WiseMoveError, FileNotFoundError):
    """Raised when the SUMO network or route file is missing."""


class DataFileError(WiseMoveError, FileNotFoundError):
    """Raised when a file the package ships (options graph, model, network) cannot be found."""


class ModelFileError(WiseMoveError, FileNotFoundError):
    """Raised when a policy file is missing or is not a loadable SB3 model."""


class SumoBinaryError(WiseMoveError, FileNotFoundError):
    """Raised when an executable of the eclipse-sumo wheel (sumo, sumo-gui, netconvert) is missing."""


class NetconvertError(WiseMoveError, RuntimeError):
    """Raised when netconvert fails to build a network from its plain sources."""


# -- running the world --------------------------------------------------------------------------
class EpisodeOverError(WiseMoveError, RuntimeError):
    """Raised when `step` is called after the episode has ended, or before the first `reset`."""


class SnapshotError(WiseMoveError, ValueError):
    """Raised when restoring a snapshot that is released or belongs to another world."""


# -- the verifier --------------------------------------------------------------------------------
class LTLSyntaxError(WiseMoveError, ValueError):
    """Raised when a formula text is malformed.

    Attributes:
        text: The formula as given.
        column: 1-based column of the offending character.
        expected: What the parser expected at that column.
        hint: The likely fix, or None.
    """

    def __init__(self, problem: str, *, text: str, column: int, expected: str, hint: str | None = None) -> None:
        self.problem = problem
        self.text = text
        self.column = column
        self.expected = expected
        self.hint = hint
        message = f"{problem} at column {column}, expected {expected}"
        if hint:
            message += f"; {hint}"
        super().__init__(f"{message}\n  {text}\n  {' ' * (column - 1)}^")


class AmbiguousFormulaError(LTLSyntaxError):
    """Raised in strict mode when standard LTL and WiseMove's checker would read a formula differently.

    Attributes:
        readings: The fully parenthesised standard reading, then WiseMove's.
    """

    def __init__(self, *, text: str, column: int, operator: str, readings: tuple[str, str]) -> None:
        self.readings = readings
        super().__init__(
            f"ambiguous scope of {operator!r}",
            text=text,
            column=column,
            expected=f"parentheses around the operand of {operator!r}",
            hint=(
                f"standard LTL reads {readings[0]}, WiseMove's checker reads {readings[1]}; "
                "add parentheses, or parse with strict=False for the standard reading"
            ),
        )


class UnknownAtomError(LTLSyntaxError):
    """Raised when a formula names an atom outside the known atom set."""

    def __init__(self, name: str, *, text: str, column: int, known: Sequence[str]) -> None:
        self.name = name
        close = close_match(name, known)
        if close:
            hint = f"did you mean {close!r}?"
        else:
            shown = ", ".join(sorted(known)[:8]) + (", ..." if len(known) > 8 else "")
            hint = f"known atoms: {shown or '(none)'}"
        super().__init__(f"unknown atom {name!r}", text=text, column=column, expected="a known atom", hint=hint)


class MissingAtomError(WiseMoveError, KeyError):
    """Raised when a step's atom mapping, or an atom table, lacks an atom that was asked for."""

    def __init__(self, name: object, *, where: str = "the step's mapping", fix: str = "give every atom a bool") -> None:
        self.name = name
        super().__init__(f"atom {name!r} is missing from {where}; {fix}")

    def __str__(self) -> str:
        """Return the message itself, not KeyError's quoted repr of it."""
        return str(self.args[0])


class EmptyTraceError(WiseMoveError, RuntimeError):
    """Raised by finish() before any step(): LTLf gives no verdict on an empty trace."""

    def __init__(self) -> None:
        super().__init__("finish() called before any step(); LTLf traces are non-empty, step() at least once")


# -- recording and replay ------------------------------------------------------------------------
class RecordingError(WiseMoveError, ValueError):
    """Raised when a recording cannot be written or read: missing, corrupt or inconsistent files."""


class ReplayError(WiseMoveError, RuntimeError):
    """Raised when a replay cannot run: no display, Xvfb missing, sumo-gui failing."""


# -- the world (appended by the world's refactor) ------------------------------------------------
class BicycleParamsError(WiseMoveError, ValueError):
    """Raised when the ego's dynamics or size (`BicycleParams`) are invalid.

    Not a ConfigError: `json_config.from_mapping` passes ConfigErrors through as they are, and
    wraps other ValueErrors with the key path ("WorldConfig.ego: BicycleParams.a_max ..."), which
    names where the bad value sits in a nested config.
    """


class NetworkShapeError(WiseMoveError, ValueError):
    """Raised when a SUMO network is not the shape the world models (straight two-edge routes, a convex junction)."""


class UnsupportedJunctionError(NetworkShapeError):
    """Raised when a junction's SUMO type has no right-of-way rule in `world.junctions` (the message
    names the type and the modelled ones), or a movement through it cannot be driven."""


class InvalidActionError(WiseMoveError, ValueError):
    """Raised when the world is stepped with a non-finite control (a, rho)."""


class WorldClosedError(WiseMoveError, RuntimeError):
    """Raised when a closed World is used again."""


class MovementError(ConfigError):
    """Raised when a route through a junction names no movement its connections allow, or more than one
    (the message lists those that exist), or when turn shares are invalid."""


class StartRangeError(ConfigError):
    """Raised when a start range reaches farther upstream than a lane of the network goes (the message
    names the longest range that fits)."""


class CutoutError(WiseMoveError, ValueError):
    """Raised when a junction cannot be cut out of a network: an unknown junction, or a network file
    that is missing or not a SUMO network."""


class UnknownPackagedNameError(ConfigError):
    """Raised when a name is none of the packaged graphs, scenarios or models and no file is at that
    path (the message lists the packaged names)."""


class UnknownScenarioError(UnknownPackagedNameError):
    """Raised when a scenario name is none of the suite's files (the message lists them)."""


class MissingExtraError(WiseMoveError, ImportError):
    """Raised when a feature needs an optional dependency that is not installed (e.g. Ray for --ray)."""


class WorkerLostError(WiseMoveError, RuntimeError):
    """Raised when a task's worker process died on every attempt (killed, out of memory, a node lost)."""


# -- the command line's outputs and cluster --------------------------------------------------------
class OutputPathError(WiseMoveError, FileExistsError):
    """Raised before any work when a command could not write where it is told: a file where a folder
    is needed, or a result file that would be overwritten without `--force`."""


class ClusterUnreachableError(WiseMoveError, ConnectionError):
    """Raised when no Ray cluster answers at the `--ray` address within the connection timeout."""
