"""The product of several property automata over one atom order: one int per tuple of their states."""

from __future__ import annotations

from collections.abc import Sequence

from wisemove_sumo.verifier.atoms import AtomTable, Bits
from wisemove_sumo.verifier.automaton import START, Automaton
from wisemove_sumo.verifier.verdict import Verdict

Decided = tuple[tuple[str, Verdict], ...]
"""The (property name, verdict) pairs decided on one step."""


class ProductAutomaton:
    """Memoised steps of many automata at once: (state, letter) -> (next state, newly decided).

    Attributes:
        names: The property names, in the order of every verdict tuple.
        table: The shared atom order.
        mask: The bits of the atoms some property mentions.
        delta: Per product state, masked letter -> (next state, properties decided by that step).
        verdicts: Per product state, the tuple of the properties' verdicts.
    """

    def __init__(self, names: Sequence[str], automata: Sequence[Automaton], table: AtomTable) -> None:
        self.names = tuple(names)
        self.table = table
        self._automata = tuple(automata)
        self.mask: Bits = 0
        for automaton in self._automata:
            self.mask |= automaton.mask
        self._tuples: list[tuple[int, ...]] = [(START,) * len(self._automata)]
        self._states: dict[tuple[int, ...], int] = {}
        self.delta: list[dict[Bits, tuple[int, Decided]]] = [{}]
        self.verdicts: list[tuple[Verdict, ...]] = [(Verdict.UNDECIDED,) * len(self._automata)]

    @property
    def memo_size(self) -> int:
        """How many (state, letter) steps are memoised."""
        return sum(len(row) for row in self.delta)

    def successor(self, state: int, bits: Bits) -> tuple[int, Decided]:
        """Return the product state after `state` reads `bits`, and what that step decided."""
        letter = bits & self.mask
        found = self.delta[state].get(letter)
        if found is None:
            parts = tuple(a.successor(s, letter) for a, s in zip(self._automata, self._tuples[state], strict=True))
            target = self._state_of(parts)
            before, after = self.verdicts[state], self.verdicts[target]
            decided = tuple(
                (name, now)
                for name, was, now in zip(self.names, before, after, strict=True)
                if was is Verdict.UNDECIDED and now is not Verdict.UNDECIDED
            )
            found = self.delta[state][letter] = (target, decided)
        return found

    def finish(self, state: int) -> tuple[Verdict, ...]:
        """Return every property's verdict on the trace ending at `state`, under LTLf.

        Raises:
            EmptyTraceError: At `START`.
        """
        return tuple(a.finish(s) for a, s in zip(self._automata, self._tuples[state], strict=True))

    def _state_of(self, parts: tuple[int, ...]) -> int:
        state = self._states.get(parts)
        if state is None:
            state = self._states[parts] = len(self._tuples)
            self._tuples.append(parts)
            self.delta.append({})
            self.verdicts.append(tuple(a.verdicts[s] for a, s in zip(self._automata, parts, strict=True)))
        return state
