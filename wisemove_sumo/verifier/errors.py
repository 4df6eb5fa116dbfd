"""The verifier's errors: malformed formulas, unknown atoms, missing atoms, empty traces."""

from __future__ import annotations

import difflib
from collections.abc import Sequence

from wisemove_sumo.errors import WiseMoveError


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
        close = difflib.get_close_matches(name, known, n=1)
        if close:
            hint = f"did you mean {close[0]!r}?"
        else:
            shown = ", ".join(sorted(known)[:8]) + (", ..." if len(known) > 8 else "")
            hint = f"known atoms: {shown or '(none)'}"
        super().__init__(f"unknown atom {name!r}", text=text, column=column, expected="a known atom", hint=hint)


class MissingAtomError(WiseMoveError, KeyError):
    """Raised when a step's atom mapping, or an atom table, lacks an atom that was asked for."""

    def __init__(
        self, name: object, *, where: str = "the step's mapping", fix: str = "give every atom a bool"
    ) -> None:
        self.name = name
        super().__init__(f"atom {name!r} is missing from {where}; {fix}")

    def __str__(self) -> str:
        """Return the message itself, not KeyError's quoted repr of it."""
        return str(self.args[0])


class EmptyTraceError(WiseMoveError, RuntimeError):
    """Raised by finish() before any step(): LTLf gives no verdict on an empty trace."""

    def __init__(self) -> None:
        super().__init__("finish() called before any step(); LTLf traces are non-empty, step() at least once")
