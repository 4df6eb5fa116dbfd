"""Incremental LTLf verifier: parse WiseMove's LTL syntax, monitor properties step by step.

See docs/verifier.md for the grammar, the precedence, the ambiguity guard and the verdicts.
"""

from wisemove_sumo.errors import (
    AmbiguousFormulaError,
    EmptyTraceError,
    LTLSyntaxError,
    MissingAtomError,
    UnknownAtomError,
)
from wisemove_sumo.verifier.atoms import AtomTable, Bits
from wisemove_sumo.verifier.bank import MonitorBank
from wisemove_sumo.verifier.monitor import Monitor
from wisemove_sumo.verifier.parser import parse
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
    atoms_of,
    is_propositional,
)
from wisemove_sumo.verifier.verdict import Verdict

__all__ = [
    "Always",
    "AmbiguousFormulaError",
    "And",
    "Atom",
    "AtomTable",
    "Bits",
    "Constant",
    "EmptyTraceError",
    "Eventually",
    "Formula",
    "Implies",
    "LTLSyntaxError",
    "MissingAtomError",
    "Monitor",
    "MonitorBank",
    "Next",
    "Not",
    "Or",
    "UnknownAtomError",
    "Until",
    "Verdict",
    "atoms_of",
    "is_propositional",
    "parse",
]
