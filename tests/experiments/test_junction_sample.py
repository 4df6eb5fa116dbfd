"""The benchmark's junction sample: its cells and determinism on generated junctions (the suite's),
and, as a smoke test only, that the wheel's city networks load and give non-empty cells."""

from __future__ import annotations

import json
from collections import Counter

import pytest

from wisemove_sumo.cli import main
from wisemove_sumo.errors import ConfigError
from wisemove_sumo.experiments.junction_sample import CELL_TYPES, CITY_NETWORKS, draw_sample, pool
from wisemove_sumo.world.junction_suite import JUNCTION, build, draw_spec
from wisemove_sumo.world.movements import TURNS, movements
from wisemove_sumo.world.path_from_net import TURNAROUND, read_net


@pytest.fixture(scope="module")
def nets(tmp_path_factory):
    """Twelve junctions of the training suite, built into a cache of the module's own."""
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("XDG_CACHE_HOME", str(tmp_path_factory.mktemp("cache")))
        return [build(draw_spec(seed)) for seed in range(12)]


def _cells_by_movements(nets) -> Counter[tuple[str, str]]:
    """(type, turn) -> movements, counted from the junctions' connections (`world.movements`)."""
    cells: Counter[tuple[str, str]] = Counter()
    for net_file in nets:
        net = read_net(str(net_file))
        kind = net.getNode(JUNCTION).getType()
        cells.update((kind, m.turn) for m in movements(net, JUNCTION) if m.direction != TURNAROUND)
    return cells


def test_each_cell_holds_its_movements_and_the_sample_takes_n_of_each(nets):
    sample = draw_sample(2, seed=5, net_files=nets)
    expected = _cells_by_movements(nets)
    assert {(t, turn): n for t, turns in sample.available.items() for turn, n in turns.items() if n} == expected
    drawn = Counter((m.type, m.movement) for m in sample.movements)
    assert drawn == {cell: min(2, n) for cell, n in expected.items()}
    assert len(set(sample.movements)) == len(sample.movements)
    candidates = set(pool(nets))
    for m in sample.movements:
        assert m in candidates and m.junction == JUNCTION and m.network in {str(n) for n in nets}
    assert sample.as_json()["movements"][0]["ego_route"] == list(sample.movements[0].ego_route)
    assert list(sample.available) == list(CELL_TYPES) and all(list(t) == list(TURNS) for t in sample.available.values())


def test_the_same_seed_draws_the_same_sample_and_a_cell_does_not_depend_on_the_others(nets):
    first = draw_sample(1, seed=3, net_files=nets)
    assert draw_sample(1, seed=3, net_files=nets) == first
    assert draw_sample(1, seed=4, net_files=nets).movements != first.movements
    big = draw_sample(1000, seed=3, net_files=nets)
    assert len(big.movements) == len(pool(nets))  # a cell smaller than N is taken whole
    # without one network, every cell that network had no movement in is drawn the same
    fewer = nets[1:]
    dropped = {(m.type, m.movement) for m in pool(nets[:1])}
    again = draw_sample(1, seed=3, net_files=fewer)
    assert [m for m in again.movements if (m.type, m.movement) not in dropped] == [
        m for m in first.movements if (m.type, m.movement) not in dropped
    ]


def test_bad_arguments_are_named():
    with pytest.raises(ConfigError, match="at least 1 movement per cell"):
        draw_sample(0, seed=0, net_files=[])
    with pytest.raises(ConfigError, match="whole number >= 0"):
        draw_sample(1, seed=-1, net_files=[])


def test_the_city_networks_load_and_give_non_empty_cells():
    sample = draw_sample(1, seed=0)
    assert sample.networks == CITY_NETWORKS
    assert sample.movements and all(m.network in CITY_NETWORKS for m in sample.movements)
    assert sum(n > 0 for turns in sample.available.values() for n in turns.values()) == len(sample.movements)


def test_the_junctions_command_prints_the_sample(nets, capsys):
    assert main(["junctions", str(nets[0]), "--sample", "1", "--seed", "2", "--json"]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed == json.loads(json.dumps(draw_sample(1, seed=2, net_files=nets[:1]).as_json()))
    assert main(["junctions", str(nets[0]), "--sample", "1"]) == 0
    text = capsys.readouterr().out
    assert f"movements, up to 1 per cell, seed 0, SUMO {printed['sumo_version']}" in text
    assert main(["junctions", "--sample", "1", "--type", "priorty"]) == 2
    assert "did you mean 'priority'" in capsys.readouterr().err.lower()
    assert main(["junctions"]) == 2
    assert "--sample N" in capsys.readouterr().err
