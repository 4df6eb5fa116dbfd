"""Turn a property as given (text or tree) into a checked formula, and share automata per process."""

from __future__ import annotations

from collections.abc import Sequence
from functools import lru_cache

from wisemove_sumo.verifier.automaton import Automaton
from wisemove_sumo.verifier.parser import parse
from wisemove_sumo.verifier.syntax import Formula


def bind(formula: Formula | str, atoms: Sequence[str] | None) -> Formula:
    """Return the formula tree of `formula`, checked against the known `atoms` if given.

    Raises:
        LTLSyntaxError: If a text is malformed or ambiguous.
        UnknownAtomError: If the formula names an atom outside `atoms`, with the close matches.
    """
    if isinstance(formula, str):
        return parse(formula, atoms=atoms)
    if atoms is not None:
        # The printed form parses back equal, and gives the error a column to point at.
        parse(str(formula), atoms=atoms)
    return formula


@lru_cache(maxsize=256)
def shared_automaton(formula: Formula, atoms: tuple[str, ...], exact: bool) -> Automaton:
    """Return the process-wide automaton of `formula` over `atoms`, so monitors share one memo."""
    return Automaton(formula, atoms, exact=exact)
