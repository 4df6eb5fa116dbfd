"""Monitor verdicts against the direct LTLf oracle, on random formulas and traces, in both modes."""

from __future__ import annotations

import random

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from ltlf_oracle import ATOMS, REPRODUCIBLE, formulas, holds, letter, letters

from wisemove_sumo.verifier import Monitor, Verdict

traces = st.lists(letters, min_size=1, max_size=8)
MODES = pytest.mark.parametrize("exact", [True, False], ids=["exact", "progression"])


@MODES
@settings(REPRODUCIBLE, max_examples=300)
@given(formula=formulas(), trace=traces)
def test_finish_equals_oracle_after_every_step(exact: bool, formula, trace: list[int]) -> None:
    monitor = Monitor(formula, atoms=ATOMS, exact=exact)
    for k, bits in enumerate(trace, start=1):
        monitor.step_bits(bits)
        assert monitor.finish() is Verdict(str(holds(formula, [letter(b) for b in trace[:k]])).lower()), k


@MODES
@settings(REPRODUCIBLE, max_examples=300)
@given(formula=formulas(), trace=traces, seed=st.integers(0, 2**32 - 1))
def test_decided_verdicts_hold_on_every_continuation(exact: bool, formula, trace: list[int], seed: int) -> None:
    rng = random.Random(seed)
    monitor = Monitor(formula, atoms=ATOMS, exact=exact)
    earlier = Verdict.UNDECIDED
    for k, bits in enumerate(trace, start=1):
        verdict = monitor.step_bits(bits)
        if earlier is not Verdict.UNDECIDED:
            assert verdict is earlier, f"verdict flipped at step {k}"
        if verdict is not Verdict.UNDECIDED:
            prefix = [letter(b) for b in trace[:k]]
            continuations = [[]] + [[letter(rng.randrange(8)) for _ in range(rng.randint(1, 6))] for _ in range(15)]
            for continuation in continuations:
                assert holds(formula, prefix + continuation) is (verdict is Verdict.TRUE), (k, continuation)
        earlier = verdict


@settings(REPRODUCIBLE, max_examples=300)
@given(formula=formulas(), trace=traces)
def test_exact_verdicts_are_never_later_than_progression(formula, trace: list[int]) -> None:
    exact, plain = Monitor(formula, atoms=ATOMS), Monitor(formula, atoms=ATOMS, exact=False)
    for k, bits in enumerate(trace, start=1):
        by_progression = plain.step_bits(bits)
        by_table = exact.step_bits(bits)
        if by_progression is not Verdict.UNDECIDED:
            assert by_table is by_progression, k


@pytest.mark.parametrize(
    ("text", "trace", "exact_verdicts", "progression_verdicts"),
    [
        # Progression leaves these undecided; the explored DFA sees that no continuation helps.
        ("(G a) and (F not a)", [{"a": True}], [Verdict.FALSE], [Verdict.UNDECIDED]),
        ("(F a) or (G not a)", [{"a": False}], [Verdict.TRUE], [Verdict.UNDECIDED]),
        ("X((G a) and (F not a))", [{"a": True}], [Verdict.FALSE], [Verdict.UNDECIDED]),
        # Both decide G p at the first state where p fails.
        ("G a", [{"a": True}, {"a": False}], [Verdict.UNDECIDED, Verdict.FALSE], [Verdict.UNDECIDED, Verdict.FALSE]),
        ("F a", [{"a": False}, {"a": True}], [Verdict.UNDECIDED, Verdict.TRUE], [Verdict.UNDECIDED, Verdict.TRUE]),
    ],
)
def test_exact_mode_decides_as_early_as_possible(text, trace, exact_verdicts, progression_verdicts) -> None:
    for exact, expected in ((True, exact_verdicts), (False, progression_verdicts)):
        monitor = Monitor(text, exact=exact)
        assert [monitor.step(state) for state in trace] == expected, exact
