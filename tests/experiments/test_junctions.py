"""`reproduce junctions`: the benchmark's plan, fitted lengths, cells, resumption and files, on
generated junctions of the training suite (the city networks are its real input, held out here)."""

from __future__ import annotations

import json

import pytest

from wisemove_sumo.cli import main
from wisemove_sumo.execution import make_executor
from wisemove_sumo.experiments.junction_ceiling import fastest_run, probe_seeds
from wisemove_sumo.experiments.junction_sample import SampledMovement
from wisemove_sumo.experiments.junctions import (
    HELD_OUT_SEED,
    MIN_START_SPAN,
    JunctionSetup,
    fit_lengths,
    movement_name,
    movement_slug,
    plan,
    run_junctions,
)
from wisemove_sumo.world.config import GOAL_DISTANCE
from wisemove_sumo.world.junction_suite import ARM_LENGTH, build, draw_spec, episode_scenario, suite_world


@pytest.fixture(scope="module")
def nets(tmp_path_factory):
    """Three junctions of the training suite, built into a cache of the module's own."""
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("XDG_CACHE_HOME", str(tmp_path_factory.mktemp("cache")))
        yield [build(draw_spec(seed)) for seed in range(3)]


@pytest.fixture()
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))


def command_options(net, tmp_path) -> list[str]:
    """`reproduce junctions`'s options for the manual row on one movement a cell of `net`, in `tmp_path`."""
    return [
        "--networks", str(net), "--per-cell", "1", "--rows", "manual",
        "--runs", str(tmp_path / "runs"), "--results", str(tmp_path / "results"), "--workers", "1", "--no-progress",
    ]  # fmt: skip


def test_the_paper_lengths_fit_a_long_approach_and_a_too_long_range_is_cut_or_refused(nets, cache, tmp_path):
    planned = plan(["manual"], JunctionSetup(per_cell=1, episodes=1), tmp_path, nets)
    world = suite_world()
    movement = planned.sample.movements[0]
    goal, start = fit_lengths(movement, world)  # type: ignore[misc]
    assert goal == GOAL_DISTANCE and start == tuple(world["ego_start_s"])  # the suite's arms are 120 m
    short = fit_lengths(movement, {**world, "ego_start_s": [-500.0, -25.0]})
    assert isinstance(short, tuple) and -ARM_LENGTH < short[1][0] < -60.0  # moved up to where the lanes begin
    low = short[1][0]
    assert isinstance(fit_lengths(movement, {**world, "ego_start_s": [-500.0, low + MIN_START_SPAN]}), tuple)
    assert "too short" in fit_lengths(movement, {**world, "ego_start_s": [-500.0, low + MIN_START_SPAN - 0.1]})


def test_names_and_folders_of_movements_are_distinct_and_file_safe():
    a = SampledMovement("tools/game/x/osm.net.xml", "J1", ("-12#3", "45#0"), "priority", "left")
    b = SampledMovement("tools/game/x/osm.net.xml", "J1", ("12#3", "45#0"), "priority", "left")
    assert movement_name(a) == "osm:J1:-12#3>45#0"
    assert movement_slug(a) != movement_slug(b)
    assert all(c.isalnum() or c in "-_." for c in movement_slug(a))


def test_a_run_writes_cells_per_type_and_turn_and_a_rerun_runs_nothing(nets, cache, tmp_path):
    setup = JunctionSetup(per_cell=1, episodes=1)
    planned = plan(["manual"], setup, tmp_path / "runs", nets)
    assert planned.tasks and not planned.refused
    table, files = run_junctions(
        ["manual"], setup, tmp_path / "runs", tmp_path / "results", 1, planned=planned, executor=make_executor(1)
    )
    movements = planned.sample.movements
    cells = {f"{m.type}/{m.movement}" for m in movements}
    assert set(table["rows"]["manual"]) == cells
    assert sum(c["episodes"] for c in table["rows"]["manual"].values()) == len(movements)
    assert all(c["seeds"] == [HELD_OUT_SEED, HELD_OUT_SEED] for c in table["movements"]["manual"].values())
    assert json.loads(files[0].read_text())["rows"] == table["rows"]
    text = files[1].read_text()
    assert "| manual rules (the paper's options) |" in text and "Made by" in text
    assert not plan(["manual"], setup, tmp_path / "runs", nets).tasks


def test_comparison_rows_run_their_first_seeds_and_our_shields_rows_all(nets, cache, tmp_path):
    """With `comparison_episodes`, the rows our shield does not guard plan chunks of fewer seeds
    (the first ones of the shielded rows'), the ceiling probes all of them, and a count above
    `episodes` is refused with the fix."""
    setup = JunctionSetup(per_cell=1, episodes=3, comparison_episodes=1)
    rows = ["general-manual", "general-manual-shield", "general-dqn-rss"]
    planned = plan(rows, setup, tmp_path / "runs", nets[:1])
    seeds = {(t.task.row, tuple(t.task.seeds)) for t in planned.tasks}
    first = HELD_OUT_SEED
    assert ("general-manual", (first,)) in seeds and ("general-dqn-rss", (first,)) in seeds
    assert ("general-manual-shield", (first, first + 1, first + 2)) in seeds
    assert setup.row_episodes("ceiling") == 3
    with pytest.raises(ValueError, match=r"comparison_episodes must be in 1\.\.episodes"):
        JunctionSetup(episodes=3, comparison_episodes=4)


def test_the_command_runs_a_generated_network_and_names_itself_in_the_markdown(nets, cache, tmp_path, capsys):
    assert main(["reproduce", "junctions", "--episodes", "1", *command_options(nets[0], tmp_path)]) == 0
    assert "junctions: 1 rows x" in capsys.readouterr().out
    text = (tmp_path / "results" / "junctions.md").read_text()
    assert f"sampled from {nets[0].name}" in text and (tmp_path / "results" / "junctions.png").stat().st_size > 0


def test_the_fastest_run_accelerates_to_the_top_speed_and_holds_it():
    assert fastest_run(4.0, 2.0, 10.0) == pytest.approx(2.0)  # 4 m at 2 m/s^2: sqrt(2 * 4 / 2)
    assert fastest_run(45.0, 2.0, 10.0) == pytest.approx(5.0 + 2.0)  # 25 m to reach 10 m/s in 5 s, 20 m at 10


def test_the_probe_gets_the_way_at_a_generated_light_before_its_latest_go(cache):
    probes = probe_seeds(episode_scenario(0).config, [0, 1, 2])  # suite seed 0: a traffic light
    assert all(p["feasible"] and not p["undecided"] and p["way"] <= p["latest_go"] for p in probes)
    assert len({p["start"] for p in probes}) == 3


def test_the_table_gives_a_ceiling_per_cell_and_success_as_a_share_of_it(nets, cache, tmp_path):
    setup = JunctionSetup(per_cell=1, episodes=1)
    planned = plan(["manual"], setup, tmp_path / "runs", nets[:1])
    table, files = run_junctions(
        ["manual"], setup, tmp_path / "runs", tmp_path / "results", 1, executor=make_executor(1), planned=planned
    )
    assert set(table["ceiling"]) == set(table["rows"]["manual"]) and table["ceiling_movements"]
    assert all(c["ceiling"]["episodes"] > 0 for c in table["ceiling"].values())
    assert "## Ceiling % and success as a share of it" in files[1].read_text()


def test_report_only_writes_the_finished_movements_and_lists_the_rest(nets, cache, tmp_path, capsys):
    common = command_options(nets[0], tmp_path)
    assert main(["reproduce", "junctions", "--episodes", "1", *common]) == 0
    assert main(["reproduce", "junctions", "--episodes", "2", "--report-only", *common]) == 0
    assert "0 episodes to run (--report-only)" in capsys.readouterr().out
    table = json.loads((tmp_path / "results" / "junctions.json").read_text())
    assert table["incomplete"] and all(": 1 of 2" in line for line in table["incomplete"])
