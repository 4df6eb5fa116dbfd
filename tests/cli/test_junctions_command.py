"""`wisemove-sumo junctions NET`: every junction listed with its verdict, the counts in --json."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from wisemove_sumo.cli import main
from wisemove_sumo.resources import TWO_WAY_STOP_NET_FILE, sumo_binary
from wisemove_sumo.world.junctions.acceptance import TURNAROUND


@pytest.fixture(scope="module")
def spider(tmp_path_factory):
    """A five-arm spider: its centre `unregulated`, its rings' junctions `priority`, with turnarounds."""
    net = tmp_path_factory.mktemp("spider") / "spider.net.xml"
    command = [sumo_binary("netgenerate"), "--spider", "--spider.arm-number", "5", "-o", str(net)]
    subprocess.run(command, check=True, capture_output=True)
    return net


def test_json_counts_accepted_and_refused_by_reason_and_type(spider, capsys):
    assert main(["junctions", str(spider), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    counts, junctions = out["counts"], out["junctions"]
    assert counts["junctions"] == len(junctions) == counts["accepted"] + counts["refused"]
    assert counts["per_type"]["unregulated"] == {"accepted": 0, "refused": 1}
    assert set(counts["refused_by_reason"]) == {next(j["refused"] for j in junctions if j["type"] == "unregulated")}
    priority = counts["per_type"]["priority"]
    assert counts["modelled_types"]["junctions"] == priority["accepted"] + priority["refused"] > 0
    assert counts["movements_refused_by_reason"][TURNAROUND] > 0
    refused = [j for j in junctions if not j["accepted"]]
    assert refused and all(j["refused"] for j in refused)


def test_text_lists_arms_and_movements_and_filters_by_type(capsys):
    assert main(["junctions", str(TWO_WAY_STOP_NET_FILE), "--type", "priority_stop"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("C  priority_stop  accepted\n")
    assert "in: N2C 180deg (2 lanes, 2 for cars), W2C 90deg (2 lanes, 2 for cars)" in out
    assert "  2 W2C_0 -> C2E_0 s s  drive" in out
    assert "1 of 1 junctions accepted" in out


def test_a_type_the_network_lacks_is_a_one_line_error(capsys):
    assert main(["junctions", str(TWO_WAY_STOP_NET_FILE), "--type", "priorty_stop"]) == 2
    err = capsys.readouterr().err
    assert "no junction" in err and "Did you mean 'priority_stop'?" in err and "Traceback" not in err


def test_a_missing_network_is_a_one_line_error(tmp_path, capsys):
    assert main(["junctions", str(tmp_path / "none.net.xml")]) == 2
    assert "does not exist" in capsys.readouterr().err


def test_a_seed_without_a_sample_is_an_error_not_ignored(capsys):
    assert main(["junctions", str(TWO_WAY_STOP_NET_FILE), "--seed", "3"]) == 2
    err = capsys.readouterr().err
    assert "--seed 3" in err and "--sample N" in err and "Traceback" not in err


def test_a_listing_read_only_in_part_ends_quietly(spider):
    """`wisemove-sumo junctions NET | head -1`: the reader closes the pipe; the command stops without
    a traceback (it printed a BrokenPipeError's before)."""
    command = f"{sys.executable} -m wisemove_sumo junctions {spider} | head -n 1"
    done = subprocess.run(["bash", "-o", "pipefail", "-c", command], capture_output=True, text=True, timeout=120)
    assert done.stdout.count("\n") == 1
    assert "Traceback" not in done.stderr and "BrokenPipe" not in done.stderr, done.stderr
