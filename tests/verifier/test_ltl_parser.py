"""Tests of wisemove_sumo/verifier/parser.py and lexer.py: precedence, printing, errors, ambiguity."""

from __future__ import annotations

import re

import pytest
from hypothesis import given
from hypothesis import strategies as st
from ltlf_oracle import REPRODUCIBLE, formulas

from wisemove_sumo.verifier import (
    Always,
    AmbiguousFormulaError,
    And,
    Atom,
    LTLSyntaxError,
    Not,
    UnknownAtomError,
    Until,
    parse,
)

PAPER = [
    # Section 3.1, the traffic rules phi1 to phi3.
    (
        "G(in_stop_region => (in_stop_region U has_stopped_in_stop_region))",
        "(G (in_stop_region => (in_stop_region U has_stopped_in_stop_region)))",
    ),
    ("G(in_intersection => intersection_is_clear)", "(G (in_intersection => intersection_is_clear))"),
    ("G(not in_intersection U highest_priority)", "(G ((not in_intersection) U highest_priority))"),
    # Table 1, the option preconditions.
    ("G(not has_stopped_in_stop_region)", "(G (not has_stopped_in_stop_region))"),
    (
        "G((has_stopped_in_stop_region and in_stop_region) U highest_priority)",
        "(G ((has_stopped_in_stop_region and in_stop_region) U highest_priority))",
    ),
    ("G(veh_ahead)", "(G veh_ahead)"),
    ("G(not(in_intersection or in_stop_region))", "(G (not (in_intersection or in_stop_region)))"),
    # Table 2's additional properties.
    ("G(not stopped_now)", "(G (not stopped_now))"),
    ("G(not veh_ahead_too_close)", "(G (not veh_ahead_too_close))"),
]


@pytest.mark.parametrize(("text", "printed"), PAPER)
def test_paper_formulas_parse_strictly(text: str, printed: str) -> None:
    assert str(parse(text)) == printed


@pytest.mark.parametrize(
    ("text", "printed"),
    [
        ("a", "a"),
        ("true", "true"),
        ("not a and b", "((not a) and b)"),
        ("a and b or c", "((a and b) or c)"),
        ("a or b and c", "(a or (b and c))"),
        ("a or b => c", "((a or b) => c)"),
        ("a => b => c", "(a => (b => c))"),
        ("a U b U c", "(a U (b U c))"),
        ("a and b and c", "((a and b) and c)"),
        ("a or b or c", "((a or b) or c)"),
        ("a U b and c", "((a U b) and c)"),
        ("a and b U c", "(a and (b U c))"),
        ("not a U b", "((not a) U b)"),
        ("not not a", "(not (not a))"),
        ("F G X a", "(F (G (X a)))"),
        ("G F a", "(G (F a))"),
        ("G a", "(G a)"),
        ("(G a) => b", "((G a) => b)"),
        ("G (a => b)", "(G (a => b))"),
        ("((a))", "a"),
        ("  a   U\tb ", "(a U b)"),
        ("x1 and a_b_2", "(x1 and a_b_2)"),
    ],
)
def test_precedence(text: str, printed: str) -> None:
    assert str(parse(text)) == printed


def test_tree_shape() -> None:
    assert parse("G(not a U b)") == Always(Until(Not(Atom("a")), Atom("b")))
    assert parse("a and b") == And(Atom("a"), Atom("b"))


@pytest.mark.parametrize(
    ("text", "standard", "wisemove", "column"),
    [
        ("G a => b", "((G a) => b)", "(G (a => b))", 1),
        ("F a and b", "((F a) and b)", "(F (a and b))", 1),
        ("X a U b", "((X a) U b)", "(X (a U b))", 1),
        ("a and G b or c", "((a and (G b)) or c)", "(a and (G (b or c)))", 7),
        ("not F a and b", "((not (F a)) and b)", "(not (F (a and b)))", 5),
        ("G (a) or b", "((G a) or b)", "(G (a or b))", 1),
    ],
)
def test_ambiguity_guard_shows_both_readings(text: str, standard: str, wisemove: str, column: int) -> None:
    operator = text[column - 1]
    message = (
        f"ambiguous scope of {operator!r} at column {column}, expected parentheses around the operand of "
        f"{operator!r}; standard LTL reads {standard}, WiseMove's checker reads {wisemove}; add parentheses, "
        f"or parse with strict=False for the standard reading\n  {text}\n  {' ' * (column - 1)}^"
    )
    with pytest.raises(AmbiguousFormulaError, match=f"^{re.escape(message)}$") as caught:
        parse(text)
    assert caught.value.readings == (standard, wisemove)
    assert caught.value.column == column
    assert str(parse(text, strict=False)) == standard


@pytest.mark.parametrize("text", ["G a", "a => G b", "(G a) U b", "a or F b", "not a => b"])
def test_unambiguous_formulas_pass_strict(text: str) -> None:
    assert parse(text) == parse(text, strict=False)


OPERAND = "an atom, true, false, not, F, G, X or '('"
OPERATOR = "an operator (U, and, or, =>) or the end"


@pytest.mark.parametrize(
    ("text", "column", "problem", "expected", "hint"),
    [
        ("", 1, "empty formula", OPERAND, None),
        ("a and", 6, "formula ends too early", OPERAND, None),
        ("a && b", 3, "unexpected '&&'", "an operator", "write 'and' for conjunction"),
        ("a & b", 3, "unexpected '&'", "an operator", "write 'and' for conjunction"),
        ("a || b", 3, "unexpected '||'", "an operator", "write 'or' for disjunction"),
        ("a | b", 3, "unexpected '|'", "an operator", "write 'or' for disjunction"),
        ("!a", 1, "unexpected '!'", "an operator", "write 'not' for negation"),
        ("~a", 1, "unexpected '~'", "an operator", "write 'not' for negation"),
        ("a -> b", 3, "unexpected '->'", "an operator", "write '=>' for implication"),
        ("a = b", 3, "unexpected '='", "an operator", "write '=>' for implication"),
        (
            "a <-> b",
            3,
            "unexpected '<->'",
            "an operator",
            "there is no equivalence operator: write (p => q) and (q => p)",
        ),
        ("a # b", 3, "unexpected character '#'", "an atom, an operator or a parenthesis", None),
        (
            "(a and b",
            9,
            "unbalanced parentheses: '(' is never closed",
            "')'",
            "the '(' at column 1 has no matching ')'",
        ),
        ("a and b)", 8, "unbalanced parentheses: ')' without '('", "an operator or the end", None),
        ("()", 2, "unexpected ')'", OPERAND, None),
        ("(a b)", 4, "unexpected 'b'", "an operator (U, and, or, =>) or ')'", None),
        ("a b", 3, "unexpected 'b'", OPERATOR, None),
        (
            "In_stop_region",
            1,
            "invalid atom name 'In_stop_region'",
            OPERAND,
            "atom names are lowercase: write 'in_stop_region'",
        ),
        ("a AND b", 3, "invalid atom name 'AND'", OPERAND, "keywords are lowercase: write 'and'"),
        ("FG a", 1, "invalid atom name 'FG'", OPERAND, "separate the operators with spaces: write 'F G'"),
        ("2a", 1, "invalid atom name '2a'", OPERAND, "atom names start with a lowercase letter"),
        ("g a", 3, "unexpected 'a'", OPERATOR, "temporal operators are uppercase: write 'G'"),
        ("a u b", 3, "unexpected 'u'", OPERATOR, "temporal operators are uppercase: write 'U'"),
        ("a and => b", 7, "unexpected '=>'", OPERAND, None),
    ],
)
def test_syntax_errors(text: str, column: int, problem: str, expected: str, hint: str | None) -> None:
    message = f"{problem} at column {column}, expected {expected}" + (f"; {hint}" if hint else "")
    message += f"\n  {text}\n  {' ' * (column - 1)}^"
    with pytest.raises(LTLSyntaxError, match=f"^{re.escape(message)}$") as caught:
        parse(text)
    assert (caught.value.column, caught.value.expected, caught.value.text) == (column, expected, text)
    assert isinstance(caught.value, ValueError)


def test_too_deep_nesting_is_a_syntax_error() -> None:
    with pytest.raises(LTLSyntaxError, match=r"^formula nested deeper than 100 at column 101"):
        parse("(" * 200 + "a" + ")" * 200)


@pytest.mark.parametrize(
    ("text", "column", "name", "hint"),
    [
        ("G(in_stop)", 3, "in_stop", "did you mean 'in_stop_region'?"),
        ("veh_ahaed", 1, "veh_ahaed", "did you mean 'veh_ahead'?"),
        ("F qqq", 3, "qqq", "known atoms: in_stop_region, veh_ahead"),
    ],
)
def test_unknown_atom_suggests_close_matches(text: str, column: int, name: str, hint: str) -> None:
    message = f"unknown atom {name!r} at column {column}, expected a known atom; {hint}"
    message += f"\n  {text}\n  {' ' * (column - 1)}^"
    with pytest.raises(UnknownAtomError, match=f"^{re.escape(message)}$") as caught:
        parse(text, atoms={"in_stop_region", "veh_ahead"})
    assert caught.value.name == name


@REPRODUCIBLE
@given(formulas())
def test_printed_form_parses_back_equal(formula) -> None:
    assert parse(str(formula)) == formula
    assert hash(parse(str(formula))) == hash(formula)


FUZZ_ALPHABET = st.sampled_from(
    [
        *("a", "b", "in_stop", "F", "G", "X", "U", "not", "and", "or", "true", "=>", "(", ")", " "),
        *("&", "|", "-", ">", "<", "=", "!", "A", "1", "_", "\u00e9", "\n"),
    ]
)


@REPRODUCIBLE
@given(st.lists(FUZZ_ALPHABET, max_size=20).map("".join) | st.text(max_size=20))
def test_malformed_input_raises_only_syntax_errors(text: str) -> None:
    try:
        formula = parse(text, atoms={"a", "b"})
    except LTLSyntaxError:
        return
    assert parse(str(formula)) == formula


@pytest.mark.parametrize(
    "text, expected",
    [
        ("a and not b", True),
        ("true", True),
        ("a => (b or c)", True),
        ("G a", False),
        ("a and X b", False),
        ("not (a U b)", False),
    ],
)
def test_is_propositional(text, expected):
    from wisemove_sumo.verifier import is_propositional

    assert is_propositional(parse(text)) is expected
