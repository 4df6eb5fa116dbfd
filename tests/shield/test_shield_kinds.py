"""The shield picked by kind wherever one is switched on: the options graph's `"shield"` field,
`HighLevelEnv(shield=...)`, `ShieldWrapper(kind=...)` and `evaluate full|option --shield [KIND]`;
ours is the default kind, a bad kind is one clear error, and `rss` without ad-rss fails before any
episode."""

from __future__ import annotations

import importlib.util
import json
import sys

import numpy as np
import pytest

from wisemove_sumo.cli import main
from wisemove_sumo.errors import ConfigError
from wisemove_sumo.hierarchy import HighLevelEnv, graph_from_mapping, graph_to_mapping, load_graph
from wisemove_sumo.options.option_env import OptionEnv
from wisemove_sumo.resources import MANUAL_GRAPH
from wisemove_sumo.shield import Shield, ShieldConfig, ShieldWrapper
from wisemove_sumo.shield.factory import shield_kind
from wisemove_sumo.shield.rss import RSS_EXTRA, RssShield

needs_ad_rss = pytest.mark.skipif(
    importlib.util.find_spec("ad_rss") is None, reason=f"ad-rss is not installed ({RSS_EXTRA})"
)
MANUAL = MANUAL_GRAPH


def test_a_switch_names_its_kind():
    assert [shield_kind(c) for c in (None, False, True, "ours", "rss")] == [None, None, "ours", "ours", "rss"]
    with pytest.raises(ConfigError, match=r"Unknown shield kind 'RSS'.*ours, rss"):
        shield_kind("RSS")


def test_the_graph_field_takes_a_kind_and_true_stays_ours():
    data = graph_to_mapping(load_graph(MANUAL))
    assert graph_from_mapping({**data, "shield": True}).shield_kind == "ours"
    assert graph_from_mapping({**data, "shield": "ours"}).shield_kind == "ours"
    assert graph_from_mapping({**data, "shield": False}).shield_kind is None
    assert graph_from_mapping({**data, "shield": "rss"}).shield == "rss"
    with pytest.raises(ConfigError, match=r"shield must be true or false, or a shield kind \(ours, rss\).*'rss'\?"):
        graph_from_mapping({**data, "shield": "rs"})


@needs_ad_rss
def test_the_high_level_env_builds_the_kind_it_is_given():
    data = graph_to_mapping(load_graph(MANUAL))
    kinds = {
        "graph rss": (graph_from_mapping({**data, "shield": "rss"}), None),
        "graph true": (graph_from_mapping({**data, "shield": True}), None),
        "rss over the graph's": (graph_from_mapping({**data, "shield": True}), "rss"),
        "ours": (MANUAL, "ours"),
        "a config": (MANUAL, ShieldConfig()),
    }
    built = {}
    for name, (graph, shield) in kinds.items():
        env = HighLevelEnv(graph, shield=shield)
        try:
            built[name] = type(env.shield)
            if name == "graph rss":
                env.reset(seed=2_000_000)
                _, _, _, _, info = env.step(int(np.flatnonzero(env.action_mask())[0]))
                assert isinstance(info["shield_interventions"], int) and env.shield.steps > 0
        finally:
            env.close()
    assert built == {
        "graph rss": RssShield,
        "graph true": Shield,
        "rss over the graph's": RssShield,
        "ours": Shield,
        "a config": Shield,
    }


@needs_ad_rss
def test_the_wrapper_takes_a_kind():
    plain, rss = ShieldWrapper(OptionEnv("KeepLane")), ShieldWrapper(OptionEnv("KeepLane"), kind="rss")
    try:
        assert type(plain.shield) is Shield and isinstance(rss.shield, RssShield)
        rss.reset(seed=1)
        _, _, _, _, info = rss.step(np.zeros(2, np.float32))
        assert info["shield_interventions"] == int(info["shield_intervened"])
    finally:
        plain.close()
        rss.close()


def evaluate_full(tmp_path, *shield: str) -> list[str]:
    return [
        "evaluate",
        "full",
        "--graph",
        "manual",
        "--episodes",
        "2",
        "--out",
        str(tmp_path),
        "--no-progress",
        "--json",
        *shield,
    ]


@needs_ad_rss
def test_evaluate_full_with_the_rss_shield_names_it_and_counts_its_interventions(tmp_path, capsys):
    """On the dense scenario, where RSS restricts the manual rules' ego."""
    assert main(evaluate_full(tmp_path, "--shield", "rss", "--scenario", "dense")) == 0
    line = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    (report,) = tmp_path.glob("*.json")
    summary = json.loads(report.read_text())
    assert report.name.startswith("full-dense-manual-manual-rss-")
    assert summary["shield"] == line["shield"] == "rss"
    per_episode = [e["shield_interventions"] for e in summary["episodes_detail"]]
    assert len(per_episode) == 2 and sum(per_episode) > 0
    assert summary["shield_interventions"] == line["shield_interventions"] == sum(per_episode)


@needs_ad_rss
def test_evaluate_option_with_a_kind_names_it_and_the_bare_switch_is_ours(tmp_path):
    job = ["evaluate", "option", "--option", "Stop", "--programmed", "--episodes", "1", "--no-progress"]
    runs = {"rss": ["--shield", "rss"], "shield": ["--shield"], "plain": []}
    for word, shield in runs.items():
        out = tmp_path / word
        assert main([*job, "--out", str(out), *shield]) == 0
        (report,) = out.glob("*.json")
        evaluation = json.loads(report.read_text())["evaluation"]
        (episode,) = evaluation["episodes_detail"]
        assert report.name.startswith("option-Stop-paper-programmed-" + ("" if word == "plain" else f"{word}-"))
        assert evaluation["shield"] == {"rss": "rss", "shield": "ours", "plain": False}[word]
        assert ("shield_interventions" in episode) == (word != "plain")


def test_a_bad_kind_is_exit_2_naming_the_kinds(tmp_path, capsys):
    assert main(evaluate_full(tmp_path, "--shield", "rs")) == 2
    err = capsys.readouterr().err
    assert "argument --shield: invalid choice: 'rs'" in err and "'ours', 'rss'" in err
    assert not list(tmp_path.iterdir())


def test_without_ad_rss_the_rss_shield_fails_before_any_episode(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "ad_rss", None)  # `import ad_rss` now raises ImportError
    for job in (
        evaluate_full(tmp_path, "--shield", "rss"),
        ["evaluate", "option", "--option", "Stop", "--programmed", "--out", str(tmp_path), "--shield", "rss"],
    ):
        assert main(job) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and RSS_EXTRA in err[0] and err[0].startswith("error: ")
    assert not list(tmp_path.iterdir())
