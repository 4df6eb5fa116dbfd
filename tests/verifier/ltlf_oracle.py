"""Test helpers: a direct LTLf evaluator (the oracle) and hypothesis strategies for formulas and traces."""

from __future__ import annotations

from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

from wisemove_sumo.verifier import (
    Always,
    And,
    Atom,
    Constant,
    Eventually,
    Formula,
    Implies,
    Next,
    Not,
    Or,
    Until,
)

ATOMS = ("a", "b", "c")
"""The atoms of random formulas; bit i of a random letter is ATOMS[i]."""

REPRODUCIBLE = settings(derandomize=True, deadline=None, suppress_health_check=[HealthCheck.too_slow])
"""Fixed examples, so CI sees the same cases every run."""


def holds(formula: Formula, trace: list[dict[str, bool]], i: int = 0) -> bool:
    """Whether the non-empty `trace` from position `i` satisfies `formula`, under LTLf (strong next)."""
    n = len(trace)
    match formula:
        case Constant(value):
            return value
        case Atom(name):
            return trace[i][name]
        case Not(operand):
            return not holds(operand, trace, i)
        case And(left, right):
            return holds(left, trace, i) and holds(right, trace, i)
        case Or(left, right):
            return holds(left, trace, i) or holds(right, trace, i)
        case Implies(left, right):
            return not holds(left, trace, i) or holds(right, trace, i)
        case Next(operand):
            return i + 1 < n and holds(operand, trace, i + 1)
        case Eventually(operand):
            return any(holds(operand, trace, j) for j in range(i, n))
        case Always(operand):
            return all(holds(operand, trace, j) for j in range(i, n))
        case Until(left, right):
            return any(holds(right, trace, j) and all(holds(left, trace, k) for k in range(i, j)) for j in range(i, n))
    raise TypeError(formula)


def letter(bits: int) -> dict[str, bool]:
    """The atom mapping of a bitmask over ATOMS."""
    return {name: bool(bits >> i & 1) for i, name in enumerate(ATOMS)}


_LEAVES = st.one_of(st.sampled_from([Atom(name) for name in ATOMS]), st.builds(Constant, st.booleans()))


def formulas(depth: int = 5) -> st.SearchStrategy[Formula]:
    """Random formulas over ATOMS, nested at most `depth` operators deep."""
    if depth == 0:
        return _LEAVES
    sub = formulas(depth - 1)
    return st.one_of(
        _LEAVES,
        *(st.builds(unary, sub) for unary in (Not, Next, Eventually, Always)),
        *(st.builds(binary, sub, sub) for binary in (And, Or, Implies, Until)),
    )


letters = st.integers(min_value=0, max_value=2 ** len(ATOMS) - 1)
"""Random letters, as bitmasks over ATOMS."""
