"""`bench world --network NET --routes ROU` (and `--city DIR`): the whole-network figures, at the
warm-up's vehicle count at least; bad arguments get one line and exit status 2."""

from __future__ import annotations

import json
import subprocess
import sys

from wisemove_sumo.benchmarks.world_network import generate_city


def bench(*arguments: str) -> subprocess.CompletedProcess:
    command = [sys.executable, "-m", "wisemove_sumo", "bench", "world", *arguments]
    return subprocess.run(command, capture_output=True, text=True, timeout=600)


def test_the_whole_network_bench_reports_both_steps_their_ratio_and_the_vehicles(tmp_path):
    net, routes = generate_city(tmp_path, size=5, period=0.5)
    arguments = ("--network", str(net), "--routes", str(routes), "--running", "40", "--steps", "5", "--episodes", "1")
    done = bench(*arguments)
    assert done.returncode == 0, done.stderr
    lines = dict(line.split(None, 1) for line in done.stdout.splitlines())
    assert lines["junction"].strip() == "C2"  # the central junction of the 5 x 5 grid
    figures = json.loads(bench(*arguments, "--json").stdout)
    assert figures["running_least"] >= 40
    # Timings only exist and are positive: which is faster is for the bench to report, not a test to assert.
    for key in ("bare_step_us", "world_step_us", "bare_step_cpu_us", "world_step_cpu_us", "reset_ms"):
        assert figures[key] > 0, key
    assert figures["world_over_bare"] == figures["world_step_us"] / figures["bare_step_us"]
    assert figures["nearby_vehicles"] >= 0 and figures["radius_m"] > 200


def test_a_network_without_routes_is_refused_in_one_line(tmp_path):
    done = bench("--network", str(tmp_path / "city.net.xml"))
    assert done.returncode == 2
    assert "--routes" in done.stderr and "Traceback" not in done.stderr
    done = bench("--network", str(tmp_path / "city.net.xml"), "--routes", str(tmp_path / "city.rou.xml"))
    assert done.returncode == 2
    assert "city.net.xml does not exist" in done.stderr and "Traceback" not in done.stderr
