"""The progression DFA of one formula: states are progressed formulas, built as the trace runs.

Rosu and Havelund's memoised progression: each (state, letter) step is computed once by formula
progression and then looked up, so a step costs one dict lookup whatever the trace length. For a
formula over few atoms the whole DFA is explored up front, which also gives exact verdicts by
reachability: a state is TRUE iff no state reachable from it (itself included) has end value
false, FALSE iff none has end value true. Plain progression only decides at `true` or `false`.
"""

from __future__ import annotations

from collections.abc import Sequence

from wisemove_sumo.errors import EmptyTraceError
from wisemove_sumo.verifier.atoms import Bits, bit_reader
from wisemove_sumo.verifier.formula import FALSE, TRUE, FormulaStore
from wisemove_sumo.verifier.syntax import Formula, atoms_of
from wisemove_sumo.verifier.verdict import Verdict

START = 0
"""The state before any step; its verdict is UNDECIDED since nothing was observed."""

MAX_EXACT_ATOMS = 8
"""Formulas over more atoms are not explored up front (2**8 letters per state at most)."""

MAX_EXACT_STATES = 512
"""Explorations reaching more states stop, and the automaton falls back to plain progression."""


class Automaton:
    """Memoised progression of one formula, read over a fixed order of atoms (bit i = atom i).

    Attributes:
        formula: The formula monitored.
        mask: The bits of the atoms the formula mentions; other bits are ignored.
        delta: Per state, masked letter -> next state, filled as steps are taken.
        verdicts: Per state, its verdict.
        exact: Whether the whole DFA was explored, so verdicts are exact, not just progression's.
    """

    def __init__(self, formula: Formula, atoms: Sequence[str], *, exact: bool = True) -> None:
        """Build the automaton, explored up front if `exact` and it fits the caps.

        Args:
            formula: The formula; its atoms must all be in `atoms`.
            atoms: The atom order of the bitmasks it will be stepped with.
            exact: Explore the whole DFA when it has at most `MAX_EXACT_ATOMS` atoms and
                `MAX_EXACT_STATES` states; False keeps plain progression (for comparison).
        """
        self.formula = formula
        self.atoms = tuple(atoms)
        own = sorted(atoms_of(formula))
        self._atom_bits = tuple((name, 1 << self.atoms.index(name)) for name in own)
        self.mask: Bits = sum(bit for _, bit in self._atom_bits)
        self._store = FormulaStore()
        self._formulas = [self._store.from_syntax(formula)]
        self._states: dict[int, int] = {}
        self.delta: list[dict[Bits, int]] = [{}]
        self.verdicts: list[Verdict] = [Verdict.UNDECIDED]
        self.exact = exact and len(own) <= MAX_EXACT_ATOMS and self._explore()
        self.read = bit_reader(own, [bit for _, bit in self._atom_bits])
        """Return the bitmask of a mapping atom name -> bool that has the formula's atoms."""

    def __getstate__(self) -> dict:
        state = self.__dict__.copy()
        del state["read"]
        return state

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        self.read = bit_reader([name for name, _ in self._atom_bits], [bit for _, bit in self._atom_bits])

    @property
    def memo_size(self) -> int:
        """How many (state, letter) steps are memoised."""
        return sum(len(row) for row in self.delta)

    def successor(self, state: int, bits: Bits) -> int:
        """Return the state after `state` reads a state whose atoms are `bits`."""
        letter = bits & self.mask
        try:
            return self.delta[state][letter]
        except KeyError:
            true_atoms = frozenset(name for name, bit in self._atom_bits if letter & bit)
            target = self._state_of(self._store.progress(self._formulas[state], true_atoms))
            self.delta[state][letter] = target
            return target

    def finish(self, state: int) -> Verdict:
        """Return the verdict of the trace ending at `state`, under LTLf.

        Raises:
            EmptyTraceError: At `START`.
        """
        if state == START:
            raise EmptyTraceError()
        return Verdict.TRUE if self._store.ends_true(self._formulas[state]) else Verdict.FALSE

    def _state_of(self, formula: int) -> int:
        state = self._states.get(formula)
        if state is None:
            state = len(self._formulas)
            self._states[formula] = state
            self._formulas.append(formula)
            self.delta.append({})
            verdict = {TRUE: Verdict.TRUE, FALSE: Verdict.FALSE}.get(formula, Verdict.UNDECIDED)
            self.verdicts.append(verdict)
        return state

    def _explore(self) -> bool:
        """Explore every state by breadth-first search and set exact verdicts; False if too big."""
        letters = _submasks(self.mask)
        state = 0
        while state < len(self._formulas):
            if len(self._formulas) > MAX_EXACT_STATES:
                return False
            for letter in letters:
                self.successor(state, letter)
            state += 1
        ends = [self._store.ends_true(f) for f in self._formulas]
        can_end_true = self._reaching({s for s in range(1, len(ends)) if ends[s]})
        can_end_false = self._reaching({s for s in range(1, len(ends)) if not ends[s]})
        for state in range(1, len(ends)):
            if state not in can_end_false:
                self.verdicts[state] = Verdict.TRUE
            elif state not in can_end_true:
                self.verdicts[state] = Verdict.FALSE
        return True

    def _reaching(self, targets: set[int]) -> set[int]:
        """Return the states from which some state of `targets` is reachable (targets included)."""
        predecessors: dict[int, set[int]] = {}
        for source, row in enumerate(self.delta):
            for target in row.values():
                predecessors.setdefault(target, set()).add(source)
        found = set(targets)
        frontier = list(targets)
        while frontier:
            for source in predecessors.get(frontier.pop(), ()):
                if source not in found:
                    found.add(source)
                    frontier.append(source)
        return found


def _submasks(mask: Bits) -> list[Bits]:
    """Return every bitmask whose bits are a subset of `mask`, 0 included."""
    result = [0]
    sub = mask
    while sub:
        result.append(sub)
        sub = (sub - 1) & mask
    return result
