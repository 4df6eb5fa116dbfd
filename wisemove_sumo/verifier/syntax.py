"""Formula syntax trees as the user wrote them: immutable, hashable, printed fully parenthesised."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar


@dataclass(frozen=True)
class Constant:
    """`true` or `false`."""

    value: bool

    def __str__(self) -> str:
        return "true" if self.value else "false"


@dataclass(frozen=True)
class Atom:
    """An atomic proposition, true or false in each state, e.g. `in_stop_region`."""

    name: str

    def __str__(self) -> str:
        return self.name


@dataclass(frozen=True)
class _Unary:
    operand: Formula
    symbol: ClassVar[str]

    def __str__(self) -> str:
        return f"({self.symbol} {self.operand})"


@dataclass(frozen=True)
class _Binary:
    left: Formula
    right: Formula
    symbol: ClassVar[str]

    def __str__(self) -> str:
        return f"({self.left} {self.symbol} {self.right})"


@dataclass(frozen=True)
class Not(_Unary):
    """`not p`."""

    symbol = "not"


@dataclass(frozen=True)
class Next(_Unary):
    """`X p`: there is a next state and p holds there (strong next)."""

    symbol = "X"


@dataclass(frozen=True)
class Eventually(_Unary):
    """`F p`: p holds now or in some later state of the trace."""

    symbol = "F"


@dataclass(frozen=True)
class Always(_Unary):
    """`G p`: p holds now and in every later state of the trace."""

    symbol = "G"


@dataclass(frozen=True)
class And(_Binary):
    """`p and q`."""

    symbol = "and"


@dataclass(frozen=True)
class Or(_Binary):
    """`p or q`."""

    symbol = "or"


@dataclass(frozen=True)
class Implies(_Binary):
    """`p => q`."""

    symbol = "=>"


@dataclass(frozen=True)
class Until(_Binary):
    """`p U q`: q holds at some state, and p at every state before it."""

    symbol = "U"


Formula = Constant | Atom | Not | Next | Eventually | Always | And | Or | Implies | Until
"""Any formula tree."""


def atoms_of(formula: Formula) -> frozenset[str]:
    """Return the names of the atoms a formula mentions."""
    if isinstance(formula, Atom):
        return frozenset((formula.name,))
    if isinstance(formula, _Unary):
        return atoms_of(formula.operand)
    if isinstance(formula, _Binary):
        return atoms_of(formula.left) | atoms_of(formula.right)
    return frozenset()


def is_propositional(formula: Formula) -> bool:
    """Return True when the formula has no temporal operator (it can be read on one state)."""
    if isinstance(formula, (Next, Eventually, Always, Until)):
        return False
    if isinstance(formula, _Unary):
        return is_propositional(formula.operand)
    if isinstance(formula, _Binary):
        return is_propositional(formula.left) and is_propositional(formula.right)
    return True
