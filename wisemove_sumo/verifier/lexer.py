"""Split a formula text into tokens, and turn the usual slips from other LTL dialects into hints."""

from __future__ import annotations

import re
from dataclasses import dataclass

from wisemove_sumo.errors import LTLSyntaxError

KEYWORDS = frozenset({"F", "G", "X", "U", "not", "and", "or", "true", "false"})
"""Words that are operators or constants, never atoms."""

ATOM_PATTERN = re.compile(r"[a-z][a-z0-9_]*\Z")
"""An atom name: lowercase letter, then lowercase letters, digits and underscores."""

OPERAND_EXPECTED = "an atom, true, false, not, F, G, X or '('"
"""What may start an operand, for error messages."""

_SLIPS = {
    "<->": "there is no equivalence operator: write (p => q) and (q => p)",
    "<=>": "there is no equivalence operator: write (p => q) and (q => p)",
    "->": "write '=>' for implication",
    "==": "write '=>' for implication",
    "&&": "write 'and' for conjunction",
    "||": "write 'or' for disjunction",
    "&": "write 'and' for conjunction",
    "|": "write 'or' for disjunction",
    "!": "write 'not' for negation",
    "~": "write 'not' for negation",
    "=": "write '=>' for implication",
}
"""Operators of other LTL dialects, longest first, with the fix."""

_TOKEN = re.compile(r"\s*(?:(?P<word>[A-Za-z0-9_]+)|(?P<symbol>=>|[()]))")


@dataclass(frozen=True)
class Token:
    """One token: its kind (`word`, a symbol such as `(`, or `end`), its text and 1-based column."""

    kind: str
    text: str
    column: int


def tokenize(text: str) -> list[Token]:
    """Split `text` into tokens ending with an `end` token.

    Raises:
        LTLSyntaxError: On a character or word the grammar does not allow, with the likely fix.
    """
    tokens = []
    position = 0
    while True:
        match = _TOKEN.match(text, position)
        if match is None:
            start = len(text) - len(text[position:].lstrip())
            if start == len(text):
                tokens.append(Token("end", "", start + 1))
                return tokens
            raise _bad_character(text, start)
        word = match.group("word")
        if word is None:
            start = match.start("symbol")
            tokens.append(Token(match.group("symbol"), match.group("symbol"), start + 1))
        else:
            start = match.start("word")
            _check_word(text, word, start)
            tokens.append(Token("word", word, start + 1))
        position = match.end()


def _bad_character(text: str, start: int) -> LTLSyntaxError:
    for slip, hint in _SLIPS.items():
        if text.startswith(slip, start):
            return LTLSyntaxError(
                f"unexpected {slip!r}", text=text, column=start + 1, expected="an operator", hint=hint
            )
    return LTLSyntaxError(
        f"unexpected character {text[start]!r}",
        text=text,
        column=start + 1,
        expected="an atom, an operator or a parenthesis",
    )


def _check_word(text: str, word: str, start: int) -> None:
    if word in KEYWORDS or ATOM_PATTERN.match(word):
        return
    if word.lower() in KEYWORDS:
        hint = f"keywords are lowercase: write {word.lower()!r}"
    elif set(word) <= set("FGXU"):
        hint = f"separate the operators with spaces: write {' '.join(word)!r}"
    elif not word[0].isalpha():
        hint = "atom names start with a lowercase letter"
    else:
        hint = f"atom names are lowercase: write {word.lower()!r}"
    raise LTLSyntaxError(
        f"invalid atom name {word!r}", text=text, column=start + 1, expected=OPERAND_EXPECTED, hint=hint
    )
