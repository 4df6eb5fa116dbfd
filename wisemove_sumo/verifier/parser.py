"""A Pratt parser for WiseMove's LTL syntax, with a guard against its old loose prefix scope.

Precedence, tightest first: prefix `not F G X`, then `U` (right), `and`, `or`, `=>` (right), as in
standard LTL tools. WiseMove's own checker gave `F G X` the loosest scope (`G a => b` meant
`G(a => b)`), so in strict mode a formula that the two readings parse differently is rejected.
"""

from __future__ import annotations

from collections.abc import Callable, Collection

from wisemove_sumo.errors import AmbiguousFormulaError, LTLSyntaxError, UnknownAtomError
from wisemove_sumo.verifier.lexer import OPERAND_EXPECTED, Token, tokenize
from wisemove_sumo.verifier.syntax import (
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

_INFIX: dict[str, tuple[int, bool, Callable[[Formula, Formula], Formula]]] = {
    "=>": (10, True, Implies),
    "or": (20, False, Or),
    "and": (30, False, And),
    "U": (40, True, Until),
}
"""Infix operators: binding power, right-associative, tree class."""

_PREFIX: dict[str, Callable[[Formula], Formula]] = {"not": Not, "F": Eventually, "G": Always, "X": Next}
"""Prefix operators and their tree classes."""

_PREFIX_POWER = 50
"""Operands of prefix operators bind tighter than any infix operator."""

_LOOSE = frozenset({"F", "G", "X"})
"""The prefixes WiseMove's checker scoped over everything to their right."""

_RESERVED = frozenset(_INFIX) | frozenset(_PREFIX) | {"true", "false"}
"""Words that are never atoms."""

MAX_DEPTH = 100
"""Deepest nesting accepted, far beyond any real property, so no input can exhaust the stack."""


def parse(text: str, *, atoms: Collection[str] | None = None, strict: bool = True) -> Formula:
    """Parse an LTL formula.

    Args:
        text: The formula, e.g. `"G(in_intersection => intersection_is_clear)"`.
        atoms: The known atom names; when given, any other atom is an error.
        strict: Reject formulas that WiseMove's loose prefix scope would read differently;
            False accepts the standard reading.

    Returns:
        The formula tree; `str()` of it is the fully parenthesised form, which parses back equal.

    Raises:
        LTLSyntaxError: If the text is malformed, with the column, what was expected and a caret.
        AmbiguousFormulaError: In strict mode, if the two readings differ; it shows both.
        UnknownAtomError: If `atoms` is given and the formula names another atom.
    """
    tokens = tokenize(text)
    standard = _Parser(text, tokens, loose=False)
    formula = standard.formula()
    if strict:
        wisemove = _Parser(text, tokens, loose=True)
        other = wisemove.formula()
        if other != formula:
            index = next(i for i in sorted(standard.scopes) if standard.scopes[i] != wisemove.scopes[i])
            token = tokens[index]
            raise AmbiguousFormulaError(
                text=text, column=token.column, operator=token.text, readings=(str(formula), str(other))
            )
    if atoms is not None:
        known = frozenset(atoms)
        for token in tokens:
            if token.kind == "word" and token.text not in _RESERVED and token.text not in known:
                raise UnknownAtomError(token.text, text=text, column=token.column, known=sorted(known))
    return formula


class _Parser:
    """One pass over the tokens, in the standard or in WiseMove's loose reading."""

    def __init__(self, text: str, tokens: list[Token], *, loose: bool) -> None:
        self.text = text
        self.tokens = tokens
        self.loose = loose
        self.index = 0
        self.depth = 0
        self.scopes: dict[int, int] = {}
        """Token index of each F/G/X -> token index just past its operand."""

    def formula(self) -> Formula:
        result = self.expression(0)
        token = self.tokens[self.index]
        if token.kind != "end":
            if token.kind == ")":
                raise self.error(token, "unbalanced parentheses: ')' without '('", "an operator or the end")
            raise self.operator_error(token, "an operator (U, and, or, =>) or the end")
        return result

    def expression(self, power: int) -> Formula:
        self.depth += 1
        if self.depth > MAX_DEPTH:
            raise self.error(self.tokens[self.index], f"formula nested deeper than {MAX_DEPTH}", "a shallower formula")
        left = self.operand()
        while True:
            token = self.tokens[self.index]
            infix = _INFIX.get(token.text) if token.kind == "word" or token.kind == "=>" else None
            if infix is None or infix[0] <= power:
                break
            binding, right_assoc, node = infix
            self.index += 1
            right = self.expression(binding - 1 if right_assoc else binding)
            left = node(left, right)
        self.depth -= 1
        return left

    def operand(self) -> Formula:
        token = self.tokens[self.index]
        self.index += 1
        if token.kind == "(":
            inner = self.expression(0)
            closing = self.tokens[self.index]
            if closing.kind != ")":
                if closing.kind == "end":
                    hint = f"the '(' at column {token.column} has no matching ')'"
                    raise self.error(closing, "unbalanced parentheses: '(' is never closed", "')'", hint)
                raise self.operator_error(closing, "an operator (U, and, or, =>) or ')'")
            self.index += 1
            return inner
        if token.kind == "word":
            if token.text in _PREFIX:
                start = self.index - 1
                power = 0 if self.loose and token.text in _LOOSE else _PREFIX_POWER
                operand = self.expression(power)
                if token.text in _LOOSE:
                    self.scopes[start] = self.index
                return _PREFIX[token.text](operand)
            if token.text in ("true", "false"):
                return Constant(token.text == "true")
            if token.text not in _INFIX:
                return Atom(token.text)
        if token.kind == "end":
            raise self.error(token, "formula ends too early" if self.index > 1 else "empty formula", OPERAND_EXPECTED)
        if token.kind == ")":
            raise self.error(token, "unexpected ')'", OPERAND_EXPECTED)
        raise self.error(token, f"unexpected {token.text!r}", OPERAND_EXPECTED)

    def operator_error(self, token: Token, expected: str) -> LTLSyntaxError:
        """An operand where an operator belongs: hint at lowercase temporal operators."""
        previous = self.tokens[self.index - 1]
        hint = None
        if token.text in ("f", "g", "x", "u"):
            hint = f"temporal operators are uppercase: write {token.text.upper()!r}"
        elif previous.kind == "word" and previous.text in ("f", "g", "x"):
            hint = f"temporal operators are uppercase: write {previous.text.upper()!r}"
        return self.error(token, f"unexpected {token.text!r}", expected, hint)

    def error(self, token: Token, problem: str, expected: str, hint: str | None = None) -> LTLSyntaxError:
        return LTLSyntaxError(problem, text=self.text, column=token.column, expected=expected, hint=hint)
