"""The world's traffic rules as the verifier monitors them: phi2's two parts are phi2, exactly one of
them breaks on each trace that breaks it and at the same step, and the red-light and gap rules break
at the first entry from a step with their atom and on no other step (`world.traffic_rules`)."""

from __future__ import annotations

import itertools

import pytest

from wisemove_sumo.verifier import Monitor, MonitorBank, Verdict
from wisemove_sumo.world.predicates import ALL_ATOMS, PHI2
from wisemove_sumo.world.traffic_rules import (
    JUNCTION_PROPERTIES,
    PACKAGED_PROPERTIES,
    PHI2_EGO,
    PHI2_OTHER,
    STOP_AT_RED,
    YIELD_TO_PRIORITY,
    attribute_violation,
    rule_of,
)

PHI2_ATOMS = ("in_intersection", "intersection_is_clear")


def first_false(formula: str, trace: tuple[int, ...], atoms: tuple[str, ...] = PHI2_ATOMS) -> int | None:
    """The step at which the monitor's verdict goes false, or None."""
    monitor = Monitor(formula, atoms=atoms)
    for step, letter in enumerate(trace):
        if monitor.step_bits(letter) is Verdict.FALSE:
            return step
    return None


@pytest.mark.parametrize("length", range(1, 7))
def test_the_two_parts_of_phi2_break_exactly_when_phi2_does_one_of_them_as_the_step_before_says(length):
    for trace in itertools.product(range(4), repeat=length):  # bit 0 in_intersection, bit 1 clear
        broken = first_false(PHI2, trace)
        if broken is None:
            assert first_false(PHI2_EGO, trace) is None and first_false(PHI2_OTHER, trace) is None, trace
            continue
        ended = trace[: broken + 1]  # the episode ends where phi2 breaks
        ego, other = first_false(PHI2_EGO, ended), first_false(PHI2_OTHER, ended)
        inside_before = broken > 0 and bool(trace[broken - 1] & 1)
        assert (ego, other) == ((None, broken) if inside_before else (broken, None)), trace


def test_a_trace_that_ends_inside_or_before_an_entry_is_not_a_violation_under_ltlf():
    inside_clear, outside_red = 0b01 | 0b10, 0b01
    for formula, atoms, letter in (
        (PHI2_OTHER, PHI2_ATOMS, inside_clear),
        (PHI2_EGO, PHI2_ATOMS, 0b10),
        (STOP_AT_RED, ("red_light", "in_intersection"), outside_red),
        (YIELD_TO_PRIORITY, ("priority_foe_in_gap", "in_intersection"), outside_red),
    ):
        monitor = Monitor(formula, atoms=atoms)
        monitor.step_bits(letter)
        assert monitor.finish() is Verdict.TRUE, formula


@pytest.mark.parametrize(("formula", "atom"), [(STOP_AT_RED, "red_light"), (YIELD_TO_PRIORITY, "priority_foe_in_gap")])
def test_the_red_and_gap_rules_break_at_the_first_entry_from_a_step_with_their_atom_and_nowhere_else(formula, atom):
    atoms = (atom, "in_intersection")
    outside, outside_flagged, inside, inside_flagged = 0b00, 0b01, 0b10, 0b11
    assert first_false(formula, (outside, outside_flagged, inside), atoms) == 2  # entered on red / in the gap
    assert first_false(formula, (outside_flagged, outside, inside), atoms) is None  # it turned green first
    assert first_false(formula, (outside, inside, inside_flagged, inside), atoms) is None  # red came while inside
    # a joined cluster's concave surface: the ego leaves it past its line and comes back in, on red
    assert first_false(formula, (outside, inside, inside_flagged, outside_flagged, inside), atoms) is None
    assert first_false(formula, (outside, inside, outside_flagged, inside_flagged), atoms) is None
    assert first_false(formula, (outside_flagged,) * 50, atoms) is None  # waiting at red is no violation


def test_the_rule_sets_and_who_broke_what():
    assert list(PACKAGED_PROPERTIES) == ["phi1", "phi2_ego", "phi2_other", "phi3"]
    assert list(JUNCTION_PROPERTIES) == ["phi1", "phi2_ego", "phi2_other", "stop_at_red", "yield_to_priority", "phi3"]
    MonitorBank(JUNCTION_PROPERTIES, atoms=ALL_ATOMS)  # every atom is the world's
    rules = [rule_of(p) for p in JUNCTION_PROPERTIES]
    assert rules == ["phi1", "phi2", "phi2", "stop_at_red", "yield_to_priority", "phi3"]
    assert attribute_violation("phi2_ego") == ("ego", "ego_entered_occupied_junction")
    assert attribute_violation("phi2_other") == ("other", "other_entered_after_ego")
    assert attribute_violation("stop_at_red") == ("ego", "ego_broke_stop_at_red")
    assert attribute_violation("phi3") == ("ego", "ego_broke_phi3")
