"""Verifier: per-property step, 10-property bank step and copy, flat in trace length.

Target: at most 1 us per property per step, whatever the trace's length.
"""

from __future__ import annotations

import argparse
import functools
import random
from collections.abc import Callable
from typing import TypeVar

from wisemove_sumo.benchmarks.counts import at_least
from wisemove_sumo.benchmarks.timing import per_call
from wisemove_sumo.verifier import Monitor, MonitorBank
from wisemove_sumo.world.predicates import ATOMS as WORLD_ATOMS
from wisemove_sumo.world.predicates import TRAFFIC_RULES

PROPERTIES = {
    **TRAFFIC_RULES,
    "stop": "G(not has_stopped_in_stop_region)",
    "wait": "G((has_stopped_in_stop_region and in_stop_region) U highest_priority)",
    "follow": "G(veh_ahead)",
    "change_lane": "G(not(in_intersection or in_stop_region))",
    "moving": "G(not stopped_now)",
    "safe_gap": "G(not veh_ahead_too_close)",
    "goal": "F in_goal_region",
}
"""The paper's rules (section 3.1), Table 1's preconditions and Table 2's additional properties."""

T = TypeVar("T")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the benchmark's options."""
    parser.add_argument("--seed", type=at_least(0), default=0, help="seed of the synthetic traces")


def run(args: argparse.Namespace) -> dict[str, float | int | str]:
    """Time the verifier against a dict lookup and an empty call measured in the same run."""
    rng = random.Random(args.seed)
    episode = _episode(rng)
    bits = [sum(1 << i for i, name in enumerate(WORLD_ATOMS) if state[name]) for state in episode]
    bank = MonitorBank(PROPERTIES, atoms=WORLD_ATOMS)
    monitor = Monitor(PROPERTIES["phi1"], atoms=WORLD_ATOMS)
    for letter in bits:  # warm the shared memo: the steady state is what the world sees
        bank.step(letter)
        monitor.step_bits(letter)
    table = {name: True for name in WORLD_ATOMS}

    def nothing() -> None:
        pass

    baseline_call = per_call(nothing, number=200_000)
    baseline_lookup = per_call(lambda: table["in_stop_region"], number=200_000)
    cycle = _cycler(bits)
    states = _cycler(episode)
    figures: dict[str, float | int | str] = {"baseline_empty_call_us": baseline_call * 1e6}
    figures["baseline_dict_lookup_us"] = baseline_lookup * 1e6
    timed = {
        "property_step_bits": lambda: monitor.step_bits(cycle()),
        "bank10_step_from_dict": lambda: bank.step(states()),
        "bank10_step_bits": lambda: bank.step(cycle()),
        "bank10_copy": bank.copy,
        "bits_only": lambda: bank.bits(states()),
    }
    for name, fn in timed.items():
        cost = per_call(fn, number=100_000)
        figures[f"{name}_us"] = cost * 1e6
        figures[f"{name}_x_lookup"] = cost / baseline_lookup
    for length in (10**2, 10**5):
        trace = [episode[i % len(episode)] for i in range(length)]
        cost = per_call(functools.partial(_replay, bank, trace), number=1, repeat=5 if length > 1000 else 200) / length
        figures[f"trace_{length}_bank10_step_from_dict_us"] = cost * 1e6
        figures[f"trace_{length}_x_lookup"] = cost / baseline_lookup
    figures["memo_entries_after"] = bank.memo_size
    return figures


def _replay(bank: MonitorBank, trace: list[dict[str, bool]]) -> None:
    step = bank.copy().step
    for state in trace:
        step(state)


def _cycler(items: list[T]) -> Callable[[], T]:
    """Return a function giving the items one after the other, round and round (its cost is in the figures)."""
    position = [0]
    n = len(items)

    def next_item() -> T:
        position[0] = (position[0] + 1) % n
        return items[position[0]]

    return next_item


def _episode(rng: random.Random, length: int = 300) -> list[dict[str, bool]]:
    """A synthetic episode: approach, stop, wait, cross, with a leader and lane flags flickering."""
    states = []
    for step in range(length):
        phase = step * 5 // length
        state = {name: False for name in WORLD_ATOMS}
        state.update(
            before_intersection=phase <= 2,
            in_stop_region=phase in (1, 2),
            has_entered_stop_region=phase >= 1,
            has_stopped_in_stop_region=phase >= 2,
            stopped_now=phase == 2 and step % 7 != 0,
            highest_priority=(phase >= 2 and step % 3 == 0) or phase >= 3,
            in_intersection=phase == 3,
            intersection_is_clear=rng.random() < 0.9,
            past_intersection=phase == 4,
            in_goal_region=step == length - 1,
            veh_ahead=rng.random() < 0.3,
            in_right_lane=True,
            lane_centred=rng.random() < 0.8,
        )
        states.append(state)
    return states
