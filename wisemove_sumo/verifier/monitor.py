"""An incremental three-valued monitor of one LTLf property."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from wisemove_sumo.verifier.atoms import Bits
from wisemove_sumo.verifier.automaton import START
from wisemove_sumo.verifier.binding import bind, shared_automaton
from wisemove_sumo.verifier.syntax import Formula, atoms_of
from wisemove_sumo.verifier.verdict import Verdict


class Monitor:
    """Checks one property state by state; its state is one int, so a copy is O(1).

    The automaton (the memo of progression steps) is shared by every monitor of the same formula
    and atom order in the process, and by all their copies.

    >>> monitor = Monitor("G(in_intersection => intersection_is_clear)")
    >>> monitor.step({"in_intersection": False, "intersection_is_clear": False})
    <Verdict.UNDECIDED: 'undecided'>
    >>> monitor.step({"in_intersection": True, "intersection_is_clear": False})
    <Verdict.FALSE: 'false'>
    """

    __slots__ = ("_automaton", "_state")

    def __init__(self, formula: Formula | str, *, atoms: Sequence[str] | None = None, exact: bool = True) -> None:
        """Make a monitor at the start of a trace.

        Args:
            formula: The property, as text (parsed strictly) or as a tree from `parse`.
            atoms: The atom order of the bitmasks given to `step_bits`; every atom of the formula
                must be in it. Default: the formula's own atoms, sorted.
            exact: Exact, as-early-as-possible verdicts when the formula's DFA is small enough to
                explore up front (see `automaton.MAX_EXACT_ATOMS`, `MAX_EXACT_STATES`), plain
                progression otherwise; False always uses plain progression.

        Raises:
            LTLSyntaxError: If the text is malformed or ambiguous.
            UnknownAtomError: If the formula names an atom outside `atoms`.
        """
        tree = bind(formula, atoms)
        order = tuple(atoms) if atoms is not None else tuple(sorted(atoms_of(tree)))
        self._automaton = shared_automaton(tree, order, exact)
        self._state = START

    @property
    def formula(self) -> Formula:
        """The property monitored."""
        return self._automaton.formula

    @property
    def atoms(self) -> tuple[str, ...]:
        """The atom order of `step_bits` bitmasks: bit i is `atoms[i]`."""
        return self._automaton.atoms

    @property
    def exact(self) -> bool:
        """Whether verdicts are exact (the whole DFA explored) rather than plain progression's."""
        return self._automaton.exact

    @property
    def memo_size(self) -> int:
        """How many (state, letter) steps the shared automaton has memoised."""
        return self._automaton.memo_size

    @property
    def verdict(self) -> Verdict:
        """The verdict after the steps so far; UNDECIDED before the first."""
        return self._automaton.verdicts[self._state]

    def step(self, atoms: Mapping[str, bool]) -> Verdict:
        """Read one state given as atom name -> truth value, and return the verdict so far.

        Raises:
            MissingAtomError: A `KeyError` naming an atom of the formula missing from `atoms`.
        """
        return self.step_bits(self._automaton.read(atoms))

    def step_bits(self, bits: Bits) -> Verdict:
        """Read one state given as a bitmask over `atoms`, and return the verdict so far."""
        automaton = self._automaton
        try:
            self._state = state = automaton.delta[self._state][bits & automaton.mask]
        except KeyError:
            self._state = state = automaton.successor(self._state, bits)
        return automaton.verdicts[state]

    def finish(self) -> Verdict:
        """Return the verdict of the trace ending after the last step, under LTLf (strong next).

        The monitor is left as it was. Call it when an episode terminates; when a time limit
        truncates the episode, keep `verdict` instead.

        Raises:
            EmptyTraceError: Before any step.
        """
        return self._automaton.finish(self._state)

    def reset(self) -> None:
        """Go back to the start of a trace."""
        self._state = START

    def copy(self) -> Monitor:
        """Return an independent monitor in the same state, sharing the automaton."""
        twin = Monitor.__new__(Monitor)
        twin._automaton = self._automaton
        twin._state = self._state
        return twin

    def __repr__(self) -> str:
        return f"Monitor({str(self.formula)!r}, verdict={self.verdict.name})"
