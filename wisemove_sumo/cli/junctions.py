"""`wisemove-sumo junctions NET [--type T] [--json]`: the junctions of a SUMO network the world can drive.
`wisemove-sumo junctions [NET] --sample N [--seed S] [--type T] [--json]`: the benchmark's sample of them.

Lists every junction with its type, arms (edges in and out, their direction of travel at the
junction, clockwise from north, and their lanes) and the movements the world can drive (link
index, from lane -> to lane, direction, state), and for each refused junction or movement the
reason. `--json` prints one JSON object with the same and the counts: accepted and refused
junctions, by reason and per type, and the share accepted among the junctions of the types with a
rule: all of them, and those on the car network (a car lane in and a car lane out).
With `--sample N`, a seeded sample of drivable movements instead: N per (junction type, turn)
cell, from NET or, without it, from the OpenStreetMap city networks of the eclipse-sumo wheel
(`experiments.junction_sample`); `--type` keeps one type's cells; `--json` prints the sample with
its seed, N, the SUMO version and each cell's size.
Exit status: 0 listed, 2 a missing network, a type no junction of it has or a --seed without --sample.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
from pathlib import Path
from typing import TYPE_CHECKING

from wisemove_sumo.cli.arguments import positive_int, seed_number
from wisemove_sumo.errors import ConfigError, did_you_mean

if TYPE_CHECKING:
    from wisemove_sumo.experiments.junction_sample import JunctionSample
    from wisemove_sumo.world.junctions.acceptance import Verdict
    from wisemove_sumo.world.junctions.logic import Arm


def add_parser(commands: argparse._SubParsersAction) -> None:
    """Adds `junctions` to the CLI."""
    parser = commands.add_parser(
        "junctions",
        help="list a network's junctions, the movements the world can drive and why others are refused",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument(
        "net",
        type=Path,
        nargs="?",
        help="SUMO network (.net.xml or .net.xml.gz); with --sample, default: the city networks",
    )
    parser.add_argument("--type", metavar="T", help="only the junctions of SUMO type T (e.g. priority)")
    parser.add_argument("--json", action="store_true", help="print one JSON object, counts included")
    parser.add_argument("--sample", metavar="N", type=positive_int, help="draw N movements per (type, turn) cell")
    parser.add_argument("--seed", metavar="S", type=seed_number, help="the sample's seed (with --sample; default 0)")
    parser.set_defaults(run=run)


def _arm_text(arm: Arm) -> str:
    return f"{arm.edge} {arm.angle:.0f}deg ({len(arm.lanes)} lanes, {len(arm.car_lanes)} for cars)"


def run(args: argparse.Namespace) -> int:
    """Reads the network, judges each junction and prints the list (or JSON)."""
    from wisemove_sumo.world.junctions.acceptance import NO_CONNECTION, counts, judge
    from wisemove_sumo.world.junctions.network import read_junctions

    if args.sample is not None:
        return _sample(args)
    if args.seed is not None:
        raise ConfigError(f"--seed {args.seed} seeds the sample only: give --sample N with it, or leave it out.")
    if args.net is None:
        raise ConfigError("Name a SUMO network to list its junctions (or give --sample N to sample the city networks).")
    junctions = read_junctions(args.net)
    if args.type is not None:
        present = sorted({j.type for j in junctions.values()})
        if args.type not in present:
            raise ConfigError(
                f"--type {args.type!r}: no junction of {args.net} has it; its types are {present}."
                + did_you_mean(args.type, present)
            )
    verdicts = [judge(j) for j in junctions.values() if args.type is None or j.type == args.type]
    figures = counts(verdicts)
    if args.json:
        print(json.dumps({"network": str(args.net), "counts": figures, "junctions": [_json(v) for v in verdicts]}))
        return 0
    for v in verdicts:
        j = v.junction
        print(f"{j.id}  {j.type}  {'accepted' if v.accepted else 'refused: ' + v.refused}")
        print(f"    in: {', '.join(_arm_text(a) for a in j.incoming) or '-'}")
        print(f"    out: {', '.join(_arm_text(a) for a in j.outgoing) or '-'}")
        if not v.accepted:
            continue
        for m in v.movements:
            k = m.link
            verdict = f"refused: {m.refused}" if m.refused else "drive"
            print(f"    {k.index:3d} {k.from_lane} -> {k.to_lane} {k.direction} {k.state}  {verdict}")
        for lane in v.dead_lanes:
            print(f"        {lane}  refused: {NO_CONNECTION}")
    modelled, on_cars = figures["modelled_types"], figures["modelled_types_on_car_network"]
    print(
        f"{figures['accepted']} of {figures['junctions']} junctions accepted; of the types with a rule "
        f"{modelled['accepted']} of {modelled['junctions']}, {on_cars['accepted']} of {on_cars['junctions']} "
        f"on the car network; refused by reason: {figures['refused_by_reason']}"
    )
    return 0


def _json(verdict: Verdict) -> dict[str, object]:
    j = verdict.junction
    return {
        "id": j.id,
        "type": j.type,
        "accepted": verdict.accepted,
        "refused": verdict.refused,
        "arms": [
            {"edge": a.edge, "incoming": a.incoming, "angle": round(a.angle, 1), "lanes": list(a.lanes)} for a in j.arms
        ],
        "movements": [
            {
                "link": m.link.index,
                "from": m.link.from_lane,
                "to": m.link.to_lane,
                "via": list(m.link.via),
                "direction": m.link.direction,
                "state": m.link.state,
                "refused": m.refused,
            }
            for m in verdict.movements
        ],
        "dead_lanes": list(verdict.dead_lanes),
    }


def _sample(args: argparse.Namespace) -> int:
    """Draws the sample and prints it (or its JSON)."""
    from wisemove_sumo.experiments.junction_sample import CELL_TYPES, draw_sample

    if args.type is not None and args.type not in CELL_TYPES:
        raise ConfigError(
            f"--type {args.type!r}: the sample's types are {list(CELL_TYPES)}." + did_you_mean(args.type, CELL_TYPES)
        )
    sample = draw_sample(args.sample, 0 if args.seed is None else args.seed, None if args.net is None else [args.net])
    if args.type is not None:
        sample = _one_type(sample, args.type)
    if args.json:
        print(json.dumps(sample.as_json()))
        return 0
    for m in sample.movements:
        print(f"{m.type}  {m.movement}  {m.network}  {m.junction}  {m.ego_route[0]} -> {m.ego_route[1]}")
    cells = ", ".join(f"{t} {turn} {n}" for t, turns in sample.available.items() for turn, n in turns.items())
    print(
        f"{len(sample.movements)} movements, up to {sample.per_cell} per cell, seed {sample.seed}, "
        f"SUMO {sample.sumo_version}; movements per cell: {cells}"
    )
    return 0


def _one_type(sample: JunctionSample, junction_type: str) -> JunctionSample:
    return dataclasses.replace(
        sample,
        available={junction_type: sample.available[junction_type]},
        movements=tuple(m for m in sample.movements if m.type == junction_type),
    )
