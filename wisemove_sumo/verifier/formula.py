"""Hash-consed LTLf formulas in negation normal form, each distinct formula one int in a store.

Formulas here are read over a possibly empty remainder of the trace, which is what formula
progression leaves behind: `F true` means "a next state exists" and `G false` "the trace ends
here". On the empty remainder a formula takes its *end value*: `true`, `R` (so `G`) and weak next
hold; `false`, literals, `U` (so `F`) and strong next do not.
"""

from __future__ import annotations

from collections.abc import Iterable
from enum import IntEnum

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


class Kind(IntEnum):
    """The node kinds of negation normal form; `F p` is `true U p` and `G p` is `false R p`."""

    TRUE = 0
    FALSE = 1
    LITERAL = 2
    AND = 3
    OR = 4
    NEXT = 5
    WEAK_NEXT = 6
    UNTIL = 7
    RELEASE = 8


TRUE = 0
"""Id of `true` in every store."""

FALSE = 1
"""Id of `false` in every store."""


class FormulaStore:
    """Interns NNF formulas so that equal formulas share one id, and progresses them.

    Conjunctions and disjunctions are kept in minimal disjunctive normal form over their leaves,
    which keeps the set of formulas progression can reach finite (so the memoised steps form a DFA).
    """

    def __init__(self) -> None:
        self._nodes: list[tuple] = []
        self._ids: dict[tuple, int] = {}
        self._ends: list[bool] = []
        self._intern((Kind.TRUE,), True)
        self._intern((Kind.FALSE,), False)
        self.more = self.until(TRUE, TRUE)
        """`F true`: the remainder is not empty."""
        self.last = self.release(FALSE, FALSE)
        """`G false`: the remainder is empty."""

    def ends_true(self, formula: int) -> bool:
        """Return the end value: whether `formula` holds on the empty remainder."""
        return self._ends[formula]

    def literal(self, name: str, positive: bool) -> int:
        """Return the id of atom `name`, or of its negation."""
        return self._intern((Kind.LITERAL, name, positive), False)

    def next(self, operand: int) -> int:
        """Return `X operand` (strong: a next state must exist)."""
        return self._intern((Kind.NEXT, operand), False)

    def weak_next(self, operand: int) -> int:
        """Return weak next: `operand` holds at the next state, if there is one."""
        return self._intern((Kind.WEAK_NEXT, operand), True)

    def until(self, left: int, right: int) -> int:
        """Return `left U right`."""
        return self._intern((Kind.UNTIL, left, right), False)

    def release(self, left: int, right: int) -> int:
        """Return `left R right`, the dual of until: `right` holds up to and including a `left`."""
        return self._intern((Kind.RELEASE, left, right), True)

    def conjunction(self, operands: Iterable[int]) -> int:
        """Return the conjunction of `operands` (`true` if none)."""
        return self._junction(Kind.AND, operands)

    def disjunction(self, operands: Iterable[int]) -> int:
        """Return the disjunction of `operands` (`false` if none)."""
        return self._junction(Kind.OR, operands)

    def from_syntax(self, formula: Formula, positive: bool = True) -> int:
        """Return the id of `formula` (of its negation if not `positive`), negations pushed to atoms."""
        match formula:
            case Constant(value):
                return TRUE if value == positive else FALSE
            case Atom(name):
                return self.literal(name, positive)
            case Not(operand):
                return self.from_syntax(operand, not positive)
            case And(left, right) | Or(left, right):
                parts = (self.from_syntax(left, positive), self.from_syntax(right, positive))
                conjunctive = isinstance(formula, And) == positive
                return self.conjunction(parts) if conjunctive else self.disjunction(parts)
            case Implies(left, right):
                antecedent = self.from_syntax(left, not positive)
                consequent = self.from_syntax(right, positive)
                pair = (antecedent, consequent)
                return self.disjunction(pair) if positive else self.conjunction(pair)
            case Next(operand):
                inner = self.from_syntax(operand, positive)
                return self.next(inner) if positive else self.weak_next(inner)
            case Eventually(operand):
                inner = self.from_syntax(operand, positive)
                return self.until(TRUE, inner) if positive else self.release(FALSE, inner)
            case Always(operand):
                inner = self.from_syntax(operand, positive)
                return self.release(FALSE, inner) if positive else self.until(TRUE, inner)
            case Until(left, right):
                pair = (self.from_syntax(left, positive), self.from_syntax(right, positive))
                return self.until(*pair) if positive else self.release(*pair)
        raise TypeError(f"not a formula: {formula!r}")

    def progress(self, formula: int, true_atoms: frozenset[str]) -> int:
        """Return what `formula` requires of the rest of the trace after a state with `true_atoms`.

        Bacchus and Kabanza's progression, for LTLf: a state's strong next leaves `F true` behind
        and its weak next `G false` as the alternative, so the result's end value is right too.
        """
        done: dict[int, int] = {}
        nodes = self._nodes

        def go(f: int) -> int:
            result = done.get(f)
            if result is not None:
                return result
            node = nodes[f]
            kind = node[0]
            if kind <= Kind.FALSE:
                result = f
            elif kind == Kind.LITERAL:
                result = TRUE if (node[1] in true_atoms) == node[2] else FALSE
            elif kind == Kind.AND:
                result = self.conjunction(go(c) for c in node[1])
            elif kind == Kind.OR:
                result = self.disjunction(go(c) for c in node[1])
            elif kind == Kind.NEXT:
                result = self.conjunction((node[1], self.more))
            elif kind == Kind.WEAK_NEXT:
                result = self.disjunction((node[1], self.last))
            elif kind == Kind.UNTIL:
                result = self.disjunction((go(node[2]), self.conjunction((go(node[1]), f))))
            else:
                result = self.conjunction((go(node[2]), self.disjunction((go(node[1]), f))))
            done[f] = result
            return result

        return go(formula)

    def _junction(self, kind: Kind, operands: Iterable[int]) -> int:
        if kind == Kind.OR:
            clauses = {clause for operand in operands for clause in self._clauses(operand)}
        else:
            clauses = {frozenset()}
            for operand in operands:
                clauses = {mine | theirs for mine in clauses for theirs in self._clauses(operand)}
                clauses = {clause for clause in clauses if not self._contradictory(clause)}
        return self._from_clauses(clauses)

    def _clauses(self, formula: int) -> frozenset[frozenset[int]]:
        """Return `formula` as a disjunction of conjunctions of leaves (literals and temporal nodes)."""
        node = self._nodes[formula]
        if node[0] == Kind.TRUE:
            return frozenset((frozenset(),))
        if node[0] == Kind.FALSE:
            return frozenset()
        if node[0] == Kind.OR:
            return frozenset(clause for child in node[1] for clause in self._clauses(child))
        if node[0] == Kind.AND:
            return frozenset((frozenset(node[1]),))
        return frozenset((frozenset((formula,)),))

    def _from_clauses(self, clauses: set[frozenset[int]]) -> int:
        """Intern the minimal disjunctive normal form of `clauses`.

        Leaves are read as independent variables, so the formula is a monotone function of them and
        its minimal clauses are unique: equal functions get one id, and only finitely many formulas
        can be reached by progression.
        """
        minimal = [c for c in clauses if not any(other < c for other in clauses)]
        if not minimal:
            return FALSE
        ids = []
        for clause in minimal:
            if len(clause) <= 1:
                ids.append(next(iter(clause), TRUE))
            else:
                children = tuple(sorted(clause))
                ids.append(self._intern((Kind.AND, children), all(self._ends[c] for c in children)))
        if len(ids) == 1:
            return ids[0]
        children = tuple(sorted(ids))
        return self._intern((Kind.OR, children), any(self._ends[c] for c in children))

    def _contradictory(self, clause: frozenset[int]) -> bool:
        """Whether `clause` holds a literal and its negation."""
        for leaf in clause:
            node = self._nodes[leaf]
            if node[0] == Kind.LITERAL and self._ids.get((Kind.LITERAL, node[1], not node[2])) in clause:
                return True
        return False

    def _intern(self, node: tuple, ends: bool) -> int:
        found = self._ids.get(node)
        if found is None:
            found = len(self._nodes)
            self._nodes.append(node)
            self._ends.append(ends)
            self._ids[node] = found
        return found
