"""`world_callgrind summary`: the loops' dumps, alternating world and bare, summed a step and compared."""

from __future__ import annotations

from wisemove_sumo.benchmarks.world_callgrind import STEPS, summary


def dump(path, ir: int, misses: int) -> None:
    path.write_text(f"version: 1\ncreator: callgrind\nevents: Ir Bcm\nsummary: {ir} {misses}\ntotals: {ir} {misses}\n")


def test_the_summary_pairs_world_and_bare_dumps_in_the_order_callgrind_wrote_them(tmp_path):
    # Two episodes: world, bare, world, bare (callgrind numbers its dumps .1, .2, ...; .10 after .9).
    for number, (ir, misses) in enumerate([(3, 9), (1, 3), (5, 11), (1, 5)] * 3, start=1):
        dump(tmp_path / f"cg.42.{number}", ir * STEPS * 1000, misses * STEPS)
    lines = summary(sorted(tmp_path.iterdir())).splitlines()
    ir, misses = (dict(zip(("event", "world", "bare", "ratio"), line.split(), strict=True)) for line in lines[1:])
    assert (ir["event"], ir["world"], ir["bare"], ir["ratio"]) == ("Ir", "4,000", "1,000", "4.00")
    assert (misses["event"], misses["world"], misses["bare"], misses["ratio"]) == ("Bcm", "10", "4", "2.50")
