"""A bank of monitors: many properties over one atom table, stepped, copied and read as one."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from functools import lru_cache
from typing import cast

from wisemove_sumo.verifier.atoms import AtomTable, Bits
from wisemove_sumo.verifier.automaton import START
from wisemove_sumo.verifier.binding import bind, shared_automaton
from wisemove_sumo.verifier.product import Decided, ProductAutomaton
from wisemove_sumo.verifier.syntax import Formula
from wisemove_sumo.verifier.verdict import Verdict


class MonitorBank:
    """Monitors every property of a step in one call; its state is one int, so a copy is O(1).

    The bank runs the product automaton of its properties: a step is one dict lookup once the
    step has been seen, whatever the trace length. The product's memo is shared by every bank of
    the same properties and atom order in the process, and by all their copies.

    >>> bank = MonitorBank(
    ...     {"phi2": "G(in_intersection => intersection_is_clear)", "goal": "F in_goal_region"},
    ...     atoms=["in_intersection", "intersection_is_clear", "in_goal_region"],
    ... )
    >>> bank.step(bank.bits({"in_intersection": True, "intersection_is_clear": True, "in_goal_region": False}))
    (<Verdict.UNDECIDED: 'undecided'>, <Verdict.UNDECIDED: 'undecided'>)
    >>> bank.step(0b100)
    (<Verdict.UNDECIDED: 'undecided'>, <Verdict.TRUE: 'true'>)
    >>> bank.newly_decided
    (('goal', <Verdict.TRUE: 'true'>),)
    """

    __slots__ = ("_decided", "_product", "_state")

    def __init__(self, properties: Mapping[str, Formula | str], *, atoms: Sequence[str], exact: bool = True) -> None:
        """Make a bank at the start of a trace.

        Args:
            properties: Property name -> formula (text, parsed strictly, or a tree from `parse`).
                Verdict tuples follow this order.
            atoms: The atom order: bit i of a bitmask is `atoms[i]`; every property's atoms must
                be among them.
            exact: As for `Monitor`: exact verdicts for each property whose DFA is small enough.

        Raises:
            LTLSyntaxError: If a text is malformed or ambiguous.
            UnknownAtomError: If a property names an atom outside `atoms`.
            ConfigError: If `atoms` names an atom twice.
        """
        table = AtomTable(atoms)
        bound = tuple((name, bind(formula, table.names)) for name, formula in properties.items())
        self._product = _shared_product(bound, table.names, exact)
        self._state = START
        self._decided: Decided = ()

    @property
    def names(self) -> tuple[str, ...]:
        """The property names, in the order of `verdicts` and of `step`'s result."""
        return self._product.names

    @property
    def atoms(self) -> AtomTable:
        """The atom table: `atoms.names` is the bit order, `atoms.bits(mapping)` builds a bitmask."""
        return self._product.table

    @property
    def verdicts(self) -> tuple[Verdict, ...]:
        """Every property's verdict after the steps so far, in `names` order."""
        return self._product.verdicts[self._state]

    @property
    def newly_decided(self) -> Decided:
        """The (name, verdict) pairs decided by the last step, so one-shot rewards are paid once."""
        return self._decided

    @property
    def memo_size(self) -> int:
        """How many (state, letter) steps the shared product has memoised."""
        return self._product.memo_size

    def bits(self, atoms: Mapping[str, bool]) -> Bits:
        """Return the bitmask of a mapping atom name -> bool that has every atom of the table.

        Raises:
            MissingAtomError: A `KeyError` naming a missing atom.
        """
        return self._product.table.bits(atoms)

    def verdict(self, name: str) -> Verdict:
        """Return the verdict of property `name`."""
        return self.verdicts[self.names.index(name)]

    def step(self, atoms: Bits | Mapping[str, bool]) -> tuple[Verdict, ...]:
        """Read one state, as a bitmask over `atoms` or a mapping name -> bool; return `verdicts`.

        Raises:
            MissingAtomError: A `KeyError` naming an atom missing from a mapping.
        """
        product = self._product
        # `__class__ is int`, not isinstance: the fast path of a step (a bool is not taken for a bitmask).
        bits = atoms if atoms.__class__ is int else product.table.bits(cast("Mapping[str, bool]", atoms))
        try:
            self._state, self._decided = product.delta[self._state][bits & product.mask]
        except KeyError:
            self._state, self._decided = product.successor(self._state, bits)
        return product.verdicts[self._state]

    def finish(self) -> tuple[Verdict, ...]:
        """Return every verdict of the trace ending after the last step, under LTLf.

        The bank is left as it was (see `Monitor.finish`).

        Raises:
            EmptyTraceError: Before any step.
        """
        return self._product.finish(self._state)

    def reset(self) -> None:
        """Go back to the start of a trace."""
        self._state = START
        self._decided = ()

    def copy(self) -> MonitorBank:
        """Return an independent bank in the same state, sharing the product automaton."""
        twin = MonitorBank.__new__(MonitorBank)
        twin._product = self._product
        twin._state = self._state
        twin._decided = self._decided
        return twin

    def __repr__(self) -> str:
        shown = ", ".join(f"{n}={v.name}" for n, v in zip(self.names, self.verdicts, strict=True))
        return f"MonitorBank({shown})"


@lru_cache(maxsize=64)
def _shared_product(
    properties: tuple[tuple[str, Formula], ...], atoms: tuple[str, ...], exact: bool
) -> ProductAutomaton:
    names = [name for name, _ in properties]
    automata = [shared_automaton(formula, atoms, exact) for _, formula in properties]
    return ProductAutomaton(names, automata, AtomTable(atoms))
