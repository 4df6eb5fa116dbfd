"""Tests of wisemove_sumo/verifier/monitor.py: the paper's rules on hand-made traces, copies, memo, errors."""

from __future__ import annotations

import pickle
import re

import pytest

from wisemove_sumo.verifier import EmptyTraceError, MissingAtomError, Monitor, UnknownAtomError, Verdict

PHI1 = "G(in_stop_region => (in_stop_region U has_stopped_in_stop_region))"
PHI2 = "G(in_intersection => intersection_is_clear)"
PHI3 = "G(not in_intersection U highest_priority)"
U, T, F = Verdict.UNDECIDED, Verdict.TRUE, Verdict.FALSE


def run(text: str, trace: list[dict[str, bool]]) -> list[Verdict]:
    monitor = Monitor(text)
    return [monitor.step(state) for state in trace]


def phi1_state(in_stop_region: bool, has_stopped: bool) -> dict[str, bool]:
    return {"in_stop_region": in_stop_region, "has_stopped_in_stop_region": has_stopped}


def test_phi1_violated_when_leaving_the_stop_region_without_stopping() -> None:
    trace = [phi1_state(False, False), phi1_state(True, False), phi1_state(True, False), phi1_state(False, False)]
    assert run(PHI1, trace) == [U, U, U, F]


def test_phi1_holds_when_the_ego_stops_before_leaving() -> None:
    trace = [phi1_state(False, False), phi1_state(True, False), phi1_state(True, True), phi1_state(False, True)]
    monitor = Monitor(PHI1)
    assert [monitor.step(state) for state in trace] == [U, U, U, U]
    assert monitor.finish() is T


def test_phi1_ending_inside_the_stop_region_before_stopping_fails() -> None:
    monitor = Monitor(PHI1)
    monitor.step(phi1_state(True, False))
    assert monitor.finish() is F


def phi2_state(in_intersection: bool, clear: bool) -> dict[str, bool]:
    return {"in_intersection": in_intersection, "intersection_is_clear": clear}


@pytest.mark.parametrize(
    ("trace", "expected"),
    [
        ([phi2_state(False, False), phi2_state(True, True), phi2_state(False, False)], [U, U, U]),
        ([phi2_state(False, True), phi2_state(True, True), phi2_state(True, False)], [U, U, F]),
    ],
)
def test_phi2_violated_in_the_intersection_while_not_clear(trace, expected) -> None:
    assert run(PHI2, trace) == expected


def phi3_state(in_intersection: bool, priority: bool) -> dict[str, bool]:
    return {"in_intersection": in_intersection, "highest_priority": priority}


def test_phi3_violated_when_entering_the_intersection_before_priority() -> None:
    assert run(PHI3, [phi3_state(False, False), phi3_state(True, False)]) == [U, F]


def test_phi3_entering_with_priority_is_not_a_violation() -> None:
    trace = [phi3_state(False, False), phi3_state(False, True), phi3_state(True, True)]
    monitor = Monitor(PHI3)
    assert [monitor.step(state) for state in trace] == [U, U, U]
    assert monitor.finish() is T


def test_copies_are_independent() -> None:
    original = Monitor(PHI2)
    original.step(phi2_state(False, False))
    twin = original.copy()
    assert twin.step(phi2_state(True, False)) is F
    assert original.verdict is U
    assert original.step(phi2_state(True, True)) is U
    assert twin.verdict is F


def test_reset_and_pickle_keep_behaviour() -> None:
    monitor = Monitor(PHI2)
    monitor.step(phi2_state(True, False))
    restored = pickle.loads(pickle.dumps(monitor))
    assert restored.verdict is F and restored.finish() is F
    monitor.reset()
    assert monitor.verdict is U
    assert monitor.step(phi2_state(True, True)) is U


def test_memo_stops_growing_on_a_periodic_trace() -> None:
    monitor = Monitor(PHI1, atoms=("in_stop_region", "has_stopped_in_stop_region"), exact=False)
    period = [0b00, 0b01, 0b01, 0b11, 0b10, 0b00]
    for bits in period * 10:
        monitor.step_bits(bits)
    warm = monitor.memo_size
    for step in range(10_000):
        monitor.step_bits(period[step % len(period)])
    assert monitor.memo_size == warm


def test_step_bits_reads_the_given_atom_order() -> None:
    monitor = Monitor(PHI2, atoms=("collision", "intersection_is_clear", "in_intersection"))
    assert monitor.step_bits(0b110) is U
    assert monitor.step_bits(0b101) is F


def test_missing_atom_raises_key_error_naming_it() -> None:
    message = "atom 'intersection_is_clear' is missing from the step's mapping; give every atom a bool"
    with pytest.raises(KeyError, match=f"^{re.escape(message)}$") as caught:
        Monitor(PHI2).step({"in_intersection": True})
    assert isinstance(caught.value, MissingAtomError)
    assert caught.value.name == "intersection_is_clear"


def test_unknown_atom_with_known_set_suggests() -> None:
    with pytest.raises(UnknownAtomError, match="did you mean 'intersection_is_clear'\\?"):
        Monitor("G(intersection_clear)", atoms=("intersection_is_clear", "in_intersection"))


def test_finish_before_any_step_is_an_error() -> None:
    with pytest.raises(EmptyTraceError, match=r"^finish\(\) called before any step\(\)"):
        Monitor(PHI2).finish()


@pytest.mark.parametrize(
    ("text", "trace", "finished"),
    [
        ("X a", [{"a": True}], F),
        ("X a", [{"a": False}, {"a": True}], T),
        ("not X a", [{"a": True}], T),
        ("G a", [{"a": True}, {"a": True}], T),
        ("F a", [{"a": False}, {"a": False}], F),
        ("a U b", [{"a": True, "b": False}], F),
        ("not (a U b)", [{"a": True, "b": False}], T),
        ("X (G a)", [{"a": False}], F),
    ],
)
def test_finish_is_ltlf_with_strong_next(text: str, trace, finished: Verdict) -> None:
    monitor = Monitor(text)
    for state in trace:
        monitor.step(state)
    assert monitor.finish() is finished


def test_many_atoms_fall_back_to_progression() -> None:
    names = [f"a{i}" for i in range(9)]
    monitor = Monitor("G(" + " or ".join(names) + ")")
    assert not monitor.exact
    assert monitor.step({name: name == "a8" for name in names}) is U
    assert monitor.step({name: False for name in names}) is F
