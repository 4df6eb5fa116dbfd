"""Tests of wisemove_sumo/verifier/bank.py: many properties over one atom table."""

from __future__ import annotations

import pickle

import pytest

from wisemove_sumo.errors import ConfigError
from wisemove_sumo.verifier import MissingAtomError, Monitor, MonitorBank, UnknownAtomError, Verdict

ATOMS = ("in_stop_region", "has_stopped_in_stop_region", "in_intersection", "intersection_is_clear", "highest_priority")
RULES = {
    "phi1": "G(in_stop_region => (in_stop_region U has_stopped_in_stop_region))",
    "phi2": "G(in_intersection => intersection_is_clear)",
    "phi3": "G(not in_intersection U highest_priority)",
}
U, T, F = Verdict.UNDECIDED, Verdict.TRUE, Verdict.FALSE


def state(*true_atoms: str) -> dict[str, bool]:
    return {name: name in true_atoms for name in ATOMS}


def test_bank_agrees_with_single_monitors_and_reports_each_decision_once() -> None:
    bank = MonitorBank(RULES, atoms=ATOMS)
    monitors = {name: Monitor(text) for name, text in RULES.items()}
    trace = [
        state("intersection_is_clear"),
        state("in_stop_region", "intersection_is_clear"),
        state("in_intersection", "intersection_is_clear"),
        state("in_intersection"),
        state(),
    ]
    decided = []
    for atoms in trace:
        verdicts = bank.step(atoms)
        assert verdicts == tuple(monitors[name].step(atoms) for name in bank.names)
        decided.append(bank.newly_decided)
    assert decided == [(), (), (("phi1", F), ("phi3", F)), (("phi2", F),), ()]
    assert bank.finish() == (F, F, F)


def test_bits_match_the_mapping() -> None:
    bank = MonitorBank(RULES, atoms=ATOMS)
    assert bank.bits(state("in_stop_region", "highest_priority")) == 0b10001
    assert bank.atoms.bit("in_intersection") == 0b100
    twin = bank.copy()
    assert bank.step(state("in_intersection")) == twin.step(0b100)


def test_copies_are_independent_and_cheap_to_restore() -> None:
    bank = MonitorBank(RULES, atoms=ATOMS)
    bank.step(state("in_stop_region"))
    snapshot = bank.copy()
    bank.step(state())
    assert bank.verdicts == (F, U, U)
    assert snapshot.verdicts == (U, U, U)
    assert snapshot.step(state("in_stop_region", "has_stopped_in_stop_region")) == (U, U, U)
    assert bank.verdicts == (F, U, U)
    restored = pickle.loads(pickle.dumps(snapshot))
    assert restored.verdicts == snapshot.verdicts and restored.names == snapshot.names


def test_reset_forgets_verdicts_and_decisions() -> None:
    bank = MonitorBank(RULES, atoms=ATOMS)
    bank.step(state("in_intersection"))
    bank.reset()
    assert bank.verdicts == (U, U, U) and bank.newly_decided == ()
    assert bank.verdict("phi2") is U


def test_memo_stops_growing_on_a_periodic_trace() -> None:
    bank = MonitorBank(RULES, atoms=(*ATOMS, "collision"))
    episode = [state(), state("in_stop_region"), state("in_stop_region", "has_stopped_in_stop_region")]
    episode += [state("in_stop_region", "has_stopped_in_stop_region", "highest_priority", "intersection_is_clear")]
    episode += [state("in_intersection", "intersection_is_clear", "highest_priority"), state()]
    periodic = [bank.bits({**atoms, "collision": False}) for atoms in episode] * 3
    for bits in periodic:
        bank.step(bits)
    warm = bank.memo_size
    for step in range(10_000):
        # The unused atom "collision" toggles too: it must not make new memo entries.
        bank.step(periodic[step % len(periodic)] | (step & 1) << 5)
    assert bank.memo_size == warm


def test_missing_atom_names_it() -> None:
    bank = MonitorBank(RULES, atoms=ATOMS)
    with pytest.raises(MissingAtomError, match=r"^atom 'in_stop_region' is missing"):
        bank.step({})


def test_unknown_atom_and_repeated_atom_are_rejected() -> None:
    with pytest.raises(UnknownAtomError, match="did you mean 'in_stop_region'\\?"):
        MonitorBank({"p": "G in_stop_regoin"}, atoms=ATOMS)
    with pytest.raises(ConfigError, match=r"^atom table names 'a' twice"):
        MonitorBank({}, atoms=("a", "b", "a"))
