"""The setup digest names stored experiments: it must change with anything their results depend on."""

from __future__ import annotations

import json
from pathlib import Path

from wisemove_sumo.experiments.fingerprint import setup_digest

ROOT = Path(__file__).resolve().parents[2]


def test_the_digest_follows_the_graph_and_every_file_it_extends(tmp_path):
    base = json.loads((ROOT / "configs" / "manual.json").read_text())
    (tmp_path / "base.json").write_text(json.dumps(base))
    (tmp_path / "child.json").write_text(json.dumps({"extends": "base.json"}))
    child = str(tmp_path / "child.json")
    before = setup_digest(child, high_level=False, shield=False)
    assert setup_digest(child, high_level=False, shield=False) == before
    assert setup_digest(child, high_level=False, shield=True) != before
    base["rules"]["keep"].insert(0, {"to": "stop", "when": "veh_ahead"})
    (tmp_path / "base.json").write_text(json.dumps(base))  # the child's own file is unchanged
    assert setup_digest(child, high_level=False, shield=False) != before


def test_a_graph_by_name_has_its_file_s_digest_and_a_description_counts_for_nothing(tmp_path):
    manual = ROOT / "configs" / "manual.json"
    assert setup_digest("manual", high_level=False, shield=False) == setup_digest(
        str(manual), high_level=False, shield=False
    )
    data = json.loads(manual.read_text())
    (tmp_path / "mine.json").write_text(json.dumps({**data, "description": "another sentence"}))
    assert setup_digest(str(tmp_path / "mine.json"), high_level=False, shield=False) == setup_digest(
        str(manual), high_level=False, shield=False
    )
